//! What the bands tool's panels ask of it: plain data, which the workbench's `Action` carries
//! (through [`crate::tools::actions::ToolAction`]) without depending on the tool.

use poise_core::bands::material::SpringBands;
use std::path::PathBuf;

/// What the Bands tab asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum BandsAction {
    /// Make the assignment being edited for spring j (from the inspector).
    ForSpring(usize),
    Import(PathBuf),
    Fit,
    Assign(SpringBands),
    RemoveMaterial(usize),
    RemoveAssignment(usize),
    /// Ask where to write the fitted curve (CSV), then write it.
    ExportCsv,
    WriteCsv(PathBuf),
    /// Ask where to draw the plots (PNG).
    ExportPng,
}
