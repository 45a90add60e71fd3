//! What a panel asks the workbench to do ([`Action`]), and the small vocabularies actions speak:
//! tabs, panels, what a chosen file is for, the answers to "save changes?". Panels and menus
//! push actions; only the workbench applies them, so this module depends on neither.

use std::path::PathBuf;

use crate::commands::Command;
use crate::undo::SubdivisionState;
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
    BandsImport(PathBuf),
    BandsFit,
    BandsAssign(poise_core::bands::material::SpringBands),
    BandsRemoveMaterial(usize),
    BandsRemoveAssignment(usize),
    BandsExportCsv,
    BandsExportPng,
    /// An arm parameter (SI) changed in the arm form: the linkage follows.
    SetArm(poise_core::arm::design::ArmParam, f64),
    SolveArm(Vec<poise_core::arm::design::ArmParam>),
    MeasureImport(PathBuf),
    MeasureRecompute,
    MeasureExportCsv,
    MeasureExportPng,
    /// Subdivisions, limbs or workspace changed in the Subdivision tab (label, new state).
    SetSubdivision(String, Box<SubdivisionState>),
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
    /// Open or close the Relations window.
    ShowRelations(bool),
    /// Eliminate the document's unknowns (on a worker thread).
    ComputeRelations,
    /// Add or remove a follower of the selected point.
    ToggleFollower(Param),
    /// A keep-balanced drag's frame: the point towards a position (m, its link's coordinates).
    DragBalanced(poise_core::linkage::locus::LocusPoint, [f64; 2]),
    /// Show (`Some`) or hide a relation's inputs in the Relations window.
    PickRelation(Option<usize>),
    /// Open or close the Optimise window.
    ShowOptimise(bool),
    OptimiseRun,
    OptimiseCancel,
    /// Make the design the optimised one (one undo step).
    OptimiseApply,
    ToleranceRun,
    ToleranceCancel,
    PayloadRun,
    PayloadCancel,
    /// Identify the prototype from the imported rig readings (Measurements tab).
    IdentifyRun,
    IdentifyCancel,
    /// The project becomes the identified prototype, re-balanced (one undo step).
    IdentifyApply,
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

/// What the chosen file is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FilePurpose {
    OpenProject,
    SaveProject,
    ImportBands,
    ImportRig,
    ExportBandsCsv,
    ExportBandsPng,
    ExportMeasureCsv,
    ExportMeasurePng,
    ExportDrawingSvg,
    ExportDrawingDxf,
    ExportCutList,
    ExportReport,
}

impl FilePurpose {
    pub fn title(self) -> &'static str {
        match self {
            FilePurpose::OpenProject => "Open project",
            FilePurpose::SaveProject => "Save project as",
            FilePurpose::ImportBands => "Import a tensile test",
            FilePurpose::ImportRig => "Import rig readings",
            FilePurpose::ExportBandsCsv => "Export the fitted curve (CSV)",
            FilePurpose::ExportBandsPng => "Export the band plots (PNG)",
            FilePurpose::ExportMeasureCsv => "Export the comparison (CSV)",
            FilePurpose::ExportMeasurePng => "Export the measurement plots (PNG)",
            FilePurpose::ExportDrawingSvg => "Export the drawing (SVG, 1:1)",
            FilePurpose::ExportDrawingDxf => "Export the drawing (DXF, 1:1)",
            FilePurpose::ExportCutList => "Export the cut list (CSV)",
            FilePurpose::ExportReport => "Export the design report (HTML)",
        }
    }

    /// The button's word.
    pub fn verb(self) -> &'static str {
        match self {
            FilePurpose::OpenProject => "Open",
            FilePurpose::ImportBands | FilePurpose::ImportRig => "Import",
            FilePurpose::SaveProject => "Save",
            _ => "Export",
        }
    }

    /// The file endings listed (empty: every file).
    pub fn extensions(self) -> &'static [&'static str] {
        match self {
            FilePurpose::OpenProject | FilePurpose::SaveProject => &["json"],
            FilePurpose::ImportBands | FilePurpose::ImportRig => &["csv", "txt", "tsv", "dat"],
            FilePurpose::ExportBandsCsv | FilePurpose::ExportMeasureCsv | FilePurpose::ExportCutList => &["csv"],
            FilePurpose::ExportDrawingSvg => &["svg"],
            FilePurpose::ExportDrawingDxf => &["dxf"],
            FilePurpose::ExportReport => &["html", "htm"],
            FilePurpose::ExportBandsPng | FilePurpose::ExportMeasurePng => &["png"],
        }
    }

    /// Whether the file is written (so it need not exist).
    pub fn writes(self) -> bool {
        !matches!(self, FilePurpose::OpenProject | FilePurpose::ImportBands | FilePurpose::ImportRig)
    }
}
