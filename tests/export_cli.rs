//! The contracts of `poise export`, `poise bom` and `poise report` (issue 16), and the report in
//! a real browser: headless Chromium loads it, its DOM has every section, it prints to a PDF and
//! its screenshot is not blank.

#![allow(clippy::unwrap_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn poise(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_poise")).args(args).output().expect("poise runs")
}

fn ok(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("poise-export-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn rig() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/rig-sample-raw.csv").display().to_string()
}

#[test]
fn export_writes_svg_dxf_and_part_sheets() {
    let (svg, dxf, parts) = (temp("arm.svg"), temp("arm.dxf"), temp("parts"));
    let v = ok(&poise(&[
        "export",
        "--example",
        "arm-support",
        "--svg",
        svg.to_str().unwrap(),
        "--dxf",
        dxf.to_str().unwrap(),
        "--parts",
        parts.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(v["physical_springs"], 8);
    assert_eq!(v["parts"], 2);
    assert_eq!(v["written"].as_array().unwrap().len(), 4);
    assert_eq!(v["pose_deg"], serde_json::json!([0.0, 90.0]));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("viewBox") && text.contains("mm\""));
    let d = dxf::Drawing::load_file(&dxf).unwrap();
    assert!(d.entities().count() > 50);
    assert_eq!(std::fs::read_dir(&parts).unwrap().count(), 2);
    // Another pose.
    let v = ok(&poise(&[
        "export",
        "--example",
        "arm-support",
        "--svg",
        svg.to_str().unwrap(),
        "--pose",
        "20,60",
        "--json",
    ]));
    let pose: Vec<f64> = v["pose_deg"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!((pose[0] - 20.0).abs() < 1e-9 && (pose[1] - 60.0).abs() < 1e-9, "{pose:?}");
    for (args, says) in [
        (vec!["export", "--example", "arm-support"], "name what to write"),
        (
            vec!["export", "--example", "arm-support", "--svg", "x.svg", "--pose", "10"],
            "1 angles for a linkage with 2 joints",
        ),
        (vec!["export", "--example", "arm-support", "--svg", "x.svg", "--pose", "a,b"], "not an angle"),
        (
            vec!["export", "--example", "arm-support", "--svg", "/nonexistent-dir/x.svg"],
            "writing /nonexistent-dir/x.svg",
        ),
    ] {
        let out = poise(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn bom_json_and_csv_contract() {
    let v = ok(&poise(&["bom", "--example", "arm-support", "--json"]));
    let springs = v["springs"].as_array().unwrap();
    assert_eq!(springs.len(), 8);
    for s in springs {
        for f in [
            "spring",
            "leaf",
            "material",
            "bands",
            "k_n_per_m",
            "unloaded_length_m",
            "mount_length_m",
            "stretch_range",
            "in_range",
            "p_body",
            "p_local_m",
            "q_body",
            "q_local_m",
        ] {
            assert!(s.get(f).is_some(), "field {f} in {s}");
        }
        assert!(s["k_n_per_m"].as_f64().unwrap() > 0.0 && s["mount_length_m"].as_f64().unwrap() > 0.0);
    }
    let parts = v["parts"].as_array().unwrap();
    assert_eq!(parts.len(), 2);
    for p in parts {
        assert!(p["body"].is_string() && p["kind"].is_string() && p["holes"].as_u64().unwrap() >= 1);
    }
    let out = poise(&["bom", "--example", "arm-support", "--csv"]);
    assert!(out.status.success());
    let csv = String::from_utf8(out.stdout).unwrap();
    assert_eq!(csv.lines().count(), 9);
    assert!(csv.lines().nth(1).unwrap().starts_with("1,1,,"));
    let text = String::from_utf8(poise(&["bom", "--example", "arm-support"]).stdout).unwrap();
    assert!(text.contains("Cut list: 8 physical springs, 2 parts") && !text.contains("-0.0"), "{text}");
}

const FLAGS: [&str; 8] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
];

fn chromium() -> PathBuf {
    for c in ["/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"] {
        if Path::new(c).exists() {
            return PathBuf::from(c);
        }
    }
    panic!("the report's browser test needs Chromium (Debian package `chromium`; tests/run installs it)");
}

fn browse(args: &[String]) -> std::process::Output {
    let profile = temp(&format!("chromium-profile-{}", args.len()));
    let mut c = Command::new(chromium());
    c.args(FLAGS).arg(format!("--user-data-dir={}", profile.display())).args(args);
    c.output().expect("chromium runs")
}

/// `poise report` with the rig comparison, an identification and a tolerance analysis: the file
/// is self-contained (no external references), and in headless Chromium its DOM has every
/// section's heading, it prints to an A4 PDF, and its screenshot has content (kept at
/// `$TMPDIR/poise-export-cli-PID/report.png` to look at).
#[test]
fn the_report_renders_in_a_real_browser() {
    let html = temp("report.html");
    let v = ok(&poise(&[
        "report",
        "--example",
        "arm-support",
        "--rig",
        &rig(),
        "--identify",
        "d,k",
        "--tolerances",
        "k1=5%,ax1=0.001",
        "--payload",
        "0:1.5:0.5",
        "--out",
        html.to_str().unwrap(),
        "--json",
    ]));
    let sections: Vec<&str> = v["sections"].as_array().unwrap().iter().map(|s| s.as_str().unwrap()).collect();
    let all: Vec<&str> = poise_core::export::report::SECTIONS.into_iter().filter(|s| *s != "Patient").collect();
    assert_eq!(sections, all, "every section but the patient's (the project is fitted to none)");
    let text = std::fs::read_to_string(&html).unwrap();
    for external in ["<script", "<link", "src=\"http", "href=\"http", "url(http", "@import"] {
        assert!(!text.contains(external), "the report refers outside itself: {external}");
    }
    assert!(text.matches("<svg").count() >= 8, "figures inline as SVG");
    let url = format!("file://{}", html.display());
    let dom = browse(&["--dump-dom".into(), url.clone()]);
    let dom = String::from_utf8_lossy(&dom.stdout);
    for s in all {
        assert!(dom.contains(&format!("<h2>{s}</h2>")), "the rendered DOM lacks the section {s}");
    }
    let pdf = temp("report.pdf");
    let out = browse(&[format!("--print-to-pdf={}", pdf.display()), "--no-pdf-header-footer".into(), url.clone()]);
    let bytes =
        std::fs::read(&pdf).unwrap_or_else(|e| panic!("no PDF ({e}): {}", String::from_utf8_lossy(&out.stderr)));
    assert!(bytes.starts_with(b"%PDF") && bytes.len() > 20_000, "{} bytes", bytes.len());
    // A4 pages: every MediaBox is 595 × 842 points (210 × 297 mm), to a point.
    let pdf_text = String::from_utf8_lossy(&bytes);
    let boxes: Vec<Vec<f64>> = pdf_text
        .split("/MediaBox [")
        .skip(1)
        .map(|r| r.split(']').next().unwrap().split_whitespace().map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(boxes.len() >= 2, "several pages: {boxes:?}");
    for b in &boxes {
        assert!((b[2] - 595.0).abs() < 1.0 && (b[3] - 842.0).abs() < 1.0, "A4 pages: {b:?}");
    }
    let png = temp("report.png");
    let out = browse(&[format!("--screenshot={}", png.display()), "--window-size=1000,1400".into(), url]);
    let img = image::open(&png)
        .unwrap_or_else(|e| panic!("no screenshot ({e}): {}", String::from_utf8_lossy(&out.stderr)))
        .to_rgb8();
    let inked = img.pixels().filter(|p| p.0.iter().any(|c| *c < 200)).count();
    assert!(inked * 50 > (img.width() * img.height()) as usize, "the page is blank ({inked} inked pixels)");
}

/// What ezdxf (the default, strict reader) says of a DXF file: audit errors, entity counts per
/// layer and type, header extents, the entities' bounding box without and with text (mm).
const EZDXF_CHECK: &str = r#"
import json, sys, ezdxf
from ezdxf import bbox
doc = ezdxf.readfile(sys.argv[1])
audit = doc.audit()
msp = doc.modelspace()
counts = {}
for e in msp:
    key = e.dxf.layer + "/" + e.dxftype()
    counts[key] = counts.get(key, 0) + 1
geo = bbox.extents([e for e in msp if e.dxftype() != "TEXT"])
print(json.dumps({
    "version": doc.dxfversion,
    "errors": [str(e.message) for e in audit.errors],
    "counts": counts,
    "extmin": list(doc.header["$EXTMIN"])[:2],
    "extmax": list(doc.header["$EXTMAX"])[:2],
    "geometry": [list(geo.extmin)[:2], list(geo.extmax)[:2]],
    "layers": sorted(l.dxf.name for l in doc.layers),
}))
"#;

/// Every DXF Poise writes (the drawings of the bundled projects and each part's sheet) opens in
/// two independent strict readers (issue 21 §4): ezdxf's `readfile` with an `audit()` that finds
/// no error, its entities and layers as written (counted against the `dxf` crate's reading); and
/// LibreCAD's `dxf2pdf`, which prints it on the ISO sheet the header names, at 1:1, the inked
/// area the size of the drawing's entities (the same sheet the SVG draws).
#[test]
fn every_dxf_opens_in_ezdxf_and_librecad() {
    use dxf::entities::EntityType;
    let dir = temp("dxf-readers");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut files = Vec::new();
    for ex in ["arm-support", "paper1-ex2-case1", "paper1-ex2-case4"] {
        let (d, parts) = (dir.join(format!("{ex}.dxf")), dir.join(format!("{ex}-parts")));
        let v = ok(&poise(&[
            "export",
            "--example",
            ex,
            "--dxf",
            d.to_str().unwrap(),
            "--parts",
            parts.to_str().unwrap(),
            "--json",
        ]));
        assert_eq!(v["verification"]["verdict"], "balanced");
        files.push(d);
        for e in std::fs::read_dir(&parts).unwrap() {
            files.push(e.unwrap().path());
        }
    }
    // The arm support with a steel spring behind a 10 mm pulley: its wire, pulley and spring
    // on their own layers.
    let steel = dir.join("steel.poise.json");
    let fit = poise(&[
        "spring",
        "fit",
        "--example",
        "arm-support",
        "--spring",
        "1",
        "--pulley-radius",
        "0.01",
        "--out",
        steel.to_str().unwrap(),
    ]);
    assert!(fit.status.success(), "{}", String::from_utf8_lossy(&fit.stderr));
    let (d, svg) = (dir.join("steel.dxf"), dir.join("steel.svg"));
    ok(&poise(&[
        "export",
        steel.to_str().unwrap(),
        "--dxf",
        d.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--json",
    ]));
    let drawn = std::fs::read_to_string(&svg).unwrap();
    assert!(drawn.contains("id=\"steel-springs\"") && drawn.contains("data-spring=\"1\""), "no steel spring drawn");
    let steel_dxf = d.clone();
    files.push(d);
    assert!(files.len() >= 5, "{files:?}");
    for f in &files {
        let out = Command::new("python3").args(["-c", EZDXF_CHECK, f.to_str().unwrap()]).output().expect("python3");
        assert!(
            out.status.success(),
            "ezdxf cannot read {} (tests/run installs ezdxf): {}",
            f.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["version"], "AC1009", "{}", f.display());
        assert_eq!(v["errors"], serde_json::json!([]), "{}: audit", f.display());
        // The same entities, layer by layer, as the dxf crate reads them.
        let d = dxf::Drawing::load_file(f).unwrap();
        let mut counts = std::collections::BTreeMap::<String, u64>::new();
        for e in d.entities() {
            let kind = match &e.specific {
                EntityType::Line(_) => "LINE",
                EntityType::Circle(_) => "CIRCLE",
                EntityType::Arc(_) => "ARC",
                EntityType::Text(_) => "TEXT",
                EntityType::Polyline(_) => "POLYLINE",
                other => panic!("unexpected entity {other:?}"),
            };
            *counts.entry(format!("{}/{kind}", e.common.layer)).or_default() += 1;
        }
        let theirs: std::collections::BTreeMap<String, u64> =
            v["counts"].as_object().unwrap().iter().map(|(k, n)| (k.clone(), n.as_u64().unwrap())).collect();
        assert_eq!(theirs, counts, "{}", f.display());
        for (name, _) in poise_core::export::dxf::LAYERS {
            assert!(v["layers"].as_array().unwrap().iter().any(|l| l == name), "{}: layer {name}", f.display());
        }
        if *f == steel_dxf {
            for key in ["WIRES/CIRCLE", "WIRES/LINE", "STEEL_SPRINGS/LINE", "STEEL_SPRINGS/CIRCLE"] {
                assert!(counts.get(key).is_some_and(|n| *n > 0), "{key} in {counts:?}");
            }
        }
        // The header's extents hold every entity.
        let (lo, hi) = (&v["extmin"], &v["extmax"]);
        let g = &v["geometry"];
        for k in 0..2 {
            assert!(lo[k].as_f64().unwrap() <= g[0][k].as_f64().unwrap() + 1e-6, "{}", f.display());
            assert!(hi[k].as_f64().unwrap() >= g[1][k].as_f64().unwrap() - 1e-6, "{}", f.display());
        }
    }
    // LibreCAD prints the drawing on its ISO sheet at 1:1.
    for f in files.iter().filter(|f| f.extension().is_some_and(|e| e == "dxf")).take(4) {
        let pdf = f.with_extension("pdf");
        let out = Command::new("librecad")
            .args(["dxf2pdf", "-o", pdf.to_str().unwrap(), f.to_str().unwrap()])
            .env("QT_QPA_PLATFORM", "offscreen")
            .output()
            .expect("LibreCAD (Debian package `librecad`; tests/run installs it)");
        assert!(pdf.exists(), "LibreCAD printed no PDF of {}: {}", f.display(), String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(
            &Command::new("python3").args(["-c", EZDXF_CHECK, f.to_str().unwrap()]).output().unwrap().stdout,
        )
        .unwrap();
        let (lo, hi) = (&v["extmin"], &v["extmax"]);
        let size = [0, 1].map(|k| hi[k].as_f64().unwrap() - lo[k].as_f64().unwrap());
        let (pw, ph) = poise_core::export::dxf::paper_mm(size);
        let info = Command::new("pdfinfo").arg(&pdf).output().expect("pdfinfo (poppler-utils)");
        let info = String::from_utf8_lossy(&info.stdout).to_string();
        let line = info.lines().find(|l| l.starts_with("Page size:")).unwrap();
        let nums: Vec<f64> = line.split_whitespace().filter_map(|w| w.parse().ok()).collect();
        let page_mm = [nums[0] * 25.4 / 72.0, nums[1] * 25.4 / 72.0];
        assert!(
            (page_mm[0] - pw).abs() < 1.0 && (page_mm[1] - ph).abs() < 1.0,
            "{}: {line}, want {pw}×{ph} mm",
            f.display()
        );
        // Rendered at 50 dpi: the inked area is the entities' size at 1:1 (text aside).
        let png = f.with_extension("");
        let st = Command::new("pdftoppm")
            .args(["-png", "-r", "50", "-singlefile", pdf.to_str().unwrap(), png.to_str().unwrap()])
            .status()
            .unwrap();
        assert!(st.success());
        let img = image::open(png.with_extension("png")).unwrap().to_rgb8();
        let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
        for (x, y, p) in img.enumerate_pixels() {
            if p.0.iter().any(|c| *c < 200) {
                (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
            }
        }
        assert!(x1 > x0 && y1 > y0, "{}: nothing printed", f.display());
        let inked = [(x1 - x0) as f64 * 25.4 / 50.0, (y1 - y0) as f64 * 25.4 / 50.0];
        let g = &v["geometry"];
        let geo = [0, 1].map(|k| g[1][k].as_f64().unwrap() - g[0][k].as_f64().unwrap());
        for k in 0..2 {
            assert!(
                inked[k] >= geo[k] - 3.0 && inked[k] <= size[k] + 3.0,
                "{}: inked {:?} mm, entities {:?} mm, extents {:?} mm",
                f.display(),
                inked,
                geo,
                size
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--as-built` (issue 37 §4): a prototype is documented as it stands. The arm support with
/// k2 changed is not balanced: without `--as-built` every document is refused and nothing is
/// written; with it the drawing says "AS BUILT: not balanced" by its title block, the cut list
/// lists the edited stiffness, the report says the verdict at its head, and `--tolerances`
/// (an analysis of the balanced design) is refused with it.
#[test]
fn as_built_documents_a_design_that_is_not_balanced() {
    let (svg, dxf, html) = (temp("built.svg"), temp("built.dxf"), temp("built.html"));
    for p in [&svg, &dxf, &html] {
        let _ = std::fs::remove_file(p);
    }
    let set = ["--example", "arm-support", "--set", "k2=450"];
    let export = |extra: &[&str]| {
        let mut a = vec!["export"];
        a.extend(set);
        a.extend(["--svg", svg.to_str().unwrap(), "--dxf", dxf.to_str().unwrap(), "--json"]);
        a.extend(extra);
        poise(&a)
    };
    let refused = export(&[]);
    assert!(!refused.status.success());
    let why = String::from_utf8_lossy(&refused.stderr);
    assert!(why.contains("not balanced") && why.contains("add --as-built"), "{why}");
    assert!(!svg.exists() && !dxf.exists());
    let v = ok(&export(&["--as-built"]));
    assert_eq!(v["verification"]["balanced"], false, "{v}");
    assert_eq!(v["parameters"]["k2"], 450.0, "{v}");
    for p in [&svg, &dxf] {
        let text = std::fs::read_to_string(p).unwrap();
        assert!(text.contains("AS BUILT: not balanced (largest residual"), "{}", p.display());
    }
    let mut bom = vec!["bom"];
    bom.extend(set);
    bom.extend(["--json", "--as-built"]);
    let b = ok(&poise(&bom));
    // Spring 2's leaves scale with its stiffness: 450 / 160 N/m of the balanced design's.
    let leaves = |v: &serde_json::Value| -> Vec<f64> {
        v["springs"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|s| s["spring"] == 2)
            .map(|s| s["k_n_per_m"].as_f64().unwrap())
            .collect()
    };
    let balanced = ok(&poise(&["bom", "--example", "arm-support", "--json"]));
    let k2 = balanced["parameters"]["k2"].as_f64().unwrap();
    let (built, nominal) = (leaves(&b), leaves(&balanced));
    assert_eq!(built.len(), nominal.len());
    for (a, n) in built.iter().zip(&nominal) {
        assert!((a - n * 450.0 / k2).abs() < 1e-9 * a, "{a} vs {n} × 450/{k2}");
    }
    let mut report = vec!["report"];
    report.extend(set);
    report.extend(["--out", html.to_str().unwrap(), "--json", "--as-built"]);
    ok(&poise(&report));
    let text = std::fs::read_to_string(&html).unwrap();
    let head = &text[..text.find("<h2>").unwrap()];
    assert!(head.contains("The design as built is not balanced (largest residual"), "{head}");
    std::fs::remove_file(&html).unwrap();
    report.extend(["--tolerances", "k1=5%"]);
    let r = poise(&report);
    assert!(!r.status.success() && String::from_utf8_lossy(&r.stderr).contains("--as-built"));
    assert!(!html.exists());
    // A design as built that is the balanced one is analysed as such: --tolerances runs.
    let balanced_html = temp("built-balanced.html");
    ok(&poise(&[
        "report",
        "--example",
        "arm-support",
        "--out",
        balanced_html.to_str().unwrap(),
        "--as-built",
        "--tolerances",
        "k1=5%",
        "--json",
    ]));
    let text = std::fs::read_to_string(&balanced_html).unwrap();
    assert!(text.contains("<h2>Tolerance analysis</h2>"), "no tolerance section");
    assert!(!text.contains("The design as built is"), "a balanced design carries no as-built verdict");
    std::fs::remove_file(&balanced_html).unwrap();
    // Not balanced and a spring that cannot be built: both said (a paper project's stored
    // starting points, k1 = 0).
    let case3 = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/paper1-ex2-case3.poise.json");
    let out = poise(&["export", case3.to_str().unwrap(), "--svg", svg.to_str().unwrap(), "--as-built"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let drawn = std::fs::read_to_string(&svg).unwrap();
    assert!(drawn.contains("and not realisable: k1 = 0"), "the drawing hides that k1 = 0 cannot be built");
}
