//! Live analysis of a design, for the workbench and for scripts: which equations are met,
//! which links and springs are unbalanced, and the energy along one joint's full turn.

use crate::linkage::energy::EnergyReport;
use crate::linkage::model::Design;
use crate::linkage::pose::pose_from_joint_angles;
use crate::linkage::stiffness::DesignEquations;

/// The balance of a design at its current values.
#[derive(Debug, Clone, PartialEq)]
pub struct BalanceSummary {
    /// Residual of every design equation (N·m), in the equations' order.
    pub residuals: Vec<f64>,
    /// Whether each equation is met (|residual| within tolerance of its terms).
    pub met: Vec<bool>,
    /// Largest |residual| (N·m).
    pub max_residual: f64,
    /// The independent energy check.
    pub energy: EnergyReport,
    /// Every equation met and the energy check passed.
    pub balanced: bool,
    /// Per link 1..n (index u − 1): the link takes part in an unmet equation.
    pub unbalanced_links: Vec<bool>,
    /// Per spring: the spring contributes to an unmet equation's block.
    pub unbalanced_springs: Vec<bool>,
}

/// Residuals, the energy check and the links and springs involved in unmet equations.
pub fn balance_summary(eqs: &DesignEquations, design: &Design, rel_tol: f64) -> BalanceSummary {
    let judged = crate::linkage::solve::judge_equations(eqs, design.values(), rel_tol);
    let met: Vec<bool> = judged.iter().map(|j| j.met).collect();
    let energy = design.energy_check();
    let linkage = design.linkage();
    let mut unbalanced_links = vec![false; linkage.links()];
    let mut unbalanced_springs = vec![false; linkage.springs().len()];
    for (e, ok) in eqs.equations().iter().zip(&met) {
        if *ok {
            continue;
        }
        let (a, b) = e.block;
        // The fixed world is never "unbalanced"; the moving links of the block are.
        for l in [a, b] {
            if l >= 2 {
                unbalanced_links[l - 1] = true;
            }
        }
        for (j, s) in linkage.springs().iter().enumerate() {
            if s.from <= a && b <= s.to {
                unbalanced_springs[j] = true;
            }
        }
    }
    let balanced = met.iter().all(|m| *m) && energy.balanced;
    BalanceSummary {
        max_residual: judged.iter().map(|j| j.residual.abs()).fold(0.0, f64::max),
        residuals: judged.iter().map(|j| j.residual).collect(),
        met,
        energy,
        balanced,
        unbalanced_links,
        unbalanced_springs,
    }
}

/// Energy and residual torque along one joint's full turn.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EnergySweep {
    /// The swept joint's angle (rad), relative to its proximal link, −π..π.
    pub angle_rad: Vec<f64>,
    pub spring_j: Vec<f64>,
    pub gravity_j: Vec<f64>,
    pub total_j: Vec<f64>,
    /// Residual torque at the swept joint (N·m).
    pub torque_nm: Vec<f64>,
}

/// Sweeps joint `joint` (1-based, J1..J(n−1)) through a full turn with the other joints at
/// `joint_angles_rad`, computing the energies from the geometry.
pub fn energy_sweep(design: &Design, joint_angles_rad: &[f64], joint: usize, samples: usize) -> EnergySweep {
    let n_joints = design.linkage().links() - 1;
    let mut out = EnergySweep::default();
    if joint == 0 || joint > n_joints || joint_angles_rad.len() != n_joints {
        return out;
    }
    let samples = samples.max(2);
    let mut phi = joint_angles_rad.to_vec();
    for s in 0..samples {
        let a = -std::f64::consts::PI + std::f64::consts::TAU * s as f64 / (samples - 1) as f64;
        phi[joint - 1] = a;
        let pose = pose_from_joint_angles(&phi);
        let e = design.pose_energy(&pose);
        out.angle_rad.push(a);
        out.spring_j.push(e.spring_j);
        out.gravity_j.push(e.gravity_j);
        out.total_j.push(e.total_j());
        out.torque_nm.push(design.joint_torques(&pose)[joint - 1]);
    }
    out
}
