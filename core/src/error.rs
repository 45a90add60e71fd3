//! Typed errors of the kernel. Every message names the problem.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum CoreError {
    #[error("`{0}` is not a parameter name (expected e.g. L2, m3, sx2, sy3, ax1, ay1, bx1, by1, k1 or g)")]
    BadParameterName(String),
    #[error("parameter `{name}` does not exist in this model ({why})")]
    NotInModel { name: String, why: String },
    #[error("parameter `{name}` must be a finite number, got {value}")]
    NotFinite { name: String, value: f64 },
    #[error("a linkage needs at least 2 links (the fixed world and one moving link), got {0}")]
    TooFewLinks(usize),
    #[error("a linkage may have at most {max} links, got {got}")]
    TooManyLinks { got: usize, max: usize },
    #[error("a model may have at most {max} springs, got {got}")]
    TooManySprings { got: usize, max: usize },
    #[error("spring {spring} joins links {from}-{to}: {why}")]
    BadSpring { spring: usize, from: usize, to: usize, why: String },
    #[error("`{0}` is listed twice as an unknown")]
    DuplicateUnknown(String),
    #[error("`{0}` is an unknown: it cannot also be given a value")]
    SetUnknown(String),
    #[error("no unknowns given: name the parameters to solve for")]
    NoUnknowns,
    /// No balanced, realisable design: the solver's diagnosis in words.
    #[error("{0}")]
    NotBalanced(String),
    #[error("an expression in {needed} variables was evaluated at {given} values")]
    Arity { needed: usize, given: usize },
    #[error("`{0}` is not a parameter of the current design")]
    MissingSymbol(String),
    #[error("project file: {0}")]
    Project(String),
    #[error("unknown example `{name}` (available: {available})")]
    UnknownExample { name: String, available: String },
    #[error("import: {0}")]
    Import(String),
    /// A column a reader needs has no unit in its header: never assumed without a word.
    #[error(
        "import: {origin}the {what} column \"{column}\" has no unit: give it in the header, e.g. \"{example}\" ({units})"
    )]
    NoUnit { origin: String, what: String, column: String, example: String, units: String },
    /// The reader could not tell which column is which: the caller names them (`table` says
    /// which reader: "tensile record" or "rig table").
    #[error("import: {detail}")]
    ChooseColumns { table: &'static str, detail: String },
    #[error("fit: {0}")]
    Fit(String),
    #[error("arm support: {0}")]
    Arm(String),
    #[error("`{name}` is not an arm-support parameter (expected one of {expected})")]
    BadArmParameter { name: String, expected: String },
    #[error("relations: {0}")]
    Relations(String),
    #[error("locus: {0}")]
    Locus(String),
    #[error("grow: {0}")]
    Grow(String),
    #[error("optimise: {0}")]
    Optimise(String),
    #[error("tolerance: {0}")]
    Tolerance(String),
    #[error("payload: {0}")]
    Payload(String),
    #[error("subdivision: {0}")]
    Subdivision(String),
    #[error("export: {0}")]
    Export(String),
    #[error("steel spring: {0}")]
    Coil(String),
    #[error("patient: {0}")]
    Patient(String),
    #[error(
        "{what}: {field} came out as {value}, not a finite number: an input is too large or too small for the computation"
    )]
    NonFinite { what: String, field: String, value: f64 },
    #[error("{name} = {value} is outside the plausible range for a {kind} ({range})")]
    Implausible { name: String, value: String, kind: String, range: String },
    #[error("I/O error on {path}: {message}")]
    Io { path: String, message: String },
}

pub type Result<T, E = CoreError> = std::result::Result<T, E>;
