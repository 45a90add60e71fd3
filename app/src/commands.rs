//! Every action of the workbench, with its label, tooltip and shortcut. Menus, buttons and the
//! keyboard all go through [`Command`].

use egui::{Key, KeyboardShortcut, Modifiers};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Command {
    New,
    Open,
    Save,
    SaveAs,
    ExportDrawingSvg,
    ExportDrawingDxf,
    ExportCutList,
    ExportReport,
    Quit,
    Undo,
    Redo,
    Solve,
    AddLink,
    RemoveLastLink,
    AddSpring,
    RemoveSelectedSpring,
    GrowFromSpring,
    ShowRelations,
    ToggleKeepBalanced,
    ShowOptimise,
    ShowCohort,
    FitView,
    ToggleAnimate,
    ToggleTheme,
    ShowHelp,
    ShowAbout,
    ViewLinkage,
    ViewBands,
    ViewMeasurements,
    ViewSubdivision,
    ViewRobustness,
    ViewSteel,
}

impl Command {
    pub const ALL: [Command; 32] = [
        Command::New,
        Command::Open,
        Command::Save,
        Command::SaveAs,
        Command::ExportDrawingSvg,
        Command::ExportDrawingDxf,
        Command::ExportCutList,
        Command::ExportReport,
        Command::Quit,
        Command::Undo,
        Command::Redo,
        Command::Solve,
        Command::AddLink,
        Command::RemoveLastLink,
        Command::AddSpring,
        Command::RemoveSelectedSpring,
        Command::GrowFromSpring,
        Command::ShowRelations,
        Command::ToggleKeepBalanced,
        Command::ShowOptimise,
        Command::ShowCohort,
        Command::FitView,
        Command::ToggleAnimate,
        Command::ToggleTheme,
        Command::ShowHelp,
        Command::ShowAbout,
        Command::ViewLinkage,
        Command::ViewBands,
        Command::ViewMeasurements,
        Command::ViewSubdivision,
        Command::ViewRobustness,
        Command::ViewSteel,
    ];

    pub fn label(self) -> &'static str {
        match self {
            Command::New => "New",
            Command::Open => "Open…",
            Command::Save => "Save",
            Command::SaveAs => "Save As…",
            Command::ExportDrawingSvg => "Drawing (SVG, ISO sheet)…",
            Command::ExportDrawingDxf => "Drawing (DXF, 1:1)…",
            Command::ExportCutList => "Cut list (CSV)…",
            Command::ExportReport => "Design report (HTML)…",
            Command::Quit => "Quit",
            Command::Undo => "Undo",
            Command::Redo => "Redo",
            Command::Solve => "Solve",
            Command::AddLink => "Add link",
            Command::RemoveLastLink => "Remove last link",
            Command::AddSpring => "Add spring…",
            Command::RemoveSelectedSpring => "Remove selected spring",
            Command::GrowFromSpring => "Grow from selected spring",
            Command::ShowRelations => "Relations…",
            Command::ToggleKeepBalanced => "Keep balanced",
            Command::ShowOptimise => "Optimise…",
            Command::ShowCohort => "Cohort…",
            Command::FitView => "Fit to view",
            Command::ToggleAnimate => "Animate",
            Command::ToggleTheme => "Dark / light theme",
            Command::ShowHelp => "Keyboard shortcuts",
            Command::ShowAbout => "About Poise",
            Command::ViewLinkage => "Linkage",
            Command::ViewBands => "Bands",
            Command::ViewMeasurements => "Measurements",
            Command::ViewSubdivision => "Subdivision",
            Command::ViewRobustness => "Robustness",
            Command::ViewSteel => "Steel springs",
        }
    }

    pub fn tooltip(self) -> &'static str {
        match self {
            Command::New => "Start a new project (a single balanced pendulum)",
            Command::Open => "Open a project file (*.poise.json)",
            Command::Save => "Save the project to its file (atomic write)",
            Command::SaveAs => "Save the project to a new file",
            Command::ExportDrawingSvg => {
                "The design at the pose shown on an ISO A4 or A3 sheet (landscape) at a standard scale, stated in the title block: links, joints, centres, springs and physical springs with their attachments, dimensions, a ruled coordinate table to 0.1 mm, limbs, scale bar, title block"
            }
            Command::ExportDrawingDxf => {
                "The same drawing as DXF (R12, mm) for LibreCAD, FreeCAD or QCAD, one layer per kind, with the subdivisions' parts to cut"
            }
            Command::ExportCutList => {
                "Per physical spring: material, band count, unloaded and mounted length, stretch range, attachments"
            }
            Command::ExportReport => {
                "One self-contained HTML file: summary, equations, verification, plots, bands, subdivisions, the results computed, the cut list (prints to A4)"
            }
            Command::Quit => "Close Poise (asks first when there are unsaved changes)",
            Command::Undo => "Undo the last edit (one drag is one step)",
            Command::Redo => "Redo the last undone edit",
            Command::Solve => "Solve the design equations for the parameters marked unknown",
            Command::AddLink => "Append a moving link at the distal end",
            Command::RemoveLastLink => "Remove the distal link and the springs attached to it",
            Command::AddSpring => "Add a zero-free-length spring between two links",
            Command::RemoveSelectedSpring => "Remove the selected spring",
            Command::ShowRelations => "The unknowns as formulas in the other parameters (exact elimination)",
            Command::ShowCohort => {
                "Which patients of a table this arm-support frame fits: each one's adjustment against its travel"
            }
            Command::ShowOptimise => {
                "Search the balanced family: vary parameters within bounds, the unknowns re-solved, for an objective under constraints"
            }
            Command::ToggleKeepBalanced => {
                "Dragging a point keeps the design balanced: its followers are re-solved every frame, and where no balanced position exists the point stays on its locus"
            }
            Command::GrowFromSpring => {
                "Replace the selected spring (from the world to the last link's distal joint) by a new balanced link and two springs"
            }
            Command::FitView => "Zoom and pan so the whole linkage is in view",
            Command::ToggleAnimate => "Sweep the joints to watch the design stay put",
            Command::ToggleTheme => "Switch between the dark and the light theme",
            Command::ShowHelp => "List the keyboard shortcuts and editor gestures",
            Command::ShowAbout => "The version, and what the editor's symbols and colours mean",
            Command::ViewLinkage => "The linkage editor",
            Command::ViewBands => "Characterise rubber bands and make springs of them",
            Command::ViewMeasurements => "Compare test-rig readings with the ideal lines",
            Command::ViewSubdivision => "Make a spring of several physical springs around the body",
            Command::ViewRobustness => "Tolerances and the payload range of the design",
            Command::ViewSteel => {
                "Realise springs as steel springs behind a wire and pulley: size them or pick stock ones"
            }
        }
    }

    pub fn shortcut(self) -> Option<KeyboardShortcut> {
        let cmd = |k| Some(KeyboardShortcut::new(Modifiers::COMMAND, k));
        match self {
            Command::New => cmd(Key::N),
            Command::Open => cmd(Key::O),
            Command::Save => cmd(Key::S),
            Command::SaveAs => Some(KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::S)),
            Command::ExportDrawingSvg | Command::ExportDrawingDxf | Command::ExportCutList => None,
            Command::ExportReport => Some(KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::E)),
            Command::Quit => cmd(Key::Q),
            Command::Undo => cmd(Key::Z),
            Command::Redo => Some(KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z)),
            Command::Solve => cmd(Key::Enter),
            Command::AddLink => cmd(Key::L),
            Command::RemoveLastLink => None,
            Command::AddSpring => cmd(Key::K),
            Command::RemoveSelectedSpring => Some(KeyboardShortcut::new(Modifiers::NONE, Key::Delete)),
            Command::GrowFromSpring => None,
            Command::ShowRelations => None,
            Command::ToggleKeepBalanced => Some(KeyboardShortcut::new(Modifiers::NONE, Key::B)),
            Command::ShowOptimise => None,
            Command::ShowCohort => None,
            Command::FitView => Some(KeyboardShortcut::new(Modifiers::NONE, Key::F)),
            Command::ToggleAnimate => Some(KeyboardShortcut::new(Modifiers::NONE, Key::A)),
            Command::ToggleTheme => None,
            Command::ShowHelp => Some(KeyboardShortcut::new(Modifiers::NONE, Key::F1)),
            Command::ShowAbout => None,
            Command::ViewLinkage => cmd(Key::Num1),
            Command::ViewBands => cmd(Key::Num2),
            Command::ViewMeasurements => cmd(Key::Num3),
            Command::ViewSubdivision => cmd(Key::Num4),
            Command::ViewRobustness => cmd(Key::Num5),
            Command::ViewSteel => cmd(Key::Num6),
        }
    }

    /// Shortcut text for menus and the help window.
    pub fn shortcut_text(self, ctx: &egui::Context) -> String {
        self.shortcut().map(|s| ctx.format_shortcut(&s)).unwrap_or_default()
    }

    /// Commands whose shortcut was pressed this frame (consumed from the input). A shortcut
    /// that is a bare letter (A, B, F) is the canvas's: it acts only while no widget has the
    /// keyboard and the canvas does (`canvas`: whether it was clicked last, and its rectangle
    /// from the last frame, the pointer over it counting too); never while typing elsewhere.
    pub fn from_input(ctx: &egui::Context, canvas: Option<(bool, egui::Rect)>) -> Vec<Command> {
        let typing = ctx.egui_wants_keyboard_input();
        let over = |r: egui::Rect| ctx.input(|i| i.pointer.hover_pos()).is_some_and(|p| r.contains(p));
        let canvas_has_keys = !typing && canvas.is_some_and(|(active, r)| active || over(r));
        // Longer modifier sets first, so Ctrl+Shift+Z is not taken as Ctrl+Z.
        let mut all: Vec<(Command, KeyboardShortcut)> =
            Command::ALL.iter().filter_map(|c| c.shortcut().map(|s| (*c, s))).collect();
        all.sort_by_key(|(_, s)| std::cmp::Reverse(s.modifiers.shift as u8 + s.modifiers.command as u8));
        let mut out = Vec::new();
        ctx.input_mut(|i| {
            for (c, s) in all {
                if s.modifiers.is_none() && (typing || (is_letter(s.logical_key) && !canvas_has_keys)) {
                    continue;
                }
                if i.consume_shortcut(&s) {
                    out.push(c);
                }
            }
        });
        out
    }

    /// The tab a view command shows.
    pub fn tab(self) -> Option<crate::view::Tab> {
        use crate::view::Tab;
        match self {
            Command::ViewLinkage => Some(Tab::Linkage),
            Command::ViewBands => Some(Tab::Bands),
            Command::ViewMeasurements => Some(Tab::Measurements),
            Command::ViewSubdivision => Some(Tab::Subdivision),
            Command::ViewRobustness => Some(Tab::Robustness),
            Command::ViewSteel => Some(Tab::Steel),
            _ => None,
        }
    }

    /// Each menu and the commands in it, in order (what the README's menu table lists; File
    /// also has Open recent and Export, View its panel switches).
    pub const MENUS: [(&'static str, &'static [Command]); 5] = [
        (
            "File",
            &[
                Command::New,
                Command::Open,
                Command::Save,
                Command::SaveAs,
                Command::ExportDrawingSvg,
                Command::ExportDrawingDxf,
                Command::ExportCutList,
                Command::ExportReport,
                Command::Quit,
            ],
        ),
        (
            "Edit",
            &[
                Command::Undo,
                Command::Redo,
                Command::AddLink,
                Command::RemoveLastLink,
                Command::AddSpring,
                Command::RemoveSelectedSpring,
            ],
        ),
        (
            "View",
            &[
                Command::ViewLinkage,
                Command::ViewBands,
                Command::ViewMeasurements,
                Command::ViewSubdivision,
                Command::ViewRobustness,
                Command::ViewSteel,
                Command::FitView,
                Command::ToggleAnimate,
                Command::ToggleTheme,
            ],
        ),
        (
            "Design",
            &[
                Command::Solve,
                Command::ShowRelations,
                Command::ToggleKeepBalanced,
                Command::GrowFromSpring,
                Command::ShowOptimise,
                Command::ShowCohort,
            ],
        ),
        ("Help", &[Command::ShowHelp, Command::ShowAbout]),
    ];

    /// The view commands, in tab order.
    pub const VIEWS: [Command; 6] = [
        Command::ViewLinkage,
        Command::ViewBands,
        Command::ViewMeasurements,
        Command::ViewSubdivision,
        Command::ViewRobustness,
        Command::ViewSteel,
    ];

    /// A menu entry for this command; returns whether it was chosen.
    pub fn menu_button(self, ui: &mut egui::Ui, enabled: bool) -> bool {
        let button = egui::Button::new(self.label()).shortcut_text(self.shortcut_text(ui.ctx()));
        ui.add_enabled(enabled, button).on_hover_text(self.tooltip()).clicked()
    }
}

/// A letter key (the canvas's bare shortcuts), as opposed to F1 and other function keys.
fn is_letter(k: Key) -> bool {
    k.name().len() == 1 && k.name().chars().all(|c| c.is_ascii_alphabetic())
}
