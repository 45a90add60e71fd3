//! The command line: `poise solve | equations | energy | examples | relations | grow | locus |
//! fit-band | arm | ideal | compare | identify | subdivide | optimise | tolerance | payload |
//! export | bom | report | render`, one file per family.
//!
//! - [`design`]: `solve`, `equations`, `energy`, `examples`, `relations`, `grow`, `locus` — a linkage from flags (`--springs`,
//!   `--links`, `--set`), a project file (positional) or a bundled example (`--example`).
//! - [`bands`]: `fit-band` — a band characterised from a tensile-test export.
//! - [`arm`]: `arm`, `ideal`, `compare`, `identify` — the arm support, its rig's ideal lines and
//!   measurements, and the prototype identified from them.
//! - [`subdivide`]: `subdivide` — a virtual spring split into physical ones, verified.
//! - [`robust`]: `optimise`, `tolerance`, `payload` — designs that survive reality.
//! - [`export`]: `export`, `bom`, `report` — the drawings, the cut list, the design report.
//! - [`render`]: `render` — the workbench drawn offscreen into a PNG.
//!
//! Each subcommand is a `#[derive(Args)]` struct whose closed sets of names are `ValueEnum`s
//! (`--help` lists them); its output is one `#[derive(Serialize)]` struct, checked to hold only
//! finite numbers, printed as JSON by `--json` and as text from the same struct ([`Report`]).
//! Bad input gets a one-line error on stderr and exit status 2; a solve that is not `solved`
//! exits with 1 and its diagnosis on stderr.

/// `println!` that never panics: a closed pipe (`poise … | head`) just ends the output. Under
/// [`run_captured`] the text goes to a buffer instead (the fuzzer and tests read it there).
macro_rules! say {
    () => { $crate::cli::emit(false, format_args!("\n")) };
    ($($t:tt)*) => { $crate::cli::emit(false, format_args!("{}\n", format_args!($($t)*))) };
}

macro_rules! say_raw {
    ($($t:tt)*) => { $crate::cli::emit(false, format_args!($($t)*)) };
}

/// `eprintln!` that never panics.
macro_rules! warn {
    ($($t:tt)*) => { $crate::cli::emit(true, format_args!("{}\n", format_args!($($t)*))) };
}

macro_rules! warn_raw {
    ($($t:tt)*) => { $crate::cli::emit(true, format_args!($($t)*)) };
}

thread_local! {
    /// Stdout and stderr of a captured run.
    static CAPTURE: std::cell::RefCell<Option<(Vec<u8>, Vec<u8>)>> = const { std::cell::RefCell::new(None) };
}

/// Writes CLI output to stdout or stderr, or to the capture buffers of [`run_captured`].
pub fn emit(to_stderr: bool, args: std::fmt::Arguments<'_>) {
    use std::io::Write as _;
    let captured = CAPTURE.with(|c| match c.borrow_mut().as_mut() {
        Some((out, err)) => {
            let _ = if to_stderr { err.write_fmt(args) } else { out.write_fmt(args) };
            true
        }
        None => false,
    });
    if !captured {
        let _ =
            if to_stderr { std::io::stderr().lock().write_fmt(args) } else { std::io::stdout().lock().write_fmt(args) };
    }
}

/// Runs the CLI with its output captured: (exit status, stdout, stderr).
pub fn run_captured<I: IntoIterator<Item = OsString>>(args: I) -> (i32, String, String) {
    CAPTURE.with(|c| *c.borrow_mut() = Some((Vec::new(), Vec::new())));
    let code = main_with_args(args);
    let (out, err) = CAPTURE.with(|c| c.borrow_mut().take()).unwrap_or_default();
    (code, String::from_utf8_lossy(&out).into_owned(), String::from_utf8_lossy(&err).into_owned())
}

pub mod arm;
pub mod bands;
pub mod design;
pub mod export;
pub mod render;
pub mod robust;
pub mod subdivide;

use std::ffi::OsString;
use std::path::PathBuf;

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Parser, Subcommand};
use poise_core::io::examples;
use poise_core::{Balanced, Verification};
use poise_core::{Design, Param, Project, finite};
use serde::Serialize;

#[derive(Debug, Parser)]
#[command(name = "poise", version, about = "Poise: design statically balanced spring mechanisms")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Solve the design equations for the named unknowns, then verify the answer.
    #[command(allow_negative_numbers = true)]
    Solve(design::SolveArgs),
    /// Print the design equations (the off-diagonal blocks of K_t).
    #[command(allow_negative_numbers = true)]
    Equations(design::EquationsArgs),
    /// The independent energy check of the given design (energy spread over random poses).
    #[command(allow_negative_numbers = true)]
    Energy(design::EnergyArgs),
    /// List the bundled example projects.
    Examples(design::ExamplesArgs),
    /// Eliminate the named unknowns exactly: each as a reduced rational function of the other
    /// parameters (symbols unless set), with the blocks, conditions and what remains.
    #[command(allow_negative_numbers = true)]
    Relations(design::RelationsArgs),
    /// Replace a spring from the world to the last link's distal joint by the building block: a
    /// new balanced link and two springs (the design stays balanced; verified).
    #[command(allow_negative_numbers = true)]
    Grow(design::GrowArgs),
    /// Where a point may move while the design stays balanced, its followers re-solved: a
    /// point, a curve or a region, every position verified.
    #[command(allow_negative_numbers = true)]
    Locus(design::LocusArgs),
    /// Characterise a rubber band from a tensile-test export: hyperelastic fit, softening,
    /// relaxation and its zero-free-length range.
    #[command(allow_negative_numbers = true)]
    FitBand(bands::FitBandArgs),
    /// The arm support: its two design equations, solving, adjustment and the general linkage.
    #[command(allow_negative_numbers = true)]
    Arm(arm::ArmArgs),
    /// The test rig's ideal lines for an arm support.
    #[command(allow_negative_numbers = true)]
    Ideal(arm::IdealArgs),
    /// Compare rig measurements with the ideal (and, with banded springs, the predicted) lines.
    #[command(allow_negative_numbers = true)]
    Compare(arm::CompareArgs),
    /// Identify the built prototype from its rig readings: the named parameters (and friction)
    /// by least squares, with intervals, what the readings cannot tell apart, and the
    /// adjustment that re-balances it.
    #[command(allow_negative_numbers = true)]
    Identify(arm::IdentifyArgs),
    /// Subdivide a virtual zero-free-length spring into physical ones and verify the equivalence.
    #[command(allow_negative_numbers = true)]
    Subdivide(subdivide::SubdivideArgs),
    /// Optimise within the balanced family: the varied parameters within their bounds, the
    /// project's unknowns re-solved for every candidate, an objective over the workspace
    /// subject to constraints; re-checked on a finer grid and by the energy check.
    #[command(allow_negative_numbers = true)]
    Optimise(robust::OptimiseArgs),
    /// Tolerance analysis: Monte Carlo and worst case over the workspace (joint torques and the
    /// force error at a point), with each tolerance's share of the variance.
    #[command(allow_negative_numbers = true)]
    Tolerance(robust::ToleranceArgs),
    /// The payload range: the adjustment that re-balances each payload, within its travel.
    #[command(allow_negative_numbers = true)]
    Payload(robust::PayloadArgs),
    /// The drawing for the workshop: an SVG workshop sheet (ISO A4/A3 landscape at a standard
    /// scale it states, with dimensions and a ruled coordinate table) and/or a DXF at 1:1 in
    /// model space, of the design at a pose, and each rigid part on its own 1:1 DXF sheet.
    #[command(allow_negative_numbers = true)]
    Export(export::ExportArgs),
    /// The band cut list: per physical spring its material, band count, unloaded and mounted
    /// length, stretch range and attachments; the rigid parts to cut.
    #[command(allow_negative_numbers = true)]
    Bom(export::BomArgs),
    /// The design report: one self-contained HTML file (figures inline as SVG, print CSS for A4).
    #[command(allow_negative_numbers = true)]
    Report(export::ReportArgs),
    /// Draw the real workbench offscreen (wgpu, no window) and write a PNG.
    #[command(allow_negative_numbers = true)]
    Render(render::RenderArgs),
}

/// A subcommand's output: serialised as its JSON, and written as text from the same data.
pub trait Report: Serialize {
    /// What the finite-number check names (the subcommand).
    const WHAT: &'static str;
    /// The text form (without `--json`).
    fn text(&self);
}

/// Checks that `report` holds only finite numbers (a success prints nothing else), then prints
/// it as pretty JSON or as text.
pub fn print_report<R: Report>(report: &R, as_json: bool) -> Result<()> {
    finite::check(report, R::WHAT)?;
    // Every force, torque, length, stiffness and mass within what a mechanism can have.
    let value = serde_json::to_value(report).context("the output as JSON")?;
    poise_core::limits::check_result(&value, R::WHAT)?;
    if as_json {
        say!("{}", serde_json::to_string_pretty(report).context("the output as JSON")?);
    } else {
        report.text();
    }
    Ok(())
}

/// Whether a first argument is a subcommand or a flag (so not a project file to open in the GUI).
pub fn is_cli_word(arg: &std::ffi::OsStr) -> bool {
    use clap::CommandFactory;
    let s = arg.to_string_lossy();
    s.starts_with('-') || s == "help" || Cli::command().find_subcommand(s.as_ref()).is_some()
}

/// A lone argument that is no subcommand must be a project file to open in the workbench: an
/// unknown word that names no file is an unknown command, and a FIFO or a device is refused
/// before anything reads it.
pub fn check_gui_file(path: &std::path::Path) -> Result<()> {
    use clap::CommandFactory;
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(_) => bail!("{} is not a regular file: give a project file (*.poise.json)", path.display()),
        Err(_) => {
            let commands: Vec<String> =
                Cli::command().get_subcommands().map(|c| c.get_name().to_string()).filter(|n| n != "help").collect();
            bail!(
                "unknown command or file `{}` (commands: {}; or a project file to open; see `poise --help`)",
                path.display(),
                commands.join(", ")
            )
        }
    }
}

/// Where a linkage comes from: a project file, a bundled example, or flags.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// A project file (`*.poise.json`).
    project: Option<PathBuf>,
    /// A bundled example (`poise examples` lists them).
    #[arg(long, conflicts_with = "project")]
    example: Option<String>,
    /// Springs as link pairs, e.g. `1-3,2-3` (spring j is the j-th pair).
    #[arg(long, conflicts_with_all = ["project", "example"])]
    springs: Option<String>,
    /// Number of links, link 1 the fixed world (default: the highest link in --springs).
    #[arg(long, requires = "springs")]
    links: Option<usize>,
    /// Parameter values `NAME=VALUE,NAME=VALUE` (SI units; repeatable).
    #[arg(long)]
    set: Vec<String>,
}

/// A model as the subcommands use it.
#[derive(Debug)]
pub struct Model {
    pub design: Design,
    pub unknowns: Vec<Param>,
    pub source: String,
}

pub fn parse_assignments(specs: &[String], flag: &str) -> Result<Vec<(String, f64)>> {
    let mut out = Vec::new();
    for spec in specs {
        for item in spec.split(',') {
            let item = item.trim();
            if item.is_empty() {
                bail!("{flag}: empty entry in `{spec}` (expected NAME=VALUE,NAME=VALUE)");
            }
            let (name, value) = item.split_once('=').ok_or_else(|| anyhow!("{flag}: `{item}` is not NAME=VALUE"))?;
            let v: f64 = value
                .trim()
                .parse()
                .map_err(|_| anyhow!("{flag}: value of `{}` is not a number: `{}`", name.trim(), value.trim()))?;
            if !v.is_finite() {
                bail!("{flag}: value of `{}` must be finite, got `{}`", name.trim(), value.trim());
            }
            out.push((name.trim().to_string(), v));
        }
    }
    Ok(out)
}

fn parse_springs(spec: &str) -> Result<Vec<(usize, usize)>> {
    spec.split(',')
        .map(|item| {
            let item = item.trim();
            let (a, b) =
                item.split_once('-').ok_or_else(|| anyhow!("--springs: `{item}` is not a link pair like 1-3"))?;
            let parse = |s: &str| {
                s.trim().parse::<usize>().map_err(|_| anyhow!("--springs: `{item}` is not a link pair like 1-3"))
            };
            Ok((parse(a)?, parse(b)?))
        })
        .collect()
}

impl ModelArgs {
    /// The model with `--set` applied.
    pub fn load(&self) -> Result<Model> {
        let mut m = self.load_unset()?;
        m.set_inputs(&parse_assignments(&self.set, "--set")?)?;
        Ok(m)
    }

    /// The model as its source has it, without `--set`.
    pub fn load_unset(&self) -> Result<Model> {
        let (project, source) = self.load_project()?;
        Ok(Model { unknowns: project.unknowns()?, design: project.design()?, source })
    }

    /// The whole project (bands, subdivisions, workspace, arm) with `--set` applied to its
    /// design, and where it came from.
    pub fn load_project_set(&self) -> Result<(Project, String)> {
        let (mut project, source) = self.load_project()?;
        let mut m = Model { unknowns: project.unknowns()?, design: project.design()?, source: source.clone() };
        m.set_inputs(&parse_assignments(&self.set, "--set")?)?;
        project.set_design(&m.design, &m.unknowns);
        Ok((project, source))
    }

    /// The balanced design of the source with `--set` applied: its unknowns solved and
    /// verified (a project without unknowns verified as stored). Every analysis starts here.
    pub fn load_balanced(&self) -> Result<(Balanced, String)> {
        let (project, source) = self.load_project_set()?;
        let b = Balanced::from_project(&project).with_context(|| format!("no balanced design of {source}"))?;
        Ok((b, source))
    }

    fn load_project(&self) -> Result<(Project, String)> {
        Ok(if let Some(path) = &self.project {
            (Project::load(path)?, path.display().to_string())
        } else if let Some(name) = &self.example {
            (examples::example(name)?, format!("example {name}"))
        } else if let Some(spec) = &self.springs {
            let pairs = parse_springs(spec)?;
            let linkage = poise_core::Linkage::from_pairs(self.links, &pairs)?;
            (Project::from_design("", &Design::new(linkage), &[]), format!("--springs {spec}"))
        } else {
            bail!("no model: give a project file, --example NAME or --springs PAIRS");
        })
    }
}

impl Model {
    /// Typed values (`--set`), each checked as an input.
    pub fn set_inputs(&mut self, assignments: &[(String, f64)]) -> Result<()> {
        for (name, v) in assignments {
            self.design.set_named_input(name, *v).context("--set")?;
        }
        Ok(())
    }
}

/// The design a command analysed, under the same keys in every command's JSON: `parameters`
/// (every parameter, SI), `solved` (the project's unknowns as solved; empty when the stored
/// design was verified as it is) and `verification` (the core's one verdict).
#[derive(Debug, Serialize)]
pub struct DesignOut {
    pub parameters: std::collections::BTreeMap<String, f64>,
    pub solved: std::collections::BTreeMap<String, f64>,
    pub verification: Verification,
    /// Where the design analysed is not the balanced one, why (`design_note` in JSON).
    #[serde(rename = "design_note", skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

impl DesignOut {
    /// The balanced design a command started from.
    pub fn of(b: &Balanced) -> DesignOut {
        DesignOut {
            parameters: named(b.design().named_values()),
            solved: b.solved().iter().map(|(p, _, v)| (p.to_string(), *v)).collect(),
            verification: b.verification().clone(),
            note: None,
        }
    }

    /// Says, in the text output, that the design is the balanced one and what solving the
    /// project's unknowns gave (the JSON has it as `solved`).
    pub fn say_solved(&self) {
        if self.solved.is_empty() {
            return;
        }
        let shown: Vec<String> = self
            .solved
            .iter()
            .map(|(n, v)| match n.parse::<Param>() {
                Ok(p) => format!("{n} = {}", poise_core::units::Unit::of_param(p).show(*v)),
                Err(_) => format!("{n} = {}", poise_core::limits::show_rounded(*v, 6)),
            })
            .collect();
        say!("Of the balanced design: the project's unknowns solved, {}", shown.join(", "));
    }

    /// A design as given (no solve): its parameters and verification.
    pub fn given(design: &Design) -> DesignOut {
        DesignOut {
            parameters: named(design.named_values()),
            solved: Default::default(),
            verification: Verification::of(design),
            note: None,
        }
    }
}

/// Parameter values by name, as the JSON writes them.
pub fn named(items: impl IntoIterator<Item = (Param, f64)>) -> std::collections::BTreeMap<String, f64> {
    items.into_iter().map(|(p, v)| (p.to_string(), v)).collect()
}

pub fn fmt_num(v: f64) -> String {
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) { format!("{v:.6}") } else { format!("{v:.6e}") }
}

/// A list of finite numbers `A,B[,C]` (a `value_parser`): `n` of them, or `n_alt` where given.
fn numbers(spec: &str, counts: &[usize], what: &str) -> Result<Vec<f64>, String> {
    let v: Option<Vec<f64>> = spec.split(',').map(|x| x.trim().parse::<f64>().ok().filter(|v| v.is_finite())).collect();
    match v {
        Some(v) if counts.contains(&v.len()) => Ok(v),
        _ => Err(format!("expected {what}")),
    }
}

/// `A,B`: two finite numbers.
pub fn parse_pair(spec: &str) -> Result<[f64; 2], String> {
    let v = numbers(spec, &[2], "two finite numbers A,B")?;
    Ok([v[0], v[1]])
}

/// `X,Y[,Z]` in metres (Z = 0 when left out).
pub fn parse_point(spec: &str) -> Result<[f64; 3], String> {
    let v = numbers(spec, &[2, 3], "X,Y or X,Y,Z (finite numbers, m)")?;
    Ok([v[0], v[1], v.get(2).copied().unwrap_or(0.0)])
}

/// A closed set of names the core owns (models, schemes, equations, arm parameters) as a clap
/// value parser: `--help` lists the names, and a wrong one gets the core's own message, after
/// the flag's name.
#[derive(Debug, Clone)]
pub struct Names<T: 'static> {
    all: &'static [T],
    name: fn(&T) -> &'static str,
    parse: fn(&str) -> Result<T, poise_core::CoreError>,
}

impl<T: Clone + Send + Sync + 'static> Names<T> {
    pub const fn new(
        all: &'static [T],
        name: fn(&T) -> &'static str,
        parse: fn(&str) -> Result<T, poise_core::CoreError>,
    ) -> Self {
        Names { all, name, parse }
    }
}

impl<T: Clone + Send + Sync + 'static> clap::builder::TypedValueParser for Names<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        use clap::error::ErrorKind;
        let flag = arg.and_then(|a| a.get_long()).map_or(String::new(), |l| format!("--{l}: "));
        let text = value.to_str().ok_or_else(|| clap::Error::new(ErrorKind::InvalidUtf8).with_cmd(cmd))?;
        (self.parse)(text.trim()).map_err(|e| clap::Error::raw(ErrorKind::ValueValidation, format!("{flag}{e}\n")))
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        Some(Box::new(self.all.iter().map(|v| clap::builder::PossibleValue::new((self.name)(v)))))
    }
}

/// Runs the CLI; returns the process exit status.
pub fn main_with_args<I: IntoIterator<Item = OsString>>(args: I) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                say_raw!("{e}");
                return 0;
            }
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                warn_raw!("{e}");
                return 2;
            }
            // The first line, with the indented lines that continue it (the missing arguments).
            let text = e.render().to_string();
            let mut lines = text.lines();
            let mut first = lines.next().unwrap_or("error: bad arguments").trim_start_matches("error: ").to_string();
            for l in lines.take_while(|l| l.starts_with("  ")) {
                first.push(' ');
                first.push_str(l.trim());
            }
            warn!("poise: {first} (see `poise --help`)");
            return 2;
        }
    };
    let result = match &cli.command {
        Command::Solve(a) => a.run(),
        Command::Equations(a) => a.run(),
        Command::Energy(a) => a.run(),
        Command::Examples(a) => a.run(),
        Command::Relations(a) => a.run(),
        Command::Grow(a) => a.run(),
        Command::Locus(a) => a.run(),
        Command::FitBand(a) => a.run(),
        Command::Arm(a) => a.run(),
        Command::Ideal(a) => a.run(),
        Command::Compare(a) => a.run(),
        Command::Identify(a) => a.run(),
        Command::Subdivide(a) => a.run(),
        Command::Export(a) => a.run(),
        Command::Bom(a) => a.run(),
        Command::Report(a) => a.run(),
        Command::Render(a) => a.run(),
        Command::Optimise(a) => a.run(),
        Command::Tolerance(a) => a.run(),
        Command::Payload(a) => a.run(),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            let msg = format!("{e:#}");
            warn!("poise: {}", msg.replace('\n', " "));
            2
        }
    }
}
