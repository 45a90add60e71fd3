//! What the subcommands share: the [`Report`] trait (text and JSON from one struct), the model
//! arguments every design command takes, the balanced design as every output states it
//! ([`DesignOut`]), number formatting, and the value parsers of the command-line syntax.

use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use poise_core::io::examples;
use poise_core::{Balanced, Built, Verification};
use poise_core::{Design, Param, Project, finite};
use serde::Serialize;
use std::path::PathBuf;

/// A subcommand's output: serialised as its JSON, and written as text from the same data.
pub trait Report: Serialize {
    /// What the finite-number check names (the subcommand).
    const WHAT: &'static str;
    /// The text form (without `--json`).
    fn text(&self);
}

/// Checks that `report` holds only finite numbers, every force, torque, length, stiffness and
/// mass within what a mechanism can have (a success reports nothing else).
pub fn check_report<R: Report>(report: &R) -> Result<()> {
    finite::check(report, R::WHAT)?;
    let value = serde_json::to_value(report).context("the output as JSON")?;
    poise_core::limits::check_result(&value, R::WHAT)?;
    Ok(())
}

/// Writes a command's `--out` only where its report passed [`check_report`] (call it first) and
/// its verdict is a success (`failed` is `None`); otherwise nothing is written, an old file stays
/// as it was, and stderr says so. The path written, for the report.
pub fn write_out(
    out: Option<&std::path::Path>,
    failed: Option<&str>,
    write: impl FnOnce(&std::path::Path) -> Result<()>,
) -> Result<Option<String>> {
    let Some(path) = out else { return Ok(None) };
    if let Some(why) = failed {
        warn!("poise: nothing written to {}: {why}", path.display());
        return Ok(None);
    }
    write(path)?;
    Ok(Some(path.display().to_string()))
}

/// Checks that `report` holds only finite numbers (a success prints nothing else), then prints
/// it as pretty JSON or as text.
pub fn print_report<R: Report>(report: &R, as_json: bool) -> Result<()> {
    check_report(report)?;
    if as_json {
        say!("{}", serde_json::to_string_pretty(report).context("the output as JSON")?);
    } else {
        report.text();
    }
    Ok(())
}

/// Where a linkage comes from: a project file, a bundled example, or flags.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// A project file (`*.poise.json`).
    pub(super) project: Option<PathBuf>,
    /// A bundled example (`poise examples` lists them).
    #[arg(long, conflicts_with = "project")]
    pub(super) example: Option<String>,
    /// Springs as link pairs, e.g. `1-3,2-3` (spring j is the j-th pair).
    #[arg(long, conflicts_with_all = ["project", "example"])]
    pub(super) springs: Option<String>,
    /// Number of links, link 1 the fixed world (default: the highest link in --springs).
    #[arg(long, requires = "springs")]
    pub(super) links: Option<usize>,
    /// Parameter values `NAME=VALUE,NAME=VALUE` (SI units; repeatable).
    #[arg(long)]
    pub(super) set: Vec<String>,
}

/// A refusal of a document for want of a balanced design, with the way to document it anyway.
pub fn as_built_hint(e: anyhow::Error) -> anyhow::Error {
    anyhow!("{e:#}; to document the design as it stands, balanced or not, add --as-built")
}

/// `--as-built`: document the design as it stands, balanced or not (a prototype as built).
#[derive(Debug, Args)]
pub struct AsBuiltArg {
    /// Document the design as it stands, balanced or not (a prototype as built): its unknowns
    /// keep their stored values (a paper project's starting points), unsolved. A drawing says its
    /// verdict above its title block, a report at its head, every command on stderr and in the
    /// JSON's `verification`. Without it, the balanced design is documented or the command refuses.
    #[arg(long)]
    pub as_built: bool,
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
        let (m, project) = self.load_with_project()?;
        Ok((project, m.source))
    }

    /// [`Self::load`] and [`Self::load_project_set`] from one read of the source.
    pub fn load_with_project(&self) -> Result<(Model, Project)> {
        self.load_with_project_set(&parse_assignments(&self.set, "--set")?)
    }

    fn load_with_project_set(&self, set: &[(String, f64)]) -> Result<(Model, Project)> {
        let (mut project, source) = self.load_project()?;
        let mut m = Model { unknowns: project.unknowns()?, design: project.design()?, source };
        m.set_inputs(set)?;
        project.set_design(&m.design, &m.unknowns);
        Ok((m, project))
    }

    /// The balanced design of the source with `--set` applied: its unknowns solved and
    /// verified (a project without unknowns verified as stored). Every analysis starts here.
    pub fn load_balanced(&self) -> Result<(Balanced, String)> {
        self.load_balanced_set(&parse_assignments(&self.set, "--set")?)
    }

    /// The design documented: the balanced one, or with `as_built` the design as it stands,
    /// balanced or not (said on stderr where it is not).
    pub fn load_built(&self, as_built: bool) -> Result<(Built, String)> {
        if !as_built {
            let (b, source) = self.load_balanced().map_err(as_built_hint)?;
            return Ok((b.into_built(), source));
        }
        let (m, project) = self.load_with_project_set(&parse_assignments(&self.set, "--set")?)?;
        let b = Built::as_stored(&project).with_context(|| format!("the design of {}", m.source))?;
        if let Some(w) = b.warning() {
            warn!("poise: note: the design as built is {w}: documented as it stands, not solved (--as-built)");
        }
        Ok((b, m.source))
    }

    /// [`Self::load_balanced`] with `set` in place of `--set` (a command that takes some of its
    /// `--set` values for itself, as `grow` its new link's).
    pub fn load_balanced_set(&self, set: &[(String, f64)]) -> Result<(Balanced, String)> {
        let (m, project) = self.load_with_project_set(set)?;
        let source = m.source;
        let b = Balanced::from_project(&project).with_context(|| format!("no balanced design of {source}"))?;
        // A value set for an unknown is the solver's start: where the solve moved it, the design
        // analysed is not the one asked for, which is refused, not passed over.
        for (name, v) in set.iter().cloned() {
            let p = m.design.linkage().parse_param(&name).context("--set")?;
            let solved = b.design().get(p);
            if m.unknowns.contains(&p) && !poise_core::finite::same_to_round_off(solved, v) {
                let all: Vec<String> = m.unknowns.iter().map(|u| u.to_string()).collect();
                let unit = p.dimension().unit();
                bail!(
                    "--set {name}={v}: {p} is one of the unknowns of {source} ({}), which every analysis solves for \
                     balance, and the balanced design has {p} = {} {unit}; to analyse it at a value of your own, take it \
                     out of the project's `unknowns` (the workbench's Parameters panel ticks them)",
                    all.join(", "),
                    poise_core::limits::show_rounded(solved, 6)
                );
            }
        }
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
    /// The design a command started from (the balanced one, or as built).
    pub fn of(b: &Built) -> DesignOut {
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

/// `--units NAME=UNIT`: the unit of a table's column where its header gives none. Every command
/// that reads a table takes it, and every table is read through [`TableArgs::import`].
#[derive(Debug, Clone, Default, Args)]
pub struct TableArgs {
    /// The unit of a column whose header gives none: `NAME=UNIT`, the column's name (`F_i=N`,
    /// `"body mass=kg"`) or what it measures (`extension=mm`, `force=N`); comma-separated or
    /// repeated. A column whose header gives a unit keeps it (correct the header instead).
    #[arg(long = "units", value_name = "NAME=UNIT")]
    pub units: Vec<String>,
}

impl TableArgs {
    /// The units given, as the importer takes them.
    pub fn options(&self) -> Result<poise_core::io::import::ImportOptions> {
        let mut units = Vec::new();
        for spec in &self.units {
            for item in spec.split(',').map(str::trim) {
                let (name, unit) =
                    item.split_once('=')
                        .filter(|(n, u)| !n.trim().is_empty() && !u.trim().is_empty())
                        .ok_or_else(|| anyhow!("--units: `{item}` is not NAME=UNIT (e.g. `extension=mm`)"))?;
                if units.iter().any(|(n, _): &(String, String)| n == name.trim()) {
                    bail!("--units: `{}` is given twice; give each column's unit once", name.trim());
                }
                units.push((name.trim().to_string(), unit.trim().to_string()));
            }
        }
        Ok(poise_core::io::import::ImportOptions { units, ..Default::default() })
    }

    /// The table at `path`, with the units given.
    pub fn import(&self, path: &std::path::Path) -> Result<poise_core::io::import::Table> {
        poise_core::io::import::import_file(path, &self.options()?).map_err(units_hint)
    }
}

/// The core's error, with the command line's way to give a column's unit where the header has
/// none.
pub fn units_hint(e: poise_core::CoreError) -> anyhow::Error {
    match &e {
        poise_core::CoreError::NoUnit { column, example, .. } => {
            let unit = example.rsplit_once('(').map_or("mm", |(_, u)| u.trim_end_matches(')'));
            let given = format!("{column}={unit}");
            let given = if given.contains(char::is_whitespace) { format!("\"{given}\"") } else { given };
            anyhow!("{e}, or on the command line with `--units {given}`")
        }
        poise_core::CoreError::ChooseColumns { table: "tensile record", .. } => {
            anyhow!("{e} (on the command line: --columns TIME,EXTENSION,FORCE)")
        }
        poise_core::CoreError::ChooseColumns { .. } => {
            anyhow!("{e}; name the columns of yours with --columns KEY=NAME,… (e.g. phi1=phi_1_deg)")
        }
        _ => e.into(),
    }
}

/// The units a reader took where a header gives none, said in the text output.
pub fn say_units_assumed(assumed: &[poise_core::io::import::UnitAssumed]) {
    for u in assumed {
        say!("unit assumed: \"{}\" in {} ({}); say otherwise with --units", u.column, u.unit, u.why);
    }
}

/// What a tool that takes every spring as ideal says of a project's steel springs: `None` when
/// it has none.
pub fn ideal_note(coils: &[poise_core::coil::fit::SpringCoil], tool: &str) -> Option<String> {
    if coils.is_empty() {
        return None;
    }
    let springs: Vec<String> = coils.iter().map(|c| c.spring.to_string()).collect();
    let (what, takes) = if coils.len() == 1 {
        (format!("spring {} is a steel spring", springs[0]), "it as the ideal zero-free-length spring")
    } else {
        (format!("springs {} are steel springs", springs.join(", ")), "them as the ideal zero-free-length springs")
    };
    Some(format!(
        "{what} behind a wire and pulley; {tool} takes {takes} of the design's k (the energy check by \
         the steel springs' own law checks them)"
    ))
}
