//! Parsing a plan in IPC format: one `(action arg ...)` per step, `;` comments.
//!
//! Also accepted, as planners print them: a step index `0:` or `0.000:` before a step
//! and a duration `[1]` after it (both ignored).

use crate::pddl::ast::{Plan, PlanStep};
use crate::pddl::error::Error;
use crate::pddl::lexer::TokenKind;
use crate::pddl::parser::{is_plain_name, Parser};

/// Parses a plan in IPC format (`(action arg ...)` per line, `;` comments).
pub fn parse_plan(text: &str, file: &str) -> Result<Plan, Error> {
    let mut p = Parser::new(text, file);
    let mut plan = Plan::default();
    while let Some(t) = p.peek() {
        if t.kind == TokenKind::Word && (is_step_index(t.text) || is_duration(t.text)) {
            p.word("a step")?;
            continue;
        }
        let span = p.span();
        if !p.is_open() {
            return Err(p.error("a step `(action arg ...)`"));
        }
        p.open()?;
        let action = p.name("an action name")?;
        let mut args = Vec::new();
        while !p.is_close() {
            match p.peek() {
                Some(t) if t.kind == TokenKind::Word && is_plain_name(t.text) => {
                    args.push(p.name("an object")?);
                }
                _ => return Err(p.error("an object name or `)`")),
            }
        }
        p.close()?;
        plan.steps.push(PlanStep { action, args, span });
    }
    Ok(plan)
}

/// `12:` or `0.000:`.
fn is_step_index(text: &str) -> bool {
    text.strip_suffix(':')
        .is_some_and(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit() || c == '.'))
}

/// `[1]` or `[0.5]`.
fn is_duration(text: &str) -> bool {
    text.len() >= 2 && text.starts_with('[') && text.ends_with(']')
}
