//! The reference device: the arm support with two bi-articular springs.
//!
//! - [`design`]: its parameters, the two design equations, the linkage it builds and the
//!   adjustment for an arm of unknown mass.
//! - [`rig`]: the test rig, its readings and the ideal lines they are compared with.
//! - [`identify`]: the built prototype's parameters identified from its readings.
//! - [`patient`]: a person's arm from de Leva's anthropometric table, and the adjustment that
//!   balances it on a frame; [`cohort`]: a table of people against one frame.

pub mod cohort;
pub mod design;
pub mod identify;
pub mod patient;
pub mod rig;
