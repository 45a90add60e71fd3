//! The zero-free-length view of a branch: the best line F = k (L − L_f) and where it holds.

use serde::{Deserialize, Serialize};

/// The zero-free-length view of a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ZflsView {
    /// Best line F = k (L − L_f) over the fitted points.
    pub k: f64,
    pub free_length: f64,
    /// The longest length range in which |F − k_zfls·L| ≤ tol·F (m).
    pub range: [f64; 2],
    /// The stiffness of that zero-free-length line (N/m).
    pub zfls_k: f64,
    pub tol: f64,
}

/// The best line and the largest range where the band acts as a zero-free-length spring.
pub fn zfls_view(length_m: &[f64], force_n: &[f64], tol: f64) -> Option<ZflsView> {
    let mut pts: Vec<(f64, f64)> =
        length_m.iter().zip(force_n).filter(|(l, f)| **l > 0.0 && **f > 0.0).map(|(l, f)| (*l, *f)).collect();
    if pts.len() < 2 {
        return None;
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = pts.len() as f64;
    let (sl, sf) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (ml, mf) = (sl / n, sf / n);
    let (sxx, sxy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + (p.0 - ml).powi(2), b + (p.0 - ml) * (p.1 - mf)));
    let k = sxy / sxx.max(1e-300);
    let free_length = ml - mf / k;
    // A force that does not grow with length (a constant column) is no spring at all.
    if !(k.is_finite() && k > 0.0 && free_length.is_finite()) {
        return None;
    }
    // Longest window (in L order) with max q / min q ≤ (1 + tol)/(1 − tol), q = F/L.
    let q: Vec<f64> = pts.iter().map(|p| p.1 / p.0).collect();
    let ratio = (1.0 + tol) / (1.0 - tol);
    let (mut maxd, mut mind) = (std::collections::VecDeque::new(), std::collections::VecDeque::new());
    let (mut lo, mut best) = (0usize, (0usize, 0usize));
    for hi in 0..q.len() {
        while maxd.back().is_some_and(|&j: &usize| q[j] <= q[hi]) {
            maxd.pop_back();
        }
        maxd.push_back(hi);
        while mind.back().is_some_and(|&j: &usize| q[j] >= q[hi]) {
            mind.pop_back();
        }
        mind.push_back(hi);
        while q[*maxd.front()?] > ratio * q[*mind.front()?] {
            lo += 1;
            while maxd.front().is_some_and(|&j| j < lo) {
                maxd.pop_front();
            }
            while mind.front().is_some_and(|&j| j < lo) {
                mind.pop_front();
            }
        }
        if pts[hi].0 - pts[lo].0 > pts[best.1].0 - pts[best.0].0 {
            best = (lo, hi);
        }
    }
    let window = &q[best.0..=best.1];
    let (qmin, qmax) = window.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    Some(ZflsView {
        k,
        free_length,
        range: [pts[best.0].0, pts[best.1].0],
        zfls_k: 0.5 * (qmax * (1.0 - tol) + qmin * (1.0 + tol)),
        tol,
    })
}
