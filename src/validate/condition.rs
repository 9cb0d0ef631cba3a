//! Compiled conditions: evaluation on a [`State`], and the explanation of why one is false.
//!
//! Variables are slots of an environment (`&mut [u32]` of object ids): an action's
//! parameters first, then one slot per quantified variable, by nesting depth.
//!
//! Sub-conditions are shared (`Arc`): a quantifier keeps its body for printing and the
//! same parts, not copies, in its stages, so nested quantifiers compile in linear space
//! (copying them made 61 nested `forall`s take 2^61 nodes).

use std::sync::Arc;

use super::state::State;
use crate::pddl::ast::Name;

/// Object and predicate names, for printing ground conditions.
#[derive(Debug, Clone, Default)]
pub(crate) struct Symbols {
    pub objects: Vec<Name>,
    pub predicates: Vec<Name>,
    pub functions: Vec<Name>,
}

/// An argument: a variable slot or an object.
#[derive(Debug, Clone)]
pub(crate) enum Arg {
    Var(usize, Name),
    Obj(u32),
}

impl Arg {
    fn value(&self, env: &[u32]) -> u32 {
        match self {
            Arg::Var(slot, _) => env[*slot],
            Arg::Obj(o) => *o,
        }
    }

    pub fn print(&self, env: &[u32], bound: usize, syms: &Symbols) -> String {
        match self {
            Arg::Var(slot, _) if *slot < bound => syms.objects[env[*slot] as usize].to_string(),
            Arg::Var(_, name) => format!("?{name}"),
            Arg::Obj(o) => syms.objects[*o as usize].to_string(),
        }
    }
}

/// A quantified (or schema) variable with the objects it ranges over.
#[derive(Debug, Clone)]
pub(crate) struct QVar {
    pub name: Name,
    /// The written type, for printing (`block`, `(either a b)`, empty when untyped).
    pub ty: String,
    /// The objects of that type, sorted.
    pub domain: Vec<u32>,
}

/// A condition over slots.
#[derive(Debug, Clone)]
pub(crate) enum Cond {
    Atom {
        pred: u32,
        args: Vec<Arg>,
        derived: bool,
    },
    Eq(Arg, Arg),
    Not(Arc<Cond>),
    And(Vec<Arc<Cond>>),
    Or(Vec<Arc<Cond>>),
    Imply(Arc<Cond>, Arc<Cond>),
    /// `stages[k]` holds the conjuncts whose variables are bound once the first `k`
    /// quantified variables are: they are checked as early as possible (`body` is kept
    /// for printing and explanations).
    Exists {
        base: usize,
        vars: Vec<QVar>,
        body: Arc<Cond>,
        stages: Vec<Vec<Arc<Cond>>>,
    },
    /// Like `Exists`, with the disjuncts of the body in `stages`.
    Forall {
        base: usize,
        vars: Vec<QVar>,
        body: Arc<Cond>,
        stages: Vec<Vec<Arc<Cond>>>,
    },
}

/// Splits `parts` (conjuncts or disjuncts over slots `base..base + n`) into `n + 1`
/// stages by the last quantified slot each one reads.
pub(crate) fn stage(parts: Vec<Arc<Cond>>, base: usize, n: usize) -> Vec<Vec<Arc<Cond>>> {
    let mut stages = vec![Vec::new(); n + 1];
    for part in parts {
        let k = part
            .max_slot_below(base + n)
            .filter(|&s| s >= base)
            .map_or(0, |s| s - base + 1);
        stages[k].push(part);
    }
    stages
}

/// Searches bindings of `vars` (slots `base + k..`) for which every condition of the
/// remaining `stages` holds (`all`) or every one is false (`!all`), calling `full` on
/// each complete binding; stops and returns true when `full` does.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve_stages(
    base: usize,
    vars: &[QVar],
    stages: &[Vec<Arc<Cond>>],
    k: usize,
    all: bool,
    state: &State,
    env: &mut [u32],
    full: &mut dyn FnMut(&mut [u32]) -> bool,
) -> bool {
    for c in &stages[k] {
        if c.holds(state, env) != all {
            return false;
        }
    }
    if k == vars.len() {
        return full(env);
    }
    for &o in &vars[k].domain {
        env[base + k] = o;
        if solve_stages(base, vars, stages, k + 1, all, state, env, full) {
            return true;
        }
    }
    false
}

/// Calls `f` with the ground key `[symbol, args...]` of an atom, without allocating for
/// the usual small arities.
pub(crate) fn with_key<R>(
    symbol: u32,
    args: &[Arg],
    env: &[u32],
    f: impl FnOnce(&[u32]) -> R,
) -> R {
    const SMALL: usize = 8;
    if args.len() < SMALL {
        let mut buf = [0u32; SMALL];
        buf[0] = symbol;
        for (slot, a) in buf[1..].iter_mut().zip(args) {
            *slot = a.value(env);
        }
        f(&buf[..=args.len()])
    } else {
        let key: Vec<u32> = std::iter::once(symbol)
            .chain(args.iter().map(|a| a.value(env)))
            .collect();
        f(&key)
    }
}

/// Binds `vars` (slots `base..`) in turn to every combination of objects and returns
/// true as soon as `found` does, leaving that binding in `env`.
pub(crate) fn find_binding(
    base: usize,
    vars: &[QVar],
    env: &mut [u32],
    found: &mut dyn FnMut(&mut [u32]) -> bool,
) -> bool {
    let Some((first, rest)) = vars.split_first() else {
        return found(env);
    };
    for &o in &first.domain {
        env[base] = o;
        if find_binding(base + 1, rest, env, found) {
            return true;
        }
    }
    false
}

impl Cond {
    /// The always-true condition.
    pub fn truth() -> Cond {
        Cond::And(Vec::new())
    }

    /// Whether the condition holds in `state` under the bindings in `env`.
    pub fn holds(&self, state: &State, env: &mut [u32]) -> bool {
        match self {
            Cond::Atom {
                pred,
                args,
                derived,
            } => with_key(*pred, args, env, |k| state.holds_key(k, *derived)),
            Cond::Eq(a, b) => a.value(env) == b.value(env),
            Cond::Not(c) => !c.holds(state, env),
            Cond::And(cs) => {
                for c in cs {
                    if !c.holds(state, env) {
                        return false;
                    }
                }
                true
            }
            Cond::Or(cs) => {
                for c in cs {
                    if c.holds(state, env) {
                        return true;
                    }
                }
                false
            }
            Cond::Imply(a, b) => !a.holds(state, env) || b.holds(state, env),
            Cond::Exists {
                base, vars, stages, ..
            } => solve_stages(*base, vars, stages, 0, true, state, env, &mut |_| true),
            Cond::Forall {
                base, vars, stages, ..
            } => !solve_stages(*base, vars, stages, 0, false, state, env, &mut |_| true),
        }
    }

    /// `None` when the condition holds; otherwise the smallest false part, ground with
    /// the bindings in force (`bound` = how many slots of `env` are bound).
    pub fn explain(
        &self,
        state: &State,
        env: &mut [u32],
        bound: usize,
        syms: &Symbols,
    ) -> Option<String> {
        match self {
            Cond::And(cs) => {
                for c in cs {
                    if let Some(why) = c.explain(state, env, bound, syms) {
                        return Some(why);
                    }
                }
                None
            }
            Cond::Imply(a, b) => {
                if a.holds(state, env) {
                    b.explain(state, env, bound, syms)
                } else {
                    None
                }
            }
            Cond::Forall {
                base,
                vars,
                body,
                stages,
            } => {
                let found = solve_stages(*base, vars, stages, 0, false, state, env, &mut |_| true);
                if found {
                    body.explain(state, env, base + vars.len(), syms)
                } else {
                    None
                }
            }
            _ => {
                if self.holds(state, env) {
                    None
                } else {
                    Some(self.print(env, bound, syms))
                }
            }
        }
    }

    /// PDDL text of the condition, with bound slots replaced by their objects.
    pub fn print(&self, env: &[u32], bound: usize, syms: &Symbols) -> String {
        let list = |head: &str, cs: &[Arc<Cond>]| {
            let mut s = format!("({head}");
            for c in cs {
                s.push(' ');
                s.push_str(&c.print(env, bound, syms));
            }
            s.push(')');
            s
        };
        match self {
            Cond::Atom { pred, args, .. } => {
                let mut s = format!("({}", syms.predicates[*pred as usize]);
                for a in args {
                    s.push(' ');
                    s.push_str(&a.print(env, bound, syms));
                }
                s.push(')');
                s
            }
            Cond::Eq(a, b) => format!(
                "(= {} {})",
                a.print(env, bound, syms),
                b.print(env, bound, syms)
            ),
            Cond::Not(c) => format!("(not {})", c.print(env, bound, syms)),
            Cond::And(cs) => list("and", cs),
            Cond::Or(cs) => list("or", cs),
            Cond::Imply(a, b) => format!(
                "(imply {} {})",
                a.print(env, bound, syms),
                b.print(env, bound, syms)
            ),
            Cond::Exists {
                vars, body, base, ..
            }
            | Cond::Forall {
                vars, body, base, ..
            } => {
                let head = if matches!(self, Cond::Exists { .. }) {
                    "exists"
                } else {
                    "forall"
                };
                // Inside the quantifier its own slots print as variables.
                let inner = (*base).min(bound);
                let params: Vec<String> = vars
                    .iter()
                    .map(|v| {
                        if v.ty.is_empty() {
                            format!("?{}", v.name)
                        } else {
                            format!("?{} - {}", v.name, v.ty)
                        }
                    })
                    .collect();
                format!(
                    "({head} ({}) {})",
                    params.join(" "),
                    body.print(env, inner, syms)
                )
            }
        }
    }

    /// The highest variable slot below `limit` the condition reads, if any.
    pub fn max_slot_below(&self, limit: usize) -> Option<usize> {
        let arg = |a: &Arg| match a {
            Arg::Var(s, _) if *s < limit => Some(*s),
            _ => None,
        };
        match self {
            Cond::Atom { args, .. } => args.iter().filter_map(arg).max(),
            Cond::Eq(a, b) => arg(a).max(arg(b)),
            Cond::Not(c) => c.max_slot_below(limit),
            Cond::And(cs) | Cond::Or(cs) => cs.iter().filter_map(|c| c.max_slot_below(limit)).max(),
            Cond::Imply(a, b) => a.max_slot_below(limit).max(b.max_slot_below(limit)),
            Cond::Exists { body, .. } | Cond::Forall { body, .. } => body.max_slot_below(limit),
        }
    }

    /// An upper bound on the cases one evaluation may visit: each quantifier multiplies
    /// its body's by the number of bindings of its variables. Saturates at `f64::MAX`.
    pub fn cases(&self) -> f64 {
        match self {
            Cond::Atom { .. } | Cond::Eq(..) => 1.0,
            Cond::Not(c) => c.cases(),
            Cond::And(cs) | Cond::Or(cs) => cs.iter().map(|c| c.cases()).sum(),
            Cond::Imply(a, b) => a.cases() + b.cases(),
            Cond::Exists { vars, body, .. } | Cond::Forall { vars, body, .. } => {
                let bindings: f64 = vars.iter().map(|v| v.domain.len() as f64).product();
                (bindings * (1.0 + body.cases())).min(f64::MAX)
            }
        }
    }

    /// Calls `f(predicate, positive)` for every atom, with its polarity.
    pub fn visit_atoms(&self, positive: bool, f: &mut dyn FnMut(u32, bool)) {
        match self {
            Cond::Atom { pred, .. } => f(*pred, positive),
            Cond::Eq(..) => {}
            Cond::Not(c) => c.visit_atoms(!positive, f),
            Cond::And(cs) | Cond::Or(cs) => cs.iter().for_each(|c| c.visit_atoms(positive, f)),
            Cond::Imply(a, b) => {
                a.visit_atoms(!positive, f);
                b.visit_atoms(positive, f);
            }
            Cond::Exists { body, .. } | Cond::Forall { body, .. } => body.visit_atoms(positive, f),
        }
    }
}
