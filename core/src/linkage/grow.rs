//! The building block (the method's fig. 4i): a link with a mass, hung from the fixed world by
//! two zero-free-length springs, acts on its joint like one zero-free-length spring. So a spring
//! from the world to the last link's distal joint can be replaced by a new distal link and two
//! springs from the world, the design staying balanced.
//!
//! With the new link's rotation R, its attachments p₁, p₂ (its own frame, origin at its joint
//! J) and centre of mass s, the block's energy is independent of R for every position of J when
//! k₁p₁ + k₂p₂ = 0 and, in complex numbers, k₁·conj(A₁)·p₁ + k₂·conj(A₂)·p₂ = −i·m·g·s. It then
//! acts on J as a spring of stiffness k₁ + k₂ from (k₁A₁ + k₂A₂ − m·g·ŷ)/(k₁ + k₂): equal to the
//! replaced spring (k, A) when k₁ + k₂ = k and k₁A₁ + k₂A₂ = k·A + m·g·ŷ. With p₁ at the new
//! link's distal joint (so the design can grow again) and k₁ = f·k, k₂ = (1 − f)·k:
//! p₂ = −(k₁/k₂)·p₁, A₁ − A₂ = m·g·(s_y, s_x)/(k₁·L), A₁ = A + (m·g·ŷ + k₂(A₁ − A₂))/k.

use crate::error::{CoreError, Result};
use crate::linkage::model::{Design, Linkage, SpringPair};
use crate::linkage::param::Param;

/// The link the block adds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewLink {
    pub length_m: f64,
    pub mass_kg: f64,
    /// Its centre of mass in its own frame (from its joint, x along the link).
    pub com_m: [f64; 2],
}

fn refuse(j: usize, why: String) -> CoreError {
    CoreError::Grow(format!("spring {j}: {why}"))
}

/// The design with spring `j` replaced by the building block on a new distal link: spring `j`
/// goes from the world to the new link's distal joint, and a new last spring from the world to
/// the new link behind its joint. `split` = f ∈ (0, 1) is spring j's share of the stiffness.
pub fn grow(design: &Design, j: usize, link: NewLink, split: f64) -> Result<Design> {
    let linkage = design.linkage();
    let springs = linkage.springs();
    let n = linkage.links();
    if j == 0 || j > springs.len() {
        return Err(refuse(j, format!("the model has springs 1..{}", springs.len())));
    }
    let sp = springs[j - 1];
    if sp.from != 1 {
        return Err(refuse(
            j,
            format!(
                "it starts on link {}, not on the fixed world (link 1): the block needs the world's fixed direction of gravity",
                sp.from
            ),
        ));
    }
    if sp.to != n {
        return Err(refuse(j, format!("it ends on link {}, not on the last link {n}", sp.to)));
    }
    let (k, ln) = (design.get(Param::K(j)), design.get(Param::L(n)));
    let b = [design.get(Param::Bx(j)), design.get(Param::By(j))];
    if (b[0] - ln).abs() > 1e-9 * ln.abs().max(1.0) || b[1].abs() > 1e-9 * ln.abs().max(1.0) {
        return Err(refuse(
            j,
            format!(
                "it ends at {} on link {n}, not at its distal joint {}: set bx{j} = {}, by{j} = 0 first",
                crate::units::point_mm(b[0], b[1]),
                crate::units::point_mm(ln, 0.0),
                crate::units::Unit::Length.show(ln)
            ),
        ));
    }
    if !(k.is_finite() && k > 0.0) {
        return Err(refuse(
            j,
            format!("its stiffness k{j} = {} must be positive", crate::units::Unit::Stiffness.show(k)),
        ));
    }
    if !(split.is_finite() && split > 0.0 && split < 1.0) {
        return Err(CoreError::Grow(format!("the split must be between 0 and 1, got {split}")));
    }
    let NewLink { length_m: l, mass_kg: m, com_m: s } = link;
    if !(l.is_finite() && l > 0.0 && m.is_finite() && m >= 0.0 && s.iter().all(|v| v.is_finite())) {
        return Err(CoreError::Grow(format!(
            "the new link needs a positive length, a mass ≥ 0 and a finite centre of mass (got L = {l} m, m = {m} kg, s = {s:?} m)"
        )));
    }
    let g = design.get(Param::G);
    let a = [design.get(Param::Ax(j)), design.get(Param::Ay(j))];
    let (k1, k2) = (split * k, (1.0 - split) * k);
    let p1 = [l, 0.0];
    let p2 = [-(k1 / k2) * l, 0.0];
    let delta = [m * g * s[1] / (k1 * l), m * g * s[0] / (k1 * l)];
    let a1 = [a[0] + k2 * delta[0] / k, a[1] + (m * g + k2 * delta[1]) / k];
    let a2 = [a1[0] - delta[0], a1[1] - delta[1]];

    let mut pairs: Vec<SpringPair> = springs.to_vec();
    pairs[j - 1].to = n + 1;
    pairs.push(SpringPair { from: 1, to: n + 1 });
    let grown = Linkage::new(n + 1, pairs)?;
    let mut d = design.restructured(grown, Some);
    let new = springs.len() + 1;
    let u = n + 1;
    for (p, v) in [
        (Param::L(u), l),
        (Param::M(u), m),
        (Param::Sx(u), s[0]),
        (Param::Sy(u), s[1]),
        (Param::K(j), k1),
        (Param::Ax(j), a1[0]),
        (Param::Ay(j), a1[1]),
        (Param::Bx(j), p1[0]),
        (Param::By(j), p1[1]),
        (Param::K(new), k2),
        (Param::Ax(new), a2[0]),
        (Param::Ay(new), a2[1]),
        (Param::Bx(new), p2[0]),
        (Param::By(new), p2[1]),
    ] {
        d.set(p, v)?;
    }
    Ok(d)
}
