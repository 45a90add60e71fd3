//! The numerics under the kernel: exact polynomials over exact rationals, bounded least squares
//! (Levenberg–Marquardt), and a deterministic random generator.
//!
//! - [`poly`]: sparse multivariate polynomials; [`rational`]: exact rationals with a float fallback.
//! - [`lsq`]: linear and bounded non-linear least squares.
//! - [`rng`]: the deterministic generator for sampled checks.
//! - [`lanes`]: exp and ln in plain arithmetic, so that loops over many values vectorise.
//! - [`symbolic`]: big-rational polynomials, their GCD and rational functions (closed forms).

pub mod lanes;
pub mod lsq;
pub mod poly;
pub mod rational;
pub mod rng;
pub mod symbolic;
