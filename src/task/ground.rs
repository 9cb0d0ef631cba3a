//! The ground task: facts, operators, axioms, the initial state and the goal.
//!
//! A [`Task`] is cheap to clone and to re-target: the grounding (facts, operators,
//! axioms and symbol tables) sits behind an `Arc`, while the goal and the initial state
//! belong to the view. [`Task::with_goal`] and [`Task::with_initial_atoms`] make new
//! views over the same grounding without grounding again.

use std::sync::{Arc, OnceLock};

use super::hash::{FxHashMap, FxHashSet};
use super::ids::{AxiomId, FactId, Literal, OpId};
use super::normalize::{PredKind, Symbols};
use super::state::{self, State};
use super::Error;
use crate::pddl::ast::{self, Name, PlanStep};

/// What a fact stands for.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum FactKind {
    /// A ground atom of a predicate (fluent or derived).
    Atom {
        /// Predicate id (see [`Task::predicate_name`]).
        predicate: u32,
        /// Object ids (see [`Task::object_name`]).
        args: Box<[u32]>,
    },
    /// A helper fact derived from a disjunctive or existential condition (a goal, or a
    /// precondition too large to split).
    Auxiliary(u32),
}

/// A ground fact.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Fact {
    /// What it stands for.
    pub kind: FactKind,
    /// True for facts computed by axioms rather than set by operators.
    pub derived: bool,
}

/// A conditional effect: when every literal of `cond` holds before the operator, the
/// fact is added (or deleted).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct CondEffect {
    /// The condition, evaluated in the state the operator is applied in.
    pub cond: Vec<Literal>,
    /// The fact changed.
    pub fact: FactId,
    /// Added (true) or deleted (false).
    pub add: bool,
}

/// A ground operator (an action schema with its arguments bound).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Operator {
    /// Action schema id (see [`Task::action_name`]).
    pub schema: u32,
    /// The action's arguments (object ids).
    pub args: Box<[u32]>,
    /// Precondition literals.
    pub pre: Vec<Literal>,
    /// Unconditional add effects.
    pub add: Vec<FactId>,
    /// Unconditional delete effects (never also in `add`).
    pub del: Vec<FactId>,
    /// Conditional effects.
    pub cond: Vec<CondEffect>,
    /// Cost under the task's metric (1 without a metric); at most
    /// [`MAX_ACTION_COST`](super::cost::MAX_ACTION_COST).
    pub cost: super::Cost,
}

/// A ground axiom: `head` is derived when every body literal holds.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Axiom {
    /// The derived fact.
    pub head: FactId,
    /// The body literals.
    pub body: Vec<Literal>,
}

/// The grounding shared by every view of a task.
#[derive(Debug)]
pub(crate) struct Core {
    pub symbols: Symbols,
    /// Static atoms (`[pred, args...]`) true in every state.
    pub static_atoms: FxHashSet<Box<[u32]>>,
    /// Non-static atoms (`[pred, args...]`) that the grounding can reach.
    pub fact_index: FxHashMap<Box<[u32]>, FactId>,
    pub facts: Vec<Fact>,
    pub operators: Vec<Operator>,
    /// Axioms ordered by layer; `layers[i]` is the range of layer i.
    pub axioms: Vec<Axiom>,
    pub layers: Vec<(u32, u32)>,
    pub unit_cost: bool,
    /// Operators by their most selective positive precondition fact; the rest in `free_ops`.
    pub ops_by_fact: Vec<Vec<OpId>>,
    pub free_ops: Vec<OpId>,
    pub init: State,
    /// Facts some operator adds or deletes (a bitset), computed on first use.
    pub changed: OnceLock<Vec<u64>>,
    /// Operators that may make each literal true (`task::mutex`), computed on first use.
    pub makers: OnceLock<Vec<Vec<OpId>>>,
    /// What modules above this one derive from the grounding alone, computed once and
    /// shared by every view (see [`Task::shared_by_views`]).
    pub derived: std::sync::Mutex<Vec<(&'static str, Arc<dyn std::any::Any + Send + Sync>)>>,
}

/// What the grounding says of a ground atom before any search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtomStatus {
    /// No operator changes the atom: it has this value in every reachable state (a
    /// static atom, an atom no reachable state contains, or one only the initial state
    /// sets).
    Rigid(bool),
    /// Some operator adds or deletes it, or axioms derive it.
    Fluent,
}

impl Core {
    /// The facts some operator adds or deletes, as a bitset over the core's facts.
    fn changed(&self) -> &[u64] {
        self.changed.get_or_init(|| {
            let mut bits = vec![0u64; self.facts.len().div_ceil(64)];
            for op in &self.operators {
                for &f in op.add.iter().chain(&op.del) {
                    state::set(&mut bits, f);
                }
                for e in &op.cond {
                    state::set(&mut bits, e.fact);
                }
            }
            bits
        })
    }
}

/// A ground planning task: one grounding plus a goal and an initial state.
///
/// Build it with [`Task::ground`]; make subgoal views with [`Task::with_goal`] and
/// chained states with [`Task::with_initial_atoms`].
#[derive(Debug, Clone)]
pub struct Task {
    pub(crate) core: Arc<Core>,
    /// Facts added by this view (goal helpers), after the core's facts.
    extra_facts: Arc<Vec<Fact>>,
    /// Axioms of this view's goal helpers: one layer after the core's.
    goal_axioms: Arc<Vec<Axiom>>,
    goal: Arc<Vec<Literal>>,
    init: State,
    derived_mask: Arc<Vec<u64>>,
}

impl Task {
    pub(crate) fn from_core(core: Core) -> Self {
        let init = core.init.clone();
        let mut t = Task {
            core: Arc::new(core),
            extra_facts: Arc::new(Vec::new()),
            goal_axioms: Arc::new(Vec::new()),
            goal: Arc::new(Vec::new()),
            init,
            derived_mask: Arc::new(Vec::new()),
        };
        t.refresh();
        t
    }

    /// Recomputes the derived mask and the initial state's derived facts after a change
    /// of the view.
    fn refresh(&mut self) {
        let n = self.num_facts();
        let mut mask = vec![0u64; n.div_ceil(64)];
        for (i, f) in self.facts().enumerate() {
            if f.derived {
                state::set(&mut mask, FactId(i as u32));
            }
        }
        self.derived_mask = Arc::new(mask);
        let mut words = vec![0u64; n.div_ceil(64)];
        let old = self.init.words();
        let k = old.len().min(words.len());
        words[..k].copy_from_slice(&old[..k]);
        self.evaluate_axioms(&mut words);
        self.init = State::from_words(&words);
    }

    /// Number of facts (basic, derived and helpers).
    pub fn num_facts(&self) -> usize {
        self.core.facts.len() + self.extra_facts.len()
    }

    /// Words of a packed state of this task; at least one, as the search's state
    /// registry stores, so that a task whose every fact is static (none left to change)
    /// is searched like any other.
    pub fn state_words(&self) -> usize {
        self.num_facts().div_ceil(64).max(1)
    }

    /// The facts, by id.
    pub fn facts(&self) -> impl Iterator<Item = &Fact> + '_ {
        self.core.facts.iter().chain(self.extra_facts.iter())
    }

    /// One fact.
    pub fn fact(&self, id: FactId) -> &Fact {
        let n = self.core.facts.len();
        if id.index() < n {
            &self.core.facts[id.index()]
        } else {
            &self.extra_facts[id.index() - n]
        }
    }

    /// The ground operators, by id.
    pub fn operators(&self) -> &[Operator] {
        &self.core.operators
    }

    /// Whether other views of this task's grounding exist now (clones, other goals or
    /// initial states): what is derived from the grounding for one may serve another.
    pub(crate) fn shares_grounding(&self) -> bool {
        Arc::strong_count(&self.core) > 1
    }

    /// The core's own axioms (every view's, without this view's goal helpers).
    pub(crate) fn core_axioms(&self) -> &[Axiom] {
        &self.core.axioms
    }

    /// The core's own facts (every view's, without this view's goal helpers).
    pub(crate) fn num_core_facts(&self) -> usize {
        self.core.facts.len()
    }

    /// Whether some operator adds or deletes `fact` (a core fact).
    pub(crate) fn changed_by_operators(&self, fact: FactId) -> bool {
        fact.index() < self.core.facts.len() && state::get(self.core.changed(), fact)
    }

    /// The value `build` makes from this task's grounding under `key`, built on first
    /// use and shared by every view of the grounding (another goal or initial state):
    /// `build` must read only what all views share (operators, core facts and axioms).
    /// A value of another type under the same key is built again and not kept.
    pub(crate) fn shared_by_views<T: std::any::Any + Send + Sync>(
        &self,
        key: &'static str,
        build: impl FnOnce() -> T,
    ) -> Arc<T> {
        // Poisoned only by a panic in another thread's `build`: the slots are still whole.
        fn lock<U>(m: &std::sync::Mutex<U>) -> std::sync::MutexGuard<'_, U> {
            m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
        }
        let found = lock(&self.core.derived)
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v.clone());
        if let Some(v) = found.and_then(|v| v.downcast::<T>().ok()) {
            return v;
        }
        let value = Arc::new(build());
        let mut slots = lock(&self.core.derived);
        if !slots.iter().any(|(k, _)| *k == key) {
            slots.push((key, value.clone()));
        }
        value
    }

    /// One operator.
    pub fn operator(&self, id: OpId) -> &Operator {
        &self.core.operators[id.index()]
    }

    /// All axioms of the grounding and of this view, layer by layer.
    pub fn axioms(&self) -> impl Iterator<Item = &Axiom> + '_ {
        self.core.axioms.iter().chain(self.goal_axioms.iter())
    }

    /// Number of axioms.
    pub fn num_axioms(&self) -> usize {
        self.core.axioms.len() + self.goal_axioms.len()
    }

    /// One axiom.
    pub fn axiom(&self, id: AxiomId) -> &Axiom {
        let n = self.core.axioms.len();
        if id.index() < n {
            &self.core.axioms[id.index()]
        } else {
            &self.goal_axioms[id.index() - n]
        }
    }

    /// True when the task has axioms (derived predicates or goal helpers).
    pub fn has_axioms(&self) -> bool {
        self.num_axioms() > 0
    }

    /// True when some operator has conditional effects.
    pub fn has_conditional_effects(&self) -> bool {
        self.core.operators.iter().any(|o| !o.cond.is_empty())
    }

    /// True when the task has no metric: every operator costs 1.
    pub fn is_unit_cost(&self) -> bool {
        self.core.unit_cost
    }

    /// The goal: literals that must all hold.
    pub fn goal(&self) -> &[Literal] {
        &self.goal
    }

    /// The initial state (derived facts computed).
    pub fn initial_state(&self) -> &State {
        &self.init
    }

    /// True when `state` satisfies the goal.
    pub fn is_goal(&self, words: &[u64]) -> bool {
        self.goal.iter().all(|&l| state::holds(words, l))
    }

    /// True when `op` is applicable in `state`.
    #[inline]
    pub fn is_applicable(&self, words: &[u64], op: OpId) -> bool {
        self.operator(op)
            .pre
            .iter()
            .all(|&l| state::holds(words, l))
    }

    /// Appends to `out` every operator applicable in `state`.
    pub fn applicable_ops(&self, words: &[u64], out: &mut Vec<OpId>) {
        let core = &*self.core;
        for &op in &core.free_ops {
            if self.is_applicable(words, op) {
                out.push(op);
            }
        }
        let limit = core.ops_by_fact.len();
        for (i, &w) in words.iter().enumerate() {
            let mut w = w;
            while w != 0 {
                let b = w.trailing_zeros() as usize;
                w &= w - 1;
                let f = i * 64 + b;
                if f >= limit {
                    break;
                }
                for &op in &core.ops_by_fact[f] {
                    if self.is_applicable(words, op) {
                        out.push(op);
                    }
                }
            }
        }
    }

    /// Writes into `out` the state reached by applying `op` in `state` (which must be
    /// applicable): deletes before adds, conditions read in `state`, then axioms.
    pub fn successor(&self, words: &[u64], op: OpId, out: &mut [u64]) {
        out.copy_from_slice(words);
        let o = self.operator(op);
        for &f in &o.del {
            state::clear(out, f);
        }
        if !o.cond.is_empty() {
            for c in &o.cond {
                if !c.add && c.cond.iter().all(|&l| state::holds(words, l)) {
                    state::clear(out, c.fact);
                }
            }
            for c in &o.cond {
                if c.add && c.cond.iter().all(|&l| state::holds(words, l)) {
                    state::set(out, c.fact);
                }
            }
        }
        for &f in &o.add {
            state::set(out, f);
        }
        if self.has_axioms() {
            self.evaluate_axioms(out);
        }
    }

    /// Recomputes every derived fact of a packed state from its basic facts.
    pub fn evaluate_axioms(&self, words: &mut [u64]) {
        if !self.has_axioms() {
            return;
        }
        for (w, m) in words.iter_mut().zip(self.derived_mask.iter()) {
            *w &= !m;
        }
        let core = &*self.core;
        for &(start, end) in &core.layers {
            fixpoint(&core.axioms[start as usize..end as usize], words);
        }
        if !self.goal_axioms.is_empty() {
            fixpoint(&self.goal_axioms, words);
        }
    }

    /// The number of ground atoms' predicates.
    pub fn predicate_name(&self, predicate: u32) -> &Name {
        &self.core.symbols.predicates[predicate as usize].name
    }

    /// The predicates no action changes and no axiom derives (true exactly in the
    /// initial state), as the grounding classified them.
    pub fn static_predicates(&self) -> impl Iterator<Item = &Name> + '_ {
        self.core
            .symbols
            .predicates
            .iter()
            .filter(|p| p.kind == PredKind::Static)
            .map(|p| &p.name)
    }

    /// An object's name.
    pub fn object_name(&self, object: u32) -> &Name {
        &self.core.symbols.objects[object as usize]
    }

    /// An action schema's name.
    pub fn action_name(&self, schema: u32) -> &Name {
        &self.core.symbols.actions[schema as usize]
    }

    /// A fact as PDDL text: `(pred arg ...)`, or `(aux-N)` for helpers.
    pub fn fact_name(&self, id: FactId) -> String {
        match &self.fact(id).kind {
            FactKind::Atom { predicate, args } => {
                let mut s = format!("({}", self.predicate_name(*predicate));
                for &a in args.iter() {
                    s.push(' ');
                    s.push_str(self.object_name(a).original());
                }
                s.push(')');
                s
            }
            FactKind::Auxiliary(k) => format!("(aux-{k})"),
        }
    }

    /// An operator as a plan step.
    pub fn plan_step(&self, op: OpId) -> PlanStep {
        let o = self.operator(op);
        PlanStep {
            action: self.action_name(o.schema).clone(),
            args: o
                .args
                .iter()
                .map(|&a| self.object_name(a).clone())
                .collect(),
            span: ast::Span::default(),
        }
    }

    /// An operator as PDDL text: `(action arg ...)`.
    pub fn op_name(&self, op: OpId) -> String {
        self.plan_step(op).to_string()
    }

    /// What the grounding says of a ground atom (any case): [`AtomStatus::Rigid`] with
    /// its value when no operator can change it, else [`AtomStatus::Fluent`]. An
    /// undeclared predicate or object, or a wrong arity, is an error.
    pub fn atom_status(&self, predicate: &str, args: &[&str]) -> Result<AtomStatus, Error> {
        let key = self.atom_key(predicate, args)?;
        let core = &*self.core;
        Ok(match core.symbols.predicates[key[0] as usize].kind {
            PredKind::Static => AtomStatus::Rigid(core.static_atoms.contains(&key[..])),
            PredKind::Derived => AtomStatus::Fluent,
            _ => match core.fact_index.get(&key[..]) {
                None => AtomStatus::Rigid(false),
                Some(&f) if state::get(core.changed(), f) => AtomStatus::Fluent,
                Some(&f) => AtomStatus::Rigid(core.init.contains(f)),
            },
        })
    }

    /// The fact of a ground atom, when the grounding can reach it. `None` for static
    /// atoms and for atoms no state reachable from the ground initial state contains.
    pub fn fact_of(&self, predicate: &str, args: &[&str]) -> Option<FactId> {
        let key = self.atom_key(predicate, args).ok()?;
        self.core.fact_index.get(&key[..]).copied()
    }

    fn atom_key(&self, predicate: &str, args: &[&str]) -> Result<Vec<u32>, Error> {
        let sym = &self.core.symbols;
        let p = sym
            .predicate_index
            .get(&predicate.to_lowercase())
            .copied()
            .ok_or_else(|| Error::InvalidTask(format!("undeclared predicate `{predicate}`")))?;
        let mut key = Vec::with_capacity(args.len() + 1);
        key.push(p);
        for a in args {
            key.push(
                sym.object_index
                    .get(&a.to_lowercase())
                    .copied()
                    .ok_or_else(|| Error::InvalidTask(format!("undeclared object `{a}`")))?,
            );
        }
        if sym.predicates[p as usize].arity != args.len() {
            return Err(Error::InvalidTask(format!(
                "predicate `{predicate}` takes {} arguments, got {}",
                sym.predicates[p as usize].arity,
                args.len()
            )));
        }
        Ok(key)
    }

    /// A state from the ground atoms that hold in it (closed world).
    ///
    /// Atoms of static predicates must agree with the problem's initial state (they are
    /// compiled away); omitting them is fine. Derived atoms are ignored (they are
    /// recomputed). A fluent atom the grounding never reaches is an error
    /// ([`Error::UnreachableAtom`]): ground again from a problem with that state.
    pub fn state_from_atoms<'a, I>(&self, atoms: I) -> Result<State, Error>
    where
        I: IntoIterator<Item = (&'a str, Vec<&'a str>)>,
    {
        let mut words = vec![0u64; self.state_words()];
        for (pred, args) in atoms {
            let key = self.atom_key(pred, &args)?;
            self.set_atom(&mut words, &key)?;
        }
        self.evaluate_axioms(&mut words);
        Ok(State::from_words(&words))
    }

    /// Records in `words` that the atom `key` (`[predicate, args...]`, declared, of the
    /// right arity) holds: a fluent sets its fact, a static atom must be true in the
    /// problem, a derived one is left to the axioms.
    pub(super) fn set_atom(&self, words: &mut [u64], key: &[u32]) -> Result<(), Error> {
        match self.core.symbols.predicates[key[0] as usize].kind {
            PredKind::Static if !self.core.static_atoms.contains(key) => {
                Err(Error::StaticMismatch(format!(
                    "{} is static and false in the problem",
                    self.key_text(key)
                )))
            }
            PredKind::Static | PredKind::Derived => Ok(()),
            PredKind::Fluent => match self.core.fact_index.get(key) {
                Some(&f) => {
                    state::set(words, f);
                    Ok(())
                }
                None => Err(Error::UnreachableAtom(self.key_text(key))),
            },
        }
    }

    /// `(predicate arg ...)` of an atom key, with the original spellings.
    fn key_text(&self, key: &[u32]) -> String {
        let mut s = format!("({}", self.predicate_name(key[0]).original());
        for &o in &key[1..] {
            s.push(' ');
            s.push_str(self.object_name(o).original());
        }
        s.push(')');
        s
    }

    /// A new view with the initial state given by its true atoms (see
    /// [`state_from_atoms`](Self::state_from_atoms)). Accepts AST atoms with constant
    /// arguments, as the chained planner's current state holds them.
    pub fn with_initial_atoms<'a, I>(&self, atoms: I) -> Result<Task, Error>
    where
        I: IntoIterator<Item = &'a ast::Atom>,
    {
        let owned: Vec<(&str, Vec<&str>)> = atoms
            .into_iter()
            .map(|a| {
                (
                    a.predicate.as_str(),
                    a.args.iter().map(|t| t.name().as_str()).collect(),
                )
            })
            .collect();
        let s = self.state_from_atoms(owned)?;
        Ok(self.with_initial_state(s))
    }

    /// A new view starting in `state` (a state of this task, e.g. from
    /// [`state_from_atoms`](Self::state_from_atoms) or a plan's end state).
    pub fn with_initial_state(&self, state: State) -> Task {
        let mut t = self.clone();
        let mut words = state.words().to_vec();
        words.resize(self.state_words(), 0);
        t.evaluate_axioms(&mut words);
        t.init = State::from_words(&words);
        t
    }

    /// The true non-derived atoms of a state, as `(predicate, args)` with original
    /// spellings (static atoms excluded).
    pub fn atoms_of(&self, state: &State) -> Vec<(String, Vec<String>)> {
        state
            .facts()
            .filter(|&f| f.index() < self.num_facts() && !self.fact(f).derived)
            .filter_map(|f| match &self.fact(f).kind {
                FactKind::Atom { predicate, args } => Some((
                    self.predicate_name(*predicate).original().to_string(),
                    args.iter()
                        .map(|&a| self.object_name(a).original().to_string())
                        .collect(),
                )),
                FactKind::Auxiliary(_) => None,
            })
            .collect()
    }

    /// Applies plan steps from the initial state, checking each is applicable.
    /// Returns the end state, or the index of the first step that does not apply.
    pub fn simulate(&self, steps: &[PlanStep]) -> Result<State, usize> {
        let mut by_name: FxHashMap<String, Vec<OpId>> = FxHashMap::default();
        for i in 0..self.operators().len() {
            by_name
                .entry(self.op_name(OpId(i as u32)).to_lowercase())
                .or_default()
                .push(OpId(i as u32));
        }
        let mut cur = self.init.words().to_vec();
        let mut next = cur.clone();
        for (i, s) in steps.iter().enumerate() {
            let key = s.to_string().to_lowercase();
            let op = by_name
                .get(&key)
                .and_then(|ops| ops.iter().copied().find(|&o| self.is_applicable(&cur, o)))
                .ok_or(i)?;
            self.successor(&cur, op, &mut next);
            std::mem::swap(&mut cur, &mut next);
        }
        Ok(State::from_words(&cur))
    }

    /// A new view with another goal (see [`super::goal`]).
    pub(crate) fn with_goal_parts(
        &self,
        goal: Vec<Literal>,
        extra_facts: Vec<Fact>,
        goal_axioms: Vec<Axiom>,
    ) -> Task {
        let mut t = self.clone();
        t.goal = Arc::new(goal);
        t.extra_facts = Arc::new(extra_facts);
        t.goal_axioms = Arc::new(goal_axioms);
        t.refresh();
        t
    }

    /// An estimate of the bytes the grounding holds (facts, operators, axioms and their
    /// indices), shared by every view; the search's memory budget comes after it.
    pub fn memory_bytes(&self) -> u64 {
        use std::mem::size_of;
        let core = &*self.core;
        let key = |n: usize| 48 + 4 * n;
        let facts: usize = core
            .facts
            .iter()
            .map(|f| match &f.kind {
                FactKind::Atom { args, .. } => size_of::<Fact>() + 2 * key(args.len()),
                FactKind::Auxiliary(_) => size_of::<Fact>(),
            })
            .sum();
        let operators: usize = core
            .operators
            .iter()
            .map(|o| {
                size_of::<Operator>()
                    + 4 * (o.args.len() + o.pre.len() + o.add.len() + o.del.len() + 1)
                    + o.cond
                        .iter()
                        .map(|c| size_of::<CondEffect>() + 4 * c.cond.len())
                        .sum::<usize>()
            })
            .sum();
        let axioms: usize = core
            .axioms
            .iter()
            .map(|a| size_of::<Axiom>() + 4 * a.body.len())
            .sum();
        let statics: usize = core.static_atoms.iter().map(|k| key(k.len())).sum();
        (facts + operators + axioms + statics) as u64
    }

    /// Number of helper facts of the grounding (not of this view).
    pub(crate) fn core_facts(&self) -> usize {
        self.core.facts.len()
    }
}

/// Derives heads of one layer until nothing changes.
fn fixpoint(axioms: &[Axiom], words: &mut [u64]) {
    loop {
        let mut changed = false;
        for a in axioms {
            if !state::get(words, a.head) && a.body.iter().all(|&l| state::holds(words, l)) {
                state::set(words, a.head);
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}
