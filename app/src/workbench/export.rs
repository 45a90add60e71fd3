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

/// The session's results for the report, each with whether it is stale (computed for an
/// earlier revision of the design).
struct Session {
    rig: Option<(String, Vec<poise_core::arm::rig::SetComparison>)>,
    identified: Option<(poise_core::arm::identify::Identified, bool)>,
    tolerance: Option<(poise_core::robust::tolerance::ToleranceReport, bool)>,
    payload: Option<(poise_core::robust::payload::PayloadReport, bool)>,
}

/// Builds what `kind` writes (text) from the project and the session's results.
fn build(
    kind: ExportKind,
    project: &poise_core::Project,
    joint_angles: &[f64],
    session: Session,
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
            // The report draws the reference pose (the pose shown is the drawing's).
            let Session { rig, identified, tolerance, payload } = &session;
            let inputs = export::report::ReportInputs {
                date,
                pose_rad: None,
                rig: rig.as_ref().map(|(n, s)| (n.as_str(), s.as_slice())),
                identified: identified.as_ref().map(|x| &x.0),
                tolerance: tolerance.as_ref().map(|x| &x.0),
                payload: payload.as_ref().map(|x| &x.0),
                stale: export::report::Stale {
                    rig: false,
                    identified: identified.as_ref().is_some_and(|x| x.1),
                    tolerance: tolerance.as_ref().is_some_and(|x| x.1),
                    payload: payload.as_ref().is_some_and(|x| x.1),
                },
            };
            export::report::report(project, &inputs)
        }
    }
}

impl Workbench {
    /// Starts writing `kind` to `path` in the background; the status line says when it is done.
    pub fn start_export(&mut self, kind: ExportKind, path: PathBuf) {
        if self.export.is_running() {
            self.error("An export is running: wait for it to finish");
            return;
        }
        let project = self.doc.to_project();
        // The drawing is of the pose shown (while animating, the pose the sweep started from).
        let shown_deg = if self.view.animate && !self.view.anim_base_deg.is_empty() {
            self.view.anim_base_deg.clone()
        } else {
            self.view.joint_deg.clone()
        };
        let joint_angles: Vec<f64> = shown_deg.iter().map(|a| a.to_radians()).collect();
        // Every result the session computed for this document goes in the report, marked
        // stale where the design changed since (they are dropped on New and Open).
        let rev = self.doc.revision();
        let rig = (!self.measure.sets.is_empty()).then(|| (self.measure.path.clone(), self.measure.sets.clone()));
        let identified = self.identify.run.ok().map(|r| (r.clone(), self.identify.run.is_stale(rev)));
        let tolerance = self.tolerance.run.ok().map(|r| (r.clone(), self.tolerance.run.is_stale(rev)));
        let payload = self.payload.run.ok().map(|r| (r.clone(), self.payload.run.is_stale(rev)));
        let session = Session { rig, identified, tolerance, payload };
        self.info(format!("Exporting {} to {}…", kind.what(), path.display()));
        self.export.start(format!("exporting {}", kind.what()), self.doc.revision(), 0, move |_| {
            let text = build(kind, &project, &joint_angles, session).map_err(|e| e.to_string())?;
            poise_core::io::fs::atomic_write(&path, text.as_bytes()).map_err(|e| e.to_string())?;
            Ok(format!("Wrote {} to {}", kind.what(), path.display()))
        });
    }

    /// Takes a finished export.
    pub fn poll_export(&mut self) {
        if self.export.poll() {
            self.export_answered();
        }
    }

    fn export_answered(&mut self) {
        match self.export.take_result() {
            Some(Ok(m)) => self.info(m),
            Some(Err(e)) => self.error(format!("Could not export: {e}")),
            None => {}
        }
    }

    pub fn export_busy(&self) -> bool {
        self.export.is_running()
    }

    /// Waits for an export (scripts and tests).
    pub fn export_wait(&mut self) {
        if self.export.wait() {
            self.export_answered();
        }
    }
}
