//! What the subdivision tool's panels ask of it: plain data, which the workbench's `Action` carries
//! (through [`crate::tools::actions::ToolAction`]) without depending on the tool.

use crate::undo::SubdivisionState;

/// What the Subdivision tab asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum SubdivisionAction {
    /// Subdivisions, limbs or workspace changed (label, new state).
    Set(String, Box<SubdivisionState>),
}
