//! The reference device: the arm support with two bi-articular springs.
//!
//! - [`design`]: its parameters, the two design equations, the linkage it builds and the
//!   adjustment for an arm of unknown mass.
//! - [`rig`]: the test rig, its readings and the ideal lines they are compared with.

pub mod design;
pub mod rig;
