//! Numbers as an engineer reads them: one formatter for every number a person reads (panels,
//! messages, CSV, the report, the drawing), one precision per unit.
//!
//! Values come in SI (metres, radians) and leave in the units of the UI edge: lengths in
//! millimetres to 0.01 (0.1 on drawings), masses to the gram, angles in degrees. There is no
//! e-notation in ordinary ranges and no `-0`; a residual that is zero to round-off reads
//! `< 1e-12`. JSON keeps full precision in SI and does not come through here.

use crate::linkage::param::{Dimension, Param};

/// What a number is, and so how it is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Unit {
    /// A length, shown in millimetres to 0.01.
    Length,
    /// A length on a drawing, in millimetres to 0.1.
    DrawingLength,
    /// An area (a band's cross-section) in square millimetres to 0.001.
    Area,
    /// A mass in kilograms to the gram.
    Mass,
    /// A stiffness in N/m to 0.01.
    Stiffness,
    /// An acceleration in m/s² to 0.001.
    Acceleration,
    /// A force in newtons to 0.01.
    Force,
    /// A torque in N·m to 0.001.
    Torque,
    /// An energy in joules to 0.001.
    Energy,
    /// An angle (radians inside), shown in degrees to 0.1.
    Angle,
    /// A duration in seconds to 0.01.
    Time,
    /// A ratio shown as a percentage to 0.01.
    Percent,
    /// A ratio (a stretch, a margin relative to a range) to 0.001.
    Ratio,
    /// A count (bands, samples): a whole number.
    Count,
    /// A number without a unit, to six significant figures.
    #[default]
    Plain,
}

impl Unit {
    /// The unit of a design parameter (lengths in millimetres at the UI edge).
    pub fn of_param(p: Param) -> Unit {
        match p.dimension() {
            Dimension::Length => Unit::Length,
            Dimension::Mass => Unit::Mass,
            Dimension::Stiffness => Unit::Stiffness,
            Dimension::Acceleration => Unit::Acceleration,
        }
    }

    /// The symbol written after the number.
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Length | Unit::DrawingLength => "mm",
            Unit::Area => "mm²",
            Unit::Mass => "kg",
            Unit::Stiffness => "N/m",
            Unit::Acceleration => "m/s²",
            Unit::Force => "N",
            Unit::Torque => "N·m",
            Unit::Energy => "J",
            Unit::Angle => "°",
            Unit::Time => "s",
            Unit::Percent => "%",
            Unit::Ratio | Unit::Count | Unit::Plain => "",
        }
    }

    /// The factor from SI to the shown unit.
    pub fn factor(self) -> f64 {
        match self {
            Unit::Length | Unit::DrawingLength => 1000.0,
            Unit::Area => 1e6,
            Unit::Angle => 180.0 / std::f64::consts::PI,
            Unit::Percent => 100.0,
            _ => 1.0,
        }
    }

    /// The decimals shown (the one precision of this unit).
    pub fn decimals(self) -> usize {
        match self {
            Unit::Length | Unit::Stiffness | Unit::Force | Unit::Time | Unit::Percent => 2,
            Unit::DrawingLength | Unit::Angle => 1,
            Unit::Area | Unit::Mass | Unit::Acceleration | Unit::Torque | Unit::Energy | Unit::Ratio => 3,
            Unit::Count => 0,
            Unit::Plain => 6,
        }
    }

    /// The number alone, in the shown unit (`80.19` for 0.0801892 m).
    pub fn number(self, v_si: f64) -> String {
        if !v_si.is_finite() {
            return "undefined".to_string();
        }
        let v = v_si * self.factor();
        if self == Unit::Plain {
            return crate::limits::show_rounded(v, 6);
        }
        if v.abs() >= 1e9 {
            // Out of every ordinary range: say so plainly rather than print 13 digits.
            return crate::limits::show_rounded(v, 4);
        }
        fixed(v, self.decimals())
    }

    /// The number and its unit (`80.19 mm`, `6.870 J`, `30.0°`).
    pub fn show(self, v_si: f64) -> String {
        if !v_si.is_finite() {
            return "undefined".to_string();
        }
        let n = self.number(v_si);
        match self.symbol() {
            "" => n,
            "°" => format!("{n}°"),
            s => format!("{n} {s}"),
        }
    }

    /// A range with its unit once (`230.80–355.80 mm`, `-30.0–60.0°`).
    pub fn range(self, lo_si: f64, hi_si: f64) -> String {
        let hi = self.show(hi_si);
        format!("{}–{hi}", self.number(lo_si))
    }

    /// The number with its sign always written, and its unit (`+0.52 mm`, `-1.30 N`): a change.
    pub fn signed(self, v_si: f64) -> String {
        let s = self.show(v_si);
        if s.starts_with('-') || !v_si.is_finite() { s } else { format!("+{s}") }
    }

    /// An error shown beside values of the same quantity: at the unit's one precision where
    /// that shows it (`11.50 N` beside `13.76 N`), in the residual's form below it (`< 1e-12 N`,
    /// `2.41 µN`), so one quantity never has two precisions and a small error is never `0.00`.
    pub fn error(self, v_si: f64) -> String {
        let shown = (v_si * self.factor()).abs();
        if v_si.is_finite() && shown >= 10f64.powi(-(self.decimals() as i32)) {
            self.show(v_si)
        } else {
            self.residual(v_si)
        }
    }

    /// A residual or error that should be zero: `< 1e-12 N·m` when it is zero to round-off,
    /// otherwise three significant figures (`2.41e-6 N·m`).
    pub fn residual(self, v_si: f64) -> String {
        if !v_si.is_finite() {
            return "undefined".to_string();
        }
        let v = v_si * self.factor();
        let sym = self.symbol();
        let sep = if sym.is_empty() || sym == "°" { "" } else { " " };
        if v.abs() < ROUND_OFF {
            format!("< 1e-12{sep}{sym}")
        } else if v.abs() < 1e-3 && !sym.is_empty() && sym != "°" && sym != "%" {
            // Small, with an SI prefix on the unit rather than an exponent (`2.41 µN·m`).
            prefixed(v, sym, 3)
        } else if (1e-4..1e9).contains(&v.abs()) {
            // Three significant figures, trailing zeros kept (`2.30 N·m`, not `2.3`).
            format!("{}{sep}{sym}", significant(v, 3))
        } else {
            format!("{}{sep}{sym}", plain(v, 3))
        }
    }
}

/// `v` to `sig` significant figures, trailing zeros kept (`2.30`, `18.8`, `0.0533`, `440`).
pub fn significant(v: f64, sig: usize) -> String {
    if !v.is_finite() || v == 0.0 {
        return fixed(v, 0);
    }
    let digits = (sig as i32 - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = fixed(v, digits);
    // Rounding may carry into another digit (9.995 → 10.00): one digit fewer then.
    let whole = s.trim_start_matches('-').split('.').next().map_or(0, |w| w.trim_start_matches('0').len());
    if digits > 0 && whole + digits > sig && whole > 0 { fixed(v, digits - 1) } else { s }
}

/// `v` (in `symbol`) to `sig` significant figures with an SI prefix on the symbol, so that the
/// number reads between 1 and 1000: `35 nN·m` for 3.5e-8 N·m, `3.52 fN` for 3.52e-15 N.
pub fn prefixed(v: f64, symbol: &str, sig: usize) -> String {
    if !v.is_finite() {
        return "undefined".to_string();
    }
    if v == 0.0 {
        return format!("0 {symbol}");
    }
    let (scale, name) = si_prefix(v);
    format!("{} {name}{symbol}", plain(v / scale, sig))
}

/// The SI prefix that puts `v` between 1 and 1000 (from femto to giga): its factor and name
/// (`(1e3, "k")` for 25 300; `(1.0, "")` for zero or a value that is not finite).
pub fn si_prefix(v: f64) -> (f64, &'static str) {
    if !(v.is_finite() && v != 0.0) {
        return (1.0, "");
    }
    const PREFIXES: [(i32, &str); 9] =
        [(9, "G"), (6, "M"), (3, "k"), (0, ""), (-3, "m"), (-6, "µ"), (-9, "n"), (-12, "p"), (-15, "f")];
    let e = ((v.abs().log10().floor() as i32).div_euclid(3) * 3).clamp(-15, 9);
    PREFIXES.iter().find(|(p, _)| *p == e).map_or((1.0, ""), |(p, name)| (10f64.powi(*p), *name))
}

/// An estimate and its standard error as one reads them: both in one unit (with one SI prefix
/// where `symbol` is given), the value to the decimal of the error's second significant figure
/// (`-11.29 ± 0.24 kPa`, `4.191 ± 0.042`); the value alone where the error is unknown.
pub fn estimate(v: f64, se: f64, symbol: &str) -> String {
    if !v.is_finite() {
        return "undefined".to_string();
    }
    let (scale, prefix) = if symbol.is_empty() { (1.0, "") } else { si_prefix(if v != 0.0 { v } else { se }) };
    let unit = if symbol.is_empty() { String::new() } else { format!(" {prefix}{symbol}") };
    let (v, se) = (v / scale, se / scale);
    if !(se.is_finite() && se > 0.0) {
        return format!("{}{unit} (error unknown)", plain(v, 6));
    }
    let decimals = (1 - se.log10().floor() as i32).max(0) as usize;
    format!("{} ± {}{unit}", fixed(v, decimals), fixed(se, decimals))
}

/// `v` to `sig` significant figures as a person reads it, never in e-notation: plain between
/// 1e-4 and 1e9, otherwise `3.52 × 10⁻¹⁶`.
pub fn plain(v: f64, sig: usize) -> String {
    let s = crate::limits::show_rounded(v, sig);
    match s.split_once('e') {
        Some((m, e)) => {
            let sup: String = e
                .chars()
                .map(|c| match c {
                    '-' => '⁻',
                    '0' => '⁰',
                    '1' => '¹',
                    '2' => '²',
                    '3' => '³',
                    '4' => '⁴',
                    '5' => '⁵',
                    '6' => '⁶',
                    '7' => '⁷',
                    '8' => '⁸',
                    '9' => '⁹',
                    c => c,
                })
                .collect();
            format!("{m} × 10{sup}")
        }
        None => s,
    }
}

/// Below this a residual is zero to round-off.
pub const ROUND_OFF: f64 = 1e-12;

/// `v` with a fixed number of decimals, never `-0` (what rounds to zero shows as zero).
pub fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return "undefined".to_string();
    }
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// A count with its noun, singular or plural: `1 unknown`, `6 unknowns`.
pub fn count(k: usize, one: &str, many: &str) -> String {
    format!("{k} {}", if k == 1 { one } else { many })
}

/// A point in millimetres, `(x, y) mm`, from metres.
pub fn point_mm(x_m: f64, y_m: f64) -> String {
    format!("({}, {}) mm", Unit::Length.number(x_m), Unit::Length.number(y_m))
}

/// The smallest round step (1, 2 or 5 × 10^k) at least `min`: a scale bar's length, a grid's
/// spacing, a plot's tick step. `min` must be positive and finite (else 1).
pub fn nice_step(min: f64) -> f64 {
    if !(min.is_finite() && min > 0.0) {
        return 1.0;
    }
    let base = 10f64.powf(min.log10().floor());
    [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * base).find(|s| *s >= min).unwrap_or(10.0 * base)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One rule for scale bars, grids and plot ticks.
    #[test]
    fn nice_steps_are_1_2_5_times_a_power_of_ten() {
        assert_eq!(nice_step(0.3), 0.5);
        assert_eq!(nice_step(0.2), 0.2);
        assert_eq!(nice_step(1.2), 2.0);
        assert_eq!(nice_step(7.0), 10.0);
        assert!((nice_step(0.00031) - 0.0005).abs() < 1e-15);
        assert_eq!(nice_step(0.0), 1.0);
        assert_eq!(nice_step(f64::NAN), 1.0);
    }

    #[test]
    fn one_precision_per_unit_and_no_negative_zero() {
        assert_eq!(Unit::Length.show(0.0801892), "80.19 mm");
        assert_eq!(Unit::Length.show(0.15), "150.00 mm");
        assert_eq!(Unit::DrawingLength.show(0.15), "150.0 mm");
        assert_eq!(Unit::Energy.show(6.87), "6.870 J");
        assert_eq!(Unit::Stiffness.show(400.00000000000006), "400.00 N/m");
        assert_eq!(Unit::Length.show(-0.059999999999999984), "-60.00 mm");
        assert_eq!(Unit::Length.show(1.3877787807814457e-17), "0.00 mm");
        assert_eq!(Unit::Length.show(-1e-9), "0.00 mm");
        assert_eq!(Unit::Angle.show(std::f64::consts::FRAC_PI_6), "30.0°");
        assert_eq!(Unit::Force.show(113.8549), "113.85 N");
        assert_eq!(Unit::Plain.show(0.10588235294117646), "0.105882");
        assert_eq!(Unit::Length.show(f64::NAN), "undefined");
        assert_eq!(fixed(-0.0001, 2), "0.00");
        assert_eq!(point_mm(-0.0003, 0.001), "(-0.30, 1.00) mm");
        assert_eq!(count(1, "unknown", "unknowns"), "1 unknown");
        assert_eq!(count(6, "unknown", "unknowns"), "6 unknowns");
    }

    #[test]
    fn an_error_beside_its_quantity_has_that_quantitys_precision() {
        assert_eq!(Unit::Force.error(11.5), "11.50 N");
        assert_eq!(Unit::Force.error(0.013), "0.01 N");
        assert_eq!(Unit::Force.error(0.004), "0.00400 N");
        assert_eq!(Unit::Force.error(2.41e-6), Unit::Force.residual(2.41e-6));
        assert_eq!(Unit::Force.error(1e-15), "< 1e-12 N");
        assert_eq!(Unit::Force.error(f64::NAN), "undefined");
    }

    #[test]
    fn residuals_zero_to_round_off_say_so() {
        assert_eq!(Unit::Torque.residual(5e-15), "< 1e-12 N·m");
        assert_eq!(Unit::Torque.residual(-5e-15), "< 1e-12 N·m");
        assert_eq!(Unit::Torque.residual(2.4137e-6), "2.41 µN·m");
        assert_eq!(Unit::Torque.residual(3.5e-8), "35 nN·m");
        assert_eq!(Unit::Energy.residual(0.003887), "0.00389 J");
        assert_eq!(Unit::Torque.residual(2.3), "2.30 N·m");
        assert_eq!(Unit::Energy.residual(18.8), "18.8 J");
        assert_eq!(Unit::Torque.residual(9.996), "10.0 N·m");
        assert_eq!(significant(0.05333, 3), "0.0533");
        assert_eq!(Unit::Energy.residual(0.0003887), "389 µJ");
        assert_eq!(Unit::Force.residual(0.5), "0.500 N");
        assert_eq!(Unit::Plain.residual(3.5e-8), "3.5 × 10⁻⁸");
        assert_eq!(plain(1.25e17, 3), "1.25 × 10¹⁷");
        assert_eq!(plain(-3.515e-16, 4), "-3.515 × 10⁻¹⁶");
        assert_eq!(prefixed(-3.515e-16, "N", 4), "-0.3515 fN");
    }
}
