//! Modal questions and small windows: unsaved changes, add spring, keyboard shortcuts, and
//! Poise's own file browser.

use crate::action::{Action, Pending, UnsavedAnswer};
use crate::commands::Command;
use crate::document::Document;
use crate::panels::files::FileBrowser;
use crate::view::ViewState;

/// Reads the document and the view; every change is an action (the file browser's fields are
/// its own state, edited in place like any text field).
#[derive(Debug)]
pub struct Dialogs<'a> {
    pub doc: &'a Document,
    pub pending: Option<&'a Pending>,
    pub view: &'a ViewState,
    pub files: &'a mut Option<FileBrowser>,
    pub actions: &'a mut Vec<Action>,
}

impl Dialogs<'_> {
    pub fn ui(&mut self, ctx: &egui::Context) {
        self.unsaved_changes(ctx);
        self.add_spring(ctx);
        self.help(ctx);
        self.about(ctx);
        self.file_browser(ctx);
    }

    /// Poise's own file browser, where no native dialog exists.
    fn file_browser(&mut self, ctx: &egui::Context) {
        let Some(browser) = self.files.as_mut() else { return };
        let mut open = true;
        egui::Window::new(browser.purpose.title)
            .id(egui::Id::unique("file_browser"))
            .open(&mut open)
            .collapsible(false)
            .default_width(480.0)
            .default_pos([60.0, 60.0])
            .constrain_to(ctx.content_rect().shrink2(egui::vec2(0.0, 28.0)).translate(egui::vec2(0.0, 28.0)))
            .show(ctx, |ui| crate::panels::files::FilesPanel { browser, actions: self.actions }.ui(ui));
        if !open {
            self.actions.push(Action::FileCancelled);
        }
    }

    fn unsaved_changes(&mut self, ctx: &egui::Context) {
        let Some(pending) = self.pending.cloned() else { return };
        let what = match &pending {
            Pending::New => "starting a new project".to_string(),
            Pending::Open(p) => format!("opening {}", p.display()),
            Pending::Close => "closing Poise".to_string(),
        };
        let mut choice = None;
        egui::Modal::new(egui::Id::unique("unsaved_changes")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label(format!("{} has unsaved changes. Save them before {what}?", self.doc.name()));
            ui.horizontal(|ui| {
                if ui.button("Save").on_hover_text("Save, then continue").clicked() {
                    choice = Some(0);
                }
                if ui.button("Discard").on_hover_text("Lose the changes and continue").clicked() {
                    choice = Some(1);
                }
                if ui.button("Cancel").on_hover_text("Go back to the project").clicked() {
                    choice = Some(2);
                }
            });
        });
        let answer = match choice {
            Some(0) => UnsavedAnswer::Save,
            Some(1) => UnsavedAnswer::Discard,
            Some(_) => UnsavedAnswer::Cancel,
            None => return,
        };
        self.actions.push(Action::AnswerUnsaved(answer));
    }

    fn add_spring(&mut self, ctx: &egui::Context) {
        let Some((mut from, mut to)) = self.view.add_spring else { return };
        let links = self.doc.design().linkage().links();
        let mut open = true;
        let mut done = false;
        egui::Window::new("Add spring").open(&mut open).collapsible(false).resizable(false).show(ctx, |ui| {
            ui.label("A zero-free-length spring from one link to a later one (link 1 is the fixed world).");
            egui::Grid::new("add_spring_grid").num_columns(2).show(ui, |ui| {
                for (name, value, range) in [("from link", &mut from, 1..links), ("to link", &mut to, 2..links + 1)] {
                    let l = ui.label(name);
                    egui::ComboBox::from_id_salt(name)
                        .selected_text(value.to_string())
                        .show_ui(ui, |ui| {
                            for k in range {
                                ui.selectable_value(value, k, k.to_string());
                            }
                        })
                        .response
                        .labelled_by(l.id);
                    ui.end_row();
                }
            });
            let ok = from < to;
            if !ok {
                ui.label(egui::RichText::new("The first link must come before the second.").color(super::BAD));
            }
            if ui.add_enabled(ok, egui::Button::new("Add")).on_hover_text("Add the spring (undoable)").clicked() {
                done = true;
            }
        });
        if done {
            self.actions.push(Action::AddSpring(from, to));
            self.actions.push(Action::SetAddSpring(None));
        } else if !open {
            self.actions.push(Action::SetAddSpring(None));
        } else if self.view.add_spring != Some((from, to)) {
            self.actions.push(Action::SetAddSpring(Some((from, to))));
        }
    }

    /// The help window (its id: the tests look its size up).
    fn help(&mut self, ctx: &egui::Context) {
        let mut open = self.view.show_help;
        // Below the menu bar, never over it.
        egui::Window::new("Keyboard shortcuts")
            .id(egui::Id::unique(HELP_WINDOW))
            .open(&mut open)
            .resizable(false)
            .default_pos([60.0, 60.0])
            .constrain_to(ctx.content_rect().shrink2(egui::vec2(0.0, 28.0)).translate(egui::vec2(0.0, 28.0)))
            // Never taller than the window: it scrolls instead.
            .max_height((ctx.content_rect().height() - 140.0).max(200.0))
            .vscroll(true)
            .show(ctx, |ui| {
                egui::Grid::new("help_grid").num_columns(2).striped(true).show(ui, |ui| {
                    for c in Command::ALL {
                        ui.label(c.label());
                        ui.label(c.shortcut_text(ctx));
                        ui.end_row();
                    }
                });
                ui.separator();
                ui.label(egui::RichText::new("In the editor").strong());
                for line in [
                    "drag a link: rotate it about its proximal joint (pose only)",
                    "drag A/B points, centres of mass, link ends: change the design",
                    "hold Shift while dragging: snap to link axes and round millimetres",
                    "wheel: zoom; drag the background, middle button or Space + drag: pan",
                    "click: select and show in the inspector",
                ] {
                    ui.label(line);
                }
            });
        // Only a window that was shown can be closed: a menu that opens it earlier in this frame
        // (its action not yet applied) must not be cancelled by it.
        if self.view.show_help && !open {
            self.actions.push(Action::CloseWindow(false));
        }
    }

    /// The version, and a legend of the editor's symbols and colours.
    fn about(&mut self, ctx: &egui::Context) {
        use crate::panels::{BAD, CUTS_LIMB, GOOD, OUT_OF_RANGE, SELECT, SPRING};
        let mut open = self.view.show_about;
        egui::Window::new("About Poise").open(&mut open).resizable(false).default_pos([80.0, 60.0]).show(ctx, |ui| {
            ui.label(format!("Poise {} — statically balanced spring mechanisms", env!("CARGO_PKG_VERSION")));
            ui.separator();
            ui.label(egui::RichText::new("The editor's symbols").strong());
            egui::Grid::new("legend").num_columns(2).show(ui, |ui| {
                for (color, what) in [
                    (SPRING, "zig-zag: a zero-free-length spring, k1 … by its number"),
                    (BAD, "red: a link or spring in an unmet design equation"),
                    (CUTS_LIMB, "magenta dots: a physical spring that cuts the limb (the inspector says which, and by how much)"),
                    (OUT_OF_RANGE, "purple dashes: bands that leave their zero-free-length range in the workspace"),
                    (GOOD, "green dashes: bands within their zero-free-length range"),
                    (SELECT, "yellow halo: the selection"),
                ] {
                    let (r, _) = ui.allocate_exact_size(egui::vec2(14.0, 14.0), egui::Sense::hover());
                    ui.painter().rect_filled(r, 2.0, color);
                    ui.label(what);
                    ui.end_row();
                }
                for (sym, what) in [
                    ("CoM", "quartered circle: a centre of mass, with its mass"),
                    ("A1 / B1", "a spring's attachments on its proximal and distal link"),
                    ("- - -", "dashed line: a subdivided spring, drawn with its physical springs"),
                ] {
                    ui.label(sym);
                    ui.label(what);
                    ui.end_row();
                }
            });
        });
        if self.view.show_about && !open {
            self.actions.push(Action::CloseWindow(true));
        }
    }
}

/// The id of the Keyboard shortcuts window.
pub const HELP_WINDOW: &str = "help_window";
