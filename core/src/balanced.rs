//! The one rule: every analysis of a design's behaviour starts from the **balanced** design.
//!
//! A project stores its unknowns as starting points (`k1: 0.0`); the design it describes is the
//! one its unknowns solve to. [`Balanced`] is that design, and it can only be built by solving
//! the project's unknowns and verifying the answer (every design equation and the independent
//! energy check) — or, for a project that names no unknowns, by verifying the stored values.
//! A design that balances with a spring of stiffness ≤ 0 cannot be built and is refused too.
//! The analyses (locus, optimise, tolerance, payload, export, cut list, report, identify,
//! compare, subdivide) take a `Balanced`, so the type system keeps them from analysing the
//! unsolved example.
//!
//! [`Verification`] is the one verdict: the same struct, under the same key (`verification`)
//! in every command's JSON.

use serde::Serialize;

use crate::error::{CoreError, Result};
use crate::io::project::Project;
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::linkage::solve::{SolveOptions, SolveReport, SolveStatus, residual_check, solve};
use crate::linkage::stiffness::DesignEquations;
use crate::units::Unit;

/// What a design is, in one word.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every design equation met, the energy check passed, every spring buildable (k > 0).
    Balanced,
    /// Balanced, but some spring's stiffness is ≤ 0: it cannot be built.
    BalancedNotRealisable,
    /// An equation is not met or the energy check failed.
    NotBalanced,
}

impl Verdict {
    /// The verdict in words, as the status bar and the text output say it.
    pub fn words(self) -> &'static str {
        match self {
            Verdict::Balanced => "balanced",
            Verdict::BalancedNotRealisable => "balanced but not realisable",
            Verdict::NotBalanced => "not balanced",
        }
    }
}

/// The verification of a design: the design equations' residuals, the independent energy
/// check and whether every spring can be built.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    pub verdict: Verdict,
    /// Every design equation met and the energy check passed (realisable or not).
    pub balanced: bool,
    /// Every spring's stiffness > 0 and every mass ≥ 0.
    pub realisable: bool,
    /// Largest |residual| over the design equations (N·m).
    pub max_residual: f64,
    /// Largest |residual| / Σ|terms| over the design equations.
    pub max_relative_residual: f64,
    /// max − min of the potential energy over the energy check's poses (J).
    pub energy_spread: f64,
    /// The size of the energy terms the spread is judged against (J).
    pub energy_scale: f64,
    /// Largest residual joint torque over the energy check's poses (N·m).
    pub max_joint_torque: f64,
    /// Poses of the energy check.
    pub poses: usize,
    /// The springs that cannot be built, e.g. `k2 = -176.6 N/m`.
    pub not_realisable: Vec<String>,
}

impl Verification {
    /// The verification of `design` as given.
    pub fn of(design: &Design) -> Verification {
        let eqs = DesignEquations::derive(design.linkage());
        let tol = SolveOptions::default().residual_rel_tol;
        let (max_residual, max_relative_residual, residual_ok) = residual_check(&eqs, design.values(), tol);
        let e = design.energy_check();
        Verification::from_parts(
            design,
            max_residual,
            max_relative_residual,
            residual_ok,
            e.energy_spread,
            e.energy_scale,
            e.max_joint_torque,
            e.poses,
            e.balanced,
        )
    }

    /// The verification a solve already made of its answer (no second check).
    pub fn of_solve(r: &SolveReport) -> Verification {
        let residual_ok = r.status == SolveStatus::Solved || residual_met(&r.design);
        Verification::from_parts(
            &r.design,
            r.max_residual,
            r.max_relative_residual,
            residual_ok,
            r.energy.energy_spread,
            r.energy.energy_scale,
            r.energy.max_joint_torque,
            r.energy.poses,
            r.energy.balanced,
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn from_parts(
        design: &Design,
        max_residual: f64,
        max_relative_residual: f64,
        residual_ok: bool,
        energy_spread: f64,
        energy_scale: f64,
        max_joint_torque: f64,
        poses: usize,
        energy_ok: bool,
    ) -> Verification {
        let not_realisable = not_realisable(design);
        let balanced = residual_ok && energy_ok;
        let realisable = not_realisable.is_empty();
        let verdict = match (balanced, realisable) {
            (true, true) => Verdict::Balanced,
            (true, false) => Verdict::BalancedNotRealisable,
            _ => Verdict::NotBalanced,
        };
        Verification {
            verdict,
            balanced,
            realisable,
            max_residual,
            max_relative_residual,
            energy_spread,
            energy_scale,
            max_joint_torque,
            poses,
            not_realisable,
        }
    }

    /// Balanced and realisable: the only success.
    pub fn is_success(&self) -> bool {
        self.verdict == Verdict::Balanced
    }

    /// Where the design is not a success, its verdict with its figures, as a document's head
    /// says it: `not balanced (largest residual 0.42 N·m, energy spread 0.31 J of 25.9 J)`.
    pub fn warning(&self) -> Option<String> {
        (!self.is_success()).then(|| {
            let figures = format!(
                "largest residual {}, energy spread {} of {}",
                Unit::Torque.residual(self.max_residual),
                Unit::Energy.residual(self.energy_spread),
                Unit::Energy.show(self.energy_scale),
            );
            match self.verdict {
                // Not balanced and a spring that cannot be built either: both said.
                Verdict::NotBalanced if !self.not_realisable.is_empty() => {
                    format!("{} ({figures}) and not realisable: {}", self.words(), self.not_realisable.join(", "))
                }
                _ => format!("{} ({figures})", self.words()),
            }
        })
    }

    /// The verdict with its reason, e.g. `balanced but not realisable: k2 = -176.6 N/m`.
    pub fn words(&self) -> String {
        match self.verdict {
            Verdict::BalancedNotRealisable => {
                format!("{}: {}", self.verdict.words(), self.not_realisable.join(", "))
            }
            v => v.words().to_string(),
        }
    }
}

fn residual_met(design: &Design) -> bool {
    let eqs = DesignEquations::derive(design.linkage());
    residual_check(&eqs, design.values(), SolveOptions::default().residual_rel_tol).2
}

/// Whether a value of `p` cannot be built, and why: a spring of stiffness ≤ 0 (or NaN), a link of
/// negative mass.
pub fn unbuildable(p: Param, v: f64) -> Option<&'static str> {
    match p {
        Param::K(_) if v.is_nan() || v <= 0.0 => Some("a zero or negative stiffness"),
        Param::M(_) if v < 0.0 => Some("a negative mass"),
        _ => None,
    }
}

/// What of `design` cannot be built ([`unbuildable`]): a spring of stiffness ≤ 0
/// (`k2 = -176.6 N/m`) or a link of negative mass (`m2 = -2 kg`).
pub fn not_realisable(design: &Design) -> Vec<String> {
    design
        .named_values()
        .into_iter()
        .filter(|(p, v)| unbuildable(*p, *v).is_some())
        .map(|(p, v)| {
            let unit = if matches!(p, Param::K(_)) { "N/m" } else { "kg" };
            format!("{p} = {} {unit}", crate::limits::show_rounded(v, 4))
        })
        .collect()
}

/// A project whose design is balanced and realisable: its unknowns solved (or, with none, its
/// stored values), verified by the design equations and the energy check, every spring k > 0.
/// Built only by [`Balanced::from_project`]; every analysis of the design's behaviour takes one.
#[derive(Debug, Clone)]
pub struct Balanced(Built);

/// A design as it is documented: the project and its design with the one verdict. A
/// [`Balanced`] is one that passed; [`Built::as_stored`] is the design as it stands, balanced or
/// not — a prototype documented as built (its drawing, cut list and report, which says its
/// verdict at its head). Nothing that analyses the design's behaviour takes a `Built`.
#[derive(Debug, Clone)]
pub struct Built {
    project: Project,
    design: Design,
    unknowns: Vec<Param>,
    /// Each unknown: (parameter, value as stored, value solved).
    solved: Vec<(Param, f64, f64)>,
    verification: Verification,
}

impl std::ops::Deref for Balanced {
    type Target = Built;
    fn deref(&self) -> &Built {
        &self.0
    }
}

impl Built {
    /// The design as stored, its unknowns at their stored values (not solved), with its verdict.
    pub fn as_stored(project: &Project) -> Result<Built> {
        let design = project.design()?;
        let verification = Verification::of(&design);
        Ok(Built { project: project.clone(), design, unknowns: Vec::new(), solved: Vec::new(), verification })
    }

    /// The design of `project` as the workbench documents and analyses it: with no unknowns, as
    /// stored (balanced or not); with unknowns, solved and verified ([`Balanced::from_project`],
    /// refused where it cannot be).
    pub fn of_project(project: &Project) -> Result<Built> {
        if project.unknowns()?.is_empty() {
            Built::as_stored(project)
        } else {
            Ok(Balanced::from_project(project)?.into_built())
        }
    }

    /// The project with its design (the balanced one, for a [`Balanced`]).
    pub fn project(&self) -> &Project {
        &self.project
    }

    /// The design.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// The unknowns it was solved for (empty: as stored).
    pub fn unknowns(&self) -> &[Param] {
        &self.unknowns
    }

    /// Each unknown's value as stored and as solved.
    pub fn solved(&self) -> &[(Param, f64, f64)] {
        &self.solved
    }

    pub fn verification(&self) -> &Verification {
        &self.verification
    }

    /// Balanced and realisable.
    pub fn is_balanced(&self) -> bool {
        self.verification.is_success()
    }

    /// Where the design is not balanced, its verdict ([`Verification::warning`]).
    pub fn warning(&self) -> Option<String> {
        self.verification.warning()
    }
}

impl Balanced {
    /// The balanced design as a document of it.
    pub fn into_built(self) -> Built {
        self.0
    }

    /// Solves `project`'s unknowns and verifies the answer; a project without unknowns is
    /// verified as stored. Refused, with the solver's diagnosis in words, when the design is
    /// under-determined, inconsistent, not converged, unverified, or not realisable.
    pub fn from_project(project: &Project) -> Result<Balanced> {
        Balanced::from_project_with(project, &SolveOptions::default())
    }

    /// [`Balanced::from_project`] with the solver's options (progress, starts).
    pub fn from_project_with(project: &Project, opts: &SolveOptions) -> Result<Balanced> {
        let design = project.design()?;
        let unknowns = project.unknowns()?;
        let (solved_design, verification, solved) = if unknowns.is_empty() {
            let v = Verification::of(&design);
            if !v.balanced {
                return Err(CoreError::NotBalanced(format!(
                    "the design as stored is {} and the project names no unknowns to solve for: mark the \
                     parameters to solve for as unknowns",
                    v.warning().unwrap_or_default()
                )));
            }
            (design, v, Vec::new())
        } else {
            let eqs = DesignEquations::derive(design.linkage());
            let r = solve(&eqs, &design, &unknowns, opts)?;
            if r.status != SolveStatus::Solved {
                return Err(CoreError::NotBalanced(refusal(&eqs, &design, &unknowns, &r)));
            }
            let v = Verification::of_solve(&r);
            let solved = r.solution.iter().map(|&(p, x)| (p, design.get(p), x)).collect();
            (r.design, v, solved)
        };
        if !verification.realisable {
            return Err(CoreError::NotBalanced(format!(
                "{}: a spring needs a positive stiffness and a link a mass of at least 0 (change the known values or choose other unknowns)",
                verification.words()
            )));
        }
        let mut project = project.clone();
        project.set_design(&solved_design, &unknowns);
        Ok(Balanced(Built { project, design: solved_design, unknowns, solved, verification }))
    }

    /// Whether the stored values differ from the balanced design's (the file holds starting
    /// points, not the answer).
    pub fn differs_from_stored(&self) -> bool {
        self.solved.iter().any(|(_, a, b)| a != b)
    }

    /// The solved values that differ from the stored ones, in words: `k1 0.00 → 261.60 N/m`.
    pub fn changes_in_words(&self) -> Vec<String> {
        self.solved
            .iter()
            .filter(|(_, a, b)| a != b)
            .map(|(p, a, b)| {
                let u = crate::units::Unit::of_param(*p);
                format!("{p} {} → {}", u.number(*a), u.show(*b))
            })
            .collect()
    }

    /// The same balanced project with `design` in place of its design, verified afresh (an
    /// optimised or adjusted member of the family); refused unless it is balanced and realisable.
    pub fn with_design(&self, design: &Design) -> Result<Balanced> {
        if design.linkage() != self.design.linkage() {
            return Err(CoreError::Project("the design has another linkage than the project".into()));
        }
        let v = Verification::of(design);
        if !v.is_success() {
            return Err(CoreError::NotBalanced(format!("the changed design is {}", v.words())));
        }
        let mut project = self.project.clone();
        project.set_design(design, &self.unknowns);
        let solved = self.unknowns.iter().map(|&p| (p, self.design.get(p), design.get(p))).collect();
        Ok(Balanced(Built {
            project,
            design: design.clone(),
            unknowns: self.unknowns.clone(),
            solved,
            verification: v,
        }))
    }
}

/// A solve's diagnosis as every tool says it: the solver's findings, with which known values an
/// inconsistent set of equations involves, and the verdict where a solved design cannot be built.
pub fn diagnosis(r: &SolveReport) -> Vec<String> {
    let mut out = r.diagnosis();
    if r.status == SolveStatus::Inconsistent {
        let eqs = DesignEquations::derive(r.design.linkage());
        out.insert(1, inconsistent_hint(&eqs, &r.design, &r.unknowns, &r.inconsistent));
    }
    if r.is_solved() {
        let v = Verification::of_solve(r);
        if !v.realisable {
            out.insert(1, v.words());
        }
    }
    out
}

/// Why a solve gives no balanced design, in words without command-line syntax: which unknowns
/// are free, which equations are inconsistent and which known parameters they involve.
fn refusal(eqs: &DesignEquations, design: &Design, unknowns: &[Param], r: &SolveReport) -> String {
    let list = |ps: &[Param]| ps.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(", ");
    match r.status {
        SolveStatus::Underdetermined => format!(
            "underdetermined: {} independent equations for {} unknowns, so a family of designs balances; \
             unknowns left free: {} (give them values as known parameters, or drop them from the unknowns)",
            r.rank,
            unknowns.len(),
            list(&r.free)
        ),
        SolveStatus::Inconsistent => {
            format!(
                "inconsistent: no values of {} meet {}",
                list(unknowns),
                inconsistent_hint(eqs, design, unknowns, &r.inconsistent)
            )
        }
        SolveStatus::NotConverged => format!(
            "not converged: no solution for {} from {} starting points (largest relative residual {}); \
             start the unknowns nearer an expected answer",
            list(unknowns),
            r.starts,
            crate::limits::show_rounded(r.max_relative_residual, 3)
        ),
        SolveStatus::Unverified => format!(
            "unverified: the equations are met (residual {} N·m) but the energy check reports a spread of {} J of {} J",
            crate::limits::show_rounded(r.max_residual, 3),
            crate::limits::show_rounded(r.energy.energy_spread, 3),
            crate::limits::show_rounded(r.energy.energy_scale, 3)
        ),
        SolveStatus::Solved => "solved".to_string(),
    }
}

/// Each inconsistent equation with the known parameters it involves, any of which could be
/// freed to make it solvable: `K[2,3]b (free one of its known parameters: m3, sx3)`.
pub fn inconsistent_hint(eqs: &DesignEquations, design: &Design, unknowns: &[Param], names: &[String]) -> String {
    let params = design.linkage().params();
    let list = |ps: &[Param]| ps.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(", ");
    let parts: Vec<String> = names
        .iter()
        .map(|name| {
            let known: Vec<Param> = eqs
                .equations()
                .iter()
                .find(|e| &e.name() == name)
                .map(|e| {
                    e.poly
                        .vars()
                        .into_iter()
                        .filter_map(|v| params.get(v).copied())
                        .filter(|p| *p != Param::G && !unknowns.contains(p))
                        .collect()
                })
                .unwrap_or_default();
            if known.is_empty() {
                format!("{name} (it involves no known parameter)")
            } else {
                format!("{name} (free one of its known parameters: {})", list(&known))
            }
        })
        .collect();
    parts.join("; ")
}

/// Whether `design` as given is the balanced design its `unknowns` solve to, and a note saying
/// what differs when it is not (for the commands that check a design as given).
pub fn as_given(design: &Design, unknowns: &[Param]) -> (bool, Option<String>) {
    if unknowns.is_empty() {
        return (true, None);
    }
    match Balanced::from_project(&Project::from_design("", design, unknowns)) {
        Ok(b) if !b.differs_from_stored() => (true, None),
        Ok(b) => (
            false,
            Some(format!(
                "the design as given, not the solved one: solving its unknowns changes {}",
                b.changes_in_words().join(", ")
            )),
        ),
        Err(e) => (false, Some(format!("the design as given; its unknowns give no balanced design: {e}"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::examples;

    #[test]
    fn stored_example_is_solved_first() {
        let p = examples::example("paper1-ex2-case1").expect("bundled");
        let b = Balanced::from_project(&p).expect("case 1 solves");
        assert!(b.verification().is_success());
        assert!(b.differs_from_stored());
        assert!(b.design().get(Param::K(1)) > 0.0);
        assert_eq!(b.project().design().expect("valid").get(Param::K(1)), b.design().get(Param::K(1)));
    }

    #[test]
    fn negative_stiffness_is_refused_by_name() {
        // A pendulum balanced by a spring attached below the pivot needs k < 0.
        let mut d = Design::new(crate::Linkage::from_pairs(None, &[(1, 2)]).expect("valid"));
        for (n, v) in [("L2", 0.3), ("m2", 1.0), ("sx2", 0.15), ("ay1", -0.1), ("bx1", 0.15), ("k1", 98.1)] {
            d.set_named(n, v).expect("valid");
        }
        let p = Project::from_design("", &d, &[Param::K(1)]);
        let e = Balanced::from_project(&p).expect_err("k1 < 0");
        let msg = e.to_string();
        assert!(msg.contains("balanced but not realisable: k1 = -98.1 N/m"), "{msg}");
    }

    #[test]
    fn underdetermined_names_the_free_unknowns() {
        let mut p = examples::example("paper1-ex2-case1").expect("bundled");
        p.linkage.unknowns.push("ay2".into());
        let e = Balanced::from_project(&p).expect_err("free");
        let msg = e.to_string();
        assert!(msg.contains("underdetermined") && msg.contains("left free"), "{msg}");
    }
}
