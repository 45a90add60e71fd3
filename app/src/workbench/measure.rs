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
        match arm.as_linkage() {
            Ok((design, _)) => {
                let mut spec = spec.clone();
                spec.parameters = arm.by_name();
                self.doc.set_arm(label, spec, design);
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
        let r = poise_core::io::project::atomic_write(path, csv.as_bytes()).map_err(anyhow::Error::from);
        match &r {
            Ok(()) => self.info(format!("Wrote {}", path.display())),
            Err(e) => self.error(format!("Could not export: {e:#}")),
        }
        r
    }

    /// Waits for a band job (scripts and tests).
    pub fn bands_wait(&mut self) {
        while self.band_job.is_some() || self.rig_job.is_some() {
            std::thread::sleep(std::time::Duration::from_millis(1));
            self.poll_band_job();
            self.poll_rig_job();
        }
    }
}
