//! Files in and out: tabular test data as testers export it, the versioned project file, and the
//! bundled examples.
//!
//! - [`fs`]: bounded reads of regular files and atomic writes; [`import`]: tabular data in every locale's shape; [`project`]: the project file;
//!   [`examples`]: the bundled examples.

pub mod examples;
pub mod fs;
pub mod import;
pub mod project;
