//! Named design parameters (`L2`, `m3`, `sx2`, `ax1`, `k1`, `g`, ...).
//!
//! The names are those of the Cartesian stiffness-matrix method's papers and are part of the
//! CLI and project-file contract. Link indices are 1-based with link 1 the fixed world, so
//! link parameters start at 2; spring indices start at 1.

use std::fmt;
use std::str::FromStr;

use crate::error::CoreError;

/// A design parameter. All values are SI (m, kg, N/m, m/s²).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Param {
    /// Length of moving link u (m): `L{u}`.
    L(usize),
    /// Mass of moving link u (kg): `m{u}`.
    M(usize),
    /// Centre of mass of link u along its axis (m): `sx{u}`.
    Sx(usize),
    /// Centre of mass of link u normal to its axis (m): `sy{u}`.
    Sy(usize),
    /// Attachment of spring j on its proximal link, along the axis (m): `ax{j}`.
    Ax(usize),
    /// Attachment of spring j on its proximal link, normal to the axis (m): `ay{j}`.
    Ay(usize),
    /// Attachment of spring j on its distal link, along the axis (m): `bx{j}`.
    Bx(usize),
    /// Attachment of spring j on its distal link, normal to the axis (m): `by{j}`.
    By(usize),
    /// Stiffness of spring j (N/m): `k{j}`.
    K(usize),
    /// Gravitational acceleration (m/s²), acting in −y: `g`.
    G,
}

/// Physical dimension of a parameter, used for units in the UI and typical magnitudes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    Length,
    Mass,
    Stiffness,
    Acceleration,
}

impl Dimension {
    /// SI unit symbol.
    pub fn unit(self) -> &'static str {
        match self {
            Dimension::Length => "m",
            Dimension::Mass => "kg",
            Dimension::Stiffness => "N/m",
            Dimension::Acceleration => "m/s²",
        }
    }
}

/// Standard gravity, the default of `g`.
pub const STANDARD_GRAVITY: f64 = 9.81;

impl Param {
    /// The name's prefix (`"L"`, `"sx"`, ...).
    pub fn prefix(self) -> &'static str {
        match self {
            Param::L(_) => "L",
            Param::M(_) => "m",
            Param::Sx(_) => "sx",
            Param::Sy(_) => "sy",
            Param::Ax(_) => "ax",
            Param::Ay(_) => "ay",
            Param::Bx(_) => "bx",
            Param::By(_) => "by",
            Param::K(_) => "k",
            Param::G => "g",
        }
    }

    /// The link or spring index (0 for `g`).
    pub fn index(self) -> usize {
        match self {
            Param::L(i)
            | Param::M(i)
            | Param::Sx(i)
            | Param::Sy(i)
            | Param::Ax(i)
            | Param::Ay(i)
            | Param::Bx(i)
            | Param::By(i)
            | Param::K(i) => i,
            Param::G => 0,
        }
    }

    /// The same parameter of spring `j` (a spring's parameter renumbered; others as they are).
    pub fn with_spring(self, j: usize) -> Param {
        match self {
            Param::K(_) => Param::K(j),
            Param::Ax(_) => Param::Ax(j),
            Param::Ay(_) => Param::Ay(j),
            Param::Bx(_) => Param::Bx(j),
            Param::By(_) => Param::By(j),
            other => other,
        }
    }

    /// Whether the parameter belongs to a link (as opposed to a spring or `g`).
    pub fn is_link_param(self) -> bool {
        matches!(self, Param::L(_) | Param::M(_) | Param::Sx(_) | Param::Sy(_))
    }

    /// Whether the parameter belongs to a spring.
    pub fn is_spring_param(self) -> bool {
        matches!(self, Param::Ax(_) | Param::Ay(_) | Param::Bx(_) | Param::By(_) | Param::K(_))
    }

    pub fn dimension(self) -> Dimension {
        match self {
            Param::M(_) => Dimension::Mass,
            Param::K(_) => Dimension::Stiffness,
            Param::G => Dimension::Acceleration,
            _ => Dimension::Length,
        }
    }

    /// Value of a parameter that has not been set: 0, except `g` = 9.81 m/s².
    pub fn default_value(self) -> f64 {
        match self {
            Param::G => STANDARD_GRAVITY,
            _ => 0.0,
        }
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Param::G => f.write_str("g"),
            p => write!(f, "{}{}", p.prefix(), p.index()),
        }
    }
}

impl FromStr for Param {
    type Err = CoreError;

    /// Parses the exact names `L2`, `m3`, `sx2`, `sy3`, `ax1`, `ay1`, `bx1`, `by1`, `k1`, `g`.
    fn from_str(s: &str) -> Result<Param, CoreError> {
        let bad = || CoreError::BadParameterName(s.to_string());
        if s == "g" {
            return Ok(Param::G);
        }
        let split = s.find(|c: char| c.is_ascii_digit()).ok_or_else(bad)?;
        let (prefix, digits) = s.split_at(split);
        if digits.is_empty()
            || !digits.chars().all(|c| c.is_ascii_digit())
            || digits.starts_with('0')
            || digits.len() > 6
        {
            return Err(bad());
        }
        let i: usize = digits.parse().map_err(|_| bad())?;
        let p = match prefix {
            "L" => Param::L(i),
            "m" => Param::M(i),
            "sx" => Param::Sx(i),
            "sy" => Param::Sy(i),
            "ax" => Param::Ax(i),
            "ay" => Param::Ay(i),
            "bx" => Param::Bx(i),
            "by" => Param::By(i),
            "k" => Param::K(i),
            _ => return Err(bad()),
        };
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for name in ["L2", "m3", "sx2", "sy3", "ax1", "ay12", "bx1", "by2", "k1", "g"] {
            let p: Param = name.parse().unwrap();
            assert_eq!(p.to_string(), name);
        }
    }

    #[test]
    fn bad_names_are_refused() {
        for name in ["", "l2", "L", "L0", "L02", "x1", "k-1", "k1.5", "G", "gg", "sx", "k 1", "L2a"] {
            assert!(name.parse::<Param>().is_err(), "{name} should be refused");
        }
    }
}
