//! A tensile record of a band: its geometry, the columns chosen from an imported table, and
//! its segments (loading, unloading, holds) and cycles.

use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result};
use crate::io::import::{Quantity, Table};

/// The band as tested: unloaded length, cross-section and strands (a looped band is two).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandGeometry {
    pub length0_m: f64,
    pub area_m2: f64,
    pub strands: u32,
}

impl BandGeometry {
    /// The unloaded length lies between 0.1 mm and 1 km, the cross-section between 10⁻¹² m² and
    /// 1 m², the strands between 1 and 10 000.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: &str, v: f64, range: &str| {
            CoreError::Fit(format!("{what} must be a positive finite number ({range}), got {}", crate::limits::show(v)))
        };
        if !(self.length0_m.is_finite() && (1e-4..=1e3).contains(&self.length0_m)) {
            return Err(bad("the unloaded length", self.length0_m, "0.1 mm to 1 km, in m"));
        }
        if !crate::limits::Kind::Area.holds(self.area_m2) {
            return Err(bad("the cross-section", self.area_m2, "1e-12 to 1 m²"));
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

impl ColumnChoice {
    /// `time,extension,force` as names or indices.
    pub fn parse(spec: &str) -> Result<ColumnChoice> {
        let parts: Vec<&str> = spec.split(',').map(str::trim).collect();
        if parts.len() != 3 || parts.iter().any(|p| p.is_empty()) {
            return Err(CoreError::Import(format!(
                "columns `{spec}`: expected time,extension,force (names or indices)"
            )));
        }
        Ok(ColumnChoice {
            time: Some(parts[0].to_string()),
            extension: Some(parts[1].to_string()),
            force: Some(parts[2].to_string()),
        })
    }
}

impl TensileRecord {
    /// The record from an imported table, recognising columns by unit and name unless chosen.
    pub fn from_table(t: &Table, choice: &ColumnChoice, length0_m: f64) -> Result<TensileRecord> {
        let pick = |sel: &Option<String>, qs: &[Quantity], what: &str| -> Result<usize> {
            match sel {
                Some(s) => t.column(s),
                None => qs.iter().find_map(|q| t.find(*q)).ok_or_else(|| {
                    CoreError::Import(format!(
                        "{}no {what} column recognised among the columns {}; choose the time, extension and force columns by name or index",
                        t.origin(),
                        t.describe_columns()
                    ))
                }),
            }
        };
        let ti = pick(&choice.time, &[Quantity::Time], "time")?;
        let xi = pick(&choice.extension, &[Quantity::Extension, Quantity::Length, Quantity::Strain], "extension")?;
        let fi = pick(&choice.force, &[Quantity::Force], "force")?;
        if ti == xi || xi == fi || ti == fi {
            return Err(CoreError::Import(format!(
                "{}time, extension and force must be three different columns (columns {})",
                t.origin(),
                t.describe_columns()
            )));
        }
        let x = &t.columns[xi];
        let length_m = match x.quantity {
            Quantity::Length => x.values.clone(),
            Quantity::Strain => x.values.iter().map(|e| length0_m * (1.0 + e)).collect(),
            _ => x.values.iter().map(|d| length0_m + d).collect(),
        };
        // A row with an empty cell in one of the three columns is incomplete: left out.
        let mut rec = TensileRecord::default();
        let time = &t.columns[ti].values;
        let force = &t.columns[fi].values;
        for r in 0..time.len() {
            if time[r].is_finite() && length_m[r].is_finite() && force[r].is_finite() {
                rec.time_s.push(time[r]);
                rec.length_m.push(length_m[r]);
                rec.force_n.push(force[r]);
            }
        }
        if rec.time_s.len() < 3 {
            return Err(CoreError::Import(format!(
                "{}only {} complete data rows (of {}) in the columns {}, {} and {}: too few for a tensile record",
                t.origin(),
                rec.time_s.len(),
                time.len(),
                t.columns[ti].name,
                x.name,
                t.columns[fi].name
            )));
        }
        Ok(rec)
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
