//! The writer: AST back to PDDL text, so that `parse(write(x)) == x`.
//!
//! Names keep their original spelling. Conjunctions with more than one part are broken
//! over indented lines; everything else is written on one line.
//!
//! In a typed list, PDDL gives a `- type` to every name before it that has none yet, so
//! an untyped name can only come last. Types, constants, objects and functions are
//! split over several sections where needed (the parser merges them back); in
//! parameter lists an untyped name followed by typed ones is written as it is and
//! takes their type when read back (the parser never produces such a list).

use std::fmt::Write as _;

use crate::pddl::ast::{
    Action, AssignOp, Atom, BinaryOp, Condition, DerivedPredicate, Domain, Effect, FunctionDecl,
    FunctionTerm, InitElement, MetricDirection, Name, NumericExpr, Plan, PredicateDecl, Problem,
    Term, Type, TypedName,
};

/// Prints a domain as PDDL.
pub fn write_domain(d: &Domain) -> String {
    let mut w = String::with_capacity(4096);
    let _ = writeln!(w, "(define (domain {})", d.name);
    requirements(&mut w, &d.requirements);
    typed_sections(&mut w, ":types", &d.types);
    typed_sections(&mut w, ":constants", &d.constants);
    if !d.predicates.is_empty() {
        w.push_str("  (:predicates\n");
        for p in &d.predicates {
            w.push_str("    ");
            predicate_decl(&mut w, p);
            w.push('\n');
        }
        w.push_str("  )\n");
    }
    for chunk in d
        .functions
        .chunk_by(|a, b| !untyped_before_typed(&a.ty, &b.ty))
    {
        w.push_str("  (:functions\n");
        functions(&mut w, chunk);
        w.push_str("  )\n");
    }
    for a in &d.actions {
        action(&mut w, a);
    }
    for dp in &d.derived {
        derived(&mut w, dp);
    }
    w.push_str(")\n");
    w
}

/// Prints a problem as PDDL.
pub fn write_problem(p: &Problem) -> String {
    let mut w = String::with_capacity(4096);
    let _ = writeln!(w, "(define (problem {})", p.name);
    let _ = writeln!(w, "  (:domain {})", p.domain);
    requirements(&mut w, &p.requirements);
    typed_sections(&mut w, ":objects", &p.objects);
    w.push_str("  (:init\n");
    for e in &p.init {
        w.push_str("    ");
        match e {
            InitElement::Atom(a) => atom(&mut w, a),
            InitElement::NotAtom(a) => {
                w.push_str("(not ");
                atom(&mut w, a);
                w.push(')');
            }
            InitElement::FunctionValue(f, x) => {
                w.push_str("(= ");
                function_term(&mut w, f);
                let _ = write!(w, " {})", number(*x));
            }
        }
        w.push('\n');
    }
    w.push_str("  )\n");
    w.push_str("  (:goal ");
    condition(&mut w, &p.goal, 2);
    w.push_str(")\n");
    if let Some(m) = &p.metric {
        let dir = match m.direction {
            MetricDirection::Minimize => "minimize",
            MetricDirection::Maximize => "maximize",
        };
        let _ = write!(w, "  (:metric {dir} ");
        numeric(&mut w, &m.expr);
        w.push_str(")\n");
    }
    w.push_str(")\n");
    w
}

/// Prints a plan in IPC format, one step per line.
pub fn write_plan(plan: &Plan) -> String {
    let mut w = String::new();
    for s in &plan.steps {
        let _ = writeln!(w, "{s}");
    }
    w
}

fn requirements(w: &mut String, reqs: &[Name]) {
    if reqs.is_empty() {
        return;
    }
    w.push_str("  (:requirements");
    for r in reqs {
        let _ = write!(w, " :{r}");
    }
    w.push_str(")\n");
}

/// True between an untyped name and a typed one: a `- type` would claim the untyped one.
fn untyped_before_typed(a: &Type, b: &Type) -> bool {
    *a == Type::Untyped && *b != Type::Untyped
}

/// `(:keyword a b - t ...)`, one section per run that PDDL can write in one list
/// (sections of the same kind are merged when read).
fn typed_sections(w: &mut String, keyword: &str, items: &[TypedName]) {
    for chunk in items.chunk_by(|a, b| !untyped_before_typed(&a.ty, &b.ty)) {
        let _ = write!(w, "  ({keyword}");
        typed_list(w, chunk, false);
        w.push_str(")\n");
    }
}

fn type_spec(w: &mut String, ty: &Type) {
    match ty {
        Type::Untyped => {}
        Type::Named(n) => {
            let _ = write!(w, " - {n}");
        }
        Type::Either(ns) => {
            w.push_str(" - (either");
            for n in ns {
                let _ = write!(w, " {n}");
            }
            w.push(')');
        }
    }
}

/// ` a b - t c - u` (leading space), grouping names of the same type.
fn typed_list(w: &mut String, items: &[TypedName], variables: bool) {
    for (i, item) in items.iter().enumerate() {
        w.push(' ');
        if variables {
            w.push('?');
        }
        let _ = write!(w, "{}", item.name);
        let last_of_group = items.get(i + 1).is_none_or(|next| next.ty != item.ty);
        if last_of_group {
            type_spec(w, &item.ty);
        }
    }
}

fn predicate_decl(w: &mut String, p: &PredicateDecl) {
    let _ = write!(w, "({}", p.name);
    typed_list(w, &p.params, true);
    w.push(')');
}

fn functions(w: &mut String, fs: &[FunctionDecl]) {
    for (i, f) in fs.iter().enumerate() {
        let _ = write!(w, "    ({}", f.name);
        typed_list(w, &f.params, true);
        w.push(')');
        let last_of_group = fs.get(i + 1).is_none_or(|next| next.ty != f.ty);
        if last_of_group {
            type_spec(w, &f.ty);
        }
        w.push('\n');
    }
}

fn action(w: &mut String, a: &Action) {
    let _ = writeln!(w, "  (:action {}", a.name);
    w.push_str("    :parameters (");
    let mut params = String::new();
    typed_list(&mut params, &a.params, true);
    w.push_str(params.trim_start());
    w.push_str(")\n");
    if let Some(c) = &a.precondition {
        w.push_str("    :precondition ");
        condition(w, c, 4);
        w.push('\n');
    }
    if let Some(e) = &a.effect {
        w.push_str("    :effect ");
        effect(w, e, 4);
        w.push('\n');
    }
    w.push_str("  )\n");
}

fn derived(w: &mut String, d: &DerivedPredicate) {
    w.push_str("  (:derived ");
    predicate_decl(w, &d.head);
    w.push_str("\n    ");
    condition(w, &d.body, 4);
    w.push_str(")\n");
}

fn term(w: &mut String, t: &Term) {
    match t {
        Term::Var(n) => {
            let _ = write!(w, "?{n}");
        }
        Term::Const(n) => {
            let _ = write!(w, "{n}");
        }
    }
}

fn atom(w: &mut String, a: &Atom) {
    let _ = write!(w, "({}", a.predicate);
    for t in &a.args {
        w.push(' ');
        term(w, t);
    }
    w.push(')');
}

fn function_term(w: &mut String, f: &FunctionTerm) {
    let _ = write!(w, "({}", f.function);
    for t in &f.args {
        w.push(' ');
        term(w, t);
    }
    w.push(')');
}

fn params(w: &mut String, ps: &[TypedName]) {
    let mut s = String::new();
    typed_list(&mut s, ps, true);
    let _ = write!(w, "({})", s.trim_start());
}

fn newline(w: &mut String, indent: usize) {
    w.push('\n');
    for _ in 0..indent {
        w.push(' ');
    }
}

/// A condition on one line (`(and (on a b) (not (clear b)))`), for messages and logs.
pub fn write_condition(c: &Condition) -> String {
    let mut s = String::new();
    condition(&mut s, c, 0);
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Writes `c`; `indent` is the column of the `(` that starts it.
fn condition(w: &mut String, c: &Condition, indent: usize) {
    match c {
        Condition::Atom(a) => atom(w, a),
        Condition::Equal(a, b, _) => {
            w.push_str("(= ");
            term(w, a);
            w.push(' ');
            term(w, b);
            w.push(')');
        }
        Condition::Not(inner) => {
            w.push_str("(not ");
            condition(w, inner, indent + 5);
            w.push(')');
        }
        Condition::And(parts) | Condition::Or(parts) => {
            let kw = if matches!(c, Condition::And(_)) {
                "and"
            } else {
                "or"
            };
            let _ = write!(w, "({kw}");
            let broken = parts.len() > 1;
            for part in parts {
                if broken {
                    newline(w, indent + 2);
                } else {
                    w.push(' ');
                }
                condition(w, part, indent + 2);
            }
            w.push(')');
        }
        Condition::Imply(a, b) => {
            w.push_str("(imply ");
            condition(w, a, indent + 7);
            newline(w, indent + 2);
            condition(w, b, indent + 2);
            w.push(')');
        }
        Condition::Exists(ps, body) | Condition::Forall(ps, body) => {
            let kw = if matches!(c, Condition::Exists(..)) {
                "exists"
            } else {
                "forall"
            };
            let _ = write!(w, "({kw} ");
            params(w, ps);
            newline(w, indent + 2);
            condition(w, body, indent + 2);
            w.push(')');
        }
    }
}

/// Writes `e`; `indent` is the column of the `(` that starts it.
fn effect(w: &mut String, e: &Effect, indent: usize) {
    match e {
        Effect::And(parts) => {
            w.push_str("(and");
            let broken = parts.len() > 1;
            for part in parts {
                if broken {
                    newline(w, indent + 2);
                } else {
                    w.push(' ');
                }
                effect(w, part, indent + 2);
            }
            w.push(')');
        }
        Effect::Add(a) => atom(w, a),
        Effect::Delete(a) => {
            w.push_str("(not ");
            atom(w, a);
            w.push(')');
        }
        Effect::Forall(ps, body) => {
            w.push_str("(forall ");
            params(w, ps);
            newline(w, indent + 2);
            effect(w, body, indent + 2);
            w.push(')');
        }
        Effect::When(c, body) => {
            w.push_str("(when ");
            condition(w, c, indent + 6);
            newline(w, indent + 2);
            effect(w, body, indent + 2);
            w.push(')');
        }
        Effect::Assign(op, f, value) => {
            let kw = match op {
                AssignOp::Increase => "increase",
                AssignOp::Decrease => "decrease",
            };
            let _ = write!(w, "({kw} ");
            function_term(w, f);
            w.push(' ');
            numeric(w, value);
            w.push(')');
        }
    }
}

fn numeric(w: &mut String, x: &NumericExpr) {
    match x {
        NumericExpr::Number(n) => w.push_str(&number(*n)),
        NumericExpr::Function(f) => function_term(w, f),
        NumericExpr::Binary(op, a, b) => {
            let sym = match op {
                BinaryOp::Add => "+",
                BinaryOp::Sub => "-",
                BinaryOp::Mul => "*",
                BinaryOp::Div => "/",
            };
            let _ = write!(w, "({sym} ");
            numeric(w, a);
            w.push(' ');
            numeric(w, b);
            w.push(')');
        }
        NumericExpr::Negate(a) => {
            w.push_str("(- ");
            numeric(w, a);
            w.push(')');
        }
    }
}

/// A number as PDDL reads it back exactly (Rust prints the shortest exact decimal).
fn number(x: f64) -> String {
    format!("{x}")
}
