//! Undo in deltas: every edit records what it changed, so undo and redo replay it backwards or
//! forwards. A whole drag is one [`Edit::SetParams`] (see [`crate::document::Document::preview`]).

use poise_core::bands::material::{Material, SpringBands};
use poise_core::linkage::pose::Workspace;
use poise_core::subdivision::spec::{Limb, SubdivisionSpec};
use poise_core::{Design, Param};

/// One parameter's change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamChange {
    pub param: Param,
    pub old: f64,
    pub new: f64,
}

/// The design and its unknowns: what a structural edit replaces.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub design: Design,
    pub unknowns: Vec<Param>,
    /// Banded springs are numbered like the springs, so they change with them.
    pub spring_bands: Vec<poise_core::bands::material::SpringBands>,
    /// So are subdivided springs; limbs and the workspace follow the links.
    pub subdivision: SubdivisionState,
}

/// The subdivision part of a project: subdivided springs, the limb and the joint workspace.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SubdivisionState {
    pub subdivisions: Vec<SubdivisionSpec>,
    pub limbs: Vec<Limb>,
    pub workspace: Option<Workspace>,
}

/// One undoable step.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// Parameter values (one drag, one typed value, one solve).
    SetParams(Vec<ParamChange>),
    /// A parameter marked as unknown (`true`) or known.
    SetUnknown { param: Param, unknown: bool },
    /// Links or springs added or removed: parameters are renumbered, so before and after are kept.
    Structure { label: String, before: Box<Snapshot>, after: Box<Snapshot> },
    /// The arm-support parameters changed, and with them the linkage.
    Arm {
        label: String,
        before: Box<(Option<poise_core::io::project::ArmSpec>, Snapshot)>,
        after: Box<(Option<poise_core::io::project::ArmSpec>, Snapshot)>,
    },
    /// Band materials or banded springs added, refitted or removed.
    Bands { label: String, before: Box<BandsState>, after: Box<BandsState> },
    /// Subdivisions, limbs or the workspace changed (one drag of a number is one step).
    Subdivision { label: String, before: Box<SubdivisionState>, after: Box<SubdivisionState> },
}

/// The band part of a project.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BandsState {
    pub materials: Vec<Material>,
    pub spring_bands: Vec<SpringBands>,
}

impl Edit {
    /// Extends this step with `next`, a later change of the same form field (same kind and
    /// label): the step then goes from this one's `before` to `next`'s `after`. Returns whether
    /// it did.
    pub fn extend(&mut self, next: &Edit) -> bool {
        match (self, next) {
            (Edit::Arm { label, after, .. }, Edit::Arm { label: l, after: a, .. }) if label == l => {
                *after = a.clone();
                true
            }
            (Edit::Subdivision { label, after, .. }, Edit::Subdivision { label: l, after: a, .. }) if label == l => {
                *after = a.clone();
                true
            }
            _ => false,
        }
    }

    /// A short description for the Edit menu ("Undo move A1").
    pub fn label(&self) -> String {
        match self {
            Edit::SetParams(ch) if ch.len() == 1 => format!("change {}", ch[0].param),
            Edit::SetParams(ch) => {
                let names: Vec<String> = ch.iter().take(3).map(|c| c.param.to_string()).collect();
                let more = if ch.len() > 3 { ", …" } else { "" };
                format!("change {}{more}", names.join(", "))
            }
            Edit::SetUnknown { param, unknown: true } => format!("make {param} unknown"),
            Edit::SetUnknown { param, unknown: false } => format!("make {param} known"),
            Edit::Structure { label, .. }
            | Edit::Bands { label, .. }
            | Edit::Arm { label, .. }
            | Edit::Subdivision { label, .. } => label.clone(),
        }
    }
}

/// Undo and redo stacks.
#[derive(Debug, Clone)]
pub struct UndoStack {
    undo: Vec<Edit>,
    redo: Vec<Edit>,
    /// How many steps were done when the project was last saved (or opened); `None` once that
    /// state can no longer be reached by undo and redo.
    saved: Option<usize>,
}

impl Default for UndoStack {
    fn default() -> Self {
        UndoStack { undo: Vec::new(), redo: Vec::new(), saved: Some(0) }
    }
}

/// Most steps kept.
const MAX_STEPS: usize = 1000;

impl UndoStack {
    /// Records an edit that has just been applied.
    pub fn push(&mut self, edit: Edit) {
        if self.saved.is_some_and(|s| s > self.undo.len()) {
            // The saved state was among the steps undone: a new step makes it unreachable.
            self.saved = None;
        }
        self.undo.push(edit);
        if self.undo.len() > MAX_STEPS {
            self.undo.remove(0);
            self.saved = self.saved.and_then(|s| s.checked_sub(1));
        }
        self.redo.clear();
    }

    /// The current state is the one saved.
    pub fn mark_saved(&mut self) {
        self.saved = Some(self.undo.len());
    }

    /// Whether undo and redo have brought the project back to the state last saved.
    pub fn at_saved(&self) -> bool {
        self.saved == Some(self.undo.len())
    }

    /// The last recorded edit, to extend a drag that is still going on.
    pub fn last_mut(&mut self) -> Option<&mut Edit> {
        if self.at_saved() {
            // Extending the last step changes the saved state itself.
            self.saved = None;
        }
        self.undo.last_mut()
    }

    pub fn pop_undo(&mut self) -> Option<Edit> {
        let e = self.undo.pop()?;
        self.redo.push(e.clone());
        Some(e)
    }

    pub fn pop_redo(&mut self) -> Option<Edit> {
        let e = self.redo.pop()?;
        self.undo.push(e.clone());
        Some(e)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    pub fn next_undo(&self) -> Option<&Edit> {
        self.undo.last()
    }

    pub fn next_redo(&self) -> Option<&Edit> {
        self.redo.last()
    }

    pub fn len(&self) -> usize {
        self.undo.len()
    }

    pub fn is_empty(&self) -> bool {
        self.undo.is_empty()
    }
}
