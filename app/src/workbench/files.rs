//! Files: opening, saving, recent files, the in-app browser and the unsaved-changes guard.

use super::*;

impl Workbench {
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

    pub(super) fn replace_document(&mut self, doc: Document) {
        self.doc = doc;
        // A new document starts its revisions afresh: drop every cached analysis (the
        // subdivisions' too, or the old project's springs would be drawn on the new one).
        self.live = LiveAnalysis::default();
        let links = self.doc.design().linkage().links();
        self.view = ViewState::new(links);
        self.solver.diagnosis.clear();
        self.solver.free.clear();
        self.solver.job.clear();
        self.clear_results();
        self.refresh();
    }

    /// Drops every tool's result and running job: they were computed for the document just
    /// replaced, and must never be shown, or evaluated, against another one. The tools' settings
    /// (sample counts, objectives, ranges) stay.
    fn clear_results(&mut self) {
        self.tools.forget();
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

    pub(super) fn new_document(&mut self) {
        if let Ok(doc) = Document::from_project(blank_project(), None) {
            self.replace_document(doc);
            self.info("New project: a pendulum balanced by one spring");
        }
    }

    /// Runs an action that discards the document, asking first when there are unsaved changes.
    pub fn guarded(&mut self, what: Pending) {
        if self.doc.is_dirty() {
            self.file_state.pending = Some(what);
        } else {
            self.do_pending(what);
        }
    }

    /// The answer to "save changes?": Save (then go on if the save succeeded), Discard (go on)
    /// or Cancel (stay).
    pub fn answer_unsaved(&mut self, answer: UnsavedAnswer) {
        let Some(pending) = self.file_state.pending.clone() else { return };
        match answer {
            UnsavedAnswer::Save => {
                self.run(Command::Save);
                if !self.doc.is_dirty() {
                    self.file_state.pending = None;
                    self.do_pending(pending);
                }
            }
            UnsavedAnswer::Discard => {
                self.file_state.pending = None;
                self.do_pending(pending);
            }
            UnsavedAnswer::Cancel => self.file_state.pending = None,
        }
    }

    /// Carries out a confirmed action.
    pub fn do_pending(&mut self, what: Pending) {
        match what {
            Pending::New => self.new_document(),
            Pending::Open(p) => {
                let _ = self.open_path(&p);
            }
            Pending::Close => self.file_state.close_confirmed = true,
        }
    }

    /// Picks a file for `purpose`: the native dialog where there is one, otherwise (or when it
    /// returns at once without asking: no portal, a bare X server) Poise's own browser, with one
    /// message saying so. The choice arrives through [`Workbench::file_chosen`].
    pub fn browse(&mut self, purpose: FilePurpose) {
        // One file browser at a time: a second request never replaces the one being filled in.
        if let Some(open) = &self.file_state.files {
            let title = open.purpose.title;
            self.error(format!("Finish or cancel \"{title}\" first: one file dialog at a time"));
            return;
        }
        let name = if purpose == FilePurpose::SAVE_PROJECT {
            format!("{}.poise.json", self.doc.name().trim_end_matches(".json").trim_end_matches(".poise"))
        } else {
            purpose.file_name.to_string()
        };
        let dir = self.doc.path().and_then(Path::parent).filter(|d| !d.as_os_str().is_empty()).map(Path::to_path_buf);
        if self.file_state.native_dialogs {
            let started = std::time::Instant::now();
            let mut d = rfd::FileDialog::new().add_filter(purpose.title, purpose.extensions);
            if let Some(dir) = &dir {
                d = d.set_directory(dir);
            }
            let picked = if purpose.writes { d.set_file_name(&name).save_file() } else { d.pick_file() };
            match picked {
                Some(p) => return self.file_chosen(purpose, p),
                // A person takes longer than this to cancel: no dialog was shown.
                None if started.elapsed() < std::time::Duration::from_millis(250) => {
                    self.file_state.native_dialogs = false;
                    self.info("No native file dialog here: Poise's own file browser opens instead");
                }
                None => return,
            }
        }
        self.file_state.files = Some(FileBrowser::new(purpose, dir, &name));
        // The browser takes the keys: the canvas's letters must not act on what is typed.
        self.view.canvas_active = false;
    }

    /// Carries out what a file was picked for.
    pub fn file_chosen(&mut self, purpose: FilePurpose, p: PathBuf) {
        self.file_state.files = None;
        self.apply((purpose.then)(p));
    }

    /// Draws one panel of this workbench offscreen into a PNG.
    pub fn export_panel_png(&mut self, path: &Path, panel: PanelKind) -> Result<()> {
        let r = Document::from_project(self.doc.to_project(), None).and_then(|doc| {
            let mut wb = Workbench::new(doc, self.prefs.clone());
            wb.tools = self.tools.copy_view();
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
}
