//! The Measurements tab: rig readings imported (on a worker thread), compared with the ideal and
//! predicted lines, exported; and the prototype identified from them (Identify).

pub mod action;
pub use action::MeasureAction;
mod identify;
mod identify_panel;
mod panel;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use poise_core::arm::rig::{Convention, SetComparison, Site};
use poise_core::io::import::Table;

pub use identify::{BAND_FITTABLE, FITTABLE, IdentifyView, STEEL_FITTABLE};

use crate::action::{Action, FilePurpose, PanelKind};
use crate::document::Document;
use crate::job::JobSlot;
use crate::tools::{Cx, Place, Session, Show, Tool};

pub const IMPORT_RIG: FilePurpose = FilePurpose {
    title: "Import rig readings",
    verb: "Import",
    extensions: &["csv", "txt", "tsv", "dat"],
    writes: false,
    file_name: "",
    then: |p| MeasureAction::Import(p).into(),
};
pub const EXPORT_CSV: FilePurpose = FilePurpose {
    title: "Export the comparison (CSV)",
    verb: "Export",
    extensions: &["csv"],
    writes: true,
    file_name: "rig-comparison.csv",
    then: |p| MeasureAction::WriteCsv(p).into(),
};
pub const EXPORT_PNG: FilePurpose = FilePurpose {
    title: "Export the measurement plots (PNG)",
    verb: "Export",
    extensions: &["png"],
    writes: true,
    file_name: "rig-comparison.png",
    then: |p| Action::ExportPanelPng(PanelKind::Measurements, p),
};

/// The expected column keys of each convention.
pub fn keys(c: Convention) -> &'static [&'static str] {
    match c {
        Convention::PaperStates => &["phi1", "phi2", "phi3", "phi4", "type", "sequence", "elbow", "wrist"],
        Convention::RawTable => &["plane", "alpha", "x", "y", "e", "w", "run"],
    }
}

/// Half the spring scales' 0.5 N resolution: the error bar of a reading (N).
pub const SCALE_HALF_RESOLUTION_N: f64 = 0.25;

#[derive(Debug, Clone)]
pub struct MeasureView {
    pub path: String,
    pub table: Option<Arc<Table>>,
    pub convention: Convention,
    /// Column index for each key of the convention.
    pub mapping: Vec<usize>,
    pub sets: Vec<SetComparison>,
    pub error: Option<String>,
    pub selected: usize,
    /// What `sets` were computed for: the document revision, the mapping and the table (its
    /// import number); the workbench recomputes when any of them changed (an undone arm edit too).
    pub computed_for: Option<(u64, Vec<usize>, u64)>,
    /// Counts the tables imported, so a new table is told from the old one by number.
    pub table_number: u64,
    /// A rig import on a worker thread (beside any band job).
    /// (the path, as shown, and the table read).
    import: JobSlot<(String, Table)>,
    /// The Identify section's form, its job and its answer.
    pub identify: IdentifyView,
}

impl Default for MeasureView {
    fn default() -> Self {
        MeasureView {
            path: String::new(),
            table: None,
            convention: Convention::PaperStates,
            mapping: Vec::new(),
            sets: Vec::new(),
            error: None,
            selected: 0,
            computed_for: None,
            table_number: 0,
            import: Default::default(),
            identify: Default::default(),
        }
    }
}

impl MeasureView {
    /// The key of a comparison of this table and mapping at document revision `revision`.
    pub fn key(&self, revision: u64) -> Option<(u64, Vec<usize>, u64)> {
        self.table.as_ref()?;
        Some((revision, self.mapping.clone(), self.table_number))
    }

    /// Takes a newly imported table.
    pub fn set_table(&mut self, table: Table) {
        self.table = Some(Arc::new(table));
        self.table_number += 1;
    }

    /// The table with the mapped columns renamed to the expected keys.
    pub fn mapped_table(&self) -> Option<Table> {
        let t = self.table.as_ref()?;
        let mut out = (**t).clone();
        for c in &mut out.columns {
            let hidden = format!("_{}", c.name);
            c.rename(&hidden);
        }
        for (k, &i) in keys(self.convention).iter().zip(&self.mapping) {
            if let Some(c) = out.columns.get_mut(i) {
                c.rename(k);
            }
        }
        Some(out)
    }

    /// Guesses the convention and the mapping from the column names.
    pub fn auto_map(&mut self) {
        let Some(t) = &self.table else { return };
        let find = |k: &str| t.columns.iter().position(|c| c.name.trim().to_lowercase().starts_with(k));
        self.convention = if find("phi1").is_some() || find("φ1").is_some() {
            Convention::PaperStates
        } else {
            Convention::RawTable
        };
        self.mapping = keys(self.convention)
            .iter()
            .enumerate()
            .map(|(i, k)| find(k).unwrap_or(i.min(t.columns.len().saturating_sub(1))))
            .collect();
    }
}

/// Which of the arm's springs (top, bottom) are made of bands.
pub fn banded_springs(doc: &Document) -> [bool; 2] {
    let b = |j| doc.spring_bands().iter().any(|s| s.spring == j);
    [b(1), b(2)]
}

/// Which of the arm's springs (top, bottom) are steel springs.
pub fn steel_springs(doc: &Document) -> [bool; 2] {
    [doc.spring_coil(1).is_some(), doc.spring_coil(2).is_some()]
}

impl Tool for MeasureView {
    type Action = MeasureAction;
    const NAME: &'static str = "measurements";
    const PLACE: Place = Place::Tab(crate::view::Tab::Measurements);

    fn apply(&mut self, action: MeasureAction, cx: &mut Cx) {
        match action {
            MeasureAction::Import(p) if p.as_os_str().is_empty() => {
                cx.error("Type the path of the rig table to import")
            }
            MeasureAction::Import(p) => self.start_import(p, cx),
            MeasureAction::Recompute => self.recompute(cx.doc),
            MeasureAction::ExportCsv => cx.then.push(Action::Browse(EXPORT_CSV)),
            MeasureAction::WriteCsv(p) => self.write_csv(&p, cx),
            MeasureAction::ExportPng => cx.then.push(Action::Browse(EXPORT_PNG)),
            MeasureAction::IdentifyRun => self.start_identify(cx),
            MeasureAction::IdentifyCancel => self.identify.run.cancel(),
            MeasureAction::IdentifyApply => self.apply_identified(cx),
        }
    }

    /// Takes a finished rig import (a failed one leaves the measurements as they were) and a
    /// finished identification.
    fn poll(&mut self, cx: &mut Cx) {
        if self.import.poll() {
            self.imported(cx);
        }
        self.identify.run.poll();
    }

    fn wait(&mut self, cx: &mut Cx) {
        if self.import.wait() {
            self.imported(cx);
        }
        self.identify.run.wait();
    }

    /// The comparison follows the document (an arm edit, an undo) and the mapping.
    fn refresh(&mut self, cx: &mut Cx) {
        let key = self.key(cx.doc.revision());
        if key.is_some() && self.computed_for != key {
            self.recompute(cx.doc);
        }
    }

    fn busy(&self) -> bool {
        self.import.is_running() || self.identify.run.is_running()
    }

    /// The readings were of the replaced project's prototype: a new or another project starts
    /// without them (the Identify form's choices stay).
    fn forget(&mut self) {
        self.import.clear();
        self.identify.run.clear();
        self.path.clear();
        self.table = None;
        self.mapping.clear();
        self.sets.clear();
        self.error = None;
        self.selected = 0;
        self.computed_for = None;
    }

    fn session(&self, revision: u64, into: &mut Session) {
        into.rig = (!self.sets.is_empty()).then(|| (self.path.clone(), self.sets.clone()));
        into.identified = self.identify.run.ok().map(|r| (r.clone(), self.identify.run.is_stale(revision)));
    }

    fn ui(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        self.panel(ui, show, actions);
    }
}

impl MeasureView {
    /// Imports a rig table in the background, in its own slot (a band fit may be running).
    fn start_import(&mut self, p: PathBuf, cx: &mut Cx) {
        if let Some(s) = self.import.status() {
            cx.error(format!("Busy {} ({:.0} s so far): wait for it to finish", s.label, s.elapsed_s));
            return;
        }
        // The path becomes the readings' once they are in (a failed import changes nothing).
        self.import.start(format!("importing {}", p.display()), cx.doc.revision(), 0, move |_| {
            let t = poise_core::io::import::import_file(&p, &Default::default()).map_err(|e| e.to_string())?;
            Ok((p.display().to_string(), t))
        });
    }

    fn imported(&mut self, cx: &mut Cx) {
        let Some(r) = self.import.take_result() else { return };
        match r {
            Ok((path, t)) => {
                let (rows, skipped) = (t.rows(), t.rows_skipped_count);
                // A table that reads but cannot be compared (not a rig table) leaves the readings
                // there were, as a file that cannot be read does.
                let before = self.clone();
                self.path = path;
                self.set_table(t);
                self.auto_map();
                self.recompute(cx.doc);
                match self.error.take() {
                    Some(e) if cx.doc.arm().is_some() => {
                        let number = self.table_number;
                        let identify = std::mem::take(&mut self.identify);
                        let import = std::mem::take(&mut self.import);
                        *self = MeasureView { table_number: number, identify, import, ..before };
                        cx.error(format!("Rig import failed, nothing changed: {e}"));
                    }
                    e => {
                        self.error = e;
                        cx.info(format!("Imported {rows} rig rows ({skipped} unreadable)"));
                    }
                }
            }
            Err(e) => cx.error(format!("Rig import failed, nothing changed: {e}")),
        }
    }

    /// Identifies the prototype from the imported readings on a worker thread.
    fn start_identify(&mut self, cx: &mut Cx) {
        if self.identify.run.is_running() {
            return;
        }
        let Some(t) = self.mapped_table() else {
            cx.error("Identify: import rig readings first");
            return;
        };
        let Some(spec) = cx.doc.arm().cloned() else {
            cx.error("Identify: not an arm-support project");
            return;
        };
        let bands =
            match poise_core::arm::identify::BandedSpring::from_project(cx.doc.materials(), cx.doc.spring_bands()) {
                Ok(b) => b,
                Err(e) => {
                    cx.error(format!("Identify: {e}"));
                    return;
                }
            };
        let names = self.identify.targets(banded_springs(cx.doc), steel_springs(cx.doc));
        let friction = self.identify.friction;
        let coils = cx.doc.project().spring_coils.clone();
        self.identify.run.clear();
        self.identify.run.start("identifying", cx.doc.revision(), 0, move |_| {
            use poise_core::arm::identify::{IdentifyOptions, Target, identify};
            let arm = spec.design().map_err(|e| e.to_string())?;
            let rig = spec.rig.unwrap_or(poise_core::arm::design::Rig { ms_kg: 0.0, ss_m: 0.0 });
            let (_, pts) = poise_core::arm::rig::rig_points(&t).map_err(|e| e.to_string())?;
            let targets: Vec<Target> =
                names.iter().map(|n| Target::parse(n)).collect::<poise_core::Result<_>>().map_err(|e| e.to_string())?;
            identify(&arm, &rig, &pts, &targets, &IdentifyOptions { friction, bands, coils }).map_err(|e| e.to_string())
        });
    }

    /// The project becomes the prototype as identified, re-balanced by d and b: one undo step.
    fn apply_identified(&mut self, cx: &mut Cx) {
        let Some(Ok(r)) = self.identify.run.result() else { return };
        if self.identify.run.revision() != cx.doc.revision() {
            cx.error("The design changed since the identification: identify again");
            return;
        }
        if !r.confounded.is_empty() {
            cx.error(format!(
                "Not applied: {} are not determined apart by the readings; fix some of them and identify again",
                r.confounded.iter().flatten().cloned().collect::<Vec<_>>().join(", ")
            ));
            return;
        }
        let (Some(dd), Some(db)) = (r.adjustment.d_mm, r.adjustment.b_mm) else { return };
        let Some(mut spec) = cx.doc.arm().cloned() else { return };
        use poise_core::arm::design::ArmParam;
        let mut arm = r.arm.clone();
        let (d, b) = (arm.get(ArmParam::D) + dd / 1e3, arm.get(ArmParam::B) + db / 1e3);
        if let Err(e) = arm.set(ArmParam::D, d).and_then(|_| arm.set(ArmParam::B, b)) {
            cx.error(format!("Cannot apply the adjustment: {e}"));
            return;
        }
        spec.rig = Some(r.rig);
        // Identified mount offsets are the prototype's too.
        let mut bands = cx.doc.spring_bands().to_vec();
        r.write_mount_offsets(&mut bands);
        // So are identified steel springs (their F_i and rate as built).
        let mut coils = cx.doc.project().spring_coils.clone();
        r.write_steel(&mut coils);
        let label = "apply the identified prototype's adjustment";
        if let Err(e) = cx.doc.set_arm_design_with(label, &spec, &arm, bands, coils) {
            cx.error(e);
            return;
        }
        cx.info(format!(
            "The prototype as identified, re-balanced: d {}, b {} (one undo step)",
            poise_core::units::Unit::Length.signed(dd * 1e-3),
            poise_core::units::Unit::Length.signed(db * 1e-3)
        ));
    }

    /// Compares the imported rig readings with the ideal and predicted lines.
    pub fn recompute(&mut self, doc: &Document) {
        let Some(t) = self.mapped_table() else { return };
        self.computed_for = self.key(doc.revision());
        let Some(spec) = doc.arm() else {
            // Nothing of another project's comparison stays drawn or exported.
            self.sets.clear();
            self.error = Some("not an arm-support project: no arm parameters or rig to compare with".into());
            return;
        };
        let r = spec.design().and_then(|arm| {
            let rig = spec.rig.unwrap_or(poise_core::arm::design::Rig { ms_kg: 0.0, ss_m: 0.0 });
            let (_, pts) = poise_core::arm::rig::rig_points(&t)?;
            poise_core::arm::rig::compare(&arm, &rig, &pts, &poise_core::arm::rig::SpringLaws::of(doc.project()))
        });
        match r {
            Ok(sets) => {
                self.selected = self.selected.min(sets.len().saturating_sub(1));
                self.sets = sets;
                self.error = None;
            }
            Err(e) => {
                self.sets.clear();
                self.error = Some(e.to_string());
            }
        }
    }

    /// Writes the comparison as CSV (atomically).
    pub fn write_comparison_csv(&self, path: &Path) -> Result<(), String> {
        poise_core::io::fs::atomic_write(path, comparison_csv(&self.sets).as_bytes()).map_err(|e| e.to_string())
    }

    fn write_csv(&self, path: &Path, cx: &mut Cx) {
        match self.write_comparison_csv(path) {
            Ok(()) => cx.info(format!("Wrote {}", path.display())),
            Err(e) => cx.error(format!("Could not export: {e}")),
        }
    }
}

/// The comparison as CSV.
pub fn comparison_csv(sets: &[SetComparison]) -> String {
    let mut s = String::from(
        "phi1_deg,phi2_deg,phi4_deg,type,phi3_deg,sequence,site,measured_N,ideal_N,predicted_N,deviation_N\n",
    );
    for set in sets {
        for p in &set.points {
            s.push_str(&format!(
                "{},{},{},{},{},{},{},{},{},{},{}\n",
                set.phi1_deg,
                set.phi2_deg,
                set.phi4_deg,
                set.kind,
                p.phi3_deg,
                p.sequence,
                if p.site == Site::Elbow { "elbow" } else { "wrist" },
                p.measured_n,
                p.ideal_n,
                p.predicted_n.map_or(String::new(), |v| v.to_string()),
                p.deviation_n
            ));
        }
    }
    s
}
