//! Subdivision panel: which spring, its tree as an outline (split a physical spring, change a
//! scheme's ratio, offset, plane, ring; merge a node back), its band material, the limb as
//! capsules, the joint workspace, and the workspace check (equivalence, clearance, bands).
//! Lengths in millimetres and angles in degrees here; the core gets metres and radians.

use egui::{DragValue, RichText};
use poise_core::subdivision::scheme::{Node, Plan, Scheme};
use poise_core::subdivision::spec::{Limb, SubdivisionReport, SubdivisionSpec, body_label};
use poise_core::units::Unit;

use super::live::SubdivisionLive;
use super::{SubView, SubdivisionAction, SubdivisionTool};
use crate::action::Action;
use crate::document::Document;
use crate::panels::{BAD, GOOD};
use crate::tools::Show;
use crate::undo::SubdivisionState;

/// A scheme with the defaults an engineer starts from (mm-sized links around a 50 mm offset).
pub fn default_scheme(name: &str) -> Scheme {
    Scheme::from_name(name, 0.5, 0.05, 6, 0.03).unwrap_or(Scheme::Serial { ratio: 0.5 })
}

pub const SCHEMES: [(&str, &str); 6] = [
    ("v", "V-shape: two springs to a rigid link on the moving body"),
    ("parallel", "Parallel: two springs between two rigid links (exact while they stay parallel)"),
    ("serial", "Serial: two springs in series through a floating knot"),
    ("x", "X-shape: two V-shapes in series (frees space near both ends)"),
    ("parallel-v", "Parallel V-shapes: four springs in two perpendicular planes"),
    ("hollow", "Hollow ring: N springs on a cone around the working line"),
];

impl SubdivisionTool {
    /// The panel, given what it shows.
    pub(super) fn panel(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        let selected_link = match show.view.selection {
            crate::view::Selection::Link(u) | crate::view::Selection::Com(u) => Some(u),
            _ => None,
        };
        SubdivisionPanel { doc: show.doc, selected_link, live: &self.live, view: &mut self.view, actions }.ui(ui);
    }
}

#[derive(Debug)]
pub struct SubdivisionPanel<'a> {
    pub doc: &'a Document,
    /// The link selected in the editor, where a new limb segment goes.
    pub selected_link: Option<usize>,
    pub live: &'a SubdivisionLive,
    pub view: &'a mut SubView,
    pub actions: &'a mut Vec<Action>,
}

impl SubdivisionPanel<'_> {
    fn push(&mut self, label: impl Into<String>, state: SubdivisionState) {
        self.actions.push(SubdivisionAction::Set(label.into(), Box::new(state)).into());
    }

    /// The state with spring `j`'s subdivision changed by `f` (created when missing).
    fn with_spec(&self, j: usize, f: impl FnOnce(&mut SubdivisionSpec)) -> SubdivisionState {
        let mut s = self.doc.subdivision_state();
        if !s.subdivisions.iter().any(|x| x.spring == j) {
            s.subdivisions.push(SubdivisionSpec {
                spring: j,
                name: String::new(),
                plan: None,
                material: None,
                steel: None,
                mount_offset_m: 0.0,
            });
            s.subdivisions.sort_by_key(|x| x.spring);
        }
        if let Some(spec) = s.subdivisions.iter_mut().find(|x| x.spring == j) {
            f(spec);
        }
        s
    }

    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let springs = self.doc.design().linkage().springs().len();
        ui.heading("Subdivision");
        if springs == 0 {
            ui.label("The design has no springs to subdivide.");
            return;
        }
        self.view.spring = self.view.spring.clamp(1, springs);
        let j = self.view.spring;
        let l = ui.label("spring");
        egui::ComboBox::from_id_salt("sub_spring")
            .selected_text(spring_name(self.doc, j))
            .show_ui(ui, |ui| {
                for s in 1..=springs {
                    if ui.selectable_label(s == j, spring_name(self.doc, s)).clicked() {
                        self.view.spring = s;
                        self.view.path.clear();
                    }
                }
            })
            .response
            .labelled_by(l.id)
            .on_hover_text("The spring of the design to make of several physical springs");
        let spec = self.doc.subdivisions().iter().find(|s| s.spring == j).cloned();
        ui.separator();
        self.outline(ui, j, spec.as_ref());
        ui.separator();
        if let Some(spec) = &spec {
            self.bands_form(ui, spec);
            ui.separator();
        }
        egui::CollapsingHeader::new("Limb (capsules)").default_open(false).show(ui, |ui| self.limbs_form(ui));
        egui::CollapsingHeader::new("Workspace").default_open(false).show(ui, |ui| self.workspace_form(ui));
        ui.separator();
        // The report scrolls with the whole panel (the tool's ScrollArea), not in a strip of its
        // own: a small window reaches its last lines (the rigid parts) by scrolling the panel.
        self.report(ui, j);
    }

    fn outline(&mut self, ui: &mut egui::Ui, j: usize, spec: Option<&SubdivisionSpec>) {
        ui.label(RichText::new("Tree").strong());
        let Some(scene) = self.live.scene(j) else {
            if let Some((_, e)) = self.live.scene_errors.iter().find(|(s, _)| *s == j) {
                ui.colored_label(BAD, e);
            }
            ui.horizontal(|ui| {
                ui.label(format!("k{j} is one physical spring"));
                self.split_menu(ui, j, &[]);
            });
            return;
        };
        let tree = scene.tree.clone();
        let (from, to) = (scene.from, scene.to);
        let plan = spec.and_then(|s| s.plan.clone());
        egui::ScrollArea::vertical().id_salt("sub_outline").max_height(300.0).show(ui, |ui| {
            // Physical springs (the tree's leaves) are numbered j.n in the order the cut list,
            // the drawing and the report number them; the schemes between by letters (a, a.b),
            // so that no number means two things.
            let mut leaves = 0;
            for (path, node) in tree.walk() {
                let leaf = node.children.is_empty().then(|| {
                    leaves += 1;
                    leaves
                });
                self.node_row(ui, j, &path, node, plan.as_ref(), (from, to), leaf);
            }
        });
    }

    fn node_row(
        &mut self,
        ui: &mut egui::Ui,
        j: usize,
        path: &[usize],
        node: &Node,
        plan: Option<&Plan>,
        (from, to): (usize, usize),
        leaf: Option<usize>,
    ) {
        let e = &node.spring;
        let what = match node.scheme {
            Some(s) => s.name().to_string(),
            None => "spring".to_string(),
        };
        let name = match leaf {
            Some(n) if !path.is_empty() => format!("{j}.{n}"),
            _ if path.is_empty() => format!("k{j}"),
            _ => path.iter().map(|i| char::from(b'a' + (*i as u8).min(25)).to_string()).collect::<Vec<_>>().join("."),
        };
        ui.horizontal(|ui| {
            ui.add_space(14.0 * path.len() as f32);
            let selected = self.view.path == path;
            let text = format!(
                "{name} {what}  {}  {} to {}",
                Unit::Stiffness.show(e.k),
                body_label(e.p_body, from, to),
                body_label(e.q_body, from, to)
            );
            if ui.selectable_label(selected, text).on_hover_text("Select: highlighted in the drawings").clicked() {
                self.view.path = path.to_vec();
            }
            if node.scheme.is_some() {
                if ui.small_button("merge").on_hover_text("Make this one physical spring again").clicked() {
                    let label = format!("merge {name} of spring {j}");
                    let state = self.with_spec(j, |s| set_plan_at(&mut s.plan, path, None));
                    self.push(label, state);
                }
            } else {
                self.split_menu(ui, j, path);
            }
        });
        if let Some(scheme) = node.scheme {
            let here = plan.and_then(|p| p.at(path));
            if here.is_some() {
                ui.horizontal(|ui| {
                    ui.add_space(14.0 * path.len() as f32 + 18.0);
                    if let Some(new) = scheme_form(ui, scheme, &format!("{j}:{name}")) {
                        let label = format!("edit {name} of spring {j}");
                        let state = self.with_spec(j, |s| {
                            if let Some(p) = s.plan.as_mut().and_then(|p| p.at_mut(path)) {
                                p.set_split(new);
                            }
                        });
                        self.push(label, state);
                    }
                });
            }
        }
    }

    fn split_menu(&mut self, ui: &mut egui::Ui, j: usize, path: &[usize]) {
        let mut chosen = None;
        ui.menu_button("split…", |ui| {
            for (name, tip) in SCHEMES {
                if ui.button(name).on_hover_text(tip).clicked() {
                    chosen = Some(name);
                    ui.close();
                }
            }
        })
        .response
        .on_hover_text("Subdivide this physical spring by a scheme");
        if let Some(name) = chosen {
            let label = format!("split spring {j} by {name}");
            let state = self.with_spec(j, |s| set_plan_at(&mut s.plan, path, Some(Plan::new(default_scheme(name)))));
            self.push(label, state);
        }
    }

    fn bands_form(&mut self, ui: &mut egui::Ui, spec: &SubdivisionSpec) {
        let j = spec.spring;
        ui.horizontal(|ui| {
            let l = ui.label("made of");
            let current = match (&spec.material, &spec.steel) {
                (Some(m), _) => format!("bands of {m}"),
                (None, Some(w)) => format!("steel springs of {w}"),
                (None, None) => "(ideal springs)".into(),
            };
            // (band material, wire material): at most one set.
            let mut pick: Option<(Option<String>, Option<String>)> = None;
            egui::ComboBox::from_id_salt("sub_material")
                .selected_text(current)
                .show_ui(ui, |ui| {
                    let none = spec.material.is_none() && spec.steel.is_none();
                    if ui.selectable_label(none, "(ideal springs)").clicked() {
                        pick = Some((None, None));
                    }
                    for m in self.doc.materials() {
                        let on = spec.material.as_deref() == Some(&m.name);
                        if ui.selectable_label(on, format!("bands of {}", m.name)).clicked() {
                            pick = Some((Some(m.name.clone()), None));
                        }
                    }
                    let wires = self.doc.wires().iter().cloned().chain(poise_core::coil::wires());
                    for w in wires {
                        let on = spec.material.is_none() && spec.steel.as_deref() == Some(&w.name);
                        if ui
                            .selectable_label(on, format!("steel springs of {}", w.name))
                            .on_hover_text(format!("{}: each physical spring a steel spring sized for it", w.label))
                            .clicked()
                        {
                            pick = Some((None, Some(w.name.clone())));
                        }
                    }
                })
                .response
                .labelled_by(l.id)
                .on_hover_text(
                    "What the physical springs are made of: bands of a material (Bands tab), or steel springs \
                     of a wire, each sized for its stiffness over its length range behind a wire through its P",
                );
            if let Some((m, w)) = pick {
                let state = self.with_spec(j, |s| {
                    s.material = m;
                    s.steel = w;
                });
                self.push(format!("material of spring {j}'s physical springs"), state);
            }
        });
        // A steel physical spring's wire takes up its length: no mount offset.
        if spec.steel.is_none() {
            ui.horizontal(|ui| {
                let l = ui.label("mount offset");
                let mut mm = spec.mount_offset_m * 1e3;
                let r = ui
                    .add(crate::panels::drag(&mut mm, Unit::Length).speed(0.5).range(-1e4..=1e4))
                    .labelled_by(l.id)
                    .on_hover_text("Added to every physical spring's length for its band length (hooks, cables)");
                if r.changed() && mm.is_finite() {
                    let state = self.with_spec(j, |s| s.mount_offset_m = mm * 1e-3);
                    self.push(format!("mount offset of spring {j}"), state);
                }
            });
        }
        if ui.button("Remove subdivision").on_hover_text("Keep this spring as one physical spring").clicked() {
            let mut state = self.doc.subdivision_state();
            state.subdivisions.retain(|s| s.spring != j);
            self.view.path.clear();
            self.push(format!("remove the subdivision of spring {j}"), state);
        }
    }

    fn limbs_form(&mut self, ui: &mut egui::Ui) {
        let links = self.doc.design().linkage().links();
        let limbs = self.doc.limbs().to_vec();
        let mut changed: Option<(String, Vec<Limb>)> = None;
        for (i, limb) in limbs.iter().enumerate() {
            let mut l = limb.clone();
            let mut edit = false;
            ui.horizontal(|ui| {
                let n = ui.label("name");
                edit |= ui.add(egui::TextEdit::singleline(&mut l.name).desired_width(80.0)).labelled_by(n.id).changed();
                let n = ui.label("on link");
                edit |= ui
                    .add(DragValue::new(&mut l.link).update_while_editing(false).range(1..=links))
                    .labelled_by(n.id)
                    .changed();
                let mut r = l.radius_m * 1e3;
                let n = ui.label("radius");
                if ui
                    .add(crate::panels::drag(&mut r, Unit::Length).speed(0.5).range(0.1..=1e4))
                    .labelled_by(n.id)
                    .changed()
                {
                    l.radius_m = r * 1e-3;
                    edit = true;
                }
                if ui.small_button("remove").on_hover_text("Remove this limb segment").clicked() {
                    let mut v = limbs.clone();
                    v.remove(i);
                    changed = Some((format!("remove limb {}", i + 1), v));
                }
            });
            for (end, pt) in [("from", &mut l.from_m), ("to", &mut l.to_m)] {
                ui.horizontal(|ui| {
                    ui.add_space(12.0);
                    let n = ui.label(end);
                    for (c, axis) in pt.iter_mut().zip(["x", "y", "z"]) {
                        let mut mm = *c * 1e3;
                        let r = ui
                            .add(
                                crate::panels::drag(&mut mm, Unit::Length)
                                    .speed(1.0)
                                    .range(-1e4..=1e4)
                                    .prefix(format!("{axis} ")),
                            )
                            .labelled_by(n.id)
                            .on_hover_text("In the link's coordinates: x along it, y normal in the plane, z out of it");
                        if r.changed() && mm.is_finite() {
                            *c = mm * 1e-3;
                            edit = true;
                        }
                    }
                });
            }
            if edit && changed.is_none() {
                let mut v = limbs.clone();
                v[i] = l;
                changed = Some((format!("edit limb {}", i + 1), v));
            }
        }
        // On the selected link, else on the distal link of the spring being subdivided; along
        // its axis, as long as the link.
        let springs = self.doc.design().linkage().springs();
        let link = self
            .selected_link
            .filter(|u| (2..=links).contains(u))
            .or_else(|| springs.get(self.view.spring.wrapping_sub(1)).map(|s| s.to).filter(|u| *u >= 2))
            .unwrap_or(links.min(2));
        let length_m = self.doc.design().get(poise_core::Param::L(link)).abs().max(0.05);
        if ui
            .button(format!("Add limb segment on link {link}"))
            .on_hover_text(format!(
                "A capsule of radius 40 mm along link {link}'s axis, {} long (select another link in the editor to put it there)",
                Unit::Length.show(length_m)
            ))
            .clicked()
        {
            let mut v = limbs.clone();
            v.push(Limb {
                name: format!("limb {}", v.len() + 1),
                link,
                from_m: [0.0; 3],
                to_m: [length_m, 0.0, 0.0],
                radius_m: 0.04,
            });
            changed = Some(("add a limb segment".into(), v));
        }
        if let Some((label, v)) = changed {
            let mut state = self.doc.subdivision_state();
            state.limbs = v;
            self.push(label, state);
        }
    }

    fn workspace_form(&mut self, ui: &mut egui::Ui) {
        let joints = self.doc.design().linkage().links() - 1;
        let ws = self.doc.workspace();
        let mut new = ws.clone();
        let mut edit = false;
        egui::Grid::new("sub_workspace").num_columns(4).show(ui, |ui| {
            ui.label("joint");
            ui.label("from");
            ui.label("to");
            ui.label("reference");
            ui.end_row();
            for i in 0..joints {
                let n = ui.label(format!("J{}", i + 1));
                let r = ws.range(i);
                let mut lo = r[0].to_degrees();
                let mut hi = r[1].to_degrees();
                let mut rf = ws.reference_pose_rad.get(i).copied().unwrap_or(0.0).to_degrees();
                let a = ui
                    .add(crate::panels::drag(&mut lo, Unit::Angle).speed(1.0).range(-720.0..=720.0))
                    .labelled_by(n.id);
                let b = ui
                    .add(crate::panels::drag(&mut hi, Unit::Angle).speed(1.0).range(-720.0..=720.0))
                    .labelled_by(n.id);
                let c = ui
                    .add(crate::panels::drag(&mut rf, Unit::Angle).speed(1.0).range(-720.0..=720.0))
                    .labelled_by(n.id)
                    .on_hover_text("The pose the trees are built in");
                if a.changed() || b.changed() {
                    if new.joint_ranges_rad.len() != joints {
                        new.joint_ranges_rad = (0..joints).map(|k| ws.range(k)).collect();
                    }
                    new.joint_ranges_rad[i] = [lo.min(hi).to_radians(), hi.max(lo).to_radians()];
                    edit = true;
                }
                if c.changed() {
                    new.reference_pose_rad.resize(joints, 0.0);
                    new.reference_pose_rad[i] = rf.to_radians();
                    edit = true;
                }
                ui.end_row();
            }
        });
        ui.horizontal(|ui| {
            let n = ui.label("steps per joint");
            edit |= ui
                .add(DragValue::new(&mut new.steps).update_while_editing(false).range(2..=200))
                .labelled_by(n.id)
                .changed();
        });
        if edit {
            let mut state = self.doc.subdivision_state();
            state.workspace = Some(new);
            self.push("edit the workspace", state);
        }
    }

    fn report(&mut self, ui: &mut egui::Ui, j: usize) {
        if let Some((done, total)) = self.live.progress() {
            ui.add(
                egui::ProgressBar::new(done as f32 / total.max(1) as f32)
                    .text(format!("checking the workspace: {done} of {total} poses")),
            );
        }
        match self.live.report(j) {
            None => {
                ui.label("Not subdivided: split the spring above.");
            }
            Some(Err(e)) => {
                ui.colored_label(BAD, e);
            }
            Some(Ok(r)) => report_ui(ui, r, self.live.is_current(self.doc), self.live.scene(j)),
        }
    }
}

/// The report of one subdivided spring.
fn report_ui(ui: &mut egui::Ui, r: &SubdivisionReport, current: bool, scene: Option<&super::live::SubScene>) {
    ui.label(RichText::new("Check").strong());
    if !current {
        ui.weak("(for the previous edit; updating)");
    }
    let exact = r.check.exact();
    ui.colored_label(
        if exact { GOOD } else { BAD },
        format!(
            "{} physical springs · {} · force error {}, moment error {} over {} motions (relative)",
            r.leaves.len(),
            r.check.exactness(),
            Unit::Plain.residual(r.check.max_force_error),
            Unit::Plain.residual(r.check.max_moment_error),
            r.check.poses
        ),
    );
    let ws_ok = r.exact_over_workspace();
    ui.colored_label(
        if ws_ok { GOOD } else { BAD },
        format!(
            "over the workspace ({} poses): force error {}, moment error {} (relative)",
            r.poses,
            Unit::Plain.residual(r.workspace_max_force_error),
            Unit::Plain.residual(r.workspace_max_moment_error)
        ),
    );
    let e_ok = r.energy_acts_as_one();
    ui.colored_label(
        if e_ok { GOOD } else { BAD },
        format!(
            "energy check: physical minus virtual varies by {} over the workspace (energy up to {})",
            Unit::Energy.residual(r.energy_offset_spread_j),
            Unit::Energy.show(r.energy_scale_j)
        ),
    );
    for c in &r.clearance {
        let ok = c.min_clearance_m >= 0.0;
        let at: Vec<String> =
            c.joints_rad.iter().enumerate().map(|(i, a)| format!("J{} {}", i + 1, Unit::Angle.show(*a))).collect();
        ui.colored_label(
            if ok { GOOD } else { BAD },
            format!(
                "clearance to the {}: {} (physical spring {}.{}, at {})",
                c.limb,
                Unit::Length.show(c.min_clearance_m),
                r.spring,
                c.leaf + 1,
                at.join(", ")
            ),
        );
    }
    for w in &r.warnings {
        ui.colored_label(BAD, format!("warning: {w}"));
    }
    ui.label(RichText::new("Physical springs").strong());
    // Wider than the panel in a small window: scrolled sideways, never widening the panel.
    egui::ScrollArea::horizontal().id_salt("sub_leaves_scroll").show(ui, |ui| leaves_grid(ui, r, scene));
    ui.label(RichText::new("Rigid parts").strong());
    for p in &r.parts {
        let pts: Vec<String> = p.points_local_m.iter().map(|x| mm(*x)).collect();
        ui.label(format!("{} ({}, {}): {}", p.body, p.kind, p.shape, pts.join(", ")));
    }
}

/// The physical springs' table: numbered as the cut list, with their ends, lengths and notes.
fn leaves_grid(ui: &mut egui::Ui, r: &SubdivisionReport, scene: Option<&super::live::SubScene>) {
    egui::Grid::new("sub_leaves").num_columns(6).striped(true).show(ui, |ui| {
        for h in ["#", "k (N/m)", "from", "to", "length (mm)", "made of · clearance"] {
            ui.label(RichText::new(h).size(11.0).strong());
        }
        ui.end_row();
        for (i, l) in r.leaves.iter().enumerate() {
            // Numbered as the cut list, the drawing and the report number them.
            ui.label(format!("{}.{}", r.spring, i + 1));
            ui.label(Unit::Stiffness.number(l.k_n_per_m));
            // World coordinates at the current pose (the scene), else at the reference pose.
            let now = scene.and_then(|s| s.leaves.get(i)).map(|x| (x.p, x.q));
            let (pw, qw) = now.unwrap_or((l.p_world_m, l.q_world_m));
            let at = if now.is_some() { "at the current pose" } else { "at the reference pose" };
            ui.label(format!("{} {}", l.p_body, mm(l.p_local_m))).on_hover_text(format!("world {} {at}", mm(pw)));
            ui.label(format!("{} {}", l.q_body, mm(l.q_local_m))).on_hover_text(format!("world {} {at}", mm(qw)));
            let n = |v: f64| Unit::Length.number(v);
            ui.label(format!("{}–{}", n(l.length_range_m[0]), n(l.length_range_m[1])));
            let mut notes = Vec::new();
            let mut bad = false;
            if let Some(b) = &l.bands {
                notes.push(format!("{} band(s){}", b.bands, if b.within_zfls_range { "" } else { ", out of range" }));
                bad |= !b.within_zfls_range;
            }
            let mut hover = String::new();
            if let Some(s) = &l.steel {
                notes.push(match &s.spring {
                    Some(c) => format!(
                        "steel d {}{}",
                        Unit::Length.show(c.sized.wire_d_m),
                        s.fault().map_or(String::new(), |f| format!(", {f}"))
                    ),
                    None => "no steel spring fits".into(),
                });
                if let Some(c) = &s.spring {
                    hover = steel_hover(&s.material, c);
                }
                bad |= !s.buildable();
            }
            if let Some(c) = l.min_clearance_m {
                notes.push(Unit::Length.show(c));
                bad |= c < 0.0;
            }
            let r = ui.colored_label(if bad { BAD } else { ui.visuals().text_color() }, notes.join(" · "));
            if !hover.is_empty() {
                r.on_hover_text(hover);
            }
            ui.end_row();
        }
    });
}

/// A point in millimetres to 0.01 (never `-0`), with its unit.
fn mm(p: [f64; 3]) -> String {
    let n = |v: f64| Unit::Length.number(v);
    format!("({}, {}, {}) mm", n(p[0]), n(p[1]), n(p[2]))
}

fn spring_name(doc: &Document, j: usize) -> String {
    let pair = doc.design().linkage().springs().get(j - 1).map(|s| (s.from, s.to)).unwrap_or((0, 0));
    let mark = if doc.subdivisions().iter().any(|s| s.spring == j && s.plan.is_some()) { " (subdivided)" } else { "" };
    format!("k{j}: link {} to link {}{mark}", pair.0, pair.1)
}

/// Sets the plan of the node at `path` (the root is the spec's own plan).
fn set_plan_at(plan: &mut Option<Plan>, path: &[usize], new: Option<Plan>) {
    match path.split_last() {
        None => *plan = new,
        Some((last, parent)) => {
            if let Some(p) = plan.as_mut().and_then(|p| p.at_mut(parent)) {
                p.set_child(*last, new);
            }
        }
    }
}

/// The scheme's parameters as a form (mm, degrees); returns the changed scheme.
fn scheme_form(ui: &mut egui::Ui, scheme: Scheme, id: &str) -> Option<Scheme> {
    let mut s = scheme;
    let mut changed = false;
    ui.push_id(id, |ui| {
        let l = ui.label("scheme");
        egui::ComboBox::from_id_salt("kind")
            .selected_text(s.name())
            .width(90.0)
            .show_ui(ui, |ui| {
                for (name, tip) in SCHEMES {
                    if ui.selectable_label(s.name() == name, name).on_hover_text(tip).clicked() && s.name() != name {
                        s = convert(s, name);
                        changed = true;
                    }
                }
            })
            .response
            .labelled_by(l.id);
        match &mut s {
            Scheme::V { ratio, .. } | Scheme::Parallel { ratio, .. } | Scheme::ParallelV { ratio, .. } => {
                changed |= ratio_field(ui, ratio, "a", "Stiffness ratio: the springs carry (1 − a)k and a·k")
            }
            Scheme::Serial { ratio } | Scheme::X { ratio, .. } => {
                changed |= ratio_field(ui, ratio, "h", "Where the knot sits along PQ (0 at P, 1 at Q)")
            }
            Scheme::Hollow { .. } => {}
        }
        match &mut s {
            Scheme::V { offset, .. } | Scheme::Parallel { offset, .. } | Scheme::ParallelV { offset, .. } => {
                changed |= len_field(ui, offset, "w", "Width of the rigid link(s)", true)
            }
            Scheme::X { offset, far_offset, .. } => {
                changed |= len_field(ui, offset, "w", "Distance between the two points at P", true);
                let mut f = far_offset.unwrap_or(*offset);
                changed |=
                    len_field(ui, &mut f, "w_Q", "Distance between the two points at Q (0: one spring to Q)", false);
                if far_offset.unwrap_or(*offset) != f {
                    *far_offset = Some(f);
                }
            }
            Scheme::Hollow { ring, radius, p_radius } => {
                let l = ui.label("N");
                changed |= ui
                    .add(DragValue::new(ring).update_while_editing(false).range(2..=64))
                    .labelled_by(l.id)
                    .on_hover_text("Springs in the ring")
                    .changed();
                changed |= len_field(ui, radius, "r", "Radius of the ring around Q", true);
                if *radius <= 0.0 {
                    *radius = 1e-3;
                }
                changed |=
                    len_field(ui, p_radius, "r_P", "Radius around P (0: a cone from P; equal to r: a cylinder)", false);
                if *p_radius < 0.0 {
                    *p_radius = 0.0;
                }
            }
            Scheme::Serial { .. } => {}
        }
        if let Scheme::V { plane_rad, .. }
        | Scheme::Parallel { plane_rad, .. }
        | Scheme::X { plane_rad, .. }
        | Scheme::ParallelV { plane_rad, .. } = &mut s
        {
            let l = ui.label("plane");
            let mut deg = plane_rad.to_degrees();
            let r = ui
                .add(crate::panels::drag(&mut deg, Unit::Angle).speed(1.0).range(-360.0..=360.0))
                .labelled_by(l.id)
                .on_hover_text("Turns the scheme about the working line: 0° in the linkage's plane, 90° out of it");
            if r.changed() && deg.is_finite() {
                *plane_rad = deg.to_radians();
                changed = true;
            }
        }
    });
    changed.then_some(s)
}

fn ratio_field(ui: &mut egui::Ui, r: &mut f64, label: &str, tip: &str) -> bool {
    let l = ui.label(label);
    ui.add(crate::panels::drag(r, Unit::Ratio).speed(0.005).range(0.01..=0.99))
        .labelled_by(l.id)
        .on_hover_text(tip)
        .changed()
}

/// A length in millimetres; returns whether it changed (a zero is refused where `nonzero`).
fn len_field(ui: &mut egui::Ui, v: &mut f64, label: &str, tip: &str, nonzero: bool) -> bool {
    let l = ui.label(label);
    let mut mm = *v * 1e3;
    let r = ui
        .add(crate::panels::drag(&mut mm, Unit::Length).speed(0.5).range(-1e4..=1e4))
        .labelled_by(l.id)
        .on_hover_text(tip);
    if r.changed() && mm.is_finite() && (!nonzero || mm != 0.0) {
        *v = mm * 1e-3;
        return true;
    }
    false
}

/// Another scheme keeping the ratio, offset and plane that carry over.
fn convert(s: Scheme, name: &str) -> Scheme {
    let (ratio, offset, plane_rad) = match s {
        Scheme::V { ratio, offset, plane_rad }
        | Scheme::Parallel { ratio, offset, plane_rad }
        | Scheme::X { ratio, offset, plane_rad, .. }
        | Scheme::ParallelV { ratio, offset, plane_rad } => (ratio, offset, plane_rad),
        Scheme::Serial { ratio } => (ratio, 0.05, 0.0),
        Scheme::Hollow { radius, .. } => (0.5, radius, 0.0),
    };
    match default_scheme(name) {
        Scheme::V { .. } => Scheme::V { ratio, offset, plane_rad },
        Scheme::Parallel { .. } => Scheme::Parallel { ratio, offset, plane_rad },
        Scheme::Serial { .. } => Scheme::Serial { ratio },
        Scheme::X { .. } => Scheme::X { ratio, offset, far_offset: None, plane_rad },
        Scheme::ParallelV { .. } => Scheme::ParallelV { ratio, offset, plane_rad },
        Scheme::Hollow { ring, .. } => Scheme::Hollow { ring, radius: offset.abs().max(1e-3), p_radius: 0.0 },
    }
}

/// A steel physical spring in full, for the hover of its row.
fn steel_hover(material: &str, c: &poise_core::subdivision::spec::LeafCoil) -> String {
    use poise_core::units::Unit;
    let s = &c.sized;
    let anchor = match &c.anchor {
        Some(a) => format!(
            "eyelet at {} on {}; anchor {} from it, at ({}) mm",
            a.end,
            a.body,
            Unit::Length.show(c.anchor_distance_m),
            a.anchor_local_m.map(|v| Unit::Length.number(v)).join(", ")
        ),
        None => "both ends on floating parts: no link to anchor it on".into(),
    };
    format!(
        "{material}: wire d {}, mean D {}, {:.1} active coils, k {}, F_i {}, L_f {}\nzero-free-length over |PQ| {}–{}, utilisation {}, mass {}\n{anchor}; wire {}",
        Unit::Length.show(s.wire_d_m),
        Unit::Length.show(s.mean_d_m),
        s.active_coils,
        Unit::Stiffness.show(s.k_n_per_m),
        Unit::Force.show(s.initial_tension_n),
        Unit::Length.show(s.free_length_m),
        Unit::Length.show(c.zfl_range_m[0]),
        Unit::Length.show(c.zfl_range_m[1]),
        Unit::Ratio.number(s.utilisation),
        Unit::Mass.show(s.mass_kg),
        Unit::Length.show(c.wire_length_m),
    )
}
