//! Closed-form relations: the chosen unknowns eliminated exactly from the design equations, each
//! written as a reduced rational function of the parameters left symbolic.
//!
//! The equations are ordered into blocks, each linear in its own unknowns once the earlier
//! blocks' unknowns are substituted (the method's systems nearly always are: Example 2 gives k1
//! from K[1,2]b, then ax1 from K[1,2]a, then (bx1, by1) from K[1,3] and (bx2, by2) from K[2,3]).
//! Each block is solved exactly over the rational functions ([`crate::math::symbolic`]) and
//! every result is reduced by the GCD of its numerator and denominator. A solved unknown
//! `x = N/D` is substituted into the other equations as the numerator of `P(N/D)`: they stay
//! polynomials (valid where D ≠ 0, which is listed among the conditions). Equations left without
//! unknowns are conditions the other parameters must meet (`remaining`); a part that is not
//! linear in any choice of its unknowns has no closed form by elimination.

use serde::Serialize;

use crate::error::{CoreError, Result};
use crate::linkage::param::Param;
use crate::linkage::stiffness::DesignEquations;
use crate::math::symbolic::{Q, RatFunc, SPoly};

/// One unknown as a function of the symbols.
#[derive(Debug, Clone, Serialize)]
pub struct Relation {
    pub unknown: String,
    /// `(numerator)/(denominator)` for SymPy (`*`, `**`, integers).
    pub expr: String,
    pub numerator: String,
    pub denominator: String,
    /// The symbols it depends on, in the equations' variable order.
    pub depends_on: Vec<String>,
    /// As an engineer writes it (`·`, superscripts).
    pub text: String,
    /// Its numerator and denominator as an engineer writes them (the denominator `1` when there
    /// is none), so a denominator several relations share can be named once.
    #[serde(skip)]
    pub numerator_text: String,
    #[serde(skip)]
    pub denominator_text: String,
    #[serde(skip)]
    pub value: RatFunc,
    /// The names of the variables `value` is indexed by (the design's, when it was eliminated).
    #[serde(skip)]
    pub variables: Vec<String>,
}

/// A block of equations solved together for its unknowns.
#[derive(Debug, Clone, Serialize)]
pub struct Block {
    pub equations: Vec<String>,
    pub unknowns: Vec<String>,
    pub linear: bool,
}

/// Whether every unknown got a closed form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RelationStatus {
    ClosedForm,
    Partial,
    None,
}

/// The unknowns eliminated.
#[derive(Debug, Clone, Serialize)]
pub struct Relations {
    pub status: RelationStatus,
    pub relations: Vec<Relation>,
    pub blocks: Vec<Block>,
    /// Denominators that must not vanish (`… != 0`).
    pub conditions: Vec<String>,
    /// Equations left once the unknowns are eliminated: conditions on the other parameters.
    pub remaining: Vec<String>,
    /// Unknowns no equation constrains (they stay symbols).
    pub free: Vec<String>,
    /// Where every elimination open to a block is degenerate at the design's values (its
    /// denominator vanishes there, 0/0): which, and what to change.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub degenerate_at_design: Vec<String>,
    #[serde(skip)]
    pub remaining_text: Vec<String>,
}

/// An equation being eliminated: its name and its polynomial (all variables).
#[derive(Debug, Clone)]
struct Eq {
    name: String,
    poly: SPoly,
}

/// The exact rational nearest a value as typed (`0.3` → 3/10), for `--set`.
fn exact(v: f64) -> Result<Q> {
    if !v.is_finite() {
        return Err(CoreError::NotFinite { name: "a set value".into(), value: v });
    }
    // Decimal digits as printed (shortest round trip), read exactly.
    let s = format!("{v:e}");
    let (mant, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let neg = mant.starts_with('-');
    let digits: String = mant.chars().filter(|c| c.is_ascii_digit()).collect();
    let frac = mant.split_once('.').map_or(0, |(_, f)| f.len() as i32);
    let n: num_bigint::BigInt = digits.parse().unwrap_or_default();
    let n = if neg { -n } else { n };
    let p = exp - frac;
    let ten = num_bigint::BigInt::from(10);
    Ok(if p >= 0 {
        Q::from_integer(n * num_traits::pow(ten, p as usize))
    } else {
        Q::new(n, num_traits::pow(ten, (-p) as usize))
    })
}

/// The numerator of `p` with `v = r.num / r.den`: Σ P_k N^k D^(d−k).
fn substitute_rat(p: &SPoly, v: usize, r: &RatFunc) -> SPoly {
    let d = p.degree_in(v);
    if d == 0 {
        return p.clone();
    }
    let n = p.vars_count();
    let mut out = SPoly::zero(n);
    for k in 0..=d {
        let pk = p.coeff_in(v, k);
        if pk.is_zero() {
            continue;
        }
        out = out.add(&pk.mul(&r.num.pow(k)).mul(&r.den.pow(d - k)));
    }
    out
}

/// Whether `p` is linear (total degree ≤ 1) in the variables `ys` and free of `others`.
fn linear_in(p: &SPoly, ys: &[usize], others: &[usize]) -> bool {
    p.terms().all(|(e, _)| ys.iter().map(|y| e[*y]).sum::<u32>() <= 1 && others.iter().all(|o| e[*o] == 0))
}

/// The determinant (Laplace expansion: blocks here are small).
fn det(m: &[Vec<SPoly>]) -> SPoly {
    let k = m.len();
    if k == 1 {
        return m[0][0].clone();
    }
    let n = m[0][0].vars_count();
    let mut out = SPoly::zero(n);
    for c in 0..k {
        if m[0][c].is_zero() {
            continue;
        }
        let minor: Vec<Vec<SPoly>> = m[1..]
            .iter()
            .map(|row| row.iter().enumerate().filter(|(j, _)| *j != c).map(|(_, x)| x.clone()).collect())
            .collect();
        let t = m[0][c].mul(&det(&minor));
        out = if c % 2 == 0 { out.add(&t) } else { out.sub(&t) };
    }
    out
}

/// Solves the square linear system `Σ_i a[j][i] y_i + b[j] = 0` by Cramer's rule over the
/// polynomials (one reduction per unknown, trying `candidates` as common factors first); `None`
/// when it is singular.
fn solve_linear(a: Vec<Vec<SPoly>>, b: Vec<SPoly>, candidates: &[SPoly]) -> Option<Vec<RatFunc>> {
    let d = det(&a);
    if d.is_zero() {
        return None;
    }
    let k = b.len();
    let mut cands: Vec<SPoly> = candidates.to_vec();
    cands.extend(a.iter().flatten().cloned());
    (0..k)
        .map(|i| {
            let mi: Vec<Vec<SPoly>> = a
                .iter()
                .zip(&b)
                .map(|(row, bj)| {
                    row.iter().enumerate().map(|(j, x)| if j == i { bj.neg() } else { x.clone() }).collect()
                })
                .collect();
            RatFunc::reduced_with(det(&mi), d.clone(), &cands)
        })
        .collect()
}

/// Combinations of `k` indices out of `items`, in order.
fn combinations(items: &[usize], k: usize) -> Vec<Vec<usize>> {
    if k == 0 {
        return vec![vec![]];
    }
    let mut out = Vec::new();
    for (i, &x) in items.iter().enumerate() {
        for mut rest in combinations(&items[i + 1..], k - 1) {
            rest.insert(0, x);
            out.push(rest);
        }
    }
    out
}

/// The largest block size searched by combinations (beyond it, the whole rest as one block).
const MAX_BLOCK: usize = 3;

/// The most work an elimination may take (term products) and its time: beyond either the closed
/// form is out of reach and the answer says so (Example 2 takes ~3 ms).
pub const WORK_BUDGET: u64 = 20_000_000;
pub const TIME_BUDGET_S: f64 = 3.0;

/// Eliminates `unknowns` from the design equations; `set` gives numbers to parameters that are
/// otherwise symbols (every parameter that is not an unknown, `g` included, is a symbol unless
/// set). An elimination that would take more than [`WORK_BUDGET`] is refused, saying so.
pub fn relations(eqs: &DesignEquations, unknowns: &[Param], set: &[(Param, f64)]) -> Result<Relations> {
    relations_at(eqs, unknowns, set, None)
}

/// [`relations`] for a design at hand (`at`: its values, in the equations' variable order): of
/// the eliminations open to each block, one whose denominator does not vanish at those values
/// (a block that reads 0/0 there, such as K[1,2]a for k1 on a pendulum with its spring on the
/// axis, is left for another); where every one does, the answer says which and what to change.
pub fn relations_at(
    eqs: &DesignEquations,
    unknowns: &[Param],
    set: &[(Param, f64)],
    at: Option<&[f64]>,
) -> Result<Relations> {
    let (out, spent) =
        crate::math::symbolic::with_budget(WORK_BUDGET, TIME_BUDGET_S, || eliminate(eqs, unknowns, set, at));
    if spent {
        return Err(CoreError::Relations(format!(
            "eliminating {} unknowns grows beyond {WORK_BUDGET} term products or {TIME_BUDGET_S} s: no closed form \
             within reach; name fewer unknowns, set more parameters to numbers, or solve numerically",
            unknowns.len()
        )));
    }
    out
}

fn eliminate(eqs: &DesignEquations, unknowns: &[Param], set: &[(Param, f64)], at: Option<&[f64]>) -> Result<Relations> {
    let names = eqs.var_names().to_vec();
    let (uvars, mut list) = equations_with_values(eqs, unknowns, set)?;
    let mut remaining_u: Vec<usize> = uvars.clone();
    let mut solved: Vec<(usize, RatFunc)> = Vec::new();
    let mut blocks: Vec<Block> = Vec::new();
    let mut denominators: Vec<SPoly> = Vec::new();
    let mut degenerate_at_design: Vec<String> = Vec::new();
    loop {
        // Equations without unknowns leave the system (conditions, or identically zero).
        let with: Vec<usize> =
            (0..list.len()).filter(|i| remaining_u.iter().any(|u| list[*i].poly.contains_var(*u))).collect();
        if with.is_empty() || remaining_u.is_empty() {
            break;
        }
        let (mut found, degenerate) = find_block(&list, &with, &remaining_u, &denominators, at);
        if found.is_none()
            && let Some((s, ys, x)) = degenerate
        {
            degenerate_at_design.push(degenerate_note(&list, (&s, &ys, &x), &uvars, &names, at));
            found = Some((s, ys, x));
        }
        let Some((s, ys, x)) = found else {
            blocks.push(Block {
                equations: with.iter().map(|i| list[*i].name.clone()).collect(),
                unknowns: remaining_u.iter().map(|u| names[*u].clone()).collect(),
                linear: false,
            });
            break;
        };
        blocks.push(Block {
            equations: s.iter().map(|i| list[*i].name.clone()).collect(),
            unknowns: ys.iter().map(|u| names[*u].clone()).collect(),
            linear: true,
        });
        let mut sorted = s.clone();
        sorted.sort_unstable_by(|a, b| b.cmp(a));
        for i in sorted {
            list.remove(i);
        }
        for (y, r) in ys.iter().zip(x) {
            substitute_solution(&mut list, *y, &r, &mut denominators);
            // Earlier solutions do not contain later unknowns (each block's coefficients are free
            // of the unknowns still to solve), so nothing else changes.
            solved.push((*y, r));
            remaining_u.retain(|u| u != y);
        }
        list.retain(|e| !e.poly.is_zero());
    }
    let nonlinear = blocks.iter().any(|b| !b.linear);
    // Unknowns that no equation holds any more are free (they stay symbols).
    let free: Vec<String> = if nonlinear {
        Vec::new()
    } else {
        remaining_u
            .iter()
            .filter(|u| !list.iter().any(|e| e.poly.contains_var(**u)))
            .map(|u| names[*u].clone())
            .collect()
    };
    // Equations without unknowns left: conditions on the other parameters.
    let remaining_eqs: Vec<&Eq> =
        list.iter().filter(|e| !remaining_u.iter().any(|u| e.poly.contains_var(*u))).collect();
    let remaining: Vec<String> =
        remaining_eqs.iter().map(|e| format!("{} = 0", e.poly.normalized().to_sympy(&names))).collect();
    let remaining_text: Vec<String> =
        remaining_eqs.iter().map(|e| format!("{}: {} = 0", e.name, e.poly.normalized().to_text(&names))).collect();
    let mut order: Vec<(usize, RatFunc)> = solved;
    order.sort_by_key(|(v, _)| uvars.iter().position(|u| u == v));
    let relations: Vec<Relation> = order.into_iter().map(|(v, r)| relation(v, r, &names)).collect();
    let mut conditions: Vec<String> = Vec::new();
    for d in denominators {
        let c = format!("{} != 0", d.to_sympy(&names));
        if !conditions.contains(&c) {
            conditions.push(c);
        }
    }
    let status = if relations.is_empty() {
        RelationStatus::None
    } else if nonlinear {
        RelationStatus::Partial
    } else {
        RelationStatus::ClosedForm
    };
    Ok(Relations { status, relations, blocks, conditions, remaining, free, degenerate_at_design, remaining_text })
}

/// The design equations as sparse polynomials with `set`'s values put in, and the unknowns'
/// variables (each once, none of them set).
fn equations_with_values(
    eqs: &DesignEquations,
    unknowns: &[Param],
    set: &[(Param, f64)],
) -> Result<(Vec<usize>, Vec<Eq>)> {
    let linkage = eqs.linkage();
    let n = eqs.var_names().len();
    if unknowns.is_empty() {
        return Err(CoreError::NoUnknowns);
    }
    let mut uvars: Vec<usize> = Vec::new();
    for u in unknowns {
        let v = linkage.require_var(*u)?;
        if uvars.contains(&v) {
            return Err(CoreError::DuplicateUnknown(u.to_string()));
        }
        uvars.push(v);
    }
    let mut list: Vec<Eq> =
        eqs.equations().iter().map(|e| Eq { name: e.name(), poly: SPoly::from_poly(&e.poly, n) }).collect();
    for (p, value) in set {
        let v = linkage.require_var(*p)?;
        if uvars.contains(&v) {
            return Err(CoreError::SetUnknown(p.to_string()));
        }
        let c = exact(*value)?;
        for e in &mut list {
            e.poly = e.poly.substitute(v, &c);
        }
    }
    list.retain(|e| !e.poly.is_zero());
    Ok((uvars, list))
}

/// An elimination found: the equations, the unknowns they are solved for, the solutions.
type Found = (Vec<usize>, Vec<usize>, Vec<RatFunc>);

/// The smallest block of equations (among `with`) linear in as many of the unknowns left as it
/// has equations, solved; and the first one found whose denominator vanishes at the design `at`
/// (kept in case no other is open).
fn find_block(
    list: &[Eq],
    with: &[usize],
    remaining_u: &[usize],
    denominators: &[SPoly],
    at: Option<&[f64]>,
) -> (Option<Found>, Option<Found>) {
    let mut degenerate: Option<Found> = None;
    let sizes: Vec<usize> = (1..=MAX_BLOCK.min(with.len())).chain([with.len()]).collect();
    for k in sizes {
        for s in combinations(with, k) {
            if crate::math::symbolic::charge_work(1 + s.len() as u64) {
                return (None, degenerate);
            }
            let ys: Vec<usize> =
                remaining_u.iter().copied().filter(|u| s.iter().any(|i| list[*i].poly.contains_var(*u))).collect();
            if ys.len() != k {
                continue;
            }
            let others: Vec<usize> = remaining_u.iter().copied().filter(|u| !ys.contains(u)).collect();
            if !s.iter().all(|i| linear_in(&list[*i].poly, &ys, &others)) {
                continue;
            }
            let a: Vec<Vec<SPoly>> =
                s.iter().map(|i| ys.iter().map(|y| list[*i].poly.coeff_in(*y, 1)).collect()).collect();
            let b: Vec<SPoly> = s
                .iter()
                .map(|i| {
                    let mut p = list[*i].poly.clone();
                    for y in &ys {
                        p = p.coeff_in(*y, 0);
                    }
                    p
                })
                .collect();
            if let Some(x) = solve_linear(a, b, denominators) {
                if at.is_some_and(|v| x.iter().any(|r| r.den.vanishes_at(v))) {
                    degenerate.get_or_insert((s, ys, x));
                    continue;
                }
                return (Some((s, ys, x)), degenerate);
            }
        }
    }
    (None, degenerate)
}

/// Why a formula is undefined at the design: its denominator vanishes there.
fn degenerate_note(
    list: &[Eq],
    (s, ys, x): (&[usize], &[usize], &[RatFunc]),
    uvars: &[usize],
    names: &[String],
    at: Option<&[f64]>,
) -> String {
    let dens: Vec<String> =
        x.iter().filter(|r| at.is_some_and(|v| r.den.vanishes_at(v))).map(|r| r.den.to_text(names)).collect();
    let mut vars: Vec<String> =
        x.iter().flat_map(|r| r.den.vars()).filter(|v| !uvars.contains(v)).map(|v| names[v].clone()).collect();
    vars.dedup();
    format!(
        "{} from {}: {} vanishes at the design's values (0/0), so the formula is undefined there; \
         change {} so that it does not vanish, or choose other unknowns",
        ys.iter().map(|u| names[*u].clone()).collect::<Vec<_>>().join(", "),
        s.iter().map(|i| list[*i].name.clone()).collect::<Vec<_>>().join(", "),
        dens.join(", "),
        if vars.is_empty() { "the known parameters".to_string() } else { vars.join(", ") }
    )
}

/// Unknown `y` replaced by its solution `r` in every equation left.
fn substitute_solution(list: &mut [Eq], y: usize, r: &RatFunc, denominators: &mut Vec<SPoly>) {
    if !r.den.is_constant() {
        denominators.push(r.den.clone());
    }
    for e in list {
        e.poly = substitute_rat(&e.poly, y, r);
        // Factors of the denominator brought in by the substitution are not conditions.
        if !r.den.is_constant() {
            while !e.poly.is_zero()
                && let Some(q) = e.poly.div_exact(&r.den)
            {
                e.poly = q;
            }
        }
    }
}

/// Variable `v`'s closed form `r`, in every notation a relation has.
fn relation(v: usize, r: RatFunc, names: &[String]) -> Relation {
    let (num, den) = (r.num.to_sympy(names), r.den.to_sympy(names));
    let expr = if den == "1" { num.clone() } else { format!("({num})/({den})") };
    let text = if den == "1" {
        format!("{} = {}", names[v], r.num.to_text(names))
    } else {
        format!("{} = ({}) / ({})", names[v], r.num.to_text(names), r.den.to_text(names))
    };
    Relation {
        unknown: names[v].clone(),
        expr,
        numerator: num,
        denominator: den,
        depends_on: r.vars().into_iter().map(|i| names[i].clone()).collect(),
        text,
        numerator_text: r.num.to_text(names),
        denominator_text: r.den.to_text(names),
        value: r,
        variables: names.to_vec(),
    }
}

impl Relation {
    /// Whether the design's value `now` of the unknown lies on this relation, whose value at
    /// the design is `value` (equal to round-off, relative).
    pub fn holds(value: f64, now: f64) -> bool {
        crate::finite::same_to_round_off(value, now)
    }

    /// The relation's value with every symbol at `values` (the design's values, by variable).
    /// An error when `values` lacks a variable the relation uses.
    pub fn value_at(&self, values: &[f64]) -> Result<f64> {
        self.value.eval(values)
    }

    /// The relation's value with each symbol it depends on looked up by name (`value_of`), so it
    /// can be evaluated on a design whose parameters are numbered differently from the one it
    /// was eliminated for; a symbol `value_of` does not know is [`CoreError::MissingSymbol`].
    pub fn value_by_name(&self, value_of: impl Fn(&str) -> Option<f64>) -> Result<f64> {
        let mut x = vec![0.0; self.variables.len()];
        for v in self.value.vars() {
            let name = self.variables.get(v).ok_or(CoreError::Arity { needed: v + 1, given: self.variables.len() })?;
            x[v] = value_of(name).ok_or_else(|| CoreError::MissingSymbol(name.clone()))?;
        }
        self.value.eval(&x)
    }
}
