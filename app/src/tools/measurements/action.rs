//! What the measurements tool's panels ask of it: plain data, which the workbench's `Action` carries
//! (through [`crate::tools::actions::ToolAction`]) without depending on the tool.

use std::path::PathBuf;

/// What the Measurements tab asks for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MeasureAction {
    Import(PathBuf),
    Recompute,
    /// Ask where to write the comparison (CSV), then write it.
    ExportCsv,
    WriteCsv(PathBuf),
    /// Ask where to draw the plots (PNG).
    ExportPng,
    /// Identify the prototype from the imported rig readings.
    IdentifyRun,
    IdentifyCancel,
    /// The project becomes the identified prototype, re-balanced (one undo step).
    IdentifyApply,
}
