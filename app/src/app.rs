//! The eframe application: the workbench in a native window, with preferences in eframe storage.

use std::path::PathBuf;

use crate::prefs::{Preferences, STORAGE_KEY};
use crate::workbench::{Pending, Workbench};

#[derive(Debug)]
pub struct PoiseApp {
    pub wb: Workbench,
    /// With `POISE_FRAME_STATS` set: frame intervals and UI times, printed every two seconds.
    stats: Option<FrameStats>,
}

/// Frame timings of a real window (`POISE_FRAME_STATS=1 poise`): how often frames come and how
/// long the workbench's own part of each took; the rest of an interval is tessellation, the
/// wgpu render and presenting, or idle time when nothing asked for a repaint.
#[derive(Debug, Default)]
struct FrameStats {
    frames: u32,
    interval_s: f64,
    max_interval_s: f64,
    ui_s: f64,
    since: Option<std::time::Instant>,
    cpu_since: Option<std::time::Duration>,
}

impl FrameStats {
    fn record(&mut self, interval_s: f64, ui_s: f64) {
        let now = std::time::Instant::now();
        let since = *self.since.get_or_insert(now);
        let cpu_now = cpu_time::ProcessTime::try_now().ok().map(|t| t.as_duration());
        let cpu_since = *self.cpu_since.get_or_insert(cpu_now.unwrap_or_default());
        self.frames += 1;
        self.interval_s += interval_s;
        self.max_interval_s = self.max_interval_s.max(interval_s);
        self.ui_s += ui_s;
        if now.duration_since(since).as_secs_f64() >= 2.0 {
            let n = self.frames as f64;
            let wall_s = now.duration_since(since).as_secs_f64();
            let cores = cpu_now.map(|c| c.saturating_sub(cpu_since).as_secs_f64() / wall_s).unwrap_or(f64::NAN);
            eprintln!(
                "poise frames: {} in {:.1} s, {cores:.2} cores, interval mean {:.1} ms (max {:.1} ms), workbench ui {:.2} ms",
                self.frames,
                wall_s,
                1e3 * self.interval_s / n,
                1e3 * self.max_interval_s,
                1e3 * self.ui_s / n
            );
            *self = FrameStats { since: Some(now), cpu_since: cpu_now, ..FrameStats::default() };
        }
    }
}

impl PoiseApp {
    pub fn new(cc: &eframe::CreationContext<'_>, path: Option<PathBuf>) -> PoiseApp {
        let prefs: Preferences = cc.storage.and_then(|s| eframe::get_value(s, STORAGE_KEY)).unwrap_or_default();
        let (mut wb, _) = Workbench::open_or_default(path.as_deref(), prefs);
        wb.file_state.native_dialogs = true;
        if let Some(rs) = &cc.wgpu_render_state {
            crate::gpu3d::install(rs);
            wb.gpu_3d = true;
        }
        let stats = std::env::var_os("POISE_FRAME_STATS").map(|_| FrameStats::default());
        PoiseApp { wb, stats }
    }
}

impl eframe::App for PoiseApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        let started = std::time::Instant::now();
        if ctx.input(|i| i.viewport().close_requested())
            && self.wb.doc.is_dirty()
            && !self.wb.file_state.close_confirmed
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.wb.file_state.pending = Some(Pending::Close);
        }
        self.wb.ui(ui);
        if self.wb.file_state.close_confirmed {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        if let Some(stats) = &mut self.stats {
            let interval_s = ctx.input(|i| i.unstable_dt) as f64;
            stats.record(interval_s, started.elapsed().as_secs_f64());
        }
    }

    /// The panel colour: the panels draw no fill of their own (see `panels::bare_side`).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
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
