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
    /// The steel springs, which hang on springs as subdivisions do.
    pub spring_coils: Vec<poise_core::coil::fit::SpringCoil>,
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
    /// Band materials or banded springs added, refitted or removed: only the materials that
    /// changed, and a refit without its tensile record (which stays where it is).
    Bands {
        label: String,
        materials: Vec<MaterialChange>,
        spring_bands: Option<Box<(Vec<SpringBands>, Vec<SpringBands>)>>,
    },
    /// Subdivisions, limbs or the workspace changed (one drag of a number is one step).
    Subdivision { label: String, before: Box<SubdivisionState>, after: Box<SubdivisionState> },
}

/// One band material's change, by its place in the project's list.
#[derive(Debug, Clone, PartialEq)]
pub enum MaterialChange {
    /// Added at `index` (redo puts it back).
    Insert { index: usize, material: Box<Material> },
    /// Removed from `index` (undo puts it back).
    Remove { index: usize, material: Box<Material> },
    /// Its name, settings, geometry or fit changed, its tensile record not: both sides are kept
    /// without the record (an empty one), which the document keeps in place.
    Patch { index: usize, before: Box<Material>, after: Box<Material> },
    /// Its record changed too (a new import under the same place).
    Replace { index: usize, before: Box<Material>, after: Box<Material> },
}

impl MaterialChange {
    /// The changes that turn `old` into `new`: by place where the count is the same, else the one
    /// run inserted or removed between a common head and tail (anything else: replace all).
    pub fn diff(old: &[Material], new: &[Material]) -> Vec<MaterialChange> {
        let head = old.iter().zip(new).take_while(|(a, b)| a == b).count();
        let tail = old[head..].iter().rev().zip(new[head..].iter().rev()).take_while(|(a, b)| a == b).count();
        let (old_mid, new_mid) = (&old[head..old.len() - tail], &new[head..new.len() - tail]);
        let mut out = Vec::new();
        if old_mid.len() == new_mid.len() {
            for (i, (a, b)) in old_mid.iter().zip(new_mid).enumerate() {
                let index = head + i;
                if a.record == b.record {
                    out.push(MaterialChange::Patch {
                        index,
                        before: Box::new(without_record(a)),
                        after: Box::new(without_record(b)),
                    });
                } else {
                    out.push(MaterialChange::Replace {
                        index,
                        before: Box::new(a.clone()),
                        after: Box::new(b.clone()),
                    });
                }
            }
        } else {
            // Removals first (from the back, so places hold), then insertions.
            for (i, m) in old_mid.iter().enumerate().rev() {
                out.push(MaterialChange::Remove { index: head + i, material: Box::new(m.clone()) });
            }
            for (i, m) in new_mid.iter().enumerate() {
                out.push(MaterialChange::Insert { index: head + i, material: Box::new(m.clone()) });
            }
        }
        out
    }

    /// Applies the change to `materials`, forwards or backwards.
    pub fn apply(&self, materials: &mut Vec<Material>, forward: bool) {
        let put = |materials: &mut Vec<Material>, index: usize, m: &Material| {
            if index <= materials.len() {
                materials.insert(index, m.clone());
            }
        };
        let take = |materials: &mut Vec<Material>, index: usize| {
            if index < materials.len() {
                materials.remove(index);
            }
        };
        match self {
            MaterialChange::Insert { index, material } if forward => put(materials, *index, material),
            MaterialChange::Insert { index, .. } => take(materials, *index),
            MaterialChange::Remove { index, .. } if forward => take(materials, *index),
            MaterialChange::Remove { index, material } => put(materials, *index, material),
            MaterialChange::Patch { index, before, after } => {
                if let Some(m) = materials.get_mut(*index) {
                    let record = std::mem::take(&mut m.record);
                    *m = (**if forward { after } else { before }).clone();
                    m.record = record;
                }
            }
            MaterialChange::Replace { index, before, after } => {
                if let Some(m) = materials.get_mut(*index) {
                    *m = (**if forward { after } else { before }).clone();
                }
            }
        }
    }
}

/// A material without its tensile record.
fn without_record(m: &Material) -> Material {
    Material {
        name: m.name.clone(),
        source: m.source.clone(),
        geometry: m.geometry,
        record: Default::default(),
        settings: m.settings.clone(),
        result: m.result.clone(),
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use poise_core::bands::record::{BandGeometry, TensileRecord};

    fn material(name: &str, rows: usize) -> Material {
        Material {
            name: name.into(),
            source: String::new(),
            geometry: BandGeometry { length0_m: 0.08, area_m2: 1e-6, strands: 1 },
            record: TensileRecord { time_s: vec![0.0; rows], length_m: vec![0.08; rows], force_n: vec![0.0; rows] },
            settings: Default::default(),
            result: None,
        }
    }

    /// Every kind of material change undoes and redoes to the lists it came from, and a refit
    /// keeps no record.
    #[test]
    fn material_changes_replay_both_ways() {
        let (a, b, c) = (material("a", 3), material("b", 4), material("c", 5));
        let mut renamed = b.clone();
        renamed.name = "b2".into();
        let mut reimported = c.clone();
        reimported.record.force_n[0] = 1.0;
        let cases: Vec<(Vec<Material>, Vec<Material>)> = vec![
            (vec![a.clone()], vec![a.clone(), b.clone()]),
            (vec![a.clone(), b.clone(), c.clone()], vec![a.clone(), c.clone()]),
            (vec![a.clone(), b.clone()], vec![a.clone(), renamed.clone()]),
            (vec![a.clone(), c.clone()], vec![a.clone(), reimported.clone()]),
            (vec![], vec![a.clone(), b.clone()]),
            (vec![a.clone(), b.clone()], vec![]),
        ];
        for (old, new) in cases {
            let changes = MaterialChange::diff(&old, &new);
            let mut m = old.clone();
            for ch in &changes {
                ch.apply(&mut m, true);
            }
            assert_eq!(m, new);
            for ch in changes.iter().rev() {
                ch.apply(&mut m, false);
            }
            assert_eq!(m, old);
        }
        let patch = MaterialChange::diff(&[a.clone(), b.clone()], &[a, renamed]);
        assert!(
            matches!(&patch[..], [MaterialChange::Patch { before, after, .. }] if before.record.length_m.is_empty() && after.record.length_m.is_empty())
        );
    }
}
