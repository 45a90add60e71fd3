//! Rubber-band characterisation against the real tensile-test exports in `../shared/data/` (as
//! they are) and against synthetic records made from known models.

#![allow(clippy::unwrap_used, clippy::panic)]

use std::io::Read;
use std::path::PathBuf;

use poise_core::bands::{characterise::*, hyperelastic::*, record::*, zfls::*};
use poise_core::io::import::{ImportOptions, Quantity, import_file};

use crate::support;
use support::band_records;
use support::shared_data;

fn data(name: &str) -> PathBuf {
    shared_data::shared_data(&format!("vhb4910/{name}"))
}

use band_records::{GEO, L0, band_a, synthetic};

#[test]
fn real_exports_import_with_every_row_accounted_for() {
    for name in [
        "loading-unloading_rate0.01_stretch3.0.csv",
        "loading-unloading_rate0.05_stretch2.0.csv",
        "relaxation_stretch2.0.csv",
        "relaxation_stretch3.0.csv",
    ] {
        let path = data(name);
        let bytes = std::fs::read(&path).unwrap();
        let t = import_file(&path, &ImportOptions::default()).unwrap();
        assert_eq!(t.columns.len(), 3, "{name}");
        assert_eq!(t.columns[0].quantity, Quantity::Time, "{name}");
        assert_eq!(t.columns[1].quantity, Quantity::Extension, "{name}");
        assert_eq!(t.columns[2].quantity, Quantity::Force, "{name}");
        // Every line after the header is a data row or a reported skip (blank lines aside).
        let text = String::from_utf8_lossy(&bytes);
        let after: usize = text.lines().skip(t.first_data_line - 1).filter(|l| !l.trim().is_empty()).count();
        assert_eq!(t.rows() + t.rows_skipped_count, after, "{name}");
        assert!(t.rows() > 1000, "{name}: {} rows", t.rows());
        println!(
            "{name}: {} rows, {} skipped {:?}, encoding {}",
            t.rows(),
            t.rows_skipped_count,
            &t.rows_skipped[..t.rows_skipped.len().min(5)],
            t.encoding
        );
    }
}

fn record(name: &str) -> TensileRecord {
    let t = import_file(&data(name), &ImportOptions::default()).unwrap();
    TensileRecord::from_table(&t, &ColumnChoice::default(), L0).unwrap()
}

#[test]
fn real_loading_branch_fits_ogden3_within_one_percent() {
    for name in ["loading-unloading_rate0.01_stretch3.0.csv", "loading-unloading_rate0.05_stretch2.0.csv"] {
        let rec = record(name);
        let c =
            characterise(&rec, &GEO, &BandFitOptions { cycle: CycleChoice::Cycle(1), ..Default::default() }).unwrap();
        println!(
            "{name}: cycles {} segments {:?}",
            c.cycles,
            c.segments.iter().map(|s| (s.kind, s.start, s.end)).collect::<Vec<_>>()
        );
        println!(
            "  fit {:?} rms {} max {} stable {}",
            c.fit.parameters, c.fit.rms_rel_error, c.fit.max_rel_error, c.fit.stable
        );
        println!("  zfls {:?}", c.zfls);
        assert!(c.fit.rms_rel_error < 0.01, "{name}: rms {}", c.fit.rms_rel_error);
        assert!(c.fit.stretch_range[0] >= 1.1);
    }
}

#[test]
fn real_hold_records_fit_a_prony_series() {
    for name in ["relaxation_stretch2.0.csv", "relaxation_stretch3.0.csv"] {
        let rec = record(name);
        let c = characterise(&rec, &GEO, &BandFitOptions::default()).unwrap();
        println!("{name}: segments {:?}", c.segments.iter().map(|s| (s.kind, s.start, s.end)).collect::<Vec<_>>());
        println!("  relaxation {:?}", c.relaxation);
        assert!(!c.relaxation.is_empty(), "{name}: no hold found");
    }
}

#[test]
fn synthetic_records_give_back_their_parameters() {
    let cases: [(Model, Vec<f64>); 5] = [
        (Model::NeoHookean, vec![4.0e5]),
        (Model::MooneyRivlin, vec![1.5e5, 0.6e5]),
        (Model::Yeoh, vec![2.0e5, -2.0e3, 60.0]),
        (Model::Gent, vec![4.0e5, 30.0]),
        (Model::Ogden1, vec![3.0e5, 2.5]),
    ];
    for (model, truth) in cases {
        let rec = synthetic(model, &truth, 3, 3.0, (0.25, 1.0), 0.003, 42);
        let c = characterise(&rec, &GEO, &BandFitOptions { model, cycle: CycleChoice::Cycle(3), ..Default::default() })
            .unwrap();
        assert_eq!(c.cycles, 3, "{model:?}");
        // Cycle 3 carries the softening factor of n = 3.
        let f3 = 1.0 + 0.25 * (-2.0f64).exp();
        for (i, (p, se)) in c.fit.parameters.iter().zip(&c.fit.std_errors).enumerate() {
            let want =
                if matches!((model, i), (Model::Gent, 1) | (Model::Ogden1, 1)) { truth[i] } else { truth[i] * f3 };
            assert!(
                (p - want).abs() <= 4.0 * se + 1e-9 * want.abs(),
                "{model:?} {}: {p} vs {want} ± {se}",
                c.fit.names[i]
            );
        }
        assert!(
            c.fit.rms_rel_error < 0.005,
            "{model:?}: {} {:?} {:?}",
            c.fit.rms_rel_error,
            c.segments,
            c.fit.stretch_range
        );
        assert!(c.fit.stable);
    }
}

#[test]
fn ogden3_reproduces_a_known_curve() {
    let truth = [1.0e5, 1.3, 5.0e3, 5.0, -1.0e4, -2.0];
    let rec = synthetic(Model::Ogden3, &truth, 1, 3.5, (0.0, 1.0), 0.002, 7);
    let c = characterise(&rec, &GEO, &BandFitOptions { cycle: CycleChoice::Cycle(1), ..Default::default() }).unwrap();
    assert!(c.fit.rms_rel_error < 0.003, "{}", c.fit.rms_rel_error);
    // The fitted force agrees with the true one over the range to well under 1 %.
    let scale = GEO.area_m2;
    let mut g = vec![0.0; 6];
    for k in 0..=20 {
        let l = 1.1 + 2.4 * k as f64 / 20.0;
        let want = scale * Model::Ogden3.stress(&truth, l, l.ln(), &mut g);
        let got = c.fit.force(l, scale);
        assert!((got - want).abs() < 0.005 * want, "λ = {l}: {got} vs {want}");
    }
}

#[test]
fn three_cycles_give_back_softening() {
    let rec = synthetic(Model::NeoHookean, &[4.0e5], 3, 3.0, (0.3, 1.0), 0.0005, 3);
    let c = characterise(&rec, &GEO, &BandFitOptions { model: Model::NeoHookean, ..Default::default() }).unwrap();
    let s = c.softening.unwrap();
    assert_eq!(s.force_per_cycle_n.len(), 3);
    assert!((s.a - 0.3).abs() < 0.01, "A = {}", s.a);
    assert!((s.n_c - 1.0).abs() < 0.05, "n_c = {}", s.n_c);
    assert!((s.steady_state_factor - 1.0 / 1.3).abs() < 0.01);
    // 0.3 e^{−(n−1)} ≤ 0.01 from n = 1 + ln 30 = 4.4, so cycle 5.
    assert_eq!(s.cycles_to_steady, 5);
    // The whole curves soften by the same law.
    assert_eq!(s.curve_ratio_per_cycle.len(), 3);
    assert!((s.curve_ratio_per_cycle[2] - 1.0).abs() < 1e-3);
    assert!((s.curve_a - 0.3).abs() < 0.01 && (s.curve_n_c - 1.0).abs() < 0.05, "{} {}", s.curve_a, s.curve_n_c);
}

/// A 10 s ramp to twice the length and `f_end` N, then `n` samples of a hold (every 0.1 s) with
/// length and force given by `hold(t)`.
fn ramp_then_hold(f_end: f64, n: usize, hold: impl Fn(f64) -> (f64, f64)) -> TensileRecord {
    let mut rec = TensileRecord::default();
    for k in 0..100 {
        rec.time_s.push(k as f64 * 0.1);
        rec.length_m.push(L0 * (1.0 + k as f64 / 100.0));
        rec.force_n.push(f_end * k as f64 / 100.0);
    }
    for k in 0..n {
        let t = k as f64 * 0.1;
        let (l, f) = hold(t);
        rec.time_s.push(10.0 + t);
        rec.length_m.push(l);
        rec.force_n.push(f);
    }
    rec
}

#[test]
fn relaxation_and_creep_holds_give_back_time_constants() {
    // Ramp, then hold the length: F(t) = 1 + 0.5 e^{−t/20} + 0.3 e^{−t/300}.
    let rec = ramp_then_hold(1.8, 20000, |t| (2.0 * L0, 1.0 + 0.5 * (-t / 20.0).exp() + 0.3 * (-t / 300.0).exp()));
    let c =
        characterise(&rec, &GEO, &BandFitOptions { model: Model::NeoHookean, min_stretch: 1.05, ..Default::default() })
            .unwrap();
    let p = c.relaxation.iter().find(|p| p.quantity == "force").unwrap();
    assert_eq!(p.time_constants_s.len(), 2, "{p:?}");
    assert!((p.time_constants_s[0] - 20.0).abs() < 1.0 && (p.time_constants_s[1] - 300.0).abs() < 15.0, "{p:?}");
    assert!((p.y_inf - 1.0).abs() < 0.01);

    // Creep at constant force: L(t) = L∞ − 0.004 e^{−t/50} (a one-element Kelvin chain).
    let rec = ramp_then_hold(1.5, 5000, |t| (2.0 * L0 + 0.004 - 0.004 * (-t / 50.0).exp(), 1.5));
    let c =
        characterise(&rec, &GEO, &BandFitOptions { model: Model::NeoHookean, min_stretch: 1.05, ..Default::default() })
            .unwrap();
    let p = c.relaxation.iter().find(|p| p.quantity == "length").expect("a creep hold");
    assert!((p.time_constants_s[0] - 50.0).abs() < 2.5, "{p:?}");
}

#[test]
fn zfls_range_of_a_line_with_a_knee() {
    // F = 10 L for L ≥ 0.1 m; below, the band is slack-ish (F = 10 L − 5 (0.1 − L)).
    let l: Vec<f64> = (1..=300).map(|k| k as f64 * 0.001).collect();
    let f: Vec<f64> = l.iter().map(|&x| if x >= 0.1 { 10.0 * x } else { 10.0 * x - 5.0 * (0.1 - x) }).collect();
    let tol = 0.05;
    let z = zfls_view(&l, &f, tol).unwrap();
    assert!((z.range[1] - 0.3).abs() < 1e-9);
    assert!(z.range[0] < 0.1, "{z:?}");
    // Every point of the range is within tol of F = k L ...
    let inside = |lo: f64, k: f64| {
        l.iter().zip(&f).filter(|(x, _)| **x >= lo - 1e-12).all(|(x, y)| (y - k * x).abs() <= tol * y + 1e-12)
    };
    assert!(inside(z.range[0], z.zfls_k), "{z:?}");
    // ... and one point more cannot be, for any k: max q / min q exceeds (1 + tol)/(1 − tol).
    let lo = z.range[0] - 0.001;
    let qs: Vec<f64> = l.iter().zip(&f).filter(|(x, _)| **x >= lo - 1e-12).map(|(x, y)| y / x).collect();
    let (qmin, qmax) = qs.iter().fold((f64::INFINITY, 0.0f64), |(a, b), q| (a.min(*q), b.max(*q)));
    assert!(qmax / qmin > (1.0 + tol) / (1.0 - tol));
}

#[test]
fn malformed_files_give_clear_errors() {
    use poise_core::io::import::import_reader;
    let opts = ImportOptions::default();
    let cases: [(&[u8], &str); 4] = [
        (b"", "empty"),
        (b"time,force\nabc,def\nghi,jkl\n", "no rows of numbers"),
        (b"\xff\xfe\x00garbage\x00\x01", "no rows of numbers"),
        (b"(s),(mm),(N)\n", "no rows of numbers"),
    ];
    for (bytes, needle) in cases {
        let e = import_reader(bytes, &opts).unwrap_err().to_string();
        assert!(e.contains(needle), "{e}");
    }
    // Truncated rows, text in number columns and a row with another delimiter are reported.
    // The table keeps every line of two cells or more as a row; the record leaves out those
    // without a time, an extension and a force, each with its line and why.
    let t = import_reader(&b"(s),(mm),(N)\n0,0,0\n1,1\n2,x,2\n3;3;3\n4,4,4\n5,5,5\n"[..], &opts).unwrap();
    assert_eq!(t.rows(), 5);
    assert_eq!(t.rows_skipped, vec![5]);
    let read = TensileRecord::read(&t, &ColumnChoice::default(), L0).unwrap();
    assert_eq!(read.record.len(), 3);
    let lines: Vec<usize> = read.left_out.iter().map(|l| l.line).collect();
    assert_eq!(lines, vec![3, 4, 5]);
    assert!(read.left_out[0].reason.contains("no force"), "{:?}", read.left_out);
    assert!(read.left_out[1].reason.contains("`x` is not a number"), "{:?}", read.left_out);
    assert_eq!(read.left_out_count, 3);
    // Too few rows for a record; no force column.
    let t = import_reader(&b"(s),(mm),(N)\n0,0,0\n1,1,1\n"[..], &opts).unwrap();
    assert!(TensileRecord::from_table(&t, &ColumnChoice::default(), L0).is_err());
    let t = import_reader(&b"(s),(mm)\n0,0\n1,1\n2,2\n3,3\n"[..], &opts).unwrap();
    assert!(TensileRecord::from_table(&t, &ColumnChoice::default(), L0).unwrap_err().to_string().contains("force"));
}

/// A reader of `len` bytes of pseudo-random garbage, made on the fly (no disk, no memory).
struct Garbage {
    left: u64,
    state: u64,
}

impl std::io::Read for Garbage {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = (buf.len() as u64).min(self.left) as usize;
        for b in &mut buf[..n] {
            self.state = self.state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            *b = (self.state >> 56) as u8;
        }
        self.left -= n as u64;
        Ok(n)
    }
}

#[test]
fn a_gigabyte_of_garbage_fails_fast() {
    let t0 = std::time::Instant::now();
    let e = poise_core::io::import::import_reader(Garbage { left: 1 << 30, state: 1 }, &ImportOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("no rows of numbers"), "{e}");
    // Only the head is read: far from reading a gigabyte (a loose bound, not a benchmark).
    assert!(t0.elapsed().as_secs() < 30);
    // Numbers first, then a gigabyte of garbage: stops with "mostly unreadable".
    let head = b"(s),(mm),(N)\n0,0,0\n1,1,1\n".to_vec();
    let r = std::io::Cursor::new(head).chain(Garbage { left: 1 << 30, state: 9 });
    let e = poise_core::io::import::import_reader(r, &ImportOptions::default()).unwrap_err();
    assert!(e.to_string().contains("mostly unreadable"), "{e}");
}

/// A material in a design: stored in the project with its data, and checked over the workspace.
#[test]
fn banded_spring_in_the_design() {
    use poise_core::bands::material::{SpringBands, check_bands};
    use poise_core::{Param, Project, SolveOptions};

    // A band that is ideal (F = k_zfls L within 5 %) only from 1.5 L0: neo-Hookean data.
    let mut m = band_a();
    let z = m.refit().unwrap().zfls.clone().unwrap();

    let p = poise_core::io::examples::example("paper1-ex2-case4").unwrap();
    let solved = p.design().unwrap().solve(&p.unknowns().unwrap(), &SolveOptions::default()).unwrap().design;
    let k1 = solved.get(Param::K(1));
    let bands = (k1 / z.zfls_k).round().max(1.0) as u32;
    let sb = SpringBands { spring: 1, material: "band A".into(), bands, mount_offset_m: 0.05 };
    let checks = check_bands(&solved, std::slice::from_ref(&m), std::slice::from_ref(&sb), 2000).unwrap();
    let c = &checks[0];
    // Independent: the spring's length in a few poses lies in the range found.
    for pose in [[0.0, 0.0], [1.0, -2.0], [-2.5, 0.7]] {
        let (a, b) = solved.geometry(&pose).springs[0];
        let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        assert!(
            l >= c.length_range_m[0] - 1e-3 && l <= c.length_range_m[1] + 1e-3,
            "{l} not in {:?}",
            c.length_range_m
        );
    }
    assert!((c.band_length_range_m[0] - c.length_range_m[0] - 0.05).abs() < 1e-12);
    assert_eq!(c.within_zfls_range, c.band_length_range_m[0] >= z.range[0] && c.band_length_range_m[1] <= z.range[1]);
    // The force error at the longest length, recomputed from the fit.
    let lmax = c.length_range_m[1];
    let real = bands as f64 * m.band_force(lmax + 0.05).unwrap();
    assert!(((real - k1 * lmax) / (k1 * lmax) - c.force_error_at_max).abs() < 1e-12);
    assert!((c.stiffness_ratio - bands as f64 * z.zfls_k / k1).abs() < 1e-12);

    // Stored in the project with its data; loads back equal; bad references are refused.
    let mut project = Project::from_design("banded", &solved, &[]);
    project.materials.push(m.clone());
    project.spring_bands.push(sb.clone());
    let back = Project::from_json_str(&project.to_json_string()).unwrap();
    assert_eq!(back.materials[0], m);
    assert_eq!(back.spring_bands[0], sb);
    let mut bad = project.clone();
    bad.spring_bands[0].material = "nope".into();
    assert!(Project::from_json_str(&bad.to_json_string()).unwrap_err().to_string().contains("nope"));
    let mut bad = project.clone();
    bad.spring_bands[0].spring = 9;
    assert!(Project::from_json_str(&bad.to_json_string()).is_err());

    // Over a project's joint workspace: the length range is the one of its grid of poses.
    let ws = poise_core::linkage::pose::Workspace {
        joint_ranges_rad: vec![[-0.5, 0.5], [0.2, 1.2]],
        reference_pose_rad: Vec::new(),
        steps: 11,
    };
    let c =
        &poise_core::bands::material::check_bands_in(&solved, std::slice::from_ref(&m), std::slice::from_ref(&sb), &ws)
            .unwrap()[0];
    let lengths: Vec<f64> = ws
        .poses(2)
        .iter()
        .map(|pose| {
            let (a, b) = solved.geometry(pose).springs[0];
            ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
        })
        .collect();
    let lo = lengths.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = lengths.iter().copied().fold(0.0, f64::max);
    assert!((c.length_range_m[0] - lo).abs() < 1e-15 && (c.length_range_m[1] - hi).abs() < 1e-15);
    assert!(c.length_range_m[1] - c.length_range_m[0] < checks[0].length_range_m[1] - checks[0].length_range_m[0]);
    assert_eq!(ws.poses(2).len(), 121);
}
