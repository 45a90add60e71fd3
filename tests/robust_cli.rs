//! The contracts of `poise optimise`, `poise tolerance` and `poise payload` (issue 14).

#![allow(clippy::unwrap_used, clippy::panic)]

use crate::support;
use support::shared_data;

use std::path::PathBuf;
use std::process::Command;

fn poise(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_poise")).args(args).output().expect("poise runs")
}

fn json_of(out: &std::process::Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}): {} {}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("poise-robust-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// The arm support with both springs made of VHB 4910 bands (fitted from the real export) and
/// k1, ay2, bx2 as its unknowns, written as a project.
fn banded_arm_project() -> PathBuf {
    use poise_core::bands::material::{FitSettings, Material};
    use poise_core::bands::record::BandGeometry;
    let mut project = poise_core::examples::example("arm-support").unwrap();
    let path = shared_data::shared_data("vhb4910/loading-unloading_rate0.01_stretch3.0.csv");
    let geometry = BandGeometry { length0_m: 0.08, area_m2: 1e-5, strands: 1 };
    let m = Material::from_export("vhb4910", &path, geometry, FitSettings::default()).unwrap();
    let d = project.design().unwrap();
    let ws = project.workspace.clone().unwrap();
    project.spring_bands = (1..=2).map(|j| poise_core::robust::size_bands(&d, &ws, j, &m, 0.05).unwrap()).collect();
    project.materials = vec![m];
    let unknowns: Vec<poise_core::Param> = ["k1", "ay2", "bx2"].iter().map(|n| n.parse().unwrap()).collect();
    project.set_design(&d, &unknowns);
    let out = temp("banded-arm.poise.json");
    project.save(&out).unwrap();
    out
}

#[test]
fn optimise_json_contract_out_file_and_infeasible() {
    let project = banded_arm_project();
    let p = project.to_str().unwrap();
    let out_file = temp("optimised.poise.json");
    let args = [
        "optimise",
        p,
        "--vary",
        "ay1,bx1",
        "--bounds",
        "ay1=0.06:0.14,bx1=0.015:0.045",
        "--objective",
        "stretch-margin",
        "--constraint",
        "k>0",
        "--constraint",
        "clearance=0",
        "--starts",
        "4",
        "--seed",
        "3",
        "--out",
        out_file.to_str().unwrap(),
        "--json",
    ];
    let out = poise(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert!(["optimal", "feasible"].contains(&v["status"].as_str().unwrap()), "{}", v["status"]);
    assert_eq!(v["objective"]["name"], "stretch-margin");
    assert!(v["objective"]["after"].as_f64().unwrap() >= v["objective"]["before"].as_f64().unwrap());
    for c in v["constraints"].as_array().unwrap() {
        for f in ["name", "value", "limit", "met"] {
            assert!(c.get(f).is_some(), "{c}");
        }
        assert_eq!(c["met"], true);
    }
    assert_eq!(v["verification"]["balanced"], true);
    assert_eq!(v["verification"]["verdict"], "balanced");
    for f in ["energy_spread", "max_joint_torque"] {
        assert!(v["verification"][f].is_number(), "{f}");
    }
    for f in ["evaluations", "seconds"] {
        assert!(v[f].is_number(), "{f}");
    }
    // `changed` holds the varied and re-solved values, `parameters` every one.
    for (n, x) in v["changed"].as_object().unwrap() {
        assert_eq!(&v["parameters"][n], x, "{n}");
    }
    assert!(v["parameters"]["L2"].is_number());
    for n in ["ay1", "bx1", "k1", "ay2", "bx2"] {
        assert!(v["parameters"][n].is_number(), "{n}");
    }
    // The written project loads and is balanced, with the answer's values.
    let written = poise_core::Project::load(&out_file).unwrap();
    let d = written.design().unwrap();
    assert!(d.energy_check().balanced);
    assert!((d.get(poise_core::Param::Ay(1)) - v["parameters"]["ay1"].as_f64().unwrap()).abs() < 1e-12);
    assert_eq!(written.spring_bands.len(), 2, "the bands travel with the design");

    // A stretch window no candidate keeps: exit 1, the constraint named, nothing written.
    let none = temp("never.poise.json");
    let out = poise(&[
        "optimise",
        p,
        "--vary",
        "ay1",
        "--bounds",
        "ay1=0.06:0.14",
        "--objective",
        "bands",
        "--constraint",
        "stretch=1.32:2.3",
        "--starts",
        "2",
        "--evaluations",
        "40",
        "--out",
        none.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v = json_of(&out);
    assert_eq!(v["status"], "infeasible");
    assert_eq!(v["infeasible"]["constraint"], "stretch");
    assert!(v["infeasible"]["best_value"].as_f64().unwrap() < 0.0);
    assert!(!none.exists());

    // Refusals, by name.
    for (bad, says) in [
        (vec!["--vary", "ay1"], "give its bounds"),
        (vec!["--vary", "ay1", "--bounds", "ay1=0.2:0.1"], "LO < HI"),
        (vec!["--vary", "k1", "--bounds", "k1=1:2"], "follower"),
        (vec!["--vary", "ay1", "--bounds", "ay1=0.06:0.14", "--objective", "beauty"], "not an objective"),
        (vec!["--vary", "ay1", "--bounds", "ay1=0.06:0.14", "--constraint", "stretch=0.5:2"], "between 1 and 100"),
    ] {
        let out = poise(&[&["optimise", p][..], &bad[..]].concat());
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{bad:?}: {err}");
    }
}

/// Issue 24's trial on the command line: a value set for an unknown is refused (it would be
/// solved away), a trailing comma in `--tol` is named, a fan held off the reference pose and a
/// tolerance that acts on nothing are said.
#[test]
fn tolerance_says_what_it_cannot_take_and_what_it_moved() {
    let text = |o: &std::process::Output| String::from_utf8_lossy(&o.stderr).to_string();
    let out = poise(&["tolerance", "--example", "paper1-ex2-case1", "--tol", "k1=5%", "--set", "k1=300"]);
    assert!(!out.status.success());
    assert!(text(&out).contains("--set k1=300: k1 is one of the unknowns"), "{}", text(&out));
    let out = poise(&["tolerance", "--example", "paper1-ex2-case1", "--tol", "k1=5%,"]);
    assert!(!out.status.success());
    assert!(text(&out).contains("trailing or doubled comma"), "{}", text(&out));
    let out = poise(&["tolerance", "--example", "paper1-ex2-case1", "--tol", "k1=10%,ax1=0.0005", "--samples", "200"]);
    assert!(out.status.success(), "{}", text(&out));
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.contains("J1's fan holds J2 at -15°"), "{said}");
    let out = poise(&[
        "tolerance",
        banded_arm_project().to_str().unwrap(),
        "--tol",
        "ax1=0.001,k2=5%",
        "--samples",
        "100",
        "--json",
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let v = json_of(&out);
    // Spring 2 is made of bands: its k moves no force, and its share says so.
    assert_eq!(v["inert_tolerances"], serde_json::json!(["k2"]));
    let k2 = v["sensitivity"].as_array().unwrap().iter().find(|s| s["param"] == "k2").unwrap().clone();
    assert_eq!(k2["share"], 0.0);
    assert!(v["worst_case"]["parameters"].get("k2").is_none(), "{}", v["worst_case"]);
    assert_eq!(v["worst_case"]["band_scatter_left_out"], true);
    // Any tolerance that moves nothing: the last link's length, the hand given on that link.
    let out = poise(&["tolerance", "--example", "arm-support", "--tol", "L3=0.01,k1=5%", "--samples", "100", "--json"]);
    assert!(out.status.success(), "{}", text(&out));
    let v = json_of(&out);
    assert_eq!(v["inert_tolerances"], serde_json::json!(["L3"]));
    assert_eq!(v["worst_case"]["corners"], 2);
    assert_eq!(v["worst_case"]["parameters"].as_object().unwrap().keys().collect::<Vec<_>>(), vec!["k1"]);
    assert_eq!(v["worst_case"]["band_scatter_left_out"], false);
}

#[test]
fn tolerance_and_payload_json_contracts() {
    let out = poise(&[
        "tolerance",
        "--example",
        "arm-support",
        "--tol",
        "ax1=0.001,bx1=0.001,k1=5%,m3=10%",
        "--samples",
        "500",
        "--point",
        "3:0.254,0",
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert_eq!(v["samples"], 500);
    let joints = v["joint_torque_nm"].as_array().unwrap();
    assert_eq!(joints.len(), 2);
    for j in joints {
        for f in ["joint", "p50", "p95", "max"] {
            assert!(j[f].is_number(), "{j}");
        }
        assert!(j["p50"].as_f64().unwrap() <= j["p95"].as_f64().unwrap());
    }
    for f in ["p50", "p95", "max"] {
        assert!(v["point_force_error_n"][f].is_number());
    }
    let shares: f64 = v["sensitivity"].as_array().unwrap().iter().map(|s| s["share"].as_f64().unwrap()).sum();
    assert!((shares - 1.0).abs() < 1e-9);
    assert!(v["worst_case"]["point_force_error_n"].is_number());
    assert!(v["worst_case"]["parameters"].is_object());
    // Normal distribution and a seed: deterministic.
    let run = || {
        json_of(&poise(&[
            "tolerance",
            "--example",
            "arm-support",
            "--tol",
            "k1=5%",
            "--dist",
            "normal",
            "--samples",
            "300",
            "--seed",
            "9",
            "--json",
        ]))
    };
    assert_eq!(run()["point_force_error_n"], run()["point_force_error_n"]);
    let out = poise(&["tolerance", "--example", "arm-support", "--tol", "k1=500%"]);
    assert_eq!(out.status.code(), Some(2));

    let out = poise(&[
        "payload",
        "--example",
        "arm-support",
        "--mass",
        "0:2:0.25",
        "--adjust",
        "d,b",
        "--travel",
        "d=0:0.08",
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 9);
    for p in pts {
        for f in ["mass_kg", "adjustment", "within_travel", "balanced"] {
            assert!(p.get(f).is_some(), "{p}");
        }
        assert_eq!(p["balanced"], true);
        let d = p["adjustment"]["d"].as_f64().unwrap();
        assert_eq!(p["within_travel"], (0.0..=0.08).contains(&d), "{p}");
    }
    assert_eq!(v["covered_kg"], serde_json::json!([0.0, 1.75]));
    let out = poise(&["payload", "--example", "paper1-ex2-case4", "--mass", "0:1:0.5", "--adjust", "d"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("arm"));
}

/// `poise identify` (issue 15): the JSON contract on the sample table, `--out` writing the
/// identified design as a new project, the confounded case named, refusals.
#[test]
fn identify_json_contract_and_out_file() {
    let rig = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/rig-sample-raw.csv");
    let rig = rig.to_str().unwrap();
    let out_file = temp("identified.poise.json");
    let out = poise(&["identify", rig, "--fit", "d,k", "--friction", "--out", out_file.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    for n in ["d", "k"] {
        let p = &v["estimates"][n];
        for f in ["value", "change", "std_error"] {
            assert!(p[f].is_number(), "{n}.{f}: {p}");
        }
        assert_eq!(p["ci95"].as_array().unwrap().len(), 2);
    }
    assert_eq!(v["friction_n"].as_array().unwrap().len(), 12);
    assert!(v["rank"].as_u64().unwrap() == 14 && v["condition"].is_number());
    assert_eq!(v["confounded"], serde_json::json!([]));
    assert!(v["rms_after_n"].as_f64().unwrap() < v["rms_before_n"].as_f64().unwrap());
    assert!(!v["sets"].as_array().unwrap().is_empty());
    for f in ["d_mm", "b_mm", "c_mm"] {
        assert!(v["adjustment"][f].is_number(), "{f}");
    }
    let written = poise_core::Project::load(&out_file).unwrap();
    let d = written.arm.as_ref().unwrap().parameters["d"];
    assert!((d - v["estimates"]["d"]["value"].as_f64().unwrap()).abs() < 1e-12);
    // The written linkage is the identified arm's.
    let arm = written.arm.as_ref().unwrap().design().unwrap();
    assert!(arm.linkage_deviation(&written.design().unwrap()).unwrap().is_empty());
    let v = json_of(&poise(&["identify", rig, "--fit", "d", "--orientation-shift", "top", "--json"]));
    assert!(v["estimates"]["shift_top"]["value"].is_number(), "{}", v["estimates"]);
    let v = json_of(&poise(&["identify", rig, "--fit", "ay1", "--friction", "--json"]));
    assert!(v["estimates"]["ay1"]["ci95"].is_array(), "{}", v["estimates"]);
    for region in ["low", "high"] {
        for f in ["readings", "rms_before_n", "max_before_n", "rms_after_n", "max_after_n"] {
            assert!(v["regions"][region][f].is_number(), "{region}.{f}");
            assert!(v["sets"][0][region][f].is_number(), "sets[0].{region}.{f}");
        }
    }
    let v = json_of(&poise(&["identify", rig, "--fit", "b,c", "--json"]));
    assert_eq!(v["confounded"], serde_json::json!([["b", "c"]]));
    assert!(v["estimates"]["b"]["value"].is_null());
    assert_eq!(v["combinations"][0]["expr"], "b*c");
    // Banded springs: the band law's scale and the mount offset, the effective stiffness, and
    // the identified offset written into the new project.
    let banded = banded_arm_project();
    let out_file = temp("identified-banded.poise.json");
    let args = ["identify", rig, banded.to_str().unwrap(), "--fit", "band_scale_top,mount_offset_bottom", "--friction"];
    let out = poise(&[&args[..], &["--out", out_file.to_str().unwrap(), "--json"]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert!(v["estimates"]["band_scale_top"]["value"].is_number(), "{}", v["estimates"]);
    let offset = v["estimates"]["mount_offset_bottom"]["value"].as_f64().unwrap();
    assert!(v["effective_k_n_per_m"].as_array().unwrap().iter().all(|k| k.as_f64().unwrap() > 0.0));
    let written = poise_core::Project::load(&out_file).unwrap();
    let sb = written.spring_bands.iter().find(|s| s.spring == 2).unwrap();
    assert!((sb.mount_offset_m - offset).abs() < 1e-12);
    let text = poise(&args);
    assert!(String::from_utf8_lossy(&text.stdout).contains("the springs' effective stiffness (bands, steel as built)"));
    for (bad, says) in [
        (vec!["--fit", "band_scale_top"], "not made of bands"),
        (vec!["--fit", "alpha"], "not identified"),
        (vec!["--fit", "L2"], "by their arm names"),
        (vec!["--fit", "zz"], "`zz` cannot be identified: expected one of the arm's d, b, c"),
        (vec![], "name the parameters"),
    ] {
        let out = poise(&[&["identify", rig][..], &bad[..]].concat());
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{bad:?}: {err}");
    }
}

/// The payload's default travel comes from the design and is stated (issue 21 §3): the arm's
/// lower-arm attachments (1 − f)·b ahead of and f·b behind the elbow stay on the 254 mm lower
/// arm, so b ≤ 381 mm; 2 kg needs b = 391.5 mm and is not covered, with the reason; a range
/// with nothing covered exits 1 with the verdict in the JSON.
#[test]
fn payload_travel_comes_from_the_design_and_nothing_covered_exits_1() {
    let out = poise(&["payload", "--example", "arm-support", "--mass", "0:2:0.5", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert_eq!(v["status"], "covered");
    let b = v["travel"]["b"].as_array().unwrap();
    assert!((b[1].as_f64().unwrap() - 0.254 / (2.0 / 3.0)).abs() < 1e-9, "{b:?}");
    assert!(v["travel_from"]["b"].as_str().unwrap().contains("lower arm"));
    assert!(v["travel_from"]["d"].as_str().unwrap().contains("upper arm"));
    let last = v["points"].as_array().unwrap().last().unwrap();
    assert_eq!(last["mass_kg"], 2.0);
    assert_eq!(last["within_travel"], false);
    assert!((last["adjustment"]["b"].as_f64().unwrap() - 0.39147).abs() < 1e-4);
    assert!(last["note"].as_str().unwrap().contains("b = 391.47 mm beyond its travel 0.00–381.00 mm"), "{last}");
    assert_eq!(v["covered_kg"], serde_json::json!([0.0, 1.5]));
    // Nothing covered: exit 1, the verdict in the JSON.
    let out = poise(&["payload", "--example", "arm-support", "--mass", "2:3:0.5", "--json"]);
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert_eq!(v["status"], "not_covered");
    assert!(v["covered_kg"].is_null());
}

/// `optimise --out` on a project with a sized steel spring whose k the optimisation moves: the
/// written project has the spring sized again, so that it balances by the steel law too; the
/// objectives and the constraint for steel springs are taken.
#[test]
fn optimise_sizes_a_moved_steel_spring_again_on_out() {
    let a = temp("steel-a.poise.json");
    let out = poise(&["spring", "fit", "--example", "arm-support", "--spring", "1", "--out", a.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let b = temp("steel-b.poise.json");
    let args = [
        "optimise",
        a.to_str().unwrap(),
        "--vary",
        "ay1,bx1",
        "--bounds",
        "ay1=0.06:0.14,bx1=0.015:0.045",
        "--objective",
        "steel-mass",
        "--constraint",
        "zfl",
        "--follow",
        "k1,ay2,bx2",
        "--starts",
        "3",
        "--out",
        b.to_str().unwrap(),
        "--json",
    ];
    let out = poise(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    let (before, after) = (v["objective"]["before"].as_f64().unwrap(), v["objective"]["after"].as_f64().unwrap());
    assert!(after < before, "steel mass {before} -> {after} kg");
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("sized again for k1"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let e = json_of(&poise(&["energy", b.to_str().unwrap(), "--json"]));
    assert_eq!(e["steel_springs"]["balanced"], true, "{}", e["steel_springs"]);
    let _ = (std::fs::remove_file(&a), std::fs::remove_file(&b));
}
