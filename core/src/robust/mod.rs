//! Designs that survive reality. A balanced design on paper is one member of a family; these
//! tools find the member that keeps the bands in range and clears the body
//! ([`optimise`]), say how a built one scatters from the workshop's tolerances
//! ([`tolerance`]), and what adjustment re-balances each payload ([`payload`]). They share a
//! [`Scenario`] (the design, its followers, bands, subdivisions, limbs and workspace) and its
//! workspace [`metrics`].

pub mod kernel;
pub mod metrics;
pub mod optimise;
pub mod payload;
pub mod tolerance;

use crate::balanced::{Balanced, Built};
use crate::bands::material::{Material, SpringBands};
use crate::error::{CoreError, Result};
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::linkage::pose::Workspace;
use crate::linkage::solve::{SolveOptions, SolveStatus, solve};
use crate::linkage::stiffness::DesignEquations;
use crate::subdivision::spec::{Limb, SubdivisionSpec};

/// Poses of the energy check of each candidate (a search evaluates thousands); the answer is
/// re-checked with the full check.
pub const CANDIDATE_ENERGY_POSES: usize = 64;

/// Everything the robustness tools look at: the design and the parameters re-solved to keep it
/// balanced (the followers: the project's unknowns), the bands its springs are made of, its
/// subdivided springs with the limb they must clear, and the joint workspace.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub design: Design,
    pub followers: Vec<Param>,
    pub materials: Vec<Material>,
    pub spring_bands: Vec<SpringBands>,
    pub subdivisions: Vec<SubdivisionSpec>,
    pub limbs: Vec<Limb>,
    pub workspace: Workspace,
    /// Springs realised as steel springs behind a wire and pulley (their own law).
    pub spring_coils: Vec<crate::coil::fit::SpringCoil>,
    /// The project's own wire materials (beside the bundled ones).
    pub wires: Vec<crate::coil::Wire>,
    eqs: DesignEquations,
}

impl Scenario {
    /// The scenario of a balanced project: its balanced design, its unknowns as the followers,
    /// its workspace (or full turns of every joint where it sets none).
    pub fn from_balanced(b: &Balanced) -> Result<Scenario> {
        Scenario::from_built(b)
    }

    /// [`Scenario::from_balanced`] of a design as documented: a design as built
    /// ([`Built::as_stored`]) has no followers, and its spread is about its own imbalance (a
    /// tolerance report says so: `nominal_not_balanced`).
    pub fn from_built(b: &Built) -> Result<Scenario> {
        let p = b.project();
        let design = b.design().clone();
        let followers = b.unknowns().to_vec();
        p.validate_bands()?;
        p.validate_subdivisions()?;
        let workspace = p.workspace.clone().unwrap_or_default();
        workspace.validate(design.linkage().links() - 1)?;
        Ok(Scenario::new(design, followers)
            .with_bands(p.materials.clone(), p.spring_bands.clone())
            .with_subdivisions(p.subdivisions.clone(), p.limbs.clone())
            .with_coils(p.spring_coils.clone())
            .with_wires(p.wires.clone())
            .with_workspace(workspace))
    }

    /// A design with its followers; no bands, subdivisions or limbs; full turns of every joint.
    pub fn new(design: Design, followers: Vec<Param>) -> Scenario {
        let eqs = DesignEquations::derive(design.linkage());
        Scenario {
            design,
            followers,
            materials: Vec::new(),
            spring_bands: Vec::new(),
            subdivisions: Vec::new(),
            limbs: Vec::new(),
            workspace: Workspace::default(),
            spring_coils: Vec::new(),
            wires: Vec::new(),
            eqs,
        }
    }

    pub fn with_bands(mut self, materials: Vec<Material>, spring_bands: Vec<SpringBands>) -> Scenario {
        self.materials = materials;
        self.spring_bands = spring_bands;
        self
    }

    pub fn with_subdivisions(mut self, subdivisions: Vec<SubdivisionSpec>, limbs: Vec<Limb>) -> Scenario {
        self.subdivisions = subdivisions;
        self.limbs = limbs;
        self
    }

    pub fn with_coils(mut self, spring_coils: Vec<crate::coil::fit::SpringCoil>) -> Scenario {
        self.spring_coils = spring_coils;
        self
    }

    pub fn with_wires(mut self, wires: Vec<crate::coil::Wire>) -> Scenario {
        self.wires = wires;
        self
    }

    pub fn with_workspace(mut self, workspace: Workspace) -> Scenario {
        self.workspace = workspace;
        self
    }

    pub fn with_followers(mut self, followers: Vec<Param>) -> Result<Scenario> {
        for f in &followers {
            self.design.linkage().require_var(*f)?;
        }
        self.followers = followers;
        Ok(self)
    }

    pub fn equations(&self) -> &DesignEquations {
        &self.eqs
    }

    /// The workspace with `steps` per joint (its ranges and reference pose kept).
    pub fn workspace_with_steps(&self, steps: usize) -> Workspace {
        Workspace { steps: steps.max(2), ..self.workspace.clone() }
    }

    /// `design` with the followers re-solved (from their values in `design`), verified by the
    /// equations and an energy check of `energy_poses` poses; `None` when not solved. With no
    /// followers: `design` itself when it is balanced.
    pub fn balanced(&self, design: &Design, energy_poses: usize, max_starts: usize) -> Option<Design> {
        if self.followers.is_empty() {
            let e = design.energy_check_with(energy_poses, 0x005e_edb4_1ace);
            return e.balanced.then(|| design.clone());
        }
        let opts = SolveOptions {
            guess: self.followers.iter().map(|f| (*f, design.get(*f))).collect(),
            max_starts,
            energy_poses,
            ..SolveOptions::default()
        };
        let r = solve(&self.eqs, design, &self.followers, &opts).ok()?;
        (r.status == SolveStatus::Solved).then_some(r.design)
    }
}

/// Spring `spring` made of bands of `material` sized to it: as many bands as match its
/// stiffness with the material's zero-free-length stiffness, and a mount offset (a cable:
/// negative, the band shorter than the spring) that puts the shortest band length over
/// `workspace` a fraction `into_range` into the material's zero-free-length range.
pub fn size_bands(
    design: &Design,
    workspace: &Workspace,
    spring: usize,
    material: &Material,
    into_range: f64,
) -> Result<SpringBands> {
    let joints = design.linkage().links() - 1;
    design.linkage().require_var(Param::K(spring))?;
    let z = material
        .result
        .as_ref()
        .and_then(|c| c.zfls.as_ref())
        .ok_or_else(|| CoreError::Fit(format!("material `{}` is not fitted", material.name)))?;
    let mut shortest = f64::INFINITY;
    for pose in workspace.poses(joints) {
        let (a, b) = design.geometry(&pose).springs[spring - 1];
        shortest = shortest.min(((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt());
    }
    let bands = (design.get(Param::K(spring)) / z.zfls_k).round();
    if !(1.0..=1e5).contains(&bands) {
        return Err(CoreError::Fit(format!(
            "spring {spring}: {bands} bands of `{}` match its stiffness",
            material.name
        )));
    }
    Ok(SpringBands {
        spring,
        material: material.name.clone(),
        bands: bands as u32,
        mount_offset_m: z.range[0] + into_range * (z.range[1] - z.range[0]) - shortest,
    })
}

/// Whether `bounds` (SI) suit `param` of `design`: one of its parameters, finite LO < HI, each
/// of a plausible magnitude for the parameter's dimension.
pub fn check_bounds(design: &Design, param: Param, bounds: [f64; 2]) -> Result<()> {
    design.linkage().require_var(param)?;
    let [lo, hi] = bounds;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(CoreError::Optimise(format!("{param}: the bounds {lo} to {hi} must be finite with LO < HI")));
    }
    crate::limits::check_magnitude(&param.to_string(), lo, param.dimension().into())?;
    crate::limits::check_magnitude(&param.to_string(), hi, param.dimension().into())?;
    Ok(())
}
