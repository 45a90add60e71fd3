//! The design report: one self-contained HTML file (no network; figures inline as SVG) with the
//! design summary and parameters, the design equations with residuals, the verification, the
//! energy and torque plots, each band material's fit, the subdivisions (drawing and clearance),
//! the rig comparison, tolerance and identification results where they were computed, and the
//! cut list. Print CSS makes the browser's Print a clean A4 PDF.

use std::fmt::Write;

use super::bom::Bom;
use super::esc;
use super::plot::{BLUE, GREEN, GREY, ORANGE, PURPLE, Plot, RED, Series, Style};
use crate::arm::identify::Identified;
use crate::arm::rig::{SetComparison, Site};
use crate::balanced::Balanced;
use crate::bands::plots::BandPlots;
use crate::error::Result;
use crate::linkage::analysis::{balance_summary, energy_sweep};
use crate::linkage::stiffness::DesignEquations;
use crate::robust::payload::PayloadReport;
use crate::robust::tolerance::ToleranceReport;
use crate::units::Unit;

/// What a report shows beyond the project: results computed for it (each optional).
#[derive(Debug, Clone, Default)]
pub struct ReportInputs<'a> {
    /// The date on the title (YYYY-MM-DD).
    pub date: String,
    /// Joint angles (rad) of the drawing; the reference pose when `None`.
    pub pose_rad: Option<Vec<f64>>,
    /// The rig comparison (and the name of its file).
    pub rig: Option<(&'a str, &'a [SetComparison])>,
    pub identified: Option<&'a Identified>,
    pub tolerance: Option<&'a ToleranceReport>,
    pub payload: Option<&'a PayloadReport>,
    /// Which of the session's results were computed for an earlier version of the design (it
    /// changed since): they are reported, marked so.
    pub stale: Stale,
}

/// Results computed before the design's last change.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stale {
    pub rig: bool,
    pub identified: bool,
    pub tolerance: bool,
    pub payload: bool,
}

/// The section headings, in order (the ones without data are left out).
pub const SECTIONS: [&str; 11] = [
    "Design summary",
    "Design equations",
    "Verification",
    "Energy and torque",
    "Band materials",
    "Subdivisions",
    "Rig comparison",
    "Tolerance analysis",
    "Payload range",
    "Identification",
    "Cut list",
];

/// The note a section of a stale result opens with.
fn stale_note(stale: bool) -> &'static str {
    if stale {
        "<p class=\"bad\">Computed for an earlier version of this design (it changed since): these numbers are not the current design's; compute them again.</p>"
    } else {
        ""
    }
}

const CSS: &str = r#"
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; font-size: 10.5pt; color: #222; margin: 2em auto; max-width: 190mm; line-height: 1.35; }
h1 { font-size: 18pt; margin-bottom: 0.2em; }
h2 { font-size: 13pt; border-bottom: 1px solid #999; padding-bottom: 2px; margin-top: 1.6em; }
h3 { font-size: 11pt; margin-bottom: 0.3em; }
table { border-collapse: collapse; margin: 0.4em 0 0.8em; font-size: 9pt; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
th { background: #f0f0f0; }
td.l, th.l { text-align: left; }
td:has(code.terms) { text-align: left; }
code { font-size: 8.5pt; }
.ok { color: #1b7f2a; font-weight: bold; }
.bad { color: #b3261e; font-weight: bold; }
.meta { color: #555; }
svg.plot { width: 100%; max-width: 170mm; height: auto; display: block; margin: 0.3em 0; }
.drawing svg { width: 100%; height: auto; border: 1px solid #ddd; }
figure { margin: 0.5em 0; break-inside: avoid; page-break-inside: avoid; }
figcaption { font-size: 9pt; color: #555; }
@page { size: A4; margin: 15mm; }
@media print {
  body { margin: 0; max-width: none; }
  h2 { break-after: avoid; page-break-after: avoid; }
  table, figure, svg { break-inside: avoid; page-break-inside: avoid; }
  section { break-inside: auto; }
}
"#;

/// A number with 4 significant digits (plain where it reads well).
fn num(x: f64) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{:.*}", digits, x)
    } else {
        format!("{x:.3e}")
    }
}

fn row(cells: &[String]) -> String {
    let mut s = String::from("<tr>");
    for (i, c) in cells.iter().enumerate() {
        let cls = if i == 0 { " class=\"l\"" } else { "" };
        let _ = write!(s, "<td{cls}>{c}</td>");
    }
    s.push_str("</tr>");
    s
}

fn head(cells: &[&str]) -> String {
    let mut s = String::from("<tr>");
    for (i, c) in cells.iter().enumerate() {
        let cls = if i == 0 { " class=\"l\"" } else { "" };
        let _ = write!(s, "<th{cls}>{}</th>", esc(c));
    }
    s.push_str("</tr>");
    s
}

fn verdict(ok: bool, yes: &str, no: &str) -> String {
    if ok { format!("<span class=\"ok\">{yes}</span>") } else { format!("<span class=\"bad\">{no}</span>") }
}

fn section(out: &mut String, id: &str, title: &str, body: &str) {
    let _ = write!(out, "<section id=\"{id}\"><h2>{}</h2>\n{body}\n</section>\n", esc(title));
}

fn figure(svg: &str, caption: &str) -> String {
    format!("<figure>{svg}<figcaption>{}</figcaption></figure>", esc(caption))
}

/// The report of `project` as one HTML document.
pub fn report(balanced: &Balanced, inputs: &ReportInputs) -> Result<String> {
    let project = balanced.project();
    let design = balanced.design().clone();
    let linkage = design.linkage();
    let n_joints = linkage.links() - 1;
    let eqs = DesignEquations::derive(linkage);
    let summary = balance_summary(&eqs, &design, 1e-9);
    let phi = super::drawing_pose(project, &design, inputs.pose_rad.as_deref())?;
    let pose = crate::linkage::pose::pose_from_joint_angles(&phi);
    let reports = super::subdivision_reports(project, &design, &pose)?;
    let sheet = super::sheet_with(project, &design, &phi, &reports, &inputs.date)?;
    // The cut list is of the reference pose: the drawing's reports serve when it is drawn there.
    let bom: Bom = if phi == super::drawing_pose(project, &design, None)? {
        super::bom::bom_with(project, &reports)?
    } else {
        super::bom::bom(balanced)?
    };
    let unknowns = project.unknowns()?;
    let title = if project.name.is_empty() { "Poise design".to_string() } else { project.name.clone() };

    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{CSS}</style></head><body>\n",
        esc(&title)
    );
    let _ = writeln!(
        out,
        "<header><h1>{}</h1><p class=\"meta\">{}Design report, {}; Poise {}.</p></header>",
        esc(&title),
        if project.description.is_empty() { String::new() } else { format!("{}<br>", esc(&project.description)) },
        esc(&inputs.date),
        env!("CARGO_PKG_VERSION")
    );

    // Design summary and parameters.
    let mut body = format!(
        "<p>{} links (link 1 the fixed world), {} springs, {} design equations; {}.</p>",
        linkage.links(),
        linkage.springs().len(),
        eqs.len(),
        verdict(summary.balanced, "balanced", "not balanced")
    );
    let springs: Vec<String> = linkage
        .springs()
        .iter()
        .enumerate()
        .map(|(i, s)| format!("spring {}: link {} to link {}", i + 1, s.from, s.to))
        .collect();
    let _ = write!(body, "<p>{}.</p>", esc(&springs.join("; ")));
    // A band law used beyond the stretch it was fitted to is said beside the verdict.
    if !project.spring_bands.is_empty() {
        let ws = project.workspace.clone().unwrap_or_default();
        if let Ok(checks) =
            crate::bands::material::check_bands_in(&design, &project.materials, &project.spring_bands, &ws)
        {
            for w in crate::bands::material::extrapolations(&checks) {
                let _ = write!(
                    body,
                    "<p class=\"bad\">The band law is extrapolated over the workspace: {}. Forces and torques computed with it there are not the prototype's.</p>",
                    esc(&w)
                );
            }
        }
    }
    body.push_str("<table>");
    body.push_str(&head(&["parameter", "value", "unit", ""]));
    for (p, v) in design.named_values() {
        // In the workbench's units: lengths in millimetres.
        let u = if unknowns.contains(&p) { "unknown (solved)" } else { "" };
        let unit = Unit::of_param(p);
        body.push_str(&row(&[format!("<code>{p}</code>"), unit.number(v), unit.symbol().to_string(), u.into()]));
    }
    body.push_str("</table>");
    section(&mut out, "summary", SECTIONS[0], &body);

    // Design equations.
    let mut body = String::from(
        "<p>Each equation is an off-diagonal entry of the stiffness matrix K<sub>t</sub>; the design is balanced when all vanish. Residuals in N·m.</p><table>",
    );
    body.push_str(&head(&["equation", "residual", "met", "terms"]));
    for (i, e) in eqs.equations().iter().enumerate() {
        body.push_str(&row(&[
            format!("<code>{}</code>", esc(&e.name())),
            Unit::Torque.residual(summary.residuals[i]),
            verdict(summary.met[i], "yes", "no"),
            format!("<code class=\"terms\">{}</code>", esc(&eqs.format_human(i))),
        ]));
    }
    body.push_str("</table>");
    section(&mut out, "equations", SECTIONS[1], &body);

    // Verification.
    let e = &summary.energy;
    let mut body = format!(
        "<p>The independent energy check over {} poses: the total potential energy varies by {} against terms of {} ({}); the largest residual joint torque is {}.</p><table>",
        e.poses,
        Unit::Energy.residual(e.energy_spread),
        Unit::Energy.show(e.energy_scale),
        verdict(e.balanced, "within tolerance", "not constant"),
        Unit::Torque.residual(e.max_joint_torque)
    );
    body.push_str(&head(&["joint", "largest residual torque"]));
    for (i, t) in e.joint_torques.iter().enumerate() {
        body.push_str(&row(&[format!("J{}", i + 1), Unit::Torque.residual(*t)]));
    }
    body.push_str("</table>");
    section(&mut out, "verification", SECTIONS[2], &body);

    // Energy and torque along each joint's full turn, the others at the drawn pose.
    let mut body = String::new();
    for j in 1..=n_joints {
        let s = energy_sweep(&design, &phi, j, 181);
        let deg =
            |v: &[f64]| -> Vec<[f64; 2]> { s.angle_rad.iter().zip(v).map(|(a, y)| [a.to_degrees(), *y]).collect() };
        let energy = Plot::new(&format!("Energy along J{j}"), &format!("J{j} angle (deg)"), "energy (J)")
            .with(Series::new("spring", deg(&s.spring_j), Style::Line, ORANGE))
            .with(Series::new("gravity", deg(&s.gravity_j), Style::Line, BLUE))
            .with(Series::new("total", deg(&s.total_j), Style::Line, GREEN));
        let mut torque = Plot::new(&format!("Residual torque at J{j}"), &format!("J{j} angle (deg)"), "torque (N·m)")
            .with(Series::new("residual torque", deg(&s.torque_nm), Style::Line, RED));
        // Round-off is not a curve: within the balance tolerance it is drawn flat, inside the
        // tolerance band, and said so.
        let largest = s.torque_nm.iter().fold(0.0f64, |m, t| m.max(t.abs()));
        let tol = (1e-9 * summary.energy.energy_scale).max(1e-12);
        let caption = if largest <= tol {
            torque.y_range = Some([-2.0 * tol, 2.0 * tol]);
            torque.y_band = Some([-tol, tol]);
            format!(
                "The residual torque at J{j}: zero to round-off (largest {}; shaded: the balance tolerance ±{}).",
                Unit::Torque.residual(largest),
                crate::limits::show_rounded(tol, 2)
            )
        } else {
            format!("The residual torque at J{j} (zero when balanced; largest {}).", Unit::Torque.show(largest))
        };
        body.push_str(&figure(
            &energy.to_svg(),
            &format!("Spring, gravity and total energy along a full turn of J{j}."),
        ));
        body.push_str(&figure(&torque.to_svg(), &caption));
    }
    section(&mut out, "plots", SECTIONS[3], &body);

    // Band materials.
    let mut body = String::new();
    if project.materials.is_empty() {
        body.push_str("<p>No band materials in this project.</p>");
    }
    for m in &project.materials {
        let _ = write!(body, "<h3>{}</h3>", esc(&m.name));
        let g = &m.geometry;
        let _ = write!(
            body,
            "<p>Band {} mm long, {} mm² in section, {} strand(s); from <code>{}</code>.</p>",
            num(g.length0_m * 1e3),
            num(g.area_m2 * 1e6),
            g.strands,
            esc(&m.source)
        );
        let Some(c) = &m.result else {
            body.push_str("<p class=\"bad\">Not fitted.</p>");
            continue;
        };
        let bp = BandPlots::of(m);
        let mut fit = Plot::new("Force against stretch", "stretch λ", "force (N)");
        let colours = [GREY, BLUE, PURPLE, ORANGE];
        for (i, (cycle, pts)) in bp.branches.iter().enumerate() {
            fit = fit.with(Series::new(
                &format!("cycle {cycle}"),
                pts.clone(),
                Style::Points,
                colours[i % colours.len()],
            ));
        }
        fit = fit.with(Series::new(&format!("fit ({:?})", c.fit.model), bp.curve.clone(), Style::Line, RED));
        body.push_str(&figure(&fit.to_svg(), "The loading branches and the fitted hyperelastic law."));
        let res = Plot::new("Fit residuals", "stretch λ", "relative error (%)").with(Series::new(
            "residual",
            bp.residuals.clone(),
            Style::Points,
            RED,
        ));
        body.push_str(&figure(&res.to_svg(), "The fit's relative error over the fitted range."));
        if let Some(z) = &c.zfls {
            let mut zp = Plot::new("Zero-free-length view", "band length (m)", "force (N)")
                .with(Series::new("measured", bp.force_length.clone(), Style::Points, BLUE))
                .with(Series::new("ZFLS line", bp.zfls_line.clone(), Style::Dashed, GREEN));
            zp.x_band = Some(z.range);
            body.push_str(&figure(
                &zp.to_svg(),
                "Force against length with the best zero-free-length line; shaded: the range where it holds.",
            ));
            let _ = write!(
                body,
                "<p>Zero-free-length stiffness {} N/m per band over {}–{} mm of band length.</p>",
                num(z.zfls_k),
                num(z.range[0] * 1e3),
                num(z.range[1] * 1e3)
            );
        }
    }
    section(&mut out, "bands", SECTIONS[4], &body);

    // Subdivisions: the drawing and the checks.
    let mut body = format!(
        "<div class=\"drawing\">{}</div><p class=\"meta\">The design at joint angles {} deg (scaled to the page here; the workshop drawing states its scale, and its DXF is 1:1).</p>",
        super::svg::to_svg(&sheet),
        sheet.pose_deg.iter().map(|a| format!("{a:.1}")).collect::<Vec<_>>().join(", ")
    );
    if reports.is_empty() {
        body.push_str("<p>No subdivided springs.</p>");
    }
    for r in &reports {
        let _ = write!(
            body,
            "<h3>Spring {}{}</h3><p>{} physical springs; equivalence: {} (largest force error {} N, moment error {} N·m over the workspace; energy offset spread {} J).</p>",
            r.spring,
            if r.name.is_empty() { String::new() } else { format!(": {}", esc(&r.name)) },
            r.leaves.len(),
            verdict(r.check.exact(), "exact", "not exact"),
            num(r.workspace_max_force_error),
            num(r.workspace_max_moment_error),
            num(r.energy_offset_spread_j)
        );
        if !r.clearance.is_empty() {
            body.push_str("<table>");
            body.push_str(&head(&["limb", "least clearance (mm)", "at physical spring", "poses cutting"]));
            for c in &r.clearance {
                body.push_str(&row(&[
                    esc(&c.limb),
                    num(c.min_clearance_m * 1e3),
                    format!("{}.{}", r.spring, c.leaf + 1),
                    format!("{} of {}", c.poses_cutting, c.poses),
                ]));
            }
            body.push_str("</table>");
        }
        for w in &r.warnings {
            let _ = write!(body, "<p class=\"bad\">{}</p>", esc(w));
        }
    }
    section(&mut out, "subdivisions", SECTIONS[5], &body);

    // Rig comparison.
    if let Some((file, sets)) = inputs.rig {
        let mut body = stale_note(inputs.stale.rig).to_string();
        let _ = write!(
            body,
            "<p>Readings from <code>{}</code>, against the ideal lines (and the predicted ones where springs are banded).</p><table>",
            esc(file)
        );
        body.push_str(&head(&[
            "set (φ1, φ2, φ4, type)",
            "RMS (N)",
            "max (N)",
            "φ3 ≤ 70° RMS",
            "φ3 ≥ 90° RMS",
            "friction (N)",
        ]));
        for s in sets {
            body.push_str(&row(&[
                format!("{}°, {}°, {}°, {}", num(s.phi1_deg), num(s.phi2_deg), num(s.phi4_deg), s.kind),
                num(s.all.rms),
                num(s.all.max),
                num(s.low.rms),
                num(s.high.rms),
                s.hysteresis_n.map_or("n/a".into(), num),
            ]));
        }
        body.push_str("</table>");
        for s in sets.iter().take(12) {
            let pick = |site: Site, f: &dyn Fn(&crate::arm::rig::Compared) -> Option<f64>| -> Vec<[f64; 2]> {
                s.points.iter().filter(|c| c.site == site).filter_map(|c| f(c).map(|y| [c.phi3_deg, y])).collect()
            };
            let mut p = Plot::new(
                &format!(
                    "Set φ1 = {}°, φ2 = {}°, φ4 = {}°, type {}",
                    num(s.phi1_deg),
                    num(s.phi2_deg),
                    num(s.phi4_deg),
                    s.kind
                ),
                "φ3 elevation (deg)",
                "force (N)",
            )
            .with(Series::new("elbow, measured", pick(Site::Elbow, &|c| Some(c.measured_n)), Style::Points, RED))
            .with(Series::new(
                "elbow, ideal",
                pick(Site::Elbow, &|c| Some(c.ideal_n)),
                Style::Dashed,
                GREEN,
            ));
            let pred = pick(Site::Elbow, &|c| c.predicted_n);
            if !pred.is_empty() {
                p = p.with(Series::new("elbow, predicted", pred, Style::Line, PURPLE));
            }
            if s.kind == 'B' {
                p = p
                    .with(Series::new(
                        "wrist, measured",
                        pick(Site::Wrist, &|c| Some(c.measured_n)),
                        Style::Points,
                        BLUE,
                    ))
                    .with(Series::new("wrist, ideal", pick(Site::Wrist, &|c| Some(c.ideal_n)), Style::Dashed, ORANGE));
            }
            // Ideal lines over φ3 in order.
            for se in &mut p.series {
                se.points.sort_by(|a, b| a[0].total_cmp(&b[0]));
            }
            body.push_str(&figure(&p.to_svg(), "Measured forces (down and up runs) against the ideal line."));
        }
        section(&mut out, "rig", SECTIONS[6], &body);
    }

    // Tolerance analysis.
    if let Some(t) = inputs.tolerance {
        let mut body = stale_note(inputs.stale.tolerance).to_string();
        let _ = write!(
            body,
            "<p>{} samples ({:?}) over {} poses. Vertical force error at the point {} on link {}: median {} N, 95 % {} N, largest {} N (nominal {}); worst case over {} corners {} N.</p><table>",
            t.samples,
            t.distribution,
            t.poses,
            crate::units::point_mm(t.point.local_m[0], t.point.local_m[1]),
            t.point.link,
            num(t.point_force_error_n.p50),
            num(t.point_force_error_n.p95),
            num(t.point_force_error_n.max),
            Unit::Force.residual(t.nominal_point_force_error_n),
            t.worst_case.corners,
            num(t.worst_case.point_force_error_n)
        );
        body.push_str(&head(&["joint", "median (N·m)", "95 % (N·m)", "largest (N·m)"]));
        for j in &t.joint_torque_nm {
            body.push_str(&row(&[format!("J{}", j.joint), num(j.p50), num(j.p95), num(j.max)]));
        }
        body.push_str("</table><table>");
        body.push_str(&head(&["tolerance", "share of the variance"]));
        for s in &t.sensitivity {
            body.push_str(&row(&[format!("<code>{}</code>", esc(&s.param)), format!("{:.1} %", 100.0 * s.share)]));
        }
        body.push_str("</table>");
        section(&mut out, "tolerance", SECTIONS[7], &body);
    }

    // Payload range.
    if let Some(r) = inputs.payload {
        let mut body = stale_note(inputs.stale.payload).to_string();
        let _ = write!(
            body,
            "<p>Payload at link {} {}, re-balanced by {}: {}.</p><table>",
            r.point.link,
            crate::units::point_mm(r.point.local_m[0], r.point.local_m[1]),
            esc(&r.adjust.join(", ")),
            match r.covered_kg {
                Some([a, b]) => format!("covers {} to {}", Unit::Mass.show(a), Unit::Mass.show(b)),
                None => "covers no payload".into(),
            }
        );
        let unit_of = |n: &str| match n {
            "d" | "b" | "c" => Unit::Length,
            _ => n.parse::<crate::Param>().map_or(Unit::Plain, Unit::of_param),
        };
        let mut cols: Vec<String> = vec!["payload (kg)".into()];
        cols.extend(r.adjust.iter().map(|n| format!("{n} ({})", unit_of(n).symbol())));
        cols.push("".into());
        let cols: Vec<&str> = cols.iter().map(String::as_str).collect();
        body.push_str(&head(&cols));
        for p in &r.points {
            let mut cells = vec![Unit::Mass.number(p.mass_kg)];
            cells.extend(r.adjust.iter().map(|n| p.adjustment.get(n).map_or("—".into(), |v| unit_of(n).number(*v))));
            cells.push(match (p.balanced, p.within_travel) {
                (true, true) => verdict(true, "balanced", ""),
                (true, false) => verdict(false, "", "beyond travel"),
                _ => verdict(false, "", &esc(p.note.as_deref().unwrap_or("not balanced"))),
            });
            body.push_str(&row(&cells));
        }
        body.push_str("</table>");
        for (n, t) in &r.travel {
            let u = unit_of(n);
            let _ = write!(
                body,
                "<p>Travel of {}: {} to {} ({}).</p>",
                esc(n),
                u.show(t[0]),
                u.show(t[1]),
                esc(r.travel_from.get(n).map_or("given", String::as_str))
            );
        }
        section(&mut out, "payload", SECTIONS[8], &body);
    }

    // Identification.
    if let Some(r) = inputs.identified {
        let mut body = stale_note(inputs.stale.identified).to_string();
        let _ = write!(
            body,
            "<p>From {} forces: RMS {} N before, {} N after; rank {}, condition {}.</p><table>",
            r.readings,
            num(r.rms_before_n),
            num(r.rms_after_n),
            r.rank,
            num(r.condition)
        );
        body.push_str(&head(&["parameter", "identified", "was", "95 % interval"]));
        for (name, e) in &r.parameters {
            let (v, ci) = match (e.value, e.ci95) {
                (Some(v), Some(ci)) => (num(v), format!("{} to {}", num(ci[0]), num(ci[1]))),
                _ => ("not identified alone".into(), String::new()),
            };
            body.push_str(&row(&[format!("<code>{}</code>", esc(name)), v, num(e.start), ci]));
        }
        body.push_str("</table>");
        for c in &r.combinations {
            let _ = write!(
                body,
                "<p>{} cannot be told apart: the readings see only <code>{}</code> = {}.</p>",
                esc(&c.params.join(" and ")),
                esc(&c.expr),
                num(c.value)
            );
        }
        let mm = |x: Option<f64>| x.map_or("none".to_string(), |v| format!("{v:+.2} mm"));
        let _ = write!(
            body,
            "<p>Re-balance as built: d {}, and b {} (or c {}).</p>",
            mm(r.adjustment.d_mm),
            mm(r.adjustment.b_mm),
            mm(r.adjustment.c_mm)
        );
        if let Some(n) = &r.adjustment_note {
            let _ = write!(body, "<p class=\"bad\">{}</p>", esc(n));
        }
        section(&mut out, "identification", SECTIONS[9], &body);
    }

    // Cut list.
    let mut body = String::from("<table>");
    body.push_str(&head(&[
        "spring",
        "material",
        "bands",
        "k (N/m)",
        "unloaded (mm)",
        "mounted (mm)",
        "stretch",
        "in range",
        "P (body: x, y, z mm)",
        "Q (body: x, y, z mm)",
    ]));
    let mm = |v: f64| Unit::Length.number(v);
    let pt = |b: &str, p: [f64; 3]| format!("{}: {}, {}, {}", esc(b), mm(p[0]), mm(p[1]), mm(p[2]));
    for s in &bom.springs {
        body.push_str(&row(&[
            format!("{}.{}", s.spring, s.leaf),
            s.material.as_deref().map_or("ideal".into(), esc),
            match (s.bands, s.bands_exact) {
                (Some(b), Some(x)) => format!("{b} ({})", num(x)),
                (Some(b), None) => b.to_string(),
                _ => String::new(),
            },
            Unit::Stiffness.number(s.k_n_per_m),
            s.unloaded_length_m.map_or(String::new(), mm),
            mm(s.mount_length_m),
            s.stretch_range
                .map_or(String::new(), |r| format!("{}–{}", Unit::Ratio.number(r[0]), Unit::Ratio.number(r[1]))),
            s.in_range.map_or(String::new(), |ok| verdict(ok, "yes", "no")),
            pt(&s.p_body, s.p_local_m),
            pt(&s.q_body, s.q_local_m),
        ]));
    }
    body.push_str("</table>");
    if !bom.parts.is_empty() {
        body.push_str("<table>");
        body.push_str(&head(&["part", "kind", "shape", "holes"]));
        for p in &bom.parts {
            body.push_str(&row(&[
                format!("spring {}, {}", p.spring, esc(&p.body)),
                esc(&p.kind),
                esc(&p.shape),
                p.holes.to_string(),
            ]));
        }
        body.push_str("</table>");
    }
    section(&mut out, "cut-list", SECTIONS[10], &body);
    out.push_str("</body></html>\n");
    Ok(out)
}
