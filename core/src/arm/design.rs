//! The reference device: a two-link mobile arm support (upper arm, lower arm) balanced by two
//! bi-articular zero-free-length springs from the fixed world (above and below the shoulder) to
//! the lower arm, its two design equations, adjustment rules, the same design as a general
//! linkage, and the test rig's ideal lines.
//!
//! Parameters (SI): `f` = k1/(k1 + k2), total stiffness `k`, `b` (distance between the two
//! lower-arm attachments), `c` (distance between the two fixed-world attachments), `d` (height
//! above the shoulder of the point splitting c in the ratio f), upper-arm length `L`, `s1`, `s2`
//! (centres of mass of the upper arm from the shoulder and of the lower arm from the elbow),
//! masses `m1`, `m2`, `g`, and `alpha`, the simultaneous rotation (rad) of the attachments.
//!
//! - Upper arm: m1·g·s1 + m2·g·L = k·d·L.
//! - Lower arm: m2·g·s2 = k·b·c·(1 − f)·f.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result};
use crate::linkage::model::{Design, Linkage};
use crate::linkage::param::{Param, STANDARD_GRAVITY};

/// An arm-support parameter. The names are the ones the thesis and the CLI use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ArmParam {
    /// f = k1/(k1 + k2), the share of the top spring.
    F,
    /// k, the total stiffness (N/m).
    K,
    /// b, between the two lower-arm attachments (m).
    B,
    /// c, between the two fixed-world attachments (m).
    C,
    /// d, the height above the shoulder of the point splitting c in the ratio f (m).
    D,
    /// L, the upper-arm length (m).
    L,
    /// s1, the upper arm's centre of mass from the shoulder (m).
    S1,
    /// s2, the lower arm's centre of mass from the elbow (m).
    S2,
    /// m1, the upper arm's mass (kg).
    M1,
    /// m2, the lower arm's mass (kg).
    M2,
    /// g (m/s²).
    G,
    /// alpha, the simultaneous rotation of the attachments (rad).
    Alpha,
}

impl ArmParam {
    /// Every parameter, in the order of the form.
    pub const ALL: [ArmParam; 12] = [
        ArmParam::F,
        ArmParam::K,
        ArmParam::B,
        ArmParam::C,
        ArmParam::D,
        ArmParam::L,
        ArmParam::S1,
        ArmParam::S2,
        ArmParam::M1,
        ArmParam::M2,
        ArmParam::G,
        ArmParam::Alpha,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ArmParam::F => "f",
            ArmParam::K => "k",
            ArmParam::B => "b",
            ArmParam::C => "c",
            ArmParam::D => "d",
            ArmParam::L => "L",
            ArmParam::S1 => "s1",
            ArmParam::S2 => "s2",
            ArmParam::M1 => "m1",
            ArmParam::M2 => "m2",
            ArmParam::G => "g",
            ArmParam::Alpha => "alpha",
        }
    }

    /// The kind of quantity, for its plausible range.
    pub fn kind(self) -> crate::limits::Kind {
        use crate::limits::Kind;
        match self {
            ArmParam::F => Kind::Ratio,
            ArmParam::K => Kind::Stiffness,
            ArmParam::B | ArmParam::C | ArmParam::D => Kind::Length,
            ArmParam::L | ArmParam::S1 | ArmParam::S2 => Kind::PositiveLength,
            ArmParam::M1 | ArmParam::M2 => Kind::Mass,
            ArmParam::G => Kind::Acceleration,
            ArmParam::Alpha => Kind::AngleRad,
        }
    }

    /// The unit it is shown in.
    pub fn unit(self) -> crate::units::Unit {
        use crate::units::Unit;
        match self {
            ArmParam::F => Unit::Ratio,
            ArmParam::K => Unit::Stiffness,
            ArmParam::B | ArmParam::C | ArmParam::D | ArmParam::L | ArmParam::S1 | ArmParam::S2 => Unit::Length,
            ArmParam::M1 | ArmParam::M2 => Unit::Mass,
            ArmParam::G => Unit::Acceleration,
            ArmParam::Alpha => Unit::Angle,
        }
    }

    /// Which of the two design equations (upper, lower) contain the parameter.
    pub fn equations(self) -> (bool, bool) {
        match self {
            ArmParam::M1 | ArmParam::S1 | ArmParam::D | ArmParam::L => (true, false),
            ArmParam::S2 | ArmParam::B | ArmParam::C | ArmParam::F => (false, true),
            ArmParam::M2 | ArmParam::K | ArmParam::G => (true, true),
            ArmParam::Alpha => (false, false),
        }
    }

    fn index(self) -> usize {
        self as usize
    }

    fn names() -> String {
        ArmParam::ALL.map(ArmParam::name).join(", ")
    }
}

impl std::fmt::Display for ArmParam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ArmParam {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<ArmParam> {
        ArmParam::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| CoreError::BadArmParameter { name: s.to_string(), expected: ArmParam::names() })
    }
}

/// One of the two design equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArmEquation {
    /// m1·g·s1 + m2·g·L = k·d·L.
    Upper,
    /// m2·g·s2 = k·b·c·(1 − f)·f.
    Lower,
}

impl ArmEquation {
    pub const ALL: [ArmEquation; 2] = [ArmEquation::Upper, ArmEquation::Lower];

    pub fn name(self) -> &'static str {
        match self {
            ArmEquation::Upper => "upper",
            ArmEquation::Lower => "lower",
        }
    }

    fn index(self) -> usize {
        match self {
            ArmEquation::Upper => 0,
            ArmEquation::Lower => 1,
        }
    }
}

impl std::str::FromStr for ArmEquation {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<ArmEquation> {
        match s {
            "upper" => Ok(ArmEquation::Upper),
            "lower" => Ok(ArmEquation::Lower),
            other => Err(CoreError::Arm(format!("equation `{other}`: expected upper or lower"))),
        }
    }
}

/// An arm-support design. Stored in project files as `{"values": {"f": …, "k": …, …}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ArmValues", into = "ArmValues")]
pub struct ArmDesign {
    values: [f64; 12],
}

/// The stored form of an [`ArmDesign`]: its values by name (a name that is not an arm
/// parameter is refused; a missing one is 0, g the standard gravity).
#[derive(Serialize, Deserialize)]
struct ArmValues {
    #[serde(deserialize_with = "crate::io::project::strict_map")]
    values: BTreeMap<String, f64>,
}

impl TryFrom<ArmValues> for ArmDesign {
    type Error = CoreError;
    fn try_from(v: ArmValues) -> Result<ArmDesign> {
        let mut d = ArmDesign::default();
        for (name, x) in v.values {
            let p: ArmParam = name.parse()?;
            d.values[p.index()] = x;
        }
        Ok(d)
    }
}

impl From<ArmDesign> for ArmValues {
    fn from(d: ArmDesign) -> ArmValues {
        ArmValues { values: d.by_name() }
    }
}

impl Default for ArmDesign {
    fn default() -> Self {
        let mut values = [0.0; 12];
        values[ArmParam::G.index()] = STANDARD_GRAVITY;
        ArmDesign { values }
    }
}

/// Balance errors (N·m): supplied minus needed torque; 0 when balanced.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BalanceError {
    /// k·d·L − (m1·g·s1 + m2·g·L).
    pub upper: f64,
    /// k·b·c·(1 − f)·f − m2·g·s2.
    pub lower: f64,
}

impl BalanceError {
    /// Whether each equation (upper arm, lower arm) is met to round-off, relative to the
    /// design's stiffness: the one rule the form and the CLI colour by.
    pub fn met(&self, k_n_per_m: f64) -> [bool; 2] {
        let tol = 1e-9 * (1.0 + k_n_per_m.abs());
        [self.upper.abs() < tol, self.lower.abs() < tol]
    }
}

impl ArmDesign {
    pub fn get(&self, p: ArmParam) -> f64 {
        self.values[p.index()]
    }

    pub fn set(&mut self, p: ArmParam, v: f64) -> Result<()> {
        crate::limits::check_magnitude(p.name(), v, p.kind())?;
        self.values[p.index()] = v;
        Ok(())
    }

    /// [`ArmDesign::set`] for a value an engineer types: lengths L, s1, s2 and the masses cannot
    /// be negative either.
    pub fn set_input(&mut self, p: ArmParam, v: f64) -> Result<()> {
        crate::limits::check(p.name(), v, p.kind())?;
        self.set(p, v)
    }

    /// Every parameter with its value, in the order of [`ArmParam::ALL`].
    pub fn values(&self) -> impl Iterator<Item = (ArmParam, f64)> + '_ {
        ArmParam::ALL.into_iter().map(|p| (p, self.get(p)))
    }

    /// The values by name, as project files and the CLI's JSON write them.
    pub fn by_name(&self) -> BTreeMap<String, f64> {
        self.values().map(|(p, x)| (p.name().to_string(), x)).collect()
    }

    /// Sets a value without the plausibility check (the solver's trial values).
    fn put(&mut self, p: ArmParam, v: f64) {
        self.values[p.index()] = v;
    }

    pub fn balance_error(&self) -> BalanceError {
        let v = |n| self.get(n);
        BalanceError {
            upper: v(ArmParam::K) * v(ArmParam::D) * v(ArmParam::L)
                - (v(ArmParam::M1) * v(ArmParam::G) * v(ArmParam::S1)
                    + v(ArmParam::M2) * v(ArmParam::G) * v(ArmParam::L)),
            lower: v(ArmParam::K) * v(ArmParam::B) * v(ArmParam::C) * (1.0 - v(ArmParam::F)) * v(ArmParam::F)
                - v(ArmParam::M2) * v(ArmParam::G) * v(ArmParam::S2),
        }
    }

    /// Relative balance error: each error over the size of its equation's terms.
    fn relative_error(&self) -> [f64; 2] {
        let v = |n| self.get(n);
        let e = self.balance_error();
        let su = (v(ArmParam::K) * v(ArmParam::D) * v(ArmParam::L)).abs()
            + (v(ArmParam::M1) * v(ArmParam::G) * v(ArmParam::S1)).abs()
            + (v(ArmParam::M2) * v(ArmParam::G) * v(ArmParam::L)).abs();
        let sl = (v(ArmParam::K) * v(ArmParam::B) * v(ArmParam::C) * (1.0 - v(ArmParam::F)) * v(ArmParam::F)).abs()
            + (v(ArmParam::M2) * v(ArmParam::G) * v(ArmParam::S2)).abs();
        [e.upper.abs() / su.max(1e-300), e.lower.abs() / sl.max(1e-300)]
    }

    /// Solves one design equation (`upper` or `lower`) for one of its parameters, leaving the
    /// other equation as it is.
    pub fn solve_equation(&mut self, equation: ArmEquation, unknown: ArmParam) -> Result<()> {
        let (upper, lower) = unknown.equations();
        let ok = match equation {
            ArmEquation::Upper => upper,
            ArmEquation::Lower => lower,
        };
        let equation_name = equation.name();
        if !ok {
            return Err(CoreError::Arm(format!("`{unknown}` does not appear in the {equation_name}-arm equation")));
        }
        let mut d = self.clone();
        let target = |d: &ArmDesign| {
            if equation == ArmEquation::Upper { d.balance_error().upper } else { d.balance_error().lower }
        };
        let x0 = d.get(unknown);
        let mut x = if x0 != 0.0 {
            x0
        } else if unknown == ArmParam::F {
            0.5
        } else {
            1.0
        };
        for _ in 0..100 {
            d.put(unknown, x);
            let r = target(&d);
            let h = 1e-7 * x.abs().max(1e-6);
            let mut dp = d.clone();
            dp.put(unknown, x + h);
            let slope = (target(&dp) - r) / h;
            if slope == 0.0 || !slope.is_finite() {
                return Err(CoreError::Arm(format!(
                    "the {equation_name}-arm equation does not depend on `{unknown}` here"
                )));
            }
            let nx = x - r / slope;
            let nx = if unknown == ArmParam::F { nx.clamp(1e-9, 1.0 - 1e-9) } else { nx };
            if (nx - x).abs() <= 1e-15 * x.abs().max(1.0) {
                x = nx;
                break;
            }
            x = nx;
        }
        d.put(unknown, x);
        if d.relative_error()[equation.index()] > 1e-9 {
            return Err(CoreError::Arm(format!("no solution of the {equation_name}-arm equation for `{unknown}`")));
        }
        *self = d;
        Ok(())
    }

    /// Solves for one or two parameters: each from a design equation that contains it (one
    /// unknown: its equation; two: both equations together, by Newton from several starts).
    pub fn solve(&mut self, unknowns: &[ArmParam]) -> Result<()> {
        if unknowns.is_empty() || unknowns.len() > 2 {
            return Err(CoreError::Arm("name one or two arm parameters to solve for".into()));
        }
        for u in unknowns {
            if *u == ArmParam::Alpha {
                return Err(CoreError::BadArmParameter {
                    name: u.to_string(),
                    expected: format!(
                        "a parameter of the design equations: {}",
                        ArmParam::ALL[..11].iter().map(|p| p.name()).collect::<Vec<_>>().join(", ")
                    ),
                });
            }
        }
        if unknowns.len() == 2 && unknowns[0] == unknowns[1] {
            return Err(CoreError::DuplicateUnknown(unknowns[0].to_string()));
        }
        let eq = |d: &ArmDesign, i: usize| if i == 0 { d.balance_error().upper } else { d.balance_error().lower };
        let rows: Vec<usize> = if unknowns.len() == 1 {
            match unknowns[0].equations() {
                (true, false) => vec![0],
                (false, true) => vec![1],
                _ => {
                    return Err(CoreError::Arm(format!(
                        "`{}` appears in both design equations: solve it together with a second parameter",
                        unknowns[0]
                    )));
                }
            }
        } else {
            let (a, b) = (unknowns[0].equations(), unknowns[1].equations());
            if !(a.0 || b.0) || !(a.1 || b.1) {
                return Err(CoreError::Arm(format!(
                    "{} and {} do not reach both design equations",
                    unknowns[0], unknowns[1]
                )));
            }
            vec![0, 1]
        };
        let n = unknowns.len();
        let start: Vec<f64> = unknowns.iter().map(|u| self.get(*u)).collect();
        let mut best: Option<(f64, ArmDesign)> = None;
        for s in 0..12 {
            let mut d = self.clone();
            for (i, u) in unknowns.iter().enumerate() {
                let x0 = start[i];
                let scale = if x0 != 0.0 {
                    x0
                } else if *u == ArmParam::F {
                    0.5
                } else {
                    1.0
                };
                let v = if s == 0 {
                    scale
                } else if *u == ArmParam::F {
                    0.05 + 0.9 * (s as f64 / 12.0)
                } else {
                    scale * (0.25 * s as f64)
                };
                d.put(*u, v);
            }
            for _ in 0..100 {
                let r: Vec<f64> = rows.iter().map(|&i| eq(&d, i)).collect();
                let mut j = nalgebra::DMatrix::zeros(rows.len(), n);
                for (c, u) in unknowns.iter().enumerate() {
                    let x = d.get(*u);
                    let h = 1e-7 * x.abs().max(1e-6);
                    let mut dp = d.clone();
                    dp.put(*u, x + h);
                    for (ri, &i) in rows.iter().enumerate() {
                        j[(ri, c)] = (eq(&dp, i) - r[ri]) / h;
                    }
                }
                let Some(step) =
                    j.clone().svd(true, true).solve(&(-nalgebra::DVector::from_vec(r.clone())), 1e-14).ok()
                else {
                    break;
                };
                for (c, u) in unknowns.iter().enumerate() {
                    let mut x = d.get(*u) + step[c];
                    if *u == ArmParam::F {
                        x = x.clamp(1e-9, 1.0 - 1e-9);
                    }
                    d.put(*u, x);
                }
                if step.norm() < 1e-15 {
                    break;
                }
            }
            let err = d.relative_error();
            let worst = rows.iter().map(|&i| err[i]).fold(0.0, f64::max);
            if worst.is_finite() && best.as_ref().is_none_or(|b| worst < b.0) {
                best = Some((worst, d));
            }
            if worst < 1e-12 {
                break;
            }
        }
        match best {
            Some((w, d)) if w < 1e-9 => {
                *self = d;
                Ok(())
            }
            Some((w, _)) => Err(CoreError::Arm(format!(
                "no solution for {}: the best attempt leaves a relative balance error of {}",
                unknowns.iter().map(|u| u.name()).collect::<Vec<_>>().join(", "),
                crate::units::Unit::Plain.residual(w)
            ))),
            None => Err(CoreError::Arm("no solution found".into())),
        }
    }

    /// Adjustments for an arm whose masses differ from the design: from the observed lift errors
    /// (the extra upward force the support should give, N: at the elbow for the upper arm, at the
    /// lower arm's centre of mass for the lower arm; positive when it lifts too little).
    pub fn adjustments(&self, lift_error_upper_n: f64, lift_error_lower_n: f64) -> Adjustment {
        let v = |n| self.get(n);
        // Upper: k·Δd·L = ΔF·L. Lower: k·f(1−f)·c·Δb = ΔF·s2 (or with b and c swapped).
        let kf = v(ArmParam::K) * v(ArmParam::F) * (1.0 - v(ArmParam::F));
        Adjustment {
            delta_d_mm: 1e3 * lift_error_upper_n / v(ArmParam::K),
            delta_b_mm: 1e3 * lift_error_lower_n * v(ArmParam::S2) / (kf * v(ArmParam::C)),
            delta_c_mm: 1e3 * lift_error_lower_n * v(ArmParam::S2) / (kf * v(ArmParam::B)),
        }
    }

    /// Adjustments for estimated masses: the lift errors they imply, then [`Self::adjustments`].
    pub fn adjustments_for_masses(&self, m1_kg: f64, m2_kg: f64) -> Adjustment {
        let mut d = self.clone();
        d.put(ArmParam::M1, m1_kg);
        d.put(ArmParam::M2, m2_kg);
        let e = d.balance_error();
        let v = |n| self.get(n);
        self.adjustments(-e.upper / v(ArmParam::L), -e.lower / v(ArmParam::S2))
    }

    /// The same design as a general linkage (links 2 and 3 the upper and lower arm; springs 1
    /// (top) and 2 (bottom) from the world to the lower arm). Returns the design and a note when
    /// α ≠ 0.
    /// The parameters in which `design` differs from this arm's linkage ([`ArmDesign::as_linkage`]),
    /// by name: empty while the linkage follows the arm's parameters, otherwise the ones an edit
    /// of the linkage itself moved (the arm form then no longer describes it).
    pub fn linkage_deviation(&self, design: &Design) -> Result<Vec<String>> {
        let (mine, _) = self.as_linkage()?;
        if mine.linkage() != design.linkage() {
            return Ok(vec!["the links and springs".to_string()]);
        }
        // L3, the lower arm's drawn length, is no arm parameter: the balance and the form do not
        // depend on it (the project sets it for the drawing), so an edit of it departs from nothing.
        Ok(mine
            .named_values()
            .into_iter()
            .zip(design.values())
            .filter(|((p, _), _)| *p != Param::L(3))
            .filter(|((_, a), b)| (a - *b).abs() > 1e-12 * (1.0 + a.abs().max(b.abs())))
            .map(|((p, _), _)| p.to_string())
            .collect())
    }

    pub fn as_linkage(&self) -> Result<(Design, Option<String>)> {
        let v = |n| self.get(n);
        let (f, k, b, c, d, a) =
            (v(ArmParam::F), v(ArmParam::K), v(ArmParam::B), v(ArmParam::C), v(ArmParam::D), v(ArmParam::Alpha));
        let linkage = Linkage::from_pairs(Some(3), &[(1, 3), (1, 3)])?;
        let mut des = Design::new(linkage);
        let (ca, sa) = (a.cos(), a.sin());
        // World attachments on the vertical through the shoulder, (1 − f)c above and f·c below the
        // force-free point D = (0, d), their stiffness-weighted centre; α turns them about D (and
        // the lower-arm pair about the elbow, their weighted centre), which keeps Σ k_j A_j and
        // Σ k_j B_j and so the planar balance.
        let rot = |p: [f64; 2]| [ca * p[0] - sa * p[1], sa * p[0] + ca * p[1]];
        let about_d = |r: [f64; 2]| {
            let q = rot(r);
            [q[0], d + q[1]]
        };
        let (t, bo) = (about_d([0.0, (1.0 - f) * c]), about_d([0.0, -f * c]));
        // Lower-arm attachments (1 − f)b ahead of and f·b behind the elbow, rotated by α.
        let b1 = rot([(1.0 - f) * b, 0.0]);
        let b2 = rot([-f * b, 0.0]);
        let set = |des: &mut Design, p: Param, x: f64| des.set(p, x);
        set(&mut des, Param::L(2), v(ArmParam::L))?;
        set(&mut des, Param::M(2), v(ArmParam::M1))?;
        set(&mut des, Param::Sx(2), v(ArmParam::S1))?;
        set(&mut des, Param::M(3), v(ArmParam::M2))?;
        set(&mut des, Param::Sx(3), v(ArmParam::S2))?;
        set(&mut des, Param::L(3), (v(ArmParam::S2) * 2.0).max(b))?;
        set(&mut des, Param::G, v(ArmParam::G))?;
        set(&mut des, Param::K(1), f * k)?;
        set(&mut des, Param::K(2), (1.0 - f) * k)?;
        for (j, (a, bb)) in [(t, b1), (bo, b2)].into_iter().enumerate() {
            let j = j + 1;
            set(&mut des, Param::Ax(j), a[0])?;
            set(&mut des, Param::Ay(j), a[1])?;
            set(&mut des, Param::Bx(j), bb[0])?;
            set(&mut des, Param::By(j), bb[1])?;
        }
        let note = (a != 0.0).then(|| {
            format!(
                "alpha = {a} rad: the rotated attachments keep the planar balance, but only alpha = 0 is balanced out of the plane as well"
            )
        });
        Ok((des, note))
    }
}

impl ArmDesign {
    /// The travel of adjustment `p` (d, b or c) on this frame, whose lower arm is
    /// `lower_arm_length_m` long, and the rule in words; `None` for another parameter.
    ///
    /// The lower-arm attachments sit (1 − f)·b ahead of and f·b behind the elbow, both within the
    /// lower arm: 0 ≤ b ≤ L3 / max(f, 1 − f). The world attachments sit d + (1 − f)·c above and
    /// f·c − d below the shoulder, both within the upper arm's length L (the project sets no
    /// frame): f·c − L ≤ d ≤ L − (1 − f)·c, and 0 ≤ c ≤ min((L − d)/(1 − f), (L + d)/f).
    pub fn travel(&self, p: ArmParam, lower_arm_length_m: f64) -> Option<([f64; 2], String)> {
        let show = |v: f64| crate::units::Unit::Length.show(v);
        let (f, c, d, l) = (self.get(ArmParam::F), self.get(ArmParam::C), self.get(ArmParam::D), self.get(ArmParam::L));
        let world = || format!("both world attachments within the upper arm's {} of the shoulder", show(l));
        match p {
            ArmParam::B => {
                let hi = lower_arm_length_m / f.max(1.0 - f).max(1e-9);
                Some((
                    [0.0, hi],
                    format!("both lower-arm attachments within the lower arm's {}", show(lower_arm_length_m)),
                ))
            }
            ArmParam::D => Some(([f * c - l, l - (1.0 - f) * c], world())),
            ArmParam::C => {
                let hi = ((l - d) / (1.0 - f).max(1e-9)).min((l + d) / f.max(1e-9)).max(0.0);
                Some(([0.0, hi], world()))
            }
            _ => None,
        }
    }
}

/// Adjustments in millimetres (UI edge): change d for the upper arm, b or c for the lower arm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Adjustment {
    pub delta_d_mm: f64,
    pub delta_b_mm: f64,
    pub delta_c_mm: f64,
}

/// The test rig: a structure of mass `ms_kg` with its centre `ss_m` from the shoulder.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rig {
    pub ms_kg: f64,
    pub ss_m: f64,
}

impl Rig {
    /// The rig structure's mass is not negative and both values are plausible.
    pub fn validate(&self) -> Result<()> {
        crate::limits::check("the rig's mass ms_kg", self.ms_kg, crate::limits::Kind::Mass)?;
        crate::limits::check("the rig's centre ss_m", self.ss_m, crate::limits::Kind::Length)?;
        Ok(())
    }
}

/// The ideal rig forces at one pose (N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IdealPoint {
    pub phi1_deg: f64,
    pub phi3_deg: f64,
    /// Type A: the one downward force at the elbow.
    pub f_a: f64,
    /// Type B: the force at the elbow and at the wrist.
    pub f_b1: f64,
    pub f_b2: f64,
}

impl ArmDesign {
    /// F_wr = m2·g and F_el = m1·g − m_s·g·s_s/L.
    pub fn rig_forces(&self, rig: &Rig) -> (f64, f64) {
        let v = |n| self.get(n);
        (
            v(ArmParam::M1) * v(ArmParam::G) - rig.ms_kg * v(ArmParam::G) * rig.ss_m / v(ArmParam::L),
            v(ArmParam::M2) * v(ArmParam::G),
        )
    }

    /// The ideal lines at elbow flexion φ1 and upper-arm elevation φ3 (degrees, the rig's edge).
    /// Type A: F_A = F_el + F_wr (L sin φ3 + s2 sin(φ1 + φ3)) / (L sin φ3); type B: F_el, F_wr.
    pub fn ideal(&self, rig: &Rig, phi1_deg: f64, phi3_deg: f64) -> IdealPoint {
        let (f_el, f_wr) = self.rig_forces(rig);
        let (p1, p3) = (phi1_deg.to_radians(), phi3_deg.to_radians());
        let (l, s2) = (self.get(ArmParam::L), self.get(ArmParam::S2));
        let f_a = f_el + f_wr * (l * p3.sin() + s2 * (p1 + p3).sin()) / (l * p3.sin());
        IdealPoint { phi1_deg, phi3_deg, f_a, f_b1: f_el, f_b2: f_wr }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference() -> ArmDesign {
        let mut a = ArmDesign::default();
        for (n, v) in [
            ("f", 2.0 / 3.0),
            ("b", 0.08),
            ("c", 0.15),
            ("d", 0.04),
            ("k", 480.0),
            ("L", 0.287),
            ("s1", 0.287),
            ("s2", 0.127),
        ] {
            a.set(n.parse().unwrap(), v).unwrap();
        }
        a
    }

    #[test]
    fn reference_masses_from_the_design_equations() {
        let mut a = reference();
        a.solve(&[ArmParam::M1, ArmParam::M2]).unwrap();
        // Lower: m2 = k b c f (1 − f) / (g s2); upper: m1 = (k d L − m2 g L) / (g s1).
        let m2 = 480.0 * 0.08 * 0.15 * (2.0 / 9.0) / (9.81 * 0.127);
        let m1 = (480.0 * 0.04 * 0.287 - m2 * 9.81 * 0.287) / (9.81 * 0.287);
        assert!(
            (a.get(ArmParam::M2) - m2).abs() < 1e-9 && (a.get(ArmParam::M1) - m1).abs() < 1e-9,
            "{} {}",
            a.get(ArmParam::M1),
            a.get(ArmParam::M2)
        );
        let e = a.balance_error();
        assert!(e.upper.abs() < 1e-10 && e.lower.abs() < 1e-10);
    }

    #[test]
    fn one_unknown_and_refusals() {
        let mut a = reference();
        a.set(ArmParam::M2, 1.0).unwrap();
        a.set(ArmParam::M1, 1.0).unwrap();
        a.solve(&[ArmParam::D]).unwrap();
        assert!(a.balance_error().upper.abs() < 1e-10);
        assert!(a.clone().solve(&[ArmParam::K]).is_err(), "k is in both equations");
        assert!("zz".parse::<ArmParam>().is_err());
        assert!(a.clone().solve(&[ArmParam::M1, ArmParam::M1]).is_err());
        assert!(a.clone().solve(&[ArmParam::M1, ArmParam::D]).is_err(), "both in the upper equation only");
        // f has two roots; the one near the start is found.
        a.solve(&[ArmParam::M1, ArmParam::F]).unwrap();
        assert!(a.get(ArmParam::F) > 0.0 && a.get(ArmParam::F) < 1.0);
        assert!(a.balance_error().lower.abs() < 1e-9);
        // One equation for a parameter the other one shares: only that equation is met.
        let mut b = reference();
        b.set(ArmParam::M1, 1.0).unwrap();
        b.solve_equation(ArmEquation::Lower, ArmParam::M2).unwrap();
        assert!(b.balance_error().lower.abs() < 1e-10);
        let m2 = 480.0 * 0.08 * 0.15 * (2.0 / 9.0) / (9.81 * 0.127);
        assert!((b.get(ArmParam::M2) - m2).abs() < 1e-9);
        assert!(b.clone().solve_equation(ArmEquation::Upper, ArmParam::S2).is_err());
        assert!("middle".parse::<ArmEquation>().is_err());
    }
}
