//! The command-line interface: `poise solve|equations|energy|examples`.
//!
//! Every subcommand takes the model from flags (`--springs`, `--links`, `--set`), from a project
//! file (positional) or from a bundled example (`--example`). `--json` prints one JSON object on
//! stdout. Bad input gets a one-line error on stderr and exit status 2; a solve that is not
//! `solved` exits with 1 and its diagnosis on stderr.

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

use std::ffi::OsString;
use std::path::PathBuf;

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Parser, Subcommand};
use poise_core::arm::design::ArmParam;
use poise_core::io::examples;
use poise_core::limits::{self, Kind};
use poise_core::linkage::solve::residual_check;
use poise_core::{Design, DesignEquations, Param, Project, SolveOptions, finite};
use serde_json::{Map, Value, json};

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
    Solve {
        #[command(flatten)]
        model: ModelArgs,
        /// Parameters to solve for, e.g. `ax1,bx1,by1,bx2,by2,k1` (default: the project's unknowns).
        #[arg(long, value_delimiter = ',')]
        unknowns: Vec<String>,
        /// Starting values for unknowns, `NAME=VALUE,...`.
        #[arg(long)]
        guess: Vec<String>,
        #[arg(long)]
        json: bool,
    },
    /// Print the design equations (the off-diagonal blocks of K_t).
    #[command(allow_negative_numbers = true)]
    Equations {
        #[command(flatten)]
        model: ModelArgs,
        #[arg(long)]
        json: bool,
    },
    /// The independent energy check of the given design (energy spread over random poses).
    #[command(allow_negative_numbers = true)]
    Energy {
        #[command(flatten)]
        model: ModelArgs,
        #[arg(long)]
        json: bool,
    },
    /// List the bundled example projects.
    Examples {
        #[arg(long)]
        json: bool,
    },
    /// Characterise a rubber band from a tensile-test export: hyperelastic fit, softening,
    /// relaxation and its zero-free-length range.
    #[command(allow_negative_numbers = true)]
    FitBand {
        /// The tensile-test export (CSV as the tester wrote it).
        data: PathBuf,
        /// Unloaded band length L0 (m).
        #[arg(long, allow_negative_numbers = true)]
        length0: f64,
        /// Cross-section A0 of one strand (m²).
        #[arg(long, allow_negative_numbers = true)]
        area: f64,
        /// Strands (a looped band is 2).
        #[arg(long, default_value_t = 1)]
        strands: u32,
        /// ogden3, ogden2, ogden1, neo-hookean, mooney-rivlin, yeoh or gent.
        #[arg(long, default_value = "ogden3")]
        model: String,
        /// Columns time,extension,force by name or 0-based index (default: recognised by unit and name).
        #[arg(long)]
        columns: Option<String>,
        /// The loading branch to fit: a cycle number or `steady` (the last).
        #[arg(long, default_value = "steady")]
        cycle: String,
        /// Fit only points with at least this stretch.
        #[arg(long, default_value_t = 1.1, allow_negative_numbers = true)]
        min_stretch: f64,
        /// Relative tolerance of the zero-free-length range.
        #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
        tol: f64,
        #[arg(long)]
        json: bool,
    },
    /// The arm support: its two design equations, solving, adjustment and the general linkage.
    #[command(allow_negative_numbers = true)]
    Arm {
        /// An arm-support project (its `arm` parameters), instead of or under --set.
        project: Option<PathBuf>,
        /// Arm parameters `f=…,b=…,c=…,d=…,k=…,L=…,s1=…,s2=…[,m1=…,m2=…,alpha=…]` (SI, rad).
        #[arg(long)]
        set: Vec<String>,
        /// One or two parameters to solve for, e.g. `m1,m2`.
        #[arg(long, value_delimiter = ',')]
        solve: Vec<String>,
        /// With one unknown: the equation to solve, `upper` or `lower` (needed for k, m2 and g,
        /// which appear in both).
        #[arg(long)]
        equation: Option<String>,
        /// Also build the design as a general linkage and verify it with the core solver and the
        /// energy check.
        #[arg(long)]
        as_linkage: bool,
        /// Observed lift errors UPPER,LOWER (N; at the elbow and at the lower arm's centre of
        /// mass; positive when the support lifts too little): how to adjust d, b or c.
        #[arg(long, allow_negative_numbers = true)]
        lift_error: Option<String>,
        /// Estimated masses M1,M2 (kg) of an arm: how to adjust d, b or c.
        #[arg(long)]
        masses: Option<String>,
        #[arg(long)]
        json: bool,
    },
    /// The test rig's ideal lines for an arm support.
    #[command(allow_negative_numbers = true)]
    Ideal {
        /// An arm-support project.
        project: Option<PathBuf>,
        /// Arm parameters (as for `poise arm`).
        #[arg(long)]
        set: Vec<String>,
        /// Elbow flexion φ1 (degrees).
        #[arg(long, allow_negative_numbers = true)]
        phi1: f64,
        /// Upper-arm elevations φ3 (degrees), comma-separated.
        #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
        phi3: Vec<f64>,
        /// Mass of the rig structure (kg).
        #[arg(long)]
        ms: Option<f64>,
        /// Its centre from the shoulder (m).
        #[arg(long)]
        ss: Option<f64>,
        #[arg(long)]
        json: bool,
    },
    /// Compare rig measurements with the ideal (and, with banded springs, the predicted) lines.
    #[command(allow_negative_numbers = true)]
    Compare {
        /// The rig table (the paper's states or the rig's raw table).
        rig: PathBuf,
        /// An arm-support project (default: the bundled reference arm support).
        project: Option<PathBuf>,
        /// Column names to use for the expected ones, `KEY=NAME,…` (keys: phi1 phi2 phi3 phi4 type
        /// sequence elbow wrist, or plane alpha x y e w run).
        #[arg(long)]
        columns: Option<String>,
        #[arg(long)]
        json: bool,
    },
    /// Subdivide a virtual zero-free-length spring into physical ones and verify the equivalence.
    #[command(allow_negative_numbers = true)]
    Subdivide {
        /// A project, with --spring J: subdivide that spring at the workspace's reference pose
        /// (without --scheme: as the project's subdivision stores it), checked over the workspace.
        project: Option<PathBuf>,
        /// The spring of the project.
        #[arg(long)]
        spring: Option<usize>,
        /// P (on the fixed body), `X,Y[,Z]` in metres.
        #[arg(long, allow_negative_numbers = true)]
        p: Option<String>,
        /// Q (on the moving body).
        #[arg(long, allow_negative_numbers = true)]
        q: Option<String>,
        /// Stiffness of the virtual spring (N/m).
        #[arg(long, allow_negative_numbers = true)]
        k: Option<f64>,
        /// v, parallel, serial, x, parallel-v or hollow; comma-separated to subdivide again.
        #[arg(long)]
        scheme: Option<String>,
        /// Stiffness ratio a (V, parallel) or knot position h along PQ (serial, X).
        #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
        ratio: f64,
        /// Width of the rigid links (m).
        #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
        offset: f64,
        /// Springs in a hollow ring.
        #[arg(long, default_value_t = 6)]
        ring: usize,
        /// Radius of the hollow ring (m).
        #[arg(long, default_value_t = 0.03, allow_negative_numbers = true)]
        radius: f64,
        /// Radius of the hollow ring around P (m): 0 a cone from P, equal to --radius a cylinder.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        p_radius: f64,
        #[arg(long)]
        json: bool,
    },
    /// Draw the real workbench offscreen (wgpu, no window) and write a PNG.
    #[command(allow_negative_numbers = true)]
    Render {
        /// A project file (default: the embedded default project).
        project: Option<PathBuf>,
        /// The PNG file to write.
        #[arg(long)]
        out: PathBuf,
        /// Image size in pixels, WIDTHxHEIGHT.
        #[arg(long, default_value = "1280x800")]
        size: String,
        /// What to draw: editor, equations, energy, parameters or all.
        #[arg(long, default_value = "all")]
        panel: String,
    },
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

fn run_render(project: Option<&std::path::Path>, out: &std::path::Path, size: &str, panel: &str) -> Result<i32> {
    // Both are checked here, before any child is started.
    let size_px = crate::render::parse_size(size)?;
    let panel_kind: crate::workbench::PanelKind = panel.parse()?;
    // Mesa's device-select Vulkan layer tries a Wayland connection and prints `XDG_RUNTIME_DIR is
    // invalid` on a headless machine, although the render succeeds. Without a runtime directory
    // the render runs in a child with that layer off (the variable Mesa documents for it).
    let runtime_ok = std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| std::path::Path::new(&d).is_dir());
    if !runtime_ok
        && std::env::var_os("NODEVICE_SELECT").is_none()
        && let Ok(exe) = std::env::current_exe()
    {
        let mut cmd = std::process::Command::new(exe);
        cmd.arg("render");
        if let Some(p) = project {
            cmd.arg(p);
        }
        cmd.arg("--out").arg(out).arg("--size").arg(size).arg("--panel").arg(panel).env("NODEVICE_SELECT", "1");
        if let Ok(status) = cmd.status() {
            return Ok(status.code().unwrap_or(1));
        }
    }
    crate::render::render_png(project, out, size_px, panel_kind)?;
    say!("wrote {}", out.display());
    Ok(0)
}

#[derive(Debug, Args)]
struct ModelArgs {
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
struct Model {
    design: Design,
    unknowns: Vec<Param>,
    source: String,
}

fn parse_assignments(specs: &[String], flag: &str) -> Result<Vec<(String, f64)>> {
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
    fn load(&self) -> Result<Model> {
        let (project, source) = if let Some(path) = &self.project {
            (Project::load(path)?, path.display().to_string())
        } else if let Some(name) = &self.example {
            (examples::example(name)?, format!("example {name}"))
        } else if let Some(spec) = &self.springs {
            let pairs = parse_springs(spec)?;
            let linkage = poise_core::Linkage::from_pairs(self.links, &pairs)?;
            (Project::from_design("", &Design::new(linkage), &[]), format!("--springs {spec}"))
        } else {
            bail!("no model: give a project file, --example NAME or --springs PAIRS");
        };
        let mut design = project.design()?;
        for (name, v) in parse_assignments(&self.set, "--set")? {
            design.set_named_input(&name, v).with_context(|| "--set".to_string())?;
        }
        Ok(Model { unknowns: project.unknowns()?, design, source })
    }
}

fn named_map(items: impl IntoIterator<Item = (Param, f64)>) -> Value {
    Value::Object(items.into_iter().map(|(p, v)| (p.to_string(), json!(v))).collect::<Map<_, _>>())
}

/// Every named value is finite, or an error names the first that is not.
fn finite_named(what: &str, items: &[(Param, f64)]) -> Result<()> {
    let names: Vec<String> = items.iter().map(|(p, _)| p.to_string()).collect();
    let pairs: Vec<(&str, f64)> = names.iter().map(String::as_str).zip(items.iter().map(|(_, v)| *v)).collect();
    Ok(finite::check_numbers(what, &pairs)?)
}

fn print_json(v: &Value) {
    say!("{}", serde_json::to_string_pretty(v).unwrap_or_default());
}

fn fmt_num(v: f64) -> String {
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) { format!("{v:.6}") } else { format!("{v:.6e}") }
}

fn run_solve(model: &ModelArgs, unknowns: &[String], guess: &[String], as_json: bool) -> Result<i32> {
    let m = model.load()?;
    let linkage = m.design.linkage();
    let unknowns: Vec<Param> = if unknowns.is_empty() {
        m.unknowns.clone()
    } else {
        unknowns.iter().map(|n| linkage.parse_param(n).context("--unknowns")).collect::<Result<_>>()?
    };
    if unknowns.is_empty() {
        bail!("no unknowns: name the parameters to solve for with --unknowns (e.g. --unknowns k1,bx1)");
    }
    let mut opts = SolveOptions::default();
    for (name, v) in parse_assignments(guess, "--guess")? {
        opts.guess.push((linkage.parse_param(&name).context("--guess")?, v));
    }
    let r = m.design.solve(&unknowns, &opts)?;
    finite_named("solve: solution", &r.solution)?;
    finite_named("solve: parameters", &r.design.named_values())?;
    finite::check(&r.energy, "solve: energy check")?;
    finite::check_numbers(
        "solve",
        &[("max_residual", r.max_residual), ("max_relative_residual", r.max_relative_residual)],
    )?;
    let diagnosis = r.diagnosis();
    if as_json {
        print_json(&json!({
            "status": r.status.as_str(),
            "solution": named_map(r.solution.iter().copied()),
            "parameters": named_map(r.design.named_values()),
            "max_residual": r.max_residual,
            "max_relative_residual": r.max_relative_residual,
            "energy_spread": r.energy.energy_spread,
            "energy_scale": r.energy.energy_scale,
            "max_joint_torque": r.energy.max_joint_torque,
            "poses": r.energy.poses,
            "rank": r.rank,
            "equations": r.equations,
            "total_equations": r.total_equations,
            "unknowns": r.unknowns.iter().map(|p| p.to_string()).collect::<Vec<_>>(),
            "dropped": r.dropped,
            "dependent": r.dependent,
            "free": r.free.iter().map(|p| p.to_string()).collect::<Vec<_>>(),
            "inconsistent": r.inconsistent,
            "warnings": r.warnings,
            "method": r.method,
            "starts": r.starts,
            "iterations": r.iterations,
            "diagnosis": diagnosis,
        }));
    } else {
        say!("Poise solve — {}", m.source);
        say!("{}", diagnosis[0]);
        say!();
        for (p, v) in &r.solution {
            say!("  {:<6} = {:>14}  {}", p.to_string(), fmt_num(*v), p.dimension().unit());
        }
        say!();
        say!("  equations      {} of {} (rank {})", r.equations, r.total_equations, r.rank);
        say!("  max residual   {:.3e} N·m", r.max_residual);
        say!(
            "  energy check   spread {:.3e} J of scale {:.3e} J over {} poses; max joint torque {:.3e} N·m",
            r.energy.energy_spread,
            r.energy.energy_scale,
            r.energy.poses,
            r.energy.max_joint_torque
        );
        for line in &diagnosis[1..] {
            say!("  {line}");
        }
    }
    if r.is_solved() {
        Ok(0)
    } else {
        for line in &diagnosis {
            warn!("poise: {line}");
        }
        Ok(1)
    }
}

fn run_equations(model: &ModelArgs, as_json: bool) -> Result<i32> {
    let m = model.load()?;
    let eqs = DesignEquations::derive(m.design.linkage());
    let residuals = eqs.residuals(m.design.values());
    finite::check(&residuals, "equations: residuals")?;
    if as_json {
        print_json(&json!({
            "equations": (0..eqs.len()).map(|i| eqs.format_machine(i)).collect::<Vec<_>>(),
            "names": eqs.equations().iter().map(|e| e.name()).collect::<Vec<_>>(),
            "residuals": residuals,
            "links": m.design.linkage().links(),
            "springs": m.design.linkage().springs().iter().map(|s| format!("{}-{}", s.from, s.to)).collect::<Vec<_>>(),
        }));
    } else {
        say!(
            "Design equations of {} ({} links, springs {}): each = 0",
            m.source,
            m.design.linkage().links(),
            m.design.linkage().springs().iter().map(|s| format!("{}-{}", s.from, s.to)).collect::<Vec<_>>().join(",")
        );
        let texts: Vec<String> = (0..eqs.len()).map(|i| eqs.format_human(i)).collect();
        let width = texts.iter().map(|t| t.chars().count()).max().unwrap_or(0);
        for (i, e) in eqs.equations().iter().enumerate() {
            let name = format!("{}:", e.name());
            say!("  {name:<10} {:<width$}   residual {:>10.3e} N·m", texts[i], residuals[i]);
        }
    }
    Ok(0)
}

fn run_energy(model: &ModelArgs, as_json: bool) -> Result<i32> {
    let m = model.load()?;
    let e = m.design.energy_check();
    let eqs = DesignEquations::derive(m.design.linkage());
    let (max_residual, _, _) = residual_check(&eqs, m.design.values(), SolveOptions::default().residual_rel_tol);
    finite::check(&e, "energy")?;
    finite::check_numbers("energy", &[("max_residual", max_residual)])?;
    if as_json {
        print_json(&json!({
            "energy_spread": e.energy_spread,
            "energy_scale": e.energy_scale,
            "max_joint_torque": e.max_joint_torque,
            "joint_torques": e.joint_torques,
            "poses": e.poses,
            "balanced": e.balanced,
            "max_residual": max_residual,
        }));
    } else {
        say!("Energy check of {} over {} random poses", m.source, e.poses);
        say!("  energy spread     {:.3e} J (scale {:.3e} J)", e.energy_spread, e.energy_scale);
        say!("  max joint torque  {:.3e} N·m", e.max_joint_torque);
        for (i, t) in e.joint_torques.iter().enumerate() {
            say!("    joint J{}        {:.3e} N·m", i + 1, t);
        }
        say!("  max residual      {:.3e} N·m", max_residual);
        say!("  {}", if e.balanced { "balanced" } else { "NOT balanced" });
    }
    Ok(0)
}

fn run_examples(as_json: bool) -> Result<i32> {
    let list: Vec<(String, String)> = examples::example_names()
        .into_iter()
        .map(|n| Ok((n.to_string(), examples::example(n)?.name)))
        .collect::<Result<_>>()?;
    if as_json {
        print_json(&json!({"examples": list.iter().map(|(n, t)| json!({"name": n, "title": t})).collect::<Vec<_>>()}));
    } else {
        for (n, t) in list {
            say!("{n:<20} {t}");
        }
    }
    Ok(0)
}

struct ArmArgs<'a> {
    project: Option<&'a std::path::Path>,
    set: &'a [String],
    solve: &'a [String],
    equation: Option<&'a str>,
    as_linkage: bool,
    lift_error: Option<&'a str>,
    masses: Option<&'a str>,
    as_json: bool,
}

/// The arm design and rig from a project and `--set`.
fn load_arm(
    project: Option<&std::path::Path>,
    set: &[String],
) -> Result<(poise_core::arm::design::ArmDesign, Option<poise_core::arm::design::Rig>)> {
    let (mut arm, rig) = match project {
        Some(p) => {
            let proj = Project::load(p)?;
            let spec = proj
                .arm
                .ok_or_else(|| anyhow!("{} is not an arm-support project (no \"arm\" section)", p.display()))?;
            (spec.design()?, spec.rig)
        }
        None => (poise_core::arm::design::ArmDesign::default(), None),
    };
    for (n, v) in parse_assignments(set, "--set")? {
        arm.set_input(n.parse().context("--set")?, v).context("--set")?;
    }
    Ok((arm, rig))
}

/// Two numbers `A,B`, each within the plausible range of `kind`.
fn pair(spec: &str, flag: &str, kind: Kind) -> Result<(f64, f64)> {
    let v: Vec<f64> = spec
        .split(',')
        .map(|x| x.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<Vec<f64>>>()
        .ok_or_else(|| anyhow!("{flag} `{spec}`: expected two finite numbers A,B"))?;
    match v.as_slice() {
        [a, b] => Ok((limits::check(flag, *a, kind)?, limits::check(flag, *b, kind)?)),
        _ => bail!("{flag} `{spec}`: expected two finite numbers A,B"),
    }
}

fn run_arm(a: &ArmArgs<'_>) -> Result<i32> {
    let (mut arm, _) = load_arm(a.project, a.set)?;
    let unknowns: Vec<ArmParam> = a.solve.iter().map(|s| s.trim().parse()).collect::<Result<_, _>>()?;
    match (a.equation, unknowns.as_slice()) {
        (Some(eq), [u]) => arm.solve_equation(eq.parse()?, *u)?,
        (Some(_), _) => bail!("--equation goes with exactly one unknown in --solve"),
        (None, []) => {}
        (None, u) => arm.solve(u)?,
    }
    let e = arm.balance_error();
    finite::check(&e, "arm: balance_error")?;
    let parameters = arm.by_name();
    finite::check(&parameters, "arm: parameters")?;
    let mut out = json!({
        "solution": Value::Object(unknowns.iter().map(|u| (u.to_string(), json!(arm.get(*u)))).collect::<Map<_, _>>()),
        "parameters": parameters,
        "balance_error": {"upper": e.upper, "lower": e.lower},
    });
    let adjustment = match (a.lift_error, a.masses) {
        (Some(_), Some(_)) => bail!("give either --lift-error or --masses, not both"),
        (Some(l), None) => {
            let (u, lo) = pair(l, "--lift-error", Kind::Force)?;
            Some(arm.adjustments(u, lo))
        }
        (None, Some(m)) => {
            let (m1, m2) = pair(m, "--masses", Kind::Mass)?;
            Some(arm.adjustments_for_masses(m1, m2))
        }
        (None, None) => None,
    };
    if let Some(adj) = &adjustment {
        finite::check(adj, "arm: adjustment")?;
        out["adjustment"] =
            json!({"delta_d_mm": adj.delta_d_mm, "delta_b_mm": adj.delta_b_mm, "delta_c_mm": adj.delta_c_mm});
    }
    let mut linkage_balanced = true;
    if a.as_linkage {
        let (design, note) = arm.as_linkage()?;
        let eqs = DesignEquations::derive(design.linkage());
        let (max_residual, _, residual_ok) =
            residual_check(&eqs, design.values(), SolveOptions::default().residual_rel_tol);
        let energy = design.energy_check();
        finite_named("arm: linkage parameters", &design.named_values())?;
        finite::check(&energy, "arm: linkage energy check")?;
        finite::check_numbers("arm: linkage", &[("max_residual", max_residual)])?;
        linkage_balanced = residual_ok && energy.balanced;
        out["linkage"] = json!({
            "springs": ["1-3", "1-3"],
            "parameters": named_map(design.named_values()),
            "max_residual": max_residual,
            "energy_spread": energy.energy_spread,
            "energy_scale": energy.energy_scale,
            "max_joint_torque": energy.max_joint_torque,
            "balanced": linkage_balanced,
            "note": note,
        });
    }
    if a.as_json {
        print_json(&out);
    } else {
        say!("Arm support: balance error upper {:.3e} N·m, lower {:.3e} N·m", e.upper, e.lower);
        for u in &unknowns {
            say!("  {u} = {}", fmt_num(arm.get(*u)));
        }
        if let Some(adj) = &adjustment {
            say!(
                "adjust: d by {:+.2} mm; lower arm: b by {:+.2} mm or c by {:+.2} mm",
                adj.delta_d_mm,
                adj.delta_b_mm,
                adj.delta_c_mm
            );
        }
        if let Some(l) = out.get("linkage") {
            say!(
                "as a linkage (springs 1-3, 1-3): max residual {:.3e} N·m, energy spread {:.3e} J: {}",
                l["max_residual"].as_f64().unwrap_or(f64::NAN),
                l["energy_spread"].as_f64().unwrap_or(f64::NAN),
                if linkage_balanced { "balanced" } else { "NOT balanced" }
            );
            if let Some(n) = l["note"].as_str() {
                say!("  note: {n}");
            }
        }
    }
    Ok(0)
}

fn run_ideal(
    project: Option<&std::path::Path>,
    set: &[String],
    phi1: f64,
    phi3: &[f64],
    ms: Option<f64>,
    ss: Option<f64>,
    as_json: bool,
) -> Result<i32> {
    let (arm, rig) = load_arm(project, set)?;
    if phi3.is_empty() {
        bail!("--phi3: give at least one elevation (degrees)");
    }
    limits::check("--phi1", phi1, Kind::AngleDeg)?;
    for v in phi3 {
        limits::check("--phi3", *v, Kind::AngleDeg)?;
    }
    if let Some(p) = phi3.iter().find(|p| p.to_radians().sin().abs() < 1e-9) {
        bail!("--phi3 {p}: the type A line is undefined where sin φ3 = 0");
    }
    let base = rig.unwrap_or(poise_core::arm::design::Rig { ms_kg: 0.0, ss_m: 0.0 });
    let rig = poise_core::arm::design::Rig { ms_kg: ms.unwrap_or(base.ms_kg), ss_m: ss.unwrap_or(base.ss_m) };
    limits::check("--ms", rig.ms_kg, Kind::Mass)?;
    limits::check("--ss", rig.ss_m, Kind::Length)?;
    if arm.get(ArmParam::L) == 0.0 {
        bail!("the upper-arm length L is 0: set it (--set L=…) or give an arm-support project");
    }
    let (f_el, f_wr) = arm.rig_forces(&rig);
    finite::check_numbers("ideal", &[("F_el", f_el), ("F_wr", f_wr)])?;
    let ideal: Vec<_> = phi3.iter().map(|p3| arm.ideal(&rig, phi1, *p3)).collect();
    finite::check(&ideal, "ideal: points")?;
    let points: Vec<Value> = ideal
        .iter()
        .map(|p| json!({"phi1": p.phi1_deg, "phi3": p.phi3_deg, "F_A": p.f_a, "F_B1": p.f_b1, "F_B2": p.f_b2}))
        .collect();
    if as_json {
        print_json(&json!({"F_el": f_el, "F_wr": f_wr, "ms": rig.ms_kg, "ss": rig.ss_m, "points": points}));
    } else {
        say!(
            "Ideal rig forces: F_el = {f_el:.3} N, F_wr = {f_wr:.3} N (m_s = {} kg at s_s = {} m)",
            rig.ms_kg,
            rig.ss_m
        );
        say!("  {:>6} {:>6} {:>9} {:>9} {:>9}", "φ1 °", "φ3 °", "F_A N", "F_B1 N", "F_B2 N");
        for p in &points {
            say!(
                "  {:>6.1} {:>6.1} {:>9.3} {:>9.3} {:>9.3}",
                p["phi1"].as_f64().unwrap_or(0.0),
                p["phi3"].as_f64().unwrap_or(0.0),
                p["F_A"].as_f64().unwrap_or(0.0),
                p["F_B1"].as_f64().unwrap_or(0.0),
                p["F_B2"].as_f64().unwrap_or(0.0)
            );
        }
    }
    Ok(0)
}

struct SubdivideArgs<'a> {
    project: Option<&'a std::path::Path>,
    spring: Option<usize>,
    p: Option<&'a str>,
    q: Option<&'a str>,
    k: Option<f64>,
    scheme: Option<&'a str>,
    ratio: f64,
    offset: f64,
    ring: usize,
    radius: f64,
    p_radius: f64,
    as_json: bool,
}

fn point(spec: &str, flag: &str) -> Result<[f64; 3]> {
    let v: Vec<f64> = spec
        .split(',')
        .map(|x| x.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<Vec<f64>>>()
        .ok_or_else(|| anyhow!("{flag} `{spec}`: expected X,Y or X,Y,Z (finite numbers, m)"))?;
    match v.as_slice() {
        [x, y] => Ok([*x, *y, 0.0]),
        [x, y, z] => Ok([*x, *y, *z]),
        _ => bail!("{flag} `{spec}`: expected X,Y or X,Y,Z (finite numbers, m)"),
    }
}

fn run_subdivide(a: &SubdivideArgs<'_>) -> Result<i32> {
    use poise_core::subdivision::scheme::{Body, Element, Plan, Scheme, bodies, build_plan, verify};
    use poise_core::subdivision::spec::{SubdivisionSpec, analyse};
    let levels: Option<Vec<Scheme>> = a
        .scheme
        .map(|list| {
            list.split(',')
                .map(|s| match Scheme::from_name(s, a.ratio, a.offset, a.ring, a.radius) {
                    Ok(Scheme::Hollow { ring, radius, .. }) => {
                        Ok(Scheme::Hollow { ring, radius, p_radius: a.p_radius })
                    }
                    other => other.map_err(|e| anyhow!("--scheme: {e}")),
                })
                .collect::<Result<Vec<_>>>()
        })
        .transpose()?;
    let plan = match levels.as_deref() {
        Some(l) => Plan::from_levels(l).context("--scheme")?,
        None => None,
    };
    let (tree, report) = match (a.project, a.spring) {
        (Some(path), Some(j)) => {
            let proj = Project::load(path)?;
            let d = proj.design()?;
            let n = d.linkage().springs().len();
            if j == 0 || j > n {
                bail!("--spring {j}: the project has springs 1..{n}");
            }
            let stored = proj.subdivisions.iter().find(|s| s.spring == j);
            let spec = match (&plan, stored) {
                (Some(plan), _) => SubdivisionSpec {
                    spring: j,
                    name: String::new(),
                    plan: Some(plan.clone()),
                    material: stored.and_then(|s| s.material.clone()),
                    mount_offset_m: stored.map_or(0.0, |s| s.mount_offset_m),
                },
                (None, Some(s)) => s.clone(),
                (None, None) => bail!("spring {j} of {} has no stored subdivision: give --scheme", path.display()),
            };
            let ws = proj.workspace.clone().unwrap_or_default();
            let r = analyse(&d, &spec, &proj.limbs, &ws, &proj.materials, None)?;
            (r.tree.clone(), Some(r))
        }
        (Some(_), None) => bail!("a project needs --spring J"),
        (None, Some(_)) => bail!("--spring needs a project file"),
        (None, None) => {
            let p = point(a.p.ok_or_else(|| anyhow!("--p is required (or a project with --spring)"))?, "--p")?;
            let q = point(a.q.ok_or_else(|| anyhow!("--q is required (or a project with --spring)"))?, "--q")?;
            let k = a.k.ok_or_else(|| anyhow!("--k is required (or a project with --spring)"))?;
            if !(k.is_finite() && k > 0.0) {
                bail!("--k must be a positive stiffness, got {}", limits::show(k));
            }
            limits::check("--k", k, Kind::Stiffness)?;
            let plan =
                plan.ok_or_else(|| anyhow!("--scheme is required (v, parallel, serial, x, parallel-v or hollow)"))?;
            if a.offset < 0.0 {
                bail!(
                    "--offset {}: a width cannot be negative; to put the rigid link on the other side, turn the scheme's plane by 180°",
                    limits::show(a.offset)
                );
            }
            let top = Element { p, q, k, p_body: Body::Fixed, q_body: Body::Moving };
            (build_plan(top, &plan)?, None)
        }
    };
    let check = match &report {
        Some(r) => r.check.clone(),
        None => verify(&tree, 200, 0x5ab)?,
    };
    finite::check(&tree, "subdivide: tree")?;
    finite::check(&check, "subdivide: check")?;
    if let Some(r) = &report {
        finite::check(r, "subdivide: workspace check")?;
    }
    let top = &tree.spring;
    let body_name = |b: Body| b.name();
    let mut out = json!({
        "virtual": {"p": top.p, "q": top.q, "k": top.k},
        "elements": tree.leaves().iter().map(|e| json!({"p": e.p, "q": e.q, "k": e.k, "p_body": body_name(e.p_body), "q_body": body_name(e.q_body)})).collect::<Vec<_>>(),
        "bodies": bodies(&tree).iter().map(|(b, pts)| json!({"name": body_name(*b), "kind": b.kind(), "points": pts})).collect::<Vec<_>>(),
        "check": {
            "max_force_error": check.max_force_error,
            "max_moment_error": check.max_moment_error,
            "exact_when": check.exact_when,
            "max_force_error_translation_only": check.max_force_error_translation_only,
            "max_moment_error_translation_only": check.max_moment_error_translation_only,
            "poses": check.poses,
        },
        "tree": tree,
    });
    if let Some(r) = &report {
        out["workspace"] = json!({
            "poses": r.poses,
            "max_force_error": r.workspace_max_force_error,
            "max_moment_error": r.workspace_max_moment_error,
            "energy_offset_spread_j": r.energy_offset_spread_j,
            "energy_scale_j": r.energy_scale_j,
            "clearance": r.clearance,
        });
        out["leaves"] = json!(r.leaves);
        out["parts"] = json!(r.parts);
        out["warnings"] = json!(r.warnings);
    }
    if a.as_json {
        print_json(&out);
        return Ok(0);
    }
    say!("Subdivision of k = {} N/m from {:?} to {:?} into {} springs", top.k, top.p, top.q, tree.leaves().len());
    match &report {
        Some(r) => {
            for (i, l) in r.leaves.iter().enumerate() {
                let bands = l.bands.as_ref().map_or(String::new(), |b| {
                    format!("  {} band(s){}", b.bands, if b.within_zfls_range { "" } else { " OUT OF RANGE" })
                });
                say!(
                    "  {:>2}  k = {:>9.3} N/m  {} {} → {} {}  length {:.1}–{:.1} mm{bands}",
                    i + 1,
                    l.k_n_per_m,
                    l.p_body,
                    mm3(l.p_local_m),
                    l.q_body,
                    mm3(l.q_local_m),
                    l.length_range_m[0] * 1e3,
                    l.length_range_m[1] * 1e3
                );
            }
            for p in &r.parts {
                say!("  part {} ({}, {}): {} point(s)", p.body, p.kind, p.shape, p.points_local_m.len());
            }
            say!(
                "over {} workspace poses: force error {:.2e}, moment error {:.2e}; energy (physical − virtual) spread {:.2e} J of {:.2e} J",
                r.poses,
                r.workspace_max_force_error,
                r.workspace_max_moment_error,
                r.energy_offset_spread_j,
                r.energy_scale_j
            );
            for c in &r.clearance {
                say!(
                    "  clearance to the {}: {:.1} mm (spring {}){}",
                    c.limb,
                    c.min_clearance_m * 1e3,
                    c.leaf + 1,
                    if c.poses_cutting > 0 { format!(", cuts it in {} poses", c.poses_cutting) } else { String::new() }
                );
            }
            for w in &r.warnings {
                say!("warning: {w}");
            }
        }
        None => {
            for e in tree.leaves() {
                say!(
                    "  k = {:>10.4} N/m  {:>8} {:?} → {:>8} {:?}",
                    e.k,
                    body_name(e.p_body),
                    e.p,
                    body_name(e.q_body),
                    e.q
                );
            }
        }
    }
    say!(
        "check over {} rigid motions: force error {:.2e}, moment error {:.2e}; {}",
        check.poses,
        check.max_force_error,
        check.max_moment_error,
        check.exactness()
    );
    Ok(0)
}

/// A point in millimetres for the CLI's text output.
fn mm3(p: [f64; 3]) -> String {
    format!("({:.1}, {:.1}, {:.1}) mm", p[0] * 1e3, p[1] * 1e3, p[2] * 1e3)
}

fn run_compare(
    rig_path: &std::path::Path,
    project: Option<&std::path::Path>,
    columns: Option<&str>,
    as_json: bool,
) -> Result<i32> {
    let proj = match project {
        Some(p) => Project::load(p)?,
        None => examples::example("arm-support")?,
    };
    let spec = proj.arm.clone().ok_or_else(|| {
        anyhow!(
            "{} is not an arm-support project (no \"arm\" section)",
            project.map_or("the project".into(), |p| p.display().to_string())
        )
    })?;
    let arm = spec.design()?;
    let rig = spec.rig.unwrap_or(poise_core::arm::design::Rig { ms_kg: 0.0, ss_m: 0.0 });
    let mut table = poise_core::io::import::import_file(rig_path, &poise_core::io::import::ImportOptions::default())?;
    if let Some(spec) = columns {
        for (key, name) in spec
            .split(',')
            .map(|kv| kv.split_once('=').ok_or_else(|| anyhow!("--columns `{kv}` is not KEY=NAME")))
            .collect::<Result<Vec<_>>>()?
        {
            let i = table.column(name.trim()).context("--columns")?;
            table.columns[i].name = key.trim().to_string();
        }
    }
    let (convention, points) = poise_core::arm::rig::rig_points(&table)?;
    let sets = poise_core::arm::rig::compare(&arm, &rig, &points, &proj.materials, &proj.spring_bands)?;
    finite::check(&sets, "compare: sets")?;
    if as_json {
        print_json(&json!({
            "convention": convention,
            "rows_skipped": table.rows_skipped,
            "sets": sets,
        }));
    } else {
        say!("Rig comparison — {} ({:?}, {} readings)", rig_path.display(), convention, points.len());
        say!(
            "  {:>5} {:>5} {:>5} {:>4}  {:>9} {:>9} {:>9} {:>9} {:>11} {:>13}",
            "φ1",
            "φ2",
            "φ4",
            "type",
            "RMS N",
            "max N",
            "RMS ≤70°",
            "RMS ≥90°",
            "hysteresis",
            "repeatability"
        );
        for s in &sets {
            let opt = |v: Option<f64>| v.map_or("—".to_string(), |x| format!("{x:.3}"));
            say!(
                "  {:>5.0} {:>5.0} {:>5.0} {:>4}  {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>11} {:>13}",
                s.phi1_deg,
                s.phi2_deg,
                s.phi4_deg,
                s.kind,
                s.all.rms,
                s.all.max,
                s.low.rms,
                s.high.rms,
                opt(s.hysteresis_n),
                opt(s.repeatability_n)
            );
        }
    }
    Ok(0)
}

struct FitBandArgs<'a> {
    data: &'a std::path::Path,
    length0: f64,
    area: f64,
    strands: u32,
    model: &'a str,
    columns: Option<&'a str>,
    cycle: &'a str,
    min_stretch: f64,
    tol: f64,
    as_json: bool,
}

fn run_fit_band(a: &FitBandArgs<'_>) -> Result<i32> {
    use poise_core::bands::{
        characterise::{BandFitOptions, CycleChoice, characterise},
        hyperelastic::Model,
        record::{BandGeometry, ColumnChoice, TensileRecord},
    };
    let positive = |name: &str, v: f64| -> Result<()> {
        if !(v.is_finite() && v > 0.0) {
            bail!("{name} must be a positive finite number, got {}", limits::show(v));
        }
        Ok(())
    };
    positive("--length0", a.length0)?;
    positive("--area", a.area)?;
    positive("--min-stretch", a.min_stretch)?;
    if !(a.tol.is_finite() && a.tol > 0.0 && a.tol < 1.0) {
        bail!("--tol must be between 0 and 1, got {}", a.tol);
    }
    let model = Model::parse(a.model)?;
    let cycle = match a.cycle {
        "steady" => CycleChoice::Steady,
        n => CycleChoice::Cycle(
            n.parse()
                .ok()
                .filter(|c: &usize| *c >= 1)
                .ok_or_else(|| anyhow!("--cycle `{n}`: a cycle number from 1, or `steady`"))?,
        ),
    };
    let choice = match a.columns {
        Some(c) => ColumnChoice::parse(c)?,
        None => ColumnChoice::default(),
    };
    let table = poise_core::io::import::import_file(a.data, &poise_core::io::import::ImportOptions::default())?;
    let rec = TensileRecord::from_table(&table, &choice, a.length0)?;
    let geometry = BandGeometry { length0_m: a.length0, area_m2: a.area, strands: a.strands };
    let c = characterise(&rec, &geometry, &BandFitOptions { model, cycle, min_stretch: a.min_stretch, tol: a.tol })?;
    finite::check(&c, "fit-band")?;
    let by_name = |v: &[f64]| -> Value {
        Value::Object(c.fit.names.iter().zip(v).map(|(n, x)| (n.clone(), json!(x))).collect::<Map<_, _>>())
    };
    let out = json!({
        "model": c.fit.model.name(),
        "parameters": by_name(&c.fit.parameters),
        "std_errors": by_name(&c.fit.std_errors),
        "rms_rel_error": c.fit.rms_rel_error,
        "max_rel_error": c.fit.max_rel_error,
        "stable": c.fit.stable,
        "stretch_range": c.fit.stretch_range,
        "points": c.fit.points,
        "cycles": c.cycles,
        "softening": c.softening.as_ref().map(|s| json!({
            "steady_state_factor": s.steady_state_factor,
            "cycles_to_steady": s.cycles_to_steady,
            "A": s.a,
            "n_c": s.n_c,
            "F_inf": s.f_inf_n,
            "reference_stretch": s.reference_stretch,
            "force_per_cycle": s.force_per_cycle_n,
            "curve_ratio_per_cycle": s.curve_ratio_per_cycle,
            "curve_A": s.curve_a,
            "curve_n_c": s.curve_n_c,
        })),
        "zfls": c.zfls.as_ref().map(|z| json!({
            "k": z.k,
            "free_length": z.free_length,
            "range": z.range,
            "zfls_k": z.zfls_k,
            "tol": z.tol,
        })),
        "relaxation": if c.relaxation.is_empty() { Value::Null } else { json!(c.relaxation) },
        "rows_skipped": table.rows_skipped,
        "rows_skipped_count": table.rows_skipped_count,
        "rows": table.rows(),
    });
    if a.as_json {
        print_json(&out);
    } else {
        say!("Poise fit-band — {} ({} rows, {} unreadable)", a.data.display(), table.rows(), table.rows_skipped_count);
        say!(
            "{} on {} points, stretch {:.3}–{:.3}: RMS relative error {:.3} %, max {:.3} %{}",
            c.fit.model.name(),
            c.fit.points,
            c.fit.stretch_range[0],
            c.fit.stretch_range[1],
            100.0 * c.fit.rms_rel_error,
            100.0 * c.fit.max_rel_error,
            if c.fit.stable { "" } else { "  WARNING: not stable (dP/dλ ≤ 0) over the fitted range" }
        );
        for (i, n) in c.fit.names.iter().enumerate() {
            say!("  {n:<7} = {:>14.6e} ± {:.2e}", c.fit.parameters[i], c.fit.std_errors[i]);
        }
        say!("cycles: {}", c.cycles);
        if let Some(s) = &c.softening {
            say!(
                "softening: F_n = {:.4} N (1 + {:.4} e^(-(n-1)/{:.3})); steady-state factor {:.4}, within 1 % from cycle {}",
                s.f_inf_n,
                s.a,
                s.n_c,
                s.steady_state_factor,
                s.cycles_to_steady
            );
        }
        if let Some(z) = &c.zfls {
            say!(
                "zero-free-length view: best line k = {:.4} N/m, free length {:.4} m; F = {:.4}·L within {:.0} % for L = {:.4}–{:.4} m",
                z.k,
                z.free_length,
                z.zfls_k,
                100.0 * z.tol,
                z.range[0],
                z.range[1]
            );
        }
        for p in &c.relaxation {
            say!(
                "{} hold at t = {:.1} s for {:.0} s: y∞ = {:.4}, τ = {:?} s, amplitudes {:?}",
                p.quantity,
                p.start_time_s,
                p.duration_s,
                p.y_inf,
                p.time_constants_s,
                p.amplitudes
            );
        }
    }
    Ok(0)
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
            let text = e.render().to_string();
            let first = text.lines().next().unwrap_or("error: bad arguments").trim_start_matches("error: ");
            warn!("poise: {first} (see `poise --help`)");
            return 2;
        }
    };
    let result = match &cli.command {
        Command::Solve { model, unknowns, guess, json } => run_solve(model, unknowns, guess, *json),
        Command::Equations { model, json } => run_equations(model, *json),
        Command::Energy { model, json } => run_energy(model, *json),
        Command::Examples { json } => run_examples(*json),
        Command::Render { project, out, size, panel } => run_render(project.as_deref(), out, size, panel),
        Command::Arm { project, set, solve, equation, as_linkage, lift_error, masses, json } => run_arm(&ArmArgs {
            project: project.as_deref(),
            set,
            solve,
            equation: equation.as_deref(),
            as_linkage: *as_linkage,
            lift_error: lift_error.as_deref(),
            masses: masses.as_deref(),
            as_json: *json,
        }),
        Command::Ideal { project, set, phi1, phi3, ms, ss, json } => {
            run_ideal(project.as_deref(), set, *phi1, phi3, *ms, *ss, *json)
        }
        Command::Subdivide { project, spring, p, q, k, scheme, ratio, offset, ring, radius, p_radius, json } => {
            run_subdivide(&SubdivideArgs {
                project: project.as_deref(),
                spring: *spring,
                p: p.as_deref(),
                q: q.as_deref(),
                k: *k,
                scheme: scheme.as_deref(),
                ratio: *ratio,
                offset: *offset,
                ring: *ring,
                radius: *radius,
                p_radius: *p_radius,
                as_json: *json,
            })
        }
        Command::Compare { rig, project, columns, json } => {
            run_compare(rig, project.as_deref(), columns.as_deref(), *json)
        }
        Command::FitBand { data, length0, area, strands, model, columns, cycle, min_stretch, tol, json } => {
            run_fit_band(&FitBandArgs {
                data,
                length0: *length0,
                area: *area,
                strands: *strands,
                model,
                columns: columns.as_deref(),
                cycle,
                min_stretch: *min_stretch,
                tol: *tol,
                as_json: *json,
            })
        }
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
