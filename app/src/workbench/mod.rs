//! The workbench: the open document, its live analysis and the view, with one `ui` that draws
//! the whole window. Panels only draw and report [`Action`]s; the workbench applies them.

mod actions;
mod arm;
mod files;
mod layout;
mod solve;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use poise_core::io::examples;
use poise_core::{Design, Param, Project, SolveOptions, SolveReport};

use crate::commands::Command;
use crate::document::Document;
use crate::live::LiveAnalysis;
use crate::panels;
use crate::panels::files::{FileBrowser, FilePurpose};
use crate::prefs::Preferences;
use crate::tools::{Cx, Tools};
use crate::undo::Edit;
use crate::view::ViewState;

pub use crate::action::{Action, PanelKind, PanelToggle, Pending, Tab, UnsavedAnswer};

pub use crate::message::Message;

/// The embedded default project: the reference arm support, balanced.
pub fn default_project() -> Project {
    examples::example("arm-support").unwrap_or_else(|_| case4_project())
}

/// The method's Example 2, case 4, solved so that it opens balanced.
pub fn case4_project() -> Project {
    let mut project = examples::example("paper1-ex2-case4").unwrap_or_else(|_| blank_project());
    if let (Ok(design), Ok(unknowns)) = (project.design(), project.unknowns())
        && let Ok(r) = design.solve(&unknowns, &SolveOptions::default())
        && r.is_solved()
    {
        project.set_design(&r.design, &unknowns);
    }
    project
}

/// A new project: one pendulum link balanced by one spring from the world.
pub fn blank_project() -> Project {
    let mut d = Design::new(poise_core::Linkage::from_pairs(None, &[(1, 2)]).expect("1-2 is a valid layout"));
    for (n, v) in [("L2", 0.3), ("m2", 1.0), ("sx2", 0.15), ("ay1", 0.1), ("bx1", 0.15), ("k1", 98.1)] {
        let _ = d.set_named(n, v);
    }
    let k1 = Param::K(1);
    let mut p = Project::from_design("Untitled", &d, &[k1]);
    p.name = String::new();
    p
}

/// The Solve command: its job on a worker thread and what the last solve said.
#[derive(Debug, Default)]
pub struct Solver {
    /// The diagnosis of the last solve, in words.
    pub diagnosis: Vec<String>,
    /// The unknowns an under-determined solve left free (offered to be marked known).
    pub free: Vec<Param>,
    /// The document revision the diagnosis is for.
    revision: u64,
    /// A solve on a worker thread; a result for an edited design (another revision) is dropped.
    job: crate::job::JobSlot<SolveReport>,
}

/// Files: the action waiting on the unsaved-changes guard, the dialogs, closing.
#[derive(Debug, Default)]
pub struct FileState {
    pub pending: Option<Pending>,
    /// Use native file dialogs (off in tests and headless rendering, and once one turned out
    /// not to exist: then Poise's own browser serves).
    pub native_dialogs: bool,
    /// Poise's own file browser, while it is open.
    pub files: Option<FileBrowser>,
    /// Close without asking again (after the user said so).
    pub close_confirmed: bool,
}

#[derive(Debug)]
pub struct Workbench {
    pub doc: Document,
    pub view: ViewState,
    pub live: LiveAnalysis,
    pub prefs: Preferences,
    pub message: Message,
    /// The Solve command's job and what the last solve said.
    pub solver: Solver,
    /// Files: what waits on the unsaved-changes guard, the dialogs, closing.
    pub file_state: FileState,
    pub tab: Tab,
    /// Every tool: its settings, job, cache and panels ([`crate::tools`]).
    pub tools: Tools,
    pub arm_view: crate::panels::arm::ArmView,
    /// The wgpu 3D renderer is installed in the renderer that draws this workbench.
    pub gpu_3d: bool,
    title: String,
}

impl Workbench {
    pub fn new(doc: Document, prefs: Preferences) -> Workbench {
        let links = doc.design().linkage().links();
        let mut wb = Workbench {
            doc,
            view: ViewState::new(links),
            live: LiveAnalysis::default(),
            prefs,
            message: Message::default(),
            solver: Solver::default(),
            file_state: FileState::default(),
            tab: Tab::Linkage,
            tools: Tools::default(),
            arm_view: Default::default(),
            gpu_3d: false,
            title: String::new(),
        };
        wb.refresh();
        wb
    }

    /// A workbench on the embedded default project.
    pub fn with_default_project(prefs: Preferences) -> Workbench {
        let doc = Document::from_project(default_project(), None)
            .or_else(|_| Document::from_project(blank_project(), None))
            .expect("the blank project is valid");
        Workbench::new(doc, prefs)
    }

    /// Brings the view and the analysis up to date with the document.
    pub fn refresh(&mut self) {
        // A solve's diagnosis and message are about the design it solved: an edit, a Grow, an
        // applied adjustment or an undo since makes them history.
        if self.solver.revision != self.doc.revision()
            && !(self.solver.diagnosis.is_empty() && self.solver.free.is_empty())
        {
            self.solver.diagnosis.clear();
            self.solver.free.clear();
        }
        if self.message.for_revision.is_some_and(|r| r != self.doc.revision()) {
            self.message = Message::default();
        }
        let l = self.doc.design().linkage();
        self.view.fit_to_linkage(l.links(), l.springs().len());
        let angles = self.view.joint_rad();
        self.live.update(&self.doc, &angles, self.view.sweep_joint);
        self.with_tools(|tools, cx| tools.refresh(cx));
    }

    /// Runs `f` on the tools with what they act on; then applies what they asked for next.
    pub(crate) fn with_tools<R>(&mut self, f: impl FnOnce(&mut Tools, &mut Cx) -> R) -> R {
        let mut then = Vec::new();
        let r = {
            let mut cx = Cx {
                doc: &mut self.doc,
                live: &self.live,
                view: &mut self.view,
                message: &mut self.message,
                then: &mut then,
                session: None,
            };
            f(&mut self.tools, &mut cx)
        };
        for a in then {
            self.apply(a);
        }
        r
    }

    /// Waits for every background job, the solve's and the tools' (tests, headless rendering,
    /// scripts), and takes their answers.
    pub fn wait(&mut self) {
        self.solve_wait();
        self.with_tools(|tools, cx| tools.wait(cx));
        self.refresh();
    }

    /// Whether any background job runs.
    pub fn busy(&self) -> bool {
        self.solver.job.is_running() || self.tools.busy()
    }

    pub fn info(&mut self, text: impl Into<String>) {
        self.message = Message::info(text);
    }

    /// A message about the design as it is now (it goes when the design changes).
    pub fn about_design(&mut self, text: impl Into<String>, is_error: bool) {
        self.message = Message { text: text.into(), is_error, for_revision: Some(self.doc.revision()) };
    }

    pub fn error(&mut self, text: impl Into<String>) {
        self.message = Message::error(text);
    }

    pub fn is_solving(&self) -> bool {
        self.solver.job.is_running()
    }

    pub fn solve_progress(&self) -> Option<usize> {
        self.solver.job.progress().map(|p| p.0)
    }

    /// The window title: file name and an unsaved-changes mark.
    pub fn window_title(&self) -> String {
        format!("{}{} — Poise", self.doc.name(), if self.doc.is_dirty() { " •" } else { "" })
    }
}
