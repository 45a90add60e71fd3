//! Writes the load case of the banded arm support that the README's whole-process figures use:
//! the bundled arm support with both springs made of VHB 4910 bands, fitted from the real
//! tensile export and sized by `robust::size_bands` (linearity tolerance 0.05), as the
//! benchmarks build it.
//!
//! ```text
//! cargo run --release -p poise-core --example banded_arm -- /tmp/banded-arm.poise.json
//! ```

use poise_core::bands::material::{FitSettings, Material};
use poise_core::bands::record::BandGeometry;

use poise_testdata as shared_data;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).ok_or("usage: banded_arm OUT.poise.json")?;
    let mut project = poise_core::examples::example("arm-support")?;
    let path = shared_data::shared_data("vhb4910/loading-unloading_rate0.01_stretch3.0.csv");
    let geometry = BandGeometry { length0_m: 0.08, area_m2: 1e-5, strands: 1 };
    let m = Material::from_export("vhb4910", &path, geometry, FitSettings::default())?;
    let d = project.design()?;
    let ws = project.workspace.clone().ok_or("the arm support has a workspace")?;
    project.spring_bands =
        (1..=2).map(|j| poise_core::robust::size_bands(&d, &ws, j, &m, 0.05)).collect::<Result<_, _>>()?;
    project.materials = vec![m];
    project.save(std::path::Path::new(&out))?;
    println!("wrote {out}");
    Ok(())
}
