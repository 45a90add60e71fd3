//! The points a locus is traced for, shared by the locus and the keep-balanced tracker: a
//! spring's attachment or a centre of mass, with its two parameters and its link.

use crate::error::{CoreError, Result};
use crate::linkage::param::Param;

/// A curve ends where a stiffness follower grows past this multiple of its starting value
/// (towards a point where it would be infinite).
pub const STIFFNESS_GROWTH: f64 = 100.0;

/// Which point: a spring's attachment or a centre of mass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LocusPoint {
    /// A spring's attachment on its proximal body (`A1`).
    A(usize),
    /// A spring's attachment on its distal body (`B2`).
    B(usize),
    /// A centre of mass (`S3`).
    S(usize),
}

impl LocusPoint {
    pub fn params(self) -> [Param; 2] {
        match self {
            LocusPoint::A(j) => [Param::Ax(j), Param::Ay(j)],
            LocusPoint::B(j) => [Param::Bx(j), Param::By(j)],
            LocusPoint::S(u) => [Param::Sx(u), Param::Sy(u)],
        }
    }

    /// The link whose coordinates the point is given in; `None` when not in `linkage`.
    pub fn link(self, linkage: &crate::linkage::model::Linkage) -> Option<usize> {
        match self {
            LocusPoint::A(j) => linkage.springs().get(j.checked_sub(1)?).map(|s| s.from),
            LocusPoint::B(j) => linkage.springs().get(j.checked_sub(1)?).map(|s| s.to),
            LocusPoint::S(u) => (u >= 2 && u <= linkage.links()).then_some(u),
        }
    }

    pub fn name(self) -> String {
        match self {
            LocusPoint::A(j) => format!("A{j}"),
            LocusPoint::B(j) => format!("B{j}"),
            LocusPoint::S(u) => format!("S{u}"),
        }
    }
}

impl std::str::FromStr for LocusPoint {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<LocusPoint> {
        let bad = || {
            CoreError::Locus(format!("`{s}` is not a point: A1, B2 (a spring's attachments) or S3 (a centre of mass)"))
        };
        let (kind, num) = s.trim().split_at_checked(1).ok_or_else(bad)?;
        let n: usize = num.parse().map_err(|_| bad())?;
        match kind {
            "A" | "a" => Ok(LocusPoint::A(n)),
            "B" | "b" => Ok(LocusPoint::B(n)),
            "S" | "s" => Ok(LocusPoint::S(n)),
            _ => Err(bad()),
        }
    }
}
