//! How fast editing feels: the live analysis after an edit, a whole workbench frame (layout and
//! drawing commands, no GPU) after an edit, and a solve from the GUI, on the bundled examples.
//! One 60 Hz frame is 16.7 ms. `rendered_frame` adds the wgpu render on the software renderer.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use egui_kittest::Harness;
use poise_app::app::PoiseApp;
use poise_app::document::Document;
use poise_app::prefs::Preferences;
use poise_app::workbench::{PanelKind, Workbench};
use poise_core::Param;

fn workbench(example: &str) -> Workbench {
    let project = poise_core::io::examples::example(example).expect("bundled example");
    let mut wb = Workbench::new(Document::from_project(project, None).expect("valid"), Preferences::default());
    wb.solve_now();
    wb
}

fn frames(c: &mut Criterion) {
    let mut g = c.benchmark_group("workbench");
    for example in ["paper1-ex2-case1", "paper1-ex2-case4"] {
        let mut wb = workbench(example);
        let k2 = wb.doc.design().get(Param::K(2));
        let mut i = 0u64;
        g.bench_function(format!("edit_and_analyse/{example}"), |b| {
            b.iter(|| {
                i += 1;
                wb.doc.preview(Param::K(2), k2 + (i % 7) as f64);
                wb.refresh();
                black_box(wb.live.balanced())
            })
        });

        let mut h: Harness<'static, Workbench> = Harness::builder()
            .with_size([1400.0, 900.0])
            .build_ui_state(|ui, wb: &mut Workbench| wb.panel_ui(ui, PanelKind::All), workbench(example));
        h.run_ok();
        let mut j = 0u64;
        g.bench_function(format!("edit_and_frame/{example}"), |b| {
            b.iter(|| {
                j += 1;
                h.state_mut().doc.preview(Param::K(2), k2 + (j % 7) as f64);
                h.step();
            })
        });

        let mut wb = workbench(example);
        g.bench_function(format!("solve_from_gui/{example}"), |b| {
            b.iter(|| {
                wb.doc.set_param(Param::K(1), 100.0);
                wb.solve_now();
                assert!(wb.live.balanced());
            })
        });
    }
    // The Subdivision tab on the arm support: an edit starts the workspace check on a worker
    // thread (the last one cancelled) and the frame draws the scene at the current pose.
    let mut arm = workbench("arm-support");
    arm.tab = poise_app::workbench::Tab::Subdivision;
    let mut h: Harness<'static, Workbench> = Harness::builder()
        .with_size([1500.0, 950.0])
        .build_ui_state(|ui, wb: &mut Workbench| wb.panel_ui(ui, PanelKind::All), arm);
    h.run_ok();
    let k1 = h.state().doc.design().get(Param::K(1));
    let mut j = 0u64;
    g.bench_function("edit_and_frame/arm-support-subdivision-tab", |b| {
        b.iter(|| {
            j += 1;
            h.state_mut().doc.preview(Param::K(1), k1 + (j % 7) as f64);
            h.step();
        })
    });
    g.finish();
}

/// Draws a harness's last frame as a window does: tessellation, buffer uploads and the wgpu
/// render into a kept target (a swapchain image), cleared to the app's clear colour, waiting
/// until the software renderer has finished. No readback: a window presents instead.
struct WindowLikeRenderer {
    rs: eframe::egui_wgpu::RenderState,
    view: wgpu::TextureView,
    size_px: [u32; 2],
}

use eframe::egui_wgpu::wgpu;

impl WindowLikeRenderer {
    fn new(rs: eframe::egui_wgpu::RenderState, size_px: [u32; 2]) -> Self {
        let texture = rs.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("window-like target"),
            size: wgpu::Extent3d { width: size_px[0], height: size_px[1], depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: rs.target_format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        WindowLikeRenderer { rs, view, size_px }
    }

    fn draw(&self, ctx: &egui::Context, output: &egui::FullOutput, clear: [f32; 4]) {
        let screen = eframe::egui_wgpu::ScreenDescriptor { size_in_pixels: self.size_px, pixels_per_point: 1.0 };
        let prims = ctx.tessellate(output.shapes.clone(), 1.0);
        let mut encoder = self.rs.device.create_command_encoder(&Default::default());
        let mut renderer = self.rs.renderer.write();
        let user = renderer.update_buffers(&self.rs.device, &self.rs.queue, &mut encoder, &prims, &screen);
        {
            let [r, g, b, a] = clear.map(f64::from);
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("window-like pass"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &self.view,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                            store: wgpu::StoreOp::Store,
                        },
                        depth_slice: None,
                    })],
                    ..Default::default()
                })
                .forget_lifetime();
            renderer.render(&mut pass, &prims, &screen);
        }
        self.rs.queue.submit(user.into_iter().chain(std::iter::once(encoder.finish())));
        self.rs.device.poll(wgpu::PollType::wait_indefinitely()).expect("the software renderer finished");
    }
}

/// The app as eframe runs it (no kittest frame around it) with its wgpu state, and a
/// window-like renderer on the same device.
fn window(size: [u32; 2]) -> (Harness<'static, PoiseApp>, WindowLikeRenderer) {
    use egui_kittest::wgpu::{WgpuTestRenderer, create_render_state, default_wgpu_setup};
    let rs = create_render_state(default_wgpu_setup(), eframe::egui_wgpu::RendererOptions::default());
    let target = WindowLikeRenderer::new(rs.clone(), size);
    let h = Harness::builder()
        .with_size([size[0] as f32, size[1] as f32])
        .with_pixels_per_point(1.0)
        .with_max_steps(200)
        .allow_missing_glyphs()
        .with_accessibility_check(false)
        .renderer(WgpuTestRenderer::from_render_state(rs))
        .build_eframe(|cc| PoiseApp::new(cc, None));
    (h, target)
}

/// Whole frames as a user sees them (issue 11): the workbench's layout and drawing,
/// tessellation **and the wgpu render** on the same renderer as the window (Mesa's lavapipe on
/// this machine, no GPU), at 1400×900 for each tab while a value is dragged, and a frame of
/// Animate. `floor/one_layer` is the least any egui frame of this size costs here: a window
/// with one fill over every pixel and nothing else.
fn rendered_frames(c: &mut Criterion) {
    use poise_app::workbench::Tab;
    const SIZE: [u32; 2] = [1400, 900];
    let mut g = c.benchmark_group("rendered_frame");
    g.sample_size(20);
    for (tab, name, param) in [
        (Tab::Linkage, "linkage", Param::Ax(1)),
        (Tab::Bands, "bands", Param::K(1)),
        (Tab::Measurements, "measurements", Param::K(1)),
        (Tab::Subdivision, "subdivision", Param::K(1)),
    ] {
        let (mut h, target) = window(SIZE);
        h.state_mut().wb.solve_now();
        h.state_mut().wb.tab = tab;
        h.state_mut().wb.wait();
        h.run_ok();
        let v0 = h.state().wb.doc.design().get(param);
        let mut j = 0u64;
        g.bench_function(format!("drag/{name}"), |b| {
            b.iter(|| {
                j += 1;
                h.state_mut().wb.doc.preview(param, v0 + 1e-3 * (j % 7) as f64);
                h.step();
                let clear = eframe::App::clear_color(h.state(), &h.ctx.global_style().visuals);
                target.draw(&h.ctx, h.output(), clear);
            })
        });
    }
    let (mut h, target) = window(SIZE);
    h.state_mut().wb.run(poise_app::commands::Command::ToggleAnimate);
    h.step();
    g.bench_function("animate/linkage", |b| {
        b.iter(|| {
            h.step();
            let clear = eframe::App::clear_color(h.state(), &h.ctx.global_style().visuals);
            target.draw(&h.ctx, h.output(), clear);
        })
    });
    // The floor: one full-window fill, as a bare egui panel draws.
    let rs = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        eframe::egui_wgpu::RendererOptions::default(),
    );
    let target = WindowLikeRenderer::new(rs.clone(), SIZE);
    let mut h = Harness::builder()
        .with_size([SIZE[0] as f32, SIZE[1] as f32])
        .with_pixels_per_point(1.0)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(rs))
        .build_ui(|ui| {
            ui.painter().rect_filled(ui.ctx().content_rect(), 0.0, ui.visuals().panel_fill);
            ui.label("floor");
        });
    h.run_ok();
    g.bench_function("floor/one_layer", |b| {
        b.iter(|| {
            h.ctx.request_repaint();
            h.step();
            target.draw(&h.ctx, h.output(), [0.0, 0.0, 0.0, 1.0]);
        })
    });
    g.finish();
}

criterion_group!(benches, frames, rendered_frames);
criterion_main!(benches);
