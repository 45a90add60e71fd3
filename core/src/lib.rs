#![doc = include_str!("../../README.md")]
//!
//! # Crate layout
//! - [`param`]: the parameter names of the method (`L2`, `m3`, `ax1`, `k1`, `g`, ...).
//! - [`model`]: the linkage topology and a design's values.
//! - [`derive`]: K_t and the design equations as exact polynomials ([`poly`]).
//! - [`solve`](mod@solve): solving for chosen unknowns, with diagnosis and verification.
//! - [`energy`]: the independent energy check from the geometry.
//! - [`project`]: the versioned project file; [`examples`]: the bundled examples.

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
