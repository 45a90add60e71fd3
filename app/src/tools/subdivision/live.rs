//! The subdivisions of the open design as plain data for the panels: the workspace check of
//! every subdivided spring (a sweep, run on a worker thread with its progress in an atomic), and
//! the scene at the current pose ([`crate::scene`]) the canvas, the cross-section and the 3D view
//! are drawn from.

use poise_core::subdivision::scheme::{capsule_clearance, group_by_body};
use poise_core::subdivision::spec::{
    Stock, SubdivisionReport, SubdivisionSpec, analyse_with_progress, limb_axes, posed_springs, tree_of,
};

use crate::document::Document;
use crate::job::{Job, JobSlot};
pub use crate::scene::{SceneLeaf, SceneLimb, Section, SectionDot, SectionLimb, SubScene};
use crate::scene::{V3, centroid, unit};

type Reports = Vec<(usize, Result<SubdivisionReport, String>)>;

/// What a scene depends on: revision, pose bits, selected spring and node, reports' revision.
type SceneKey = (u64, Vec<u64>, usize, Vec<usize>, Option<u64>);

/// The subdivisions' reports and the scene at the current pose.
#[derive(Debug, Clone, Default)]
pub struct SubdivisionLive {
    /// The document revision the reports are for.
    reports_revision: Option<u64>,
    pub reports: Reports,
    scene_key: Option<SceneKey>,
    pub scenes: Vec<SubScene>,
    /// Why a scene could not be built, by spring.
    pub scene_errors: Vec<(usize, String)>,
    /// The running workspace check (dropping it cancels it).
    job: JobSlot<Reports>,
}

impl SubdivisionLive {
    /// Starts the workspace check when the document changed, takes a finished one, and rebuilds
    /// the scene when the document, the pose, the selection or the reports changed.
    pub fn update(&mut self, doc: &Document, pose_rad: &[f64], selected: (usize, &[usize])) {
        self.poll();
        let rev = doc.revision();
        let running = self.job.job().map(Job::revision);
        if self.reports_revision != Some(rev) && running != Some(rev) {
            self.start(doc);
        }
        let key = (
            rev,
            pose_rad.iter().map(|a| a.to_bits()).collect(),
            selected.0,
            selected.1.to_vec(),
            self.reports_revision,
        );
        if self.scene_key.as_ref() != Some(&key) {
            self.rebuild_scenes(doc, pose_rad, selected);
            self.scene_key = Some(key);
        }
    }

    /// Whether the reports are for the current document.
    pub fn is_current(&self, doc: &Document) -> bool {
        self.reports_revision == Some(doc.revision())
    }

    /// The running check's progress: (poses done, poses in all).
    pub fn progress(&self) -> Option<(usize, usize)> {
        self.job.job().map(Job::progress)
    }

    pub fn report(&self, spring: usize) -> Option<&Result<SubdivisionReport, String>> {
        self.reports.iter().find(|(s, _)| *s == spring).map(|(_, r)| r)
    }

    pub fn scene(&self, spring: usize) -> Option<&SubScene> {
        self.scenes.iter().find(|s| s.spring == spring)
    }

    /// Waits for the running check (tests and headless rendering).
    pub fn wait(&mut self, doc: &Document) {
        for _ in 0..3 {
            if self.job.wait() {
                self.accept();
            }
            if self.is_current(doc) {
                return;
            }
            self.start(doc);
        }
    }

    fn poll(&mut self) {
        if self.job.poll() {
            self.accept();
        }
    }

    /// Takes a finished check's reports in (a failed one leaves the last reports).
    fn accept(&mut self) {
        if let Some(Ok(r)) = self.job.take_result() {
            self.reports = r;
            self.reports_revision = Some(self.job.revision());
        }
    }

    fn start(&mut self, doc: &Document) {
        // The running check (for an older revision) is dropped, which cancels it.
        self.job.clear();
        let specs: Vec<SubdivisionSpec> = doc.subdivisions().to_vec();
        if specs.is_empty() {
            self.reports.clear();
            self.reports_revision = Some(doc.revision());
            return;
        }
        let design = doc.design().clone();
        let limbs = doc.limbs().to_vec();
        let ws = doc.workspace();
        let materials = doc.materials().to_vec();
        let wires = doc.wires().to_vec();
        let joints = design.linkage().links() - 1;
        let per = ws.poses(joints).len();
        let total = per * specs.len();
        self.job.start("checking the subdivisions over the workspace", doc.revision(), total, move |ctx| {
            Ok(specs
                .iter()
                .enumerate()
                .map(|(i, spec)| {
                    let tick = |done: usize, _: usize| {
                        ctx.set_progress(i * per + done);
                        !ctx.is_cancelled()
                    };
                    let r = analyse_with_progress(
                        &design,
                        spec,
                        &limbs,
                        &ws,
                        Stock { materials: &materials, wires: &wires },
                        None,
                        &tick,
                    )
                    .map_err(|e| e.to_string());
                    (spec.spring, r)
                })
                .collect())
        });
    }

    fn rebuild_scenes(&mut self, doc: &Document, pose_rad: &[f64], selected: (usize, &[usize])) {
        self.scenes.clear();
        self.scene_errors.clear();
        let design = doc.design();
        let ws = doc.workspace();
        for spec in doc.subdivisions() {
            let built = tree_of(design, spec, &ws).and_then(|(tree, from, to)| {
                posed_springs(design, &tree, from, to, &ws, pose_rad).map(|posed| ((tree, from, to), posed))
            });
            let ((tree, from, to), posed) = match built {
                Ok(t) => t,
                Err(e) => {
                    self.scene_errors.push((spec.spring, e.to_string()));
                    continue;
                }
            };
            let report = self.report(spec.spring).and_then(|r| r.as_ref().ok());
            // Leaves under the selected node, by index.
            let mut chosen = vec![false; posed.leaves.len()];
            if selected.0 == spec.spring && !selected.1.is_empty() {
                let mut i = 0;
                for (path, node) in tree.walk() {
                    if node.children.is_empty() {
                        if path.starts_with(selected.1) {
                            chosen[i] = true;
                        }
                        i += 1;
                    }
                }
            }
            let limbs: Vec<SceneLimb> = doc
                .limbs()
                .iter()
                .zip(limb_axes(design, doc.limbs(), pose_rad))
                .map(|(l, (a, b, r))| SceneLimb { name: l.name.clone(), a, b, radius_m: r })
                .collect();
            let leaves: Vec<SceneLeaf> = posed
                .leaves
                .iter()
                .enumerate()
                .map(|(i, (p, q, k))| {
                    let lr = report.and_then(|r| r.leaves.get(i));
                    let nearest = limbs
                        .iter()
                        .map(|l| (l, capsule_clearance(*p, *q, l.a, l.b, l.radius_m)))
                        .min_by(|x, y| x.1.total_cmp(&y.1));
                    SceneLeaf {
                        p: *p,
                        q: *q,
                        k: *k,
                        clearance_now_m: nearest.map(|(_, c)| c),
                        cuts_in_workspace: lr.and_then(|l| l.min_clearance_m).is_some_and(|c| c < 0.0),
                        min_clearance_ws_m: lr.and_then(|l| l.min_clearance_m),
                        nearest_limb: nearest.map(|(l, _)| l.name.clone()),
                        ends_inside: nearest.map_or([false; 2], |(l, _)| {
                            [p, q].map(|e| capsule_clearance(*e, *e, l.a, l.b, l.radius_m) < 0.0)
                        }),
                        out_of_range: lr.and_then(|l| l.bands.as_ref()).is_some_and(|b| !b.within_zfls_range)
                            || lr.and_then(|l| l.steel.as_ref()).is_some_and(|s| !s.buildable()),
                        selected: chosen[i],
                    }
                })
                .collect();
            // Rigid parts: the posed points of every body with two or more of them.
            let ends = tree
                .leaves()
                .into_iter()
                .zip(&posed.leaves)
                .flat_map(|(e, (p, q, _))| [(e.p_body, *p), (e.q_body, *q)]);
            let parts = group_by_body(ends)
                .into_iter()
                .filter(|(_, p)| p.len() >= 2)
                .flat_map(|(_, p)| part_outline(p))
                .collect();
            self.scenes.push(SubScene {
                spring: spec.spring,
                steel: spec.steel.is_some(),
                from,
                to,
                virtual_spring: posed.virtual_spring,
                virtual_k: tree.spring.k,
                tree,
                leaves,
                parts,
                limbs,
            });
        }
    }
}

/// How a rigid part is drawn: its outer points in order around their centre (a ring as a
/// polygon, a link as a segment) and a spoke from each point at the centre (a hub) to the rim.
fn part_outline(pts: Vec<[f64; 3]>) -> Vec<Vec<[f64; 3]>> {
    let c = centroid(&pts);
    let size = pts.iter().map(|p| (V3::from(*p) - c).norm()).fold(0.0, f64::max);
    let (hub, rim): (Vec<[f64; 3]>, Vec<[f64; 3]>) =
        pts.into_iter().partition(|p| (V3::from(*p) - c).norm() <= 1e-9 * size.max(1e-12));
    let mut out = vec![around(rim.clone())];
    for h in &hub {
        out.extend(rim.iter().map(|r| vec![*h, *r]));
    }
    out
}

/// Points in order around their centre (a ring drawn as a polygon, a link as a segment).
fn around(mut pts: Vec<[f64; 3]>) -> Vec<[f64; 3]> {
    if pts.len() < 3 {
        return pts;
    }
    let c = centroid(&pts);
    let e1 = unit(V3::from(pts[0]) - c);
    let normal = pts
        .iter()
        .skip(1)
        .map(|p| e1.cross(&(V3::from(*p) - c)))
        .max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()));
    let e2 = unit(unit(normal.unwrap_or_else(V3::z)).cross(&e1));
    pts.sort_by(|a, b| {
        let ang = |p: &[f64; 3]| (V3::from(*p) - c).dot(&e2).atan2((V3::from(*p) - c).dot(&e1));
        ang(a).total_cmp(&ang(b))
    });
    pts
}
