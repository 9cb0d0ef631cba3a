//! Parsing a domain: `(define (domain name) section ...)` with sections in any order.
//!
//! Sections: `:requirements`, `:types`, `:constants`, `:predicates`, `:functions`,
//! `:action` and `:derived`. A section given twice is merged.

use crate::pddl::ast::{Action, DerivedPredicate, Domain, FunctionDecl, PredicateDecl, Type};
use crate::pddl::error::Error;
use crate::pddl::parser::{PResult, Parser};

/// Parses a domain. `file` names the source in error messages.
pub fn parse_domain(text: &str, file: &str) -> Result<Domain, Error> {
    let mut p = Parser::new(text, file);
    let domain = domain(&mut p)?;
    p.expect_end()?;
    Ok(domain)
}

fn domain(p: &mut Parser<'_>) -> PResult<Domain> {
    p.open()?;
    p.keyword("define")?;
    p.open()?;
    p.keyword("domain")?;
    let mut d = Domain {
        name: p.name("the domain's name")?,
        ..Domain::default()
    };
    p.close()?;
    while !p.is_close() {
        section(p, &mut d)?;
    }
    p.close()?;
    Ok(d)
}

const SECTIONS: &str =
    "a section (`:requirements`, `:types`, `:constants`, `:predicates`, `:functions`, `:action`, `:derived`) or `)`";

fn section(p: &mut Parser<'_>, d: &mut Domain) -> PResult<()> {
    let span = p.span();
    if !p.is_open() {
        return Err(p.error(SECTIONS));
    }
    let kw = match p.peek_at(1) {
        Some(t) => t.text.to_ascii_lowercase(),
        None => String::new(),
    };
    match kw.as_str() {
        ":requirements" => {
            p.open()?;
            p.keyword(":requirements")?;
            while !p.is_close() {
                d.requirements.push(p.requirement()?);
            }
            p.close()
        }
        ":types" => {
            p.open()?;
            p.keyword(":types")?;
            d.types.extend(p.typed_list(false)?);
            p.close()
        }
        ":constants" => {
            p.open()?;
            p.keyword(":constants")?;
            d.constants.extend(p.typed_list(false)?);
            p.close()
        }
        ":predicates" => {
            p.open()?;
            p.keyword(":predicates")?;
            while !p.is_close() {
                d.predicates.push(predicate_decl(p)?);
            }
            p.close()
        }
        ":functions" => {
            p.open()?;
            p.keyword(":functions")?;
            functions(p, &mut d.functions)?;
            p.close()
        }
        ":action" => {
            p.open()?;
            p.keyword(":action")?;
            let a = action(p, span)?;
            d.actions.push(a);
            p.close()
        }
        ":derived" => {
            p.open()?;
            p.keyword(":derived")?;
            let head = predicate_decl(p)?;
            let body = p.condition()?;
            d.derived.push(DerivedPredicate { head, body, span });
            p.close()
        }
        ":durative-action" | ":process" | ":event" => {
            p.open()?;
            Err(p.unsupported(
                format!("`{kw}`"),
                "a plan is a sequence of instantaneous actions (temporal planning and PDDL+ are not)",
            ))
        }
        _ => {
            p.open()?;
            Err(p.error(SECTIONS))
        }
    }
}

/// `(name ?p - t ...)`.
pub(crate) fn predicate_decl(p: &mut Parser<'_>) -> PResult<PredicateDecl> {
    let span = p.span();
    p.open()?;
    let name = p.name("a predicate name")?;
    let params = p.typed_list(true)?;
    p.close()?;
    Ok(PredicateDecl { name, params, span })
}

/// `(f ?a ?b) (g) - number (h)`: a type after a group applies to the whole group.
fn functions(p: &mut Parser<'_>, out: &mut Vec<FunctionDecl>) -> PResult<()> {
    let mut pending = 0usize;
    while !p.is_close() {
        if p.is_word("-") {
            if pending == 0 {
                return Err(p.error("a function declaration `(name ?p ...)`"));
            }
            p.keyword("-")?;
            let ty = p.type_spec()?;
            let n = out.len();
            for f in &mut out[n - pending..] {
                f.ty = ty.clone();
            }
            pending = 0;
            continue;
        }
        let decl = predicate_decl(p)?;
        out.push(FunctionDecl {
            name: decl.name,
            params: decl.params,
            ty: Type::Untyped,
            span: decl.span,
        });
        pending += 1;
    }
    Ok(())
}

/// The inside of `(:action ...)` after the keyword, up to its `)`.
fn action(p: &mut Parser<'_>, span: crate::pddl::ast::Span) -> PResult<Action> {
    let mut a = Action {
        name: p.name("the action's name")?,
        params: Vec::new(),
        precondition: None,
        effect: None,
        span,
    };
    while !p.is_close() {
        if p.is_word(":parameters") {
            p.keyword(":parameters")?;
            a.params = p.parameters()?;
        } else if p.is_word(":precondition") {
            p.keyword(":precondition")?;
            a.precondition = Some(p.condition()?);
        } else if p.is_word(":effect") {
            p.keyword(":effect")?;
            a.effect = Some(p.effect()?);
        } else {
            return Err(p.error("`:parameters`, `:precondition`, `:effect` or `)`"));
        }
    }
    Ok(a)
}
