//! Solving on a worker thread, its result applied or dropped.

use super::*;
use crate::undo::ParamChange;

impl Workbench {
    /// Starts solving the design equations for the unknowns on a worker thread.
    pub fn start_solve(&mut self) {
        if self.solver.job.is_running() {
            return;
        }
        self.doc.commit_preview();
        let unknowns = self.doc.unknowns().to_vec();
        if unknowns.is_empty() {
            self.solver.diagnosis =
                vec!["no unknowns: tick the parameters to solve for in the Parameters panel".into()];
            self.solver.revision = self.doc.revision();
            self.error("Nothing to solve: mark some parameters as unknown");
            return;
        }
        let design = self.doc.design().clone();
        self.solver.job.start("solving", self.doc.revision(), 0, move |ctx| {
            let opts = SolveOptions { progress: Some(ctx.progress_counter()), ..SolveOptions::default() };
            design.solve(&unknowns, &opts).map_err(|e| e.to_string())
        });
        self.info("Solving…");
    }

    /// Takes a finished solve's result. A solve that fails leaves the design unchanged.
    pub fn poll_solve(&mut self) {
        if self.solver.job.poll() {
            self.solve_answered();
        }
    }

    /// Applies (or drops) the answer that just arrived.
    fn solve_answered(&mut self) {
        let revision = self.solver.job.revision();
        let Some(result) = self.solver.job.take_result() else { return };
        if revision != self.doc.revision() {
            self.info("The design changed while solving; the result was dropped (solve again)");
            return;
        }
        match result {
            Ok(r) => {
                self.solver.diagnosis = poise_core::balanced::diagnosis(&r);
                self.solver.free =
                    if r.status == poise_core::SolveStatus::Underdetermined { r.free.clone() } else { Vec::new() };
                if r.is_solved() {
                    let changes: Vec<ParamChange> = r
                        .solution
                        .iter()
                        .map(|&(param, new)| ParamChange { param, old: self.doc.design().get(param), new })
                        .collect();
                    self.doc.apply(Edit::SetParams(changes));
                    self.view.canvas.fit_if_outside = true;
                    let v = poise_core::Verification::of_solve(&r);
                    if v.realisable {
                        self.about_design(
                            format!(
                                "Solved and verified: energy spread {}",
                                poise_core::units::Unit::Energy.residual(r.energy.energy_spread)
                            ),
                            false,
                        );
                    } else {
                        // Balanced on paper, but it cannot be built: no success.
                        self.about_design(format!("Solved, but {}", v.words()), true);
                    }
                } else {
                    // The Parameters panel says why, once; the status bar only that it did not.
                    self.about_design(
                        format!("Not solved ({}), design unchanged: see Parameters", r.status.as_str()),
                        true,
                    );
                }
            }
            Err(e) => {
                self.solver.diagnosis = vec![e.clone()];
                self.about_design(format!("Solve failed, design unchanged: {e}"), true);
            }
        }
        // The diagnosis is about the design as it now is (after the solve's own edit).
        self.solver.revision = self.doc.revision();
        self.refresh();
    }

    /// Solves and waits (scripts and tests).
    pub fn solve_now(&mut self) {
        self.start_solve();
        self.solve_wait();
    }

    /// Waits for a running solve and takes its answer.
    pub(super) fn solve_wait(&mut self) {
        if self.solver.job.wait() {
            self.solve_answered();
        }
    }
}
