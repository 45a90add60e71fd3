//! End-to-end tests of the `poise` command line: the JSON contract and every kind of bad input.

#![allow(clippy::unwrap_used, clippy::panic)]

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn poise(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_poise")).args(args).output().expect("run poise")
}

fn json_of(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("stdout is not JSON ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

/// Bad input: exit status 2, no panic, one line on stderr that names the problem.
fn assert_refused(args: &[&str], needle: &str) {
    let out = poise(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: stderr {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: not one line: {err}");
    assert!(err.contains(needle), "{args:?}: error does not name `{needle}`: {err}");
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("poise-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const CASE1: &str = "ay1=0.1,k2=600,m2=2,m3=2,L2=0.3,sx2=0.1,sx3=0.15,sy3=0,ax2=0.15,ay2=0,sy2=0";
const UNKNOWNS: &str = "ax1,bx1,by1,bx2,by2,k1";

#[test]
fn solve_example_json_contract() {
    let out = poise(&["solve", "--example", "paper1-ex2-case4", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert_eq!(v["status"], "solved");
    let sol = &v["solution"];
    for (n, paper) in [("ax1", -0.025), ("bx1", 0.1059), ("by1", 0.0265), ("bx2", -0.06), ("by2", -0.0739)] {
        assert!((sol[n].as_f64().unwrap() - paper).abs() < 6e-5, "{n} = {}", sol[n]);
    }
    assert!((sol["k1"].as_f64().unwrap() - 261.6).abs() < 1e-9);
    // Every parameter of the model, including defaults.
    let params = v["parameters"].as_object().unwrap();
    assert_eq!(params.len(), 5 * 2 + 4 * 2 + 1);
    assert_eq!(params["g"], 9.81);
    assert_eq!(params["L3"], 0.3);
    assert!(v["max_residual"].as_f64().unwrap() < 1e-10);
    assert!(v["energy_spread"].as_f64().unwrap() < 1e-10);
    assert_eq!(v["rank"], 6);
    assert_eq!(v["equations"], 6);
}

#[test]
fn solve_from_flags() {
    let out = poise(&["solve", "--springs", "1-3,2-3", "--set", CASE1, "--unknowns", UNKNOWNS, "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert_eq!(v["status"], "solved");
    assert!((v["solution"]["bx2"].as_f64().unwrap() + 0.0981).abs() < 1e-4);
    assert!((v["solution"]["bx1"].as_f64().unwrap() - 0.1125).abs() < 1e-9);
    // --set is repeatable and a guess is accepted.
    let out = poise(&[
        "solve",
        "--springs",
        "1-3,2-3",
        "--set",
        CASE1,
        "--set",
        "k2=500",
        "--unknowns",
        UNKNOWNS,
        "--guess",
        "k1=100,bx1=0.1",
        "--json",
    ]);
    assert!(out.status.success());
    assert_eq!(json_of(&out)["parameters"]["k2"], 500.0);
}

#[test]
fn solve_human_output() {
    let out = poise(&["solve", "--example", "paper1-ex2-case1"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("solved"), "{text}");
    assert!(text.contains("k1") && text.contains("261.6"), "{text}");
}

#[test]
fn unsolved_exits_nonzero_with_diagnosis() {
    let out = poise(&["solve", "--example", "paper1-ex2-case4", "--unknowns", "ax1,bx1,by1,bx2,by2,k1,k2", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v = json_of(&out);
    assert_eq!(v["status"], "underdetermined");
    assert_eq!(v["free"].as_array().unwrap().len(), 1);
    assert!(String::from_utf8_lossy(&out.stderr).contains("left free"));

    let out = poise(&["solve", "--example", "paper1-ex2-case1", "--unknowns", "bx2,by2", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v = json_of(&out);
    assert_eq!(v["status"], "inconsistent");
    assert!(v["inconsistent"].as_array().unwrap().iter().any(|e| e == "K[1,2]b"));
}

#[test]
fn equations_json_and_text() {
    let out = poise(&["equations", "--springs", "1-3,2-3", "--json"]);
    assert!(out.status.success());
    let v = json_of(&out);
    let eqs: Vec<&str> = v["equations"].as_array().unwrap().iter().map(|e| e.as_str().unwrap()).collect();
    assert_eq!(eqs.len(), 6);
    assert_eq!(eqs[0], "-k1*ax1*L2 + m2*g*sy2");
    assert_eq!(eqs[1], "-k1*ay1*L2 + m2*g*sx2 + m3*g*L2");
    let out = poise(&["equations", "--springs", "1-2", "--links", "3"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("K[1,2]a:") && text.contains("K[2,3]b:"), "{text}");
    // A spring over two links squares nothing; a 1-2 spring and a heavy link 3 give powers? No:
    // the degree is at most 3 and products print with `*`.
    assert!(!eqs.iter().any(|e| e.contains("  ")));
}

#[test]
fn energy_check_json() {
    let out = poise(&["energy", "--example", "paper1-ex2-case1", "--json"]);
    assert!(out.status.success());
    let v = json_of(&out);
    assert_eq!(v["balanced"], false);
    assert!(v["energy_spread"].as_f64().unwrap() > 1.0);
    assert!(v["energy_scale"].as_f64().unwrap() > 0.0);
    assert!(v["max_joint_torque"].as_f64().unwrap() > 1.0);
    // The solved values from `solve` make it balanced.
    let solved = json_of(&poise(&["solve", "--example", "paper1-ex2-case1", "--json"]));
    let set: Vec<String> = solved["solution"].as_object().unwrap().iter().map(|(k, v)| format!("{k}={v}")).collect();
    let out = poise(&["energy", "--example", "paper1-ex2-case1", "--set", &set.join(","), "--json"]);
    let v = json_of(&out);
    assert_eq!(v["balanced"], true, "{v}");
    assert!(v["energy_spread"].as_f64().unwrap() < 1e-9);
    assert!(v["max_joint_torque"].as_f64().unwrap() < 1e-9);
}

#[test]
fn project_file_round_trip() {
    let dir = temp_dir("project");
    let path = dir.join("arm.poise.json");
    let text = poise_core::examples::example("paper1-ex2-case3").unwrap().to_json_string();
    std::fs::write(&path, text).unwrap();
    let out = poise(&["solve", path.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!((json_of(&out)["solution"]["ax1"].as_f64().unwrap() + 0.025).abs() < 1e-9);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn examples_are_listed() {
    let out = poise(&["examples", "--json"]);
    assert!(out.status.success());
    assert_eq!(json_of(&out)["examples"].as_array().unwrap().len(), 5);
}

/// Bad input: a one-line error that names the problem, exit status 2, never a panic.
#[test]
fn bad_input_is_refused_with_one_line() {
    let dir = temp_dir("bad");
    let garbage = dir.join("garbage.poise.json");
    std::fs::write(&garbage, b"{\"format\": \"poise-project\", \"version\": 1, \"linkage\": ").unwrap();
    let wrong_format = dir.join("other.json");
    std::fs::write(&wrong_format, b"{\"format\": \"something-else\", \"version\": 1}").unwrap();
    let newer = dir.join("newer.poise.json");
    std::fs::write(
        &newer,
        poise_core::examples::example("paper1-ex2-case1")
            .unwrap()
            .to_json_string()
            .replace("\"version\": 2", "\"version\": 7"),
    )
    .unwrap();
    let binary = dir.join("binary.poise.json");
    std::fs::write(&binary, [0xffu8, 0xfe, 0x00, 0x80]).unwrap();
    let g = garbage.to_str().unwrap();
    let w = wrong_format.to_str().unwrap();
    let n = newer.to_str().unwrap();
    let b = binary.to_str().unwrap();
    let d = dir.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["solve", "--springs", "1-3,2-3", "--set", "zz=1", "--unknowns", "k1"], "zz"),
        (vec!["solve", "--springs", "1-3,2-3", "--set", "ax1", "--unknowns", "k1"], "ax1"),
        (vec!["solve", "--springs", "1-3,2-3", "--set", "ax1=abc", "--unknowns", "k1"], "abc"),
        (vec!["solve", "--springs", "1-3,2-3", "--set", "ax1=1,,k1=2", "--unknowns", "k1"], "empty"),
        (vec!["solve", "--springs", "3-1", "--unknowns", "k1"], "3-1"),
        (vec!["solve", "--springs", "2-2", "--unknowns", "k1"], "2-2"),
        (vec!["solve", "--springs", "1-x", "--unknowns", "k1"], "1-x"),
        (vec!["solve", "--springs", "0-2", "--unknowns", "k1"], "0-2"),
        (vec!["solve", "--springs", "1-3", "--links", "2", "--unknowns", "k1"], "only 2 links"),
        (vec!["solve", "--springs", "1-3", "--set", "L4=0.3", "--unknowns", "k1"], "L4"),
        (vec!["solve", "--springs", "1-3", "--set", "L1=0.3", "--unknowns", "k1"], "L1"),
        (vec!["solve", "--springs", "1-3", "--set", "k1=NaN", "--unknowns", "ax1"], "finite"),
        (vec!["solve", "--springs", "1-3", "--set", "k1=inf", "--unknowns", "ax1"], "finite"),
        (vec!["solve", "--springs", "1-3", "--set", "k1=1e999", "--unknowns", "ax1"], "finite"),
        (vec!["solve", "--springs", "1-3", "--unknowns", "k9"], "k9"),
        (vec!["solve", "--springs", "1-3", "--unknowns", "banana"], "banana"),
        (vec!["solve", "--springs", "1-3", "--unknowns", "k1,k1"], "twice"),
        (vec!["solve", "--springs", "1-3"], "unknowns"),
        (vec!["solve", "--springs", "1-3", "--unknowns", "k1", "--guess", "ax1=1"], "ax1"),
        (vec!["solve", "--springs", "1-3", "--links", "100000", "--unknowns", "k1"], "at most"),
        (vec!["solve", "/nonexistent/x.poise.json", "--unknowns", "k1"], "nonexistent"),
        (vec!["solve", g, "--unknowns", "k1"], "JSON"),
        (vec!["solve", w, "--unknowns", "k1"], "something-else"),
        (vec!["solve", n, "--unknowns", "k1"], "newer"),
        (vec!["solve", b, "--unknowns", "k1"], "UTF-8"),
        (vec!["solve", d, "--unknowns", "k1"], "poise-cli-bad"),
        (vec!["solve", "--example", "nope"], "nope"),
        (vec!["solve"], "no model"),
        (vec!["energy", "--springs", "1-3", "--set", "m2=-inf"], "finite"),
        (vec!["equations", "--springs", ""], "link pair"),
        (vec!["solve", "--bogus-flag"], "bogus"),
    ];
    for (args, needle) in cases {
        assert_refused(&args, needle);
    }
    let _ = std::fs::remove_dir_all(dir);
}

use crate::support;
use support::shared_data;

fn shared(name: &str) -> String {
    shared_data::shared_data(&format!("vhb4910/{name}")).display().to_string()
}

/// A parameter the record does not determine (standard error above its value) is flagged with
/// the parameters it trades off against, and the simpler model is named by Akaike's criterion
/// with the rule (issue 21 §3); a well-determined fit has every parameter determined.
#[test]
fn fit_band_flags_parameters_the_record_does_not_determine() {
    let f = shared("relaxation_stretch2.0.csv");
    let v = json_of(&poise(&["fit-band", &f, "--length0", "0.080", "--area", "1e-5", "--model", "ogden3", "--json"]));
    let (values, errors) = (v["parameters"].as_object().unwrap(), v["std_errors"].as_object().unwrap());
    for (k, d) in v["determined"].as_object().unwrap() {
        let (x, se) = (values[k].as_f64().unwrap(), errors[k].as_f64());
        assert_eq!(d.as_bool().unwrap(), se.is_some_and(|se| se <= x.abs()), "{k}: {x} ± {se:?}");
    }
    assert_eq!(v["determined"]["mu1"], false);
    let nd = v["not_determined"].as_array().unwrap();
    let mu1 = nd.iter().find(|u| u["parameter"] == "mu1").unwrap();
    assert!(!mu1["correlated_with"].as_array().unwrap().is_empty(), "{mu1}");
    let s = &v["suggestion"];
    assert!(s["model"].is_string() && s["rule"].as_str().unwrap().contains("Akaike"), "{s}");
    assert!(s["parameters"].as_u64().unwrap() < 6);
    // It fits as well exactly when its AIC is within 2 of the fitted model's.
    let as_well = s["aic"].as_f64().unwrap() <= s["fitted_aic"].as_f64().unwrap() + 2.0;
    assert_eq!(s["fits_as_well"], as_well);
    let g = json_of(&poise(&[
        "fit-band",
        &shared("loading-unloading_rate0.01_stretch3.0.csv"),
        "--length0",
        "0.080",
        "--area",
        "1e-5",
        "--json",
    ]));
    assert!(g["not_determined"].as_array().unwrap().is_empty());
    assert!(g["suggestion"].is_null());
}

#[test]
fn fit_band_json_contract_on_the_real_export() {
    let f = shared("loading-unloading_rate0.01_stretch3.0.csv");
    let out = poise(&["fit-band", &f, "--length0", "0.080", "--area", "1e-6", "--model", "ogden3", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert_eq!(v["model"], "ogden3");
    for key in ["mu1", "alpha1", "mu2", "alpha2", "mu3", "alpha3"] {
        assert!(v["parameters"][key].is_number() && v["std_errors"][key].is_number(), "{key}");
    }
    assert!(v["rms_rel_error"].as_f64().unwrap() < 0.01);
    assert!(v["max_rel_error"].as_f64().unwrap() >= v["rms_rel_error"].as_f64().unwrap());
    assert_eq!(v["stable"], true);
    assert_eq!(v["cycles"], 1);
    assert!(v["softening"].is_null(), "one cycle: no softening fit");
    let range = v["zfls"]["range"].as_array().unwrap();
    assert!(range[0].as_f64().unwrap() < range[1].as_f64().unwrap());
    assert!(v["zfls"]["k"].is_number() && v["zfls"]["free_length"].is_number());
    assert_eq!(v["rows_skipped"].as_array().unwrap().len(), 0);
    // Columns by index and by name give the same fit.
    let by_index =
        json_of(&poise(&["fit-band", &f, "--length0", "0.080", "--area", "1e-6", "--columns", "0,1,2", "--json"]));
    assert_eq!(by_index["parameters"], v["parameters"]);
    let hold = json_of(&poise(&[
        "fit-band",
        &shared("relaxation_stretch2.0.csv"),
        "--length0",
        "0.08",
        "--area",
        "1e-6",
        "--model",
        "neo-hookean",
        "--json",
    ]));
    assert_eq!(hold["relaxation"][0]["quantity"], "force");
    assert!(!hold["relaxation"][0]["time_constants_s"].as_array().unwrap().is_empty());
    // The text says the held force in newtons, its amplitudes too (the JSON's y∞ at 0.01 N).
    let text = poise(&["fit-band", &shared("relaxation_stretch2.0.csv"), "--length0", "0.08", "--area", "1e-6"]);
    let out = String::from_utf8_lossy(&text.stdout);
    let line = out.lines().find(|l| l.starts_with("force hold")).unwrap_or_else(|| panic!("{out}"));
    let y_inf = hold["relaxation"][0]["y_inf"].as_f64().unwrap();
    assert!(line.contains(&format!("y∞ = {:.2} N,", y_inf)), "{line}");
    assert!(line.trim_end().ends_with("] N"), "{line}");
}

#[test]
fn fit_band_bad_input() {
    let dir = temp_dir("band");
    let empty = dir.join("empty.csv");
    std::fs::write(&empty, b"").unwrap();
    let text = dir.join("text.csv");
    std::fs::write(&text, b"a,b,c\nx,y,z\n").unwrap();
    let f = shared("loading-unloading_rate0.05_stretch2.0.csv");
    let (e, t) = (empty.to_str().unwrap(), text.to_str().unwrap());
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["fit-band", e, "--length0", "0.08", "--area", "1e-6"], "empty"),
        (vec!["fit-band", t, "--length0", "0.08", "--area", "1e-6"], "no rows of numbers"),
        (vec!["fit-band", "/nonexistent.csv", "--length0", "0.08", "--area", "1e-6"], "nonexistent"),
        (vec!["fit-band", &f, "--length0", "-1", "--area", "1e-6"], "--length0"),
        (vec!["fit-band", &f, "--length0", "0.08", "--area", "NaN"], "--area"),
        (vec!["fit-band", &f, "--length0", "0.08", "--area", "1e-6", "--model", "ogden9"], "ogden9"),
        (vec!["fit-band", &f, "--length0", "0.08", "--area", "1e-6", "--cycle", "7"], "cycle 7"),
        (vec!["fit-band", &f, "--length0", "0.08", "--area", "1e-6", "--cycle", "zero"], "--cycle"),
        (vec!["fit-band", &f, "--length0", "0.08", "--area", "1e-6", "--columns", "0,1"], "time,extension,force"),
        (vec!["fit-band", &f, "--length0", "0.08", "--area", "1e-6", "--columns", "0,1,9"], "column 9"),
        (vec!["fit-band", &f, "--length0", "0.08", "--area", "1e-6", "--tol", "2"], "--tol"),
        (vec!["fit-band", &f, "--length0", "0.08", "--area", "1e-6", "--strands", "0"], "strands"),
    ];
    for (args, needle) in cases {
        assert_refused(&args, needle);
    }
    let _ = std::fs::remove_dir_all(dir);
}

const REFERENCE_ARM: &str = "f=0.6666666666666666,b=0.08,c=0.15,d=0.04,k=480,L=0.287,s1=0.287,s2=0.127";

#[test]
fn arm_json_contract() {
    let out = poise(&["arm", "--set", REFERENCE_ARM, "--solve", "m1,m2", "--as-linkage", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    let m2 = 480.0 * 0.08 * 0.15 * (2.0 / 9.0) / (9.81 * 0.127);
    assert!((v["solution"]["m2"].as_f64().unwrap() - m2).abs() < 1e-9);
    assert!(v["balance_error"]["upper"].as_f64().unwrap().abs() < 1e-9);
    assert!(v["balance_error"]["lower"].as_f64().unwrap().abs() < 1e-9);
    assert_eq!(v["linkage"]["verification"]["balanced"], true);
    assert!(v["linkage"]["note"].is_null());
    assert_eq!(v["parameters"]["k"], 480.0);
    // α ≠ 0: still balanced in the plane, and the output says so.
    let v = json_of(&poise(&[
        "arm",
        "--set",
        REFERENCE_ARM,
        "--set",
        "alpha=0.4",
        "--solve",
        "m1,m2",
        "--as-linkage",
        "--json",
    ]));
    assert_eq!(v["linkage"]["verification"]["balanced"], true);
    assert!(v["linkage"]["note"].as_str().unwrap().contains("out of the plane"));
    // Adjustments for a heavier arm.
    let v = json_of(&poise(&["arm", "--set", REFERENCE_ARM, "--solve", "m1,m2", "--masses", "1.2,1.3", "--json"]));
    assert!(v["adjustment"]["delta_d_mm"].as_f64().unwrap() > 0.0);
    assert!(v["adjustment"]["delta_b_mm"].as_f64().unwrap() > 0.0);
}

#[test]
fn ideal_json_contract() {
    let arm = format!("{}/../assets/arm-support.poise.json", env!("CARGO_MANIFEST_DIR"));
    let out = poise(&["ideal", &arm, "--phi1", "90", "--phi3", "30,50,70,90,110", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 5);
    let (f_el, f_wr) = (v["F_el"].as_f64().unwrap(), v["F_wr"].as_f64().unwrap());
    // φ3 = 90° at φ1 = 90°: F_A = F_el + F_wr.
    assert!((pts[3]["F_A"].as_f64().unwrap() - (f_el + f_wr)).abs() < 1e-9);
    assert_eq!(pts[0]["F_B1"].as_f64().unwrap(), f_el);
    assert_eq!(pts[0]["phi3"], 30.0);
    // The rig flags override the project's rig.
    let v2 = json_of(&poise(&["ideal", &arm, "--phi1", "90", "--phi3", "90", "--ms", "0", "--json"]));
    assert!(v2["F_el"].as_f64().unwrap() > f_el);
}

#[test]
fn arm_and_ideal_bad_input() {
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["arm", "--set", "zz=1"], "zz"),
        (vec!["arm", "--set", "k=inf"], "finite"),
        (vec!["arm", "--set", REFERENCE_ARM, "--solve", "k"], "both design equations"),
        (vec!["arm", "--set", REFERENCE_ARM, "--solve", "m1,d"], "do not reach"),
        (vec!["arm", "--set", REFERENCE_ARM, "--solve", "m1,m2,k"], "one or two"),
        (vec!["arm", "--set", REFERENCE_ARM, "--masses", "1"], "--masses"),
        (vec!["arm", "--set", REFERENCE_ARM, "--masses", "1,2", "--lift-error", "1,2"], "either"),
        (vec!["arm", "/nonexistent.poise.json"], "nonexistent"),
        (vec!["ideal", "--set", REFERENCE_ARM, "--phi1", "90", "--phi3", "0"], "sin"),
        (vec!["ideal", "--phi1", "90", "--phi3", "30"], "length L"),
        (vec!["ideal", "--set", REFERENCE_ARM, "--phi1", "nan", "--phi3", "30"], "finite"),
    ];
    let example = format!("{}/../assets/paper1-ex2-case1.poise.json", env!("CARGO_MANIFEST_DIR"));
    let mut cases = cases;
    cases.push((vec!["ideal", &example, "--phi1", "90", "--phi3", "30"], "not an arm-support project"));
    for (args, needle) in cases {
        assert_refused(&args, needle);
    }
}

#[test]
fn compare_both_conventions_and_errors() {
    let dir = format!("{}/../assets", env!("CARGO_MANIFEST_DIR"));
    let a = json_of(&poise(&["compare", &format!("{dir}/rig-sample-paper-states.csv"), "--json"]));
    let b = json_of(&poise(&[
        "compare",
        &format!("{dir}/rig-sample-raw.csv"),
        &format!("{dir}/arm-support.poise.json"),
        "--json",
    ]));
    assert_eq!(a["convention"], "paper_states");
    assert_eq!(b["convention"], "raw_table");
    assert_eq!(a["sets"], b["sets"]);
    let sets = a["sets"].as_array().unwrap();
    assert_eq!(sets.len(), 12);
    let p = &sets[0]["points"][0];
    for key in ["measured_n", "ideal_n", "deviation_n", "phi3_deg", "sequence", "site"] {
        assert!(!p[key].is_null(), "{key}");
    }
    assert!(sets[0]["hysteresis_n"].is_number() && sets[0]["repeatability_n"].is_number());
    // Renamed columns through --columns.
    let tmp = temp_dir("rig");
    let renamed = tmp.join("renamed.csv");
    let text = std::fs::read_to_string(format!("{dir}/rig-sample-raw.csv"))
        .unwrap()
        .replace("plane;alpha;x;y;e;w;run", "Ebene;Ellbogen;x;y;e;w;run");
    std::fs::write(&renamed, text).unwrap();
    let r = renamed.to_str().unwrap();
    let c = json_of(&poise(&["compare", r, "--columns", "plane=Ebene,alpha=Ellbogen", "--json"]));
    assert_eq!(c["sets"], b["sets"]);
    for (args, needle) in [
        (vec!["compare", r], "not a rig table"),
        (vec!["compare", "/nonexistent.csv"], "nonexistent"),
        (vec!["compare", r, "--columns", "plane"], "KEY=NAME"),
        (vec!["compare", r, &format!("{dir}/paper1-ex2-case1.poise.json")], "not an arm-support project"),
    ] {
        assert_refused(&args, needle);
    }
    let _ = std::fs::remove_dir_all(tmp);
}

/// `poise … | head`: a closed pipe ends the output without a panic.
#[test]
fn a_closed_stdout_is_not_a_panic() {
    use std::io::Read;
    let mut child = Command::new(env!("CARGO_BIN_EXE_poise"))
        .args(["compare", &format!("{}/../assets/rig-sample-raw.csv", env!("CARGO_MANIFEST_DIR")), "--json"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 1];
    child.stdout.as_mut().unwrap().read_exact(&mut first).unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
}

#[test]
fn every_subcommand_alone_is_the_cli_not_a_file() {
    for sub in
        ["solve", "equations", "energy", "examples", "render", "fit-band", "arm", "ideal", "compare", "subdivide"]
    {
        assert!(poise_app::cli::is_cli_word(std::ffi::OsStr::new(sub)), "{sub}");
    }
    assert!(!poise_app::cli::is_cli_word(std::ffi::OsStr::new("design.poise.json")));
    // `poise examples` alone runs the CLI and exits.
    assert!(poise(&["examples"]).status.success());
}

#[test]
fn subdivide_json_contract() {
    let out = poise(&[
        "subdivide",
        "--p",
        "0,0",
        "--q",
        "0.3,0.1",
        "--k",
        "400",
        "--scheme",
        "v",
        "--ratio",
        "0.3",
        "--offset",
        "0.04",
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert_eq!(v["virtual"]["k"], 400.0);
    let els = v["elements"].as_array().unwrap();
    assert_eq!(els.len(), 2);
    let k: f64 = els.iter().map(|e| e["k"].as_f64().unwrap()).sum();
    assert!((k - 400.0).abs() < 1e-9);
    assert_eq!(els[0]["p_body"], "fixed");
    assert!(v["check"]["max_force_error"].as_f64().unwrap() < 1e-9);
    assert!(v["check"]["max_moment_error"].as_f64().unwrap() < 1e-9);
    assert!(v["check"]["exact_when"].as_str().unwrap().starts_with("always"));
    assert!(v["bodies"].as_array().unwrap().iter().any(|b| b["kind"] == "moving"));
    // Composed, 3D, and from a project's spring.
    let v = json_of(&poise(&[
        "subdivide",
        "--p",
        "0,0,0",
        "--q",
        "0.3,0.1,0.05",
        "--k",
        "400",
        "--scheme",
        "x,hollow",
        "--ring",
        "4",
        "--json",
    ]));
    assert_eq!(v["elements"].as_array().unwrap().len(), 16);
    let cyl = json_of(&poise(&[
        "subdivide",
        "--p",
        "0,0",
        "--q",
        "0.3,0",
        "--k",
        "100",
        "--scheme",
        "hollow",
        "--ring",
        "4",
        "--radius",
        "0.02",
        "--p-radius",
        "0.02",
        "--json",
    ]));
    assert!(cyl["check"]["exact_when"].as_str().unwrap().contains("parallel"));
    assert!((cyl["elements"][0]["p"][1].as_f64().unwrap().abs() - 0.02).abs() < 1e-12);
    assert!(v["bodies"].as_array().unwrap().iter().any(|b| b["kind"] == "floating"));
    assert!(v["check"]["max_moment_error"].as_f64().unwrap() < 1e-9);
    let arm = format!("{}/../assets/arm-support.poise.json", env!("CARGO_MANIFEST_DIR"));
    let v = json_of(&poise(&["subdivide", &arm, "--spring", "1", "--scheme", "parallel", "--json"]));
    assert!(v["check"]["exact_when"].as_str().unwrap().contains("parallel"));
    assert!(v["check"]["max_moment_error_translation_only"].as_f64().unwrap() < 1e-9);
    // The project's stored subdivisions, checked over its workspace against its limbs.
    for spring in ["1", "2"] {
        let v = json_of(&poise(&["subdivide", &arm, "--spring", spring, "--json"]));
        assert!(v["check"]["max_force_error"].as_f64().unwrap() < 1e-9);
        assert_eq!(v["workspace"]["poses"], 625);
        assert!(v["workspace"]["max_force_error"].as_f64().unwrap() < 1e-9);
        let spread = v["workspace"]["energy_offset_spread_j"].as_f64().unwrap();
        assert!(spread <= 1e-9 * v["workspace"]["energy_scale_j"].as_f64().unwrap(), "{spread}");
        for c in v["workspace"]["clearance"].as_array().unwrap() {
            assert!(c["min_clearance_m"].as_f64().unwrap() > 0.0, "{c}");
        }
        assert_eq!(v["leaves"].as_array().unwrap().len(), v["elements"].as_array().unwrap().len());
        assert!(v["leaves"][0]["p_local_m"].is_array() && v["leaves"][0]["length_range_m"].is_array());
        assert_eq!(v["warnings"].as_array().unwrap().len(), 0);
    }
    let case4 = format!("{}/../assets/paper1-ex2-case4.poise.json", env!("CARGO_MANIFEST_DIR"));
    assert_refused(&["subdivide", &case4, "--spring", "1"], "no stored subdivision");
    assert_refused(&["subdivide", "--p", "0,0", "--q", "1,0", "--k", "1"], "--scheme");
    for (args, needle) in [
        (vec!["subdivide", "--p", "0,0", "--q", "1,0", "--k", "1", "--scheme", "w"], "--scheme"),
        (vec!["subdivide", "--p", "0", "--q", "1,0", "--k", "1", "--scheme", "v"], "--p"),
        (vec!["subdivide", "--p", "0,0", "--q", "1,0", "--k", "-1", "--scheme", "v"], "--k"),
        (vec!["subdivide", "--p", "0,0", "--q", "1,0", "--k", "1", "--scheme", "v", "--ratio", "1.5"], "ratio"),
        (vec!["subdivide", "--q", "1,0", "--k", "1", "--scheme", "v"], "--p"),
        (vec!["subdivide", &arm, "--spring", "9", "--scheme", "v"], "--spring 9"),
    ] {
        assert_refused(&args, needle);
    }
}

/// Issue 25: `poise spring size` lists candidates with the contract's fields, each with the asked
/// rate and within its allowables; a request nothing can meet says why and fails.
#[test]
fn spring_size_lists_candidates_with_the_contracts_fields() {
    let out = poise(&["spring", "size", "--k", "320", "--length", "0.06:0.3", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    let cands = v["candidates"].as_array().unwrap();
    assert!(!cands.is_empty());
    for c in cands {
        for f in [
            "wire_d_m",
            "mean_d_m",
            "index",
            "active_coils",
            "k_n_per_m",
            "initial_tension_n",
            "free_length_m",
            "zero_force_length_m",
            "max_length_m",
            "max_stress_pa",
            "allowable_pa",
            "utilisation",
            "mass_kg",
        ] {
            assert!(c[f].is_number(), "{f} in {c}");
        }
        assert!((c["k_n_per_m"].as_f64().unwrap() - 320.0).abs() < 1e-6);
        assert!(c["utilisation"].as_f64().unwrap() <= 1.0);
        assert!(c["max_stress_pa"].as_f64().unwrap() <= c["allowable_pa"].as_f64().unwrap() * (1.0 + 1e-12));
    }
    let text = poise(&["spring", "size", "--k", "320", "--length", "0.06:0.3", "--material", "stainless-302"]);
    assert!(text.status.success() && String::from_utf8_lossy(&text.stdout).contains("stainless steel 302"));
    let none = poise(&["spring", "size", "--k", "320", "--length", "0:0.3"]);
    assert_eq!(none.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&none.stderr).contains("initial tension"),
        "{}",
        String::from_utf8_lossy(&none.stderr)
    );
    let bad = poise(&["spring", "size", "--k", "320", "--length", "0.06:0.3", "--material", "gold"]);
    assert!(String::from_utf8_lossy(&bad.stderr).contains("music-wire"));
}

/// Issue 25: `spring fit` realises a spring of the bundled arm support (sized and from the
/// sample catalogue) with the contract's fields; `--out` writes a project that loads with the
/// spring realised, and `energy` then checks it by the coil law too.
#[test]
fn spring_fit_realises_a_spring_and_writes_a_project_that_says_so() {
    let out = poise(&["spring", "fit", "--example", "arm-support", "--spring", "1", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert_eq!(v["spring"], 1);
    assert!((v["k_n_per_m"].as_f64().unwrap() - 320.0).abs() < 1e-9);
    let ab = v["ab_range_m"].as_array().unwrap();
    let zfl = v["zfl_range_m"].as_array().unwrap();
    assert!(zfl[0].as_f64().unwrap() <= ab[0].as_f64().unwrap() && ab[1].as_f64().unwrap() <= zfl[1].as_f64().unwrap());
    assert_eq!(v["in_range"], true);
    for f in ["anchor_m", "pulley_centre_m", "wire_entry_m", "wire_length_m", "spring_length_range_m"] {
        assert!(!v["layout"][f].is_null(), "layout.{f} in {}", v["layout"]);
    }
    for f in ["torque_error_nm", "offset_m", "wrap_range_rad", "ideal_torque_nm"] {
        assert!(!v["pulley"][f].is_null(), "pulley.{f}");
    }
    // Sized to the rate, no pulley radius: balanced by the coil law.
    assert_eq!(v["balance"]["balanced"], true, "{}", v["balance"]);
    let dir = temp_dir("spring-fit");
    let path = dir.join("coil.poise.json");
    let p = path.to_str().unwrap();
    let out = poise(&[
        "spring",
        "fit",
        "--example",
        "arm-support",
        "--spring",
        "2",
        "--catalogue",
        "sample",
        "--pulley-radius",
        "0.01",
        "--out",
        p,
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert!(v["realised"]["coil"]["part"].is_string());
    // The arm support's spring 2 was subdivided: the steel spring realises it whole instead.
    assert_eq!(v["replaced"], serde_json::json!(["subdivision"]));
    let err = v["pulley"]["torque_error_nm"].as_array().unwrap();
    assert!(err.iter().all(|e| e.as_f64().unwrap() > 0.0));
    assert_eq!(v["balance"]["balanced"], false);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\"version\": 2") && text.contains("\"spring_coils\""), "{text}");
    // The cut list names what to buy and where the pulley and anchor go.
    let bom = json_of(&poise(&["bom", p, "--json"]));
    let steel = &bom["steel"][0];
    assert_eq!(steel["spring"], 2);
    assert_eq!(steel["part"], v["realised"]["coil"]["part"]);
    assert!((steel["pulley_radius_m"].as_f64().unwrap() - 0.01).abs() < 1e-15);
    assert!(steel["wire_length_m"].as_f64().unwrap() > 0.0 && steel["in_range"] == true);
    // The report: the steel spring in the cut list, the design's balance by the coil law.
    let html = dir.join("coil.html");
    let rep = poise(&["report", p, "--out", html.to_str().unwrap()]);
    assert!(rep.status.success(), "{}", String::from_utf8_lossy(&rep.stderr));
    let html = std::fs::read_to_string(&html).unwrap();
    assert!(
        html.contains("With spring 2 realised as a steel spring behind wires and pulleys"),
        "no steel check in the report"
    );
    assert!(html.contains(v["realised"]["coil"]["part"].as_str().unwrap()));
    let e = json_of(&poise(&["energy", p, "--json"]));
    assert_eq!(e["balanced"], true);
    let steel = &e["steel_springs"];
    assert_eq!(steel["balanced"], false);
    let t = steel["joint_torque_nm"].as_array().unwrap();
    // The residual is the pulley's error (against an ideal spring of the stock rate) plus what
    // the stock rate's difference from k2 leaves: within that difference's share.
    let rate_error = v["rate_error"].as_f64().unwrap().abs();
    for (a, b) in t.iter().zip(err) {
        let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
        assert!((a - b).abs() <= 0.02 * b + rate_error * 100.0, "{t:?} vs {err:?}");
    }
    // The tolerance analysis takes the steel spring by its law, with its own tolerances (and
    // says nothing of ideal springs); a pulley radius of 0 cannot scatter below 0, and a spring
    // that is not steel has none.
    let tol = poise(&["tolerance", p, "--tol", "fi2=15%,r2=0.0005,k2=5%", "--samples", "200", "--json"]);
    assert!(tol.status.success(), "{}", String::from_utf8_lossy(&tol.stderr));
    assert!(!String::from_utf8_lossy(&tol.stderr).contains("ideal"), "{}", String::from_utf8_lossy(&tol.stderr));
    let t = json_of(&tol);
    let names: Vec<&str> = t["sensitivity"].as_array().unwrap().iter().map(|s| s["param"].as_str().unwrap()).collect();
    for n in ["fi2", "r2", "k2"] {
        assert!(names.contains(&n), "{n} in {names:?}");
    }
    // The nominal force error is the pulley's and the stock rate's, not zero.
    assert!(t["nominal_point_force_error_n"].as_f64().unwrap() > 0.01, "{}", t["nominal_point_force_error_n"]);
    assert_refused(&["tolerance", p, "--tol", "fi1=15%"], "fi1: spring 1 is not a steel spring (the steel springs: 2)");
    assert_refused(
        &["tolerance", "--example", "arm-support", "--tol", "r1=0.001"],
        "r1: the design has no steel spring",
    );
    assert_refused(&["tolerance", p, "--tol", "fi2=150%"], "fi2: a relative tolerance is above 0 and at most 100 %");
    assert_refused(&["tolerance", p, "--tol", "zz2=1%"], "fiJ (its initial tension");
    // A spring that does not exist, and a catalogue that is not one, are refused by name.
    let bad = poise(&["spring", "fit", "--example", "arm-support", "--spring", "3"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("spring 3 does not exist"));
    let not = dir.join("not.csv");
    std::fs::write(&not, "a,b\n1,2\n").unwrap();
    let bad =
        poise(&["spring", "fit", "--example", "arm-support", "--spring", "1", "--catalogue", not.to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&bad.stderr).contains("no rate column"),
        "{}",
        String::from_utf8_lossy(&bad.stderr)
    );
}

/// `subdivide --steel WIRE`: a project's physical springs realised as steel springs, each sized
/// (its rate the physical spring's, zero-free-length over its lengths); the cut list of a project
/// whose subdivision stores it lists them; bad wires and a missing project are refused.
#[test]
fn subdivide_with_steel_physical_springs() {
    let arm = format!("{}/../assets/arm-support.poise.json", env!("CARGO_MANIFEST_DIR"));
    let v = json_of(&poise(&["subdivide", &arm, "--spring", "2", "--steel", "stainless-302", "--json"]));
    let leaves = v["leaves"].as_array().unwrap();
    assert!(!leaves.is_empty());
    for l in leaves {
        let s = &l["steel"];
        assert_eq!(s["material"], "stainless-302");
        assert_eq!(s["within_zfl_range"], true);
        let c = &s["spring"];
        let k = l["k_n_per_m"].as_f64().unwrap();
        assert!((c["k_n_per_m"].as_f64().unwrap() / k - 1.0).abs() < 1e-9);
        let (lo, hi) = (l["length_range_m"][0].as_f64().unwrap(), l["length_range_m"][1].as_f64().unwrap());
        assert!(
            c["zfl_range_m"][0].as_f64().unwrap() <= lo && hi <= c["zfl_range_m"][1].as_f64().unwrap() * (1.0 + 1e-12)
        );
        for f in
            ["wire_d_m", "mean_d_m", "active_coils", "initial_tension_n", "free_length_m", "mass_kg", "wire_length_m"]
        {
            assert!(c[f].as_f64().unwrap() > 0.0, "{f}");
        }
    }
    let text = String::from_utf8_lossy(&poise(&["subdivide", &arm, "--spring", "2", "--steel", "music-wire"]).stdout)
        .to_string();
    assert!(text.contains("steel music-wire: d "), "{text}");
    assert_refused(&["subdivide", &arm, "--spring", "2", "--steel", "unobtainium"], "music-wire");
    assert_refused(
        &["subdivide", "--p", "0,0", "--q", "0.3,0", "--k", "100", "--scheme", "v", "--steel", "music-wire"],
        "--steel",
    );

    let mut p: Value = serde_json::from_str(&std::fs::read_to_string(&arm).unwrap()).unwrap();
    p["subdivisions"][0]["steel"] = "music-wire".into();
    let dir = temp_dir("steel-leaves");
    let path = dir.join("steel.poise.json");
    std::fs::write(&path, serde_json::to_string(&p).unwrap()).unwrap();
    let bom = json_of(&poise(&["bom", path.to_str().unwrap(), "--json"]));
    let rows: Vec<&Value> = bom["springs"].as_array().unwrap().iter().filter(|s| s["spring"] == 1).collect();
    assert!(!rows.is_empty() && rows.iter().all(|s| s["steel"]["within_zfl_range"] == true));
    // Anchored on the world's frame it can be built; along the short lower arm it does not fit.
    for s in &rows {
        let on_link = s["steel"]["spring"]["anchor"]["on_link"] == true;
        assert_eq!(s["in_range"] == true, on_link, "{s}");
        assert_eq!(on_link, s["steel"]["spring"]["anchor"]["link"] == 1);
    }
    let text = String::from_utf8_lossy(&poise(&["bom", path.to_str().unwrap()]).stdout).to_string();
    assert!(text.contains("steel 1.1: music-wire sized spring"), "{text}");
    // The CSV's steel columns on the physical springs' rows; the drawing draws them.
    let csv = String::from_utf8_lossy(&poise(&["bom", path.to_str().unwrap(), "--csv"]).stdout).to_string();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let row: Vec<&str> = csv.lines().nth(3).unwrap().split(',').collect();
    assert_eq!((row[0], row[1], row[col("material")]), ("1", "3", "music-wire"));
    assert_eq!((row[col("steel_part")], row[col("anchor_body")]), ("sized", "link 3"));
    assert!(row[col("wire_d_mm")].parse::<f64>().unwrap() > 0.0);
    let svg = dir.join("steel.svg");
    let out = poise(&["export", path.to_str().unwrap(), "--svg", svg.to_str().unwrap()]);
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("4 steel springs"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(std::fs::read_to_string(&svg).unwrap().contains("1.3 steel"));
    p["subdivisions"][0]["material"] = "band A".into();
    std::fs::write(&path, serde_json::to_string(&p).unwrap()).unwrap();
    assert_refused(&["bom", path.to_str().unwrap()], "subdivisions");
}

/// `poise patient` (the JSON contract, `--out` balanced and fitted again to the same numbers)
/// and `poise cohort` (the contract, the share against its rows, bad tables and flags).
#[test]
fn patient_and_cohort_contracts() {
    let arm = format!("{}/../assets/arm-support.poise.json", env!("CARGO_MANIFEST_DIR"));
    let dir = temp_dir("patient");
    let out = dir.join("fitted.poise.json");
    let args = ["patient", &arm, "--sex", "female", "--body-mass", "42", "--forearm", "0.22", "--hand-mass", "0.2"];
    let v = json_of(&poise(&[&args[..], &["--out", out.to_str().unwrap(), "--json"]].concat()));
    for s in ["upper_arm", "forearm", "hand"] {
        for f in ["mass_kg", "com_m", "length_m"] {
            assert!(v["segments"][s][f].as_f64().unwrap() > 0.0, "{s}.{f}");
        }
    }
    assert_eq!(v["segments"]["forearm"]["estimated"], false);
    assert_eq!(v["segments"]["upper_arm"]["estimated"], true);
    assert!((v["segments"]["hand"]["mass_kg"].as_f64().unwrap() - 0.2).abs() < 1e-12);
    assert!((v["segments"]["forearm"]["mass_kg"].as_f64().unwrap() - 0.0138 * 42.0).abs() < 1e-12);
    for f in ["m1", "m2", "s1", "s2", "L"] {
        assert!(v["arm"][f].as_f64().unwrap() > 0.0, "{f}");
    }
    let (d, b) = (v["adjustment"]["d"].as_f64().unwrap(), v["adjustment"]["b"].as_f64().unwrap());
    assert_eq!(v["balanced"], true);
    assert!(v["within_travel"].is_boolean() && v["notes"].as_array().unwrap().len() >= 2);
    // The written project: the arm's own equations balanced, the energy check too, and the same
    // patient fitted to it again needs no further adjustment.
    let e = json_of(&poise(&["energy", out.to_str().unwrap(), "--json"]));
    assert_eq!(e["balanced"], true, "{e}");
    let a = json_of(&poise(&["arm", out.to_str().unwrap(), "--json"]));
    assert!(
        (a["parameters"]["d"].as_f64().unwrap() - d).abs() < 1e-12
            && a["balance_error"]["upper"].as_f64().unwrap().abs() < 1e-9
    );
    let mut again_args = args.to_vec();
    again_args[1] = out.to_str().unwrap();
    again_args.push("--json");
    let again = json_of(&poise(&again_args));
    assert!((again["adjustment"]["b"].as_f64().unwrap() - b).abs() < 1e-12);
    // The travel checked against is the frame's, stored with the fit: fitting moved L and the
    // lower arm's drawn length, which must not move it.
    assert_eq!(again["travel"], v["travel"]);
    // A person beyond the travel is not written.
    let far = dir.join("far.poise.json");
    let far_args =
        ["patient", &arm, "--sex", "m", "--body-mass", "60", "--travel", "b=0:0.05", "--out", far.to_str().unwrap()];
    assert_refused(&far_args, "nothing written to");
    assert!(!far.exists());
    assert_refused(&["patient", &arm, "--sex", "x", "--body-mass", "40"], "sex");
    assert_refused(&["patient", &arm, "--sex", "m", "--body-mass", "4000"], "body mass");
    assert_refused(&["patient", &arm, "--sex", "m", "--body-mass", "40", "--adjust", "b,c"], "d,b");
    assert_refused(&["patient", &arm, "--sex", "m", "--body-mass", "40", "--travel", "k=0:1"], "not adjusted");

    let csv = format!("{}/../assets/patients/sample-cohort.csv", env!("CARGO_MANIFEST_DIR"));
    let v = json_of(&poise(&["cohort", &arm, "--patients", &csv, "--travel", "d=0.01:0.05,b=0:0.1", "--json"]));
    let rows = v["rows"].as_array().unwrap();
    let covered = rows.iter().filter(|r| r["covered"] == true).count();
    assert_eq!(v["patients"].as_u64().unwrap() as usize, rows.len());
    assert_eq!(v["covered"].as_u64().unwrap() as usize, covered);
    assert!((v["share_covered"].as_f64().unwrap() - covered as f64 / rows.len() as f64).abs() < 1e-15);
    for r in rows {
        assert!(r["id"].is_string() && r["d"].is_number() && r["b"].is_number());
        assert_eq!(r["covered"] == false, r["reason"].is_string(), "{r}");
    }
    let [lo, hi] = [v["needed"]["d"][0].as_f64().unwrap(), v["needed"]["d"][1].as_f64().unwrap()];
    assert!(lo <= hi && rows.iter().all(|r| (lo..=hi).contains(&r["d"].as_f64().unwrap())));
    let text = String::from_utf8_lossy(&poise(&["cohort", &arm, "--patients", &csv]).stdout).to_string();
    assert!(text.starts_with("Cohort: ") && text.contains("DMD01"), "{text}");
    // A column of another name is said to be unread; two columns for one field are refused.
    let odd = dir.join("odd.csv");
    std::fs::write(&odd, "id,sex,body mass (kg),forarm (mm),upper arm (mm)\n1,m,40,250,260\n1,f,45,240,250\n").unwrap();
    let v = json_of(&poise(&["cohort", &arm, "--patients", odd.to_str().unwrap(), "--json"]));
    let notes: Vec<&str> = v["notes"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
    assert!(notes.iter().any(|n| n.contains("forarm")) && notes.iter().any(|n| n.contains("id `1`")), "{notes:?}");
    std::fs::write(&odd, "id,sex,body mass (kg),upper arm (mm),upper arm (mm)\n1,m,40,250,260\n").unwrap();
    assert_refused(&["cohort", &arm, "--patients", odd.to_str().unwrap()], "two columns");
    let bad = dir.join("bad.csv");
    // A weight of 40 without a unit can only be kg (40 g is no person): taken and said; one
    // of 40 beside one of 40000 leaves a doubt: refused by name.
    std::fs::write(&bad, "id,sex,weight\n1,m,40\n").unwrap();
    let v = json_of(&poise(&["cohort", &arm, "--patients", bad.to_str().unwrap(), "--json"]));
    assert_eq!(v["units_assumed"][0]["unit"], "kg", "{v}");
    std::fs::write(&bad, "id,sex,weight\n1,m,40\n2,m,40000\n").unwrap();
    assert_refused(&["cohort", &arm, "--patients", bad.to_str().unwrap()], "no unit");
    assert_refused(&["cohort", &arm, "--patients", dir.join("none.csv").to_str().unwrap()], "none.csv");
}
