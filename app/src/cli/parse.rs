//! The command line's own syntax, parsed into the core's types as clap value parsers: text stays
//! at this edge, and the core takes typed values (a [`Param`], bounds, an objective's [`Term`],
//! a [`Constraint`], a [`Tolerance`], a [`Point`], a [`MassRange`]). Whether a value suits the
//! design at hand (the parameter exists, a magnitude is plausible) is the core's check, made
//! where the value is used.

use poise_core::Param;
use poise_core::bands::record::ColumnChoice;
use poise_core::robust::optimise::{Constraint, Objective, Term};
use poise_core::robust::payload::{Adjuster, MassRange};
use poise_core::robust::tolerance::{Point, Spread, Tolerance};

/// `--columns TIME,EXTENSION,FORCE`: the tensile record's three columns as names or 0-based
/// indices.
pub fn column_choice(spec: &str) -> Result<ColumnChoice, String> {
    let parts: Vec<&str> = spec.split(',').map(str::trim).collect();
    if parts.len() != 3 || parts.iter().any(|p| p.is_empty()) {
        return Err(format!("--columns `{spec}`: expected time,extension,force (names or 0-based indices)"));
    }
    Ok(ColumnChoice {
        time: Some(parts[0].to_string()),
        extension: Some(parts[1].to_string()),
        force: Some(parts[2].to_string()),
    })
}

/// A finite number.
fn number(s: &str, what: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|_| format!("`{}` is not a number ({what})", s.trim()))?;
    if v.is_finite() { Ok(v) } else { Err(format!("`{}` is not a finite number ({what})", s.trim())) }
}

/// `LO:HI`, finite with LO < HI.
fn range(s: &str, example: &str) -> Result<[f64; 2], String> {
    let (lo, hi) = s.split_once(':').ok_or_else(|| format!("`{s}` is not LO:HI (e.g. {example})"))?;
    let (lo, hi) = (number(lo, "LO")?, number(hi, "HI")?);
    if lo < hi { Ok([lo, hi]) } else { Err(format!("`{s}`: the bounds must be finite with LO < HI")) }
}

/// `LO:HI`, finite, LO < HI.
pub fn span(s: &str) -> Result<[f64; 2], String> {
    range(s, "0.06:0.3")
}

/// A parameter's name as the method writes it (`ax1`, `k2`, `L3`, `g`).
pub fn param(s: &str) -> Result<Param, String> {
    s.trim().parse().map_err(|e: poise_core::CoreError| e.to_string())
}

/// `NAME=LO:HI` (SI): a parameter and its bounds.
pub fn bounds(s: &str) -> Result<(Param, [f64; 2]), String> {
    let (name, r) = s.split_once('=').ok_or_else(|| format!("`{s}` is not NAME=LO:HI (e.g. ay1=0.05:0.15)"))?;
    Ok((param(name)?, range(r, "ay1=0.05:0.15")?))
}

/// `NAME` or `NAME=WEIGHT`: one objective of a weighted sum.
pub fn term(s: &str) -> Result<Term, String> {
    let (name, weight) = match s.split_once('=') {
        Some((n, w)) => (n, number(w, "the weight, e.g. torque=0.5")?),
        None => (s, 1.0),
    };
    let t = Term { objective: Objective::from_name(name).map_err(|e| e.to_string())?, weight };
    t.check().map_err(|e| e.to_string())?;
    Ok(t)
}

/// `stretch=LO:HI`, `clearance=METRES`, `k>0`, `k>=MIN` or `PARAM=LO:HI`.
pub fn constraint(s: &str) -> Result<Constraint, String> {
    let t = s.trim();
    let c = if let Some(rest) = t.strip_prefix("k>=") {
        Constraint::Stiffness { min_n_per_m: number(rest, "the least stiffness, N/m")?, strict: false }
    } else if let Some(rest) = t.strip_prefix("k>") {
        Constraint::Stiffness { min_n_per_m: number(rest, "the least stiffness, N/m")?, strict: true }
    } else if t == "zfl" {
        Constraint::SteelRange
    } else {
        let (name, value) = t.split_once('=').ok_or_else(|| {
            format!("`{t}`: expected stretch=LO:HI, clearance=METRES, k>0, k>=MIN, zfl or PARAM=LO:HI")
        })?;
        match name.trim() {
            "stretch" => Constraint::Stretch(range(value, "stretch=1.5:3.5")?),
            "clearance" => Constraint::Clearance(number(value, "the clearance, m")?),
            p => Constraint::Box { param: param(p)?, bounds: range(value, "m2=0:2")? },
        }
    };
    // What needs no design is checked here already (a stretch between 1 and 100, a clearance
    // within ±1 m); a box's parameter is checked against the design where it is used.
    c.check_limit().map_err(|e| format!("`{t}`: {e}"))?;
    Ok(c)
}

/// `NAME=VALUE` (SI) or `NAME=PERCENT%`: one parameter's tolerance.
pub fn tolerance(s: &str) -> Result<Tolerance, String> {
    let bad = |why: &str| format!("`{s}`: {why} (e.g. ax1=0.001 or k1=5%)");
    let (name, v) = s.split_once('=').ok_or_else(|| bad("expected NAME=VALUE"))?;
    let v = v.trim();
    let spread = match v.strip_suffix('%') {
        Some(pct) => Spread::Relative(number(pct, "a percentage").map_err(|e| bad(&e))? / 100.0),
        None => Spread::Absolute(number(v, "a tolerance").map_err(|e| bad(&e))?),
    };
    Ok(Tolerance { param: param(name)?, spread })
}

/// A tolerance on a design parameter or on a steel spring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyTolerance {
    Param(Tolerance),
    Steel(poise_core::robust::tolerance::SteelTolerance),
}

/// `NAME=VALUE` or `NAME=PERCENT%` for a design parameter (`k1`), or a steel spring's initial
/// tension (`fi1`) or pulley radius (`r1`).
pub fn any_tolerance(s: &str) -> Result<AnyTolerance, String> {
    use poise_core::robust::tolerance::SteelTolerance;
    if s.trim().is_empty() {
        return Err(
            "an empty entry (a trailing or doubled comma?): give NAME=VALUE,NAME=VALUE (e.g. ax1=0.001,k1=5%)".into()
        );
    }
    let name = s.split_once('=').map_or(s, |(n, _)| n).trim();
    match SteelTolerance::parse_name(name) {
        Some((spring, quantity)) => {
            // The value as a parameter's, under a stand-in name.
            let t = tolerance(&format!("k1={}", s.split_once('=').map_or("", |(_, v)| v)))
                .map_err(|e| e.replace("`k1=", &format!("`{name}=")))?;
            Ok(AnyTolerance::Steel(SteelTolerance { spring, quantity, spread: t.spread }))
        }
        None => tolerance(s).map(AnyTolerance::Param).map_err(|e| {
            format!(
                "{e}; a steel spring's tolerances are fiJ (its initial tension, N or %) and rJ (its pulley's radius, m)"
            )
        }),
    }
}

/// `LINK:X,Y`: a point in link LINK's coordinates (m).
pub fn link_point(s: &str) -> Result<Point, String> {
    let bad = || format!("`{s}` is not LINK:X,Y (e.g. 3:0.254,0)");
    let (link, xy) = s.split_once(':').ok_or_else(bad)?;
    let (x, y) = xy.split_once(',').ok_or_else(bad)?;
    let link: usize = link.trim().parse().map_err(|_| bad())?;
    Ok(Point { link, local_m: [number(x, "X, m")?, number(y, "Y, m")?] })
}

/// `FROM:TO:STEP` (kg): a range of payloads.
pub fn mass_range(s: &str) -> Result<MassRange, String> {
    let parts: Vec<&str> = s.split(':').collect();
    let [a, b, st] = parts.as_slice() else { return Err(format!("`{s}` is not FROM:TO:STEP in kg (e.g. 0:2:0.25)")) };
    let r =
        MassRange { from_kg: number(a, "FROM, kg")?, to_kg: number(b, "TO, kg")?, step_kg: number(st, "STEP, kg")? };
    r.masses().map_err(|e| e.to_string())?;
    Ok(r)
}

/// What a payload re-balances: the arm support's `d`, `b` or `c`, or a linkage parameter.
pub fn adjuster(s: &str) -> Result<Adjuster, String> {
    use poise_core::arm::design::ArmParam;
    Ok(match s.trim() {
        "d" => Adjuster::Arm(ArmParam::D),
        "b" => Adjuster::Arm(ArmParam::B),
        "c" => Adjuster::Arm(ArmParam::C),
        p => Adjuster::Param(param(p).map_err(|e| format!("{e} (or the arm support's d, b, c)"))?),
    })
}

/// `NAME=LO:HI` (SI): an adjustment's travel.
pub fn travel(s: &str) -> Result<(Adjuster, [f64; 2]), String> {
    let (name, r) = s.split_once('=').ok_or_else(|| format!("`{s}` is not NAME=LO:HI (e.g. d=0:0.08)"))?;
    let (lo, hi) = r.split_once(':').ok_or_else(|| format!("`{s}` is not NAME=LO:HI (e.g. d=0:0.08)"))?;
    let (lo, hi) = (number(lo, "LO")?, number(hi, "HI")?);
    if lo > hi {
        return Err(format!("`{s}`: LO must not be above HI"));
    }
    Ok((adjuster(name)?, [lo, hi]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the core's parsers asserted before they moved here.
    #[test]
    fn the_syntax_parses_into_types() {
        let c = column_choice(" Zeit , 1,Kraft ").unwrap();
        assert_eq!(
            (c.time.as_deref(), c.extension.as_deref(), c.force.as_deref()),
            (Some("Zeit"), Some("1"), Some("Kraft"))
        );
        assert!(column_choice("a,b").unwrap_err().contains("--columns"));
        assert!(column_choice("a,,c").is_err());
        assert_eq!(bounds("ay1=0.05:0.15").unwrap(), (Param::Ay(1), [0.05, 0.15]));
        assert!(bounds("ay1=0.15:0.05").is_err());
        assert_eq!(term("stretch-margin").unwrap(), Term { objective: Objective::StretchMargin, weight: 1.0 });
        assert_eq!(term("torque=0.2").unwrap().weight, 0.2);
        assert!(term("speed").unwrap_err().contains("stretch-margin"));
        assert!(term("torque=0").is_err());
        assert_eq!(constraint("k>0").unwrap(), Constraint::Stiffness { min_n_per_m: 0.0, strict: true });
        assert_eq!(constraint("k>=20").unwrap(), Constraint::Stiffness { min_n_per_m: 20.0, strict: false });
        assert_eq!(constraint("clearance=0").unwrap(), Constraint::Clearance(0.0));
        assert_eq!(constraint("stretch=1.32:2.3").unwrap(), Constraint::Stretch([1.32, 2.3]));
        assert!(constraint("stretch=3:2").is_err());
        assert!(constraint("stretch=0.5:2").is_err());
        assert!(constraint("clearance=5").is_err());
        assert_eq!(constraint("m2=0:2").unwrap(), Constraint::Box { param: Param::M(2), bounds: [0.0, 2.0] });
        assert_eq!(tolerance("k1=5%").unwrap(), Tolerance { param: Param::K(1), spread: Spread::Relative(0.05) });
        assert_eq!(tolerance("ax1=0.001").unwrap().spread, Spread::Absolute(0.001));
        assert!(tolerance("q9=1").is_err());
        assert!(tolerance("ax1").is_err());
        assert_eq!(link_point("3:0.254,0").unwrap(), Point { link: 3, local_m: [0.254, 0.0] });
        assert!(link_point("3:0.254").is_err());
        let m = mass_range("0:2:0.25").unwrap();
        assert_eq!(m.masses().unwrap().len(), 9);
        assert!(mass_range("2:0:0.25").is_err());
        // The end is kept where floating point would lose it.
        assert_eq!(mass_range("1.9:2:0.05").unwrap().masses().unwrap(), vec![1.9, 1.95, 2.0]);
        assert!(mass_range("0:2").is_err());
        use poise_core::arm::design::ArmParam;
        assert_eq!(travel("d=0:0.08").unwrap(), (Adjuster::Arm(ArmParam::D), [0.0, 0.08]));
        assert_eq!(travel("k1=0:400").unwrap(), (Adjuster::Param(Param::K(1)), [0.0, 400.0]));
        assert!(adjuster("q").is_err());
        assert!(travel("d=0.08:0").is_err());
    }
}
