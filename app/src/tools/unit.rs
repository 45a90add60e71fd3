//! What a tool is: a [`Tool`] owns its settings, its background job, its cache and its own
//! actions; the workbench hands it a [`Cx`] (the document, the view, the status line) to act on
//! and a [`Show`] (plain data) to draw from. Tools never name the workbench or each other: what
//! one needs from another goes through [`Peers`].

use std::fmt::Debug;

use crate::action::Action;
use crate::document::Document;
use crate::live::LiveAnalysis;
use crate::message::Message;
use crate::prefs::Preferences;
pub use crate::tools::boxed::{IsToolAction, ToolAction};
use crate::view::{Tab, ViewState};

/// Where a tool draws itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// In a view tab's central area (side by side with the tab's other tools).
    Tab(Tab),
    /// In its own window, which it opens and closes itself.
    Window,
    /// A section of the inspector, below the selection.
    Inspector,
    /// Nowhere: it works from the menu (File › Export).
    Menu,
}

/// The results of this session that the design report includes, each with whether it is stale
/// (computed for an earlier revision of the design).
#[derive(Debug, Clone, Default)]
pub struct Session {
    pub rig: Option<(String, Vec<poise_core::arm::rig::SetComparison>)>,
    pub identified: Option<(poise_core::arm::identify::Identified, bool)>,
    pub tolerance: Option<(poise_core::robust::tolerance::ToleranceReport, bool)>,
    pub payload: Option<(poise_core::robust::payload::PayloadReport, bool)>,
}

/// What a tool may ask of the others.
pub trait Peers {
    /// Every tool's results for the report, at document revision `revision`.
    fn session(&self, revision: u64) -> Session;
}

/// No peers (a tool on its own, in tests).
impl Peers for () {
    fn session(&self, _: u64) -> Session {
        Session::default()
    }
}

/// What a tool acts on.
#[derive(Debug)]
pub struct Cx<'a> {
    pub doc: &'a mut Document,
    pub live: &'a LiveAnalysis,
    pub view: &'a mut ViewState,
    pub message: &'a mut Message,
    /// Actions for the workbench to apply after this one (a file dialog, another tool's).
    pub then: &'a mut Vec<Action>,
}

impl Cx<'_> {
    pub fn info(&mut self, text: impl Into<String>) {
        *self.message = Message::info(text);
    }

    pub fn error(&mut self, text: impl Into<String>) {
        *self.message = Message::error(text);
    }
}

/// What a tool draws from.
#[derive(Debug, Clone, Copy)]
pub struct Show<'a> {
    pub doc: &'a Document,
    pub live: &'a LiveAnalysis,
    pub view: &'a ViewState,
    pub prefs: &'a Preferences,
    /// The wgpu 3D renderer is installed.
    pub gpu_3d: bool,
}

/// One tool of the workbench.
/// A tool's [`Tool::poll`], [`Tool::wait`], [`Tool::busy`] and [`Tool::forget`] for one
/// [`crate::job::JobSlot`] field that holds its background work and nothing else to update.
macro_rules! job_slot_hooks {
    ($field:ident) => {
        fn poll(&mut self, _: &mut $crate::tools::Cx) {
            self.$field.poll();
        }

        fn wait(&mut self, _: &mut $crate::tools::Cx) {
            self.$field.wait();
        }

        fn busy(&self) -> bool {
            self.$field.is_running()
        }

        fn forget(&mut self) {
            self.$field.clear();
        }
    };
}
pub(crate) use job_slot_hooks;

pub trait Tool: Default + Debug + 'static {
    /// What its panels ask of it.
    type Action: IsToolAction;
    /// Its name (in messages and the registry).
    const NAME: &'static str;
    const PLACE: Place;

    /// Applies one of its actions; `peers` are the other tools.
    fn apply(&mut self, action: Self::Action, cx: &mut Cx, peers: &dyn Peers);

    /// Takes finished background work (every frame).
    fn poll(&mut self, _cx: &mut Cx) {}

    /// Brings its caches up to date after the document or the pose changed.
    fn refresh(&mut self, _cx: &mut Cx) {}

    /// Waits for its background work (tests, headless rendering, scripts).
    fn wait(&mut self, cx: &mut Cx) {
        self.poll(cx);
    }

    /// Whether background work runs (the window keeps repainting).
    fn busy(&self) -> bool {
        false
    }

    /// The document was replaced: results computed for the old one go, settings stay.
    fn forget(&mut self) {}

    /// What it adds to the design report.
    fn session(&self, _revision: u64, _into: &mut Session) {}

    /// Its state for an offscreen copy of the workbench (a panel exported as PNG): settings and
    /// results, never a running job.
    fn copy_view(&self) -> Self {
        Self::default()
    }

    /// Draws it in its place ([`Place::Tab`], [`Place::Inspector`]).
    fn ui(&mut self, _ui: &mut egui::Ui, _show: &Show, _actions: &mut Vec<Action>) {}

    /// Draws its window ([`Place::Window`]).
    fn window(&mut self, _ctx: &egui::Context, _show: &Show, _actions: &mut Vec<Action>) {}
}

/// The robustness scenario of a project: its balanced design (its unknowns solved and verified).
/// Run on a worker thread: the solve may take a while.
pub fn scenario(project: &poise_core::Project) -> Result<poise_core::robust::Scenario, String> {
    let b = poise_core::Balanced::from_project(project).map_err(|e| e.to_string())?;
    poise_core::robust::Scenario::from_balanced(&b).map_err(|e| e.to_string())
}
