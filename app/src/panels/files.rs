//! Poise's own file browser, for where no native file dialog exists (no portal, a bare X server,
//! a remote session): a path field with Tab completion, the folder's entries (folders first, then
//! the files the purpose wants), and one button that opens, saves, imports or exports.

use std::path::{Path, PathBuf};

use crate::action::Action;
pub use crate::action::FilePurpose;

/// One entry of the listed folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    pub name: String,
    pub is_dir: bool,
}

/// The browser's state: the folder shown, the file name typed, the entries read.
#[derive(Debug, Clone, PartialEq)]
pub struct FileBrowser {
    pub purpose: FilePurpose,
    pub dir: PathBuf,
    /// The path field: a name in `dir`, or a path (absolute or relative to `dir`).
    pub input: String,
    pub entries: Vec<Entry>,
    pub error: Option<String>,
}

impl FileBrowser {
    /// A browser in `dir` (the current folder when `None`), `name` in the path field.
    pub fn new(purpose: FilePurpose, dir: Option<PathBuf>, name: &str) -> FileBrowser {
        let dir = dir
            .or_else(|| std::env::current_dir().ok())
            .map(|d| std::path::absolute(&d).unwrap_or(d))
            .unwrap_or_else(|| PathBuf::from("/"));
        let mut b = FileBrowser { purpose, dir, input: name.to_string(), entries: Vec::new(), error: None };
        b.read_dir();
        b
    }

    /// Lists the folder: folders first, then files with the purpose's endings, by name.
    pub fn read_dir(&mut self) {
        self.entries.clear();
        self.error = None;
        let exts = self.purpose.extensions;
        match std::fs::read_dir(&self.dir) {
            Ok(it) => {
                for e in it.flatten() {
                    let name = e.file_name().to_string_lossy().into_owned();
                    if name.starts_with('.') {
                        continue;
                    }
                    let is_dir = e.path().is_dir();
                    let wanted = is_dir
                        || exts.is_empty()
                        || Path::new(&name).extension().is_some_and(|x| exts.iter().any(|w| x.eq_ignore_ascii_case(w)));
                    if wanted {
                        self.entries.push(Entry { name, is_dir });
                    }
                }
                self.entries.sort_by(|a, b| {
                    b.is_dir.cmp(&a.is_dir).then_with(|| a.name.to_lowercase().cmp(&b.name.to_lowercase()))
                });
            }
            Err(e) => self.error = Some(format!("cannot list {}: {e}", self.dir.display())),
        }
    }

    /// The path the field names.
    pub fn target(&self) -> PathBuf {
        let typed = expand_home(self.input.trim());
        if typed.is_absolute() { typed } else { self.dir.join(typed) }
    }

    /// Goes into a folder (`..` for the parent).
    pub fn enter(&mut self, name: &str) {
        let next = if name == ".." { self.dir.parent().map(Path::to_path_buf) } else { Some(self.dir.join(name)) };
        if let Some(d) = next.filter(|d| d.is_dir()) {
            self.dir = d;
            self.input.clear();
            self.read_dir();
        }
    }

    /// Tab completion: the longest common start of the entries that begin with what was typed
    /// (in the folder the typed path names); a folder completed alone is entered.
    pub fn complete(&mut self) {
        let target = self.target();
        let (dir, stem) = if self.input.ends_with('/') {
            (target.clone(), String::new())
        } else {
            (
                target.parent().map(Path::to_path_buf).unwrap_or_else(|| self.dir.clone()),
                target.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
            )
        };
        if dir != self.dir && dir.is_dir() {
            self.dir = dir;
            self.read_dir();
        }
        let matches: Vec<&Entry> = self.entries.iter().filter(|e| e.name.starts_with(&stem)).collect();
        let Some(first) = matches.first() else { return };
        let common = matches.iter().fold(first.name.clone(), |acc, e| {
            acc.chars().zip(e.name.chars()).take_while(|(a, b)| a == b).map(|(a, _)| a).collect()
        });
        if matches.len() == 1 && first.is_dir {
            let name = first.name.clone();
            self.enter(&name);
        } else {
            self.input = common;
        }
    }

    /// Checks the choice: `Some(path)` when it can be used for the purpose, otherwise the reason
    /// is shown in the browser.
    pub fn choose(&mut self) -> Option<PathBuf> {
        let mut p = self.target();
        if self.input.trim().is_empty() {
            self.error = Some("type a file name or pick one from the list".into());
            return None;
        }
        if p.is_dir() {
            self.dir = p;
            self.input.clear();
            self.read_dir();
            return None;
        }
        if self.purpose.writes {
            if p.extension().is_none()
                && let Some(ext) = self.purpose.extensions.first()
            {
                p.set_extension(ext);
            }
            if !p.parent().is_some_and(Path::is_dir) {
                self.error = Some(format!("the folder of {} does not exist", p.display()));
                return None;
            }
        } else if !p.is_file() {
            self.error = Some(format!("{} is not a file", p.display()));
            return None;
        }
        Some(p)
    }
}

fn expand_home(s: &str) -> PathBuf {
    match (s.strip_prefix("~/"), std::env::var_os("HOME")) {
        (Some(rest), Some(home)) => PathBuf::from(home).join(rest),
        _ => PathBuf::from(s),
    }
}

/// Draws the browser as a window; reports the chosen file or the cancel as an action.
#[derive(Debug)]
pub struct FilesPanel<'a> {
    pub browser: &'a mut FileBrowser,
    pub actions: &'a mut Vec<Action>,
}

impl FilesPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let b = &mut *self.browser;
        ui.horizontal(|ui| {
            if ui.button("Up").on_hover_text("The parent folder").clicked() {
                b.enter("..");
            }
            ui.label(egui::RichText::new(b.dir.display().to_string()).monospace());
        });
        let mut chosen = None;
        egui::ScrollArea::vertical().max_height(260.0).auto_shrink([false, true]).show(ui, |ui| {
            let mut go = None;
            for e in &b.entries {
                let label = if e.is_dir { format!("{}/", e.name) } else { e.name.clone() };
                let r = ui.selectable_label(!e.is_dir && b.input == e.name, label);
                if r.clicked() {
                    if e.is_dir {
                        go = Some(e.name.clone());
                    } else {
                        b.input = e.name.clone();
                    }
                }
                if r.double_clicked() && !e.is_dir {
                    chosen = Some(());
                }
            }
            if b.entries.is_empty() {
                ui.weak("(no matching files here)");
            }
            if let Some(name) = go {
                b.enter(&name);
            }
        });
        ui.separator();
        let field = ui.horizontal(|ui| {
            let l = ui.label("File name");
            let r = ui
                .add(egui::TextEdit::singleline(&mut b.input).desired_width(360.0).lock_focus(true))
                .labelled_by(l.id)
                .on_hover_text("A name in this folder or a path; Tab completes, Enter confirms");
            if r.has_focus() && ui.input(|i| i.key_pressed(egui::Key::Tab)) {
                b.complete();
                // The cursor goes to the end of the completed text, where typing goes on.
                if let Some(mut state) = egui::TextEdit::load_state(ui.ctx(), r.id) {
                    let end = egui::text::CCursor::new(b.input.chars().count());
                    state.cursor.set_char_range(Some(egui::text::CCursorRange::one(end)));
                    state.store(ui.ctx(), r.id);
                }
            }
            if r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                chosen = Some(());
            }
            r
        });
        if !field.inner.has_focus() && b.input.is_empty() {
            field.inner.request_focus();
        }
        if let Some(e) = &b.error {
            ui.colored_label(crate::panels::BAD, e);
        }
        ui.horizontal(|ui| {
            if ui.button(b.purpose.verb).clicked() {
                chosen = Some(());
            }
            if ui.button("Cancel").clicked() {
                self.actions.push(Action::FileCancelled);
            }
        });
        if chosen.is_some()
            && let Some(p) = b.choose()
        {
            self.actions.push(Action::FileChosen(b.purpose, p));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("poise-files-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(d.join("sub")).unwrap_or_default();
        for f in ["alpha.poise.json", "alpine.poise.json", "data.csv", "notes.txt"] {
            std::fs::write(d.join(f), "{}").unwrap_or_default();
        }
        d
    }

    #[test]
    fn lists_filters_completes_and_chooses() {
        let d = temp("list");
        let mut b = FileBrowser::new(FilePurpose::OPEN_PROJECT, Some(d.clone()), "");
        let names: Vec<&str> = b.entries.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["sub", "alpha.poise.json", "alpine.poise.json"]);
        b.input = "al".into();
        b.complete();
        assert_eq!(b.input, "alp");
        b.input = "alph".into();
        b.complete();
        assert_eq!(b.input, "alpha.poise.json");
        assert_eq!(b.choose(), Some(d.join("alpha.poise.json")));
        b.input = "missing.json".into();
        assert_eq!(b.choose(), None);
        assert!(b.error.as_deref().is_some_and(|e| e.contains("not a file")));
        b.input = "su".into();
        b.complete();
        assert_eq!(b.dir, d.join("sub"));
        b.enter("..");
        assert_eq!(b.dir, d);
        // A file written: its extension is added to the name typed.
        const WRITE_CSV: crate::action::FilePurpose = crate::action::FilePurpose {
            title: "Write a table",
            verb: "Write",
            extensions: &["csv"],
            writes: true,
            file_name: "table.csv",
            then: |p| crate::action::Action::SaveTo(p),
        };
        let mut s = FileBrowser::new(WRITE_CSV, Some(d.clone()), "fit");
        assert_eq!(s.choose(), Some(d.join("fit.csv")));
        s.input = "nowhere/fit.csv".into();
        assert_eq!(s.choose(), None);
        let _ = std::fs::remove_dir_all(&d);
    }
}
