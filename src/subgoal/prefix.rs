//! Plan-prefix checking: does a piece of text start a valid plan?
//!
//! Constrained decoding asks, after each candidate token, whether the text generated so
//! far can still be completed into plan text that [`parse_plan`](super::parse_plan)
//! accepts, using only the eight actions (with their arities) and, when given, only the
//! types present in the scene. [`PlanGrammar::check`] answers [`PrefixState::Invalid`],
//! [`PrefixState::Partial`] (can go on, not a plan yet) or [`PrefixState::Complete`] (a
//! full plan that may also go on with another step).

use std::collections::BTreeSet;

use super::SubgoalAction;

/// How far a text is from a valid plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PrefixState {
    /// No completion of the text is a valid plan.
    Invalid,
    /// The text starts a valid plan but is not one yet.
    Partial,
    /// The text is a valid plan (another step may still follow).
    Complete,
}

/// The plan language over the eight actions and a set of types.
///
/// ```
/// use roblm::subgoal::{PlanGrammar, PrefixState};
/// let g = PlanGrammar::new(["apple", "fridge", "countertop"]);
/// assert_eq!(g.check("0.GotoLocation(count"), PrefixState::Partial);
/// assert_eq!(g.check("0.GotoLocation(sink"), PrefixState::Invalid);
/// assert_eq!(g.check("0.PickupObject(apple)"), PrefixState::Complete);
/// ```
#[derive(Debug, Clone, Default)]
pub struct PlanGrammar {
    /// Allowed argument types; `None` allows any lower-case word.
    types: Option<BTreeSet<String>>,
}

enum At {
    Index {
        digits: usize,
    },
    Action {
        start: usize,
    },
    Args {
        action: SubgoalAction,
        done: usize,
        start: usize,
    },
    AfterStep,
    Between,
}

impl PlanGrammar {
    /// The grammar with arguments restricted to `types` (lower-cased).
    pub fn new<I, S>(types: I) -> Self
    where
        I: IntoIterator<Item = S>,
        S: AsRef<str>,
    {
        PlanGrammar {
            types: Some(
                types
                    .into_iter()
                    .map(|t| t.as_ref().to_lowercase())
                    .collect(),
            ),
        }
    }

    /// The grammar that allows any lower-case word as an argument.
    pub fn any_types() -> Self {
        PlanGrammar { types: None }
    }

    fn arg_prefix_ok(&self, arg: &str) -> bool {
        match &self.types {
            None => true,
            Some(types) => types
                .range::<str, _>((std::ops::Bound::Included(arg), std::ops::Bound::Unbounded))
                .next()
                .is_some_and(|t| t.starts_with(arg)),
        }
    }

    fn arg_complete(&self, arg: &str) -> bool {
        !arg.is_empty() && self.types.as_ref().is_none_or(|t| t.contains(arg))
    }

    /// Checks `text` (see [`PrefixState`]). Steps are separated by exactly one space, as
    /// the models are trained to write them.
    pub fn check(&self, text: &str) -> PrefixState {
        let bytes = text.as_bytes();
        let mut step = 0usize;
        let mut index_text = String::from("0");
        let mut at = At::Index { digits: 0 };
        for (i, &b) in bytes.iter().enumerate() {
            // Plans are ASCII; this also keeps the slicing below on char boundaries.
            if !b.is_ascii() {
                return PrefixState::Invalid;
            }
            let c = b as char;
            at = match at {
                At::Index { digits } => {
                    if c == '.' && digits == index_text.len() {
                        At::Action { start: i + 1 }
                    } else if digits < index_text.len() && index_text.as_bytes()[digits] == b {
                        At::Index { digits: digits + 1 }
                    } else {
                        return PrefixState::Invalid;
                    }
                }
                At::Action { start } => {
                    let name = &text[start..i];
                    if c == '(' {
                        match SubgoalAction::ALL.iter().find(|a| a.as_str() == name) {
                            Some(&action) => At::Args {
                                action,
                                done: 0,
                                start: i + 1,
                            },
                            None => return PrefixState::Invalid,
                        }
                    } else {
                        let next = &text[start..=i];
                        if !SubgoalAction::ALL
                            .iter()
                            .any(|a| a.as_str().starts_with(next))
                        {
                            return PrefixState::Invalid;
                        }
                        At::Action { start }
                    }
                }
                At::Args {
                    action,
                    done,
                    start,
                } => {
                    let arg = &text[start..i];
                    match c {
                        ',' if self.arg_complete(arg) && done + 1 < action.arity() => At::Args {
                            action,
                            done: done + 1,
                            start: i + 1,
                        },
                        ')' if self.arg_complete(arg) && done + 1 == action.arity() => {
                            At::AfterStep
                        }
                        c if c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' => {
                            if !self.arg_prefix_ok(&text[start..=i]) {
                                return PrefixState::Invalid;
                            }
                            At::Args {
                                action,
                                done,
                                start,
                            }
                        }
                        _ => return PrefixState::Invalid,
                    }
                }
                At::AfterStep => {
                    if c != ' ' {
                        return PrefixState::Invalid;
                    }
                    step += 1;
                    index_text = step.to_string();
                    At::Between
                }
                At::Between => {
                    if index_text.as_bytes()[0] == b {
                        At::Index { digits: 1 }
                    } else {
                        return PrefixState::Invalid;
                    }
                }
            };
            // An index such as `1` is complete; `At::Index` with all digits waits for `.`.
        }
        match at {
            At::AfterStep => PrefixState::Complete,
            _ => PrefixState::Partial,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subgoal::parse_plan;

    #[test]
    fn prefixes_of_a_valid_plan_are_partial_or_complete() {
        let text = "0.GotoLocation(countertop) 1.PickupObject(apple) 2.GotoLocation(fridge) \
                    3.CoolObject(apple) 4.GotoLocation(diningtable) 5.PutObject(apple,diningtable) \
                    6.GotoLocation(x) 7.GotoLocation(x) 8.GotoLocation(x) 9.GotoLocation(x) \
                    10.GotoLocation(x)";
        let g = PlanGrammar::new(["countertop", "apple", "fridge", "diningtable", "x"]);
        for end in 0..=text.len() {
            let state = g.check(&text[..end]);
            assert_ne!(state, PrefixState::Invalid, "{}", &text[..end]);
            assert_eq!(
                state == PrefixState::Complete,
                parse_plan(&text[..end]).is_ok() && text[..end].ends_with(')'),
                "{}",
                &text[..end]
            );
        }
    }

    #[test]
    fn rejects_what_the_parser_rejects() {
        let g = PlanGrammar::new(["apple", "fridge", "sink"]);
        for bad in [
            "1.",
            "0,",
            "0.Goto(",
            "0.GotoLocation(tv",
            "0.PutObject(apple)",
            "0.PickupObject(apple,",
            "0.PickupObject(apple)  ",
            "0.PickupObject(apple) 2",
            "0.PickupObject(apple)1",
            "0.PickupObject()",
            "0.\u{e9}",
            "0.GotoLocation(\u{e9}",
        ] {
            assert_eq!(g.check(bad), PrefixState::Invalid, "{bad}");
        }
        assert_eq!(
            PlanGrammar::any_types().check("0.GotoLocation(tv)"),
            PrefixState::Complete
        );
        assert_eq!(g.check(""), PrefixState::Partial);
    }
}
