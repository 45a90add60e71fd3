//! The menu bar: every entry is a [`Command`], with its shortcut and tooltip.

use crate::action::{Action, PanelToggle};
use crate::commands::Command;
use crate::workbench::Workbench;

/// Reads the workbench; every change is an action.
#[derive(Debug)]
pub struct MenuBar<'a> {
    pub wb: &'a Workbench,
    pub actions: &'a mut Vec<Action>,
}

impl MenuBar<'_> {
    fn item(&mut self, ui: &mut egui::Ui, cmd: Command, enabled: bool) {
        if cmd.menu_button(ui, enabled) {
            self.actions.push(Action::Command(cmd));
        }
    }

    pub fn ui(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                self.item(ui, Command::New, true);
                self.item(ui, Command::Open, true);
                ui.menu_button("Open recent", |ui| {
                    if self.wb.prefs.recent_files.is_empty() {
                        ui.label("No recent files");
                    }
                    for p in self.wb.prefs.recent_files.clone() {
                        if ui.button(p.display().to_string()).on_hover_text("Open this project").clicked() {
                            self.actions.push(Action::OpenPath(p));
                        }
                    }
                });
                ui.separator();
                self.item(ui, Command::Save, true);
                self.item(ui, Command::SaveAs, true);
                ui.separator();
                ui.menu_button("Export", |ui| {
                    for cmd in [
                        Command::ExportDrawingSvg,
                        Command::ExportDrawingDxf,
                        Command::ExportCutList,
                        Command::ExportReport,
                    ] {
                        // Greyed while a file dialog is open (one at a time) or an export runs.
                        self.item(ui, cmd, self.wb.file_state.files.is_none() && self.wb.tools.can_run(cmd));
                    }
                });
                ui.separator();
                self.item(ui, Command::Quit, true);
            });
            ui.menu_button("Edit", |ui| {
                let (can_undo, can_redo) = (self.wb.doc.undo_stack().can_undo(), self.wb.doc.undo_stack().can_redo());
                self.item(ui, Command::Undo, can_undo);
                self.item(ui, Command::Redo, can_redo);
                ui.separator();
                self.item(ui, Command::AddLink, true);
                self.item(ui, Command::RemoveLastLink, self.wb.doc.design().linkage().links() > 2);
                self.item(ui, Command::AddSpring, true);
                self.item(ui, Command::RemoveSelectedSpring, self.wb.view.selection.spring().is_some());
            });
            ui.menu_button("View", |ui| {
                for cmd in Command::VIEWS {
                    self.item(ui, cmd, true);
                }
                ui.separator();
                self.item(ui, Command::FitView, true);
                self.item(ui, Command::ToggleAnimate, true);
                self.item(ui, Command::ToggleTheme, true);
                ui.separator();
                let p = &self.wb.prefs;
                for (which, on, label, tip) in [
                    (PanelToggle::Parameters, p.show_parameters, "Parameters panel", "Show the parameters panel"),
                    (PanelToggle::Inspector, p.show_inspector, "Inspector and pose", "Show the inspector panel"),
                    (PanelToggle::Equations, p.show_equations, "Design equations", "Show the equations panel"),
                    (PanelToggle::Energy, p.show_energy, "Energy plot", "Show the energy plot"),
                    (PanelToggle::Grid, p.show_grid, "Grid", "Show the grid in the editor"),
                ] {
                    let mut v = on;
                    if ui.checkbox(&mut v, label).on_hover_text(tip).changed() {
                        self.actions.push(Action::ShowPanel(which, v));
                    }
                }
            });
            ui.menu_button("Design", |ui| {
                // The design tools: solve, the exact relations, the locus (keep balanced), the
                // building block, the optimiser.
                self.item(ui, Command::Solve, !self.wb.is_solving());
                self.item(ui, Command::ShowRelations, true);
                let mut keep = self.wb.view.keep_balanced;
                let cmd = Command::ToggleKeepBalanced;
                let tip = format!("{} ({})", cmd.tooltip(), cmd.shortcut_text(ui.ctx()));
                if ui.checkbox(&mut keep, cmd.label()).on_hover_text(tip).changed() {
                    self.actions.push(Action::Command(cmd));
                }
                self.item(ui, Command::GrowFromSpring, self.wb.view.selection.spring().is_some());
                ui.separator();
                self.item(ui, Command::ShowOptimise, true);
                self.item(ui, Command::ShowCohort, self.wb.doc.arm().is_some());
            });
            ui.menu_button("Help", |ui| {
                self.item(ui, Command::ShowHelp, true);
                self.item(ui, Command::ShowAbout, true);
            });
        });
    }
}
