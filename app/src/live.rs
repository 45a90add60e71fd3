//! The live analysis of the open design: a plain data struct computed by `poise-core` after
//! every edit or pose change, then drawn by the panels (which compute no physics).

use std::time::{Duration, Instant};

use poise_core::linkage::analysis::{BalanceSummary, EnergySweep, balance_summary, energy_sweep};
use poise_core::linkage::pose::pose_from_joint_angles;
use poise_core::{DesignEquations, Linkage, PoseGeometry, SolveOptions};

use crate::document::Document;

/// Poses of the banded-spring workspace sweep.
pub const BAND_POSES: usize = 2000;

/// Samples of the energy plot over a full turn.
pub const SWEEP_SAMPLES: usize = 361;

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
    pub band_checks: Vec<poise_core::bands::material::BandCheck>,
    /// Why the band check could not run.
    pub band_error: Option<String>,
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
            band_checks: Vec::new(),
            band_error: None,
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
            self.band_error = None;
            self.band_checks = if doc.spring_bands().is_empty() {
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
                    self.band_error = Some(e.to_string());
                    Vec::new()
                })
            };
        }
        self.pose_rad = pose_from_joint_angles(joint_angles_rad);
        self.geometry = design.geometry(&self.pose_rad);
        self.sweep_joint = sweep_joint;
        self.sweep = energy_sweep(design, joint_angles_rad, sweep_joint, SWEEP_SAMPLES);
        self.compute_time = t0.elapsed();
        self.key = Some(key);
    }

    pub fn balanced(&self) -> bool {
        self.summary.as_ref().is_some_and(|s| s.balanced)
    }
}

/// Why the editor marks an element, in words: red for the unmet design equations it takes part
/// in, purple for bands that leave their zero-free-length range.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// `true`: bands out of range (purple); `false`: unmet equations (red).
    pub bands: bool,
    pub text: String,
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
            out.push(Mark { bands: false, text: format!("red: in the unmet design equations {}", unmet.join(", ")) });
        }
        if !link && let Some(c) = self.band_checks.iter().find(|c| c.spring == index && !c.within_zfls_range) {
            out.push(Mark {
                bands: true,
                text: format!(
                    "purple: its bands stretch to {:.1}–{:.1} mm over the workspace, outside their zero-free-length range {:.1}–{:.1} mm",
                    c.band_length_range_m[0] * 1e3,
                    c.band_length_range_m[1] * 1e3,
                    c.zfls_range_m[0] * 1e3,
                    c.zfls_range_m[1] * 1e3
                ),
            });
        }
        out
    }
}
