//! Drawing: the window's layout, each panel given its plain data, actions collected.

use super::*;

impl Workbench {
    /// Draws the whole workbench window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        crate::fonts::install(ui.ctx());
        let ctx = ui.ctx().clone();
        ctx.set_visuals(if self.prefs.dark_mode { egui::Visuals::dark() } else { egui::Visuals::light() });
        self.poll_solve();
        self.poll_band_job();
        self.poll_rig_job();
        self.poll_relations();
        self.update_locus();
        self.poll_robust();
        self.poll_identify();
        self.poll_export();
        // A click anywhere but the canvas takes its keys away.
        if let Some(r) = self.view.editor_rect
            && ctx.input(|i| i.pointer.any_pressed() && i.pointer.interact_pos().is_some_and(|p| !r.contains(p)))
        {
            self.view.canvas_active = false;
        }
        let canvas = self.view.editor_rect.map(|r| (self.view.canvas_active, r)).filter(|_| self.tab == Tab::Linkage);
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
                            sub: self.view.selection.spring().and_then(|j| self.sub_live.scene(j)),
                            actions: &mut actions,
                        }
                        .ui(ui);
                        if let Some(point) = self.selected_point() {
                            ui.separator();
                            panels::locus::LocusSection {
                                point,
                                candidates: self.follower_candidates(point),
                                followers: &self.view.followers,
                                keep_balanced: self.view.keep_balanced,
                                view: &self.locus,
                                actions: &mut actions,
                            }
                            .ui(ui);
                        }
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
        egui::CentralPanel::default().frame(crate::panels::bare_central(ui)).show(ui, |ui| match self.tab {
            Tab::Linkage => self.editor_panel(ui, &mut actions),
            Tab::Bands => self.bands_panel(ui, &mut actions),
            Tab::Measurements => self.measurements_panel(ui, &mut actions),
            Tab::Subdivision => self.subdivision_tab(ui, &mut actions),
            Tab::Robustness => self.robustness_tab(ui, &mut actions),
        });
        if self.optimise.open {
            let candidates = self.optimise_candidates();
            let current = candidates.iter().map(|p| self.doc.design().get(*p)).collect();
            let followers = self.doc.unknowns().iter().map(|p| p.to_string()).collect();
            let busy = self.optimise.run.progress();
            // Objectives and constraints the project cannot have, with the reason, before a search.
            let offers = poise_core::robust::optimise::Offers::of(self.doc.project());
            let unavailable = poise_core::robust::optimise::Objective::ALL.map(|o| o.unavailable(offers));
            let stretch_unavailable = (!offers.banded_springs).then(|| "needs banded springs".to_string());
            let clearance_unavailable =
                (!offers.limb_clearance).then(|| "needs subdivided springs and limbs".to_string());
            // An error of a search for an earlier design, or another form, no longer applies.
            if matches!(self.optimise.run.result(), Some(Err(_))) && self.optimise.run.is_stale(self.doc.revision()) {
                self.optimise.run.take_result();
            }
            let stale = self.optimise.run.is_stale(self.doc.revision());
            panels::optimise::OptimiseWindow {
                view: &mut self.optimise,
                candidates,
                current,
                followers,
                busy,
                unavailable,
                stretch_unavailable,
                clearance_unavailable,
                stale,
                actions: &mut actions,
            }
            .show(&ctx);
        }
        if self.relations.open {
            let unknowns: Vec<String> = self.doc.unknowns().iter().map(|p| p.to_string()).collect();
            let busy = self.relations_busy();
            // For an earlier design when the unknowns or the linkage's parameters changed since.
            let names: Vec<String> = self.doc.design().linkage().params().iter().map(|p| p.to_string()).collect();
            let stale = match &self.relations.result {
                Some((for_unknowns, Ok(r))) => {
                    *for_unknowns != unknowns || r.relations.first().is_some_and(|x| x.variables != names)
                }
                Some((for_unknowns, Err(_))) => *for_unknowns != unknowns,
                None => false,
            };
            panels::relations::RelationsWindow { view: &self.relations, unknowns, busy, stale, actions: &mut actions }
                .show(&ctx);
        }
        panels::dialogs::Dialogs {
            doc: &self.doc,
            pending: self.pending.as_ref(),
            view: &self.view,
            files: &mut self.files,
            actions: &mut actions,
        }
        .ui(&ctx);
        for a in actions {
            self.apply(a);
        }
        self.end_frame(&ctx);
    }

    /// The Robustness tab: the tolerance analysis beside the payload range.
    pub(super) fn robustness_tab(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.horizontal(|ui| {
            let cmd = Command::ShowOptimise;
            if ui.button(cmd.label()).on_hover_text(cmd.tooltip()).clicked() {
                actions.push(Action::Command(cmd));
            }
            ui.label(egui::RichText::new("the workspace is the project's (full turns where it sets none)").small());
        });
        let candidates: Vec<Param> =
            self.doc.design().linkage().params().into_iter().filter(|p| *p != Param::G).collect();
        let busy = self.tolerance.run.progress();
        let default_adjust = self.payload_default_adjust();
        let payload_busy = self.payload.run.progress();
        let rev = self.doc.revision();
        let (tol_stale, pay_stale) = (self.tolerance.run.is_stale(rev), self.payload.run.is_stale(rev));
        ui.columns(2, |cols| {
            egui::ScrollArea::vertical().id_salt("tolerance_scroll").show(&mut cols[0], |ui| {
                panels::tolerance::TolerancePanel {
                    view: &mut self.tolerance,
                    candidates,
                    busy,
                    stale: tol_stale,
                    actions,
                }
                .ui(ui);
            });
            egui::ScrollArea::vertical().id_salt("payload_scroll").show(&mut cols[1], |ui| {
                panels::payload::PayloadPanel {
                    view: &mut self.payload,
                    default_adjust,
                    busy: payload_busy,
                    stale: pay_stale,
                    actions,
                }
                .ui(ui);
            });
        });
    }

    pub(super) fn parameters_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        panels::parameters::ParametersPanel {
            doc: &self.doc,
            diagnosis: &self.diagnosis,
            free: &self.solve_free,
            progress: self.solve_progress(),
            actions,
        }
        .ui(ui);
    }

    pub(super) fn measurements_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let busy = self.rig_busy();
        let is_arm = self.doc.arm().is_some();
        let identify_busy = self.identify_busy();
        let identify_stale = self.identify.run.is_stale(self.doc.revision());
        let banded = self.banded_springs();
        panels::measurements::MeasurementsPanel {
            view: &mut self.measure,
            is_arm,
            busy,
            identify: &mut self.identify,
            identify_busy,
            identify_stale,
            banded,
            actions,
        }
        .ui(ui);
    }

    /// The Subdivision tab: the panel on the left; the editor with the scheme drawn, the
    /// cross-section and the 3D view on the right.
    pub(super) fn subdivision_tab(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        egui::Panel::left("subdivision_panel")
            .frame(crate::panels::bare_side(ui))
            .resizable(true)
            .default_size(440.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.subdivision_panel(ui, actions));
            });
        let h = ui.available_height();
        egui::Panel::bottom("subdivision_views")
            .frame(crate::panels::bare_side(ui))
            .resizable(true)
            .default_size(0.45 * h)
            .show(ui, |ui| {
                ui.columns(2, |cols| {
                    self.section_panel(&mut cols[0]);
                    self.view3d_panel(&mut cols[1]);
                });
            });
        egui::CentralPanel::default()
            .frame(crate::panels::bare_central(ui))
            .show(ui, |ui| self.editor_panel(ui, actions));
    }

    pub(super) fn subdivision_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let selected_link = match self.view.selection {
            crate::view::Selection::Link(u) | crate::view::Selection::Com(u) => Some(u),
            _ => None,
        };
        panels::subdivision::SubdivisionPanel {
            doc: &self.doc,
            selected_link,
            live: &self.sub_live,
            view: &mut self.sub_view,
            actions,
        }
        .ui(ui);
    }

    pub(super) fn section_panel(&mut self, ui: &mut egui::Ui) {
        let section = self.sub_live.scene(self.sub_view.spring).map(|s| s.section(self.sub_view.section_fraction));
        panels::section::SectionPanel { section: section.as_ref(), fraction: &mut self.sub_view.section_fraction }
            .ui(ui);
    }

    pub(super) fn view3d_panel(&mut self, ui: &mut egui::Ui) {
        let scene = self.sub_live.scene(self.sub_view.spring);
        panels::view3d::View3dPanel { scene, camera: &mut self.sub_view.camera, gpu: self.gpu_3d }.ui(ui);
    }

    pub(super) fn bands_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let busy = self.band_busy();
        self.bands.refresh_plots(&self.doc);
        panels::bands::BandsPanel { doc: &self.doc, live: &self.live, view: &mut self.bands, busy, actions }.ui(ui);
    }

    pub(super) fn editor_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let point = self.view.selection.point();
        let locus = point.and_then(|p| Some((self.locus.shown_for(p)?, p.link(self.doc.design().linkage())?)));
        panels::editor::EditorPanel {
            locus,
            doc: &self.doc,
            live: &self.live,
            view: &mut self.view,
            prefs: &self.prefs,
            subdivisions: &self.sub_live.scenes,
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
            PanelKind::Bands => self.bands_panel(ui, &mut actions),
            PanelKind::Measurements => self.measurements_panel(ui, &mut actions),
            PanelKind::Subdivision => self.subdivision_tab(ui, &mut actions),
            PanelKind::Section => self.section_panel(ui),
            PanelKind::View3d => self.view3d_panel(ui),
            PanelKind::All => {}
        });
        for a in actions {
            self.apply(a);
        }
    }

    pub(super) fn handle_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).collect());
        if let Some(p) = dropped.into_iter().next() {
            self.guarded(Pending::Open(p));
        }
    }

    pub(super) fn animate(&mut self, ctx: &egui::Context) {
        if !self.view.animate {
            self.view.anim_pacer.reset();
            return;
        }
        // The real time since the last frame (slow frames still move at the same pace).
        let dt = ctx.input(|i| i.unstable_dt).clamp(0.0, 0.6) as f64;
        self.view.anim_time_s += dt;
        let t = self.view.anim_time_s;
        let base = self.view.anim_base_deg.clone();
        for (i, a) in self.view.joint_deg.iter_mut().enumerate() {
            let b = base.get(i).copied().unwrap_or(*a);
            // Each joint swings ±60° at its own pace: the whole workspace is visited.
            *a = b + 60.0 * (t * (0.7 + 0.37 * i as f64)).sin();
        }
        // 30 frames a second where the renderer keeps up; fewer where frames are expensive, so
        // that Animate stays under one core (see AnimPacer).
        let cpu = cpu_time::ProcessTime::try_now().ok().map(|t| t.as_duration());
        let delay_s = self.view.anim_pacer.next_delay_s(cpu);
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
        let busy = self.solve.is_running()
            || self.band_work.is_running()
            || self.rig_import.is_running()
            || self.locus.run.is_running()
            || self.relations.run.is_running()
            || self.robust_busy()
            || self.identify.run.is_running()
            || self.export.is_running();
        if busy || self.sub_live.progress().is_some() {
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
