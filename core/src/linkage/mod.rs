//! The planar serial linkage and its balance: parameter names, the model and its edits, the
//! Cartesian stiffness matrix K_t with its design equations, solving them, the independent energy
//! check, the live analysis and sweeps, poses and the joint workspace, and synthetic linkages.
//!
//! - [`param`]: the parameter names of the method (`L2`, `m3`, `ax1`, `k1`, `g`, …) and their dimensions.
//! - [`model`]: the linkage topology and a design's values; [`edit`]: adding and removing links and springs.
//! - [`stiffness`]: K_t and the design equations as exact polynomials.
//! - [`solve`](mod@solve): solving for chosen unknowns, with diagnosis and verification.
//! - [`relations`]: the unknowns eliminated exactly, as reduced rational functions of the symbols.
//! - [`energy`]: the energy check from the geometry; [`analysis`]: the live balance summary and sweeps.
//! - [`pose`]: joint angles, link angles and the joint workspace with its sweep.
//! - [`locus`]: where a point may move while balance holds (point, curve or region); [`point`]:
//!   the points it is traced for; [`track`]: warm-started balanced moves (the keep-balanced drag).
//! - [`grow`]: the building block: a spring replaced by a new balanced link and two springs.
//! - [`synth`]: synthetic linkages for tests and benchmarks.

pub mod analysis;
pub mod edit;
pub mod energy;
pub mod grow;
pub mod locus;
pub mod model;
pub mod param;
pub mod point;
pub mod pose;
pub mod relations;
pub mod solve;
pub mod stiffness;
pub mod synth;
pub mod track;
