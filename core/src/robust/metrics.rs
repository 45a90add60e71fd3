//! What a design does over its workspace: the bands' stretch against their zero-free-length
//! range, the subdivided springs' clearance to the limb, the spring forces, the band count and
//! the residual joint torques with the bands' real law. The plain data every robustness tool
//! (and the workbench) reads.

use serde::Serialize;

use crate::bands::material::Material;
use crate::error::{CoreError, Result};
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::linkage::pose::Workspace;
use crate::robust::Scenario;
use crate::robust::kernel::{BandLaw, Bulk, PoseTable, SpringLengths, TrigLaw};
use crate::subdivision::spec::leaf_sweep;

/// One banded physical spring's stretch over the workspace.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stretch {
    /// `spring 1`, or `spring 2, physical 3` for a subdivided spring's part.
    pub name: String,
    pub bands: u32,
    /// Band stretch λ = band length / unloaded length, smallest and largest over the workspace.
    pub stretch: [f64; 2],
    /// The material's zero-free-length range, as stretch.
    pub zfls_stretch: [f64; 2],
}

impl Stretch {
    /// The smaller distance of the stretch from the range's bounds, relative to the range
    /// (negative: outside).
    pub fn margin(&self) -> f64 {
        let w = self.zfls_stretch[1] - self.zfls_stretch[0];
        ((self.stretch[0] - self.zfls_stretch[0]).min(self.zfls_stretch[1] - self.stretch[1])) / w
    }
}

/// A steel spring over the workspace: its wire's extension against its zero-free-length range,
/// and its utilisation at the longest extension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteelFigure {
    pub spring: usize,
    /// A subdivision's physical spring (1-based) made of a steel spring, sized for the design
    /// (its extension is then |PQ|); `None` for a spring realised as a steel spring whole.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub leaf: Option<usize>,
    /// s − δ, smallest and largest over the workspace.
    pub extension_m: [f64; 2],
    pub zfl_range_m: [f64; 2],
    /// The smaller distance of the extension from the range's bounds, relative to the range
    /// (negative: outside).
    pub margin: f64,
    /// The load at the longest extension over the largest load.
    pub utilisation: f64,
    /// The design's k for it, and its wire's material: what a spring sized for this design
    /// would be made of ([`SteelFigure::resized_mass_kg`]).
    pub k_n_per_m: f64,
    pub material: String,
    /// That material (a project's own wire, or a bundled one); `None` where it names neither.
    #[serde(skip)]
    pub wire: Option<crate::coil::Wire>,
}

impl SteelFigure {
    /// The lightest spring of its wire sized for the design's k over these extensions (index 4
    /// to 12, within the allowable stresses); `None` where none is.
    pub fn resized_mass_kg(&self) -> Option<f64> {
        let wire = self.wire.clone()?;
        let req = crate::coil::SizeRequest::lightest(self.k_n_per_m, self.extension_m, wire);
        crate::coil::size(&req).ok()?.first().map(|c| c.mass_kg)
    }
}

/// A design's workspace figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    pub stretch: Vec<Stretch>,
    /// The smallest [`Stretch::margin`] (`None` without banded springs).
    pub stretch_margin: Option<f64>,
    /// The smallest and largest band stretch over all banded springs.
    pub stretch_range: Option<[f64; 2]>,
    /// The smallest clearance of a subdivided spring's physical springs to a limb (m; `None`
    /// without subdivisions and limbs).
    pub clearance_m: Option<f64>,
    /// The largest spring tension over the workspace (N; the bands' law where banded).
    pub peak_force_n: f64,
    /// Bands in all (banded springs and the subdivided springs' physical springs).
    pub bands: u32,
    /// The largest residual joint torque over the workspace with the bands' and steel springs'
    /// real laws (N·m).
    pub max_joint_torque_nm: f64,
    /// The steel springs.
    pub steel: Vec<SteelFigure>,
    /// The smallest [`SteelFigure::margin`] and the largest utilisation (`None` without steel
    /// springs).
    pub steel_margin: Option<f64>,
    /// A subdivision's steel physical springs no standard wire can make for the design.
    pub steel_unmade: usize,
    pub steel_utilisation: Option<f64>,
    pub poses: usize,
}

fn material<'a>(materials: &'a [Material], name: &str) -> Result<&'a Material> {
    let m = materials
        .iter()
        .find(|m| m.name == name)
        .ok_or_else(|| CoreError::Fit(format!("no material named `{name}`")))?;
    if m.result.as_ref().and_then(|c| c.zfls.as_ref()).is_none() {
        return Err(CoreError::Fit(format!("material `{name}` is not fitted (no zero-free-length range)")));
    }
    Ok(m)
}

fn zfls_stretch(m: &Material) -> [f64; 2] {
    let l0 = m.geometry.length0_m;
    let r = m.result.as_ref().and_then(|c| c.zfls.as_ref()).map_or([f64::NAN; 2], |z| z.range);
    [r[0] / l0, r[1] / l0]
}

/// The figures of `design` over `workspace` (its grid), with `sc`'s bands, subdivisions and limbs.
pub fn evaluate(sc: &Scenario, design: &Design, workspace: &Workspace) -> Result<Metrics> {
    let joints = design.linkage().links() - 1;
    workspace.validate(joints)?;
    let poses = workspace.poses(joints);
    let springs = design.linkage().springs().len();
    // The band law per spring, where the spring is made of bands.
    let mut law: Vec<Option<(&Material, u32, f64)>> = vec![None; springs];
    for sb in &sc.spring_bands {
        let m = material(&sc.materials, &sb.material)?;
        let slot = law.get_mut(sb.spring.wrapping_sub(1)).ok_or_else(|| CoreError::NotInModel {
            name: format!("spring {}", sb.spring),
            why: format!("the model has {springs} springs"),
        })?;
        *slot = Some((m, sb.bands, sb.mount_offset_m));
    }
    // On the workspace kernel: the lengths and the torques from forms in the link angles, the
    // bands' law four poses at a time (the geometric evaluation, `linkage::energy`, is its check).
    let table = PoseTable::new(&poses, joints);
    let laws: Vec<Option<BandLaw>> = law.iter().map(|l| l.and_then(|(m, n, off)| BandLaw::of(m, n, off))).collect();
    let lengths = SpringLengths::new(design);
    let mut ranges = vec![[f64::INFINITY, f64::NEG_INFINITY]; springs];
    let mut peak = 0.0f64;
    let (mut l, mut t) = (Vec::new(), Vec::new());
    for (j, r) in ranges.iter_mut().enumerate() {
        lengths.lengths(&table, j + 1, &mut l);
        for &x in &l {
            r[0] = r[0].min(x);
            r[1] = r[1].max(x);
        }
        // A steel spring's tension is its wire's (below, along the pulley's path).
        if sc.spring_coils.iter().any(|c| c.spring == j + 1) {
            continue;
        }
        match &laws[j] {
            Some(b) => b.tensions(&l, &mut t),
            None => {
                let k = design.get(Param::K(j + 1));
                t.clear();
                t.extend(l.iter().map(|x| k * x));
            }
        }
        peak = t.iter().fold(peak, |p, x| p.max(x.abs()));
    }
    let mut steel = Vec::new();
    for c in &sc.spring_coils {
        let report = crate::coil::pulley::pulley_error(design, c.spring, &c.wire_spring(), &poses)?;
        let ext = [report.path_range_m[0] - c.offset_m, report.path_range_m[1] - c.offset_m];
        let z = c.coil.zfl_range_m();
        peak = peak.max(c.wire_law().tension(ext[1]));
        steel.push(SteelFigure {
            spring: c.spring,
            extension_m: ext,
            zfl_range_m: z,
            margin: (ext[0] - z[0]).min(z[1] - ext[1]) / (z[1] - z[0]),
            utilisation: c.coil.rate_n_per_m * ext[1] / c.coil.max_load_n,
            k_n_per_m: design.get(Param::K(c.spring)),
            material: c.coil.material.clone(),
            wire: crate::coil::Wire::find(&c.coil.material, &sc.wires).ok(),
            leaf: None,
        });
    }
    let wires: Vec<crate::coil::pulley::WireLaw> = sc.spring_coils.iter().map(|c| c.wire_law()).collect();
    let mut tau = Vec::new();
    TrigLaw::with_wires(design, &laws, &wires).torques_all(&table, &mut Bulk::default(), &mut tau);
    let torque = tau.iter().flatten().fold(0.0f64, |t, x| t.max(x.abs()));
    let mut stretch = Vec::new();
    let mut bands = 0u32;
    for sb in &sc.spring_bands {
        let Some((m, n, off)) = law[sb.spring - 1] else { continue };
        let r = ranges[sb.spring - 1];
        let l0 = m.geometry.length0_m;
        stretch.push(Stretch {
            name: format!("spring {}", sb.spring),
            bands: n,
            stretch: [(r[0] + off) / l0, (r[1] + off) / l0],
            zfls_stretch: zfls_stretch(m),
        });
        bands += n;
    }
    let mut clearance: Option<f64> = None;
    let mut steel_unmade = 0;
    for spec in &sc.subdivisions {
        let sweep = leaf_sweep(design, spec, &sc.limbs, workspace)?;
        let mat = spec.material.as_deref().map(|n| material(&sc.materials, n)).transpose()?;
        let wire = spec.steel.as_deref().map(|n| crate::coil::Wire::find(n, &sc.wires)).transpose()?;
        for (i, (k, r)) in sweep.k_n_per_m.iter().zip(&sweep.length_range_m).enumerate() {
            if let Some(w) = &wire {
                // As the subdivision's report sizes it: the lightest spring for k over |PQ|.
                match steel_leaf(spec.spring, i + 1, *k, *r, w) {
                    Some(f) => steel.push(f),
                    None => steel_unmade += 1,
                }
            }
            if !sc.limbs.is_empty() {
                let c = sweep.min_clearance_m[i];
                clearance = Some(clearance.map_or(c, |x| x.min(c)));
            }
            if let Some(m) = mat {
                // As the subdivision's report counts them: the bands nearest its stiffness.
                let z = m.result.as_ref().and_then(|c| c.zfls.as_ref()).map_or(f64::NAN, |z| z.zfls_k);
                let n = (k / z).round().clamp(1.0, u32::MAX as f64) as u32;
                let l0 = m.geometry.length0_m;
                let off = spec.mount_offset_m;
                stretch.push(Stretch {
                    name: format!("spring {}, physical {}", spec.spring, i + 1),
                    bands: n,
                    stretch: [(r[0] + off) / l0, (r[1] + off) / l0],
                    zfls_stretch: zfls_stretch(m),
                });
                bands += n;
            }
        }
    }
    let stretch_margin = stretch.iter().map(Stretch::margin).reduce(f64::min);
    let stretch_range = stretch.iter().map(|s| s.stretch).reduce(|a, b| [a[0].min(b[0]), a[1].max(b[1])]);
    Ok(Metrics {
        stretch,
        stretch_margin,
        stretch_range,
        clearance_m: clearance,
        peak_force_n: peak,
        bands,
        max_joint_torque_nm: torque,
        steel_margin: steel.iter().map(|s| s.margin).reduce(f64::min),
        steel_unmade,
        steel_utilisation: steel.iter().map(|s| s.utilisation).reduce(f64::max),
        steel,
        poses: poses.len(),
    })
}

/// Physical spring `leaf` of spring `spring`'s subdivision (stiffness `k`, |PQ| over `range_m`)
/// as a steel spring of `wire`, sized as [`crate::subdivision::spec::analyse`] sizes it; `None`
/// where none can be.
fn steel_leaf(spring: usize, leaf: usize, k: f64, range_m: [f64; 2], wire: &crate::coil::Wire) -> Option<SteelFigure> {
    let req = crate::coil::SizeRequest::lightest(k, range_m, wire.clone());
    let c = crate::coil::size(&req).ok()?.into_iter().next()?;
    let z = c.coil.zfl_range_m();
    Some(SteelFigure {
        spring,
        leaf: Some(leaf),
        extension_m: range_m,
        zfl_range_m: z,
        margin: (range_m[0] - z[0]).min(z[1] - range_m[1]) / (z[1] - z[0]),
        utilisation: c.utilisation,
        k_n_per_m: k,
        material: wire.name.clone(),
        wire: Some(wire.clone()),
    })
}
