//! Compiling a domain and problem into a [`World`]: types, objects, predicates and
//! functions interned; conditions, effects and expressions to slot-based forms; the
//! initial state and the static fluents.

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use super::{Goal, Schema, World};
use crate::pddl::ast::{
    Action, Atom, Condition, Domain, Effect, FunctionTerm, InitElement, Name, NumericExpr, Problem,
    Span, Term, Type, TypedName,
};
use crate::validate::condition::{stage, Arg, Cond, QVar, Symbols};
use crate::validate::derived::{Axioms, Rule};
use crate::validate::effect::{Eff, Expr};
use crate::validate::error::{Error, ErrorKind, Part};
use crate::validate::state::{Fact, State};
use crate::validate::MAX_CASES;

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

    pub(super) fn compile_goal_part(&self, c: &Condition, part: Part) -> Result<Goal, Error> {
        let mut scope = Scope::new(part);
        let cond = self.compile_cond(c, &mut scope)?;
        Ok(Goal {
            cond,
            slots: scope.max,
        })
    }

    pub(super) fn state_from_init_part(
        &self,
        init: &[InitElement],
        part: Part,
    ) -> Result<State, Error> {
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
}
