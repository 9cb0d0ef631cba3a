//! Relaxed reachability: which atoms, action instances and axiom instances can
//! matter.
//!
//! Starting from the initial atoms, a fixpoint fires every action and derived-predicate
//! rule whose relaxed precondition (positive atoms reachable, negative fluent literals
//! assumed) can hold, and collects the atoms their effects make reachable. Bindings are
//! found by joins over indexed atoms, triggered by each new atom, so only instances that
//! can matter are ever built: an ALFRED problem with hundreds of objects is explored in
//! milliseconds. [`super::instantiate`] lowers what is reached to ground operators.

use std::collections::VecDeque;

use super::condition::{atom_key, Evaluator, Oracle, Status, UNBOUND};
use super::hash::{FxHashMap, FxHashSet};
use super::normalize::{lifted_dnf, Arg, LFormula, Normalized, PredKind, VarTable};
use crate::budget::Meter;

/// Bytes charged for a stored key of `n` object ids: the boxed slice, its allocation
/// header and a hash-table slot.
pub(super) fn key_bytes(n: usize) -> usize {
    48 + 4 * n
}

/// Every atom known to hold in some reachable state (static atoms included).
#[derive(Default)]
pub(super) struct AtomStore {
    pub(super) atoms: Vec<Box<[u32]>>,
    index: FxHashMap<Box<[u32]>, u32>,
    by_pred: Vec<Vec<u32>>,
    by_arg: FxHashMap<(u32, u32, u32), Vec<u32>>,
    pub(super) kinds: Vec<PredKind>,
}

impl AtomStore {
    fn insert(&mut self, key: &[u32]) -> Option<u32> {
        if self.index.contains_key(key) {
            return None;
        }
        let id = self.atoms.len() as u32;
        let boxed: Box<[u32]> = key.into();
        self.index.insert(boxed.clone(), id);
        self.by_pred[key[0] as usize].push(id);
        for (pos, &o) in key[1..].iter().enumerate() {
            self.by_arg
                .entry((key[0], pos as u32, o))
                .or_default()
                .push(id);
        }
        self.atoms.push(boxed);
        Some(id)
    }
}

impl Oracle for AtomStore {
    fn status(&self, key: &[u32]) -> Status {
        let known = self.index.get(key);
        match (self.kinds[key[0] as usize], known) {
            (PredKind::Static, Some(_)) => Status::StaticTrue,
            (PredKind::Static, None) => Status::StaticFalse,
            (_, Some(&i)) => Status::Reached(i),
            (_, None) => Status::Unreached,
        }
    }
}

#[derive(Debug, Clone, Copy)]
pub(super) enum RuleKind {
    Action(usize),
    Axiom(usize),
}

/// One disjunct of an action precondition or axiom body, joined over its atoms.
pub(super) struct Rule {
    pub(super) kind: RuleKind,
    /// Variables bound by an instance: declared parameters, then the disjunct's own.
    params: Vec<u32>,
    atoms: Vec<(u32, Vec<Arg>)>,
    pub(super) rest: LFormula,
    /// For each atom position that triggers the rule, the order to join the others.
    orders: Vec<Vec<usize>>,
}

pub(super) struct Grounder<'n> {
    norm: &'n Normalized,
    meter: &'n Meter,
    pub(super) store: AtomStore,
    pub(super) rules: Vec<Rule>,
    triggers: Vec<Vec<(usize, usize)>>,
    seen: FxHashSet<Box<[u32]>>,
    queue: VecDeque<u32>,
    /// Fired action instances: rule and the values of its params.
    pub(super) actions: Vec<(usize, Box<[u32]>)>,
    /// Fired axiom instances.
    pub(super) axiom_instances: Vec<(usize, Box<[u32]>)>,
    pending_rules: Vec<(usize, Box<[u32]>)>,
    /// (action instance, effect index, forall values) whose condition is not yet reachable.
    pending_effects: Vec<(usize, usize, Box<[u32]>)>,
}

fn vars_table(norm: &Normalized, kind: RuleKind) -> &VarTable {
    match kind {
        RuleKind::Action(a) => &norm.actions[a].vars,
        RuleKind::Axiom(a) => &norm.axioms[a].vars,
    }
}

fn join_order(atoms: &[(u32, Vec<Arg>)], first: Option<usize>, kinds: &[PredKind]) -> Vec<usize> {
    let mut bound: FxHashSet<u32> = FxHashSet::default();
    let mut order = Vec::with_capacity(atoms.len());
    let mut left: Vec<usize> = (0..atoms.len()).collect();
    if let Some(f) = first {
        left.retain(|&i| i != f);
        for a in &atoms[f].1 {
            if let Arg::Var(v) = a {
                bound.insert(*v);
            }
        }
    }
    while !left.is_empty() {
        let score = |i: usize| {
            let (p, args) = &atoms[i];
            let b = args
                .iter()
                .filter(|a| match a {
                    Arg::Var(v) => bound.contains(v),
                    Arg::Obj(_) => true,
                })
                .count();
            let stat = kinds[*p as usize] == PredKind::Static;
            (b > 0, stat, b, usize::MAX - args.len())
        };
        let best = left
            .iter()
            .copied()
            .max_by_key(|&i| score(i))
            .unwrap_or(left[0]);
        left.retain(|&i| i != best);
        for a in &atoms[best].1 {
            if let Arg::Var(v) = a {
                bound.insert(*v);
            }
        }
        order.push(best);
    }
    order
}

impl<'n> Grounder<'n> {
    pub(super) fn new(norm: &'n Normalized, meter: &'n Meter) -> Self {
        let kinds: Vec<PredKind> = norm.symbols.predicates.iter().map(|p| p.kind).collect();
        let npred = kinds.len();
        let mut rules = Vec::new();
        let mut add_rules = |kind: RuleKind, declared: &[u32], f: &LFormula| {
            for d in lifted_dnf(f) {
                let mut params = declared.to_vec();
                params.extend(d.vars.iter().copied());
                let atoms: Vec<(u32, Vec<Arg>)> = d
                    .conjuncts
                    .iter()
                    .filter_map(|c| match c {
                        LFormula::Atom {
                            pred,
                            args,
                            positive: true,
                        } => Some((*pred, args.clone())),
                        _ => None,
                    })
                    .collect();
                let mut orders = Vec::with_capacity(atoms.len());
                for i in 0..atoms.len() {
                    orders.push(join_order(&atoms, Some(i), &kinds));
                }
                rules.push(Rule {
                    kind,
                    params,
                    atoms,
                    rest: LFormula::And(d.conjuncts),
                    orders,
                });
            }
        };
        for (i, a) in norm.actions.iter().enumerate() {
            add_rules(RuleKind::Action(i), &a.params, &a.pre);
        }
        for (i, a) in norm.axioms.iter().enumerate() {
            add_rules(RuleKind::Axiom(i), &a.params, &a.body);
        }
        let mut triggers = vec![Vec::new(); npred];
        for (ri, r) in rules.iter().enumerate() {
            for (pos, (p, _)) in r.atoms.iter().enumerate() {
                triggers[*p as usize].push((ri, pos));
            }
        }
        let store = AtomStore {
            by_pred: vec![Vec::new(); npred],
            kinds,
            ..Default::default()
        };
        Grounder {
            norm,
            meter,
            store,
            rules,
            triggers,
            seen: FxHashSet::default(),
            queue: VecDeque::new(),
            actions: Vec::new(),
            axiom_instances: Vec::new(),
            pending_rules: Vec::new(),
            pending_effects: Vec::new(),
        }
    }

    fn add_atom(&mut self, key: &[u32]) {
        if let Some(id) = self.store.insert(key) {
            // Stored twice (list and index), plus one posting per argument.
            let _ = self.meter.charge(2 * key_bytes(key.len()) + 12 * key.len());
            self.queue.push_back(id);
        }
    }

    pub(super) fn run(&mut self) {
        for a in &self.norm.init {
            self.add_atom(a);
        }
        for ri in 0..self.rules.len() {
            if self.rules[ri].atoms.is_empty() {
                let mut binding =
                    vec![UNBOUND; vars_table(self.norm, self.rules[ri].kind).domains.len()];
                let mut found = Vec::new();
                self.complete(ri, &mut binding, &mut found);
                for b in found {
                    if self.meter.is_stopped() {
                        return;
                    }
                    self.try_fire(ri, b);
                }
            }
        }
        loop {
            while let Some(atom) = self.queue.pop_front() {
                if self.meter.is_stopped() {
                    return;
                }
                let pred = self.store.atoms[atom as usize][0] as usize;
                for t in 0..self.triggers[pred].len() {
                    let (ri, pos) = self.triggers[pred][t];
                    let nvars = vars_table(self.norm, self.rules[ri].kind).domains.len();
                    let mut binding = vec![UNBOUND; nvars];
                    let key = self.store.atoms[atom as usize].clone();
                    if !unify(&self.rules[ri].atoms[pos].1, &key[1..], &mut binding) {
                        continue;
                    }
                    let mut found = Vec::new();
                    let order = self.rules[ri].orders[pos].clone();
                    self.join(ri, &order, 0, &mut binding, &mut found);
                    for b in found {
                        if self.meter.is_stopped() {
                            return;
                        }
                        self.try_fire(ri, b);
                    }
                }
            }
            if !self.recheck_pending() {
                break;
            }
        }
    }

    /// Rechecks deferred rules and conditional effects; true when one fired.
    fn recheck_pending(&mut self) -> bool {
        if self.meter.is_stopped() {
            return false;
        }
        let mut progress = false;
        let pending = std::mem::take(&mut self.pending_rules);
        for (ri, b) in pending {
            let vars = vars_table(self.norm, self.rules[ri].kind);
            let mut binding = self.binding_of(ri, &b);
            if Evaluator::new(&self.store, vars, self.meter)
                .relaxed(&self.rules[ri].rest, &mut binding)
            {
                self.fire(ri, b);
                progress = true;
            } else {
                self.pending_rules.push((ri, b));
            }
        }
        let pending = std::mem::take(&mut self.pending_effects);
        for (inst, ei, vals) in pending {
            if self.try_effect(inst, ei, &vals) {
                progress = true;
            } else {
                self.pending_effects.push((inst, ei, vals));
            }
        }
        progress || !self.queue.is_empty()
    }

    pub(super) fn binding_of(&self, ri: usize, values: &[u32]) -> Vec<u32> {
        let r = &self.rules[ri];
        let mut binding = vec![UNBOUND; vars_table(self.norm, r.kind).domains.len()];
        for (&v, &o) in r.params.iter().zip(values) {
            binding[v as usize] = o;
        }
        binding
    }

    fn join(
        &self,
        ri: usize,
        order: &[usize],
        depth: usize,
        binding: &mut Vec<u32>,
        out: &mut Vec<Box<[u32]>>,
    ) {
        let r = &self.rules[ri];
        let Some(&ai) = order.get(depth) else {
            self.complete(ri, binding, out);
            return;
        };
        let (pred, args) = &r.atoms[ai];
        // Candidates: through the first bound argument's index, else all atoms of pred.
        let mut cands: &[u32] = &self.store.by_pred[*pred as usize];
        for (pos, a) in args.iter().enumerate() {
            let o = match a {
                Arg::Obj(o) => *o,
                Arg::Var(v) if binding[*v as usize] != UNBOUND => binding[*v as usize],
                _ => continue,
            };
            match self.store.by_arg.get(&(*pred, pos as u32, o)) {
                Some(l) => cands = l,
                None => return,
            }
            break;
        }
        let mut newly: Vec<u32> = Vec::with_capacity(args.len());
        for &c in cands {
            if self.meter.tick().is_err() {
                return;
            }
            let key = &self.store.atoms[c as usize];
            newly.clear();
            let mut ok = true;
            for (a, &o) in args.iter().zip(&key[1..]) {
                match a {
                    Arg::Obj(x) => {
                        if *x != o {
                            ok = false;
                            break;
                        }
                    }
                    Arg::Var(v) => {
                        let b = binding[*v as usize];
                        if b == UNBOUND {
                            binding[*v as usize] = o;
                            newly.push(*v);
                        } else if b != o {
                            ok = false;
                            break;
                        }
                    }
                }
            }
            if ok {
                self.join(ri, order, depth + 1, binding, out);
            }
            for &v in &newly {
                binding[v as usize] = UNBOUND;
            }
        }
    }

    /// Enumerates values for params the atoms left unbound and checks types.
    fn complete(&self, ri: usize, binding: &mut Vec<u32>, out: &mut Vec<Box<[u32]>>) {
        let r = &self.rules[ri];
        let vars = vars_table(self.norm, r.kind);
        for &v in &r.params {
            let b = binding[v as usize];
            if b != UNBOUND && !vars.domains[v as usize].member[b as usize] {
                return;
            }
        }
        let free: Vec<u32> = r
            .params
            .iter()
            .copied()
            .filter(|&v| binding[v as usize] == UNBOUND)
            .collect();
        let meter = self.meter;
        enumerate(&free, vars, binding, meter, &mut |b| {
            // Held until fired, then kept as an instance and in the seen set.
            if meter.charge(3 * key_bytes(r.params.len())).is_ok() {
                out.push(r.params.iter().map(|&v| b[v as usize]).collect());
            }
        });
    }

    fn try_fire(&mut self, ri: usize, values: Box<[u32]>) {
        let mut key = Vec::with_capacity(values.len() + 1);
        key.push(ri as u32);
        key.extend_from_slice(&values);
        if self.meter.tick().is_err() || !self.seen.insert(key.into_boxed_slice()) {
            return;
        }
        let vars = vars_table(self.norm, self.rules[ri].kind);
        let mut binding = self.binding_of(ri, &values);
        if Evaluator::new(&self.store, vars, self.meter).relaxed(&self.rules[ri].rest, &mut binding)
        {
            self.fire(ri, values);
        } else {
            self.pending_rules.push((ri, values));
        }
    }

    fn fire(&mut self, ri: usize, values: Box<[u32]>) {
        match self.rules[ri].kind {
            RuleKind::Axiom(ax) => {
                let a = &self.norm.axioms[ax];
                let binding = self.binding_of(ri, &values);
                let mut key = Vec::new();
                let args: Vec<Arg> = a.params.iter().map(|&v| Arg::Var(v)).collect();
                atom_key(a.pred, &args, &binding, &mut key);
                self.axiom_instances.push((ri, values));
                self.add_atom(&key);
            }
            RuleKind::Action(ai) => {
                let inst = self.actions.len();
                self.actions.push((ri, values));
                let action = &self.norm.actions[ai];
                for (ei, e) in action.effects.iter().enumerate() {
                    if !e.add {
                        continue;
                    }
                    let mut binding = self.binding_of(ri, &self.actions[inst].1);
                    let mut combos = Vec::new();
                    let meter = self.meter;
                    enumerate(&e.vars, &action.vars, &mut binding, meter, &mut |b| {
                        if meter.charge(key_bytes(e.vars.len())).is_ok() {
                            combos.push(
                                e.vars
                                    .iter()
                                    .map(|&v| b[v as usize])
                                    .collect::<Box<[u32]>>(),
                            );
                        }
                    });
                    for vals in combos {
                        if !self.try_effect(inst, ei, &vals) {
                            self.pending_effects.push((inst, ei, vals));
                        }
                    }
                }
            }
        }
    }

    /// Adds the atom of one add effect when its condition is reachable.
    fn try_effect(&mut self, inst: usize, ei: usize, vals: &[u32]) -> bool {
        let (ri, ref values) = self.actions[inst];
        let RuleKind::Action(ai) = self.rules[ri].kind else {
            return false;
        };
        let action = &self.norm.actions[ai];
        let e = &action.effects[ei];
        let mut binding = self.binding_of(ri, values);
        for (&v, &o) in e.vars.iter().zip(vals) {
            binding[v as usize] = o;
        }
        if !Evaluator::new(&self.store, &action.vars, self.meter).relaxed(&e.cond, &mut binding) {
            return false;
        }
        let mut key = Vec::new();
        atom_key(e.pred, &e.args, &binding, &mut key);
        self.add_atom(&key);
        true
    }
}

fn unify(args: &[Arg], objs: &[u32], binding: &mut [u32]) -> bool {
    for (a, &o) in args.iter().zip(objs) {
        match a {
            Arg::Obj(x) => {
                if *x != o {
                    return false;
                }
            }
            Arg::Var(v) => {
                let b = binding[*v as usize];
                if b == UNBOUND {
                    binding[*v as usize] = o;
                } else if b != o {
                    return false;
                }
            }
        }
    }
    true
}

/// Calls `f` for every assignment of `vars` over their domains, until `meter` stops
/// (an action with 30 parameters over 50 objects has 50^30 of them).
pub(super) fn enumerate(
    vars: &[u32],
    table: &VarTable,
    binding: &mut Vec<u32>,
    meter: &Meter,
    f: &mut dyn FnMut(&[u32]),
) {
    let Some((&v, rest)) = vars.split_first() else {
        f(binding);
        return;
    };
    let dom = &table.domains[v as usize];
    for &o in &dom.list {
        if meter.tick().is_err() {
            break;
        }
        binding[v as usize] = o;
        enumerate(rest, table, binding, meter, f);
    }
    binding[v as usize] = UNBOUND;
}
