//! A virtual spring of a design realised as a steel spring behind a wire and pulley: the spring
//! chosen (sized, or from a catalogue, several in parallel where one is too weak), its layout
//! (pulley, wire length, anchor), its zero-free-length range against the workspace's |AB|
//! range, the pulley's torque error, and the balance of the design so realised by the energy
//! check with the coil law.
//!
//! The energy of a steel spring opened by x = L − L_f ≥ 0 is F_i x + ½ k x²; behind its wire,
//! with e = s − δ its extension from the zero-force intercept (x = e − F_i/k), that is
//! ½ k e² − ½ F_i²/k while the coils are open and 0 once they close (e < F_i/k): a constant
//! away from the ideal ½ k |AB|² wherever it is zero-free-length and r = 0.

use serde::{Deserialize, Serialize};

use super::catalogue::{Catalogue, StockRequest, search};
use super::pulley::{Pulley, PulleyReport, WireSpring, pulley_error};
use super::{Rank, SizeRequest, Wire, size};
use crate::error::{CoreError, Result};
use crate::linkage::energy::PoseGeometry;
use crate::linkage::model::Design;
use crate::linkage::param::Param;

/// A steel spring as bought or sized: what the analysis needs of it, and what identifies it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilSpec {
    /// The catalogue's part number (none for a sized spring).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub part: Option<String>,
    /// The wire material's name (`music-wire`).
    pub material: String,
    pub rate_n_per_m: f64,
    pub initial_tension_n: f64,
    pub free_length_m: f64,
    pub max_load_n: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wire_d_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean_d_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub active_coils: Option<f64>,
}

impl CoilSpec {
    /// Checks the numbers are a spring's.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: &str, v: f64| {
            CoreError::Coil(format!("the steel spring's {what} must be a positive number, got {v}"))
        };
        for (what, v) in
            [("rate", self.rate_n_per_m), ("free length", self.free_length_m), ("largest load", self.max_load_n)]
        {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(what, v));
            }
        }
        if !(self.initial_tension_n.is_finite() && self.initial_tension_n >= 0.0) {
            return Err(CoreError::Coil(format!(
                "the initial tension must be 0 or more, got {} N",
                self.initial_tension_n
            )));
        }
        if self.max_load_n <= self.initial_tension_n {
            return Err(CoreError::Coil(format!(
                "the largest load {} N is not above the initial tension {} N",
                self.max_load_n, self.initial_tension_n
            )));
        }
        for (what, v) in
            [("wire diameter", self.wire_d_m), ("mean diameter", self.mean_d_m), ("active coils", self.active_coils)]
        {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return Err(bad(what, v));
            }
        }
        Ok(())
    }

    /// [F_i/k, F_max/k].
    pub fn zfl_range_m(&self) -> [f64; 2] {
        [self.initial_tension_n / self.rate_n_per_m, self.max_load_n / self.rate_n_per_m]
    }

    /// L₀* = L_f − F_i/k.
    pub fn zero_force_length_m(&self) -> f64 {
        self.free_length_m - self.initial_tension_n / self.rate_n_per_m
    }
}

/// A spring of the design made of `parallel` steel springs behind one wire over a pulley at its
/// attachment A. Stored in a project's `spring_coils`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringCoil {
    /// The design's spring (1-based).
    pub spring: usize,
    pub coil: CoilSpec,
    #[serde(default = "one")]
    pub parallel: u32,
    pub pulley: Pulley,
    /// δ: the wire makes the spring's length L₀* + s − δ (s the wire's path from the pulley to B).
    #[serde(default)]
    pub offset_m: f64,
}

fn one() -> u32 {
    1
}

impl SpringCoil {
    /// The group's rate n k.
    pub fn rate_n_per_m(&self) -> f64 {
        self.parallel as f64 * self.coil.rate_n_per_m
    }

    /// How it pulls as specified (the kernel's, the rig's and the identification's law).
    pub fn wire_law(&self) -> super::pulley::WireLaw {
        super::pulley::WireLaw {
            spring: self.spring,
            rate_n_per_m: self.rate_n_per_m(),
            open_at_m: self.coil.zfl_range_m()[0],
            tension_at_open_n: self.parallel as f64 * self.coil.initial_tension_n,
            offset_m: self.offset_m,
            pulley: self.pulley,
        }
    }

    /// As the pulley analysis takes it.
    pub fn wire_spring(&self) -> WireSpring {
        WireSpring {
            rate_n_per_m: self.rate_n_per_m(),
            zfl_range_m: self.coil.zfl_range_m(),
            pulley: self.pulley,
            offset_m: Some(self.offset_m),
        }
    }

    /// Checks the spring, the count and the pulley.
    pub fn validate(&self, springs: usize) -> Result<()> {
        if self.spring == 0 || self.spring > springs {
            return Err(CoreError::Coil(format!("spring {} does not exist (the design has {springs})", self.spring)));
        }
        if !(1..=super::catalogue::MAX_PARALLEL).contains(&self.parallel) {
            return Err(CoreError::Coil(format!(
                "spring {}: {} steel springs in parallel; 1 to {} are allowed",
                self.spring,
                self.parallel,
                super::catalogue::MAX_PARALLEL
            )));
        }
        if !self.offset_m.is_finite() {
            return Err(CoreError::Coil(format!("spring {}: the wire's offset must be a number", self.spring)));
        }
        self.coil.validate().and_then(|()| self.pulley.validate()).map_err(|e| match e {
            CoreError::Coil(m) => CoreError::Coil(format!("spring {}: {m}", self.spring)),
            e => e,
        })
    }
}

/// Where the spring comes from.
#[derive(Debug, Clone)]
pub enum Source {
    /// Sized over the standard wire diameters.
    Size { wire: Wire, index_range: [f64; 2], max_utilisation: f64, rank: Rank },
    /// The closest stock spring(s) of a catalogue.
    /// `wire` for the rows that name no material, `extra_wires` (a project's own) beside the
    /// bundled ones for the rows that do.
    Catalogue {
        catalogue: Catalogue,
        max_parallel: u32,
        max_utilisation: f64,
        rank: Rank,
        wire: Wire,
        extra_wires: Vec<Wire>,
    },
}

/// What [`fit`] reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fit {
    pub spring: usize,
    /// The virtual spring's rate in the design.
    pub k_n_per_m: f64,
    /// |AB| over the workspace.
    pub ab_range_m: [f64; 2],
    pub realised: SpringCoil,
    /// The group's rate and its relative difference from k.
    pub rate_n_per_m: f64,
    pub rate_error: f64,
    pub zfl_range_m: [f64; 2],
    /// Whether the zero-free-length range holds the wire's extension s − δ at every pose.
    pub in_range: bool,
    pub utilisation: f64,
    pub mass_kg: Option<f64>,
    pub layout: Layout,
    pub pulley: PulleyReport,
    /// How many candidates the source offered.
    pub candidates: usize,
}

/// Where the parts go, in the frame of A's link.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Layout {
    /// A's link.
    pub link: usize,
    /// The pulley's centre (A) and where the wire meets it from the spring.
    pub pulley_centre_m: [f64; 2],
    pub wire_entry_m: [f64; 2],
    /// The spring's fixed end, on its axis from the pulley.
    pub anchor_m: [f64; 2],
    /// The wire from the spring's moving end over the pulley to B.
    pub wire_length_m: f64,
    /// The spring's length inside its hooks over the workspace.
    pub spring_length_range_m: [f64; 2],
}

/// The wire left between the spring's end and the pulley at the spring's longest.
pub const WIRE_CLEARANCE_M: f64 = 0.01;

/// A spring of the design made ready for a steel spring: its rate, its |AB| over the workspace,
/// its pulley and the wire's offset, and the extensions s − δ that wire gives (what the steel
/// spring must be zero-free-length over).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Prepared {
    pub spring: usize,
    pub k_n_per_m: f64,
    pub ab_range_m: [f64; 2],
    pub pulley: Pulley,
    pub offset_m: f64,
    pub extension_range_m: [f64; 2],
}

/// One steel spring (or several alike in parallel) that could realise a prepared spring.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    pub coil: CoilSpec,
    pub parallel: u32,
    /// The group's rate and its relative difference from k.
    pub rate_n_per_m: f64,
    pub rate_error: f64,
    pub utilisation: f64,
    pub mass_kg: Option<f64>,
}

/// Spring `spring` (1-based) of `design` over `poses` behind `pulley` (its axis chosen by
/// [`super::pulley::default_pulley`] when `None` is given with the radius): the wire and its
/// offset (the tension k |AB| on average), which do not depend on the spring.
pub fn prepare(
    design: &Design,
    poses: &[Vec<f64>],
    spring: usize,
    pulley: Option<Pulley>,
    radius_m: f64,
) -> Result<Prepared> {
    super::pulley::spring_links(design, spring)?;
    let k = design.get(Param::K(spring));
    if !(k.is_finite() && k > 0.0) {
        return Err(CoreError::Coil(format!("spring {spring}'s rate k{spring} = {k} N/m: a steel spring needs k > 0")));
    }
    let mut geo = PoseGeometry::default();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for p in poses {
        design.geometry_into(p, &mut geo);
        let (a, b) = geo.springs[spring - 1];
        let l = (b[0] - a[0]).hypot(b[1] - a[1]);
        lo = lo.min(l);
        hi = hi.max(l);
    }
    if !(lo > 0.0 && lo.is_finite()) {
        return Err(CoreError::Coil(format!(
            "spring {spring}'s |AB| reaches {lo} m over the workspace: a wire cannot be zero-free-length there"
        )));
    }
    let pulley = match pulley {
        Some(p) => p,
        None => super::pulley::default_pulley(design, spring, poses, radius_m)?,
    };
    pulley.validate()?;
    let probe = WireSpring { rate_n_per_m: k, zfl_range_m: [0.0, f64::INFINITY], pulley, offset_m: None };
    let wire = pulley_error(design, spring, &probe, poses)?;
    let ext = [wire.path_range_m[0] - wire.offset_m, wire.path_range_m[1] - wire.offset_m];
    if ext[0].is_nan() || ext[0] <= 0.0 {
        return Err(CoreError::Coil(format!(
            "spring {spring}: behind a pulley of radius {:.1} mm the wire's extension reaches {:.1} mm: no spring \
             is zero-free-length there (a smaller pulley)",
            pulley.radius_m * 1e3,
            ext[0] * 1e3
        )));
    }
    Ok(Prepared { spring, k_n_per_m: k, ab_range_m: [lo, hi], pulley, offset_m: wire.offset_m, extension_range_m: ext })
}

/// The steel springs from `source` that are zero-free-length over the prepared spring's
/// extensions within the utilisation, best first (an empty list: none).
pub fn candidates(prep: &Prepared, source: &Source) -> Result<Vec<Candidate>> {
    let k = prep.k_n_per_m;
    let ab = prep.extension_range_m;
    let with_rate = |coil: CoilSpec, parallel: u32, utilisation: f64, mass_kg: Option<f64>| {
        let rate = parallel as f64 * coil.rate_n_per_m;
        Candidate { coil, parallel, rate_n_per_m: rate, rate_error: (rate - k) / k, utilisation, mass_kg }
    };
    Ok(match source {
        Source::Size { wire, index_range, max_utilisation, rank } => {
            let req = SizeRequest {
                k_n_per_m: k,
                ab_range_m: ab,
                wire: wire.clone(),
                index_range: *index_range,
                max_utilisation: *max_utilisation,
                rank: *rank,
            };
            size(&req)?
                .into_iter()
                .map(|c| {
                    let spec = CoilSpec {
                        part: None,
                        material: wire.name.clone(),
                        rate_n_per_m: c.k_n_per_m,
                        initial_tension_n: c.initial_tension_n,
                        free_length_m: c.free_length_m,
                        max_load_n: c.coil.max_load_n().0,
                        wire_d_m: Some(c.wire_d_m),
                        mean_d_m: Some(c.mean_d_m),
                        active_coils: Some(c.active_coils),
                    };
                    with_rate(spec, 1, c.utilisation, Some(c.mass_kg))
                })
                .collect()
        }
        Source::Catalogue { catalogue, max_parallel, max_utilisation, rank, wire, extra_wires } => {
            let req = StockRequest {
                k_n_per_m: k,
                ab_range_m: ab,
                max_parallel: *max_parallel,
                max_utilisation: *max_utilisation,
                rank: *rank,
                wire: wire.clone(),
                extra_wires: extra_wires.clone(),
            };
            search(catalogue, &req)?
                .into_iter()
                .map(|c| {
                    let spec = CoilSpec {
                        part: Some(c.part.clone()),
                        material: c.material.clone(),
                        rate_n_per_m: c.rate_each_n_per_m,
                        initial_tension_n: c.initial_tension_n,
                        free_length_m: c.free_length_m,
                        max_load_n: c.max_load_n,
                        wire_d_m: c.wire_d_m,
                        mean_d_m: c.mean_d_m,
                        active_coils: c.active_coils,
                    };
                    with_rate(spec, c.parallel, c.utilisation, c.mass_kg)
                })
                .collect()
        }
    })
}

/// Why `source` offered no candidate for `prep`.
pub fn no_candidate(prep: &Prepared, source: &Source) -> CoreError {
    let [lo, hi] = prep.extension_range_m;
    CoreError::Coil(match source {
        Source::Size { max_utilisation, .. } => format!(
            "no standard wire makes a spring of {:.1} N/m zero-free-length over |AB| {:.1} to {:.1} mm within a \
             utilisation of {max_utilisation}",
            prep.k_n_per_m,
            lo * 1e3,
            hi * 1e3
        ),
        Source::Catalogue { catalogue, max_parallel, max_utilisation, .. } => format!(
            "no spring of the catalogue ({} springs), up to {max_parallel} in parallel, is zero-free-length over \
             |AB| {:.1} to {:.1} mm within a utilisation of {max_utilisation}",
            catalogue.springs.len(),
            lo * 1e3,
            hi * 1e3
        ),
    })
}

/// The prepared spring realised by `candidate` over `poses`: its pulley report with the
/// candidate's own rate, its layout and whether it stays zero-free-length (`candidates`: how
/// many the source offered).
pub fn realise(
    design: &Design,
    poses: &[Vec<f64>],
    prep: &Prepared,
    candidate: &Candidate,
    candidates: usize,
) -> Result<Fit> {
    let realised = SpringCoil {
        spring: prep.spring,
        coil: candidate.coil.clone(),
        parallel: candidate.parallel,
        pulley: prep.pulley,
        offset_m: prep.offset_m,
    };
    let (report, layout, in_range) = placed(design, &realised, poses)?;
    Ok(Fit {
        spring: prep.spring,
        k_n_per_m: prep.k_n_per_m,
        ab_range_m: prep.ab_range_m,
        rate_n_per_m: candidate.rate_n_per_m,
        rate_error: candidate.rate_error,
        zfl_range_m: realised.coil.zfl_range_m(),
        in_range,
        utilisation: candidate.utilisation,
        mass_kg: candidate.mass_kg,
        layout,
        pulley: report,
        candidates,
        realised,
    })
}

/// Realises spring `spring` (1-based) of `design` over `poses` from `source` behind a pulley of
/// `pulley` (its axis chosen by [`super::pulley::default_pulley`] when `None` is given with the
/// radius): the wire and its offset ([`prepare`]), then the best candidate whose
/// zero-free-length range holds the extensions that wire gives over the workspace
/// ([`candidates`]), and the layout ([`realise`]).
pub fn fit(
    design: &Design,
    poses: &[Vec<f64>],
    spring: usize,
    source: &Source,
    pulley: Option<Pulley>,
    radius_m: f64,
) -> Result<Fit> {
    let prep = prepare(design, poses, spring, pulley, radius_m)?;
    let all = candidates(&prep, source)?;
    let best = all.first().ok_or_else(|| no_candidate(&prep, source))?;
    realise(design, poses, &prep, best, all.len())
}

/// Where the parts of `coil` go on `design`, from its pulley report over the workspace (with the
/// coil's own offset), and whether its extension stays in its zero-free-length range there.
pub fn layout(design: &Design, coil: &SpringCoil, report: &PulleyReport) -> Result<(Layout, bool)> {
    let (from, _) = super::pulley::spring_links(design, coil.spring)?;
    let ext = [report.path_range_m[0] - coil.offset_m, report.path_range_m[1] - coil.offset_m];
    let zfl = coil.coil.zfl_range_m();
    let l0 = coil.coil.zero_force_length_m();
    let spring_length_range_m = [l0 + ext[0], l0 + ext[1]];
    let (e, entry) = (coil.pulley.axis(), coil.pulley.entry_m());
    let reach = spring_length_range_m[1] + WIRE_CLEARANCE_M;
    let a = [design.get(Param::Ax(coil.spring)), design.get(Param::Ay(coil.spring))];
    let layout = Layout {
        link: from,
        pulley_centre_m: a,
        wire_entry_m: [a[0] + entry[0], a[1] + entry[1]],
        anchor_m: [a[0] + entry[0] + reach * e[0], a[1] + entry[1] + reach * e[1]],
        // From the spring's end to the pulley, then to B: the same at every pose (D_P − L₀* + δ).
        wire_length_m: report.path_range_m[1] + WIRE_CLEARANCE_M,
        spring_length_range_m,
    };
    let in_range = report.slack_poses == 0 && report.overloaded_poses == 0 && zfl[0] <= ext[0] && ext[1] <= zfl[1];
    Ok((layout, in_range))
}

/// A project's steel spring over its workspace: its pulley report (with its own offset), its
/// layout and whether it stays zero-free-length.
pub fn placed(design: &Design, coil: &SpringCoil, poses: &[Vec<f64>]) -> Result<(PulleyReport, Layout, bool)> {
    let report = pulley_error(design, coil.spring, &coil.wire_spring(), poses)?;
    let (layout, in_range) = layout(design, coil, &report)?;
    Ok((report, layout, in_range))
}

/// A steel spring behind its wire and pulley at one pose (m, world): what the editor and the
/// drawing show.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteelShape {
    pub spring: usize,
    /// `2 × SP-12` (the count and the part, or "steel spring" for a sized one).
    pub label: String,
    pub pulley_centre_m: [f64; 2],
    pub pulley_radius_m: f64,
    /// The spring's fixed end and its moving end (where the wire starts).
    pub anchor_m: [f64; 2],
    pub spring_end_m: [f64; 2],
    /// The wire: the spring's end, where it meets the pulley, its wrap (every 10° at most),
    /// where it leaves, and B.
    pub wire_m: Vec<[f64; 2]>,
    /// s − δ at this pose, and whether it lies in the zero-free-length range.
    pub extension_m: f64,
    pub in_range: bool,
}

/// `coil` of `design` (laid out as `layout`, from [`placed`]) at the computed geometry `geo`.
pub fn shape(design: &Design, coil: &SpringCoil, layout: &Layout, geo: &PoseGeometry) -> Result<SteelShape> {
    let frame = geo.frames[layout.link - 1];
    let turn = |v: [f64; 2]| super::pulley::to_world(frame.axis, v);
    let at = super::pulley::wire_at(design, coil.spring, &coil.wire_spring(), geo)?;
    let (a, b) = geo.springs[coil.spring - 1];
    let e = turn(coil.pulley.axis());
    let length = coil.coil.zero_force_length_m() + at.extension_m;
    let anchor = frame.to_world(layout.anchor_m);
    let end = [anchor[0] - e[0] * length, anchor[1] - e[1] * length];
    let entry = coil.pulley.entry_m();
    let beta_in = entry[1].atan2(entry[0]);
    let sign = coil.pulley.wrap.sign();
    let steps = ((at.path.wrap_rad / 10f64.to_radians()).ceil() as usize).clamp(1, 72);
    let r = coil.pulley.radius_m;
    let mut wire = vec![end];
    for i in 0..=steps {
        let beta = beta_in + sign * at.path.wrap_rad * i as f64 / steps as f64;
        let p = turn([r * beta.cos(), r * beta.sin()]);
        wire.push([a[0] + p[0], a[1] + p[1]]);
    }
    wire.push(b);
    let [lo, hi] = coil.coil.zfl_range_m();
    Ok(SteelShape {
        spring: coil.spring,
        label: format!("{} × {}", coil.parallel, coil.coil.part.as_deref().unwrap_or("steel spring")),
        pulley_centre_m: frame.to_world(layout.pulley_centre_m),
        pulley_radius_m: r,
        anchor_m: anchor,
        spring_end_m: end,
        wire_m: wire,
        extension_m: at.extension_m,
        in_range: (lo..=hi).contains(&at.extension_m),
    })
}

/// A steel spring's law against the wire's extension e = s − δ, for plots (m, N): the ideal
/// spring's line, the steel springs' tension (nothing while the coils are closed, then n k e up
/// to their largest load), their zero-free-length range and the extensions the workspace asks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LawPlot {
    pub spring: usize,
    /// F = k e for the design's k.
    pub ideal: Vec<[f64; 2]>,
    /// The group's tension over e.
    pub law: Vec<[f64; 2]>,
    pub zfl_range_m: [f64; 2],
    pub workspace_extension_m: [f64; 2],
    /// The group's largest load n F_max and its utilisation at the longest extension.
    pub max_load_n: f64,
    pub utilisation: f64,
}

/// The plot of `coil` of `design` over the workspace that `report` ([`placed`]) covers.
pub fn law_plot(design: &Design, coil: &SpringCoil, report: &PulleyReport) -> LawPlot {
    let n = coil.parallel as f64;
    let k = design.get(Param::K(coil.spring));
    let rate = coil.rate_n_per_m();
    let zfl = coil.coil.zfl_range_m();
    let ext = [report.path_range_m[0] - coil.offset_m, report.path_range_m[1] - coil.offset_m];
    let top = (1.1 * zfl[1].max(ext[1])).max(1e-3);
    LawPlot {
        spring: coil.spring,
        ideal: vec![[0.0, 0.0], [top, k * top]],
        law: vec![[0.0, 0.0], [zfl[0], 0.0], [zfl[0], rate * zfl[0]], [zfl[1], rate * zfl[1]]],
        zfl_range_m: zfl,
        workspace_extension_m: ext,
        max_load_n: n * coil.coil.max_load_n,
        utilisation: coil.coil.rate_n_per_m * ext[1] / coil.coil.max_load_n,
    }
}

/// The steel springs whose group rate is no longer the design's k (an edit or an optimisation
/// since they were fitted): (spring, the group's rate, k), to 1e-9 relative.
pub fn rate_mismatches(design: &Design, coils: &[SpringCoil]) -> Vec<(usize, f64, f64)> {
    coils
        .iter()
        .filter_map(|c| {
            let k = design.get(Param::K(c.spring));
            let rate = c.rate_n_per_m();
            ((rate - k).abs() > 1e-9 * k.abs().max(rate.abs())).then_some((c.spring, rate, k))
        })
        .collect()
}

/// The balance of `design` with some springs realised as steel springs behind wires
/// (`coils`), the rest ideal: the energy check with the coil law over `poses`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RealisedCheck {
    /// max − min of the total potential energy (J), and the energy terms' size.
    pub energy_spread_j: f64,
    pub energy_scale_j: f64,
    /// Largest residual torque per joint (N·m).
    pub joint_torque_nm: Vec<f64>,
    /// Per realised spring: whether its wire's extension stays in its zero-free-length range
    /// at every pose, and the poses where it does not.
    pub out_of_range_poses: Vec<(usize, usize)>,
    pub balanced: bool,
}

/// The energy check of `design` with `coils` realised (the others ideal) over `poses`.
pub fn realised_check(design: &Design, coils: &[SpringCoil], poses: &[Vec<f64>]) -> Result<RealisedCheck> {
    let n_springs = design.linkage().springs().len();
    for c in coils {
        c.validate(n_springs)?;
    }
    let joints = design.linkage().links() - 1;
    let g = design.get(Param::G);
    let mut geo = PoseGeometry::default();
    let mut scratch = (Vec::new(), Vec::new());
    let mut tau = Vec::new();
    let (mut lo, mut hi, mut scale) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    let mut worst = vec![0.0f64; joints];
    let mut out: Vec<(usize, usize)> = coils.iter().map(|c| (c.spring, 0)).collect();
    for pose in poses {
        design.geometry_into(pose, &mut geo);
        let mut u = 0.0;
        let mut size = 0.0;
        for (i, c) in geo.centres.iter().enumerate() {
            let e = design.get(Param::M(i + 2)) * g * c[1];
            u += e;
            size += e.abs();
        }
        for (j, (a, b)) in geo.springs.iter().enumerate() {
            if coils.iter().any(|c| c.spring == j + 1) {
                continue;
            }
            let e = 0.5 * design.get(Param::K(j + 1)) * ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2));
            u += e;
            size += e.abs();
        }
        // The ideal springs and gravity; then each wire's own torques.
        design.joint_torques_at_with(
            &geo,
            |j, l| if coils.iter().any(|c| c.spring == j) { 0.0 } else { design.get(Param::K(j)) * l },
            &mut scratch,
            &mut tau,
        );
        for (c, o) in coils.iter().zip(out.iter_mut()) {
            let w = super::pulley::wire_at(design, c.spring, &c.wire_spring(), &geo)?;
            let k = c.rate_n_per_m();
            let fi = c.parallel as f64 * c.coil.initial_tension_n;
            let [zlo, zhi] = c.coil.zfl_range_m();
            if w.extension_m < zlo || w.extension_m > zhi {
                o.1 += 1;
            }
            let e = if w.extension_m >= zlo { 0.5 * k * w.extension_m.powi(2) - 0.5 * fi * fi / k } else { 0.0 };
            u += e;
            size += e.abs();
            for (t, wt) in tau.iter_mut().zip(&w.torques_nm) {
                *t += wt;
            }
        }
        lo = lo.min(u);
        hi = hi.max(u);
        scale = scale.max(size);
        for (w, t) in worst.iter_mut().zip(&tau) {
            *w = w.max(t.abs());
        }
    }
    let spread = hi - lo;
    Ok(RealisedCheck {
        energy_spread_j: spread,
        energy_scale_j: scale,
        balanced: spread.is_finite()
            && spread <= crate::linkage::energy::ENERGY_REL_TOL * scale + crate::linkage::energy::ENERGY_ABS_TOL_J,
        joint_torque_nm: worst,
        out_of_range_poses: out,
    })
}
