//! One design everywhere (issue 21): every command that analyses a design's behaviour starts
//! from the balanced design `solve` finds, and says so under the same keys (`parameters`,
//! `verification`); `tolerance` on a stored example equals `tolerance` with the solved values.

#![allow(clippy::unwrap_used, clippy::panic)]

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn poise(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_poise")).args(args).output().expect("run poise")
}

fn json_ok(args: &[&str]) -> Value {
    let out = poise(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{args:?}: not JSON ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

fn asset(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets").join(name).to_str().unwrap().to_string()
}

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("poise-one-design-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(tag)
}

const PROJECTS: [&str; 5] =
    ["arm-support", "paper1-ex2-case1", "paper1-ex2-case2", "paper1-ex2-case3", "paper1-ex2-case4"];

/// Same parameter values (to 1e-9 relative) and the same verdict as `solve`.
fn assert_same_design(what: &str, v: &Value, solve: &Value) {
    let (a, b) = (v["parameters"].as_object().unwrap(), solve["parameters"].as_object().unwrap());
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "{what}: parameter names");
    for (k, x) in a {
        let (x, y) = (x.as_f64().unwrap(), b[k].as_f64().unwrap());
        assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()), "{what}: {k} = {x}, solve says {y}");
    }
    let ver = &v["verification"];
    for key in [
        "verdict",
        "balanced",
        "realisable",
        "max_residual",
        "energy_spread",
        "energy_scale",
        "max_joint_torque",
        "poses",
    ] {
        assert!(!ver[key].is_null(), "{what}: verification.{key} missing: {ver}");
    }
    assert_eq!(ver["verdict"], solve["verification"]["verdict"], "{what}");
    assert_eq!(ver["verdict"], "balanced", "{what}");
}

/// What `solve` says of a project (the arm support names no unknowns: its design is verified
/// as stored, status `verified`).
fn solved(project: &str) -> Value {
    let file = asset(&format!("{project}.poise.json"));
    let v = json_ok(&["solve", &file, "--json"]);
    let status = if project == "arm-support" { "verified" } else { "solved" };
    assert_eq!(v["status"], status, "{project}");
    v
}

#[test]
fn every_command_analyses_the_design_solve_finds() {
    for project in PROJECTS {
        let file = asset(&format!("{project}.poise.json"));
        let solve = solved(project);
        let svg = temp(&format!("{project}.svg"));
        let html = temp(&format!("{project}.html"));
        let mut runs: Vec<(String, Vec<String>)> = vec![
            (
                "tolerance".into(),
                vec![
                    "tolerance".into(),
                    file.clone(),
                    "--tol".into(),
                    "ax1=0.0005,k1=5%".into(),
                    "--samples".into(),
                    "50".into(),
                    "--json".into(),
                ],
            ),
            (
                "export".into(),
                vec!["export".into(), file.clone(), "--svg".into(), svg.to_str().unwrap().into(), "--json".into()],
            ),
            ("bom".into(), vec!["bom".into(), file.clone(), "--json".into()]),
            (
                "report".into(),
                vec!["report".into(), file.clone(), "--out".into(), html.to_str().unwrap().into(), "--json".into()],
            ),
            (
                "locus".into(),
                vec![
                    "locus".into(),
                    file.clone(),
                    "--point".into(),
                    "A1".into(),
                    "--follow".into(),
                    "k1".into(),
                    "--radius".into(),
                    "0.05".into(),
                    "--json".into(),
                ],
            ),
            (
                "subdivide".into(),
                vec![
                    "subdivide".into(),
                    file.clone(),
                    "--spring".into(),
                    "1".into(),
                    "--scheme".into(),
                    "parallel".into(),
                    "--json".into(),
                ],
            ),
        ];
        if project == "arm-support" {
            let rig = asset("rig-sample-raw.csv");
            runs.push(("compare".into(), vec!["compare".into(), rig.clone(), file.clone(), "--json".into()]));
            runs.push((
                "identify".into(),
                vec!["identify".into(), rig, file.clone(), "--fit".into(), "d".into(), "--json".into()],
            ));
            runs.push((
                "payload".into(),
                vec!["payload".into(), file.clone(), "--mass".into(), "0:0.5:0.5".into(), "--json".into()],
            ));
        } else {
            runs.push((
                "payload".into(),
                vec!["payload".into(), file.clone(), "--mass".into(), "0:0.2:0.2".into(), "--json".into()],
            ));
        }
        for (what, args) in &runs {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let v = json_ok(&args);
            assert_same_design(&format!("{project}: {what}"), &v, &solve);
        }
    }
}

/// Optimise reports the full parameter set under `parameters`, what it changed under `changed`,
/// and the answer's verification under `verification`; from a stored example it starts from
/// the balanced design (so the answer, with nothing to gain, is balanced and realisable).
#[test]
fn optimise_reports_every_parameter_and_what_changed() {
    let file = asset("paper1-ex2-case1.poise.json");
    let v = json_ok(&[
        "optimise",
        &file,
        "--vary",
        "ay1",
        "--bounds",
        "ay1=0.08:0.12",
        "--objective",
        "peak-force",
        "--starts",
        "2",
        "--evaluations",
        "30",
        "--json",
    ]);
    let all = v["parameters"].as_object().unwrap();
    let changed = v["changed"].as_object().unwrap();
    assert!(all.len() > changed.len());
    for (k, x) in changed {
        assert_eq!(&all[k], x, "{k}");
    }
    assert!(changed.contains_key("ay1") && changed.contains_key("k1"));
    assert_eq!(v["verification"]["verdict"], "balanced");
    assert!(all["k1"].as_f64().unwrap() > 0.0);
}

/// `tolerance` on the stored example (k1 = 0 as a starting point) equals `tolerance` with the
/// solved values passed by `--set`.
#[test]
fn tolerance_of_the_stored_example_equals_the_solved_one() {
    let file = asset("paper1-ex2-case1.poise.json");
    let base = ["tolerance", &file, "--tol", "k1=10%,ax1=0.0005", "--dist", "uniform", "--samples", "400", "--json"];
    let stored = json_ok(&base);
    let s = solved("paper1-ex2-case1");
    let set: Vec<String> = s["solution"].as_object().unwrap().iter().map(|(k, v)| format!("{k}={v}")).collect();
    let set = set.join(",");
    let mut with_set: Vec<&str> = base.to_vec();
    with_set.extend(["--set", &set]);
    let explicit = json_ok(&with_set);
    for key in ["joint_torque_nm", "point_force_error_n", "sensitivity"] {
        let (a, b) = (&stored[key], &explicit[key]);
        assert!(a.to_string().len() > 2, "{key} is reported");
        let (a, b) = (a.to_string(), b.to_string());
        assert_eq!(a, b, "{key}");
    }
    // The analysis is of a balanced design: small torques, k1 dominating, a force error in N
    // that a hand can feel, not 1e17.
    let j1 = &stored["joint_torque_nm"][0];
    assert!(j1["p95"].as_f64().unwrap() > 0.5 && j1["p95"].as_f64().unwrap() < 2.0, "{j1}");
    assert_eq!(stored["sensitivity"][0]["param"], "k1");
    assert!(stored["sensitivity"][0]["share"].as_f64().unwrap() > 0.95);
    let f = stored["point_force_error_n"]["max"].as_f64().unwrap();
    assert!(f > 0.1 && f < 50.0, "force error {f} N");
    assert!(stored["point_force_excluded_poses"].as_u64().unwrap() > 0);
}

/// A design that balances only with a negative stiffness is not a success: `solve` says
/// "balanced but not realisable" with the spring, exits 1, and the analyses refuse it.
#[test]
fn balanced_but_not_realisable_is_no_success() {
    let args = ["--springs", "1-2", "--set", "L2=0.3,m2=1,sx2=0.15,ay1=-0.1,bx1=0.15"];
    let mut solve = vec!["solve"];
    solve.extend(args);
    solve.extend(["--unknowns", "k1", "--json"]);
    let out = poise(&solve);
    assert_eq!(out.status.code(), Some(1));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["verification"]["verdict"], "balanced_not_realisable");
    assert_eq!(v["verification"]["realisable"], false);
    let words = v["diagnosis"].to_string();
    assert!(words.contains("balanced but not realisable: k1 = -98.1 N/m"), "{words}");
}

/// An under-determined project is refused by every analysis with the solver's diagnosis (which
/// unknowns are free), never with another reason.
#[test]
fn underdetermined_is_refused_with_the_free_unknowns() {
    let mut p = poise_core::examples::example("paper1-ex2-case1").unwrap();
    p.linkage.unknowns.push("ay2".into());
    let file = temp("under.poise.json");
    p.save(&file).unwrap();
    let file = file.to_str().unwrap();
    for args in [
        vec!["tolerance", file, "--tol", "k1=5%"],
        vec!["bom", file],
        vec!["optimise", file, "--vary", "ay1", "--bounds", "ay1=0.08:0.12"],
        vec!["payload", file, "--mass", "0:1:1"],
    ] {
        let out = poise(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("underdetermined") && err.contains("left free"), "{args:?}: {err}");
    }
}

/// `energy` and `equations` check the design as given and say when it is not the solved one.
#[test]
fn energy_and_equations_say_when_the_design_is_not_the_solved_one() {
    let file = asset("paper1-ex2-case1.poise.json");
    for cmd in ["energy", "equations"] {
        let v = json_ok(&[cmd, &file, "--json"]);
        assert_eq!(v["solved_design"], false, "{cmd}");
        let note = v["note"].as_str().unwrap();
        assert!(note.contains("not the solved one") && note.contains("k1"), "{cmd}: {note}");
    }
    let v = json_ok(&["energy", &asset("arm-support.poise.json"), "--json"]);
    assert_eq!(v["solved_design"], true);
    assert!(v["note"].is_null());
}

/// A negative mass in a project file is not realisable either: `solve` says so by name and
/// exits 1; the analyses refuse it.
#[test]
fn a_negative_mass_is_not_realisable() {
    let mut p = poise_core::examples::example("paper1-ex2-case1").unwrap();
    p.linkage.parameters.insert("m2".into(), -2.0);
    let file = temp("negative-mass.poise.json");
    p.save(&file).unwrap();
    let file = file.to_str().unwrap();
    let out = poise(&["solve", file, "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["verification"]["realisable"], false);
    assert!(v["verification"]["not_realisable"].to_string().contains("m2 = -2 kg"), "{v}");
    let out = poise(&["bom", file]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not realisable"));
}

/// The cut list's length range of a spring is its range over the workspace, as the subdivision
/// check's, not one length.
#[test]
fn the_cut_list_length_range_is_the_workspace_range() {
    let v = json_ok(&["bom", "--example", "paper1-ex2-case4", "--json"]);
    let r = v["springs"][0]["length_range_m"].as_array().unwrap();
    let (lo, hi) = (r[0].as_f64().unwrap(), r[1].as_f64().unwrap());
    assert!(hi - lo > 0.1, "{lo}..{hi}");
    let m = v["springs"][0]["mount_length_m"].as_f64().unwrap();
    assert!(lo <= m && m <= hi);
}

/// `export` checks every output before writing any: a directory as `--dxf` leaves no SVG.
#[test]
fn export_writes_nothing_when_an_output_is_refused() {
    let svg = temp("partial.svg");
    let _ = std::fs::remove_file(&svg);
    let dir = std::env::temp_dir();
    let out =
        poise(&["export", "--example", "arm-support", "--svg", svg.to_str().unwrap(), "--dxf", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("directory"));
    assert!(!svg.exists(), "no partial output");
}
