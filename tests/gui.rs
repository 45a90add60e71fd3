//! The workbench driven headlessly through egui_kittest and rendered through wgpu (Mesa's
//! software Vulkan driver in CI): snapshots of each panel and of the whole window, and the
//! interactions an engineer performs.

#![allow(clippy::unwrap_used, clippy::panic)]

use crate::support;

use egui::{Key, Modifiers};
use egui_kittest::SnapshotResults;
use egui_kittest::kittest::Queryable;
use poise_app::document::Document;
use poise_app::view::{End, Selection};
use poise_app::workbench::{PanelKind, Pending, Workbench};
use poise_core::Param;
use support::gui::*;

const WINDOW: [f32; 2] = [1180.0, 760.0];
const PANEL: [f32; 2] = [640.0, 420.0];
const EXAMPLE_WINDOW: [f32; 2] = [1024.0, 660.0];

#[test]
fn snapshot_default_window() {
    let wb = Workbench::with_default_project(prefs());
    assert!(wb.live.balanced(), "the embedded default opens balanced");
    assert!(wb.doc.arm().is_some(), "the default is the arm support");
    assert!(!wb.doc.is_dirty());
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.get_by_label("BALANCED");
    h.get_by_label("Arm support");
    snapshot(&mut h, "window_default");
}

#[test]
fn snapshot_case4_window() {
    let mut h = harness(case4(), WINDOW, PanelKind::All);
    h.get_by_label("BALANCED");
    snapshot(&mut h, "window_case4");
}

#[test]
fn snapshots_of_the_bundled_examples() {
    let mut results = SnapshotResults::new();
    for case in 1..=4 {
        let mut h = harness(solved_example(&format!("paper1-ex2-case{case}")), EXAMPLE_WINDOW, PanelKind::All);
        h.get_by_label("BALANCED");
        snapshot(&mut h, &format!("window_paper1_ex2_case{case}"));
        results.extend_harness(&mut h);
    }
    results.unwrap();
}

#[test]
fn snapshots_of_each_panel() {
    let mut results = SnapshotResults::new();
    for (panel, name) in [
        (PanelKind::Editor, "panel_editor"),
        (PanelKind::Equations, "panel_equations"),
        (PanelKind::Energy, "panel_energy"),
        (PanelKind::Parameters, "panel_parameters"),
    ] {
        let mut h = harness(case4(), PANEL, panel);
        snapshot(&mut h, name);
        results.extend_harness(&mut h);
    }
    results.unwrap();
}

#[test]
fn snapshot_dark_unbalanced() {
    let mut wb = case4();
    wb.prefs.dark_mode = true;
    wb.doc.set_param(Param::K(2), 450.0);
    wb.refresh();
    assert!(!wb.live.balanced());
    let summary = wb.live.summary.as_ref().unwrap();
    assert!(summary.unbalanced_springs[1], "spring 2 is highlighted");
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.get_by_label("UNBALANCED");
    snapshot(&mut h, "window_dark_unbalanced");
}

/// Screen position of the middle of link 2 (the upper arm).
fn link2_middle(h: &egui_kittest::Harness<'static, Workbench>) -> egui::Pos2 {
    let (p0, p1) = (h.state().live.geometry.joints[0], h.state().live.geometry.joints[1]);
    screen_of(h, [(p0[0] + p1[0]) / 2.0, (p0[1] + p1[1]) / 2.0])
}

/// Select an attachment, drag it: unbalanced; Solve: balanced again; undo twice: back to the start.
#[test]
fn drag_solve_undo() {
    let mut h = harness(case4(), WINDOW, PanelKind::All);
    let start = h.state().doc.design().clone();
    let steps0 = h.state().doc.undo_stack().len();

    // Select B2 by clicking it.
    let b2 = screen_of(&h, h.state().live.geometry.springs[1].1);
    click_at(&mut h, b2);
    assert_eq!(h.state().view.selection, Selection::Attachment(2, End::B));
    h.get_by_label("B2: spring 2 on link 3");

    // Drag it 40 px right and 25 px down: one undo step, design changed, unbalanced.
    drag(&mut h, b2, b2 + egui::vec2(40.0, 25.0));
    let wb = h.state();
    assert_ne!(wb.doc.design().get(Param::Bx(2)), start.get(Param::Bx(2)));
    assert_ne!(wb.doc.design().get(Param::By(2)), start.get(Param::By(2)));
    assert_eq!(wb.doc.undo_stack().len(), steps0 + 1, "one drag = one undo step");
    assert!(!wb.live.balanced());
    assert!(wb.doc.is_dirty());
    assert!(wb.window_title().contains('•'), "{}", wb.window_title());
    h.get_by_label("UNBALANCED");
    let dragged = h.state().doc.design().clone();

    // Solve (the button): balanced again, as one more undo step.
    h.get_by_label("Solve").click();
    h.run_ok();
    wait_for_solve(&mut h);
    assert!(h.state().live.balanced(), "{:?}", h.state().solver.diagnosis);
    h.get_by_label("BALANCED");
    assert_eq!(h.state().doc.undo_stack().len(), steps0 + 2);
    // The solve moved the unknowns back to the one balanced answer.
    let bx2 = h.state().doc.design().get(Param::Bx(2));
    assert!((bx2 - start.get(Param::Bx(2))).abs() < 1e-9, "{bx2}");

    // Ctrl+Z undoes the solve, then the drag.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_ok();
    assert_eq!(h.state().doc.design(), &dragged);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_ok();
    assert_eq!(h.state().doc.design(), &start);
    assert!(h.state().live.balanced());
    // Ctrl+Shift+Z redoes.
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run_ok();
    assert_eq!(h.state().doc.design(), &dragged);
}

/// Dragging a link rotates it (pose, not design); dragging its end changes its length.
#[test]
fn drag_link_poses_and_link_end_resizes() {
    let mut h = harness(case4(), WINDOW, PanelKind::All);
    let design = h.state().doc.design().clone();
    let mid = link2_middle(&h);
    let j1 = h.state().view.joint_deg[0];
    drag(&mut h, mid, mid + egui::vec2(0.0, 60.0));
    assert_eq!(h.state().doc.design(), &design, "posing does not change the design");
    assert!((h.state().view.joint_deg[0] - j1).abs() > 5.0);
    assert!(h.state().live.balanced(), "a balanced design stays balanced in the new pose");
    assert!(!h.state().doc.is_dirty());

    let end = screen_of(&h, h.state().live.geometry.joints[1]);
    let l2 = design.get(Param::L(2));
    let j1_screen = screen_of(&h, h.state().live.geometry.joints[0]);
    drag(&mut h, end, end + (end - j1_screen).normalized() * 30.0);
    let l2_new = h.state().doc.design().get(Param::L(2));
    assert!(l2_new > l2 + 0.01, "{l2} -> {l2_new}");
}

/// A solve that fails (here: one unknown too many) leaves the design unchanged and says why.
#[test]
fn failed_solve_leaves_the_design_unchanged() {
    let mut wb = case4();
    wb.doc.set_param(Param::K(2), 450.0);
    wb.doc.apply(poise_app::undo::Edit::SetUnknown { param: Param::K(2), unknown: true });
    let before = wb.doc.design().clone();
    wb.solve_now();
    assert_eq!(wb.doc.design(), &before);
    assert!(wb.message.is_error);
    assert!(wb.solver.diagnosis.iter().any(|l| l.contains("left free")), "{:?}", wb.solver.diagnosis);
    let h = harness(wb, WINDOW, PanelKind::All);
    assert!(h.get_all_by_label_contains("underdetermined").next().is_some());
}

/// A solve to a negative stiffness is no success (issue 21 §1): the message is an error that
/// names the spring, the diagnosis says "balanced but not realisable", the badge is not green.
#[test]
fn a_solve_to_a_negative_stiffness_is_not_a_success() {
    let mut wb = Workbench::new(Document::from_project(poise_app::workbench::blank_project(), None).unwrap(), prefs());
    wb.doc.set_param(Param::Ay(1), -0.1);
    wb.solve_now();
    assert!(wb.doc.design().get(Param::K(1)) < 0.0);
    assert!(wb.message.is_error, "{}", wb.message.text);
    assert!(wb.message.text.contains("balanced but not realisable: k1 = -98.1 N/m"), "{}", wb.message.text);
    assert!(wb.solver.diagnosis.iter().any(|l| l.contains("not realisable")), "{:?}", wb.solver.diagnosis);
    let h = harness(wb, WINDOW, PanelKind::All);
    assert!(h.get_all_by_label_contains("NOT REALISABLE").next().is_some());
    assert!(h.query_by_label("BALANCED").is_none());
}

#[test]
fn typed_parameter_edit_is_one_undo_step() {
    let mut h = harness(case4(), WINDOW, PanelKind::All);
    let steps = h.state().doc.undo_stack().len();
    // The inspector shows link 2 after clicking its body.
    let mid = link2_middle(&h);
    click_at(&mut h, mid);
    assert_eq!(h.state().view.selection, Selection::Link(2));
    assert!(h.get_all_by_label("Link 2").next().is_some());
    // Set m2 to 3 kg through the accessibility API of the first m2 field (parameters panel).
    h.get_all_by_label("m2").next().unwrap().set_value_accesskit(3.0);
    h.run_ok();
    assert_eq!(h.state().doc.design().get(Param::M(2)), 3.0);
    assert_eq!(h.state().doc.undo_stack().len(), steps + 1);
    assert!(!h.state().live.balanced());
}

#[test]
fn add_and_remove_springs_and_links_with_undo() {
    let mut wb = case4();
    let start = wb.doc.design().clone();
    wb.apply(poise_app::workbench::Action::AddSpring(1, 2));
    assert_eq!(wb.doc.design().linkage().springs().len(), 3);
    assert_eq!(wb.view.selection, Selection::Spring(3));
    wb.run(poise_app::commands::Command::RemoveSelectedSpring);
    assert_eq!(wb.doc.design(), &start);
    wb.run(poise_app::commands::Command::AddLink);
    assert_eq!(wb.doc.design().linkage().links(), 4);
    assert_eq!(wb.view.joint_deg.len(), 3);
    wb.run(poise_app::commands::Command::Undo);
    wb.run(poise_app::commands::Command::Undo);
    wb.run(poise_app::commands::Command::Undo);
    assert_eq!(wb.doc.design(), &start);
    // The add-spring dialog from the menu command.
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.key_press_modifiers(Modifiers::COMMAND, Key::K);
    h.run_ok();
    h.get_by_label("Add").click();
    h.run_ok();
    assert_eq!(h.state().doc.design().linkage().springs().len(), 3);
    assert_eq!(h.state().doc.design().linkage().springs()[2], poise_core::SpringPair { from: 1, to: 3 });
}

fn temp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("poise-gui-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn save_open_and_failed_open() {
    let dir = temp("files");
    let path = dir.join("arm.poise.json");
    let mut wb = case4();
    wb.doc.set_param(Param::M(3), 2.5);
    assert!(wb.doc.is_dirty());
    wb.save_to(&path).unwrap();
    assert!(!wb.doc.is_dirty());
    assert_eq!(wb.window_title(), "arm.poise.json — Poise");
    assert_eq!(wb.prefs.recent_files[0], path);
    // No temporary file left behind.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);

    let mut other = case4();
    other.open_path(&path).unwrap();
    assert_eq!(other.doc.design().get(Param::M(3)), 2.5);
    assert_eq!(other.doc.design(), wb.doc.design());

    // A broken file: an error message, and the open project untouched.
    let bad = dir.join("broken.poise.json");
    std::fs::write(&bad, "{\"format\": \"poise-project\", \"version\": 1, \"linkage\": {\"links\": 3, \"springs\": [{\"from\": 3, \"to\": 1}]}}").unwrap();
    let before = other.doc.design().clone();
    assert!(other.open_path(&bad).is_err());
    assert_eq!(other.doc.design(), &before);
    assert!(other.message.is_error && other.message.text.contains("3-1"), "{}", other.message.text);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn unsaved_changes_are_guarded() {
    let mut wb = case4();
    wb.doc.set_param(Param::M(3), 2.5);
    wb.guarded(Pending::New);
    assert_eq!(wb.file_state.pending, Some(Pending::New));
    assert_eq!(wb.doc.design().get(Param::M(3)), 2.5, "nothing happens before the answer");
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.get_by_label("Unsaved changes");
    h.get_by_label("Discard").click();
    h.run_ok();
    assert_eq!(h.state().file_state.pending, None);
    assert_eq!(h.state().doc.design().linkage().links(), 2, "the new project is the pendulum");
    // A clean document is replaced without asking.
    let mut wb = case4();
    wb.guarded(Pending::New);
    assert_eq!(wb.file_state.pending, None);
}

#[test]
fn the_new_project_is_balanced() {
    let mut wb = case4();
    wb.run(poise_app::commands::Command::New);
    assert!(wb.live.balanced(), "{:?}", wb.live.summary);
}

#[test]
fn preferences_load_with_missing_fields() {
    let p: poise_app::prefs::Preferences = serde_json::from_str("{\"dark_mode\": true}").unwrap();
    assert!(p.dark_mode);
    assert!(p.show_energy && p.snap_step_mm == 5.0);
    let mut p = p;
    for i in 0..15 {
        p.add_recent(std::path::Path::new(&format!("/p/{i}.poise.json")));
    }
    assert_eq!(p.recent_files.len(), poise_app::prefs::MAX_RECENT);
    assert_eq!(p.recent_files[0], std::path::PathBuf::from("/p/14.poise.json"));
}

#[test]
fn the_case4_project_is_solved() {
    let p = poise_app::workbench::case4_project();
    let d = p.design().unwrap();
    assert!(d.energy_check().balanced);
    assert!((d.get(Param::K(1)) - 261.6).abs() < 1e-9);
    assert!(Document::from_project(p, None).is_ok());
}

/// `poise render` writes the real GUI as a PNG without a window.
#[test]
fn render_command_writes_a_png() {
    let dir = temp("render");
    let out = dir.join("energy.png");
    poise_app::render::render_png(None, &out, [500.0, 300.0], PanelKind::Energy).unwrap();
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (500, 300));
    assert!(poise_app::render::parse_size("12x").is_err());
    assert!(poise_app::render::parse_size("100000x10").is_err());
    assert!(
        poise_app::render::render_png(Some(&dir.join("missing.poise.json")), &out, [500.0, 300.0], PanelKind::All)
            .is_err()
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// Extreme values an engineer may type (or a solve may produce) are drawn without a panic.
#[test]
fn extreme_values_are_drawn() {
    let mut wb = case4();
    for (p, v) in
        [(Param::L(2), 100.0), (Param::M(3), 1e5), (Param::K(1), 1e9), (Param::Bx(2), -100.0), (Param::Sy(2), 1e-9)]
    {
        wb.doc.set_param(p, v);
    }
    wb.doc.preview(Param::L(3), f64::NAN); // ignored
    wb.doc.preview(Param::L(3), f64::INFINITY); // ignored
    assert_eq!(wb.doc.design().get(Param::L(3)), 0.3);
    wb.refresh();
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.get_by_label("UNBALANCED");
    h.state_mut().run(poise_app::commands::Command::FitView);
    h.run_ok();
    assert!(h.render().is_ok());
    // A two-link world with a zero-length link and nothing else.
    let mut wb = case4();
    wb.run(poise_app::commands::Command::New);
    wb.doc.set_param(Param::L(2), 0.0);
    let mut h = harness(wb, PANEL, PanelKind::All);
    h.run_ok();
    assert!(h.render().is_ok());
}

use support::band_records;
use support::shared_data;

fn shared(name: &str) -> std::path::PathBuf {
    shared_data::shared_data(&format!("vhb4910/{name}"))
}

/// Case 4 with the real VHB 4910 export imported and fitted as its first material (80 mm long,
/// 1 mm² in section).
fn case4_with_vhb_material() -> Workbench {
    let mut wb = case4();
    wb.tools.bands.length0_mm = 80.0;
    wb.tools.bands.area_mm2 = 1.0;
    wb.apply(poise_app::tools::bands::BandsAction::Import(std::path::PathBuf::from(&shared(
        "loading-unloading_rate0.01_stretch3.0.csv",
    ))));
    wb.wait();
    wb.apply(poise_app::tools::bands::BandsAction::Fit);
    wb.wait();
    wb
}

/// Makes spring 1 of `bands` bands of the first material.
fn make_spring1_of_bands(wb: &mut Workbench, bands: u32) {
    let material = wb.doc.materials()[0].name.clone();
    let sb = poise_core::bands::material::SpringBands { spring: 1, material, bands, mount_offset_m: 0.0 };
    wb.apply(poise_app::tools::bands::BandsAction::Assign(sb));
}

/// Import the real export, fit it in the background, make spring 1 of bands, export; undo.
#[test]
fn bands_import_fit_assign_export() {
    let mut wb = case4();
    wb.tools.bands.length0_mm = 80.0;
    wb.tools.bands.area_mm2 = 1.0;
    wb.apply(poise_app::tools::bands::BandsAction::Import(std::path::PathBuf::from(&shared(
        "loading-unloading_rate0.05_stretch2.0.csv",
    ))));
    assert!(wb.tools.bands.status().is_some());
    wb.wait();
    let t = wb.tools.bands.table.clone().expect("imported");
    assert_eq!(t.rows(), 2008);
    assert_eq!(wb.tools.bands.mapping, [0, 1, 2]);
    wb.tools.bands.settings.cycle = Some(1);
    wb.apply(poise_app::tools::bands::BandsAction::Fit);
    wb.wait();
    assert_eq!(wb.doc.materials().len(), 1, "{}", wb.message.text);
    let fit = &wb.doc.materials()[0].result.as_ref().unwrap().fit;
    assert!(fit.rms_rel_error < 0.01);
    assert!(wb.doc.is_dirty());
    // Spring 1 of 30 bands.
    make_spring1_of_bands(&mut wb, 30);
    assert_eq!(wb.live.bands.checks.len(), 1);
    let c = &wb.live.bands.checks[0];
    assert!(c.length_range_m[0] < c.length_range_m[1]);
    // Exports.
    let dir = temp("bands");
    wb.tools.bands.write_curve_csv(&wb.doc, &dir.join("curve.csv")).unwrap();
    let csv = std::fs::read_to_string(dir.join("curve.csv")).unwrap();
    assert!(csv.starts_with("stretch,length_m,force_N\n") && csv.lines().count() == 202);
    wb.export_panel_png(&dir.join("bands.png"), poise_app::action::PanelKind::Bands).unwrap();
    assert!(image::open(dir.join("bands.png")).is_ok());
    // Saved with the data embedded, and loaded back.
    wb.save_to(&dir.join("banded.poise.json")).unwrap();
    let mut other = case4();
    other.open_path(&dir.join("banded.poise.json")).unwrap();
    assert_eq!(other.doc.materials(), wb.doc.materials());
    assert_eq!(other.live.bands.checks, wb.live.bands.checks);
    // Undo the assignment and the material.
    wb.run(poise_app::commands::Command::Undo);
    assert!(wb.doc.spring_bands().is_empty() && wb.live.bands.checks.is_empty());
    wb.run(poise_app::commands::Command::Undo);
    assert!(wb.doc.materials().is_empty());
    // No file given: said so, nothing started.
    wb.apply(poise_app::tools::bands::BandsAction::Import(std::path::PathBuf::from(std::path::Path::new(""))));
    assert!(wb.message.is_error && wb.message.text.contains("path") && wb.tools.bands.status().is_none());
    // A file that cannot be imported leaves everything as it was.
    wb.apply(poise_app::tools::bands::BandsAction::Import(std::path::PathBuf::from(&dir.join("missing.csv"))));
    wb.wait();
    assert!(wb.message.is_error);
    assert_eq!(wb.tools.bands.table.as_ref().map(|t| t.rows()), Some(2008));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn snapshot_bands_panel() {
    let mut wb = case4();
    wb.tools.bands.length0_mm = 80.0;
    wb.tools.bands.area_mm2 = 1.0;
    wb.tools.bands.settings.cycle = Some(1);
    wb.apply(poise_app::tools::bands::BandsAction::Import(std::path::PathBuf::from(&shared(
        "loading-unloading_rate0.01_stretch3.0.csv",
    ))));
    wb.wait();
    wb.apply(poise_app::tools::bands::BandsAction::Fit);
    wb.wait();
    make_spring1_of_bands(&mut wb, 50);
    wb.tab = poise_app::workbench::Tab::Bands;
    // Where the checkout lies must not show in the picture.
    wb.tools.bands.path = "loading-unloading_rate0.01_stretch3.0.csv".into();
    let mut h = harness(wb, [1280.0, 800.0], PanelKind::All);
    h.get_by_label("Export curve CSV");
    snapshot(&mut h, "window_bands");
    // The editor marks the banded spring.
    h.state_mut().tab = poise_app::workbench::Tab::Linkage;
    h.run_ok();
    snapshot(&mut h, "window_banded_spring");
}

/// A file whose units row is missing: the units are chosen in the panel.
#[test]
fn bands_unit_override() {
    use poise_app::tools::bands::with_units;
    let t = poise_core::io::import::import_reader(&b"t,x,F\n0,0,0\n1,1,1\n2,2,4\n"[..], &Default::default()).unwrap();
    let u = with_units(&t, [0, 1, 2], &[Some("min".into()), Some("mm".into()), Some("kN".into())]);
    assert_eq!(u.columns[0].values, vec![0.0, 60.0, 120.0]);
    assert_eq!(u.columns[1].values, vec![0.0, 0.001, 0.002]);
    assert_eq!(u.columns[2].values, vec![0.0, 1000.0, 4000.0]);
    assert_eq!(u.columns[2].quantity, poise_core::io::import::Quantity::Force);
    let l = with_units(&t, [0, 1, 2], &[None, Some(poise_app::tools::bands::LENGTH_MM.into()), None]);
    assert_eq!(l.columns[1].quantity, poise_core::io::import::Quantity::Length);
}

fn arm_workbench() -> Workbench {
    let p = poise_core::io::examples::example("arm-support").unwrap();
    Workbench::new(Document::from_project(p, None).unwrap(), prefs())
}

#[test]
fn arm_form_edits_the_linkage_and_solves_masses() {
    let mut wb = arm_workbench();
    assert!(wb.live.balanced());
    let k1 = wb.doc.design().get(Param::K(1));
    wb.apply(poise_app::workbench::Action::SetArm(poise_core::arm::design::ArmParam::K, 600.0));
    assert!((wb.doc.design().get(Param::K(1)) - 600.0 * 2.0 / 3.0).abs() < 1e-9, "the linkage follows the arm");
    assert!(!wb.live.balanced());
    wb.apply(poise_app::workbench::Action::SolveArm(vec![
        poise_core::arm::design::ArmParam::M1,
        poise_core::arm::design::ArmParam::M2,
    ]));
    assert!(wb.live.balanced(), "{}", wb.message.text);
    wb.run(poise_app::commands::Command::Undo);
    wb.run(poise_app::commands::Command::Undo);
    assert_eq!(wb.doc.design().get(Param::K(1)), k1);
    assert!(wb.live.balanced());
    // A solve that cannot succeed changes nothing.
    let before = wb.doc.design().clone();
    wb.apply(poise_app::workbench::Action::SolveArm(vec![poise_core::arm::design::ArmParam::K]));
    assert!(wb.message.is_error);
    assert_eq!(wb.doc.design(), &before);
    let h = harness(wb, WINDOW, PanelKind::All);
    h.get_by_label("Arm support");
    h.get_by_label("Solve masses");
}

/// A table that reads but is no rig table leaves the readings there were; a new project that is
/// no arm support draws, and exports, nothing of the old comparison.
#[test]
fn rig_readings_survive_a_wrong_table_and_go_with_the_project() {
    use poise_app::tools::measurements::MeasureAction;
    let mut wb = arm_workbench();
    let assets = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets");
    wb.apply(MeasureAction::Import(assets.join("rig-sample-raw.csv")));
    wb.wait();
    assert_eq!(wb.tools.measurements.sets.len(), 12);
    let path = wb.tools.measurements.path.clone();
    // A tensile-test export: it reads as a table, but has no rig columns.
    let dir = temp("wrong-rig");
    std::fs::write(dir.join("tensile.csv"), "time_s,extension_mm,force_N\n0,0,0\n1,1,0.5\n2,2,1.1\n").unwrap();
    wb.apply(MeasureAction::Import(dir.join("tensile.csv")));
    wb.wait();
    assert!(wb.message.is_error && wb.message.text.contains("nothing changed"), "{}", wb.message.text);
    assert_eq!(wb.tools.measurements.sets.len(), 12, "the readings there were stay");
    assert_eq!(wb.tools.measurements.path, path);
    assert!(wb.tools.measurements.error.is_none());
    // File › New: a pendulum, no arm support.
    wb.doc.end_form_drag();
    wb.guarded(poise_app::workbench::Pending::New);
    wb.answer_unsaved(poise_app::workbench::UnsavedAnswer::Discard);
    assert!(wb.doc.arm().is_none());
    assert!(wb.tools.measurements.sets.is_empty(), "no old comparison after New");
    // Nor the old table, its rows or its path (issue 37 §4).
    assert!(wb.tools.measurements.table.is_none(), "the old table after New");
    assert!(wb.tools.measurements.path.is_empty(), "the old path after New");
    assert!(wb.tools.measurements.error.is_none());
}

/// Issue 38 §1: the offscreen copy of the tools is every tool as it is, field for field (none
/// forgotten), without a running job: a tool is `Clone`, and a job slot clones without its job.
#[test]
fn the_offscreen_copy_is_every_tool_as_it_is_without_its_jobs() {
    use poise_app::tools::tolerance::{TolRow, ToleranceAction};
    let mut wb = with_sample_readings(arm_workbench());
    wb.apply(poise_app::tools::measurements::MeasureAction::IdentifyRun);
    wb.tools.tolerance.rows = vec![TolRow::typical(Param::K(1), true)];
    wb.tools.tolerance.samples = 100;
    wb.apply(ToleranceAction::Run);
    wb.apply(poise_app::tools::payload::PayloadAction::Run);
    wb.wait();
    assert_eq!(format!("{:?}", wb.tools.copy_view()), format!("{:?}", wb.tools));
    // While a job runs, the copy has its last answer and no job.
    wb.tools.tolerance.samples = 20_000;
    wb.apply(ToleranceAction::Run);
    assert!(wb.tools.busy());
    let copy = wb.tools.copy_view();
    assert!(!copy.busy());
    assert!(copy.tolerance.run.result().is_some(), "the last answer stays in the copy");
    wb.apply(ToleranceAction::Cancel);
    wb.wait();
}

/// The offscreen copy a PNG export draws carries the identification's answer.
#[test]
fn the_measurements_png_copy_keeps_the_identification() {
    use poise_app::tools::measurements::MeasureAction;
    let mut wb = arm_workbench();
    let rig = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/rig-sample-paper-states.csv");
    wb.apply(MeasureAction::Import(rig));
    wb.wait();
    wb.apply(MeasureAction::IdentifyRun);
    wb.wait();
    assert!(wb.tools.measurements.identify.run.ok().is_some(), "{:?}", wb.tools.measurements.identify.run.result());
    let copy = wb.tools.copy_view().measurements;
    assert_eq!(
        copy.identify.run.ok().map(|r| r.residuals.len()),
        wb.tools.measurements.identify.run.ok().map(|r| r.residuals.len())
    );
    assert_eq!(copy.sets.len(), wb.tools.measurements.sets.len());
    assert!(!copy.identify.run.is_running());
}

#[test]
fn measurements_compare_and_export() {
    let mut wb = arm_workbench();
    let rig = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/rig-sample-raw.csv");
    wb.apply(poise_app::tools::measurements::MeasureAction::Import(rig));
    wb.wait();
    assert_eq!(wb.tools.measurements.convention, poise_core::arm::rig::Convention::RawTable);
    assert_eq!(wb.tools.measurements.sets.len(), 12, "{:?}", wb.tools.measurements.error);
    let dir = temp("measure");
    wb.tools.measurements.write_comparison_csv(&dir.join("cmp.csv")).unwrap();
    let csv = std::fs::read_to_string(dir.join("cmp.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6 * 20 + 6 * 40);
    // A wrong mapping: an error, no statistics, and nothing else changed.
    wb.tools.measurements.mapping.swap(0, 6);
    wb.apply(poise_app::tools::measurements::MeasureAction::Recompute);
    assert!(wb.tools.measurements.error.is_some() && wb.tools.measurements.sets.is_empty());
    wb.tools.measurements.mapping.swap(0, 6);
    wb.apply(poise_app::tools::measurements::MeasureAction::Recompute);
    assert_eq!(wb.tools.measurements.sets.len(), 12);
    wb.tab = poise_app::workbench::Tab::Measurements;
    // The status line names the temporary file, the file field the checkout: keep them out.
    wb.message = Default::default();
    wb.tools.measurements.path = "rig-sample-raw.csv".into();
    let mut h = harness(wb, [1280.0, 800.0], PanelKind::All);
    h.get_by_label("Export CSV");
    snapshot(&mut h, "window_measurements");
    let _ = std::fs::remove_dir_all(dir);
}

/// The Subdivision tab on the reference arm support: outline, report, the scheme in the editor,
/// the cross-section and the 3D view.
#[test]
fn snapshot_subdivision_tab_and_cross_section() {
    let mut wb = Workbench::with_default_project(prefs());
    wb.tab = poise_app::workbench::Tab::Subdivision;
    wb.wait();
    let r = wb.tools.subdivision.live.report(1).unwrap().as_ref().unwrap();
    assert!(r.check.exact() && r.clearance.iter().all(|c| c.min_clearance_m > 0.0));
    let mut results = SnapshotResults::new();
    let mut h = harness(wb, [1500.0, 950.0], PanelKind::All);
    h.get_by_label("Tree");
    h.get_by_label("clearance to the upper arm: 17.89 mm (physical spring 1.3, at J1 -25.0°, J2 135.0°)");
    h.get_by_label("Cross-section");
    h.get_by_label("3D view");
    snapshot(&mut h, "window_subdivision");
    results.extend_harness(&mut h);

    // The cross-section alone: the bottom spring's X at a fifth of its length, where the four
    // springs meet at the knot... and just before it, where the two from the chest and from
    // behind the shoulder cross the plane.
    let mut wb = Workbench::with_default_project(prefs());
    wb.tools.subdivision.view.spring = 2;
    wb.tools.subdivision.view.section_fraction = 0.1;
    wb.wait();
    let sec = wb.tools.subdivision.live.scene(2).unwrap().section(0.1);
    assert_eq!(sec.dots.len(), 2);
    // Each carries half of k2/h (series stiffness of the X's first half).
    let k2 = wb.doc.design().get(Param::K(2));
    assert!((sec.crossing_k - k2 / 0.2).abs() < 1e-9 * k2, "{}", sec.crossing_k);
    // The two dots lie out of the plane, 50 mm either side of the working line (half way from the
    // chest and behind the shoulder, 100 mm out, to the knot on the line).
    for d in &sec.dots {
        assert!((d.v_m.abs() - 0.05).abs() < 1e-9 && d.u_m.abs() < 1e-9, "{d:?}");
    }
    assert!(sec.dots[0].v_m * sec.dots[1].v_m < 0.0);
    let mut h = harness(wb, [520.0, 420.0], PanelKind::Section);
    h.get_by_label("Cross-section");
    snapshot(&mut h, "panel_section");
    results.extend_harness(&mut h);
}

/// Splitting, editing and merging in the outline are undoable steps; a state the project would
/// refuse changes nothing; subdivisions are saved and follow their springs.
#[test]
fn subdivision_edits_undo_save_and_follow_springs() {
    use poise_app::undo::SubdivisionState;
    use poise_core::subdivision::scheme::{Plan, Scheme};
    let mut wb = case4();
    assert!(wb.doc.subdivisions().is_empty());
    wb.tab = poise_app::workbench::Tab::Subdivision;
    wb.tools.subdivision.view.spring = 2;
    let mut h = harness(wb, [1400.0, 900.0], PanelKind::All);
    h.get_by_label("split…").click();
    h.run_ok();
    h.get_by_label("hollow").click();
    h.run_ok();
    h.state_mut().wait();
    h.run_ok();
    {
        let wb = h.state();
        assert_eq!(wb.doc.subdivisions().len(), 1);
        assert_eq!(wb.doc.subdivisions()[0].spring, 2);
        assert_eq!(wb.tools.subdivision.live.scene(2).unwrap().leaves.len(), 6, "a ring of six");
        let r = wb.tools.subdivision.live.report(2).unwrap().as_ref().unwrap();
        assert!(r.check.exact(), "{:?}", r.check);
        assert_eq!(wb.doc.undo_stack().next_undo().unwrap().label(), "split spring 2 by hollow");
    }
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_ok();
    assert!(h.state().doc.subdivisions().is_empty(), "undo takes the split back");
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run_ok();
    assert!(h.state().doc.subdivisions()[0].plan.is_some());

    let mut wb = case4();
    // Refused: a limb on a link the linkage does not have. Nothing changes, the message says why.
    let mut bad = SubdivisionState::default();
    bad.limbs.push(poise_core::subdivision::spec::Limb {
        name: "forearm".into(),
        link: 9,
        from_m: [0.0; 3],
        to_m: [0.2, 0.0, 0.0],
        radius_m: 0.03,
    });
    let steps = wb.doc.undo_stack().len();
    wb.apply(poise_app::tools::subdivision::SubdivisionAction::Set("add a limb".into(), Box::new(bad)));
    assert_eq!(wb.doc.undo_stack().len(), steps);
    assert!(wb.doc.limbs().is_empty());
    assert!(wb.message.is_error && wb.message.text.contains("forearm"), "{}", wb.message.text);
    // Springs 1 and 2 subdivided; removing spring 1 moves spring 2's subdivision to 1.
    assert!(wb.doc.design().linkage().springs().len() >= 2);
    let mut state = wb.doc.subdivision_state();
    for spring in [1, 2] {
        state.subdivisions.push(poise_core::subdivision::spec::SubdivisionSpec {
            spring,
            name: String::new(),
            plan: Some(Plan::new(Scheme::Serial { ratio: 0.4 })),
            material: None,
            steel: None,
            mount_offset_m: 0.0,
        });
    }
    wb.apply(poise_app::tools::subdivision::SubdivisionAction::Set("subdivide".into(), Box::new(state)));
    assert_eq!(wb.doc.subdivisions().len(), 2);
    let dir = temp("subdivision");
    let path = dir.join("sub.poise.json");
    wb.save_to(&path).unwrap();
    let mut other = case4();
    other.open_path(&path).unwrap();
    assert_eq!(other.doc.subdivisions(), wb.doc.subdivisions());
    wb.apply(poise_app::workbench::Action::RemoveSpring(1));
    let springs: Vec<usize> = wb.doc.subdivisions().iter().map(|s| s.spring).collect();
    assert_eq!(springs, vec![1]);
    assert!(wb.doc.undo());
    let springs: Vec<usize> = wb.doc.subdivisions().iter().map(|s| s.spring).collect();
    assert_eq!(springs, vec![1, 2]);
    let _ = std::fs::remove_dir_all(dir);
}

/// One drag of a scheme's number in the outline is one undo step.
#[test]
fn dragging_a_scheme_number_is_one_undo_step() {
    let mut wb = Workbench::with_default_project(prefs());
    wb.tab = poise_app::workbench::Tab::Subdivision;
    let mut h = harness(wb, [1500.0, 950.0], PanelKind::All);
    let ratio = |h: &egui_kittest::Harness<'static, Workbench>| match h.state().doc.subdivisions()[0]
        .plan
        .as_ref()
        .unwrap()
        .split
    {
        poise_core::subdivision::scheme::Scheme::Serial { ratio } => ratio,
        other => panic!("{other:?}"),
    };
    assert_eq!(ratio(&h), 0.5);
    let steps = h.state().doc.undo_stack().len();
    let at = h.get_by_label("h").rect().center();
    drag(&mut h, at, at + egui::vec2(60.0, 0.0));
    h.run_ok();
    let dragged = ratio(&h);
    assert!(dragged > 0.5 && dragged <= 0.99, "{dragged}");
    assert_eq!(h.state().doc.undo_stack().len(), steps + 1, "one step for the whole drag");
    assert!(h.state_mut().doc.undo());
    assert_eq!(ratio(&h), 0.5);
}

/// The 3D view of a hollow spring around the limb: the top spring through a floating ring (a
/// serial split whose second half is a cylinder of eight springs, 60 mm around the working line).
#[test]
fn snapshot_view3d_of_a_hollow_spring() {
    use poise_core::subdivision::scheme::{Plan, Scheme};
    let mut project = poise_core::io::examples::example("arm-support").unwrap();
    let ring = Scheme::Hollow { ring: 8, radius: 0.06, p_radius: 0.06 };
    project.subdivisions[0].plan =
        Some(Plan { split: Scheme::Serial { ratio: 0.35 }, children: vec![None, Some(Plan::new(ring))] });
    let mut wb = Workbench::new(Document::from_project(project, None).unwrap(), prefs());
    wb.wait();
    let r = wb.tools.subdivision.live.report(1).unwrap().as_ref().unwrap();
    assert!(r.check.exact(), "the floating ring turns with the lower arm: {:?}", r.check);
    assert_eq!(wb.tools.subdivision.live.scene(1).unwrap().leaves.len(), 9);
    let mut h = harness(wb, [560.0, 420.0], PanelKind::View3d);
    h.get_by_label("3D view");
    snapshot(&mut h, "panel_view3d");
}

/// The views are commands: the tab bar, the View menu and Ctrl+1…4 go through the same ones.
#[test]
fn view_commands_switch_tabs() {
    use poise_app::workbench::Tab;
    let mut h = harness(case4(), WINDOW, PanelKind::All);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num4);
    h.run_ok();
    assert_eq!(h.state().tab, Tab::Subdivision);
    h.get_by_label("Tree");
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num2);
    h.run_ok();
    assert_eq!(h.state().tab, Tab::Bands);
    h.get_by_label("Linkage").click();
    h.run_ok();
    assert_eq!(h.state().tab, Tab::Linkage);
}

/// Physical springs made of a band material: band counts in the report, and the springs whose
/// bands leave their linear range flagged in the scene the views draw.
#[test]
fn subdivision_band_counts_reach_the_drawing() {
    let mut m = band_records::band_a();
    m.refit().unwrap();
    let mut wb = Workbench::with_default_project(prefs());
    wb.doc.set_bands("add band A", vec![m], Vec::new());
    let mut state = wb.doc.subdivision_state();
    state.subdivisions[0].material = Some("band A".into());
    wb.apply(poise_app::tools::subdivision::SubdivisionAction::Set(
        "band material of spring 1".into(),
        Box::new(state),
    ));
    assert!(!wb.message.is_error, "{}", wb.message.text);
    wb.wait();
    let r = wb.tools.subdivision.live.report(1).unwrap().as_ref().unwrap();
    let scene = wb.tools.subdivision.live.scene(1).unwrap();
    assert_eq!(r.leaves.len(), scene.leaves.len());
    for (l, s) in r.leaves.iter().zip(&scene.leaves) {
        let b = l.bands.as_ref().expect("a band count per physical spring");
        assert!(b.bands >= 1);
        assert_eq!(s.out_of_range, !b.within_zfls_range);
    }
    // Removing the material the subdivision is made of is refused, naming why.
    wb.apply(poise_app::tools::bands::BandsAction::RemoveMaterial(0));
    assert_eq!(wb.doc.materials().len(), 1);
    assert!(wb.message.is_error && wb.message.text.contains("spring 1"), "{}", wb.message.text);
}

/// Physical springs made of steel springs, picked in the Subdivision tab's "made of" list: each
/// sized in the report, listed in the physical springs' table, and the scene knows them steel.
#[test]
fn subdivision_steel_springs_from_the_made_of_list() {
    let wb = Workbench::with_default_project(prefs());
    let mut h = harness(wb, [1400.0, 900.0], PanelKind::All);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num4);
    h.run_ok();
    h.get_by_label("made of").click();
    h.run_ok();
    h.get_by_label("steel springs of music-wire").click();
    h.run_ok();
    h.state_mut().wait();
    h.run_ok();
    let wb = h.state();
    assert!(!wb.message.is_error, "{}", wb.message.text);
    assert_eq!(wb.doc.subdivisions()[0].steel.as_deref(), Some("music-wire"));
    assert_eq!(wb.doc.subdivisions()[0].material, None);
    let r = wb.tools.subdivision.live.report(1).unwrap().as_ref().unwrap();
    assert!(r.leaves.iter().all(|l| l.steel.as_ref().is_some_and(|s| s.within_zfl_range)));
    let scene = wb.tools.subdivision.live.scene(1).unwrap();
    assert!(scene.steel);
    for (l, s) in r.leaves.iter().zip(&scene.leaves) {
        assert_eq!(s.out_of_range, !l.steel.as_ref().unwrap().buildable(), "flagged where it cannot be built");
    }
    let n = r.leaves.len();
    assert_eq!(h.query_all_by_label_contains("steel d ").count(), n, "a row per physical spring");
    // One undo step puts the ideal springs back.
    assert!(h.state_mut().doc.undo());
    assert_eq!(h.state().doc.subdivisions()[0].steel, None);
    assert!(h.state_mut().doc.redo());
    // At the small window the physical springs' table keeps the views their room.
    let mut wb = Workbench::with_default_project(prefs());
    let mut state = wb.doc.subdivision_state();
    state.subdivisions[0].steel = Some("music-wire".into());
    wb.apply(poise_app::tools::subdivision::SubdivisionAction::Set("steel".into(), Box::new(state)));
    wb.wait();
    wb.tab = poise_app::workbench::Tab::Subdivision;
    let mut h = harness(wb, [1024.0, 700.0], PanelKind::All);
    h.run_ok();
    snapshot(&mut h, "tab_subdivision_steel_1024x700");
}

#[test]
fn open_without_a_native_dialog_goes_through_the_file_browser() {
    let dir = temp("browser");
    let path = dir.join("chosen.poise.json");
    let mut src = case4();
    src.doc.set_param(Param::M(3), 2.25);
    src.save_to(&path).unwrap();
    let wb = Workbench::with_default_project(prefs());
    assert!(!wb.file_state.native_dialogs);
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.key_press_modifiers(Modifiers::COMMAND, Key::O);
    h.run_ok();
    assert!(h.state().file_state.files.is_some(), "Ctrl+O opens Poise's own browser");
    h.get_by_label("Open project");
    let field = h.get_by_label("File name");
    field.click();
    field.type_text(path.to_str().unwrap());
    h.run_ok();
    h.get_by_role_and_label(egui::accesskit::Role::Button, "Open").click();
    h.run_ok();
    assert!(h.state().file_state.files.is_none(), "the browser closes");
    assert_eq!(h.state().doc.design().get(Param::M(3)), 2.25, "{}", h.state().message.text);
    assert_eq!(h.state().doc.path(), Some(path.as_path()));
    // A name that is no file keeps the browser open with the reason, the project untouched.
    h.state_mut().run(poise_app::commands::Command::Open);
    h.run_ok();
    let b = h.state_mut().file_state.files.as_mut().unwrap();
    b.input = "missing.poise.json".into();
    assert!(b.choose().is_none() && b.error.as_deref().is_some_and(|e| e.contains("not a file")));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_long_message_never_overlaps_the_balance_readout() {
    let mut wb = case4();
    let long = format!("Could not open {}: {}", "/a/very/long/path/".repeat(8), "a diagnosis that goes on ".repeat(10));
    wb.error(long.clone());
    let mut h = harness(wb, [1024.0, 700.0], PanelKind::All);
    h.run_ok();
    let badge = h.get_by_label("BALANCED").rect();
    let readout = h.query_by_label_contains("energy spread").unwrap().rect();
    let msg = h.query_by_label_contains("a diagnosis that goes on").unwrap().rect();
    assert!(
        !msg.intersects(badge) && !msg.intersects(readout),
        "message {msg:?} over badge {badge:?} / readout {readout:?}"
    );
    assert!(msg.right() <= 1024.0 + 0.5, "{msg:?}");
    // Recent files are absolute.
    let mut p = poise_app::prefs::Preferences::default();
    p.add_recent(std::path::Path::new("assets/x.poise.json"));
    assert!(p.recent_files[0].is_absolute(), "{:?}", p.recent_files);
}

#[test]
fn the_arm_form_follows_an_edit_of_the_linkage() {
    let wb = arm_workbench();
    let arm = wb.doc.arm().unwrap().design().unwrap();
    assert_eq!(arm.linkage_deviation(wb.doc.design()).unwrap(), Vec::<String>::new(), "the default follows its arm");
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.get_by_label_contains("upper arm: < 1e-12");
    // Drag A1 in the editor, as a person would: one undo step.
    let d = h.state().doc.design().clone();
    let a1 = screen_of(&h, [d.get(Param::Ax(1)), d.get(Param::Ay(1))]);
    drag(&mut h, a1, a1 + egui::vec2(25.0, -15.0));
    h.run_ok();
    assert_ne!(h.state().doc.design().get(Param::Ax(1)), d.get(Param::Ax(1)), "the drag moved A1");
    let summary = h.state().live.summary.clone().unwrap();
    assert!(!summary.balanced);
    h.get_by_label("UNBALANCED");
    h.get_by_label_contains("edited away from these arm parameters (ax1, ay1)");
    // The form shows the status bar's numbers: the linkage's residual torque per joint.
    let j1 = summary.energy.joint_torques[0];
    assert!(j1 > 1e-3 && (summary.energy.max_joint_torque - j1.max(summary.energy.joint_torques[1])).abs() < 1e-12);
    h.get_by_label_contains(&format!(
        "shoulder J1: residual torque up to {}",
        poise_core::units::Unit::Torque.residual(j1)
    ));
    assert!(h.query_by_label_contains("upper arm: ").is_none(), "no stale zero");
    // Undo: both agree on balance again.
    h.state_mut().run(poise_app::commands::Command::Undo);
    h.run_ok();
    h.get_by_label("BALANCED");
    h.get_by_label_contains("upper arm: < 1e-12");
}

#[test]
fn help_and_about_stay_below_the_menu_bar() {
    let mut wb = case4();
    wb.run(poise_app::commands::Command::ShowHelp);
    wb.run(poise_app::commands::Command::ShowAbout);
    let mut h = harness(wb, [1024.0, 700.0], PanelKind::All);
    h.run_ok();
    let menu = h.get_by_label("Help").rect();
    h.get_by_label_contains(&format!("Poise {}", env!("CARGO_PKG_VERSION")));
    h.get_by_label_contains("quartered circle: a centre of mass");
    let top = h.query_all_by_label("Keyboard shortcuts").map(|n| n.rect().top()).fold(f32::INFINITY, f32::min);
    assert!(top >= menu.bottom(), "help window at {top} over the menu bar {menu:?}");
    // Nothing of the help window below the window's bottom: it scrolls instead.
    let help = h
        .ctx
        .memory(|m| m.area_rect(egui::Id::unique(poise_app::panels::dialogs::HELP_WINDOW)))
        .expect("the help window");
    assert!(help.bottom() <= 700.0, "the help window reaches {} px in a 700 px window", help.bottom());
}

#[test]
fn an_underdetermined_solve_offers_the_free_unknowns() {
    let mut wb = case4();
    wb.apply(poise_app::workbench::Action::SetUnknown(Param::Ax(2), true));
    wb.apply(poise_app::workbench::Action::SetUnknown(Param::Ay(2), true));
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.state_mut().run(poise_app::commands::Command::Solve);
    wait_for_solve(&mut h);
    let free = h.state().solver.free.clone();
    assert!(!free.is_empty(), "{:?}", h.state().solver.diagnosis);
    let first = h.state().solver.diagnosis[0].clone();
    // Two unknowns are free (a two-parameter family): both must be marked known to pick one.
    assert_eq!(free.len(), 2, "{free:?}");
    assert!(first.contains("Mark two of them known") && !first.contains("--set"), "{first}");
    assert!(h.state().solver.diagnosis.iter().all(|l| !l.contains("--set")));
    assert!(h.state().message.text.contains("see Parameters") && !h.state().message.text.contains("--set"));
    // Clicking a free unknown marks it known and clears the diagnosis.
    let p = free[0];
    h.get_by_label(&format!("keep {p}")).click();
    h.run_ok();
    assert!(!h.state().doc.is_unknown(p));
    assert!(h.state().solver.diagnosis.is_empty() && h.state().solver.free.is_empty());
}

/// Labels on the canvas never overlap each other and stay inside it, also in a crowded design.
#[test]
fn crowded_labels_do_not_collide() {
    let mut wb = case4();
    // Attachments and centres of mass bunched together near the joints.
    for (p, v) in [
        (Param::Ax(1), 0.0),
        (Param::Ay(1), 0.01),
        (Param::Ax(2), 0.29),
        (Param::Ay(2), 0.01),
        (Param::Bx(1), 0.01),
        (Param::By(1), 0.0),
        (Param::Bx(2), 0.02),
        (Param::By(2), 0.01),
        (Param::Sx(2), 0.28),
        (Param::Sx(3), 0.03),
    ] {
        wb.doc.set_param(p, v);
    }
    wb.refresh();
    let mut h = harness(wb, [1024.0, 700.0], PanelKind::All);
    h.run_ok();
    let canvas = h.state().view.editor_rect.unwrap();
    let rects: Vec<egui::Rect> = h
        .ctx
        .data(|d| d.get_temp(egui::Id::unique(poise_app::panels::editor::LABEL_RECTS)))
        .expect("the editor records its labels");
    assert!(rects.len() >= 10, "{} labels", rects.len());
    for (i, a) in rects.iter().enumerate() {
        assert!(canvas.contains_rect(*a), "label {a:?} leaves the canvas {canvas:?}");
        for b in &rects[i + 1..] {
            let o = a.intersect(*b);
            assert!(!o.is_positive() || o.area() < 1.0, "labels {a:?} and {b:?} overlap");
        }
    }
    assert_labels_clear_of_the_drawing(&h);
    snapshot(&mut h, "window_crowded_labels");
}

/// No placed label covers a drawn link, spring, bracket, joint or point (overlays that keep
/// their places, like the hint line, sit on a plate and are exempt).
fn assert_labels_clear_of_the_drawing(h: &egui_kittest::Harness<'static, Workbench>) {
    assert_labels_clear(h, "");
}

fn assert_labels_clear(h: &egui_kittest::Harness<'static, Workbench>, what: &str) {
    use poise_app::panels::editor::{LABEL_OBSTACLES, LABEL_RECTS, LABEL_TEXTS, Obstacle};
    let get = |k: &str| egui::Id::unique(k);
    let rects: Vec<egui::Rect> = h.ctx.data(|d| d.get_temp(get(LABEL_RECTS))).unwrap();
    let texts: Vec<(String, bool)> = h.ctx.data(|d| d.get_temp(get(LABEL_TEXTS))).unwrap();
    let obstacles: Vec<Obstacle> = h.ctx.data(|d| d.get_temp(get(LABEL_OBSTACLES))).unwrap();
    assert!(obstacles.len() >= 10, "{} obstacles", obstacles.len());
    for (i, (r, (text, fixed))) in rects.iter().zip(&texts).enumerate() {
        // No two labels overlap, overlays (the legend, the scale bar, the hint) included.
        for (q, (other, _)) in rects.iter().zip(&texts).skip(i + 1) {
            let o = r.intersect(*q);
            assert!(!o.is_positive() || o.area() < 1.0, "{what}: labels {text:?} and {other:?} overlap");
        }
        if *fixed {
            continue;
        }
        for o in &obstacles {
            assert_eq!(o.covered_by(*r), 0.0, "{what}: label {text:?} at {r:?} covers {o:?}");
        }
    }
}

/// Issue 37 §4: every label keeps clear of what is drawn (brackets carried past a link's end,
/// steel springs' pulleys, wires and coils, the legend and the scale bar) and of the other labels,
/// on the default project, with steel springs and fitted to a patient with them, at the smallest
/// window and at full HD, and while animating.
#[test]
fn labels_keep_clear_of_brackets_coils_and_the_legend_at_two_sizes() {
    for size in [[1024.0, 700.0], [1920.0, 1080.0]] {
        for case in ["default", "steel", "patient with steel"] {
            let mut wb =
                if case == "default" { Workbench::with_default_project(prefs()) } else { arm_with_steel_springs() };
            wb.message = Default::default();
            if case == "patient with steel" {
                wb.arm_view.patient.open = true;
                wb.arm_view.patient.form.body_mass_kg = 35.0;
                wb.arm_view.patient.form.lengths_mm = [Some(250.0), Some(210.0), None];
            }
            let mut h = harness(wb, size, PanelKind::All);
            h.run_ok();
            if case == "patient with steel" {
                h.get_by_label("Fit the arm to this patient").scroll_to_me();
                h.run_ok();
                h.get_by_label("Fit the arm to this patient").click();
                h.run_ok();
                h.state_mut().wait();
                h.run_ok();
                assert!(h.state().doc.arm().unwrap().patient.is_some(), "{case}: not fitted");
            }
            assert_labels_clear(&h, &format!("{case} at {size:?}"));
            h.state_mut().run(poise_app::commands::Command::ToggleAnimate);
            for k in 0..12 {
                h.step();
                assert_labels_clear(&h, &format!("{case} at {size:?}, animating, frame {k}"));
            }
        }
    }
}

/// The bundled designs at the small window: every label clear of the drawing.
#[test]
fn labels_keep_clear_of_the_drawing_at_1024x700() {
    for wb in [case4(), Workbench::with_default_project(prefs()), solved_example("paper1-ex2-case1")] {
        let mut h = harness(wb, [1024.0, 700.0], PanelKind::All);
        h.run_ok();
        assert_labels_clear_of_the_drawing(&h);
    }
}

/// Opening another project drops the old one's subdivided springs (its revisions start afresh).
#[test]
fn opening_a_project_forgets_the_old_subdivisions() {
    let dir = temp("reopen");
    let path = dir.join("case4.poise.json");
    case4().save_to(&path).unwrap();
    let mut wb = Workbench::with_default_project(prefs());
    wb.wait();
    assert!(!wb.tools.subdivision.live.scenes.is_empty(), "the arm support is subdivided");
    wb.open_path(&path).unwrap();
    wb.wait();
    assert!(
        wb.tools.subdivision.live.scenes.is_empty(),
        "{} scenes left from the arm support",
        wb.tools.subdivision.live.scenes.len()
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// Every tab at the smallest window Poise supports and at full HD, on the reference arm support
/// (its rig sample imported), looked at: nothing cut off or drawn over.
#[test]
fn snapshots_of_every_tab_at_two_sizes() {
    use poise_app::workbench::Tab;
    let mut results = SnapshotResults::new();
    for (size, tag) in [([1024.0, 700.0], "1024x700"), ([1920.0, 1080.0], "1920x1080")] {
        for (tab, name) in [
            (Tab::Linkage, "linkage"),
            (Tab::Bands, "bands"),
            (Tab::Measurements, "measurements"),
            (Tab::Subdivision, "subdivision"),
            (Tab::Robustness, "robustness"),
        ] {
            let mut wb = Workbench::with_default_project(prefs());
            if tab == Tab::Robustness {
                use poise_app::tools::tolerance::TolRow;
                wb.tools.tolerance.rows = vec![
                    TolRow { param: Param::K(1), value: 0.05, relative: true },
                    TolRow { param: Param::M(3), value: 0.1, relative: true },
                ];
                wb.tools.tolerance.samples = 200;
                wb.apply(poise_app::tools::tolerance::ToleranceAction::Run);
                wb.apply(poise_app::tools::payload::PayloadAction::Run);
                wb.wait();
            }
            if tab == Tab::Measurements {
                let rig = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/rig-sample-raw.csv");
                wb.apply(poise_app::tools::measurements::MeasureAction::Import(rig));
                wb.wait();
                wb.tools.measurements.path = "rig-sample-raw.csv".into();
                wb.message = Default::default();
            }
            wb.tab = tab;
            wb.wait();
            let mut h = harness(wb, size, PanelKind::All);
            h.run_ok();
            snapshot(&mut h, &format!("tab_{name}_{tag}"));
            results.extend_harness(&mut h);
        }
    }
    results.unwrap();
}

/// The inspector says why the editor marks a spring red.
#[test]
fn the_inspector_says_why_a_spring_is_red() {
    let mut wb = case4();
    wb.doc.set_param(Param::K(2), 450.0);
    wb.refresh();
    wb.view.selection = Selection::Spring(2);
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.run_ok();
    h.get_by_label_contains("red: in the unmet design equations K[");
    let marks = h.state().live.marks(2, false);
    assert!(marks.iter().all(|m| m.kind == poise_app::live::MarkKind::Unmet) && marks.len() == 1, "{marks:?}");
}

/// The View menu's panel switches and the unsaved-changes answers go through actions.
#[test]
fn menu_switches_and_answers_are_actions() {
    let mut wb = case4();
    let grid = wb.prefs.show_grid;
    wb.apply(poise_app::workbench::Action::ShowPanel(poise_app::workbench::PanelToggle::Grid, !grid));
    assert_eq!(wb.prefs.show_grid, !grid);
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.get_by_label("View").click();
    h.run_ok();
    h.get_by_label("Grid").click();
    h.run_ok();
    assert_eq!(h.state().prefs.show_grid, grid, "the menu's checkbox switched it back");
    // Cancel keeps the project and its changes.
    let mut wb = case4();
    wb.doc.set_param(Param::M(3), 2.5);
    wb.guarded(Pending::New);
    wb.apply(poise_app::workbench::Action::AnswerUnsaved(poise_app::workbench::UnsavedAnswer::Cancel));
    assert_eq!(wb.file_state.pending, None);
    assert_eq!(wb.doc.design().get(Param::M(3)), 2.5);
}

/// Background work has one type and separate slots: a rig import started while a band import
/// runs is done too (it used to be dropped silently), and a second band job while one runs is
/// refused in words.
#[test]
fn a_rig_import_during_a_band_job_is_not_dropped_and_a_second_band_job_is_refused_by_name() {
    let mut wb = arm_workbench();
    wb.apply(poise_app::tools::bands::BandsAction::Import(std::path::PathBuf::from(&shared(
        "loading-unloading_rate0.05_stretch2.0.csv",
    ))));
    let rig = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/rig-sample-raw.csv");
    wb.apply(poise_app::tools::measurements::MeasureAction::Import(rig));
    assert!(wb.tools.bands.status().is_some() || wb.tools.bands.table.is_some());
    wb.apply(poise_app::tools::bands::BandsAction::Import(std::path::PathBuf::from(&shared(
        "loading-unloading_rate0.01_stretch3.0.csv",
    ))));
    if wb.tools.bands.status().is_some() {
        assert!(wb.message.is_error && wb.message.text.starts_with("Busy importing"), "{}", wb.message.text);
    }
    wb.wait();
    assert_eq!(wb.tools.bands.table.as_ref().expect("the band import finished").rows(), 2008);
    assert_eq!(wb.tools.measurements.sets.len(), 12, "the rig import finished too: {:?}", wb.tools.measurements.error);
}

/// Derived data follows the document's revision: the rig comparison is recomputed after an arm
/// edit and after its undo (it used to keep the edited numbers until the next import).
#[test]
fn the_rig_comparison_follows_undo() {
    let mut wb = arm_workbench();
    let rig = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/rig-sample-raw.csv");
    wb.apply(poise_app::tools::measurements::MeasureAction::Import(rig));
    wb.wait();
    let before = wb.tools.measurements.sets.clone();
    assert_eq!(before.len(), 12);
    // A heavier lower arm moves the ideal lines (F_wr = m2·g).
    wb.apply(poise_app::workbench::Action::SetArm(poise_core::arm::design::ArmParam::M2, 1.5));
    wb.refresh();
    assert!(wb.tools.measurements.sets != before, "a heavier lower arm changes the comparison");
    wb.run(poise_app::commands::Command::Undo);
    wb.refresh();
    assert!(wb.tools.measurements.sets == before, "undone: the comparison is the first one again");
}

/// Design › Grow from selected spring: the building block on the selected spring, balanced,
/// one undo step; a spring that does not qualify changes nothing and says why.
#[test]
fn grow_from_the_selected_spring_is_balanced_and_one_undo_step() {
    use poise_core::{Design, Linkage, Param, SolveOptions};
    let mut d = Design::new(Linkage::from_pairs(None, &[(1, 2)]).unwrap());
    for (p, v) in
        [(Param::L(2), 0.3), (Param::M(2), 1.0), (Param::Sx(2), 0.15), (Param::K(1), 200.0), (Param::Bx(1), 0.3)]
    {
        d.set(p, v).unwrap();
    }
    let d = d.solve(&[Param::Ax(1), Param::Ay(1)], &SolveOptions::default()).unwrap().design;
    let project = poise_core::Project::from_design("one link", &d, &[]);
    let mut wb = Workbench::new(Document::from_project(project, None).unwrap(), prefs());
    assert!(wb.live.balanced());
    wb.view.selection = poise_app::view::Selection::Spring(1);
    wb.run(poise_app::commands::Command::GrowFromSpring);
    wb.refresh();
    assert_eq!(wb.doc.design().linkage().links(), 3, "{}", wb.message.text);
    for said in ["L3 = 300.00 mm", "m3 = 1.000 kg", "(150.00, 0.00) mm", "change them in Parameters"] {
        assert!(wb.message.text.contains(said), "{}", wb.message.text);
    }
    assert_eq!(wb.doc.design().linkage().springs().len(), 2);
    assert!(wb.live.balanced(), "grown design balanced");
    // Spring 2 ends behind the new link's joint: refused, nothing changed.
    wb.view.selection = poise_app::view::Selection::Spring(2);
    wb.run(poise_app::commands::Command::GrowFromSpring);
    assert!(wb.message.is_error && wb.message.text.contains("distal joint"), "{}", wb.message.text);
    assert_eq!(wb.doc.design().linkage().links(), 3);
    // The grow said what it chose for the new link.
    wb.run(poise_app::commands::Command::Undo);
    wb.refresh();
    assert_eq!(wb.doc.design().linkage().links(), 2);
    assert!(wb.live.balanced());
}

/// Background imports finish through the frames a window runs, not only in `bands_wait`: the
/// rig import's result is taken by the frame loop.
#[test]
fn a_rig_import_finishes_through_frames() {
    let mut wb = arm_workbench();
    wb.tab = poise_app::workbench::Tab::Measurements;
    let rig = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/rig-sample-raw.csv");
    wb.apply(poise_app::tools::measurements::MeasureAction::Import(rig));
    let mut h = harness(wb, WINDOW, PanelKind::All);
    for _ in 0..200 {
        if !h.state().tools.measurements.sets.is_empty() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.step();
    }
    assert_eq!(h.state().tools.measurements.sets.len(), 12, "{}", h.state().message.text);
}

/// Design › Relations…: the ticked unknowns eliminated in the window, each formula with its
/// value at the current design (equal to the design's own value: it is balanced).
#[test]
fn the_relations_window_shows_the_formulas_and_their_values() {
    let mut wb = case4();
    wb.run(poise_app::commands::Command::ShowRelations);
    wb.apply(poise_app::tools::relations::RelationsAction::Compute);
    wb.wait();
    wb.refresh();
    let (names, outcome) = wb.tools.relations.result.clone().expect("computed");
    assert_eq!(names.len(), 6);
    let r = outcome.expect("closed form");
    let i = r.relations.iter().position(|x| x.unknown == "bx1").unwrap();
    let bx1 = wb.doc.design().get(Param::Bx(1));
    let value = wb.tools.relations.values[i].clone().expect("a value");
    assert!((value - bx1).abs() < 1e-9, "{value} vs {bx1}");
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.run_ok();
    // Click the symbol bx1: its value at the design, the design's own value, and its inputs.
    h.get_by_label("symbol bx1").click();
    h.run_ok();
    assert_eq!(h.state().tools.relations.picked, Some(i));
    h.get_by_label_contains("(the design has bx1 = ");
    h.get_by_label_contains(": on its relation");
    h.get_by_label_contains("with m2 = 2.000 kg");
    // Shared or long denominators are named once; every relation can be copied in SymPy form.
    let (_, r) = h.state().tools.relations.result.clone().unwrap();
    for (name, _) in poise_app::tools::relations::window::common_denominators(&r.unwrap().relations) {
        h.get_by_label_contains(&format!("{name} = "));
    }
    assert!(h.query_all_by_label("copy").count() >= 6);
    // Conditions read as ≠ 0, a named denominator by its name.
    let (_, r) = h.state().tools.relations.result.clone().unwrap();
    if !r.unwrap().conditions.is_empty() {
        h.get_by_label_contains("≠ 0");
        assert!(h.query_by_label_contains("!= 0").is_none(), "a condition written as != 0");
    }
    snapshot(&mut h, "window_relations");
}

/// Case 4 → Relations → Eliminate → File › New → drag a point: no panic (the relations were
/// for case 4 and must never be evaluated on the new pendulum), and no result of any tool
/// survives into the new document.
#[test]
fn relations_then_new_then_drag_leaves_no_stale_result() {
    use poise_app::commands::Command;
    let mut wb = case4();
    wb.run(Command::ShowRelations);
    wb.apply(poise_app::tools::relations::RelationsAction::Compute);
    wb.wait();
    wb.apply(poise_app::tools::tolerance::ToleranceAction::Run);
    wb.wait();
    assert!(wb.tools.relations.result.is_some() && wb.tools.tolerance.run.result().is_some());
    wb.run(Command::New);
    assert!(wb.tools.relations.result.is_none(), "the relations of case 4 survived File › New");
    assert!(wb.tools.relations.values.is_empty());
    assert!(
        wb.tools.tolerance.run.result().is_none()
            && wb.tools.optimise.run.result().is_none()
            && wb.tools.payload.run.result().is_none()
    );
    assert!(wb.tools.measurements.identify.run.result().is_none() && wb.tools.locus.run.result().is_none());
    let mut h = harness(wb, WINDOW, PanelKind::All);
    let a1 = screen_of(&h, h.state().live.geometry.springs[0].0);
    drag(&mut h, a1, a1 + egui::vec2(30.0, 20.0));
    h.run_ok();
    // The window is still open, with nothing of case 4 in it.
    assert!(h.state().tools.relations.open);
    assert!(h.query_by_label_contains("at the current design").is_none());
}

/// A relation kept across an edit that removes one of its symbols has no value (and says why),
/// never another parameter's.
#[test]
fn a_relation_whose_symbol_is_gone_has_no_value() {
    let mut wb = case4();
    wb.apply(poise_app::tools::relations::RelationsAction::Compute);
    wb.wait();
    let (_, r) = wb.tools.relations.result.clone().unwrap();
    let r = r.unwrap();
    let uses_spring2 = r
        .relations
        .iter()
        .position(|x| x.depends_on.iter().any(|n| n.ends_with('2') && n.starts_with(['a', 'b', 'k'])))
        .expect("a relation in spring 2");
    wb.apply(poise_app::workbench::Action::RemoveSpring(2));
    wb.refresh();
    let v = &wb.tools.relations.values[uses_spring2];
    assert!(v.is_err(), "{v:?}");
}

fn alt_drag(h: &mut egui_kittest::Harness<'static, Workbench>, from: egui::Pos2, to: egui::Pos2) {
    h.event(egui::Event::ModifiersChanged(Modifiers::ALT));
    drag(h, from, to);
    h.event(egui::Event::ModifiersChanged(Modifiers::NONE));
    h.run_ok();
}

/// Select A1 of Example 2: its locus (k1 and the springs' other attachments following, the
/// project's unknowns) is the ray through J1, drawn on the canvas. Alt-drag it off the ray: it
/// moves along the ray, the followers re-solved every frame, balanced throughout, one undo
/// step; a follower clicked off makes the locus a point.
#[test]
fn the_locus_of_a1_is_drawn_and_alt_drag_keeps_balance_in_one_undo_step() {
    let mut h = harness(case4(), WINDOW, PanelKind::All);
    let start = h.state().doc.design().clone();
    let steps0 = h.state().doc.undo_stack().len();
    let a1 = screen_of(&h, h.state().live.geometry.springs[0].0);
    click_at(&mut h, a1);
    assert_eq!(h.state().view.selection, Selection::Attachment(1, End::A));
    h.state_mut().wait();
    h.run_ok();
    let (kind, link, n) = {
        let (l, link) = h.state().tools.locus.shown(&h.state().doc, &h.state().view).expect("a locus for A1");
        (l.kind, link, l.points.len())
    };
    assert_eq!(kind, poise_core::linkage::locus::LocusKind::Curve);
    assert_eq!(link, 1);
    assert!(n > 20, "{n} positions");
    assert_eq!(
        h.state().tools.locus.followers,
        vec![Param::Bx(1), Param::By(1), Param::Bx(2), Param::By(2), Param::K(1)]
    );
    h.get_by_label_contains("a curve of");
    snapshot(&mut h, "window_locus_a1");

    // 40 px along the ray (outwards) and 25 px across it.
    let (m2, m3, l2, sx2, sy2) = (2.0f64, 2.0f64, 0.3f64, 0.1f64, -0.1f64);
    let dir = [m2 * sy2, m2 * sx2 + m3 * l2];
    let len = dir[0].hypot(dir[1]);
    let u = egui::vec2((dir[0] / len) as f32, -(dir[1] / len) as f32);
    let to = a1 + u * 40.0 + u.rot90() * 25.0;
    alt_drag(&mut h, a1, to);
    let wb = h.state();
    let d = wb.doc.design();
    let (ax1, ay1) = (d.get(Param::Ax(1)), d.get(Param::Ay(1)));
    assert!((ax1 * dir[1] - ay1 * dir[0]).abs() < 1e-9, "A1 ({ax1}, {ay1}) left the ray");
    assert!(ax1.hypot(ay1) > start.get(Param::Ax(1)).hypot(start.get(Param::Ay(1))), "it moved outwards");
    assert!(wb.live.balanced(), "{}", wb.message.text);
    assert!(d.energy_check().balanced);
    assert_ne!(d.get(Param::K(1)), start.get(Param::K(1)), "k1 followed");
    assert_eq!(wb.doc.undo_stack().len(), steps0 + 1, "one drag = one undo step");
    assert!(wb.message.text.contains("A1 stays on its locus"), "{}", wb.message.text);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_ok();
    assert_eq!(h.state().doc.design(), &start, "undo restores the point and every follower");

    // The same with the toggle (B) instead of Alt; a plain drag then unbalances.
    h.key_press(Key::B);
    h.run_ok();
    assert!(h.state().view.keep_balanced);
    drag(&mut h, a1, a1 + u * 30.0);
    assert!(h.state().live.balanced());
    h.key_press(Key::B);
    h.run_ok();
    let a1 = screen_of(&h, h.state().live.geometry.springs[0].0);
    drag(&mut h, a1, a1 + u.rot90() * 30.0);
    assert!(!h.state().live.balanced(), "a plain drag off the ray unbalances");
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_ok();

    // Followers chosen with a click: k1 held, A1 can no longer move.
    h.get_by_label("follower k1").click();
    h.run_ok();
    assert!(!h.state().tools.locus.followers.contains(&Param::K(1)));
    h.state_mut().wait();
    h.run_ok();
    let kind = h.state().tools.locus.shown(&h.state().doc, &h.state().view).map(|(l, _)| l.kind);
    assert_eq!(kind, Some(poise_core::linkage::locus::LocusKind::Point));
    h.get_by_label_contains("A1 cannot move");
    let before = h.state().doc.design().clone();
    let a1 = screen_of(&h, h.state().live.geometry.springs[0].0);
    alt_drag(&mut h, a1, a1 + u * 30.0);
    let d = h.state().doc.design();
    assert!((d.get(Param::Ax(1)) - before.get(Param::Ax(1))).abs() < 1e-9, "a point locus holds A1");
    assert!(h.state().live.balanced());
}

/// The arm support with both springs of VHB 4910 bands and k1, ay2, bx2 as its unknowns.
fn banded_arm_workbench() -> Workbench {
    use poise_core::bands::material::{FitSettings, Material};
    use poise_core::bands::record::BandGeometry;
    let mut project = poise_core::examples::example("arm-support").unwrap();
    let geometry = BandGeometry { length0_m: 0.08, area_m2: 1e-5, strands: 1 };
    let m = Material::from_export(
        "vhb4910",
        &shared("loading-unloading_rate0.01_stretch3.0.csv"),
        geometry,
        FitSettings::default(),
    )
    .unwrap();
    let d = project.design().unwrap();
    let ws = project.workspace.clone().unwrap();
    project.spring_bands = (1..=2).map(|j| poise_core::robust::size_bands(&d, &ws, j, &m, 0.05).unwrap()).collect();
    project.materials = vec![m];
    project.set_design(&d, &[Param::K(1), Param::Ay(2), Param::Bx(2)]);
    Workbench::new(Document::from_project(project, None).unwrap(), prefs())
}

/// Design › Optimise…: the search on a worker thread, its answer against the start (figures and
/// the two linkages side by side), Apply as one undo step, balanced; undo restores the start.
#[test]
fn the_optimise_window_searches_applies_in_one_step_and_undoes() {
    use poise_app::panels::RangeRow;
    let mut wb = banded_arm_workbench();
    wb.run(poise_app::commands::Command::ShowOptimise);
    assert!(wb.tools.optimise.open);
    assert!(wb.tools.optimise.objectives[0].0, "stretch-margin is offered first for a banded project");
    wb.tools.optimise.vars = vec![
        RangeRow { param: Param::Ay(1), lo: 0.06, hi: 0.14 },
        RangeRow { param: Param::Bx(1), lo: 0.015, hi: 0.045 },
    ];
    wb.tools.optimise.clearance = (true, 0.0);
    wb.tools.optimise.starts = 4;
    let start = wb.doc.design().clone();
    let steps0 = wb.doc.undo_stack().len();
    wb.apply(poise_app::tools::optimise::OptimiseAction::Run);
    assert!(wb.busy());
    wb.wait();
    let r = wb.tools.optimise.run.result().cloned().unwrap().unwrap();
    assert_ne!(r.status, poise_core::robust::optimise::OptimiseStatus::Infeasible);
    assert!(wb.tools.optimise.sketches.is_some());
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.run_ok();
    h.get_by_label_contains("stretch-margin: ");
    snapshot(&mut h, "window_optimise");
    h.get_by_label("Apply").click();
    h.run_ok();
    let wb = h.state();
    assert_eq!(wb.doc.undo_stack().len(), steps0 + 1, "one undo step");
    assert!((wb.doc.design().get(Param::Ay(1)) - r.design.get(Param::Ay(1))).abs() < 1e-12);
    assert!(wb.live.balanced(), "{}", wb.message.text);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_ok();
    assert_eq!(h.state().doc.design(), &start);
}

/// The Robustness tab: tolerances run on a worker thread (fan chart and sensitivity bars), the
/// payload range with d's travel (table and plot).
#[test]
fn the_robustness_tab_runs_tolerances_and_the_payload_range() {
    use poise_app::tools::tolerance::TolRow;
    let mut wb = arm_workbench();
    wb.tab = poise_app::workbench::Tab::Robustness;
    wb.tools.tolerance.rows = vec![
        TolRow { param: Param::Ax(1), value: 0.001, relative: false },
        TolRow { param: Param::Bx(1), value: 0.001, relative: false },
        TolRow { param: Param::K(1), value: 0.05, relative: true },
        TolRow { param: Param::M(3), value: 0.10, relative: true },
    ];
    wb.tools.tolerance.samples = 500;
    wb.apply(poise_app::tools::tolerance::ToleranceAction::Run);
    wb.tools.payload.travel.insert("d".into(), (true, [0.0, 0.08]));
    wb.apply(poise_app::tools::payload::PayloadAction::Run);
    wb.wait();
    let t = wb.tools.tolerance.run.result().cloned().unwrap().unwrap();
    assert_eq!(t.samples, 500);
    assert_eq!(t.sensitivity.len(), 4);
    let p = wb.tools.payload.run.result().cloned().unwrap().unwrap();
    assert_eq!(p.covered_kg, Some([0.0, 1.75]));
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.run_ok();
    h.get_by_label("covers 0.000 kg to 1.750 kg");
    h.get_by_label_contains("worst case ");
    snapshot(&mut h, "tab_robustness");
    // The tab through its command (Ctrl+5) from the Linkage view.
    h.state_mut().tab = poise_app::workbench::Tab::Linkage;
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num5);
    h.run_ok();
    assert_eq!(h.state().tab, poise_app::workbench::Tab::Robustness);
    // With live off, an edit makes both results stale, and they say so (live: see
    // `the_tolerance_analysis_follows_a_drag_live`).
    h.state_mut().tools.tolerance.live = false;
    h.state_mut().doc.set_param(Param::K(1), 330.0);
    h.run_ok();
    h.get_by_label("for the design before the last edit: Run again");
    h.get_by_label("for the design before the last edit: Compute again");
}

/// `wb` on the Measurements tab with the bundled sample rig table imported.
fn with_sample_readings(mut wb: Workbench) -> Workbench {
    wb.tab = poise_app::workbench::Tab::Measurements;
    let rig = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/rig-sample-raw.csv");
    wb.apply(poise_app::tools::measurements::MeasureAction::Import(rig));
    wb.wait();
    wb
}

/// The Measurements tab's Identify section: d and k with friction from the sample table, the
/// identified line and the residuals after it drawn; Apply adjustment makes the project the
/// prototype as identified, re-balanced, in one undo step.
#[test]
fn the_identify_section_fits_the_readings_and_applies_the_adjustment() {
    let mut wb = with_sample_readings(arm_workbench());
    wb.tools.measurements.path = "rig-sample-raw.csv".into();
    wb.message = Default::default();
    assert!(!wb.tools.measurements.sets.is_empty());
    wb.apply(poise_app::tools::measurements::MeasureAction::IdentifyRun);
    wb.wait();
    let r = wb.tools.measurements.identify.run.result().cloned().unwrap().unwrap();
    assert!(r.parameters["d"].value.is_some() && r.parameters["k"].value.is_some());
    let steps0 = wb.doc.undo_stack().len();
    let d0 = wb.doc.arm().unwrap().parameters["d"];
    let mut h = harness(wb, [1400.0, 900.0], PanelKind::All);
    h.run_ok();
    h.get_by_label_contains("re-balance as built: d ").scroll_to_me();
    h.run_ok();
    snapshot(&mut h, "tab_measurements_identify");
    h.get_by_label("Apply adjustment").scroll_to_me();
    h.run_ok();
    h.get_by_label("Apply adjustment").click();
    h.run_ok();
    let wb = h.state();
    assert_eq!(wb.doc.undo_stack().len(), steps0 + 1, "{}", wb.message.text);
    let d1 = wb.doc.arm().unwrap().parameters["d"];
    let expect = r.parameters["d"].value.unwrap() + r.adjustment.d_mm.unwrap() / 1e3;
    assert!((d1 - expect).abs() < 1e-12, "{d0} -> {d1}, expected {expect}");
    assert!(wb.live.balanced(), "re-balanced");
    h.get_by_label("for the design before the last edit: Identify again");
    // Confounded parameters: nothing to apply.
    let wb = h.state_mut();
    wb.tools.measurements.identify.linkage = "ay1".into();
    wb.apply(poise_app::tools::measurements::MeasureAction::IdentifyRun);
    wb.wait();
    assert!(!wb.tools.measurements.identify.run.result().cloned().unwrap().unwrap().confounded.is_empty());
    let steps = wb.doc.undo_stack().len();
    wb.apply(poise_app::tools::measurements::MeasureAction::IdentifyApply);
    assert_eq!(wb.doc.undo_stack().len(), steps);
    assert!(wb.message.text.contains("not determined apart"), "{}", wb.message.text);
}

/// Banded springs: the Identify section offers the band law's scale and the mount offset; the
/// identified mount offset goes into the project with the adjustment, one undo step.
#[test]
fn the_identify_section_fits_band_parameters_of_banded_springs() {
    let mut wb = with_sample_readings(banded_arm_workbench());
    wb.tools.measurements.identify.fit = [false; 12];
    wb.tools.measurements.identify.fit[0] = true;
    wb.tools.measurements.identify.band = [true, false, false, true];
    wb.apply(poise_app::tools::measurements::MeasureAction::IdentifyRun);
    wb.wait();
    let r = wb.tools.measurements.identify.run.result().cloned().unwrap().unwrap();
    let offset = r.parameters["mount_offset_bottom"].value.unwrap();
    assert!(r.parameters["band_scale_top"].value.is_some() && r.effective_k_n_per_m.is_some());
    let steps0 = wb.doc.undo_stack().len();
    let mut h = harness(wb, [1400.0, 900.0], PanelKind::All);
    h.run_ok();
    h.get_by_label("band_scale_bottom");
    h.get_by_label_contains("the springs' effective stiffness (bands, steel as built): top ");
    h.state_mut().apply(poise_app::tools::measurements::MeasureAction::IdentifyApply);
    h.run_ok();
    let wb = h.state();
    assert_eq!(wb.doc.undo_stack().len(), steps0 + 1, "{}", wb.message.text);
    let sb = wb.doc.spring_bands().iter().find(|s| s.spring == 2).unwrap();
    assert!((sb.mount_offset_m - offset).abs() < 1e-12);
}

/// File › Export: the submenu lists the drawing (SVG, DXF), the cut list and the report; each is
/// written on a worker thread from the project as it is (the report with the session's rig
/// comparison and identification), and a failed write leaves a message, not a file.
#[test]
fn file_export_writes_the_drawing_the_cut_list_and_the_report() {
    use poise_app::commands::Command;
    let mut h = harness(arm_workbench(), WINDOW, PanelKind::All);
    h.get_by_label("File").click();
    h.run_ok();
    // The submenu opens on a resting pointer in a real window (checked under Xvfb); here its
    // entry is there, and its items are the four commands.
    h.get_by_label("Export");
    for cmd in [Command::ExportDrawingSvg, Command::ExportDrawingDxf, Command::ExportCutList, Command::ExportReport] {
        assert!(Command::ALL.contains(&cmd) && !cmd.tooltip().is_empty());
    }
    let dir = std::env::temp_dir().join(format!("poise-gui-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut wb = with_sample_readings(arm_workbench());
    wb.apply(poise_app::tools::measurements::MeasureAction::IdentifyRun);
    wb.wait();
    // Without a native dialog the command opens Poise's own file browser for its purpose.
    wb.run(Command::ExportReport);
    assert_eq!(wb.file_state.files.as_ref().map(|f| f.purpose), Some(poise_app::tools::export::REPORT));
    for (purpose, name, expect) in [
        (poise_app::tools::export::SVG, "d.svg", "viewBox"),
        (poise_app::tools::export::DXF, "d.dxf", "AC1009"),
        (poise_app::tools::export::CUT_LIST, "c.csv", "spring,leaf,material"),
        (poise_app::tools::export::REPORT, "r.html", "<h2>Identification</h2>"),
    ] {
        wb.file_chosen(purpose, dir.join(name));
        wb.wait();
        assert!(!wb.message.is_error, "{}", wb.message.text);
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(text.contains(expect), "{name} lacks {expect}");
    }
    assert!(std::fs::read_to_string(dir.join("r.html")).unwrap().contains("<h2>Rig comparison</h2>"));
    wb.file_chosen(poise_app::tools::export::SVG, dir.join("no-such-dir/d.svg"));
    wb.wait();
    assert!(wb.message.is_error && wb.message.text.contains("Could not export"), "{}", wb.message.text);
    // A design as built that is not balanced and names no unknowns (issue 37 §4): written as it
    // stands, the report with its verdict at its head, the drawing with it by its title block,
    // and the status line says so.
    wb.file_state.files = None;
    wb.doc.set_param(poise_core::Param::K(2), 450.0);
    wb.run(Command::ExportReport);
    assert!(wb.file_state.files.is_some(), "the report's file dialog did not open");
    for (purpose, name, expect) in [
        (poise_app::tools::export::SVG, "b.svg", "AS BUILT: not balanced"),
        (poise_app::tools::export::DXF, "b.dxf", "AS BUILT: not balanced"),
        (poise_app::tools::export::CUT_LIST, "b.csv", "spring,leaf,material"),
        (poise_app::tools::export::REPORT, "b.html", "The design as built is not balanced"),
    ] {
        wb.file_chosen(purpose, dir.join(name));
        wb.wait();
        assert!(!wb.message.is_error, "{}", wb.message.text);
        assert!(wb.message.text.contains("of the design as built, which is not balanced"), "{}", wb.message.text);
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(text.contains(expect), "{name} lacks {expect}");
    }
    // The cut list is of the design as it stands: spring 2's first leaf 400 N/m of the balanced
    // k2 = 160 N/m scales to 1125 N/m at the edited 450 N/m.
    let csv = std::fs::read_to_string(dir.join("b.csv")).unwrap();
    assert!(csv.lines().any(|l| l.starts_with("2,1,") && l.contains(",1125.00,")), "{csv}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Every menu shows the commands the README's menu table lists for it, and Help › About Poise
/// and Help › Keyboard shortcuts open when clicked (the menu runs before the dialogs).
#[test]
fn the_menus_match_the_readme_and_the_help_items_open() {
    use poise_app::commands::Command;
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md")).unwrap();
    for (menu, commands) in Command::MENUS.iter().copied() {
        let row = readme
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("| {menu} |")))
            .unwrap_or_else(|| panic!("the README's menu table has no row for {menu}"));
        let listed: Vec<&str> =
            row.trim().trim_matches('|').split('|').nth(1).unwrap().split(['·', '›']).map(str::trim).collect();
        for c in commands {
            assert!(listed.contains(&c.label()), "README's {menu} row lacks {:?}: {row}", c.label());
        }
        let mut h = harness(case4(), [1024.0, 700.0], PanelKind::All);
        h.get_by_label(menu).click();
        h.run_ok();
        let in_export = |c: &Command| {
            c.label().contains("(SVG")
                || c.label().contains("(DXF")
                || c.label().contains("(CSV")
                || c.label().contains("(HTML")
        };
        for c in commands.iter().filter(|c| !in_export(c)) {
            assert!(h.query_all_by_label_contains(c.label()).count() > 0, "{menu} menu lacks {:?}", c.label());
        }
        if menu == "File" {
            h.get_by_label("Export").hover();
            h.run_ok();
            h.run_ok();
            for c in commands.iter().filter(|c| in_export(c)) {
                assert!(h.query_all_by_label_contains(c.label()).count() > 0, "File › Export lacks {:?}", c.label());
            }
        }
    }
    for (item, shows) in [
        ("About Poise", format!("Poise {}", env!("CARGO_PKG_VERSION"))),
        ("Keyboard shortcuts", "In the editor".to_string()),
    ] {
        let mut h = harness(case4(), [1024.0, 700.0], PanelKind::All);
        h.get_by_label("Help").click();
        h.run_ok();
        h.query_all_by_label_contains(item).next().expect("the item").click();
        h.run_ok();
        h.run_ok();
        assert!(h.query_by_label_contains(&shows).is_some(), "Help › {item} did not open");
    }
}

/// One file dialog at a time (a second export asked for is refused, the first keeps what was
/// typed), and while it is open the canvas's letters do not act on what is typed.
#[test]
fn a_file_dialog_is_one_at_a_time_and_takes_the_canvas_keys() {
    use poise_app::commands::Command;
    let mut h = harness(case4(), WINDOW, PanelKind::All);
    h.state_mut().run(Command::ExportDrawingSvg);
    h.run_ok();
    let title = h.state().file_state.files.as_ref().expect("the browser opens").purpose.title;
    h.state_mut().file_state.files.as_mut().unwrap().input = "typed.svg".into();
    // A second export asked for meanwhile is refused by name; the first keeps what was typed.
    h.state_mut().run(Command::ExportDrawingDxf);
    h.run_ok();
    let b = h.state().file_state.files.as_ref().expect("still open");
    assert_eq!((b.purpose.title, b.input.as_str()), (title, "typed.svg"));
    assert!(h.state().message.is_error && h.state().message.text.contains("one file dialog at a time"));
    // Letters typed with the pointer over the canvas, no field focused, do not reach it.
    let before = h.state().view.animation.on;
    let c = h.state().view.editor_rect.unwrap().center();
    h.hover_at(c);
    h.run_ok();
    h.key_press(Key::A);
    h.run_ok();
    assert_eq!(h.state().view.animation.on, before, "A reached the canvas under the file browser");
}

/// Bare-letter shortcuts are the canvas's: F typed while a parameter field has the keyboard,
/// or with the pointer elsewhere, does nothing; over the canvas it fits the view.
#[test]
fn bare_letter_shortcuts_act_only_on_the_canvas() {
    let mut h = harness(case4(), WINDOW, PanelKind::All);
    let before = h.state().view.animation.on;
    // The pointer over the parameters panel: A does not animate.
    h.hover_at(egui::pos2(40.0, 300.0));
    h.run_ok();
    h.key_press(Key::A);
    h.run_ok();
    assert_eq!(h.state().view.animation.on, before, "A acted with the pointer off the canvas");
    // Over the canvas it does.
    let c = h.state().view.editor_rect.unwrap().center();
    h.hover_at(c);
    h.run_ok();
    h.key_press(Key::A);
    h.run_ok();
    assert_ne!(h.state().view.animation.on, before, "A over the canvas did not animate");
}

/// A physical spring that cuts the limb has its own colour and a legend, and the inspector says
/// which spring, which limb and by how much; it is never the red of an unmet equation.
#[test]
fn a_spring_that_cuts_the_limb_is_magenta_with_its_reason() {
    let mut wb = Workbench::with_default_project(prefs());
    let mut state = wb.doc.subdivision_state();
    for l in &mut state.limbs {
        l.radius_m = 0.2;
    }
    wb.apply(poise_app::tools::subdivision::SubdivisionAction::Set("fat limbs".into(), Box::new(state)));
    wb.wait();
    wb.refresh();
    let cutting: Vec<_> = wb
        .tools
        .subdivision
        .live
        .scenes
        .iter()
        .flat_map(|s| &s.leaves)
        .filter(|l| poise_app::panels::leaf_cuts(l))
        .collect();
    assert!(!cutting.is_empty(), "a 200 mm limb cuts some physical spring");
    assert_eq!(poise_app::panels::leaf_flag(cutting[0]), Some(poise_app::panels::CUTS_LIMB));
    assert_ne!(poise_app::panels::CUTS_LIMB, poise_app::panels::BAD);
    let j = wb
        .tools
        .subdivision
        .live
        .scenes
        .iter()
        .find(|s| s.leaves.iter().any(poise_app::panels::leaf_cuts))
        .unwrap()
        .spring;
    wb.view.selection = Selection::Spring(j);
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.run_ok();
    let texts: Vec<(String, bool)> =
        h.ctx.data(|d| d.get_temp(egui::Id::unique(poise_app::panels::editor::LABEL_TEXTS))).unwrap();
    assert!(texts.iter().any(|(t, _)| t.starts_with("magenta dots: a physical spring cuts the limb")), "{texts:?}");
    let why = poise_app::panels::inspector::limb_cuts(h.state().tools.subdivision.live.scene(j).unwrap());
    assert!(why[0].contains("arm") && why[0].contains(" mm"), "{why:?}");
    // A 200 mm limb holds some attachment inside it: the hint says what to do.
    assert!(why.iter().any(|l| l.contains("lies inside") && l.contains("attach it outside the limb")), "{why:?}");
    h.get_by_label(&why[0]);
    assert!(h.query_by_label_contains("red: in an unmet").is_none());
}

/// The report has every result the session computed (tolerance, payload, identification), those
/// from before the last edit marked stale, and it draws the reference pose, not the one shown.
#[test]
fn the_report_has_every_session_result_marked_stale_after_an_edit() {
    use poise_app::workbench::Action;
    let dir = std::env::temp_dir().join(format!("poise-gui-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut wb = with_sample_readings(arm_workbench());
    wb.apply(poise_app::tools::measurements::MeasureAction::IdentifyRun);
    wb.wait();
    wb.tools.tolerance.samples = 100;
    wb.tools.tolerance.rows =
        vec![poise_app::tools::tolerance::TolRow { param: Param::K(1), value: 0.05, relative: true }];
    wb.apply(poise_app::tools::tolerance::ToleranceAction::Run);
    wb.apply(poise_app::tools::payload::PayloadAction::Run);
    wb.wait();
    assert!(
        matches!(wb.tools.tolerance.run.result(), Some(Ok(_))),
        "{:?}",
        wb.tools.tolerance.run.result().map(|r| r.as_ref().err())
    );
    assert!(
        matches!(wb.tools.payload.run.result(), Some(Ok(_))),
        "{:?}",
        wb.tools.payload.run.result().map(|r| r.as_ref().err())
    );
    // Pose the arm away from the reference pose, then change the design (the identified
    // prototype, re-balanced: still balanced, but not the design the results were for).
    wb.apply(Action::SetJoint(0, 15.6));
    let before = wb.doc.revision();
    wb.apply(poise_app::tools::measurements::MeasureAction::IdentifyApply);
    assert_ne!(wb.doc.revision(), before, "{}", wb.message.text);
    assert!(wb.live.balanced());
    wb.file_chosen(poise_app::tools::export::REPORT, dir.join("r.html"));
    wb.wait();
    assert!(!wb.message.is_error, "{}", wb.message.text);
    let html = std::fs::read_to_string(dir.join("r.html")).unwrap();
    for s in ["Tolerance analysis", "Payload range", "Identification", "Rig comparison"] {
        assert!(html.contains(&format!("<h2>{s}</h2>")), "the report lacks {s}");
    }
    assert_eq!(
        html.matches("Computed for an earlier version of this design").count(),
        3,
        "tolerance, payload, identification are stale"
    );
    let reference = wb.doc.project().workspace.clone().unwrap_or_default().reference_pose_rad;
    let deg: Vec<String> = reference.iter().map(|a| poise_core::units::Unit::Angle.show(*a)).collect();
    let at = format!("The design at joint angles {} (scaled", deg.join(", "));
    assert!(html.contains(&at), "the report is not drawn at the reference pose: {at}");
}

/// Undoing back to the saved state is clean again; a new step from an undone state makes the
/// saved state unreachable (dirty until saved).
#[test]
fn undo_back_to_the_saved_state_is_not_unsaved() {
    let mut wb = case4();
    assert!(!wb.doc.is_dirty());
    wb.doc.set_param(Param::M(3), 2.5);
    assert!(wb.doc.is_dirty());
    wb.run(poise_app::commands::Command::Undo);
    assert!(!wb.doc.is_dirty(), "back at the saved state");
    assert!(!wb.window_title().contains('•'), "{}", wb.window_title());
    wb.run(poise_app::commands::Command::Redo);
    assert!(wb.doc.is_dirty());
    wb.run(poise_app::commands::Command::Undo);
    wb.doc.set_param(Param::M(2), 2.5);
    wb.run(poise_app::commands::Command::Undo);
    assert!(!wb.doc.is_dirty(), "undoing the other branch's step returns to the saved state");
    wb.run(poise_app::commands::Command::Redo);
    assert!(wb.doc.is_dirty());
}

/// Removing a spring renumbers the later ones: their unknown flags follow them, the removed
/// spring's go.
#[test]
fn unknown_flags_follow_a_removed_springs_renumbering() {
    let mut wb = case4();
    // Case 4's unknowns are k1, ax1, bx1, by1, bx2, by2 (spring 1 and spring 2's B).
    let before: Vec<Param> = wb.doc.unknowns().to_vec();
    assert!(before.contains(&Param::Bx(2)) && before.contains(&Param::K(1)));
    wb.apply(poise_app::workbench::Action::RemoveSpring(1));
    let after = wb.doc.unknowns().to_vec();
    // Spring 2 is now spring 1: its unknowns bx2, by2 became bx1, by1; spring 1's k1, ax1 went.
    assert!(after.contains(&Param::Bx(1)) && after.contains(&Param::By(1)), "{after:?}");
    assert!(!after.contains(&Param::K(1)) && !after.contains(&Param::Ax(1)), "{after:?}");
    assert_eq!(after.len(), 2, "{after:?}");
}

/// A solve's diagnosis and message are history once the design changes (an undo, a Grow, an
/// applied adjustment): they go.
#[test]
fn a_solves_diagnosis_goes_when_the_design_changes() {
    let mut wb = case4();
    wb.doc.set_param(Param::M(3), 2.5);
    wb.solve_now();
    assert!(
        !wb.solver.diagnosis.is_empty() && wb.solver.diagnosis[0].starts_with("solved: 6 unknowns from"),
        "{:?}",
        wb.solver.diagnosis
    );
    assert!(wb.message.text.starts_with("Solved and verified"), "{}", wb.message.text);
    wb.run(poise_app::commands::Command::Undo);
    wb.refresh();
    assert!(wb.solver.diagnosis.is_empty(), "{:?}", wb.solver.diagnosis);
    assert!(!wb.message.text.starts_with("Solved"), "{}", wb.message.text);
}

/// Optimise: objectives and constraints the project cannot have are disabled with the reason
/// before any search.
#[test]
fn optimise_disables_what_cannot_apply_with_the_reason() {
    let mut wb = case4();
    wb.run(poise_app::commands::Command::ShowOptimise);
    let mut h = harness(wb, [1280.0, 900.0], PanelKind::All);
    h.run_ok();
    for why in
        ["stretch-margin needs banded springs", "clearance needs subdivided springs and limbs", "needs banded springs"]
    {
        assert!(h.query_all_by_label_contains(why).count() >= 1, "no reason {why:?}");
    }
    // The stretch-margin checkbox is there but cannot be ticked.
    let boxes: Vec<_> = h.query_all_by_label("stretch-margin").collect();
    assert!(!boxes.is_empty());
    use egui_kittest::kittest::NodeT;
    assert!(boxes.iter().all(|b| b.accesskit_node().is_disabled()), "stretch-margin is enabled");
    assert!(
        h.state()
            .tools
            .optimise
            .objectives
            .iter()
            .zip(poise_core::robust::optimise::Objective::ALL)
            .all(|((on, _), o)| !*on
                || o.unavailable(poise_core::robust::optimise::Offers::of(h.state().doc.project())).is_none())
    );
}

/// The status bar says when bands leave their zero-free-length range, not only the canvas.
#[test]
fn the_status_bar_says_when_bands_leave_their_range() {
    // Case 4 with spring 1 made of too few bands of the real VHB record: they stretch beyond
    // their zero-free-length range over the workspace.
    let mut wb = case4_with_vhb_material();
    make_spring1_of_bands(&mut wb, 50);
    wb.refresh();
    let out = wb.live.bands.checks.iter().any(|c| !c.within_zfls_range);
    assert!(out && wb.live.balanced(), "{:?}", wb.live.bands.checks);
    let mut h = harness(wb, WINDOW, PanelKind::All);
    h.run_ok();
    assert!(
        h.query_by_label("BALANCED · BANDS OUT OF RANGE").is_some()
            || h.query_by_label("BALANCED · BANDS EXTRAPOLATED").is_some(),
        "the status bar stays green while bands leave their range"
    );
    assert!(h.query_by_label("BALANCED").is_none());
}

/// While animating, the view holds every pose the sweep reaches: the linkage stays on the canvas.
#[test]
fn animate_keeps_the_arm_on_the_canvas() {
    let mut h = harness(case4(), [1024.0, 700.0], PanelKind::All);
    h.state_mut().run(poise_app::commands::Command::ToggleAnimate);
    let canvas = h.state().view.editor_rect.unwrap();
    for k in 0..6 {
        h.state_mut().view.animation.time_s = 0.7 * k as f64;
        h.run_ok();
        let g = h.state().live.geometry.clone();
        for p in g.joints.iter().chain(std::iter::once(&g.tip)) {
            let s = screen_of(&h, *p);
            assert!(canvas.contains(s), "frame {k}: a joint at {s:?} leaves the canvas {canvas:?}");
        }
    }
}

/// F while animating looks closer, at the pose (the view zooms in from the sweep's), and a
/// second F holds the whole sweep again.
#[test]
fn fit_while_animating_toggles_between_the_pose_and_the_sweep() {
    use poise_app::commands::Command;
    let mut h = harness(case4(), [1024.0, 700.0], PanelKind::All);
    h.run_ok();
    let still = h.state().view.canvas.px_per_m;
    h.state_mut().run(Command::ToggleAnimate);
    h.run_ok();
    let sweep = h.state().view.canvas.px_per_m;
    assert!(sweep < still, "the sweep needs more room than one pose: {sweep} vs {still}");
    h.state_mut().run(Command::FitView);
    h.run_ok();
    let pose = h.state().view.canvas.px_per_m;
    assert!(pose > 1.2 * sweep, "F while animating zooms to the pose: {pose} vs the sweep's {sweep}");
    h.state_mut().run(Command::FitView);
    h.run_ok();
    assert!((h.state().view.canvas.px_per_m - sweep).abs() < 1e-6 * sweep, "a second F fits the sweep");
    h.state_mut().run(Command::ToggleAnimate);
    h.run_ok();
    assert!(!h.state().view.canvas.fit_pose, "Animate off: the next Animate starts with the sweep");
}

/// A new limb segment goes on the link selected in the editor (as long as the link), and the
/// button says which.
#[test]
fn a_new_limb_goes_on_the_selected_link() {
    let mut wb = Workbench::with_default_project(prefs());
    wb.view.selection = Selection::Link(3);
    wb.tab = poise_app::workbench::Tab::Subdivision;
    let before = wb.doc.limbs().len();
    let mut h = harness(wb, [1400.0, 900.0], PanelKind::All);
    h.get_by_label("Limb (capsules)").click();
    h.run_ok();
    h.get_by_label("Add limb segment on link 3").click();
    h.run_ok();
    let limbs = h.state().doc.limbs().to_vec();
    assert_eq!(limbs.len(), before + 1);
    let new = limbs.last().unwrap();
    assert_eq!(new.link, 3);
    assert!((new.to_m[0] - h.state().doc.design().get(Param::L(3))).abs() < 1e-12, "{new:?}");
}

/// The Bands tab offers the band count a spring's stiffness needs, and uses it on a click.
#[test]
fn the_bands_tab_offers_the_band_count_a_spring_needs() {
    let mut wb = case4_with_vhb_material();
    wb.tab = poise_app::workbench::Tab::Bands;
    let k1 = wb.doc.design().get(Param::K(1));
    let c = wb.doc.materials()[0].bands_for(k1).expect("a fitted material");
    assert!((c.exact - k1 / c.band_k_n_per_m).abs() < 1e-12 && c.bands == c.exact.round() as u32);
    let mut h = harness(wb, [1400.0, 900.0], PanelKind::All);
    h.run_ok();
    h.get_by_label_contains(&format!("k1 = {} needs", poise_core::units::Unit::Stiffness.show(k1)));
    h.get_by_label(&format!("use {}", c.bands)).scroll_to_me();
    h.run_ok();
    h.get_by_label(&format!("use {}", c.bands)).click();
    h.run_ok();
    assert_eq!(h.state().tools.bands.assign.2, c.bands);
}

/// A typed value applies on Enter, not at each keystroke: typing 150 into a joint's "to" never
/// passes through 1 and 15 (which would clamp "from").
#[test]
fn a_typed_workspace_range_applies_on_enter() {
    let mut wb = Workbench::with_default_project(prefs());
    wb.tab = poise_app::workbench::Tab::Subdivision;
    let before = wb.doc.workspace().range(0);
    let mut h = harness(wb, [1400.0, 900.0], PanelKind::All);
    h.get_by_label("Workspace").click();
    h.run_ok();
    let steps = h.state().doc.undo_stack().len();
    // The second field labelled J1 is its "to".
    let to = h.get_all_by_label("J1").nth(1).expect("J1's to");
    to.click();
    h.run_ok();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.run_ok();
    for c in ["1", "5", "0"] {
        h.get_all_by_label("J1").nth(1).unwrap().type_text(c);
        h.run_ok();
        assert_eq!(h.state().doc.workspace().range(0), before, "applied at a keystroke");
    }
    h.key_press(Key::Enter);
    h.run_ok();
    let after = h.state().doc.workspace().range(0);
    assert!((after[1].to_degrees() - 150.0).abs() < 1e-9, "{:?}", after.map(f64::to_degrees));
    assert!((after[0] - before[0]).abs() < 1e-12, "from changed: {:?}", after.map(f64::to_degrees));
    assert_eq!(h.state().doc.undo_stack().len(), steps + 1);
}

/// Issue 24: once run, the tolerance analysis follows an edit: with `LIVE_SAMPLES` while the drag
/// is on, with all the form's samples once it ends; the result is never for an earlier design.
#[test]
fn the_tolerance_analysis_follows_a_drag_live() {
    use poise_app::tools::tolerance::{LIVE_SAMPLES, TolRow, ToleranceAction};
    let mut wb = solved_example("paper1-ex2-case1");
    let ax1 = wb.doc.design().linkage().parse_param("ax1").unwrap();
    wb.tools.tolerance.rows = vec![TolRow::typical(Param::K(1), true), TolRow::typical(ax1, false)];
    wb.tools.tolerance.samples = 300;
    // Nothing runs before the user asks.
    wb.doc.preview(ax1, wb.doc.design().get(ax1) + 0.001);
    wb.doc.commit_preview();
    wb.refresh();
    assert!(!wb.busy() && wb.tools.tolerance.run.result().is_none());
    wb.apply(ToleranceAction::Run);
    wb.wait();
    let first = wb.tools.tolerance.run.ok().unwrap().clone();
    assert_eq!(first.samples, 300);
    // A drag of ax1 by 10 mm: the reduced count, for the design being dragged.
    let v = wb.doc.design().get(ax1);
    wb.doc.preview(ax1, v + 0.01);
    wb.refresh();
    wb.wait();
    let live = wb.tools.tolerance.run.ok().unwrap().clone();
    assert_eq!(live.samples, LIVE_SAMPLES);
    assert!(!wb.tools.tolerance.run.is_stale(wb.doc.revision()));
    assert!(
        live.joint_torque_nm[0].p50 != first.joint_torque_nm[0].p50,
        "the spread moved with the attachment: {} vs {}",
        live.joint_torque_nm[0].p50,
        first.joint_torque_nm[0].p50
    );
    // The drag ends: the whole count, for the design as it now is.
    wb.doc.commit_preview();
    wb.refresh();
    wb.wait();
    let full = wb.tools.tolerance.run.ok().unwrap();
    assert_eq!(full.samples, 300);
    assert!(!wb.tools.tolerance.run.is_stale(wb.doc.revision()));
    assert!(!wb.busy());
}

/// The Robustness tab says what it analyses (the balanced design, its unknowns re-solved), which
/// dragged values are unknowns (solved away), where a fan is held off the reference pose; its
/// sample count stays within what the workspace allows; a tolerance moved to a quantity of another
/// kind starts at that kind's usual value.
#[test]
fn the_tolerance_panel_says_what_it_analyses() {
    use poise_app::tools::tolerance::{TolRow, ToleranceAction};
    let mut wb = solved_example("paper1-ex2-case1");
    wb.tab = poise_app::workbench::Tab::Robustness;
    let ax1 = wb.doc.design().linkage().parse_param("ax1").unwrap();
    wb.tools.tolerance.rows = vec![TolRow::typical(Param::K(1), true), TolRow::typical(ax1, false)];
    wb.tools.tolerance.samples = 200;
    wb.apply(ToleranceAction::Run);
    wb.wait();
    let mut h = harness(wb, [1920.0, 1080.0], PanelKind::All);
    h.run_ok();
    h.get_by_label_contains("solved for the values as edited");
    h.get_by_label_contains("k1, ax1 are unknowns: the analysis re-solves them for balance");
    h.get_by_label_contains("this fan holds J2 at -15.0°");
    // 48 000 over the 625 poses (30 million sample-poses).
    h.state_mut().tools.tolerance.samples = 50_000;
    h.run_ok();
    assert_eq!(h.state().tools.tolerance.samples, 48_000);
    let row = TolRow { param: ax1, value: 0.002, relative: false };
    assert_eq!(row.with_param(Param::M(3)), TolRow::typical(Param::M(3), false));
    assert_eq!(row.with_param(Param::Bx(1)).value, 0.002);
    let rel = TolRow { param: Param::K(1), value: 0.07, relative: true };
    assert_eq!(rel.with_param(Param::M(3)).value, 0.07);
}

/// Live, a form edit is followed too; an edit that unbalances a design without unknowns is
/// followed as well (issue 37 §4): the design as it stands is analysed, the report says it is
/// not balanced, the panel says so, and its spread grows with the imbalance; undoing it brings
/// back the balanced answer.
#[test]
fn live_tolerance_follows_the_form_and_a_design_as_built() {
    use poise_app::commands::Command;
    use poise_app::tools::tolerance::{TolRow, ToleranceAction};
    let mut wb = arm_workbench();
    assert!(wb.doc.unknowns().is_empty(), "the arm support as stored has no unknowns");
    wb.tools.tolerance.rows = vec![TolRow::typical(Param::K(1), true)];
    wb.tools.tolerance.samples = 200;
    wb.apply(ToleranceAction::Run);
    wb.wait();
    let balanced = wb.tools.tolerance.run.ok().unwrap().clone();
    assert_eq!(balanced.samples, 200);
    assert!(balanced.nominal_not_balanced.is_none());
    // The form: another sample count is followed (no drag: the whole count).
    wb.tools.tolerance.samples = 250;
    wb.refresh();
    wb.wait();
    assert_eq!(wb.tools.tolerance.run.ok().unwrap().samples, 250);
    assert!(!wb.tools.tolerance.form_changed());
    // k1 off its balanced value: the edited design does not balance, and is analysed as it is.
    wb.doc.preview(Param::K(1), 345.0);
    wb.refresh();
    wb.wait();
    wb.doc.commit_preview();
    wb.refresh();
    wb.wait();
    assert!(wb.tools.tolerance.live_note.is_none(), "{:?}", wb.tools.tolerance.live_note);
    assert!(!wb.tools.tolerance.run.is_stale(wb.doc.revision()));
    let built = wb.tools.tolerance.run.ok().unwrap().clone();
    assert_eq!(built.samples, 250);
    let w = built.nominal_not_balanced.clone().expect("says the nominal is off balance");
    assert!(w.starts_with("not balanced (largest residual"), "{w}");
    assert!(built.nominal_point_force_error_n > 0.1, "{}", built.nominal_point_force_error_n);
    assert!(
        built.point_force_error_n.p50 > balanced.point_force_error_n.p50,
        "off balance, the median force error grows: {} vs {}",
        built.point_force_error_n.p50,
        balanced.point_force_error_n.p50
    );
    wb.tab = poise_app::workbench::Tab::Robustness;
    let mut h = harness(wb, [1920.0, 1080.0], PanelKind::All);
    h.run_ok();
    h.get_by_label_contains("the design as it stands is not balanced (largest residual");
    // Undo: balanced again, followed again.
    let mut wb = h.into_state();
    wb.run(Command::Undo);
    wb.wait();
    assert!(wb.tools.tolerance.live_note.is_none());
    assert!(!wb.tools.tolerance.run.is_stale(wb.doc.revision()));
    assert!(wb.tools.tolerance.run.ok().unwrap().nominal_not_balanced.is_none());
}

/// The arm support with both springs realised as steel springs from the workbench: spring 1
/// sized, spring 2 from the sample catalogue.
fn arm_with_steel_springs() -> Workbench {
    use poise_app::tools::steel::{SourceChoice, SteelAction};
    let mut wb = Workbench::with_default_project(prefs());
    wb.apply(SteelAction::RealiseAsSteel(1));
    wb.wait();
    wb.apply(SteelAction::Pick(0));
    wb.tools.steel.settings.source = SourceChoice::Sample;
    wb.apply(SteelAction::RealiseAsSteel(2));
    wb.wait();
    wb.apply(SteelAction::Pick(0));
    wb.refresh();
    wb
}

/// Realise as steel spring from the workbench: the candidates are found in the background, a
/// pick realises the spring (its bands go, one undo step), the live analysis lays it out and
/// checks the balance by the steel law, and undo brings the bands back.
#[test]
fn a_spring_realised_as_a_steel_spring_from_the_workbench() {
    use poise_app::tools::steel::SteelAction;
    let mut wb = Workbench::with_default_project(prefs());
    let bands_before = wb.doc.spring_bands().to_vec();
    wb.apply(SteelAction::RealiseAsSteel(1));
    wb.wait();
    let found = wb.tools.steel.found_now(&wb.doc).expect("a search for spring 1").as_ref().expect("candidates");
    assert!(found.candidates.len() > 3, "{} candidates", found.candidates.len());
    let best = found.candidates[0].clone();
    // Ranked by mass, each zero-free-length over the extensions asked.
    for w in found.candidates.windows(2) {
        assert!(w[0].mass_kg.unwrap() <= w[1].mass_kg.unwrap());
    }
    wb.apply(SteelAction::Pick(0));
    wb.refresh();
    let c = wb.doc.spring_coil(1).expect("spring 1 is a steel spring");
    assert_eq!(c.coil, best.coil);
    assert!(wb.doc.spring_bands().iter().all(|b| b.spring != 1), "its bands went");
    let check = wb.live.steel.checks.iter().find(|s| s.spring == 1).expect("laid out");
    assert!(check.in_range(), "{:?}", check.placed);
    let balance = wb.live.steel.balance.as_ref().unwrap().as_ref().unwrap();
    assert!(balance.balanced, "{balance:?}");
    assert_eq!(wb.live.steel.shapes.len(), 1);
    // The project saves and loads with it.
    let path = temp("steel").join("steel-from-workbench.poise.json");
    wb.doc.save_as(&path).unwrap();
    let back = poise_core::Project::load(&path).unwrap();
    assert_eq!(back.spring_coils.len(), 1);
    let _ = std::fs::remove_file(&path);
    // One undo step brings the bands back; redo the steel spring.
    assert!(wb.doc.undo());
    assert!(wb.doc.spring_coil(1).is_none());
    assert_eq!(wb.doc.spring_bands(), &bands_before[..]);
    assert!(wb.doc.redo());
    assert!(wb.doc.spring_coil(1).is_some());
    // Made ideal: the steel spring goes; a changed k marks it.
    wb.doc.set_param(Param::K(1), 1.2 * wb.doc.design().get(Param::K(1)));
    wb.refresh();
    assert!(wb.live.marks(1, false).iter().any(|m| m.text.contains("not k1")), "{:?}", wb.live.marks(1, false));
    wb.apply(SteelAction::MakeIdeal(1));
    assert!(wb.doc.spring_coil(1).is_none());
}

/// The inspector's "Realise as" for a steel spring, the editor's pulley and wire, and the Steel
/// springs tab, at the smallest supported window and at full HD.
#[test]
fn snapshots_of_steel_springs_at_two_sizes() {
    let mut results = SnapshotResults::new();
    for (size, tag) in [([1024.0, 700.0], "1024x700"), ([1920.0, 1080.0], "1920x1080")] {
        let mut wb = arm_with_steel_springs();
        wb.view.selection = Selection::Spring(2);
        wb.message = Default::default();
        let mut h = harness(wb, size, PanelKind::All);
        h.run_ok();
        h.get_by_label("steel spring").scroll_to_me();
        h.run_ok();
        snapshot(&mut h, &format!("window_steel_springs_{tag}"));
        results.extend_harness(&mut h);
        let mut wb = arm_with_steel_springs();
        wb.apply(poise_app::tools::steel::SteelAction::Show(1));
        wb.apply(poise_app::tools::steel::SteelAction::Search);
        wb.wait();
        wb.tab = poise_app::workbench::Tab::Steel;
        wb.message = Default::default();
        let mut h = harness(wb, size, PanelKind::All);
        h.run_ok();
        snapshot(&mut h, &format!("tab_steel_{tag}"));
        results.extend_harness(&mut h);
    }
    results.unwrap();
}

/// The Robustness tab's tolerance analysis takes the steel springs by their own law, with
/// tolerances on their initial tension.
#[test]
fn tolerance_of_steel_springs_from_the_workbench() {
    use poise_app::tools::tolerance::{SteelRow, ToleranceAction};
    use poise_core::robust::tolerance::SteelQuantity;
    let mut wb = arm_with_steel_springs();
    wb.tools.tolerance.steel_rows = vec![SteelRow::typical(1, SteelQuantity::InitialTension)];
    wb.tools.tolerance.samples = 200;
    wb.apply(ToleranceAction::Run);
    wb.wait();
    let r = wb.tools.tolerance.run.ok().expect("a tolerance report");
    assert_eq!(r.sensitivity[0].param, "fi1");
    assert!(r.point_force_error_n.max > 0.1, "{:?}", r.point_force_error_n);
    // A row for a spring that is no longer steel is said, not dropped.
    wb.apply(poise_app::tools::steel::SteelAction::MakeIdeal(1));
    wb.apply(ToleranceAction::Run);
    assert!(wb.message.text.contains("fi1: spring 1 is not a steel spring"), "{}", wb.message.text);
}

/// The Arm form's Patient section: the person's table values, arm and adjustment shown; "Fit the
/// arm to this patient" sets the arm from them in one undo step and stores the person; at the
/// smallest supported window and at full HD.
#[test]
fn the_patient_section_fits_the_arm() {
    let mut results = SnapshotResults::new();
    for (size, tag) in [([1024.0, 700.0], "1024x700"), ([1920.0, 1080.0], "1920x1080")] {
        let mut wb = Workbench::with_default_project(prefs());
        wb.arm_view.patient.open = true;
        wb.arm_view.patient.form.body_mass_kg = 35.0;
        wb.arm_view.patient.form.lengths_mm = [Some(250.0), Some(210.0), None];
        wb.arm_view.patient.form.mass_factor = 0.9;
        let mut h = harness(wb, size, PanelKind::All);
        h.run_ok();
        h.get_by_label("Fit the arm to this patient").scroll_to_me();
        h.run_ok();
        snapshot(&mut h, &format!("section_patient_{tag}"));
        results.extend_harness(&mut h);
        if tag == "1024x700" {
            let report = match &h.state().arm_view.patient.preview {
                Some((_, _, Ok(r))) => r.clone(),
                other => panic!("no fit: {other:?}"),
            };
            h.get_by_label("Fit the arm to this patient").click();
            h.run_ok();
            let wb = h.state();
            assert!(!wb.message.is_error, "{}", wb.message.text);
            let spec = wb.doc.arm().unwrap();
            let arm = spec.design().unwrap();
            assert!((arm.get(poise_core::arm::design::ArmParam::M1) - report.arm.m1).abs() < 1e-12);
            assert!((arm.get(poise_core::arm::design::ArmParam::D) - report.adjustment["d"]).abs() < 1e-12);
            assert!((arm.get(poise_core::arm::design::ArmParam::B) - report.adjustment["b"]).abs() < 1e-12);
            assert_eq!(spec.patient.as_ref().unwrap().patient.body_mass_kg, 35.0);
            assert!(wb.live.summary.as_ref().unwrap().balanced);
            assert!(h.state_mut().doc.undo());
            assert!(h.state().doc.arm().unwrap().patient.is_none());
        }
    }
}

/// The Cohort window: the sample patient table checked against the frame on a worker, its share
/// the core's, the coverage plots and the patients not covered; at both sizes.
#[test]
fn the_cohort_window_at_two_sizes() {
    use poise_app::tools::cohort::CohortAction;
    // Relative to the package (the tests' working directory), so the snapshot shows the same path
    // in every checkout.
    let csv = "../assets/patients/sample-cohort.csv".to_string();
    assert!(std::path::Path::new(&csv).exists(), "run from app/");
    let mut results = SnapshotResults::new();
    for (size, tag) in [([1024.0, 700.0], "1024x700"), ([1920.0, 1080.0], "1920x1080")] {
        let mut wb = Workbench::with_default_project(prefs());
        wb.run(poise_app::commands::Command::ShowCohort);
        wb.tools.cohort.travel_mm = [(true, [10.0, 50.0]), (true, [0.0, 100.0])];
        wb.apply(CohortAction::File(csv.clone()));
        wb.wait();
        let r = wb.tools.cohort.run.ok().cloned().expect("checked");
        let cohort = poise_core::arm::cohort::Cohort::from_file(std::path::Path::new(&csv)).unwrap();
        assert_eq!(r.patients, cohort.patients.len());
        assert!(r.covered > 0 && r.covered < r.patients, "{} of {}", r.covered, r.patients);
        assert_eq!(r.travel["d"], [0.01, 0.05]);
        let mut h = harness(wb, size, PanelKind::All);
        h.run_ok();
        h.get_by_label(&format!(
            "{} of {} patients covered ({})",
            r.covered,
            r.patients,
            poise_core::units::Unit::Percent.show(r.share_covered)
        ));
        snapshot(&mut h, &format!("window_cohort_{tag}"));
        results.extend_harness(&mut h);
    }
}

/// Issue 37 §4: the status bar states every failing check, not the first one: the badge is the
/// worst, the line lists each (elided at the room it has, the whole text on hover), and the
/// message keeps room of its own at the smallest window.
#[test]
fn the_status_bar_states_every_failing_check() {
    use poise_app::panels::status::{Level, StatusView};
    let mut wb = arm_with_steel_springs();
    let v = StatusView::of(&wb).unwrap();
    // Each check computed independently of the status bar.
    let steel_off = wb.live.steel.balance.as_ref().is_some_and(|r| !r.as_ref().is_ok_and(|b| b.balanced));
    let steel_out = wb.live.steel.checks.iter().any(|c| !c.in_range())
        || wb.tools.subdivision.live.scenes.iter().any(|s| s.steel && s.leaves.iter().any(|l| l.out_of_range));
    assert_eq!(v.checks.iter().any(|c| c.starts_with("not balanced with its steel springs")), steel_off, "{v:?}");
    assert_eq!(v.checks.iter().any(|c| c.starts_with("steel springs out of")), steel_out, "{v:?}");
    // k1 off balance: the imbalance and every steel verdict, the badge the worst.
    wb.doc.set_param(Param::K(1), 1.3 * wb.doc.design().get(Param::K(1)));
    wb.refresh();
    wb.wait();
    let v = StatusView::of(&wb).unwrap();
    assert_eq!((v.badge, v.level), ("UNBALANCED", Level::Bad));
    assert!(v.checks.len() >= 2, "{v:?}");
    assert!(v.checks[0].starts_with("not balanced"), "{v:?}");
    // The steel check is of the coils' own rates, which k1 does not change: still stated
    // beside the imbalance (before, one verdict hid the other).
    assert!(steel_off, "the sample catalogue's stock spring 2 is off its ideal law");
    assert!(v.checks.iter().any(|c| c.starts_with("not balanced with its steel springs")), "{v:?}");
    // At 1024×700 with a long message: the checks and the message each stay inside the window.
    wb.message =
        poise_app::message::Message::info("x".repeat(40) + " a long message that needs eliding " + &"y".repeat(120));
    let mut h = harness(wb, [1024.0, 700.0], PanelKind::All);
    h.run_ok();
    let checks = h.get_by_label_contains("not balanced with its steel springs").rect();
    let message = h.get_by_label_contains("a long message that needs eliding").rect();
    assert!(checks.right() <= 1024.5 && message.right() <= 1024.5, "{checks:?} {message:?}");
    assert!(checks.right() <= message.left() + 0.5, "the checks run into the message: {checks:?} {message:?}");
    assert!(message.width() > 100.0, "the message keeps room: {message:?}");
}

/// Every text the workbench shows, tab by tab, on the arm support with the session's analyses
/// run (tolerance, payload, rig readings identified, steel springs, the cohort window).
fn every_shown_text() -> Vec<(String, String)> {
    use poise_app::tools::tolerance::TolRow;
    use poise_app::workbench::Tab;
    let mut out = Vec::new();
    for (tab, steel) in [
        (Tab::Linkage, false),
        (Tab::Linkage, true),
        (Tab::Bands, false),
        (Tab::Measurements, false),
        (Tab::Subdivision, false),
        (Tab::Subdivision, true),
        (Tab::Robustness, false),
        (Tab::Steel, true),
    ] {
        let mut wb = if steel { arm_with_steel_springs() } else { with_sample_readings(arm_workbench()) };
        if !steel {
            wb.apply(poise_app::tools::measurements::MeasureAction::IdentifyRun);
        }
        wb.tools.tolerance.rows = vec![
            TolRow { param: Param::Ax(1), value: 0.001, relative: false },
            TolRow { param: Param::K(1), value: 0.05, relative: true },
        ];
        wb.tools.tolerance.samples = 200;
        wb.apply(poise_app::tools::tolerance::ToleranceAction::Run);
        wb.apply(poise_app::tools::payload::PayloadAction::Run);
        if tab == Tab::Linkage && !steel {
            wb.run(poise_app::commands::Command::ShowCohort);
            wb.apply(poise_app::tools::cohort::CohortAction::File("../assets/patients/sample-cohort.csv".into()));
        }
        if tab == Tab::Steel {
            wb.apply(poise_app::tools::steel::SteelAction::Show(1));
            wb.apply(poise_app::tools::steel::SteelAction::Search);
        }
        wb.wait();
        wb.tab = tab;
        let mut h = harness(wb, [1920.0, 1080.0], PanelKind::All);
        h.run_ok();
        for n in h.query_all_by(|_| true) {
            let node = egui_kittest::kittest::NodeT::accesskit_node(&n);
            for t in [node.label(), node.value()].into_iter().flatten() {
                if !t.trim().is_empty() {
                    out.push((format!("{tab:?}{}", if steel { " (steel)" } else { "" }), t));
                }
            }
        }
    }
    out
}

/// Issue 37 §4: no number in the window is in e-notation (`2.590e1 J`, `5.41985e0`).
#[test]
fn no_shown_number_is_in_e_notation() {
    let e = |t: &str| {
        let b = t.as_bytes();
        (1..b.len().saturating_sub(1)).any(|i| {
            b[i] == b'e'
                && b[i - 1].is_ascii_digit()
                && (b[i + 1].is_ascii_digit() || (b[i + 1] == b'-' && b.get(i + 2).is_some_and(u8::is_ascii_digit)))
        })
    };
    // `< 1e-12` is the one bound below which a residual is round-off, said as such.
    let bad: Vec<_> = every_shown_text().into_iter().filter(|(_, t)| e(&t.replace("< 1e-12", "< tiny"))).collect();
    assert!(
        bad.is_empty(),
        "{} texts in e-notation:\n{}",
        bad.len(),
        bad.iter().map(|(w, t)| format!("{w}: {t}")).collect::<Vec<_>>().join("\n")
    );
}

/// Issue 37 §4: no number in the design report is in e-notation either (its text, the plots'
/// labels); `< 1e-12` is the one bound said as such.
#[test]
fn no_number_in_the_report_is_in_e_notation() {
    let dir = temp("report-numbers");
    let html = dir.join("r.html");
    let mut wb = with_sample_readings(arm_workbench());
    wb.apply(poise_app::tools::measurements::MeasureAction::IdentifyRun);
    wb.tools.tolerance.rows =
        vec![poise_app::tools::tolerance::TolRow { param: Param::K(1), value: 0.05, relative: true }];
    wb.tools.tolerance.samples = 200;
    wb.apply(poise_app::tools::tolerance::ToleranceAction::Run);
    wb.apply(poise_app::tools::payload::PayloadAction::Run);
    wb.wait();
    let description = wb.doc.project().description.clone();
    wb.file_chosen(poise_app::tools::export::REPORT, html.clone());
    wb.wait();
    assert!(!wb.message.is_error, "{}", wb.message.text);
    let text = std::fs::read_to_string(&html).unwrap();
    let body = &text[text.find("</style>").unwrap()..];
    let mut bad = Vec::new();
    let (mut in_tag, mut word) = (false, String::new());
    for c in body.chars() {
        match c {
            '<' => in_tag = true,
            '>' => in_tag = false,
            _ if in_tag => {}
            c if c.is_whitespace() => {
                let b = word.as_bytes();
                if (1..b.len().saturating_sub(1)).any(|i| {
                    b[i] == b'e' && b[i - 1].is_ascii_digit() && (b[i + 1].is_ascii_digit() || b[i + 1] == b'-')
                }) && word != "1e-12"
                {
                    bad.push(word.clone());
                }
                word.clear();
            }
            c => word.push(c),
        }
    }
    assert!(bad.is_empty(), "e-notation in the report: {bad:?}");
    // Each text between tags (a sentence, a cell) by the window's rule for precision and units.
    let mut chunks = Vec::new();
    let (mut in_tag, mut chunk) = (false, String::new());
    for c in body.chars() {
        match c {
            '<' => {
                in_tag = true;
                chunks.push(std::mem::take(&mut chunk));
            }
            '>' => in_tag = false,
            _ if in_tag => {}
            c => chunk.push(c),
        }
    }
    // The project's own description is the author's text, as written.
    let faults: Vec<String> = chunks
        .iter()
        .map(|c| c.replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&"))
        .filter(|c| !c.trim().is_empty() && c.trim() != description.trim())
        .flat_map(|c| number_faults("report", c.trim()))
        .collect();
    assert!(faults.is_empty(), "{} numbers in the report:\n{}", faults.len(), faults.join("\n"));
    std::fs::remove_dir_all(&dir).ok();
}

/// A number in shown text, with the unit written after it (or after the last number of its
/// range, `12.80 to 48.50 mm`, `230.80–355.80 mm`), and what precedes it.
struct Shown {
    number: String,
    unit: String,
    before: String,
    after: String,
}

fn numbers_in(t: &str) -> Vec<Shown> {
    let cs: Vec<char> = t.chars().collect();
    let word_end = |mut j: usize| {
        while j < cs.len() && !cs[j].is_whitespace() && !",;()[]:".contains(cs[j]) {
            j += 1;
        }
        j
    };
    let mut found: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < cs.len() {
        let starts = cs[i].is_ascii_digit()
            && (i == 0 || !(cs[i - 1].is_alphanumeric() || cs[i - 1] == '.' || cs[i - 1] == '_'));
        if !starts {
            i += 1;
            continue;
        }
        let s = i;
        while i < cs.len()
            && (cs[i].is_ascii_digit() || (cs[i] == '.' && cs.get(i + 1).is_some_and(char::is_ascii_digit)))
        {
            i += 1;
        }
        found.push((s, i));
    }
    let mut out = Vec::new();
    for (n, &(s, e)) in found.iter().enumerate() {
        // The unit: after this number, or after the next where this one opens a range.
        let mut k = n;
        let unit = loop {
            let end = found[k].1;
            let rest: String = cs[end..].iter().collect();
            let next_starts = found.get(k + 1).map(|x| x.0);
            let joined =
                ["–", " to ", " – ", "-", ", "].iter().find(|j| rest.starts_with(**j)).map(|j| end + j.chars().count());
            let sign = |p: usize| if cs.get(p).is_some_and(|c| *c == '-' || *c == '+') { p + 1 } else { p };
            match (joined, next_starts) {
                (Some(p), Some(q)) if sign(p) == q => k += 1,
                _ => {
                    let mut j = end;
                    if cs.get(j) == Some(&' ') {
                        j += 1;
                    }
                    break cs[j..word_end(j)].iter().collect::<String>();
                }
            }
        };
        out.push(Shown {
            number: cs[s..e].iter().collect(),
            // `deg` where a drawing's text keeps to ASCII-like words.
            unit: match unit.trim_end_matches(['.', '·']) {
                "deg" => "°".to_string(),
                u => u.to_string(),
            },
            before: cs[..s].iter().collect(),
            after: cs[e..].iter().collect(),
        });
    }
    out
}

/// Issue 37 §4: every number a panel shows with a unit has that unit's one precision (the
/// `units` formatter's: mm to 0.01, kg to 0.001, ° to 0.1, % to 0.01, …), or is a residual at
/// three significant figures; and no number with decimals stands bare in a sentence where a
/// unit belongs (a table's cells take the unit from their header).
#[test]
fn every_shown_number_has_its_units_one_precision_and_a_unit() {
    // The rule fails on what the issue found: a number at another precision than its unit's,
    // a number in e-notation's place with no unit.
    for (t, why) in [
        ("max residual 0.3565 N·m", "4 significant figures"),
        ("spread 0.6100 % of the total", "four decimals"),
        ("length 209.437 mm, the other 199.92 mm", "three decimals"),
        ("pulley error ≤ 0.0000 N·m", "zero at four decimals"),
        ("the design: alpha1 5.41985, beta 2.0", "no unit"),
        ("set φ1 = 45°, φ2 = 0.0°", "whole degrees"),
    ] {
        assert!(!number_faults("probe", t).is_empty(), "{why} passed: {t}");
    }
    for t in ["energy spread 0.00389 J of 25.614 J", "b needed 26.84 mm to 153.78 mm", "φ3 ≤ 70°: RMS 0.48 N"] {
        assert!(number_faults("probe", t).is_empty(), "{t}: {:?}", number_faults("probe", t));
    }
    let mut bad: Vec<String> = every_shown_text().into_iter().flat_map(|(w, t)| number_faults(&w, &t)).collect();
    bad.sort();
    bad.dedup();
    assert!(bad.is_empty(), "{} numbers:\n{}", bad.len(), bad.join("\n"));
}

/// What is wrong with the numbers of one shown text `t` (from `w`): see the test above.
fn number_faults(w: &str, t: &str) -> Vec<String> {
    use poise_core::units::Unit;
    let units = [
        Unit::Length,
        Unit::Area,
        Unit::Mass,
        Unit::Stiffness,
        Unit::Acceleration,
        Unit::Force,
        Unit::Torque,
        Unit::Energy,
        Unit::Angle,
        Unit::Time,
        Unit::Percent,
    ];
    let significant = |n: &str| n.trim_start_matches(['0', '.']).chars().filter(char::is_ascii_digit).count();
    let decimals = |n: &str| n.split_once('.').map_or(0, |(_, d)| d.len());
    // Words after which a number has no unit: ratios, stretches, indices, counts, ids.
    let unitless = [
        "λ",
        "×",
        "condition",
        "utilisation",
        "factor",
        "μ =",
        "A =",
        "n_c =",
        "index",
        "rank",
        "spring",
        "set",
        "k1/(k1 + k2)",
        "stretch",
        "at least",
        "cycle",
        "AIC",
        "against",
        "F",
        "version",
        "Poise",
    ];
    let mut bad = Vec::new();
    {
        let t = t.replace("< 1e-12", "< tiny");
        for x in numbers_in(&t) {
            let allowed: Vec<usize> = units.iter().filter(|u| u.symbol() == x.unit).map(|u| u.decimals()).collect();
            // A whole number that names a region or a level, not a measured value: `φ3 ≤ 70°`,
            // `95 %: 39.93 mm to 40.22 mm`.
            let names = !x.number.contains('.')
                && (x.before.ends_with("≤ ")
                    || x.before.ends_with("≥ ")
                    || (x.unit == "%" && ["50", "90", "95", "99"].contains(&x.number.as_str())));
            // A prefixed unit (`35.3 nN·m`) is a small residual's, at three significant figures.
            let prefixed = units.iter().any(|u| {
                !u.symbol().is_empty()
                    && x.unit.len() > u.symbol().len()
                    && x.unit.ends_with(u.symbol())
                    && ["G", "M", "k", "m", "µ", "n", "p", "f"].contains(&&x.unit[..x.unit.len() - u.symbol().len()])
            });
            if prefixed {
                if significant(&x.number) > 3 {
                    bad.push(format!("{w}: {} {} has more than 3 significant figures: {t}", x.number, x.unit));
                }
                continue;
            }
            if !allowed.is_empty() && !names {
                let d = decimals(&x.number);
                if !allowed.contains(&d) && significant(&x.number) != 3 && x.number != "0" {
                    bad.push(format!(
                        "{w}: {} {} has {d} decimals ({allowed:?} for {}): {t}",
                        x.number, x.unit, x.unit
                    ));
                }
                continue;
            }
            // A bare number with decimals, in a sentence (a text with words), is a defect unless
            // a word says why it has no unit, or a header in the text gives it, `(N): 0.50 0.45`.
            let sentence =
                t.split_whitespace().filter(|s| s.chars().filter(|c| c.is_alphabetic()).count() > 2).count() > 1;
            let headed = x.before.contains("):") || x.before.contains(") ");
            // Its unit on the next line (a wrapped label is a node per line), or after the
            // point it belongs to, `(254.00, 0.00) mm`.
            let elsewhere = x.after.trim().is_empty()
                || x.after.split_once(')').is_some_and(|(inside, out)| {
                    inside.chars().all(|c| c.is_ascii_digit() || ", .-".contains(c))
                        && units.iter().any(|u| out.trim_start().starts_with(u.symbol()) && !u.symbol().is_empty())
                });
            let said = unitless
                .iter()
                .any(|u| x.before.trim_end().trim_end_matches(['=', ' ']).ends_with(u.trim_end_matches([' ', '='])))
                || x.after.trim_start().starts_with("coils")
                || x.after.trim_start().starts_with("spring")
                || x.after.starts_with('×');
            if decimals(&x.number) > 0 && sentence && !headed && !said && !elsewhere {
                bad.push(format!("{w}: bare {}: {t}", x.number));
            }
        }
    }
    bad
}
