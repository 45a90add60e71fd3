//! Exact symbolic algebra for closed-form relations: multivariate polynomials over arbitrary-size
//! rationals ([`SPoly`]), their greatest common divisor, and rational functions ([`RatFunc`])
//! kept reduced by it.
//!
//! The design equations' own [`Poly`](super::poly::Poly) has 64-bit coefficients, which suits
//! evaluation; elimination grows coefficients without bound, so this module uses `num`'s big
//! rationals. The GCD is the recursive primitive polynomial remainder sequence (Collins, Brown):
//! a polynomial is seen as univariate in its highest variable with coefficients in the others,
//! the contents (GCDs of those coefficients) are taken recursively and the primitive parts run
//! Euclid with pseudo-remainders. For the method's equations (a few variables, low degree) this
//! is fast and exact.

use std::collections::BTreeMap;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

use super::poly::Poly;
use crate::error::CoreError;

/// A rational coefficient.
pub type Q = BigRational;

/// The running computation's budget: work done (term products), the most allowed, and a
/// deadline (big coefficients make a product cost more than its count says).
#[derive(Clone, Copy)]
struct Budget {
    done: u64,
    limit: u64,
    deadline: Option<std::time::Instant>,
    spent: bool,
}

thread_local! {
    static WORK: std::cell::Cell<Budget> =
        const { std::cell::Cell::new(Budget { done: 0, limit: u64::MAX, deadline: None, spent: false }) };
}

/// Counts `n` units of work; `true` once the budget is spent.
fn charge(n: u64) -> bool {
    WORK.with(|w| {
        let mut b = w.get();
        b.done = b.done.saturating_add(n);
        if b.done > b.limit || b.deadline.is_some_and(|d| std::time::Instant::now() > d) {
            b.spent = true;
        }
        w.set(b);
        b.spent
    })
}

/// Whether the running computation has spent its budget (then products are empty and
/// divisions fail, so every loop ends at once; the caller discards the result).
pub fn over_budget() -> bool {
    WORK.with(|w| w.get().spent)
}

/// Runs `f` with at most `limit` term products of work and `seconds` of time; returns its
/// result and whether the budget ran out (the result then means nothing).
pub fn with_budget<T>(limit: u64, seconds: f64, f: impl FnOnce() -> T) -> (T, bool) {
    let deadline = std::time::Instant::now().checked_add(std::time::Duration::from_secs_f64(seconds));
    let before = WORK.with(|w| w.replace(Budget { done: 0, limit, deadline, spent: false }));
    let out = f();
    let spent = over_budget();
    WORK.with(|w| w.set(before));
    (out, spent)
}

/// Counts `n` units of work from outside (a search step), for [`with_budget`].
pub fn charge_work(n: u64) -> bool {
    charge(n)
}

/// A polynomial in `n` variables over Q; terms keyed by their exponent vector (lexicographic
/// order, variable 0 most significant: a monomial order, so the last key is the leading term).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SPoly {
    n: usize,
    terms: BTreeMap<Vec<u32>, Q>,
}

impl SPoly {
    pub fn zero(n: usize) -> SPoly {
        SPoly { n, terms: BTreeMap::new() }
    }

    pub fn constant(n: usize, c: Q) -> SPoly {
        let mut p = SPoly::zero(n);
        if !c.is_zero() {
            p.terms.insert(vec![0; n], c);
        }
        p
    }

    pub fn one(n: usize) -> SPoly {
        SPoly::constant(n, Q::one())
    }

    /// The monomial with exponents `e` (coefficient 1).
    pub fn monomial(n: usize, e: Vec<u32>) -> SPoly {
        let mut p = SPoly::zero(n);
        p.terms.insert(e, Q::one());
        p
    }

    pub fn var(n: usize, v: usize) -> SPoly {
        let mut e = vec![0; n];
        e[v] = 1;
        let mut p = SPoly::zero(n);
        p.terms.insert(e, Q::one());
        p
    }

    /// The design equations' polynomial, in the same variables.
    pub fn from_poly(p: &Poly, n: usize) -> SPoly {
        let mut out = SPoly::zero(n);
        for (m, c) in p.terms() {
            let mut e = vec![0; n];
            for &(v, k) in m.factors() {
                e[v as usize] += k;
            }
            let q = Q::new(BigInt::from(c.numer()), BigInt::from(c.denom()));
            out.add_term(e, q);
        }
        out
    }

    pub fn vars_count(&self) -> usize {
        self.n
    }

    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    pub fn is_constant(&self) -> bool {
        self.terms.keys().all(|e| e.iter().all(|k| *k == 0))
    }

    pub fn terms(&self) -> impl Iterator<Item = (&Vec<u32>, &Q)> {
        self.terms.iter()
    }

    fn add_term(&mut self, e: Vec<u32>, c: Q) {
        if c.is_zero() {
            return;
        }
        let entry = self.terms.entry(e);
        match entry {
            std::collections::btree_map::Entry::Vacant(v) => {
                v.insert(c);
            }
            std::collections::btree_map::Entry::Occupied(mut o) => {
                let s = o.get().clone() + c;
                if s.is_zero() {
                    o.remove();
                } else {
                    *o.get_mut() = s;
                }
            }
        }
    }

    pub fn add(&self, o: &SPoly) -> SPoly {
        let mut out = self.clone();
        if charge(o.terms.len() as u64) {
            return out;
        }
        for (e, c) in &o.terms {
            out.add_term(e.clone(), c.clone());
        }
        out
    }

    pub fn neg(&self) -> SPoly {
        SPoly { n: self.n, terms: self.terms.iter().map(|(e, c)| (e.clone(), -c.clone())).collect() }
    }

    pub fn sub(&self, o: &SPoly) -> SPoly {
        self.add(&o.neg())
    }

    pub fn scale(&self, c: &Q) -> SPoly {
        if c.is_zero() {
            return SPoly::zero(self.n);
        }
        SPoly { n: self.n, terms: self.terms.iter().map(|(e, k)| (e.clone(), k * c)).collect() }
    }

    pub fn mul(&self, o: &SPoly) -> SPoly {
        let mut out = SPoly::zero(self.n);
        if charge((self.terms.len() * o.terms.len()) as u64) {
            return out;
        }
        for (ea, ca) in &self.terms {
            for (eb, cb) in &o.terms {
                let e: Vec<u32> = ea.iter().zip(eb).map(|(a, b)| a + b).collect();
                out.add_term(e, ca * cb);
            }
        }
        out
    }

    pub fn pow(&self, k: u32) -> SPoly {
        let mut out = SPoly::one(self.n);
        for _ in 0..k {
            out = out.mul(self);
        }
        out
    }

    /// The polynomial with variable `v` replaced by the constant `c`.
    pub fn substitute(&self, v: usize, c: &Q) -> SPoly {
        let mut out = SPoly::zero(self.n);
        for (e, k) in &self.terms {
            let mut e2 = e.clone();
            let power = std::mem::take(&mut e2[v]);
            out.add_term(e2, k * num_traits::pow(c.clone(), power as usize));
        }
        out
    }

    /// The degree in variable `v`.
    pub fn degree_in(&self, v: usize) -> u32 {
        self.terms.keys().map(|e| e[v]).max().unwrap_or(0)
    }

    pub fn contains_var(&self, v: usize) -> bool {
        self.terms.keys().any(|e| e[v] > 0)
    }

    /// The variables that occur.
    pub fn vars(&self) -> Vec<usize> {
        (0..self.n).filter(|v| self.contains_var(*v)).collect()
    }

    /// The coefficient of `v^k` (a polynomial free of `v`).
    pub fn coeff_in(&self, v: usize, k: u32) -> SPoly {
        let mut out = SPoly::zero(self.n);
        for (e, c) in &self.terms {
            if e[v] == k {
                let mut e2 = e.clone();
                e2[v] = 0;
                out.add_term(e2, c.clone());
            }
        }
        out
    }

    fn leading(&self) -> Option<(&Vec<u32>, &Q)> {
        self.terms.iter().next_back()
    }

    /// `self / d` when `d` divides `self` exactly, else `None`.
    pub fn div_exact(&self, d: &SPoly) -> Option<SPoly> {
        if over_budget() {
            return None;
        }
        let (ed, cd) = d.leading()?;
        let (ed, cd) = (ed.clone(), cd.clone());
        let mut q = SPoly::zero(self.n);
        let mut r = self.clone();
        while let Some((er, cr)) = r.leading() {
            if er.iter().zip(&ed).any(|(a, b)| a < b) || over_budget() {
                return None;
            }
            let e: Vec<u32> = er.iter().zip(&ed).map(|(a, b)| a - b).collect();
            let c = cr / &cd;
            let mut t = SPoly::zero(self.n);
            t.add_term(e, c);
            r = r.sub(&t.mul(d));
            q = q.add(&t);
        }
        Some(q)
    }

    /// The content in `v`: the GCD of the coefficients of the powers of `v`.
    fn content_in(&self, v: usize) -> SPoly {
        let mut g = SPoly::zero(self.n);
        for k in 0..=self.degree_in(v) {
            let c = self.coeff_in(v, k);
            if !c.is_zero() {
                g = gcd(&g, &c);
                if g.is_constant() {
                    return SPoly::one(self.n);
                }
            }
        }
        g
    }

    /// `self` divided by its content in `v`.
    fn primitive_in(&self, v: usize) -> SPoly {
        let c = self.content_in(v);
        self.div_exact(&c).unwrap_or_else(|| self.clone())
    }

    /// The pseudo-remainder of `self` by `g` in `v` (a multiple of the true remainder).
    fn prem_in(&self, g: &SPoly, v: usize) -> SPoly {
        let dg = g.degree_in(v);
        let lg = g.coeff_in(v, dg);
        let mut r = self.clone();
        while !r.is_zero() && r.contains_var(v) && r.degree_in(v) >= dg && !over_budget() {
            let dr = r.degree_in(v);
            let lr = r.coeff_in(v, dr);
            let mut xv = vec![0; self.n];
            xv[v] = dr - dg;
            let mut shift = SPoly::zero(self.n);
            shift.add_term(xv, Q::one());
            r = r.mul(&lg).sub(&lr.mul(&shift).mul(g));
        }
        r
    }

    /// Scaled to integer coefficients with no common factor and a positive leading coefficient.
    pub fn normalized(&self) -> SPoly {
        if self.is_zero() {
            return self.clone();
        }
        let mut lcm = BigInt::one();
        for c in self.terms.values() {
            lcm = num_integer::Integer::lcm(&lcm, c.denom());
        }
        let mut g = BigInt::zero();
        for c in self.terms.values() {
            let k = (c * Q::from_integer(lcm.clone())).to_integer();
            g = num_integer::Integer::gcd(&g, &k);
        }
        let mut f = Q::new(lcm, g.max(BigInt::one()));
        if self.leading().is_some_and(|(_, c)| c.is_negative()) {
            f = -f;
        }
        self.scale(&f)
    }

    /// Whether the polynomial vanishes at `x` (to round-off: |p(x)| ≤ 1e-12 Σ|terms at x|); a
    /// point with too few values never counts as a zero.
    pub fn vanishes_at(&self, x: &[f64]) -> bool {
        let (mut sum, mut scale) = (0.0f64, 0.0f64);
        for (e, c) in &self.terms {
            if e.len() > x.len() && e[x.len()..].iter().any(|k| *k > 0) {
                return false;
            }
            let m: f64 = e.iter().zip(x).map(|(k, v)| v.powi(*k as i32)).product();
            let t = c.to_f64().unwrap_or(f64::NAN) * m;
            sum += t;
            scale += t.abs();
        }
        sum.abs() <= 1e-12 * scale
    }

    /// The value at `x` (indexed by variable). A term in a variable `x` has no value for is an
    /// error ([`CoreError::Arity`]), never an index past the end.
    pub fn eval(&self, x: &[f64]) -> Result<f64, CoreError> {
        let mut sum = 0.0;
        for (e, c) in &self.terms {
            let mut m = 1.0;
            for (v, k) in e.iter().enumerate() {
                if *k == 0 {
                    continue;
                }
                let xv = *x.get(v).ok_or(CoreError::Arity { needed: v + 1, given: x.len() })?;
                m *= xv.powi(*k as i32);
            }
            sum += c.to_f64().unwrap_or(f64::NAN) * m;
        }
        Ok(sum)
    }

    /// Written for SymPy and Python (`*`, `**`, integers or `p/q`), variables by `names`.
    pub fn to_sympy(&self, names: &[String]) -> String {
        self.write(names, "*", |name, k| format!("{name}**{k}"))
    }

    /// Written as an engineer writes it: `·`, superscript powers.
    pub fn to_text(&self, names: &[String]) -> String {
        self.write(names, "·", |name, k| format!("{name}{}", superscript(k)))
    }

    fn write(&self, names: &[String], mul: &str, power: impl Fn(&str, u32) -> String) -> String {
        super::poly::write_terms(
            self.terms.iter().rev().map(|(e, c)| {
                let a = c.abs();
                let constant = e.iter().all(|k| *k == 0);
                let coef = (!a.is_one() || constant).then(|| a.to_string());
                let factors =
                    e.iter().enumerate().map(|(v, k)| (names.get(v).map_or("?", |n| n.as_str()), *k)).collect();
                (c.is_negative(), coef, factors)
            }),
            mul,
            power,
        )
    }
}

fn superscript(k: u32) -> String {
    const D: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    k.to_string().chars().map(|c| D[c.to_digit(10).unwrap_or(0) as usize]).collect()
}

/// The coprimality test works modulo this prime (2³¹ − 1), where Euclid's coefficients cannot
/// grow: the image of a common factor divides both images there too.
const PRIME: u64 = 2_147_483_647;

fn mul_mod(a: u64, b: u64) -> u64 {
    ((a as u128 * b as u128) % PRIME as u128) as u64
}

fn pow_mod(mut a: u64, mut e: u64) -> u64 {
    let mut r = 1;
    while e > 0 {
        if e & 1 == 1 {
            r = mul_mod(r, a);
        }
        a = mul_mod(a, a);
        e >>= 1;
    }
    r
}

fn inv_mod(a: u64) -> u64 {
    pow_mod(a, PRIME - 2)
}

/// `q` modulo the prime, `None` when its denominator is a multiple of it.
fn q_mod(q: &Q) -> Option<u64> {
    let p = BigInt::from(PRIME);
    let m = |x: &BigInt| -> u64 {
        let r = x % &p;
        let r = if r.is_negative() { r + &p } else { r };
        r.to_u64().unwrap_or(0)
    };
    let d = m(q.denom());
    (d != 0).then(|| mul_mod(m(q.numer()), inv_mod(d)))
}

fn trim_mod(mut p: Vec<u64>) -> Vec<u64> {
    while p.last() == Some(&0) {
        p.pop();
    }
    p
}

/// The degree of the GCD of two univariate polynomials modulo the prime.
fn gcd_degree_mod(a: Vec<u64>, b: Vec<u64>) -> usize {
    let (mut f, mut g) = (trim_mod(a), trim_mod(b));
    while !g.is_empty() {
        let db = g.len() - 1;
        let inv = inv_mod(g[db]);
        let mut r = f;
        while r.len() > db {
            let dr = r.len() - 1;
            let c = mul_mod(r[dr], inv);
            for (i, gi) in g.iter().enumerate() {
                let t = mul_mod(c, *gi);
                let x = &mut r[dr - db + i];
                *x = (*x + PRIME - t) % PRIME;
            }
            r = trim_mod(r);
        }
        f = g;
        g = r;
    }
    f.len().saturating_sub(1)
}

/// The image of `p` modulo the prime as a univariate polynomial in `v`, every other variable at
/// `point`; `None` when a coefficient has no image.
fn image_mod(p: &SPoly, v: usize, point: &[u64]) -> Option<Vec<u64>> {
    let mut out = vec![0u64; p.degree_in(v) as usize + 1];
    for (e, c) in &p.terms {
        let mut t = q_mod(c)?;
        for (w, k) in e.iter().enumerate() {
            if w != v && *k > 0 {
                t = mul_mod(t, pow_mod(point[w], *k as u64));
            }
        }
        let slot = &mut out[e[v] as usize];
        *slot = (*slot + t) % PRIME;
    }
    Some(out)
}

/// Whether `a` and `b` are certainly coprime in `v`: their images at a point where the leading
/// coefficients do not vanish have a constant GCD (an image's GCD is never of lower degree than
/// the true one's in `v`). `false` means "not shown".
fn coprime_in(a: &SPoly, b: &SPoly, v: usize) -> bool {
    let (da, db) = (a.degree_in(v) as usize, b.degree_in(v) as usize);
    for attempt in 0..3u64 {
        let point: Vec<u64> =
            (0..a.n as u64).map(|w| ((w + 1) * 2_654_435_761 + attempt * 40_503 + 12_345) % PRIME).collect();
        let (Some(ia), Some(ib)) = (image_mod(a, v, &point), image_mod(b, v, &point)) else {
            return false;
        };
        if ia.get(da) == Some(&0) || ib.get(db) == Some(&0) {
            continue;
        }
        return gcd_degree_mod(ia, ib) == 0;
    }
    false
}

/// The largest monomial dividing both `a` and `b`.
fn common_monomial(a: &SPoly, b: &SPoly) -> SPoly {
    let (ma, mb) = (monomial_content(a), monomial_content(b));
    SPoly::monomial(a.n, ma.iter().zip(&mb).map(|(x, y)| *x.min(y)).collect())
}

/// The monomial that divides every term: the smallest exponent of each variable.
fn monomial_content(p: &SPoly) -> Vec<u32> {
    let mut m: Option<Vec<u32>> = None;
    for e in p.terms.keys() {
        m = Some(match m {
            None => e.clone(),
            Some(m) => m.iter().zip(e).map(|(a, b)| *a.min(b)).collect(),
        });
    }
    m.unwrap_or_else(|| vec![0; p.n])
}

/// The greatest common divisor, normalised ([`SPoly::normalized`]); gcd(0, 0) = 0.
pub fn gcd(a: &SPoly, b: &SPoly) -> SPoly {
    if a.is_zero() {
        return b.normalized();
    }
    if b.is_zero() {
        return a.normalized();
    }
    if a.is_constant() || b.is_constant() {
        return SPoly::one(a.n);
    }
    // A monomial's GCD with anything is the monomial part they share.
    if a.terms.len() == 1 || b.terms.len() == 1 {
        return common_monomial(a, b);
    }
    // The common case, coprime, shown cheaply: a common factor must contain a variable both
    // contain, and would survive in the images in that variable.
    let common: Vec<usize> = (0..a.n).filter(|v| a.contains_var(*v) && b.contains_var(*v)).collect();
    if common.is_empty() {
        return SPoly::one(a.n);
    }
    if common.iter().all(|v| coprime_in(a, b, *v)) {
        return SPoly::one(a.n);
    }
    // The highest variable either contains.
    let Some(v) = (0..a.n).rev().find(|v| a.contains_var(*v) || b.contains_var(*v)) else {
        return SPoly::one(a.n);
    };
    if !a.contains_var(v) {
        return gcd(a, &b.content_in(v));
    }
    if !b.contains_var(v) {
        return gcd(&a.content_in(v), b);
    }
    let (ca, cb) = (a.content_in(v), b.content_in(v));
    let c = gcd(&ca, &cb);
    let pa = a.div_exact(&ca).unwrap_or_else(|| a.clone());
    let pb = b.div_exact(&cb).unwrap_or_else(|| b.clone());
    let (mut f, mut g) = if pa.degree_in(v) >= pb.degree_in(v) { (pa, pb) } else { (pb, pa) };
    while !g.is_zero() {
        if over_budget() {
            return SPoly::one(a.n);
        }
        let r = f.prem_in(&g, v);
        f = g;
        g = if r.is_zero() { r } else { r.primitive_in(v).normalized() };
        if !g.is_zero() && !g.contains_var(v) {
            // A remainder free of v: the primitive parts are coprime in v.
            f = SPoly::one(a.n);
            break;
        }
    }
    c.mul(&f.primitive_in(v)).normalized()
}

/// A rational function `num / den`, reduced (no common factor) with an integer-coefficient
/// denominator whose leading coefficient is positive.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RatFunc {
    pub num: SPoly,
    pub den: SPoly,
}

impl RatFunc {
    /// `num / den` reduced; `None` when `den` is zero.
    pub fn try_new(num: SPoly, den: SPoly) -> Option<RatFunc> {
        if den.is_zero() {
            return None;
        }
        Some(RatFunc::new(num, den))
    }

    /// `num / den` reduced, trying the likely common factors first: shared monomials, then each
    /// of `candidates` (e.g. denominators substituted earlier) as often as it divides both. When
    /// the modular test then shows numerator and denominator coprime the result is certain;
    /// otherwise the full GCD finishes the job.
    pub fn reduced_with(num: SPoly, den: SPoly, candidates: &[SPoly]) -> Option<RatFunc> {
        if den.is_zero() {
            return None;
        }
        let n = num.n;
        if num.is_zero() {
            return Some(RatFunc { num, den: SPoly::one(n) });
        }
        let m = common_monomial(&num, &den);
        let (mut num, mut den) = (num.div_exact(&m)?, den.div_exact(&m)?);
        for c in candidates.iter().filter(|c| !c.is_constant()) {
            while let (Some(a), Some(b)) = (num.div_exact(c), den.div_exact(c)) {
                num = a;
                den = b;
            }
        }
        let common: Vec<usize> = (0..n).filter(|v| num.contains_var(*v) && den.contains_var(*v)).collect();
        let certain = num.is_constant() || den.is_constant() || common.iter().all(|v| coprime_in(&num, &den, *v));
        Some(if certain { RatFunc::scaled(num, den) } else { RatFunc::new(num, den) })
    }

    /// Integer coefficients in the denominator, its leading one positive (no GCD taken).
    fn scaled(mut num: SPoly, mut den: SPoly) -> RatFunc {
        let dn = den.normalized();
        if let (Some((_, a)), Some((_, b))) = (den.leading(), dn.leading()) {
            let f = b / a;
            num = num.scale(&f);
            den = dn;
        }
        RatFunc { num, den }
    }

    fn new(num: SPoly, den: SPoly) -> RatFunc {
        if num.is_zero() {
            return RatFunc { den: SPoly::one(num.n), num };
        }
        let g = gcd(&num, &den);
        let num2 = num.div_exact(&g).unwrap_or_else(|| num.clone());
        let den2 = den.div_exact(&g).unwrap_or(den);
        RatFunc::scaled(num2, den2)
    }

    /// The value at `x`; an error when `x` lacks a variable the function uses.
    pub fn eval(&self, x: &[f64]) -> Result<f64, CoreError> {
        Ok(self.num.eval(x)? / self.den.eval(x)?)
    }

    /// The variables that occur in numerator or denominator.
    pub fn vars(&self) -> Vec<usize> {
        let mut v = self.num.vars();
        v.extend(self.den.vars());
        v.sort_unstable();
        v.dedup();
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64) -> Q {
        Q::from_integer(BigInt::from(n))
    }

    #[test]
    fn gcd_finds_the_common_factor_of_multivariate_polynomials() {
        let n = 3;
        let (x, y, z) = (SPoly::var(n, 0), SPoly::var(n, 1), SPoly::var(n, 2));
        // (x + y)(x − z)² and (x + y)(y + 2z): gcd x + y.
        let common = x.add(&y);
        let a = common.mul(&x.sub(&z).pow(2));
        let b = common.mul(&y.add(&z.scale(&q(2))));
        assert_eq!(gcd(&a, &b), common.normalized());
        // Coprime: 1.
        assert_eq!(gcd(&x.add(&q1(n)), &y), SPoly::one(n));
        // A rational function reduces: (x² − y²)/(x − y) = x + y.
        let r = RatFunc::try_new(x.mul(&x).sub(&y.mul(&y)), x.sub(&y)).unwrap();
        assert_eq!(r.den, SPoly::one(n));
        assert_eq!(r.num, x.add(&y));
        // Exact division.
        assert_eq!(a.div_exact(&common).unwrap(), x.sub(&z).pow(2));
        assert!(x.div_exact(&y).is_none());
        assert!(a.to_sympy(&["x".into(), "y".into(), "z".into()]).contains("**"));
    }

    fn q1(n: usize) -> SPoly {
        SPoly::one(n)
    }

    use proptest::prelude::*;

    /// A small polynomial in three variables: up to four terms, exponents up to 2, integer
    /// coefficients in −3..=3 (zero terms drop out).
    fn poly() -> impl Strategy<Value = SPoly> {
        proptest::collection::vec((0u32..3, 0u32..3, 0u32..3, -3i64..=3), 1..5).prop_map(|terms| {
            let n = 3;
            let mut p = SPoly::zero(n);
            for (a, b, c, k) in terms {
                p = p.add(&SPoly::monomial(n, vec![a, b, c]).scale(&q(k)));
            }
            p
        })
    }

    fn nonzero() -> impl Strategy<Value = SPoly> {
        poly().prop_filter("non-zero", |p| !p.is_zero())
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

        /// A factor both share survives: gcd(a·c, b·c) is divisible by c.
        #[test]
        fn a_common_factor_divides_the_gcd(a in nonzero(), b in nonzero(), c in nonzero()) {
            let g = gcd(&a.mul(&c), &b.mul(&c));
            prop_assert!(!g.is_zero());
            prop_assert!(g.div_exact(&c).is_some(), "gcd {:?} of a·c and b·c is not divisible by c = {:?}", g, c);
        }

        /// What is left after dividing by the gcd has no common factor: a/g and b/g are coprime.
        #[test]
        fn the_cofactors_are_coprime(a in nonzero(), b in nonzero(), c in nonzero()) {
            let (a, b) = (a.mul(&c), b.mul(&c));
            let g = gcd(&a, &b);
            let (ra, rb) = (a.div_exact(&g), b.div_exact(&g));
            prop_assert!(ra.is_some() && rb.is_some(), "the gcd divides both");
            let (ra, rb) = (ra.unwrap_or_else(|| a.clone()), rb.unwrap_or_else(|| b.clone()));
            prop_assert!(gcd(&ra, &rb).is_constant(), "a/g and b/g share a factor");
        }

        /// The reduced form is the same function: num/den at random points equals the input's.
        #[test]
        fn the_reduced_form_equals_the_input(a in poly(), b in nonzero(), c in nonzero(),
                                             x in proptest::collection::vec(-2.0f64..2.0, 3)) {
            let (num, den) = (a.mul(&c), b.mul(&c));
            let r = RatFunc::try_new(num.clone(), den.clone()).ok_or_else(|| TestCaseError::fail("den is 0"))?;
            let d = den.eval(&x).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let rd = r.den.eval(&x).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assume!(d.abs() > 1e-3 && rd.abs() > 1e-3);
            let want = num.eval(&x).map_err(|e| TestCaseError::fail(e.to_string()))? / d;
            let got = r.eval(&x).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert!((want - got).abs() <= 1e-9 * (1.0 + want.abs()), "{want} vs {got}");
        }
    }
}
