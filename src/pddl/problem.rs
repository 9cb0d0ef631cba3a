//! Parsing a problem: `(define (problem name) (:domain d) section ...)` with sections in
//! any order (ALFRED writes `:metric` before `:objects`).
//!
//! Sections: `:domain`, `:requirements`, `:objects`, `:init`, `:goal` and `:metric`.

use crate::pddl::ast::{InitElement, Metric, MetricDirection, Problem};
use crate::pddl::error::Error;
use crate::pddl::parser::{parse_number, PResult, Parser};

/// Parses a problem. `file` names the source in error messages.
pub fn parse_problem(text: &str, file: &str) -> Result<Problem, Error> {
    let mut p = Parser::new(text, file);
    let problem = problem(&mut p)?;
    p.expect_end()?;
    Ok(problem)
}

fn problem(p: &mut Parser<'_>) -> PResult<Problem> {
    p.open()?;
    p.keyword("define")?;
    p.open()?;
    p.keyword("problem")?;
    let mut pr = Problem {
        name: p.name("the problem's name")?,
        ..Problem::default()
    };
    p.close()?;
    let mut seen_domain = false;
    while !p.is_close() {
        if section(p, &mut pr)? {
            seen_domain = true;
        }
    }
    if !seen_domain {
        return Err(p.error("a `(:domain name)` section"));
    }
    p.close()?;
    Ok(pr)
}

const SECTIONS: &str =
    "a section (`:domain`, `:requirements`, `:objects`, `:init`, `:goal`, `:metric`) or `)`";

/// Parses one section; true when it was `:domain`.
fn section(p: &mut Parser<'_>, pr: &mut Problem) -> PResult<bool> {
    if !p.is_open() {
        return Err(p.error(SECTIONS));
    }
    let kw = match p.peek_at(1) {
        Some(t) => t.text.to_ascii_lowercase(),
        None => String::new(),
    };
    p.open()?;
    let is_domain = kw == ":domain";
    match kw.as_str() {
        ":domain" => {
            p.keyword(":domain")?;
            pr.domain_span = p.span();
            pr.domain = p.name("the domain's name")?;
        }
        ":requirements" => {
            p.keyword(":requirements")?;
            while !p.is_close() {
                pr.requirements.push(p.requirement()?);
            }
        }
        ":objects" => {
            p.keyword(":objects")?;
            pr.objects.extend(p.typed_list(false)?);
        }
        ":init" => {
            p.keyword(":init")?;
            while !p.is_close() {
                pr.init.push(init_element(p)?);
            }
        }
        ":goal" => {
            p.keyword(":goal")?;
            pr.goal = p.condition()?;
        }
        ":metric" => {
            p.keyword(":metric")?;
            let direction = if p.is_word("minimize") {
                MetricDirection::Minimize
            } else if p.is_word("maximize") {
                MetricDirection::Maximize
            } else {
                return Err(p.error("`minimize` or `maximize`"));
            };
            p.word("`minimize` or `maximize`")?;
            let expr = p.numeric_expr()?;
            pr.metric = Some(Metric { direction, expr });
        }
        _ => return Err(p.error(SECTIONS)),
    }
    p.close()?;
    Ok(is_domain)
}

/// `(p a ...)`, `(not (p a ...))` or `(= (f a ...) number)`.
fn init_element(p: &mut Parser<'_>) -> PResult<InitElement> {
    if p.is_form("not") {
        p.open()?;
        p.keyword("not")?;
        let atom = p.atom()?;
        p.close()?;
        return Ok(InitElement::NotAtom(atom));
    }
    if p.is_form("=") {
        p.open()?;
        p.keyword("=")?;
        let f = p.function_term()?;
        let value = match p.peek().and_then(|t| parse_number(t.text)) {
            Some(x) => x,
            None => return Err(p.error("a number")),
        };
        p.word("a number")?;
        p.close()?;
        return Ok(InitElement::FunctionValue(f, value));
    }
    Ok(InitElement::Atom(p.atom()?))
}
