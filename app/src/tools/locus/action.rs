//! What the locus tool's panels ask of it: plain data, which the workbench's `Action` carries
//! (through [`crate::tools::actions::ToolAction`]) without depending on the tool.

use poise_core::Param;
use poise_core::linkage::locus::LocusPoint;

/// What the Locus section and the canvas ask for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LocusAction {
    /// Add or remove a follower of the selected point.
    ToggleFollower(Param),
    /// A keep-balanced drag's frame: the point towards a position (m, its link's coordinates).
    DragBalanced(LocusPoint, [f64; 2]),
}
