//! The live analysis of the open design: a plain data struct computed by `poise-core` after
//! every edit or pose change, then drawn by the panels (which compute no physics).

use std::time::{Duration, Instant};

use poise_core::analysis::{BalanceSummary, EnergySweep, balance_summary, energy_sweep, pose_from_joint_angles};
use poise_core::{DesignEquations, Linkage, PoseGeometry, SolveOptions};

use crate::document::Document;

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
        if let Some(eqs) = &self.eqs {
            self.summary = Some(balance_summary(eqs, design, SolveOptions::default().residual_rel_tol));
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
