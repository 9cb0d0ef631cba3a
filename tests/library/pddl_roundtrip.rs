//! `parse(write(x)) == x` on generated ASTs, and no panic on arbitrary text.

use proptest::prelude::*;
use roblm::pddl::ast::{
    Action, AssignOp, Atom, BinaryOp, Condition, DerivedPredicate, Domain, Effect, FunctionDecl,
    FunctionTerm, InitElement, Metric, MetricDirection, Name, NumericExpr, Plan, PlanStep,
    PredicateDecl, Problem, Span, Term, Type, TypedName,
};
use roblm::pddl::{self, check::KNOWN_REQUIREMENTS};

/// Words the grammar gives a meaning to where a name could stand.
const RESERVED: &[&str] = &[
    "and", "or", "not", "imply", "exists", "forall", "when", "increase", "decrease", "either",
    "define", "domain", "problem",
];

fn name() -> impl Strategy<Value = Name> {
    "[a-zA-Z][a-zA-Z0-9_-]{0,5}"
        .prop_filter("reserved word", |s| {
            !RESERVED.iter().any(|r| r.eq_ignore_ascii_case(s))
        })
        .prop_map(Name::new)
}

fn ty() -> impl Strategy<Value = Type> {
    prop_oneof![
        name().prop_map(Type::Named),
        prop::collection::vec(name(), 0..3).prop_map(Type::Either),
    ]
}

/// A typed list as PDDL can write it: untyped names only at the end.
fn typed_list(max: usize) -> impl Strategy<Value = Vec<TypedName>> {
    (
        prop::collection::vec((name(), ty()), 0..max),
        prop::collection::vec(name(), 0..3),
    )
        .prop_map(|(typed, untyped)| {
            let typed = typed.into_iter().map(|(name, ty)| TypedName {
                name,
                ty,
                span: Span::default(),
            });
            let untyped = untyped.into_iter().map(|name| TypedName {
                name,
                ty: Type::Untyped,
                span: Span::default(),
            });
            typed.chain(untyped).collect()
        })
}

/// Any mix of typed and untyped names, as merged sections produce.
fn mixed_list(max: usize) -> impl Strategy<Value = Vec<TypedName>> {
    prop::collection::vec((name(), prop::option::of(ty())), 0..max).prop_map(|items| {
        items
            .into_iter()
            .map(|(name, ty)| TypedName {
                name,
                ty: ty.unwrap_or_default(),
                span: Span::default(),
            })
            .collect()
    })
}

fn term() -> impl Strategy<Value = Term> {
    prop_oneof![name().prop_map(Term::Var), name().prop_map(Term::Const)]
}

fn atom() -> impl Strategy<Value = Atom> {
    (name(), prop::collection::vec(term(), 0..4)).prop_map(|(predicate, args)| Atom {
        predicate,
        args,
        span: Span::default(),
    })
}

fn function_term() -> impl Strategy<Value = FunctionTerm> {
    (name(), prop::collection::vec(term(), 0..3)).prop_map(|(function, args)| FunctionTerm {
        function,
        args,
        span: Span::default(),
    })
}

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-1000i32..1000).prop_map(f64::from),
        (-1.0e6f64..1.0e6),
        Just(0.5),
    ]
}

fn numeric() -> impl Strategy<Value = NumericExpr> {
    let leaf = prop_oneof![
        number().prop_map(NumericExpr::Number),
        function_term().prop_map(NumericExpr::Function),
    ];
    leaf.prop_recursive(3, 12, 2, |inner| {
        prop_oneof![
            (
                prop_oneof![
                    Just(BinaryOp::Add),
                    Just(BinaryOp::Sub),
                    Just(BinaryOp::Mul),
                    Just(BinaryOp::Div)
                ],
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(op, a, b)| NumericExpr::Binary(
                    op,
                    Box::new(a),
                    Box::new(b)
                )),
            inner.prop_map(|a| NumericExpr::Negate(Box::new(a))),
        ]
    })
}

fn condition() -> impl Strategy<Value = Condition> {
    let leaf = prop_oneof![
        atom().prop_map(Condition::Atom),
        (term(), term()).prop_map(|(a, b)| Condition::Equal(a, b, Span::default())),
    ];
    leaf.prop_recursive(4, 24, 3, |inner| {
        prop_oneof![
            inner.clone().prop_map(|c| Condition::Not(Box::new(c))),
            prop::collection::vec(inner.clone(), 0..3).prop_map(Condition::And),
            prop::collection::vec(inner.clone(), 0..3).prop_map(Condition::Or),
            (inner.clone(), inner.clone())
                .prop_map(|(a, b)| Condition::Imply(Box::new(a), Box::new(b))),
            (typed_list(2), inner.clone()).prop_map(|(ps, c)| Condition::Exists(ps, Box::new(c))),
            (typed_list(2), inner).prop_map(|(ps, c)| Condition::Forall(ps, Box::new(c))),
        ]
    })
}

fn effect() -> impl Strategy<Value = Effect> {
    let leaf = prop_oneof![
        atom().prop_map(Effect::Add),
        atom().prop_map(Effect::Delete),
        (
            prop_oneof![Just(AssignOp::Increase), Just(AssignOp::Decrease)],
            function_term(),
            numeric()
        )
            .prop_map(|(op, f, x)| Effect::Assign(op, f, x)),
    ];
    leaf.prop_recursive(3, 16, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..3).prop_map(Effect::And),
            (typed_list(2), inner.clone()).prop_map(|(ps, e)| Effect::Forall(ps, Box::new(e))),
            (condition(), inner).prop_map(|(c, e)| Effect::When(c, Box::new(e))),
        ]
    })
}

fn requirements() -> impl Strategy<Value = Vec<Name>> {
    prop::collection::vec(prop::sample::select(KNOWN_REQUIREMENTS), 0..3)
        .prop_map(|v| v.into_iter().map(|r| Name::new(r.to_uppercase())).collect())
}

fn predicate_decl() -> impl Strategy<Value = PredicateDecl> {
    (name(), typed_list(3)).prop_map(|(name, params)| PredicateDecl {
        name,
        params,
        span: Span::default(),
    })
}

fn functions() -> impl Strategy<Value = Vec<FunctionDecl>> {
    prop::collection::vec((predicate_decl(), prop::option::of(ty())), 0..4).prop_map(|decls| {
        decls
            .into_iter()
            .map(|(p, ty)| FunctionDecl {
                name: p.name,
                params: p.params,
                ty: ty.unwrap_or_default(),
                span: Span::default(),
            })
            .collect()
    })
}

fn action() -> impl Strategy<Value = Action> {
    (
        name(),
        typed_list(3),
        prop::option::of(condition()),
        prop::option::of(effect()),
    )
        .prop_map(|(name, params, precondition, effect)| Action {
            name,
            params,
            precondition,
            effect,
            span: Span::default(),
        })
}

fn domain() -> impl Strategy<Value = Domain> {
    (
        name(),
        requirements(),
        mixed_list(5),
        mixed_list(4),
        prop::collection::vec(predicate_decl(), 0..4),
        functions(),
        prop::collection::vec(action(), 0..3),
        prop::collection::vec((predicate_decl(), condition()), 0..2),
    )
        .prop_map(
            |(name, requirements, types, constants, predicates, functions, actions, derived)| {
                Domain {
                    name,
                    requirements,
                    types,
                    constants,
                    predicates,
                    functions,
                    actions,
                    derived: derived
                        .into_iter()
                        .map(|(head, body)| DerivedPredicate {
                            head,
                            body,
                            span: Span::default(),
                        })
                        .collect(),
                }
            },
        )
}

fn problem() -> impl Strategy<Value = Problem> {
    let init = prop_oneof![
        atom().prop_map(InitElement::Atom),
        atom().prop_map(InitElement::NotAtom),
        (function_term(), number()).prop_map(|(f, x)| InitElement::FunctionValue(f, x)),
    ];
    let metric = (
        prop_oneof![
            Just(MetricDirection::Minimize),
            Just(MetricDirection::Maximize)
        ],
        numeric(),
    )
        .prop_map(|(direction, expr)| Metric { direction, expr });
    (
        name(),
        name(),
        requirements(),
        mixed_list(6),
        prop::collection::vec(init, 0..6),
        condition(),
        prop::option::of(metric),
    )
        .prop_map(
            |(name, domain, requirements, objects, init, goal, metric)| Problem {
                name,
                domain,
                domain_span: Default::default(),
                requirements,
                objects,
                init,
                goal,
                metric,
            },
        )
}

fn plan() -> impl Strategy<Value = Plan> {
    prop::collection::vec((name(), prop::collection::vec(name(), 0..4)), 0..5).prop_map(|steps| {
        Plan {
            steps: steps
                .into_iter()
                .map(|(action, args)| PlanStep {
                    action,
                    args,
                    span: Span::default(),
                })
                .collect(),
        }
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn domains_round_trip(d in domain()) {
        let text = pddl::write_domain(&d);
        let back = pddl::parse_domain(&text, "written");
        prop_assert!(back.is_ok(), "{:?}\n{}", back, text);
        prop_assert_eq!(back.unwrap(), d, "{}", text);
    }

    #[test]
    fn problems_round_trip(p in problem()) {
        let text = pddl::write_problem(&p);
        let back = pddl::parse_problem(&text, "written");
        prop_assert!(back.is_ok(), "{:?}\n{}", back, text);
        prop_assert_eq!(back.unwrap(), p, "{}", text);
    }

    #[test]
    fn plans_round_trip(p in plan()) {
        let text = pddl::write_plan(&p);
        prop_assert_eq!(pddl::parse_plan(&text, "written").unwrap(), p);
    }

    #[test]
    fn arbitrary_text_never_panics(text in "[()a-z?:; \n=0-9.-]{0,200}") {
        let _ = pddl::parse_domain(&text, "t");
        let _ = pddl::parse_problem(&text, "t");
        let _ = pddl::parse_plan(&text, "t");
    }

    #[test]
    fn parsed_domains_check_without_panics(text in "\\(define \\(domain d\\) [()a-z?:; \n=0-9.-]{0,200}") {
        if let Ok(d) = pddl::parse_domain(&text, "t") {
            let _ = pddl::check::check_domain(&d);
        }
    }
}
