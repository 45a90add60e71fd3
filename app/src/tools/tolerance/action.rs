//! What the tolerance tool's panels ask of it: plain data, which the workbench's `Action` carries
//! (through [`crate::tools::actions::ToolAction`]) without depending on the tool.

/// What the Tolerance panel asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ToleranceAction {
    Run,
    Cancel,
}
