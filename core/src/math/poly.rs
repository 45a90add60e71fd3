//! Exact sparse multivariate polynomials with rational coefficients.
//!
//! Variables are indices into a model's parameter list ([`crate::Linkage::params`]).
//! Polynomials print, evaluate and differentiate exactly; [`Poly::compile`] substitutes the
//! known parameters and yields a [`NumPoly`] over the unknowns for the numeric solver.

use std::cmp::Ordering;

use crate::math::rational::Rational;

/// A monomial: `(variable, exponent)` pairs sorted by variable, exponents ≥ 1.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Mono(Vec<(u32, u32)>);

impl Mono {
    pub fn one() -> Mono {
        Mono(Vec::new())
    }

    pub fn var(v: usize) -> Mono {
        Mono(vec![(v as u32, 1)])
    }

    pub fn factors(&self) -> &[(u32, u32)] {
        &self.0
    }

    pub fn degree(&self) -> u32 {
        self.0.iter().map(|f| f.1).sum()
    }

    fn mul(&self, o: &Mono) -> Mono {
        let (a, b) = (&self.0, &o.0);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                Ordering::Less => {
                    out.push(a[i]);
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(b[j]);
                    j += 1;
                }
                Ordering::Equal => {
                    out.push((a[i].0, a[i].1 + b[j].1));
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        Mono(out)
    }

    fn eval(&self, x: &[f64]) -> f64 {
        let mut p = 1.0;
        for &(v, e) in &self.0 {
            // A variable without a value is NaN (callers check finiteness), never a panic.
            let xv = x.get(v as usize).copied().unwrap_or(f64::NAN);
            p *= if e == 1 { xv } else { xv.powi(e as i32) };
        }
        p
    }
}

/// An exact polynomial: terms sorted by monomial, no zero coefficients.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Poly {
    terms: Vec<(Mono, Rational)>,
}

impl Poly {
    pub fn zero() -> Poly {
        Poly { terms: Vec::new() }
    }

    pub fn constant(c: Rational) -> Poly {
        if c.is_zero() { Poly::zero() } else { Poly { terms: vec![(Mono::one(), c)] } }
    }

    pub fn var(v: usize) -> Poly {
        Poly { terms: vec![(Mono::var(v), Rational::ONE)] }
    }

    pub fn terms(&self) -> &[(Mono, Rational)] {
        &self.terms
    }

    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// Total degree (0 for constants and for the zero polynomial).
    pub fn degree(&self) -> u32 {
        self.terms.iter().map(|t| t.0.degree()).max().unwrap_or(0)
    }

    /// Whether variable `v` occurs.
    pub fn contains_var(&self, v: usize) -> bool {
        self.terms.iter().any(|(m, _)| m.0.iter().any(|f| f.0 as usize == v))
    }

    /// Variables that occur, sorted.
    pub fn vars(&self) -> Vec<usize> {
        let mut v: Vec<usize> = self.terms.iter().flat_map(|(m, _)| m.0.iter().map(|f| f.0 as usize)).collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    /// A polynomial from terms in any order, combining equal monomials.
    pub fn from_terms(terms: Vec<(Mono, Rational)>) -> Poly {
        Poly::from_unsorted(terms)
    }

    /// Moves the terms out (for accumulating many polynomials before one combine).
    pub fn into_terms(self) -> Vec<(Mono, Rational)> {
        self.terms
    }

    fn from_unsorted(mut terms: Vec<(Mono, Rational)>) -> Poly {
        terms.sort_by(|a, b| a.0.cmp(&b.0));
        let mut out: Vec<(Mono, Rational)> = Vec::with_capacity(terms.len());
        for (m, c) in terms {
            match out.last_mut() {
                Some(last) if last.0 == m => last.1 = last.1 + c,
                _ => out.push((m, c)),
            }
        }
        out.retain(|t| !t.1.is_zero());
        Poly { terms: out }
    }

    /// `self + c·o`, merging the sorted term lists.
    pub fn add_scaled(&self, o: &Poly, c: Rational) -> Poly {
        let (a, b) = (&self.terms, &o.terms);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                Ordering::Greater => {
                    out.push((b[j].0.clone(), b[j].1 * c));
                    j += 1;
                }
                Ordering::Equal => {
                    let s = a[i].1 + b[j].1 * c;
                    if !s.is_zero() {
                        out.push((a[i].0.clone(), s));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend(a[i..].iter().cloned());
        out.extend(b[j..].iter().map(|(m, k)| (m.clone(), *k * c)));
        out.retain(|t| !t.1.is_zero());
        Poly { terms: out }
    }

    pub fn add(&self, o: &Poly) -> Poly {
        self.add_scaled(o, Rational::ONE)
    }

    pub fn sub(&self, o: &Poly) -> Poly {
        self.add_scaled(o, -Rational::ONE)
    }

    /// In-place `self += o`.
    pub fn add_assign(&mut self, o: &Poly) {
        if o.is_zero() {
            return;
        }
        *self = self.add(o);
    }

    pub fn neg(&self) -> Poly {
        self.scale(-Rational::ONE)
    }

    pub fn scale(&self, c: Rational) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly { terms: self.terms.iter().map(|(m, k)| (m.clone(), *k * c)).collect() }
    }

    pub fn mul(&self, o: &Poly) -> Poly {
        if self.is_zero() || o.is_zero() {
            return Poly::zero();
        }
        let mut terms = Vec::with_capacity(self.terms.len() * o.terms.len());
        for (ma, ca) in &self.terms {
            for (mb, cb) in &o.terms {
                terms.push((ma.mul(mb), *ca * *cb));
            }
        }
        Poly::from_unsorted(terms)
    }

    /// Exact partial derivative with respect to variable `v`.
    pub fn derivative(&self, v: usize) -> Poly {
        let v = v as u32;
        let terms = self
            .terms
            .iter()
            .filter_map(|(m, c)| {
                let pos = m.0.iter().position(|f| f.0 == v)?;
                let e = m.0[pos].1;
                let mut f = m.0.clone();
                if e == 1 {
                    f.remove(pos);
                } else {
                    f[pos].1 = e - 1;
                }
                Some((Mono(f), *c * Rational::integer(e as i128)))
            })
            .collect();
        // Removing one factor keeps the relative order of distinct monomials only in general
        // up to re-sorting, so normalise.
        Poly::from_unsorted(terms)
    }

    /// Value at `x` (indexed by variable).
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.terms.iter().map(|(m, c)| c.to_f64() * m.eval(x)).sum()
    }

    /// Value and sum of the absolute values of the terms at `x`, in one pass.
    pub fn eval_with_abs(&self, x: &[f64]) -> (f64, f64) {
        let (mut v, mut a) = (0.0, 0.0);
        for (m, c) in &self.terms {
            let t = c.to_f64() * m.eval(x);
            v += t;
            a += t.abs();
        }
        (v, a)
    }

    /// Sum of the absolute values of the terms at `x`: the scale against which a residual is
    /// judged small.
    pub fn eval_abs(&self, x: &[f64]) -> f64 {
        self.terms.iter().map(|(m, c)| (c.to_f64() * m.eval(x)).abs()).sum()
    }

    /// Formats with the given variable names. `mul` is the product separator (`"*"` for the
    /// machine form, `" "` for the paper form); powers print as `x^2`.
    pub fn format(&self, names: &[String], mul: &str) -> String {
        // Constants print last, as engineers write them.
        let ordered =
            self.terms.iter().filter(|t| !t.0.0.is_empty()).chain(self.terms.iter().filter(|t| t.0.0.is_empty()));
        write_terms(
            ordered.map(|(m, c)| {
                let a = c.abs();
                let coef = (a != Rational::ONE || m.0.is_empty()).then(|| a.to_string());
                let factors =
                    m.0.iter().map(|&(v, e)| (names.get(v as usize).map_or("?", |n| n.as_str()), e)).collect();
                (c.numer() < 0, coef, factors)
            }),
            mul,
            |name, e| format!("{name}^{e}"),
        )
    }

    /// Substitutes every variable that is not an unknown by its value and returns the
    /// polynomial in the unknowns. `unknown_of[v]` maps a variable to its unknown index.
    ///
    /// Terms that cancel after substitution (to within rounding of their own size) vanish, and so
    /// do terms whose size, with each unknown at its `typical` magnitude, is below `floor` (the
    /// rounding level of the whole system). An equation that is identically zero once the
    /// knowns are in thus compiles to an empty polynomial.
    pub fn compile(&self, values: &[f64], unknown_of: &[Option<usize>], typical: &[f64], floor: f64) -> NumPoly {
        // (factors over the unknowns, coefficient, Σ|coefficient contributions|)
        type Term = (Vec<(u16, u16)>, f64, f64);
        let mut terms: Vec<Term> = Vec::with_capacity(self.terms.len());
        for (m, c) in &self.terms {
            let mut coef = c.to_f64();
            let mut f: Vec<(u16, u16)> = Vec::new();
            for &(v, e) in &m.0 {
                match unknown_of[v as usize] {
                    Some(u) => f.push((u as u16, e as u16)),
                    None => coef *= if e == 1 { values[v as usize] } else { values[v as usize].powi(e as i32) },
                }
            }
            if coef == 0.0 {
                continue;
            }
            f.sort_unstable();
            terms.push((f, coef, coef.abs()));
        }
        terms.sort_by(|a, b| a.0.cmp(&b.0));
        let mut merged: Vec<Term> = Vec::with_capacity(terms.len());
        for t in terms {
            match merged.last_mut() {
                Some(last) if last.0 == t.0 => {
                    last.1 += t.1;
                    last.2 += t.2;
                }
                _ => merged.push(t),
            }
        }
        let mut out = NumPoly::default();
        for (f, c, abs) in merged {
            let size: f64 = f.iter().map(|&(u, e)| typical.get(u as usize).map_or(1.0, |t| t.powi(e as i32))).product();
            if c.abs() <= 1e-13 * abs || (c * size).abs() <= floor {
                continue;
            }
            out.coefs.push(c);
            out.starts.push(out.factors.len() as u32);
            out.factors.extend(f);
        }
        out.starts.push(out.factors.len() as u32);
        out
    }
}

/// Writes a sum of terms: each its sign, its coefficient (none when 1) and its factors
/// (name, power), joined by `mul`, powers by `power`; `0` when there are none. Shared by the
/// design equations' [`Poly`] and the symbolic [`super::symbolic::SPoly`].
pub(crate) fn write_terms<'a>(
    terms: impl Iterator<Item = (bool, Option<String>, Vec<(&'a str, u32)>)>,
    mul: &str,
    power: impl Fn(&str, u32) -> String,
) -> String {
    let mut s = String::new();
    for (i, (neg, coef, factors)) in terms.enumerate() {
        if i == 0 {
            if neg {
                s.push('-');
            }
        } else {
            s.push_str(if neg { " - " } else { " + " });
        }
        let parts: Vec<String> = coef
            .into_iter()
            .chain(
                factors
                    .into_iter()
                    .filter(|(_, e)| *e > 0)
                    .map(|(n, e)| if e == 1 { n.to_string() } else { power(n, e) }),
            )
            .collect();
        s.push_str(&parts.join(mul));
    }
    if s.is_empty() { "0".to_string() } else { s }
}

/// A polynomial with `f64` coefficients over the solver's unknowns, in a flat layout.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NumPoly {
    coefs: Vec<f64>,
    /// Term t's factors are `factors[starts[t]..starts[t + 1]]`.
    starts: Vec<u32>,
    factors: Vec<(u16, u16)>,
}

impl NumPoly {
    pub fn term_count(&self) -> usize {
        self.coefs.len()
    }

    /// No terms: the equation vanished identically.
    pub fn is_zero(&self) -> bool {
        self.coefs.is_empty()
    }

    fn term(&self, t: usize) -> &[(u16, u16)] {
        &self.factors[self.starts[t] as usize..self.starts[t + 1] as usize]
    }

    /// Total degree in the unknowns.
    pub fn degree(&self) -> u32 {
        (0..self.coefs.len()).map(|t| self.term(t).iter().map(|f| f.1 as u32).sum()).max().unwrap_or(0)
    }

    /// Whether some unknown occurs (otherwise the polynomial is a nonzero constant or zero).
    pub fn has_unknowns(&self) -> bool {
        !self.factors.is_empty()
    }

    /// The unknowns that occur, sorted.
    pub fn unknowns(&self) -> Vec<usize> {
        let mut u: Vec<usize> = self.factors.iter().map(|f| f.0 as usize).collect();
        u.sort_unstable();
        u.dedup();
        u
    }

    /// The same polynomial with unknown `u` renamed `map[u]` (for solving a sub-system).
    pub fn reindexed(&self, map: &[usize]) -> NumPoly {
        let mut out = self.clone();
        for f in &mut out.factors {
            f.0 = map[f.0 as usize] as u16;
        }
        out
    }

    /// The constant term.
    pub fn constant(&self) -> f64 {
        (0..self.coefs.len()).filter(|&t| self.term(t).is_empty()).map(|t| self.coefs[t]).sum()
    }

    /// Coefficient of the linear term in unknown `u` (meaningful when the degree is ≤ 1).
    pub fn linear_coef(&self, u: usize) -> f64 {
        (0..self.coefs.len())
            .filter(|&t| matches!(self.term(t), [(v, 1)] if *v as usize == u))
            .map(|t| self.coefs[t])
            .sum()
    }

    /// Value and absolute scale (sum of |terms|) at `x`.
    pub fn eval_with_scale(&self, x: &[f64]) -> (f64, f64) {
        let mut v = 0.0;
        let mut s = 0.0;
        for t in 0..self.coefs.len() {
            let mut p = self.coefs[t];
            for &(u, e) in self.term(t) {
                let xu = x[u as usize];
                p *= if e == 1 { xu } else { xu.powi(e as i32) };
            }
            v += p;
            s += p.abs();
        }
        (v, s)
    }

    pub fn eval(&self, x: &[f64]) -> f64 {
        self.eval_with_scale(x).0
    }

    /// Value and exact gradient at `x`; the gradient is accumulated into `grad` (length ≥ unknowns).
    pub fn eval_grad(&self, x: &[f64], grad: &mut [f64]) -> f64 {
        grad.iter_mut().for_each(|g| *g = 0.0);
        let mut v = 0.0;
        for t in 0..self.coefs.len() {
            let fs = self.term(t);
            let c = self.coefs[t];
            let mut p = c;
            for &(u, e) in fs {
                p *= x[u as usize].powi(e as i32);
            }
            v += p;
            for (k, &(u, e)) in fs.iter().enumerate() {
                // d/dx_u of c·Π x^e: c·e·x_u^(e−1)·Π_{others}
                let mut d = c * e as f64 * x[u as usize].powi(e as i32 - 1);
                for (l, &(w, f)) in fs.iter().enumerate() {
                    if l != k {
                        d *= x[w as usize].powi(f as i32);
                    }
                }
                grad[u as usize] += d;
            }
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> Vec<String> {
        ["x", "y", "z"].iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn multiply_add_format() {
        let x = Poly::var(0);
        let y = Poly::var(1);
        let p = x.add(&y).mul(&x.sub(&y)); // x² − y²
        assert_eq!(p.format(&names(), "*"), "x^2 - y^2");
        let q = p.add(&y.mul(&y)).sub(&x.mul(&x));
        assert!(q.is_zero());
        let r = x.mul(&y).scale(Rational::integer(-2)).add(&Poly::constant(Rational::new(1, 2).unwrap()));
        assert_eq!(r.format(&names(), " "), "-2 x y + 1/2");
    }

    #[test]
    fn derivative_is_exact() {
        let x = Poly::var(0);
        let y = Poly::var(1);
        let p = x.mul(&x).mul(&y).add(&y.scale(Rational::integer(3))); // x²y + 3y
        assert_eq!(p.derivative(0).format(&names(), "*"), "2*x*y");
        assert_eq!(p.derivative(1).format(&names(), "*"), "x^2 + 3");
        assert!(p.derivative(2).is_zero());
    }

    #[test]
    fn compile_substitutes_and_differentiates() {
        let x = Poly::var(0);
        let y = Poly::var(1);
        let z = Poly::var(2);
        // x*y*z + 2*y - z*z, with y = 3 known, x and z unknown (indices 0, 1).
        let p = x.mul(&y).mul(&z).add(&y.scale(Rational::integer(2))).sub(&z.mul(&z));
        let n = p.compile(&[0.0, 3.0, 0.0], &[Some(0), None, Some(1)], &[1.0, 1.0], 0.0);
        let xs = [1.5, -2.0];
        let mut g = [0.0; 2];
        let v = n.eval_grad(&xs, &mut g);
        assert!((v - (1.5 * 3.0 * -2.0 + 6.0 - 4.0)).abs() < 1e-12);
        assert!((g[0] - 3.0 * -2.0).abs() < 1e-12);
        assert!((g[1] - (3.0 * 1.5 - 2.0 * -2.0)).abs() < 1e-12);
        assert_eq!(n.degree(), 2);
        // Cancellation after substitution vanishes.
        let c = x.mul(&y).sub(&x.scale(Rational::integer(3)));
        assert!(c.compile(&[0.0, 3.0, 0.0], &[Some(0), None, None], &[1.0], 0.0).is_zero());
        // Terms below the floor vanish too.
        let tiny = x.scale(Rational::integer(1)).mul(&y);
        assert!(tiny.compile(&[0.0, 1e-40, 0.0], &[Some(0), None, None], &[1.0], 1e-20).is_zero());
    }
}
