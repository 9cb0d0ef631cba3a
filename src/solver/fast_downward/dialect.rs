//! Rewrites a task into the PDDL dialect Fast Downward reads, without changing its meaning.
//!
//! Fast Downward accepts action costs only in the `:action-costs` form: effects
//! `(increase (total-cost) E)` where `E` is a non-negative integer or a static function
//! term, the metric `(:metric minimize (total-cost))`, and no other numeric fluents.
//! Tasks from ALFRED write costs differently: `(increase (totalCost) (distance ?a ?b))`
//! with a function `(distance ?from ?to)` whose parameters have no types, and no
//! `:action-costs` requirement. Its generated problems also declare some objects twice.
//! [`to_fast_downward`] rewrites such a task:
//!
//! - the cost function (the one the metric minimises, or else the only one that
//!   effects increase) is renamed `total-cost` everywhere;
//! - function declarations get the result type `number`, and untyped parameters of the
//!   functions that costs read get the type of the action parameters passed to them,
//!   when every use and every initial value agrees on one type;
//! - `:action-costs` joins the requirements, and `(= (total-cost) 0)` the initial state
//!   when the task has a metric and no initial cost;
//! - objects declared twice with the same type are declared once.
//!
//! Plans keep the same actions and the same costs. What cannot be expressed (fractional
//! or negative costs, a maximised or compound metric, costs on several functions) is an
//! [`Error::Unsupported`].
//!
//! ```
//! use roblm::pddl::ast::*;
//! use roblm::solver::fast_downward::dialect::to_fast_downward;
//!
//! let cost = FunctionTerm { function: Name::new("totalCost"), args: vec![], span: Span::default() };
//! let domain = Domain {
//!     name: Name::new("d"),
//!     functions: vec![FunctionDecl { name: Name::new("totalCost"), params: vec![], ty: Type::Untyped, span: Span::default() }],
//!     actions: vec![Action {
//!         name: Name::new("a"),
//!         params: vec![],
//!         precondition: None,
//!         effect: Some(Effect::Assign(AssignOp::Increase, cost.clone(), NumericExpr::Number(3.0))),
//!         span: Span::default(),
//!     }],
//!     ..Default::default()
//! };
//! let problem = Problem {
//!     name: Name::new("p"),
//!     domain: Name::new("d"),
//!     metric: Some(Metric { direction: MetricDirection::Minimize, expr: NumericExpr::Function(cost) }),
//!     ..Default::default()
//! };
//! let fd = to_fast_downward(&domain, &problem).unwrap();
//! assert_eq!(fd.domain.functions[0].name.as_str(), "total-cost");
//! assert!(fd.domain.requirements.contains(&Name::new("action-costs")));
//! assert_eq!(fd.problem.init.len(), 1); // (= (total-cost) 0)
//! ```

use std::collections::{HashMap, HashSet};

use crate::pddl::ast::{
    Action, AssignOp, Domain, Effect, FunctionTerm, InitElement, Metric, MetricDirection, Name,
    NumericExpr, Problem, Span, Term, Type, TypedName,
};
use crate::solver::Error;

/// The cost function's name in the `:action-costs` form.
pub const TOTAL_COST: &str = "total-cost";

/// A task in Fast Downward's dialect, and what was changed to get there.
#[derive(Debug, Clone, PartialEq)]
pub struct Converted {
    /// The rewritten domain.
    pub domain: Domain,
    /// The rewritten problem.
    pub problem: Problem,
    /// One line per change made (empty when the task was already in the dialect).
    pub changes: Vec<String>,
}

/// Rewrites `domain` and `problem` into Fast Downward's dialect (see the module docs).
pub fn to_fast_downward(domain: &Domain, problem: &Problem) -> Result<Converted, Error> {
    let mut domain = domain.clone();
    let mut problem = problem.clone();
    let mut changes = Vec::new();

    let increased = increased_functions(&domain)?;
    let cost_fn = choose_cost_function(&domain, &problem, &increased)?;
    if let Some(cost_fn) = &cost_fn {
        rename_cost_function(&mut domain, &mut problem, cost_fn, &mut changes)?;
        check_cost_values(&domain, &problem)?;
        type_cost_function_params(&mut domain, &problem, &mut changes);
    }
    for f in &mut domain.functions {
        if f.ty == Type::Untyped {
            f.ty = Type::Named(Name::new("number"));
        }
    }
    let has_cost_effects = domain
        .actions
        .iter()
        .any(|a| a.effect.as_ref().is_some_and(effect_has_cost));
    let action_costs = Name::new("action-costs");
    if has_cost_effects && !domain.requirements.contains(&action_costs) {
        domain.requirements.push(action_costs);
        changes.push("added requirement :action-costs".into());
    }
    if problem.metric.is_some() {
        let has_initial_cost = problem.init.iter().any(|e| {
            matches!(e, InitElement::FunctionValue(f, _)
                if f.function.as_str() == TOTAL_COST && f.args.is_empty())
        });
        if !has_initial_cost {
            problem
                .init
                .push(InitElement::FunctionValue(total_cost_term(), 0.0));
            changes.push("added (= (total-cost) 0) to the initial state".into());
        }
    }
    dedup_objects(&domain, &mut problem, &mut changes)?;
    Ok(Converted {
        domain,
        problem,
        changes,
    })
}

fn total_cost_term() -> FunctionTerm {
    FunctionTerm {
        function: Name::new(TOTAL_COST),
        args: Vec::new(),
        span: Span::default(),
    }
}

/// The functions that effects increase, with their arity; decreases are unsupported.
fn increased_functions(domain: &Domain) -> Result<HashMap<Name, usize>, Error> {
    fn walk(e: &Effect, out: &mut HashMap<Name, usize>, action: &Name) -> Result<(), Error> {
        match e {
            Effect::And(es) => es.iter().try_for_each(|e| walk(e, out, action)),
            Effect::Forall(_, e) | Effect::When(_, e) => walk(e, out, action),
            Effect::Add(_) | Effect::Delete(_) => Ok(()),
            Effect::Assign(AssignOp::Decrease, f, _) => Err(Error::Unsupported(format!(
                "action {action}: `decrease` of ({}) (Fast Downward supports only increasing action costs)",
                f.function
            ))),
            Effect::Assign(AssignOp::Increase, f, _) => {
                out.insert(f.function.clone(), f.args.len());
                Ok(())
            }
        }
    }
    let mut out = HashMap::new();
    for a in &domain.actions {
        if let Some(e) = &a.effect {
            walk(e, &mut out, &a.name)?;
        }
    }
    Ok(out)
}

/// The function that plays `total-cost`: the one the metric minimises, else the only
/// increased one. `None` when the task has no costs at all.
fn choose_cost_function(
    domain: &Domain,
    problem: &Problem,
    increased: &HashMap<Name, usize>,
) -> Result<Option<Name>, Error> {
    let from_metric = match &problem.metric {
        None => None,
        Some(Metric {
            direction: MetricDirection::Minimize,
            expr: NumericExpr::Function(f),
        }) if f.args.is_empty() => Some(f.function.clone()),
        Some(m) => {
            return Err(Error::Unsupported(format!(
                "metric {m:?}: Fast Downward supports only `minimize` of one cost function"
            )))
        }
    };
    let cost = match from_metric {
        Some(f) => Some(f),
        None if increased.len() == 1 => increased.keys().next().cloned(),
        None if increased.is_empty() => None,
        None => {
            return Err(Error::Unsupported(format!(
                "effects increase several functions ({}) and no metric says which is the cost",
                sorted_names(increased.keys())
            )))
        }
    };
    if let Some(cost) = &cost {
        let others: Vec<&Name> = increased.keys().filter(|f| *f != cost).collect();
        if !others.is_empty() {
            return Err(Error::Unsupported(format!(
                "effects increase ({}) besides the cost function ({cost}): Fast Downward supports only action costs",
                sorted_names(others.into_iter())
            )));
        }
        if increased.get(cost).is_some_and(|&arity| arity > 0) {
            return Err(Error::Unsupported(format!(
                "the cost function ({cost} ...) takes arguments"
            )));
        }
        if cost.as_str() != TOTAL_COST
            && domain
                .functions
                .iter()
                .any(|f| f.name.as_str() == TOTAL_COST)
        {
            return Err(Error::Unsupported(format!(
                "the cost function is ({cost}) but the domain also declares ({TOTAL_COST})"
            )));
        }
    }
    Ok(cost)
}

fn sorted_names<'a>(names: impl Iterator<Item = &'a Name>) -> String {
    let mut v: Vec<&str> = names.map(|n| n.original()).collect();
    v.sort_unstable();
    v.join(", ")
}

fn rename_cost_function(
    domain: &mut Domain,
    problem: &mut Problem,
    cost_fn: &Name,
    changes: &mut Vec<String>,
) -> Result<(), Error> {
    let total = Name::new(TOTAL_COST);
    let renamed = cost_fn.original() != TOTAL_COST;
    let rename = |f: &mut FunctionTerm| {
        if &f.function == cost_fn {
            f.function = total.clone();
        }
    };
    fn in_effect(e: &mut Effect, rename: &dyn Fn(&mut FunctionTerm)) {
        match e {
            Effect::And(es) => es.iter_mut().for_each(|e| in_effect(e, rename)),
            Effect::Forall(_, e) | Effect::When(_, e) => in_effect(e, rename),
            Effect::Add(_) | Effect::Delete(_) => {}
            Effect::Assign(_, f, _) => rename(f),
        }
    }
    let mut declared = false;
    for f in &mut domain.functions {
        if &f.name == cost_fn {
            f.name = total.clone();
            declared = true;
        }
    }
    if !declared {
        domain.functions.push(crate::pddl::ast::FunctionDecl {
            name: total.clone(),
            params: Vec::new(),
            ty: Type::Named(Name::new("number")),
            span: Span::default(),
        });
        changes.push(format!("declared the cost function ({TOTAL_COST})"));
    }
    for a in &mut domain.actions {
        if let Some(e) = &mut a.effect {
            in_effect(e, &rename);
        }
    }
    for e in &mut problem.init {
        if let InitElement::FunctionValue(f, _) = e {
            rename(f);
        }
    }
    if let Some(m) = &mut problem.metric {
        if let NumericExpr::Function(f) = &mut m.expr {
            rename(f);
        }
    }
    if renamed {
        changes.push(format!(
            "renamed the cost function ({cost_fn}) to ({TOTAL_COST})"
        ));
    }
    Ok(())
}

fn effect_has_cost(e: &Effect) -> bool {
    match e {
        Effect::And(es) => es.iter().any(effect_has_cost),
        Effect::Forall(_, e) | Effect::When(_, e) => effect_has_cost(e),
        Effect::Add(_) | Effect::Delete(_) => false,
        Effect::Assign(..) => true,
    }
}

/// Calls `visit(action, scope, cost_expr)` for each cost increase, with the typed
/// variables in scope there (action parameters, then enclosing `forall`s).
fn for_each_cost_expr<'a>(
    action: &'a Action,
    mut visit: impl FnMut(&'a Action, &[&'a TypedName], &'a NumericExpr),
) {
    fn walk<'a>(
        action: &'a Action,
        e: &'a Effect,
        scope: &mut Vec<&'a TypedName>,
        visit: &mut dyn FnMut(&'a Action, &[&'a TypedName], &'a NumericExpr),
    ) {
        match e {
            Effect::And(es) => es.iter().for_each(|e| walk(action, e, scope, visit)),
            Effect::When(_, e) => walk(action, e, scope, visit),
            Effect::Forall(params, e) => {
                let depth = scope.len();
                scope.extend(params.iter());
                walk(action, e, scope, visit);
                scope.truncate(depth);
            }
            Effect::Add(_) | Effect::Delete(_) => {}
            Effect::Assign(_, _, expr) => visit(action, scope, expr),
        }
    }
    if let Some(e) = &action.effect {
        let mut scope: Vec<&TypedName> = action.params.iter().collect();
        walk(action, e, &mut scope, &mut visit);
    }
}

/// Checks that every cost is a non-negative integer: literals in effects, and the
/// initial values of the functions that costs read. Fast Downward accepts nothing else.
fn check_cost_values(domain: &Domain, problem: &Problem) -> Result<(), Error> {
    let mut read: HashSet<Name> = HashSet::new();
    let mut failure = None;
    for a in &domain.actions {
        for_each_cost_expr(a, |action, _, expr| {
            if failure.is_some() {
                return;
            }
            match expr {
                NumericExpr::Number(v) => {
                    if let Err(e) = fd_cost(*v) {
                        failure = Some(format!("action {}: cost {e}", action.name))
                    }
                }
                NumericExpr::Function(f) if f.function.as_str() == TOTAL_COST => {
                    failure = Some(format!(
                        "action {}: the cost reads the cost function itself",
                        action.name
                    ))
                }
                NumericExpr::Function(f) => {
                    read.insert(f.function.clone());
                }
                NumericExpr::Binary(..) | NumericExpr::Negate(_) => {
                    failure = Some(format!(
                        "action {}: compound cost expression (Fast Downward accepts a number or one function term)",
                        action.name
                    ))
                }
            }
        });
    }
    if let Some(f) = failure {
        return Err(Error::Unsupported(f));
    }
    for e in &problem.init {
        if let InitElement::FunctionValue(f, v) = e {
            if !read.contains(&f.function) {
                continue;
            }
            if let Err(e) = fd_cost(*v) {
                let args: Vec<&str> = f.args.iter().map(|t| t.name().original()).collect();
                return Err(Error::Unsupported(format!(
                    "cost ({} {}): {e}",
                    f.function,
                    args.join(" ")
                )));
            }
        }
    }
    Ok(())
}

/// A cost Fast Downward can take: an action cost ([`crate::task::cost::action_cost`])
/// within its 32-bit signed integers.
fn fd_cost(v: f64) -> Result<crate::task::Cost, String> {
    match crate::task::cost::action_cost(v) {
        Err(e) => Err(e.to_string()),
        Ok(c) if c > i32::MAX as crate::task::Cost => Err(format!(
            "{v} is larger than Fast Downward's largest cost, {}",
            i32::MAX
        )),
        Ok(c) => Ok(c),
    }
}

/// Gives untyped parameters of cost functions the type that all their uses agree on.
fn type_cost_function_params(domain: &mut Domain, problem: &Problem, changes: &mut Vec<String>) {
    let constants: HashMap<&Name, &Type> =
        domain.constants.iter().map(|c| (&c.name, &c.ty)).collect();
    // function -> position -> the types seen there (None: a use with no single type).
    let mut seen: HashMap<Name, Vec<HashSet<Option<Name>>>> = HashMap::new();
    for a in &domain.actions {
        for_each_cost_expr(a, |_, scope, expr| {
            let NumericExpr::Function(f) = expr else {
                return;
            };
            let slots = seen
                .entry(f.function.clone())
                .or_insert_with(|| vec![HashSet::new(); f.args.len()]);
            if slots.len() != f.args.len() {
                // Arity mismatch: leave the declaration alone, FD will say what is wrong.
                slots.iter_mut().for_each(|s| {
                    s.insert(None);
                });
                return;
            }
            for (slot, arg) in slots.iter_mut().zip(&f.args) {
                let ty = match arg {
                    Term::Var(v) => scope.iter().rev().find(|p| &p.name == v).map(|p| &p.ty),
                    Term::Const(c) => constants.get(c).copied(),
                };
                slot.insert(match ty {
                    Some(Type::Named(t)) => Some(t.clone()),
                    _ => None,
                });
            }
        });
    }
    let parents: HashMap<&Name, &Type> = domain.types.iter().map(|t| (&t.name, &t.ty)).collect();
    let object_types: HashMap<&Name, &Type> = domain
        .constants
        .iter()
        .chain(&problem.objects)
        .map(|o| (&o.name, &o.ty))
        .collect();
    let is_a = |ty: &Type, wanted: &Name| -> bool {
        let Type::Named(mut t) = ty.clone() else {
            return false;
        };
        for _ in 0..=parents.len() {
            if &t == wanted {
                return true;
            }
            match parents.get(&t) {
                Some(Type::Named(p)) => t = p.clone(),
                _ => return false,
            }
        }
        false
    };
    for decl in &mut domain.functions {
        let Some(slots) = seen.get(&decl.name) else {
            continue;
        };
        if slots.len() != decl.params.len() {
            continue;
        }
        for (i, (param, slot)) in decl.params.iter_mut().zip(slots).enumerate() {
            if param.ty != Type::Untyped || slot.len() != 1 {
                continue;
            }
            let Some(Some(ty)) = slot.iter().next() else {
                continue;
            };
            let values_agree = problem.init.iter().all(|e| match e {
                InitElement::FunctionValue(f, _) if f.function == decl.name => {
                    f.args.get(i).is_some_and(|arg| {
                        object_types
                            .get(arg.name())
                            .is_some_and(|object_ty| is_a(object_ty, ty))
                    })
                }
                _ => true,
            });
            if values_agree {
                param.ty = Type::Named(ty.clone());
                changes.push(format!(
                    "typed parameter ?{} of ({}) as {ty}",
                    param.name, decl.name
                ));
            }
        }
    }
}

/// Drops repeated object declarations of the same type; a name declared with two
/// different types is an invalid task.
fn dedup_objects(
    domain: &Domain,
    problem: &mut Problem,
    changes: &mut Vec<String>,
) -> Result<(), Error> {
    let mut declared: HashMap<Name, Type> = domain
        .constants
        .iter()
        .map(|c| (c.name.clone(), c.ty.clone()))
        .collect();
    let mut kept = Vec::with_capacity(problem.objects.len());
    for o in problem.objects.drain(..) {
        match declared.get(&o.name) {
            Some(ty) if *ty == o.ty => {
                changes.push(format!(
                    "dropped the repeated declaration of object {}",
                    o.name
                ));
            }
            Some(ty) => {
                return Err(Error::InvalidTask(format!(
                    "object {} is declared as {} and as {}",
                    o.name,
                    type_text(ty),
                    type_text(&o.ty)
                )))
            }
            None => {
                declared.insert(o.name.clone(), o.ty.clone());
                kept.push(o);
            }
        }
    }
    problem.objects = kept;
    Ok(())
}

fn type_text(ty: &Type) -> String {
    match ty {
        Type::Untyped => "object".into(),
        Type::Named(n) => n.original().to_string(),
        Type::Either(ns) => {
            let names: Vec<&str> = ns.iter().map(|n| n.original()).collect();
            format!("(either {})", names.join(" "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pddl::ast::{Atom, Condition, FunctionDecl};

    fn tn(name: &str, ty: Option<&str>) -> TypedName {
        TypedName {
            name: Name::new(name),
            ty: ty.map_or(Type::Untyped, |t| Type::Named(Name::new(t))),
            span: Span::default(),
        }
    }

    fn fterm(f: &str, args: &[Term]) -> FunctionTerm {
        FunctionTerm {
            function: Name::new(f),
            args: args.to_vec(),
            span: Span::default(),
        }
    }

    fn var(v: &str) -> Term {
        Term::Var(Name::new(v))
    }

    fn obj(v: &str) -> Term {
        Term::Const(Name::new(v))
    }

    /// An ALFRED-style task: `(increase (totalCost) (distance ?from ?to))`.
    fn alfred_like() -> (Domain, Problem) {
        let at = |l: &str| Atom {
            predicate: Name::new("at"),
            args: vec![var(l)],
            span: Span::default(),
        };
        let domain = Domain {
            name: Name::new("nav"),
            requirements: vec![Name::new("adl")],
            types: vec![tn("location", None)],
            functions: vec![
                FunctionDecl {
                    name: Name::new("distance"),
                    params: vec![tn("from", None), tn("to", None)],
                    ty: Type::Untyped,
                    span: Span::default(),
                },
                FunctionDecl {
                    name: Name::new("totalCost"),
                    params: vec![],
                    ty: Type::Untyped,
                    span: Span::default(),
                },
            ],
            actions: vec![Action {
                name: Name::new("GotoLocation"),
                params: vec![tn("a", Some("location")), tn("b", Some("location"))],
                precondition: Some(Condition::Atom(at("a"))),
                effect: Some(Effect::And(vec![
                    Effect::Add(at("b")),
                    Effect::Delete(at("a")),
                    Effect::Assign(
                        AssignOp::Increase,
                        fterm("totalCost", &[]),
                        NumericExpr::Function(fterm("distance", &[var("a"), var("b")])),
                    ),
                ])),
                span: Span::default(),
            }],
            ..Default::default()
        };
        let problem = Problem {
            name: Name::new("p"),
            domain: Name::new("nav"),
            objects: vec![
                tn("l1", Some("location")),
                tn("l2", Some("location")),
                tn("l1", Some("location")),
            ],
            init: vec![
                InitElement::FunctionValue(fterm("distance", &[obj("l1"), obj("l2")]), 7.0),
                InitElement::FunctionValue(fterm("distance", &[obj("l2"), obj("l1")]), 7.0),
            ],
            metric: Some(Metric {
                direction: MetricDirection::Minimize,
                expr: NumericExpr::Function(fterm("totalCost", &[])),
            }),
            ..Default::default()
        };
        (domain, problem)
    }

    #[test]
    fn alfred_costs_become_action_costs() {
        let (d, p) = alfred_like();
        let c = to_fast_downward(&d, &p).unwrap();
        assert!(c.domain.requirements.contains(&Name::new("action-costs")));
        let names: Vec<&str> = c.domain.functions.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["distance", "total-cost"]);
        let distance = &c.domain.functions[0];
        assert!(distance
            .params
            .iter()
            .all(|p| p.ty == Type::Named(Name::new("location"))));
        assert!(c
            .domain
            .functions
            .iter()
            .all(|f| f.ty == Type::Named(Name::new("number"))));
        let Some(Effect::And(effects)) = &c.domain.actions[0].effect else {
            panic!("effect shape changed");
        };
        let Effect::Assign(AssignOp::Increase, target, NumericExpr::Function(value)) = &effects[2]
        else {
            panic!("cost effect lost");
        };
        assert_eq!(target.function.as_str(), TOTAL_COST);
        assert_eq!(value.function.as_str(), "distance");
        let metric = c.problem.metric.as_ref().unwrap();
        assert_eq!(metric.expr, NumericExpr::Function(fterm(TOTAL_COST, &[])));
        assert!(c
            .problem
            .init
            .contains(&InitElement::FunctionValue(fterm(TOTAL_COST, &[]), 0.0)));
        // The distances are untouched.
        assert!(c.problem.init.contains(&InitElement::FunctionValue(
            fterm("distance", &[obj("l1"), obj("l2")]),
            7.0
        )));
        assert_eq!(c.problem.objects.len(), 2, "duplicate object kept");
        assert!(!c.changes.is_empty());
    }

    #[test]
    fn conversion_is_idempotent() {
        let (d, p) = alfred_like();
        let once = to_fast_downward(&d, &p).unwrap();
        let twice = to_fast_downward(&once.domain, &once.problem).unwrap();
        assert_eq!(twice.domain, once.domain);
        assert_eq!(twice.problem, once.problem);
        assert!(twice.changes.is_empty(), "{:?}", twice.changes);
    }

    #[test]
    fn function_params_stay_untyped_when_values_disagree() {
        let (d, mut p) = alfred_like();
        p.objects.push(tn("agent1", Some("agent")));
        p.init.push(InitElement::FunctionValue(
            fterm("distance", &[obj("agent1"), obj("l1")]),
            3.0,
        ));
        let c = to_fast_downward(&d, &p).unwrap();
        let params = &c.domain.functions[0].params;
        assert_eq!(params[0].ty, Type::Untyped);
        assert_eq!(params[1].ty, Type::Named(Name::new("location")));
    }

    #[test]
    fn fractional_or_negative_costs_are_unsupported() {
        let (d, mut p) = alfred_like();
        p.init.push(InitElement::FunctionValue(
            fterm("distance", &[obj("l1"), obj("l1")]),
            0.5,
        ));
        let e = to_fast_downward(&d, &p).unwrap_err();
        assert!(
            matches!(&e, Error::Unsupported(m) if m.contains("0.5")),
            "{e}"
        );
        let (mut d, p) = alfred_like();
        if let Some(Effect::And(es)) = &mut d.actions[0].effect {
            es[2] = Effect::Assign(
                AssignOp::Increase,
                fterm("totalCost", &[]),
                NumericExpr::Number(-1.0),
            );
        }
        assert!(matches!(
            to_fast_downward(&d, &p),
            Err(Error::Unsupported(_))
        ));
    }

    #[test]
    fn maximise_and_decrease_are_unsupported() {
        let (d, mut p) = alfred_like();
        p.metric.as_mut().unwrap().direction = MetricDirection::Maximize;
        assert!(matches!(
            to_fast_downward(&d, &p),
            Err(Error::Unsupported(_))
        ));
        let (mut d, p) = alfred_like();
        if let Some(Effect::And(es)) = &mut d.actions[0].effect {
            es[2] = Effect::Assign(
                AssignOp::Decrease,
                fterm("totalCost", &[]),
                NumericExpr::Number(1.0),
            );
        }
        assert!(matches!(
            to_fast_downward(&d, &p),
            Err(Error::Unsupported(_))
        ));
    }

    #[test]
    fn costs_without_metric_still_use_the_dialect() {
        let (d, mut p) = alfred_like();
        p.metric = None;
        let c = to_fast_downward(&d, &p).unwrap();
        assert!(c
            .domain
            .functions
            .iter()
            .any(|f| f.name.as_str() == TOTAL_COST));
        assert!(c.problem.metric.is_none());
        assert!(!c.problem.init.iter().any(
            |e| matches!(e, InitElement::FunctionValue(f, _) if f.function.as_str() == TOTAL_COST)
        ));
    }

    #[test]
    fn an_object_with_two_types_is_invalid() {
        let (d, mut p) = alfred_like();
        p.objects.push(tn("l2", Some("agent")));
        assert!(matches!(
            to_fast_downward(&d, &p),
            Err(Error::InvalidTask(m)) if m.contains("l2")
        ));
    }

    #[test]
    fn tasks_without_costs_are_left_alone() {
        let (mut d, mut p) = alfred_like();
        d.functions.clear();
        if let Some(Effect::And(es)) = &mut d.actions[0].effect {
            es.truncate(2);
        }
        p.metric = None;
        p.init.clear();
        p.objects.truncate(2);
        let c = to_fast_downward(&d, &p).unwrap();
        assert_eq!(c.domain, d);
        assert_eq!(c.problem, p);
        assert!(c.changes.is_empty());
    }
}
