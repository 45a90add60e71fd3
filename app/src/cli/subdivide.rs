//! `poise subdivide`: a virtual zero-free-length spring split into physical ones (from flags, or
//! a project's spring over its workspace), with the equivalence check.

use std::path::PathBuf;

use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use poise_core::Project;
use poise_core::limits::{self, Kind};
use poise_core::subdivision::scheme::{Body, Check, Element, Node, Plan, Scheme, bodies, build_plan, verify};
use poise_core::subdivision::spec::{
    ClearanceReport, LeafReport, PartReport, SubdivisionReport, SubdivisionSpec, analyse,
};
use serde::Serialize;

use super::common::{Names, Report, parse_point, print_report};

/// The schemes by the core's names.
const SCHEMES: Names<&'static str> = Names::new(&Scheme::NAMES, |n| n, Scheme::name_of);

#[derive(Debug, Args)]
pub struct SubdivideArgs {
    /// A project, with --spring J: subdivide that spring at the workspace's reference pose
    /// (without --scheme: as the project's subdivision stores it), checked over the workspace.
    project: Option<PathBuf>,
    /// The spring of the project.
    #[arg(long)]
    spring: Option<usize>,
    /// P (on the fixed body), `X,Y[,Z]` in metres.
    #[arg(long, allow_negative_numbers = true, value_parser = parse_point)]
    p: Option<[f64; 3]>,
    /// Q (on the moving body).
    #[arg(long, allow_negative_numbers = true, value_parser = parse_point)]
    q: Option<[f64; 3]>,
    /// Stiffness of the virtual spring (N/m).
    #[arg(long, allow_negative_numbers = true)]
    k: Option<f64>,
    /// The scheme; comma-separated to subdivide again.
    #[arg(long, value_delimiter = ',', value_parser = SCHEMES)]
    scheme: Vec<&'static str>,
    /// Stiffness ratio a (V, parallel) or knot position h along PQ (serial, X).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    ratio: f64,
    /// Width of the rigid links (m).
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    offset: f64,
    /// Springs in a hollow ring.
    #[arg(long, default_value_t = 6)]
    ring: usize,
    /// Radius of the hollow ring (m).
    #[arg(long, default_value_t = 0.03, allow_negative_numbers = true)]
    radius: f64,
    /// Radius of the hollow ring around P (m): 0 a cone from P, equal to --radius a cylinder.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    p_radius: f64,
    /// With a project: make its physical springs steel springs of this wire material
    /// (music-wire, hard-drawn, stainless-302 or one of the project's wires), each sized for its
    /// stiffness over its length range and set behind a wire through its P.
    #[arg(long, value_name = "WIRE")]
    steel: Option<String>,
    #[arg(long)]
    json: bool,
}

/// The virtual spring.
#[derive(Debug, Serialize)]
pub struct VirtualOut {
    p: [f64; 3],
    q: [f64; 3],
    k: f64,
}

/// A physical spring of the subdivision.
#[derive(Debug, Serialize)]
pub struct ElementOut {
    p: [f64; 3],
    q: [f64; 3],
    k: f64,
    p_body: String,
    q_body: String,
}

/// A body and the attachment points on it.
#[derive(Debug, Serialize)]
pub struct BodyOut {
    name: String,
    kind: &'static str,
    points: Vec<[f64; 3]>,
}

/// The check over a project's workspace.
#[derive(Debug, Serialize)]
pub struct WorkspaceOut {
    poses: usize,
    max_force_error: f64,
    max_moment_error: f64,
    energy_offset_spread_j: f64,
    energy_scale_j: f64,
    clearance: Vec<ClearanceReport>,
}

/// What `poise subdivide` reports.
#[derive(Debug, Serialize)]
pub struct SubdivideOutput {
    #[serde(rename = "virtual")]
    virtual_spring: VirtualOut,
    elements: Vec<ElementOut>,
    bodies: Vec<BodyOut>,
    check: Check,
    tree: Node,
    #[serde(skip_serializing_if = "Option::is_none")]
    workspace: Option<WorkspaceOut>,
    #[serde(skip_serializing_if = "Option::is_none")]
    leaves: Option<Vec<LeafReport>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    parts: Option<Vec<PartReport>>,
    /// With a project: the balanced design whose spring is subdivided.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    design: Option<super::common::DesignOut>,
    #[serde(skip_serializing_if = "Option::is_none")]
    warnings: Option<Vec<String>>,
}

/// A point in millimetres for the text output.
fn mm3(p: [f64; 3]) -> String {
    let n = |v: f64| poise_core::units::Unit::Length.number(v);
    format!("({}, {}, {}) mm", n(p[0]), n(p[1]), n(p[2]))
}

impl Report for SubdivideOutput {
    const WHAT: &'static str = "subdivide";
    fn text(&self) {
        let top = &self.virtual_spring;
        let k = poise_core::units::Unit::Stiffness;
        say!(
            "Subdivision of k = {} from {} to {} into {} springs",
            k.show(top.k),
            mm3(top.p),
            mm3(top.q),
            self.elements.len()
        );
        match (&self.leaves, &self.workspace) {
            (Some(leaves), Some(ws)) => {
                for (i, l) in leaves.iter().enumerate() {
                    let mut bands = l.bands.as_ref().map_or(String::new(), |b| {
                        format!("  {} band(s){}", b.bands, if b.within_zfls_range { "" } else { " OUT OF RANGE" })
                    });
                    if let Some(s) = &l.steel {
                        bands = match &s.spring {
                            Some(c) => format!(
                                "  steel {}: d {:.2} D {:.1} mm, {:.1} coils, F_i {:.2} N, ZFL {:.1}–{:.1} mm, utilisation {:.2}{}",
                                s.material,
                                c.sized.wire_d_m * 1e3,
                                c.sized.mean_d_m * 1e3,
                                c.sized.active_coils,
                                c.sized.initial_tension_n,
                                c.zfl_range_m[0] * 1e3,
                                c.zfl_range_m[1] * 1e3,
                                c.sized.utilisation,
                                s.fault().map_or(String::new(), |f| format!(" — {}", f.to_uppercase()))
                            ),
                            None => format!("  steel {}: NONE FITS", s.material),
                        };
                    }
                    say!(
                        "  {:>2}  k = {:>12}  {} {} → {} {}  length {}{bands}",
                        i + 1,
                        k.show(l.k_n_per_m),
                        l.p_body,
                        mm3(l.p_local_m),
                        l.q_body,
                        mm3(l.q_local_m),
                        poise_core::units::Unit::Length.range(l.length_range_m[0], l.length_range_m[1])
                    );
                }
                for p in self.parts.iter().flatten() {
                    say!("  part {} ({}, {}): {} point(s)", p.body, p.kind, p.shape, p.points_local_m.len());
                }
                say!(
                    "over {} workspace poses: force error {}, moment error {}; energy (physical − virtual) spread {} of {}",
                    ws.poses,
                    poise_core::units::Unit::Plain.residual(ws.max_force_error),
                    poise_core::units::Unit::Plain.residual(ws.max_moment_error),
                    poise_core::units::Unit::Energy.residual(ws.energy_offset_spread_j),
                    poise_core::units::Unit::Energy.show(ws.energy_scale_j)
                );
                for c in &ws.clearance {
                    say!(
                        "  clearance to the {}: {} (physical spring {}){}",
                        c.limb,
                        poise_core::units::Unit::Length.show(c.min_clearance_m),
                        c.leaf + 1,
                        if c.poses_cutting > 0 {
                            format!(", cuts it in {} poses", c.poses_cutting)
                        } else {
                            String::new()
                        }
                    );
                }
                for w in self.warnings.iter().flatten() {
                    say!("warning: {w}");
                }
            }
            _ => {
                for e in &self.elements {
                    say!("  k = {:>12}  {:>8} {} → {:>8} {}", k.show(e.k), e.p_body, mm3(e.p), e.q_body, mm3(e.q));
                }
            }
        }
        let c = &self.check;
        say!(
            "check over {} rigid motions: force error {}, moment error {}; {}",
            c.poses,
            poise_core::units::Unit::Plain.residual(c.max_force_error),
            poise_core::units::Unit::Plain.residual(c.max_moment_error),
            c.exactness()
        );
    }
}

impl SubdivideArgs {
    fn plan(&self) -> Result<Option<Plan>> {
        if self.scheme.is_empty() {
            return Ok(None);
        }
        let levels = self
            .scheme
            .iter()
            .map(|s| match Scheme::from_name(s, self.ratio, self.offset, self.ring, self.radius) {
                Ok(Scheme::Hollow { ring, radius, .. }) => Ok(Scheme::Hollow { ring, radius, p_radius: self.p_radius }),
                other => other.map_err(|e| anyhow!("--scheme: {e}")),
            })
            .collect::<Result<Vec<_>>>()?;
        Plan::from_levels(&levels).context("--scheme")
    }

    /// A project's spring, subdivided as given or as stored, and checked over its workspace.
    fn project_spring(
        &self,
        path: &std::path::Path,
        j: usize,
        plan: Option<Plan>,
    ) -> Result<(SubdivisionReport, super::common::DesignOut)> {
        let loaded = Project::load(path)?;
        let b = poise_core::Balanced::from_project(&loaded)
            .with_context(|| format!("no balanced design of {}", path.display()))?;
        let (proj, d) = (b.project(), b.design());
        let n = d.linkage().springs().len();
        if j == 0 || j > n {
            bail!("--spring {j}: the project has springs 1..{n}");
        }
        let stored = proj.subdivisions.iter().find(|s| s.spring == j);
        let mut spec = match (plan, stored) {
            (Some(plan), _) => SubdivisionSpec {
                spring: j,
                name: String::new(),
                plan: Some(plan),
                material: stored.and_then(|s| s.material.clone()),
                steel: stored.and_then(|s| s.steel.clone()),
                mount_offset_m: stored.map_or(0.0, |s| s.mount_offset_m),
            },
            (None, Some(s)) => s.clone(),
            (None, None) => bail!("spring {j} of {} has no stored subdivision: give --scheme", path.display()),
        };
        if let Some(w) = &self.steel {
            poise_core::coil::Wire::find(w, &proj.wires).context("--steel")?;
            spec.material = None;
            spec.steel = Some(w.clone());
        }
        let ws = proj.workspace.clone().unwrap_or_default();
        Ok((analyse(d, &spec, &proj.limbs, &ws, proj.stock(), None)?, super::common::DesignOut::of(&b)))
    }

    /// A virtual spring from the flags, subdivided.
    fn flag_spring(&self, plan: Option<Plan>) -> Result<Node> {
        let p = self.p.ok_or_else(|| anyhow!("--p is required (or a project with --spring)"))?;
        let q = self.q.ok_or_else(|| anyhow!("--q is required (or a project with --spring)"))?;
        let k = self.k.ok_or_else(|| anyhow!("--k is required (or a project with --spring)"))?;
        if !(k.is_finite() && k > 0.0) {
            bail!("--k must be a positive stiffness, got {}", limits::show(k));
        }
        limits::check("--k", k, Kind::Stiffness)?;
        let plan = plan.ok_or_else(|| anyhow!("--scheme is required ({})", Scheme::NAMES.join(", ")))?;
        if self.offset < 0.0 {
            bail!(
                "--offset {}: a width cannot be negative; to put the rigid link on the other side, turn the scheme's plane by 180°",
                limits::show(self.offset)
            );
        }
        let top = Element { p, q, k, p_body: Body::Fixed, q_body: Body::Moving };
        Ok(build_plan(top, &plan)?)
    }

    pub fn run(&self) -> Result<i32> {
        let plan = self.plan()?;
        let (tree, report, design) = match (&self.project, self.spring) {
            (Some(path), Some(j)) => {
                let (r, design) = self.project_spring(path, j, plan)?;
                (r.tree.clone(), Some(r), Some(design))
            }
            (Some(_), None) => bail!("a project needs --spring J"),
            (None, Some(_)) => bail!("--spring needs a project file"),
            (None, None) if self.steel.is_some() => {
                bail!(
                    "--steel needs a project with --spring J (the physical springs' length ranges come from its workspace)"
                )
            }
            (None, None) => (self.flag_spring(plan)?, None, None),
        };
        let check = match &report {
            Some(r) => r.check.clone(),
            None => verify(&tree, 200, 0x5ab)?,
        };
        let top = &tree.spring;
        let out = SubdivideOutput {
            virtual_spring: VirtualOut { p: top.p, q: top.q, k: top.k },
            elements: tree
                .leaves()
                .iter()
                .map(|e| ElementOut { p: e.p, q: e.q, k: e.k, p_body: e.p_body.name(), q_body: e.q_body.name() })
                .collect(),
            bodies: bodies(&tree)
                .into_iter()
                .map(|(b, points)| BodyOut { name: b.name(), kind: b.kind(), points })
                .collect(),
            check,
            workspace: report.as_ref().map(|r| WorkspaceOut {
                poses: r.poses,
                max_force_error: r.workspace_max_force_error,
                max_moment_error: r.workspace_max_moment_error,
                energy_offset_spread_j: r.energy_offset_spread_j,
                energy_scale_j: r.energy_scale_j,
                clearance: r.clearance.clone(),
            }),
            leaves: report.as_ref().map(|r| r.leaves.clone()),
            parts: report.as_ref().map(|r| r.parts.clone()),
            warnings: report.as_ref().map(|r| r.warnings.clone()),
            tree,
            design,
        };
        print_report(&out, self.json)?;
        Ok(0)
    }
}
