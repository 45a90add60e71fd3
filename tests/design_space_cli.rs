//! The design-space subcommands' contracts (issue 13): `relations`, `grow`, and the family in an
//! under-determined `solve`.

#![allow(clippy::unwrap_used, clippy::panic)]

use std::process::Command;

fn poise(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_poise")).args(args).output().expect("poise runs")
}

fn json_of(out: &std::process::Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("stdout is not JSON ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

#[test]
fn relations_json_contract_and_sympy_readable_expressions() {
    let out = poise(&["relations", "--example", "paper1-ex2-case4", "--unknowns", "ax1,bx1,by1,bx2,by2,k1", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert_eq!(v["status"], "closed_form");
    let rels = v["relations"].as_array().unwrap();
    assert_eq!(rels.len(), 6);
    for r in rels {
        for key in ["unknown", "expr", "numerator", "denominator"] {
            let s = r[key].as_str().unwrap();
            assert!(s.chars().all(|c| c.is_ascii_alphanumeric() || " *+-/()".contains(c)), "{key}: {s}");
        }
        assert!(r["depends_on"].is_array());
    }
    let bx1 = rels.iter().find(|r| r["unknown"] == "bx1").unwrap();
    let deps: Vec<&str> = bx1["depends_on"].as_array().unwrap().iter().map(|d| d.as_str().unwrap()).collect();
    assert!(deps.iter().all(|d| ["L2", "m2", "m3", "sx2", "sy2", "sx3", "sy3"].contains(d)), "{deps:?}");
    assert_eq!(v["blocks"][0]["unknowns"][0], "k1");
    assert_eq!(v["blocks"][0]["linear"], true);
    assert!(v["conditions"].as_array().unwrap().iter().all(|c| c.as_str().unwrap().ends_with("!= 0")));
    assert_eq!(v["remaining"].as_array().unwrap().len(), 0);
    assert!(v["free"].as_array().unwrap().is_empty());
    // With only A1 unknown, K[1,3] and K[2,3] remain as conditions.
    let v = json_of(&poise(&["relations", "--example", "paper1-ex2-case4", "--unknowns", "ax1,ay1", "--json"]));
    assert_eq!(v["remaining"].as_array().unwrap().len(), 4);
    // Text mode writes them as an engineer does.
    let out = poise(&["relations", "--example", "paper1-ex2-case4", "--unknowns", "ax1,ay1"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("ax1 = ") && text.contains('·'), "{text}");
    // Bad input: one line, exit 2.
    for (args, needle) in [
        (vec!["relations", "--example", "paper1-ex2-case4", "--unknowns", "zz9"], "zz9"),
        (vec!["relations", "--example", "paper1-ex2-case4", "--unknowns", "k1", "--set", "k1=3"], "k1"),
        (vec!["relations", "--example", "paper1-ex2-case4"], "--unknowns"),
    ] {
        let out = poise(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle) && err.trim_end().lines().count() == 1, "{args:?}: {err}");
    }
}

#[test]
fn grow_writes_a_balanced_project_that_grows_again() {
    let dir = std::env::temp_dir().join(format!("poise-grow-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let one = "L2=0.3,m2=1,sx2=0.15,k1=200,bx1=0.3,ay1=0.024525";
    let first = dir.join("two.poise.json");
    let out = poise(&[
        "grow",
        "--springs",
        "1-2",
        "--set",
        one,
        "--spring",
        "1",
        "--set",
        "L3=0.25,m3=0.8,sy3=0.02",
        "--out",
        first.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json_of(&out);
    assert_eq!(v["links"], 3);
    assert_eq!(v["springs"], serde_json::json!(["1-3", "1-3"]));
    assert_eq!(v["verification"]["balanced"], true);
    assert_eq!(v["parameters"]["L3"], 0.25);
    assert_eq!(v["parameters"]["sy3"], 0.02);
    let v = json_of(&poise(&["grow", first.to_str().unwrap(), "--spring", "1", "--json"]));
    assert_eq!(v["links"], 4);
    assert_eq!(v["verification"]["balanced"], true);
    // The project written is balanced on its own.
    let e = json_of(&poise(&["energy", first.to_str().unwrap(), "--json"]));
    assert_eq!(e["balanced"], true);
    // Spring 2 ends behind the new link's joint: refused, saying why.
    let out = poise(&["grow", first.to_str().unwrap(), "--spring", "2"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("spring 2") && err.contains("distal joint"), "{err}");
}

#[test]
fn an_underdetermined_solve_reports_its_family() {
    let out = poise(&["solve", "--example", "paper1-ex2-case4", "--unknowns", "ax1,bx1,by1,bx2,by2,k1,k2", "--json"]);
    let v = json_of(&out);
    assert_eq!(v["status"], "underdetermined");
    let f = &v["family"];
    assert_eq!(f["dimension"], 1);
    assert_eq!(f["free"], serde_json::json!(["k2"]));
    let t = f["tangent"][0].as_object().unwrap();
    assert_eq!(t.len(), 7);
    assert!(t["k2"].as_f64().unwrap() > 0.9);
    // A determined solve has none.
    let v = json_of(&poise(&["solve", "--example", "paper1-ex2-case4", "--json"]));
    assert!(v.get("family").is_none());
}

/// `poise locus`: the JSON contract; the arm support's A1 with the springs' other parameters
/// following lies on ax1 = 0; a bad step or point is refused by name.
#[test]
fn locus_json_contract_and_refusals() {
    let args = ["locus", "--example", "arm-support", "--point", "A1", "--follow", "k1,k2,bx1,by1,bx2,by2"];
    let out = poise(&[&args[..], &["--radius", "0.05", "--step", "0.001", "--json"]].concat());
    let v = json_of(&out);
    assert_eq!(v["point"], "A1");
    assert_eq!(v["params"], serde_json::json!(["ax1", "ay1"]));
    assert_eq!(v["kind"], "curve");
    assert_eq!(v["dimension"], 1);
    assert!(v["boundary"].is_null());
    let pts = v["points"].as_array().unwrap();
    assert!(pts.len() >= 90, "{} points", pts.len());
    for p in pts {
        let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        assert!(x.abs() < 1e-9 && (y - 0.09).abs() <= 0.05 + 1e-9, "({x}, {y})");
    }
    assert!(v["notes"].as_array().unwrap().iter().all(|n| n.as_str().unwrap().contains("radius")), "{}", v["notes"]);
    for (bad, says) in [(&["--step", "0"][..], "step"), (&["--radius", "-1"][..], "radius")] {
        let out = poise(&[&args[..], bad].concat());
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{bad:?}: {err}");
    }
    let out = poise(&["locus", "--example", "arm-support", "--point", "Q1", "--follow", "k1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("`Q1` is not a point"));
}
