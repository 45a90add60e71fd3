//! What the export tool's panels ask of it: plain data, which the workbench's `Action` carries
//! (through [`crate::tools::actions::ToolAction`]) without depending on the tool.

use std::path::PathBuf;

/// What File › Export asks for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ExportAction {
    /// Ask where to write it.
    Ask(ExportKind),
    /// Write it to a path, in the background.
    Write(ExportKind, PathBuf),
}
/// What an export writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportKind {
    Svg,
    Dxf,
    CutList,
    Report,
}
