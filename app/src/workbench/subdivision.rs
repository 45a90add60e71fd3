//! The Subdivision tab: the subdivided springs and their live workspace check.

use super::*;

impl Workbench {
    /// A new subdivision state, checked as a project would be on load: a state that would make
    /// the project invalid is refused with the reason and changes nothing.
    pub fn set_subdivision(&mut self, label: &str, state: crate::undo::SubdivisionState) {
        let linkage = self.doc.design().linkage();
        let valid = poise_core::subdivision::spec::validate_subdivisions(
            &state.subdivisions,
            &state.limbs,
            state.workspace.as_ref(),
            linkage.links(),
            linkage.springs().len(),
            self.doc.materials(),
        );
        match valid {
            Ok(()) => self.doc.set_subdivision(label, state),
            Err(e) => self.error(format!("Cannot {label}: {e}")),
        }
    }
}
