//! Poses of a linkage: relative joint angles and absolute link angles, and the joint workspace
//! (a range per joint, the reference pose, the sweep over it) that the band checks, the
//! subdivisions' checks and their drawings share.

use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result};

/// The joint workspace: a range for each joint J1..J(n−1) (the angle of link i+1 relative to link
/// i, rad; empty: full turns), the reference pose the trees are built in (relative joint angles;
/// empty: all zero) and how many steps per joint the sweep takes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Workspace {
    #[serde(default)]
    pub joint_ranges_rad: Vec<[f64; 2]>,
    #[serde(default)]
    pub reference_pose_rad: Vec<f64>,
    #[serde(default = "default_steps")]
    pub steps: usize,
}

fn default_steps() -> usize {
    25
}

impl Default for Workspace {
    fn default() -> Self {
        Workspace { joint_ranges_rad: Vec::new(), reference_pose_rad: Vec::new(), steps: default_steps() }
    }
}

/// Absolute link angles (rad) of links 2..n from the relative joint angles φ1..φ(n−1)
/// (φ_i: link i+1 relative to link i; link 1 is at 0).
pub fn pose_from_joint_angles(joint_angles_rad: &[f64]) -> Vec<f64> {
    let mut acc = 0.0;
    joint_angles_rad
        .iter()
        .map(|phi| {
            acc += phi;
            acc
        })
        .collect()
}

/// Absolute link angles to relative joint angles (the inverse of [`pose_from_joint_angles`]).
pub fn joint_angles(pose: &[f64]) -> Vec<f64> {
    pose.iter().enumerate().map(|(i, a)| if i == 0 { *a } else { a - pose[i - 1] }).collect()
}

impl Workspace {
    pub fn validate(&self, joints: usize) -> Result<()> {
        let bad = |m: String| Err(CoreError::Subdivision(format!("workspace: {m}")));
        if !self.joint_ranges_rad.is_empty() && self.joint_ranges_rad.len() != joints {
            return bad(format!("{} joint ranges for a linkage with {joints} joints", self.joint_ranges_rad.len()));
        }
        for (i, r) in self.joint_ranges_rad.iter().enumerate() {
            if !(r[0].is_finite() && r[1].is_finite() && r[0] <= r[1]) {
                return bad(format!("the range of J{} must be two finite angles, low first", i + 1));
            }
            // Wider than a few turns is a typo (and would lose the angles' precision).
            if r[0].abs() > 100.0 || r[1].abs() > 100.0 {
                return bad(format!(
                    "the range of J{} ({} to {} rad) reaches beyond ±100 rad (16 turns)",
                    i + 1,
                    crate::limits::show(r[0]),
                    crate::limits::show(r[1])
                ));
            }
        }
        if !self.reference_pose_rad.is_empty() && self.reference_pose_rad.len() != joints {
            return bad(format!("a reference pose of {} angles for {joints} joints", self.reference_pose_rad.len()));
        }
        if self.reference_pose_rad.iter().any(|a| !(a.is_finite() && a.abs() <= 100.0)) {
            return bad("the reference pose must be finite angles within ±100 rad".into());
        }
        if !(2..=1000).contains(&self.steps) {
            return bad(format!("2 to 1000 steps per joint, got {}", self.steps));
        }
        Ok(())
    }

    /// The range of joint `i` (0-based).
    pub fn range(&self, i: usize) -> [f64; 2] {
        self.joint_ranges_rad.get(i).copied().unwrap_or([-std::f64::consts::PI, std::f64::consts::PI])
    }

    /// The reference pose as absolute link angles.
    pub fn reference_pose(&self, joints: usize) -> Vec<f64> {
        let rel: Vec<f64> = (0..joints).map(|i| self.reference_pose_rad.get(i).copied().unwrap_or(0.0)).collect();
        pose_from_joint_angles(&rel)
    }

    /// The sweep, as absolute link angles: a grid over the joint ranges with `steps` per joint
    /// (fewer when there are many joints) while it stays within [`MAX_SWEEP_POSES`]; beyond
    /// that (a dozen joints and more), that many poses drawn at random in the ranges
    /// (deterministic).
    pub fn poses(&self, joints: usize) -> Vec<Vec<f64>> {
        if joints == 0 {
            return vec![Vec::new()];
        }
        let cap = (MAX_SWEEP_POSES as f64).powf(1.0 / joints as f64).floor() as usize;
        let steps = self.steps.min(cap).max(2);
        let total = (steps as f64).powi(joints as i32);
        if total > MAX_SWEEP_POSES as f64 {
            let mut rng = crate::math::rng::Rng::new(0x5eed);
            return (0..MAX_SWEEP_POSES)
                .map(|_| {
                    let rel: Vec<f64> = (0..joints)
                        .map(|j| {
                            let r = self.range(j);
                            rng.range(r[0], r[1])
                        })
                        .collect();
                    pose_from_joint_angles(&rel)
                })
                .collect();
        }
        (0..total as usize)
            .map(|mut idx| {
                let rel: Vec<f64> = (0..joints)
                    .map(|j| {
                        let s = idx % steps;
                        idx /= steps;
                        let r = self.range(j);
                        r[0] + (r[1] - r[0]) * s as f64 / (steps - 1) as f64
                    })
                    .collect();
                pose_from_joint_angles(&rel)
            })
            .collect()
    }
}

/// Most poses in a workspace sweep.
pub const MAX_SWEEP_POSES: usize = 4096;
