//! File › Export: the drawing (SVG, DXF), the cut list and the design report, built and written
//! on a worker thread from a snapshot of the project and the results computed in this session
//! (the rig comparison, identification and tolerance analysis where current).

use std::path::PathBuf;

use super::*;

/// What an export writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportKind {
    Svg,
    Dxf,
    CutList,
    Report,
}

impl ExportKind {
    fn what(self) -> &'static str {
        match self {
            ExportKind::Svg => "the drawing (SVG)",
            ExportKind::Dxf => "the drawing (DXF)",
            ExportKind::CutList => "the cut list",
            ExportKind::Report => "the design report",
        }
    }
}

/// Builds what `kind` writes (text) from the project and the session's results.
fn build(
    kind: ExportKind,
    project: &poise_core::Project,
    joint_angles: &[f64],
    rig: Option<(String, Vec<poise_core::arm::rig::SetComparison>)>,
    identified: Option<poise_core::arm::identify::Identified>,
    tolerance: Option<poise_core::robust::tolerance::ToleranceReport>,
) -> poise_core::Result<String> {
    use poise_core::export;
    let date = export::today();
    // Every export is of the balanced design: the project's unknowns solved and verified.
    let balanced = poise_core::Balanced::from_project(project)?;
    let project = &balanced;
    match kind {
        ExportKind::Svg => Ok(export::svg::to_svg(&export::sheet(project, Some(joint_angles), &date)?)),
        ExportKind::Dxf => export::dxf::to_dxf(&export::sheet(project, Some(joint_angles), &date)?),
        ExportKind::CutList => Ok(export::bom::to_csv(&export::bom::bom(project)?)),
        ExportKind::Report => {
            let inputs = export::report::ReportInputs {
                date,
                pose_rad: Some(joint_angles.to_vec()),
                rig: rig.as_ref().map(|(n, s)| (n.as_str(), s.as_slice())),
                identified: identified.as_ref(),
                tolerance: tolerance.as_ref(),
            };
            export::report::report(project, &inputs)
        }
    }
}

impl Workbench {
    /// Starts writing `kind` to `path` in the background; the status line says when it is done.
    pub fn start_export(&mut self, kind: ExportKind, path: PathBuf) {
        if self.export_job.is_some() {
            self.error("An export is running: wait for it to finish");
            return;
        }
        let project = self.doc.to_project();
        let joint_angles = poise_core::linkage::pose::joint_angles(&self.live.pose_rad);
        let current = |rev: u64| rev == self.doc.revision();
        let rig = (!self.measure.sets.is_empty()).then(|| (self.measure.path.clone(), self.measure.sets.clone()));
        let identified = match &self.identify.result {
            Some(Ok(r)) if current(self.identify.result_revision) => Some(r.clone()),
            _ => None,
        };
        let tolerance = match &self.tolerance.result {
            Some(Ok(r)) if current(self.tolerance.result_revision) => Some(r.clone()),
            _ => None,
        };
        self.info(format!("Exporting {} to {}…", kind.what(), path.display()));
        self.export_job = Some(Job::spawn(format!("exporting {}", kind.what()), self.doc.revision(), 0, move |_| {
            let text = build(kind, &project, &joint_angles, rig, identified, tolerance).map_err(|e| e.to_string())?;
            poise_core::io::project::atomic_write(&path, text.as_bytes()).map_err(|e| e.to_string())?;
            Ok(format!("Wrote {} to {}", kind.what(), path.display()))
        }));
    }

    /// Takes a finished export.
    pub fn poll_export(&mut self) {
        if let Some(j) = &self.export_job
            && let Some(r) = j.poll()
        {
            self.export_job = None;
            match r {
                Ok(m) => self.info(m),
                Err(e) => self.error(format!("Could not export: {e}")),
            }
        }
    }

    pub fn export_busy(&self) -> bool {
        self.export_job.is_some()
    }

    /// Waits for an export (scripts and tests).
    pub fn export_wait(&mut self) {
        while self.export_job.is_some() {
            std::thread::sleep(std::time::Duration::from_millis(1));
            self.poll_export();
        }
    }
}
