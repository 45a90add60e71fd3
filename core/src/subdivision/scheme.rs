//! Spring subdivision: several physical zero-free-length springs that act exactly as one virtual
//! spring, so that the real springs go around the body while the virtual one keeps its place.
//!
//! A virtual spring of stiffness k pulls point Q (on body B) towards point P (on body A) with
//! F = −k(Q − P). A scheme replaces it by elements (springs between bodies, possibly through
//! floating knots); every element may be subdivided again, so a subdivision is a tree whose
//! leaves are physical springs. [`verify`] moves the bodies rigidly at random, puts every knot in
//! its equilibrium, and compares the resultant force and moment on each body with the virtual
//! spring's.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result};
use crate::math::rng::Rng;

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

/// A subdivision scheme and its parameters (lengths in m, angles in rad).
///
/// `plane_rad` turns the plane in which a scheme spreads its springs about the working line PQ:
/// 0 is the plane of the linkage (the offset normal to PQ in that plane), π/2 is out of it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "scheme")]
pub enum Scheme {
    /// Two springs (1 − a)k and a·k from P to Q1, Q2 on a rigid link of Q's body, Q their
    /// stiffness-weighted centre; the link spans `offset` normal to PQ.
    V {
        ratio: f64,
        offset: f64,
        #[serde(default)]
        plane_rad: f64,
    },
    /// Two springs between two rigid links, (1 − a)k and a·k, offsets `offset` at both ends:
    /// exact while the links stay parallel (a floating link on one side turns to stay parallel).
    Parallel {
        ratio: f64,
        offset: f64,
        #[serde(default)]
        plane_rad: f64,
    },
    /// Two springs in series through a knot at fraction `ratio` of PQ: k/h and k/(1 − h).
    Serial { ratio: f64 },
    /// Two V-shapes in series: a knot at fraction `ratio`; P split into two points `offset` apart,
    /// Q into two points `far_offset` apart (default `offset`; 0 keeps one spring to Q).
    X {
        ratio: f64,
        offset: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        far_offset: Option<f64>,
        #[serde(default)]
        plane_rad: f64,
    },
    /// Two V-shapes in parallel, in perpendicular planes: four springs of summed stiffness k.
    ParallelV {
        ratio: f64,
        offset: f64,
        #[serde(default)]
        plane_rad: f64,
    },
    /// A ring of `ring` springs of k/N from P to points on a circle of `radius` around Q in the
    /// plane normal to PQ: the springs lie on a cone around the working line. With `p_radius` > 0
    /// they start on a circle around P too (a cylinder when the radii are equal; exact, like the
    /// parallel scheme, while the two bodies do not turn relative to each other).
    Hollow {
        ring: usize,
        radius: f64,
        #[serde(default, skip_serializing_if = "is_zero")]
        p_radius: f64,
    },
}

impl Scheme {
    /// Every scheme's name as the CLI spells it, in the order of [`Scheme::name`].
    pub const NAMES: [&'static str; 6] = ["v", "parallel", "serial", "x", "parallel-v", "hollow"];

    /// The scheme's name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::V { .. } => "v",
            Scheme::Parallel { .. } => "parallel",
            Scheme::Serial { .. } => "serial",
            Scheme::X { .. } => "x",
            Scheme::ParallelV { .. } => "parallel-v",
            Scheme::Hollow { .. } => "hollow",
        }
    }

    /// A scheme's name as spelt in [`Scheme::NAMES`], or an error listing them.
    pub fn name_of(name: &str) -> Result<&'static str> {
        let name = name.trim();
        Scheme::NAMES.into_iter().find(|n| *n == name).ok_or_else(|| {
            CoreError::Subdivision(format!("scheme `{name}`: expected one of {}", Scheme::NAMES.join(", ")))
        })
    }

    /// A scheme by name with its parameters (those it does not use are ignored).
    pub fn from_name(name: &str, ratio: f64, offset: f64, ring: usize, radius: f64) -> Result<Scheme> {
        Ok(match Scheme::name_of(name)? {
            "v" => Scheme::V { ratio, offset, plane_rad: 0.0 },
            "parallel" => Scheme::Parallel { ratio, offset, plane_rad: 0.0 },
            "serial" => Scheme::Serial { ratio },
            "x" => Scheme::X { ratio, offset, far_offset: None, plane_rad: 0.0 },
            "parallel-v" => Scheme::ParallelV { ratio, offset, plane_rad: 0.0 },
            // "hollow", the last of the names.
            _ => Scheme::Hollow { ring, radius, p_radius: 0.0 },
        })
    }

    /// The theoretical condition for exactness (what [`verify`] then measures).
    pub fn exact_when(self) -> &'static str {
        match self {
            Scheme::Parallel { .. } => PARALLEL_CONDITION,
            Scheme::Hollow { p_radius, .. } if p_radius != 0.0 => PARALLEL_CONDITION,
            _ => ALWAYS,
        }
    }

    fn validate(self) -> Result<()> {
        let bad = |m: String| Err(CoreError::Subdivision(format!("{} scheme: {m}", self.name())));
        let ratio_ok = |r: f64| r.is_finite() && r > 0.0 && r < 1.0;
        let plane_ok = |p: f64| p.is_finite();
        match self {
            Scheme::V { ratio, offset, plane_rad }
            | Scheme::Parallel { ratio, offset, plane_rad }
            | Scheme::X { ratio, offset, plane_rad, .. }
            | Scheme::ParallelV { ratio, offset, plane_rad } => {
                if !ratio_ok(ratio) {
                    return bad(format!("ratio must be between 0 and 1, got {ratio}"));
                }
                if !offset.is_finite() || offset == 0.0 || offset.abs() > 1e3 {
                    return bad(format!(
                        "offset must be a finite non-zero length of at most 1 km, got {}",
                        crate::limits::show(offset)
                    ));
                }
                if !(plane_ok(plane_rad) && plane_rad.abs() <= 1e3) {
                    return bad(format!("plane angle must be finite, got {plane_rad}"));
                }
                if let Scheme::X { far_offset: Some(f), .. } = self
                    && !(f.is_finite() && f.abs() <= 1e3)
                {
                    return bad(format!("far offset must be a finite length, got {f}"));
                }
            }
            Scheme::Serial { ratio } => {
                if !ratio_ok(ratio) {
                    return bad(format!("ratio must be between 0 and 1, got {ratio}"));
                }
            }
            Scheme::Hollow { ring, radius, p_radius } => {
                if !(2..=1000).contains(&ring) {
                    return bad(format!("a ring needs 2 to 1000 springs, got {ring}"));
                }
                if !(radius.is_finite() && radius > 0.0 && radius <= 1e3) {
                    return bad(format!(
                        "radius must be a positive length of at most 1 km, got {}",
                        crate::limits::show(radius)
                    ));
                }
                if !(p_radius.is_finite() && (0.0..=1e3).contains(&p_radius)) {
                    return bad(format!("the radius at P must be zero or a positive length, got {p_radius}"));
                }
            }
        }
        Ok(())
    }

    /// How many elements the scheme makes of one spring.
    pub fn elements(self) -> usize {
        match self {
            Scheme::V { .. } | Scheme::Parallel { .. } | Scheme::Serial { .. } => 2,
            Scheme::X { offset, far_offset, .. } => {
                if far_offset.unwrap_or(offset) == 0.0 {
                    3
                } else {
                    4
                }
            }
            Scheme::ParallelV { .. } => 4,
            Scheme::Hollow { ring, .. } => ring,
        }
    }
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

const ALWAYS: &str = "always (any rigid motion of the bodies)";
const PARALLEL_CONDITION: &str = "the two links stay parallel (no relative rotation of the bodies)";

/// How to subdivide a spring: a scheme, and for each element it makes, how to subdivide that
/// element again (`null` or a missing list: a physical spring). This is what projects store.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    pub split: Scheme,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub children: Vec<Option<Plan>>,
}

impl Plan {
    pub fn new(split: Scheme) -> Plan {
        Plan { split, children: Vec::new() }
    }

    /// [`Plan::levels`], refused before it is made when the tree it describes would exceed
    /// [`MAX_LEAVES`] physical springs or [`MAX_FLOATING`] floating parts (the plan grows like
    /// the tree), or a scheme is invalid.
    pub fn from_levels(levels: &[Scheme]) -> Result<Option<Plan>> {
        let (mut floating, mut width) = (0.0f64, 1.0f64);
        for s in levels {
            s.validate()?;
            if matches!(s, Scheme::Serial { .. } | Scheme::X { .. }) {
                floating += width;
            }
            width *= s.elements() as f64;
            check_counts(width, floating)?;
        }
        Ok(Plan::levels(levels))
    }

    /// The plan that applies `levels` level by level (every element of a level alike). Its size
    /// grows like the tree's: [`Plan::from_levels`] checks it first.
    pub fn levels(levels: &[Scheme]) -> Option<Plan> {
        let (first, rest) = levels.split_first()?;
        let below = Plan::levels(rest);
        let children = if below.is_some() { vec![below; first.elements()] } else { Vec::new() };
        Some(Plan { split: *first, children })
    }

    /// The child plan of element `i` (None: a physical spring).
    pub fn child(&self, i: usize) -> Option<&Plan> {
        self.children.get(i).and_then(Option::as_ref)
    }

    /// The plan at a path of element indices (the empty path is this plan).
    pub fn at(&self, path: &[usize]) -> Option<&Plan> {
        match path.split_first() {
            None => Some(self),
            Some((i, rest)) => self.child(*i)?.at(rest),
        }
    }

    /// Mutable access along a path.
    pub fn at_mut(&mut self, path: &[usize]) -> Option<&mut Plan> {
        match path.split_first() {
            None => Some(self),
            Some((i, rest)) => self.children.get_mut(*i)?.as_mut()?.at_mut(rest),
        }
    }

    /// Sets (or with `None` removes) the subdivision of element `i`.
    pub fn set_child(&mut self, i: usize, plan: Option<Plan>) {
        let n = self.split.elements();
        if i >= n {
            return;
        }
        if self.children.len() != n {
            self.children = vec![None; n];
        }
        self.children[i] = plan;
        if self.children.iter().all(Option::is_none) {
            self.children.clear();
        }
    }

    /// Replaces the scheme, keeping the children that still have an element to go to.
    pub fn set_split(&mut self, split: Scheme) {
        self.split = split;
        let n = split.elements();
        if !self.children.is_empty() {
            self.children.resize(n, None);
        }
        if self.children.iter().all(Option::is_none) {
            self.children.clear();
        }
    }

    fn validate(&self) -> Result<()> {
        self.split.validate()?;
        let n = self.split.elements();
        if !self.children.is_empty() && self.children.len() != n {
            return Err(CoreError::Subdivision(format!(
                "a {} scheme makes {n} springs, but the plan lists {} of them",
                self.split.name(),
                self.children.len()
            )));
        }
        self.children.iter().flatten().try_for_each(Plan::validate)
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

/// The offset direction turned by `plane_rad` about the working line, and its perpendicular.
fn plane(n1: Vector3<f64>, n2: Vector3<f64>, plane_rad: f64) -> (Vector3<f64>, Vector3<f64>) {
    let (c, s) = (plane_rad.cos(), plane_rad.sin());
    (c * n1 + s * n2, -s * n1 + c * n2)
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
    let (m1, m2) = normals(if d.norm() > 0.0 { d } else { Vector3::x() });
    let el = |a: Vector3<f64>, b: Vector3<f64>, k: f64, pb: Body, qb: Body| Element {
        p: arr(a),
        q: arr(b),
        k,
        p_body: pb,
        q_body: qb,
    };
    let k = s.k;
    match scheme {
        Scheme::V { ratio: a, offset: w, plane_rad } => {
            let n1 = plane(m1, m2, plane_rad).0;
            // Q1, Q2 with (1 − a)Q1 + a·Q2 = Q, Q2 − Q1 = w·n1.
            let (q1, q2) = (q - a * w * n1, q + (1.0 - a) * w * n1);
            vec![el(p, q1, (1.0 - a) * k, s.p_body, s.q_body), el(p, q2, a * k, s.p_body, s.q_body)]
        }
        Scheme::Parallel { ratio: a, offset: w, plane_rad } => {
            let n1 = plane(m1, m2, plane_rad).0;
            let (o1, o2) = (-a * w * n1, (1.0 - a) * w * n1);
            vec![el(p + o1, q + o1, (1.0 - a) * k, s.p_body, s.q_body), el(p + o2, q + o2, a * k, s.p_body, s.q_body)]
        }
        Scheme::Serial { ratio: h } => {
            let x = p + h * d;
            let knot = knots.next();
            vec![el(p, x, k / h, s.p_body, knot), el(x, q, k / (1.0 - h), knot, s.q_body)]
        }
        Scheme::X { ratio: h, offset: w, far_offset, plane_rad } => {
            let n1 = plane(m1, m2, plane_rad).0;
            let x = p + h * d;
            let knot = knots.next();
            let (k1, k2) = (k / h, k / (1.0 - h));
            let wf = far_offset.unwrap_or(w);
            // Each half a symmetric V: from the knot to two points on the body, centred on P or Q.
            let mut out = vec![
                el(p - 0.5 * w * n1, x, 0.5 * k1, s.p_body, knot),
                el(p + 0.5 * w * n1, x, 0.5 * k1, s.p_body, knot),
            ];
            if wf == 0.0 {
                out.push(el(x, q, k2, knot, s.q_body));
            } else {
                out.push(el(x, q - 0.5 * wf * n1, 0.5 * k2, knot, s.q_body));
                out.push(el(x, q + 0.5 * wf * n1, 0.5 * k2, knot, s.q_body));
            }
            out
        }
        Scheme::ParallelV { ratio: a, offset: w, plane_rad } => {
            let (n1, n2) = plane(m1, m2, plane_rad);
            let mut out = Vec::new();
            for n in [n1, n2] {
                let (q1, q2) = (q - a * w * n, q + (1.0 - a) * w * n);
                out.push(el(p, q1, 0.5 * (1.0 - a) * k, s.p_body, s.q_body));
                out.push(el(p, q2, 0.5 * a * k, s.p_body, s.q_body));
            }
            out
        }
        Scheme::Hollow { ring, radius, p_radius } => (0..ring)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / ring as f64;
                let e = t.cos() * m1 + t.sin() * m2;
                el(p + p_radius * e, q + radius * e, k / ring as f64, s.p_body, s.q_body)
            })
            .collect(),
    }
}

fn check_top(top: &Element) -> Result<()> {
    if !(top.p.iter().chain(&top.q).all(|v| v.is_finite())) {
        return Err(CoreError::Subdivision("the virtual spring needs finite attachment points".into()));
    }
    if !(top.k.is_finite() && top.k > 0.0) {
        return Err(CoreError::Subdivision(format!(
            "the virtual spring needs a positive stiffness, got {}",
            crate::limits::show(top.k)
        )));
    }
    let far = top.p.iter().chain(&top.q).map(|v| v.abs()).fold(0.0, f64::max);
    if far > 1e3 || top.k > 1e9 {
        return Err(CoreError::Subdivision(format!(
            "the virtual spring leaves the range of numbers a mechanism has (attachments within 1 km, \
             stiffness at most 1e9 N/m): an attachment {} m from the origin, k = {} N/m",
            crate::limits::show(far),
            crate::limits::show(top.k)
        )));
    }
    Ok(())
}

/// Most physical springs in one tree.
pub const MAX_LEAVES: usize = 20_000;
/// Most floating knots and links in one tree (their equilibrium is one dense linear system).
pub const MAX_FLOATING: usize = 200;

fn check_counts(leaves: f64, floating: f64) -> Result<()> {
    if leaves > MAX_LEAVES as f64 {
        return Err(CoreError::Subdivision(format!("{leaves} physical springs is too many (at most {MAX_LEAVES})")));
    }
    if floating > MAX_FLOATING as f64 {
        return Err(CoreError::Subdivision(format!(
            "{floating} floating knots and links is too many (at most {MAX_FLOATING})"
        )));
    }
    Ok(())
}

/// A tree from the top spring and a list of schemes applied level by level: level 0 subdivides
/// the top spring, level 1 every element of level 0, and so on (an X-shape of V-shapes of
/// hollow rings is `[X, V, Hollow]`).
pub fn build(top: Element, levels: &[Scheme]) -> Result<Node> {
    match Plan::from_levels(levels)? {
        Some(plan) => build_plan(top, &plan),
        None => {
            check_top(&top)?;
            Ok(Node { spring: top, scheme: None, children: Vec::new() })
        }
    }
}

/// A tree from the top spring and a plan (each element subdivided its own way).
pub fn build_plan(top: Element, plan: &Plan) -> Result<Node> {
    check_top(&top)?;
    plan.validate()?;
    // Leaves grow exponentially with depth: refuse before building.
    fn count(plan: &Plan) -> (f64, f64) {
        let own = if matches!(plan.split, Scheme::Serial { .. } | Scheme::X { .. }) { 1.0 } else { 0.0 };
        (0..plan.split.elements()).fold((0.0, own), |(l, f), i| {
            let (cl, cf) = plan.child(i).map_or((1.0, 0.0), count);
            (l + cl, f + cf)
        })
    }
    let (leaves, floating) = count(plan);
    check_counts(leaves, floating)?;
    let mut knots = Knots::default();
    fn grow(s: Element, plan: Option<&Plan>, knots: &mut Knots) -> Node {
        match plan {
            None => Node { spring: s, scheme: None, children: Vec::new() },
            Some(plan) => {
                let children = split(&s, plan.split, knots)
                    .into_iter()
                    .enumerate()
                    .map(|(i, c)| grow(c, plan.child(i), knots))
                    .collect();
                Node { spring: s, scheme: Some(plan.split), children }
            }
        }
    }
    let tree = grow(top, Some(plan), &mut knots);
    if let Some(e) = tree
        .leaves()
        .into_iter()
        .find(|e| !(e.k.is_finite() && e.k > 0.0 && e.p.iter().chain(&e.q).all(|v| v.is_finite())))
    {
        return Err(CoreError::Subdivision(format!(
            "a physical spring leaves the range of numbers (k = {}, from {:?} to {:?}): scale the design down",
            e.k, e.p, e.q
        )));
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

    /// The plan that builds this tree (None for a single spring).
    pub fn plan(&self) -> Option<Plan> {
        let split = self.scheme?;
        let children: Vec<Option<Plan>> = self.children.iter().map(Node::plan).collect();
        let children = if children.iter().all(Option::is_none) { Vec::new() } else { children };
        Some(Plan { split, children })
    }

    /// Every node with its path of element indices, depth first (the root has the empty path).
    pub fn walk(&self) -> Vec<(Vec<usize>, &Node)> {
        fn go<'a>(n: &'a Node, path: &mut Vec<usize>, out: &mut Vec<(Vec<usize>, &'a Node)>) {
            out.push((path.clone(), n));
            for (i, c) in n.children.iter().enumerate() {
                path.push(i);
                go(c, path, out);
                path.pop();
            }
        }
        let mut out = Vec::new();
        go(self, &mut Vec::new(), &mut out);
        out
    }
}

/// Force and moment (about the world origin) on a body, from a set of springs at a pose.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
}

/// A leaf at a pose: both ends in world coordinates, its stiffness and its two bodies.
pub type PosedSpring = (Vector3<f64>, Vector3<f64>, f64, Body, Body);

/// The rigid motions of the two end bodies from the reference pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndMotion {
    pub fixed: Isometry3<f64>,
    pub moving: Isometry3<f64>,
}

impl EndMotion {
    pub fn identity() -> EndMotion {
        EndMotion { fixed: Isometry3::identity(), moving: Isometry3::identity() }
    }
}

/// The floating bodies (knots, floating links) of a set of leaves: each rigid, carrying its
/// attachment points, with its reference centre (the stiffness-weighted mean of its points).
#[derive(Debug, Clone)]
struct Floating {
    ids: Vec<usize>,
    centres: Vec<Vector3<f64>>,
}

impl Floating {
    fn of(leaves: &[&Element]) -> Floating {
        let mut ids: Vec<usize> = leaves
            .iter()
            .flat_map(|e| [e.p_body, e.q_body])
            .filter_map(|b| if let Body::Knot(i) = b { Some(i) } else { None })
            .collect();
        ids.sort_unstable();
        ids.dedup();
        let mut sums = vec![(Vector3::zeros(), 0.0); ids.len()];
        for e in leaves {
            for (b, x) in [(e.p_body, e.p), (e.q_body, e.q)] {
                if let Body::Knot(i) = b
                    && let Ok(r) = ids.binary_search(&i)
                {
                    sums[r].0 += e.k.abs() * v3(x);
                    sums[r].1 += e.k.abs();
                }
            }
        }
        let centres = sums.into_iter().map(|(s, w)| if w > 0.0 { s / w } else { s }).collect();
        Floating { ids, centres }
    }

    fn index(&self, b: Body) -> Option<usize> {
        if let Body::Knot(i) = b { self.ids.binary_search(&i).ok() } else { None }
    }
}

/// Each floating body's reference centre (knot number, point): the stiffness-weighted mean of
/// its attachment points, about which [`pose_leaves`] turns it.
pub fn floating_centres(leaves: &[&Element]) -> Vec<(usize, [f64; 3])> {
    let f = Floating::of(leaves);
    f.ids.into_iter().zip(f.centres.into_iter().map(arr)).collect()
}

/// Positions of every leaf end with the end bodies moved by `motion` and every floating body in
/// its equilibrium. A floating body's energy ½Σk|y − (c + T + R(x − c))|² is quadratic in the
/// translations T (solved together, one linear system) and a weighted Procrustes problem in each
/// rotation R (solved by SVD); the two are alternated until nothing moves.
pub fn pose_leaves(leaves: &[&Element], motion: &EndMotion) -> Result<Vec<PosedSpring>> {
    let fl = Floating::of(leaves);
    let n = fl.ids.len();
    let mut rot = vec![Matrix3::<f64>::identity(); n];
    let mut tr = vec![Vector3::<f64>::zeros(); n];
    let end = |b: Body, x: [f64; 3], rot: &[Matrix3<f64>], tr: &[Vector3<f64>]| -> Vector3<f64> {
        match b {
            Body::Fixed => motion.fixed * Point3::from(v3(x)),
            Body::Moving => motion.moving * Point3::from(v3(x)),
            Body::Knot(_) => {
                let r = fl.index(b).unwrap_or(0);
                let c = fl.centres.get(r).copied().unwrap_or_default();
                Point3::from(
                    c + tr.get(r).copied().unwrap_or_default() + rot.get(r).copied().unwrap_or_default() * (v3(x) - c),
                )
            }
        }
        .coords
    };
    let size = leaves.iter().flat_map(|e| [v3(e.p).norm(), v3(e.q).norm()]).fold(1e-9, f64::max);
    if n > 0 {
        let mut a = DMatrix::<f64>::zeros(n, n);
        for e in leaves {
            for (me, other) in [(e.p_body, e.q_body), (e.q_body, e.p_body)] {
                if let Some(r) = fl.index(me) {
                    a[(r, r)] += e.k;
                    if let Some(c) = fl.index(other) {
                        a[(r, c)] -= e.k;
                    }
                }
            }
        }
        let lu = a.lu();
        // Each floating body's attachment points relative to its centre: how far a rotation
        // moves them is what converges (a bar may turn about itself without moving anything).
        let mut offsets: Vec<Vec<Vector3<f64>>> = vec![Vec::new(); n];
        for e in leaves {
            for (b, x) in [(e.p_body, e.p), (e.q_body, e.q)] {
                if let Some(r) = fl.index(b) {
                    offsets[r].push(v3(x) - fl.centres[r]);
                }
            }
        }
        let mut last_move = f64::INFINITY;
        for _ in 0..500 {
            // Translations, given the rotations: Σ k (other − me) = 0 at every floating body.
            let zero = vec![Vector3::zeros(); n];
            let mut rhs = vec![DVector::<f64>::zeros(n); 3];
            for e in leaves {
                for ((me, mx), (other, ox)) in [((e.p_body, e.p), (e.q_body, e.q)), ((e.q_body, e.q), (e.p_body, e.p))]
                {
                    if let Some(r) = fl.index(me) {
                        let diff = end(other, ox, &rot, &zero) - end(me, mx, &rot, &zero);
                        for d in 0..3 {
                            rhs[d][r] += e.k * diff[d];
                        }
                    }
                }
            }
            let mut new_tr = vec![Vector3::zeros(); n];
            for d in 0..3 {
                let x = lu.solve(&rhs[d]).ok_or_else(|| {
                    CoreError::Subdivision("a floating knot has no equilibrium (zero total stiffness)".into())
                })?;
                for i in 0..n {
                    new_tr[i][d] = x[i];
                }
            }
            // Rotations, given the translations: weighted Procrustes of (x − c) onto (y − c − T).
            let mut h = vec![Matrix3::<f64>::zeros(); n];
            let mut h_scale = vec![0.0f64; n];
            for e in leaves {
                for ((me, mx), (other, ox)) in [((e.p_body, e.p), (e.q_body, e.q)), ((e.q_body, e.q), (e.p_body, e.p))]
                {
                    if let Some(r) = fl.index(me) {
                        let c = fl.centres[r];
                        let y = end(other, ox, &rot, &new_tr);
                        let (a, b) = (v3(mx) - c, y - c - new_tr[r]);
                        h[r] += e.k * a * b.transpose();
                        h_scale[r] += e.k.abs() * a.norm() * b.norm();
                    }
                }
            }
            let mut moved = 0.0f64;
            for r in 0..n {
                moved = moved.max((new_tr[r] - tr[r]).norm());
                tr[r] = new_tr[r];
                // A body whose springs all meet at its centre, or pull with no moment about it
                // (a V's weighted centre), is free to turn: any rotation is an equilibrium. Where
                // only some turns are free (a bar about itself), a proximal term keeps the last
                // rotation in those; it does not move the fixed point (its gradient vanishes
                // there), so the equilibrium found is the exact one.
                if h[r].norm() > 1e-12 * h_scale[r] && h_scale[r] > 0.0 {
                    let svd = (h[r] + 1e-3 * h_scale[r] * rot[r].transpose()).svd(true, true);
                    if let (Some(u), Some(vt)) = (svd.u, svd.v_t) {
                        let v = vt.transpose();
                        let det = (v * u.transpose()).determinant();
                        let fix = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, det.signum()));
                        let nr = v * fix * u.transpose();
                        let dr = nr - rot[r];
                        moved = offsets[r].iter().fold(moved, |m, o| m.max((dr * o).norm()));
                        rot[r] = nr;
                    }
                }
            }
            last_move = moved;
            if moved <= 1e-15 * size {
                break;
            }
        }
        if last_move > 1e-10 * size {
            return Err(CoreError::Subdivision(format!(
                "the floating parts did not settle (still moving {} after 500 steps)",
                crate::units::prefixed(last_move, "m", 3)
            )));
        }
    }
    Ok(leaves
        .iter()
        .map(|e| (end(e.p_body, e.p, &rot, &tr), end(e.q_body, e.q, &rot, &tr), e.k, e.p_body, e.q_body))
        .collect())
}

/// The resultant force and moment (about the world origin) of the springs on one body.
pub fn wrench_on(body: Body, springs: &[PosedSpring]) -> Wrench {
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

/// The size the errors are judged with: the farthest attachment from the origin (m).
pub fn reach(top: &Element, leaves: &[&Element]) -> f64 {
    leaves
        .iter()
        .flat_map(|e| [v3(e.p), v3(e.q)])
        .map(|v| v.norm())
        .fold(v3(top.q).norm().max(v3(top.p).norm()), f64::max)
        .max(1e-9)
}

/// The larger of two errors; a number that is not finite is the worst error, never a silent
/// zero.
pub fn worse(a: f64, b: f64) -> f64 {
    if b.is_finite() { a.max(b) } else { f64::INFINITY }
}

/// Relative force and moment errors of the leaves against the virtual spring at one motion.
pub fn wrench_errors(top: &Element, leaves: &[&Element], motion: &EndMotion) -> Result<(f64, f64)> {
    let virt = pose_leaves(&[top], motion)?;
    let real = pose_leaves(leaves, motion)?;
    Ok(wrench_errors_between(top, &virt, &real, reach(top, leaves)))
}

/// [`wrench_errors`] of the posed virtual spring (`virt`) and leaves (`real`), judged with
/// `size` ([`reach`]).
pub fn wrench_errors_between(top: &Element, virt: &[PosedSpring], real: &[PosedSpring], size: f64) -> (f64, f64) {
    let (mut fe, mut me) = (0.0f64, 0.0f64);
    for body in [Body::Fixed, Body::Moving] {
        let (a, b) = (wrench_on(body, virt), wrench_on(body, real));
        let fscale = a.force.norm().max(top.k.abs() * size * 1e-6).max(1e-300);
        fe = worse(fe, (a.force - b.force).norm() / fscale);
        me = worse(me, (a.moment - b.moment).norm() / (fscale * size));
    }
    (fe, me)
}

/// Errors at or below this count as exact (relative).
pub const EXACT_TOL: f64 = 1e-9;

/// What [`verify`] found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// Largest |ΔF| / |F| over the poses and both end bodies.
    pub max_force_error: f64,
    /// Largest |ΔM| / (|F|·size) over the poses and both end bodies.
    pub max_moment_error: f64,
    /// When the tree is exact, as measured: always, or only while the links stay parallel.
    pub exact_when: String,
    /// With translations only (no relative rotation): the parallel scheme's exact case.
    pub max_force_error_translation_only: f64,
    pub max_moment_error_translation_only: f64,
    pub poses: usize,
}

impl Check {
    pub fn exact(&self) -> bool {
        self.max_force_error <= EXACT_TOL && self.max_moment_error <= EXACT_TOL
    }

    /// The finding as a sentence part: `exact always (…)`, `exact only while the two links stay
    /// parallel (…)` or `never exact: …`.
    pub fn exactness(&self) -> String {
        if self.exact_when.starts_with("always") {
            format!("exact {}", self.exact_when)
        } else if let Some(why) = self.exact_when.strip_prefix("never") {
            format!("never exact{why}")
        } else {
            format!("exact only while {}", self.exact_when)
        }
    }
}

/// Moves the moving body at random (`poses` rigid motions; planar when every point has z = 0)
/// and compares the leaves' resultant wrench on each end body with the virtual spring's.
pub fn verify(tree: &Node, poses: usize, seed: u64) -> Result<Check> {
    let leaves = tree.leaves();
    let top = &tree.spring;
    let planar = leaves.iter().all(|e| e.p[2] == 0.0 && e.q[2] == 0.0) && top.p[2] == 0.0 && top.q[2] == 0.0;
    let size = reach(top, &leaves);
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
        let motion = EndMotion {
            fixed: Isometry3::identity(),
            moving: Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_rotation_matrix(&rot)),
        };
        let (virt, real) = (pose_leaves(&[top], &motion)?, pose_leaves(&leaves, &motion)?);
        let (f, m) = wrench_errors_between(top, &virt, &real, size);
        if translation_only {
            fe_t = worse(fe_t, f);
            me_t = worse(me_t, m);
        } else {
            fe = worse(fe, f);
            me = worse(me, m);
        }
    }
    let exact_when = if fe <= EXACT_TOL && me <= EXACT_TOL {
        ALWAYS.to_string()
    } else if fe_t <= EXACT_TOL && me_t <= EXACT_TOL {
        PARALLEL_CONDITION.to_string()
    } else {
        "never: the springs do not act as the virtual one".to_string()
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
    group_by_body(tree.leaves().iter().flat_map(|e| [(e.p_body, e.p), (e.q_body, e.q)]))
}

/// Attachment points grouped by the body that carries them, each point once, bodies in order.
pub fn group_by_body(ends: impl IntoIterator<Item = (Body, [f64; 3])>) -> Vec<(Body, Vec<[f64; 3]>)> {
    let mut map: std::collections::BTreeMap<Body, Vec<[f64; 3]>> = std::collections::BTreeMap::new();
    for (b, x) in ends {
        let pts = map.entry(b).or_default();
        if !pts.iter().any(|y| (v3(*y) - v3(x)).norm() <= 1e-12 * (1.0 + v3(x).norm())) {
            pts.push(x);
        }
    }
    map.into_iter().collect()
}

/// What a set of attachment points on one body is as a rigid part.
pub fn part_kind(points: &[[f64; 3]]) -> &'static str {
    let pts: Vec<Vector3<f64>> = points.iter().map(|p| v3(*p)).collect();
    let Some(first) = pts.first() else { return "point" };
    let span = pts.iter().map(|p| (p - first).norm()).fold(0.0, f64::max);
    if pts.len() == 1 || span <= 1e-12 * (1.0 + first.norm()) {
        return "point";
    }
    let far = pts.iter().max_by(|a, b| (*a - first).norm().total_cmp(&(*b - first).norm())).copied().unwrap_or(*first);
    let dir = (far - first).normalize();
    let off_line = pts.iter().map(|p| ((p - first) - dir * (p - first).dot(&dir)).norm()).fold(0.0, f64::max);
    if off_line <= 1e-9 * span {
        return "link";
    }
    let c: Vector3<f64> = pts.iter().sum::<Vector3<f64>>() / pts.len() as f64;
    let r: Vec<f64> = pts.iter().map(|p| (p - c).norm()).collect();
    let (lo, hi) = r.iter().fold((f64::INFINITY, 0.0f64), |(l, h), x| (l.min(*x), h.max(*x)));
    if pts.len() >= 3 && hi - lo <= 1e-9 * hi { "ring" } else { "plate" }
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

/// Clearance (m) of a spring [p, q] to a capsule (axis a→b, radius r): negative where the
/// spring cuts through it.
pub fn capsule_clearance(p: [f64; 3], q: [f64; 3], a: [f64; 3], b: [f64; 3], radius: f64) -> f64 {
    segment_distance(p, q, a, b) - radius
}

/// Clearance (m) of the leaves against a capsule (axis a→b, radius r) at the reference pose:
/// negative where a spring cuts through it.
pub fn clearance(tree: &Node, axis: ([f64; 3], [f64; 3]), radius: f64) -> f64 {
    tree.leaves().iter().map(|e| capsule_clearance(e.p, e.q, axis.0, axis.1, radius)).fold(f64::INFINITY, f64::min)
}
