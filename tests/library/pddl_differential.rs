//! Differential test against the `pddl-parser` crate: on the STRIPS and typing tasks of
//! `../shared/benchmarks/ipc` that it accepts, both parsers read the same domain and
//! problem. Both ASTs are brought to one canonical text (lower case, `object` for
//! untyped, s-expressions for formulas) and compared.

use crate::common;

use pddl_parser::domain::expression::Expression;
use pddl_parser::domain::typing::Type as TheirType;
use roblm::pddl::ast::{Condition, Effect, InitElement, Term, Type, TypedName};
use roblm::pddl::{self, Name};

fn their_type(t: &TheirType) -> String {
    match t {
        TheirType::Simple(s) => s.to_lowercase(),
        TheirType::Either(v) => format!("(either {})", v.join(" ").to_lowercase()),
    }
}

fn our_type(t: &Type) -> String {
    match t {
        Type::Untyped => "object".into(),
        Type::Named(n) => n.as_str().into(),
        Type::Either(v) => {
            let names: Vec<&str> = v.iter().map(Name::as_str).collect();
            format!("(either {})", names.join(" "))
        }
    }
}

fn our_typed(list: &[TypedName], var: bool) -> Vec<String> {
    let q = if var { "?" } else { "" };
    list.iter()
        .map(|t| format!("{q}{} - {}", t.name.as_str(), our_type(&t.ty)))
        .collect()
}

/// Their formulas as s-expressions; `None` for what STRIPS/typing does not use.
fn their_expr(e: &Expression) -> Option<String> {
    Some(match e {
        Expression::Atom { name, parameters } => {
            let mut s = format!("({}", name.to_lowercase());
            for p in parameters {
                s.push(' ');
                s.push_str(&p.to_pddl().to_lowercase());
            }
            s.push(')');
            s
        }
        Expression::And(parts) => {
            let parts: Option<Vec<String>> = parts.iter().map(their_expr).collect();
            format!(
                "(and{})",
                parts?.iter().map(|p| format!(" {p}")).collect::<String>()
            )
        }
        Expression::Not(inner) => format!("(not {})", their_expr(inner)?),
        _ => return None,
    })
}

fn term(t: &Term) -> String {
    match t {
        Term::Var(n) => format!("?{}", n.as_str()),
        Term::Const(n) => n.as_str().to_string(),
    }
}

fn atom(a: &roblm::pddl::ast::Atom) -> String {
    let mut s = format!("({}", a.predicate.as_str());
    for t in &a.args {
        s.push(' ');
        s.push_str(&term(t));
    }
    s.push(')');
    s
}

fn and(parts: Vec<String>) -> String {
    format!(
        "(and{})",
        parts.iter().map(|p| format!(" {p}")).collect::<String>()
    )
}

fn our_condition(c: &Condition) -> Option<String> {
    Some(match c {
        Condition::Atom(a) => atom(a),
        Condition::And(parts) => and(parts.iter().map(our_condition).collect::<Option<_>>()?),
        Condition::Not(inner) => format!("(not {})", our_condition(inner)?),
        _ => return None,
    })
}

fn our_effect(e: &Effect) -> Option<String> {
    Some(match e {
        Effect::Add(a) => atom(a),
        Effect::Delete(a) => format!("(not {})", atom(a)),
        Effect::And(parts) => and(parts.iter().map(our_effect).collect::<Option<_>>()?),
        _ => return None,
    })
}

#[test]
fn strips_and_typing_tasks_parse_alike() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let ipc = shared.join("benchmarks/ipc");
    let tsv = std::fs::read_to_string(ipc.join("tasks.tsv")).unwrap();
    let (mut domains_compared, mut problems_compared) = (0, 0);
    let mut seen_domains = std::collections::HashSet::new();
    for line in tsv.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let cols: Vec<&str> = line.split('\t').collect();
        let (dpath, ppath) = (ipc.join(cols[1]), ipc.join(cols[2]));
        let dtext = std::fs::read_to_string(&dpath).unwrap();
        let ours = pddl::parse_domain(&dtext, cols[1]).unwrap();
        let simple = ours
            .requirements
            .iter()
            .all(|r| matches!(r.as_str(), "strips" | "typing"));
        if !simple {
            continue;
        }
        let Ok(theirs) = pddl_parser::domain::domain::Domain::parse(
            pddl_parser::lexer::TokenStream::new(&dtext),
        ) else {
            continue;
        };
        if seen_domains.insert(cols[1].to_string()) {
            domains_compared += 1;
        }
        let at = dpath.display();
        assert_eq!(Name::new(&theirs.name), ours.name, "{at}");
        let their_types: Vec<String> = theirs
            .types
            .iter()
            .map(|t| {
                let parent = t.parent.as_deref().unwrap_or("object").to_lowercase();
                format!("{} - {parent}", t.name.to_lowercase())
            })
            .collect();
        assert_eq!(their_types, our_typed(&ours.types, false), "{at}");
        let their_constants: Vec<String> = theirs
            .constants
            .iter()
            .map(|c| format!("{} - {}", c.name.to_lowercase(), their_type(&c.type_)))
            .collect();
        assert_eq!(their_constants, our_typed(&ours.constants, false), "{at}");
        assert_eq!(theirs.predicates.len(), ours.predicates.len(), "{at}");
        for (t, o) in theirs.predicates.iter().zip(&ours.predicates) {
            assert_eq!(Name::new(&t.name), o.name, "{at}");
            let params: Vec<String> = t
                .parameters
                .iter()
                .map(|p| format!("{} - {}", p.name.to_lowercase(), their_type(&p.type_)))
                .collect();
            assert_eq!(params, our_typed(&o.params, true), "{at}: {}", o.name);
        }
        assert_eq!(theirs.actions.len(), ours.actions.len(), "{at}");
        for (t, o) in theirs.actions.iter().zip(&ours.actions) {
            let pddl_parser::domain::action::Action::Simple(t) = t else {
                panic!("{at}: durative action in a STRIPS domain");
            };
            assert_eq!(Name::new(&t.name), o.name, "{at}");
            let params: Vec<String> = t
                .parameters
                .iter()
                .map(|p| format!("{} - {}", p.name.to_lowercase(), their_type(&p.type_)))
                .collect();
            assert_eq!(params, our_typed(&o.params, true), "{at}: {}", o.name);
            let their_pre = t.precondition.as_ref().and_then(their_expr);
            let our_pre = o.precondition.as_ref().and_then(our_condition);
            assert_eq!(their_pre, our_pre, "{at}: {}", o.name);
            assert_eq!(
                their_expr(&t.effect),
                o.effect.as_ref().and_then(our_effect),
                "{at}: {}",
                o.name
            );
        }

        let ptext = std::fs::read_to_string(&ppath).unwrap();
        let ours = pddl::parse_problem(&ptext, cols[2]).unwrap();
        let Ok(theirs) =
            pddl_parser::problem::Problem::parse(pddl_parser::lexer::TokenStream::new(&ptext))
        else {
            continue;
        };
        problems_compared += 1;
        let at = ppath.display();
        assert_eq!(Name::new(&theirs.name), ours.name, "{at}");
        assert_eq!(Name::new(&theirs.domain), ours.domain, "{at}");
        let objects: Vec<String> = theirs
            .objects
            .iter()
            .map(|o| format!("{} - {}", o.name.to_lowercase(), their_type(&o.type_)))
            .collect();
        assert_eq!(objects, our_typed(&ours.objects, false), "{at}");
        let their_init: Vec<Option<String>> = theirs.init.iter().map(their_expr).collect();
        let our_init: Vec<Option<String>> = ours
            .init
            .iter()
            .map(|e| match e {
                InitElement::Atom(a) => Some(atom(a)),
                InitElement::NotAtom(a) => Some(format!("(not {})", atom(a))),
                InitElement::FunctionValue(..) => None,
            })
            .collect();
        assert_eq!(their_init, our_init, "{at}");
        assert_eq!(their_expr(&theirs.goal), our_condition(&ours.goal), "{at}");
    }
    eprintln!("compared {domains_compared} domains and {problems_compared} problems");
    // The oracle must actually have been consulted: blocks, gripper, logistics and
    // others are plain STRIPS.
    assert!(
        domains_compared >= 5,
        "only {domains_compared} domains compared"
    );
    assert!(
        problems_compared >= 30,
        "only {problems_compared} problems compared"
    );
}
