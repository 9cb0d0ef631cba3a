//! Unit tests on ASTs built in code (the parser is tested on its own).

use super::*;
use crate::pddl::ast::*;

fn name(s: &str) -> Name {
    Name::new(s)
}

fn var(s: &str) -> Term {
    Term::Var(name(s))
}

fn obj(s: &str) -> Term {
    Term::Const(name(s))
}

fn atom(p: &str, args: Vec<Term>) -> Atom {
    Atom {
        predicate: name(p),
        args,
        span: Span::default(),
    }
}

fn cond(p: &str, args: Vec<Term>) -> Condition {
    Condition::Atom(atom(p, args))
}

fn param(n: &str, ty: &str) -> TypedName {
    TypedName {
        name: name(n),
        ty: if ty.is_empty() {
            Type::Untyped
        } else {
            Type::Named(name(ty))
        },
        span: Span::default(),
    }
}

fn pred(n: &str, params: &[(&str, &str)]) -> PredicateDecl {
    PredicateDecl {
        name: name(n),
        params: params.iter().map(|(p, t)| param(p, t)).collect(),
        span: Span::default(),
    }
}

fn action(n: &str, params: &[(&str, &str)], pre: Condition, eff: Effect) -> Action {
    Action {
        name: name(n),
        params: params.iter().map(|(p, t)| param(p, t)).collect(),
        precondition: Some(pre),
        effect: Some(eff),
        span: Span::default(),
    }
}

fn step(a: &str, args: &[&str]) -> PlanStep {
    PlanStep {
        action: name(a),
        args: args.iter().map(|s| name(s)).collect(),
        span: Span::default(),
    }
}

fn plan(steps: Vec<PlanStep>) -> Plan {
    Plan { steps }
}

fn objects(names: &[&str], ty: &str) -> Vec<TypedName> {
    names.iter().map(|n| param(n, ty)).collect()
}

/// A light with a toggle whose two conditional effects read the pre-state.
fn toggle_domain() -> Domain {
    Domain {
        name: name("light"),
        predicates: vec![pred("on", &[])],
        actions: vec![action(
            "toggle",
            &[],
            Condition::And(vec![]),
            Effect::And(vec![
                Effect::When(
                    cond("on", vec![]),
                    Box::new(Effect::Delete(atom("on", vec![]))),
                ),
                Effect::When(
                    Condition::Not(Box::new(cond("on", vec![]))),
                    Box::new(Effect::Add(atom("on", vec![]))),
                ),
            ]),
        )],
        ..Default::default()
    }
}

#[test]
fn conditional_effects_read_the_pre_state() {
    let domain = toggle_domain();
    let problem = Problem {
        name: name("p"),
        init: vec![InitElement::Atom(atom("on", vec![]))],
        goal: Condition::Not(Box::new(cond("on", vec![]))),
        ..Default::default()
    };
    let v = Validator::new(&domain, &problem).unwrap();
    // Evaluated one after the other, the second `when` would switch the light back on.
    assert_eq!(
        v.validate(&plan(vec![step("toggle", &[])])).to_string(),
        "valid, cost 1"
    );
    let report = v.validate(&plan(vec![step("toggle", &[]), step("toggle", &[])]));
    assert_eq!(
        report.to_string(),
        "invalid: goal not reached: (not (on)) is false"
    );
}

/// `move ?from ?to` with `?from = ?to`: the add wins over the delete.
#[test]
fn deletes_apply_before_adds() {
    let domain = Domain {
        name: name("walk"),
        predicates: vec![pred("at", &[("l", "")])],
        actions: vec![action(
            "move",
            &[("from", ""), ("to", "")],
            cond("at", vec![var("from")]),
            Effect::And(vec![
                Effect::Add(atom("at", vec![var("to")])),
                Effect::Delete(atom("at", vec![var("from")])),
            ]),
        )],
        ..Default::default()
    };
    let problem = Problem {
        name: name("p"),
        objects: objects(&["a", "b"], ""),
        init: vec![InitElement::Atom(atom("at", vec![obj("a")]))],
        goal: cond("at", vec![obj("a")]),
        ..Default::default()
    };
    let v = Validator::new(&domain, &problem).unwrap();
    assert!(v
        .validate(&plan(vec![step("move", &["a", "a"])]))
        .is_valid());
    let report = v.validate(&plan(vec![step("move", &["a", "b"])]));
    assert_eq!(
        report.to_string(),
        "invalid: goal not reached: (at a) is false"
    );
}

/// Reachability as a recursive derived predicate, and its negation one stratum up.
fn graph_domain() -> Domain {
    let reach_body = Condition::Or(vec![
        cond("start", vec![var("x")]),
        Condition::Exists(
            vec![param("y", "node")],
            Box::new(Condition::And(vec![
                cond("reach", vec![var("y")]),
                cond("edge", vec![var("y"), var("x")]),
            ])),
        ),
    ]);
    Domain {
        name: name("graph"),
        types: vec![param("node", "")],
        predicates: vec![
            pred("start", &[("x", "node")]),
            pred("edge", &[("x", "node"), ("y", "node")]),
            pred("reach", &[("x", "node")]),
            pred("cut-off", &[("x", "node")]),
        ],
        actions: vec![action(
            "link",
            &[("a", "node"), ("b", "node")],
            Condition::Not(Box::new(cond("reach", vec![var("b")]))),
            Effect::Add(atom("edge", vec![var("a"), var("b")])),
        )],
        derived: vec![
            DerivedPredicate {
                head: pred("reach", &[("x", "node")]),
                body: reach_body,
                span: Span::default(),
            },
            DerivedPredicate {
                head: pred("cut-off", &[("x", "node")]),
                body: Condition::Not(Box::new(cond("reach", vec![var("x")]))),
                span: Span::default(),
            },
        ],
        ..Default::default()
    }
}

fn graph_problem(goal: Condition) -> Problem {
    Problem {
        name: name("p"),
        objects: objects(&["n1", "n2", "n3", "n4"], "node"),
        init: vec![
            InitElement::Atom(atom("start", vec![obj("n1")])),
            InitElement::Atom(atom("edge", vec![obj("n1"), obj("n2")])),
        ],
        goal,
        ..Default::default()
    }
}

#[test]
fn derived_predicates_reach_their_fixpoint_by_strata() {
    let domain = graph_domain();
    let goal = Condition::And(vec![
        cond("reach", vec![obj("n4")]),
        cond("cut-off", vec![obj("n3")]),
    ]);
    let v = Validator::new(&domain, &graph_problem(goal)).unwrap();
    let world = v.world();
    let init = world.initial_state();
    let check = |s: &State, c: Condition| world.check(s, &c).unwrap();
    assert!(check(init, cond("reach", vec![obj("n2")])));
    assert!(check(init, cond("cut-off", vec![obj("n3")])));
    // n2 -> n4 makes n4 reachable through two derivation rounds; n3 stays cut off.
    assert!(v
        .validate(&plan(vec![step("link", &["n2", "n4"])]))
        .is_valid());
    // Linking n2 -> n3 -> n4 reaches n3: the negated derived atom is false at the end.
    let report = v.validate(&plan(vec![
        step("link", &["n2", "n3"]),
        step("link", &["n3", "n4"]),
    ]));
    assert_eq!(
        report.to_string(),
        "invalid: goal not reached: (cut-off n3) is false"
    );
    // A precondition on a derived atom.
    let report = v.validate(&plan(vec![
        step("link", &["n1", "n3"]),
        step("link", &["n2", "n3"]),
    ]));
    assert_eq!(
        report.to_string(),
        "invalid: step 2 (link n2 n3): precondition (not (reach n3)) is false"
    );
}

#[test]
fn unstratified_negation_is_an_input_error() {
    let mut domain = graph_domain();
    domain.derived[0].body = Condition::Not(Box::new(cond("cut-off", vec![var("x")])));
    let e = Validator::new(&domain, &graph_problem(Condition::And(vec![]))).unwrap_err();
    assert!(matches!(e.kind, ErrorKind::NotStratified(_)), "{e}");
}

#[test]
fn derived_atoms_cannot_be_set() {
    let mut domain = graph_domain();
    domain.actions[0].effect = Some(Effect::Add(atom("reach", vec![var("b")])));
    let e = Validator::new(&domain, &graph_problem(Condition::And(vec![]))).unwrap_err();
    assert_eq!(e.kind, ErrorKind::DerivedSet("reach".into()));
}

/// Travel with `(increase (total-cost) (dist ?a ?b))` read from the init.
fn travel(metric: bool) -> (Domain, Problem) {
    let cost = |from: &str, to: &str| FunctionTerm {
        function: name("dist"),
        args: vec![obj(from), obj(to)],
        span: Span::default(),
    };
    let total = FunctionTerm {
        function: name("total-cost"),
        args: vec![],
        span: Span::default(),
    };
    let domain = Domain {
        name: name("travel"),
        predicates: vec![pred("at", &[("l", "")])],
        functions: vec![
            FunctionDecl {
                name: name("dist"),
                params: vec![param("a", ""), param("b", "")],
                ty: Type::Untyped,
                span: Span::default(),
            },
            FunctionDecl {
                name: name("total-cost"),
                params: vec![],
                ty: Type::Named(name("number")),
                span: Span::default(),
            },
        ],
        actions: vec![action(
            "go",
            &[("a", ""), ("b", "")],
            cond("at", vec![var("a")]),
            Effect::And(vec![
                Effect::Delete(atom("at", vec![var("a")])),
                Effect::Add(atom("at", vec![var("b")])),
                Effect::Assign(
                    AssignOp::Increase,
                    total.clone(),
                    NumericExpr::Function(FunctionTerm {
                        function: name("dist"),
                        args: vec![var("a"), var("b")],
                        span: Span::default(),
                    }),
                ),
            ]),
        )],
        ..Default::default()
    };
    let problem = Problem {
        name: name("p"),
        objects: objects(&["x", "y", "z"], ""),
        init: vec![
            InitElement::Atom(atom("at", vec![obj("x")])),
            InitElement::FunctionValue(total.clone(), 0.0),
            InitElement::FunctionValue(cost("x", "y"), 2.5),
            InitElement::FunctionValue(cost("y", "z"), 4.0),
        ],
        goal: cond("at", vec![obj("z")]),
        metric: metric.then_some(Metric {
            direction: MetricDirection::Minimize,
            expr: NumericExpr::Function(total),
        }),
        ..Default::default()
    };
    (domain, problem)
}

#[test]
fn costs_follow_the_metric() {
    let route = plan(vec![step("go", &["x", "y"]), step("go", &["y", "z"])]);
    let (d, p) = travel(true);
    let v = Validator::new(&d, &p).unwrap();
    assert_eq!(v.validate(&route).cost(), Some(6.5));
    assert_eq!(v.validate(&route).to_string(), "valid, cost 6.5");
    let end = v.world().run(v.world().initial_state(), &route).unwrap();
    let total = v.world().function("TOTAL-COST").unwrap();
    assert_eq!(v.world().fluent(&end, total, &[]), Some(6.5));
    // Without a metric every step costs 1.
    let (d, p) = travel(false);
    let v = Validator::new(&d, &p).unwrap();
    assert_eq!(v.validate(&route).cost(), Some(2.0));
    // A distance missing from the init is a plan error.
    let report = v.validate(&plan(vec![step("go", &["x", "z"])]));
    assert_eq!(
        report.to_string(),
        "invalid: step 1 (go x z): fluent (dist x z) has no value"
    );
}

#[test]
fn plan_errors_name_the_step() {
    let (d, p) = travel(true);
    let v = Validator::new(&d, &p).unwrap();
    let cases = [
        (step("fly", &["x", "y"]), "unknown action `fly`"),
        (step("go", &["x"]), "`go` takes 2 arguments, got 1"),
        (step("go", &["x", "w"]), "unknown object `w`"),
        (step("go", &["y", "z"]), "precondition (at y) is false"),
    ];
    for (s, why) in cases {
        let text = s.to_string();
        let report = v.validate(&plan(vec![s]));
        assert_eq!(report.to_string(), format!("invalid: step 1 {text}: {why}"));
    }
}

#[test]
fn names_are_case_insensitive() {
    let (d, p) = travel(true);
    let v = Validator::new(&d, &p).unwrap();
    let route = plan(vec![step("GO", &["X", "Y"]), step("Go", &["y", "Z"])]);
    assert!(v.validate(&route).is_valid());
}

#[test]
fn forall_failures_are_ground() {
    // `clean-all` needs every box empty; the failing box is named.
    let domain = Domain {
        name: name("boxes"),
        types: vec![param("box", ""), param("item", "")],
        predicates: vec![
            pred("in", &[("i", "item"), ("b", "box")]),
            pred("done", &[]),
        ],
        actions: vec![action(
            "finish",
            &[],
            Condition::Forall(
                vec![param("b", "box")],
                Box::new(Condition::Forall(
                    vec![param("i", "item")],
                    Box::new(Condition::Not(Box::new(cond(
                        "in",
                        vec![var("i"), var("b")],
                    )))),
                )),
            ),
            Effect::Add(atom("done", vec![])),
        )],
        ..Default::default()
    };
    let mut objs = objects(&["b1", "b2"], "box");
    objs.extend(objects(&["apple"], "item"));
    let problem = Problem {
        name: name("p"),
        objects: objs,
        init: vec![InitElement::Atom(atom("in", vec![obj("apple"), obj("b2")]))],
        goal: cond("done", vec![]),
        ..Default::default()
    };
    let v = Validator::new(&domain, &problem).unwrap();
    assert_eq!(
        v.validate(&plan(vec![step("finish", &[])])).to_string(),
        "invalid: step 1 (finish): precondition (not (in apple b2)) is false"
    );
    // A type mismatch in a step is reported with the parameter.
    let world = v.world();
    let goal = world
        .compile_goal(&Condition::Exists(
            vec![param("b", "box")],
            Box::new(cond("in", vec![obj("apple"), var("b")])),
        ))
        .unwrap();
    assert!(world.holds(world.initial_state(), &goal));
    let none = world
        .compile_goal(&Condition::Exists(
            vec![param("b", "box")],
            Box::new(cond("in", vec![obj("apple"), var("b")])).clone(),
        ))
        .unwrap();
    let empty = world.state_from_init(&[]).unwrap();
    assert_eq!(
        world.unmet(&empty, &none).as_deref(),
        Some("(exists (?b - box) (in apple ?b))")
    );
}

#[test]
fn constants_declared_only_in_the_problem_resolve() {
    // The domain names `KnifeType` that only the problem declares.
    let domain = Domain {
        name: name("kitchen"),
        types: vec![param("otype", "")],
        predicates: vec![pred("sharp", &[("t", "otype")]), pred("ok", &[])],
        actions: vec![action(
            "check",
            &[],
            cond("sharp", vec![obj("KnifeType")]),
            Effect::Add(atom("ok", vec![])),
        )],
        ..Default::default()
    };
    let problem = Problem {
        name: name("p"),
        objects: objects(&["knifetype"], "otype"),
        init: vec![InitElement::Atom(atom("sharp", vec![obj("KNIFETYPE")]))],
        goal: cond("ok", vec![]),
        ..Default::default()
    };
    let v = Validator::new(&domain, &problem).unwrap();
    assert!(v.validate(&plan(vec![step("check", &[])])).is_valid());
    let e = Validator::new(&domain, &Problem::default()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::UnknownObject("KnifeType".into()));
}

#[test]
fn states_round_trip_through_init() {
    let (d, p) = travel(true);
    let v = Validator::new(&d, &p).unwrap();
    let world = v.world();
    let next = world
        .apply(world.initial_state(), &step("go", &["x", "y"]))
        .unwrap();
    let again = world.state_from_init(&world.to_init(&next)).unwrap();
    assert_eq!(again, next);
    assert_ne!(&again, world.initial_state());
}
