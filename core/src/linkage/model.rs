//! The planar serial linkage with zero-free-length springs and its parameter values.

use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result};
use crate::linkage::param::Param;

/// Largest number of links a model may have (guards against absurd input).
pub const MAX_LINKS: usize = 256;
/// Largest number of springs a model may have.
pub const MAX_SPRINGS: usize = 1024;

/// A zero-free-length spring's topology: from link `from` to link `to`, `from < to`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SpringPair {
    pub from: usize,
    pub to: usize,
}

/// Topology of a planar serial linkage: `links` links (link 1 the fixed world) and the springs.
#[derive(Debug, PartialEq, Eq)]
pub struct Linkage {
    links: usize,
    springs: Vec<SpringPair>,
}

impl Clone for Linkage {
    fn clone(&self) -> Linkage {
        Linkage { links: self.links, springs: self.springs.clone() }
    }

    fn clone_from(&mut self, source: &Linkage) {
        self.links = source.links;
        self.springs.clone_from(&source.springs);
    }
}

impl Linkage {
    /// A validated linkage. Errors name the offending spring or count.
    pub fn new(links: usize, springs: Vec<SpringPair>) -> Result<Linkage> {
        if links < 2 {
            return Err(CoreError::TooFewLinks(links));
        }
        if links > MAX_LINKS {
            return Err(CoreError::TooManyLinks { got: links, max: MAX_LINKS });
        }
        if springs.len() > MAX_SPRINGS {
            return Err(CoreError::TooManySprings { got: springs.len(), max: MAX_SPRINGS });
        }
        for (i, s) in springs.iter().enumerate() {
            let why = if s.from == 0 || s.to == 0 {
                Some("links are numbered from 1 (link 1 is the fixed world)".to_string())
            } else if s.from == s.to {
                Some("a spring must join two different links".to_string())
            } else if s.from > s.to {
                Some(format!("write it from the lower link: {}-{}", s.to, s.from))
            } else if s.to > links {
                Some(format!("the model has only {links} links"))
            } else {
                None
            };
            if let Some(why) = why {
                return Err(CoreError::BadSpring { spring: i + 1, from: s.from, to: s.to, why });
            }
        }
        Ok(Linkage { links, springs })
    }

    /// Springs as `(from, to)` pairs with the number of links taken as the highest one used.
    pub fn from_pairs(links: Option<usize>, pairs: &[(usize, usize)]) -> Result<Linkage> {
        let springs: Vec<SpringPair> = pairs.iter().map(|&(from, to)| SpringPair { from, to }).collect();
        let links = links.unwrap_or_else(|| springs.iter().map(|s| s.from.max(s.to)).max().unwrap_or(0));
        Linkage::new(links, springs)
    }

    pub fn links(&self) -> usize {
        self.links
    }

    pub fn springs(&self) -> &[SpringPair] {
        &self.springs
    }

    fn moving(&self) -> usize {
        self.links - 1
    }

    /// Number of parameters of the model.
    pub fn param_count(&self) -> usize {
        5 * self.springs.len() + 4 * self.moving() + 1
    }

    /// The parameters in their canonical order: per spring `k, ax, ay, bx, by`; then every `m`;
    /// `g`; every `sx, sy`; every `L`. This order is also the variable order of the design
    /// equations, which makes printed terms read as in the method's papers (`k1*ax1*L2`).
    pub fn params(&self) -> Vec<Param> {
        let mut out = Vec::with_capacity(self.param_count());
        for j in 1..=self.springs.len() {
            out.extend([Param::K(j), Param::Ax(j), Param::Ay(j), Param::Bx(j), Param::By(j)]);
        }
        out.extend((2..=self.links).map(Param::M));
        out.push(Param::G);
        for u in 2..=self.links {
            out.extend([Param::Sx(u), Param::Sy(u)]);
        }
        out.extend((2..=self.links).map(Param::L));
        out
    }

    /// Index of a parameter in [`Linkage::params`], or `None` when the model does not have it.
    pub fn var(&self, p: Param) -> Option<usize> {
        let s = self.springs.len();
        let nm = self.moving();
        let spring = |j: usize, off: usize| (j >= 1 && j <= s).then(|| 5 * (j - 1) + off);
        let link = |u: usize| (u >= 2 && u <= self.links).then(|| u - 2);
        match p {
            Param::K(j) => spring(j, 0),
            Param::Ax(j) => spring(j, 1),
            Param::Ay(j) => spring(j, 2),
            Param::Bx(j) => spring(j, 3),
            Param::By(j) => spring(j, 4),
            Param::M(u) => link(u).map(|i| 5 * s + i),
            Param::G => Some(5 * s + nm),
            Param::Sx(u) => link(u).map(|i| 5 * s + nm + 1 + 2 * i),
            Param::Sy(u) => link(u).map(|i| 5 * s + nm + 2 + 2 * i),
            Param::L(u) => link(u).map(|i| 5 * s + 3 * nm + 1 + i),
        }
    }

    /// The index of `p`, or an error that says why the model has no such parameter.
    pub fn require_var(&self, p: Param) -> Result<usize> {
        self.var(p).ok_or_else(|| {
            let why = if p.is_spring_param() {
                match self.springs.len() {
                    0 => "the model has no springs".to_string(),
                    1 => "the model has only spring 1".to_string(),
                    s => format!("the model has springs 1..{s}"),
                }
            } else if p.index() == 1 {
                "link 1 is the fixed world; moving links are numbered from 2".to_string()
            } else {
                format!("the model has moving links 2..{}", self.links)
            };
            CoreError::NotInModel { name: p.to_string(), why }
        })
    }

    /// Parses a parameter name and checks that the model has it.
    pub fn parse_param(&self, name: &str) -> Result<Param> {
        let p: Param = name.trim().parse()?;
        self.require_var(p)?;
        Ok(p)
    }
}

/// A linkage together with a value for every parameter: one complete design.
#[derive(Debug, PartialEq)]
pub struct Design {
    linkage: Linkage,
    values: Vec<f64>,
}

impl Clone for Design {
    fn clone(&self) -> Design {
        Design { linkage: self.linkage.clone(), values: self.values.clone() }
    }

    /// Into the vectors already held (a Monte Carlo worker resets its design per sample without
    /// allocating).
    fn clone_from(&mut self, source: &Design) {
        self.linkage.clone_from(&source.linkage);
        self.values.clone_from(&source.values);
    }
}

impl Design {
    /// A design with every parameter at its default (0, `g` = 9.81).
    pub fn new(linkage: Linkage) -> Design {
        let values = linkage.params().into_iter().map(Param::default_value).collect();
        Design { linkage, values }
    }

    pub fn linkage(&self) -> &Linkage {
        &self.linkage
    }

    /// Values in the order of [`Linkage::params`].
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Value of a parameter (its default when the model does not have it).
    pub fn get(&self, p: Param) -> f64 {
        self.linkage.var(p).map_or(p.default_value(), |i| self.values[i])
    }

    /// Sets a parameter; refuses names the model lacks and non-finite values.
    pub fn set(&mut self, p: Param, value: f64) -> Result<()> {
        let i = self.linkage.require_var(p)?;
        if !value.is_finite() {
            return Err(CoreError::NotFinite { name: p.to_string(), value });
        }
        // Magnitudes only: a solve may legitimately give a negative mass (it warns), and a saved
        // design must load again. Negative lengths and masses are refused at the input edge.
        // The name is formatted only for a refusal (a Monte Carlo sets values by the million).
        if !crate::limits::within_magnitude(value, p.dimension().into()) {
            crate::limits::check_magnitude(&p.to_string(), value, p.dimension().into())?;
        }
        self.values[i] = value;
        Ok(())
    }

    /// [`Design::set`] for a value an engineer typed: link lengths and masses cannot be negative
    /// either, and every value lies in its quantity's plausible range.
    pub fn set_input(&mut self, p: Param, value: f64) -> Result<()> {
        use crate::limits::Kind;
        let kind = match p {
            Param::L(_) => Kind::PositiveLength,
            Param::M(_) => Kind::Mass,
            _ => p.dimension().into(),
        };
        self.linkage.require_var(p)?;
        crate::limits::check(&p.to_string(), value, kind)?;
        self.set(p, value)
    }

    /// [`Design::set_input`] by name.
    pub fn set_named_input(&mut self, name: &str, value: f64) -> Result<Param> {
        let p = self.linkage.parse_param(name)?;
        self.set_input(p, value)?;
        Ok(p)
    }

    /// Sets a parameter given by name.
    pub fn set_named(&mut self, name: &str, value: f64) -> Result<Param> {
        let p = self.linkage.parse_param(name)?;
        self.set(p, value)?;
        Ok(p)
    }

    /// Every parameter with its value, in canonical order.
    pub fn named_values(&self) -> Vec<(Param, f64)> {
        self.linkage.params().into_iter().zip(self.values.iter().copied()).collect()
    }

    /// Replaces all values at once (same order as [`Linkage::params`]).
    pub(crate) fn with_values(&self, values: Vec<f64>) -> Design {
        debug_assert_eq!(values.len(), self.values.len());
        Design { linkage: self.linkage.clone(), values }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn var_indices_cover_params_in_order() {
        let l = Linkage::from_pairs(Some(4), &[(1, 3), (2, 3), (2, 4)]).unwrap();
        let ps = l.params();
        assert_eq!(ps.len(), l.param_count());
        for (i, p) in ps.iter().enumerate() {
            assert_eq!(l.var(*p), Some(i), "{p}");
        }
        assert_eq!(l.var(Param::L(1)), None);
        assert_eq!(l.var(Param::L(5)), None);
        assert_eq!(l.var(Param::K(4)), None);
    }

    #[test]
    fn bad_springs_are_named() {
        assert!(matches!(Linkage::from_pairs(None, &[(3, 1)]), Err(CoreError::BadSpring { spring: 1, .. })));
        assert!(matches!(Linkage::from_pairs(None, &[(1, 3), (2, 2)]), Err(CoreError::BadSpring { spring: 2, .. })));
        assert!(matches!(Linkage::from_pairs(Some(2), &[(1, 3)]), Err(CoreError::BadSpring { .. })));
        assert!(matches!(Linkage::from_pairs(None, &[(0, 2)]), Err(CoreError::BadSpring { .. })));
        assert!(Linkage::from_pairs(None, &[]).is_err());
    }

    #[test]
    fn defaults_and_finite_values() {
        let l = Linkage::from_pairs(None, &[(1, 2)]).unwrap();
        let mut d = Design::new(l);
        assert_eq!(d.get(Param::G), 9.81);
        assert_eq!(d.get(Param::L(2)), 0.0);
        assert!(d.set(Param::L(2), f64::NAN).is_err());
        assert!(d.set(Param::L(3), 1.0).is_err());
        d.set_named("L2", 0.3).unwrap();
        assert_eq!(d.get(Param::L(2)), 0.3);
    }
}
