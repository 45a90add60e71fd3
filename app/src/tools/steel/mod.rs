//! The Steel springs tab: a spring of the design realised as a helical extension spring behind a
//! wire and pulley. The candidates (sized over the standard wires, or the closest stock springs
//! of a catalogue) are found on a worker thread and listed for a pick; the pick is laid out and
//! becomes the spring's realisation (one undo step). The realised spring's law against the
//! wire's extension, its range and the design's balance by the steel law are shown.

pub mod action;
pub use action::SteelAction;
mod panel;
pub mod view3d;

use std::sync::Arc;

use poise_core::coil::catalogue::Catalogue;
use poise_core::coil::fit::{Candidate, LawPlot, Prepared, Source, candidates, law_plot, prepare, realise};
use poise_core::coil::pulley::Pulley;
use poise_core::coil::{Rank, Wire};
use poise_core::units::Unit;

use crate::action::{Action, FilePurpose};
use crate::document::Document;
use crate::job::JobSlot;
use crate::tools::{Cx, Place, Show, Tool};

pub const OPEN_CATALOGUE: FilePurpose = FilePurpose {
    title: "Open a spring catalogue (CSV)",
    verb: "Open",
    extensions: &["csv", "txt", "tsv"],
    writes: false,
    file_name: "",
    then: |p| SteelAction::Catalogue(p.display().to_string()).into(),
};

/// Where the candidates come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SourceChoice {
    /// Sized over the standard wire diameters.
    #[default]
    Size,
    /// The bundled sample catalogue.
    Sample,
    /// The catalogue file named in the settings.
    File,
}

/// What the search is asked (the panel edits it).
#[derive(Debug, Clone, PartialEq)]
pub struct SteelSettings {
    pub source: SourceChoice,
    pub catalogue_path: String,
    /// The wire material's name (`music-wire`).
    pub material: String,
    /// The spring index range C = D/d for sizing.
    pub index: [f64; 2],
    pub max_utilisation: f64,
    pub rank: Rank,
    /// Up to this many stock springs side by side.
    pub max_parallel: u32,
    pub pulley_radius_mm: f64,
    pub friction: f64,
    /// The spring's axis from the pulley towards its anchor, in A's link (degrees); `None`:
    /// B's mean direction turned by 90°.
    pub axis_deg: Option<f64>,
}

impl Default for SteelSettings {
    fn default() -> Self {
        SteelSettings {
            source: SourceChoice::Size,
            catalogue_path: String::new(),
            material: "music-wire".into(),
            index: [4.0, 12.0],
            max_utilisation: 1.0,
            rank: Rank::Mass,
            max_parallel: 4,
            pulley_radius_mm: 0.0,
            friction: 0.0,
            axis_deg: None,
        }
    }
}

/// What a search found: the spring made ready (its wire and extensions), the candidates best
/// first, and what the catalogue left out.
#[derive(Debug, Clone)]
pub struct Found {
    pub prep: Prepared,
    pub candidates: Vec<Candidate>,
    /// Where they came from, in words (`sized over music wire`, `from the sample catalogue`).
    pub source: String,
    pub left_out: usize,
    /// The poses searched over, for the pick's layout.
    poses: Arc<Vec<Vec<f64>>>,
}

/// What is shown of the selected spring's steel spring: its law (computed in `refresh`, never
/// while drawing).
#[derive(Debug, Clone)]
pub struct Shown {
    pub revision: u64,
    pub spring: usize,
    pub law: Option<LawPlot>,
}

#[derive(Debug, Clone, Default)]
pub struct SteelView {
    /// The spring shown (1-based).
    pub spring: usize,
    pub settings: SteelSettings,
    /// The last search, with the revision and spring it is for.
    pub found: JobSlot<Found>,
    found_for: Option<(u64, usize)>,
    pub shown: Option<Shown>,
    /// The 3D view's camera.
    pub camera: crate::gpu3d::Orbit,
}

impl Tool for SteelView {
    type Action = SteelAction;
    const NAME: &'static str = "steel springs";
    const PLACE: Place = Place::Tab(crate::view::Tab::Steel);

    fn realisations(&self, doc: &Document, spring: usize, into: &mut Vec<crate::tools::Realisation>) {
        let now = doc.realisation(spring);
        into.push(crate::tools::Realisation {
            order: 0,
            label: "ideal",
            tip: "An ideal zero-free-length spring of rate k (what the design equations assume)",
            chosen: now == "ideal",
            then: if now == "ideal" { Vec::new() } else { vec![SteelAction::MakeIdeal(spring).into()] },
        });
        into.push(crate::tools::Realisation {
            order: 2,
            label: "steel spring",
            tip: "A helical extension spring behind a wire and pulley: the Steel springs tab sizes or picks one",
            chosen: now == "steel spring",
            then: vec![
                SteelAction::RealiseAsSteel(spring).into(),
                Action::Command(crate::commands::Command::ViewSteel),
            ],
        });
    }

    /// The selected spring's steel spring, where it is one.
    fn inspector_section(&mut self, ui: &mut egui::Ui, show: &Show, _: &mut Vec<Action>) {
        let Some(c) = show.view.selection.spring().and_then(|j| show.doc.spring_coil(j)) else { return };
        ui.label(egui::RichText::new(coil_name(c)).strong());
        for line in coil_lines(c) {
            ui.label(line);
        }
    }

    fn apply(&mut self, action: SteelAction, cx: &mut Cx) {
        match action {
            SteelAction::Show(j) => self.show(j, cx.doc),
            SteelAction::Search => self.search(cx),
            SteelAction::Pick(i) => self.pick(i, cx),
            SteelAction::MakeIdeal(j) => {
                let was = cx.doc.realisation(j);
                if was != "ideal" {
                    cx.doc.realise_spring(&format!("make spring {j} ideal"), j, None);
                    cx.info(format!("Spring {j} is ideal again (undo brings its {was} back)"));
                }
            }
            SteelAction::BrowseCatalogue => cx.then.push(Action::Browse(OPEN_CATALOGUE)),
            SteelAction::Catalogue(p) => {
                self.settings.catalogue_path = p;
                self.settings.source = SourceChoice::File;
            }
            SteelAction::RealiseAsSteel(j) => {
                self.show(j, cx.doc);
                self.search(cx);
            }
        }
    }

    fn poll(&mut self, cx: &mut Cx) {
        if self.found.poll() {
            self.answered(cx);
        }
    }

    fn wait(&mut self, cx: &mut Cx) {
        if self.found.wait() {
            self.answered(cx);
        }
    }

    fn busy(&self) -> bool {
        self.found.is_running()
    }

    fn forget(&mut self) {
        self.found.clear();
        self.found_for = None;
        self.shown = None;
    }

    fn refresh(&mut self, cx: &mut Cx) {
        self.refresh_shown(cx.doc, cx.live);
    }

    fn ui(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        self.refresh_shown(show.doc, show.live);
        self.panel(ui, show, actions);
    }
}

impl SteelView {
    /// Shows spring `j`: a steel spring's own pulley in the settings, so that a search starts
    /// from what it has.
    fn show(&mut self, j: usize, doc: &Document) {
        self.spring = j;
        if let Some(c) = doc.spring_coil(j) {
            self.settings.pulley_radius_mm = c.pulley.radius_m * 1e3;
            self.settings.friction = c.pulley.friction;
            self.settings.axis_deg = Some(c.pulley.axis_rad.to_degrees());
        }
    }

    /// The spring shown: the one chosen, else the first steel spring, else spring 1.
    pub fn shown_spring(&self, doc: &Document) -> usize {
        let n = doc.design().linkage().springs().len();
        if (1..=n).contains(&self.spring) {
            self.spring
        } else {
            doc.project().spring_coils.first().map_or(1, |c| c.spring).min(n.max(1))
        }
    }

    /// The last search's answer where it is for the shown spring and the current design.
    pub fn found_now(&self, doc: &Document) -> Option<&Result<Found, String>> {
        let key = (doc.revision(), self.shown_spring(doc));
        (self.found_for == Some(key)).then(|| self.found.result()).flatten()
    }

    /// Brings the shown spring's law plot up to date with the document.
    fn refresh_shown(&mut self, doc: &Document, live: &crate::live::LiveAnalysis) {
        let spring = self.shown_spring(doc);
        if self.shown.as_ref().is_some_and(|s| s.revision == doc.revision() && s.spring == spring) {
            return;
        }
        let law = doc.spring_coil(spring).and_then(|c| {
            let check = live.steel.checks.iter().find(|s| s.spring == spring)?;
            let (report, _, _) = check.placed.as_ref().ok()?;
            Some(law_plot(doc.design(), c, report))
        });
        self.shown = Some(Shown { revision: doc.revision(), spring, law });
    }

    /// The search the settings ask for, in words, and the source it needs (the catalogue is read
    /// on the worker).
    fn source_of(&self, doc: &Document) -> Result<(String, SourceSpec), String> {
        let s = &self.settings;
        let wire = Wire::find(&s.material, doc.wires()).map_err(|e| e.to_string())?;
        Ok(match s.source {
            SourceChoice::Size => (format!("sized over {}", wire.label), SourceSpec::Size(wire)),
            SourceChoice::Sample => ("from the sample catalogue".into(), SourceSpec::Catalogue(None, wire)),
            SourceChoice::File if s.catalogue_path.trim().is_empty() => {
                return Err("choose a catalogue file first (Browse…)".into());
            }
            SourceChoice::File => {
                let p = s.catalogue_path.trim().to_string();
                (format!("from the catalogue {p}"), SourceSpec::Catalogue(Some(p), wire))
            }
        })
    }

    /// Starts the search for the shown spring's candidates on a worker thread.
    fn search(&mut self, cx: &mut Cx) {
        let spring = self.shown_spring(cx.doc);
        if cx.doc.design().linkage().springs().is_empty() {
            cx.error("The design has no spring to realise");
            return;
        }
        let (what, spec) = match self.source_of(cx.doc) {
            Ok(x) => x,
            Err(e) => {
                cx.error(format!("Steel springs: {e}"));
                return;
            }
        };
        let s = self.settings.clone();
        if !(s.pulley_radius_mm.is_finite() && s.pulley_radius_mm >= 0.0) {
            cx.error("Steel springs: the pulley's radius must be 0 mm or more");
            return;
        }
        let design = cx.doc.design().clone();
        let extra_wires = cx.doc.wires().to_vec();
        let poses = Arc::new(cx.doc.workspace().poses(design.linkage().links() - 1));
        self.found_for = Some((cx.doc.revision(), spring));
        self.found.start(format!("finding steel springs for spring {spring}"), cx.doc.revision(), 0, move |_| {
            let radius_m = s.pulley_radius_mm / 1e3;
            let pulley = match s.axis_deg {
                Some(a) => Pulley {
                    radius_m,
                    axis_rad: a.to_radians(),
                    wrap: poise_core::coil::pulley::Wrap::Anticlockwise,
                    friction: s.friction,
                },
                None => poise_core::coil::pulley::default_pulley(&design, spring, &poses, radius_m)
                    .map(|p| Pulley { friction: s.friction, ..p })
                    .map_err(|e| e.to_string())?,
            };
            let prep = prepare(&design, &poses, spring, Some(pulley), radius_m).map_err(|e| e.to_string())?;
            let (source, left_out) = match spec {
                SourceSpec::Size(wire) => {
                    (Source::Size { wire, index_range: s.index, max_utilisation: s.max_utilisation, rank: s.rank }, 0)
                }
                SourceSpec::Catalogue(path, wire) => {
                    let catalogue = match &path {
                        None => Catalogue::sample(),
                        Some(p) => Catalogue::from_file(std::path::Path::new(p), &extra_wires),
                    }
                    .map_err(|e| e.to_string())?;
                    let left = catalogue.left_out_count;
                    let source = Source::Catalogue {
                        catalogue,
                        max_parallel: s.max_parallel,
                        max_utilisation: s.max_utilisation,
                        rank: s.rank,
                        wire,
                        extra_wires: extra_wires.clone(),
                    };
                    (source, left)
                }
            };
            let list = candidates(&prep, &source).map_err(|e| e.to_string())?;
            if list.is_empty() {
                return Err(poise_core::coil::fit::no_candidate(&prep, &source).to_string());
            }
            Ok(Found { prep, candidates: list, source: what, left_out, poses })
        });
    }

    fn answered(&mut self, cx: &mut Cx) {
        match self.found.result() {
            Some(Ok(f)) => cx.info(format!(
                "Spring {}: {} steel springs {} (the best first: pick one)",
                f.prep.spring,
                f.candidates.len(),
                f.source
            )),
            Some(Err(e)) => cx.error(format!("Nothing found, nothing changed: {e}")),
            None => {}
        }
    }

    /// Realises the shown spring by candidate `i`: laid out over the workspace, it replaces the
    /// spring's bands, subdivision or earlier steel spring (one undo step).
    fn pick(&mut self, i: usize, cx: &mut Cx) {
        let Some(Ok(found)) = self.found_now(cx.doc) else {
            cx.error("The design changed since the search: search again");
            return;
        };
        let Some(c) = found.candidates.get(i) else { return };
        match realise(cx.doc.design(), &found.poses, &found.prep, c, found.candidates.len()) {
            Ok(fit) => {
                let spring = fit.spring;
                let what = fit
                    .realised
                    .coil
                    .part
                    .clone()
                    .unwrap_or_else(|| format!("a sized {} spring", fit.realised.coil.material.replace('-', " ")));
                let n = fit.realised.parallel;
                cx.doc.realise_spring(&format!("realise spring {spring} as {n} × {what}"), spring, Some(fit.realised));
                self.found.renew(cx.doc.revision());
                self.found_for = Some((cx.doc.revision(), spring));
                let range =
                    if fit.in_range { "in its zero-free-length range" } else { "OUT of its zero-free-length range" };
                cx.info(format!("Spring {spring} is now {n} × {what}, {range} over the workspace"));
            }
            Err(e) => cx.error(format!("Could not lay out that spring, nothing changed: {e}")),
        }
    }
}

/// The source a search needs, read on the worker.
enum SourceSpec {
    Size(Wire),
    /// A catalogue file, or the sample (`None`).
    Catalogue(Option<String>, Wire),
}

/// A candidate's name: its part number, else its wire and coil.
pub fn candidate_name(c: &poise_core::coil::fit::CoilSpec) -> String {
    match (&c.part, c.wire_d_m, c.mean_d_m, c.active_coils) {
        (Some(p), ..) => p.clone(),
        (None, Some(d), Some(dm), Some(n)) => {
            format!("d {} × D {}, {n:.1} coils", Unit::Length.show(d), Unit::Length.show(dm))
        }
        _ => "steel spring".into(),
    }
}

/// `2 × SP-12 (music-wire)`.
pub fn coil_name(c: &poise_core::coil::fit::SpringCoil) -> String {
    format!("{} × {} ({})", c.parallel, candidate_name(&c.coil), c.coil.material)
}

/// The steel spring's numbers, a line each.
pub fn coil_lines(c: &poise_core::coil::fit::SpringCoil) -> Vec<String> {
    let z = c.coil.zfl_range_m();
    vec![
        format!(
            "k = {} each ({} in all), F_i = {}, L_f = {}",
            Unit::Stiffness.show(c.coil.rate_n_per_m),
            Unit::Stiffness.show(c.rate_n_per_m()),
            Unit::Force.show(c.coil.initial_tension_n),
            Unit::Length.show(c.coil.free_length_m)
        ),
        format!("zero-free-length range {} of wire extension", Unit::Length.range(z[0], z[1])),
        format!(
            "pulley r = {}, axis {}, μ = {}",
            Unit::Length.show(c.pulley.radius_m),
            Unit::Angle.show(c.pulley.axis_rad),
            c.pulley.friction
        ),
    ]
}
