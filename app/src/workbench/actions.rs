//! Commands and actions: what a menu, a key or a panel asks for, applied to the document.

use super::*;
use crate::view::Selection;

impl Workbench {
    pub fn run(&mut self, cmd: Command) {
        match cmd {
            Command::New => self.guarded(Pending::New),
            Command::Open => self.browse(FilePurpose::OPEN_PROJECT),
            Command::Save => match self.doc.path().map(Path::to_path_buf) {
                Some(p) => {
                    let _ = self.save_to(&p);
                }
                None => self.run(Command::SaveAs),
            },
            Command::SaveAs => self.browse(FilePurpose::SAVE_PROJECT),
            // The tools' own commands reach them through the registry, never by name.
            Command::ExportDrawingSvg
            | Command::ExportDrawingDxf
            | Command::ExportCutList
            | Command::ExportReport
            | Command::ShowRelations
            | Command::ShowOptimise
            | Command::ShowCohort => match self.tools.command(cmd) {
                Some(a) => self.apply(Action::Tool(a)),
                None => self.error(format!("No tool takes the command {}", cmd.label())),
            },
            Command::Quit => self.guarded(Pending::Close),
            Command::Undo => {
                let label = self.doc.undo_stack().next_undo().map(Edit::label);
                if self.doc.undo() {
                    self.info(format!("Undid {}", label.unwrap_or_default()));
                }
            }
            Command::Redo => {
                let label = self.doc.undo_stack().next_redo().map(Edit::label);
                if self.doc.redo() {
                    self.info(format!("Redid {}", label.unwrap_or_default()));
                }
            }
            Command::Solve => self.start_solve(),
            Command::AddLink => match self.doc.design().add_link() {
                Ok(mut d) => {
                    let n = d.linkage().links();
                    for (p, v) in [(Param::L(n), 0.25), (Param::M(n), 0.5), (Param::Sx(n), 0.12)] {
                        let _ = d.set(p, v);
                    }
                    self.doc.restructure(&format!("add link {n}"), d, None);
                    self.view.canvas.fit_pending = true;
                }
                Err(e) => self.error(format!("Cannot add a link: {e}")),
            },
            Command::RemoveLastLink => match self.doc.design().remove_last_link() {
                Ok(d) => {
                    let n = self.doc.design().linkage().links();
                    self.doc.restructure(&format!("remove link {n}"), d, None);
                }
                Err(e) => self.error(format!("Cannot remove the last link: {e}")),
            },
            Command::AddSpring => {
                let n = self.doc.design().linkage().links();
                self.view.add_spring = Some((1, n));
            }
            Command::RemoveSelectedSpring => match self.view.selection.spring() {
                Some(j) => self.apply(Action::RemoveSpring(j)),
                None => self.info("Select a spring first (click it or one of its attachment points)"),
            },
            Command::GrowFromSpring => match self.view.selection.spring() {
                Some(j) => self.grow_from_spring(j),
                None => self.info("Select a spring first (from the world to the last link's distal joint)"),
            },
            Command::ToggleKeepBalanced => {
                self.view.keep_balanced = !self.view.keep_balanced;
                self.info(if self.view.keep_balanced {
                    "Keep balanced: dragging a point re-solves its followers (see the inspector)"
                } else {
                    "Keep balanced off: dragging a point changes only the point (hold Alt to keep balance)"
                });
            }
            Command::FitView => {
                // While animating the view holds the sweep: F looks closer, at the pose, and a
                // second F fits the sweep again.
                let c = &mut self.view.canvas;
                c.fit_pose = self.view.animation.on && !c.fit_pose;
                c.fit_pending = true;
            }
            Command::ToggleAnimate => {
                self.view.animation.on = !self.view.animation.on;
                if self.view.animation.on {
                    self.view.animation.base_deg = self.view.joint_deg.clone();
                    self.view.animation.time_s = 0.0;
                } else if !self.view.animation.base_deg.is_empty() {
                    self.view.joint_deg = std::mem::take(&mut self.view.animation.base_deg);
                }
                // The view fits the sweep's reach while animating, and the linkage after.
                self.view.canvas.fit_pending = true;
                self.view.canvas.fit_pose = false;
            }
            Command::ToggleTheme => self.prefs.dark_mode = !self.prefs.dark_mode,
            Command::ShowHelp => self.view.show_help = !self.view.show_help,
            Command::ShowAbout => self.view.show_about = !self.view.show_about,
            Command::ViewLinkage
            | Command::ViewBands
            | Command::ViewMeasurements
            | Command::ViewSubdivision
            | Command::ViewRobustness
            | Command::ViewSteel => {
                if let Some(t) = cmd.tab() {
                    self.tab = t;
                }
            }
        }
        self.refresh();
    }

    pub fn apply(&mut self, action: impl Into<Action>) {
        match action.into() {
            Action::Command(c) => self.run(c),
            Action::SetParam(p, v) => self.doc.set_param(p, v),
            Action::Preview(p, v) => self.doc.preview(p, v),
            Action::SetUnknown(p, u) => {
                if self.doc.is_unknown(p) != u {
                    self.doc.apply(Edit::SetUnknown { param: p, unknown: u });
                    // The last solve's diagnosis was about other unknowns.
                    self.solver.diagnosis.clear();
                    self.solver.free.clear();
                }
            }
            Action::Select(s) => self.view.selection = s,
            Action::SetJoint(i, deg) => {
                if let Some(a) = self.view.joint_deg.get_mut(i.wrapping_sub(1)) {
                    *a = deg;
                }
            }
            Action::SetSweepJoint(j) => self.view.sweep_joint = j,
            Action::AddSpring(from, to) => match self.doc.design().add_spring(from, to) {
                Ok(mut d) => {
                    let j = d.linkage().springs().len();
                    // A visible default: 0.1 m off the proximal link, on the distal link's axis.
                    let _ = d.set(Param::Ay(j), 0.1);
                    let _ = d.set(Param::Bx(j), 0.1);
                    let _ = d.set(Param::K(j), 100.0);
                    self.doc.restructure(&format!("add spring {j} ({from}-{to})"), d, None);
                    self.view.selection = Selection::Spring(j);
                }
                Err(e) => self.error(format!("Cannot add the spring: {e}")),
            },
            Action::RemoveSpring(j) => match self.doc.design().remove_spring(j) {
                Ok(d) => {
                    // Banded and subdivided springs after j move down with their springs.
                    self.doc.restructure(&format!("remove spring {j}"), d, Some(j));
                    self.view.selection = Selection::None;
                }
                Err(e) => self.error(format!("Cannot remove spring {j}: {e}")),
            },
            Action::OpenPath(p) => self.guarded(Pending::Open(p)),
            Action::SaveTo(p) => {
                let _ = self.save_to(&p);
            }
            Action::SetArm(p, v) => self.set_arm_param(p, v),
            Action::SolveArm(unknowns) => self.solve_arm(&unknowns),
            Action::FitPatient(p) => self.fit_patient(&p.0, p.1),
            Action::ExportPanelPng(panel, p) => {
                let _ = self.export_panel_png(&p, panel);
            }
            Action::Tool(a) => self.with_tools(|tools, cx| tools.apply(a, cx)),
            Action::DragBalanced(point, target_m) => match self.tools.drag_balanced(point, target_m) {
                Some(a) => self.with_tools(|tools, cx| tools.apply(a, cx)),
                None => self.error("No tool keeps balance while dragging"),
            },
            Action::Browse(purpose) => self.browse(purpose),
            Action::FileChosen(purpose, p) => self.file_chosen(purpose, p),
            Action::FileCancelled => self.file_state.files = None,
            Action::AnswerUnsaved(answer) => self.answer_unsaved(answer),
            Action::SetAddSpring(state) => self.view.add_spring = state,
            Action::ShowPanel(which, on) => {
                let p = &mut self.prefs;
                *match which {
                    PanelToggle::Parameters => &mut p.show_parameters,
                    PanelToggle::Inspector => &mut p.show_inspector,
                    PanelToggle::Equations => &mut p.show_equations,
                    PanelToggle::Energy => &mut p.show_energy,
                    PanelToggle::Grid => &mut p.show_grid,
                } = on;
            }
            Action::CloseWindow(about) => {
                if about {
                    self.view.show_about = false;
                } else {
                    self.view.show_help = false;
                }
            }
        }
        self.refresh();
    }

    /// The building block on spring `j`: a new link like the last one (centre of mass at half
    /// its length) and two springs; one undo step. A spring that does not qualify changes nothing.
    pub(super) fn grow_from_spring(&mut self, j: usize) {
        let d = self.doc.design();
        let n = d.linkage().links();
        let link = poise_core::linkage::grow::NewLink {
            length_m: d.get(Param::L(n)),
            mass_kg: d.get(Param::M(n)),
            com_m: [d.get(Param::L(n)) / 2.0, 0.0],
        };
        match poise_core::linkage::grow::grow(d, j, link, 0.5) {
            Ok(grown) => {
                self.doc.restructure(&format!("grow from spring {j}"), grown, None);
                self.view.canvas.fit_pending = true;
                use poise_core::units::Unit;
                // Say what it chose for the new link (a copy of the last one's length and mass).
                self.info(format!(
                    "Grew link {u} from spring {j}, balanced by construction; link {u} copies link {n}: \
                     L{u} = {}, m{u} = {}, its centre of mass at {} (change them in Parameters)",
                    Unit::Length.show(link.length_m),
                    Unit::Mass.show(link.mass_kg),
                    poise_core::units::point_mm(link.com_m[0], link.com_m[1]),
                    u = n + 1
                ));
            }
            // The core's message starts "grow: " already.
            Err(e) => self.error(format!("Cannot {e}")),
        }
    }
}
