//! The open project: its design, unknowns, file path, unsaved-changes state and undo history.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use poise_core::{Design, Param, Project};

use poise_core::bands::material::{Material, SpringBands};

use crate::undo::{Edit, ParamChange, Snapshot, SubdivisionState, UndoStack};

/// A revision number never given out before in this process.
fn next_revision() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// The project being edited.
///
/// The project is the one source of truth: it is what is saved, and every change is written
/// into it as it happens (see `touch`). The parsed design and its unknowns are its typed form,
/// kept beside it so that drawing and dragging need not parse parameter names each frame.
#[derive(Debug, Clone)]
pub struct Document {
    /// The project: name, description, linkage, materials, arm, subdivisions, limbs, workspace.
    project: Project,
    /// `project.linkage` parsed (rewritten into the project on every change).
    design: Design,
    unknowns: Vec<Param>,
    path: Option<PathBuf>,
    undo: UndoStack,
    /// A new one on every change of the design, unique in the process (across documents too, so
    /// a result computed for one document never passes for another's); analysis caches key on it.
    revision: u64,
    /// A drag in progress: each parameter's value before the drag began.
    preview: BTreeMap<Param, f64>,
    /// A drag in progress in a form (arm, subdivision): further changes of this label extend its
    /// undo step.
    form_drag: Option<String>,
}

impl Document {
    /// A document for a project (validated by the caller through [`Project::design`]).
    pub fn from_project(project: Project, path: Option<PathBuf>) -> Result<Document> {
        let design = project.design().context("the project's design is invalid")?;
        let unknowns = project.unknowns().context("the project's unknowns are invalid")?;
        Ok(Document {
            project,
            design,
            unknowns,
            path,
            undo: UndoStack::default(),
            revision: next_revision(),
            preview: BTreeMap::new(),
            form_drag: None,
        })
    }

    /// Reads a project file. On error nothing changes anywhere: the caller keeps its document.
    pub fn load(path: &Path) -> Result<Document> {
        let project = Project::load(path)?;
        Document::from_project(project, Some(path.to_path_buf()))
    }

    pub fn design(&self) -> &Design {
        &self.design
    }

    pub fn unknowns(&self) -> &[Param] {
        &self.unknowns
    }

    pub fn is_unknown(&self, p: Param) -> bool {
        self.unknowns.contains(&p)
    }

    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    pub fn name(&self) -> String {
        match (&self.path, self.project.name.is_empty()) {
            (Some(p), _) => p.file_name().map_or_else(|| p.display().to_string(), |f| f.to_string_lossy().into_owned()),
            (None, false) => self.project.name.clone(),
            (None, true) => "Untitled".to_string(),
        }
    }

    pub fn project_title(&self) -> &str {
        &self.project.name
    }

    pub fn revision(&self) -> u64 {
        self.revision
    }

    pub fn is_dirty(&self) -> bool {
        !self.undo.at_saved() || !self.preview.is_empty()
    }

    pub fn undo_stack(&self) -> &UndoStack {
        &self.undo
    }

    pub fn arm(&self) -> Option<&poise_core::io::project::ArmSpec> {
        self.project.arm.as_ref()
    }

    /// Sets the arm parameters and the linkage built from them, as one undo step.
    pub fn set_arm(&mut self, label: &str, arm: poise_core::io::project::ArmSpec, design: Design) {
        let bands = self.project.spring_bands.clone();
        self.set_arm_and_bands(label, arm, design, bands);
    }

    /// As [`Self::set_arm`], the banded springs changing in the same undo step (identified
    /// mount offsets).
    /// The arm support becomes `arm` (its linkage rebuilt from it) with `spring_bands`: one undo
    /// step. An arm whose linkage cannot be built changes nothing and says why.
    pub fn set_arm_design(
        &mut self,
        label: &str,
        spec: &poise_core::io::project::ArmSpec,
        arm: &poise_core::arm::design::ArmDesign,
        spring_bands: Vec<SpringBands>,
    ) -> Result<(), String> {
        let coils = self.project.spring_coils.clone();
        self.set_arm_design_with(label, spec, arm, spring_bands, coils)
    }

    /// [`Document::set_arm_design`] with the steel springs as `coils` too (the prototype as
    /// identified), in the same undo step.
    pub fn set_arm_design_with(
        &mut self,
        label: &str,
        spec: &poise_core::io::project::ArmSpec,
        arm: &poise_core::arm::design::ArmDesign,
        spring_bands: Vec<SpringBands>,
        coils: Vec<poise_core::coil::fit::SpringCoil>,
    ) -> Result<(), String> {
        let (design, _) = arm.as_linkage().map_err(|e| format!("Cannot build the linkage: {e}"))?;
        let mut spec = spec.clone();
        spec.parameters = arm.by_name();
        let after_sub = SubdivisionState { spring_coils: coils, ..self.subdivision_state() };
        self.set_arm_and_bands_with(label, spec, design, spring_bands, after_sub);
        Ok(())
    }

    pub fn set_arm_and_bands(
        &mut self,
        label: &str,
        arm: poise_core::io::project::ArmSpec,
        design: Design,
        spring_bands: Vec<SpringBands>,
    ) {
        let sub = self.subdivision_state();
        self.set_arm_and_bands_with(label, arm, design, spring_bands, sub);
    }

    /// [`Document::set_arm_and_bands`] with the subdivision state (steel springs among it) after
    /// as `after_sub`.
    fn set_arm_and_bands_with(
        &mut self,
        label: &str,
        arm: poise_core::io::project::ArmSpec,
        design: Design,
        spring_bands: Vec<SpringBands>,
        after_sub: SubdivisionState,
    ) {
        self.commit_preview();
        let sub = self.subdivision_state();
        let snap = |d: &Design, u: &[Param], b: &[SpringBands]| Snapshot {
            design: d.clone(),
            unknowns: u.to_vec(),
            spring_bands: b.to_vec(),
            subdivision: sub.clone(),
        };
        let before =
            Box::new((self.project.arm.clone(), snap(&self.design, &self.unknowns, &self.project.spring_bands)));
        let mut after_snap = snap(&design, &[], &spring_bands);
        after_snap.subdivision = after_sub;
        let after = Box::new((Some(arm), after_snap));
        self.apply_form(Edit::Arm { label: label.to_string(), before, after });
    }

    /// Applies a form field's change: one undo step, which later changes of the same field
    /// during one drag extend (see [`Document::end_form_drag`]).
    fn apply_form(&mut self, edit: Edit) {
        let label = edit.label();
        if self.form_drag.as_deref() == Some(label.as_str())
            && let Some(last) = self.undo.last_mut()
            && last.extend(&edit)
        {
            self.apply_raw(&edit, true);
            return;
        }
        self.apply(edit);
        self.form_drag = Some(label);
    }

    /// Ends a drag in a form (nothing is held any more).
    pub fn end_form_drag(&mut self) {
        self.form_drag = None;
    }

    pub fn subdivisions(&self) -> &[poise_core::subdivision::spec::SubdivisionSpec] {
        &self.project.subdivisions
    }

    pub fn limbs(&self) -> &[poise_core::subdivision::spec::Limb] {
        &self.project.limbs
    }

    /// The workspace (full turns and a zero reference pose when the project sets none).
    pub fn workspace(&self) -> poise_core::linkage::pose::Workspace {
        self.project.workspace.clone().unwrap_or_default()
    }

    /// The workspace the project sets, if it sets one.
    pub fn project_workspace(&self) -> Option<&poise_core::linkage::pose::Workspace> {
        self.project.workspace.as_ref()
    }

    pub fn subdivision_state(&self) -> SubdivisionState {
        SubdivisionState {
            subdivisions: self.project.subdivisions.clone(),
            limbs: self.project.limbs.clone(),
            workspace: self.project.workspace.clone(),
            spring_coils: self.project.spring_coils.clone(),
        }
    }

    /// Replaces subdivisions, limbs and workspace as one undo step (changes with the same label
    /// during one drag extend that step).
    pub fn set_subdivision(&mut self, label: &str, state: SubdivisionState) {
        self.commit_preview();
        let before = Box::new(self.subdivision_state());
        if *before == state {
            return;
        }
        self.apply_form(Edit::Subdivision { label: label.to_string(), before, after: Box::new(state) });
    }

    /// Replaces the banded springs and the subdivision state (steel springs among them) as one
    /// undo step: a spring realised one way instead of another.
    pub fn set_realisations(&mut self, label: &str, spring_bands: Vec<SpringBands>, state: SubdivisionState) {
        self.commit_preview();
        let bands_same = self.project.spring_bands == spring_bands;
        if bands_same {
            self.set_subdivision(label, state);
            return;
        }
        if self.subdivision_state() == state {
            self.set_bands(label, self.project.materials.clone(), spring_bands);
            return;
        }
        let before = Box::new(Snapshot {
            design: self.design.clone(),
            unknowns: self.unknowns.clone(),
            spring_bands: self.project.spring_bands.clone(),
            subdivision: self.subdivision_state(),
        });
        let after = Box::new(Snapshot {
            design: self.design.clone(),
            unknowns: self.unknowns.clone(),
            spring_bands,
            subdivision: state,
        });
        self.apply(Edit::Structure { label: label.to_string(), before, after });
    }

    /// Realises spring `spring` as the steel spring `coil`, instead of its bands, its
    /// subdivision or an earlier steel spring; with `None`, makes it ideal (all of those go).
    /// One undo step.
    pub fn realise_spring(&mut self, label: &str, spring: usize, coil: Option<poise_core::coil::fit::SpringCoil>) {
        let bands: Vec<SpringBands> =
            self.project.spring_bands.iter().filter(|b| b.spring != spring).cloned().collect();
        let mut state = self.subdivision_state();
        state.subdivisions.retain(|d| d.spring != spring);
        state.spring_coils.retain(|c| c.spring != spring);
        state.spring_coils.extend(coil);
        state.spring_coils.sort_by_key(|c| c.spring);
        self.set_realisations(label, bands, state);
    }

    pub fn materials(&self) -> &[Material] {
        &self.project.materials
    }

    /// The project's own wire materials (beside the bundled ones).
    pub fn wires(&self) -> &[poise_core::coil::Wire] {
        &self.project.wires
    }

    /// How spring `j` is made: "ideal", "bands", "steel spring" or "subdivided".
    pub fn realisation(&self, j: usize) -> &'static str {
        if self.spring_coil(j).is_some() {
            "steel spring"
        } else if self.spring_bands().iter().any(|b| b.spring == j) {
            "bands"
        } else if self.subdivisions().iter().any(|d| d.spring == j) {
            "subdivided"
        } else {
            "ideal"
        }
    }

    /// Spring `j`'s steel spring, if it is realised as one.
    pub fn spring_coil(&self, j: usize) -> Option<&poise_core::coil::fit::SpringCoil> {
        self.project.spring_coils.iter().find(|c| c.spring == j)
    }

    pub fn spring_bands(&self) -> &[SpringBands] {
        &self.project.spring_bands
    }

    /// Replaces the band materials and banded springs as one undo step, which keeps only what
    /// changed ([`crate::undo::MaterialChange`]).
    pub fn set_bands(&mut self, label: &str, materials: Vec<Material>, spring_bands: Vec<SpringBands>) {
        let changes = crate::undo::MaterialChange::diff(&self.project.materials, &materials);
        let springs = (self.project.spring_bands != spring_bands)
            .then(|| Box::new((self.project.spring_bands.clone(), spring_bands)));
        if changes.is_empty() && springs.is_none() {
            return;
        }
        self.apply(Edit::Bands { label: label.to_string(), materials: changes, spring_bands: springs });
    }

    /// The project as it would be saved now.
    pub fn project(&self) -> &Project {
        &self.project
    }

    /// A copy of the project as it would be saved now.
    pub fn to_project(&self) -> Project {
        self.project.clone()
    }

    /// Writes the project atomically and marks it saved under `path`.
    pub fn save_as(&mut self, path: &Path) -> Result<()> {
        self.commit_preview();
        let mut project = self.to_project();
        if project.name.is_empty() {
            project.name = path
                .file_name()
                .map(|f| f.to_string_lossy().trim_end_matches(".json").trim_end_matches(".poise").to_string())
                .unwrap_or_default();
        }
        // Never a file that would not load: the project is read back as a load reads it first
        // (a steel spring that has since been given bands or a subdivision, say).
        Project::from_json_str(&project.to_json_string())
            .with_context(|| format!("not saved to {}: the project would not load", path.display()))?;
        project.save(path).with_context(|| format!("could not save {}", path.display()))?;
        self.project = project;
        self.path = Some(path.to_path_buf());
        self.undo.mark_saved();
        Ok(())
    }

    /// After every change: a new revision (the caches key on it), and the design written back
    /// into the project, which so is never stale.
    fn touch(&mut self) {
        self.revision = next_revision();
        self.project.set_design(&self.design, &self.unknowns);
    }

    fn apply_raw(&mut self, edit: &Edit, forward: bool) {
        match edit {
            Edit::SetParams(changes) => {
                for c in changes {
                    let _ = self.design.set(c.param, if forward { c.new } else { c.old });
                }
            }
            Edit::SetUnknown { param, unknown } => {
                let make = *unknown == forward;
                self.unknowns.retain(|p| p != param);
                if make {
                    self.unknowns.push(*param);
                }
            }
            Edit::Structure { before, after, .. } => {
                let s = if forward { after } else { before };
                self.design = s.design.clone();
                self.unknowns = s.unknowns.clone();
                self.project.spring_bands = s.spring_bands.clone();
                self.put_subdivision_state(&s.subdivision);
            }
            Edit::Subdivision { before, after, .. } => {
                let s = if forward { after } else { before };
                self.put_subdivision_state(s);
            }
            Edit::Arm { before, after, .. } => {
                let (arm, snap) = if forward { &**after } else { &**before };
                self.project.arm = arm.clone();
                self.design = snap.design.clone();
                self.unknowns = snap.unknowns.clone();
                self.project.spring_bands = snap.spring_bands.clone();
                self.put_subdivision_state(&snap.subdivision);
            }
            Edit::Bands { materials, spring_bands, .. } => {
                if forward {
                    for c in materials {
                        c.apply(&mut self.project.materials, true);
                    }
                } else {
                    for c in materials.iter().rev() {
                        c.apply(&mut self.project.materials, false);
                    }
                }
                if let Some(s) = spring_bands {
                    self.project.spring_bands = if forward { s.1.clone() } else { s.0.clone() };
                }
            }
        }
        self.touch();
    }

    /// Applies an edit as one undo step.
    pub fn apply(&mut self, edit: Edit) {
        self.commit_preview();
        if let Edit::SetParams(ch) = &edit
            && ch.iter().all(|c| c.old == c.new)
        {
            return;
        }
        self.apply_raw(&edit, true);
        self.undo.push(edit);
    }

    /// Sets one parameter as one undo step.
    pub fn set_param(&mut self, param: Param, value: f64) {
        let old = self.design.get(param);
        self.apply(Edit::SetParams(vec![ParamChange { param, old, new: value }]));
    }

    fn put_subdivision_state(&mut self, s: &SubdivisionState) {
        self.project.subdivisions = s.subdivisions.clone();
        self.project.limbs = s.limbs.clone();
        self.project.workspace = s.workspace.clone();
        self.project.spring_coils = s.spring_coils.clone();
    }

    /// Replaces the design (links or springs added or removed) as one undo step. Banded and
    /// subdivided springs follow their springs: with `removed` = Some(j), spring j's go and later
    /// ones move down; otherwise they stay where their spring still joins the same links. Limbs
    /// on links that are gone go; the workspace gets a range per joint.
    pub fn restructure(&mut self, label: &str, design: Design, removed: Option<usize>) {
        self.commit_preview();
        // The bands, subdivisions, limbs and workspace follow their springs and links (core).
        let f = self.project.follow_structure(self.design.linkage(), design.linkage(), removed);
        let spring_bands = f.spring_bands;
        let sub = SubdivisionState {
            subdivisions: f.subdivisions,
            limbs: f.limbs,
            workspace: f.workspace,
            spring_coils: f.spring_coils,
        };
        // The unknowns follow their springs too: a removed spring's go, later ones move down.
        let unknowns: Vec<Param> = self
            .unknowns
            .iter()
            .filter_map(|&p| match removed {
                Some(j) if p.is_spring_param() && p.index() == j => None,
                Some(j) if p.is_spring_param() && p.index() > j => Some(p.with_spring(p.index() - 1)),
                _ => Some(p),
            })
            .filter(|p| design.linkage().var(*p).is_some())
            .collect();
        let before = Box::new(Snapshot {
            design: self.design.clone(),
            unknowns: self.unknowns.clone(),
            spring_bands: self.project.spring_bands.clone(),
            subdivision: self.subdivision_state(),
        });
        let after = Box::new(Snapshot { design, unknowns, spring_bands, subdivision: sub });
        self.apply(Edit::Structure { label: label.to_string(), before, after });
    }

    /// A live change during a drag: applied at once, recorded as one undo step by
    /// [`Document::commit_preview`].
    pub fn preview(&mut self, param: Param, value: f64) {
        if !value.is_finite() || self.design.linkage().var(param).is_none() {
            return;
        }
        let old = self.design.get(param);
        self.preview.entry(param).or_insert(old);
        if old != value {
            let _ = self.design.set(param, value);
            self.touch();
        }
    }

    pub fn has_preview(&self) -> bool {
        !self.preview.is_empty()
    }

    /// Ends a drag: its changes become one undo step.
    pub fn commit_preview(&mut self) {
        if self.preview.is_empty() {
            return;
        }
        let changes: Vec<ParamChange> = std::mem::take(&mut self.preview)
            .into_iter()
            .map(|(param, old)| ParamChange { param, old, new: self.design.get(param) })
            .filter(|c| c.old != c.new)
            .collect();
        if !changes.is_empty() {
            self.undo.push(Edit::SetParams(changes));
        }
    }

    pub fn undo(&mut self) -> bool {
        self.commit_preview();
        match self.undo.pop_undo() {
            Some(e) => {
                self.apply_raw(&e, false);
                true
            }
            None => false,
        }
    }

    pub fn redo(&mut self) -> bool {
        self.commit_preview();
        match self.undo.pop_redo() {
            Some(e) => {
                self.apply_raw(&e, true);
                true
            }
            None => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The project never goes stale: after previews, edits, a structural edit, undo and redo,
    /// the design parsed from it is the document's design.
    #[test]
    fn the_project_is_the_one_truth_after_every_kind_of_change() {
        let project = poise_core::examples::example("paper1-ex2-case4").unwrap();
        let mut doc = Document::from_project(project, None).unwrap();
        let agrees = |doc: &Document| {
            assert_eq!(&doc.project().design().unwrap(), doc.design());
            assert_eq!(doc.project().unknowns().unwrap(), doc.unknowns());
        };
        doc.preview(Param::K(1), 123.0);
        agrees(&doc);
        doc.commit_preview();
        doc.set_param(Param::Ax(1), 0.05);
        agrees(&doc);
        doc.apply(Edit::SetUnknown { param: Param::K(2), unknown: true });
        agrees(&doc);
        let wider = doc.design().add_spring(2, 3).unwrap();
        doc.restructure("add spring", wider, None);
        agrees(&doc);
        assert_eq!(doc.project().linkage.springs.len(), doc.design().linkage().springs().len());
        while doc.undo() {
            agrees(&doc);
        }
        while doc.redo() {
            agrees(&doc);
        }
        assert_eq!(doc.to_project(), *doc.project());
    }

    /// A steel spring given a subdivision since (the workbench has no steel-spring editor yet)
    /// is not saved as a file that would not load; the file on disk is left as it was.
    #[test]
    fn a_project_that_would_not_load_is_not_saved() {
        let mut project = poise_core::examples::example("arm-support").unwrap();
        let sub = project.subdivisions.clone();
        project.subdivisions.clear();
        let d = project.design().unwrap();
        let ws = project.workspace.clone().unwrap();
        let src = poise_core::coil::fit::Source::Size {
            wire: poise_core::coil::Wire::find("music-wire", &[]).unwrap(),
            index_range: [4.0, 12.0],
            max_utilisation: 1.0,
            rank: poise_core::coil::Rank::Mass,
        };
        let f = poise_core::coil::fit::fit(&d, &ws.poses(2), 1, &src, None, 0.0).unwrap();
        project.spring_coils = vec![f.realised];
        let mut doc = Document::from_project(project, None).unwrap();
        let dir = std::env::temp_dir().join(format!("poise-doc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("steel.poise.json");
        doc.save_as(&path).unwrap();
        let before = std::fs::read(&path).unwrap();
        let mut state = doc.subdivision_state();
        state.subdivisions = sub;
        doc.set_subdivision("subdivide", state);
        let e = format!("{:#}", doc.save_as(&path).unwrap_err());
        assert!(e.contains("would not load") && e.contains("steel spring"), "{e}");
        assert_eq!(std::fs::read(&path).unwrap(), before);
        assert!(doc.is_dirty());
    }
}
