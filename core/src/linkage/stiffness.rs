//! The Cartesian stiffness-matrix method: the total stiffness matrix K_t and its design
//! equations, held as exact polynomials.
//!
//! Every 2×2 block of K_t has the form `p·I + q·R` (R the +90° rotation), because each C matrix
//! of the method is `αI + βR` and such matrices multiply like complex numbers `α + iβ`
//! (`Cᵀ` ↔ conjugate). Block (a, b) = `[[p, −q], [q, p]]`; its two independent entries, taken from
//! the first row, give the design equations `K[a,b]a: p = 0` and `K[a,b]b: −q = 0` for every
//! a < b. Blocks below the diagonal are the transposes and give the same equations.

use crate::linkage::model::Linkage;
use crate::linkage::param::Param;
use crate::math::poly::Poly;
use crate::math::rational::Rational;

/// Which entry of the block an equation is: `A` the first-row diagonal entry (the I part),
/// `B` the first-row off-diagonal entry (minus the R part).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Entry {
    A,
    B,
}

/// One scalar design equation `poly = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignEquation {
    /// The block (a, b), a < b, link numbers 1-based.
    pub block: (usize, usize),
    pub entry: Entry,
    pub poly: Poly,
}

impl DesignEquation {
    /// `K[a,b]a` or `K[a,b]b`.
    pub fn name(&self) -> String {
        let e = match self.entry {
            Entry::A => 'a',
            Entry::B => 'b',
        };
        format!("K[{},{}]{e}", self.block.0, self.block.1)
    }
}

/// All design equations of a linkage, in block order (1,2), (1,3), …, (2,3), …
#[derive(Debug, Clone, PartialEq)]
pub struct DesignEquations {
    linkage: Linkage,
    names: Vec<String>,
    equations: Vec<DesignEquation>,
}

/// A "complex" polynomial `re + i·im`, standing for the matrix `re·I + im·R`.
#[derive(Clone, Default)]
struct CPoly {
    re: Poly,
    im: Poly,
}

/// A block's terms gathered unsorted; combined once at the end (summing many springs into one
/// block by repeated merges would cost a pass over the block per spring).
#[derive(Clone, Default)]
struct BlockTerms {
    re: Vec<(crate::math::poly::Mono, Rational)>,
    im: Vec<(crate::math::poly::Mono, Rational)>,
}

impl DesignEquations {
    /// Derives K_t for the linkage and extracts the n(n−1) design equations.
    pub fn derive(linkage: &Linkage) -> DesignEquations {
        let n = linkage.links();
        let var = |p: Param| Poly::var(linkage.var(p).expect("parameter of this linkage"));
        // Upper-triangle block (a, b), a < b, both 1-based, stored at pair_index(a, b).
        let pair_index = |a: usize, b: usize| (a - 1) * n - (a - 1) * a / 2 + (b - a - 1);
        let mut blocks: Vec<BlockTerms> = vec![BlockTerms::default(); n * (n - 1) / 2];

        // Springs: K_s,j = k_j [C_aᵀ C_b].
        for (j0, s) in linkage.springs().iter().enumerate() {
            let j = j0 + 1;
            let (u, v) = (s.from, s.to);
            let k = var(Param::K(j));
            let c: Vec<CPoly> = (u..=v)
                .map(|i| {
                    if i == u {
                        let ax = var(Param::Ax(j));
                        let ay = var(Param::Ay(j));
                        let re = if u == 1 { ax.neg() } else { var(Param::L(u)).sub(&ax) };
                        CPoly { re, im: ay.neg() }
                    } else if i == v {
                        CPoly { re: var(Param::Bx(j)), im: var(Param::By(j)) }
                    } else {
                        CPoly { re: var(Param::L(i)), im: Poly::zero() }
                    }
                })
                .collect();
            for a in u..=v {
                for b in a + 1..=v {
                    let (ca, cb) = (&c[a - u], &c[b - u]);
                    // conj(ca)·cb: re = ca.re cb.re + ca.im cb.im, im = ca.re cb.im − ca.im cb.re
                    let re = ca.re.mul(&cb.re).add(&ca.im.mul(&cb.im));
                    let im = ca.re.mul(&cb.im).sub(&ca.im.mul(&cb.re));
                    let blk = &mut blocks[pair_index(a, b)];
                    blk.re.extend(k.mul(&re).into_terms());
                    blk.im.extend(k.mul(&im).into_terms());
                }
            }
        }

        // Masses: D_u = Rᵀ[(Σ_{i>u} m_i) g L_u I + m_u g (sx_u I + sy_u R)] in block (1, u).
        // Rᵀ(P + Q R) = Q − P R, so p = m_u g sy_u and q = −(M g L_u + m_u g sx_u).
        let g = var(Param::G);
        for u in 2..=n {
            let mg = var(Param::M(u)).mul(&g);
            let mut heavier = Poly::zero();
            for i in u + 1..=n {
                heavier.add_assign(&var(Param::M(i)));
            }
            let p_lift = heavier.mul(&g).mul(&var(Param::L(u))).add(&mg.mul(&var(Param::Sx(u))));
            let blk = &mut blocks[pair_index(1, u)];
            blk.re.extend(mg.mul(&var(Param::Sy(u))).into_terms());
            blk.im.extend(p_lift.neg().into_terms());
        }

        let mut equations = Vec::with_capacity(n * (n - 1));
        for a in 1..=n {
            for b in a + 1..=n {
                let blk = std::mem::take(&mut blocks[pair_index(a, b)]);
                let re = Poly::from_terms(blk.re);
                let im = Poly::from_terms(blk.im);
                equations.push(DesignEquation { block: (a, b), entry: Entry::A, poly: re });
                equations.push(DesignEquation { block: (a, b), entry: Entry::B, poly: im.scale(-Rational::ONE) });
            }
        }
        let names = linkage.params().iter().map(|p| p.to_string()).collect();
        DesignEquations { linkage: linkage.clone(), names, equations }
    }

    pub fn linkage(&self) -> &Linkage {
        &self.linkage
    }

    pub fn equations(&self) -> &[DesignEquation] {
        &self.equations
    }

    pub fn len(&self) -> usize {
        self.equations.len()
    }

    pub fn is_empty(&self) -> bool {
        self.equations.is_empty()
    }

    /// Variable names, indexed like the polynomials' variables.
    pub fn var_names(&self) -> &[String] {
        &self.names
    }

    /// Equation `i` in machine form: `*` for products, `^` for powers (`-k1*ax1*L2 + m2*g*sy2`).
    pub fn format_machine(&self, i: usize) -> String {
        self.equations[i].poly.format(&self.names, "*")
    }

    /// Equation `i` as the engineer writes it: products by juxtaposition (`-k1 ax1 L2 + m2 g sy2`).
    pub fn format_human(&self, i: usize) -> String {
        self.equations[i].poly.format(&self.names, " ")
    }

    /// Residual of every equation at the design's values (N·m).
    pub fn residuals(&self, values: &[f64]) -> Vec<f64> {
        self.equations.iter().map(|e| e.poly.eval(values)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn example_layout_prints_as_in_the_paper() {
        let l = Linkage::from_pairs(None, &[(1, 3), (2, 3)]).unwrap();
        let eqs = DesignEquations::derive(&l);
        assert_eq!(eqs.len(), 6);
        assert_eq!(eqs.format_machine(0), "-k1*ax1*L2 + m2*g*sy2");
        assert_eq!(eqs.format_machine(1), "-k1*ay1*L2 + m2*g*sx2 + m3*g*L2");
        assert_eq!(eqs.format_machine(2), "-k1*ax1*bx1 - k1*ay1*by1 + m3*g*sy3");
        assert_eq!(eqs.format_machine(3), "k1*ax1*by1 - k1*ay1*bx1 + m3*g*sx3");
        assert_eq!(eqs.equations()[4].block, (2, 3));
        assert_eq!(eqs.equations()[1].name(), "K[1,2]b");
    }
}
