//! Instantiation: the instances relaxed reachability found become ground operators and
//! axioms over dense fact ids, with static atoms compiled away, action costs evaluated
//! and the successor index built.

use super::axioms;
use super::condition::{atom_key, Evaluator, Lowering, Oracle, Status};
use super::cost::action_cost;
use super::ground::{Axiom, CondEffect, Core, Fact, FactKind, Operator};
use super::hash::{FxHashMap, FxHashSet};
use super::ids::{FactId, OpId};
use super::normalize::{Arg, LNum, Normalized, PredKind};
use super::reach::{enumerate, key_bytes, AtomStore, Grounder, RuleKind};
use super::state::State;
use super::Error;
use crate::budget::Meter;

/// The store with atoms renumbered as facts (after the fixpoint).
struct FactOracle<'a> {
    store: &'a AtomStore,
    fact_of_atom: &'a [u32],
}

impl Oracle for FactOracle<'_> {
    fn status(&self, key: &[u32]) -> Status {
        match self.store.status(key) {
            Status::Reached(i) => Status::Reached(self.fact_of_atom[i as usize]),
            s => s,
        }
    }
}

fn eval_num(e: &LNum, binding: &[u32], values: &FxHashMap<(String, Vec<u32>), f64>) -> Option<f64> {
    Some(match e {
        LNum::Number(x) => *x,
        LNum::Function(f, args) => {
            let objs: Vec<u32> = args
                .iter()
                .map(|a| match a {
                    Arg::Var(v) => binding[*v as usize],
                    Arg::Obj(o) => *o,
                })
                .collect();
            *values.get(&(f.clone(), objs))?
        }
        LNum::Binary(op, a, b) => {
            let (a, b) = (eval_num(a, binding, values)?, eval_num(b, binding, values)?);
            match op {
                crate::pddl::ast::BinaryOp::Add => a + b,
                crate::pddl::ast::BinaryOp::Sub => a - b,
                crate::pddl::ast::BinaryOp::Mul => a * b,
                crate::pddl::ast::BinaryOp::Div => a / b,
            }
        }
        LNum::Negate(a) => -eval_num(a, binding, values)?,
    })
}

/// Grounds a normalised task into the shared core (without goal), charging the work to
/// `meter`; [`Error::Stopped`] when it runs out.
pub(crate) fn instantiate(norm: Normalized, meter: &Meter) -> Result<Core, Error> {
    let strata = axioms::stratify(&norm)?;
    let mut g = Grounder::new(&norm, meter);
    g.run();
    meter.result()?;
    log::debug!(
        "grounding: {} atoms, {} action instances, {} axiom instances",
        g.store.atoms.len(),
        g.actions.len(),
        g.axiom_instances.len()
    );

    // Facts: every reachable non-static atom, in discovery order.
    let mut facts = Vec::new();
    let mut fact_index: FxHashMap<Box<[u32]>, FactId> = FxHashMap::default();
    let mut static_atoms: FxHashSet<Box<[u32]>> = FxHashSet::default();
    let mut fact_of_atom = vec![u32::MAX; g.store.atoms.len()];
    for (i, key) in g.store.atoms.iter().enumerate() {
        let kind = g.store.kinds[key[0] as usize];
        if kind == PredKind::Static {
            static_atoms.insert(key.clone());
            continue;
        }
        let id = FactId(facts.len() as u32);
        fact_of_atom[i] = id.0;
        fact_index.insert(key.clone(), id);
        facts.push(Fact {
            kind: FactKind::Atom {
                predicate: key[0],
                args: key[1..].into(),
            },
            derived: kind == PredKind::Derived,
        });
    }
    let oracle = FactOracle {
        store: &g.store,
        fact_of_atom: &fact_of_atom,
    };
    let top_layer = strata.iter().copied().max().map_or(0, |m| m + 1);
    let mut lowering = Lowering::new(facts.len() as u32, 0);
    let use_costs = norm.metric_function.is_some();

    let mut operators = Vec::with_capacity(g.actions.len());
    let mut op_seen: FxHashSet<Operator> = FxHashSet::default();
    let mut key = Vec::new();
    for (ri, values) in &g.actions {
        let r = &g.rules[*ri];
        let RuleKind::Action(ai) = r.kind else {
            continue;
        };
        let action = &norm.actions[ai];
        meter.result()?;
        let mut binding = g.binding_of(*ri, values);
        let mut ev = Evaluator::new(&oracle, &action.vars, meter);
        let pre = ev.build(&r.rest, &mut binding);
        meter.result()?;
        let alternatives = lowering.alternatives(&pre, top_layer);
        if alternatives.is_empty() {
            continue;
        }
        let cost = match (&action.cost, use_costs) {
            (Some(c), true) => match eval_num(c, &binding, &norm.function_values) {
                // Costs are exact integers or refused: an optimal search must be optimal
                // for the costs the task states, never for rounded ones.
                Some(x) => action_cost(x).map_err(|e| {
                    let args = action
                        .params
                        .iter()
                        .map(|&v| norm.symbols.objects[binding[v as usize] as usize].original())
                        .collect::<Vec<_>>()
                        .join(" ");
                    let sep = if args.is_empty() { "" } else { " " };
                    Error::Unsupported(format!(
                        "action cost of `({}{sep}{args})`: {e}",
                        norm.symbols.actions[ai]
                    ))
                })?,
                None => {
                    log::debug!(
                        "dropping an instance of `{}`: undefined cost",
                        norm.symbols.actions[ai]
                    );
                    continue;
                }
            },
            (None, true) => 0,
            (_, false) => 1,
        };
        let mut add = Vec::new();
        let mut del = Vec::new();
        let mut cond = Vec::new();
        for e in &action.effects {
            let mut combos: Vec<Vec<u32>> = Vec::new();
            enumerate(&e.vars, &action.vars, &mut binding, meter, &mut |b| {
                if meter.charge(key_bytes(b.len())).is_ok() {
                    combos.push(b.to_vec())
                }
            });
            for mut b in combos {
                atom_key(e.pred, &e.args, &b, &mut key);
                let Status::Reached(f) = oracle.status(&key) else {
                    continue;
                };
                let c = ev.build(&e.cond, &mut b);
                for alt in lowering.alternatives(&c, top_layer) {
                    if alt.is_empty() {
                        if e.add {
                            add.push(FactId(f));
                        } else {
                            del.push(FactId(f));
                        }
                    } else {
                        cond.push(CondEffect {
                            cond: alt,
                            fact: FactId(f),
                            add: e.add,
                        });
                    }
                }
            }
        }
        add.sort_unstable();
        add.dedup();
        del.sort_unstable();
        del.dedup();
        del.retain(|f| add.binary_search(f).is_err());
        cond.retain(|c| !(c.add && add.binary_search(&c.fact).is_ok()));
        cond.sort_by(|a, b| (a.fact, a.add, &a.cond).cmp(&(b.fact, b.add, &b.cond)));
        cond.dedup();
        let args: Box<[u32]> = action.params.iter().map(|&v| binding[v as usize]).collect();
        for pre in alternatives {
            let op = Operator {
                schema: ai as u32,
                args: args.clone(),
                pre,
                add: add.clone(),
                del: del.clone(),
                cond: cond.clone(),
                cost,
            };
            if op.add.is_empty() && op.del.is_empty() && op.cond.is_empty() {
                // An operator without effects never helps a plan.
                continue;
            }
            let bytes = 2
                * (std::mem::size_of::<Operator>()
                    + 4 * (op.args.len() + op.pre.len() + op.add.len() + op.del.len())
                    + op.cond.iter().map(|c| 48 + 4 * c.cond.len()).sum::<usize>());
            meter.charge(bytes)?;
            if op_seen.insert(op.clone()) {
                operators.push(op);
            }
        }
    }

    let mut axioms_out: Vec<(u32, Axiom)> = Vec::new();
    for (ri, values) in &g.axiom_instances {
        let r = &g.rules[*ri];
        let RuleKind::Axiom(ax) = r.kind else {
            continue;
        };
        let a = &norm.axioms[ax];
        let mut binding = g.binding_of(*ri, values);
        let args: Vec<Arg> = a.params.iter().map(|&v| Arg::Var(v)).collect();
        atom_key(a.pred, &args, &binding, &mut key);
        let Status::Reached(head) = oracle.status(&key) else {
            continue;
        };
        meter.result()?;
        let layer = strata[a.pred as usize];
        let mut ev = Evaluator::new(&oracle, &a.vars, meter);
        let body = ev.build(&r.rest, &mut binding);
        meter.result()?;
        for alt in lowering.alternatives(&body, layer) {
            meter.charge(std::mem::size_of::<Axiom>() + 4 * alt.len())?;
            axioms_out.push((
                layer,
                Axiom {
                    head: FactId(head),
                    body: alt,
                },
            ));
        }
    }
    facts.append(&mut lowering.facts);
    axioms_out.append(&mut lowering.axioms);
    axioms_out.sort_by_key(|(l, _)| *l);
    axioms_out.dedup();
    let mut layers: Vec<(u32, u32)> = Vec::new();
    let mut axioms_sorted = Vec::with_capacity(axioms_out.len());
    let mut cur_layer = None;
    for (l, a) in axioms_out {
        if cur_layer != Some(l) {
            layers.push((axioms_sorted.len() as u32, axioms_sorted.len() as u32));
            cur_layer = Some(l);
        }
        axioms_sorted.push(a);
        if let Some(last) = layers.last_mut() {
            last.1 = axioms_sorted.len() as u32;
        }
    }

    let mut init = State::empty(facts.len());
    for a in &norm.init {
        if let Some(&f) = fact_index.get(&a[..]) {
            init.insert(f);
        }
    }

    // Successor generation index: each operator under its rarest positive precondition.
    let mut count = vec![0u32; facts.len()];
    for o in &operators {
        for l in &o.pre {
            if l.is_positive() {
                count[l.fact().index()] += 1;
            }
        }
    }
    let mut ops_by_fact = vec![Vec::new(); facts.len()];
    let mut free_ops = Vec::new();
    for (i, o) in operators.iter().enumerate() {
        match o
            .pre
            .iter()
            .filter(|l| l.is_positive())
            .min_by_key(|l| count[l.fact().index()])
        {
            Some(l) => ops_by_fact[l.fact().index()].push(OpId(i as u32)),
            None => free_ops.push(OpId(i as u32)),
        }
    }

    Ok(Core {
        symbols: norm.symbols,
        static_atoms,
        fact_index,
        facts,
        operators,
        axioms: axioms_sorted,
        layers,
        unit_cost: !use_costs,
        ops_by_fact,
        free_ops,
        init,
        changed: std::sync::OnceLock::new(),
        makers: std::sync::OnceLock::new(),
        derived: std::sync::Mutex::new(Vec::new()),
    })
}
