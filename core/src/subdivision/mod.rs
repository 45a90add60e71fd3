//! Subdivision: several real springs acting exactly as one virtual zero-free-length spring, so
//! that springs fit around a body.
//!
//! - [`scheme`]: the schemes (V, parallel, serial, X, hollow 3D rings) as a tree, their geometry
//!   and the force and energy equivalence check.
//! - [`spec`]: what a project stores (a spring's scheme, the limbs) and its check over the joint
//!   workspace.

pub mod scheme;
pub mod spec;
