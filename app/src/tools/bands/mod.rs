//! The Bands tab: a tensile test imported and fitted on a worker thread, the materials and the
//! banded springs, and the fitted curve and plots exported.

pub mod action;
pub use action::BandsAction;
mod panel;

use std::path::Path;
use std::sync::Arc;

use poise_core::bands::material::FitSettings;
use poise_core::io::import::Table;

pub use poise_core::bands::plots::{BandPlots, curve_csv, thin};

use crate::action::{Action, FilePurpose, PanelKind};
use crate::document::Document;
use crate::job::JobSlot;
use crate::tools::{Cx, Place, Show, Tool};

pub const IMPORT: FilePurpose = FilePurpose {
    title: "Import a tensile test",
    verb: "Import",
    extensions: &["csv", "txt", "tsv", "dat"],
    writes: false,
    file_name: "",
    then: |p| BandsAction::Import(p).into(),
};
pub const EXPORT_CSV: FilePurpose = FilePurpose {
    title: "Export the fitted curve (CSV)",
    verb: "Export",
    extensions: &["csv"],
    writes: true,
    file_name: "band-fit.csv",
    then: |p| BandsAction::WriteCsv(p).into(),
};
pub const EXPORT_PNG: FilePurpose = FilePurpose {
    title: "Export the band plots (PNG)",
    verb: "Export",
    extensions: &["png"],
    writes: true,
    file_name: "band-fit.png",
    then: |p| Action::ExportPanelPng(PanelKind::Bands, p),
};

/// What a background band job returns.
#[derive(Debug, Clone)]
enum BandJob {
    Imported(Table),
    Fitted(Box<poise_core::bands::material::Material>),
}

/// The panel's own state (not saved in projects).
#[derive(Debug, Clone)]
pub struct BandsView {
    /// The file to import.
    pub path: String,
    /// The last import, for the preview and the column mapping.
    pub table: Option<Arc<Table>>,
    /// Columns for time, extension and force.
    pub mapping: [usize; 3],
    /// Units chosen for those columns instead of the detected ones (`None`: as detected).
    pub units: [Option<String>; 3],
    pub length0_mm: f64,
    pub area_mm2: f64,
    pub strands: u32,
    pub settings: FitSettings,
    /// The material shown.
    pub selected: usize,
    /// The assignment being edited: spring, material, bands, mount offset (mm).
    pub assign: (usize, usize, u32, f64),
    /// The plots of the material shown, for (document revision, material): computed by
    /// [`BandsView::refresh_plots`] once per change, before the panel draws, never by it.
    pub plots: Option<(u64, usize, Arc<BandPlots>)>,
    /// A band import or fit (one at a time; a second asks to wait, by name).
    work: JobSlot<BandJob>,
}

impl BandsView {
    /// Brings the shown material's plots up to date with the document (none without a material).
    pub fn refresh_plots(&mut self, doc: &Document) {
        let key = (doc.revision(), self.selected);
        match doc.materials().get(self.selected) {
            None => self.plots = None,
            Some(_) if self.plots.as_ref().is_some_and(|(r, s, _)| (*r, *s) == key) => {}
            Some(m) => self.plots = Some((key.0, key.1, Arc::new(BandPlots::of(m)))),
        }
    }
}

impl Default for BandsView {
    fn default() -> Self {
        // The reference arm support's bands: 88 mm long, 26 mm² in section.
        BandsView {
            path: String::new(),
            table: None,
            mapping: [0, 1, 2],
            units: [None, None, None],
            length0_mm: 88.0,
            area_mm2: 26.0,
            strands: 1,
            settings: FitSettings::default(),
            plots: None,
            selected: 0,
            assign: (1, 0, 1, 0.0),
            work: Default::default(),
        }
    }
}

/// The unit choice for an absolute length column (band length, not extension).
pub const LENGTH_MM: &str = "mm (band length)";

/// The table with the chosen units applied to the mapped columns (values rescaled to SI).
pub fn with_units(t: &Table, mapping: [usize; 3], units: &[Option<String>; 3]) -> Table {
    let mut out = t.clone();
    for (k, u) in units.iter().enumerate() {
        let (Some(u), Some(c)) = (u, out.columns.get_mut(mapping[k])) else { continue };
        let new = if u == LENGTH_MM {
            poise_core::io::import::parse_unit("mm").map(|mut n| {
                n.quantity = poise_core::io::import::Quantity::Length;
                n.symbol = u.clone();
                n
            })
        } else {
            poise_core::io::import::parse_unit(u)
        };
        let Some(new) = new else { continue };
        c.set_unit(new);
    }
    out
}

impl Tool for BandsView {
    type Action = BandsAction;
    const NAME: &'static str = "bands";
    const PLACE: Place = Place::Tab(crate::view::Tab::Bands);

    fn realisations(&self, doc: &Document, spring: usize, into: &mut Vec<crate::tools::Realisation>) {
        into.push(crate::tools::Realisation {
            order: 1,
            label: "bands",
            tip: "Rubber bands of a fitted material: the Bands tab assigns them",
            chosen: doc.realisation(spring) == "bands",
            then: vec![BandsAction::ForSpring(spring).into(), Action::Command(crate::commands::Command::ViewBands)],
        });
    }

    fn apply(&mut self, action: BandsAction, cx: &mut Cx) {
        match action {
            BandsAction::Import(p) => self.import(&p, cx),
            BandsAction::Fit => self.fit(cx),
            BandsAction::Assign(sb) => {
                let mut bands: Vec<_> =
                    cx.doc.spring_bands().iter().filter(|b| b.spring != sb.spring).cloned().collect();
                let label = format!("make spring {} of {} × {}", sb.spring, sb.bands, sb.material);
                // Bands take the place of a steel spring (a spring is made one way).
                let mut state = cx.doc.subdivision_state();
                state.spring_coils.retain(|c| c.spring != sb.spring);
                bands.push(sb);
                bands.sort_by_key(|b| b.spring);
                cx.doc.set_realisations(&label, bands, state);
            }
            BandsAction::ForSpring(j) => self.assign.0 = j,
            BandsAction::RemoveMaterial(i) => remove_material(i, cx),
            BandsAction::RemoveAssignment(i) => {
                let mut bands = cx.doc.spring_bands().to_vec();
                if i < bands.len() {
                    let b = bands.remove(i);
                    cx.doc.set_bands(&format!("make spring {} ideal", b.spring), cx.doc.materials().to_vec(), bands);
                }
            }
            BandsAction::ExportCsv => cx.then.push(Action::Browse(EXPORT_CSV)),
            BandsAction::WriteCsv(p) => self.write_csv(&p, cx),
            BandsAction::ExportPng => cx.then.push(Action::Browse(EXPORT_PNG)),
        }
    }

    /// Takes a finished band job. A failed import or fit leaves everything as it was.
    fn poll(&mut self, cx: &mut Cx) {
        if self.work.poll() {
            self.answered(cx);
        }
    }

    fn wait(&mut self, cx: &mut Cx) {
        if self.work.wait() {
            self.answered(cx);
        }
    }

    fn busy(&self) -> bool {
        self.work.is_running()
    }

    fn ui(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        self.panel(ui, show, actions);
    }
}

/// Removes material `i`, unless a subdivision is made of it.
fn remove_material(i: usize, cx: &mut Cx) {
    let mut mats = cx.doc.materials().to_vec();
    let used = mats
        .get(i)
        .and_then(|m| cx.doc.subdivisions().iter().find(|s| s.material.as_deref() == Some(&m.name)).map(|s| s.spring));
    if let Some(j) = used {
        cx.error(format!("Cannot remove material {}: the subdivision of spring {j} is made of it", mats[i].name));
    } else if i < mats.len() {
        let name = mats.remove(i).name;
        let bands = cx.doc.spring_bands().iter().filter(|b| b.material != name).cloned().collect();
        cx.doc.set_bands(&format!("remove material {name}"), mats, bands);
    }
}

impl BandsView {
    /// The settings and the plots, without the job.
    fn fit_inputs(&self) -> BandsView {
        BandsView {
            path: self.path.clone(),
            table: self.table.clone(),
            mapping: self.mapping,
            units: self.units.clone(),
            length0_mm: self.length0_mm,
            area_mm2: self.area_mm2,
            strands: self.strands,
            settings: self.settings.clone(),
            selected: self.selected,
            assign: self.assign,
            plots: self.plots.clone(),
            work: Default::default(),
        }
    }

    fn selected_material<'d>(&self, doc: &'d Document) -> Result<&'d poise_core::bands::material::Material, String> {
        doc.materials().get(self.selected).ok_or_else(|| "no band material: import a test and fit it first".to_string())
    }

    /// Writes the selected material's fitted curve as CSV (atomically).
    pub fn write_curve_csv(&self, doc: &Document, path: &Path) -> Result<(), String> {
        let m = self.selected_material(doc)?;
        let csv = curve_csv(m).ok_or_else(|| "the material has no fit".to_string())?;
        poise_core::io::fs::atomic_write(path, csv.as_bytes()).map_err(|e| e.to_string())
    }

    fn write_csv(&self, path: &Path, cx: &mut Cx) {
        match self.write_curve_csv(cx.doc, path) {
            Ok(()) => cx.info(format!("Wrote {}", path.display())),
            Err(e) => cx.error(format!("Could not export the curve: {e}")),
        }
    }

    /// The running import or fit: what it does and for how long.
    pub fn status(&self) -> Option<(String, f64)> {
        self.work.status().map(|s| (s.label, s.elapsed_s))
    }

    /// Starts a band import or fit; while one runs, another is refused in words, never dropped
    /// silently.
    fn start_job(
        &mut self,
        what: String,
        cx: &mut Cx,
        work: impl FnOnce() -> Result<BandJob, String> + Send + 'static,
    ) {
        if let Some(s) = self.work.status() {
            cx.error(format!("Busy {} ({:.0} s so far): wait for it to finish, then {what}", s.label, s.elapsed_s));
            return;
        }
        self.work.start(what, cx.doc.revision(), 0, move |_| work());
    }

    /// Imports a tensile-test export in the background (preview and mapping follow).
    fn import(&mut self, path: &Path, cx: &mut Cx) {
        if path.as_os_str().is_empty() {
            cx.error("Type the path of the tensile-test export to import");
            return;
        }
        let p = path.to_path_buf();
        self.path = p.display().to_string();
        self.start_job(format!("importing {}", p.display()), cx, move || {
            poise_core::io::import::import_file(&p, &Default::default())
                .map(BandJob::Imported)
                .map_err(|e| e.to_string())
        });
    }

    /// Fits the imported test with the panel's geometry and model in the background.
    fn fit(&mut self, cx: &mut Cx) {
        let Some(table) = self.table.clone() else {
            cx.error("Import a tensile test first");
            return;
        };
        let v = self.fit_inputs();
        let table = Arc::new(with_units(&table, v.mapping, &v.units));
        let [ti, xi, fi] = v.mapping;
        let name_base =
            std::path::Path::new(&v.path).file_stem().map_or("band".to_string(), |s| s.to_string_lossy().into_owned());
        let taken: Vec<String> = cx.doc.materials().iter().map(|m| m.name.clone()).collect();
        let name = (1..)
            .map(|k| if k == 1 { name_base.clone() } else { format!("{name_base} ({k})") })
            .find(|n| !taken.contains(n))
            .unwrap_or(name_base);
        self.start_job(format!("fitting {}", v.settings.model.name()), cx, move || {
            use poise_core::bands::record::{BandGeometry, ColumnChoice, TensileRecord};
            let geometry =
                BandGeometry { length0_m: v.length0_mm / 1e3, area_m2: v.area_mm2 / 1e6, strands: v.strands };
            let choice = ColumnChoice {
                time: Some(ti.to_string()),
                extension: Some(xi.to_string()),
                force: Some(fi.to_string()),
            };
            let record = TensileRecord::from_table(&table, &choice, geometry.length0_m).map_err(|e| match e {
                poise_core::CoreError::NoUnit { .. } => format!("{e}, or choose its unit beside the column above"),
                e => e.to_string(),
            })?;
            let mut m = poise_core::bands::material::Material {
                name,
                source: v.path.clone(),
                geometry,
                record,
                settings: v.settings.clone(),
                result: None,
            };
            m.refit().map_err(|e| e.to_string())?;
            Ok(BandJob::Fitted(Box::new(m)))
        });
    }

    fn answered(&mut self, cx: &mut Cx) {
        let Some(r) = self.work.take_result() else { return };
        match r {
            Ok(BandJob::Imported(t)) => {
                use poise_core::io::import::Quantity;
                let find = |qs: &[Quantity], d: usize| qs.iter().find_map(|q| t.find(*q)).unwrap_or(d);
                self.units = [None, None, None];
                self.mapping = [
                    find(&[Quantity::Time], 0),
                    find(&[Quantity::Extension, Quantity::Length, Quantity::Strain], 1),
                    find(&[Quantity::Force], 2),
                ];
                cx.info(format!("Imported {} rows ({} unreadable)", t.rows(), t.rows_skipped_count));
                self.table = Some(Arc::new(t));
            }
            Ok(BandJob::Fitted(m)) => {
                let mut mats = cx.doc.materials().to_vec();
                let label = format!("add material {}", m.name);
                let rms = m.result.as_ref().map_or(f64::NAN, |c| c.fit.rms_rel_error);
                mats.push(*m);
                self.selected = mats.len() - 1;
                cx.doc.set_bands(&label, mats, cx.doc.spring_bands().to_vec());
                cx.info(format!("Fitted: RMS relative error {}", poise_core::units::Unit::Percent.residual(rms)));
            }
            Err(e) => cx.error(format!("Band job failed, nothing changed: {e}")),
        }
    }
}
