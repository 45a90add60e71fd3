//! The kernel's integration tests, one test binary (one link) with a module per subject: the
//! paper's examples, the solver's properties, bands, springs, the arm and its patients, the
//! rig, subdivision, robustness, the exports and the structure checks. Run one subject with
//! `cargo test -p poise-core --test core_suite bands::`.

#![allow(clippy::unwrap_used, clippy::panic)]

/// Test helpers shared by the subjects (`tests/support/`).
mod support {
    pub mod band_records;
    pub mod shared_data;
}

mod arm;
mod bands;
mod coil;
mod design_space;
mod export;
mod identify;
mod paper1;
mod patient;
mod rig;
mod robust;
mod solver_properties;
mod structure;
mod subdivide;
mod tolerance_kernel;
