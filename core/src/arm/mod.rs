//! The reference device: the arm support with two bi-articular springs.
//!
//! - [`design`]: its parameters, the two design equations, the linkage it builds and the
//!   adjustment for an arm of unknown mass.
//! - [`rig`]: the test rig, its readings and the ideal lines they are compared with.
//! - [`identify`]: the built prototype's parameters identified from its readings.

pub mod design;
pub mod identify;
pub mod rig;
