//! A table of people against one arm-support frame: per person the adjustment that balances
//! them and whether it lies within travel, the share covered, the ranges needed, and who is not
//! covered and why (issue 26). Each person is [`super::patient::adjust`]ed on its own, on all
//! cores.
//!
//! The table is read by the same importer as the tensile exports (`io::import`): a CSV with a
//! header naming `id`, `sex`, `body mass (kg)`, and optionally `upper arm (mm)`, `forearm (mm)`,
//! `hand (mm)`, `upper arm mass (kg)`, `forearm mass (kg)`, `hand mass (kg)` and `mass factor`.
//! A length or mass column without its unit is refused by name; a row that is not a person (a
//! sex that is neither, a body mass out of range, …) is left out with its line and the reason.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use super::design::ArmDesign;
use super::patient::{AdjustPair, DeviceMass, Patient, Sex, adjust, arm_of, segments};
use crate::error::{CoreError, Result};
use crate::io::import::{Field, ImportOptions, Quantity, Table, UnitAssumed, import_file, import_reader};

/// Most rows a cohort's result lists as left out (the count is kept).
pub const MAX_LISTED: usize = 200;

const ID: Field = Field {
    what: "id",
    names: &["id", "patient", "subject", "name", "code", "nr", "proband", "patient id", "patienten nr"],
};
const SEX: Field = Field { what: "sex", names: &["sex", "gender", "geschlecht", "sexe", "sexo"] };
const BODY_MASS: Field = Field {
    what: "body mass",
    names: &[
        "body mass",
        "mass",
        "weight",
        "body weight",
        "body_mass",
        "bm",
        "gewicht",
        "körpergewicht",
        "masse",
        "körpermasse",
        "poids",
        "peso",
    ],
};
const LENGTHS: [Field; 3] = [
    Field {
        what: "upper arm",
        names: &[
            "upper arm",
            "upper arm length",
            "upper_arm",
            "upperarm",
            "oberarm",
            "oberarmlänge",
            "oberarm länge",
            "bras",
        ],
    },
    Field {
        what: "forearm",
        names: &[
            "forearm",
            "forearm length",
            "lower arm",
            "fore arm",
            "unterarm",
            "unterarmlänge",
            "unterarm länge",
            "avant bras",
        ],
    },
    Field { what: "hand", names: &["hand", "hand length", "handlänge", "hand länge", "main"] },
];
const MASSES: [Field; 3] = [
    Field { what: "upper arm mass", names: &["upper arm mass", "upper_arm_mass", "upperarm mass"] },
    Field { what: "forearm mass", names: &["forearm mass", "forearm_mass", "lower arm mass"] },
    Field { what: "hand mass", names: &["hand mass", "hand_mass"] },
];
const FACTOR: Field = Field { what: "mass factor", names: &["mass factor", "mass_factor", "factor"] };

/// A row of the table that is not a person, and why.
pub use crate::io::import::LeftOut;

/// The people of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct Cohort {
    /// Each with the table's line it came from.
    pub patients: Vec<(usize, Patient)>,
    pub left_out: Vec<LeftOut>,
    pub left_out_count: usize,
    pub source: String,
    /// What the table has that is not read (a column of another name, an id given twice).
    pub notes: Vec<String>,
    /// The units taken for columns whose header gives none, where only one is plausible.
    pub units_assumed: Vec<UnitAssumed>,
}

/// The units of the mass and length columns whose header gives none, where the magnitudes leave
/// no doubt: every value within a person's range in exactly one of the units (body mass 5–300 kg,
/// a segment's length in [`Segment::length_range_m`], a segment's mass 0.05–20 kg). Each is set
/// on the column and said.
fn assume_units(t: &mut Table) -> Vec<UnitAssumed> {
    use crate::arm::patient::Segment;
    let ranges: [(&Field, &[&str], [f64; 2]); 7] = [
        (&BODY_MASS, &["kg", "g"], [5.0, 300.0]),
        (&LENGTHS[0], &["mm", "cm", "m"], Segment::UpperArm.length_range_m()),
        (&LENGTHS[1], &["mm", "cm", "m"], Segment::Forearm.length_range_m()),
        (&LENGTHS[2], &["mm", "cm", "m"], Segment::Hand.length_range_m()),
        (&MASSES[0], &["kg", "g"], [0.05, 20.0]),
        (&MASSES[1], &["kg", "g"], [0.05, 20.0]),
        (&MASSES[2], &["kg", "g"], [0.05, 20.0]),
    ];
    let mut out = Vec::new();
    for (field, units, [lo, hi]) in ranges {
        let Ok(Some(i)) = t.field(field, None) else { continue };
        let c = &t.columns[i];
        if c.unit.is_some() || c.unit_written.is_some() {
            continue;
        }
        let values: Vec<f64> = c.values.iter().copied().filter(|v| v.is_finite()).collect();
        if values.is_empty() {
            continue;
        }
        let fits: Vec<crate::io::import::Unit> = units
            .iter()
            .filter_map(|u| crate::io::import::parse_unit(u))
            .filter(|u| values.iter().all(|v| (lo..=hi).contains(&(v * u.to_si))))
            .collect();
        if let [unit] = fits.as_slice() {
            out.push(UnitAssumed {
                column: c.name.clone(),
                unit: unit.symbol.clone(),
                why: format!(
                    "the header gives no unit, and only {} puts every {} in a person's range",
                    unit.symbol, field.what
                ),
            });
            t.columns[i].set_unit(unit.clone());
        }
    }
    out
}

impl Cohort {
    pub fn from_file(path: &Path) -> Result<Cohort> {
        let mut t = import_file(path, &ImportOptions::default())?;
        t.source = path.display().to_string();
        Cohort::from_table(&t)
    }

    pub fn from_reader<R: Read>(r: R, source: &str) -> Result<Cohort> {
        let mut t = import_reader(r, &ImportOptions::default())?;
        t.source = source.to_string();
        Cohort::from_table(&t)
    }

    /// The people of an imported table.
    pub fn from_table(t: &Table) -> Result<Cohort> {
        // Where a mass or length column gives no unit and only one unit puts every value in the
        // human range, that unit is taken and said (`units_assumed`); otherwise it is refused.
        let mut owned = t.clone();
        let units_assumed = assume_units(&mut owned);
        let t = &owned;
        let all =
            [&ID, &SEX, &BODY_MASS, &LENGTHS[0], &LENGTHS[1], &LENGTHS[2], &MASSES[0], &MASSES[1], &MASSES[2], &FACTOR];
        // A field that two columns name is ambiguous: refused, with both.
        for f in all {
            t.field(f, None)?;
        }
        let mut notes: Vec<String> = t
            .columns
            .iter()
            .filter(|c| !all.iter().any(|f| f.matches(c)))
            .map(|c| format!("column \"{}\" is not read (not a column of a patient table)", c.name))
            .collect();
        let id = t.field(&ID, None)?;
        let sex = t.field(&SEX, None)?.ok_or_else(|| {
            CoreError::Import(format!(
                "{}no sex column (named `sex`); the columns are {}",
                t.origin(),
                t.describe_columns()
            ))
        })?;
        let mass = t.need(&BODY_MASS, Quantity::Mass)?;
        let lengths = [
            t.field(&LENGTHS[0], Some(Quantity::Length))?,
            t.field(&LENGTHS[1], Some(Quantity::Length))?,
            t.field(&LENGTHS[2], Some(Quantity::Length))?,
        ];
        let masses = [
            t.field(&MASSES[0], Some(Quantity::Mass))?,
            t.field(&MASSES[1], Some(Quantity::Mass))?,
            t.field(&MASSES[2], Some(Quantity::Mass))?,
        ];
        let factor = t.field(&FACTOR, None)?;
        // An optional cell may be empty; one that is not a number is named with its column.
        let cell = |f: &Field, c: usize, r: usize| -> std::result::Result<Option<f64>, String> {
            t.columns[c].number(r).map_err(|why| format!("{}: {why}", f.what))
        };
        let mut patients = Vec::new();
        let mut left_out: Vec<LeftOut> = t.skipped();
        let mut left_out_count = t.rows_skipped_count;
        for r in 0..t.rows() {
            let line = t.line_of(r);
            let row = (|| -> std::result::Result<Patient, String> {
                let s = t.columns[sex].label(r).ok_or("no sex given")?;
                let s: Sex = s.parse().map_err(|e: CoreError| e.to_string())?;
                let m = cell(&BODY_MASS, mass, r)?.ok_or("no body mass given")?;
                let mut lengths_m = [None; 3];
                let mut masses_kg = [None; 3];
                for k in 0..3 {
                    if let Some(c) = lengths[k] {
                        lengths_m[k] = cell(&LENGTHS[k], c, r)?;
                    }
                    if let Some(c) = masses[k] {
                        masses_kg[k] = cell(&MASSES[k], c, r)?;
                    }
                }
                let p = Patient {
                    id: id.and_then(|c| t.columns[c].label(r)).unwrap_or_else(|| format!("line {line}")),
                    sex: s,
                    body_mass_kg: m,
                    lengths_m,
                    masses_kg,
                    mass_factor: match factor {
                        Some(c) => cell(&FACTOR, c, r)?.unwrap_or(1.0),
                        None => 1.0,
                    },
                };
                p.validate().map_err(|e| e.to_string())?;
                Ok(p)
            })();
            match row {
                Ok(p) => patients.push((line, p)),
                Err(reason) => {
                    left_out_count += 1;
                    left_out.push(LeftOut { line, reason });
                }
            }
        }
        let mut seen = std::collections::BTreeMap::new();
        for (line, p) in &patients {
            if let Some(first) = seen.insert(p.id.clone(), *line) {
                notes.push(format!("id `{}` is given on lines {first} and {line}", p.id));
            }
        }
        left_out.sort_by_key(|l| l.line);
        left_out.truncate(MAX_LISTED);
        if patients.is_empty() {
            let first = left_out.first().map_or(String::new(), |l| format!(" (line {}: {})", l.line, l.reason));
            return Err(CoreError::Import(format!("{}no row of the table is a patient{first}", t.origin())));
        }
        Ok(Cohort { patients, left_out, left_out_count, source: t.source.clone(), notes, units_assumed })
    }
}

/// One person of a cohort on the frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CohortRow {
    pub id: String,
    pub line: usize,
    pub body_mass_kg: f64,
    /// d and b (or c), SI; absent where no adjustment balances the person.
    #[serde(flatten)]
    pub adjustment: BTreeMap<String, f64>,
    pub covered: bool,
    /// Which limit the adjustment passes, or why there is none (`null` where covered).
    pub reason: Option<String>,
}

/// A cohort against one frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CohortReport {
    pub patients: usize,
    pub covered: usize,
    pub share_covered: f64,
    /// The range of each adjustment the people need (`null` where none could be adjusted).
    pub needed: BTreeMap<String, Option<[f64; 2]>>,
    pub travel: BTreeMap<String, [f64; 2]>,
    pub rows: Vec<CohortRow>,
    pub left_out: Vec<LeftOut>,
    pub left_out_count: usize,
    /// What the table has that is not read.
    pub notes: Vec<String>,
    /// The units taken for columns whose header gives none ([`Cohort::units_assumed`]).
    pub units_assumed: Vec<UnitAssumed>,
}

/// Every person of `cohort` on `frame` with the device's parts `device`, adjusted by `pair`
/// within `travel` (SI, in the pair's order), in parallel.
pub fn check(
    frame: &ArmDesign,
    device: &[DeviceMass],
    cohort: &Cohort,
    pair: AdjustPair,
    travel: &[[f64; 2]; 2],
) -> Result<CohortReport> {
    for d in device {
        d.validate()?;
    }
    let names = pair.names();
    let rows: Vec<CohortRow> = cohort
        .patients
        .par_iter()
        .map(|(line, p)| {
            let fitted = segments(p).and_then(|s| adjust(frame, &arm_of(&s, device), pair, travel));
            let (adjustment, covered, reason) = match fitted {
                Ok(f) => (
                    names.iter().map(|n| n.to_string()).zip(f.adjustment).collect(),
                    f.within_travel,
                    (!f.reasons.is_empty()).then(|| f.reasons.join("; ")),
                ),
                Err(e) => (BTreeMap::new(), false, Some(e.to_string())),
            };
            CohortRow { id: p.id.clone(), line: *line, body_mass_kg: p.body_mass_kg, adjustment, covered, reason }
        })
        .collect();
    let covered = rows.iter().filter(|r| r.covered).count();
    let needed = names
        .iter()
        .map(|n| {
            let range = rows
                .iter()
                .filter_map(|r| r.adjustment.get(*n).copied())
                .fold(None, |acc: Option<[f64; 2]>, v| Some(acc.map_or([v, v], |[lo, hi]| [lo.min(v), hi.max(v)])));
            (n.to_string(), range)
        })
        .collect();
    let report = CohortReport {
        patients: rows.len(),
        covered,
        share_covered: covered as f64 / rows.len().max(1) as f64,
        needed,
        travel: names.iter().map(|n| n.to_string()).zip(*travel).collect(),
        rows,
        left_out: cohort.left_out.clone(),
        left_out_count: cohort.left_out_count,
        notes: cohort.notes.clone(),
        units_assumed: cohort.units_assumed.clone(),
    };
    crate::finite::check(&report, "cohort")?;
    Ok(report)
}
