//! Fuzz targets: what parses user input, each with its oracle. The mutation fuzzer
//! (`app/examples/fuzz.rs`, run by `tests/fuzz.sh`) feeds them mutated inputs; the corpus test
//! (`tests/fuzz_corpus.rs`) replays every input that ever failed, in CI.
//!
//! A target returns `Ok` when the input was handled as it should be: a clean error, or a
//! success whose numbers are all finite. A panic is caught by the caller; so is a hang (a
//! watchdog in the fuzzer).

use std::ffi::OsString;

use poise_core::io::import::{ImportOptions, import_reader};
use poise_core::{Project, finite};

/// What is fuzzed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// The tabular importer (tensile exports and rig tables alike).
    Import,
    /// The project loader (JSON, versions, validation), with an energy check of what loads.
    Project,
    /// Rig tables: import, both conventions, the comparison with the reference arm support.
    Rig,
    /// The command line: one argument per line of the input.
    Cli,
    /// A band record: import, then the hyperelastic fit and the rest of the characterisation.
    Fit,
    /// A spring catalogue: import, then a search for the arm support's first spring.
    Catalogue,
    /// A patient table: import, then the cohort against the arm support's frame.
    Patients,
}

impl Target {
    pub const ALL: [Target; 7] =
        [Target::Import, Target::Project, Target::Rig, Target::Cli, Target::Fit, Target::Catalogue, Target::Patients];

    pub fn name(self) -> &'static str {
        match self {
            Target::Import => "import",
            Target::Project => "project",
            Target::Rig => "rig",
            Target::Cli => "cli",
            Target::Fit => "fit",
            Target::Catalogue => "catalogue",
            Target::Patients => "patients",
        }
    }

    pub fn parse(s: &str) -> Option<Target> {
        Target::ALL.into_iter().find(|t| t.name() == s)
    }

    /// Runs the target on one input; `Err` names what went wrong (a success with a non-finite
    /// number, an exit status outside 0–2, a project that does not load again as saved).
    pub fn run(self, input: &[u8]) -> Result<(), String> {
        match self {
            Target::Import => import(input),
            Target::Project => project(input),
            Target::Rig => rig(input),
            Target::Cli => cli(input),
            Target::Fit => fit(input),
            Target::Catalogue => catalogue(input),
            Target::Patients => patients(input),
        }
    }
}

fn import(input: &[u8]) -> Result<(), String> {
    let Ok(t) = import_reader(input, &ImportOptions::default()) else { return Ok(()) };
    for c in &t.columns {
        if c.values.len() != t.rows() {
            return Err(format!("column `{}` has {} values for {} rows", c.name, c.values.len(), t.rows()));
        }
        // NaN marks an empty cell; an infinity is never read.
        if let Some(v) = c.values.iter().find(|v| v.is_infinite()) {
            return Err(format!("column `{}` holds {v}", c.name));
        }
    }
    if t.lines.len() != t.rows() {
        return Err(format!("{} line numbers for {} rows", t.lines.len(), t.rows()));
    }
    Ok(())
}

/// Whatever a catalogue keeps is a spring, and every candidate of a search is what it says.
fn catalogue(input: &[u8]) -> Result<(), String> {
    use poise_core::coil::catalogue::{Catalogue, StockRequest, search};
    let Ok(c) = Catalogue::from_reader(input, "fuzz", &[]) else { return Ok(()) };
    for s in &c.springs {
        let ok = s.rate_n_per_m > 0.0
            && s.initial_tension_n >= 0.0
            && s.free_length_m > 0.0
            && s.max_load_n > s.initial_tension_n
            && s.max_length_m > s.free_length_m
            && [s.rate_n_per_m, s.max_load_n, s.max_length_m].iter().all(|v| v.is_finite());
        if !ok {
            return Err(format!("line {}: kept a spring that is none: {s:?}", s.line));
        }
    }
    let wire = poise_core::coil::Wire::find("music-wire", &[]).map_err(|e| e.to_string())?;
    let req = StockRequest {
        k_n_per_m: 320.0,
        ab_range_m: [0.23, 0.36],
        max_parallel: 4,
        max_utilisation: 1.0,
        rank: poise_core::coil::Rank::Mass,
        wire,
        extra_wires: Vec::new(),
    };
    for f in search(&c, &req).map_err(|e| e.to_string())? {
        if !(f.zfl_range_m[0] <= 0.23 && f.utilisation <= 1.0 && f.k_n_per_m.is_finite() && f.rate_error.is_finite()) {
            return Err(format!("a candidate that does not realise the request: {f:?}"));
        }
        if f.mass_kg.is_some_and(|m| !(m.is_finite() && m > 0.0)) {
            return Err(format!("a candidate of mass {:?}", f.mass_kg));
        }
    }
    Ok(())
}

/// Whatever a patient table keeps is a person, and the cohort's counts are its rows'.
fn patients(input: &[u8]) -> Result<(), String> {
    use poise_core::arm::cohort::{Cohort, check};
    use poise_core::arm::patient::{AdjustPair, travel};
    let Ok(c) = Cohort::from_reader(input, "fuzz") else { return Ok(()) };
    for (line, p) in &c.patients {
        p.validate().map_err(|e| format!("line {line}: kept a row that is no patient: {e}"))?;
    }
    let project = poise_core::examples::example("arm-support").map_err(|e| e.to_string())?;
    let arm = project.arm.as_ref().ok_or("no arm")?.design().map_err(|e| e.to_string())?;
    let l3 = project.design().map_err(|e| e.to_string())?.get(poise_core::Param::L(3));
    let pair = AdjustPair::default();
    let (tr, _) = travel(&arm, l3, pair, &Default::default()).map_err(|e| e.to_string())?;
    let r = check(&arm, &[], &c, pair, &tr).map_err(|e| e.to_string())?;
    let covered = r.rows.iter().filter(|x| x.covered).count();
    if r.patients != c.patients.len() || r.covered != covered || !(0.0..=1.0).contains(&r.share_covered) {
        return Err(format!("counts disagree: {} patients, {} covered of {} rows", r.patients, r.covered, covered));
    }
    finite::check(&r, "cohort").map_err(|e| e.to_string())
}

fn project(input: &[u8]) -> Result<(), String> {
    let Ok(text) = std::str::from_utf8(input) else { return Ok(()) };
    let Ok(p) = Project::from_json_str(text) else { return Ok(()) };
    let d = p.design().map_err(|e| format!("loaded, but its design is refused: {e}"))?;
    finite::check(&d.energy_check(), "energy check").map_err(|e| e.to_string())?;
    let again = Project::from_json_str(&p.to_json_string()).map_err(|e| format!("saved, it does not load: {e}"))?;
    if again != p {
        return Err("saved and loaded again, it differs".into());
    }
    // What File › Export writes of it: a refusal is fine, a panic is not (the sheet itself is
    // checked finite by the core; the SVG's text holds the project's name, which may say "inf").
    if let Ok(b) = poise_core::Balanced::from_project(&p) {
        if let Ok(sheet) = poise_core::export::sheet(&b, None, "") {
            let _ = poise_core::export::svg::to_svg(&sheet);
            let _ = poise_core::export::dxf::to_dxf(&sheet);
        }
        let _ = poise_core::export::bom::bom(&b);
    }
    Ok(())
}

fn reference_arm() -> Result<Project, String> {
    poise_core::io::examples::example("arm-support").map_err(|e| e.to_string())
}

fn rig(input: &[u8]) -> Result<(), String> {
    let Ok(t) = import_reader(input, &ImportOptions::default()) else { return Ok(()) };
    let Ok((_, points)) = poise_core::arm::rig::rig_points(&t) else { return Ok(()) };
    let proj = reference_arm()?;
    let spec = proj.arm.clone().ok_or("the reference project has no arm")?;
    let arm = spec.design().map_err(|e| e.to_string())?;
    let rig = spec.rig.unwrap_or(poise_core::arm::design::Rig { ms_kg: 0.0, ss_m: 0.0 });
    let Ok(sets) = poise_core::arm::rig::compare(&arm, &rig, &points, &poise_core::arm::rig::SpringLaws::of(&proj))
    else {
        return Ok(());
    };
    finite::check(&sets, "compare").map_err(|e| e.to_string())
}

/// Subcommands the CLI target leaves out: `render` needs a GPU context per run, and `fit-band`
/// is the fit target's. `--out` (a project or report file) and export's `--svg`, `--dxf` and
/// `--parts` would write files where the fuzzer runs.
const SKIPPED_COMMANDS: [&str; 5] = ["render", "--out", "--svg", "--dxf", "--parts"];

fn cli(input: &[u8]) -> Result<(), String> {
    let text = String::from_utf8_lossy(input);
    let args: Vec<&str> = text.split('\n').collect();
    if args.iter().any(|a| SKIPPED_COMMANDS.contains(&a.trim())) || args.len() > 64 {
        return Ok(());
    }
    let argv = std::iter::once(OsString::from("poise")).chain(args.iter().map(OsString::from));
    let (code, out, err) = crate::cli::run_captured(argv);
    if !(0..=2).contains(&code) {
        return Err(format!("exit status {code}"));
    }
    if code == 0 && has_non_finite(&out) {
        return Err(format!("a success printed a non-finite number: {}", out.chars().take(400).collect::<String>()));
    }
    if code == 2 && err.trim().is_empty() {
        return Err("refused without a message".into());
    }
    Ok(())
}

/// Whether text holds `NaN` or `inf` as a word.
pub fn has_non_finite(text: &str) -> bool {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).any(|w| w == "NaN" || w == "inf" || w == "nan")
}

fn fit(input: &[u8]) -> Result<(), String> {
    use poise_core::bands::{
        characterise::{BandFitOptions, characterise},
        hyperelastic::Model,
        record::{BandGeometry, ColumnChoice, TensileRecord},
    };
    let Ok(t) = import_reader(input, &ImportOptions::default()) else { return Ok(()) };
    let Ok(rec) = TensileRecord::from_table(&t, &ColumnChoice::default(), 0.08) else { return Ok(()) };
    let geometry = BandGeometry { length0_m: 0.08, area_m2: 1e-6, strands: 1 };
    // The model follows the input, so every model meets odd data.
    let model = Model::ALL[input.len() % Model::ALL.len()];
    let Ok(c) = characterise(&rec, &geometry, &BandFitOptions { model, ..Default::default() }) else { return Ok(()) };
    finite::check(&c, "fit").map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_words() {
        assert!(has_non_finite("x = NaN"));
        assert!(has_non_finite("[inf, 1]"));
        assert!(!has_non_finite("info: infinite loop avoided, nano, y_inf"));
    }

    #[test]
    fn targets_accept_good_and_bad_input() {
        for t in Target::ALL {
            assert_eq!(Target::parse(t.name()), Some(t));
            assert!(t.run(b"").is_ok(), "{t:?}");
            assert!(t.run(b"\xff\xfe garbage \x00").is_ok(), "{t:?}");
        }
        assert!(Target::Cli.run(b"energy\n--example\npaper1-ex2-case1").is_ok());
        let p = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/arm-support.poise.json")).unwrap();
        assert!(Target::Project.run(&p).is_ok());
    }
}
