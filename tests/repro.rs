//! The reproducers found from outside, each replayed with the answer it must give
//! (`tests/fuzz-corpus/repro/DATE/cases.json`, copied as the trial wrote it), and the tables of
//! the seams issue (37 §1) under every spelling people write: the same answer, or a clear
//! refusal that names the column and how to say its unit.

#![allow(clippy::unwrap_used, clippy::panic)]

use crate::support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;
use support::shared_data::shared_data;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn poise(args: &[String]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_poise")).current_dir(root()).args(args).output().expect("run poise")
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("poise-repro-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Keys that say how a table was read (its lines left out, units taken, columns not read) and
/// where it came from: two spellings of one table differ there and nowhere else.
const HOW_READ: &[&str] = &[
    "units_assumed",
    "rows_skipped",
    "rows_skipped_count",
    "left_out",
    "left_out_count",
    "notes",
    "source",
    "catalogue",
    "written",
];

fn strip(v: &mut Value) {
    match v {
        Value::Object(m) => {
            for k in HOW_READ {
                m.remove(*k);
            }
            m.values_mut().for_each(strip);
        }
        Value::Array(a) => a.iter_mut().for_each(strip),
        _ => {}
    }
}

/// Equal to a relative 1e-9 in every number, and exactly in everything else.
fn same(a: &Value, b: &Value, at: &str) -> Result<(), String> {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if (x - y).abs() <= 1e-9 * x.abs().max(y.abs()) + 1e-300 {
                Ok(())
            } else {
                Err(format!("{at}: {x} against {y}"))
            }
        }
        (Value::Object(m), Value::Object(n)) => {
            let keys: Vec<&String> = m.keys().chain(n.keys()).collect();
            for k in keys {
                match (m.get(k), n.get(k)) {
                    (Some(x), Some(y)) => same(x, y, &format!("{at}.{k}"))?,
                    _ => return Err(format!("{at}.{k}: in one answer only")),
                }
            }
            Ok(())
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            x.iter().zip(y).enumerate().try_for_each(|(i, (x, y))| same(x, y, &format!("{at}[{i}]")))
        }
        _ if a == b => Ok(()),
        _ => Err(format!("{at}: {a} against {b}")),
    }
}

/// `poise cohort` of the bundled arm support on the patient table `patients`, as JSON.
fn cohort(patients: &str) -> Vec<String> {
    ["cohort", "assets/arm-support.poise.json", "--patients", patients, "--json"]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

fn answer(args: &[String]) -> Value {
    let out = poise(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
    let mut v: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e})"));
    strip(&mut v);
    v
}

fn assert_same(args: &[String], reference: &[String]) {
    let (a, b) = (answer(args), answer(reference));
    if let Err(e) = same(&a, &b, "") {
        panic!("{args:?} and {reference:?} differ: {e}");
    }
}

/// Refused: exit 2, one line on stderr naming each of `needles`.
fn assert_refused(args: &[String], needles: &[&str]) -> String {
    let out = poise(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: not one line: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: the error does not say `{n}`: {err}");
    }
    err
}

/// What a case must give now.
enum Expect {
    /// The same answer as its `same_as`.
    Same,
    /// The same answer as this command.
    SameAs(&'static [&'static str]),
    /// Refused, naming each.
    Refused(&'static [&'static str]),
    /// Refused as a whole; with the extra arguments (a unit the header leaves out), the same
    /// answer as its `same_as`.
    RefusedThenSameWith(&'static [&'static str], &'static [&'static str]),
    /// Exit 0 with this many patients, none left out.
    Patients(u64),
    /// Exits non-zero and writes nothing to the `@tmp/` paths it names.
    WritesNothing,
}

fn expect(tag: &str) -> Expect {
    use Expect::*;
    match tag {
        "u1_fit_band_no_units_relaxation_stretch2.0" | "u1_fit_band_no_units_loading-unloading_rate0.05" => {
            RefusedThenSameWith(&["\"force\" has no unit", "--units force=N"], &["--units", "force=N"])
        }
        "u1_fit_band_german_no_units_row" => {
            RefusedThenSameWith(&["\"Kraft\" has no unit", "--units Kraft=N"], &["--units", "Kraft=N"])
        }
        "u1_fit_band_snake_units_relaxation_stretch2.0"
        | "u1_fit_band_snake_units_loading-unloading_rate0.05"
        | "u1_fit_band_only_extension_without_unit" => Same,
        "g1_grow_case4_set_out_exit1_writes" => WritesNothing,
        "c1_catalogue_unread_column_drops_rows"
        | "c1_catalogue_c0573_stock_column"
        | "p1_cohort_notes_column"
        | "p1_cohort_h0189_height_column"
        | "p4_cohort_upper_arm_m"
        | "p4_cohort_forearm_mm" => Same,
        "c1_catalogue_unread_column_first_empty" => SameAs(&[
            "spring",
            "fit",
            "assets/arm-support.poise.json",
            "--spring",
            "2",
            "--catalogue",
            "@repro/r25_c1_no_finish_column.csv",
            "--json",
        ]),
        "c2_catalogue_two_rate_columns" => Refused(&["two columns give the rate", "k (N/mm)", "rate (N/mm)"]),
        "c3_catalogue_unknown_material" => Refused(&["unobtainium"]),
        "p2_cohort_required_columns_only" => Patients(3),
        "p3_cohort_row_with_two_empty_cells" => Patients(3),
        "p5_patient_segment_masses_above_body" => {
            Refused(&["upper_arm mass 20 kg is not the segment of a 40 kg person"])
        }
        "p6_patient_travel_given_twice" => Refused(&["travel of `d` is given twice"]),
        other => panic!("a reproducer without an expectation: {other} (add it to `expect`)"),
    }
}

fn args_of(v: &Value, repro: &Path, tmp: &Path) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|a| {
            let a = a.as_str().unwrap();
            if let Some(f) = a.strip_prefix("@repro/") {
                repro.join(f).display().to_string()
            } else if let Some(f) = a.strip_prefix("@tmp/") {
                tmp.join(f).display().to_string()
            } else {
                a.to_string()
            }
        })
        .collect()
}

#[test]
fn every_reproducer_gives_its_answer() {
    let dir = root().join("tests/fuzz-corpus/repro");
    let tmp = temp_dir("cases");
    let mut seen = 0;
    for round in std::fs::read_dir(&dir).unwrap() {
        let repro = round.unwrap().path();
        let cases: Value = serde_json::from_str(&std::fs::read_to_string(repro.join("cases.json")).unwrap()).unwrap();
        for case in cases.as_array().unwrap() {
            let tag = case["tag"].as_str().unwrap();
            let args = args_of(&case["args"], &repro, &tmp);
            let same_as = || args_of(&case["same_as"], &repro, &tmp);
            match expect(tag) {
                Expect::Same => assert_same(&args, &same_as()),
                Expect::SameAs(reference) => {
                    let reference: Vec<Value> = reference.iter().map(|s| Value::from(*s)).collect();
                    assert_same(&args, &args_of(&Value::Array(reference), &repro, &tmp));
                }
                Expect::Refused(needles) => {
                    assert_refused(&args, needles);
                }
                Expect::RefusedThenSameWith(needles, extra) => {
                    assert_refused(&args, needles);
                    let mut with = args.clone();
                    with.extend(extra.iter().map(|s| s.to_string()));
                    assert_same(&with, &same_as());
                }
                Expect::Patients(n) => {
                    let out = poise(&args);
                    assert_eq!(out.status.code(), Some(0), "{tag}: {}", String::from_utf8_lossy(&out.stderr));
                    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
                    assert_eq!(v["patients"].as_u64(), Some(n), "{tag}: {v}");
                    assert_eq!(v["left_out"].as_array().map(Vec::len), Some(0), "{tag}: {v}");
                }
                Expect::WritesNothing => {
                    let outs: Vec<PathBuf> =
                        args.iter().filter(|a| a.starts_with(&*tmp.to_string_lossy())).map(PathBuf::from).collect();
                    assert!(!outs.is_empty(), "{tag}: no @tmp path");
                    let out = poise(&args);
                    assert_ne!(out.status.code(), Some(0), "{tag}");
                    for o in &outs {
                        assert!(!o.exists(), "{tag}: {} was written by a command that failed", o.display());
                    }
                }
            }
            seen += 1;
        }
    }
    assert!(seen >= 20, "only {seen} reproducers");
    let _ = std::fs::remove_dir_all(&tmp);
}

/// The bundled VHB 4910 record (stretch to 3.0) under each spelling of its header, its
/// extension in m, cm, mm and in: the same fit to 1e-9, or a refusal naming the column.
#[test]
fn the_tensile_record_under_every_header_spelling_gives_one_fit() {
    let src = std::fs::read(shared_data("vhb4910/loading-unloading_rate0.05_stretch2.0.csv")).unwrap();
    let text = String::from_utf8_lossy(&src);
    // Its rows of numbers, past the header (GBK names) and its unit row.
    let rows: Vec<[f64; 3]> = text
        .lines()
        .filter_map(|l| {
            let v: Vec<f64> = l.split(',').filter_map(|c| c.trim_matches('"').parse().ok()).collect();
            (v.len() == 3).then(|| [v[0], v[1], v[2]])
        })
        .collect();
    assert!(rows.len() > 1000);
    let dir = temp_dir("spellings");
    let write = |name: &str, header: &str, factor: f64| -> String {
        let mut s = format!("{header}\n");
        for r in &rows {
            s.push_str(&format!("{},{},{}\n", r[0], r[1] * factor, r[2]));
        }
        let p = dir.join(name);
        std::fs::write(&p, s).unwrap();
        p.display().to_string()
    };
    let fit = |file: &str, extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> =
            ["fit-band", file, "--length0", "0.08", "--area", "1e-6", "--model", "neo-hookean", "--json"]
                .iter()
                .map(|s| s.to_string())
                .collect();
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let reference = fit(&write("reference.csv", "Time (s),Extension (mm),Force (N)", 1.0), &[]);
    let base = answer(&reference);
    let top = base["stretch_range"][1].as_f64().unwrap();
    assert!((1.9..2.1).contains(&top), "the record stretches to 2: {top}");
    // (header, the extension's factor from mm)
    let spellings: &[(&str, f64)] = &[
        ("Time [s],Extension [mm],Force [N]", 1.0),
        ("Time {s},Extension {mm},Force {N}", 1.0),
        ("time/s,extension/mm,force/N", 1.0),
        ("Time / s,Extension / mm,Force / N", 1.0),
        ("time in s,extension in mm,force in N", 1.0),
        ("time_s,extension_mm,force_n", 1.0),
        ("time-s,extension-mm,force-n", 1.0),
        ("TIME (S),EXTENSION (MM),FORCE (N)", 1.0),
        ("Time (s),Extension (m),Force (N)", 1e-3),
        ("time_s,extension_cm,force_n", 0.1),
        ("Time (s),Extension (in),Force (N)", 1.0 / 25.4),
        ("Time (ms),Extension (mm),Force (kN)", f64::NAN),
    ];
    for (k, (header, factor)) in spellings.iter().enumerate() {
        if factor.is_nan() {
            continue;
        }
        let f = write(&format!("s{k}.csv"), header, *factor);
        assert_same(&fit(&f, &[]), &reference);
    }
    // Time in ms, force in kN: each column rescaled to SI.
    let mut s = String::from("Time (ms),Extension (mm),Force (kN)\n");
    for r in &rows {
        s.push_str(&format!("{},{},{}\n", r[0] * 1e3, r[1], r[2] / 1e3));
    }
    let p = dir.join("ms-kn.csv");
    std::fs::write(&p, s).unwrap();
    assert_same(&fit(&p.display().to_string(), &[]), &reference);
    // No unit on the extension: the one unit that keeps the stretch a band's is taken and said.
    let f = write("bare-x.csv", "time (s),extension,force (N)", 1.0);
    let out = poise(&fit(&f, &[]));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["units_assumed"][0]["unit"], "mm", "{v}");
    assert_same(&fit(&f, &[]), &reference);
    // No unit anywhere: refused, naming the column and both ways to give it; with --units, the fit.
    let f = write("bare.csv", "time,extension,force", 1.0);
    assert_refused(&fit(&f, &[]), &["\"force\" has no unit", "force (N)", "--units force=N"]);
    assert_same(&fit(&f, &["--units", "force=N"]), &reference);
    assert_same(&fit(&f, &["--units", "force=N,extension=mm"]), &reference);
    // A unit that makes the stretch impossible for any elastomer: refused with the limit.
    let f = write("as-m.csv", "Time (s),Extension (m),Force (N)", 1.0);
    assert_refused(&fit(&f, &[]), &["beyond what any elastomer survives", "Dragon Skin"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The bundled cohort with its header as a clinic's spreadsheet writes it (snake_case with the
/// unit at the end): the same coverage.
#[test]
fn the_cohort_with_snake_case_headers_gives_the_same_coverage() {
    let src = std::fs::read_to_string(root().join("assets/patients/sample-cohort.csv")).unwrap();
    let mut lines = src.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap();
    let snake: Vec<String> = header
        .split(',')
        .map(|c| {
            let c = c.trim();
            match c.split_once(" (") {
                Some((name, unit)) => format!("{}_{}", name.replace(' ', "_"), unit.trim_end_matches(')')),
                None => c.replace(' ', "_"),
            }
        })
        .collect();
    let dir = temp_dir("cohort");
    let p = dir.join("snake.csv");
    let body: Vec<&str> = lines.collect();
    std::fs::write(&p, format!("{}\n{}\n", snake.join(","), body.join("\n"))).unwrap();
    assert!(snake.iter().any(|c| c == "body_mass_kg"), "{snake:?}");
    assert_same(&cohort(&p.display().to_string()), &cohort("assets/patients/sample-cohort.csv"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 37 §2: every command with an output file, on a case that fails its own verdict or its
/// input: exit non-zero, the old file as it was, a new path not created, and stderr saying so.
#[test]
fn no_failed_command_writes_its_out() {
    let dir = temp_dir("outs");
    let s = |v: &[&str]| -> Vec<String> { v.iter().map(|a| a.to_string()).collect() };
    let bad_rig = dir.join("bad-rig.csv");
    std::fs::write(&bad_rig, "plane,alpha,x,y,e,w,run\nP1,90,0,0,abc,0,D1\n").unwrap();
    let bad_rig = bad_rig.display().to_string();
    let unknown = root().join("tests/fuzz-corpus/repro/2026-12-25/r25_c3_unknown_material.csv").display().to_string();
    // (command before --out, the output flag, whether the old file may be written over)
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            s(&["grow", "assets/paper1-ex2-case4.poise.json", "--spring", "1", "--set", "bx1=0.3,by1=0,k1=261.6"]),
            "--out",
        ),
        (s(&["solve", "assets/paper1-ex2-case4.poise.json", "--unknowns", "k1"]), "--out"),
        (
            s(&[
                "patient",
                "assets/arm-support.poise.json",
                "--sex",
                "male",
                "--body-mass",
                "40",
                "--travel",
                "d=0:0.001",
            ]),
            "--out",
        ),
        (s(&["identify", &bad_rig, "--fit", "d"]), "--out"),
        (s(&["spring", "fit", "assets/arm-support.poise.json", "--spring", "2", "--catalogue", &unknown]), "--out"),
        (s(&["optimise", "assets/arm-support.poise.json", "--vary", "ay1", "--bounds", "ay1=0.2:0.1"]), "--out"),
        (s(&["report", "--example", "paper1-ex2-case4", "--set", "m2=-1"]), "--out"),
        (s(&["render", "--example", "paper1-ex2-case4", "--set", "m2=-1"]), "--out"),
        (s(&["export", "--example", "paper1-ex2-case4", "--set", "m2=-1"]), "--svg"),
        (s(&["export", "--example", "paper1-ex2-case4", "--set", "m2=-1"]), "--dxf"),
    ];
    for (k, (args, flag)) in cases.iter().enumerate() {
        for old in [true, false] {
            let f = dir.join(format!("out-{k}-{old}"));
            if old {
                std::fs::write(&f, "the old file").unwrap();
            }
            let mut a = args.clone();
            a.extend([flag.to_string(), f.display().to_string()]);
            let out = poise(&a);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_ne!(out.status.code(), Some(0), "{a:?} succeeded: {err}");
            if old {
                assert_eq!(std::fs::read_to_string(&f).unwrap(), "the old file", "{a:?} wrote over its {flag}");
            } else {
                assert!(!f.exists(), "{a:?} wrote its {flag}");
            }
            // A verdict that failed says that nothing was written; bad input says what is wrong.
            if out.status.code() == Some(1) {
                assert!(err.contains("nothing written to"), "{a:?}: {err}");
            }
        }
    }
    // `grow` starts from the balanced design: the example's spring 1 ends where its solve puts
    // B1 (not at the stored starting values, whose k1 = 0 it refused before), and the message
    // says how to set B1 at the joint.
    let out = poise(&s(&["grow", "assets/paper1-ex2-case4.poise.json", "--spring", "1"]));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("(105.88, 26.47) mm") && err.contains("bx1 and by1 are unknowns of"), "{err}");
    assert!(!err.contains("must be positive"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 37 §3: `solve --out` writes the project with its unknowns replaced by the solved values
/// and no longer unknowns, everything else as it was; the written project verifies as stored.
#[test]
fn solve_out_writes_the_solved_project() {
    let dir = temp_dir("solve-out");
    let f = dir.join("solved.poise.json");
    let src = "assets/paper1-ex2-case4.poise.json";
    let out = poise(&[
        "solve".to_string(),
        src.to_string(),
        "--out".to_string(),
        f.display().to_string(),
        "--json".to_string(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["written"], Value::from(f.display().to_string()));
    let before = poise_core::Project::load(&root().join(src)).unwrap();
    let after = poise_core::Project::load(&f).unwrap();
    assert!(after.linkage.unknowns.is_empty());
    let d = after.design().unwrap();
    for (n, x) in v["solution"].as_object().unwrap() {
        let p: poise_core::Param = n.parse().unwrap();
        assert_eq!(d.get(p), x.as_f64().unwrap(), "{n}");
    }
    // Everything but the unknowns' values and list is as it was.
    assert_eq!((after.name.as_str(), after.description.as_str()), (before.name.as_str(), before.description.as_str()));
    let b = before.design().unwrap();
    for (p, x) in b.named_values() {
        if !before.linkage.unknowns.contains(&p.to_string()) {
            assert_eq!(d.get(p), x, "{p}");
        }
    }
    // The written project verifies as stored.
    let out = poise(&["solve".to_string(), f.display().to_string(), "--json".to_string()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "verified");
    let _ = std::fs::remove_dir_all(&dir);
}

/// From the trial of this round: values in another unit than their header's, caught by what a
/// spring or a rig can be.
#[test]
fn values_in_another_unit_than_the_header_are_refused() {
    let dir = temp_dir("units");
    let s = |v: &[&str]| -> Vec<String> { v.iter().map(|a| a.to_string()).collect() };
    // A catalogue of one row under `header`, refused naming `why`.
    let refused_catalogue = |name: &str, header: &str, why: &str| {
        let cat = dir.join(name);
        std::fs::write(&cat, format!("{header}\nP1,0.1601,9.59,264.6,600,1.40,12.6,music-wire\n")).unwrap();
        let c = cat.display().to_string();
        assert_refused(
            &s(&["spring", "fit", "assets/arm-support.poise.json", "--spring", "2", "--catalogue", &c]),
            &[why],
        );
    };
    // Lengths in mm under a header saying m: the row left out, named.
    refused_catalogue(
        "m.csv",
        "part,k (N/mm),F_i (N),L_f (m),L_max (m),d (mm),OD (mm),material",
        "beyond any stock extension spring",
    );
    // A wire diameter in mm under a header saying in: no coil is wound so.
    refused_catalogue(
        "od.csv",
        "part,k (N/mm),F_i (N),L_f (mm),L_max (mm),d (in),OD (mm),material",
        "not larger than its wire",
    );
    // Rig forces in N under a header saying kN.
    let src = std::fs::read_to_string(root().join("assets/rig-sample-paper-states.csv")).unwrap();
    let rig = dir.join("kn.csv");
    assert!(src.contains("text,text,N,N"));
    std::fs::write(&rig, src.replacen("text,text,N,N", "text,text,kN,kN", 1)).unwrap();
    assert_refused(&s(&["compare", &rig.display().to_string()]), &["beyond what the rig's scales read"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A German clinic's spreadsheet export of the sample cohort: `;` delimiter, decimal commas,
/// German headers (`Nr`, `Geschlecht`, `Körpergewicht (kg)`, `Oberarm (mm)`, `Unterarm (mm)`,
/// `Hand (mm)`, …) and `m`/`w`: the same coverage as the bundled table.
#[test]
fn the_cohort_as_a_german_clinic_exports_it_gives_the_same_coverage() {
    let src = std::fs::read_to_string(root().join("assets/patients/sample-cohort.csv")).unwrap();
    let mut lines = src.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap();
    let german: Vec<&str> = header
        .split(',')
        .map(|c| match c.trim() {
            "id" => "Nr",
            "sex" => "Geschlecht",
            "body mass (kg)" => "Körpergewicht (kg)",
            "upper arm (mm)" => "Oberarm (mm)",
            "forearm (mm)" => "Unterarm (mm)",
            "hand (mm)" => "Hand (mm)",
            other => other,
        })
        .collect();
    assert!(german.contains(&"Körpergewicht (kg)") && german.contains(&"Unterarm (mm)"), "{german:?}");
    let rows: Vec<String> = lines
        .map(|l| {
            l.split(',')
                .map(|c| match c {
                    "f" => "w".to_string(),
                    c => c.replace('.', ","),
                })
                .collect::<Vec<_>>()
                .join(";")
        })
        .collect();
    let dir = temp_dir("cohort-de");
    let p = dir.join("kohorte.csv");
    std::fs::write(&p, format!("{}\n{}\n", german.join(";"), rows.join("\n"))).unwrap();
    assert_same(&cohort(&p.display().to_string()), &cohort("assets/patients/sample-cohort.csv"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A band's geometry in the wrong unit (`--length0 80` for 80 mm, `--area 10` for 10 mm²) is
/// refused by name with the metres it meant, before the record is read against it.
#[test]
fn a_band_geometry_in_millimetres_is_refused_with_the_metres_it_meant() {
    let rec = shared_data("vhb4910/loading-unloading_rate0.05_stretch2.0.csv").display().to_string();
    let args = |l: &str, a: &str| -> Vec<String> {
        ["fit-band", rec.as_str(), "--length0", l, "--area", a, "--json"].iter().map(|s| s.to_string()).collect()
    };
    assert_refused(&args("80", "1e-5"), &["the unloaded length 80 is not a band's", "80 mm is 0.08"]);
    assert_refused(&args("0.08", "10"), &["the cross-section 10 is not a band's", "10 mm² is 0.00001"]);
}

/// `solve` on an arm-support project that names no unknowns and is off balance (an identified
/// prototype, say) points to the arm's own parameters, not the linkage's it is drawn as.
#[test]
fn solve_on_an_unbalanced_arm_support_names_the_arm_parameters() {
    let args: Vec<String> =
        ["solve", "assets/arm-support.poise.json", "--set", "k2=450"].iter().map(|s| s.to_string()).collect();
    assert_refused(&args, &["arm-support project", "poise arm FILE --solve d,b"]);
}

/// A clinic's table with no units in its header: where only one unit puts every value in a
/// person's range (kg, not g; mm, cm or m), it is taken and said (`units_assumed`), and the
/// coverage is that of the same table with its units written; where the values leave a doubt
/// (a column mixing cm and mm), refused naming the column.
#[test]
fn a_cohort_without_units_takes_the_only_plausible_ones_and_says_so() {
    let dir = temp_dir("cohort-nounits");
    let bare = dir.join("bare.csv");
    let cm = dir.join("cm.csv");
    let with = dir.join("with.csv");
    let mixed = dir.join("mixed.csv");
    std::fs::write(&bare, "id,sex,body mass,upper arm,forearm\nP1,m,30,250,210\nP2,f,28,240,200\n").unwrap();
    std::fs::write(&cm, "id,sex,body mass,upper arm,forearm\nP1,m,30,25,21\nP2,f,28,24,20\n").unwrap();
    std::fs::write(&with, "id,sex,body mass (kg),upper arm (mm),forearm (mm)\nP1,m,30,250,210\nP2,f,28,240,200\n")
        .unwrap();
    std::fs::write(&mixed, "id,sex,body mass (kg),upper arm,forearm (mm)\nP1,m,30,25,210\nP2,f,28,240,200\n").unwrap();
    let cohort = |f: &std::path::Path| cohort(&f.display().to_string());
    // As written (answer() strips how a table was read, units_assumed among it).
    let raw = |f: &std::path::Path| -> Value {
        let out = poise(&cohort(f));
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let v = answer(&cohort(&bare));
    let units: Vec<(String, String)> = raw(&bare)["units_assumed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|u| (u["column"].as_str().unwrap().to_string(), u["unit"].as_str().unwrap().to_string()))
        .collect();
    assert_eq!(
        units,
        [("body mass", "kg"), ("upper arm", "mm"), ("forearm", "mm")]
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .to_vec()
    );
    let c = answer(&cohort(&cm));
    assert_eq!(raw(&cm)["units_assumed"][1]["unit"], "cm");
    same(&c["rows"], &v["rows"], "rows").unwrap_or_else(|e| panic!("25 cm is 250 mm: {e}"));
    let w = answer(&cohort(&with));
    same(&w["rows"], &v["rows"], "rows").unwrap();
    assert_eq!(raw(&with)["units_assumed"].as_array().map_or(0, Vec::len), 0);
    assert_refused(&cohort(&mixed), &["\"upper arm\" has no unit", "--units"]);
    let _ = std::fs::remove_dir_all(&dir);
}
