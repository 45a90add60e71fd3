//! File › Export: the drawing (SVG, DXF), the cut list and the design report, built and written
//! on a worker thread from a snapshot of the project and the results the other tools computed in
//! this session (their [`Session`], marked stale where the design changed since).

pub mod action;
pub use action::{ExportAction, ExportKind};
use std::path::PathBuf;

use crate::action::{Action, FilePurpose};
use crate::commands::Command;
use crate::tools::{Cx, Place, Session, Tool};

pub const SVG: FilePurpose = FilePurpose {
    title: "Export the drawing (SVG, ISO sheet)",
    verb: "Export",
    extensions: &["svg"],
    writes: true,
    file_name: "drawing.svg",
    then: |p| ExportAction::Write(ExportKind::Svg, p).into(),
};
pub const DXF: FilePurpose = FilePurpose {
    title: "Export the drawing (DXF, 1:1)",
    verb: "Export",
    extensions: &["dxf"],
    writes: true,
    file_name: "drawing.dxf",
    then: |p| ExportAction::Write(ExportKind::Dxf, p).into(),
};
pub const CUT_LIST: FilePurpose = FilePurpose {
    title: "Export the cut list (CSV)",
    verb: "Export",
    extensions: &["csv"],
    writes: true,
    file_name: "cut-list.csv",
    then: |p| ExportAction::Write(ExportKind::CutList, p).into(),
};
pub const REPORT: FilePurpose = FilePurpose {
    title: "Export the design report (HTML)",
    verb: "Export",
    extensions: &["html", "htm"],
    writes: true,
    file_name: "report.html",
    then: |p| ExportAction::Write(ExportKind::Report, p).into(),
};

impl ExportKind {
    /// Where to write it.
    pub fn purpose(self) -> FilePurpose {
        match self {
            ExportKind::Svg => SVG,
            ExportKind::Dxf => DXF,
            ExportKind::CutList => CUT_LIST,
            ExportKind::Report => REPORT,
        }
    }

    fn what(self) -> &'static str {
        match self {
            ExportKind::Svg => "the drawing (SVG)",
            ExportKind::Dxf => "the drawing (DXF)",
            ExportKind::CutList => "the cut list",
            ExportKind::Report => "the design report",
        }
    }
}

/// Builds what `kind` writes (text) from the project and the session's results, and where the
/// design written is not balanced, its verdict.
fn build(
    kind: ExportKind,
    project: &poise_core::Project,
    joint_angles: &[f64],
    session: Session,
) -> poise_core::Result<(String, Option<String>)> {
    // A design that names no unknowns is documented as it stands, balanced or not (a prototype
    // as built): the report says its verdict at its head, the drawing by its title block. One
    // that names unknowns is documented solved and verified.
    let built = poise_core::Built::of_project(project)?;
    Ok((write_of(kind, &built, joint_angles, session)?, built.warning()))
}

/// What `kind` writes of `project`.
fn write_of(
    kind: ExportKind,
    project: &poise_core::Built,
    joint_angles: &[f64],
    session: Session,
) -> poise_core::Result<String> {
    use poise_core::export;
    let date = export::today();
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

/// The export being written.
#[derive(Debug, Clone, Default)]
pub struct Export {
    run: crate::job::JobSlot<String>,
}

impl Tool for Export {
    type Action = ExportAction;
    const NAME: &'static str = "export";
    const PLACE: Place = Place::Menu;

    /// One export at a time: the menu greys the others while one is written.
    fn can_run(&self, cmd: Command) -> bool {
        self.command(cmd).is_none() || !self.run.is_running()
    }

    /// The export asks where to write only where it can write (it says why not).
    fn command(&self, cmd: Command) -> Option<ExportAction> {
        let kind = match cmd {
            Command::ExportDrawingSvg => ExportKind::Svg,
            Command::ExportDrawingDxf => ExportKind::Dxf,
            Command::ExportCutList => ExportKind::CutList,
            Command::ExportReport => ExportKind::Report,
            _ => return None,
        };
        Some(ExportAction::Ask(kind))
    }

    fn apply(&mut self, action: ExportAction, cx: &mut Cx) {
        match action {
            ExportAction::Ask(kind) => cx.then.push(Action::Browse(kind.purpose())),
            ExportAction::Write(kind, path) => {
                // Every result the session computed for this document goes in the report,
                // marked stale where the design changed since (they are dropped on New and Open).
                let session = cx.session.take().unwrap_or_default();
                self.start(kind, path, cx, session)
            }
        }
    }

    fn needs_session(action: &ExportAction) -> bool {
        matches!(action, ExportAction::Write(ExportKind::Report, _))
    }

    fn poll(&mut self, cx: &mut Cx) {
        if self.run.poll() {
            self.answered(cx);
        }
    }

    fn wait(&mut self, cx: &mut Cx) {
        if self.run.wait() {
            self.answered(cx);
        }
    }

    fn busy(&self) -> bool {
        self.run.is_running()
    }

    fn forget(&mut self) {
        self.run.clear();
    }
}

impl Export {
    /// Starts writing `kind` to `path` in the background; the status line says when it is done.
    fn start(&mut self, kind: ExportKind, path: PathBuf, cx: &mut Cx, session: Session) {
        if self.run.is_running() {
            cx.error("An export is running: wait for it to finish");
            return;
        }
        let project = cx.doc.to_project();
        // The drawing is of the pose shown (while animating, the pose the sweep started from).
        let shown_deg = if cx.view.animation.on && !cx.view.animation.base_deg.is_empty() {
            cx.view.animation.base_deg.clone()
        } else {
            cx.view.joint_deg.clone()
        };
        let joint_angles: Vec<f64> = shown_deg.iter().map(|a| a.to_radians()).collect();
        cx.info(format!("Exporting {} to {}…", kind.what(), path.display()));
        self.run.start(format!("exporting {}", kind.what()), cx.doc.revision(), 0, move |_| {
            let (text, warning) = build(kind, &project, &joint_angles, session).map_err(|e| e.to_string())?;
            poise_core::io::fs::atomic_write(&path, text.as_bytes()).map_err(|e| e.to_string())?;
            Ok(match warning {
                None => format!("Wrote {} to {}", kind.what(), path.display()),
                // The verdict's words without its numbers, which an edit would leave stale here.
                Some(w) => format!(
                    "Wrote {} of the design as built, which is {}, to {}",
                    kind.what(),
                    w.split(" (").next().unwrap_or(&w),
                    path.display()
                ),
            })
        });
    }

    fn answered(&mut self, cx: &mut Cx) {
        match self.run.take_result() {
            Some(Ok(m)) => cx.info(m),
            Some(Err(e)) => cx.error(format!("Could not export: {e}")),
            None => {}
        }
    }
}
