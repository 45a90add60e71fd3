//! What the payload tool's panels ask of it: plain data, which the workbench's `Action` carries
//! (through [`crate::tools::actions::ToolAction`]) without depending on the tool.

/// What the Payload panel asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PayloadAction {
    Run,
    Cancel,
}
