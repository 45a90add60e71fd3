//! The Identify section's form: which parameters of the rig model to fit, friction and the
//! orientation option, and the identification's job.

use poise_core::arm::identify::Identified;

/// What may be fitted of a banded spring: the band law's scale and the mount offset, top and
/// bottom.
pub const BAND_FITTABLE: [(&str, usize); 4] =
    [("band_scale_top", 1), ("band_scale_bottom", 2), ("mount_offset_top", 1), ("mount_offset_bottom", 2)];

/// What may be fitted of a steel spring: its initial tension and its rate as built, top and
/// bottom.
pub const STEEL_FITTABLE: [(&str, usize); 4] =
    [("initial_tension_top", 1), ("initial_tension_bottom", 2), ("coil_rate_top", 1), ("coil_rate_bottom", 2)];

/// What may be fitted, in the form's order.
pub const FITTABLE: [&str; 12] = ["d", "b", "c", "f", "k", "L", "s1", "s2", "m1", "m2", "ms", "ss"];

#[derive(Debug, Clone)]
pub struct IdentifyView {
    /// Per [`FITTABLE`]: fitted or not.
    pub fit: [bool; 12],
    pub friction: bool,
    /// 0: no orientation option; 1: the top spring's attachment; 2: the bottom one's.
    pub shift: usize,
    /// Per [`BAND_FITTABLE`] (used where that spring is banded).
    pub band: [bool; 4],
    /// Per [`STEEL_FITTABLE`] (used where that spring is a steel spring).
    pub steel: [bool; 4],
    /// Spring parameters of the arm-as-linkage to fit apart from the arm's, comma-separated
    /// (`ay1, bx2`).
    pub linkage: String,
    /// The identification on a worker thread and its last answer, with the revision it is for.
    pub run: crate::job::JobSlot<Identified>,
}

impl Default for IdentifyView {
    fn default() -> Self {
        let mut fit = [false; 12];
        fit[0] = true;
        fit[4] = true;
        IdentifyView {
            fit,
            friction: true,
            shift: 0,
            band: [false; 4],
            steel: [false; 4],
            linkage: String::new(),
            run: Default::default(),
        }
    }
}

impl IdentifyView {
    /// The names ticked, with the orientation option's parameter and, of the springs that are
    /// banded (`banded`: top, bottom), the band parameters ticked.
    pub fn targets(&self, banded: [bool; 2], steel: [bool; 2]) -> Vec<String> {
        let mut v: Vec<String> =
            FITTABLE.iter().zip(&self.fit).filter(|(_, on)| **on).map(|(n, _)| n.to_string()).collect();
        for ((name, spring), on) in BAND_FITTABLE.iter().zip(&self.band) {
            if *on && banded[spring - 1] {
                v.push(name.to_string());
            }
        }
        for ((name, spring), on) in STEEL_FITTABLE.iter().zip(&self.steel) {
            if *on && steel[spring - 1] {
                v.push(name.to_string());
            }
        }
        v.extend(self.linkage.split(',').map(str::trim).filter(|n| !n.is_empty()).map(String::from));
        match self.shift {
            1 => v.push("shift_top".into()),
            2 => v.push("shift_bottom".into()),
            _ => {}
        }
        v
    }
}
