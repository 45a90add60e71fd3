//! What the optimise tool's panels ask of it: plain data, which the workbench's `Action` carries
//! (through [`crate::tools::actions::ToolAction`]) without depending on the tool.

/// What the Optimise window asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OptimiseAction {
    /// Open or close the window.
    Show(bool),
    Run,
    Cancel,
    /// Make the design the optimised one (one undo step).
    Apply,
}
