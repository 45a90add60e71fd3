//! The eframe application: the workbench in a native window, with preferences in eframe storage.

use std::path::PathBuf;

use crate::prefs::{Preferences, STORAGE_KEY};
use crate::workbench::{Pending, Workbench};

#[derive(Debug)]
pub struct PoiseApp {
    pub wb: Workbench,
}

impl PoiseApp {
    pub fn new(cc: &eframe::CreationContext<'_>, path: Option<PathBuf>) -> PoiseApp {
        let prefs: Preferences = cc.storage.and_then(|s| eframe::get_value(s, STORAGE_KEY)).unwrap_or_default();
        let (mut wb, _) = Workbench::open_or_default(path.as_deref(), prefs);
        wb.native_dialogs = true;
        if let Some(rs) = &cc.wgpu_render_state {
            crate::gpu3d::install(rs);
            wb.gpu_3d = true;
        }
        PoiseApp { wb }
    }
}

impl eframe::App for PoiseApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if ctx.input(|i| i.viewport().close_requested()) && self.wb.doc.is_dirty() && !self.wb.close_confirmed {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.wb.pending = Some(Pending::Close);
        }
        self.wb.ui(ui);
        if self.wb.close_confirmed {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, STORAGE_KEY, &self.wb.prefs);
    }
}

/// Opens the workbench window on `path` or on the embedded default project.
pub fn run_gui(path: Option<PathBuf>) -> Result<(), eframe::Error> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("Poise")
            .with_app_id("poise")
            .with_inner_size([1400.0, 900.0])
            .with_min_inner_size([800.0, 500.0])
            .with_drag_and_drop(true),
        persist_window: true,
        ..Default::default()
    };
    eframe::run_native("Poise", options, Box::new(move |cc| Ok(Box::new(PoiseApp::new(cc, path)))))
}
