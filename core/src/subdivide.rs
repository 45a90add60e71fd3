//! Spring subdivision: several physical zero-free-length springs that act exactly as one virtual
//! spring, so that the real springs go around the body while the virtual one keeps its place.
//!
//! A virtual spring of stiffness k pulls point Q (on body B) towards point P (on body A) with
//! F = −k(Q − P). A scheme replaces it by elements (springs between bodies, possibly through
//! floating knots); every element may be subdivided again, so a subdivision is a tree whose
//! leaves are physical springs. [`verify`] moves the bodies rigidly at random, puts every knot in
//! its equilibrium, and compares the resultant force and moment on each body with the virtual
//! spring's.

use nalgebra::{DMatrix, DVector, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result};
use crate::rng::Rng;

/// A body: 0 is the fixed one (A of the top spring), 1 the moving one (B); knots are floating.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
pub enum Body {
    Fixed,
    Moving,
    /// A floating knot, numbered.
    Knot(usize),
}

impl Body {
    pub fn name(self) -> String {
        match self {
            Body::Fixed => "fixed".into(),
            Body::Moving => "moving".into(),
            Body::Knot(i) => format!("knot {i}"),
        }
    }

    pub fn kind(self) -> &'static str {
        match self {
            Body::Fixed => "fixed",
            Body::Moving => "moving",
            Body::Knot(_) => "floating",
        }
    }
}

/// A spring between a point on one body and a point on another (points in the reference pose,
/// world coordinates; a knot's point is its reference position).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Element {
    pub p: [f64; 3],
    pub q: [f64; 3],
    pub k: f64,
    pub p_body: Body,
    pub q_body: Body,
}

/// A subdivision scheme and its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "scheme")]
pub enum Scheme {
    /// Two springs (1 − a)k and a·k from P to Q1, Q2 on a rigid link of Q's body, Q their
    /// stiffness-weighted centre; the link spans `offset` normal to PQ.
    V { ratio: f64, offset: f64 },
    /// Two springs between two rigid links, (1 − a)k and a·k, offsets `offset` at both ends:
    /// exact while the links stay parallel.
    Parallel { ratio: f64, offset: f64 },
    /// Two springs in series through a knot at fraction `ratio` of PQ: k/h and k/(1 − h).
    Serial { ratio: f64 },
    /// Two V-shapes in series: a knot at fraction `ratio`, each half a V of width `offset`.
    X { ratio: f64, offset: f64 },
    /// Two V-shapes in parallel, in perpendicular planes: four springs of summed stiffness k.
    ParallelV { ratio: f64, offset: f64 },
    /// A ring of `ring` springs of k/N from P to points on a circle of `radius` around Q in the
    /// plane normal to PQ (the springs lie on a cone around the working line).
    Hollow { ring: usize, radius: f64 },
}

impl Scheme {
    /// When the scheme is exact.
    pub fn exact_when(self) -> &'static str {
        match self {
            Scheme::Parallel { .. } => "the two links stay parallel (no relative rotation of the bodies)",
            _ => "always (any rigid motion of the bodies)",
        }
    }

    fn validate(self) -> Result<()> {
        let bad = |m: String| Err(CoreError::Fit(format!("subdivision: {m}")));
        let ratio_ok = |r: f64| r.is_finite() && r > 0.0 && r < 1.0;
        match self {
            Scheme::V { ratio, offset }
            | Scheme::Parallel { ratio, offset }
            | Scheme::X { ratio, offset }
            | Scheme::ParallelV { ratio, offset } => {
                if !ratio_ok(ratio) {
                    return bad(format!("ratio must be between 0 and 1, got {ratio}"));
                }
                if !offset.is_finite() || offset == 0.0 {
                    return bad(format!("offset must be a finite non-zero length, got {offset}"));
                }
            }
            Scheme::Serial { ratio } => {
                if !ratio_ok(ratio) {
                    return bad(format!("ratio must be between 0 and 1, got {ratio}"));
                }
            }
            Scheme::Hollow { ring, radius } => {
                if !(2..=1000).contains(&ring) {
                    return bad(format!("a ring needs 2 to 1000 springs, got {ring}"));
                }
                if !(radius.is_finite() && radius > 0.0) {
                    return bad(format!("radius must be a positive length, got {radius}"));
                }
            }
        }
        Ok(())
    }
}

/// A node of a subdivision tree: a (virtual) spring, and how it is subdivided.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Node {
    pub spring: Element,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scheme: Option<Scheme>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub children: Vec<Node>,
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn arr(v: Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Two unit vectors normal to `d` and to each other (in the xy plane first, for planar designs).
fn normals(d: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let d = d.normalize();
    let mut n1 = Vector3::new(-d.y, d.x, 0.0);
    if n1.norm() < 1e-9 {
        n1 = Vector3::new(1.0, 0.0, 0.0);
    }
    let n1 = n1.normalize();
    (n1, d.cross(&n1).normalize())
}

/// Allocates knot numbers for a tree.
#[derive(Debug, Default)]
struct Knots(usize);

impl Knots {
    fn next(&mut self) -> Body {
        self.0 += 1;
        Body::Knot(self.0)
    }
}

fn split(s: &Element, scheme: Scheme, knots: &mut Knots) -> Vec<Element> {
    let (p, q) = (v3(s.p), v3(s.q));
    let d = q - p;
    let (n1, n2) = normals(if d.norm() > 0.0 { d } else { Vector3::x() });
    let el = |a: Vector3<f64>, b: Vector3<f64>, k: f64, pb: Body, qb: Body| Element {
        p: arr(a),
        q: arr(b),
        k,
        p_body: pb,
        q_body: qb,
    };
    let k = s.k;
    match scheme {
        Scheme::V { ratio: a, offset: w } => {
            // Q1, Q2 with (1 − a)Q1 + a·Q2 = Q, Q2 − Q1 = w·n1.
            let (q1, q2) = (q - a * w * n1, q + (1.0 - a) * w * n1);
            vec![el(p, q1, (1.0 - a) * k, s.p_body, s.q_body), el(p, q2, a * k, s.p_body, s.q_body)]
        }
        Scheme::Parallel { ratio: a, offset: w } => {
            let (o1, o2) = (-a * w * n1, (1.0 - a) * w * n1);
            vec![el(p + o1, q + o1, (1.0 - a) * k, s.p_body, s.q_body), el(p + o2, q + o2, a * k, s.p_body, s.q_body)]
        }
        Scheme::Serial { ratio: h } => {
            let x = p + h * d;
            let knot = knots.next();
            vec![el(p, x, k / h, s.p_body, knot), el(x, q, k / (1.0 - h), knot, s.q_body)]
        }
        Scheme::X { ratio: h, offset: w } => {
            let x = p + h * d;
            let knot = knots.next();
            let (k1, k2) = (k / h, k / (1.0 - h));
            // Each half a symmetric V: from the knot to two points on the body, centred on P or Q.
            vec![
                el(p - 0.5 * w * n1, x, 0.5 * k1, s.p_body, knot),
                el(p + 0.5 * w * n1, x, 0.5 * k1, s.p_body, knot),
                el(x, q - 0.5 * w * n1, 0.5 * k2, knot, s.q_body),
                el(x, q + 0.5 * w * n1, 0.5 * k2, knot, s.q_body),
            ]
        }
        Scheme::ParallelV { ratio: a, offset: w } => {
            let mut out = Vec::new();
            for n in [n1, n2] {
                let (q1, q2) = (q - a * w * n, q + (1.0 - a) * w * n);
                out.push(el(p, q1, 0.5 * (1.0 - a) * k, s.p_body, s.q_body));
                out.push(el(p, q2, 0.5 * a * k, s.p_body, s.q_body));
            }
            out
        }
        Scheme::Hollow { ring, radius } => (0..ring)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / ring as f64;
                let qi = q + radius * (t.cos() * n1 + t.sin() * n2);
                el(p, qi, k / ring as f64, s.p_body, s.q_body)
            })
            .collect(),
    }
}

/// A tree from the top spring and a list of schemes applied level by level: level 0 subdivides
/// the top spring, level 1 every element of level 0, and so on (an X-shape of V-shapes of
/// hollow rings is `[X, V, Hollow]`).
pub fn build(top: Element, levels: &[Scheme]) -> Result<Node> {
    for s in levels {
        s.validate()?;
    }
    if !(top.k.is_finite() && top.p.iter().chain(&top.q).all(|v| v.is_finite())) {
        return Err(CoreError::Fit("subdivision: the virtual spring needs finite points and stiffness".into()));
    }
    let mut knots = Knots::default();
    fn grow(s: Element, levels: &[Scheme], knots: &mut Knots) -> Node {
        match levels.split_first() {
            None => Node { spring: s, scheme: None, children: Vec::new() },
            Some((scheme, rest)) => {
                let children = split(&s, *scheme, knots).into_iter().map(|c| grow(c, rest, knots)).collect();
                Node { spring: s, scheme: Some(*scheme), children }
            }
        }
    }
    let tree = grow(top, levels, &mut knots);
    let leaves = tree.leaves().len();
    if leaves > 100_000 {
        return Err(CoreError::Fit(format!("subdivision: {leaves} physical springs is too many")));
    }
    Ok(tree)
}

impl Node {
    /// The physical springs.
    pub fn leaves(&self) -> Vec<&Element> {
        if self.children.is_empty() {
            vec![&self.spring]
        } else {
            self.children.iter().flat_map(|c| c.leaves()).collect()
        }
    }

    /// Every scheme used in the tree.
    pub fn schemes(&self) -> Vec<Scheme> {
        let mut v: Vec<Scheme> = self.scheme.into_iter().collect();
        for c in &self.children {
            v.extend(c.schemes());
        }
        v
    }
}

/// Force and moment (about the world origin) on each end body, from a set of springs at a pose.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
}

/// A leaf at a pose: both ends in world coordinates, its stiffness and its two bodies.
type PosedSpring = (Vector3<f64>, Vector3<f64>, f64, Body, Body);

/// Positions of every leaf end with the moving body moved by (R, t) and each knot at its
/// equilibrium: Σ k_i (x_i − X) = 0 over the springs at the knot (a linear system).
fn posed_leaves(leaves: &[&Element], rot: &Rotation3<f64>, t: &Vector3<f64>) -> Result<Vec<PosedSpring>> {
    let mut knots: Vec<usize> = leaves
        .iter()
        .flat_map(|e| [e.p_body, e.q_body])
        .filter_map(|b| if let Body::Knot(i) = b { Some(i) } else { None })
        .collect();
    knots.sort_unstable();
    knots.dedup();
    let idx = |i: usize| knots.binary_search(&i).ok();
    let place = |b: Body, x: [f64; 3]| -> Option<Vector3<f64>> {
        match b {
            Body::Fixed => Some(v3(x)),
            Body::Moving => Some(rot * v3(x) + t),
            Body::Knot(_) => None,
        }
    };
    let n = knots.len();
    let mut a = DMatrix::<f64>::zeros(n.max(1), n.max(1));
    let mut rhs = vec![DVector::<f64>::zeros(n.max(1)); 3];
    for e in leaves {
        for (me, other, ox) in [(e.p_body, e.q_body, e.q), (e.q_body, e.p_body, e.p)] {
            if let Body::Knot(i) = me {
                let r = idx(i).ok_or_else(|| CoreError::Fit("knot numbering".into()))?;
                a[(r, r)] += e.k;
                match (other, place(other, ox)) {
                    (Body::Knot(j), _) => {
                        let c = idx(j).ok_or_else(|| CoreError::Fit("knot numbering".into()))?;
                        a[(r, c)] -= e.k;
                    }
                    (_, Some(x)) => {
                        for d in 0..3 {
                            rhs[d][r] += e.k * x[d];
                        }
                    }
                    _ => {}
                }
            }
        }
    }
    let mut pos = vec![Vector3::zeros(); n];
    if n > 0 {
        let lu = a.lu();
        for d in 0..3 {
            let x = lu.solve(&rhs[d]).ok_or_else(|| {
                CoreError::Fit("subdivision: a knot has no equilibrium (zero total stiffness)".into())
            })?;
            for i in 0..n {
                pos[i][d] = x[i];
            }
        }
    }
    let at = |b: Body, x: [f64; 3]| -> Vector3<f64> {
        match b {
            Body::Knot(i) => idx(i).map_or(Vector3::zeros(), |r| pos[r]),
            other => place(other, x).unwrap_or_default(),
        }
    };
    Ok(leaves.iter().map(|e| (at(e.p_body, e.p), at(e.q_body, e.q), e.k, e.p_body, e.q_body)).collect())
}

fn wrench_on(body: Body, springs: &[PosedSpring]) -> Wrench {
    let mut w = Wrench::default();
    for (p, q, k, pb, qb) in springs {
        // The spring pulls its ends together: on the q end −k(q − p), on the p end +k(q − p).
        if *qb == body {
            let f = -*k * (q - p);
            w.force += f;
            w.moment += q.cross(&f);
        }
        if *pb == body {
            let f = *k * (q - p);
            w.force += f;
            w.moment += p.cross(&f);
        }
    }
    w
}

/// What [`verify`] found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// Largest |ΔF| / |F| over the poses and both end bodies.
    pub max_force_error: f64,
    /// Largest |ΔM| / (|F|·size) over the poses and both end bodies.
    pub max_moment_error: f64,
    /// When the schemes used are exact.
    pub exact_when: String,
    /// With translations only (no relative rotation): the parallel scheme's exact case.
    pub max_force_error_translation_only: f64,
    pub max_moment_error_translation_only: f64,
    pub poses: usize,
}

/// Moves the moving body at random (`poses` rigid motions; planar when every point has z = 0)
/// and compares the leaves' resultant wrench on each end body with the virtual spring's.
pub fn verify(tree: &Node, poses: usize, seed: u64) -> Result<Check> {
    let leaves = tree.leaves();
    let top = &tree.spring;
    let planar = leaves.iter().all(|e| e.p[2] == 0.0 && e.q[2] == 0.0) && top.p[2] == 0.0 && top.q[2] == 0.0;
    let size = leaves
        .iter()
        .flat_map(|e| [v3(e.p), v3(e.q)])
        .map(|v| v.norm())
        .fold(v3(top.q).norm().max(v3(top.p).norm()), f64::max)
        .max(1e-9);
    let mut rng = Rng::new(seed);
    let (mut fe, mut me, mut fe_t, mut me_t) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for i in 0..poses.max(1) {
        let translation_only = i % 2 == 1;
        let rot = if translation_only {
            Rotation3::identity()
        } else if planar {
            Rotation3::from_axis_angle(&Vector3::z_axis(), rng.range(-3.1, 3.1))
        } else {
            let axis = nalgebra::Unit::new_normalize(Vector3::new(rng.normal(), rng.normal(), rng.normal()));
            Rotation3::from_axis_angle(&axis, rng.range(-3.1, 3.1))
        };
        let t =
            Vector3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), if planar { 0.0 } else { rng.range(-1.0, 1.0) })
                * size;
        let virt = posed_leaves(&[top], &rot, &t)?;
        let real = posed_leaves(&leaves, &rot, &t)?;
        for body in [Body::Fixed, Body::Moving] {
            let (a, b) = (wrench_on(body, &virt), wrench_on(body, &real));
            let fscale = a.force.norm().max(top.k.abs() * size * 1e-6).max(1e-300);
            let f = (a.force - b.force).norm() / fscale;
            let m = (a.moment - b.moment).norm() / (fscale * size);
            if translation_only {
                fe_t = fe_t.max(f);
                me_t = me_t.max(m);
            } else {
                fe = fe.max(f);
                me = me.max(m);
            }
        }
    }
    let mut conditions: Vec<&str> = tree.schemes().iter().map(|s| s.exact_when()).collect();
    conditions.sort_unstable();
    conditions.dedup();
    let exact_when = if conditions.iter().any(|c| c.starts_with("the two links")) {
        "the two links stay parallel (no relative rotation of the bodies)".to_string()
    } else {
        "always (any rigid motion of the bodies)".to_string()
    };
    Ok(Check {
        max_force_error: fe,
        max_moment_error: me,
        exact_when,
        max_force_error_translation_only: fe_t,
        max_moment_error_translation_only: me_t,
        poses: poses.max(1),
    })
}

/// Points of each body in the reference pose (for listing the rigid parts).
pub fn bodies(tree: &Node) -> Vec<(Body, Vec<[f64; 3]>)> {
    let mut map: std::collections::BTreeMap<Body, Vec<[f64; 3]>> = std::collections::BTreeMap::new();
    for e in tree.leaves() {
        map.entry(e.p_body).or_default().push(e.p);
        map.entry(e.q_body).or_default().push(e.q);
    }
    for v in map.values_mut() {
        v.dedup();
    }
    map.into_iter().collect()
}

/// Smallest distance (m) between two segments [a0, a1] and [b0, b1].
pub fn segment_distance(a0: [f64; 3], a1: [f64; 3], b0: [f64; 3], b1: [f64; 3]) -> f64 {
    let (p1, q1, p2, q2) = (v3(a0), v3(a1), v3(b0), v3(b1));
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.dot(&d1), d2.dot(&d2), d2.dot(&r));
    let (s, t) = if a <= 1e-300 && e <= 1e-300 {
        (0.0, 0.0)
    } else if a <= 1e-300 {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= 1e-300 {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s = if denom > 1e-300 { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    ((p1 + d1 * s) - (p2 + d2 * t)).norm()
}

/// Clearance (m) of the leaves against a capsule (axis a→b, radius r) at the reference pose:
/// negative where a spring cuts through it.
pub fn clearance(tree: &Node, axis: ([f64; 3], [f64; 3]), radius: f64) -> f64 {
    tree.leaves().iter().map(|e| segment_distance(e.p, e.q, axis.0, axis.1) - radius).fold(f64::INFINITY, f64::min)
}
