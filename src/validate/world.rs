//! [`World`]: a domain and problem compiled for execution, and the step semantics.
//!
//! Names are interned once (objects, predicates, functions); conditions and effects are
//! compiled to slot-based forms with the objects of each quantified type listed, so
//! applying a step does no name look-ups beyond grounding the step itself.

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use super::condition::{stage, Arg, Cond, QVar, Symbols};
use super::derived::{Axioms, Rule};
use super::effect::{Changes, Eff, Expr, Undefined};
use super::error::{Error, ErrorKind, Part};
use super::report::{format_cost, Report, StepFailure};
use super::state::{Fact, FunctionId, ObjectId, PredicateId, State};
use super::MAX_CASES;
use crate::pddl::ast::{
    Action, Atom, Condition, Domain, Effect, FunctionTerm, InitElement, MetricDirection, Name,
    NumericExpr, Plan, PlanStep, Problem, Span, Term, Type, TypedName,
};

/// A condition compiled against a [`World`], with no free variables (quantifiers are
/// fine). Made by [`World::compile_goal`]; the problem's own goal is [`World::goal`].
#[derive(Debug, Clone)]
pub struct Goal {
    cond: Cond,
    slots: usize,
}

/// A plan step resolved against a [`World`]: the action schema and its argument objects.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct GroundAction {
    action: usize,
    args: Vec<u32>,
}

impl GroundAction {
    /// The argument objects, in parameter order.
    pub fn args(&self) -> impl ExactSizeIterator<Item = ObjectId> + '_ {
        self.args.iter().map(|&a| ObjectId(a))
    }
}

#[derive(Debug, Clone)]
struct Schema {
    name: Name,
    params: Vec<QVar>,
    precondition: Cond,
    effect: Eff,
    slots: usize,
}

/// A domain and a problem compiled for executing plans on the lifted semantics.
///
/// The objects are the domain's constants and the problem's objects together, so a
/// domain may name constants that only its problems declare. Fluents that no effect
/// changes (such as `(distance ?a ?b)`) are read from the problem's init; 0-ary
/// functions without an initial value (such as an undeclared `(total-cost)` start)
/// read 0. A `World` is immutable; [`State`]s are values passed through it.
#[derive(Debug, Clone)]
pub struct World {
    pub(crate) syms: Symbols,
    object_index: HashMap<String, u32>,
    types: Vec<Name>,
    type_index: HashMap<String, u32>,
    /// Direct supertypes of each type.
    type_parents: Vec<Vec<u32>>,
    /// Objects of each type (with subtypes), sorted.
    type_members: Vec<Vec<u32>>,
    predicate_index: HashMap<String, u32>,
    predicate_arity: Vec<usize>,
    derived: Vec<bool>,
    function_index: HashMap<String, u32>,
    function_arity: Vec<usize>,
    /// Whether some effect changes the function (its values then live in the state).
    dynamic: Vec<bool>,
    static_fluents: HashMap<Fact, f64>,
    actions: Vec<Schema>,
    action_index: HashMap<String, usize>,
    axioms: Axioms,
    init: State,
    goal: Goal,
    metric: Option<(MetricDirection, Expr)>,
}

/// Scope of variables while compiling: `vars[slot]` is the name bound to that slot.
struct Scope {
    part: Part,
    vars: Vec<Name>,
    max: usize,
}

impl Scope {
    fn new(part: Part) -> Self {
        Scope {
            part,
            vars: Vec::new(),
            max: 0,
        }
    }

    fn push(&mut self, name: Name) {
        self.vars.push(name);
        self.max = self.max.max(self.vars.len());
    }

    fn lookup(&self, name: &Name) -> Option<usize> {
        self.vars.iter().rposition(|v| v == name)
    }
}

/// Refuses a quantifier (or derived rule, over `params`) whose evaluation may visit more
/// than [`MAX_CASES`] cases: 61 nested `forall`s over 3 objects would take 3^61 steps.
fn check_cases(cases: f64, part: Part, params: &[TypedName]) -> Result<(), Error> {
    if cases <= MAX_CASES as f64 {
        return Ok(());
    }
    let span = params.first().map(|p| p.span).unwrap_or_default();
    // `as` saturates: beyond u64 the count reads u64::MAX.
    Err(err(part, span, ErrorKind::TooLarge(cases as u64)))
}

fn err(part: Part, span: Span, kind: ErrorKind) -> Error {
    Error::new(part, span, kind)
}

impl World {
    /// Compiles `domain` with `problem`: resolves types, objects, predicates and
    /// functions, stratifies the derived predicates and computes the initial state.
    pub fn new(domain: &Domain, problem: &Problem) -> Result<World, Error> {
        let mut w = World {
            syms: Symbols::default(),
            object_index: HashMap::new(),
            types: Vec::new(),
            type_index: HashMap::new(),
            type_parents: Vec::new(),
            type_members: Vec::new(),
            predicate_index: HashMap::new(),
            predicate_arity: Vec::new(),
            derived: Vec::new(),
            function_index: HashMap::new(),
            function_arity: Vec::new(),
            dynamic: Vec::new(),
            static_fluents: HashMap::new(),
            actions: Vec::new(),
            action_index: HashMap::new(),
            axioms: Axioms::default(),
            init: State::default(),
            goal: Goal {
                cond: Cond::truth(),
                slots: 0,
            },
            metric: None,
        };
        w.declare_types(&domain.types);
        w.declare_objects(domain, problem)?;
        w.declare_predicates(domain);
        w.declare_functions(domain);
        let mut actions = Vec::with_capacity(domain.actions.len());
        for a in &domain.actions {
            let schema = w.compile_action(a)?;
            if w.action_index
                .insert(a.name.as_str().to_string(), actions.len())
                .is_some()
            {
                return Err(err(
                    Part::Domain,
                    a.span,
                    ErrorKind::DuplicateAction(a.name.to_string()),
                ));
            }
            actions.push(schema);
        }
        w.actions = actions;
        let mut rules = Vec::with_capacity(domain.derived.len());
        for d in &domain.derived {
            let mut scope = Scope::new(Part::Domain);
            let mut params = Vec::new();
            for p in &d.head.params {
                params.push(w.qvar(p, Part::Domain)?);
                scope.push(p.name.clone());
            }
            let body = w.compile_cond(&d.body, &mut scope)?;
            let head = w.predicate_index[d.head.name.as_str()];
            let parts = match &body {
                Cond::And(cs) => cs.clone(),
                other => vec![Arc::new(other.clone())],
            };
            let bindings: f64 = params.iter().map(|p| p.domain.len() as f64).product();
            check_cases(
                bindings * (1.0 + body.cases()),
                Part::Domain,
                &d.head.params,
            )?;
            let stages = stage(parts, 0, params.len());
            rules.push(Rule {
                head,
                params,
                body,
                stages,
                slots: scope.max,
            });
        }
        w.axioms = Axioms::new(rules, &w.derived).map_err(|p| {
            err(
                Part::Domain,
                Span::default(),
                ErrorKind::NotStratified(w.syms.predicates[p as usize].to_string()),
            )
        })?;
        w.load_static_fluents(&problem.init)?;
        w.init = w.state_from_init_part(&problem.init, Part::Problem)?;
        w.goal = w.compile_goal_part(&problem.goal, Part::Problem)?;
        if let Some(m) = &problem.metric {
            let mut scope = Scope::new(Part::Problem);
            let expr = w.compile_expr(&m.expr, &mut scope)?;
            w.metric = Some((m.direction, expr));
        }
        log::debug!(
            "world: {} objects, {} predicates, {} actions, {} init facts",
            w.syms.objects.len(),
            w.syms.predicates.len(),
            w.actions.len(),
            w.init.len()
        );
        Ok(w)
    }

    // ----- declarations -------------------------------------------------------------

    fn type_id(&mut self, name: &Name) -> u32 {
        if let Some(&t) = self.type_index.get(name.as_str()) {
            return t;
        }
        let t = self.types.len() as u32;
        self.types.push(name.clone());
        self.type_index.insert(name.as_str().to_string(), t);
        t
    }

    fn declare_types(&mut self, decls: &[TypedName]) {
        let object = self.type_id(&Name::new("object"));
        let mut parents: Vec<Vec<u32>> = Vec::new();
        let add_parent = |parents: &mut Vec<Vec<u32>>, child: u32, parent: u32| {
            if parents.len() <= child as usize {
                parents.resize(child as usize + 1, Vec::new());
            }
            if child != parent {
                parents[child as usize].push(parent);
            }
        };
        for d in decls {
            let child = self.type_id(&d.name);
            match &d.ty {
                Type::Untyped => add_parent(&mut parents, child, object),
                Type::Named(p) => {
                    let p = self.type_id(p);
                    add_parent(&mut parents, child, p);
                }
                Type::Either(ps) => {
                    for p in ps {
                        let p = self.type_id(p);
                        add_parent(&mut parents, child, p);
                    }
                }
            }
        }
        parents.resize(self.types.len(), Vec::new());
        // Parents named only as parents are subtypes of `object`.
        for (t, ps) in parents.iter_mut().enumerate() {
            if ps.is_empty() && t as u32 != object {
                ps.push(object);
            }
        }
        self.type_members = vec![Vec::new(); self.types.len()];
        self.type_parents = parents;
    }

    /// All supertypes of `t`, itself included.
    fn ancestors(&self, t: u32) -> Vec<u32> {
        let mut seen = vec![t];
        let mut i = 0;
        while i < seen.len() {
            let cur = seen[i] as usize;
            for &p in self.type_parents.get(cur).into_iter().flatten() {
                if !seen.contains(&p) {
                    seen.push(p);
                }
            }
            i += 1;
        }
        seen
    }

    fn declared_types(&self, ty: &Type, part: Part, span: Span) -> Result<Vec<u32>, Error> {
        let names: Vec<&Name> = match ty {
            Type::Untyped => return Ok(vec![0]),
            Type::Named(n) => vec![n],
            Type::Either(ns) => ns.iter().collect(),
        };
        names
            .into_iter()
            .map(|n| {
                self.type_index
                    .get(n.as_str())
                    .copied()
                    .ok_or_else(|| err(part, span, ErrorKind::UnknownType(n.to_string())))
            })
            .collect()
    }

    fn declare_objects(&mut self, domain: &Domain, problem: &Problem) -> Result<(), Error> {
        let decls = domain
            .constants
            .iter()
            .map(|c| (c, Part::Domain))
            .chain(problem.objects.iter().map(|o| (o, Part::Problem)));
        let mut object_types: Vec<HashSet<u32>> = Vec::new();
        for (d, part) in decls {
            let types = self.declared_types(&d.ty, part, d.span)?;
            let o = match self.object_index.get(d.name.as_str()) {
                Some(&o) => o,
                None => {
                    let o = self.syms.objects.len() as u32;
                    self.syms.objects.push(d.name.clone());
                    self.object_index.insert(d.name.as_str().to_string(), o);
                    object_types.push(HashSet::new());
                    o
                }
            };
            for t in types {
                object_types[o as usize].extend(self.ancestors(t));
            }
        }
        for (o, types) in object_types.iter().enumerate() {
            for &t in types {
                self.type_members[t as usize].push(o as u32);
            }
            // Everything is an object, whatever it was declared as.
            if !types.contains(&0) {
                self.type_members[0].push(o as u32);
            }
        }
        for m in &mut self.type_members {
            m.sort_unstable();
        }
        Ok(())
    }

    fn declare_predicates(&mut self, domain: &Domain) {
        let heads = domain.derived.iter().map(|d| (&d.head, true));
        for (decl, is_derived) in domain.predicates.iter().map(|p| (p, false)).chain(heads) {
            match self.predicate_index.get(decl.name.as_str()) {
                Some(&p) => self.derived[p as usize] |= is_derived,
                None => {
                    let p = self.syms.predicates.len() as u32;
                    self.syms.predicates.push(decl.name.clone());
                    self.predicate_index
                        .insert(decl.name.as_str().to_string(), p);
                    self.predicate_arity.push(decl.params.len());
                    self.derived.push(is_derived);
                }
            }
        }
    }

    fn declare_functions(&mut self, domain: &Domain) {
        for f in &domain.functions {
            if self.function_index.contains_key(f.name.as_str()) {
                continue;
            }
            let id = self.syms.functions.len() as u32;
            self.syms.functions.push(f.name.clone());
            self.function_index.insert(f.name.as_str().to_string(), id);
            self.function_arity.push(f.params.len());
        }
        self.dynamic = vec![false; self.syms.functions.len()];
        fn mark(e: &Effect, index: &HashMap<String, u32>, dynamic: &mut [bool]) {
            match e {
                Effect::And(es) => es.iter().for_each(|e| mark(e, index, dynamic)),
                Effect::Forall(_, e) | Effect::When(_, e) => mark(e, index, dynamic),
                Effect::Assign(_, f, _) => {
                    if let Some(&i) = index.get(f.function.as_str()) {
                        dynamic[i as usize] = true;
                    }
                }
                Effect::Add(_) | Effect::Delete(_) => {}
            }
        }
        for a in &domain.actions {
            if let Some(e) = &a.effect {
                mark(e, &self.function_index, &mut self.dynamic);
            }
        }
    }

    // ----- compilation --------------------------------------------------------------

    fn qvar(&self, p: &TypedName, part: Part) -> Result<QVar, Error> {
        let types = self.declared_types(&p.ty, part, p.span)?;
        let mut domain: Vec<u32> = types
            .iter()
            .flat_map(|&t| self.type_members[t as usize].iter().copied())
            .collect();
        domain.sort_unstable();
        domain.dedup();
        let ty = match &p.ty {
            Type::Untyped => String::new(),
            Type::Named(n) => n.to_string(),
            Type::Either(ns) => {
                let ns: Vec<String> = ns.iter().map(|n| n.to_string()).collect();
                format!("(either {})", ns.join(" "))
            }
        };
        Ok(QVar {
            name: p.name.clone(),
            ty,
            domain,
        })
    }

    fn compile_term(&self, t: &Term, scope: &Scope, span: Span) -> Result<Arg, Error> {
        match t {
            Term::Var(n) => scope
                .lookup(n)
                .map(|slot| Arg::Var(slot, n.clone()))
                .ok_or_else(|| err(scope.part, span, ErrorKind::UnboundVariable(n.to_string()))),
            Term::Const(n) => self
                .object_index
                .get(n.as_str())
                .map(|&o| Arg::Obj(o))
                .ok_or_else(|| err(scope.part, span, ErrorKind::UnknownObject(n.to_string()))),
        }
    }

    fn compile_args(&self, args: &[Term], scope: &Scope, span: Span) -> Result<Vec<Arg>, Error> {
        args.iter()
            .map(|t| self.compile_term(t, scope, span))
            .collect()
    }

    /// Resolves an atom's predicate and checks its arity.
    fn resolve_atom(&self, atom: &Atom, part: Part) -> Result<u32, Error> {
        let p = *self
            .predicate_index
            .get(atom.predicate.as_str())
            .ok_or_else(|| {
                err(
                    part,
                    atom.span,
                    ErrorKind::UnknownPredicate(atom.predicate.to_string()),
                )
            })?;
        let expected = self.predicate_arity[p as usize];
        if expected != atom.args.len() {
            return Err(err(
                part,
                atom.span,
                ErrorKind::Arity {
                    name: atom.predicate.to_string(),
                    expected,
                    found: atom.args.len(),
                },
            ));
        }
        Ok(p)
    }

    fn compile_quantifier(
        &self,
        params: &[TypedName],
        scope: &mut Scope,
    ) -> Result<(usize, Vec<QVar>), Error> {
        let base = scope.vars.len();
        let mut vars = Vec::with_capacity(params.len());
        for p in params {
            vars.push(self.qvar(p, scope.part)?);
        }
        for p in params {
            scope.push(p.name.clone());
        }
        Ok((base, vars))
    }

    fn compile_cond(&self, c: &Condition, scope: &mut Scope) -> Result<Cond, Error> {
        Ok(match c {
            Condition::Atom(a) => {
                let pred = self.resolve_atom(a, scope.part)?;
                Cond::Atom {
                    pred,
                    args: self.compile_args(&a.args, scope, a.span)?,
                    derived: self.derived[pred as usize],
                }
            }
            Condition::Equal(a, b, s) => Cond::Eq(
                self.compile_term(a, scope, *s)?,
                self.compile_term(b, scope, *s)?,
            ),
            Condition::Not(c) => Cond::Not(Arc::new(self.compile_cond(c, scope)?)),
            Condition::And(cs) => Cond::And(
                cs.iter()
                    .map(|c| self.compile_cond(c, scope).map(Arc::new))
                    .collect::<Result<_, _>>()?,
            ),
            Condition::Or(cs) => Cond::Or(
                cs.iter()
                    .map(|c| self.compile_cond(c, scope).map(Arc::new))
                    .collect::<Result<_, _>>()?,
            ),
            Condition::Imply(a, b) => Cond::Imply(
                Arc::new(self.compile_cond(a, scope)?),
                Arc::new(self.compile_cond(b, scope)?),
            ),
            Condition::Exists(params, body) | Condition::Forall(params, body) => {
                let (base, vars) = self.compile_quantifier(params, scope)?;
                let body = self.compile_cond(body, scope);
                scope.vars.truncate(base);
                let body = Arc::new(body?);
                let n = vars.len();
                // The parts share the body's sub-conditions: no copies.
                let quantified = if matches!(c, Condition::Exists(..)) {
                    let parts = match &*body {
                        Cond::And(cs) => cs.clone(),
                        _ => vec![body.clone()],
                    };
                    Cond::Exists {
                        base,
                        vars,
                        stages: stage(parts, base, n),
                        body,
                    }
                } else {
                    let parts = match &*body {
                        Cond::Or(cs) => cs.clone(),
                        Cond::Imply(a, b) => vec![Arc::new(Cond::Not(a.clone())), b.clone()],
                        _ => vec![body.clone()],
                    };
                    Cond::Forall {
                        base,
                        vars,
                        stages: stage(parts, base, n),
                        body,
                    }
                };
                check_cases(quantified.cases(), scope.part, params)?;
                quantified
            }
        })
    }

    fn resolve_function(&self, f: &FunctionTerm, part: Part) -> Result<u32, Error> {
        let id = *self
            .function_index
            .get(f.function.as_str())
            .ok_or_else(|| {
                err(
                    part,
                    f.span,
                    ErrorKind::UnknownFunction(f.function.to_string()),
                )
            })?;
        let expected = self.function_arity[id as usize];
        if expected != f.args.len() {
            return Err(err(
                part,
                f.span,
                ErrorKind::Arity {
                    name: f.function.to_string(),
                    expected,
                    found: f.args.len(),
                },
            ));
        }
        Ok(id)
    }

    fn compile_expr(&self, e: &NumericExpr, scope: &mut Scope) -> Result<Expr, Error> {
        Ok(match e {
            NumericExpr::Number(x) => Expr::Number(*x),
            NumericExpr::Function(f) => {
                let id = self.resolve_function(f, scope.part)?;
                Expr::Fluent(id, self.compile_args(&f.args, scope, f.span)?)
            }
            NumericExpr::Binary(op, a, b) => Expr::Binary(
                *op,
                Box::new(self.compile_expr(a, scope)?),
                Box::new(self.compile_expr(b, scope)?),
            ),
            NumericExpr::Negate(a) => Expr::Negate(Box::new(self.compile_expr(a, scope)?)),
        })
    }

    fn compile_effect(&self, e: &Effect, scope: &mut Scope) -> Result<Eff, Error> {
        Ok(match e {
            Effect::And(es) => Eff::And(
                es.iter()
                    .map(|e| self.compile_effect(e, scope))
                    .collect::<Result<_, _>>()?,
            ),
            Effect::Add(a) | Effect::Delete(a) => {
                let p = self.resolve_atom(a, scope.part)?;
                if self.derived[p as usize] {
                    return Err(err(
                        scope.part,
                        a.span,
                        ErrorKind::DerivedSet(a.predicate.to_string()),
                    ));
                }
                let args = self.compile_args(&a.args, scope, a.span)?;
                if matches!(e, Effect::Add(_)) {
                    Eff::Add(p, args)
                } else {
                    Eff::Delete(p, args)
                }
            }
            Effect::Forall(params, body) => {
                let (base, vars) = self.compile_quantifier(params, scope)?;
                let body = self.compile_effect(body, scope);
                scope.vars.truncate(base);
                let forall = Eff::Forall {
                    base,
                    vars,
                    body: Box::new(body?),
                };
                check_cases(forall.cases(), scope.part, params)?;
                forall
            }
            Effect::When(c, body) => Eff::When(
                self.compile_cond(c, scope)?,
                Box::new(self.compile_effect(body, scope)?),
            ),
            Effect::Assign(op, f, expr) => {
                let id = self.resolve_function(f, scope.part)?;
                Eff::Assign(
                    *op,
                    id,
                    self.compile_args(&f.args, scope, f.span)?,
                    self.compile_expr(expr, scope)?,
                )
            }
        })
    }

    fn compile_action(&self, a: &Action) -> Result<Schema, Error> {
        let mut scope = Scope::new(Part::Domain);
        let mut params = Vec::with_capacity(a.params.len());
        for p in &a.params {
            params.push(self.qvar(p, Part::Domain)?);
            scope.push(p.name.clone());
        }
        let precondition = match &a.precondition {
            Some(c) => self.compile_cond(c, &mut scope)?,
            None => Cond::truth(),
        };
        let effect = match &a.effect {
            Some(e) => self.compile_effect(e, &mut scope)?,
            None => Eff::And(Vec::new()),
        };
        Ok(Schema {
            name: a.name.clone(),
            params,
            precondition,
            effect,
            slots: scope.max,
        })
    }

    fn compile_goal_part(&self, c: &Condition, part: Part) -> Result<Goal, Error> {
        let mut scope = Scope::new(part);
        let cond = self.compile_cond(c, &mut scope)?;
        Ok(Goal {
            cond,
            slots: scope.max,
        })
    }

    fn state_from_init_part(&self, init: &[InitElement], part: Part) -> Result<State, Error> {
        let scope = Scope::new(part);
        let mut state = State::default();
        for element in init {
            match element {
                InitElement::Atom(a) => {
                    let p = self.resolve_atom(a, part)?;
                    if self.derived[p as usize] {
                        return Err(err(
                            part,
                            a.span,
                            ErrorKind::DerivedSet(a.predicate.to_string()),
                        ));
                    }
                    let args = self.ground_terms(&a.args, &scope, a.span)?;
                    state.basic.insert(Fact::from_raw(p, args.into_iter()));
                }
                // The closed world already makes it false.
                InitElement::NotAtom(a) => {
                    self.resolve_atom(a, part)?;
                }
                InitElement::FunctionValue(f, value) => {
                    let id = self.resolve_function(f, part)?;
                    let args = self.ground_terms(&f.args, &scope, f.span)?;
                    let key = Fact::from_raw(id, args.into_iter());
                    // Static values (such as distances) come from the problem only.
                    if self.dynamic[id as usize] {
                        state.fluents.insert(key, *value);
                    }
                }
            }
        }
        self.axioms.close(&mut state);
        Ok(state)
    }

    fn load_static_fluents(&mut self, init: &[InitElement]) -> Result<(), Error> {
        let scope = Scope::new(Part::Problem);
        for element in init {
            if let InitElement::FunctionValue(f, value) = element {
                let id = self.resolve_function(f, Part::Problem)?;
                if !self.dynamic[id as usize] {
                    let args = self.ground_terms(&f.args, &scope, f.span)?;
                    self.static_fluents
                        .insert(Fact::from_raw(id, args.into_iter()), *value);
                }
            }
        }
        Ok(())
    }

    fn ground_terms(&self, terms: &[Term], scope: &Scope, span: Span) -> Result<Vec<u32>, Error> {
        terms
            .iter()
            .map(|t| match self.compile_term(t, scope, span)? {
                Arg::Obj(o) => Ok(o),
                Arg::Var(_, n) => Err(err(
                    scope.part,
                    span,
                    ErrorKind::UnboundVariable(n.to_string()),
                )),
            })
            .collect()
    }

    // ----- public queries -----------------------------------------------------------

    /// The initial state of the problem.
    pub fn initial_state(&self) -> &State {
        &self.init
    }

    /// The problem's goal.
    pub fn goal(&self) -> &Goal {
        &self.goal
    }

    /// Builds a state from init elements (atoms and values of the fluents effects change),
    /// over this world's objects; derived atoms are computed. Values of static fluents
    /// (such as distances) stay those of the problem.
    pub fn state_from_init(&self, init: &[InitElement]) -> Result<State, Error> {
        self.state_from_init_part(init, Part::Query)
    }

    /// Compiles a goal condition over this world's objects, such as a subgoal. It must
    /// have no free variables; `exists`/`forall` range over the typed objects.
    pub fn compile_goal(&self, condition: &Condition) -> Result<Goal, Error> {
        self.compile_goal_part(condition, Part::Query)
    }

    /// Whether `goal` holds in `state`.
    pub fn holds(&self, state: &State, goal: &Goal) -> bool {
        let mut env = vec![0u32; goal.slots];
        goal.cond.holds(state, &mut env)
    }

    /// `None` when `goal` holds in `state`; otherwise the part of it that is false, as
    /// ground PDDL text (`(on a b)`, `(not (clear c))`, `(exists (?x - block) ...)`).
    pub fn unmet(&self, state: &State, goal: &Goal) -> Option<String> {
        let mut env = vec![0u32; goal.slots];
        goal.cond.explain(state, &mut env, 0, &self.syms)
    }

    /// Compiles `condition` and tells whether it holds in `state`.
    pub fn check(&self, state: &State, condition: &Condition) -> Result<bool, Error> {
        Ok(self.holds(state, &self.compile_goal(condition)?))
    }

    /// Resolves a plan step: the action by name, the objects by name, arity and types.
    pub fn ground(&self, step: &PlanStep) -> Result<GroundAction, StepFailure> {
        let &action = self.action_index.get(step.action.as_str()).ok_or_else(|| {
            StepFailure::UnknownAction {
                action: step.action.to_string(),
            }
        })?;
        let schema = &self.actions[action];
        if schema.params.len() != step.args.len() {
            return Err(StepFailure::WrongArity {
                action: schema.name.to_string(),
                expected: schema.params.len(),
                found: step.args.len(),
            });
        }
        let mut args = Vec::with_capacity(step.args.len());
        for (p, a) in schema.params.iter().zip(&step.args) {
            let &o =
                self.object_index
                    .get(a.as_str())
                    .ok_or_else(|| StepFailure::UnknownObject {
                        object: a.to_string(),
                    })?;
            if p.domain.binary_search(&o).is_err() {
                return Err(StepFailure::WrongType {
                    parameter: p.name.to_string(),
                    object: a.to_string(),
                    expected: if p.ty.is_empty() {
                        "object".into()
                    } else {
                        p.ty.clone()
                    },
                });
            }
            args.push(o);
        }
        Ok(GroundAction { action, args })
    }

    /// Applies a plan step to `state`: grounds it, checks its precondition and returns
    /// the successor state, or why the step cannot be applied.
    pub fn apply(&self, state: &State, step: &PlanStep) -> Result<State, StepFailure> {
        let ground = self.ground(step)?;
        self.apply_ground(state, &ground)
    }

    /// Whether a ground action's precondition holds in `state`.
    pub fn applicable(&self, state: &State, action: &GroundAction) -> bool {
        let schema = &self.actions[action.action];
        let mut env = self.env_for(schema, action);
        schema.precondition.holds(state, &mut env)
    }

    fn env_for(&self, schema: &Schema, action: &GroundAction) -> Vec<u32> {
        let mut env = vec![0u32; schema.slots.max(action.args.len())];
        env[..action.args.len()].copy_from_slice(&action.args);
        env
    }

    /// Applies a ground action (see [`World::apply`]).
    pub fn apply_ground(&self, state: &State, action: &GroundAction) -> Result<State, StepFailure> {
        let schema = &self.actions[action.action];
        let mut env = self.env_for(schema, action);
        let bound = action.args.len();
        if let Some(why) = schema
            .precondition
            .explain(state, &mut env, bound, &self.syms)
        {
            return Err(StepFailure::PreconditionFalse { condition: why });
        }
        let mut changes = Changes::default();
        self.collect_effects(&schema.effect, state, &mut env, &mut changes)
            .map_err(|Undefined(fluent)| StepFailure::UndefinedFluent { fluent })?;
        let mut next = State {
            basic: state.basic.clone(),
            derived: Default::default(),
            fluents: state.fluents.clone(),
        };
        for d in &changes.deletes {
            next.basic.remove(d);
        }
        next.basic.extend(changes.adds);
        for (key, delta) in changes.numeric {
            let before = self.fluent_value(&next, key.key()).unwrap_or(0.0);
            next.fluents.insert(key, before + delta);
        }
        if self.axioms.is_empty() {
            next.derived = HashSet::new();
        } else {
            self.axioms.close(&mut next);
        }
        Ok(next)
    }

    pub(crate) fn fluent_value(&self, state: &State, key: &[u32]) -> Option<f64> {
        let f = key[0] as usize;
        let value = if self.dynamic[f] {
            state.fluents.get(key)
        } else {
            self.static_fluents.get(key)
        };
        match value {
            Some(v) => Some(*v),
            None if key.len() == 1 => Some(0.0),
            None => None,
        }
    }

    /// The metric's value in `state`, when the problem has a metric.
    pub fn metric_value(&self, state: &State) -> Option<Result<f64, StepFailure>> {
        let (_, expr) = self.metric.as_ref()?;
        Some(
            self.eval_expr(expr, state, &[])
                .map_err(|Undefined(fluent)| StepFailure::UndefinedFluent { fluent }),
        )
    }

    /// The metric's direction, when the problem has a metric.
    pub fn metric_direction(&self) -> Option<MetricDirection> {
        self.metric.as_ref().map(|(d, _)| *d)
    }

    /// Runs `plan` from `start` and checks `goal` at the end.
    ///
    /// The cost is the metric's value in the final state when the problem has a metric
    /// (from an intermediate `start`, this includes the cost already accumulated in
    /// it); without a metric every step costs 1 and the cost is the plan's length.
    pub fn validate_from(&self, start: &State, plan: &Plan, goal: &Goal) -> Report {
        match self.run(start, plan) {
            Err((index, failure)) => Report::Invalid {
                step: index + 1,
                action: plan.steps[index].to_string(),
                reason: failure,
            },
            Ok(end) => {
                if let Some(unmet) = self.unmet(&end, goal) {
                    return Report::GoalNotReached { unmet };
                }
                let cost = match self.metric_value(&end) {
                    None => plan.steps.len() as f64,
                    Some(Ok(v)) => v,
                    Some(Err(reason)) => {
                        return Report::MetricUndefined {
                            reason: reason.to_string(),
                        }
                    }
                };
                log::debug!(
                    "valid plan of {} steps, cost {}",
                    plan.steps.len(),
                    format_cost(cost)
                );
                Report::Valid {
                    cost,
                    length: plan.steps.len(),
                }
            }
        }
    }

    /// Applies every step of `plan` from `start`; the final state, or the 0-based index
    /// of the first step that fails and why.
    pub fn run(&self, start: &State, plan: &Plan) -> Result<State, (usize, StepFailure)> {
        let mut state = start.clone();
        for (i, step) in plan.steps.iter().enumerate() {
            state = self.apply(&state, step).map_err(|f| (i, f))?;
        }
        Ok(state)
    }

    // ----- names and conversions ----------------------------------------------------

    /// The object of this name (case-insensitive).
    pub fn object(&self, name: &str) -> Option<ObjectId> {
        self.object_index
            .get(&name.to_lowercase())
            .map(|&o| ObjectId(o))
    }

    /// The name of an object, as declared.
    pub fn object_name(&self, object: ObjectId) -> &Name {
        &self.syms.objects[object.index()]
    }

    /// All objects, in declaration order (domain constants first).
    pub fn objects(&self) -> impl ExactSizeIterator<Item = ObjectId> {
        (0..self.syms.objects.len() as u32).map(ObjectId)
    }

    /// The objects of a type (subtypes included), or `None` for an unknown type.
    pub fn objects_of_type(&self, ty: &str) -> Option<impl Iterator<Item = ObjectId> + '_> {
        let &t = self.type_index.get(&ty.to_lowercase())?;
        Some(self.type_members[t as usize].iter().map(|&o| ObjectId(o)))
    }

    /// The predicate of this name (case-insensitive).
    pub fn predicate(&self, name: &str) -> Option<PredicateId> {
        self.predicate_index
            .get(&name.to_lowercase())
            .map(|&p| PredicateId(p))
    }

    /// The name of a predicate, as declared.
    pub fn predicate_name(&self, predicate: PredicateId) -> &Name {
        &self.syms.predicates[predicate.index()]
    }

    /// Whether a predicate is derived.
    pub fn is_derived(&self, predicate: PredicateId) -> bool {
        self.derived[predicate.index()]
    }

    /// The function of this name (case-insensitive).
    pub fn function(&self, name: &str) -> Option<FunctionId> {
        self.function_index
            .get(&name.to_lowercase())
            .map(|&f| FunctionId(f))
    }

    /// The value of a ground fluent in `state`, if defined.
    pub fn fluent(&self, state: &State, function: FunctionId, args: &[ObjectId]) -> Option<f64> {
        let key: Vec<u32> = std::iter::once(function.0)
            .chain(args.iter().map(|a| a.0))
            .collect();
        if self.function_arity.get(function.index()) != Some(&args.len()) {
            return None;
        }
        self.fluent_value(state, &key)
    }

    /// A fact as a PDDL atom with the declared spellings.
    pub fn to_atom(&self, fact: &Fact) -> Atom {
        Atom {
            predicate: self.syms.predicates[fact.predicate().index()].clone(),
            args: fact
                .args()
                .map(|o| Term::Const(self.syms.objects[o.index()].clone()))
                .collect(),
            span: Span::default(),
        }
    }

    /// A fact as PDDL text, such as `(on a b)`.
    pub fn fact_text(&self, fact: &Fact) -> String {
        let mut s = format!("({}", self.syms.predicates[fact.predicate().index()]);
        for o in fact.args() {
            s.push(' ');
            s.push_str(self.syms.objects[o.index()].original());
        }
        s.push(')');
        s
    }

    /// The state as a problem's `:init`: its basic atoms (sorted) and the values of all
    /// fluents, static ones included, so a new problem can start from it.
    pub fn to_init(&self, state: &State) -> Vec<InitElement> {
        let mut facts: Vec<&Fact> = state.basic.iter().collect();
        facts.sort();
        let mut init: Vec<InitElement> = facts
            .into_iter()
            .map(|f| InitElement::Atom(self.to_atom(f)))
            .collect();
        let mut fluents: Vec<(&Fact, f64)> = self
            .static_fluents
            .iter()
            .chain(state.fluents.iter())
            .map(|(k, v)| (k, *v))
            .collect();
        fluents.sort_by(|a, b| a.0.cmp(b.0));
        for (key, value) in fluents {
            let term = FunctionTerm {
                function: self.syms.functions[key.key()[0] as usize].clone(),
                args: key
                    .args()
                    .map(|o| Term::Const(self.syms.objects[o.index()].clone()))
                    .collect(),
                span: Span::default(),
            };
            init.push(InitElement::FunctionValue(term, value));
        }
        init
    }

    /// The text of a step for messages: `(action arg ...)` with declared spellings.
    pub fn action_text(&self, action: &GroundAction) -> String {
        let schema = &self.actions[action.action];
        let mut s = format!("({}", schema.name);
        for &o in &action.args {
            s.push(' ');
            s.push_str(self.syms.objects[o as usize].original());
        }
        s.push(')');
        s
    }
}
