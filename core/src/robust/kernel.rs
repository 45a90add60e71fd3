//! The workspace kernel: a design's residual joint torques over many poses, fast. A
//! zero-free-length linkage's potential energy is a trigonometric polynomial in the absolute
//! link angles θ_u whose coefficients are the entries of K_t (the method's own form):
//!
//! U = K + Σ_u (C_u cos θ_u + S_u sin θ_u) + Σ_{u<v} (A_uv cos(θ_u − θ_v) + B_uv sin(θ_u − θ_v)).
//!
//! [`PoseTable`] holds the sines and cosines of a pose list once, for every design evaluated
//! over it; [`TrigLaw`] holds one design's coefficients (a few dozen multiply-adds to form), so
//! that the torques at a pose are a handful of multiply-adds. A banded spring is not
//! zero-free-length: its length at a pose is the square root of a trigonometric polynomial of
//! the same kind, and its tension comes from its band law. The point force (what a hand at a
//! point must add to hold the pose) needs the joints' positions, sums of the same sines and
//! cosines. A banded spring that a family of designs leaves where it is (in a Monte Carlo, the
//! springs no tolerance moves) has its stretches and their logarithms [`Kept`] over the table:
//! only its law is evaluated again, to the same bits. [`crate::linkage::energy`] stays the
//! independent check: the tests hold the two together to 1e-9.

use crate::bands::hyperelastic::{Model, ln_many};
use crate::bands::material::Material;
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use multiversion::multiversion;

pub use crate::coil::pulley::WireLaw;

/// The sines and cosines of a list of poses (absolute link angles θ_2..θ_n).
#[derive(Debug, Clone)]
pub struct PoseTable {
    /// Moving links.
    m: usize,
    poses: usize,
    /// Per pose: cos θ_u, sin θ_u (u = 2..n), then cos(θ_u − θ_v), sin(θ_u − θ_v) (u < v).
    cs: Vec<f64>,
    stride: usize,
    /// The same by column: `cols[k][p]` is entry k of pose p (for the bulk evaluations, which
    /// the compiler vectorises).
    cols: Vec<Vec<f64>>,
}

impl PoseTable {
    pub fn new(poses: &[Vec<f64>], moving_links: usize) -> PoseTable {
        let m = moving_links;
        let pairs = m * m.saturating_sub(1) / 2;
        let stride = 2 * m + 2 * pairs;
        let mut cs = Vec::with_capacity(stride * poses.len());
        for pose in poses {
            for u in 0..m {
                let t = pose.get(u).copied().unwrap_or(0.0);
                cs.push(t.cos());
                cs.push(t.sin());
            }
            for u in 0..m {
                for v in u + 1..m {
                    let t = pose.get(u).copied().unwrap_or(0.0) - pose.get(v).copied().unwrap_or(0.0);
                    cs.push(t.cos());
                    cs.push(t.sin());
                }
            }
        }
        let cols = (0..stride).map(|k| (0..poses.len()).map(|p| cs[p * stride + k]).collect()).collect();
        PoseTable { m, poses: poses.len(), cs, stride, cols }
    }

    pub fn len(&self) -> usize {
        self.poses
    }

    pub fn is_empty(&self) -> bool {
        self.poses == 0
    }

    fn row(&self, p: usize) -> &[f64] {
        &self.cs[p * self.stride..(p + 1) * self.stride]
    }
}

/// A point as a combination of the moving links' unit vectors e_u, e_u⊥ and the world's x̂, ŷ
/// (constant coefficients: the design's lengths and attachment coordinates).
#[derive(Debug, Clone)]
struct Combo(Vec<f64>);

impl Combo {
    fn zero(m: usize) -> Combo {
        Combo(vec![0.0; 2 * m + 2])
    }
}

/// A quadratic form Σ w_ij (v_i · v_j) over the basis, collapsed into trigonometric coefficients.
#[derive(Debug, Clone, Default, PartialEq)]
struct Trig {
    /// Per moving link: C_u (cos θ_u), S_u (sin θ_u).
    c: Vec<f64>,
    s: Vec<f64>,
    /// Per pair u < v (row order of [`PoseTable`]): A_uv, B_uv.
    a: Vec<f64>,
    b: Vec<f64>,
    /// The constant.
    k: f64,
}

impl Trig {
    fn new(m: usize) -> Trig {
        let pairs = m * m.saturating_sub(1) / 2;
        Trig { c: vec![0.0; m], s: vec![0.0; m], a: vec![0.0; pairs], b: vec![0.0; pairs], k: 0.0 }
    }

    fn pair(m: usize, u: usize, v: usize) -> usize {
        // Index of (u, v), u < v, in row order.
        u * m - u * (u + 1) / 2 + (v - u - 1)
    }

    /// Adds w (x · y) for two combinations.
    fn add_dot(&mut self, w: f64, x: &Combo, y: &Combo) {
        let m = self.c.len();
        let n = 2 * m + 2;
        for i in 0..n {
            if x.0[i] == 0.0 {
                continue;
            }
            for j in 0..n {
                if y.0[j] != 0.0 {
                    self.add_basis(w * x.0[i] * y.0[j], i, j, m);
                }
            }
        }
    }

    /// Adds w (v_i · v_j) for basis vectors i, j.
    fn add_basis(&mut self, w: f64, i: usize, j: usize, m: usize) {
        let world = |k: usize| k >= 2 * m;
        match (world(i), world(j)) {
            (true, true) => {
                if i == j {
                    self.k += w;
                }
            }
            (false, true) | (true, false) => {
                let (l, wd) = if world(j) { (i, j) } else { (j, i) };
                let (u, perp) = (l / 2, l % 2 == 1);
                let y = wd == 2 * m + 1;
                // e·x̂ = cos, e·ŷ = sin, e⊥·x̂ = −sin, e⊥·ŷ = cos.
                match (perp, y) {
                    (false, false) | (true, true) => self.c[u] += w,
                    (false, true) => self.s[u] += w,
                    (true, false) => self.s[u] -= w,
                }
            }
            (false, false) => {
                let (u, pu, v, pv) = (i / 2, i % 2 == 1, j / 2, j % 2 == 1);
                if u == v {
                    if pu == pv {
                        self.k += w;
                    }
                    return;
                }
                // e_u·e_v = e_u⊥·e_v⊥ = cos(θu − θv); e_u·e_v⊥ = sin(θu − θv); e_u⊥·e_v = −sin(θu − θv).
                let (lo, hi, flip) = if u < v { (u, v, 1.0) } else { (v, u, -1.0) };
                let p = Trig::pair(m, lo, hi);
                match (pu, pv) {
                    (false, false) | (true, true) => self.a[p] += w,
                    (false, true) => self.b[p] += flip * w,
                    (true, false) => self.b[p] -= flip * w,
                }
            }
        }
    }
}

/// Poses per block of [`TrigLaw::torques_all`]: a block's columns and buffers stay in the
/// first-level cache.
const BLOCK: usize = 128;

impl Trig {
    /// The value at poses `at` of the columns `cols`, into `out` (`at.len()` values).
    #[inline(always)]
    fn values(&self, cols: &[Vec<f64>], at: std::ops::Range<usize>, out: &mut [f64]) {
        let m = self.c.len();
        let out = &mut out[..at.len()];
        out.fill(self.k);
        for u in 0..m {
            let (cc, ss, c, s) = (&cols[2 * u][at.clone()], &cols[2 * u + 1][at.clone()], self.c[u], self.s[u]);
            for ((x, cv), sv) in out.iter_mut().zip(cc).zip(ss) {
                *x += c * cv + s * sv;
            }
        }
        for (q, (a, b)) in self.a.iter().zip(&self.b).enumerate() {
            let (cc, ss) = (&cols[2 * m + 2 * q][at.clone()], &cols[2 * m + 2 * q + 1][at.clone()]);
            for ((x, cv), sv) in out.iter_mut().zip(cc).zip(ss) {
                *x += a * cv + b * sv;
            }
        }
    }

    /// Adds ∂/∂θ_u of the form at poses `at`, times `scale[p]` (1 where `None`), into `grad[u]`.
    #[inline(always)]
    fn add_gradients(
        &self,
        cols: &[Vec<f64>],
        at: std::ops::Range<usize>,
        scale: Option<&[f64]>,
        grad: &mut [[f64; BLOCK]],
    ) {
        let (m, n) = (self.c.len(), at.len());
        let ones = [1.0; BLOCK];
        let w = &scale.unwrap_or(&ones)[..n];
        for u in 0..m {
            let (cc, ss, c, s) = (&cols[2 * u][at.clone()], &cols[2 * u + 1][at.clone()], self.c[u], self.s[u]);
            for (((x, cv), sv), w) in grad[u][..n].iter_mut().zip(cc).zip(ss).zip(w) {
                *x += w * (-c * sv + s * cv);
            }
        }
        let mut q = 0;
        for u in 0..m {
            for v in u + 1..m {
                let (cc, ss) = (&cols[2 * m + 2 * q][at.clone()], &cols[2 * m + 2 * q + 1][at.clone()]);
                let (a, b) = (self.a[q], self.b[q]);
                let (lo, hi) = grad.split_at_mut(v);
                let (gu, gv) = (&mut lo[u][..n], &mut hi[0][..n]);
                for ((((xu, xv), cv), sv), w) in gu.iter_mut().zip(gv.iter_mut()).zip(cc).zip(ss).zip(w) {
                    // d/dθu [A cos(θu−θv) + B sin(θu−θv)] = −A sin + B cos; d/dθv the opposite.
                    let d = w * (-a * sv + b * cv);
                    *xu += d;
                    *xv -= d;
                }
                q += 1;
            }
        }
    }
}

/// A banded spring: the half square of its length as a form, and its band law.
#[derive(Debug, Clone)]
struct BandedSpring {
    /// Its number (1-based).
    spring: usize,
    half_length2: Trig,
    law: BandLaw,
}

impl BandedSpring {
    /// Whether `kept` holds this spring's stretches: the same form and bands' geometry.
    fn is(&self, kept: &KeptSpring) -> bool {
        kept.spring == self.spring
            && kept.half_length2 == self.half_length2
            && kept.length0_m == self.law.length0_m
            && kept.mount_offset_m == self.law.mount_offset_m
    }
}

/// A banded spring's stretches over a pose table ([`BandLaw::stretches`]), kept for every
/// design evaluated over it that leaves the spring where it is (in a Monte Carlo, the springs
/// that no tolerance moves): only its law is evaluated again, to the same bits.
#[derive(Debug, Clone)]
struct KeptSpring {
    spring: usize,
    half_length2: Trig,
    length0_m: f64,
    mount_offset_m: f64,
    taut_l: Vec<f64>,
    lambda: Vec<f64>,
    ln: Vec<f64>,
}

/// The banded springs' stretches of one design over one [`PoseTable`] (see
/// [`TrigLaw::keep`]).
#[derive(Debug, Clone, Default)]
pub struct Kept {
    poses: usize,
    springs: Vec<KeptSpring>,
}

/// A band material's force law: the fitted hyperelastic model, its unloaded length and section.
#[derive(Debug, Clone)]
pub struct BandLaw {
    model: Model,
    pub parameters: Vec<f64>,
    length0_m: f64,
    area_m2: f64,
    bands: f64,
    mount_offset_m: f64,
}

impl BandLaw {
    /// The law of `bands` bands of `m` in parallel, `mount_offset_m` added to the spring's length.
    pub fn of(m: &Material, bands: u32, mount_offset_m: f64) -> Option<BandLaw> {
        let c = m.result.as_ref()?;
        Some(BandLaw {
            model: c.fit.model,
            parameters: c.fit.parameters.clone(),
            length0_m: m.geometry.length0_m,
            area_m2: m.geometry.strands as f64 * m.geometry.area_m2,
            bands: bands as f64,
            mount_offset_m,
        })
    }

    /// The bands' stretch at spring length `l`, and whether they are taut there; slack, the law is
    /// evaluated at a harmless stretch (1, where every law gives 0) whose result is not used.
    #[inline(always)]
    fn stretch(&self, l: f64) -> (f64, bool) {
        // Times the reciprocal (a loop-invariant the compiler hoists), not a division per pose.
        let x = (l + self.mount_offset_m) * (1.0 / self.length0_m);
        // A maximum, not a branch: the loop stores every stretch (no masked stores).
        (x.max(1.0), x > 1.0)
    }

    /// Per pose whose half squared length is in `q`: the spring's length where the bands are
    /// taut (0 where slack or of no length) into `taut_l`, the stretch into `lambda` (see
    /// [`BandLaw::stretch`]) and, for a law that reads it, ln stretch into `ln`.
    #[inline(always)]
    fn stretches(&self, q: &[f64], taut_l: &mut [f64], lambda: &mut [f64], ln: &mut [f64]) {
        let n = q.len();
        for ((lam, wl), &q) in lambda[..n].iter_mut().zip(taut_l.iter_mut()).zip(q) {
            let l = (2.0 * if q > 0.0 { q } else { 0.0 }).sqrt();
            let (x, taut) = self.stretch(l);
            // A pose of no length has no weight (T / l) to give.
            let taut = taut & (l > 0.0);
            *lam = x;
            *wl = if taut { l } else { 0.0 };
        }
        if self.model.uses_ln() {
            ln_many(&lambda[..n], &mut ln[..n]);
        }
    }

    /// The spring's tension over its length at every pose of [`BandLaw::stretches`]' values, into
    /// `w` (0 where the bands are slack): the tension is [`Material::band_force`] times the
    /// bands. `stress` is a buffer.
    #[inline(always)]
    fn weights(&self, taut_l: &[f64], lambda: &[f64], ln: &[f64], w: &mut [f64], stress: &mut [f64]) {
        let n = taut_l.len();
        let scale = self.bands * self.area_m2;
        self.model.stress_many_ln(&self.parameters, &lambda[..n], ln, &mut stress[..n]);
        for ((w, &l), s) in w[..n].iter_mut().zip(taut_l).zip(&stress[..n]) {
            *w = if l > 0.0 { scale * s / l } else { 0.0 };
        }
    }
}

/// One design over a [`PoseTable`]: its zero-free-length springs and weights as one form, its
/// banded springs each as a form and a law, its joints and a point for the point force.
#[derive(Debug, Clone)]
pub struct TrigLaw {
    m: usize,
    energy: Trig,
    banded: Vec<BandedSpring>,
    /// Springs realised as steel springs behind a wire and pulley.
    wired: Vec<WiredSpring>,
    /// Link lengths L_2..L_n.
    lengths: Vec<f64>,
}

/// Where a point sits: its link and its coordinates in the link's frame.
#[derive(Debug, Clone, Copy)]
pub struct LinkPoint {
    pub link: usize,
    pub local_m: [f64; 2],
}

impl TrigLaw {
    /// `design` with its springs made of bands where `bands` says (per spring, 1-based index − 1).
    pub fn new(design: &Design, bands: &[Option<BandLaw>]) -> TrigLaw {
        TrigLaw::with_wires(design, bands, &[])
    }

    /// [`TrigLaw::new`] with the springs of `wires` realised as steel springs behind a wire and
    /// pulley (their torques from the wire's exact path at every pose).
    pub fn with_wires(design: &Design, bands: &[Option<BandLaw>], wires: &[WireLaw]) -> TrigLaw {
        TrigLaw::build(design, |i| bands.get(i).and_then(Option::clone), wires)
    }

    /// [`TrigLaw::with_wires`] taking its band laws (no copies: a Monte Carlo builds one law per
    /// sample).
    pub fn with_laws(design: &Design, mut bands: Vec<Option<BandLaw>>, wires: &[WireLaw]) -> TrigLaw {
        TrigLaw::build(design, |i| bands.get_mut(i).and_then(Option::take), wires)
    }

    /// The law, spring i + 1's band law from `band(i)` (`None`: zero-free-length).
    fn build(design: &Design, mut band: impl FnMut(usize) -> Option<BandLaw>, wires: &[WireLaw]) -> TrigLaw {
        let n = design.linkage().links();
        let m = n - 1;
        let lengths: Vec<f64> = (2..=n).map(|u| design.get(Param::L(u))).collect();
        let g = design.get(Param::G);
        let mut energy = Trig::new(m);
        let mut banded = Vec::new();
        let yhat = {
            let mut c = Combo::zero(m);
            c.0[2 * m + 1] = 1.0;
            c
        };
        // Two buffers serve every point and spring vector.
        let (mut a, mut d) = (Combo::zero(m), Combo::zero(m));
        for u in 2..=n {
            link_point_into(m, &lengths, u, design.get(Param::Sx(u)), design.get(Param::Sy(u)), &mut a);
            energy.add_dot(design.get(Param::M(u)) * g, &a, &yhat);
        }
        let mut wired = Vec::new();
        for i in 0..design.linkage().springs().len() {
            if let Some(w) = wires.iter().find(|w| w.spring == i + 1) {
                wired.push(WiredSpring::of(design, &lengths, w));
                continue;
            }
            spring_vector_into(design, &lengths, i + 1, &mut a, &mut d);
            match band(i) {
                Some(law) => {
                    let mut half = Trig::new(m);
                    half.add_dot(0.5, &d, &d);
                    banded.push(BandedSpring { spring: i + 1, half_length2: half, law });
                }
                None => energy.add_dot(0.5 * design.get(Param::K(i + 1)), &d, &d),
            }
        }
        TrigLaw { m, energy, banded, wired, lengths }
    }

    /// The residual torque about every joint at every pose of `table` (as
    /// [`Design::joint_torques_at_with`]: the moment about joint i of the weights and spring
    /// forces on the links beyond it, −∂U/∂φ_i): `tau[i][p]` for joint i + 1 at pose p. A pose's
    /// torques do not depend on the other poses of the table, to the last bit.
    pub fn torques_all(&self, table: &PoseTable, bulk: &mut Bulk, tau: &mut Vec<Vec<f64>>) {
        self.torques_all_kept(table, &Kept::default(), bulk, tau);
    }

    /// Its banded springs' stretches over `table`, for [`TrigLaw::torques_all_kept`] of the
    /// designs that leave some of them where they are.
    pub fn keep(&self, table: &PoseTable) -> Kept {
        let n = table.len();
        let mut q = vec![0.0; n];
        let springs = self
            .banded
            .iter()
            .map(|s| {
                s.half_length2.values(&table.cols, 0..n, &mut q);
                let (mut taut_l, mut lambda, mut ln) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                s.law.stretches(&q, &mut taut_l, &mut lambda, &mut ln);
                KeptSpring {
                    spring: s.spring,
                    half_length2: s.half_length2.clone(),
                    length0_m: s.law.length0_m,
                    mount_offset_m: s.law.mount_offset_m,
                    taut_l,
                    lambda,
                    ln,
                }
            })
            .collect();
        Kept { poses: n, springs }
    }

    /// Per banded spring, its stretches in `kept` where they are its own over `table`.
    fn kept_of<'k>(&self, table: &PoseTable, kept: &'k Kept) -> Vec<Option<&'k KeptSpring>> {
        self.banded.iter().map(|s| kept.springs.iter().find(|k| kept.poses == table.len() && s.is(k))).collect()
    }

    /// The banded springs (their numbers) whose stretches `kept` serves over `table`.
    pub fn kept_springs(&self, table: &PoseTable, kept: &Kept) -> Vec<usize> {
        self.banded.iter().zip(self.kept_of(table, kept)).filter(|(_, k)| k.is_some()).map(|(s, _)| s.spring).collect()
    }

    /// [`TrigLaw::torques_all`] with the stretches of `kept` (of the same table) for the banded
    /// springs it holds unmoved: the same bits, without their lengths and logarithms.
    pub fn torques_all_kept(&self, table: &PoseTable, kept: &Kept, bulk: &mut Bulk, tau: &mut Vec<Vec<f64>>) {
        debug_assert_eq!(table.m, self.m, "a pose table of another linkage");
        let kept = self.kept_of(table, kept);
        let (m, n) = (self.m, table.len());
        tau.resize_with(m, Vec::new);
        for t in tau.iter_mut() {
            // Every entry is written below (no zeros to fill first).
            t.resize(n, 0.0);
        }
        bulk.grad.resize(m, [0.0; BLOCK]);
        for start in (0..n).step_by(BLOCK) {
            torques_block(self, &table.cols, start..(start + BLOCK).min(n), &kept, bulk, tau);
        }
    }

    /// The link lengths L_2..L_n.
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// The joints (the moving links).
    pub fn joints(&self) -> usize {
        self.m
    }

    /// The joints J_1..J_{n−1} and `point` in the world at pose `p`, into `joints` and returned.
    pub fn point_and_joints(
        &self,
        table: &PoseTable,
        p: usize,
        point: LinkPoint,
        joints: &mut Vec<[f64; 2]>,
    ) -> [f64; 2] {
        let row = table.row(p);
        joints.clear();
        let mut j = [0.0, 0.0];
        joints.push(j);
        for u in 0..self.m.saturating_sub(1) {
            j = [j[0] + self.lengths[u] * row[2 * u], j[1] + self.lengths[u] * row[2 * u + 1]];
            joints.push(j);
        }
        let u = point.link;
        let (c, s) = (row[2 * (u - 2)], row[2 * (u - 2) + 1]);
        let o = joints[u - 2];
        let [x, y] = point.local_m;
        [o[0] + x * c - y * s, o[1] + x * s + y * c]
    }
}

/// A point on link `u` at (x, y) in its frame: J_{u−1} + x e_u + y e_u⊥; on link 1, the fixed
/// world coordinates.
fn link_point(m: usize, lengths: &[f64], u: usize, x: f64, y: f64) -> Combo {
    let mut c = Combo::zero(m);
    link_point_into(m, lengths, u, x, y, &mut c);
    c
}

/// [`link_point`] into `c`.
fn link_point_into(m: usize, lengths: &[f64], u: usize, x: f64, y: f64, c: &mut Combo) {
    c.0.clear();
    c.0.resize(2 * m + 2, 0.0);
    if u == 1 {
        c.0[2 * m] = x;
        c.0[2 * m + 1] = y;
        return;
    }
    for w in 2..u {
        c.0[2 * (w - 2)] += lengths[w - 2];
    }
    c.0[2 * (u - 2)] += x;
    c.0[2 * (u - 2) + 1] += y;
}

/// Spring `j`'s vector B − A (attachment to attachment) into `out`; `a` is a buffer.
fn spring_vector_into(design: &Design, lengths: &[f64], j: usize, a: &mut Combo, out: &mut Combo) {
    let m = design.linkage().links() - 1;
    let s = design.linkage().springs()[j - 1];
    link_point_into(m, lengths, s.from, design.get(Param::Ax(j)), design.get(Param::Ay(j)), a);
    link_point_into(m, lengths, s.to, design.get(Param::Bx(j)), design.get(Param::By(j)), out);
    for (x, y) in out.0.iter_mut().zip(&a.0) {
        *x -= y;
    }
}

/// Every spring's vector B − A (attachment to attachment) as a combination.
fn spring_vectors(design: &Design, lengths: &[f64]) -> Vec<Combo> {
    let m = design.linkage().links() - 1;
    let mut a = Combo::zero(m);
    (1..=design.linkage().springs().len())
        .map(|j| {
            let mut d = Combo::zero(m);
            spring_vector_into(design, lengths, j, &mut a, &mut d);
            d
        })
        .collect()
}

/// Every spring's length over a [`PoseTable`]: the square root of its half squared length, a
/// form like the energy's.
#[derive(Debug, Clone)]
pub struct SpringLengths {
    half_length2: Vec<Trig>,
}

impl SpringLengths {
    pub fn new(design: &Design) -> SpringLengths {
        let n = design.linkage().links();
        let lengths: Vec<f64> = (2..=n).map(|u| design.get(Param::L(u))).collect();
        let half_length2 = spring_vectors(design, &lengths)
            .iter()
            .map(|d| {
                let mut t = Trig::new(n - 1);
                t.add_dot(0.5, d, d);
                t
            })
            .collect();
        SpringLengths { half_length2 }
    }

    /// The length of spring `spring` (1-based) at every pose of `table`, into `out`.
    pub fn lengths(&self, table: &PoseTable, spring: usize, out: &mut Vec<f64>) {
        out.clear();
        out.resize(table.len(), 0.0);
        if let Some(form) = self.half_length2.get(spring.wrapping_sub(1)) {
            form.values(&table.cols, 0..table.len(), out);
            for l in out.iter_mut() {
                *l = (2.0 * l.max(0.0)).sqrt();
            }
        }
    }
}

impl BandLaw {
    /// The spring's tension at every length of `lengths_m`, into `out` (as [`BandLaw::weights`]
    /// times the length: [`Material::band_force`] of the band's length, times the bands).
    pub fn tensions(&self, lengths_m: &[f64], out: &mut Vec<f64>) {
        let (stretch, taut): (Vec<f64>, Vec<bool>) = lengths_m.iter().map(|&l| self.stretch(l)).unzip();
        let mut stress = vec![0.0; stretch.len()];
        self.model.stress_many(&self.parameters, &stretch, &mut stress);
        out.clear();
        let scale = self.bands * self.area_m2;
        out.extend(stress.iter().zip(&taut).map(|(s, &t)| if t { scale * s } else { 0.0 }));
    }
}

/// Buffers [`TrigLaw::torques_all`] reuses (one block's).
#[derive(Debug, Default)]
pub struct Bulk {
    grad: Vec<[f64; BLOCK]>,
    q: Vec<f64>,
    w: Vec<f64>,
    taut_l: Vec<f64>,
    lambda: Vec<f64>,
    ln: Vec<f64>,
    stress: Vec<f64>,
}

/// One block of [`TrigLaw::torques_all`], compiled for AVX2 as well as the baseline and chosen
/// at run time: the same operations in the same order either way (no fused multiply-add), so
/// the same bits.
#[multiversion(targets("x86_64+avx2"))]
fn torques_block(
    law: &TrigLaw,
    cols: &[Vec<f64>],
    at: std::ops::Range<usize>,
    kept: &[Option<&KeptSpring>],
    bulk: &mut Bulk,
    tau: &mut [Vec<f64>],
) {
    let (m, n) = (law.m, at.len());
    for g in bulk.grad.iter_mut() {
        g[..n].fill(0.0);
    }
    for b in [&mut bulk.q, &mut bulk.w, &mut bulk.taut_l, &mut bulk.lambda, &mut bulk.ln, &mut bulk.stress] {
        b.resize(BLOCK, 0.0);
    }
    law.energy.add_gradients(cols, at.clone(), None, &mut bulk.grad);
    for (s, kept) in law.banded.iter().zip(kept) {
        // U_j' = T dl = (T / l) d(½ l²).
        match kept {
            Some(k) => s.law.weights(
                &k.taut_l[at.clone()],
                &k.lambda[at.clone()],
                &k.ln[at.clone()],
                &mut bulk.w,
                &mut bulk.stress,
            ),
            None => {
                s.half_length2.values(cols, at.clone(), &mut bulk.q);
                s.law.stretches(&bulk.q[..n], &mut bulk.taut_l, &mut bulk.lambda, &mut bulk.ln);
                s.law.weights(&bulk.taut_l[..n], &bulk.lambda[..n], &bulk.ln[..n], &mut bulk.w, &mut bulk.stress);
            }
        }
        s.half_length2.add_gradients(cols, at.clone(), Some(&bulk.w), &mut bulk.grad);
    }
    // φ_i turns links i+1..n: τ_i = −Σ_{w ≥ i+1} ∂U/∂θ_w.
    let mut acc = [0.0; BLOCK];
    for i in (0..m).rev() {
        for ((a, g), t) in acc[..n].iter_mut().zip(&bulk.grad[i][..n]).zip(&mut tau[i][at.clone()]) {
            *a += g;
            *t = -*a;
        }
    }
    for w in &law.wired {
        for p in at.clone() {
            w.add_torques(cols, p, tau);
        }
    }
}

/// A [`WireLaw`] on its links: A and B as combinations, the joints between its links and the
/// link A rides on.
#[derive(Debug, Clone)]
struct WiredSpring {
    law: WireLaw,
    a: Combo,
    b: Combo,
    /// A's link (1: the world).
    from: usize,
    /// (joint index, its position) for the joints between A's link and B's.
    joints: Vec<(usize, Combo)>,
    m: usize,
}

impl WiredSpring {
    fn of(design: &Design, lengths: &[f64], w: &WireLaw) -> WiredSpring {
        let m = design.linkage().links() - 1;
        let s = design.linkage().springs()[w.spring - 1];
        let j = w.spring;
        WiredSpring {
            law: w.clone(),
            a: link_point(m, lengths, s.from, design.get(Param::Ax(j)), design.get(Param::Ay(j))),
            b: link_point(m, lengths, s.to, design.get(Param::Bx(j)), design.get(Param::By(j))),
            from: s.from,
            // Joint i turns links i+1..n; it sits at link i+1's proximal end.
            joints: (s.from..s.to).map(|i| (i, link_point(m, lengths, i + 1, 0.0, 0.0))).collect(),
            m,
        }
    }

    /// A combination's point at pose `p` of the columns.
    fn at(&self, c: &Combo, cols: &[Vec<f64>], p: usize) -> [f64; 2] {
        let m = self.m;
        let (mut x, mut y) = (c.0[2 * m], c.0[2 * m + 1]);
        for u in 0..m {
            let (cu, su) = (cols[2 * u][p], cols[2 * u + 1][p]);
            let (a, b) = (c.0[2 * u], c.0[2 * u + 1]);
            x += a * cu - b * su;
            y += a * su + b * cu;
        }
        [x, y]
    }

    /// Adds its wire's moments about the joints between its links at pose `p` (as
    /// [`crate::coil::pulley::wire_at`] counts them): (B − J_i) × (−T t), T = n k (s − δ) while the
    /// coils are open, none where the wire is slack (or B on the pulley).
    fn add_torques(&self, cols: &[Vec<f64>], p: usize, tau: &mut [Vec<f64>]) {
        let (a, b) = (self.at(&self.a, cols, p), self.at(&self.b, cols, p));
        let axis =
            if self.from >= 2 { [cols[2 * (self.from - 2)][p], cols[2 * (self.from - 2) + 1][p]] } else { [1.0, 0.0] };
        let d = [b[0] - a[0], b[1] - a[1]];
        let rel = [axis[0] * d[0] + axis[1] * d[1], -axis[1] * d[0] + axis[0] * d[1]];
        let Some(path) = self.law.pulley.path(rel) else { return };
        let tension = self.law.tension(path.length_m - self.law.offset_m);
        if tension == 0.0 {
            return;
        }
        let t = crate::coil::pulley::to_world(axis, path.direction);
        for (i, jc) in &self.joints {
            let j = self.at(jc, cols, p);
            let r = [b[0] - j[0], b[1] - j[1]];
            tau[i - 1][p] -= tension * (r[0] * t[1] - r[1] * t[0]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linkage::energy::PoseGeometry;

    /// A bundled project's name, balanced design, band laws, materials and banded springs.
    type Case = (String, Design, Vec<Option<BandLaw>>, Vec<Material>, Vec<crate::bands::material::SpringBands>);

    /// Every bundled project, balanced, with its band laws.
    fn designs() -> Vec<Case> {
        let mut out = Vec::new();
        for name in ["paper1-ex2-case1", "paper1-ex2-case2", "paper1-ex2-case3", "paper1-ex2-case4", "arm-support"] {
            let p = crate::io::examples::example(name).expect("example");
            let b = crate::balanced::Balanced::from_project(&p).expect("balanced");
            let d = b.design().clone();
            let mut laws = vec![None; d.linkage().springs().len()];
            for sb in &p.spring_bands {
                let m = p.materials.iter().find(|m| m.name == sb.material).expect("material");
                laws[sb.spring - 1] = BandLaw::of(m, sb.bands, sb.mount_offset_m);
            }
            out.push((name.to_string(), d, laws, p.materials.clone(), p.spring_bands.clone()));
        }
        out
    }

    fn random_poses(joints: usize, n: usize, seed: u64) -> Vec<Vec<f64>> {
        let mut rng = crate::math::rng::Rng::new(seed);
        (0..n).map(|_| (0..joints).map(|_| (rng.uniform() - 0.5) * 4.0 * std::f64::consts::PI).collect()).collect()
    }

    /// The kernel's torques are the geometric ones (the independent check), to 1e-9 of the
    /// torques' scale, with and without bands, on every bundled project and on perturbed ones.
    #[test]
    fn torques_agree_with_the_geometry() {
        for (name, design, laws, materials, spring_bands) in designs() {
            for perturb in [0.0, 0.03] {
                let mut d = design.clone();
                for (i, p) in d.linkage().params().into_iter().enumerate() {
                    if p != Param::G {
                        let v = d.get(p);
                        let _ = d.set(p, v * (1.0 + perturb * ((i as f64 * 0.7).sin())));
                    }
                }
                let joints = d.linkage().links() - 1;
                let poses = random_poses(joints, 200, 7);
                let table = PoseTable::new(&poses, joints);
                let law = TrigLaw::new(&d, &laws);
                let tension = |j: usize, l: f64| match spring_bands.iter().find(|b| b.spring == j) {
                    Some(sb) => {
                        let m = materials.iter().find(|m| m.name == sb.material).expect("material");
                        sb.bands as f64 * m.band_force(l + sb.mount_offset_m).unwrap_or(0.0)
                    }
                    None => d.get(Param::K(j)) * l,
                };
                let (mut geo, mut scratch, mut want) = (PoseGeometry::default(), (Vec::new(), Vec::new()), Vec::new());
                let (mut bulk, mut all) = (Bulk::default(), Vec::new());
                law.torques_all(&table, &mut bulk, &mut all);
                let scale = d.energy_check().energy_scale;
                for (p, pose) in poses.iter().enumerate() {
                    d.geometry_into(pose, &mut geo);
                    d.joint_torques_at_with(&geo, tension, &mut scratch, &mut want);
                    let got: Vec<f64> = all.iter().map(|col| col[p]).collect();
                    for (a, b) in want.iter().zip(&got) {
                        assert!((a - b).abs() <= 1e-9 * scale.max(1.0), "{name} ({perturb}): {a} vs {b} at {pose:?}");
                    }
                    let mut joints_k = Vec::new();
                    let point = LinkPoint { link: d.linkage().links(), local_m: [0.1, 0.02] };
                    let pk = law.point_and_joints(&table, p, point, &mut joints_k);
                    let f = crate::linkage::energy::Frame::at(geo.joints[point.link - 2], pose[point.link - 2]);
                    let pw = f.to_world(point.local_m);
                    assert!((pk[0] - pw[0]).abs() < 1e-12 && (pk[1] - pw[1]).abs() < 1e-12, "{name}: point");
                    for (a, b) in joints_k.iter().zip(&geo.joints) {
                        assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12, "{name}: joints");
                    }
                }
            }
        }
    }

    /// A pose's torques are the same, to the last bit, in a table of many poses as alone (the
    /// band law runs four poses at a time; where a pose falls among them does not matter).
    /// With steel springs behind wires (sized on the arm support, with and without a pulley's
    /// radius, and a spring's coils closing at some poses), the kernel's torques are the ideal
    /// springs' and gravity's plus each wire's moments as [`crate::coil::pulley::wire_at`] finds
    /// them from the geometry, pose by pose, to 1e-9 of their scale.
    #[test]
    fn wired_torques_agree_with_the_wire_geometry() {
        use crate::coil::fit::{Source, fit};
        let p = crate::io::examples::example("arm-support").expect("example");
        let b = crate::balanced::Balanced::from_project(&p).expect("balanced");
        let d = b.design().clone();
        let ws = p.workspace.clone().unwrap_or_default();
        let poses = ws.poses(2);
        let source = Source::Size {
            wire: crate::coil::wires()[0].clone(),
            index_range: [4.0, 12.0],
            max_utilisation: 1.0,
            rank: crate::coil::Rank::Mass,
        };
        for radius in [0.0, 0.012] {
            let mut coils: Vec<_> =
                (1..=2).map(|j| fit(&d, &poses, j, &source, None, radius).expect("fit").realised).collect();
            // A larger initial tension on spring 2: its wire slackens over part of a wider sweep.
            coils[1].coil.initial_tension_n *= 8.0;
            coils[1].coil.max_load_n *= 8.0;
            let wires: Vec<WireLaw> = coils.iter().map(|c| c.wire_law()).collect();
            let wide = random_poses(2, 300, 11);
            let table = PoseTable::new(&wide, 2);
            let law = TrigLaw::with_wires(&d, &[None, None], &wires);
            let (mut bulk, mut all) = (Bulk::default(), Vec::new());
            law.torques_all(&table, &mut bulk, &mut all);
            let (mut geo, mut scratch, mut want) = (PoseGeometry::default(), (Vec::new(), Vec::new()), Vec::new());
            let (mut slack, mut scale) = (0, 1e-12f64);
            for (pi, pose) in wide.iter().enumerate() {
                d.geometry_into(pose, &mut geo);
                // Gravity alone (both springs are wired), then each wire's moments.
                d.joint_torques_at_with(&geo, |_, _| 0.0, &mut scratch, &mut want);
                for c in &coils {
                    let w = crate::coil::pulley::wire_at(&d, c.spring, &c.wire_spring(), &geo).expect("wire");
                    slack += usize::from(w.tension_n == 0.0);
                    for (t, wt) in want.iter_mut().zip(&w.torques_nm) {
                        *t += wt;
                    }
                }
                for (i, t) in want.iter().enumerate() {
                    scale = scale.max(t.abs());
                    assert!(
                        (all[i][pi] - t).abs() <= 1e-9 * scale.max(1.0),
                        "r = {radius}: pose {pi} joint {}: kernel {} against the wire's {t}",
                        i + 1,
                        all[i][pi]
                    );
                }
            }
            assert!(slack > 0, "r = {radius}: no pose where a wire is slack: the test misses that case");
        }
    }

    /// A built spring whose F_i and k are off the specification behind a wire cut for the
    /// specification pulls F_i′ + k′ (L − L_f), L = L₀* + e with L₀* = L_f − F_i/k specified:
    /// the law's tension, and none while the coils are closed (L < L_f).
    #[test]
    fn a_built_spring_off_its_specification_pulls_by_its_own_numbers() {
        let (k, fi, lf) = (320.0, 20.0, 0.35);
        let l0 = lf - fi / k;
        let (k_built, fi_built) = (1.07 * k, 0.85 * fi);
        let law = WireLaw {
            spring: 1,
            rate_n_per_m: 2.0 * k_built,
            open_at_m: fi / k,
            tension_at_open_n: 2.0 * fi_built,
            offset_m: 0.0,
            pulley: crate::coil::pulley::Pulley {
                radius_m: 0.0,
                axis_rad: 0.0,
                wrap: crate::coil::pulley::Wrap::Anticlockwise,
                friction: 0.0,
            },
        };
        for e in [0.0, 0.03, 0.0624, 0.0626, 0.1, 0.25, 0.4] {
            let length = l0 + e;
            let want = if length < lf { 0.0 } else { 2.0 * (fi_built + k_built * (length - lf)) };
            assert!((law.tension(e) - want).abs() < 1e-9, "e = {e}: {} against {want}", law.tension(e));
        }
        // As specified, a zero-free-length spring.
        let spec = WireLaw { rate_n_per_m: 2.0 * k, tension_at_open_n: 2.0 * fi, ..law };
        assert!((spec.tension(0.2) - 2.0 * k * 0.2).abs() < 1e-9);
    }

    #[test]
    fn the_bulk_torques_are_the_pose_by_pose_ones() {
        for (name, design, laws, ..) in designs() {
            let joints = design.linkage().links() - 1;
            let poses = random_poses(joints, 97, 11);
            let table = PoseTable::new(&poses, joints);
            let law = TrigLaw::new(&design, &laws);
            let (mut bulk, mut all) = (Bulk::default(), Vec::new());
            law.torques_all(&table, &mut bulk, &mut all);
            let mut one = Vec::new();
            for (p, pose) in poses.iter().enumerate() {
                law.torques_all(&PoseTable::new(std::slice::from_ref(pose), joints), &mut bulk, &mut one);
                for (i, t) in one.iter().enumerate() {
                    assert_eq!(t[0].to_bits(), all[i][p].to_bits(), "{name}: joint {} pose {p}", i + 1);
                }
            }
        }
    }

    /// The vector band law is the scalar one to 1e-13 of the terms' size, for every model, over
    /// stretches from just taut to far (the Ogden exponents over their whole fitted range).
    #[test]
    fn the_vector_stress_is_the_stress() {
        let mut rng = crate::math::rng::Rng::new(9);
        for model in Model::ALL {
            let n = model.param_names().len();
            for _ in 0..400 {
                let mut p: Vec<f64> = (0..n)
                    .map(|i| if i % 2 == 1 { 60.0 * rng.uniform() - 30.0 } else { 2e5 * rng.uniform() - 5e4 })
                    .collect();
                if model == Model::Gent {
                    p = vec![p[0].abs(), 50.0 + 100.0 * rng.uniform()];
                }
                let lambdas: [f64; 4] = std::array::from_fn(|_| 1.0 + 1e-6 + 5.0 * rng.uniform().powi(2));
                let mut got = [0.0; 4];
                model.stress_many(&p, &lambdas, &mut got);
                for (l, g) in lambdas.iter().zip(got) {
                    let want = model.stress_value(&p, *l, l.ln());
                    // The size of the terms the stress is a difference of.
                    let (span, i) = (l + 1.0 / (l * l), l * l + 2.0 / l - 3.0); // |λ| + |λ⁻²|, I1 − 3
                    let size: f64 = match model {
                        Model::NeoHookean => p[0].abs() * span,
                        Model::MooneyRivlin => 2.0 * (p[0].abs() + p[1].abs() / l) * span,
                        Model::Yeoh => 2.0 * span * (p[0].abs() + i * (2.0 * p[1].abs() + 3.0 * p[2].abs() * i)),
                        Model::Gent => p[0] * p[1] / (p[1] - i).abs() * span,
                        _ => (0..n / 2)
                            .map(|k| p[2 * k].abs() * (l.powf(p[2 * k + 1] - 1.0) + l.powf(-p[2 * k + 1] / 2.0 - 1.0)))
                            .sum::<f64>(),
                    };
                    assert!((g - want).abs() <= 1e-13 * size.max(1e-300), "{} at {l}: {g} vs {want}", model.name());
                }
            }
        }
    }

    /// The band law without its gradient is the law with it, to the last bit, for every model.
    #[test]
    fn the_stress_alone_is_the_stress() {
        let mut rng = crate::math::rng::Rng::new(5);
        for model in Model::ALL {
            let n = model.param_names().len();
            for _ in 0..200 {
                let p: Vec<f64> =
                    (0..n).map(|i| if i % 2 == 1 { 4.0 * rng.uniform() - 2.0 } else { 1e5 * rng.uniform() }).collect();
                let p: Vec<f64> = if model == Model::Gent { vec![p[0], 50.0 + 100.0 * rng.uniform()] } else { p };
                let lambda = 1.0 + 3.0 * rng.uniform();
                let mut g = vec![0.0; n];
                let a = model.stress(&p, lambda, lambda.ln(), &mut g);
                let b = model.stress_value(&p, lambda, lambda.ln());
                assert_eq!(a.to_bits(), b.to_bits(), "{}: {a} vs {b}", model.name());
            }
        }
    }
}
