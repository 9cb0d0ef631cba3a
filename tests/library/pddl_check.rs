//! Semantic checks: each kind of mistake is its own error, at the right line and column.

use crate::common;

use roblm::pddl::{self, check, Error, WarningKind};

fn domain_error(text: &str) -> Error {
    let d = pddl::parse_domain(text, "d.pddl").unwrap();
    check::check_domain_in(&d, "d.pddl").unwrap_err()
}

#[test]
fn the_feature_files_pass() {
    let d = pddl::parse_domain_file(common::data("pddl/features_domain.pddl")).unwrap();
    let p = pddl::parse_problem_file(common::data("pddl/features_problem.pddl")).unwrap();
    assert!(check::check_domain(&d).unwrap().is_empty());
    assert!(check::check_problem(&d, &p).unwrap().is_empty());
}

#[test]
fn undeclared_names_are_told_apart() {
    let e = domain_error(
        "(define (domain d) (:predicates (p ?x))\n (:action a :parameters (?x) :effect (q ?x)))",
    );
    assert!(matches!(e, Error::UndeclaredPredicate { .. }), "{e}");
    assert_eq!(e.to_string(), "d.pddl:2:38: undeclared predicate `q`");

    let e = domain_error("(define (domain d) (:predicates (p ?x - thing)))");
    assert_eq!(e.to_string(), "d.pddl:1:36: undeclared type `thing`");

    let e = domain_error(
        "(define (domain d) (:predicates (p ?x))\n (:action a :parameters (?x) :effect (p ?y)))",
    );
    assert_eq!(e.to_string(), "d.pddl:2:38: unbound variable `?y`");

    let e = domain_error(
        "(define (domain d) (:functions (c)) (:action a :effect (increase (cost) 1)))",
    );
    assert_eq!(e.to_string(), "d.pddl:1:66: undeclared function `cost`");

    let e = domain_error("(define (domain d) (:predicates (p ?x))\n (:action a :parameters (?x) :precondition (p ?x ?x)))");
    assert!(
        matches!(
            e,
            Error::WrongArity {
                expected: 1,
                found: 2,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(
        e.to_string(),
        "d.pddl:2:44: predicate `p` takes 1 argument(s), given 2"
    );

    let e = domain_error("(define (domain d) (:predicates (p ?x) (P ?y)))");
    assert_eq!(
        e.to_string(),
        "d.pddl:1:40: predicate `P` is declared twice"
    );

    let e = domain_error("(define (domain d) (:action a :parameters (?x ?X)))");
    assert!(
        matches!(
            e,
            Error::Duplicate {
                what: "parameter",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn quantified_variables_are_in_scope_only_inside() {
    let ok = "(define (domain d) (:predicates (p ?x)) (:action a :effect (forall (?y) (p ?y))))";
    let d = pddl::parse_domain(ok, "d").unwrap();
    assert!(check::check_domain(&d).is_ok());
    let e = domain_error("(define (domain d) (:predicates (p ?x)) (:action a :precondition (and (exists (?y) (p ?y)) (p ?y))))");
    assert!(matches!(e, Error::UnboundVariable { .. }), "{e}");
}

#[test]
fn problem_objects_types_and_arities_are_checked() {
    let d = pddl::parse_domain_file(common::data("pddl/features_domain.pddl")).unwrap();
    let problem = |body: &str| {
        let text = format!("(define (problem p) (:domain features)\n (:objects r1 - robot k - room b - crate)\n {body})");
        let p = pddl::parse_problem(&text, "p.pddl").unwrap();
        check::check_problem_in(&d, "d.pddl", &p, "p.pddl")
    };
    assert!(problem("(:init (at r1 k)) (:goal (in b k))").is_ok());
    let e = problem("(:init (at r1 nowhere))").unwrap_err();
    assert_eq!(
        e.to_string(),
        "p.pddl:3:9: undeclared object or constant `nowhere`"
    );
    let e = problem("(:init (at k r1))").unwrap_err();
    assert_eq!(
        e.to_string(),
        "p.pddl:3:9: `k` is of type room, expected robot"
    );
    let e = problem("(:init (= (distance k) 1))").unwrap_err();
    assert!(
        matches!(
            e,
            Error::WrongArity {
                what: "function",
                ..
            }
        ),
        "{e}"
    );
    let e = problem("(:goal (at ?r k))").unwrap_err();
    assert!(matches!(e, Error::UnboundVariable { .. }), "{e}");
    // A crate is a box: the either-typed constant and subtypes fit.
    assert!(problem("(:init (open b) (open lid))").is_ok());
}

#[test]
fn domain_constants_may_come_from_the_problem() {
    let text = "(define (domain d) (:predicates (p ?x)) (:action a :precondition (p SinkType) :effect (p SinkType)))";
    let d = pddl::parse_domain(text, "d").unwrap();
    let warnings = check::check_domain(&d).unwrap();
    assert_eq!(warnings.len(), 1);
    assert_eq!(warnings[0].kind, WarningKind::ConstantFromProblem);
    let with =
        pddl::parse_problem("(define (problem p) (:domain d) (:objects sinktype))", "p").unwrap();
    assert!(check::check_problem(&d, &with).unwrap().is_empty());
    let without =
        pddl::parse_problem("(define (problem p) (:domain d) (:objects a))", "p").unwrap();
    let e = check::check_problem_in(&d, "d.pddl", &without, "p.pddl").unwrap_err();
    assert_eq!(
        e.to_string(),
        "d.pddl:1:66: undeclared object or constant `SinkType`"
    );
}

#[test]
fn alfred_domains_check_alone_and_with_their_problem() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let alfred = shared.join("benchmarks/alfred");
    let ext = pddl::parse_domain_file(alfred.join("PutTaskExtended_domain.pddl")).unwrap();
    let warnings = check::check_domain(&ext).unwrap();
    let names: Vec<String> = warnings.iter().map(|w| w.message.clone()).collect();
    assert!(
        names.iter().any(|m| m.contains("SinkBasinType")),
        "{names:?}"
    );
    assert!(warnings
        .iter()
        .all(|w| w.kind == WarningKind::ConstantFromProblem));

    let old = pddl::parse_domain_file(alfred.join("PutTask_domain.pddl")).unwrap();
    let p = pddl::parse_problem_file(alfred.join("problem_0_0.pddl")).unwrap();
    let warnings = check::check_problem(&old, &p).unwrap();
    assert!(
        warnings.iter().all(|w| w.kind == WarningKind::Redeclared),
        "{warnings:?}"
    );
    // The older problem does not declare the extended domain's constants.
    let e = check::check_problem(&ext, &p).unwrap_err();
    assert!(matches!(e, Error::UndeclaredObject { .. }), "{e}");
}

#[test]
fn a_problem_for_another_domain_is_a_warning_at_its_name() {
    let d =
        pddl::parse_domain("(define (domain child-snack) (:predicates (p)))", "d.pddl").unwrap();
    let p = pddl::parse_problem(
        "(define (problem p)\n  (:domain childsnack) (:goal (p)))",
        "p.pddl",
    )
    .unwrap();
    let warnings = check::check_problem_in(&d, "d.pddl", &p, "p.pddl").unwrap();
    assert_eq!(warnings.len(), 1);
    assert_eq!(warnings[0].kind, WarningKind::DomainNameMismatch);
    assert_eq!(
        (warnings[0].at.line, warnings[0].at.col),
        (2, 12),
        "{}",
        warnings[0].at
    );
}
