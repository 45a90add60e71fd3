//! The arm support's form (in the inspector): an arm parameter set or solved for, the linkage
//! following.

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
        if let Err(e) = self.doc.set_arm_design(label, spec, &arm, bands) {
            self.error(e);
        }
    }

    /// Fits the arm support to `patient` (its arm parameters from the person, d and b or c from
    /// the design equations) and stores the person in the project; a failure changes nothing.
    pub fn fit_patient(
        &mut self,
        patient: &poise_core::arm::patient::Patient,
        pair: poise_core::arm::patient::AdjustPair,
    ) {
        let Some(mut spec) = self.doc.arm().cloned() else { return };
        type Fitted = (poise_core::arm::design::ArmDesign, std::collections::BTreeMap<String, [f64; 2]>);
        let fitted = (|| -> poise_core::Result<Fitted> {
            let arm = spec.design()?;
            let l3 = self.doc.design().get(poise_core::Param::L(3));
            let r = poise_core::arm::patient::fit(&arm, l3, &spec.device, patient, pair, &spec.travel)?;
            if !r.within_travel {
                return Err(poise_core::CoreError::Patient(format!(
                    "beyond the frame's travel: {}",
                    r.reasons.join("; ")
                )));
            }
            Ok((r.design, r.travel))
        })();
        match fitted {
            Ok((arm, travel)) => {
                // The travel checked against stays the frame's (fitting moves L and the lower
                // arm's drawn length, from which the frame's rule would take it).
                spec.travel.extend(travel);
                spec.patient = Some(poise_core::arm::patient::FittedTo {
                    patient: patient.clone(),
                    adjust: pair.names().iter().map(|n| n.to_string()).collect(),
                });
                self.apply_arm("fit the arm to the patient", &spec, arm);
                self.info(format!("Fitted the arm to the patient: {} and d adjusted", pair.lower.name()));
            }
            Err(e) => self.error(format!("Not fitted, nothing changed: {e}")),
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
}
