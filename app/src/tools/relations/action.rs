//! What the relations tool's panels ask of it: plain data, which the workbench's `Action` carries
//! (through [`crate::tools::actions::ToolAction`]) without depending on the tool.

/// What the Relations window asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RelationsAction {
    /// Open or close the window.
    Show(bool),
    /// Eliminate the document's unknowns (on a worker thread).
    Compute,
    /// Show (`Some`) or hide a relation's inputs.
    Pick(Option<usize>),
}
