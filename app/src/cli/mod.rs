//! The command line: `poise solve | equations | energy | examples | relations | grow | locus |
//! fit-band | arm | ideal | compare | identify | subdivide | optimise | tolerance | payload |
//! export | bom | report | render`, one file per family.
//!
//! - [`design`]: `solve`, `equations`, `energy`, `examples`, `relations`, `grow`, `locus` — a linkage from flags (`--springs`,
//!   `--links`, `--set`), a project file (positional) or a bundled example (`--example`).
//! - [`bands`]: `fit-band` — a band characterised from a tensile-test export.
//! - [`arm`]: `arm`, `ideal`, `compare`, `identify` — the arm support, its rig's ideal lines and
//!   measurements, and the prototype identified from them.
//! - [`patient`]: `patient`, `cohort` — an arm support fitted to a person, and a table of people against one frame.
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
mod common;
pub mod design;
pub mod export;
pub mod parse;
pub mod patient;
pub mod render;
pub mod robust;
pub mod spring;
pub mod subdivide;

use std::ffi::OsString;

use anyhow::{Result, bail};
use clap::{Parser, Subcommand};

pub use common::*;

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
    /// Steel extension springs made zero-free-length by a wire and pulley: `size` lists
    /// candidates for a rate over an |AB| range.
    Spring(spring::SpringArgs),
    /// Fit an arm support to a person: the arm's masses and centres of mass from de Leva's
    /// anthropometric table (lengths measured or estimated), and the adjustment (d with b or c)
    /// that balances them, within its travel; `--out` writes the fitted project.
    Patient(patient::PatientArgs),
    /// Which patients of a table one arm-support frame fits: per patient the adjustment and
    /// whether it is within travel, the share covered, the ranges needed.
    Cohort(patient::CohortArgs),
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
        Command::Spring(a) => a.run(),
        Command::Patient(a) => a.run(),
        Command::Cohort(a) => a.run(),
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
