#![doc = include_str!("../../README.md")]
//!
//! `poise-core` is the kernel: every number Poise reports, scriptable on its own, with no UI
//! dependency.
//!
//! # Crate layout
//! - [`balanced`]: the one rule: [`Balanced`], the project's design solved and verified, is
//!   what every analysis takes; [`Verification`] is the one verdict.
//! - [`linkage`]: the linkage and its balance ([`linkage::param`], [`linkage::model`],
//!   [`linkage::edit`], [`linkage::stiffness`], [`linkage::solve`](mod@linkage::solve), [`linkage::relations`], [`linkage::grow`], [`linkage::locus`],
//!   [`linkage::energy`], [`linkage::analysis`], [`linkage::pose`], [`linkage::synth`]).
//! - [`math`]: exact polynomials and rationals, least squares, the deterministic generator
//!   ([`math::poly`], [`math::rational`], [`math::lsq`], [`math::rng`]).
//! - [`bands`]: rubber bands from tensile record to material ([`bands::record`],
//!   [`bands::hyperelastic`], [`bands::cycles`], [`bands::zfls`], [`bands::characterise`],
//!   [`bands::material`]).
//! - [`coil`]: steel extension springs made zero-free-length by a wire and pulley: the
//!   textbook law, stresses and allowables, sizing, catalogues, the pulley's exact geometry and
//!   a design's spring realised ([`coil::fit`]).
//! - [`arm`]: the reference arm support ([`arm::design`]) and its test rig ([`arm::rig`]).
//! - [`subdivision`]: the schemes and their equivalence check ([`subdivision::scheme`]) and what
//!   a project stores, checked over the workspace ([`subdivision::spec`]).
//! - [`robust`]: designs that survive reality: the workspace metrics of a scenario
//!   ([`robust::metrics`]), constrained optimisation over the balanced family
//!   ([`robust::optimise`]), tolerance analysis ([`robust::tolerance`]) and the payload range
//!   ([`robust::payload`]).
//! - [`io`]: tabular imports ([`io::import`]), the project file ([`io::project`]), the bundled
//!   examples ([`io::examples`]).
//! - [`export`]: to the workshop and the report: the 1:1 drawing sheet as SVG and DXF, the band
//!   cut list, the SVG plot writer and the HTML design report.
//! - [`limits`]: plausible magnitudes; [`finite`]: the check that a result holds only finite
//!   numbers; [`error`]: the typed errors; [`units`]: numbers as a person reads them (one
//!   precision per unit).

pub mod arm;
pub mod balanced;
pub mod bands;
pub mod coil;
pub mod error;
pub mod export;
pub mod finite;
pub mod io;
pub mod limits;
pub mod linkage;
pub mod math;
pub mod robust;
pub mod subdivision;
pub mod units;

pub use balanced::{Balanced, Built, Verdict, Verification};
pub use error::{CoreError, Result};
pub use io::examples;
pub use io::project::Project;
pub use linkage::energy::{EnergyReport, PoseEnergy, PoseGeometry};
pub use linkage::model::{Design, Linkage, SpringPair};
pub use linkage::param::{Dimension, Param};
pub use linkage::solve::{SolveMethod, SolveOptions, SolveReport, SolveStatus, solve};
pub use linkage::stiffness::{DesignEquation, DesignEquations, Entry};
