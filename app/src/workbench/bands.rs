//! The Bands tab: importing a tensile test, fitting it, materials and banded springs, exports.

use super::*;

impl Workbench {
    pub(super) fn selected_material(&self) -> Result<&poise_core::bands::material::Material> {
        self.doc.materials().get(self.bands.selected).context("no band material: import a test and fit it first")
    }

    /// Writes the selected material's fitted curve as CSV (atomically).
    pub fn export_curve_csv(&mut self, path: &Path) -> Result<()> {
        let r = self.selected_material().and_then(|m| {
            let csv = crate::panels::bands::curve_csv(m).context("the material has no fit")?;
            poise_core::io::fs::atomic_write(path, csv.as_bytes()).map_err(anyhow::Error::from)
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
    pub(super) fn start_band_job(
        &mut self,
        what: String,
        work: impl FnOnce() -> Result<BandJobResult, String> + Send + 'static,
    ) {
        if let Some(s) = self.band_work.status() {
            self.error(format!("Busy {} ({:.0} s so far): wait for it to finish, then {what}", s.label, s.elapsed_s));
            return;
        }
        self.band_work.start(what, self.doc.revision(), 0, move |_| work());
    }

    /// Imports a rig table in the background, in its own slot (a band fit may be running).
    pub(super) fn measure_import(&mut self, p: PathBuf) {
        if let Some(s) = self.rig_import.status() {
            self.error(format!("Busy {} ({:.0} s so far): wait for it to finish", s.label, s.elapsed_s));
            return;
        }
        self.measure.path = p.display().to_string();
        self.rig_import.start(format!("importing {}", p.display()), self.doc.revision(), 0, move |_| {
            poise_core::io::import::import_file(&p, &Default::default()).map_err(|e| e.to_string())
        });
    }

    /// Takes a finished rig import. A failed one leaves the measurements as they were.
    pub fn poll_rig_job(&mut self) {
        if self.rig_import.poll() {
            self.rig_answered();
        }
    }

    pub(super) fn rig_answered(&mut self) {
        let Some(r) = self.rig_import.take_result() else { return };
        match r {
            Ok(t) => {
                self.info(format!("Imported {} rig rows ({} unreadable)", t.rows(), t.rows_skipped_count));
                self.measure.set_table(t);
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
        self.band_work.status().map(|s| (s.label, s.elapsed_s))
    }

    pub fn rig_busy(&self) -> Option<(String, f64)> {
        self.rig_import.status().map(|s| (s.label, s.elapsed_s))
    }

    /// Takes a finished band job. A failed import or fit leaves everything as it was.
    pub fn poll_band_job(&mut self) {
        if self.band_work.poll() {
            self.band_answered();
        }
    }

    pub(super) fn band_answered(&mut self) {
        let Some(r) = self.band_work.take_result() else { return };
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
}
