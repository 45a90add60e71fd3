//! A tensile record of a band: its geometry, the columns chosen from an imported table, and
//! its segments (loading, unloading, holds) and cycles.

use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result};
use crate::io::import::{LeftOut, Quantity, Table, UnitAssumed};

/// The band as tested: unloaded length, cross-section and strands (a looped band is two).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandGeometry {
    pub length0_m: f64,
    pub area_m2: f64,
    pub strands: u32,
}

/// The unloaded lengths of a band or tensile specimen (m): 1 mm to 2 m.
pub const LENGTH0_RANGE_M: [f64; 2] = [1e-3, 2.0];
/// Its cross-sections (m²): 0.001 mm² to 100 cm².
pub const AREA_RANGE_M2: [f64; 2] = [1e-9, 1e-2];

impl BandGeometry {
    /// A band or specimen someone can hold: the unloaded length between 1 mm and 2 m, the
    /// cross-section between 0.001 mm² and 100 cm² (a thread of latex to a slab of VHB), the
    /// strands between 1 and 10 000. A length of 80 "m" is refused with the millimetres it
    /// probably meant.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: &str, v: f64, range: &str, hint: String| {
            CoreError::Fit(format!("{what} {} is not a band's ({range}){hint}", crate::limits::show(v)))
        };
        if !(self.length0_m.is_finite() && (LENGTH0_RANGE_M[0]..=LENGTH0_RANGE_M[1]).contains(&self.length0_m)) {
            let hint = if (1.0..=2000.0).contains(&self.length0_m) {
                format!(": in metres, {} mm is {}", self.length0_m, self.length0_m / 1e3)
            } else {
                String::new()
            };
            return Err(bad("the unloaded length", self.length0_m, "1 mm to 2 m, in m", hint));
        }
        if !(self.area_m2.is_finite() && (AREA_RANGE_M2[0]..=AREA_RANGE_M2[1]).contains(&self.area_m2)) {
            let hint = if (1e-3..=1e4).contains(&self.area_m2) {
                format!(": in m², {} mm² is {}", self.area_m2, self.area_m2 / 1e6)
            } else {
                String::new()
            };
            return Err(bad("the cross-section", self.area_m2, "0.001 mm² to 100 cm², in m²", hint));
        }
        if !(1..=10_000).contains(&self.strands) {
            return Err(CoreError::Fit(format!("the number of strands must be 1 to 10000, got {}", self.strands)));
        }
        Ok(())
    }
}

/// A tensile test: time, band length and force, SI.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TensileRecord {
    pub time_s: Vec<f64>,
    /// Band length L (m): L0 + ΔL for extension columns.
    pub length_m: Vec<f64>,
    pub force_n: Vec<f64>,
}

/// Which columns hold time, extension (or length or strain) and force: names or 0-based indices.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ColumnChoice {
    pub time: Option<String>,
    pub extension: Option<String>,
    pub force: Option<String>,
}

/// The largest stretch any elastomer survives: the most extensible common rubbers break at
/// about 1000 % elongation (Smooth-On, Dragon Skin 10 technical bulletin: 1000 %; Ecoflex 00-30:
/// 900 %; natural rubber gum about 700 %), a stretch λ of 11. A record beyond it is a wrong unit
/// or a wrong unloaded length, never a band.
pub const MAX_STRETCH: f64 = 11.0;
/// A band cannot be pushed shorter than about half its length (it buckles and goes slack):
/// a record below it is a wrong unit or unloaded length too.
pub const MIN_STRETCH: f64 = 0.5;
/// An extension column without a unit is taken in the one unit of m, cm, mm and in that keeps the
/// record's largest stretch within what a rubber band reaches before it breaks (natural rubber's
/// 700 % elongation at break, λ = 8), where only one does.
pub const INFERRED_STRETCH: f64 = 8.0;

/// A tensile record read from a table: the record, the rows left out (the table's lines that are
/// no row and the rows without a time, an extension and a force), and the units taken where the
/// header gives none.
#[derive(Debug, Clone, PartialEq)]
pub struct TensileRead {
    pub record: TensileRecord,
    /// The first [`crate::io::import::MAX_LISTED_SKIPS`] rows left out, by line.
    pub left_out: Vec<LeftOut>,
    pub left_out_count: usize,
    pub units_assumed: Vec<UnitAssumed>,
}

/// The column of a role: chosen, or the one column of the first quantity in `qs` the table has
/// (two such columns are refused: which one is meant is the user's choice).
fn pick(t: &Table, sel: &Option<String>, qs: &[Quantity], what: &str) -> Result<usize> {
    if let Some(s) = sel {
        return t.column(s);
    }
    let Some(all) = qs.iter().map(|q| t.find_all(*q)).find(|a| !a.is_empty()) else {
        return Err(CoreError::ChooseColumns {
            table: "tensile record",
            detail: format!(
                "{}no {what} column recognised among the columns {}; choose the time, extension and force columns by name or index",
                t.origin(),
                t.describe_columns()
            ),
        });
    };
    if all.len() > 1 {
        let names: Vec<&str> = all.iter().map(|&i| t.columns[i].name.as_str()).collect();
        return Err(CoreError::ChooseColumns {
            table: "tensile record",
            detail: format!(
                "{}two {what} columns, \"{}\": choose the time, extension and force columns by name or index",
                t.origin(),
                names.join("\", \"")
            ),
        });
    }
    Ok(all[0])
}

/// The factor to SI of an extension (or length, or strain) column without a unit, where exactly
/// one of the candidate units keeps the record's stretch within what a band reaches; `None`
/// where none or several do.
fn infer_extension(values: &[f64], quantity: Quantity, length0_m: f64) -> Option<(&'static str, f64)> {
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let stretch = |v: f64, f: f64| match quantity {
        Quantity::Length => v * f / length0_m,
        Quantity::Strain => 1.0 + v * f,
        _ => 1.0 + v * f / length0_m,
    };
    let candidates: &[(&str, f64)] = match quantity {
        Quantity::Strain => &[("fraction", 1.0), ("%", 1e-2)],
        _ => &[("m", 1.0), ("cm", 1e-2), ("mm", 1e-3), ("in", 0.0254)],
    };
    let fits: Vec<(&'static str, f64)> = candidates
        .iter()
        .copied()
        .filter(|(_, f)| {
            let (a, b) = (stretch(lo, *f), stretch(hi, *f));
            a >= MIN_STRETCH && b <= INFERRED_STRETCH && b > 1.0
        })
        .collect();
    (fits.len() == 1).then(|| fits[0])
}

impl TensileRecord {
    /// The record from an imported table, recognising columns by unit and name unless chosen.
    pub fn from_table(t: &Table, choice: &ColumnChoice, length0_m: f64) -> Result<TensileRecord> {
        Ok(TensileRecord::read(t, choice, length0_m)?.record)
    }

    /// [`TensileRecord::from_table`] with the rows left out and the units assumed. A force
    /// column without a unit is refused; an extension column without one takes the unit its
    /// magnitudes leave no doubt about (said in `units_assumed`) or is refused; a time column
    /// without one is in seconds (said too). A record stretched beyond [`MAX_STRETCH`] or below
    /// [`MIN_STRETCH`] is refused.
    pub fn read(t: &Table, choice: &ColumnChoice, length0_m: f64) -> Result<TensileRead> {
        let ti = pick(t, &choice.time, &[Quantity::Time], "time")?;
        let xi = pick(t, &choice.extension, &[Quantity::Extension, Quantity::Length, Quantity::Strain], "extension")?;
        let fi = pick(t, &choice.force, &[Quantity::Force], "force")?;
        if ti == xi || xi == fi || ti == fi {
            return Err(CoreError::Import(format!(
                "{}time, extension and force must be three different columns (columns {})",
                t.origin(),
                t.describe_columns()
            )));
        }
        let mut units_assumed = Vec::new();
        let (tc, xc) = (&t.columns[ti], &t.columns[xi]);
        if tc.unit.is_some() || tc.unit_written.is_some() {
            t.check_unit(ti, "time", Quantity::Time)?;
        } else {
            units_assumed.push(UnitAssumed {
                column: tc.name.clone(),
                unit: "s".into(),
                why: "a time column without a unit is in seconds, as tensile testers write it".into(),
            });
        }
        t.check_unit(fi, "force", Quantity::Force)?;
        // The extension: a length, or a strain.
        let quantity = match &xc.unit {
            Some(u) if u.quantity == Quantity::Strain => Quantity::Strain,
            _ if xc.quantity == Quantity::Strain => Quantity::Strain,
            _ if xc.quantity == Quantity::Length => Quantity::Length,
            _ => Quantity::Extension,
        };
        let mut x_factor = 1.0;
        if xc.unit.is_some() || xc.unit_written.is_some() {
            t.check_unit(
                xi,
                "extension",
                if quantity == Quantity::Strain { Quantity::Strain } else { Quantity::Extension },
            )?;
        } else {
            match infer_extension(&xc.values, quantity, length0_m) {
                Some((unit, f)) => {
                    x_factor = f;
                    units_assumed.push(UnitAssumed {
                        column: xc.name.clone(),
                        unit: unit.into(),
                        why: format!(
                            "the header gives no unit, and only {unit} keeps the record's stretch within what a band reaches \
                             ({MIN_STRETCH} to {INFERRED_STRETCH}) on an unloaded length of {} mm",
                            crate::limits::show_rounded(length0_m * 1e3, 6)
                        ),
                    });
                }
                None => {
                    return Err(CoreError::NoUnit {
                        origin: t.origin(),
                        what: quantity.name().to_string(),
                        column: xc.name.clone(),
                        example: format!("{} ({})", xc.bare, if quantity == Quantity::Strain { "%" } else { "mm" }),
                        units: if quantity == Quantity::Strain { "%, mm/mm".into() } else { "m, cm, mm, in".into() },
                    });
                }
            }
        }
        let mut rec = TensileRecord::default();
        let mut left_out = t.skipped();
        let mut left_out_count = t.rows_skipped_count;
        for r in 0..t.rows() {
            let mut cells = [0.0; 3];
            let mut why = None;
            for (k, (c, what)) in [(ti, "time"), (xi, "extension"), (fi, "force")].into_iter().enumerate() {
                match t.columns[c].number(r) {
                    Ok(Some(v)) => cells[k] = v,
                    Ok(None) => {
                        why = why.or(Some(format!("no {what} (the cell of \"{}\" is empty)", t.columns[c].name)))
                    }
                    Err(e) => why = why.or(Some(format!("{what} column \"{}\": {e}", t.columns[c].name))),
                }
            }
            if let Some(reason) = why {
                left_out_count += 1;
                if left_out.len() < crate::io::import::MAX_LISTED_SKIPS {
                    left_out.push(LeftOut { line: t.line_of(r), reason });
                }
                continue;
            }
            let x = cells[1] * x_factor;
            let length = match quantity {
                Quantity::Length => x,
                Quantity::Strain => length0_m * (1.0 + x),
                _ => length0_m + x,
            };
            rec.time_s.push(cells[0]);
            rec.length_m.push(length);
            rec.force_n.push(cells[2]);
        }
        left_out.sort_by_key(|l| l.line);
        if rec.time_s.len() < 3 {
            return Err(CoreError::Import(format!(
                "{}only {} complete data rows (of {}) in the columns {}, {} and {}: too few for a tensile record",
                t.origin(),
                rec.time_s.len(),
                t.rows(),
                t.columns[ti].name,
                xc.name,
                t.columns[fi].name
            )));
        }
        rec.check_stretch(length0_m, &xc.name)?;
        Ok(TensileRead { record: rec, left_out, left_out_count, units_assumed })
    }

    /// The record's stretch lies within what a band can take ([`MIN_STRETCH`] to [`MAX_STRETCH`]).
    pub fn check_stretch(&self, length0_m: f64, column: &str) -> Result<()> {
        let (lo, hi) = self
            .length_m
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), l| (a.min(*l / length0_m), b.max(*l / length0_m)));
        let l0 = crate::limits::show_rounded(length0_m * 1e3, 6);
        if hi > MAX_STRETCH {
            return Err(CoreError::Import(format!(
                "a stretch of {} (the column \"{column}\" on an unloaded length of {l0} mm) is beyond what any \
                 elastomer survives: the most extensible rubbers break near a stretch of {MAX_STRETCH} (1000 % \
                 elongation, Smooth-On Dragon Skin 10); check the column's unit and the unloaded length",
                crate::limits::show_rounded(hi, 4)
            )));
        }
        if lo < MIN_STRETCH {
            return Err(CoreError::Import(format!(
                "a stretch of {} (the column \"{column}\" on an unloaded length of {l0} mm) is below {MIN_STRETCH}: a band \
                 cannot be pushed to less than half its length; check the column's unit and the unloaded length",
                crate::limits::show_rounded(lo, 4)
            )));
        }
        Ok(())
    }

    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    pub fn stretch(&self, length0_m: f64) -> Vec<f64> {
        self.length_m.iter().map(|l| l / length0_m).collect()
    }
}

/// A monotone part of the record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentKind {
    Loading,
    Unloading,
    /// Extension held (stress relaxation).
    Hold,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Segment {
    pub kind: SegmentKind,
    /// Sample range `start..end`.
    pub start: usize,
    pub end: usize,
    /// 1-based cycle number.
    pub cycle: usize,
}

/// Splits the record into loading, unloading and hold segments and numbers the cycles (a cycle
/// starts with each loading segment). Robust to noise (smoothing and a dead band) and to holds.
pub fn segment(rec: &TensileRecord) -> Vec<Segment> {
    let n = rec.len();
    if n < 3 {
        return Vec::new();
    }
    let x = &rec.length_m;
    let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let range = (hi - lo).max(1e-12);
    // Moving average over ~0.5 % of the record (at least 5 samples).
    let w = (n / 200).max(5);
    let mut prefix = vec![0.0; n + 1];
    for i in 0..n {
        prefix[i + 1] = prefix[i] + x[i];
    }
    let smooth: Vec<f64> = (0..n)
        .map(|i| {
            let a = i.saturating_sub(w / 2);
            let b = (i + w / 2 + 1).min(n);
            (prefix[b] - prefix[a]) / (b - a) as f64
        })
        .collect();
    // State per sample from the change over a window: up, down or held.
    let dead = 2e-4 * range;
    let state: Vec<i8> = (0..n)
        .map(|i| {
            let a = i.saturating_sub(w);
            let b = (i + w).min(n - 1);
            let d = smooth[b] - smooth[a];
            if d > dead {
                1
            } else if d < -dead {
                -1
            } else {
                0
            }
        })
        .collect();
    // Runs, with short runs merged into their neighbours.
    let mut runs: Vec<(i8, usize, usize)> = Vec::new();
    for (i, &s) in state.iter().enumerate() {
        match runs.last_mut() {
            Some(r) if r.0 == s => r.2 = i + 1,
            _ => runs.push((s, i, i + 1)),
        }
    }
    let min_len = (2 * w).max(5);
    let mut merged: Vec<(i8, usize, usize)> = Vec::new();
    for r in runs {
        if r.2 - r.1 < min_len
            && let Some(last) = merged.last_mut()
        {
            last.2 = r.2;
            continue;
        }
        match merged.last_mut() {
            Some(last) if last.0 == r.0 => last.2 = r.2,
            _ => merged.push(r),
        }
    }
    // The windowed state lags turning points by up to a window: move each boundary between a
    // rise and a fall to the extremum of the raw signal nearby.
    for k in 1..merged.len() {
        let (prev, next) = (merged[k - 1].0, merged[k].0);
        let b = merged[k].1;
        let lo_i = merged[k - 1].1.max(b.saturating_sub(3 * w));
        let hi_i = merged[k].2.min(b + 3 * w);
        let pick = match (prev, next) {
            (1, -1) | (1, 0) => (lo_i..hi_i).max_by(|i, j| x[*i].total_cmp(&x[*j])),
            (-1, 1) | (-1, 0) => (lo_i..hi_i).min_by(|i, j| x[*i].total_cmp(&x[*j])),
            _ => None,
        };
        // The extremum itself starts the next branch (it belongs to both).
        if let Some(m) = pick {
            let m = m.max(merged[k - 1].1 + 1).min(merged[k].2.saturating_sub(1));
            merged[k - 1].2 = m;
            merged[k].1 = m;
        }
    }
    // Holds need a real duration; shorter flat parts join their neighbour.
    let mut segs = Vec::new();
    let mut cycle = 0;
    for (s, a, b) in merged {
        let kind = match s {
            1 => SegmentKind::Loading,
            -1 => SegmentKind::Unloading,
            _ => {
                let dur = rec.time_s[b - 1] - rec.time_s[a];
                if dur < 1.0 {
                    continue;
                }
                SegmentKind::Hold
            }
        };
        if kind == SegmentKind::Loading {
            cycle += 1;
        }
        segs.push(Segment { kind, start: a, end: b, cycle: cycle.max(1) });
    }
    segs
}
