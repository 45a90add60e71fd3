//! Structural edits of a design: adding and removing links and springs, keeping every
//! parameter value that still has a place.

use crate::error::{CoreError, Result};
use crate::linkage::model::{Design, Linkage, SpringPair};
use crate::linkage::param::Param;

impl Design {
    /// The design on another linkage: each new parameter takes the value of `source(p)` in this
    /// design when that exists, else its default.
    pub fn restructured(&self, linkage: Linkage, source: impl Fn(Param) -> Option<Param>) -> Design {
        let mut d = Design::new(linkage);
        for p in d.linkage().params() {
            if let Some(old) = source(p).filter(|o| self.linkage().var(*o).is_some()) {
                let _ = d.set(p, self.get(old));
            }
        }
        d
    }

    /// Appends a moving link at the distal end.
    pub fn add_link(&self) -> Result<Design> {
        let l = Linkage::new(self.linkage().links() + 1, self.linkage().springs().to_vec())?;
        Ok(self.restructured(l, Some))
    }

    /// Removes the distal link and every spring attached to it.
    pub fn remove_last_link(&self) -> Result<Design> {
        let n = self.linkage().links();
        if n <= 2 {
            return Err(CoreError::TooFewLinks(n - 1));
        }
        let keep: Vec<usize> =
            (1..=self.linkage().springs().len()).filter(|&j| self.linkage().springs()[j - 1].to < n).collect();
        let springs: Vec<SpringPair> = keep.iter().map(|&j| self.linkage().springs()[j - 1]).collect();
        let l = Linkage::new(n - 1, springs)?;
        Ok(self.restructured(l, |p| renumber_spring(p, |j| keep.get(j - 1).copied())))
    }

    /// Appends spring `from`-`to` (its parameters start at 0).
    pub fn add_spring(&self, from: usize, to: usize) -> Result<Design> {
        let mut springs = self.linkage().springs().to_vec();
        springs.push(SpringPair { from, to });
        let l = Linkage::new(self.linkage().links(), springs)?;
        Ok(self.restructured(l, Some))
    }

    /// Removes spring `j` (1-based); later springs move down by one.
    pub fn remove_spring(&self, j: usize) -> Result<Design> {
        let s = self.linkage().springs().len();
        if j == 0 || j > s {
            return Err(CoreError::NotInModel {
                name: format!("spring {j}"),
                why: format!("the model has {s} springs"),
            });
        }
        let mut springs = self.linkage().springs().to_vec();
        springs.remove(j - 1);
        let l = Linkage::new(self.linkage().links(), springs)?;
        Ok(self.restructured(l, |p| renumber_spring(p, |i| Some(if i >= j { i + 1 } else { i }))))
    }
}

/// Maps a spring parameter of the new numbering to the old one (`old_of(new index)`).
fn renumber_spring(p: Param, old_of: impl Fn(usize) -> Option<usize>) -> Option<Param> {
    Some(match p {
        Param::K(j) => Param::K(old_of(j)?),
        Param::Ax(j) => Param::Ax(old_of(j)?),
        Param::Ay(j) => Param::Ay(old_of(j)?),
        Param::Bx(j) => Param::Bx(old_of(j)?),
        Param::By(j) => Param::By(old_of(j)?),
        other => other,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structural_edits_keep_values() {
        let l = Linkage::from_pairs(None, &[(1, 3), (2, 3), (1, 2)]).unwrap();
        let mut d = Design::new(l);
        d.set_named("k1", 1.0).unwrap();
        d.set_named("k2", 2.0).unwrap();
        d.set_named("k3", 3.0).unwrap();
        d.set_named("L2", 0.3).unwrap();
        let r = d.remove_spring(2).unwrap();
        assert_eq!(r.linkage().springs().len(), 2);
        assert_eq!(r.get(Param::K(1)), 1.0);
        assert_eq!(r.get(Param::K(2)), 3.0);
        assert_eq!(r.get(Param::L(2)), 0.3);
        let a = d.add_link().unwrap();
        assert_eq!(a.linkage().links(), 4);
        assert_eq!(a.get(Param::K(3)), 3.0);
        let s = a.add_spring(3, 4).unwrap();
        assert_eq!(s.get(Param::K(4)), 0.0);
        let back = d.remove_last_link().unwrap();
        // Springs 1 (1-3) and 2 (2-3) end on link 3 and go; spring 3 (1-2) becomes spring 1.
        assert_eq!(back.linkage().springs(), &[SpringPair { from: 1, to: 2 }]);
        assert_eq!(back.get(Param::K(1)), 3.0);
        assert!(d.remove_spring(9).is_err());
        assert!(d.add_spring(2, 2).is_err());
    }
}
