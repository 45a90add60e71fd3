//! Commands and actions: what a menu, a key or a panel asks for, applied to the document.

use super::*;
use crate::view::Selection;

impl Workbench {
    pub fn run(&mut self, cmd: Command) {
        match cmd {
            Command::New => self.guarded(Pending::New),
            Command::Open => self.browse(FilePurpose::OpenProject),
            Command::Save => match self.doc.path().map(Path::to_path_buf) {
                Some(p) => {
                    let _ = self.save_to(&p);
                }
                None => self.run(Command::SaveAs),
            },
            Command::SaveAs => self.browse(FilePurpose::SaveProject),
            Command::ExportDrawingSvg => self.browse(FilePurpose::ExportDrawingSvg),
            Command::ExportDrawingDxf => self.browse(FilePurpose::ExportDrawingDxf),
            Command::ExportCutList => self.browse(FilePurpose::ExportCutList),
            Command::ExportReport => self.browse(FilePurpose::ExportReport),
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
            Command::ShowRelations => self.relations.open = !self.relations.open,
            Command::ToggleKeepBalanced => {
                self.view.keep_balanced = !self.view.keep_balanced;
                self.info(if self.view.keep_balanced {
                    "Keep balanced: dragging a point re-solves its followers (see the inspector)"
                } else {
                    "Keep balanced off: dragging a point changes only the point (hold Alt to keep balance)"
                });
            }
            Command::FitView => self.view.canvas.fit_pending = true,
            Command::ToggleAnimate => {
                self.view.animate = !self.view.animate;
                if self.view.animate {
                    self.view.anim_base_deg = self.view.joint_deg.clone();
                    self.view.anim_time_s = 0.0;
                } else if !self.view.anim_base_deg.is_empty() {
                    self.view.joint_deg = std::mem::take(&mut self.view.anim_base_deg);
                }
                // The view fits the sweep's reach while animating, and the linkage after.
                self.view.canvas.fit_pending = true;
            }
            Command::ToggleTheme => self.prefs.dark_mode = !self.prefs.dark_mode,
            Command::ShowHelp => self.view.show_help = !self.view.show_help,
            Command::ShowAbout => self.view.show_about = !self.view.show_about,
            Command::ShowOptimise => self.open_optimise(),
            Command::ViewLinkage
            | Command::ViewBands
            | Command::ViewMeasurements
            | Command::ViewSubdivision
            | Command::ViewRobustness => {
                if let Some(t) = cmd.tab() {
                    self.tab = t;
                }
            }
        }
        self.refresh();
    }

    pub fn apply(&mut self, action: Action) {
        match action {
            Action::Command(c) => self.run(c),
            Action::SetParam(p, v) => self.doc.set_param(p, v),
            Action::Preview(p, v) => self.doc.preview(p, v),
            Action::SetUnknown(p, u) => {
                if self.doc.is_unknown(p) != u {
                    self.doc.apply(Edit::SetUnknown { param: p, unknown: u });
                    // The last solve's diagnosis was about other unknowns.
                    self.diagnosis.clear();
                    self.solve_free.clear();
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
            Action::BandsImport(p) => self.bands_import(&p),
            Action::BandsFit => self.bands_fit(),
            Action::BandsAssign(sb) => {
                let mut bands: Vec<_> =
                    self.doc.spring_bands().iter().filter(|b| b.spring != sb.spring).cloned().collect();
                let label = format!("make spring {} of {} × {}", sb.spring, sb.bands, sb.material);
                bands.push(sb);
                bands.sort_by_key(|b| b.spring);
                self.doc.set_bands(&label, self.doc.materials().to_vec(), bands);
            }
            Action::BandsRemoveMaterial(i) => {
                let mut mats = self.doc.materials().to_vec();
                let used = mats.get(i).and_then(|m| {
                    self.doc.subdivisions().iter().find(|s| s.material.as_deref() == Some(&m.name)).map(|s| s.spring)
                });
                if let Some(j) = used {
                    self.error(format!(
                        "Cannot remove material {}: the subdivision of spring {j} is made of it",
                        mats[i].name
                    ));
                } else if i < mats.len() {
                    let name = mats.remove(i).name;
                    let bands = self.doc.spring_bands().iter().filter(|b| b.material != name).cloned().collect();
                    self.doc.set_bands(&format!("remove material {name}"), mats, bands);
                }
            }
            Action::BandsRemoveAssignment(i) => {
                let mut bands = self.doc.spring_bands().to_vec();
                if i < bands.len() {
                    let b = bands.remove(i);
                    self.doc.set_bands(
                        &format!("make spring {} ideal", b.spring),
                        self.doc.materials().to_vec(),
                        bands,
                    );
                }
            }
            Action::BandsExportCsv => self.browse(FilePurpose::ExportBandsCsv),
            Action::BandsExportPng => self.browse(FilePurpose::ExportBandsPng),
            Action::SetArm(p, v) => self.set_arm_param(p, v),
            Action::SolveArm(unknowns) => self.solve_arm(&unknowns),
            Action::MeasureImport(p) if p.as_os_str().is_empty() => {
                self.error("Type the path of the rig table to import")
            }
            Action::MeasureImport(p) => self.measure_import(p),
            Action::MeasureRecompute => self.recompute_measurements(),
            Action::MeasureExportCsv => self.browse(FilePurpose::ExportMeasureCsv),
            Action::MeasureExportPng => self.browse(FilePurpose::ExportMeasurePng),
            Action::Browse(purpose) => self.browse(purpose),
            Action::FileChosen(purpose, p) => self.file_chosen(purpose, p),
            Action::FileCancelled => self.files = None,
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
            Action::ShowRelations(open) => self.relations.open = open,
            Action::ComputeRelations => self.start_relations(),
            Action::ToggleFollower(p) => self.toggle_follower(p),
            Action::DragBalanced(point, target) => self.drag_balanced(point, target),
            Action::PickRelation(i) => self.relations.picked = i,
            Action::ShowOptimise(open) => self.optimise.open = open,
            Action::OptimiseRun => self.start_optimise(),
            Action::OptimiseCancel => self.optimise.run.cancel(),
            Action::OptimiseApply => self.apply_optimised(),
            Action::ToleranceRun => self.start_tolerance(),
            Action::ToleranceCancel => self.tolerance.run.cancel(),
            Action::PayloadRun => self.start_payload(),
            Action::IdentifyRun => self.start_identify(),
            Action::IdentifyCancel => self.identify.run.cancel(),
            Action::IdentifyApply => self.apply_identified(),
            Action::PayloadCancel => self.payload.run.cancel(),
            Action::CloseWindow(about) => {
                if about {
                    self.view.show_about = false;
                } else {
                    self.view.show_help = false;
                }
            }
            Action::SetSubdivision(label, state) => self.set_subdivision(&label, *state),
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

    /// Starts eliminating the document's unknowns on a worker thread.
    pub fn start_relations(&mut self) {
        if self.relations.run.is_running() {
            return;
        }
        let unknowns = self.doc.unknowns().to_vec();
        if unknowns.is_empty() {
            self.error("No unknowns: tick the parameters to eliminate in the Parameters panel");
            return;
        }
        let design = self.doc.design().clone();
        self.relations.run.start("eliminating the unknowns", self.doc.revision(), 0, move |_| {
            let eqs = poise_core::DesignEquations::derive(design.linkage());
            // An elimination that is not 0/0 at the design's values, where one is open.
            poise_core::linkage::relations::relations_at(&eqs, &unknowns, &[], Some(design.values()))
                .map_err(|e| e.to_string())
        });
    }

    /// Takes a finished elimination (it depends on the linkage and the unknowns only).
    pub fn poll_relations(&mut self) {
        if self.relations.run.poll() {
            self.relations_answered();
        }
    }

    fn relations_answered(&mut self) {
        let Some(r) = self.relations.run.take_result() else { return };
        let names: Vec<String> = self.doc.unknowns().iter().map(|p| p.to_string()).collect();
        self.relations.result = Some((names, r));
        self.relations.picked = None;
        self.relations.values_revision = 0;
        self.refresh_relation_values();
    }

    /// Waits for the elimination (tests).
    pub fn relations_wait(&mut self) {
        if self.relations.run.wait() {
            self.relations_answered();
        }
    }

    pub fn relations_busy(&self) -> Option<f64> {
        self.relations.run.progress().map(|p| p.2)
    }

    /// Each relation's value at the current design, once per document revision. The symbols are
    /// looked up by name, so a relation whose symbols the design no longer has (a spring or link
    /// removed since) has no value rather than another parameter's.
    pub(super) fn refresh_relation_values(&mut self) {
        if self.relations.values_revision == self.doc.revision() {
            return;
        }
        self.relations.values_revision = self.doc.revision();
        let d = self.doc.design();
        let value_of = |n: &str| d.linkage().parse_param(n).ok().map(|p| d.get(p));
        let named = |n: &str| value_of(n).unwrap_or(f64::NAN);
        let rels = match &self.relations.result {
            Some((_, Ok(r))) => r.relations.as_slice(),
            _ => &[],
        };
        self.relations.values = rels.iter().map(|rel| rel.value_by_name(value_of).map_err(|e| e.to_string())).collect();
        self.relations.current = rels.iter().map(|rel| named(&rel.unknown)).collect();
        self.relations.inputs =
            rels.iter().map(|rel| rel.depends_on.iter().map(|n| (n.clone(), named(n))).collect()).collect();
    }
}
