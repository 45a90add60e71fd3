//! What the steel tool's panels ask of it: plain data, which the workbench's `Action` carries
//! (through [`crate::tools::actions::ToolAction`]) without depending on the tool.

/// What the Steel springs tab and the inspector ask for.
#[derive(Debug, Clone, PartialEq)]
pub enum SteelAction {
    /// Show spring j.
    Show(usize),
    /// Find candidates for the shown spring.
    Search,
    /// Realise the shown spring by candidate i of the last search.
    Pick(usize),
    /// Make spring j ideal again (its steel spring, bands or subdivision go).
    MakeIdeal(usize),
    /// Browse for a catalogue file.
    BrowseCatalogue,
    /// Use this catalogue file.
    Catalogue(String),
    /// From the inspector: realise spring j as a steel spring (show it and search).
    RealiseAsSteel(usize),
}
