//! Synthetic linkages: random layouts and fully sprung chains for tests, benchmarks and demos.

use crate::error::Result;
use crate::linkage::model::{Design, Linkage, SpringPair};
use crate::linkage::param::Param;
use crate::math::rng::Rng;

/// `springs` springs between random link pairs of an `links`-link chain (any span).
pub fn random_layout(links: usize, springs: usize, rng: &mut Rng) -> Result<Linkage> {
    let links = links.max(2);
    let pairs: Vec<SpringPair> = (0..springs)
        .map(|_| {
            let from = 1 + (rng.next_u64() as usize) % (links - 1);
            let to = from + 1 + (rng.next_u64() as usize) % (links - from);
            SpringPair { from, to }
        })
        .collect();
    Linkage::new(links, pairs)
}

/// One spring between every pair of links: n(n−1)/2 springs, the general balanceable layout.
/// Fails where that is more springs than a model may have (above 46 links).
pub fn complete_layout(links: usize) -> Result<Linkage> {
    let pairs = (1..links).flat_map(|a| (a + 1..=links).map(move |b| SpringPair { from: a, to: b })).collect();
    Linkage::new(links, pairs)
}

/// A complete layout with random arm-sized values (lengths 0.2–0.5 m, masses 0.5–3 kg,
/// stiffnesses 200–1000 N/m, proximal attachments within ±0.1 m along and 0.05–0.15 m off
/// the link axis). The distal attachments are left at 0: solving for every `bx`, `by` is a
/// linear, square system that balances it.
pub fn complete_design(links: usize, rng: &mut Rng) -> Result<Design> {
    let linkage = complete_layout(links)?;
    let springs = linkage.springs().len();
    let links = linkage.links();
    let mut d = Design::new(linkage);
    for u in 2..=links {
        d.set(Param::L(u), rng.range(0.2, 0.5))?;
        d.set(Param::M(u), rng.range(0.5, 3.0))?;
        d.set(Param::Sx(u), rng.range(0.05, 0.3))?;
        d.set(Param::Sy(u), rng.range(-0.05, 0.05))?;
    }
    for j in 1..=springs {
        d.set(Param::K(j), rng.range(200.0, 1000.0))?;
        d.set(Param::Ax(j), rng.range(-0.1, 0.1))?;
        d.set(Param::Ay(j), rng.range(0.05, 0.15))?;
    }
    Ok(d)
}

/// A serial chain of `links` links (link 1 the world) held by two springs from the world to each
/// moving link, with arm-sized values as in [`complete_design`], and as unknowns every link-side
/// attachment but the last `by`: the long-chain case of the solver's benchmarks (a linear
/// system of 4(n − 1) − 1 unknowns in about n² equations).
pub fn world_spring_chain(links: usize, rng: &mut Rng) -> Result<(Design, Vec<Param>)> {
    let links = links.max(2);
    let pairs = (2..=links).flat_map(|u| [SpringPair { from: 1, to: u }, SpringPair { from: 1, to: u }]).collect();
    let linkage = Linkage::new(links, pairs)?;
    let springs = linkage.springs().len();
    let mut d = Design::new(linkage);
    for u in 2..=links {
        d.set(Param::L(u), rng.range(0.2, 0.5))?;
        d.set(Param::M(u), rng.range(0.5, 3.0))?;
        d.set(Param::Sx(u), rng.range(0.05, 0.3))?;
    }
    for j in 1..=springs {
        d.set(Param::K(j), rng.range(200.0, 1000.0))?;
        d.set(Param::Ax(j), rng.range(-0.1, 0.1))?;
        d.set(Param::Ay(j), rng.range(0.05, 0.15))?;
    }
    let mut unknowns = distal_attachments(d.linkage());
    unknowns.pop();
    Ok((d, unknowns))
}

/// Every distal attachment (`bx{j}`, `by{j}`) of a design's springs.
pub fn distal_attachments(linkage: &Linkage) -> Vec<Param> {
    (1..=linkage.springs().len()).flat_map(|j| [Param::Bx(j), Param::By(j)]).collect()
}
