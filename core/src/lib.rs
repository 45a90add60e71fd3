#![doc = include_str!("../../README.md")]
//!
//! # Crate layout
//! - [`param`]: the parameter names of the method (`L2`, `m3`, `ax1`, `k1`, `g`, …) and their dimensions.
//! - [`model`]: the linkage topology and a design's values; [`edit`]: adding and removing links and springs.
//! - [`derive`](mod@derive): K_t and the design equations as exact polynomials ([`poly`] over [`rational`]).
//! - [`solve`](mod@solve): solving for chosen unknowns, with diagnosis and verification.
//! - [`energy`]: the independent energy check from the geometry; [`analysis`]: the live balance summary and sweeps.
//! - [`pose`]: joint angles, link angles and the joint workspace with its sweep.
//! - [`synth`]: synthetic linkages for tests and benchmarks; [`rng`]: the deterministic generator.
//! - [`import`]: tabular test data as testers export it, in every locale; [`limits`]: plausible magnitudes.
//! - [`band`]: tensile records, hyperelastic fits, softening, relaxation, the ZFLS view; [`fit`]: least squares.
//! - [`material`]: band materials and banded springs checked over the workspace.
//! - [`arm`]: the reference arm support's design equations and adjustment; [`rig`]: its test rig.
//! - [`subdivide`]: the subdivision schemes and their equivalence check; [`subdivision`]: what a project stores, checked over the workspace.
//! - [`project`]: the versioned project file; [`examples`]: the bundled examples.
//! - [`finite`]: the check that a reported result holds only finite numbers; [`error`]: the typed errors.

pub mod analysis;
pub mod arm;
pub mod band;
pub mod derive;
pub mod edit;
pub mod energy;
pub mod error;
pub mod examples;
pub mod finite;
pub mod fit;
pub mod import;
pub mod limits;
pub mod material;
pub mod model;
pub mod param;
pub mod poly;
pub mod pose;
pub mod project;
pub mod rational;
pub mod rig;
pub mod rng;
pub mod solve;
pub mod subdivide;
pub mod subdivision;
pub mod synth;

pub use derive::{DesignEquation, DesignEquations, Entry};
pub use energy::{EnergyReport, PoseEnergy, PoseGeometry};
pub use error::{CoreError, Result};
pub use model::{Design, Linkage, SpringPair};
pub use param::{Dimension, Param};
pub use project::Project;
pub use solve::{SolveMethod, SolveOptions, SolveReport, SolveStatus, solve};
