//! Shared helpers of the GUI tests: one place for the harness and snapshot options (the
//! thresholds live in the root `kittest.toml`). `UPDATE_SNAPSHOTS=1` accepts changed pictures.

#![allow(dead_code)]

use egui_kittest::Harness;
use poise_app::document::Document;
use poise_app::prefs::Preferences;
use poise_app::workbench::{PanelKind, Workbench};

/// Light theme and default panels: what the snapshots show.
pub fn prefs() -> Preferences {
    Preferences::default()
}

/// A strict headless harness (accessible names and glyphs checked) around a workbench.
pub fn harness(wb: Workbench, size: [f32; 2], panel: PanelKind) -> Harness<'static, Workbench> {
    let mut h = poise_app::render::harness(wb, size, panel, true);
    h.run_ok();
    h
}

/// The workbench on the method's Example 2, case 4, solved and clean (what most tests drive).
pub fn case4() -> Workbench {
    Workbench::new(Document::from_project(poise_app::workbench::case4_project(), None).unwrap(), prefs())
}

/// The workbench on a bundled example, solved so that it is balanced.
pub fn solved_example(name: &str) -> Workbench {
    let project = poise_core::io::examples::example(name).unwrap();
    let mut wb = Workbench::new(Document::from_project(project, None).unwrap(), prefs());
    wb.solve_now();
    assert!(wb.live.balanced(), "{name} does not solve: {:?}", wb.solver.diagnosis);
    wb
}

/// Steps the harness until a background solve has finished.
pub fn wait_for_solve(h: &mut Harness<'static, Workbench>) {
    for _ in 0..500 {
        if !h.state().is_solving() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
        h.run_ok();
    }
    h.run_ok();
    assert!(!h.state().is_solving(), "the solve did not finish");
}

/// Screen position of a world point in the editor canvas.
pub fn screen_of(h: &Harness<'static, Workbench>, world: [f64; 2]) -> egui::Pos2 {
    let wb = h.state();
    let rect = wb.view.editor_rect.expect("the editor has been drawn");
    wb.view.canvas.to_screen(rect, world)
}

/// A drag with the primary button from `from` to `to`, in several steps, as a person would.
pub fn drag(h: &mut Harness<'static, Workbench>, from: egui::Pos2, to: egui::Pos2) {
    h.hover_at(from);
    h.run_ok();
    h.drag_at(from);
    h.run_ok();
    for k in 1..=5 {
        h.hover_at(from + (to - from) * (k as f32 / 5.0));
        h.run_ok();
    }
    h.drop_at(to);
    h.run_ok();
}

/// A click with the primary button.
pub fn click_at(h: &mut Harness<'static, Workbench>, p: egui::Pos2) {
    h.hover_at(p);
    h.run_ok();
    h.drag_at(p);
    h.run_ok();
    h.drop_at(p);
    h.run_ok();
}

/// Whether a label shows a number at the rounding level that a change in the arithmetic may
/// move (the residuals, the energy spread line, the subdivision's force errors): masked in snapshots, asserted in tests instead.
fn is_rounding_noise(label: &str) -> bool {
    let signed_sci = (label.starts_with('+') || label.starts_with('-'))
        && label.contains('e')
        && label[1..].chars().all(|c| c.is_ascii_digit() || ".e-+".contains(c));
    // A search's time varies with the machine.
    signed_sci
        || label.contains("energy spread")
        || label.contains("force error")
        || label.contains("energy check")
        || label.contains("candidates in")
}

/// Takes the snapshot `name` with the rounding-level numbers masked.
pub fn snapshot(h: &mut Harness<'static, Workbench>, name: &str) {
    use egui_kittest::kittest::{By, Queryable};
    // AccessKit keeps a `Role::Label`'s text in its value.
    let by = By::new()
        .predicate(|n| n.value().or_else(|| n.label()).is_some_and(|l| is_rounding_noise(&l)))
        .include_labels();
    // Numbers under a window are hidden: masking them would paint over the window. A label
    // whose centre lies under a window (the topmost layer there) and that is not in one stays.
    use egui_kittest::kittest::NodeT;
    let in_window = |n: &egui_kittest::Node<'_>| {
        let mut a = n.accesskit_node();
        // The tree's root is the viewport's window; an egui window is one below it.
        while let Some(p) = a.parent() {
            if p.role() == egui::accesskit::Role::Window && p.parent().is_some() {
                return true;
            }
            a = p;
        }
        false
    };
    let ctx = h.ctx.clone();
    let under_window = |r: egui::Rect| ctx.layer_id_at(r.center()).is_some_and(|l| l.order == egui::Order::Middle);
    let rects: Vec<egui::Rect> =
        h.query_all(by).filter(|n| in_window(n) || !under_window(n.rect())).map(|n| n.rect()).collect();
    assert!(!rects.is_empty() || !name.starts_with("window"), "nothing to mask in {name}");
    for r in rects {
        h.mask(r);
    }
    h.snapshot(name);
}
