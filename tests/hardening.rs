//! Issue 10: no panic, hang or NaN on any input; magnitudes checked at the edge with messages
//! that name the input; decimal-comma exports of every locale; odd files refused before reading.

#![allow(clippy::unwrap_used, clippy::panic)]

use std::process::{Command, Output};

use poise_core::bands::{
    characterise::{BandFitOptions, characterise},
    hyperelastic::Model,
    record::{BandGeometry, ColumnChoice, TensileRecord},
};
use poise_core::io::import::{ImportOptions, Quantity, import_reader};

fn poise(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_poise"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .args(args)
        .output()
        .expect("run poise")
}

fn refused(args: &[&str], needles: &[&str]) {
    let out = poise(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in: {err}");
    }
}

#[test]
fn extreme_values_are_refused_with_their_name() {
    refused(&["energy", "--example", "paper1-ex2-case1", "--set", "m2=1e308", "--json"], &["m2", "1e308", "mass"]);
    refused(&["energy", "--example", "paper1-ex2-case1", "--set", "sx2=-1e308"], &["sx2", "length"]);
    refused(&["energy", "--example", "paper1-ex2-case1", "--set", "L2=-0.3"], &["L2", "cannot be negative"]);
    refused(&["energy", "--example", "paper1-ex2-case1", "--set", "m3=-2"], &["m3", "cannot be negative"]);
    refused(&["arm", "--set", "f=1e308"], &["f = 1e308", "ratio"]);
    refused(&["arm", "assets/arm-support.poise.json", "--set", "m1=-1"], &["m1", "cannot be negative"]);
    refused(&["arm", "assets/arm-support.poise.json", "--lift-error", "1e308,1"], &["--lift-error", "force"]);
    refused(&["arm", "assets/arm-support.poise.json", "--masses", "1e308,1"], &["--masses", "mass"]);
    refused(&["ideal", "assets/arm-support.poise.json", "--phi1", "90", "--phi3", "30", "--ms", "1e308"], &["--ms"]);
    // A negative number after a flag is its value, not a flag.
    refused(
        &["ideal", "assets/arm-support.poise.json", "--phi1", "90", "--phi3", "30", "--ms", "-1"],
        &["--ms", "cannot be negative"],
    );
    refused(&["subdivide", "--p", "0,0", "--q", "0.3,0.1", "--k", "1e308", "--scheme", "v"], &["--k", "stiffness"]);
    refused(
        &["subdivide", "--p", "0,0", "--q", "0.3,0.1", "--k", "400", "--scheme", "v", "--offset", "1e308"],
        &["offset"],
    );
    refused(
        &["subdivide", "--p", "0,0", "--q", "0.3,0.1", "--k", "400", "--scheme", "v", "--offset", "-0.04"],
        &["--offset", "negative"],
    );
    refused(
        &["subdivide", "--p", "0,0", "--q", "0.3,0.1", "--k", "400", "--scheme", "hollow", "--radius", "1e308"],
        &["radius"],
    );
}

#[test]
fn subdivision_levels_are_counted_before_they_are_built() {
    for (scheme, n) in [("parallel-v", 20), ("x", 20), ("hollow", 20), ("v", 1000), ("serial", 5000)] {
        let list = vec![scheme; n].join(",");
        refused(&["subdivide", "--p", "0,0", "--q", "0.3,0.1", "--k", "400", "--scheme", &list], &["too many"]);
    }
}

#[test]
fn messages_say_one_thing() {
    let out = poise(&["arm", "--set", "zz=1"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("`zz` is not an arm-support parameter (expected one of f, k, b"), "{err}");
    assert_eq!(err.matches("not a").count(), 1, "{err}");
    let out = poise(&["arm", "assets/arm-support.poise.json", "--solve", "m1", "--equation", "middle"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("arm support:") && !err.contains("fit:"), "{err}");
}

#[test]
fn unknown_words_fifos_and_devices() {
    let out = poise(&["frobnicate"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("unknown command or file `frobnicate`") && err.contains("solve"), "{err}");
    refused(&["energy", "/dev/zero"], &["not a regular file"]);
    let dir = std::env::temp_dir().join(format!("poise-fifo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("p.poise.json");
    if Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()) {
        let f = fifo.to_str().unwrap();
        refused(&["energy", f], &["not a regular file"]);
        refused(&["compare", f], &["not a regular file"]);
        let out = poise(&[f]);
        assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn rig_errors_name_the_file_line_and_column() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/rig-sample-raw.csv")).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    let last = lines.len() - 1;
    let cut = &lines[last][..lines[last].rfind(',').unwrap() + 1];
    lines[last] = cut;
    let dir = std::env::temp_dir().join(format!("poise-rig-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("cut.csv");
    std::fs::write(&f, lines.join("\n")).unwrap();
    let out = poise(&["compare", f.to_str().unwrap(), "--json"]);
    let err = String::from_utf8_lossy(&out.stderr);
    // Either the short row is skipped and reported, or it is named by line and column.
    if out.status.code() == Some(2) {
        assert!(
            err.contains("cut.csv") && err.contains(&format!("line {}", last + 1)) && err.contains("column"),
            "{err}"
        );
    } else {
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["rows_skipped"][0], serde_json::json!(last + 1), "{v}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The same small record in each locale's export shape.
fn locales() -> Vec<(&'static str, String)> {
    let rows = [(0.0, 0.0, 0.0), (0.02, 0.16, 0.0016), (0.04, 1234.5, 0.0033), (0.06, 0.48, 0.0051)];
    let fmt = |v: f64, comma: bool, thousands: &str| {
        let point = if comma { "," } else { "." };
        let int = v.trunc() as i64;
        let frac = &format!("{:.4}", v.fract())[2..];
        if v >= 1000.0 {
            format!("{}{thousands}{:03}{point}{frac}", int / 1000, int % 1000)
        } else {
            format!("{int}{point}{frac}")
        }
    };
    let table = |head: &str, units: Option<&str>, delim: &str, comma: bool, thousands: &str, quote: bool| {
        let mut t = String::from(head);
        t.push('\n');
        if let Some(u) = units {
            t.push_str(u);
            t.push('\n');
        }
        for (a, b, c) in rows {
            let cells: Vec<String> = [a, b, c]
                .iter()
                .map(|v| {
                    let s = fmt(*v, comma, thousands);
                    if quote { format!("\"{s}\"") } else { s }
                })
                .collect();
            t.push_str(&cells.join(delim));
            t.push('\n');
        }
        t
    };
    vec![
        ("english csv", table("Time,Extension,Force", Some("s,mm,N"), ",", false, "", false)),
        ("english quoted thousands", table("Time,Extension,Force", Some("s,mm,N"), ",", false, ",", true)),
        ("german semicolon", table("Zeit;Weg;Kraft", Some("s;mm;N"), ";", true, ".", false)),
        ("german units in brackets", table("Zeit [s];Weg [mm];Kraft [N]", None, ";", true, "", false)),
        ("german tab", table("Zeit (s)\tDehnweg (mm)\tKraft (N)", None, "\t", true, "", false)),
        ("french", table("Temps;Déplacement;Force", Some("s;mm;N"), ";", true, " ", false)),
        ("french allongement", table("Temps (s);Allongement (mm);Effort (N)", None, ";", true, "\u{a0}", false)),
        ("spanish", table("Tiempo;Desplazamiento;Fuerza", Some("s;mm;N"), ";", true, ".", false)),
        ("italian", table("Tempo;Spostamento;Forza", Some("s;mm;N"), ";", true, ".", false)),
        ("dutch", table("Tijd;Verplaatsing;Kracht", Some("s;mm;N"), ";", true, ".", false)),
        ("swedish", table("Tid;Förlängning;Kraft", Some("s;mm;N"), ";", true, " ", false)),
        ("polish", table("Czas;Przemieszczenie;Siła", Some("s;mm;N"), ";", true, " ", false)),
        ("russian", table("Время, с;Перемещение, мм;Сила, Н", None, ";", true, " ", false)),
        ("swiss", table("Zeit;Weg;Kraft", Some("s;mm;N"), ";", false, "'", false)),
        ("slash units", table("Zeit / s;Weg / mm;Kraft / N", None, ";", true, "", false)),
        ("chinese", table("时间,位移,力", Some("(s),(mm),(N)"), ",", false, "", true)),
    ]
}

#[test]
fn every_locale_export_reads_the_same_numbers() {
    for (name, text) in locales() {
        let t =
            import_reader(text.as_bytes(), &ImportOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        assert_eq!(t.rows(), 4, "{name}: {text}");
        let q: Vec<Quantity> = t.columns.iter().map(|c| c.quantity).collect();
        assert_eq!(q, vec![Quantity::Time, Quantity::Extension, Quantity::Force], "{name}: {}", t.describe_columns());
        let x = &t.columns[1].values;
        assert!((x[1] - 0.16e-3).abs() < 1e-12, "{name}: {x:?}");
        assert!((x[2] - 1.2345).abs() < 1e-9, "{name}: thousands: {x:?}");
        assert!((t.columns[2].values[3] - 0.0051).abs() < 1e-12, "{name}");
        assert!((t.columns[0].values[2] - 0.04).abs() < 1e-12, "{name}");
    }
}

#[test]
fn the_issue_decimal_comma_export_and_its_columns_by_index() {
    let text = "Time;Extension;Force\ns;mm;N\n0,0200;0,1600;0,00160\n0,0400;0,3200;0,00330\n0,0600;0,4800;0,00510\n";
    let t = import_reader(text.as_bytes(), &ImportOptions::default()).unwrap();
    assert!(t.decimal_comma && t.delimiter == ';');
    let rec = TensileRecord::from_table(&t, &poise_app::cli::parse::column_choice("0,1,2").unwrap(), 0.08).unwrap();
    assert_eq!(rec.time_s, vec![0.02, 0.04, 0.06]);
    assert!((rec.length_m[1] - (0.08 + 0.32e-3)).abs() < 1e-15);
    assert_eq!(rec.force_n[2], 0.0051);
}

#[test]
fn missing_columns_are_named_with_what_was_seen() {
    let text = "a;b;c\n1;2;3\n2;3;4\n3;4;5\n4;5;6\n";
    let t = import_reader(text.as_bytes(), &ImportOptions::default()).unwrap();
    let e = TensileRecord::from_table(&t, &ColumnChoice::default(), 0.08).unwrap_err().to_string();
    assert!(e.contains("no time column") && e.contains("0 \"a\" (no unit, other)"), "{e}");
}

fn record(points: usize, force: impl Fn(f64) -> f64) -> TensileRecord {
    let mut r = TensileRecord::default();
    for i in 0..points {
        let s = i as f64 / (points - 1) as f64;
        let l = 0.08 * (1.0 + 2.0 * (std::f64::consts::PI * s).sin());
        r.time_s.push(i as f64 * 0.1);
        r.length_m.push(l);
        r.force_n.push(force(l / 0.08));
    }
    r
}

#[test]
fn fits_never_report_a_non_finite_number() {
    let geo = BandGeometry { length0_m: 0.08, area_m2: 1e-6, strands: 1 };
    let cases: Vec<(&str, TensileRecord)> = vec![
        ("constant force", record(400, |_| 1.0)),
        ("subnormal forces", record(400, |l| 1e-320 * l)),
        ("one huge force", {
            let mut r = record(400, |l| 0.1 * (l - 1.0 / (l * l)));
            r.force_n[100] = 1e300;
            r
        }),
        ("zero force", record(400, |_| 0.0)),
        ("time backwards", {
            let mut r = record(400, |l| 0.1 * (l - 1.0 / (l * l)));
            r.time_s.reverse();
            r
        }),
    ];
    for (name, rec) in cases {
        for model in Model::ALL {
            if let Ok(c) = characterise(&rec, &geo, &BandFitOptions { model, ..Default::default() }) {
                poise_core::finite::check(&c, name).unwrap_or_else(|e| panic!("{name} {model:?}: {e}"));
            }
        }
    }
    // Gent on stretches far beyond its usual bound: no crossed bounds.
    let rec = record(400, |l| 1e3 * (l - 1.0 / (l * l)));
    let far = TensileRecord { length_m: rec.length_m.iter().map(|l| l * 20.0).collect(), ..rec };
    let _ = characterise(&far, &geo, &BandFitOptions { model: Model::Gent, ..Default::default() });
    let e = characterise(&record(400, |_| 0.0), &geo, &BandFitOptions::default()).unwrap_err().to_string();
    assert!(e.contains("can be fitted") && e.contains("with a force at or below"), "{e}");
}

#[test]
fn long_chains_solve() {
    use poise_core::math::rng::Rng;
    for links in [8, 32] {
        let (d, unknowns) = poise_core::linkage::synth::world_spring_chain(links, &mut Rng::new(links as u64)).unwrap();
        let r = d.solve(&unknowns, &poise_core::SolveOptions::default()).unwrap();
        assert_eq!(r.unknowns.len(), 4 * (links - 1) - 1);
        assert!(r.max_residual.is_finite() && r.energy.energy_spread.is_finite());
        // The reported equations come in the model's order.
        let names: Vec<String> =
            poise_core::DesignEquations::derive(d.linkage()).equations().iter().map(|e| e.name()).collect();
        let pos: Vec<usize> = r.inconsistent.iter().map(|n| names.iter().position(|m| m == n).unwrap()).collect();
        assert!(pos.windows(2).all(|w| w[0] < w[1]), "{pos:?}");
    }
}

/// `poise render` on a headless machine without a runtime directory prints only what it wrote.
#[test]
fn render_without_a_runtime_directory_says_nothing_stray() {
    let dir = std::env::temp_dir().join(format!("poise-render-quiet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("editor.png");
    let o = Command::new(env!("CARGO_BIN_EXE_poise"))
        .args(["render", "--panel", "editor", "--size", "320x240", "--out", out.to_str().unwrap()])
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("NODEVICE_SELECT")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(!err.contains("XDG_RUNTIME_DIR"), "{err}");
    assert!(out.is_file());
    let _ = std::fs::remove_dir_all(&dir);
}
