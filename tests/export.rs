//! To the workshop and the report (issue 16): the drawing read back from its SVG and DXF against
//! the project, the SVG rendered (resvg) to a snapshot, the parts' sheets, and the cut list
//! against the subdivision check and the band check.

#![allow(clippy::unwrap_used, clippy::panic)]

use std::path::PathBuf;

use poise_core::Project;
use poise_core::export::{self, Sheet};
use poise_core::linkage::pose::pose_from_joint_angles;
use poise_core::subdivision::spec::analyse;

fn reference() -> Project {
    poise_core::examples::example("arm-support").unwrap()
}

/// The balanced design of a project (what every export takes).
fn bal(p: &poise_core::Project) -> poise_core::Balanced {
    poise_core::Balanced::from_project(p).unwrap()
}

fn snapshots() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/snapshots")
}

/// Every attachment the drawing must show, computed here from the project: the design's springs
/// from its geometry at the pose, the physical springs from the subdivision check there.
fn expected_attachments(p: &Project, joint_angles: &[f64]) -> Vec<(String, [f64; 3])> {
    let design = p.design().unwrap();
    let pose = pose_from_joint_angles(joint_angles);
    let geo = design.geometry(&pose);
    let mut out = Vec::new();
    for (i, (a, b)) in geo.springs.iter().enumerate() {
        out.push((format!("A{}", i + 1), [a[0] * 1e3, a[1] * 1e3, 0.0]));
        out.push((format!("B{}", i + 1), [b[0] * 1e3, b[1] * 1e3, 0.0]));
    }
    let ws = p.workspace.clone().unwrap_or_default();
    for s in &p.subdivisions {
        let r = analyse(&design, s, &p.limbs, &ws, p.stock(), Some(&pose)).unwrap();
        for (i, l) in r.leaves.iter().enumerate() {
            let m = |v: [f64; 3]| [v[0] * 1e3, v[1] * 1e3, v[2] * 1e3];
            out.push((format!("{}.{}P", s.spring, i + 1), m(l.p_world_m)));
            out.push((format!("{}.{}Q", s.spring, i + 1), m(l.q_world_m)));
        }
    }
    out
}

fn attr(n: &roxmltree::Node, a: &str) -> f64 {
    n.attribute(a).unwrap_or_else(|| panic!("no {a}")).parse().unwrap()
}

/// Renders an SVG with resvg (DejaVu, the fonts Debian's fonts-dejavu-core installs)
/// at `px_per_mm`, white behind it.
fn render(svg: &str, px_per_mm: f32) -> resvg::tiny_skia::Pixmap {
    let mut opt = resvg::usvg::Options::default();
    let dir = std::path::Path::new("/usr/share/fonts/truetype/dejavu");
    let fonts: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e} (install fonts-dejavu-core)", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ttf"))
        .collect();
    for f in fonts {
        opt.fontdb_mut().load_font_data(std::fs::read(f).unwrap());
    }
    let tree = resvg::usvg::Tree::from_str(svg, &opt).unwrap();
    // The tree's size is in CSS pixels (96 per inch): mm × 96 / 25.4.
    let scale = px_per_mm * 25.4 / 96.0;
    let size = tree.size().to_int_size().scale_by(scale).unwrap();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(&tree, resvg::tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    pixmap
}

/// What a snapshot check does: compare with the committed picture, write it (accepted with
/// `UPDATE_SNAPSHOTS=1`), or fail where it is missing: on every machine, with or without `CI`
/// set (issue 38 §2), since writing it would pass a check that compared nothing.
#[derive(Debug, PartialEq)]
enum SnapshotStep {
    Compare,
    Write,
    FailMissing,
}

fn snapshot_step(exists: bool, update: bool) -> SnapshotStep {
    match (exists, update) {
        (_, true) => SnapshotStep::Write,
        (true, false) => SnapshotStep::Compare,
        (false, false) => SnapshotStep::FailMissing,
    }
}

#[test]
fn a_missing_snapshot_fails_unless_accepted() {
    assert_eq!(snapshot_step(false, false), SnapshotStep::FailMissing);
    assert_eq!(snapshot_step(true, false), SnapshotStep::Compare);
    assert_eq!(snapshot_step(false, true), SnapshotStep::Write);
}

/// Compares `pixmap` with the committed snapshot `name` (fewer than 0.5 % of pixels off by more
/// than 16 levels), or writes it with `UPDATE_SNAPSHOTS=1`; a missing one fails.
fn check_snapshot(pixmap: &resvg::tiny_skia::Pixmap, name: &str) {
    let path = snapshots().join(format!("{name}.png"));
    let flag = |v: &str| std::env::var(v).is_ok_and(|v| !v.is_empty() && v != "0" && v != "false");
    match snapshot_step(path.exists(), flag("UPDATE_SNAPSHOTS")) {
        SnapshotStep::Write => {
            pixmap.save_png(&path).unwrap();
            return;
        }
        SnapshotStep::FailMissing => {
            panic!(
                "{name}: no committed snapshot {} (run with UPDATE_SNAPSHOTS=1, look at it, commit it)",
                path.display()
            )
        }
        SnapshotStep::Compare => {}
    }
    let old = resvg::tiny_skia::Pixmap::load_png(&path).unwrap();
    assert_eq!(
        (old.width(), old.height()),
        (pixmap.width(), pixmap.height()),
        "{name}: size changed (UPDATE_SNAPSHOTS=1 to accept)"
    );
    let off = old
        .data()
        .chunks(4)
        .zip(pixmap.data().chunks(4))
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > 16))
        .count();
    let total = (old.width() * old.height()) as usize;
    if off * 200 > total {
        let new = snapshots().join(format!("{name}.new.png"));
        pixmap.save_png(&new).unwrap();
        panic!("{name}: {off} of {total} pixels differ (see {}; UPDATE_SNAPSHOTS=1 to accept)", new.display());
    }
}

/// The reference arm support's drawing: the SVG parses and renders (a snapshot, kept and looked
/// at), it is an ISO sheet in mm with its scale written, every layer is a group, and every
/// attachment read back from it — the circle's centre (model mm) to 0.01 mm and the coordinate
/// table's row to 0.1 mm — is the project's.
#[test]
fn the_svg_drawing_is_1_to_1_and_its_attachments_read_back() {
    let p = reference();
    let sheet = export::sheet(&bal(&p), None, "2026-12-15").unwrap();
    let svg = export::svg::to_svg(&sheet);
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let root = doc.root_element();
    let vb: Vec<f64> = root.attribute("viewBox").unwrap().split(' ').map(|x| x.parse().unwrap()).collect();
    let w = root.attribute("width").unwrap();
    assert!(w.ends_with("mm"), "{w}");
    assert!((w.trim_end_matches("mm").parse::<f64>().unwrap() - vb[2]).abs() < 1e-9, "the viewBox is in mm");
    for id in [
        "links",
        "joints",
        "centres",
        "springs",
        "physical-springs",
        "attachments",
        "limbs",
        "labels",
        "scale-bar",
        "table",
        "title-block",
    ] {
        assert!(doc.descendants().any(|n| n.tag_name().name() == "g" && n.attribute("id") == Some(id)), "layer {id}");
    }
    let expected = expected_attachments(&p, &[0.0, std::f64::consts::FRAC_PI_2]);
    assert_eq!(expected.len(), 4 + 16, "2 springs and 8 physical springs");
    for (label, at) in &expected {
        let c = doc
            .descendants()
            .find(|n| n.tag_name().name() == "circle" && n.attribute("data-label") == Some(label.as_str()))
            .unwrap_or_else(|| panic!("no attachment {label}"));
        let (x, y) = (attr(&c, "cx"), -attr(&c, "cy"));
        assert!((x - at[0]).abs() < 0.01 && (y - at[1]).abs() < 0.01, "{label}: ({x}, {y}) vs {at:?}");
        let row = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("row") && n.attribute("data-label") == Some(label.as_str()))
            .unwrap_or_else(|| panic!("no table row {label}"));
        let cells: Vec<&str> =
            row.children().filter(|c| c.is_element()).filter_map(|c| c.text()).map(str::trim).collect();
        let (tx, ty): (f64, f64) = (cells[2].parse().unwrap(), cells[3].parse().unwrap());
        // The table is to 0.1 mm, as a drawing's coordinates are read.
        assert!(
            (tx - at[0]).abs() <= 0.05 + 1e-9 && (ty - at[1]).abs() <= 0.05 + 1e-9,
            "{label} row: {cells:?} vs {at:?}"
        );
        assert!(cells[2..].iter().all(|c| c.split_once('.').is_some_and(|(_, d)| d.len() == 1)), "{cells:?}");
    }
    // The 100 mm scale bar is 100 units of the viewBox.
    let bar = doc.descendants().find(|n| n.attribute("id") == Some("scale-bar")).unwrap();
    let l = bar.children().find(|n| n.tag_name().name() == "line").unwrap();
    assert!((attr(&l, "x2") - attr(&l, "x1") - 100.0).abs() < 1e-9);
    // An ISO A4 or A3 sheet, landscape, at a standard scale that the title block states.
    let paper = (vb[2], vb[3]);
    assert!(paper == (297.0, 210.0) || paper == (420.0, 297.0), "{paper:?}");
    let scale = root.attribute("data-scale").unwrap();
    assert!(["1:1", "1:2", "1:5", "1:10", "1:20"].contains(&scale), "{scale}");
    let title_text: String = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("title-block"))
        .unwrap()
        .descendants()
        .filter_map(|n| n.text())
        .collect::<Vec<_>>()
        .join(" ");
    assert!(title_text.contains(&format!("scale {scale}")), "{title_text}");
    // Dimensions: every link's length and every design attachment's x from its joint.
    let dims: Vec<String> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("dimension"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect();
    for l in &sheet.links {
        assert!(
            dims.iter().any(|d| d.starts_with(&format!("L{} ", l.link))),
            "no dimension of link {}: {dims:?}",
            l.link
        );
    }
    for s in &sheet.springs {
        for a in [&s.p, &s.q] {
            // At its link's joint (x = y = 0) an attachment has no length to dimension.
            if a.local_mm[0].abs() < 0.5 && a.local_mm[1].abs() < 0.5 {
                continue;
            }
            let has = |axis: &str| dims.iter().any(|d| d.starts_with(&format!("{} {axis} ", a.label)));
            assert!(a.local_mm[0].abs() < 0.5 || has("x"), "no x dimension of {}: {dims:?}", a.label);
            assert!(a.local_mm[1].abs() < 0.5 || has("y"), "no y dimension of {}: {dims:?}", a.label);
        }
    }
    let pix = render(&svg, 2.0);
    assert!((pix.width() as f64 - vb[2] * 2.0).abs() <= 2.0, "{} px for {} mm", pix.width(), vb[2]);
    let inked = pix.data().chunks(4).filter(|c| c[0] < 200 || c[1] < 200 || c[2] < 200).count();
    assert!(inked > 2000, "the drawing rendered ({inked} inked pixels)");
    check_snapshot(&pix, "drawing_arm_support");
}

fn dxf_of(sheet: &Sheet) -> dxf::Drawing {
    let text = export::dxf::to_dxf(sheet).unwrap();
    dxf::Drawing::load(&mut text.as_bytes()).unwrap()
}

/// The DXF reads back (R12) with one layer per kind; its springs' lines, the physical springs'
/// lines and the attachment circles are the project's coordinates; the parts are closed
/// outlines with their holes, and each part's own sheet reads back too.
#[test]
fn the_dxf_reads_back_with_the_project_coordinates() {
    use dxf::entities::EntityType;
    let p = reference();
    let sheet = export::sheet(&bal(&p), None, "2026-12-15").unwrap();
    let d = dxf_of(&sheet);
    assert_eq!(d.header.version, dxf::enums::AcadVersion::R12);
    let layers: Vec<String> = d.layers().map(|l| l.name.clone()).collect();
    for (name, _) in export::dxf::LAYERS {
        assert!(layers.iter().any(|l| l == name), "layer {name} in {layers:?}");
    }
    let lines = |layer: &str| -> Vec<([f64; 2], [f64; 2])> {
        d.entities()
            .filter(|e| e.common.layer == layer)
            .filter_map(|e| match &e.specific {
                EntityType::Line(l) => Some(([l.p1.x, l.p1.y], [l.p2.x, l.p2.y])),
                _ => None,
            })
            .collect()
    };
    let expected = expected_attachments(&p, &[0.0, std::f64::consts::FRAC_PI_2]);
    let at = |label: &str| expected.iter().find(|(l, _)| l == label).unwrap().1;
    let close = |a: [f64; 2], b: [f64; 3]| (a[0] - b[0]).abs() < 0.01 && (a[1] - b[1]).abs() < 0.01;
    // Both springs are subdivided: drawn on VIRTUAL_SPRINGS, A to B.
    let virt = lines("VIRTUAL_SPRINGS");
    assert_eq!(virt.len(), 2);
    for (j, (a, b)) in virt.iter().enumerate() {
        assert!(close(*a, at(&format!("A{}", j + 1))) && close(*b, at(&format!("B{}", j + 1))), "spring {}", j + 1);
    }
    let phys = lines("PHYSICAL_SPRINGS");
    assert_eq!(phys.len(), 8);
    for (i, (a, b)) in phys.iter().enumerate() {
        let (s, k) = if i < 4 { (1, i + 1) } else { (2, i - 3) };
        assert!(close(*a, at(&format!("{s}.{k}P"))) && close(*b, at(&format!("{s}.{k}Q"))), "physical {s}.{k}");
    }
    let circles = |layer: &str| -> Vec<([f64; 2], f64)> {
        d.entities()
            .filter(|e| e.common.layer == layer)
            .filter_map(|e| match &e.specific {
                EntityType::Circle(c) => Some(([c.center.x, c.center.y], c.radius)),
                _ => None,
            })
            .collect()
    };
    let atts = circles("ATTACHMENTS");
    assert_eq!(atts.len(), expected.len());
    for (label, x) in &expected {
        assert!(atts.iter().any(|(c, _)| close(*c, *x)), "no attachment circle at {label} {x:?}");
    }
    // Parts: the serial V's floating link (a bar, 2 holes) and the X's knot (a washer).
    assert_eq!(sheet.parts.len(), 2);
    let holes: usize = sheet.parts.iter().map(|p| p.holes_mm.len()).sum();
    assert_eq!(circles("HOLES").len(), holes);
    let outlines = d.entities().filter(|e| e.common.layer == "PARTS").count();
    assert_eq!(outlines, 2);
    for part in &sheet.parts {
        let one = dxf::Drawing::load(&mut export::dxf::part_to_dxf(part, "test").unwrap().as_bytes()).unwrap();
        let h: Vec<_> = one
            .entities()
            .filter(|e| e.common.layer == "HOLES")
            .filter_map(|e| match &e.specific {
                EntityType::Circle(c) => Some([c.center.x, c.center.y]),
                _ => None,
            })
            .collect();
        assert_eq!(h.len(), part.holes_mm.len());
        // The holes' spacing is the part's true one (laid flat).
        if let [a, b] = h[..] {
            let (pa, pb) = (part.holes_mm[0], part.holes_mm[1]);
            let dd = ((a[0] - b[0]).hypot(a[1] - b[1]) - (pa[0] - pb[0]).hypot(pa[1] - pb[1])).abs();
            assert!(dd < 1e-9);
        }
        let closed = one.entities().any(|e| match &e.specific {
            EntityType::Polyline(pl) => pl.is_closed() && pl.vertices().count() == 4,
            EntityType::Circle(_) => e.common.layer == "PARTS",
            _ => false,
        });
        assert!(closed, "{}: a closed outline", part.body);
    }
}

/// The floating link of the serial V: its two holes are as far apart as the two knot points are
/// in the subdivision check (the part is laid flat without distortion).
#[test]
fn a_floating_link_is_laid_flat_at_its_true_size() {
    let p = reference();
    let design = p.design().unwrap();
    let ws = p.workspace.clone().unwrap();
    let r = analyse(&design, &p.subdivisions[0], &p.limbs, &ws, p.stock(), None).unwrap();
    let knot = r.parts.iter().find(|q| q.kind == "floating").unwrap();
    let [a, b] = [knot.points_local_m[0], knot.points_local_m[1]];
    let true_mm = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt() * 1e3;
    let sheet = export::sheet(&bal(&p), None, "").unwrap();
    let part = sheet.parts.iter().find(|q| q.spring == 1).unwrap();
    let [h0, h1] = [part.holes_mm[0], part.holes_mm[1]];
    assert!(((h0[0] - h1[0]).hypot(h0[1] - h1[1]) - true_mm).abs() < 1e-9);
    assert!(matches!(part.outline, export::Outline::Slot { .. }));
}

/// The cut list of the reference arm support is its subdivision check: every physical spring's
/// stiffness, attachments in their bodies and length range are the check's; the mount length
/// is the length at the reference pose.
#[test]
fn the_cut_list_matches_the_subdivision_check() {
    let p = reference();
    let bom = export::bom::bom(&bal(&p)).unwrap();
    let design = p.design().unwrap();
    let ws = p.workspace.clone().unwrap();
    let reference = ws.reference_pose(2);
    let mut rows = bom.springs.iter();
    for s in &p.subdivisions {
        let r = analyse(&design, s, &p.limbs, &ws, p.stock(), Some(&reference)).unwrap();
        for (i, l) in r.leaves.iter().enumerate() {
            let row = rows.next().unwrap();
            assert_eq!((row.spring, row.leaf), (s.spring, i + 1));
            assert_eq!(row.k_n_per_m, l.k_n_per_m);
            assert_eq!((row.p_body.as_str(), row.q_body.as_str()), (l.p_body.as_str(), l.q_body.as_str()));
            assert_eq!((row.p_local_m, row.q_local_m), (l.p_local_m, l.q_local_m));
            assert_eq!(row.length_range_m, l.length_range_m);
            let len = (0..3).map(|k| (l.p_world_m[k] - l.q_world_m[k]).powi(2)).sum::<f64>().sqrt();
            assert!((row.mount_length_m - len).abs() < 1e-12);
            assert!(row.material.is_none() && row.bands.is_none(), "the reference project has no bands");
        }
    }
    assert!(rows.next().is_none());
    assert_eq!(bom.parts.len(), 2);
    let csv = export::bom::to_csv(&bom);
    assert_eq!(csv.lines().count(), 1 + bom.springs.len());
    assert!(csv.starts_with("spring,leaf,material,bands,"));
}

/// Both springs of `p` made of VHB 4910 bands fitted from the real export (L0 = 80 mm, 10 mm²),
/// sized 5 % into the zero-free-length range; the material.
fn band_both_springs(p: &mut poise_core::Project) -> poise_core::bands::material::Material {
    use poise_core::bands::material::{FitSettings, Material};
    use poise_core::bands::record::BandGeometry;
    let path = shared_data::shared_data("vhb4910/loading-unloading_rate0.01_stretch3.0.csv");
    let geometry = BandGeometry { length0_m: 0.08, area_m2: 1e-5, strands: 1 };
    let m = Material::from_export("vhb4910", &path, geometry, FitSettings::default()).unwrap();
    let (d, ws) = (p.design().unwrap(), p.workspace.clone().unwrap());
    p.spring_bands = (1..=2).map(|j| poise_core::robust::size_bands(&d, &ws, j, &m, 0.05).unwrap()).collect();
    p.materials = vec![m.clone()];
    m
}

/// With bands: the arm's springs made of VHB 4910 as a whole (not subdivided): the cut list's
/// band count, stiffness, stretch range and in-range flag are the band check's.
#[test]
fn the_cut_list_of_banded_springs_matches_the_band_check() {
    use poise_core::bands::material::check_bands_in;
    let mut p = reference();
    p.subdivisions.clear();
    let m = band_both_springs(&mut p);
    let (d, ws) = (p.design().unwrap(), p.workspace.clone().unwrap());
    let bom = export::bom::bom(&bal(&p)).unwrap();
    let checks = check_bands_in(&d, &p.materials, &p.spring_bands, &ws).unwrap();
    let zk = m.result.as_ref().unwrap().zfls.as_ref().unwrap().zfls_k;
    assert_eq!(bom.springs.len(), 2);
    for (row, (sb, c)) in bom.springs.iter().zip(p.spring_bands.iter().zip(&checks)) {
        assert_eq!(row.bands, Some(sb.bands));
        assert_eq!(row.material.as_deref(), Some("vhb4910"));
        assert!((row.bands_k_n_per_m.unwrap() - f64::from(sb.bands) * zk).abs() < 1e-9);
        let s = row.stretch_range.unwrap();
        assert!(
            (s[0] - c.band_length_range_m[0] / 0.08).abs() < 1e-12
                && (s[1] - c.band_length_range_m[1] / 0.08).abs() < 1e-12
        );
        assert_eq!(row.in_range, Some(c.within_zfls_range));
        assert_eq!(row.unloaded_length_m, Some(0.08));
    }
}

/// A drawing at another pose moves the moving links' attachments and keeps the world's; a pose
/// of the wrong length or not finite is refused with a message.
#[test]
fn the_drawing_pose_is_chosen_and_checked() {
    let p = reference();
    let a = export::sheet(&bal(&p), Some(&[0.3, 1.2]), "").unwrap();
    let expected = expected_attachments(&p, &[0.3, 1.2]);
    for s in a.springs.iter().chain(&a.physical) {
        for att in [&s.p, &s.q] {
            let e = expected.iter().find(|(l, _)| *l == att.label).unwrap().1;
            assert!((0..3).all(|k| (att.world_mm[k] - e[k]).abs() < 1e-6), "{}", att.label);
        }
    }
    assert!((a.pose_deg[0] - 0.3f64.to_degrees()).abs() < 1e-9);
    let e = export::sheet(&bal(&p), Some(&[0.3]), "").unwrap_err().to_string();
    assert!(e.contains("1 angles for a linkage with 2 joints"), "{e}");
    assert!(export::sheet(&bal(&p), Some(&[f64::NAN, 0.0]), "").is_err());
}

use crate::support;
use support::shared_data;

/// The report of a project with a band material: the material's fit, residuals and
/// zero-free-length view are drawn, every section without session results is there, none with
/// them is, and the page holds no NaN.
#[test]
fn the_report_draws_a_band_material_and_leaves_out_what_was_not_computed() {
    use poise_core::bands::material::{FitSettings, Material};
    use poise_core::bands::record::BandGeometry;
    let mut p = reference();
    let path = shared_data::shared_data("vhb4910/loading-unloading_rate0.01_stretch3.0.csv");
    let geometry = BandGeometry { length0_m: 0.08, area_m2: 1e-5, strands: 1 };
    p.materials = vec![Material::from_export("vhb4910", &path, geometry, FitSettings::default()).unwrap()];
    let html = export::report::report(
        &bal(&p),
        &export::report::ReportInputs { date: "2026-12-15".into(), ..Default::default() },
    )
    .unwrap();
    for s in export::report::SECTIONS {
        let want =
            !matches!(s, "Rig comparison" | "Tolerance analysis" | "Payload range" | "Identification" | "Patient");
        assert_eq!(html.contains(&format!("<h2>{s}</h2>")), want, "{s}");
    }
    for t in ["<h3>vhb4910</h3>", "Force against stretch", "Fit residuals", "Zero-free-length view"] {
        assert!(html.contains(t), "{t}");
    }
    assert!(!html.contains("NaN") && !html.contains("inf<"), "finite numbers only");
    // Every inline SVG is well-formed XML.
    for (i, part) in html.split("<svg").skip(1).enumerate() {
        let end = part.find("</svg>").unwrap();
        let svg = format!("<svg{}</svg>", &part[..end]);
        roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("figure {i}: {e}"));
    }
}

/// A banded spring that is subdivided keeps its bands in the cut list (issue 21 §1): each
/// physical spring is cut from the spring's material, with its own band count for its own
/// stiffness, in the JSON and in the CSV.
#[test]
fn a_subdivided_banded_spring_keeps_its_bands_in_the_cut_list() {
    let mut p = reference();
    assert!(p.subdivisions.iter().all(|s| s.material.is_none()));
    let m = band_both_springs(&mut p);
    let zk = m.result.as_ref().unwrap().zfls.as_ref().unwrap().zfls_k;
    let bom = export::bom::bom(&bal(&p)).unwrap();
    assert_eq!(bom.springs.len(), 8);
    for s in &bom.springs {
        assert_eq!(s.material.as_deref(), Some("vhb4910"), "{s:?}");
        let n = s.bands.unwrap_or_else(|| panic!("spring {}.{} has no band count", s.spring, s.leaf));
        assert!(n >= 1);
        assert!((s.bands_exact.unwrap() - s.k_n_per_m / zk).abs() < 1e-9 * s.k_n_per_m / zk);
        assert_eq!(n, (s.k_n_per_m / zk).round().max(1.0) as u32, "{s:?}");
    }
    let csv = export::bom::to_csv(&bom);
    assert!(csv.lines().skip(1).all(|l| l.contains("vhb4910")), "{csv}");
}

/// The cut list's CSV reads as a person reads it: millimetres to 0.01, no e-notation, no `-0`,
/// no 17-digit round-off.
#[test]
fn the_cut_list_csv_has_one_precision_per_unit() {
    let p = poise_core::examples::example("arm-support").unwrap();
    let b = poise_core::Balanced::from_project(&p).unwrap();
    let bom = export::bom::bom(&b).unwrap();
    let csv = export::bom::to_csv(&bom);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert!(header.contains(&"mount_length_mm") && header.contains(&"p_x_mm"), "{header:?}");
    for line in csv.lines().skip(1) {
        for (name, cell) in header.iter().zip(line.split(',')) {
            assert!(
                !cell.contains('e')
                    || !cell.chars().any(|c| c.is_ascii_digit())
                    || name.ends_with("body")
                    || *name == "material",
                "{name} = {cell}"
            );
            assert!(
                !cell.starts_with("-0.00") || cell.chars().skip(1).any(|c| c.is_ascii_digit() && c != '0'),
                "{name} = {cell}"
            );
            if name.ends_with("_mm") && !cell.is_empty() {
                let decimals = cell.split_once('.').map_or(0, |(_, d)| d.len());
                assert_eq!(decimals, 2, "{name} = {cell}");
            }
        }
    }
}

/// The report's plots, rendered and kept as snapshots (looked at): a balanced design's residual
/// torque is zero to round-off, drawn flat inside its tolerance band and said so, not as a
/// full-height jagged curve of ±1e-15 N·m.
#[test]
fn the_reports_residual_torque_is_zero_to_round_off_and_drawn_flat() {
    let p = reference();
    let html = export::report::report(
        &bal(&p),
        &export::report::ReportInputs { date: "2026-12-15".into(), ..Default::default() },
    )
    .unwrap();
    assert!(html.contains("The residual torque at J1: zero to round-off"), "no round-off caption");
    let figures: Vec<&str> = html.split("<svg").skip(1).map(|s| s.split("</svg>").next().unwrap()).collect();
    let torque = figures.iter().find(|f| f.contains("aria-label=\"Residual torque at J1\"")).expect("the torque plot");
    let svg = format!("<svg{torque}</svg>");
    // The curve lies on the zero line: its y coordinates all within a pixel of each other.
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let line = doc.descendants().find(|n| n.tag_name().name() == "polyline").unwrap();
    let ys: Vec<f64> =
        line.attribute("points").unwrap().split(' ').map(|p| p.split(',').nth(1).unwrap().parse().unwrap()).collect();
    let spread =
        ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - ys.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(spread < 1.0, "the round-off is drawn {spread} px high");
    check_snapshot(&render(&svg, 1.0), "report_torque_j1");
    let energy = figures.iter().find(|f| f.contains("aria-label=\"Energy along J1\"")).expect("the energy plot");
    check_snapshot(&render(&format!("<svg{energy}</svg>"), 1.0), "report_energy_j1");
}

/// The report is data first (issue 23 §3): the reference design's `ReportData` says what the
/// page will, checked without HTML, and serialises; text from the project is escaped by the
/// writer's structure, wherever it lands.
#[test]
fn the_report_is_data_first_and_escapes_by_structure() {
    let mut p = reference();
    let inputs = export::report::ReportInputs { date: "2026-12-17".into(), ..Default::default() };
    let d = export::report::data(&bal(&p), &inputs).unwrap();
    assert!(d.summary.balanced);
    assert_eq!(d.summary.links, 3);
    assert_eq!(d.equations.len(), d.summary.equations);
    assert!(d.equations.iter().all(|e| e.met), "{:?}", d.equations.iter().map(|e| e.residual_nm).collect::<Vec<_>>());
    assert_eq!(d.joints.len(), 2);
    for j in &d.joints {
        assert_eq!(j.angle_deg.len(), 181);
        assert!(j.largest_nm <= j.tolerance_nm, "J{}: {} N·m", j.joint, j.largest_nm);
        // Spring plus gravity is the total, pose by pose.
        for i in 0..j.angle_deg.len() {
            assert!((j.spring_j[i] + j.gravity_j[i] - j.total_j[i]).abs() < 1e-9);
        }
    }
    assert!(d.rig.is_none() && d.tolerance.is_none() && d.payload.is_none() && d.identified.is_none());
    let json = serde_json::to_value(&d).unwrap();
    assert!(json["summary"]["parameters"].as_array().is_some_and(|a| !a.is_empty()));
    // Escaping: a name and description with markup come out as text.
    p.name = "<script>alert(1)</script> & co".into();
    p.description = "\"quoted\" <b>bold</b>".into();
    let html = export::report::render(&export::report::data(&bal(&p), &inputs).unwrap());
    assert!(!html.contains("<script>") && !html.contains("<b>bold"), "unescaped markup");
    assert!(html.contains("&lt;script&gt;alert(1)&lt;/script&gt; &amp; co"));
    assert!(html.contains("&quot;quoted&quot; &lt;b&gt;bold&lt;/b&gt;"));
}
