//! Semantic checks on a parsed domain, and on a problem against its domain.
//!
//! The parser only knows the syntax; these checks find what a planner would trip over:
//! undeclared predicates, functions, types, objects and constants, unbound variables,
//! wrong arities, arguments of the wrong type, duplicate declarations and unknown
//! requirement flags. Each is its own [`Error`] variant pointing at the line and
//! column of the offending node. The first error found is returned; harmless oddities
//! come back as [`Warning`]s.
//!
//! A domain may use constants that only its problems declare as objects (ALFRED's
//! domain names `SinkBasinType`, `KnifeType`... this way): [`check_domain`] accepts them
//! with a [`WarningKind::ConstantFromProblem`] warning, [`check_problem`] resolves them
//! against the problem's objects and fails if one is still missing.
//!
//! ```
//! use roblm::pddl::{self, check};
//! let d = pddl::parse_domain(
//!     "(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :effect (q ?x)))",
//!     "d.pddl",
//! )?;
//! let err = check::check_domain_in(&d, "d.pddl").unwrap_err();
//! assert_eq!(err.to_string(), "d.pddl:1:77: undeclared predicate `q`");
//! # Ok::<(), pddl::Error>(())
//! ```

use std::collections::{HashMap, HashSet};

use crate::pddl::ast::{
    Atom, Condition, Domain, Effect, FunctionTerm, InitElement, Name, NumericExpr, Problem, Span,
    Term, Type, TypedName,
};
use crate::pddl::error::{Error, Location, Warning, WarningKind};

/// The warnings of a check that passed.
pub type Checked = Vec<Warning>;

/// The requirement flags PDDL 1.2 through 3.1 define (lower case, without `:`).
pub const KNOWN_REQUIREMENTS: &[&str] = &[
    "strips",
    "typing",
    "negative-preconditions",
    "disjunctive-preconditions",
    "equality",
    "existential-preconditions",
    "universal-preconditions",
    "quantified-preconditions",
    "conditional-effects",
    "fluents",
    "numeric-fluents",
    "object-fluents",
    "adl",
    "durative-actions",
    "duration-inequalities",
    "continuous-effects",
    "derived-predicates",
    "timed-initial-literals",
    "preferences",
    "constraints",
    "action-costs",
    "goal-utilities",
    "action-expansions",
    "foreach-expansions",
    "dag-expansions",
    "domain-axioms",
    "subgoal-through-axioms",
    "subgoals-through-axioms",
    "safety-constraints",
    "expression-evaluation",
    "open-world",
    "true-negation",
    "ucpop",
];

/// True when `flag` (without `:`, any case) is a PDDL requirement.
pub fn is_known_requirement(flag: &str) -> bool {
    KNOWN_REQUIREMENTS
        .iter()
        .any(|r| r.eq_ignore_ascii_case(flag))
}

/// Checks a domain on its own; errors name the file `<domain>`.
pub fn check_domain(domain: &Domain) -> Result<Checked, Error> {
    check_domain_in(domain, "<domain>")
}

/// Checks a problem against its domain (and the domain itself); errors name the files
/// `<domain>` and `<problem>`.
pub fn check_problem(domain: &Domain, problem: &Problem) -> Result<Checked, Error> {
    check_problem_in(domain, "<domain>", problem, "<problem>")
}

/// Checks a domain on its own; errors and warnings name `file`.
pub fn check_domain_in(domain: &Domain, file: &str) -> Result<Checked, Error> {
    let scope = DomainScope::new(domain, file)?;
    let mut c = Checker::new(&scope, file, None);
    c.domain_bodies(domain)?;
    Ok(c.warnings)
}

/// Checks a problem against its domain, and the domain itself with the problem's objects
/// resolving the domain's undeclared constants. Errors in the domain name `domain_file`,
/// those in the problem `problem_file`.
pub fn check_problem_in(
    domain: &Domain,
    domain_file: &str,
    problem: &Problem,
    problem_file: &str,
) -> Result<Checked, Error> {
    let scope = DomainScope::new(domain, domain_file)?;
    let mut warnings = Vec::new();
    if problem.domain != domain.name {
        warnings.push(Warning {
            at: Location::new(problem_file, problem.domain_span),
            kind: WarningKind::DomainNameMismatch,
            message: format!(
                "the problem is for domain `{}`, checked against `{}`",
                problem.domain, domain.name
            ),
        });
    }
    for r in &problem.requirements {
        if !is_known_requirement(r.as_str()) {
            return Err(Error::UnknownRequirement {
                at: Location::new(problem_file, Span::default()),
                name: r.original().to_string(),
            });
        }
    }
    let mut objects: HashMap<&str, &Type> = HashMap::new();
    for o in &problem.objects {
        scope.check_type(&o.ty, problem_file, o.span)?;
        let redeclared =
            scope.constants.contains_key(o.name.as_str()) || objects.contains_key(o.name.as_str());
        if redeclared {
            warnings.push(Warning {
                at: Location::new(problem_file, o.span),
                kind: WarningKind::Redeclared,
                message: format!("object `{}` is declared more than once", o.name),
            });
        }
        objects.insert(o.name.as_str(), &o.ty);
    }
    // The domain's bodies, with the problem's objects standing in for missing constants.
    let mut dc = Checker::new(&scope, domain_file, Some(&objects));
    dc.domain_bodies(domain)?;
    warnings.extend(dc.warnings);

    let mut c = Checker::new(&scope, problem_file, Some(&objects));
    for e in &problem.init {
        match e {
            InitElement::Atom(a) | InitElement::NotAtom(a) => {
                c.not_derived(a)?;
                c.atom(a, &[])?
            }
            InitElement::FunctionValue(f, _) => c.function_term(f, &[])?,
        }
    }
    c.condition(&problem.goal, &mut Vec::new())?;
    if let Some(m) = &problem.metric {
        c.numeric(&m.expr, &[])?;
    }
    warnings.extend(c.warnings);
    Ok(warnings)
}

/// What a domain declares, by normalised name.
struct DomainScope<'d> {
    /// Each type's parents (`object` has none).
    types: HashMap<&'d str, Vec<&'d str>>,
    predicates: HashMap<&'d str, &'d [TypedName]>,
    functions: HashMap<&'d str, usize>,
    constants: HashMap<&'d str, &'d Type>,
    /// Predicates defined by `:derived` rules.
    derived: HashSet<&'d str>,
}

impl<'d> DomainScope<'d> {
    fn new(d: &'d Domain, file: &str) -> Result<Self, Error> {
        for r in &d.requirements {
            if !is_known_requirement(r.as_str()) {
                return Err(Error::UnknownRequirement {
                    at: Location::new(file, Span::default()),
                    name: r.original().to_string(),
                });
            }
        }
        let mut types: HashMap<&str, Vec<&str>> = HashMap::new();
        types.insert("object", Vec::new());
        for t in &d.types {
            let parents: Vec<&str> = match &t.ty {
                Type::Untyped => Vec::new(),
                Type::Named(n) => vec![n.as_str()],
                Type::Either(ns) => ns.iter().map(Name::as_str).collect(),
            };
            // A parent named only after `-` is declared by that use.
            for p in &parents {
                types.entry(p).or_default();
            }
            if t.name.as_str() != "object" {
                types.entry(t.name.as_str()).or_default().extend(parents);
            }
        }
        let mut scope = DomainScope {
            types,
            predicates: HashMap::new(),
            functions: HashMap::new(),
            constants: HashMap::new(),
            derived: HashSet::new(),
        };
        for c in &d.constants {
            scope.check_type(&c.ty, file, c.span)?;
            scope.constants.insert(c.name.as_str(), &c.ty);
        }
        for p in &d.predicates {
            if scope.predicates.contains_key(p.name.as_str()) {
                return Err(duplicate(file, p.span, "predicate", &p.name));
            }
            // Repeated names are harmless in a declaration (logistics has `(in ?obj ?obj)`).
            for q in &p.params {
                scope.check_type(&q.ty, file, q.span)?;
            }
            scope.predicates.insert(p.name.as_str(), &p.params);
        }
        for dp in &d.derived {
            scope.derived.insert(dp.head.name.as_str());
            scope.check_params(&dp.head.params, file)?;
            match scope.predicates.get(dp.head.name.as_str()) {
                Some(params) if params.len() != dp.head.params.len() => {
                    return Err(Error::WrongArity {
                        at: Location::new(file, dp.head.span),
                        what: "predicate",
                        name: dp.head.name.original().to_string(),
                        expected: params.len(),
                        found: dp.head.params.len(),
                    });
                }
                Some(_) => {}
                // A derived predicate declares itself when :predicates does not.
                None => {
                    scope
                        .predicates
                        .insert(dp.head.name.as_str(), &dp.head.params);
                }
            }
        }
        for f in &d.functions {
            if scope.functions.contains_key(f.name.as_str()) {
                return Err(duplicate(file, f.span, "function", &f.name));
            }
            if let Type::Named(n) = &f.ty {
                if n.as_str() != "number" {
                    scope.check_type(&f.ty, file, f.span)?;
                }
            }
            // ALFRED leaves function parameters untyped; typed ones must be declared.
            for q in &f.params {
                scope.check_type(&q.ty, file, q.span)?;
            }
            scope.functions.insert(f.name.as_str(), f.params.len());
        }
        let mut actions = HashSet::new();
        for a in &d.actions {
            if !actions.insert(a.name.as_str()) {
                return Err(duplicate(file, a.span, "action", &a.name));
            }
            scope.check_params(&a.params, file)?;
        }
        Ok(scope)
    }

    fn check_type(&self, ty: &Type, file: &str, span: Span) -> Result<(), Error> {
        let names: &[Name] = match ty {
            Type::Untyped => &[],
            Type::Named(n) => std::slice::from_ref(n),
            Type::Either(ns) => ns,
        };
        for n in names {
            if !self.types.contains_key(n.as_str()) {
                return Err(Error::UndeclaredType {
                    at: Location::new(file, span),
                    name: n.original().to_string(),
                });
            }
        }
        Ok(())
    }

    fn check_params(&self, params: &[TypedName], file: &str) -> Result<(), Error> {
        for (i, p) in params.iter().enumerate() {
            self.check_type(&p.ty, file, p.span)?;
            if params[..i].iter().any(|q| q.name == p.name) {
                return Err(duplicate(file, p.span, "parameter", &p.name));
            }
        }
        Ok(())
    }

    /// True when `sub` is `sup` or one of its descendants.
    fn is_subtype(&self, sub: &str, sup: &str) -> bool {
        if sup == "object" || sub == sup {
            return true;
        }
        let mut seen = HashSet::new();
        let mut stack = vec![sub];
        while let Some(t) = stack.pop() {
            if t == sup {
                return true;
            }
            if seen.insert(t) {
                if let Some(parents) = self.types.get(t) {
                    stack.extend(parents.iter().copied());
                }
            }
        }
        false
    }

    /// True when a value of type `value` may fill a parameter of type `param`.
    fn fits(&self, value: &Type, param: &Type) -> bool {
        let accepts = |v: &str| match param {
            Type::Untyped => true,
            Type::Named(p) => self.is_subtype(v, p.as_str()),
            Type::Either(ps) => ps.iter().any(|p| self.is_subtype(v, p.as_str())),
        };
        match value {
            Type::Untyped => accepts("object"),
            Type::Named(v) => accepts(v.as_str()),
            // An `either` object fits when each of its types does.
            Type::Either(vs) => vs.iter().all(|v| accepts(v.as_str())),
        }
    }
}

fn duplicate(file: &str, span: Span, what: &'static str, name: &Name) -> Error {
    Error::Duplicate {
        at: Location::new(file, span),
        what,
        name: name.original().to_string(),
    }
}

/// Walks bodies (conditions, effects, expressions) against a [`DomainScope`].
struct Checker<'s, 'd> {
    scope: &'s DomainScope<'d>,
    file: &'s str,
    /// The problem's objects; `None` when checking a domain alone.
    objects: Option<&'s HashMap<&'s str, &'s Type>>,
    warnings: Vec<Warning>,
    /// Constants already warned about, so each is reported once.
    warned: HashSet<String>,
}

/// A variable in scope: its name and type.
type Bound<'a> = (&'a str, &'a Type);

impl<'s, 'd> Checker<'s, 'd> {
    fn new(
        scope: &'s DomainScope<'d>,
        file: &'s str,
        objects: Option<&'s HashMap<&'s str, &'s Type>>,
    ) -> Self {
        Checker {
            scope,
            file,
            objects,
            warnings: Vec::new(),
            warned: HashSet::new(),
        }
    }

    fn at(&self, span: Span) -> Location {
        Location::new(self.file, span)
    }

    fn domain_bodies(&mut self, d: &'d Domain) -> Result<(), Error> {
        for a in &d.actions {
            let mut bound: Vec<Bound<'_>> =
                a.params.iter().map(|p| (p.name.as_str(), &p.ty)).collect();
            if let Some(c) = &a.precondition {
                self.condition(c, &mut bound)?;
            }
            if let Some(e) = &a.effect {
                self.effect(e, &mut bound)?;
            }
        }
        for dp in &d.derived {
            let mut bound: Vec<Bound<'_>> = dp
                .head
                .params
                .iter()
                .map(|p| (p.name.as_str(), &p.ty))
                .collect();
            self.condition(&dp.body, &mut bound)?;
        }
        Ok(())
    }

    /// The type of a term, or an error when it is unbound or undeclared. `None` for a
    /// domain constant left to the problem.
    fn term_type<'t>(
        &mut self,
        t: &'t Term,
        span: Span,
        bound: &[Bound<'t>],
    ) -> Result<Option<&'t Type>, Error>
    where
        's: 't,
        'd: 't,
    {
        match t {
            Term::Var(v) => match bound.iter().rev().find(|(n, _)| *n == v.as_str()) {
                Some((_, ty)) => Ok(Some(*ty)),
                None => Err(Error::UnboundVariable {
                    at: self.at(span),
                    name: v.original().to_string(),
                }),
            },
            Term::Const(c) => {
                if let Some(ty) = self.scope.constants.get(c.as_str()) {
                    return Ok(Some(*ty));
                }
                match self.objects {
                    Some(objects) => match objects.get(c.as_str()) {
                        Some(ty) => Ok(Some(*ty)),
                        None => Err(Error::UndeclaredObject {
                            at: self.at(span),
                            name: c.original().to_string(),
                        }),
                    },
                    None => {
                        if self.warned.insert(c.as_str().to_string()) {
                            self.warnings.push(Warning {
                                at: self.at(span),
                                kind: WarningKind::ConstantFromProblem,
                                message: format!(
                                    "constant `{c}` is not declared in the domain; problems must declare it"
                                ),
                            });
                        }
                        Ok(None)
                    }
                }
            }
        }
    }

    fn atom<'t>(&mut self, a: &'t Atom, bound: &[Bound<'t>]) -> Result<(), Error>
    where
        's: 't,
        'd: 't,
    {
        let Some(params) = self.scope.predicates.get(a.predicate.as_str()).copied() else {
            return Err(Error::UndeclaredPredicate {
                at: self.at(a.span),
                name: a.predicate.original().to_string(),
            });
        };
        if params.len() != a.args.len() {
            return Err(Error::WrongArity {
                at: self.at(a.span),
                what: "predicate",
                name: a.predicate.original().to_string(),
                expected: params.len(),
                found: a.args.len(),
            });
        }
        for (arg, param) in a.args.iter().zip(params) {
            let ty = self.term_type(arg, a.span, bound)?;
            // Variables may be narrowed by the rest of the condition; only objects and
            // constants are held to the parameter's type.
            if let (Term::Const(c), Some(ty)) = (arg, ty) {
                if !self.scope.fits(ty, &param.ty) {
                    return Err(Error::TypeMismatch {
                        at: self.at(a.span),
                        name: c.original().to_string(),
                        expected: type_text(&param.ty),
                        found: type_text(ty),
                    });
                }
            }
        }
        Ok(())
    }

    fn function_term<'t>(&mut self, f: &'t FunctionTerm, bound: &[Bound<'t>]) -> Result<(), Error>
    where
        's: 't,
        'd: 't,
    {
        let Some(&arity) = self.scope.functions.get(f.function.as_str()) else {
            return Err(Error::UndeclaredFunction {
                at: self.at(f.span),
                name: f.function.original().to_string(),
            });
        };
        if arity != f.args.len() {
            return Err(Error::WrongArity {
                at: self.at(f.span),
                what: "function",
                name: f.function.original().to_string(),
                expected: arity,
                found: f.args.len(),
            });
        }
        for arg in &f.args {
            self.term_type(arg, f.span, bound)?;
        }
        Ok(())
    }

    fn numeric<'t>(&mut self, x: &'t NumericExpr, bound: &[Bound<'t>]) -> Result<(), Error>
    where
        's: 't,
        'd: 't,
    {
        match x {
            NumericExpr::Number(_) => Ok(()),
            NumericExpr::Function(f) => self.function_term(f, bound),
            NumericExpr::Binary(_, a, b) => {
                self.numeric(a, bound)?;
                self.numeric(b, bound)
            }
            NumericExpr::Negate(a) => self.numeric(a, bound),
        }
    }

    fn quantified<'t>(
        &mut self,
        params: &'t [TypedName],
        bound: &mut Vec<Bound<'t>>,
    ) -> Result<usize, Error>
    where
        's: 't,
        'd: 't,
    {
        self.scope.check_params(params, self.file)?;
        let before = bound.len();
        bound.extend(params.iter().map(|p| (p.name.as_str(), &p.ty)));
        Ok(before)
    }

    fn condition<'t>(&mut self, c: &'t Condition, bound: &mut Vec<Bound<'t>>) -> Result<(), Error>
    where
        's: 't,
        'd: 't,
    {
        match c {
            Condition::Atom(a) => self.atom(a, bound),
            Condition::Equal(a, b, span) => {
                self.term_type(a, *span, bound)?;
                self.term_type(b, *span, bound)?;
                Ok(())
            }
            Condition::Not(inner) => self.condition(inner, bound),
            Condition::And(parts) | Condition::Or(parts) => {
                for p in parts {
                    self.condition(p, bound)?;
                }
                Ok(())
            }
            Condition::Imply(a, b) => {
                self.condition(a, bound)?;
                self.condition(b, bound)
            }
            Condition::Exists(params, body) | Condition::Forall(params, body) => {
                let before = self.quantified(params, bound)?;
                let r = self.condition(body, bound);
                bound.truncate(before);
                r
            }
        }
    }

    /// Derived atoms are computed from their rules: nothing else may set them.
    fn not_derived(&self, a: &crate::pddl::ast::Atom) -> Result<(), Error> {
        if self.scope.derived.contains(a.predicate.as_str()) {
            return Err(Error::DerivedSet {
                at: Location::new(self.file, a.span),
                name: a.predicate.original().to_string(),
            });
        }
        Ok(())
    }

    fn effect<'t>(&mut self, e: &'t Effect, bound: &mut Vec<Bound<'t>>) -> Result<(), Error>
    where
        's: 't,
        'd: 't,
    {
        match e {
            Effect::And(parts) => {
                for p in parts {
                    self.effect(p, bound)?;
                }
                Ok(())
            }
            Effect::Add(a) | Effect::Delete(a) => {
                self.not_derived(a)?;
                self.atom(a, bound)
            }
            Effect::Forall(params, body) => {
                let before = self.quantified(params, bound)?;
                let r = self.effect(body, bound);
                bound.truncate(before);
                r
            }
            Effect::When(c, body) => {
                self.condition(c, bound)?;
                self.effect(body, bound)
            }
            Effect::Assign(_, f, value) => {
                self.function_term(f, bound)?;
                self.numeric(value, bound)
            }
        }
    }
}

/// A type as PDDL writes it: `object`, `t` or `(either a b)`.
fn type_text(ty: &Type) -> String {
    match ty {
        Type::Untyped => "object".to_string(),
        Type::Named(n) => n.original().to_string(),
        Type::Either(ns) => {
            let names: Vec<&str> = ns.iter().map(Name::original).collect();
            format!("(either {})", names.join(" "))
        }
    }
}
