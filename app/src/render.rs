//! Headless rendering: the real workbench drawn offscreen through wgpu (no window), for
//! `poise render`, CI jobs and snapshot tests.

use std::path::Path;

use anyhow::{Context, Result, anyhow};
use egui_kittest::Harness;

use crate::prefs::Preferences;
use crate::workbench::{PanelKind, Workbench};

/// A headless harness around a workbench, `size` in points. `strict` keeps kittest's checks
/// (accessible names, glyphs), as the tests want.
pub fn harness(wb: Workbench, size: [f32; 2], panel: PanelKind, strict: bool) -> Harness<'static, Workbench> {
    // kittest's own wgpu render state, with the 3D renderer installed in it.
    use egui_kittest::wgpu::{create_render_state, default_wgpu_setup};
    let rs = create_render_state(default_wgpu_setup(), eframe::egui_wgpu::RendererOptions::PREDICTABLE);
    harness_on(rs, wb, size, panel, strict)
}

/// [`harness`] on a fresh render state `rs` the caller keeps a clone of (the frame benchmark
/// renders into its own target with it, as a window does).
pub fn harness_on(
    rs: eframe::egui_wgpu::RenderState,
    mut wb: Workbench,
    size: [f32; 2],
    panel: PanelKind,
    strict: bool,
) -> Harness<'static, Workbench> {
    use egui_kittest::wgpu::WgpuTestRenderer;
    crate::gpu3d::install(&rs);
    wb.gpu_3d = true;
    let renderer = WgpuTestRenderer::from_render_state(rs);
    let mut b = Harness::builder().with_size(size).with_pixels_per_point(1.0).with_max_steps(200).renderer(renderer);
    if !strict {
        b = b.allow_missing_glyphs().with_accessibility_check(false);
    }
    b.build_ui_state(move |ui, wb: &mut Workbench| wb.panel_ui(ui, panel), wb)
}

/// Parses `1280x800`.
pub fn parse_size(s: &str) -> Result<[f32; 2]> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| anyhow!("--size `{s}` is not WIDTHxHEIGHT (e.g. 1280x800)"))?;
    let parse = |v: &str| -> Result<f32> {
        let n: u32 = v.trim().parse().map_err(|_| anyhow!("--size `{s}` is not WIDTHxHEIGHT (e.g. 1280x800)"))?;
        if !(64..=8192).contains(&n) {
            anyhow::bail!("--size `{s}`: each side must be 64 to 8192 pixels");
        }
        Ok(n as f32)
    };
    Ok([parse(w)?, parse(h)?])
}

/// Renders the workbench on `project` (or the embedded default) to a PNG file.
pub fn render_png(project: Option<&Path>, out: &Path, size: [f32; 2], panel: PanelKind) -> Result<()> {
    let (mut wb, err) = Workbench::open_or_default(project, Preferences::default());
    if let Some(e) = err {
        anyhow::bail!("{e}");
    }
    if panel == PanelKind::Subdivision {
        wb.tab = crate::action::Tab::Subdivision;
    }
    wb.wait();
    let mut h = harness(wb, size, panel, false);
    h.run_ok();
    let image = h.render().map_err(|e| anyhow!("headless rendering failed: {e}"))?;
    let dir = out.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(d) = dir {
        std::fs::create_dir_all(d).with_context(|| format!("could not create {}", d.display()))?;
    }
    let tmp = out.with_extension("png.tmp");
    image
        .save_with_format(&tmp, image::ImageFormat::Png)
        .with_context(|| format!("could not write {}", out.display()))?;
    std::fs::rename(&tmp, out).with_context(|| format!("could not write {}", out.display()))?;
    Ok(())
}
