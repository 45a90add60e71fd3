//! The locus of an attachment point or centre of mass: with the point's two parameters free and
//! chosen followers re-solved at each position, where the design can stay balanced, in the
//! point's link coordinates — a single point, a curve (traced by continuation) or a region.
//!
//! The kind comes from the balanced family at the start ([`super::solve::family`]) projected
//! onto the point's two parameters: rank 0 is a point, 1 a curve, 2 a region. A curve is traced
//! both ways by predictor (the family's tangent) and corrector (the coordinate that moves less
//! solved with the followers, the other fixed), until it leaves the radius, a stiffness follower
//! crosses zero or no balanced design is found. Every returned position is a solved and verified
//! design (the design equations and the energy check).

use serde::Serialize;

use crate::error::{CoreError, Result};
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::linkage::solve::{SolveOptions, SolveStatus, family};
use crate::linkage::track::Tracker;

pub use crate::linkage::point::{LocusPoint, STIFFNESS_GROWTH};

/// Most steps from the start to the radius along a curve.
pub const MAX_CURVE_STEPS: usize = 5000;

/// Point, curve or region.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LocusKind {
    Point,
    Curve,
    Region,
}

/// Where a point can be while the design stays balanced.
#[derive(Debug, Clone, Serialize)]
pub struct Locus {
    pub point: String,
    pub params: [String; 2],
    pub kind: LocusKind,
    pub dimension: usize,
    /// Positions (m, the point's link coordinates), each a verified balanced design.
    pub points: Vec<[f64; 2]>,
    /// A region's boundary (grid positions next to one that is not balanced or outside).
    pub boundary: Option<Vec<[f64; 2]>>,
    /// Where the point stood in the design given (m, its link's coordinates).
    pub given_m: [f64; 2],
    /// Where it was moved to first when that position is off the locus: the nearest balanced
    /// design found with the point and the followers free (`null` when it was on the locus).
    pub moved_to_m: Option<[f64; 2]>,
    pub notes: Vec<String>,
}

/// The design with the values `set` (the point's position, and starting values of unknowns)
/// and `unknowns` solved from there; `None` when not solved and verified.
fn balanced_with(design: &Design, set: &[(Param, f64)], unknowns: &[Param]) -> Option<Design> {
    let mut d = design.clone();
    for (p, v) in set {
        d.set(*p, *v).ok()?;
    }
    let opts = SolveOptions { guess: unknowns.iter().map(|u| (*u, d.get(*u))).collect(), ..SolveOptions::default() };
    let r = d.solve(unknowns, &opts).ok()?;
    let balanced = r.status == SolveStatus::Solved
        || (r.status == SolveStatus::Underdetermined
            && r.energy.balanced
            && r.max_relative_residual <= opts.residual_rel_tol);
    balanced.then_some(r.design)
}

/// The design with the point at `p` and the followers solved.
fn balanced_at(design: &Design, point: [Param; 2], p: [f64; 2], followers: &[Param]) -> Option<Design> {
    balanced_with(design, &[(point[0], p[0]), (point[1], p[1])], followers)
}

/// The locus of `point` with `followers` re-solved, within `radius_m` of its current position,
/// a curve traced in steps of a hundredth of the radius.
pub fn locus(design: &Design, point: LocusPoint, followers: &[Param], radius_m: f64) -> Result<Locus> {
    locus_with_step(design, point, followers, radius_m, radius_m / 100.0)
}

/// [`locus`] with a curve traced in steps of `step_m` (at most [`MAX_CURVE_STEPS`] each way).
pub fn locus_with_step(
    design: &Design,
    point: LocusPoint,
    followers: &[Param],
    radius_m: f64,
    step_m: f64,
) -> Result<Locus> {
    let linkage = design.linkage();
    let pp = point.params();
    for p in pp.iter().chain(followers) {
        linkage.require_var(*p)?;
    }
    if followers.iter().any(|f| pp.contains(f)) {
        return Err(CoreError::Locus(format!("the followers cannot include the point's own {} or {}", pp[0], pp[1])));
    }
    if !(radius_m.is_finite() && radius_m > 0.0 && radius_m <= 1e3) {
        return Err(CoreError::Locus(format!("the radius must be 0 to 1000 m, got {radius_m}")));
    }
    if !(step_m.is_finite() && step_m > 0.0 && step_m <= radius_m && radius_m / step_m <= MAX_CURVE_STEPS as f64) {
        return Err(CoreError::Locus(format!(
            "the step must be above 0 and at most the radius, with at most {MAX_CURVE_STEPS} steps to it; got {step_m} m for a radius of {radius_m} m"
        )));
    }
    let given = [design.get(pp[0]), design.get(pp[1])];
    let tracker = Tracker::new(design, point, followers)?;
    let mut notes = Vec::new();
    let (base, moved_to_m) = match tracker.hold(design, given).or_else(|| balanced_at(design, pp, given, followers)) {
        Some(b) => (b, None),
        None => {
            let near = project_onto(design, &tracker, pp, given, followers).map_err(|why| {
                CoreError::Locus(format!(
                    "no balanced design exists with {} and {} free: {why}; choose other followers",
                    point.name(),
                    followers.iter().map(|f| f.to_string()).collect::<Vec<_>>().join(", ")
                ))
            })?;
            let at = [near.get(pp[0]), near.get(pp[1])];
            notes.push(format!(
                "{} at {} is off the locus: moved to the nearest balanced position found, {}",
                point.name(),
                crate::units::point_mm(given[0], given[1]),
                crate::units::point_mm(at[0], at[1])
            ));
            (near, Some(at))
        }
    };
    let start = moved_to_m.unwrap_or(given);
    let mut all: Vec<Param> = pp.to_vec();
    all.extend_from_slice(followers);
    let fam = family(tracker.equations(), &base, &all, &[]);
    // The family projected onto the point's two parameters.
    let proj: Vec<[f64; 2]> = fam.tangent.iter().map(|t| [t[&pp[0].to_string()], t[&pp[1].to_string()]]).collect();
    let m = nalgebra::DMatrix::from_fn(2, proj.len().max(1), |r, c| proj.get(c).map_or(0.0, |v| v[r]));
    let sv = m.svd(true, false);
    let top = sv.singular_values.iter().fold(0.0f64, |a, b| a.max(*b));
    let rank = if top < 1e-9 { 0 } else { sv.singular_values.iter().filter(|s| **s > 1e-6 * top).count() };
    let names = [pp[0].to_string(), pp[1].to_string()];
    let stiffness: Vec<Param> = followers.iter().copied().filter(|f| matches!(f, Param::K(_))).collect();
    let (kind, points, boundary) = match rank {
        0 => (LocusKind::Point, vec![start], None),
        1 => {
            let u = sv.u.as_ref().map_or([1.0, 0.0], |u| [u[(0, 0)], u[(1, 0)]]);
            let h = step_m;
            let max_steps = (2.0 * radius_m / h).ceil() as usize;
            let mut pts = vec![start];
            for sign in [1.0, -1.0] {
                let (mut pos, mut d, mut dir) = (start, base.clone(), [sign * u[0], sign * u[1]]);
                let mut trail = Vec::new();
                for _ in 0..max_steps {
                    let pred = [pos[0] + h * dir[0], pos[1] + h * dir[1]];
                    if ((pred[0] - start[0]).powi(2) + (pred[1] - start[1]).powi(2)).sqrt() > radius_m {
                        notes.push(format!(
                            "{} side: leaves the radius {radius_m} m",
                            if sign > 0.0 { "one" } else { "other" }
                        ));
                        break;
                    }
                    // Corrector: the nearest balanced position to the prediction (warm Newton);
                    // failing that, the coordinate that moves more held and the other solved.
                    let solved = tracker.project(&d, pred).or_else(|| {
                        let (hold, free) = if dir[0].abs() >= dir[1].abs() { (0, 1) } else { (1, 0) };
                        let mut unknowns = followers.to_vec();
                        unknowns.push(pp[free]);
                        balanced_with(&d, &[(pp[hold], pred[hold]), (pp[free], pred[free])], &unknowns)
                    });
                    let Some(next) = solved else {
                        notes.push(format!("no balanced design beyond {}", crate::units::point_mm(pos[0], pos[1])));
                        break;
                    };
                    if let Some(k) = stiffness.iter().find(|k| next.get(**k) <= 0.0) {
                        notes.push(format!("{k} changes sign near {}", crate::units::point_mm(pos[0], pos[1])));
                        break;
                    }
                    if let Some(k) = stiffness.iter().find(|k| next.get(**k) > STIFFNESS_GROWTH * base.get(**k).abs()) {
                        notes.push(format!(
                            "{k} grows past {STIFFNESS_GROWTH} times its value near {}",
                            crate::units::point_mm(pos[0], pos[1])
                        ));
                        break;
                    }
                    let np = [next.get(pp[0]), next.get(pp[1])];
                    let step = [np[0] - pos[0], np[1] - pos[1]];
                    let len = (step[0] * step[0] + step[1] * step[1]).sqrt();
                    if len < 1e-12 {
                        notes.push(format!(
                            "{} side: stops at {}, no balanced position further on",
                            if sign > 0.0 { "one" } else { "other" },
                            crate::units::point_mm(pos[0], pos[1])
                        ));
                        break;
                    }
                    dir = [step[0] / len, step[1] / len];
                    pos = np;
                    d = next;
                    trail.push(pos);
                }
                if sign > 0.0 {
                    pts.extend(trail);
                } else {
                    trail.reverse();
                    trail.extend(pts);
                    pts = trail;
                }
            }
            (LocusKind::Curve, pts, None)
        }
        _ => {
            let (pts, edge) = region(&tracker, &base, pp, start, followers, &stiffness, radius_m);
            (LocusKind::Region, pts, Some(edge))
        }
    };
    Ok(Locus {
        point: point.name(),
        params: names,
        kind,
        dimension: rank,
        points,
        boundary,
        given_m: given,
        moved_to_m,
        notes,
    })
}

/// A region locus: the balanced positions on a 21 × 21 grid within `radius_m` of `start`
/// (every stiffness follower positive), and the grid points on its edge.
fn region(
    tracker: &Tracker,
    base: &Design,
    pp: [Param; 2],
    start: [f64; 2],
    followers: &[Param],
    stiffness: &[Param],
    radius_m: f64,
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let n = 21;
    let mut ok = vec![vec![false; n]; n];
    let mut pts = Vec::new();
    let at = |i: usize| -radius_m + 2.0 * radius_m * i as f64 / (n - 1) as f64;
    for (i, row) in ok.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            let (dx, dy) = (at(i), at(j));
            if dx * dx + dy * dy > radius_m * radius_m {
                continue;
            }
            let p = [start[0] + dx, start[1] + dy];
            if let Some(d) = tracker.hold(base, p).or_else(|| balanced_at(base, pp, p, followers))
                && !stiffness.iter().any(|k| d.get(*k) <= 0.0)
            {
                *cell = true;
                pts.push(p);
            }
        }
    }
    let mut edge = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let inside = |a: isize, b: isize| {
                a >= 0 && b >= 0 && (a as usize) < n && (b as usize) < n && ok[a as usize][b as usize]
            };
            if ok[i][j] {
                let (a, b) = (i as isize, j as isize);
                if !(inside(a - 1, b) && inside(a + 1, b) && inside(a, b - 1) && inside(a, b + 1)) {
                    edge.push([start[0] + at(i), start[1] + at(j)]);
                }
            }
        }
    }
    (pts, edge)
}

/// The balanced design nearest the point's position `given`, the point and the followers free:
/// a balanced design with both free (solved from `design`), then the tracker's nearest balanced
/// position to `given` from there. `Err` with the solver's reason where none exists.
fn project_onto(
    design: &Design,
    tracker: &Tracker,
    pp: [Param; 2],
    given: [f64; 2],
    followers: &[Param],
) -> std::result::Result<Design, String> {
    let mut all = followers.to_vec();
    all.extend(pp);
    let opts = SolveOptions { guess: all.iter().map(|u| (*u, design.get(*u))).collect(), ..SolveOptions::default() };
    let r = design.solve(&all, &opts).map_err(|e| e.to_string())?;
    let balanced = matches!(r.status, SolveStatus::Solved | SolveStatus::Underdetermined)
        && r.energy.balanced
        && r.max_relative_residual <= opts.residual_rel_tol;
    if !balanced {
        return Err(r.diagnosis().into_iter().next().unwrap_or_else(|| r.status.as_str().to_string()));
    }
    Ok(tracker.project(&r.design, given).unwrap_or(r.design))
}
