//! The goal text parser: `literal (' ' literal)*` or `true`, with exact error columns.

use std::fmt;

use super::{Goal, Literal, Term};

/// Why a goal text does not parse: the 1-based column (in characters) and what was
/// expected there.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GoalParseError {
    /// 1-based column of the offending character (one past the end for a cut text).
    pub column: usize,
    /// What was expected and what was found.
    pub message: String,
}

impl fmt::Display for GoalParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "column {}: {}", self.column, self.message)
    }
}

impl std::error::Error for GoalParseError {}

/// Characters of a predicate name after its first letter.
pub(super) fn is_predicate_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '-'
}

/// Characters of a type name.
pub(super) fn is_type_char(c: char) -> bool {
    c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'
}

/// Characters of an instance name (a PDDL name).
pub(super) fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '-'
}

struct Cursor<'a> {
    chars: Vec<char>,
    pos: usize,
    _text: &'a str,
}

impl Cursor<'_> {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    fn error(&self, expected: &str) -> GoalParseError {
        let found = match self.peek() {
            Some(c) => format!("`{c}`"),
            None => "the end".to_string(),
        };
        GoalParseError {
            column: self.pos + 1,
            message: format!("expected {expected}, found {found}"),
        }
    }

    fn take_while(&mut self, ok: impl Fn(char) -> bool) -> String {
        let start = self.pos;
        while self.peek().is_some_and(&ok) {
            self.pos += 1;
        }
        self.chars[start..self.pos].iter().collect()
    }

    fn expect(&mut self, c: char) -> Result<(), GoalParseError> {
        if self.peek() == Some(c) {
            self.pos += 1;
            Ok(())
        } else {
            Err(self.error(&format!("`{c}`")))
        }
    }

    fn term(&mut self) -> Result<Term, GoalParseError> {
        match self.peek() {
            Some('*') => {
                self.pos += 1;
                let t = self.take_while(is_type_char);
                if t.is_empty() {
                    return Err(self.error("a type name after `*`"));
                }
                Ok(Term::Every(t))
            }
            Some('@') => {
                self.pos += 1;
                let n = self.take_while(is_name_char);
                if n.is_empty() {
                    return Err(self.error("an instance name after `@`"));
                }
                Ok(Term::Named(n))
            }
            Some(c) if is_type_char(c) => {
                let t = self.take_while(is_type_char);
                let mut index = 1;
                if self.peek() == Some('#') {
                    self.pos += 1;
                    let at = self.pos;
                    let digits = self.take_while(|c| c.is_ascii_digit());
                    index = match digits.parse::<u32>() {
                        Ok(n) if n >= 2 && !digits.starts_with('0') => n,
                        _ => {
                            self.pos = at;
                            return Err(self.error("an instance number of 2 or more after `#`"));
                        }
                    };
                }
                Ok(Term::Some {
                    type_name: t,
                    index,
                })
            }
            _ => Err(self.error("a term (`type`, `type#2`, `*type` or `@name`)")),
        }
    }

    fn literal(&mut self) -> Result<Literal, GoalParseError> {
        let negated = self.peek() == Some('!');
        if negated {
            self.pos += 1;
        }
        if !self.peek().is_some_and(|c| c.is_ascii_alphabetic()) {
            return Err(self.error("a predicate name"));
        }
        let predicate = self.take_while(is_predicate_char);
        self.expect('(')?;
        let mut args = Vec::new();
        if self.peek() == Some(')') {
            self.pos += 1;
        } else {
            loop {
                args.push(self.term()?);
                match self.peek() {
                    Some(',') => self.pos += 1,
                    Some(')') => {
                        self.pos += 1;
                        break;
                    }
                    _ => return Err(self.error("`,` or `)`")),
                }
            }
        }
        Ok(Literal {
            negated,
            predicate,
            args,
        })
    }
}

/// Parses the text form of a [`Goal`] (see the [module docs](super)).
pub fn parse_goal(text: &str) -> Result<Goal, GoalParseError> {
    if text == "true" {
        return Ok(Goal::default());
    }
    let mut c = Cursor {
        chars: text.chars().collect(),
        pos: 0,
        _text: text,
    };
    let mut literals = Vec::new();
    loop {
        literals.push(c.literal()?);
        match c.peek() {
            None => break,
            Some(' ') => {
                c.pos += 1;
            }
            Some(_) => return Err(c.error("` ` between literals, or the end")),
        }
    }
    Ok(Goal { literals })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse_goal(text)
            .err()
            .unwrap_or_else(|| panic!("{text} parsed"))
            .to_string()
    }

    #[test]
    fn errors_name_the_column() {
        assert_eq!(
            err(""),
            "column 1: expected a predicate name, found the end"
        );
        assert_eq!(
            err("isHot(mug)  holds(x)"),
            "column 12: expected a predicate name, found ` `"
        );
        assert_eq!(
            err("isHot(Mug)"),
            "column 7: expected a term (`type`, `type#2`, `*type` or `@name`), found `M`"
        );
        assert_eq!(
            err("isHot(mug#1)"),
            "column 11: expected an instance number of 2 or more after `#`, found `1`"
        );
        assert_eq!(
            err("isHot(mug)x"),
            "column 11: expected ` ` between literals, or the end, found `x`"
        );
        assert_eq!(err("isHot mug"), "column 6: expected `(`, found ` `");
        assert_eq!(
            err("!(mug)"),
            "column 2: expected a predicate name, found `(`"
        );
        assert_eq!(
            err("p(*)"),
            "column 4: expected a type name after `*`, found `)`"
        );
        assert_eq!(
            err("p(@)"),
            "column 4: expected an instance name after `@`, found `)`"
        );
        assert_eq!(
            err("p(a,)"),
            "column 5: expected a term (`type`, `type#2`, `*type` or `@name`), found `)`"
        );
        assert_eq!(
            err("p(\u{e9})"),
            "column 3: expected a term (`type`, `type#2`, `*type` or `@name`), found `\u{e9}`"
        );
        assert_eq!(err("true true"), "column 5: expected `(`, found ` `");
    }

    #[test]
    fn terms_of_every_kind() {
        let g = parse_goal("!opened(*receptacle) holds(@agent1,apple#3) p()").unwrap();
        assert!(g.literals[0].negated);
        assert_eq!(g.literals[0].args, [Term::every("receptacle")]);
        assert_eq!(
            g.literals[1].args,
            [Term::named("agent1"), Term::nth("apple", 3)]
        );
        assert!(g.literals[2].args.is_empty());
    }
}
