//! Rubber bands as springs: a tensile record split into cycles, hyperelastic fits of a branch,
//! softening and relaxation over the cycles, the zero-free-length view, the whole
//! characterisation, and band materials with banded springs checked over the workspace.
//!
//! - [`record`]: the band's geometry, the tensile record and its segments.
//! - [`hyperelastic`]: the models P(λ) and their fit; [`cycles`]: softening and Prony relaxation.
//! - [`zfls`]: the best zero-free-length line; [`characterise`]: a record's whole characterisation.
//! - [`material`]: band materials and banded springs over the workspace.
//! - [`plots`]: what a material's plots show (the Bands tab's and the report's).

pub mod characterise;
pub mod cycles;
pub mod hyperelastic;
pub mod material;
pub mod plots;
pub mod record;
pub mod zfls;
