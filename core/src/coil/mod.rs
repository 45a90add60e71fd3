//! Steel springs made to act as zero-free-length springs (issue 25): a helical extension spring
//! behind a wire over a pulley. The spring's force is F = F_i + k (L − L_f) for L ≥ L_f; a wire
//! chosen so that the spring's length is L = |AB| + L₀*, L₀* = L_f − F_i/k its zero-force
//! intercept, makes F = k |AB| while |AB| ≥ F_i/k (below, the coils close and the wire slackens)
//! and while the stress stays allowable. Those two bounds are the steel spring's counterpart of a
//! band's linearity range.
//!
//! Formulas from Budynas & Nisbett, *Shigley's Mechanical Engineering Design*, 10th ed. (2015),
//! ch. 10: the rate k = G d⁴ / (8 D³ N_a) (eq. 10-9), the Bergsträsser factor
//! K_B = (4C + 2)/(4C − 3) (eq. 10-5) and the body stress τ = K_B 8 F D / (π d³) (eq. 10-7), the
//! minimum tensile strength S_ut = A / d^m (eq. 10-14, Table 10-4), the preferred range of the
//! (uncorrected) initial-tension stress τ_i = 8 F_i D/(π d³) = 231 / e^(0.105 C) ± 6.9 (4 − (C − 3)/6.5)
//! MPa (eq. 10-46, Fig. 10-7), the
//! hooks' bending σ_A = F [(K)_A 16 D/(π d³) + 4/(π d²)] with (K)_A = (4C₁² − C₁ − 1)/(4C₁ (C₁ − 1)),
//! C₁ = 2 r₁/d (eqs. 10-34, 10-35), and torsion τ_B = (K)_B 8 F D/(π d³) with
//! (K)_B = (4C₂ − 1)/(4C₂ − 4), C₂ = 2 r₂/d (eqs. 10-36, 10-37), the free length of a spring
//! with full-loop hooks L_f = 2 (D − d) + (N_b + 1) d (eq. 10-40), and the static allowables
//! (Table 10-7: body 45 %, hook bending 75 %, hook torsion 40 % of S_ut for cold-drawn carbon
//! steels; 35 %, 55 %, 30 % for austenitic stainless).

use serde::{Deserialize, Serialize};

pub mod catalogue;
pub mod fit;
pub mod pulley;

use crate::error::{CoreError, Result};

/// A spring wire's material: its tensile strength law, shear modulus, density and static
/// allowables (fractions of S_ut).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wire {
    /// The name the CLI and the project use (`music-wire`).
    pub name: String,
    /// What it is (`music wire, ASTM A228`).
    pub label: String,
    /// S_ut = A / d^m with d in mm: A in MPa·mm^m.
    pub a_mpa_mm_m: f64,
    pub m: f64,
    pub shear_modulus_pa: f64,
    /// Young's modulus (for the hooks' share of the active coils, N_a = N_b + G/E).
    pub elastic_modulus_pa: f64,
    pub density_kg_m3: f64,
    /// Allowable body torsion, hook bending and hook torsion as fractions of S_ut.
    pub body: f64,
    pub hook_bending: f64,
    pub hook_torsion: f64,
}

/// The bundled wire materials (Shigley Table 10-4, 10-5 and 10-7, E from Table 10-5; densities of carbon steel
/// 7 850 kg/m³, austenitic stainless 7 900 kg/m³). A project may add its own.
pub fn wires() -> Vec<Wire> {
    let carbon = |name: &str, label: &str, a: f64, m: f64, g: f64, e: f64| Wire {
        name: name.into(),
        label: label.into(),
        a_mpa_mm_m: a,
        m,
        shear_modulus_pa: g,
        elastic_modulus_pa: e,
        density_kg_m3: 7850.0,
        body: 0.45,
        hook_bending: 0.75,
        hook_torsion: 0.40,
    };
    vec![
        carbon("music-wire", "music wire, ASTM A228", 2211.0, 0.145, 81.7e9, 196.5e9),
        carbon("hard-drawn", "hard-drawn wire, ASTM A227", 1783.0, 0.190, 80.0e9, 197.9e9),
        Wire {
            name: "stainless-302".into(),
            label: "stainless steel 302, ASTM A313".into(),
            a_mpa_mm_m: 1867.0,
            m: 0.146,
            shear_modulus_pa: 69.0e9,
            elastic_modulus_pa: 193.0e9,
            density_kg_m3: 7900.0,
            body: 0.35,
            hook_bending: 0.55,
            hook_torsion: 0.30,
        },
    ]
}

impl Wire {
    /// The wire named `name` among `extra` (a project's own) and the bundled ones.
    pub fn find(name: &str, extra: &[Wire]) -> Result<Wire> {
        extra.iter().cloned().chain(wires()).find(|w| w.name == name).ok_or_else(|| {
            let names: Vec<String> = extra.iter().chain(wires().iter()).map(|w| w.name.clone()).collect();
            CoreError::Coil(format!("no wire material `{name}` (expected one of {})", names.join(", ")))
        })
    }

    /// Checks a wire material of a project's own: a name of its own (not a bundled wire's, not
    /// `earlier`'s, in any case), a spring wire's numbers (A up to 10 000 MPa·mm^m, moduli from
    /// 1 to 1 000 GPa, a density from 1 000 to 25 000 kg/m³: what metals and fibres span),
    /// allowables between 0 and 1 of S_ut.
    pub fn validate(&self, earlier: &[Wire]) -> Result<()> {
        let bad = |why: String| Err(CoreError::Coil(format!("wire material `{}`: {why}", self.name)));
        if self.name.trim().is_empty() {
            return Err(CoreError::Coil("a wire material needs a name".into()));
        }
        if wires().iter().chain(earlier).any(|w| w.name.eq_ignore_ascii_case(self.name.trim())) {
            return bad("the name is taken (by a bundled wire or one given before): give it another".into());
        }
        for (what, v, lo, hi, unit) in [
            ("A", self.a_mpa_mm_m, 0.0, 1e4, "MPa·mm^m"),
            ("shear modulus", self.shear_modulus_pa, 1e9, 1e12, "Pa"),
            ("Young's modulus", self.elastic_modulus_pa, 1e9, 1e12, "Pa"),
            ("density", self.density_kg_m3, 1e3, 2.5e4, "kg/m³"),
        ] {
            if !(v.is_finite() && v > lo && v <= hi) {
                return bad(format!("its {what} must lie above {lo:e} and up to {hi:e} {unit}, got {v}"));
            }
        }
        if !(self.m.is_finite() && (0.0..1.0).contains(&self.m)) {
            return bad(format!("the exponent m must be at least 0 and below 1, got {}", self.m));
        }
        for (what, v) in [("body", self.body), ("hook bending", self.hook_bending), ("hook torsion", self.hook_torsion)]
        {
            if !(v.is_finite() && v > 0.0 && v <= 1.0) {
                return bad(format!("the {what} allowable must be above 0 and at most 1 (of S_ut), got {v}"));
            }
        }
        Ok(())
    }

    /// The minimum tensile strength of wire of diameter `d_m` (Pa).
    pub fn tensile_strength_pa(&self, d_m: f64) -> f64 {
        self.a_mpa_mm_m / (d_m * 1e3).powf(self.m) * 1e6
    }
}

/// The hooks' bend radii: r₁, the hook's mean radius (bending at A), and r₂, the radius where
/// the hook turns out of the body (torsion at B).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Hooks {
    pub r1_m: f64,
    pub r2_m: f64,
}

impl Hooks {
    /// Full-loop hooks on a coil of mean diameter `mean_d_m` and wire `wire_d_m`: r₁ = D/2 and
    /// r₂ = 2d (C₂ = 4, the smallest Shigley recommends).
    pub fn full_loop(mean_d_m: f64, wire_d_m: f64) -> Hooks {
        Hooks { r1_m: 0.5 * mean_d_m, r2_m: 2.0 * wire_d_m }
    }
}

/// A helical extension spring: its wire, wire diameter d, mean coil diameter D, active coils
/// N_a, initial tension F_i, free length L_f (inside the hooks) and hooks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coil {
    pub wire: Wire,
    pub wire_d_m: f64,
    pub mean_d_m: f64,
    pub active_coils: f64,
    pub initial_tension_n: f64,
    pub free_length_m: f64,
    pub hooks: Hooks,
}

/// Which limit a coil's largest load comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Limit {
    Body,
    HookBending,
    HookTorsion,
}

impl Coil {
    /// Checks that every dimension is a finite positive number and the hooks fit the coil.
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("wire diameter", self.wire_d_m),
            ("mean coil diameter", self.mean_d_m),
            ("active coils", self.active_coils),
            ("free length", self.free_length_m),
            ("hook radius r1", self.hooks.r1_m),
            ("hook radius r2", self.hooks.r2_m),
        ];
        for (what, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(CoreError::Coil(format!("{what} must be a positive number, got {v}")));
            }
        }
        if !(self.initial_tension_n.is_finite() && self.initial_tension_n >= 0.0) {
            return Err(CoreError::Coil(format!(
                "initial tension must be zero or more, got {} N",
                self.initial_tension_n
            )));
        }
        if self.mean_d_m <= self.wire_d_m {
            return Err(CoreError::Coil(format!(
                "mean coil diameter {} mm is not larger than the wire's {} mm",
                self.mean_d_m * 1e3,
                self.wire_d_m * 1e3
            )));
        }
        if 2.0 * self.hooks.r1_m <= self.wire_d_m || 2.0 * self.hooks.r2_m <= self.wire_d_m {
            return Err(CoreError::Coil("a hook radius is not larger than half the wire diameter".into()));
        }
        Ok(())
    }

    /// The spring index C = D/d.
    pub fn index(&self) -> f64 {
        self.mean_d_m / self.wire_d_m
    }

    /// The rate k = G d⁴ / (8 D³ N_a) (N/m).
    pub fn rate_n_per_m(&self) -> f64 {
        self.wire.shear_modulus_pa * self.wire_d_m.powi(4) / (8.0 * self.mean_d_m.powi(3) * self.active_coils)
    }

    /// The Bergsträsser factor K_B = (4C + 2)/(4C − 3).
    pub fn bergstrasser(&self) -> f64 {
        bergstrasser(self.index())
    }

    /// The body's shear stress at load `force_n`: τ = K_B 8 F D / (π d³) (Pa).
    pub fn shear_stress_pa(&self, force_n: f64) -> f64 {
        self.bergstrasser() * 8.0 * force_n * self.mean_d_m / (std::f64::consts::PI * self.wire_d_m.powi(3))
    }

    /// The wire's minimum tensile strength S_ut (Pa).
    pub fn tensile_strength_pa(&self) -> f64 {
        self.wire.tensile_strength_pa(self.wire_d_m)
    }

    /// The allowable body shear stress (Pa).
    pub fn allowable_body_pa(&self) -> f64 {
        self.wire.body * self.tensile_strength_pa()
    }

    /// The preferred range of the uncorrected initial-tension stress, [lo, hi] (Pa).
    pub fn preferred_initial_stress_pa(&self) -> [f64; 2] {
        preferred_initial_stress_pa(self.index())
    }

    /// The initial-tension stress as the preferred range states it: uncorrected,
    /// τ_i = 8 F_i D / (π d³) (Shigley Fig. 10-7 and Example 10-7) (Pa).
    pub fn initial_stress_uncorrected_pa(&self) -> f64 {
        8.0 * self.initial_tension_n * self.mean_d_m / (std::f64::consts::PI * self.wire_d_m.powi(3))
    }

    /// The preferred range of the initial tension, [lo, hi] (N): the preferred (uncorrected)
    /// stress range as force, F_i = τ_i π d³ / (8 D).
    pub fn preferred_initial_tension_n(&self) -> [f64; 2] {
        let per_n = 8.0 * self.mean_d_m / (std::f64::consts::PI * self.wire_d_m.powi(3));
        let [lo, hi] = self.preferred_initial_stress_pa();
        [lo.max(0.0) / per_n, hi / per_n]
    }

    /// The hook's bending stress at A at load `force_n` (Pa).
    pub fn hook_bending_pa(&self, force_n: f64) -> f64 {
        let (d, dm) = (self.wire_d_m, self.mean_d_m);
        let c1 = 2.0 * self.hooks.r1_m / d;
        let ka = (4.0 * c1 * c1 - c1 - 1.0) / (4.0 * c1 * (c1 - 1.0));
        let pi = std::f64::consts::PI;
        force_n * (ka * 16.0 * dm / (pi * d.powi(3)) + 4.0 / (pi * d * d))
    }

    /// The hook's torsion stress at B at load `force_n` (Pa).
    pub fn hook_torsion_pa(&self, force_n: f64) -> f64 {
        let d = self.wire_d_m;
        let c2 = 2.0 * self.hooks.r2_m / d;
        let kb = (4.0 * c2 - 1.0) / (4.0 * c2 - 4.0);
        kb * 8.0 * force_n * self.mean_d_m / (std::f64::consts::PI * d.powi(3))
    }

    /// The largest static load, and the limit it comes from: the body's torsion, the hook's
    /// bending or the hook's torsion reaching its allowable (all three linear in the load).
    pub fn max_load_n(&self) -> (f64, Limit) {
        let sut = self.tensile_strength_pa();
        let limits = [
            (self.wire.body * sut / self.shear_stress_pa(1.0), Limit::Body),
            (self.wire.hook_bending * sut / self.hook_bending_pa(1.0), Limit::HookBending),
            (self.wire.hook_torsion * sut / self.hook_torsion_pa(1.0), Limit::HookTorsion),
        ];
        limits.into_iter().fold((f64::INFINITY, Limit::Body), |a, b| if b.0 < a.0 { b } else { a })
    }

    /// The force at spring length `length_m` (inside the hooks): F_i + k (L − L_f), `None` below
    /// the free length (the coils are closed: the spring does not get shorter).
    pub fn force_n(&self, length_m: f64) -> Option<f64> {
        (length_m >= self.free_length_m)
            .then(|| self.initial_tension_n + self.rate_n_per_m() * (length_m - self.free_length_m))
    }

    /// The zero-force intercept L₀* = L_f − F_i/k.
    pub fn zero_force_length_m(&self) -> f64 {
        self.free_length_m - self.initial_tension_n / self.rate_n_per_m()
    }

    /// The longest length at the largest static load.
    pub fn max_length_m(&self) -> f64 {
        self.free_length_m + (self.max_load_n().0 - self.initial_tension_n) / self.rate_n_per_m()
    }

    /// Behind a wire and pulley, the range of |AB| over which the spring acts as a
    /// zero-free-length spring: from F_i/k (the coils just open) to F_max/k (the largest
    /// allowable load).
    pub fn zfl_range_m(&self) -> [f64; 2] {
        let k = self.rate_n_per_m();
        [self.initial_tension_n / k, self.max_load_n().0 / k]
    }

    /// The wire's mass: the active coils and two full-loop hooks, π D (N_a + 2) of wire.
    pub fn mass_kg(&self) -> f64 {
        let pi = std::f64::consts::PI;
        self.wire.density_kg_m3 * pi * self.wire_d_m.powi(2) / 4.0 * pi * self.mean_d_m * (self.active_coils + 2.0)
    }
}

/// Wire diameters a spring maker stocks (mm; the preferred sizes of EN 10270).
pub const STANDARD_WIRE_MM: [f64; 52] = [
    0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50, 0.55, 0.60, 0.65, 0.70, 0.75, 0.80, 0.85, 0.90, 0.95, 1.00, 1.10, 1.20,
    1.25, 1.30, 1.40, 1.50, 1.60, 1.70, 1.80, 1.90, 2.00, 2.10, 2.25, 2.40, 2.50, 2.60, 2.80, 3.00, 3.20, 3.40, 3.60,
    3.80, 4.00, 4.25, 4.50, 4.75, 5.00, 5.30, 5.60, 6.00, 6.30, 6.50, 7.00, 7.50, 8.00,
];

/// The fewest active coils a candidate may have (fewer make the rate hard to hold).
pub const MIN_ACTIVE_COILS: f64 = 3.0;

/// A sized spring: the coil, its figures, and the initial tensions that keep it a
/// zero-free-length spring over the asked range while staying in the preferred range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    pub wire_d_m: f64,
    pub mean_d_m: f64,
    pub index: f64,
    pub active_coils: f64,
    pub k_n_per_m: f64,
    pub initial_tension_n: f64,
    /// [lo, hi]: the preferred range, capped at k · |AB|_min.
    pub initial_tension_range_n: [f64; 2],
    pub free_length_m: f64,
    pub zero_force_length_m: f64,
    pub max_length_m: f64,
    /// At the longest |AB|, the stress of the limiting place and its allowable.
    pub max_stress_pa: f64,
    pub allowable_pa: f64,
    pub limit: Limit,
    pub utilisation: f64,
    pub mass_kg: f64,
    #[serde(skip)]
    pub coil: Coil,
}

/// What to size for: the rate, the |AB| range over the workspace, the wire and the index range.
#[derive(Debug, Clone, PartialEq)]
pub struct SizeRequest {
    pub k_n_per_m: f64,
    pub ab_range_m: [f64; 2],
    pub wire: Wire,
    pub index_range: [f64; 2],
    /// The largest utilisation accepted at the longest |AB| (1: up to the allowables; 0.8
    /// keeps a 25 % margin).
    pub max_utilisation: f64,
    pub rank: Rank,
}

impl SizeRequest {
    /// The usual request: index 4 to 12, up to the allowables, lightest first (what a spring
    /// sized anew for a changed design, and a subdivision's steel physical spring, are sized by).
    pub fn lightest(k_n_per_m: f64, ab_range_m: [f64; 2], wire: Wire) -> SizeRequest {
        SizeRequest { k_n_per_m, ab_range_m, wire, index_range: [4.0, 12.0], max_utilisation: 1.0, rank: Rank::Mass }
    }
}

/// How candidates are ordered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Rank {
    /// Lightest first.
    Mass,
    /// Shortest free length first (the space it takes).
    Length,
}

/// The coil of wire `d_m` at index `c` for rate `k`, with full-loop hooks and the initial
/// tension `f_i`.
fn coil_at(wire: &Wire, d_m: f64, c: f64, k: f64, f_i: f64) -> Coil {
    let mean = c * d_m;
    let active = wire.shear_modulus_pa * d_m / (8.0 * c.powi(3) * k);
    let body = active - wire.shear_modulus_pa / wire.elastic_modulus_pa;
    Coil {
        wire: wire.clone(),
        wire_d_m: d_m,
        mean_d_m: mean,
        active_coils: active,
        initial_tension_n: f_i,
        free_length_m: 2.0 * (mean - d_m) + (body + 1.0) * d_m,
        hooks: Hooks::full_loop(mean, d_m),
    }
}

/// Candidate springs for `req` over the standard wire diameters, ranked as it asks: per
/// diameter, the index (in steps of 1/200 of the asked range) that gives the lightest spring
/// with at least [`MIN_ACTIVE_COILS`], every stress within `max_utilisation` of its allowable at
/// the longest |AB|, and an initial
/// tension in the preferred range no larger than k · |AB|_min (so it is zero-free-length from
/// the shortest |AB|). Its initial tension is the preferred midpoint, capped there.
pub fn size(req: &SizeRequest) -> Result<Vec<Candidate>> {
    let (k, [lo, hi], [c_lo, c_hi]) = (req.k_n_per_m, req.ab_range_m, req.index_range);
    if !(k.is_finite() && k > 0.0) {
        return Err(CoreError::Coil(format!("the rate must be a positive number, got {k} N/m")));
    }
    if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi && hi > 0.0) {
        return Err(CoreError::Coil(format!("the |AB| range must be 0 ≤ LO ≤ HI, HI > 0, got {lo} to {hi} m")));
    }
    if lo <= 0.0 {
        return Err(CoreError::Coil(format!(
            "the |AB| range starts at {lo} m: it must start above 0 (behind its wire a steel spring is \
             zero-free-length only from |AB| = F_i/k, and every spring has an initial tension)"
        )));
    }
    if !(c_lo.is_finite() && c_hi.is_finite() && 2.0 <= c_lo && c_lo <= c_hi && c_hi <= 30.0) {
        return Err(CoreError::Coil(format!(
            "the index range must lie within 2 to 30 (4 to 12 is the usual), LO ≤ HI, got {c_lo} to {c_hi}"
        )));
    }
    let u_max = req.max_utilisation;
    if !(u_max.is_finite() && u_max > 0.0 && u_max <= 1.0) {
        return Err(CoreError::Coil(format!("the largest utilisation must be above 0 and at most 1, got {u_max}")));
    }
    let mut out = Vec::new();
    for d_mm in STANDARD_WIRE_MM {
        let d = d_mm * 1e-3;
        let steps = 200;
        let mut best: Option<Candidate> = None;
        for i in 0..=steps {
            let c = c_lo + (c_hi - c_lo) * i as f64 / steps as f64;
            let probe = coil_at(&req.wire, d, c, k, 0.0);
            if probe.active_coils < MIN_ACTIVE_COILS || probe.validate().is_err() {
                continue;
            }
            let [pref_lo, pref_hi] = probe.preferred_initial_tension_n();
            let cap = pref_hi.min(k * lo);
            if pref_lo > cap {
                continue;
            }
            let f_i = (0.5 * (pref_lo + pref_hi)).min(cap).max(pref_lo.max(0.0));
            let coil = coil_at(&req.wire, d, c, k, f_i);
            let (f_max, limit) = coil.max_load_n();
            let f_hi = k * hi;
            let utilisation = f_hi / f_max;
            if utilisation > u_max {
                continue;
            }
            let sut = coil.tensile_strength_pa();
            let (stress, allowable) = match limit {
                Limit::Body => (coil.shear_stress_pa(f_hi), coil.wire.body * sut),
                Limit::HookBending => (coil.hook_bending_pa(f_hi), coil.wire.hook_bending * sut),
                Limit::HookTorsion => (coil.hook_torsion_pa(f_hi), coil.wire.hook_torsion * sut),
            };
            let cand = Candidate {
                wire_d_m: d,
                mean_d_m: coil.mean_d_m,
                index: c,
                active_coils: coil.active_coils,
                k_n_per_m: coil.rate_n_per_m(),
                initial_tension_n: f_i,
                initial_tension_range_n: [pref_lo.max(0.0), cap],
                free_length_m: coil.free_length_m,
                zero_force_length_m: coil.zero_force_length_m(),
                max_length_m: coil.max_length_m(),
                max_stress_pa: stress,
                allowable_pa: allowable,
                limit,
                utilisation,
                mass_kg: coil.mass_kg(),
                coil,
            };
            if best.as_ref().is_none_or(|b| cand.mass_kg < b.mass_kg) {
                best = Some(cand);
            }
        }
        out.extend(best);
    }
    match req.rank {
        Rank::Mass => out.sort_by(|a, b| a.mass_kg.total_cmp(&b.mass_kg)),
        Rank::Length => out.sort_by(|a, b| a.free_length_m.total_cmp(&b.free_length_m)),
    }
    Ok(out)
}

/// K_B = (4C + 2)/(4C − 3).
fn bergstrasser(c: f64) -> f64 {
    (4.0 * c + 2.0) / (4.0 * c - 3.0)
}

/// τ_i = 231 / e^(0.105 C) ± 6.9 (4 − (C − 3)/6.5) MPa, as [lo, hi] in Pa.
fn preferred_initial_stress_pa(c: f64) -> [f64; 2] {
    let mid = 231.0 / (0.105 * c).exp();
    let half = 6.9 * (4.0 - (c - 3.0) / 6.5);
    [(mid - half) * 1e6, (mid + half) * 1e6]
}

#[cfg(test)]
mod tests {
    use super::*;

    const IN: f64 = 0.0254;
    const LBF: f64 = 4.448_221_615_260_5;
    const KPSI: f64 = 6.894_757_293e6;

    /// Shigley, 10th ed., Example 10-7: a hard-drawn steel extension spring, d = 0.035 in, outside
    /// diameter 0.248 in, hook radii r₁ = 0.106 in, r₂ = 0.089 in, initial tension 1.19 lbf,
    /// 12.17 body turns (N_a = N_b + G/E = 12.57 with G = 11.6 Mpsi, 80 GPa), loaded to
    /// 5.25 lbf. The book's answers: C = 6.086, K_B = 1.234, k = 17.91 lbf/in, S_ut = 264.7 kpsi,
    /// the preferred initial-tension stress 14.2–21.2 kpsi, the hook's bending 156.9 kpsi and it
    /// limits the load (safety factor 1.27). The initial-tension stress (18.58 kpsi), the body
    /// stress (82.0 kpsi) and the hook's torsion (78.6 kpsi) at 5.25 lbf are hand calculations
    /// from the book's inputs and formulas. (The book works in kpsi with A = 140 kpsi·in^m; the SI
    /// table's A = 1783 MPa·mm^m is the same law to 0.1 %.)
    fn example_10_7() -> Coil {
        let d = 0.035 * IN;
        let mean = 0.248 * IN - d;
        Coil {
            wire: Wire::find("hard-drawn", &[]).unwrap(),
            wire_d_m: d,
            mean_d_m: mean,
            active_coils: 12.57,
            initial_tension_n: 1.19 * LBF,
            free_length_m: 2.0 * (mean - d) + (12.17 + 1.0) * d,
            hooks: Hooks { r1_m: 0.106 * IN, r2_m: 0.089 * IN },
        }
    }

    fn near(got: f64, want: f64, rel: f64, what: &str) {
        assert!((got - want).abs() <= rel * want.abs(), "{what}: {got} vs the book's {want}");
    }

    #[test]
    fn shigley_example_10_7() {
        let c = example_10_7();
        c.validate().unwrap();
        near(c.index(), 6.086, 1e-3, "C");
        near(c.bergstrasser(), 1.234, 1e-3, "K_B");
        near(c.rate_n_per_m() / (LBF / IN), 17.91, 2e-3, "k");
        near(c.tensile_strength_pa() / KPSI, 264.7, 2e-3, "S_ut");
        near(c.initial_stress_uncorrected_pa() / KPSI, 15.1, 4e-3, "uncorrected tau_i");
        let [f_lo, f_hi] = c.preferred_initial_tension_n();
        assert!(f_lo < c.initial_tension_n && c.initial_tension_n < f_hi, "F_i within the preferred range");
        let [lo, hi] = c.preferred_initial_stress_pa();
        near(lo / KPSI, 14.2, 5e-3, "preferred tau_i, low");
        near(hi / KPSI, 21.2, 5e-3, "preferred tau_i, high");
        let f = 5.25 * LBF;
        near(c.shear_stress_pa(f) / KPSI, 82.0, 2e-3, "body tau");
        near(c.hook_bending_pa(f) / KPSI, 156.9, 2e-3, "hook bending");
        near(c.hook_torsion_pa(f) / KPSI, 78.6, 2e-3, "hook torsion");
        // The hook's bending limits the load, with the book's safety factor 1.27.
        let (fmax, limit) = c.max_load_n();
        assert_eq!(limit, Limit::HookBending);
        near(fmax / f, 1.27, 5e-3, "safety factor of the hook in bending");
    }

    /// The law behind a wire: F = k |AB| over the zero-free-length range, from F_i/k.
    #[test]
    fn the_wire_makes_a_zero_free_length_spring() {
        let c = example_10_7();
        let (k, l0) = (c.rate_n_per_m(), c.zero_force_length_m());
        let [lo, hi] = c.zfl_range_m();
        assert!((lo - c.initial_tension_n / k).abs() < 1e-15 && hi > lo);
        for i in 0..=10 {
            let ab = lo + (hi - lo) * i as f64 / 10.0;
            let f = c.force_n(ab + l0).unwrap();
            assert!((f - k * ab).abs() <= 1e-9 * f, "{f} vs {}", k * ab);
        }
        // Shorter than the free length the coils are closed.
        assert_eq!(c.force_n(c.free_length_m - 1e-6), None);
        assert!((c.max_length_m() - (l0 + hi)).abs() < 1e-12);
    }

    #[test]
    fn nonsense_coils_are_refused_with_a_reason() {
        let mut c = example_10_7();
        c.mean_d_m = c.wire_d_m * 0.5;
        assert!(c.validate().unwrap_err().to_string().contains("not larger than the wire"));
        let mut c = example_10_7();
        c.active_coils = f64::NAN;
        assert!(c.validate().unwrap_err().to_string().contains("active coils"));
        let mut c = example_10_7();
        c.initial_tension_n = -1.0;
        assert!(c.validate().unwrap_err().to_string().contains("initial tension"));
        assert!(Wire::find("unobtainium", &[]).unwrap_err().to_string().contains("music-wire"));
    }

    /// Every candidate, rebuilt from its figures and checked by the formulas: the asked rate,
    /// every stress allowable at the longest |AB|, zero-free-length from the shortest (F_i ≤ k
    /// |AB|_min) with F_i in the preferred range, enough coils, the index in range; and the law
    /// behind a wire is k |AB| over the whole asked range.
    #[test]
    fn sized_springs_meet_what_was_asked() {
        for wire in wires() {
            let req = SizeRequest {
                k_n_per_m: 320.0,
                ab_range_m: [0.06, 0.30],
                wire: wire.clone(),
                index_range: [4.0, 12.0],
                max_utilisation: 1.0,
                rank: Rank::Mass,
            };
            let found = size(&req).unwrap();
            assert!(!found.is_empty(), "{}: no candidate", wire.name);
            for w in found.windows(2) {
                assert!(w[0].mass_kg <= w[1].mass_kg);
            }
            for c in &found {
                let coil = &c.coil;
                coil.validate().unwrap();
                assert!((coil.rate_n_per_m() - 320.0).abs() < 1e-9 * 320.0);
                assert!((4.0 - 1e-12..=12.0 + 1e-12).contains(&coil.index()) && coil.active_coils >= MIN_ACTIVE_COILS);
                let f_hi = 320.0 * 0.30;
                let sut = coil.tensile_strength_pa();
                assert!(coil.shear_stress_pa(f_hi) <= wire.body * sut * (1.0 + 1e-12));
                assert!(coil.hook_bending_pa(f_hi) <= wire.hook_bending * sut * (1.0 + 1e-12));
                assert!(coil.hook_torsion_pa(f_hi) <= wire.hook_torsion * sut * (1.0 + 1e-12));
                let [p_lo, p_hi] = coil.preferred_initial_tension_n();
                assert!(c.initial_tension_n >= p_lo - 1e-12 && c.initial_tension_n <= p_hi + 1e-12);
                assert!(c.initial_tension_n <= 320.0 * 0.06 + 1e-12);
                let [z_lo, z_hi] = coil.zfl_range_m();
                assert!(z_lo <= 0.06 + 1e-12 && z_hi >= 0.30 - 1e-12, "{}: {z_lo}..{z_hi}", wire.name);
                // From just above the shortest |AB| (at it, F_i may equal k |AB|: the coils just open).
                for ab in [0.06 * (1.0 + 1e-9), 0.18, 0.30] {
                    let f = coil.force_n(ab + c.zero_force_length_m).unwrap();
                    assert!((f - 320.0 * ab).abs() <= 1e-9 * f);
                }
                assert!(c.utilisation <= 1.0 && (c.max_stress_pa / c.allowable_pa - c.utilisation).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn impossible_requests_say_why() {
        let wire = Wire::find("music-wire", &[]).unwrap();
        let req = |k: f64, ab: [f64; 2], c: [f64; 2]| SizeRequest {
            k_n_per_m: k,
            ab_range_m: ab,
            wire: wire.clone(),
            index_range: c,
            max_utilisation: 1.0,
            rank: Rank::Mass,
        };
        assert!(size(&req(-1.0, [0.1, 0.2], [4.0, 12.0])).unwrap_err().to_string().contains("rate"));
        assert!(size(&req(100.0, [0.3, 0.2], [4.0, 12.0])).unwrap_err().to_string().contains("|AB| range"));
        assert!(size(&req(100.0, [0.1, 0.2], [12.0, 4.0])).unwrap_err().to_string().contains("index range"));
        // A zero-free-length range from |AB| = 0 would need no initial tension.
        assert!(size(&req(100.0, [0.0, 0.2], [4.0, 12.0])).unwrap_err().to_string().contains("above 0"));
        // A margin is kept, and the length ranking orders by free length.
        let mut r = req(320.0, [0.06, 0.3], [4.0, 12.0]);
        r.max_utilisation = 0.8;
        let with_margin = size(&r).unwrap();
        assert!(!with_margin.is_empty() && with_margin.iter().all(|c| c.utilisation <= 0.8));
        r.rank = Rank::Length;
        let by_length = size(&r).unwrap();
        assert!(by_length.windows(2).all(|w| w[0].free_length_m <= w[1].free_length_m));
    }
}
