//! Drawing: the window's layout, each panel given its plain data, actions collected.

use super::*;
use crate::tools::Show;

impl Workbench {
    /// Draws the whole workbench window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        crate::fonts::install(ui.ctx());
        let ctx = ui.ctx().clone();
        ctx.set_visuals(if self.prefs.dark_mode { egui::Visuals::dark() } else { egui::Visuals::light() });
        self.poll_solve();
        self.with_tools(|tools, cx| tools.poll(cx));
        // A click anywhere but the canvas takes its keys away.
        if let Some(r) = self.view.editor_rect
            && ctx.input(|i| i.pointer.any_pressed() && i.pointer.interact_pos().is_some_and(|p| !r.contains(p)))
        {
            self.view.canvas_active = false;
        }
        // A dialog over the canvas (a file browser, "save changes?") takes its keys.
        let modal = self.file_state.files.is_some() || self.file_state.pending.is_some();
        let canvas =
            self.view.editor_rect.map(|r| (self.view.canvas_active, r)).filter(|_| self.tab == Tab::Linkage && !modal);
        for cmd in Command::from_input(&ctx, canvas) {
            self.run(cmd);
        }
        self.handle_dropped_files(&ctx);
        self.animate(&ctx);
        self.refresh();

        let mut actions = Vec::new();
        egui::Panel::top("menu").frame(crate::panels::bare_side(ui)).show(ui, |ui| {
            panels::menu::MenuBar { wb: self, actions: &mut actions }.ui(ui);
        });
        egui::Panel::bottom("status").frame(crate::panels::bare_side(ui)).show(ui, |ui| {
            panels::status::StatusBar { wb: self }.ui(ui);
        });
        // The view tabs across the whole window, at the same place in every view.
        egui::Panel::top("tabs").frame(crate::panels::bare_side(ui)).show(ui, |ui| {
            ui.horizontal(|ui| {
                for cmd in Command::VIEWS {
                    let Some(t) = cmd.tab() else { continue };
                    let tip = format!("{} ({})", cmd.tooltip(), cmd.shortcut_text(ui.ctx()));
                    if ui.selectable_label(self.tab == t, cmd.label()).on_hover_text(tip).clicked() {
                        actions.push(Action::Command(cmd));
                    }
                }
            });
        });
        // The Bands view takes the whole window; the linkage's panels belong to the Linkage view.
        let linkage_view = self.tab == Tab::Linkage;
        if self.prefs.show_parameters && linkage_view {
            egui::Panel::left("parameters")
                .frame(crate::panels::bare_side(ui))
                .resizable(true)
                .default_size(270.0)
                .show(ui, |ui| {
                    self.parameters_panel(ui, &mut actions);
                });
        }
        if self.prefs.show_inspector && linkage_view {
            egui::Panel::right("inspector")
                .frame(crate::panels::bare_side(ui))
                .resizable(true)
                .default_size(230.0)
                .show(ui, |ui| {
                    // The pose (sliders, Animate) stays in sight at the foot; the rest scrolls.
                    egui::Panel::bottom("pose_strip").frame(crate::panels::bare_side(ui)).show(ui, |ui| {
                        panels::pose::PosePanel { view: &self.view, actions: &mut actions }.ui(ui);
                    });
                    egui::ScrollArea::vertical().show(ui, |ui| {
                        if self.doc.arm().is_some() {
                            if self.arm_view.patient.open {
                                self.arm_view.patient.refresh(&self.doc);
                            }
                            panels::arm::ArmPanel {
                                doc: &self.doc,
                                live: &self.live,
                                view: &mut self.arm_view,
                                actions: &mut actions,
                            }
                            .ui(ui);
                            ui.separator();
                        }
                        panels::inspector::Inspector {
                            doc: &self.doc,
                            live: &self.live,
                            view: &self.view,
                            sub: self
                                .view
                                .selection
                                .spring()
                                .and_then(|j| self.tools.overlay(&self.doc, &self.view).subdivision(j)),
                            realisations: self
                                .view
                                .selection
                                .spring()
                                .map(|j| self.tools.realisations(&self.doc, j))
                                .unwrap_or_default(),
                            actions: &mut actions,
                        }
                        .ui(ui);
                        let show = Show {
                            doc: &self.doc,
                            live: &self.live,
                            view: &self.view,
                            prefs: &self.prefs,
                            gpu_3d: self.gpu_3d,
                        };
                        self.tools.inspector_sections(ui, &show, &mut actions);
                        self.tools.inspector_ui(ui, &show, &mut actions);
                    });
                });
        }
        if (self.prefs.show_equations || self.prefs.show_energy) && linkage_view {
            egui::Panel::bottom("analysis")
                .frame(crate::panels::bare_side(ui))
                .resizable(true)
                .default_size(260.0)
                .show(ui, |ui| {
                    ui.columns(if self.prefs.show_equations && self.prefs.show_energy { 2 } else { 1 }, |cols| {
                        let mut i = 0;
                        if self.prefs.show_equations {
                            panels::equations::EquationsPanel { live: &self.live }.ui(&mut cols[i]);
                            i += 1;
                        }
                        if self.prefs.show_energy {
                            panels::energy::EnergyPanel { live: &self.live, view: &self.view, actions: &mut actions }
                                .ui(&mut cols[i]);
                        }
                    });
                });
        }
        egui::CentralPanel::default()
            .frame(crate::panels::bare_central(ui))
            .show(ui, |ui| self.tab_ui(ui, &mut actions));
        let show = Show { doc: &self.doc, live: &self.live, view: &self.view, prefs: &self.prefs, gpu_3d: self.gpu_3d };
        self.tools.windows(&ctx, &show, &mut actions);
        panels::dialogs::Dialogs {
            doc: &self.doc,
            pending: self.file_state.pending.as_ref(),
            view: &self.view,
            files: &mut self.file_state.files,
            actions: &mut actions,
        }
        .ui(&ctx);
        for a in actions {
            self.apply(a);
        }
        self.end_frame(&ctx);
    }

    /// A view tab: the Linkage tab's editor, or the tools placed in the tab (beside the editor
    /// where the tab has one).
    pub(super) fn tab_ui(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        if self.tab == Tab::Robustness {
            ui.horizontal(|ui| {
                let cmd = Command::ShowOptimise;
                if ui.button(cmd.label()).on_hover_text(cmd.tooltip()).clicked() {
                    actions.push(Action::Command(cmd));
                }
                ui.label(egui::RichText::new("the workspace is the project's (full turns where it sets none)").small());
            });
        }
        let show = Show { doc: &self.doc, live: &self.live, view: &self.view, prefs: &self.prefs, gpu_3d: self.gpu_3d };
        let tools_drew = self.tools.tab_ui(self.tab, ui, &show, actions);
        match (self.tab.has_editor(), tools_drew) {
            (true, true) => {
                egui::CentralPanel::default()
                    .frame(crate::panels::bare_central(ui))
                    .show(ui, |ui| self.editor_panel(ui, actions));
            }
            (true, false) => self.editor_panel(ui, actions),
            (false, _) => {}
        }
    }

    pub(super) fn parameters_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        panels::parameters::ParametersPanel {
            doc: &self.doc,
            diagnosis: &self.solver.diagnosis,
            free: &self.solver.free,
            progress: self.solve_progress(),
            actions,
        }
        .ui(ui);
    }

    pub(super) fn editor_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let overlay = self.tools.overlay(&self.doc, &self.view);
        panels::editor::EditorPanel {
            locus: overlay.locus,
            doc: &self.doc,
            live: &self.live,
            view: &mut self.view,
            prefs: &self.prefs,
            subdivisions: overlay.subdivisions,
            actions,
        }
        .ui(ui);
    }

    /// Draws one panel filling the whole area (headless rendering of a single panel).
    pub fn panel_ui(&mut self, ui: &mut egui::Ui, panel: PanelKind) {
        crate::fonts::install(ui.ctx());
        if panel == PanelKind::All {
            self.ui(ui);
            return;
        }
        ui.ctx().set_visuals(if self.prefs.dark_mode { egui::Visuals::dark() } else { egui::Visuals::light() });
        self.refresh();
        let mut actions = Vec::new();
        egui::CentralPanel::default().frame(crate::panels::bare_central(ui)).show(ui, |ui| match panel {
            PanelKind::Editor => self.editor_panel(ui, &mut actions),
            PanelKind::Equations => panels::equations::EquationsPanel { live: &self.live }.ui(ui),
            PanelKind::Energy => {
                panels::energy::EnergyPanel { live: &self.live, view: &self.view, actions: &mut actions }.ui(ui)
            }
            PanelKind::Parameters => self.parameters_panel(ui, &mut actions),
            PanelKind::Bands => self.tab_ui_of(Tab::Bands, ui, &mut actions),
            PanelKind::Measurements => self.tab_ui_of(Tab::Measurements, ui, &mut actions),
            PanelKind::Subdivision => self.tab_ui_of(Tab::Subdivision, ui, &mut actions),
            PanelKind::Section | PanelKind::View3d => {
                self.tools.panel_ui(panel, ui, self.gpu_3d);
            }
            PanelKind::All => {}
        });
        for a in actions {
            self.apply(a);
        }
    }

    /// Tab `tab` drawn, whichever tab is shown.
    fn tab_ui_of(&mut self, tab: Tab, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let shown = std::mem::replace(&mut self.tab, tab);
        self.tab_ui(ui, actions);
        self.tab = shown;
    }

    pub(super) fn handle_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).collect());
        if let Some(p) = dropped.into_iter().next() {
            self.guarded(Pending::Open(p));
        }
    }

    pub(super) fn animate(&mut self, ctx: &egui::Context) {
        if !self.view.animation.on {
            self.view.animation.pacer.reset();
            return;
        }
        // The real time since the last frame (slow frames still move at the same pace).
        let dt = ctx.input(|i| i.unstable_dt).clamp(0.0, 0.6) as f64;
        self.view.animation.time_s += dt;
        let t = self.view.animation.time_s;
        let base = self.view.animation.base_deg.clone();
        for (i, a) in self.view.joint_deg.iter_mut().enumerate() {
            let b = base.get(i).copied().unwrap_or(*a);
            // Each joint swings ±60° at its own pace: the whole workspace is visited.
            *a = b + 60.0 * (t * (0.7 + 0.37 * i as f64)).sin();
        }
        // 30 frames a second where the renderer keeps up; fewer where frames are expensive, so
        // that Animate stays under one core (see AnimPacer).
        let cpu = cpu_time::ProcessTime::try_now().ok().map(|t| t.as_duration());
        let delay_s = self.view.animation.pacer.next_delay_s(cpu);
        ctx.request_repaint_after(std::time::Duration::from_secs_f64(delay_s));
    }

    pub(super) fn end_frame(&mut self, ctx: &egui::Context) {
        // A drag (of a handle or of a number) is one undo step: commit once nothing is held.
        let held = ctx.input(|i| i.pointer.any_down()) || ctx.egui_wants_keyboard_input();
        if self.doc.has_preview() && !held {
            self.doc.commit_preview();
        }
        if !held {
            self.doc.end_form_drag();
        }
        if self.busy() {
            ctx.request_repaint_after(std::time::Duration::from_millis(16));
        }
        let title = self.window_title();
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }

    /// Loads `path` or, when `None`, the embedded default; returns the workbench and a load error.
    pub fn open_or_default(path: Option<&Path>, prefs: Preferences) -> (Workbench, Option<String>) {
        match path {
            Some(p) => match Document::load(p).with_context(|| format!("could not open {}", p.display())) {
                Ok(doc) => {
                    let mut wb = Workbench::new(doc, prefs);
                    wb.prefs.add_recent(p);
                    (wb, None)
                }
                Err(e) => {
                    let mut wb = Workbench::with_default_project(prefs);
                    let msg = format!("{e:#}");
                    wb.error(msg.clone());
                    (wb, Some(msg))
                }
            },
            None => (Workbench::with_default_project(prefs), None),
        }
    }
}
