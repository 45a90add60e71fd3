//! Band materials in a design: a characterised band (its data embedded, so the project stays
//! complete when the CSV moves) and springs of the linkage made of such bands. The check sweeps
//! the joint workspace and reports each such spring's length range, whether the bands stay in
//! their zero-free-length range, and the force error against the ideal spring at the extremes.

use serde::{Deserialize, Serialize};

use crate::bands::{
    characterise::{BandCharacterisation, BandFitOptions, CycleChoice, characterise},
    hyperelastic::Model,
    record::{BandGeometry, TensileRecord},
};
use crate::error::{CoreError, Result};
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::math::rng::Rng;

/// How a material was fitted (what `poise fit-band` takes as flags).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitSettings {
    pub model: Model,
    /// The loading branch: a cycle number, or `None` for the steady state (the last cycle).
    #[serde(default)]
    pub cycle: Option<usize>,
    pub min_stretch: f64,
    pub tol: f64,
}

impl Default for FitSettings {
    fn default() -> Self {
        FitSettings { model: Model::Ogden3, cycle: None, min_stretch: 1.1, tol: 0.05 }
    }
}

impl FitSettings {
    pub fn options(&self) -> BandFitOptions {
        BandFitOptions {
            model: self.model,
            cycle: self.cycle.map_or(CycleChoice::Steady, CycleChoice::Cycle),
            min_stretch: self.min_stretch,
            tol: self.tol,
        }
    }
}

/// A characterised band material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Material {
    pub name: String,
    /// Where the data came from (informative; the data itself is embedded).
    #[serde(default)]
    pub source: String,
    pub geometry: BandGeometry,
    pub record: TensileRecord,
    pub settings: FitSettings,
    /// The last characterisation (re-computed by [`Material::refit`]).
    #[serde(default)]
    pub result: Option<BandCharacterisation>,
}

/// How many bands of a material in parallel give a stiffness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandCount {
    /// k / k_band before rounding.
    pub exact: f64,
    /// The nearest whole count, at least one.
    pub bands: u32,
    /// One band's zero-free-length stiffness (N/m).
    pub band_k_n_per_m: f64,
}

impl Material {
    /// The band count nearest the stiffness `k_n_per_m` (`None` before the material is fitted
    /// or for a stiffness that is not positive and finite).
    pub fn bands_for(&self, k_n_per_m: f64) -> Option<BandCount> {
        let z = self.result.as_ref()?.zfls.as_ref()?;
        let exact = k_n_per_m / z.zfls_k;
        (exact.is_finite() && exact > 0.0 && z.zfls_k > 0.0).then(|| BandCount {
            exact,
            bands: exact.round().clamp(1.0, u32::MAX as f64) as u32,
            band_k_n_per_m: z.zfls_k,
        })
    }

    /// A material fitted from a tensile-test export as the tester wrote it (columns recognised
    /// by unit and name).
    pub fn from_export(
        name: &str,
        path: &std::path::Path,
        geometry: BandGeometry,
        settings: FitSettings,
    ) -> Result<Material> {
        geometry.validate()?;
        let table = crate::io::import::import_file(path, &crate::io::import::ImportOptions::default())?;
        let choice = crate::bands::record::ColumnChoice::default();
        let record = TensileRecord::from_table(&table, &choice, geometry.length0_m)?;
        let mut m = Material {
            name: name.to_string(),
            source: path.display().to_string(),
            geometry,
            record,
            settings,
            result: None,
        };
        m.refit()?;
        Ok(m)
    }

    pub fn refit(&mut self) -> Result<&BandCharacterisation> {
        let c = characterise(&self.record, &self.geometry, &self.settings.options())?;
        self.result = Some(c);
        self.result.as_ref().ok_or_else(|| CoreError::Fit("no result".into()))
    }

    /// Force (N) of one band at length `length_m` from the fit (0 when slack).
    pub fn band_force(&self, length_m: f64) -> Option<f64> {
        let c = self.result.as_ref()?;
        let lambda = length_m / self.geometry.length0_m;
        if lambda <= 1.0 {
            return Some(0.0);
        }
        Some(c.fit.force(lambda, self.geometry.strands as f64 * self.geometry.area_m2))
    }
}

/// Spring `spring` of the linkage made of `bands` bands of `material` in parallel. A band's length
/// is the spring's length plus `mount_offset_m` (cables, hooks: 0 for a direct mount).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpringBands {
    pub spring: usize,
    pub material: String,
    pub bands: u32,
    #[serde(default)]
    pub mount_offset_m: f64,
}

/// What the workspace sweep found for one banded spring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandCheck {
    pub spring: usize,
    /// Length |B − A| over the workspace (m).
    pub length_range_m: [f64; 2],
    /// Band length over the workspace (m).
    pub band_length_range_m: [f64; 2],
    /// The band's zero-free-length range (m).
    pub zfls_range_m: [f64; 2],
    pub within_zfls_range: bool,
    /// (bands · F_band − k·L) / (k·L) at the shortest and at the longest length.
    pub force_error_at_min: f64,
    pub force_error_at_max: f64,
    /// bands · k_zfls / k_j: how well the spring's stiffness is matched by its bands.
    pub stiffness_ratio: f64,
    /// The band's stretch (band length / unloaded length) over the workspace.
    #[serde(default)]
    pub stretch_range: [f64; 2],
    /// The largest stretch the material's law was fitted to.
    #[serde(default)]
    pub fitted_stretch_max: f64,
    /// The workspace stretches the band beyond what its law was fitted to: every force there is
    /// an extrapolation of the law.
    #[serde(default)]
    pub extrapolated: bool,
    /// The material's name and the band count, for messages.
    #[serde(default)]
    pub material: String,
    #[serde(default)]
    pub bands: u32,
}

impl BandCheck {
    /// `spring 1 (15 × vhb4910): band stretch up to 5.70, beyond the 2.00 its law was fitted to`
    /// where the law is extrapolated.
    pub fn extrapolation_words(&self) -> Option<String> {
        self.extrapolated.then(|| {
            format!(
                "spring {} ({} × {}): band stretch up to {:.2}, beyond the {:.2} its law was fitted to",
                self.spring, self.bands, self.material, self.stretch_range[1], self.fitted_stretch_max
            )
        })
    }
}

/// What every tool that uses a band law says where the workspace takes a band beyond the
/// stretch its law was fitted to (empty: the law is used within its range).
pub fn extrapolations(checks: &[BandCheck]) -> Vec<String> {
    checks.iter().filter_map(BandCheck::extrapolation_words).collect()
}

/// Sweeps the joints through full turns (`poses` random poses, deterministic) and checks every
/// banded spring.
pub fn check_bands(
    design: &Design,
    materials: &[Material],
    springs: &[SpringBands],
    poses: usize,
) -> Result<Vec<BandCheck>> {
    let n = design.linkage().links();
    let mut rng = Rng::new(0xba4d);
    let sweep: Vec<Vec<f64>> = (0..poses.max(1))
        .map(|_| (0..n - 1).map(|_| rng.range(-std::f64::consts::PI, std::f64::consts::PI)).collect())
        .collect();
    check_bands_at(design, materials, springs, &sweep)
}

/// [`check_bands`] over the poses of a joint workspace (the project's, where it sets one).
pub fn check_bands_in(
    design: &Design,
    materials: &[Material],
    springs: &[SpringBands],
    workspace: &crate::linkage::pose::Workspace,
) -> Result<Vec<BandCheck>> {
    let joints = design.linkage().links() - 1;
    workspace.validate(joints)?;
    check_bands_at(design, materials, springs, &workspace.poses(joints))
}

/// Every spring's length |B − A| (shortest, longest) over the given poses (absolute link
/// angles); `[inf, -inf]` for none.
pub fn spring_length_ranges(design: &Design, poses: &[Vec<f64>]) -> Vec<[f64; 2]> {
    let mut ranges = vec![[f64::INFINITY, f64::NEG_INFINITY]; design.linkage().springs().len()];
    for pose in poses {
        let g = design.geometry(pose);
        for (r, (a, b)) in ranges.iter_mut().zip(&g.springs) {
            let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            r[0] = r[0].min(l);
            r[1] = r[1].max(l);
        }
    }
    ranges
}

/// Checks every banded spring over the given poses (absolute link angles).
pub fn check_bands_at(
    design: &Design,
    materials: &[Material],
    springs: &[SpringBands],
    poses: &[Vec<f64>],
) -> Result<Vec<BandCheck>> {
    let ranges = spring_length_ranges(design, poses);
    springs
        .iter()
        .map(|sb| {
            let range = *ranges.get(sb.spring.wrapping_sub(1)).ok_or_else(|| CoreError::NotInModel {
                name: format!("spring {}", sb.spring),
                why: format!("the model has {} springs", ranges.len()),
            })?;
            let m = materials
                .iter()
                .find(|m| m.name == sb.material)
                .ok_or_else(|| CoreError::Fit(format!("no material named `{}`", sb.material)))?;
            let c = m.result.as_ref().ok_or_else(|| CoreError::Fit(format!("material `{}` is not fitted", m.name)))?;
            let z = c
                .zfls
                .as_ref()
                .ok_or_else(|| CoreError::Fit(format!("material `{}` has no zero-free-length range", m.name)))?;
            let k = design.get(Param::K(sb.spring));
            let band = [range[0] + sb.mount_offset_m, range[1] + sb.mount_offset_m];
            let err = |l: f64, lb: f64| -> f64 {
                let ideal = k * l;
                let real = sb.bands as f64 * m.band_force(lb).unwrap_or(0.0);
                if ideal.abs() > 0.0 { (real - ideal) / ideal } else { f64::INFINITY }
            };
            let l0 = m.geometry.length0_m;
            let stretch_range = [band[0] / l0, band[1] / l0];
            let fitted_stretch_max = c.fit.stretch_range[1];
            Ok(BandCheck {
                stretch_range,
                fitted_stretch_max,
                // A hair beyond (round-off of a sized mount) is not an extrapolation.
                extrapolated: stretch_range[1] > fitted_stretch_max * (1.0 + 1e-9),
                material: m.name.clone(),
                bands: sb.bands,
                spring: sb.spring,
                length_range_m: range,
                band_length_range_m: band,
                zfls_range_m: z.range,
                within_zfls_range: band[0] >= z.range[0] && band[1] <= z.range[1],
                force_error_at_min: err(range[0], band[0]),
                force_error_at_max: err(range[1], band[1]),
                stiffness_ratio: if k != 0.0 { sb.bands as f64 * z.zfls_k / k } else { f64::INFINITY },
            })
        })
        .collect()
}
