//! The live analysis of the open design: a plain data struct computed by `poise-core` after
//! every edit or pose change, then drawn by the panels (which compute no physics).

use std::time::{Duration, Instant};

use poise_core::coil::fit::Layout;
use poise_core::coil::pulley::PulleyReport;
use poise_core::linkage::analysis::{BalanceSummary, EnergySweep, balance_summary, energy_sweep};
use poise_core::linkage::pose::pose_from_joint_angles;
use poise_core::units::Unit;
use poise_core::{DesignEquations, Linkage, PoseGeometry, SolveOptions};

use crate::document::Document;

/// Poses of the banded-spring workspace sweep.
pub const BAND_POSES: usize = 2000;

/// Samples of the energy plot over a full turn.
pub const SWEEP_SAMPLES: usize = 361;

/// The banded springs checked over the workspace.
#[derive(Debug, Clone, Default)]
pub struct BandsLive {
    /// Each banded spring's check.
    pub checks: Vec<poise_core::bands::material::BandCheck>,
    /// Why the band check could not run.
    pub error: Option<String>,
}

/// The steel springs: laid out and checked over the workspace, and their shapes at the pose.
#[derive(Debug, Clone, Default)]
pub struct SteelLive {
    /// Each steel spring laid out and checked.
    pub checks: Vec<SteelCheck>,
    /// The energy check with the steel springs' own law over the workspace (none without them).
    pub balance: Option<Result<poise_core::coil::fit::RealisedCheck, String>>,
    /// The steel springs at the current pose (those that could be laid out).
    pub shapes: Vec<poise_core::coil::fit::SteelShape>,
}

#[derive(Debug, Clone)]
pub struct LiveAnalysis {
    key: Option<(u64, Vec<u64>, usize)>,
    linkage: Option<Linkage>,
    pub eqs: Option<DesignEquations>,
    /// Equation names (`K[1,2]a`) and their text as engineers write them.
    pub names: Vec<String>,
    pub texts: Vec<String>,
    pub summary: Option<BalanceSummary>,
    pub sweep: EnergySweep,
    pub sweep_joint: usize,
    /// Absolute angles of links 2..n at the current pose (rad).
    pub pose_rad: Vec<f64>,
    pub geometry: PoseGeometry,
    /// Banded springs checked over the workspace.
    pub bands: BandsLive,
    /// Steel springs laid out and checked over the workspace, and drawn at the pose.
    pub steel: SteelLive,
    /// Time the last update took.
    pub compute_time: Duration,
}

impl Default for LiveAnalysis {
    fn default() -> Self {
        LiveAnalysis {
            key: None,
            linkage: None,
            eqs: None,
            names: Vec::new(),
            texts: Vec::new(),
            summary: None,
            sweep: EnergySweep::default(),
            sweep_joint: 1,
            pose_rad: Vec::new(),
            geometry: PoseGeometry::default(),
            bands: BandsLive::default(),
            steel: SteelLive::default(),
            compute_time: Duration::ZERO,
        }
    }
}

impl LiveAnalysis {
    /// Recomputes what changed: equations when the linkage changed; residuals, the energy
    /// check, the sweep and the geometry when the design or the pose changed.
    pub fn update(&mut self, doc: &Document, joint_angles_rad: &[f64], sweep_joint: usize) {
        let key = (doc.revision(), joint_angles_rad.iter().map(|a| a.to_bits()).collect::<Vec<_>>(), sweep_joint);
        if self.key.as_ref() == Some(&key) {
            return;
        }
        let t0 = Instant::now();
        let design = doc.design();
        if self.linkage.as_ref() != Some(design.linkage()) {
            let eqs = DesignEquations::derive(design.linkage());
            self.names = eqs.equations().iter().map(|e| e.name()).collect();
            self.texts = (0..eqs.len()).map(|i| eqs.format_human(i)).collect();
            self.eqs = Some(eqs);
            self.linkage = Some(design.linkage().clone());
        }
        let design_changed = self.key.as_ref().is_none_or(|k| k.0 != doc.revision());
        if design_changed {
            if let Some(eqs) = &self.eqs {
                self.summary = Some(balance_summary(eqs, design, SolveOptions::default().residual_rel_tol));
            }
            self.bands.error = None;
            self.bands.checks = if doc.spring_bands().is_empty() {
                Vec::new()
            } else {
                match doc.project_workspace() {
                    Some(ws) => {
                        poise_core::bands::material::check_bands_in(design, doc.materials(), doc.spring_bands(), ws)
                    }
                    None => poise_core::bands::material::check_bands(
                        design,
                        doc.materials(),
                        doc.spring_bands(),
                        BAND_POSES,
                    ),
                }
                .unwrap_or_else(|e| {
                    self.bands.error = Some(e.to_string());
                    Vec::new()
                })
            };
        }
        if design_changed {
            self.steel.checks = steel_checks(doc);
            self.steel.balance = (!doc.project().spring_coils.is_empty()).then(|| {
                let poses = doc.workspace().poses(design.linkage().links() - 1);
                poise_core::coil::fit::realised_check(design, &doc.project().spring_coils, &poses)
                    .map_err(|e| e.to_string())
            });
        }
        self.pose_rad = pose_from_joint_angles(joint_angles_rad);
        self.geometry = design.geometry(&self.pose_rad);
        self.steel.shapes = self
            .steel
            .checks
            .iter()
            .filter_map(|c| {
                let (coil, (_, layout, _)) = (doc.spring_coil(c.spring)?, c.placed.as_ref().ok()?);
                poise_core::coil::fit::shape(design, coil, layout, &self.geometry).ok()
            })
            .collect();
        self.sweep_joint = sweep_joint;
        self.sweep = energy_sweep(design, joint_angles_rad, sweep_joint, SWEEP_SAMPLES);
        self.compute_time = t0.elapsed();
        self.key = Some(key);
    }

    pub fn balanced(&self) -> bool {
        self.summary.as_ref().is_some_and(|s| s.balanced)
    }
}

/// A steel spring of the project over the workspace.
#[derive(Debug, Clone)]
pub struct SteelCheck {
    pub spring: usize,
    /// Its wire over the workspace, its layout, and whether it stays zero-free-length; or why
    /// it cannot be laid out.
    pub placed: Result<(PulleyReport, Layout, bool), String>,
    /// The group's rate and the design's k, where they differ (an edit since it was fitted).
    pub rate_mismatch: Option<(f64, f64)>,
    /// Its zero-free-length range [F_i/k, F_max/k].
    pub zfl_range_m: [f64; 2],
}

impl SteelCheck {
    /// Laid out, and zero-free-length over the whole workspace.
    pub fn in_range(&self) -> bool {
        matches!(self.placed, Ok((_, _, true)))
    }
}

/// Every steel spring of `doc` laid out over its workspace.
pub fn steel_checks(doc: &Document) -> Vec<SteelCheck> {
    let design = doc.design();
    let coils = &doc.project().spring_coils;
    if coils.is_empty() {
        return Vec::new();
    }
    let poses = doc.workspace().poses(design.linkage().links() - 1);
    let mismatches = poise_core::coil::fit::rate_mismatches(design, coils);
    coils
        .iter()
        .map(|c| SteelCheck {
            spring: c.spring,
            placed: poise_core::coil::fit::placed(design, c, &poses).map_err(|e| e.to_string()),
            rate_mismatch: mismatches.iter().find(|m| m.0 == c.spring).map(|m| (m.1, m.2)),
            zfl_range_m: c.coil.zfl_range_m(),
        })
        .collect()
}

/// Why the editor marks an element, in words: red for the unmet design equations it takes part
/// in, purple for bands that leave their zero-free-length range.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    pub kind: MarkKind,
    pub text: String,
}

/// What a mark says.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkKind {
    /// In an unmet design equation (red).
    Unmet,
    /// Bands or a steel spring out of range (purple).
    OutOfRange,
    /// Worth knowing, not out of range: a stock spring's rate beside the design's k.
    Note,
}

impl LiveAnalysis {
    /// The marks of spring `j` (1-based) or of link `u` (`link = true`).
    pub fn marks(&self, index: usize, link: bool) -> Vec<Mark> {
        let mut out = Vec::new();
        let (Some(eqs), Some(summary)) = (&self.eqs, &self.summary) else { return out };
        let Some(linkage) = &self.linkage else { return out };
        let unmet: Vec<String> = eqs
            .equations()
            .iter()
            .zip(&summary.met)
            .filter(|(_, met)| !**met)
            .filter(|(e, _)| {
                let (a, b) = e.block;
                if link {
                    a == index || b == index
                } else {
                    linkage.springs().get(index.wrapping_sub(1)).is_some_and(|s| s.from <= a && b <= s.to)
                }
            })
            .map(|(e, _)| e.name())
            .collect();
        if !unmet.is_empty() {
            out.push(Mark {
                kind: MarkKind::Unmet,
                text: format!("red: in the unmet design equations {}", unmet.join(", ")),
            });
        }
        if !link && let Some(c) = self.bands.checks.iter().find(|c| c.spring == index && !c.within_zfls_range) {
            out.push(Mark {
                kind: MarkKind::OutOfRange,
                text: format!(
                    "purple: its bands stretch to {} over the workspace, outside their zero-free-length range {}",
                    Unit::Length.range(c.band_length_range_m[0], c.band_length_range_m[1]),
                    Unit::Length.range(c.zfls_range_m[0], c.zfls_range_m[1])
                ),
            });
        }
        if !link && let Some(c) = self.steel.checks.iter().find(|c| c.spring == index) {
            out.extend(steel_marks(c));
        }
        out
    }
}

/// Why a steel spring is marked, in words (nothing when it is in range at the design's rate).
pub fn steel_marks(c: &SteelCheck) -> Vec<Mark> {
    let mut out = Vec::new();
    let purple = |text| Mark { kind: MarkKind::OutOfRange, text };
    match &c.placed {
        Err(e) => out.push(purple(format!("purple: its steel spring cannot be laid out over the workspace: {e}"))),
        Ok((r, _, false)) => {
            let ext = [r.path_range_m[0] - r.offset_m, r.path_range_m[1] - r.offset_m];
            let mut why = Vec::new();
            if r.slack_poses > 0 {
                why.push(format!("its wire slackens at {} of {} poses", r.slack_poses, r.poses));
            }
            if r.overloaded_poses > 0 {
                why.push(format!("it is overloaded at {} of {} poses", r.overloaded_poses, r.poses));
            }
            let why = if why.is_empty() { String::new() } else { format!(": {}", why.join(", ")) };
            out.push(purple(format!(
                "purple: its steel spring's wire extends {} over the workspace, outside its zero-free-length range {}{why}",
                Unit::Length.range(ext[0], ext[1]),
                Unit::Length.range(c.zfl_range_m[0], c.zfl_range_m[1])
            )));
        }
        Ok(_) => {}
    }
    if let Some((rate, k)) = c.rate_mismatch.filter(|(_, k)| *k <= 0.0) {
        out.push(Mark {
            kind: MarkKind::OutOfRange,
            text: format!(
                "purple: k{} = {}, but its steel springs give {}: a steel spring needs k > 0 (make it ideal, or set k again)",
                c.spring,
                Unit::Stiffness.show(k),
                Unit::Stiffness.show(rate)
            ),
        });
    } else if let Some((rate, k)) = c.rate_mismatch {
        out.push(Mark {
            kind: MarkKind::Note,
            text: format!(
                "note: its steel springs give {}, not k{} = {} ({}): the design is balanced for k{}; take their rate as k{} and solve again, or pick a closer spring",
                Unit::Stiffness.show(rate),
                c.spring,
                Unit::Stiffness.show(k),
                Unit::Percent.signed((rate - k) / k),
                c.spring,
                c.spring
            ),
        });
    }
    out
}
