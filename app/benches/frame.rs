//! How fast editing feels: the live analysis after an edit, a whole workbench frame (layout and
//! drawing commands, no GPU) after an edit, and a solve from the GUI, on the bundled examples.
//! One 60 Hz frame is 16.7 ms. `rendered_frame` adds the wgpu render on the software renderer.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use egui_kittest::Harness;
use poise_app::document::Document;
use poise_app::prefs::Preferences;
use poise_app::workbench::{PanelKind, Workbench};
use poise_core::Param;

fn workbench(example: &str) -> Workbench {
    let project = poise_core::examples::example(example).expect("bundled example");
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

/// Whole frames as a user sees them (issue 11): layout, drawing, tessellation **and the wgpu
/// render** through the same renderer as the window (Mesa's lavapipe on this machine, no GPU),
/// at 1400×900 for each tab while a value is dragged, and a frame of Animate. The readback of the
/// rendered image is included (a window presents instead), so these are upper bounds.
fn rendered_frames(c: &mut Criterion) {
    use poise_app::workbench::Tab;
    let mut g = c.benchmark_group("rendered_frame");
    g.sample_size(20);
    for (tab, name, param) in [
        (Tab::Linkage, "linkage", Param::Ax(1)),
        (Tab::Bands, "bands", Param::K(1)),
        (Tab::Measurements, "measurements", Param::K(1)),
        (Tab::Subdivision, "subdivision", Param::K(1)),
    ] {
        let mut wb = workbench("arm-support");
        wb.tab = tab;
        wb.subdivisions_wait();
        let mut h = poise_app::render::harness(wb, [1400.0, 900.0], PanelKind::All, false);
        h.run_ok();
        let v0 = h.state().doc.design().get(param);
        let mut j = 0u64;
        g.bench_function(format!("drag/{name}"), |b| {
            b.iter(|| {
                j += 1;
                h.state_mut().doc.preview(param, v0 + 1e-3 * (j % 7) as f64);
                h.step();
                black_box(h.render().expect("rendered"))
            })
        });
    }
    let mut wb = workbench("arm-support");
    wb.run(poise_app::commands::Command::ToggleAnimate);
    let mut h = poise_app::render::harness(wb, [1400.0, 900.0], PanelKind::All, false);
    h.step();
    g.bench_function("animate/linkage", |b| {
        b.iter(|| {
            h.step();
            black_box(h.render().expect("rendered"))
        })
    });
    g.finish();
}

criterion_group!(benches, frames, rendered_frames);
criterion_main!(benches);
