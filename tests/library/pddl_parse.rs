//! The parser on the constructs it models and on malformed input.

use crate::common;

use roblm::pddl::ast::{
    AssignOp, BinaryOp, Condition, Effect, InitElement, MetricDirection, NumericExpr, Term, Type,
};
use roblm::pddl::{self, Error, Name};

fn features() -> (pddl::Domain, pddl::Problem) {
    let d = pddl::parse_domain_file(common::data("pddl/features_domain.pddl")).unwrap();
    let p = pddl::parse_problem_file(common::data("pddl/features_problem.pddl")).unwrap();
    (d, p)
}

#[test]
fn domain_sections_are_read_whatever_their_case() {
    let (d, _) = features();
    assert_eq!(d.name, Name::new("features"));
    assert_eq!(d.name.original(), "Features");
    let reqs: Vec<&str> = d.requirements.iter().map(Name::as_str).collect();
    assert_eq!(reqs, ["adl", "derived-predicates", "action-costs"]);
    let types: Vec<(&str, Type)> = d
        .types
        .iter()
        .map(|t| (t.name.as_str(), t.ty.clone()))
        .collect();
    assert_eq!(
        types,
        [
            ("room", Type::Named("object".into())),
            ("box", Type::Named("object".into())),
            ("crate", Type::Named("box".into())),
            ("robot", Type::Untyped),
        ]
    );
    assert_eq!(
        d.constants[1].ty,
        Type::Either(vec!["box".into(), "crate".into()])
    );
    assert_eq!(d.predicates.len(), 6);
    assert_eq!(d.predicates[3].params[0].ty, Type::Named("room".into()));
    assert_eq!(d.functions.len(), 2);
    assert_eq!(d.functions[0].ty, Type::Named("number".into()));
    assert_eq!(d.functions[1].ty, Type::Untyped);
    assert_eq!(d.functions[1].params[0].ty, Type::Untyped);
    assert_eq!(d.derived.len(), 1);
    assert!(matches!(d.derived[0].body, Condition::Or(ref v) if v.len() == 2));
    assert_eq!(d.actions.len(), 2);
}

#[test]
fn conditions_and_effects_keep_their_structure() {
    let (d, _) = features();
    let mv = &d.actions[0];
    assert_eq!(mv.params.len(), 3);
    let Some(Condition::And(pre)) = &mv.precondition else {
        panic!("precondition {:?}", mv.precondition)
    };
    assert!(matches!(&pre[2], Condition::Not(inner)
        if matches!(**inner, Condition::Equal(Term::Var(_), Term::Var(_), _))));
    assert!(matches!(&pre[3], Condition::Imply(_, b) if matches!(**b, Condition::Forall(..))));
    let Some(Effect::And(eff)) = &mv.effect else {
        panic!("effect {:?}", mv.effect)
    };
    assert!(matches!(&eff[0], Effect::Delete(a) if a.predicate.as_str() == "at"));
    assert!(matches!(&eff[2], Effect::Forall(_, body) if matches!(**body, Effect::When(..))));
    assert!(
        matches!(&eff[3], Effect::Assign(AssignOp::Increase, f, NumericExpr::Function(g))
        if f.function.as_str() == "total-cost" && g.args.len() == 2)
    );

    let wait = &d.actions[1];
    assert!(wait.params.is_empty());
    assert_eq!(wait.precondition, Some(Condition::And(vec![])));
    let Some(Effect::And(eff)) = &wait.effect else {
        panic!()
    };
    let Effect::Assign(_, _, NumericExpr::Binary(BinaryOp::Add, one, prod)) = &eff[0] else {
        panic!("{:?}", eff[0])
    };
    assert_eq!(**one, NumericExpr::Number(1.0));
    assert!(matches!(&**prod, NumericExpr::Binary(BinaryOp::Mul, _, neg)
        if matches!(**neg, NumericExpr::Negate(_))));
    assert!(
        matches!(&eff[1], Effect::Assign(AssignOp::Decrease, _, NumericExpr::Number(x)) if *x == 1.25)
    );
}

#[test]
fn problem_sections_in_any_order() {
    let (_, p) = features();
    assert_eq!(p.domain, Name::new("FEATURES"));
    assert_eq!(p.objects.len(), 4);
    assert_eq!(p.objects[1].ty, Type::Named("room".into()));
    assert_eq!(p.init.len(), 8);
    assert!(matches!(&p.init[4], InitElement::NotAtom(a) if a.predicate.as_str() == "open"));
    assert!(matches!(&p.init[6], InitElement::FunctionValue(f, x)
        if f.function.as_str() == "distance" && *x == 2.5));
    let m = p.metric.as_ref().unwrap();
    assert_eq!(m.direction, MetricDirection::Minimize);
    assert!(matches!(&p.goal, Condition::And(v) if v.len() == 2));
}

#[test]
fn spans_point_at_the_source() {
    let (d, p) = features();
    assert_eq!((d.actions[0].span.line, d.actions[0].span.col), (15, 3));
    assert_eq!((p.objects[0].span.line, p.objects[0].span.col), (4, 13));
}

#[test]
fn plans_accept_indices_durations_and_comments() {
    let plan = pddl::parse_plan_file(common::data("pddl/plan.txt")).unwrap();
    assert_eq!(plan.steps.len(), 2);
    assert_eq!(plan.steps[1].action, Name::new("move"));
    assert_eq!(plan.steps[1].action.original(), "MOVE");
    assert_eq!(plan.steps[1].to_string(), "(MOVE r1 hall bath)");
    assert_eq!(plan.steps[1].span.line, 3);
    assert_eq!(
        pddl::parse_plan(&pddl::write_plan(&plan), "again").unwrap(),
        plan
    );
    assert!(pddl::parse_plan("", "empty").unwrap().steps.is_empty());
}

/// The parse error's location and its message without the snippet.
fn parse_error(result: Result<impl std::fmt::Debug, Error>) -> (u32, u32, String) {
    match result {
        Err(Error::Parse {
            line,
            col,
            expected,
            found,
            ..
        }) => (line, col, format!("expected {expected}, found {found}")),
        other => panic!("not a parse error: {other:?}"),
    }
}

#[test]
fn errors_name_line_column_expected_and_found() {
    let path = common::data("pddl/unbalanced_domain.pddl");
    let err = pddl::parse_domain_file(&path).unwrap_err();
    let text = err.to_string();
    let first = text.lines().next().unwrap();
    assert_eq!(
        first,
        format!("{}:6:5: expected `(`, found `:effect`", path.display())
    );
    // The offending line follows, with a caret under the column.
    assert!(
        text.contains("\n  |     :effect (p ?x)))\n  |     ^"),
        "{text}"
    );
    assert_eq!(err.message(), "expected `(`, found `:effect`");

    assert_eq!(
        parse_error(pddl::parse_domain("(define (domain d)", "x")),
        (1, 19, "expected a section (`:requirements`, `:types`, `:constants`, `:predicates`, `:functions`, `:action`, `:derived`) or `)`, found end of input".into())
    );
    assert_eq!(
        parse_error(pddl::parse_domain("(define (domain d)) extra", "x")),
        (1, 21, "expected end of input, found `extra`".into())
    );
    assert_eq!(
        parse_error(pddl::parse_problem(
            "(define (problem p) (:objects a - ) (:domain d))",
            "x"
        )),
        (
            1,
            35,
            "expected a type name or `(either ...)`, found `)`".into()
        )
    );
    assert_eq!(
        parse_error(pddl::parse_problem(
            "(define (problem p) (:init (= (f) x)) (:domain d))",
            "x"
        )),
        (1, 35, "expected a number, found `x`".into())
    );
    assert_eq!(
        parse_error(pddl::parse_problem("(define (problem p))", "x")),
        (
            1,
            20,
            "expected a `(:domain name)` section, found `)`".into()
        )
    );
    assert_eq!(
        parse_error(pddl::parse_plan("(a b)\n(c (d))", "x")),
        (2, 4, "expected an object name or `)`, found `(`".into())
    );
    assert_eq!(
        parse_error(pddl::parse_plan("a", "x")),
        (1, 1, "expected a step `(action arg ...)`, found `a`".into())
    );
}

#[test]
fn unknown_requirements_are_their_own_error() {
    let err = pddl::parse_domain(
        "(define (domain d)\n (:requirements :strips :teleport))",
        "d.pddl",
    )
    .unwrap_err();
    assert!(matches!(&err, Error::UnknownRequirement { name, .. } if name == "teleport"));
    assert_eq!(
        err.to_string(),
        "d.pddl:2:25: unknown requirement `:teleport`"
    );
}

#[test]
fn unsupported_constructs_are_named_at_their_keyword() {
    let action = |pre: &str, eff: &str| {
        format!("(define (domain d)\n (:action a :parameters (?x)\n  :precondition {pre}\n  :effect {eff}))")
    };
    // (text, line, the keyword the error points at, the construct it names)
    let cases = [
        (
            action("(and (q ?x) (>= (fuel) 1))", "(q ?x)"),
            3,
            ">=",
            "numeric comparison `>=`",
        ),
        (
            action("(< (fuel) (cap ?x))", "(q ?x)"),
            3,
            "<",
            "numeric comparison `<`",
        ),
        (
            action("(= (fuel) 2)", "(q ?x)"),
            3,
            "=",
            "numeric comparison `=`",
        ),
        (
            action("(q ?x)", "(and (q ?x) (assign (fuel) 0))"),
            4,
            "assign",
            "numeric assignment `assign`",
        ),
        (
            action("(q ?x)", "(scale-down (fuel) 2)"),
            4,
            "scale-down",
            "numeric assignment `scale-down`",
        ),
        (
            action("(q ?x)", "(oneof (q ?x) (not (q ?x)))"),
            4,
            "oneof",
            "non-deterministic effect `oneof`",
        ),
        (
            action("(preference p (q ?x))", "(q ?x)"),
            3,
            "preference",
            "`preference`",
        ),
        (
            "(define (domain d)\n (:durative-action a :parameters ()))".to_string(),
            2,
            ":durative-action",
            "`:durative-action`",
        ),
        (
            "(define (domain d)\n (:requirements :strips :non-deterministic))".to_string(),
            2,
            ":non-deterministic",
            "requirement `:non-deterministic`",
        ),
    ];
    for (text, line, keyword, what) in cases {
        let line_text = text.lines().nth(line as usize - 1).unwrap();
        let col = line_text.find(keyword).unwrap() as u32 + 1;
        let err = pddl::parse_domain(&text, "d.pddl").unwrap_err();
        match &err {
            Error::Unsupported { at, construct, .. } => {
                assert_eq!(
                    (at.line, at.col, construct.as_str()),
                    (line, col, what),
                    "{err}"
                )
            }
            other => panic!("not an unsupported construct: {other}"),
        }
        let text = err.to_string();
        assert!(
            text.starts_with(&format!("d.pddl:{line}:{col}: {what} is not supported: ")),
            "{text}"
        );
        // The line follows with a caret under the keyword.
        assert_eq!(text.lines().count(), 3, "{text}");
    }
    // A goal is a condition like any other; equality of terms and numbers in the init stay.
    let goal = pddl::parse_problem(
        "(define (problem p) (:domain d) (:objects a b) (:init (= (fuel) 3))\n (:goal (and (not (= a b)) (> (fuel) 1))))",
        "p.pddl",
    )
    .unwrap_err();
    assert_eq!(goal.location().line, 2);
    assert!(
        goal.message().starts_with("numeric comparison `>`"),
        "{goal}"
    );
    pddl::parse_problem(
        "(define (problem p) (:domain d) (:objects a b) (:init (= (fuel) 3)) (:goal (not (= a b))))",
        "p.pddl",
    )
    .unwrap();
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let depth = 100_000;
    let text = format!(
        "(define (domain d) (:action a :precondition {}{}))",
        "(not ".repeat(depth),
        ")".repeat(depth)
    );
    let (_, _, msg) = parse_error(pddl::parse_domain(&text, "deep"));
    assert!(msg.starts_with("expected nesting at most"), "{msg}");
}

#[test]
fn missing_files_are_io_errors_naming_the_file() {
    let err = pddl::parse_domain_file("/nonexistent/d.pddl").unwrap_err();
    assert!(matches!(err, Error::Io { .. }));
    assert!(err
        .to_string()
        .starts_with("/nonexistent/d.pddl: cannot read"));
}

#[test]
fn operator_words_are_not_bare_function_names() {
    // `(+)` could not be read back, so a bare `+` is refused rather than taken as a function.
    let text = "(define (problem p) (:domain d) (:metric minimize +))";
    assert!(pddl::parse_problem(text, "p").is_err());
    let text = "(define (problem p) (:domain d) (:metric minimize total-time))";
    let p = pddl::parse_problem(text, "p").unwrap();
    assert_eq!(
        pddl::parse_problem(&pddl::write_problem(&p), "again").unwrap(),
        p
    );
}
