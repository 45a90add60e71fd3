//! The design report: one self-contained HTML file (no network; figures inline as SVG) with the
//! design summary and parameters, the design equations with residuals, the verification, the
//! energy and torque plots, each band material's fit, the subdivisions (drawing and clearance),
//! the rig comparison, tolerance and identification results where they were computed, and the
//! cut list. Print CSS makes the browser's Print a clean A4 PDF.

use serde::Serialize;

use super::Sheet;
use super::bom::Bom;
use super::esc;
use super::plot::{BLUE, GREEN, GREY, ORANGE, PURPLE, Plot, RED, Series, Style};
use crate::arm::identify::{Identified, show_value};
use crate::arm::rig::{SetComparison, Site};
use crate::balanced::Built;
use crate::bands::plots::BandPlots;
use crate::error::Result;
use crate::linkage::analysis::{balance_summary, energy_sweep};
use crate::linkage::energy::EnergyReport;
use crate::linkage::stiffness::DesignEquations;
use crate::robust::payload::PayloadReport;
use crate::robust::tolerance::ToleranceReport;
use crate::subdivision::spec::SubdivisionReport;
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
pub const SECTIONS: [&str; 12] = [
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
    "Patient",
    "Cut list",
];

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
        crate::units::plain(x, 4)
    }
}

// ---------------------------------------------------------------------------------------------
// The data: everything the report shows, computed first (no HTML).

/// Everything the report shows, computed from the balanced design and the session's results:
/// plain data, serialisable, testable without HTML. [`render`] writes it.
#[derive(Debug, Clone, Serialize)]
pub struct ReportData {
    pub title: String,
    /// Where the design reported is not balanced (a prototype documented as built), its verdict,
    /// at the report's head.
    pub warning: Option<String>,
    pub description: String,
    pub date: String,
    pub version: String,
    pub summary: Summary,
    pub equations: Vec<EquationRow>,
    /// The energy check over the workspace.
    pub energy: EnergyReport,
    /// Where springs are steel springs behind wires and pulleys: the energy check with the coil
    /// law over the workspace (the check above is of the ideal springs).
    pub steel: Option<crate::coil::fit::RealisedCheck>,
    /// Energy and residual torque along each joint's full turn, the others at the drawn pose.
    pub joints: Vec<JointSweep>,
    pub materials: Vec<MaterialData>,
    /// The drawing (the pose it is drawn at) and the subdivided springs' checks there.
    pub sheet: Sheet,
    pub subdivisions: Vec<SubdivisionReport>,
    pub rig: Option<RigData>,
    pub tolerance: Option<Stamped<ToleranceReport>>,
    pub payload: Option<Stamped<PayloadReport>>,
    pub identified: Option<Stamped<Identified>>,
    /// The cut list at the reference pose.
    pub bom: Bom,
    /// The person an arm-support project was fitted to, fitted again from the stored patient.
    pub patient: Option<crate::arm::patient::PatientReport>,
}

/// A session result, and whether it was computed for an earlier version of the design.
#[derive(Debug, Clone, Serialize)]
pub struct Stamped<T> {
    pub result: T,
    pub stale: bool,
}

#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub links: usize,
    /// Each spring's (from, to) links.
    pub springs: Vec<[usize; 2]>,
    pub equations: usize,
    /// The one verdict ([`crate::Verification`]): equations met and energy constant.
    pub balanced: bool,
    /// Where the band law is used beyond the stretch it was fitted to, in words.
    pub extrapolations: Vec<String>,
    pub parameters: Vec<ParamRow>,
}

#[derive(Debug, Clone, Serialize)]
pub struct ParamRow {
    pub name: String,
    /// SI.
    pub value: f64,
    #[serde(skip)]
    pub unit: Unit,
    pub unknown: bool,
}

#[derive(Debug, Clone, Serialize)]
pub struct EquationRow {
    pub name: String,
    pub residual_nm: f64,
    pub met: bool,
    /// The equation as the engineer writes it.
    pub terms: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct JointSweep {
    pub joint: usize,
    pub angle_deg: Vec<f64>,
    pub spring_j: Vec<f64>,
    pub gravity_j: Vec<f64>,
    pub total_j: Vec<f64>,
    pub torque_nm: Vec<f64>,
    /// The largest residual torque along the turn.
    pub largest_nm: f64,
    /// The balance tolerance on torque (the energy check's, relative to the energy's terms):
    /// below it the residual is round-off.
    pub tolerance_nm: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct MaterialData {
    pub name: String,
    pub source: String,
    pub length0_m: f64,
    pub area_m2: f64,
    pub strands: u32,
    /// The fitted model's name and what its plots show; `None`: not fitted.
    pub fit: Option<(String, BandPlots)>,
    /// The zero-free-length stiffness per band (N/m) and the band lengths it holds over (m).
    pub zfls: Option<(f64, [f64; 2])>,
}

#[derive(Debug, Clone, Serialize)]
pub struct RigData {
    pub file: String,
    pub sets: Vec<SetComparison>,
    pub stale: bool,
}

/// The report's data for `balanced` with the session's `inputs`.
pub fn data(built: &Built, inputs: &ReportInputs) -> Result<ReportData> {
    let project = built.project();
    let design = built.design().clone();
    let linkage = design.linkage();
    let eqs = DesignEquations::derive(linkage);
    // The equations judged as the solver and the verification judge them.
    let summary = balance_summary(&eqs, &design, crate::SolveOptions::default().residual_rel_tol);
    let phi = super::drawing_pose(project, &design, inputs.pose_rad.as_deref())?;
    let pose = crate::linkage::pose::pose_from_joint_angles(&phi);
    let subdivisions = super::subdivision_reports(project, &design, &pose)?;
    let mut sheet = super::sheet_with(project, &design, &phi, &subdivisions, &inputs.date)?;
    sheet.warning = built.warning();
    // The cut list is of the reference pose: the drawing's reports serve when it is drawn there.
    let bom = if phi == super::drawing_pose(project, &design, None)? {
        super::bom::bom_with(project, &subdivisions)?
    } else {
        super::bom::bom(built)?
    };
    let mut extrapolations = Vec::new();
    if !project.spring_bands.is_empty() {
        let ws = project.workspace.clone().unwrap_or_default();
        if let Ok(checks) =
            crate::bands::material::check_bands_in(&design, &project.materials, &project.spring_bands, &ws)
        {
            extrapolations = crate::bands::material::extrapolations(&checks);
        }
    }
    let parameters = design
        .named_values()
        .into_iter()
        .map(|(p, value)| ParamRow {
            name: p.to_string(),
            value,
            unit: Unit::of_param(p),
            // Marked unknown (solved) only where it was solved: as built, the stored value.
            unknown: built.unknowns().contains(&p),
        })
        .collect();
    let equations = eqs
        .equations()
        .iter()
        .enumerate()
        .map(|(i, e)| EquationRow {
            name: e.name(),
            residual_nm: summary.residuals[i],
            met: summary.met[i],
            terms: eqs.format_human(i),
        })
        .collect();
    let tolerance_nm = (crate::linkage::energy::ENERGY_REL_TOL * summary.energy.energy_scale).max(1e-12);
    let joints = (1..linkage.links())
        .map(|j| {
            let s = energy_sweep(&design, &phi, j, 181);
            JointSweep {
                joint: j,
                angle_deg: s.angle_rad.iter().map(|a| a.to_degrees()).collect(),
                largest_nm: s.torque_nm.iter().fold(0.0f64, |m, t| m.max(t.abs())),
                spring_j: s.spring_j,
                gravity_j: s.gravity_j,
                total_j: s.total_j,
                torque_nm: s.torque_nm,
                tolerance_nm,
            }
        })
        .collect();
    let materials = project
        .materials
        .iter()
        .map(|m| MaterialData {
            name: m.name.clone(),
            source: m.source.clone(),
            length0_m: m.geometry.length0_m,
            area_m2: m.geometry.area_m2,
            strands: m.geometry.strands,
            fit: m.result.as_ref().map(|c| (format!("{:?}", c.fit.model), BandPlots::of(m))),
            zfls: m.result.as_ref().and_then(|c| c.zfls.as_ref()).map(|z| (z.zfls_k, z.range)),
        })
        .collect();
    Ok(ReportData {
        title: if project.name.is_empty() { "Poise design".to_string() } else { project.name.clone() },
        warning: built.warning(),
        description: project.description.clone(),
        date: inputs.date.clone(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        summary: Summary {
            links: linkage.links(),
            springs: linkage.springs().iter().map(|s| [s.from, s.to]).collect(),
            equations: eqs.len(),
            balanced: built.verification().balanced,
            extrapolations,
            parameters,
        },
        equations,
        energy: summary.energy,
        steel: if project.spring_coils.is_empty() {
            None
        } else {
            let ws = project.workspace.clone().unwrap_or_default();
            Some(crate::coil::fit::realised_check(&design, &project.spring_coils, &ws.poses(linkage.links() - 1))?)
        },
        joints,
        materials,
        sheet,
        subdivisions,
        rig: inputs.rig.map(|(file, sets)| RigData {
            file: file.to_string(),
            sets: sets.to_vec(),
            stale: inputs.stale.rig,
        }),
        tolerance: inputs.tolerance.map(|r| Stamped { result: r.clone(), stale: inputs.stale.tolerance }),
        payload: inputs.payload.map(|r| Stamped { result: r.clone(), stale: inputs.stale.payload }),
        identified: inputs.identified.map(|r| Stamped { result: r.clone(), stale: inputs.stale.identified }),
        bom,
        patient: patient_of(project)?,
    })
}

/// The stored patient of an arm-support project fitted again on its frame (its adjustment is
/// then the project's own d and b, or c).
fn patient_of(project: &crate::io::project::Project) -> Result<Option<crate::arm::patient::PatientReport>> {
    let Some(spec) = &project.arm else { return Ok(None) };
    let Some(f) = &spec.patient else { return Ok(None) };
    let arm = spec.design()?;
    let l3 = project.design()?.get(crate::linkage::param::Param::L(3));
    Ok(Some(crate::arm::patient::fit(&arm, l3, &spec.device, &f.patient, f.pair()?, &spec.travel)?))
}

/// The report of `balanced` as one HTML document: [`data`], then [`render`].
pub fn report(built: &Built, inputs: &ReportInputs) -> Result<String> {
    Ok(render(&data(built, inputs)?))
}

// ---------------------------------------------------------------------------------------------
// The HTML: written by structure, text escaped where it is put.

/// A piece of running text.
enum Inline<'a> {
    /// Text, escaped.
    T(std::borrow::Cow<'a, str>),
    /// Text in `<code>`, escaped.
    Code(std::borrow::Cow<'a, str>),
    /// A verdict: good (green) or bad (red), escaped.
    Ok(std::borrow::Cow<'a, str>),
    Bad(std::borrow::Cow<'a, str>),
    /// A subscript, escaped.
    Sub(&'a str),
    /// An equation's terms: `<code class="terms">`, escaped (left-aligned in its cell).
    Terms(&'a str),
}

fn t<'a>(s: impl Into<std::borrow::Cow<'a, str>>) -> Inline<'a> {
    Inline::T(s.into())
}

fn code<'a>(s: impl Into<std::borrow::Cow<'a, str>>) -> Inline<'a> {
    Inline::Code(s.into())
}

fn verdict<'a>(ok: bool, yes: &'a str, no: &'a str) -> Inline<'a> {
    if ok { Inline::Ok(yes.into()) } else { Inline::Bad(no.into()) }
}

/// An HTML document under construction.
#[derive(Default)]
struct Html(String);

impl Html {
    fn inline(&mut self, parts: &[Inline]) {
        for p in parts {
            match p {
                Inline::T(s) => self.0.push_str(&esc(s)),
                Inline::Code(s) => self.0.push_str(&format!("<code>{}</code>", esc(s))),
                Inline::Ok(s) => self.0.push_str(&format!("<span class=\"ok\">{}</span>", esc(s))),
                Inline::Bad(s) => self.0.push_str(&format!("<span class=\"bad\">{}</span>", esc(s))),
                Inline::Sub(s) => self.0.push_str(&format!("<sub>{}</sub>", esc(s))),
                Inline::Terms(s) => self.0.push_str(&format!("<code class=\"terms\">{}</code>", esc(s))),
            }
        }
    }

    fn p(&mut self, class: Option<&str>, parts: &[Inline]) {
        match class {
            Some(c) => self.0.push_str(&format!("<p class=\"{}\">", esc(c))),
            None => self.0.push_str("<p>"),
        }
        self.inline(parts);
        self.0.push_str("</p>");
    }

    fn h3(&mut self, text: &str) {
        self.0.push_str(&format!("<h3>{}</h3>", esc(text)));
    }

    /// A table: the head's cells, then each row's (the first column left-aligned).
    fn table(&mut self, head: &[&str], rows: &[Vec<Vec<Inline>>]) {
        self.0.push_str("<table><tr>");
        for (i, c) in head.iter().enumerate() {
            let cls = if i == 0 { " class=\"l\"" } else { "" };
            self.0.push_str(&format!("<th{cls}>{}</th>", esc(c)));
        }
        self.0.push_str("</tr>");
        for row in rows {
            self.0.push_str("<tr>");
            for (i, cell) in row.iter().enumerate() {
                let cls = if i == 0 { " class=\"l\"" } else { "" };
                self.0.push_str(&format!("<td{cls}>"));
                self.inline(cell);
                self.0.push_str("</td>");
            }
            self.0.push_str("</tr>");
        }
        self.0.push_str("</table>");
    }

    /// A figure: SVG markup from Poise's own writers (the plot writer, the drawing) and a
    /// caption, escaped.
    fn figure(&mut self, svg: &str, caption: &str) {
        self.0.push_str(&format!("<figure>{svg}<figcaption>{}</figcaption></figure>", esc(caption)));
    }

    /// The note a section of a stale result opens with.
    fn stale(&mut self, stale: bool) {
        if stale {
            self.p(
                Some("bad"),
                &[t("Computed for an earlier version of this design (it changed since): these numbers are not the current design's; compute them again.")],
            );
        }
    }
}

/// Writes one section: its heading and what `body` puts in it.
fn section(out: &mut Html, id: &str, title: &str, body: impl FnOnce(&mut Html)) {
    out.0.push_str(&format!("<section id=\"{}\"><h2>{}</h2>\n", esc(id), esc(title)));
    body(out);
    out.0.push_str("\n</section>\n");
}

/// The report as one HTML document.
pub fn render(d: &ReportData) -> String {
    let mut h = Html::default();
    h.0.push_str(&format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{CSS}</style></head><body>\n",
        esc(&d.title)
    ));
    h.0.push_str(&format!("<header><h1>{}</h1><p class=\"meta\">", esc(&d.title)));
    if !d.description.is_empty() {
        h.0.push_str(&format!("{}<br>", esc(&d.description)));
    }
    h.0.push_str(&format!("Design report, {}; Poise {}.</p>", esc(&d.date), esc(&d.version)));
    if let Some(w) = &d.warning {
        h.p(
            Some("as-built"),
            &[Inline::Bad(format!("The design as built is {w}").into()), t(": reported as it stands, not solved.")],
        );
    }
    h.0.push_str("</header>\n");
    section(&mut h, "summary", SECTIONS[0], |h| summary(h, d));
    section(&mut h, "equations", SECTIONS[1], |h| equations(h, d));
    section(&mut h, "verification", SECTIONS[2], |h| {
        verification(h, &d.energy);
        if let Some(c) = &d.steel {
            steel_check(h, c);
        }
    });
    section(&mut h, "plots", SECTIONS[3], |h| d.joints.iter().for_each(|j| joint_plots(h, j)));
    section(&mut h, "bands", SECTIONS[4], |h| bands(h, &d.materials));
    section(&mut h, "subdivisions", SECTIONS[5], |h| subdivisions(h, d));
    if let Some(r) = &d.rig {
        section(&mut h, "rig", SECTIONS[6], |h| rig(h, r));
    }
    if let Some(t) = &d.tolerance {
        section(&mut h, "tolerance", SECTIONS[7], |h| tolerance(h, t));
    }
    if let Some(p) = &d.payload {
        section(&mut h, "payload", SECTIONS[8], |h| payload(h, p));
    }
    if let Some(r) = &d.identified {
        section(&mut h, "identification", SECTIONS[9], |h| identification(h, r));
    }
    if let Some(p) = &d.patient {
        section(&mut h, "patient", SECTIONS[10], |h| patient(h, p));
    }
    section(&mut h, "cut-list", SECTIONS[11], |h| cut_list(h, &d.bom));
    h.0.push_str("</body></html>\n");
    h.0
}

fn summary(h: &mut Html, d: &ReportData) {
    let s = &d.summary;
    h.p(
        None,
        &[
            t(format!(
                "{} links (link 1 the fixed world), {} springs, {} design equations; ",
                s.links,
                s.springs.len(),
                s.equations
            )),
            verdict(s.balanced, "balanced", "not balanced"),
            t(if d.steel.is_some() { " with ideal springs" } else { "" }),
        ]
        .into_iter()
        .chain(d.steel.iter().flat_map(|c| {
            [t("; with its steel springs behind their wires, "), verdict(c.balanced, "balanced", "not balanced")]
        }))
        .chain([t(".")])
        .collect::<Vec<_>>(),
    );
    let springs: Vec<String> =
        s.springs.iter().enumerate().map(|(i, [a, b])| format!("spring {}: link {a} to link {b}", i + 1)).collect();
    h.p(None, &[t(format!("{}.", springs.join("; ")))]);
    // A band law used beyond the stretch it was fitted to is said beside the verdict.
    for w in &s.extrapolations {
        h.p(
            Some("bad"),
            &[t(format!(
                "The band law is extrapolated over the workspace: {w}. Forces and torques computed with it there are not the prototype's."
            ))],
        );
    }
    // In the workbench's units: lengths in millimetres.
    let rows: Vec<Vec<Vec<Inline>>> = s
        .parameters
        .iter()
        .map(|p| {
            vec![
                vec![code(p.name.as_str())],
                vec![t(p.unit.number(p.value))],
                vec![t(p.unit.symbol())],
                vec![t(if p.unknown { "unknown (solved)" } else { "" })],
            ]
        })
        .collect();
    h.table(&["parameter", "value", "unit", ""], &rows);
}

fn equations(h: &mut Html, d: &ReportData) {
    h.p(
        None,
        &[
            t("Each equation is an off-diagonal entry of the stiffness matrix K"),
            Inline::Sub("t"),
            t("; the design is balanced when all vanish. Residuals in N·m."),
        ],
    );
    let rows: Vec<Vec<Vec<Inline>>> = d
        .equations
        .iter()
        .map(|e| {
            vec![
                vec![code(e.name.as_str())],
                vec![t(Unit::Torque.residual(e.residual_nm))],
                vec![verdict(e.met, "yes", "no")],
                vec![Inline::Terms(&e.terms)],
            ]
        })
        .collect();
    h.table(&["equation", "residual", "met", "terms"], &rows);
}

fn verification(h: &mut Html, e: &EnergyReport) {
    h.p(
        None,
        &[
            t(format!(
                "The independent energy check over {} poses: the total potential energy varies by {} against terms of {} (",
                e.poses,
                Unit::Energy.residual(e.energy_spread),
                Unit::Energy.show(e.energy_scale)
            )),
            verdict(e.balanced, "within tolerance", "not constant"),
            t(format!("); the largest residual joint torque is {}.", Unit::Torque.residual(e.max_joint_torque))),
        ],
    );
    let rows: Vec<Vec<Vec<Inline>>> = e
        .joint_torques
        .iter()
        .enumerate()
        .map(|(i, tq)| vec![vec![t(format!("J{}", i + 1))], vec![t(Unit::Torque.residual(*tq))]])
        .collect();
    h.table(&["joint", "largest residual torque"], &rows);
}

/// The design with its steel springs behind their wires and pulleys, by the coil law.
fn steel_check(h: &mut Html, c: &crate::coil::fit::RealisedCheck) {
    let springs: Vec<String> = c.out_of_range_poses.iter().map(|(j, _)| j.to_string()).collect();
    let worst = c.joint_torque_nm.iter().copied().fold(0.0, f64::max);
    h.p(
        None,
        &[
            t(format!(
                "With {} {} realised as {} behind wires and pulleys (the coil law, over the workspace): \
                 the energy varies by {} against {} (",
                if springs.len() == 1 { "spring" } else { "springs" },
                springs.join(", "),
                if springs.len() == 1 { "a steel spring" } else { "steel springs" },
                Unit::Energy.residual(c.energy_spread_j),
                Unit::Energy.show(c.energy_scale_j)
            )),
            verdict(c.balanced, "balanced", "not balanced"),
            t(format!("); the largest residual joint torque is {}.", Unit::Torque.residual(worst))),
        ],
    );
    for (j, n) in c.out_of_range_poses.iter().filter(|(_, n)| *n > 0) {
        h.p(Some("bad"), &[t(format!("Spring {j} leaves its zero-free-length range at {n} poses."))]);
    }
}

fn joint_plots(h: &mut Html, s: &JointSweep) {
    let j = s.joint;
    let pts = |v: &[f64]| -> Vec<[f64; 2]> { s.angle_deg.iter().zip(v).map(|(a, y)| [*a, *y]).collect() };
    let energy = Plot::new(&format!("Energy along J{j}"), &format!("J{j} angle (deg)"), "energy (J)")
        .with(Series::new("spring", pts(&s.spring_j), Style::Line, ORANGE))
        .with(Series::new("gravity", pts(&s.gravity_j), Style::Line, BLUE))
        .with(Series::new("total", pts(&s.total_j), Style::Line, GREEN));
    let mut torque = Plot::new(&format!("Residual torque at J{j}"), &format!("J{j} angle (deg)"), "torque (N·m)")
        .with(Series::new("residual torque", pts(&s.torque_nm), Style::Line, RED));
    // Round-off is not a curve: within the balance tolerance it is drawn flat, inside the
    // tolerance band, and said so.
    let tol = s.tolerance_nm;
    let caption = if s.largest_nm <= tol {
        torque.y_range = Some([-2.0 * tol, 2.0 * tol]);
        torque.y_band = Some([-tol, tol]);
        format!(
            "The residual torque at J{j}: zero to round-off (largest {}; shaded: the balance tolerance ±{}).",
            Unit::Torque.residual(s.largest_nm),
            Unit::Torque.residual(tol)
        )
    } else {
        // Along this one turn from the drawing's pose: the verification's largest residual is
        // over the random poses of the whole workspace, and may be larger.
        format!(
            "The residual torque at J{j} along this turn from the drawing's pose (zero when balanced; largest along it {}; the verification's largest is over random poses of the whole workspace).",
            Unit::Torque.residual(s.largest_nm)
        )
    };
    h.figure(&energy.to_svg(), &format!("Spring, gravity and total energy along a full turn of J{j}."));
    h.figure(&torque.to_svg(), &caption);
}

fn bands(h: &mut Html, materials: &[MaterialData]) {
    if materials.is_empty() {
        h.p(None, &[t("No band materials in this project.")]);
    }
    for m in materials {
        h.h3(&m.name);
        h.p(
            None,
            &[
                t(format!(
                    "Band {} long, {} in section, {} strand(s); from ",
                    Unit::Length.show(m.length0_m),
                    Unit::Area.show(m.area_m2),
                    m.strands
                )),
                code(m.source.as_str()),
                t("."),
            ],
        );
        let Some((model, bp)) = &m.fit else {
            h.p(Some("bad"), &[t("Not fitted.")]);
            continue;
        };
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
        fit = fit.with(Series::new(&format!("fit ({model})"), bp.curve.clone(), Style::Line, RED));
        h.figure(&fit.to_svg(), "The loading branches and the fitted hyperelastic law.");
        let res = Plot::new("Fit residuals", "stretch λ", "relative error (%)").with(Series::new(
            "residual",
            bp.residuals.clone(),
            Style::Points,
            RED,
        ));
        h.figure(&res.to_svg(), "The fit's relative error over the fitted range.");
        if let Some((k, range)) = m.zfls {
            let mut zp = Plot::new("Zero-free-length view", "band length (m)", "force (N)")
                .with(Series::new("measured", bp.force_length.clone(), Style::Points, BLUE))
                .with(Series::new("ZFLS line", bp.zfls_line.clone(), Style::Dashed, GREEN));
            zp.x_band = Some(range);
            h.figure(
                &zp.to_svg(),
                "Force against length with the best zero-free-length line; shaded: the range where it holds.",
            );
            h.p(
                None,
                &[t(format!(
                    "Zero-free-length stiffness {} per band over {} of band length.",
                    Unit::Stiffness.show(k),
                    Unit::Length.range(range[0], range[1])
                ))],
            );
        }
    }
}

fn subdivisions(h: &mut Html, d: &ReportData) {
    h.0.push_str(&format!("<div class=\"drawing\">{}</div>", super::svg::to_svg(&d.sheet)));
    let pose: Vec<String> = d.sheet.pose_deg.iter().map(|a| Unit::Angle.show(a.to_radians())).collect();
    h.p(
        Some("meta"),
        &[t(format!(
            "The design at joint angles {} (scaled to the page here; the workshop drawing states its scale, and its DXF is 1:1).",
            pose.join(", ")
        ))],
    );
    if d.subdivisions.is_empty() {
        h.p(None, &[t("No subdivided springs.")]);
    }
    for r in &d.subdivisions {
        h.h3(&format!(
            "Spring {}{}",
            r.spring,
            if r.name.is_empty() { String::new() } else { format!(": {}", r.name) }
        ));
        h.p(
            None,
            &[
                t(format!("{} physical springs; equivalence: ", r.leaves.len())),
                verdict(r.check.exact(), "exact", "not exact"),
                t(format!(
                    " (largest force error {}, moment error {} over the workspace; energy offset spread {}).",
                    Unit::Force.residual(r.workspace_max_force_error),
                    Unit::Torque.residual(r.workspace_max_moment_error),
                    Unit::Energy.residual(r.energy_offset_spread_j)
                )),
            ],
        );
        if !r.clearance.is_empty() {
            let rows: Vec<Vec<Vec<Inline>>> = r
                .clearance
                .iter()
                .map(|c| {
                    vec![
                        vec![t(c.limb.as_str())],
                        vec![t(Unit::Length.number(c.min_clearance_m))],
                        vec![t(format!("{}.{}", r.spring, c.leaf + 1))],
                        vec![t(format!("{} of {}", c.poses_cutting, c.poses))],
                    ]
                })
                .collect();
            h.table(&["limb", "least clearance (mm)", "at physical spring", "poses cutting"], &rows);
        }
        for w in &r.warnings {
            h.p(Some("bad"), &[t(w.as_str())]);
        }
    }
}

fn rig(h: &mut Html, r: &RigData) {
    h.stale(r.stale);
    h.p(
        None,
        &[
            t("Readings from "),
            code(r.file.as_str()),
            t(", against the ideal lines (and the predicted ones where springs are banded)."),
        ],
    );
    let rows: Vec<Vec<Vec<Inline>>> = r
        .sets
        .iter()
        .map(|s| {
            vec![
                vec![t(format!(
                    "{}, {}, {}, {}",
                    Unit::Angle.show(s.phi1_deg.to_radians()),
                    Unit::Angle.show(s.phi2_deg.to_radians()),
                    Unit::Angle.show(s.phi4_deg.to_radians()),
                    s.kind
                ))],
                vec![t(Unit::Force.number(s.all.rms))],
                vec![t(Unit::Force.number(s.all.max))],
                vec![t(Unit::Force.number(s.low.rms))],
                vec![t(Unit::Force.number(s.high.rms))],
                vec![t(s.hysteresis_n.map_or("n/a".into(), |x| Unit::Force.number(x)))],
            ]
        })
        .collect();
    h.table(&["set (φ1, φ2, φ4, type)", "RMS (N)", "max (N)", "φ3 ≤ 70° RMS", "φ3 ≥ 90° RMS", "friction (N)"], &rows);
    for s in r.sets.iter().take(12) {
        h.figure(&rig_plot(s).to_svg(), "Measured forces (down and up runs) against the ideal line.");
    }
}

/// One set's measured forces against the ideal (and predicted) lines over φ3.
fn rig_plot(s: &SetComparison) -> Plot {
    let pick = |site: Site, f: &dyn Fn(&crate::arm::rig::Compared) -> Option<f64>| -> Vec<[f64; 2]> {
        s.points.iter().filter(|c| c.site == site).filter_map(|c| f(c).map(|y| [c.phi3_deg, y])).collect()
    };
    let title =
        format!("Set φ1 = {:.1}°, φ2 = {:.1}°, φ4 = {:.1}°, type {}", s.phi1_deg, s.phi2_deg, s.phi4_deg, s.kind);
    let mut p = Plot::new(&title, "φ3 elevation (deg)", "force (N)")
        .with(Series::new("elbow, measured", pick(Site::Elbow, &|c| Some(c.measured_n)), Style::Points, RED))
        .with(Series::new("elbow, ideal", pick(Site::Elbow, &|c| Some(c.ideal_n)), Style::Dashed, GREEN));
    let pred = pick(Site::Elbow, &|c| c.predicted_n);
    if !pred.is_empty() {
        p = p.with(Series::new("elbow, predicted", pred, Style::Line, PURPLE));
    }
    if s.kind == 'B' {
        p = p
            .with(Series::new("wrist, measured", pick(Site::Wrist, &|c| Some(c.measured_n)), Style::Points, BLUE))
            .with(Series::new("wrist, ideal", pick(Site::Wrist, &|c| Some(c.ideal_n)), Style::Dashed, ORANGE));
    }
    // Ideal lines over φ3 in order.
    for se in &mut p.series {
        se.points.sort_by(|a, b| a[0].total_cmp(&b[0]));
    }
    p
}

fn tolerance(h: &mut Html, s: &Stamped<ToleranceReport>) {
    let r = &s.result;
    h.stale(s.stale);
    h.p(
        None,
        &[t(format!(
            "{} samples ({}) over {} poses. Vertical force error at the point {} on link {}: median {}, 95 % {}, largest {} (nominal {}); worst case over {} corners {}.",
            r.samples,
            r.distribution.words(),
            r.poses,
            crate::units::point_mm(r.point.local_m[0], r.point.local_m[1]),
            r.point.link,
            Unit::Force.show(r.point_force_error_n.p50),
            Unit::Force.show(r.point_force_error_n.p95),
            Unit::Force.show(r.point_force_error_n.max),
            Unit::Force.error(r.nominal_point_force_error_n),
            r.worst_case.corners,
            Unit::Force.show(r.worst_case.point_force_error_n)
        ))],
    );
    let rows: Vec<Vec<Vec<Inline>>> = r
        .joint_torque_nm
        .iter()
        .map(|j| {
            let n = |v: f64| t(Unit::Torque.number(v));
            vec![vec![t(format!("J{}", j.joint))], vec![n(j.p50)], vec![n(j.p95)], vec![n(j.max)]]
        })
        .collect();
    h.table(&["joint", "median (N·m)", "95 % (N·m)", "largest (N·m)"], &rows);
    let rows: Vec<Vec<Vec<Inline>>> = r
        .sensitivity
        .iter()
        .map(|x| vec![vec![code(x.param.as_str())], vec![t(Unit::Percent.show(x.share))]])
        .collect();
    h.table(&["tolerance", "share of the variance"], &rows);
}

fn payload(h: &mut Html, s: &Stamped<PayloadReport>) {
    let r = &s.result;
    h.stale(s.stale);
    let covers = match r.covered_kg {
        Some([a, b]) => format!("covers {} to {}", Unit::Mass.show(a), Unit::Mass.show(b)),
        None => "covers no payload".into(),
    };
    h.p(
        None,
        &[t(format!(
            "Payload at link {} {}, re-balanced by {}: {covers}.",
            r.point.link,
            crate::units::point_mm(r.point.local_m[0], r.point.local_m[1]),
            r.adjust.join(", ")
        ))],
    );
    let unit_of = |n: &str| match n {
        "d" | "b" | "c" => Unit::Length,
        _ => n.parse::<crate::Param>().map_or(Unit::Plain, Unit::of_param),
    };
    let mut cols: Vec<String> = vec!["payload (kg)".into()];
    cols.extend(r.adjust.iter().map(|n| format!("{n} ({})", unit_of(n).symbol())));
    cols.push("".into());
    let cols: Vec<&str> = cols.iter().map(String::as_str).collect();
    let rows: Vec<Vec<Vec<Inline>>> = r
        .points
        .iter()
        .map(|p| {
            let mut cells = vec![vec![t(Unit::Mass.number(p.mass_kg))]];
            cells.extend(
                r.adjust.iter().map(|n| vec![t(p.adjustment.get(n).map_or("—".into(), |v| unit_of(n).number(*v)))]),
            );
            cells.push(vec![match (p.balanced, p.within_travel) {
                (true, true) => verdict(true, "balanced", ""),
                (true, false) => verdict(false, "", "beyond travel"),
                _ => Inline::Bad(p.note.as_deref().unwrap_or("not balanced").into()),
            }]);
            cells
        })
        .collect();
    h.table(&cols, &rows);
    for (n, tr) in &r.travel {
        let u = unit_of(n);
        h.p(
            None,
            &[t(format!(
                "Travel of {n}: {} to {} ({}).",
                u.show(tr[0]),
                u.show(tr[1]),
                r.travel_from.get(n).map_or("given", String::as_str)
            ))],
        );
    }
}

fn patient(h: &mut Html, r: &crate::arm::patient::PatientReport) {
    use crate::arm::patient::Segment;
    let mm = |v: f64| Unit::Length.number(v);
    let p = &r.patient;
    h.p(
        None,
        &[t(format!(
            "Fitted to {}{}, body mass {} kg; mass factor {}.",
            p.sex.name(),
            if p.id.is_empty() { String::new() } else { format!(" {}", p.id) },
            Unit::Mass.number(p.body_mass_kg),
            num(p.mass_factor)
        ))],
    );
    let rows: Vec<Vec<Vec<Inline>>> = Segment::ALL
        .iter()
        .map(|s| {
            let v = r.segments.get(*s);
            vec![
                vec![t(s.name().replace('_', " "))],
                vec![t(format!("{}{}", mm(v.length_m), if v.estimated { " (estimated)" } else { "" }))],
                vec![t(format!(
                    "{}{}",
                    Unit::Mass.number(v.mass_kg),
                    if v.mass_measured { " (measured)" } else { "" }
                ))],
                vec![t(mm(v.com_m))],
                vec![t(format!(
                    "{} / {}",
                    Unit::Percent.show(v.table.mass_fraction),
                    Unit::Percent.show(v.table.com_fraction)
                ))],
            ]
        })
        .collect();
    h.table(&["segment", "length (mm)", "mass (kg)", "centre of mass (mm)", "de Leva: mass / centre"], &rows);
    let a = &r.arm;
    h.p(
        None,
        &[t(format!(
            "Arm: m1 {} kg, s1 {} mm, m2 {} kg, s2 {} mm, L {} mm.",
            Unit::Mass.number(a.m1),
            mm(a.s1),
            Unit::Mass.number(a.m2),
            mm(a.s2),
            mm(a.l)
        ))],
    );
    let adj: Vec<String> = r
        .adjustment
        .iter()
        .map(|(n, v)| {
            let [lo, hi] = r.travel[n];
            format!("{n} = {} mm (travel {} to {} mm)", mm(*v), mm(lo), mm(hi))
        })
        .collect();
    h.p(None, &[t(format!("Adjustment: {}.", adj.join("; ")))]);
    h.p(
        Some(if r.within_travel && r.balanced { "ok" } else { "bad" }),
        &[t(format!(
            "{}; {} by the energy check.",
            if r.within_travel {
                "Within travel".to_string()
            } else {
                format!("Not within travel: {}", r.reasons.join("; "))
            },
            if r.balanced { "balanced" } else { "not balanced" }
        ))],
    );
    for n in &r.notes {
        h.p(None, &[t(n.as_str())]);
    }
}

fn identification(h: &mut Html, s: &Stamped<Identified>) {
    let r = &s.result;
    h.stale(s.stale);
    h.p(
        None,
        &[t(format!(
            "From {} forces: RMS {} before, {} after; rank {}, condition {}.",
            r.readings,
            Unit::Force.show(r.rms_before_n),
            Unit::Force.show(r.rms_after_n),
            r.rank,
            num(r.condition)
        ))],
    );
    let rows: Vec<Vec<Vec<Inline>>> = r
        .parameters
        .iter()
        .map(|(name, e)| {
            let (v, ci) = match (e.value, e.ci95) {
                (Some(v), Some(ci)) => {
                    (show_value(name, v), format!("{} to {}", show_value(name, ci[0]), show_value(name, ci[1])))
                }
                _ => ("not identified alone".into(), String::new()),
            };
            vec![vec![code(name.as_str())], vec![t(v)], vec![t(show_value(name, e.start))], vec![t(ci)]]
        })
        .collect();
    h.table(&["parameter", "identified", "was", "95 % interval"], &rows);
    for c in &r.combinations {
        h.p(
            None,
            &[
                t(format!("{} cannot be told apart: the readings see only ", c.params.join(" and "))),
                code(c.expr.as_str()),
                t(format!(" = {}.", num(c.value))),
            ],
        );
    }
    let mm = |x: Option<f64>| x.map_or("none".to_string(), |v| Unit::Length.signed(v * 1e-3));
    h.p(
        None,
        &[t(format!(
            "Re-balance as built: d {}, and b {} (or c {}).",
            mm(r.adjustment.d_mm),
            mm(r.adjustment.b_mm),
            mm(r.adjustment.c_mm)
        ))],
    );
    if let Some(n) = &r.adjustment_note {
        h.p(Some("bad"), &[t(n.as_str())]);
    }
}

/// The subdivisions' physical springs made of steel springs behind a wire through P.
fn steel_leaves(h: &mut Html, bom: &Bom) {
    let mm = |v: f64| Unit::Length.number(v);
    let rows: Vec<Vec<Vec<Inline>>> = bom
        .springs
        .iter()
        .filter_map(|s| Some((s, s.steel.as_ref()?)))
        .map(|(s, st)| {
            let id = vec![t(format!("{}.{}", s.spring, s.leaf))];
            let Some(c) = &st.spring else {
                return vec![id, vec![t(format!("{}: none fits", st.material))], vec![verdict(false, "yes", "no")]];
            };
            let anchor = c.anchor.as_ref().map_or_else(
                || "none: both ends float".to_string(),
                |a| {
                    let p = a.anchor_local_m;
                    format!(
                        "{} from {} on {}: {}, {}, {}",
                        mm(c.anchor_distance_m),
                        a.end,
                        a.body,
                        mm(p[0]),
                        mm(p[1]),
                        mm(p[2])
                    )
                },
            );
            vec![
                id,
                vec![t(format!(
                    "{}; d {} × D {}, {:.1} coils",
                    st.material,
                    Unit::Length.show(c.sized.wire_d_m),
                    Unit::Length.show(c.sized.mean_d_m),
                    c.sized.active_coils
                ))],
                vec![t(Unit::Stiffness.number(c.sized.k_n_per_m))],
                vec![t(format!("{} / {}", Unit::Force.number(c.sized.initial_tension_n), mm(c.sized.free_length_m)))],
                vec![t(format!("{}–{}", mm(c.zfl_range_m[0]), mm(c.zfl_range_m[1])))],
                vec![t(Unit::Ratio.number(c.sized.utilisation))],
                vec![t(Unit::Mass.number(c.sized.mass_kg))],
                vec![t(anchor)],
                vec![t(mm(c.wire_length_m))],
                vec![verdict(st.buildable(), "yes", "no")],
            ]
        })
        .collect();
    if rows.is_empty() {
        return;
    }
    h.table(
        &[
            "steel physical spring",
            "wire; coil",
            "k (N/m)",
            "F_i (N) / L_f (mm)",
            "zero-free-length |PQ| (mm)",
            "utilisation",
            "mass (kg)",
            "anchor (mm; from the eyelet's end, in its body)",
            "wire (mm)",
            "buildable",
        ],
        &rows,
    );
}

fn cut_list(h: &mut Html, bom: &Bom) {
    let mm = |v: f64| Unit::Length.number(v);
    let pt = |b: &str, p: [f64; 3]| format!("{b}: {}, {}, {}", mm(p[0]), mm(p[1]), mm(p[2]));
    let rows: Vec<Vec<Vec<Inline>>> = bom
        .springs
        .iter()
        .map(|s| {
            vec![
                vec![t(format!("{}.{}", s.spring, s.leaf))],
                vec![t(if bom.steel.iter().any(|c| c.spring == s.spring) || s.steel.is_some() {
                    "steel (below)"
                } else {
                    s.material.as_deref().unwrap_or("ideal")
                })],
                vec![t(match (s.bands, s.bands_exact) {
                    (Some(b), Some(x)) => format!("{b} ({})", num(x)),
                    (Some(b), None) => b.to_string(),
                    _ => String::new(),
                })],
                vec![t(Unit::Stiffness.number(s.k_n_per_m))],
                vec![t(s.unloaded_length_m.map_or(String::new(), mm))],
                vec![t(mm(s.mount_length_m))],
                vec![t(s
                    .stretch_range
                    .map_or(String::new(), |r| format!("{}–{}", Unit::Ratio.number(r[0]), Unit::Ratio.number(r[1]))))],
                s.in_range.map_or_else(Vec::new, |ok| vec![verdict(ok, "yes", "no")]),
                vec![t(pt(&s.p_body, s.p_local_m))],
                vec![t(pt(&s.q_body, s.q_local_m))],
            ]
        })
        .collect();
    h.table(
        &[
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
        ],
        &rows,
    );
    if !bom.steel.is_empty() {
        // Steel springs behind a wire and pulley: what to buy or wind, and where things go.
        let xy = |p: [f64; 2]| format!("{}, {}", mm(p[0]), mm(p[1]));
        let rows: Vec<Vec<Vec<Inline>>> = bom
            .steel
            .iter()
            .map(|c| {
                let wound = match (c.wire_d_m, c.mean_d_m, c.active_coils) {
                    (Some(d), Some(dm), Some(n)) => format!("d {} D {} mm, {} coils", mm(d), mm(dm), num(n)),
                    _ => String::new(),
                };
                vec![
                    vec![t(c.spring.to_string())],
                    vec![t(format!("{} × {}", c.parallel, c.part.as_deref().unwrap_or("sized")))],
                    vec![t(format!("{}; {wound}", c.material))],
                    vec![t(Unit::Stiffness.number(c.rate_each_n_per_m))],
                    vec![t(format!(
                        "{} / {} / {}",
                        Unit::Force.number(c.initial_tension_n),
                        mm(c.free_length_m),
                        Unit::Force.number(c.max_load_n)
                    ))],
                    vec![t(mm(c.wire_length_m))],
                    vec![t(format!("r {} at {}", mm(c.pulley_radius_m), xy(c.pulley_centre_m)))],
                    vec![t(xy(c.anchor_m))],
                    vec![t(format!("{}–{}", mm(c.spring_length_range_m[0]), mm(c.spring_length_range_m[1])))],
                    vec![verdict(c.in_range, "yes", "no")],
                ]
            })
            .collect();
        h.table(
            &[
                "steel spring",
                "part",
                "wire",
                "k each (N/m)",
                "F_i (N) / L_f (mm) / F_max (N)",
                "wire (mm)",
                "pulley (link of A, mm)",
                "anchor (mm)",
                "length (mm)",
                "zero-free-length",
            ],
            &rows,
        );
    }
    steel_leaves(h, bom);
    if !bom.parts.is_empty() {
        let rows: Vec<Vec<Vec<Inline>>> = bom
            .parts
            .iter()
            .map(|p| {
                vec![
                    vec![t(format!("spring {}, {}", p.spring, p.body))],
                    vec![t(p.kind.as_str())],
                    vec![t(p.shape.as_str())],
                    vec![t(p.holes.to_string())],
                ]
            })
            .collect();
        h.table(&["part", "kind", "shape", "holes"], &rows);
    }
}
