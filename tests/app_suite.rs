//! The workbench's integration tests, one test binary (one link against the GUI stack) with a
//! module per subject: the CLI's commands, the window's snapshots and interactions, hardening,
//! the reproducers of outside trials and the fuzz corpus. Run one subject with
//! `cargo test -p poise-app --all-features --test app_suite gui::`. (Two are binaries of their
//! own: `undo_memory` counts the heap with a global allocator, so nothing else may run beside
//! it; `fuzz_corpus` replays CLI inputs from the repository root, its working directory.)

#![allow(clippy::unwrap_used, clippy::panic)]

/// Test helpers shared by the subjects (`tests/support/`).
mod support {
    pub mod band_records;
    pub mod gui;
    pub mod shared_data;
}

mod cli;
mod design_space_cli;
mod export_cli;
mod gui;
mod hardening;
mod one_design;
mod repro;
mod robust_cli;
