//! What a tool is: a [`Tool`] owns its settings, its background job, its cache and its own
//! actions; the workbench hands it a [`Cx`] (the document, the view, the status line) to act on
//! and a [`Show`] (plain data) to draw from. Tools never name the workbench or each other: what
//! one needs of the others' results comes as the [`Session`] in [`Cx::session`].

use std::fmt::Debug;

use crate::action::Action;
use crate::document::Document;
use crate::live::LiveAnalysis;
use crate::message::Message;
use crate::prefs::Preferences;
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

/// What a tool's action type is: plain data the workbench's `Action` carries (every such type
/// is one, nothing to declare).
pub trait IsToolAction: Debug + Clone + PartialEq + Send + 'static {}

impl<A: Debug + Clone + PartialEq + Send + 'static> IsToolAction for A {}

/// What a tool acts on.
#[derive(Debug)]
pub struct Cx<'a> {
    pub doc: &'a mut Document,
    pub live: &'a LiveAnalysis,
    pub view: &'a mut ViewState,
    pub message: &'a mut Message,
    /// Actions for the workbench to apply after this one (a file dialog, another tool's).
    pub then: &'a mut Vec<Action>,
    /// The other tools' results, while an action that asked for them ([`Tool::needs_session`])
    /// is applied; `None` otherwise.
    pub session: Option<Session>,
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

/// What the tools put on the linkage canvas, as plain data the editor draws (and the inspector
/// and the status bar read): filled by [`Tool::overlay`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Overlay<'a> {
    /// Every subdivided spring at the current pose.
    pub subdivisions: &'a [crate::scene::SubScene],
    /// The selected point's locus (where it may be while balance holds), in the coordinates of
    /// the link given.
    pub locus: Option<(&'a poise_core::linkage::locus::Locus, usize)>,
}

impl<'a> Overlay<'a> {
    /// Spring `j`'s subdivision at this pose, where it is subdivided.
    pub fn subdivision(&self, j: usize) -> Option<&'a crate::scene::SubScene> {
        self.subdivisions.iter().find(|s| s.spring == j)
    }
}

/// One way a tool offers to make the selected spring (the inspector's "Realise as").
#[derive(Debug, Clone, PartialEq)]
pub struct Realisation {
    /// Its place among the choices (ideal first).
    pub order: u8,
    pub label: &'static str,
    pub tip: &'static str,
    /// The spring is made this way now.
    pub chosen: bool,
    /// What choosing it does (nothing where it is chosen already or made elsewhere).
    pub then: Vec<Action>,
}

/// A tool is `Clone` for an offscreen copy of the workbench (a panel drawn to a PNG): its
/// settings and results, never a running job ([`crate::job::JobSlot`] clones empty).
pub trait Tool: Default + Clone + Debug + 'static {
    /// What its panels ask of it.
    type Action: IsToolAction;
    /// Its name (in messages and the registry).
    const NAME: &'static str;
    const PLACE: Place;

    /// Applies one of its actions.
    fn apply(&mut self, action: Self::Action, cx: &mut Cx);

    /// Whether `action` needs the other tools' results ([`Cx::session`]: the report's export).
    fn needs_session(_action: &Self::Action) -> bool {
        false
    }

    /// Its action for a workbench command it owns (a menu item that opens its window or asks
    /// for a file), given its state; `None` for the others.
    fn command(&self, _cmd: crate::commands::Command) -> Option<Self::Action> {
        None
    }

    /// Whether command `cmd`, where it owns it, can run now (its menu item is greyed otherwise).
    fn can_run(&self, _cmd: crate::commands::Command) -> bool {
        true
    }

    /// What it draws on the linkage canvas (see [`Overlay`]).
    fn overlay<'a>(&'a self, _doc: &Document, _view: &ViewState, _into: &mut Overlay<'a>) {}

    /// Its action for a point dragged on the canvas with balance kept (the followers re-solve);
    /// `target_m` in the point's link frame.
    fn drag_balanced(
        &self,
        _point: poise_core::linkage::locus::LocusPoint,
        _target_m: [f64; 2],
    ) -> Option<Self::Action> {
        None
    }

    /// The ways it offers to make spring `spring` (the inspector's "Realise as").
    fn realisations(&self, _doc: &Document, _spring: usize, _into: &mut Vec<Realisation>) {}

    /// Its section in the inspector under the selection (drawn for every selection; most tools
    /// draw nothing).
    fn inspector_section(&mut self, _ui: &mut egui::Ui, _show: &Show, _actions: &mut Vec<Action>) {}

    /// Draws panel `panel` where it is this tool's (headless rendering of one panel); whether it
    /// was.
    fn panel_ui(&mut self, _panel: crate::action::PanelKind, _ui: &mut egui::Ui, _gpu_3d: bool) -> bool {
        false
    }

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
