//! UI preferences, kept in eframe storage apart from project files.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// The eframe storage key of [`Preferences`].
pub const STORAGE_KEY: &str = "poise.preferences";

/// Most recent files remembered.
pub const MAX_RECENT: usize = 10;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Preferences {
    pub dark_mode: bool,
    pub recent_files: Vec<PathBuf>,
    pub show_parameters: bool,
    pub show_inspector: bool,
    pub show_equations: bool,
    pub show_energy: bool,
    pub show_grid: bool,
    /// Snapping step for lengths with Shift held (mm).
    pub snap_step_mm: f64,
}

impl Default for Preferences {
    fn default() -> Self {
        Preferences {
            dark_mode: false,
            recent_files: Vec::new(),
            show_parameters: true,
            show_inspector: true,
            show_equations: true,
            show_energy: true,
            show_grid: true,
            snap_step_mm: 5.0,
        }
    }
}

impl Preferences {
    /// Puts `path` first in the recent files.
    /// Remembers a file, by its absolute path (a relative one would point elsewhere once Poise
    /// starts from another folder).
    pub fn add_recent(&mut self, path: &Path) {
        let path = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
        self.recent_files.retain(|p| *p != path);
        self.recent_files.insert(0, path);
        self.recent_files.truncate(MAX_RECENT);
    }
}
