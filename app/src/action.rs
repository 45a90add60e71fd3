//! What a panel asks the workbench to do ([`Action`]), and the small vocabularies actions speak:
//! tabs, panels, what a chosen file is for, the answers to "save changes?". Panels and menus
//! push actions; only the workbench applies them, so this module depends on neither.

use std::path::PathBuf;

use crate::commands::Command;
use crate::tools::actions::ToolAction;
use crate::view::Selection;
pub use crate::view::Tab;
use poise_core::Param;

/// What a panel asks the workbench to do.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    Command(Command),
    /// One undo step.
    SetParam(Param, f64),
    /// Part of a drag: applied now, one undo step when the drag ends.
    Preview(Param, f64),
    SetUnknown(Param, bool),
    Select(Selection),
    /// Relative joint angle φ_i in degrees.
    SetJoint(usize, f64),
    SetSweepJoint(usize),
    AddSpring(usize, usize),
    RemoveSpring(usize),
    OpenPath(PathBuf),
    /// Save the project to a path.
    SaveTo(PathBuf),
    /// An arm parameter (SI) changed in the arm form: the linkage follows.
    SetArm(poise_core::arm::design::ArmParam, f64),
    SolveArm(Vec<poise_core::arm::design::ArmParam>),
    /// Fit the arm support to a person, adjusting d with b or c (one undo step).
    FitPatient(Box<(poise_core::arm::patient::Patient, poise_core::arm::patient::AdjustPair)>),
    /// Draw a panel offscreen into a PNG file.
    ExportPanelPng(PanelKind, PathBuf),
    /// A tool's own action (see [`crate::tools`]).
    Tool(ToolAction),
    /// Part of a drag that keeps balance: the point goes to `target_m` (in its link's frame, m)
    /// and its followers re-solve (the tool that keeps balance takes it).
    DragBalanced(poise_core::linkage::locus::LocusPoint, [f64; 2]),
    /// Pick a file for a purpose (native dialog, else Poise's own browser).
    Browse(FilePurpose),
    /// The file browser's choice.
    FileChosen(FilePurpose, PathBuf),
    FileCancelled,
    /// The answer to "save changes?" for the pending action.
    AnswerUnsaved(UnsavedAnswer),
    /// The Add spring dialog's state (`None`: closed).
    SetAddSpring(Option<(usize, usize)>),
    /// Show or hide a panel or the grid (View menu).
    ShowPanel(PanelToggle, bool),
    /// Close the help (`false`) or the About window (`true`).
    CloseWindow(bool),
}

/// The answers to "save changes?".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnsavedAnswer {
    Save,
    Discard,
    Cancel,
}

/// What the View menu shows or hides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelToggle {
    Parameters,
    Inspector,
    Equations,
    Energy,
    Grid,
}

/// Which part of the window to draw (for `poise render --panel`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PanelKind {
    All,
    Editor,
    Equations,
    Energy,
    Parameters,
    Bands,
    Measurements,
    /// The Subdivision tab (outline, editor, cross-section and 3D view).
    Subdivision,
    Section,
    #[value(name = "view3d")]
    View3d,
}

/// An action waiting for the answer to "save changes?".
#[derive(Debug, Clone, PartialEq)]
pub enum Pending {
    New,
    Open(PathBuf),
    Close,
}

/// What a chosen file is for: the browser's title, verb and file endings, and the action the
/// chosen path becomes. The workbench's own are here; each tool declares its own.
#[derive(Clone, Copy)]
pub struct FilePurpose {
    pub title: &'static str,
    /// The button's word.
    pub verb: &'static str,
    /// The file endings listed (empty: every file).
    pub extensions: &'static [&'static str],
    /// Whether the file is written (so it need not exist).
    pub writes: bool,
    /// The name offered for a file written.
    pub file_name: &'static str,
    /// What the chosen path becomes.
    pub then: fn(PathBuf) -> Action,
}

impl FilePurpose {
    pub const OPEN_PROJECT: FilePurpose = FilePurpose {
        title: "Open project",
        verb: "Open",
        extensions: &["json"],
        writes: false,
        file_name: "",
        then: Action::OpenPath,
    };
    pub const SAVE_PROJECT: FilePurpose = FilePurpose {
        title: "Save project as",
        verb: "Save",
        extensions: &["json"],
        writes: true,
        file_name: "",
        then: Action::SaveTo,
    };
}

/// Purposes are told apart by their titles.
impl PartialEq for FilePurpose {
    fn eq(&self, other: &Self) -> bool {
        self.title == other.title
    }
}

impl Eq for FilePurpose {}

impl std::fmt::Debug for FilePurpose {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "FilePurpose({:?})", self.title)
    }
}
