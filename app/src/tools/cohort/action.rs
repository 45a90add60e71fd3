//! What the cohort tool's panels ask of it: plain data, which the workbench's `Action` carries
//! (through [`crate::tools::actions::ToolAction`]) without depending on the tool.

/// What the Cohort window asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum CohortAction {
    Show(bool),
    Browse,
    File(String),
    Run,
}
