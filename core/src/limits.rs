//! Plausible magnitudes of physical inputs, checked at the edge (CLI flags, project files, GUI
//! fields, imported cells), so that a finite but absurd value (`m2 = 1e308`) is refused with a
//! message instead of overflowing later. The ranges are generous: they hold every mechanism from
//! a watch spring to a crane, and refuse only what no engineer means.

use crate::error::{CoreError, Result};
use crate::linkage::param::Dimension;

/// A kind of physical quantity with its plausible range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A position or length (m): |x| ≤ 1 km.
    Length,
    /// A length that cannot be negative (m): 0 ≤ x ≤ 1 km.
    PositiveLength,
    /// A mass (kg): 0 ≤ m ≤ 10⁶ kg.
    Mass,
    /// A stiffness (N/m): |k| ≤ 10⁹ N/m.
    Stiffness,
    /// An acceleration (m/s²): |a| ≤ 1000 m/s².
    Acceleration,
    /// A force (N): |F| ≤ 10⁷ N.
    Force,
    /// A torque (N·m): |τ| ≤ 10⁷ N·m.
    Torque,
    /// An angle (rad): |θ| ≤ 1000 rad (about 160 turns).
    AngleRad,
    /// An angle (degrees), as rig tables give them: |θ| ≤ 36 000°.
    AngleDeg,
    /// A cross-section (m²): 10⁻¹² m² (a 1 µm square) ≤ A ≤ 1 m².
    Area,
    /// A dimensionless ratio or factor: |x| ≤ 10⁶.
    Ratio,
    /// A time (s): |t| ≤ 10⁹ s (about 30 years).
    Time,
    /// Any other number read from a file (channel counts, angles): |x| ≤ 10¹⁵, so that sums
    /// and squares of a million of them stay finite.
    Large,
}

impl Kind {
    /// `(lo, hi)` and the unit, for the message.
    pub fn range(self) -> (f64, f64, &'static str, &'static str) {
        match self {
            Kind::Length => (-1e3, 1e3, "m", "length or position"),
            Kind::PositiveLength => (0.0, 1e3, "m", "length"),
            Kind::Mass => (0.0, 1e6, "kg", "mass"),
            Kind::Stiffness => (-1e9, 1e9, "N/m", "stiffness"),
            Kind::Acceleration => (-1e3, 1e3, "m/s²", "acceleration"),
            Kind::Force => (-1e7, 1e7, "N", "force"),
            Kind::Torque => (-1e7, 1e7, "N·m", "torque"),
            Kind::AngleRad => (-1e3, 1e3, "rad", "angle"),
            Kind::AngleDeg => (-36e3, 36e3, "°", "angle"),
            Kind::Area => (1e-12, 1.0, "m²", "cross-section"),
            Kind::Ratio => (-1e6, 1e6, "", "ratio"),
            Kind::Time => (-1e9, 1e9, "s", "time"),
            Kind::Large => (-1e15, 1e15, "", "number"),
        }
    }

    /// Whether `v` lies in the range (finite numbers only).
    pub fn holds(self, v: f64) -> bool {
        let (lo, hi, _, _) = self.range();
        v.is_finite() && (lo..=hi).contains(&v)
    }
}

impl From<Dimension> for Kind {
    fn from(d: Dimension) -> Kind {
        match d {
            Dimension::Length => Kind::Length,
            Dimension::Mass => Kind::Mass,
            Dimension::Stiffness => Kind::Stiffness,
            Dimension::Acceleration => Kind::Acceleration,
        }
    }
}

/// `Ok(v)` when `v` is finite and plausible for `kind`; otherwise an error naming `name`, the
/// value and the range.
pub fn check(name: &str, v: f64, kind: Kind) -> Result<f64> {
    if kind.holds(v) {
        return Ok(v);
    }
    let (lo, hi, unit, what) = kind.range();
    let range = if lo == 0.0 {
        format!("0 to {}", bound(hi, unit))
    } else if lo == -hi {
        format!("at most {} in magnitude", bound(hi, unit))
    } else {
        format!("{lo:e} to {}", bound(hi, unit))
    };
    let why = if v < 0.0 && lo >= 0.0 { format!("{range}; a {what} cannot be negative") } else { range };
    Err(refusal(name, v, kind, why))
}

/// Like [`check`], but for the magnitude alone (a negative value of a kind that cannot be
/// negative passes): for values a computation may produce, such as a solved negative mass.
pub fn check_magnitude(name: &str, v: f64, kind: Kind) -> Result<f64> {
    if within_magnitude(v, kind) {
        return Ok(v);
    }
    let (lo, hi, unit, _) = kind.range();
    Err(refusal(name, v, kind, format!("at most {} in magnitude", bound(hi.max(-lo), unit))))
}

/// Whether [`check_magnitude`] accepts `v` (without a name to format).
pub fn within_magnitude(v: f64, kind: Kind) -> bool {
    let (lo, hi, _, _) = kind.range();
    v.is_finite() && v.abs() <= hi.max(-lo)
}

/// The error for a value outside `range` (or not a number at all).
fn refusal(name: &str, v: f64, kind: Kind, range: String) -> CoreError {
    if !v.is_finite() {
        return CoreError::NotFinite { name: name.to_string(), value: v };
    }
    let (_, _, unit, what) = kind.range();
    CoreError::Implausible { name: name.to_string(), value: with_unit(v, unit), kind: what.to_string(), range }
}

/// A range's bound: `1e6 kg`.
fn bound(v: f64, unit: &str) -> String {
    let n = if v.abs() >= 1e4 { format!("{v:e}") } else { format!("{v}") };
    if unit.is_empty() { n } else { format!("{n} {unit}") }
}

fn with_unit(v: f64, unit: &str) -> String {
    if unit.is_empty() { show(v) } else { format!("{} {unit}", show(v)) }
}

/// A number as a message shows it: plain where that is short, in exponent form otherwise.
pub fn show(v: f64) -> String {
    if v == 0.0 || (1e-4..1e9).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
}

/// `v` to `sig` significant figures as a person reads it: no e-notation between 1e-4 and 1e9,
/// no `-0`, no trailing zeros (`-176.6`, `0.105882`, `1.25e17`).
pub fn show_rounded(v: f64, sig: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let sig = sig.max(1);
    let a = v.abs();
    if !(1e-4..1e9).contains(&a) {
        let s = format!("{v:.*e}", sig - 1);
        // 1.250e17 -> 1.25e17
        return match s.split_once('e') {
            Some((m, e)) if m.contains('.') => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
            _ => s,
        };
    }
    let digits = (sig as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    if s == "-0" { "0".to_string() } else { s }
}

/// The quantity a result's field holds, from its name's unit suffix (`_n` force, `_nm` torque,
/// `_n_per_m` stiffness, `_m` length, `_kg` mass); `None` for a field without one.
pub fn kind_of_field(name: &str) -> Option<Kind> {
    if name.ends_with("_n_per_m") {
        Some(Kind::Stiffness)
    } else if name.ends_with("_nm") || name.ends_with("_n_m") {
        Some(Kind::Torque)
    } else if name.ends_with("_n") {
        Some(Kind::Force)
    } else if name.ends_with("_m") {
        Some(Kind::Length)
    } else if name.ends_with("_kg") {
        Some(Kind::Mass)
    } else {
        None
    }
}

/// Every number of a result (its JSON) whose field names a quantity by its unit suffix is
/// plausible for that quantity (a nested field without a suffix takes its parent's): a finite
/// but impossible number (a 1e16 N force error) is an error naming the field, never a success.
pub fn check_result(value: &serde_json::Value, what: &str) -> Result<()> {
    fn walk(v: &serde_json::Value, path: &str, kind: Option<Kind>, what: &str) -> Result<()> {
        match v {
            serde_json::Value::Number(n) => match (kind, n.as_f64()) {
                (Some(k), Some(x)) if !(k.holds(x) || (k == Kind::Mass && Kind::Mass.holds(-x))) => {
                    check(&format!("{what}: {path}"), x, k).map(|_| ())
                }
                _ => Ok(()),
            },
            serde_json::Value::Array(a) => {
                a.iter().enumerate().try_for_each(|(i, x)| walk(x, &format!("{path}[{i}]"), kind, what))
            }
            serde_json::Value::Object(o) => o.iter().try_for_each(|(k, x)| {
                let p = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
                walk(x, &p, kind_of_field(k).or(kind), what)
            }),
            _ => Ok(()),
        }
    }
    walk(value, "", None, what)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_with_impossible_quantities_are_refused_by_field() {
        let ok = serde_json::json!({"point_force_error_n": {"p50": 4.9, "max": 9.7}, "k_n_per_m": 320.0, "rows": 1e20});
        assert!(check_result(&ok, "tolerance").is_ok());
        let bad = serde_json::json!({"point_force_error_n": {"p50": 4.9, "max": 1.25e17}});
        let e = check_result(&bad, "tolerance").unwrap_err().to_string();
        assert!(e.contains("point_force_error_n.max") && e.contains("force"), "{e}");
        let bad = serde_json::json!({"joint_torque_nm": [{"joint": 1, "p95": -3e8}]});
        assert!(check_result(&bad, "t").unwrap_err().to_string().contains("torque"));
        assert_eq!(kind_of_field("mount_length_m"), Some(Kind::Length));
        assert_eq!(kind_of_field("energy_spread"), None);
    }

    #[test]
    fn rounded_numbers_read_plainly() {
        assert_eq!(show_rounded(-176.6000000001, 4), "-176.6");
        assert_eq!(show_rounded(0.10588235294117646, 6), "0.105882");
        assert_eq!(show_rounded(1.25e17, 3), "1.25e17");
        assert_eq!(show_rounded(-1e-20, 3), "-1e-20");
        assert_eq!(show_rounded(-0.00001, 1), "-1e-5");
        assert_eq!(show_rounded(400.00000000000006, 6), "400");
        assert_eq!(show_rounded(-0.0, 3), "0");
    }

    #[test]
    fn ranges_refuse_the_absurd_and_name_it() {
        assert_eq!(check("L2", 0.3, Kind::PositiveLength).unwrap(), 0.3);
        let e = check("m2", 1e308, Kind::Mass).unwrap_err().to_string();
        assert!(e.contains("m2") && e.contains("1e308") && e.contains("mass"), "{e}");
        let e = check("m1", -1.0, Kind::Mass).unwrap_err().to_string();
        assert!(e.contains("cannot be negative"), "{e}");
        assert!(check("A", 1e-320, Kind::Area).is_err());
        assert!(check("k", f64::NAN, Kind::Stiffness).is_err());
        assert!(check("x", -1e3, Kind::Length).is_ok() && check("x", -1.01e3, Kind::Length).is_err());
    }
}
