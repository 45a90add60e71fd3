//! A catalogue of stock extension springs: read from a spring maker's table (CSV as exported,
//! through the same importer as the tensile exports: delimiters, decimal commas, units in the
//! header), and searched for the springs, alone or several in parallel, that realise a virtual
//! zero-free-length spring of rate k over an |AB| range behind a wire and pulley.
//!
//! Columns are found by name (the unit in the header converts them to SI): the part number
//! (`part`), the rate (`k` or `rate`, a rate unit such as N/mm), the initial tension
//! (`initial tension` or `F_i`), the free length (`free length` or `L_f`), the largest length
//! (`max length` or `L_max`) or load (`max load` or `F_max`), and optionally the wire diameter
//! (`d` or `wire`), the mean or outer coil diameter (`D`, `mean diameter`; `OD`, `outer
//! diameter`) and the `material`. A row that cannot be a spring is left out with its line and the
//! reason; a catalogue with none left is an error.
//!
//! Springs in parallel share the extension: n springs of rate k_s and initial tension F_i act as
//! one of rate n k_s and initial tension n F_i, so their zero-free-length range
//! [F_i/k_s, F_max/k_s] is each spring's own, and only the rate grows.

use std::io::Read;
use std::path::Path;

use serde::Serialize;

use super::{Rank, Wire};
use crate::error::{CoreError, Result};
use crate::io::import::{Field, ImportOptions, Quantity, Table, import_file, import_reader};

/// The sample catalogue bundled with Poise (a small stock range for the examples).
pub const SAMPLE: &str = include_str!("../../../assets/springs/sample-catalogue.csv");
/// The most springs in parallel a search considers.
pub const MAX_PARALLEL: u32 = 6;
/// The softest rate a row may give (1 mN/m: below it, no steel spring).
pub const MIN_RATE_N_PER_M: f64 = 1e-3;
/// Rows left out that are listed with their reason (the count is always complete).
pub const MAX_LISTED: usize = 100;

/// One stock spring, in SI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StockSpring {
    pub part: String,
    pub rate_n_per_m: f64,
    pub initial_tension_n: f64,
    pub free_length_m: f64,
    /// The largest static load (given, or from the largest length).
    pub max_load_n: f64,
    /// The longest length (given, or from the largest load).
    pub max_length_m: f64,
    pub wire_d_m: Option<f64>,
    pub mean_d_m: Option<f64>,
    /// The wire material named in the row, if any.
    pub material: Option<String>,
    /// The line of the file.
    pub line: usize,
}

/// A row left out, and why.
pub use crate::io::import::LeftOut;

/// A catalogue read from a table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Catalogue {
    pub springs: Vec<StockSpring>,
    /// The first [`MAX_LISTED`] rows left out.
    pub left_out: Vec<LeftOut>,
    /// How many rows were left out in all (unreadable rows included).
    pub left_out_count: usize,
    /// Where it came from, for messages.
    pub source: String,
}

const PART: Field = Field {
    what: "part number",
    names: &[
        "part",
        "part number",
        "part no",
        "item",
        "catalog number",
        "article",
        "artikel",
        "ref",
        "reference",
        "teil",
        "teilenummer",
        "teile nr",
        "artikelnummer",
        "artikel nr",
        "bestellnummer",
        "référence",
    ],
};
const RATE: Field = Field { what: "rate", names: &["k", "rate", "spring rate", "stiffness", "federrate", "r"] };
const INITIAL: Field = Field {
    what: "initial tension",
    names: &["initial tension", "f_i", "fi", "f0", "pretension", "vorspannkraft", "initial load"],
};
const FREE: Field =
    Field { what: "free length", names: &["free length", "l_f", "lf", "l0", "lo", "free length inside hooks"] };
const MAX_LENGTH: Field = Field {
    what: "max length",
    names: &["max length", "maximum length", "l_max", "lmax", "max extended length", "l_n", "ln"],
};
const MAX_LOAD: Field =
    Field { what: "max load", names: &["max load", "maximum load", "f_max", "fmax", "max force", "f_n", "fn"] };
const WIRE: Field = Field { what: "wire diameter", names: &["d", "wire", "wire diameter", "wire dia", "d_wire"] };
const MEAN: Field =
    Field { what: "mean coil diameter", names: &["D", "mean diameter", "mean coil diameter", "dm", "d_m", "d_mean"] };
const OUTER: Field =
    Field { what: "outer diameter", names: &["OD", "outer diameter", "outside diameter", "de", "d_e", "d_o"] };
const MATERIAL: Field = Field { what: "material", names: &["material", "werkstoff", "matériau", "wire material"] };

/// The longest free length a stock extension spring has (catalogues stop well below 1 m): a
/// row beyond it is in another unit.
pub const MAX_FREE_LENGTH_M: f64 = 2.0;
/// The most an extension spring is drawn out, as its max length over its free length.
pub const MAX_STRETCH_RATIO: f64 = 10.0;
/// The spring indices D/d coils are wound to (2 to 30; 4 to 12 is usual).
pub const INDEX_RANGE: [f64; 2] = [2.0, 30.0];

impl Catalogue {
    /// The bundled sample.
    pub fn sample() -> Result<Catalogue> {
        Catalogue::from_reader(SAMPLE.as_bytes(), "the sample catalogue", &[])
    }

    /// A catalogue file as a spring maker exports it; `wires` are a project's own wire
    /// materials (the bundled ones are always known).
    pub fn from_file(path: &Path, wires: &[Wire]) -> Result<Catalogue> {
        let mut t = import_file(path, &ImportOptions::default())?;
        t.source = path.display().to_string();
        Catalogue::from_table(&t, wires)
    }

    /// A catalogue from any reader; `source` names it in messages.
    pub fn from_reader<R: Read>(r: R, source: &str, wires: &[Wire]) -> Result<Catalogue> {
        let mut t = import_reader(r, &ImportOptions::default())?;
        t.source = source.to_string();
        Catalogue::from_table(&t, wires)
    }

    /// The springs of an imported table. A row naming a wire material that is neither bundled
    /// nor one of `wires` is left out (its mass and coils could not be computed).
    pub fn from_table(t: &Table, wires: &[Wire]) -> Result<Catalogue> {
        let origin = t.origin();
        let column = |f: &Field, want: Option<Quantity>| t.field(f, want);
        let need = |f: &Field, q: Quantity| t.need(f, q);
        let rate = need(&RATE, Quantity::Rate)?;
        let initial = need(&INITIAL, Quantity::Force)?;
        let free = need(&FREE, Quantity::Length)?;
        let max_length = column(&MAX_LENGTH, Some(Quantity::Length))?;
        let max_load = column(&MAX_LOAD, Some(Quantity::Force))?;
        if max_length.is_none() && max_load.is_none() {
            return Err(CoreError::Import(format!(
                "{origin}no max length or max load column: a stock spring needs one of them (`L_max` or `F_max`)"
            )));
        }
        let wire = column(&WIRE, Some(Quantity::Length))?;
        let mean = column(&MEAN, Some(Quantity::Length))?;
        let outer = column(&OUTER, Some(Quantity::Length))?;
        let material = column(&MATERIAL, None)?;
        let part = column(&PART, None)?;

        let cols = Columns { part, rate, initial, free, max_length, max_load, wire, mean, outer, material };
        let mut springs = Vec::new();
        let mut left_out: Vec<LeftOut> = t.skipped();
        let mut left_out_count = t.rows_skipped_count;
        let known: Vec<String> = wires.iter().cloned().chain(super::wires()).map(|w| w.name).collect();
        for r in 0..t.rows() {
            let line = t.line_of(r);
            let row = cols.row(t, r, line).and_then(|s| match &s.material {
                Some(m) if !known.contains(m) => Err(format!(
                    "its material `{m}` is not a known wire material ({}): its mass and coils cannot be computed; \
                     name one of those, or add the wire to the project's wire materials",
                    known.join(", ")
                )),
                _ => Ok(s),
            });
            match row {
                Ok(s) => springs.push(s),
                Err(reason) => {
                    left_out_count += 1;
                    left_out.push(LeftOut { line, reason });
                }
            }
        }
        left_out.sort_by_key(|l| l.line);
        left_out.truncate(MAX_LISTED);
        if springs.is_empty() {
            let first = left_out.first().map_or(String::new(), |l| format!(" (line {}: {})", l.line, l.reason));
            return Err(CoreError::Import(format!("{origin}no row of the catalogue is a usable spring{first}")));
        }
        Ok(Catalogue { springs, left_out, left_out_count, source: t.source.clone() })
    }
}

/// The columns a catalogue's fields come from.
#[derive(Clone, Copy)]
struct Columns {
    part: Option<usize>,
    rate: usize,
    initial: usize,
    free: usize,
    max_length: Option<usize>,
    max_load: Option<usize>,
    wire: Option<usize>,
    mean: Option<usize>,
    outer: Option<usize>,
    material: Option<usize>,
}

impl Columns {
    /// Row `r` (from file line `line`) as a spring, or why it is none.
    fn row(&self, t: &Table, r: usize, line: usize) -> std::result::Result<StockSpring, String> {
        let Columns { part, rate, initial, free, max_length, max_load, wire, mean, outer, material } = *self;
        // A cell that is not a number is named; an empty one reads as missing (NaN).
        let value = |i: usize, r: usize| -> std::result::Result<f64, String> {
            t.columns[i]
                .number(r)
                .map(|v| v.unwrap_or(f64::NAN))
                .map_err(|why| format!("its {}: {why}", t.columns[i].bare))
        };
        let text = |i: usize, r: usize| -> Option<String> { t.columns[i].label(r).map(|s| s.trim().to_string()) };
        let (k, f_i, l_f) = (value(rate, r)?, value(initial, r)?, value(free, r)?);
        let positive = |what: &str, v: f64, unit: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else if v.is_nan() {
                Err(format!("its {what} is empty or not a number"))
            } else {
                Err(format!("its {what} is {v} {unit}, not a positive number"))
            }
        };
        let k = positive("rate", k, "N/m")?;
        if k < MIN_RATE_N_PER_M {
            return Err(format!("its rate {k:e} N/m is below {MIN_RATE_N_PER_M} N/m: not a spring"));
        }
        let l_f = positive("free length", l_f, "m")?;
        if l_f > MAX_FREE_LENGTH_M {
            return Err(format!(
                "its free length {} mm is beyond any stock extension spring's ({} m at most): a length in another unit?",
                crate::limits::show_rounded(l_f * 1e3, 6),
                MAX_FREE_LENGTH_M
            ));
        }
        if f_i.is_nan() {
            return Err("its initial tension is empty or not a number".into());
        }
        if !(f_i.is_finite() && f_i >= 0.0) {
            return Err(format!("its initial tension is {f_i} N, not zero or more"));
        }
        let opt = |c: Option<usize>| -> std::result::Result<Option<f64>, String> { c.map(|i| value(i, r)).transpose() };
        let (max_load_n, max_length_m) = match (opt(max_load)?, opt(max_length)?) {
            (Some(f), _) if f.is_finite() => (f, l_f + (f - f_i) / k),
            (_, Some(l)) if l.is_finite() => (f_i + k * (l - l_f), l),
            _ => return Err("it has neither a max load nor a max length".into()),
        };
        if !(max_load_n.is_finite() && max_length_m.is_finite()) {
            return Err(format!("its max load and length are {max_load_n} N and {max_length_m} m"));
        }
        if max_length_m > MAX_STRETCH_RATIO * l_f {
            return Err(format!(
                "its max length {} mm is more than {MAX_STRETCH_RATIO} times its free length {} mm, beyond what an \
                 extension spring reaches: a length in another unit?",
                crate::limits::show_rounded(max_length_m * 1e3, 6),
                crate::limits::show_rounded(l_f * 1e3, 6)
            ));
        }
        if max_load_n <= f_i || max_length_m <= l_f {
            return Err(format!(
                "its max load {max_load_n:.4} N is not above its initial tension {f_i:.4} N (max length \
                 {:.2} mm, free length {:.2} mm)",
                max_length_m * 1e3,
                l_f * 1e3
            ));
        }
        let d = opt(wire)?.filter(|v| v.is_finite());
        let mean_d = match (opt(mean)?.filter(|v| v.is_finite()), opt(outer)?) {
            (Some(m), _) => Some(m),
            (None, Some(od)) if od.is_finite() => d.map(|d| od - d),
            _ => None,
        };
        if let Some(d) = d {
            if !(1e-5..=0.1).contains(&d) {
                return Err(format!("its wire diameter {} is not 0.01 to 100 mm", crate::units::prefixed(d, "m", 3)));
            }
            if let Some(m) = mean_d
                && !(m > d && m <= 1.0)
            {
                return Err(format!(
                    "its mean coil diameter {:.3} mm is not larger than its wire {:.3} mm (nor at most 1 m)",
                    m * 1e3,
                    d * 1e3
                ));
            }
            if let Some(m) = mean_d
                && !(INDEX_RANGE[0]..=INDEX_RANGE[1]).contains(&(m / d))
            {
                return Err(format!(
                    "its spring index D/d = {} ({:.3} mm over {:.3} mm wire) is not {} to {}, what a coil can be wound to: \
                     a diameter in another unit?",
                    crate::limits::show_rounded(m / d, 3),
                    m * 1e3,
                    d * 1e3,
                    INDEX_RANGE[0],
                    INDEX_RANGE[1]
                ));
            }
        }
        let part = part.and_then(|i| text(i, r)).unwrap_or_else(|| format!("line {line}"));
        Ok(StockSpring {
            part,
            rate_n_per_m: k,
            initial_tension_n: f_i,
            free_length_m: l_f,
            max_load_n,
            max_length_m,
            wire_d_m: d,
            mean_d_m: mean_d.filter(|_| d.is_some()),
            material: material.and_then(|i| text(i, r)),
            line,
        })
    }
}

/// What a catalogue search asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct StockRequest {
    /// The virtual spring's rate.
    pub k_n_per_m: f64,
    /// The |AB| range over the workspace.
    pub ab_range_m: [f64; 2],
    /// The most springs in parallel (1 to [`MAX_PARALLEL`]).
    pub max_parallel: u32,
    /// The largest load's share each spring may reach at the longest |AB|.
    pub max_utilisation: f64,
    /// Among springs as close in rate, the lighter or the shorter first.
    pub rank: Rank,
    /// The wire of rows that name none (for the mass).
    pub wire: Wire,
    /// A project's own wire materials.
    pub extra_wires: Vec<Wire>,
}

/// A stock spring, or n of them in parallel, for a request.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StockCandidate {
    pub part: String,
    pub line: usize,
    pub parallel: u32,
    /// Each spring's rate, and the group's.
    pub rate_each_n_per_m: f64,
    pub k_n_per_m: f64,
    /// (n k_s − k) / k.
    pub rate_error: f64,
    pub initial_tension_n: f64,
    pub free_length_m: f64,
    pub zero_force_length_m: f64,
    pub max_length_m: f64,
    pub max_load_n: f64,
    /// [F_i/k_s, F_max/k_s]: where the group is zero-free-length behind its wire.
    pub zfl_range_m: [f64; 2],
    /// Each spring's load at the longest |AB| over its largest.
    pub utilisation: f64,
    /// The group's wire mass, where the row gives d and D.
    pub mass_kg: Option<f64>,
    pub wire_d_m: Option<f64>,
    pub mean_d_m: Option<f64>,
    /// The active coils from the rate, d, D and the wire's G (N_a = G d⁴ / (8 D³ k_s)).
    pub active_coils: Option<f64>,
    pub material: String,
}

impl StockRequest {
    fn check(&self) -> Result<()> {
        let (k, [lo, hi]) = (self.k_n_per_m, self.ab_range_m);
        if !(k.is_finite() && k > 0.0) {
            return Err(CoreError::Coil(format!("the rate must be a positive number, got {k} N/m")));
        }
        if !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo <= hi) {
            return Err(CoreError::Coil(format!("the |AB| range must be 0 < LO ≤ HI, got {lo} to {hi} m")));
        }
        if !(1..=MAX_PARALLEL).contains(&self.max_parallel) {
            return Err(CoreError::Coil(format!(
                "springs in parallel must be 1 to {MAX_PARALLEL}, got {}",
                self.max_parallel
            )));
        }
        let u = self.max_utilisation;
        if !(u.is_finite() && u > 0.0 && u <= 1.0) {
            return Err(CoreError::Coil(format!("the largest utilisation must be above 0 and at most 1, got {u}")));
        }
        Ok(())
    }
}

/// The catalogue's springs that realise `req`, closest rate first: each spring, or n of the same
/// in parallel (n up to `req.max_parallel`, the n closest in rate), that is zero-free-length
/// over the whole |AB| range (F_i/k_s ≤ |AB|_min) and within the utilisation at |AB|_max.
/// Springs as close in rate (within 0.1 %) are ranked by `req.rank` (a spring without d and D
/// has no mass and comes after those with one).
pub fn search(cat: &Catalogue, req: &StockRequest) -> Result<Vec<StockCandidate>> {
    req.check()?;
    let (k, [lo, hi]) = (req.k_n_per_m, req.ab_range_m);
    let mut wire_of: Vec<(String, Option<Wire>)> = Vec::new();
    let mut out = Vec::new();
    for s in &cat.springs {
        let ks = s.rate_n_per_m;
        if s.initial_tension_n / ks > lo {
            continue;
        }
        let utilisation = ks * hi / s.max_load_n;
        if utilisation > req.max_utilisation {
            continue;
        }
        // The count of springs whose rate is closest to k.
        let n = ((k / ks).round() as u32).clamp(1, req.max_parallel);
        let material = s.material.clone().unwrap_or_else(|| req.wire.name.clone());
        let wire = match wire_of.iter().find(|(n, _)| *n == material) {
            Some((_, w)) => w.clone(),
            None => {
                let w = if material == req.wire.name {
                    Some(req.wire.clone())
                } else {
                    Wire::find(&material, &req.extra_wires).ok()
                };
                wire_of.push((material.clone(), w.clone()));
                w
            }
        };
        let (active, mass) = match (s.wire_d_m, s.mean_d_m, wire.as_ref()) {
            (Some(d), Some(dm), Some(w)) => {
                let na = w.shear_modulus_pa * d.powi(4) / (8.0 * dm.powi(3) * ks);
                let pi = std::f64::consts::PI;
                (Some(na), Some(n as f64 * w.density_kg_m3 * pi * d * d / 4.0 * pi * dm * (na + 2.0)))
            }
            _ => (None, None),
        };
        out.push(StockCandidate {
            part: s.part.clone(),
            line: s.line,
            parallel: n,
            rate_each_n_per_m: ks,
            k_n_per_m: n as f64 * ks,
            rate_error: (n as f64 * ks - k) / k,
            initial_tension_n: s.initial_tension_n,
            free_length_m: s.free_length_m,
            zero_force_length_m: s.free_length_m - s.initial_tension_n / ks,
            max_length_m: s.max_length_m,
            max_load_n: s.max_load_n,
            zfl_range_m: [s.initial_tension_n / ks, s.max_load_n / ks],
            utilisation,
            mass_kg: mass,
            wire_d_m: s.wire_d_m,
            mean_d_m: s.mean_d_m,
            active_coils: active,
            material,
        });
    }
    // Rate first, in steps of 0.1 %; then the rank; then the part.
    let bucket = |c: &StockCandidate| (c.rate_error.abs() * 1e3).floor();
    let key = |c: &StockCandidate| match req.rank {
        Rank::Mass => c.mass_kg.unwrap_or(f64::INFINITY),
        Rank::Length => c.free_length_m,
    };
    out.sort_by(|a, b| {
        bucket(a)
            .total_cmp(&bucket(b))
            .then(key(a).total_cmp(&key(b)))
            .then(a.parallel.cmp(&b.parallel))
            .then(a.part.cmp(&b.part))
    });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request(k: f64, ab: [f64; 2]) -> StockRequest {
        StockRequest {
            k_n_per_m: k,
            ab_range_m: ab,
            max_parallel: 4,
            max_utilisation: 1.0,
            rank: Rank::Mass,
            wire: Wire::find("music-wire", &[]).unwrap(),
            extra_wires: Vec::new(),
        }
    }

    #[test]
    fn a_catalogue_reads_in_si_and_says_which_rows_it_left_out() {
        let csv = "Part;k (N/mm);F_i (N);L_f (mm);F_max (N);d (mm);OD (mm);material\n\
                   A1;0,5;2;40;60;1,0;10;music-wire\n\
                   A2;-1;2;40;60;1,0;10;music-wire\n\
                   A3;0,5;2;40;1;1,0;10;music-wire\n\
                   A4;0,5;2;40;60;1,0;0,8;music-wire\n";
        let c = Catalogue::from_reader(csv.as_bytes(), "t", &[]).unwrap();
        assert_eq!(c.springs.len(), 1);
        let s = &c.springs[0];
        assert_eq!(s.part, "A1");
        assert!((s.rate_n_per_m - 500.0).abs() < 1e-9 && (s.free_length_m - 0.04).abs() < 1e-12);
        assert!((s.max_length_m - (0.04 + 58.0 / 500.0)).abs() < 1e-12);
        assert!((s.mean_d_m.unwrap() - 0.009).abs() < 1e-12);
        assert_eq!(c.left_out_count, 3);
        assert_eq!(c.left_out.iter().map(|l| l.line).collect::<Vec<_>>(), vec![3, 4, 5]);
        assert!(c.left_out[0].reason.contains("rate"), "{:?}", c.left_out);
        assert!(c.left_out[1].reason.contains("max load"), "{:?}", c.left_out);
        assert!(c.left_out[2].reason.contains("mean coil diameter"), "{:?}", c.left_out);
        // A column without its unit, and a table without a rate, are refused by name.
        let e = Catalogue::from_reader("part,k,F_i (N),L_f (mm),F_max (N)\nA,1,1,1,2\n".as_bytes(), "t", &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("rate column \"k\" has no unit"), "{e}");
        let e = Catalogue::from_reader("part,F_i (N),L_f (mm),F_max (N)\nA,1,1,2\n".as_bytes(), "t", &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("no rate column"), "{e}");
        let e = Catalogue::from_reader("part,k (N/mm),F_i (N),L_f (mm),F_max (N)\nA,-1,1,1,2\n".as_bytes(), "t", &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("no row") && e.contains("line 2"), "{e}");
    }

    #[test]
    fn the_search_puts_springs_in_parallel_where_one_is_too_weak() {
        let c = Catalogue::sample().unwrap();
        assert!(c.springs.len() >= 20 && c.left_out_count == 0, "{:?}", c.left_out);
        let req = request(320.0, [0.05, 0.2]);
        let found = search(&c, &req).unwrap();
        assert!(!found.is_empty());
        for f in &found {
            // Every candidate is what it says, by the definitions.
            assert!(f.zfl_range_m[0] <= 0.05 + 1e-15 && f.utilisation <= 1.0);
            assert!((f.k_n_per_m - f.parallel as f64 * f.rate_each_n_per_m).abs() < 1e-9);
            assert!((f.rate_error - (f.k_n_per_m - 320.0) / 320.0).abs() < 1e-12);
            assert!((f.utilisation - f.rate_each_n_per_m * 0.2 / f.max_load_n).abs() < 1e-12);
        }
        // Closest rate first.
        assert!(
            found.windows(2).all(|w| (w[0].rate_error.abs() * 1e3).floor() <= (w[1].rate_error.abs() * 1e3).floor())
        );
        // A rate above every stock spring's needs several.
        let strong = search(&c, &request(4000.0, [0.02, 0.05])).unwrap();
        assert!(strong.first().is_some_and(|f| f.parallel > 1), "{:?}", strong.first());
        assert!(search(&c, &StockRequest { max_parallel: 0, ..req.clone() }).is_err());
        assert!(search(&c, &request(320.0, [0.0, 0.2])).is_err());
    }
}
