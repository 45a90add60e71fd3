//! The arm support's form and the Measurements tab: rig imports, comparisons, exports.

use super::*;

impl Workbench {
    pub(super) fn set_arm_param(&mut self, p: poise_core::arm::design::ArmParam, v: f64) {
        let Some(spec) = self.doc.arm().cloned() else { return };
        let Ok(arm) = spec.design() else { return };
        let Some(new) = crate::panels::arm::with_param(&arm, p, v) else { return };
        self.apply_arm(&format!("change arm {p}"), &spec, new);
    }

    pub(super) fn apply_arm(
        &mut self,
        label: &str,
        spec: &poise_core::io::project::ArmSpec,
        arm: poise_core::arm::design::ArmDesign,
    ) {
        let bands = self.doc.spring_bands().to_vec();
        self.apply_arm_and_bands(label, spec, arm, bands);
    }

    fn apply_arm_and_bands(
        &mut self,
        label: &str,
        spec: &poise_core::io::project::ArmSpec,
        arm: poise_core::arm::design::ArmDesign,
        bands: Vec<poise_core::bands::material::SpringBands>,
    ) {
        match arm.as_linkage() {
            Ok((design, _)) => {
                let mut spec = spec.clone();
                spec.parameters = arm.by_name();
                self.doc.set_arm_and_bands(label, spec, design, bands);
                self.recompute_measurements();
            }
            Err(e) => self.error(format!("Cannot build the linkage: {e}")),
        }
    }

    /// Solves the arm's design equations for one or two parameters; a failure changes nothing.
    pub fn solve_arm(&mut self, unknowns: &[poise_core::arm::design::ArmParam]) {
        let Some(spec) = self.doc.arm().cloned() else { return };
        let Ok(mut arm) = spec.design() else { return };
        let u: Vec<&str> = unknowns.iter().map(|p| p.name()).collect();
        match arm.solve(unknowns) {
            Ok(()) => {
                self.apply_arm(&format!("solve arm for {}", u.join(", ")), &spec, arm);
                self.info(format!("Solved the arm for {}", u.join(", ")));
            }
            Err(e) => self.error(format!("Not solved, nothing changed: {e}")),
        }
    }

    /// Identifies the prototype from the imported readings on a worker thread.
    pub(super) fn start_identify(&mut self) {
        if self.identify.run.is_running() {
            return;
        }
        let Some(t) = self.measure.mapped_table() else {
            self.error("Identify: import rig readings first");
            return;
        };
        let Some(spec) = self.doc.arm().cloned() else {
            self.error("Identify: not an arm-support project");
            return;
        };
        let bands = match poise_core::arm::identify::BandedSpring::from_project(
            self.doc.materials(),
            self.doc.spring_bands(),
        ) {
            Ok(b) => b,
            Err(e) => {
                self.error(format!("Identify: {e}"));
                return;
            }
        };
        let names = self.identify.targets(self.banded_springs());
        let friction = self.identify.friction;
        self.identify.run.clear();
        self.identify.run.start("identifying", self.doc.revision(), 0, move |_| {
            use poise_core::arm::identify::{IdentifyOptions, Target, identify};
            let arm = spec.design().map_err(|e| e.to_string())?;
            let rig = spec.rig.unwrap_or(poise_core::arm::design::Rig { ms_kg: 0.0, ss_m: 0.0 });
            let (_, pts) = poise_core::arm::rig::rig_points(&t).map_err(|e| e.to_string())?;
            let targets: Vec<Target> =
                names.iter().map(|n| Target::parse(n)).collect::<poise_core::Result<_>>().map_err(|e| e.to_string())?;
            identify(&arm, &rig, &pts, &targets, &IdentifyOptions { friction, bands }).map_err(|e| e.to_string())
        });
    }

    /// Which of the arm's springs (top, bottom) are made of bands.
    pub fn banded_springs(&self) -> [bool; 2] {
        let b = |j| self.doc.spring_bands().iter().any(|s| s.spring == j);
        [b(1), b(2)]
    }

    /// Takes a finished identification.
    pub fn poll_identify(&mut self) {
        self.identify.run.poll();
    }

    pub fn identify_wait(&mut self) {
        self.identify.run.wait();
    }

    pub fn identify_busy(&self) -> Option<(usize, usize, f64)> {
        self.identify.run.progress()
    }

    /// The project becomes the prototype as identified, re-balanced by d and b: one undo step.
    pub(super) fn apply_identified(&mut self) {
        let Some(Ok(r)) = self.identify.run.result() else { return };
        if self.identify.run.revision() != self.doc.revision() {
            self.error("The design changed since the identification: identify again");
            return;
        }
        if !r.confounded.is_empty() {
            self.error(format!(
                "Not applied: {} are not determined apart by the readings; fix some of them and identify again",
                r.confounded.iter().flatten().cloned().collect::<Vec<_>>().join(", ")
            ));
            return;
        }
        let (Some(dd), Some(db)) = (r.adjustment.d_mm, r.adjustment.b_mm) else { return };
        let Some(mut spec) = self.doc.arm().cloned() else { return };
        use poise_core::arm::design::ArmParam;
        let mut arm = r.arm.clone();
        let (d, b) = (arm.get(ArmParam::D) + dd / 1e3, arm.get(ArmParam::B) + db / 1e3);
        if let Err(e) = arm.set(ArmParam::D, d).and_then(|_| arm.set(ArmParam::B, b)) {
            self.error(format!("Cannot apply the adjustment: {e}"));
            return;
        }
        spec.rig = Some(r.rig);
        // Identified mount offsets are the prototype's too.
        let mut bands = self.doc.spring_bands().to_vec();
        r.write_mount_offsets(&mut bands);
        self.apply_arm_and_bands("apply the identified prototype's adjustment", &spec, arm, bands);
        self.info(format!("The prototype as identified, re-balanced: d {dd:+.2} mm, b {db:+.2} mm (one undo step)"));
    }

    /// Compares the imported rig readings with the ideal and predicted lines.
    pub fn recompute_measurements(&mut self) {
        let Some(t) = self.measure.mapped_table() else { return };
        self.measure.computed_for = self.measure.key(self.doc.revision());
        let Some(spec) = self.doc.arm() else {
            self.measure.error = Some("not an arm-support project: no arm parameters or rig to compare with".into());
            return;
        };
        let r = spec.design().and_then(|arm| {
            let rig = spec.rig.unwrap_or(poise_core::arm::design::Rig { ms_kg: 0.0, ss_m: 0.0 });
            let (_, pts) = poise_core::arm::rig::rig_points(&t)?;
            poise_core::arm::rig::compare(&arm, &rig, &pts, self.doc.materials(), self.doc.spring_bands())
        });
        match r {
            Ok(sets) => {
                self.measure.selected = self.measure.selected.min(sets.len().saturating_sub(1));
                self.measure.sets = sets;
                self.measure.error = None;
            }
            Err(e) => {
                self.measure.sets.clear();
                self.measure.error = Some(e.to_string());
            }
        }
    }

    /// Writes the comparison as CSV (atomically).
    pub fn export_measurements_csv(&mut self, path: &Path) -> Result<()> {
        let csv = crate::panels::measurements::comparison_csv(&self.measure.sets);
        let r = poise_core::io::fs::atomic_write(path, csv.as_bytes()).map_err(anyhow::Error::from);
        match &r {
            Ok(()) => self.info(format!("Wrote {}", path.display())),
            Err(e) => self.error(format!("Could not export: {e:#}")),
        }
        r
    }

    /// Waits for a band job (scripts and tests).
    pub fn bands_wait(&mut self) {
        if self.band_work.wait() {
            self.band_answered();
        }
        if self.rig_import.wait() {
            self.rig_answered();
        }
    }
}
