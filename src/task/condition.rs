//! Ground conditions: instantiating lifted formulas under a binding, and lowering the
//! result to conjunctions of literals (splitting small disjunctions, and deriving a
//! helper fact for each large one).

use super::ground::{Axiom, Fact, FactKind};
use super::ids::{FactId, Literal};
use super::normalize::{Arg, LFormula, VarTable};
use crate::budget::Meter;

/// Marks a variable without a value in a binding.
pub(crate) const UNBOUND: u32 = u32::MAX;

/// What the grounding knows about one atom.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Status {
    /// A static atom that holds.
    StaticTrue,
    /// A static atom that does not hold.
    StaticFalse,
    /// A reachable non-static atom (its fact or store index).
    Reached(u32),
    /// A non-static atom no reachable state contains.
    Unreached,
}

/// Answers [`Status`] queries for atom keys `[pred, args...]`.
pub(crate) trait Oracle {
    fn status(&self, key: &[u32]) -> Status;
}

/// A ground condition in negation normal form.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(crate) enum GFormula {
    True,
    False,
    Lit(Literal),
    And(Vec<GFormula>),
    Or(Vec<GFormula>),
}

fn and(parts: Vec<GFormula>) -> GFormula {
    let mut out = Vec::with_capacity(parts.len());
    for p in parts {
        match p {
            GFormula::True => {}
            GFormula::False => return GFormula::False,
            GFormula::And(xs) => out.extend(xs),
            x => out.push(x),
        }
    }
    match out.len() {
        0 => GFormula::True,
        1 => out.pop().unwrap_or(GFormula::True),
        _ => GFormula::And(out),
    }
}

fn or(parts: Vec<GFormula>) -> GFormula {
    let mut out = Vec::with_capacity(parts.len());
    for p in parts {
        match p {
            GFormula::False => {}
            GFormula::True => return GFormula::True,
            GFormula::Or(xs) => out.extend(xs),
            x => out.push(x),
        }
    }
    match out.len() {
        0 => GFormula::False,
        1 => out.pop().unwrap_or(GFormula::False),
        _ => GFormula::Or(out),
    }
}

#[inline]
fn resolve(a: Arg, binding: &[u32]) -> u32 {
    match a {
        Arg::Var(v) => binding[v as usize],
        Arg::Obj(o) => o,
    }
}

/// Fills `key` with `[pred, args...]` under `binding`.
#[inline]
pub(crate) fn atom_key(pred: u32, args: &[Arg], binding: &[u32], key: &mut Vec<u32>) {
    key.clear();
    key.push(pred);
    key.extend(args.iter().map(|&a| resolve(a, binding)));
}

/// Evaluates lifted formulas under bindings against an [`Oracle`].
///
/// Quantifiers multiply the work by the size of their domains (61 nested `forall`s over
/// three objects are 3^61 cases), so every quantifier case is a tick of the [`Meter`]
/// and every ground node built is charged to it. Once the meter stops, evaluation
/// unwinds at once with a meaningless value: the caller must check the meter.
pub(crate) struct Evaluator<'a, O: Oracle> {
    pub oracle: &'a O,
    pub vars: &'a VarTable,
    meter: &'a Meter,
    key: Vec<u32>,
}

/// Bytes charged for each ground formula node built.
const NODE_BYTES: usize = std::mem::size_of::<GFormula>() + 8;

impl<'a, O: Oracle> Evaluator<'a, O> {
    pub(crate) fn new(oracle: &'a O, vars: &'a VarTable, meter: &'a Meter) -> Self {
        Evaluator {
            oracle,
            vars,
            meter,
            key: Vec::new(),
        }
    }

    /// Relaxed truth: positive atoms hold when reachable, negative non-static literals
    /// are assumed to hold, static atoms and equalities are exact.
    pub(crate) fn relaxed(&mut self, f: &LFormula, binding: &mut [u32]) -> bool {
        match f {
            LFormula::True => true,
            LFormula::False => false,
            LFormula::Atom {
                pred,
                args,
                positive,
            } => {
                atom_key(*pred, args, binding, &mut self.key);
                match self.oracle.status(&self.key) {
                    Status::StaticTrue => *positive,
                    Status::StaticFalse => !*positive,
                    Status::Reached(_) => true,
                    Status::Unreached => !*positive,
                }
            }
            LFormula::Eq { a, b, positive } => {
                (resolve(*a, binding) == resolve(*b, binding)) == *positive
            }
            LFormula::And(fs) => fs.iter().all(|g| self.relaxed(g, binding)),
            LFormula::Or(fs) => fs.iter().any(|g| self.relaxed(g, binding)),
            LFormula::Exists(vs, body) => self.quantify(vs, body, binding, true),
            LFormula::Forall(vs, body) => self.quantify(vs, body, binding, false),
        }
    }

    fn quantify(&mut self, vs: &[u32], body: &LFormula, binding: &mut [u32], any: bool) -> bool {
        let Some((&v, rest)) = vs.split_first() else {
            return self.relaxed(body, binding);
        };
        // `vars` is a shared `&'a` borrow: copying it frees `self` for the recursion.
        let vars = self.vars;
        let dom = &vars.domains[v as usize];
        let mut result = !any;
        for &o in &dom.list {
            if self.meter.tick().is_err() {
                break;
            }
            binding[v as usize] = o;
            if self.quantify(rest, body, binding, any) == any {
                result = any;
                break;
            }
        }
        binding[v as usize] = UNBOUND;
        result
    }

    /// The ground formula: static atoms and equalities evaluated, unreachable atoms false.
    pub(crate) fn build(&mut self, f: &LFormula, binding: &mut [u32]) -> GFormula {
        match f {
            LFormula::True => GFormula::True,
            LFormula::False => GFormula::False,
            LFormula::Atom {
                pred,
                args,
                positive,
            } => {
                atom_key(*pred, args, binding, &mut self.key);
                let holds = match self.oracle.status(&self.key) {
                    Status::StaticTrue => GFormula::True,
                    Status::StaticFalse | Status::Unreached => GFormula::False,
                    Status::Reached(f) => {
                        return GFormula::Lit(Literal::new(FactId(f), *positive));
                    }
                };
                match (holds, positive) {
                    (x, true) => x,
                    (GFormula::True, false) => GFormula::False,
                    (_, false) => GFormula::True,
                }
            }
            LFormula::Eq { a, b, positive } => {
                if (resolve(*a, binding) == resolve(*b, binding)) == *positive {
                    GFormula::True
                } else {
                    GFormula::False
                }
            }
            LFormula::And(fs) => {
                let mut parts = Vec::with_capacity(fs.len());
                for g in fs {
                    let x = self.build(g, binding);
                    if x == GFormula::False {
                        return x;
                    }
                    parts.push(x);
                }
                and(parts)
            }
            LFormula::Or(fs) => {
                let mut parts = Vec::with_capacity(fs.len());
                for g in fs {
                    let x = self.build(g, binding);
                    if x == GFormula::True {
                        return x;
                    }
                    parts.push(x);
                }
                or(parts)
            }
            LFormula::Exists(vs, body) => self.expand(vs, body, binding, true),
            LFormula::Forall(vs, body) => self.expand(vs, body, binding, false),
        }
    }

    fn expand(&mut self, vs: &[u32], body: &LFormula, binding: &mut [u32], any: bool) -> GFormula {
        let Some((&v, rest)) = vs.split_first() else {
            return self.build(body, binding);
        };
        // `vars` is a shared `&'a` borrow: copying it frees `self` for the recursion.
        let vars = self.vars;
        let dom = &vars.domains[v as usize];
        let mut parts = Vec::new();
        let mut short = None;
        for &o in &dom.list {
            if self.meter.charge(NODE_BYTES).is_err() {
                return GFormula::False;
            }
            binding[v as usize] = o;
            let x = self.expand(rest, body, binding, any);
            match (&x, any) {
                (GFormula::True, true) | (GFormula::False, false) => {
                    short = Some(x);
                    break;
                }
                _ => parts.push(x),
            }
        }
        binding[v as usize] = UNBOUND;
        if let Some(x) = short {
            return x;
        }
        if any {
            or(parts)
        } else {
            and(parts)
        }
    }
}

/// Largest disjunction multiplied out into separate operators or effects.
const SPLIT_LIMIT: usize = 16;

fn dnf_size(f: &GFormula) -> usize {
    match f {
        GFormula::True | GFormula::Lit(_) => 1,
        GFormula::False => 0,
        GFormula::And(xs) => xs
            .iter()
            .fold(1usize, |acc, x| acc.saturating_mul(dnf_size(x))),
        GFormula::Or(xs) => xs
            .iter()
            .fold(0usize, |acc, x| acc.saturating_add(dnf_size(x))),
    }
}

fn dnf(f: &GFormula) -> Vec<Vec<Literal>> {
    match f {
        GFormula::True => vec![Vec::new()],
        GFormula::False => Vec::new(),
        GFormula::Lit(l) => vec![vec![*l]],
        GFormula::Or(xs) => xs.iter().flat_map(dnf).collect(),
        GFormula::And(xs) => {
            let mut acc = vec![Vec::new()];
            for x in xs {
                let ds = dnf(x);
                let mut next = Vec::with_capacity(acc.len() * ds.len());
                for a in &acc {
                    for d in &ds {
                        let mut c: Vec<Literal> = a.clone();
                        c.extend(d.iter().copied());
                        next.push(c);
                    }
                }
                acc = next;
            }
            acc
        }
    }
}

/// Turns ground formulas into conjunctions of literals, creating helper derived facts
/// (numbered from `first_fact`) for disjunctions too large to split.
pub(crate) struct Lowering {
    pub first_fact: u32,
    pub facts: Vec<Fact>,
    /// Helper axioms with their layer.
    pub axioms: Vec<(u32, Axiom)>,
    pub next_aux: u32,
}

impl Lowering {
    pub(crate) fn new(first_fact: u32, next_aux: u32) -> Self {
        Lowering {
            first_fact,
            facts: Vec::new(),
            axioms: Vec::new(),
            next_aux,
        }
    }

    /// The alternatives of `f`: one conjunction per disjunct (none when `f` is false).
    /// Contradictory conjunctions are dropped, literals sorted and deduplicated.
    pub(crate) fn alternatives(&mut self, f: &GFormula, layer: u32) -> Vec<Vec<Literal>> {
        let raw = if dnf_size(f) <= SPLIT_LIMIT {
            dnf(f)
        } else {
            vec![self.conjunction(f, layer)]
        };
        let mut out: Vec<Vec<Literal>> = Vec::with_capacity(raw.len());
        for mut c in raw {
            c.sort_unstable();
            c.dedup();
            if c.windows(2).any(|w| w[0].fact() == w[1].fact()) {
                continue;
            }
            if !out.contains(&c) {
                out.push(c);
            }
        }
        out
    }

    /// One conjunction equivalent to `f`, with a helper fact per disjunction in it.
    pub(crate) fn conjunction(&mut self, f: &GFormula, layer: u32) -> Vec<Literal> {
        match f {
            GFormula::True => Vec::new(),
            GFormula::False => vec![self.helper(&[], layer)],
            GFormula::Lit(l) => vec![*l],
            GFormula::And(xs) => {
                let mut out = Vec::new();
                for x in xs {
                    out.extend(self.conjunction(x, layer));
                }
                out
            }
            GFormula::Or(xs) => vec![self.helper(xs, layer)],
        }
    }

    /// A new derived fact that holds when one of `disjuncts` holds.
    fn helper(&mut self, disjuncts: &[GFormula], layer: u32) -> Literal {
        let id = FactId(self.first_fact + self.facts.len() as u32);
        self.facts.push(Fact {
            kind: FactKind::Auxiliary(self.next_aux),
            derived: true,
        });
        self.next_aux += 1;
        for d in disjuncts {
            let body = self.conjunction(d, layer);
            self.axioms.push((layer, Axiom { head: id, body }));
        }
        Literal::pos(id)
    }
}
