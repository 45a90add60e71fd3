//! The workbench: the open document, its live analysis and the view, with one `ui` that draws
//! the whole window. Panels only draw and report [`Action`]s; the workbench applies them.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result};
use poise_core::io::examples;
use poise_core::{Design, Param, Project, SolveOptions, SolveReport};

use crate::commands::Command;
use crate::document::Document;
use crate::job::Job;
use crate::live::LiveAnalysis;
use crate::panels;
use crate::panels::files::{FileBrowser, FilePurpose};
use crate::prefs::Preferences;
use crate::undo::{Edit, ParamChange};
use crate::view::{Selection, ViewState};

/// What a panel asks the workbench to do.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    Command(Command),
    /// One undo step.
    SetParam(Param, f64),
    /// Part of a drag: applied now, one undo step when the drag ends.
    Preview(Param, f64),
    SetUnknown(Param, bool),
    Select(Selection),
    /// Relative joint angle φ_i in degrees.
    SetJoint(usize, f64),
    SetSweepJoint(usize),
    AddSpring(usize, usize),
    RemoveSpring(usize),
    OpenPath(PathBuf),
    BandsImport(PathBuf),
    BandsFit,
    BandsAssign(poise_core::bands::material::SpringBands),
    BandsRemoveMaterial(usize),
    BandsRemoveAssignment(usize),
    BandsExportCsv,
    BandsExportPng,
    /// An arm parameter (SI) changed in the arm form: the linkage follows.
    SetArm(poise_core::arm::design::ArmParam, f64),
    SolveArm(Vec<poise_core::arm::design::ArmParam>),
    MeasureImport(PathBuf),
    MeasureRecompute,
    MeasureExportCsv,
    MeasureExportPng,
    /// Subdivisions, limbs or workspace changed in the Subdivision tab (label, new state).
    SetSubdivision(String, Box<crate::undo::SubdivisionState>),
    /// Pick a file for a purpose (native dialog, else Poise's own browser).
    Browse(FilePurpose),
    /// The file browser's choice.
    FileChosen(FilePurpose, PathBuf),
    FileCancelled,
    /// The answer to "save changes?" for the pending action.
    AnswerUnsaved(UnsavedAnswer),
    /// The Add spring dialog's state (`None`: closed).
    SetAddSpring(Option<(usize, usize)>),
    /// Show or hide a panel or the grid (View menu).
    ShowPanel(PanelToggle, bool),
    /// Close the help (`false`) or the About window (`true`).
    CloseWindow(bool),
}

/// The answers to "save changes?".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnsavedAnswer {
    Save,
    Discard,
    Cancel,
}

/// What the View menu shows or hides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelToggle {
    Parameters,
    Inspector,
    Equations,
    Energy,
    Grid,
}

/// The workbench's main views.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tab {
    #[default]
    Linkage,
    Bands,
    Measurements,
    Subdivision,
}

/// What a background band job returns.
#[derive(Debug)]
enum BandJobResult {
    Imported(poise_core::io::import::Table),
    Fitted(Box<poise_core::bands::material::Material>),
}

/// Which part of the window to draw (for `poise render --panel`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelKind {
    All,
    Editor,
    Equations,
    Energy,
    Parameters,
    Bands,
    Measurements,
    /// The Subdivision tab (outline, editor, cross-section and 3D view).
    Subdivision,
    Section,
    View3d,
}

impl std::str::FromStr for PanelKind {
    type Err = anyhow::Error;
    fn from_str(s: &str) -> Result<Self> {
        Ok(match s {
            "all" => PanelKind::All,
            "editor" => PanelKind::Editor,
            "equations" => PanelKind::Equations,
            "energy" => PanelKind::Energy,
            "parameters" => PanelKind::Parameters,
            "bands" => PanelKind::Bands,
            "measurements" => PanelKind::Measurements,
            "subdivision" => PanelKind::Subdivision,
            "section" => PanelKind::Section,
            "view3d" => PanelKind::View3d,
            other => {
                anyhow::bail!(
                    "unknown panel `{other}` (expected editor, equations, energy, parameters, bands, measurements, subdivision, section, view3d or all)"
                )
            }
        })
    }
}

/// A message in the status bar.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Message {
    pub text: String,
    pub is_error: bool,
}

/// An action waiting for the answer to "save changes?".
#[derive(Debug, Clone, PartialEq)]
pub enum Pending {
    New,
    Open(PathBuf),
    Close,
}

/// A solve's diagnosis as the workbench says it: for an under-determined solve, what to do in
/// the Parameters panel (not the CLI's `--set`), with the free unknowns offered there as buttons.
pub fn gui_diagnosis(r: &SolveReport) -> Vec<String> {
    let mut lines = r.diagnosis();
    if r.status == poise_core::SolveStatus::Underdetermined {
        let family = r.energy.balanced;
        lines.retain(|l| !l.starts_with("the values shown are one balanced design"));
        lines[0] = format!(
            "underdetermined: {} independent equations for {} unknowns, so a family of designs balances{}; \
             unknowns left free: {}. Mark one of them known to pick one:",
            r.rank,
            r.unknowns.len(),
            if family { " (the values shown are one of them)" } else { "" },
            r.free.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(", ")
        );
    }
    lines
}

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

#[derive(Debug)]
pub struct Workbench {
    pub doc: Document,
    pub view: ViewState,
    pub live: LiveAnalysis,
    pub prefs: Preferences,
    pub message: Message,
    /// The diagnosis of the last solve, in words.
    pub diagnosis: Vec<String>,
    /// The unknowns an under-determined solve left free (offered to be marked known).
    pub solve_free: Vec<Param>,
    /// A solve on a worker thread; a result for an edited design (another revision) is dropped.
    solve_job: Option<Job<SolveReport>>,
    pub pending: Option<Pending>,
    /// Use native file dialogs (off in tests and headless rendering, and once one turned out
    /// not to exist: then Poise's own browser serves).
    pub native_dialogs: bool,
    /// Poise's own file browser, while it is open.
    pub files: Option<FileBrowser>,
    /// Close without asking again (after the user said so).
    pub close_confirmed: bool,
    pub tab: Tab,
    pub bands: crate::panels::bands::BandsView,
    /// A band import or fit (one at a time; a second asks to wait, by name).
    band_job: Option<Job<BandJobResult>>,
    /// A rig import for the Measurements tab, beside any band job.
    rig_job: Option<Job<poise_core::io::import::Table>>,
    pub arm_view: crate::panels::arm::ArmView,
    pub measure: crate::panels::measurements::MeasureView,
    pub sub_view: crate::panels::subdivision::SubView,
    pub sub_live: crate::sublive::SubdivisionLive,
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
            diagnosis: Vec::new(),
            solve_free: Vec::new(),
            solve_job: None,
            pending: None,
            native_dialogs: false,
            files: None,
            close_confirmed: false,
            tab: Tab::Linkage,
            bands: Default::default(),
            band_job: None,
            rig_job: None,
            arm_view: Default::default(),
            measure: Default::default(),
            sub_view: Default::default(),
            sub_live: Default::default(),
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
        let l = self.doc.design().linkage();
        self.view.fit_to_linkage(l.links(), l.springs().len());
        let angles = self.view.joint_rad();
        self.live.update(&self.doc, &angles, self.view.sweep_joint);
        self.sub_live.update(&self.doc, &self.live.pose_rad, (self.sub_view.spring, &self.sub_view.path));
    }

    /// Waits for the subdivisions' workspace check (tests and headless rendering).
    pub fn subdivisions_wait(&mut self) {
        self.sub_live.wait(&self.doc);
        self.refresh();
    }

    pub fn info(&mut self, text: impl Into<String>) {
        self.message = Message { text: text.into(), is_error: false };
    }

    pub fn error(&mut self, text: impl Into<String>) {
        self.message = Message { text: text.into(), is_error: true };
    }

    pub fn is_solving(&self) -> bool {
        self.solve_job.is_some()
    }

    pub fn solve_progress(&self) -> Option<usize> {
        self.solve_job.as_ref().map(|j| j.progress().0)
    }

    /// The window title: file name and an unsaved-changes mark.
    pub fn window_title(&self) -> String {
        format!("{}{} — Poise", self.doc.name(), if self.doc.is_dirty() { " •" } else { "" })
    }

    // ---- files ----

    /// Opens a project file; a file that fails to load leaves the current project untouched.
    pub fn open_path(&mut self, path: &Path) -> Result<()> {
        match Document::load(path) {
            Ok(doc) => {
                self.replace_document(doc);
                self.prefs.add_recent(path);
                self.info(format!("Opened {}", path.display()));
                Ok(())
            }
            Err(e) => {
                // The core's message names the file already.
                let text = format!("{e:#}");
                let shown = path.display().to_string();
                self.error(if text.contains(&shown) {
                    format!("Could not open {text}")
                } else {
                    format!("Could not open {shown}: {text}")
                });
                Err(e)
            }
        }
    }

    fn replace_document(&mut self, doc: Document) {
        self.doc = doc;
        // A new document starts its revisions afresh: drop every cached analysis (the
        // subdivisions' too, or the old project's springs would be drawn on the new one).
        self.live = LiveAnalysis::default();
        self.sub_live = Default::default();
        let links = self.doc.design().linkage().links();
        self.view = ViewState::new(links);
        self.diagnosis.clear();
        self.solve_free.clear();
        self.solve_job = None;
        self.refresh();
    }

    /// Saves to `path` atomically; on failure the file on disk and the document stay as they were.
    pub fn save_to(&mut self, path: &Path) -> Result<()> {
        match self.doc.save_as(path) {
            Ok(()) => {
                self.prefs.add_recent(path);
                self.info(format!("Saved {}", path.display()));
                Ok(())
            }
            Err(e) => {
                self.error(format!("{e:#}"));
                Err(e)
            }
        }
    }

    fn new_document(&mut self) {
        if let Ok(doc) = Document::from_project(blank_project(), None) {
            self.replace_document(doc);
            self.info("New project: a pendulum balanced by one spring");
        }
    }

    /// Runs an action that discards the document, asking first when there are unsaved changes.
    pub fn guarded(&mut self, what: Pending) {
        if self.doc.is_dirty() {
            self.pending = Some(what);
        } else {
            self.do_pending(what);
        }
    }

    /// The answer to "save changes?": Save (then go on if the save succeeded), Discard (go on)
    /// or Cancel (stay).
    pub fn answer_unsaved(&mut self, answer: UnsavedAnswer) {
        let Some(pending) = self.pending.clone() else { return };
        match answer {
            UnsavedAnswer::Save => {
                self.run(Command::Save);
                if !self.doc.is_dirty() {
                    self.pending = None;
                    self.do_pending(pending);
                }
            }
            UnsavedAnswer::Discard => {
                self.pending = None;
                self.do_pending(pending);
            }
            UnsavedAnswer::Cancel => self.pending = None,
        }
    }

    /// Carries out a confirmed action.
    pub fn do_pending(&mut self, what: Pending) {
        match what {
            Pending::New => self.new_document(),
            Pending::Open(p) => {
                let _ = self.open_path(&p);
            }
            Pending::Close => self.close_confirmed = true,
        }
    }

    /// Picks a file for `purpose`: the native dialog where there is one, otherwise (or when it
    /// returns at once without asking: no portal, a bare X server) Poise's own browser, with one
    /// message saying so. The choice arrives through [`Workbench::file_chosen`].
    pub fn browse(&mut self, purpose: FilePurpose) {
        let name = match purpose {
            FilePurpose::SaveProject => {
                format!("{}.poise.json", self.doc.name().trim_end_matches(".json").trim_end_matches(".poise"))
            }
            FilePurpose::ExportBandsCsv => "band-fit.csv".into(),
            FilePurpose::ExportBandsPng => "band-fit.png".into(),
            FilePurpose::ExportMeasureCsv => "rig-comparison.csv".into(),
            FilePurpose::ExportMeasurePng => "rig-comparison.png".into(),
            _ => String::new(),
        };
        let dir = self.doc.path().and_then(Path::parent).filter(|d| !d.as_os_str().is_empty()).map(Path::to_path_buf);
        if self.native_dialogs {
            let started = std::time::Instant::now();
            let mut d = rfd::FileDialog::new().add_filter(purpose.title(), purpose.extensions());
            if let Some(dir) = &dir {
                d = d.set_directory(dir);
            }
            let picked = if purpose.writes() { d.set_file_name(&name).save_file() } else { d.pick_file() };
            match picked {
                Some(p) => return self.file_chosen(purpose, p),
                // A person takes longer than this to cancel: no dialog was shown.
                None if started.elapsed() < std::time::Duration::from_millis(250) => {
                    self.native_dialogs = false;
                    self.info("No native file dialog here: Poise's own file browser opens instead");
                }
                None => return,
            }
        }
        self.files = Some(FileBrowser::new(purpose, dir, &name));
    }

    /// Carries out what a file was picked for.
    pub fn file_chosen(&mut self, purpose: FilePurpose, p: PathBuf) {
        self.files = None;
        match purpose {
            FilePurpose::OpenProject => self.guarded(Pending::Open(p)),
            FilePurpose::SaveProject => {
                let _ = self.save_to(&p);
            }
            FilePurpose::ImportBands => self.bands_import(&p),
            FilePurpose::ImportRig => self.apply(Action::MeasureImport(p)),
            FilePurpose::ExportBandsCsv => {
                let _ = self.export_curve_csv(&p);
            }
            FilePurpose::ExportBandsPng => {
                let _ = self.export_bands_png(&p);
            }
            FilePurpose::ExportMeasureCsv => {
                let _ = self.export_measurements_csv(&p);
            }
            FilePurpose::ExportMeasurePng => {
                let _ = self.export_panel_png(&p, PanelKind::Measurements);
            }
        }
    }

    // ---- commands ----

    pub fn run(&mut self, cmd: Command) {
        match cmd {
            Command::New => self.guarded(Pending::New),
            Command::Open => self.browse(FilePurpose::OpenProject),
            Command::Save => match self.doc.path().map(Path::to_path_buf) {
                Some(p) => {
                    let _ = self.save_to(&p);
                }
                None => self.run(Command::SaveAs),
            },
            Command::SaveAs => self.browse(FilePurpose::SaveProject),
            Command::Quit => self.guarded(Pending::Close),
            Command::Undo => {
                let label = self.doc.undo_stack().next_undo().map(Edit::label);
                if self.doc.undo() {
                    self.info(format!("Undid {}", label.unwrap_or_default()));
                }
            }
            Command::Redo => {
                let label = self.doc.undo_stack().next_redo().map(Edit::label);
                if self.doc.redo() {
                    self.info(format!("Redid {}", label.unwrap_or_default()));
                }
            }
            Command::Solve => self.start_solve(),
            Command::AddLink => match self.doc.design().add_link() {
                Ok(mut d) => {
                    let n = d.linkage().links();
                    for (p, v) in [(Param::L(n), 0.25), (Param::M(n), 0.5), (Param::Sx(n), 0.12)] {
                        let _ = d.set(p, v);
                    }
                    self.doc.restructure(&format!("add link {n}"), d, None);
                    self.view.canvas.fit_pending = true;
                }
                Err(e) => self.error(format!("Cannot add a link: {e}")),
            },
            Command::RemoveLastLink => match self.doc.design().remove_last_link() {
                Ok(d) => {
                    let n = self.doc.design().linkage().links();
                    self.doc.restructure(&format!("remove link {n}"), d, None);
                }
                Err(e) => self.error(format!("Cannot remove the last link: {e}")),
            },
            Command::AddSpring => {
                let n = self.doc.design().linkage().links();
                self.view.add_spring = Some((1, n));
            }
            Command::RemoveSelectedSpring => match self.view.selection.spring() {
                Some(j) => self.apply(Action::RemoveSpring(j)),
                None => self.info("Select a spring first (click it or one of its attachment points)"),
            },
            Command::FitView => self.view.canvas.fit_pending = true,
            Command::ToggleAnimate => {
                self.view.animate = !self.view.animate;
                if self.view.animate {
                    self.view.anim_base_deg = self.view.joint_deg.clone();
                    self.view.anim_time_s = 0.0;
                } else if !self.view.anim_base_deg.is_empty() {
                    self.view.joint_deg = std::mem::take(&mut self.view.anim_base_deg);
                }
            }
            Command::ToggleTheme => self.prefs.dark_mode = !self.prefs.dark_mode,
            Command::ShowHelp => self.view.show_help = !self.view.show_help,
            Command::ShowAbout => self.view.show_about = !self.view.show_about,
            Command::ViewLinkage | Command::ViewBands | Command::ViewMeasurements | Command::ViewSubdivision => {
                if let Some(t) = cmd.tab() {
                    self.tab = t;
                }
            }
        }
        self.refresh();
    }

    pub fn apply(&mut self, action: Action) {
        match action {
            Action::Command(c) => self.run(c),
            Action::SetParam(p, v) => self.doc.set_param(p, v),
            Action::Preview(p, v) => self.doc.preview(p, v),
            Action::SetUnknown(p, u) => {
                if self.doc.is_unknown(p) != u {
                    self.doc.apply(Edit::SetUnknown { param: p, unknown: u });
                    // The last solve's diagnosis was about other unknowns.
                    self.diagnosis.clear();
                    self.solve_free.clear();
                }
            }
            Action::Select(s) => self.view.selection = s,
            Action::SetJoint(i, deg) => {
                if let Some(a) = self.view.joint_deg.get_mut(i.wrapping_sub(1)) {
                    *a = deg;
                }
            }
            Action::SetSweepJoint(j) => self.view.sweep_joint = j,
            Action::AddSpring(from, to) => match self.doc.design().add_spring(from, to) {
                Ok(mut d) => {
                    let j = d.linkage().springs().len();
                    // A visible default: 0.1 m off the proximal link, on the distal link's axis.
                    let _ = d.set(Param::Ay(j), 0.1);
                    let _ = d.set(Param::Bx(j), 0.1);
                    let _ = d.set(Param::K(j), 100.0);
                    self.doc.restructure(&format!("add spring {j} ({from}-{to})"), d, None);
                    self.view.selection = Selection::Spring(j);
                }
                Err(e) => self.error(format!("Cannot add the spring: {e}")),
            },
            Action::RemoveSpring(j) => match self.doc.design().remove_spring(j) {
                Ok(d) => {
                    // Banded and subdivided springs after j move down with their springs.
                    self.doc.restructure(&format!("remove spring {j}"), d, Some(j));
                    self.view.selection = Selection::None;
                }
                Err(e) => self.error(format!("Cannot remove spring {j}: {e}")),
            },
            Action::OpenPath(p) => self.guarded(Pending::Open(p)),
            Action::BandsImport(p) => self.bands_import(&p),
            Action::BandsFit => self.bands_fit(),
            Action::BandsAssign(sb) => {
                let mut bands: Vec<_> =
                    self.doc.spring_bands().iter().filter(|b| b.spring != sb.spring).cloned().collect();
                let label = format!("make spring {} of {} × {}", sb.spring, sb.bands, sb.material);
                bands.push(sb);
                bands.sort_by_key(|b| b.spring);
                self.doc.set_bands(&label, self.doc.materials().to_vec(), bands);
            }
            Action::BandsRemoveMaterial(i) => {
                let mut mats = self.doc.materials().to_vec();
                let used = mats.get(i).and_then(|m| {
                    self.doc.subdivisions().iter().find(|s| s.material.as_deref() == Some(&m.name)).map(|s| s.spring)
                });
                if let Some(j) = used {
                    self.error(format!(
                        "Cannot remove material {}: the subdivision of spring {j} is made of it",
                        mats[i].name
                    ));
                } else if i < mats.len() {
                    let name = mats.remove(i).name;
                    let bands = self.doc.spring_bands().iter().filter(|b| b.material != name).cloned().collect();
                    self.doc.set_bands(&format!("remove material {name}"), mats, bands);
                }
            }
            Action::BandsRemoveAssignment(i) => {
                let mut bands = self.doc.spring_bands().to_vec();
                if i < bands.len() {
                    let b = bands.remove(i);
                    self.doc.set_bands(
                        &format!("make spring {} ideal", b.spring),
                        self.doc.materials().to_vec(),
                        bands,
                    );
                }
            }
            Action::BandsExportCsv => self.browse(FilePurpose::ExportBandsCsv),
            Action::BandsExportPng => self.browse(FilePurpose::ExportBandsPng),
            Action::SetArm(p, v) => self.set_arm_param(p, v),
            Action::SolveArm(unknowns) => self.solve_arm(&unknowns),
            Action::MeasureImport(p) if p.as_os_str().is_empty() => {
                self.error("Type the path of the rig table to import")
            }
            Action::MeasureImport(p) => self.measure_import(p),
            Action::MeasureRecompute => self.recompute_measurements(),
            Action::MeasureExportCsv => self.browse(FilePurpose::ExportMeasureCsv),
            Action::MeasureExportPng => self.browse(FilePurpose::ExportMeasurePng),
            Action::Browse(purpose) => self.browse(purpose),
            Action::FileChosen(purpose, p) => self.file_chosen(purpose, p),
            Action::FileCancelled => self.files = None,
            Action::AnswerUnsaved(answer) => self.answer_unsaved(answer),
            Action::SetAddSpring(state) => self.view.add_spring = state,
            Action::ShowPanel(which, on) => {
                let p = &mut self.prefs;
                *match which {
                    PanelToggle::Parameters => &mut p.show_parameters,
                    PanelToggle::Inspector => &mut p.show_inspector,
                    PanelToggle::Equations => &mut p.show_equations,
                    PanelToggle::Energy => &mut p.show_energy,
                    PanelToggle::Grid => &mut p.show_grid,
                } = on;
            }
            Action::CloseWindow(about) => {
                if about {
                    self.view.show_about = false;
                } else {
                    self.view.show_help = false;
                }
            }
            Action::SetSubdivision(label, state) => self.set_subdivision(&label, *state),
        }
        self.refresh();
    }

    // ---- bands ----

    fn selected_material(&self) -> Result<&poise_core::bands::material::Material> {
        self.doc.materials().get(self.bands.selected).context("no band material: import a test and fit it first")
    }

    /// Writes the selected material's fitted curve as CSV (atomically).
    pub fn export_curve_csv(&mut self, path: &Path) -> Result<()> {
        let r = self.selected_material().and_then(|m| {
            let csv = crate::panels::bands::curve_csv(m).context("the material has no fit")?;
            poise_core::io::project::atomic_write(path, csv.as_bytes()).map_err(anyhow::Error::from)
        });
        match &r {
            Ok(()) => self.info(format!("Wrote {}", path.display())),
            Err(e) => self.error(format!("Could not export the curve: {e:#}")),
        }
        r
    }

    /// Draws the Bands panel offscreen into a PNG.
    pub fn export_bands_png(&mut self, path: &Path) -> Result<()> {
        self.export_panel_png(path, PanelKind::Bands)
    }

    /// Draws one panel of this workbench offscreen into a PNG.
    pub fn export_panel_png(&mut self, path: &Path, panel: PanelKind) -> Result<()> {
        let r = Document::from_project(self.doc.to_project(), None).and_then(|doc| {
            let mut wb = Workbench::new(doc, self.prefs.clone());
            wb.bands = self.bands.clone();
            wb.measure = self.measure.clone();
            let mut h = crate::render::harness(wb, [1200.0, 800.0], panel, false);
            h.run_ok();
            let img = h.render().map_err(|e| anyhow::anyhow!("headless rendering failed: {e}"))?;
            img.save_with_format(path, image::ImageFormat::Png)
                .with_context(|| format!("could not write {}", path.display()))
        });
        match &r {
            Ok(()) => self.info(format!("Wrote {}", path.display())),
            Err(e) => self.error(format!("Could not export the plots: {e:#}")),
        }
        r
    }

    /// Starts a band import or fit; while one runs, another is refused in words, never dropped
    /// silently.
    fn start_band_job(&mut self, what: String, work: impl FnOnce() -> Result<BandJobResult, String> + Send + 'static) {
        if let Some(j) = &self.band_job {
            let s = j.status();
            self.error(format!("Busy {} ({:.0} s so far): wait for it to finish, then {what}", s.label, s.elapsed_s));
            return;
        }
        self.band_job = Some(Job::spawn(what, self.doc.revision(), 0, move |_| work()));
    }

    /// Imports a rig table in the background, in its own slot (a band fit may be running).
    fn measure_import(&mut self, p: PathBuf) {
        if let Some(j) = &self.rig_job {
            let s = j.status();
            self.error(format!("Busy {} ({:.0} s so far): wait for it to finish", s.label, s.elapsed_s));
            return;
        }
        self.measure.path = p.display().to_string();
        self.rig_job = Some(Job::spawn(format!("importing {}", p.display()), self.doc.revision(), 0, move |_| {
            poise_core::io::import::import_file(&p, &Default::default()).map_err(|e| e.to_string())
        }));
    }

    /// Takes a finished rig import. A failed one leaves the measurements as they were.
    pub fn poll_rig_job(&mut self) {
        let Some(r) = self.rig_job.as_ref().and_then(Job::poll) else { return };
        self.rig_job = None;
        match r {
            Ok(t) => {
                self.info(format!("Imported {} rig rows ({} unreadable)", t.rows(), t.rows_skipped_count));
                self.measure.table = Some(Arc::new(t));
                self.measure.auto_map();
                self.recompute_measurements();
            }
            Err(e) => self.error(format!("Rig import failed, nothing changed: {e}")),
        }
    }

    /// Imports a tensile-test export in the background (preview and mapping follow).
    pub fn bands_import(&mut self, path: &Path) {
        if path.as_os_str().is_empty() {
            self.error("Type the path of the tensile-test export to import");
            return;
        }
        let p = path.to_path_buf();
        self.bands.path = p.display().to_string();
        self.start_band_job(format!("importing {}", p.display()), move || {
            poise_core::io::import::import_file(&p, &Default::default())
                .map(BandJobResult::Imported)
                .map_err(|e| e.to_string())
        });
    }

    /// Fits the imported test with the panel's geometry and model in the background.
    pub fn bands_fit(&mut self) {
        let Some(table) = self.bands.table.clone() else {
            self.error("Import a tensile test first");
            return;
        };
        let v = self.bands.clone();
        let table = Arc::new(crate::panels::bands::with_units(&table, v.mapping, &v.units));
        let [ti, xi, fi] = v.mapping;
        let name_base =
            std::path::Path::new(&v.path).file_stem().map_or("band".to_string(), |s| s.to_string_lossy().into_owned());
        let taken: Vec<String> = self.doc.materials().iter().map(|m| m.name.clone()).collect();
        let name = (1..)
            .map(|k| if k == 1 { name_base.clone() } else { format!("{name_base} ({k})") })
            .find(|n| !taken.contains(n))
            .unwrap_or(name_base);
        self.start_band_job(format!("fitting {}", v.settings.model.name()), move || {
            use poise_core::bands::record::{BandGeometry, ColumnChoice, TensileRecord};
            let geometry =
                BandGeometry { length0_m: v.length0_mm / 1e3, area_m2: v.area_mm2 / 1e6, strands: v.strands };
            let choice = ColumnChoice {
                time: Some(ti.to_string()),
                extension: Some(xi.to_string()),
                force: Some(fi.to_string()),
            };
            let record = TensileRecord::from_table(&table, &choice, geometry.length0_m).map_err(|e| e.to_string())?;
            let mut m = poise_core::bands::material::Material {
                name,
                source: v.path.clone(),
                geometry,
                record,
                settings: v.settings.clone(),
                result: None,
            };
            m.refit().map_err(|e| e.to_string())?;
            Ok(BandJobResult::Fitted(Box::new(m)))
        });
    }

    pub fn band_busy(&self) -> Option<(String, f64)> {
        self.band_job.as_ref().map(|j| (j.label().to_string(), j.status().elapsed_s))
    }

    pub fn rig_busy(&self) -> Option<(String, f64)> {
        self.rig_job.as_ref().map(|j| (j.label().to_string(), j.status().elapsed_s))
    }

    /// Takes a finished band job. A failed import or fit leaves everything as it was.
    pub fn poll_band_job(&mut self) {
        let Some(r) = self.band_job.as_ref().and_then(Job::poll) else { return };
        self.band_job = None;
        match r {
            Ok(BandJobResult::Imported(t)) => {
                use poise_core::io::import::Quantity;
                let find = |qs: &[Quantity], d: usize| qs.iter().find_map(|q| t.find(*q)).unwrap_or(d);
                self.bands.units = [None, None, None];
                self.bands.mapping = [
                    find(&[Quantity::Time], 0),
                    find(&[Quantity::Extension, Quantity::Length, Quantity::Strain], 1),
                    find(&[Quantity::Force], 2),
                ];
                self.info(format!("Imported {} rows ({} unreadable)", t.rows(), t.rows_skipped_count));
                self.bands.table = Some(Arc::new(t));
            }
            Ok(BandJobResult::Fitted(m)) => {
                let mut mats = self.doc.materials().to_vec();
                let label = format!("add material {}", m.name);
                let rms = m.result.as_ref().map_or(f64::NAN, |c| c.fit.rms_rel_error);
                mats.push(*m);
                self.bands.selected = mats.len() - 1;
                self.doc.set_bands(&label, mats, self.doc.spring_bands().to_vec());
                self.info(format!("Fitted: RMS relative error {:.3} %", 100.0 * rms));
            }
            Err(e) => self.error(format!("Band job failed, nothing changed: {e}")),
        }
        self.refresh();
    }

    // ---- subdivision ----

    /// A new subdivision state, checked as a project would be on load: a state that would make
    /// the project invalid is refused with the reason and changes nothing.
    pub fn set_subdivision(&mut self, label: &str, state: crate::undo::SubdivisionState) {
        let linkage = self.doc.design().linkage();
        let valid = poise_core::subdivision::spec::validate_subdivisions(
            &state.subdivisions,
            &state.limbs,
            state.workspace.as_ref(),
            linkage.links(),
            linkage.springs().len(),
            self.doc.materials(),
        );
        match valid {
            Ok(()) => self.doc.set_subdivision(label, state),
            Err(e) => self.error(format!("Cannot {label}: {e}")),
        }
    }

    // ---- arm support and measurements ----

    fn set_arm_param(&mut self, p: poise_core::arm::design::ArmParam, v: f64) {
        let Some(spec) = self.doc.arm().cloned() else { return };
        let Ok(arm) = spec.design() else { return };
        let Some(new) = crate::panels::arm::with_param(&arm, p, v) else { return };
        self.apply_arm(&format!("change arm {p}"), &spec, new);
    }

    fn apply_arm(
        &mut self,
        label: &str,
        spec: &poise_core::io::project::ArmSpec,
        arm: poise_core::arm::design::ArmDesign,
    ) {
        match arm.as_linkage() {
            Ok((design, _)) => {
                let mut spec = spec.clone();
                spec.parameters = arm.by_name();
                self.doc.set_arm(label, spec, design);
                self.recompute_measurements();
            }
            Err(e) => self.error(format!("Cannot build the linkage: {e}")),
        }
    }

    /// Solves the arm's design equations for one or two parameters; a failure changes nothing.
    pub fn solve_arm(&mut self, unknowns: &[poise_core::arm::design::ArmParam]) {
        let Some(spec) = self.doc.arm().cloned() else { return };
        let Ok(mut arm) = spec.design() else { return };
        let u: Vec<&str> = unknowns.iter().map(|p| p.name()).collect();
        match arm.solve(unknowns) {
            Ok(()) => {
                self.apply_arm(&format!("solve arm for {}", u.join(", ")), &spec, arm);
                self.info(format!("Solved the arm for {}", u.join(", ")));
            }
            Err(e) => self.error(format!("Not solved, nothing changed: {e}")),
        }
    }

    /// Compares the imported rig readings with the ideal and predicted lines.
    pub fn recompute_measurements(&mut self) {
        let Some(t) = self.measure.mapped_table() else { return };
        let Some(spec) = self.doc.arm() else {
            self.measure.error = Some("not an arm-support project: no arm parameters or rig to compare with".into());
            return;
        };
        let r = spec.design().and_then(|arm| {
            let rig = spec.rig.unwrap_or(poise_core::arm::design::Rig { ms_kg: 0.0, ss_m: 0.0 });
            let (_, pts) = poise_core::arm::rig::rig_points(&t)?;
            poise_core::arm::rig::compare(&arm, &rig, &pts, self.doc.materials(), self.doc.spring_bands())
        });
        match r {
            Ok(sets) => {
                self.measure.selected = self.measure.selected.min(sets.len().saturating_sub(1));
                self.measure.sets = sets;
                self.measure.error = None;
            }
            Err(e) => {
                self.measure.sets.clear();
                self.measure.error = Some(e.to_string());
            }
        }
    }

    /// Writes the comparison as CSV (atomically).
    pub fn export_measurements_csv(&mut self, path: &Path) -> Result<()> {
        let csv = crate::panels::measurements::comparison_csv(&self.measure.sets);
        let r = poise_core::io::project::atomic_write(path, csv.as_bytes()).map_err(anyhow::Error::from);
        match &r {
            Ok(()) => self.info(format!("Wrote {}", path.display())),
            Err(e) => self.error(format!("Could not export: {e:#}")),
        }
        r
    }

    /// Waits for a band job (scripts and tests).
    pub fn bands_wait(&mut self) {
        while self.band_job.is_some() || self.rig_job.is_some() {
            std::thread::sleep(std::time::Duration::from_millis(1));
            self.poll_band_job();
            self.poll_rig_job();
            self.poll_rig_job();
        }
    }

    // ---- solving ----

    /// Starts solving the design equations for the unknowns on a worker thread.
    pub fn start_solve(&mut self) {
        if self.solve_job.is_some() {
            return;
        }
        self.doc.commit_preview();
        let unknowns = self.doc.unknowns().to_vec();
        if unknowns.is_empty() {
            self.diagnosis = vec!["no unknowns: tick the parameters to solve for in the Parameters panel".into()];
            self.error("Nothing to solve: mark some parameters as unknown");
            return;
        }
        let design = self.doc.design().clone();
        self.solve_job = Some(Job::spawn("solving", self.doc.revision(), 0, move |ctx| {
            let opts = SolveOptions { progress: Some(ctx.progress_counter()), ..SolveOptions::default() };
            design.solve(&unknowns, &opts).map_err(|e| e.to_string())
        }));
        self.info("Solving…");
    }

    /// Takes a finished solve's result. A solve that fails leaves the design unchanged.
    pub fn poll_solve(&mut self) {
        let Some(job) = &self.solve_job else { return };
        let Some(result) = job.poll() else { return };
        let revision = job.revision();
        self.solve_job = None;
        if revision != self.doc.revision() {
            self.info("The design changed while solving; the result was dropped (solve again)");
            return;
        }
        match result {
            Ok(r) => {
                self.diagnosis = gui_diagnosis(&r);
                self.solve_free =
                    if r.status == poise_core::SolveStatus::Underdetermined { r.free.clone() } else { Vec::new() };
                if r.is_solved() {
                    let changes: Vec<ParamChange> = r
                        .solution
                        .iter()
                        .map(|&(param, new)| ParamChange { param, old: self.doc.design().get(param), new })
                        .collect();
                    self.doc.apply(Edit::SetParams(changes));
                    self.view.canvas.fit_if_outside = true;
                    self.info(format!("Solved and verified: energy spread {:.2e} J", r.energy.energy_spread));
                } else {
                    // The Parameters panel says why, once; the status bar only that it did not.
                    self.error(format!("Not solved ({}), design unchanged: see Parameters", r.status.as_str()));
                }
            }
            Err(e) => {
                self.diagnosis = vec![e.clone()];
                self.error(format!("Solve failed, design unchanged: {e}"));
            }
        }
        self.refresh();
    }

    /// Solves and waits (scripts and tests).
    pub fn solve_now(&mut self) {
        self.start_solve();
        while self.solve_job.is_some() {
            std::thread::sleep(std::time::Duration::from_micros(50));
            self.poll_solve();
        }
    }

    // ---- drawing ----

    /// Draws the whole workbench window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        crate::fonts::install(ui.ctx());
        let ctx = ui.ctx().clone();
        ctx.set_visuals(if self.prefs.dark_mode { egui::Visuals::dark() } else { egui::Visuals::light() });
        self.poll_solve();
        self.poll_band_job();
        for cmd in Command::from_input(&ctx) {
            self.run(cmd);
        }
        self.handle_dropped_files(&ctx);
        self.animate(&ctx);
        self.refresh();

        let mut actions = Vec::new();
        egui::Panel::top("menu").frame(crate::panels::bare_side(ui)).show(ui, |ui| {
            panels::menu::MenuBar { wb: self, actions: &mut actions }.ui(ui);
        });
        egui::Panel::bottom("status").frame(crate::panels::bare_side(ui)).show(ui, |ui| {
            panels::status::StatusBar { wb: self }.ui(ui);
        });
        // The Bands view takes the whole window; the linkage's panels belong to the Linkage view.
        let linkage_view = self.tab == Tab::Linkage;
        if self.prefs.show_parameters && linkage_view {
            egui::Panel::left("parameters")
                .frame(crate::panels::bare_side(ui))
                .resizable(true)
                .default_size(270.0)
                .show(ui, |ui| {
                    self.parameters_panel(ui, &mut actions);
                });
        }
        if self.prefs.show_inspector && linkage_view {
            egui::Panel::right("inspector")
                .frame(crate::panels::bare_side(ui))
                .resizable(true)
                .default_size(230.0)
                .show(ui, |ui| {
                    // The pose (sliders, Animate) stays in sight at the foot; the rest scrolls.
                    egui::Panel::bottom("pose_strip").frame(crate::panels::bare_side(ui)).show(ui, |ui| {
                        panels::pose::PosePanel { view: &self.view, actions: &mut actions }.ui(ui);
                    });
                    egui::ScrollArea::vertical().show(ui, |ui| {
                        if self.doc.arm().is_some() {
                            panels::arm::ArmPanel {
                                doc: &self.doc,
                                live: &self.live,
                                view: &mut self.arm_view,
                                actions: &mut actions,
                            }
                            .ui(ui);
                            ui.separator();
                        }
                        panels::inspector::Inspector {
                            doc: &self.doc,
                            live: &self.live,
                            view: &self.view,
                            actions: &mut actions,
                        }
                        .ui(ui);
                    });
                });
        }
        if (self.prefs.show_equations || self.prefs.show_energy) && linkage_view {
            egui::Panel::bottom("analysis")
                .frame(crate::panels::bare_side(ui))
                .resizable(true)
                .default_size(260.0)
                .show(ui, |ui| {
                    ui.columns(if self.prefs.show_equations && self.prefs.show_energy { 2 } else { 1 }, |cols| {
                        let mut i = 0;
                        if self.prefs.show_equations {
                            panels::equations::EquationsPanel { live: &self.live }.ui(&mut cols[i]);
                            i += 1;
                        }
                        if self.prefs.show_energy {
                            panels::energy::EnergyPanel { live: &self.live, view: &self.view, actions: &mut actions }
                                .ui(&mut cols[i]);
                        }
                    });
                });
        }
        egui::CentralPanel::default().frame(crate::panels::bare_central(ui)).show(ui, |ui| {
            ui.horizontal(|ui| {
                for cmd in Command::VIEWS {
                    let Some(t) = cmd.tab() else { continue };
                    let tip = format!("{} ({})", cmd.tooltip(), cmd.shortcut_text(ui.ctx()));
                    if ui.selectable_label(self.tab == t, cmd.label()).on_hover_text(tip).clicked() {
                        actions.push(Action::Command(cmd));
                    }
                }
            });
            match self.tab {
                Tab::Linkage => self.editor_panel(ui, &mut actions),
                Tab::Bands => self.bands_panel(ui, &mut actions),
                Tab::Measurements => self.measurements_panel(ui, &mut actions),
                Tab::Subdivision => self.subdivision_tab(ui, &mut actions),
            }
        });
        panels::dialogs::Dialogs {
            doc: &self.doc,
            pending: self.pending.as_ref(),
            view: &self.view,
            files: &mut self.files,
            actions: &mut actions,
        }
        .ui(&ctx);
        for a in actions {
            self.apply(a);
        }
        self.end_frame(&ctx);
    }

    fn parameters_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        panels::parameters::ParametersPanel {
            doc: &self.doc,
            diagnosis: &self.diagnosis,
            free: &self.solve_free,
            progress: self.solve_progress(),
            actions,
        }
        .ui(ui);
    }

    fn measurements_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let busy = self.rig_busy();
        let is_arm = self.doc.arm().is_some();
        panels::measurements::MeasurementsPanel { view: &mut self.measure, is_arm, busy, actions }.ui(ui);
    }

    /// The Subdivision tab: the panel on the left; the editor with the scheme drawn, the
    /// cross-section and the 3D view on the right.
    fn subdivision_tab(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        egui::Panel::left("subdivision_panel")
            .frame(crate::panels::bare_side(ui))
            .resizable(true)
            .default_size(440.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.subdivision_panel(ui, actions));
            });
        let h = ui.available_height();
        egui::Panel::bottom("subdivision_views")
            .frame(crate::panels::bare_side(ui))
            .resizable(true)
            .default_size(0.45 * h)
            .show(ui, |ui| {
                ui.columns(2, |cols| {
                    self.section_panel(&mut cols[0]);
                    self.view3d_panel(&mut cols[1]);
                });
            });
        egui::CentralPanel::default()
            .frame(crate::panels::bare_central(ui))
            .show(ui, |ui| self.editor_panel(ui, actions));
    }

    fn subdivision_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        panels::subdivision::SubdivisionPanel {
            doc: &self.doc,
            live: &self.sub_live,
            view: &mut self.sub_view,
            actions,
        }
        .ui(ui);
    }

    fn section_panel(&mut self, ui: &mut egui::Ui) {
        let section = self.sub_live.scene(self.sub_view.spring).map(|s| s.section(self.sub_view.section_fraction));
        panels::section::SectionPanel { section: section.as_ref(), fraction: &mut self.sub_view.section_fraction }
            .ui(ui);
    }

    fn view3d_panel(&mut self, ui: &mut egui::Ui) {
        let scene = self.sub_live.scene(self.sub_view.spring);
        panels::view3d::View3dPanel { scene, camera: &mut self.sub_view.camera, gpu: self.gpu_3d }.ui(ui);
    }

    fn bands_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let busy = self.band_busy();
        panels::bands::BandsPanel { doc: &self.doc, live: &self.live, view: &mut self.bands, busy, actions }.ui(ui);
    }

    fn editor_panel(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        panels::editor::EditorPanel {
            doc: &self.doc,
            live: &self.live,
            view: &mut self.view,
            prefs: &self.prefs,
            subdivisions: &self.sub_live.scenes,
            actions,
        }
        .ui(ui);
    }

    /// Draws one panel filling the whole area (headless rendering of a single panel).
    pub fn panel_ui(&mut self, ui: &mut egui::Ui, panel: PanelKind) {
        crate::fonts::install(ui.ctx());
        if panel == PanelKind::All {
            self.ui(ui);
            return;
        }
        ui.ctx().set_visuals(if self.prefs.dark_mode { egui::Visuals::dark() } else { egui::Visuals::light() });
        self.refresh();
        let mut actions = Vec::new();
        egui::CentralPanel::default().frame(crate::panels::bare_central(ui)).show(ui, |ui| match panel {
            PanelKind::Editor => self.editor_panel(ui, &mut actions),
            PanelKind::Equations => panels::equations::EquationsPanel { live: &self.live }.ui(ui),
            PanelKind::Energy => {
                panels::energy::EnergyPanel { live: &self.live, view: &self.view, actions: &mut actions }.ui(ui)
            }
            PanelKind::Parameters => self.parameters_panel(ui, &mut actions),
            PanelKind::Bands => self.bands_panel(ui, &mut actions),
            PanelKind::Measurements => self.measurements_panel(ui, &mut actions),
            PanelKind::Subdivision => self.subdivision_tab(ui, &mut actions),
            PanelKind::Section => self.section_panel(ui),
            PanelKind::View3d => self.view3d_panel(ui),
            PanelKind::All => {}
        });
        for a in actions {
            self.apply(a);
        }
    }

    fn handle_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).collect());
        if let Some(p) = dropped.into_iter().next() {
            self.guarded(Pending::Open(p));
        }
    }

    fn animate(&mut self, ctx: &egui::Context) {
        if !self.view.animate {
            self.view.anim_pacer.reset();
            return;
        }
        // The real time since the last frame (slow frames still move at the same pace).
        let dt = ctx.input(|i| i.unstable_dt).clamp(0.0, 0.6) as f64;
        self.view.anim_time_s += dt;
        let t = self.view.anim_time_s;
        let base = self.view.anim_base_deg.clone();
        for (i, a) in self.view.joint_deg.iter_mut().enumerate() {
            let b = base.get(i).copied().unwrap_or(*a);
            // Each joint swings ±60° at its own pace: the whole workspace is visited.
            *a = b + 60.0 * (t * (0.7 + 0.37 * i as f64)).sin();
        }
        // 30 frames a second where the renderer keeps up; fewer where frames are expensive, so
        // that Animate stays under one core (see AnimPacer).
        let cpu = cpu_time::ProcessTime::try_now().ok().map(|t| t.as_duration());
        let delay_s = self.view.anim_pacer.next_delay_s(cpu);
        ctx.request_repaint_after(std::time::Duration::from_secs_f64(delay_s));
    }

    fn end_frame(&mut self, ctx: &egui::Context) {
        // A drag (of a handle or of a number) is one undo step: commit once nothing is held.
        let held = ctx.input(|i| i.pointer.any_down()) || ctx.egui_wants_keyboard_input();
        if self.doc.has_preview() && !held {
            self.doc.commit_preview();
        }
        if !held {
            self.doc.end_form_drag();
        }
        let busy = self.solve_job.is_some() || self.band_job.is_some() || self.rig_job.is_some();
        if busy || self.sub_live.progress().is_some() {
            ctx.request_repaint_after(std::time::Duration::from_millis(16));
        }
        let title = self.window_title();
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }

    /// Loads `path` or, when `None`, the embedded default; returns the workbench and a load error.
    pub fn open_or_default(path: Option<&Path>, prefs: Preferences) -> (Workbench, Option<String>) {
        match path {
            Some(p) => match Document::load(p).with_context(|| format!("could not open {}", p.display())) {
                Ok(doc) => {
                    let mut wb = Workbench::new(doc, prefs);
                    wb.prefs.add_recent(p);
                    (wb, None)
                }
                Err(e) => {
                    let mut wb = Workbench::with_default_project(prefs);
                    let msg = format!("{e:#}");
                    wb.error(msg.clone());
                    (wb, Some(msg))
                }
            },
            None => (Workbench::with_default_project(prefs), None),
        }
    }
}
