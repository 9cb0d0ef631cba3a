//! Fast Downward's exit codes and what each one means for a solve.
//!
//! The driver groups its codes by tens: 0–9 a plan was found, 10–19 no plan (proof or
//! incomplete search), 20–29 out of resources, 30–39 errors. [`ExitCode::verdict`] maps
//! each onto the adapter's answer: a [`Verdict`] that becomes an
//! [`Outcome`](crate::search::Outcome) or an error.
//!
//! ```
//! use roblm::solver::fast_downward::{Component, ExitCode, Verdict};
//! use roblm::search::Limit;
//!
//! let code = ExitCode::from_code(23).unwrap();
//! assert_eq!(code, ExitCode::SearchOutOfTime);
//! assert_eq!(
//!     code.verdict(),
//!     Verdict::OutOfResources { limit: Limit::Time, component: Component::Search }
//! );
//! assert_eq!(ExitCode::from_code(99), None);
//! ```

use std::fmt;

use crate::search::Limit;

/// One of Fast Downward's documented exit codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ExitCode {
    /// 0: a plan was found.
    Success,
    /// 1: a plan was found, then the search ran out of memory.
    PlanFoundOutOfMemory,
    /// 2: a plan was found, then the search ran out of time.
    PlanFoundOutOfTime,
    /// 3: a plan was found, then the search ran out of memory and time.
    PlanFoundOutOfMemoryAndTime,
    /// 10: the translator proved the task unsolvable.
    TranslateUnsolvable,
    /// 11: the search proved the task unsolvable.
    SearchUnsolvable,
    /// 12: the search ended without a plan and without a proof.
    SearchUnsolvedIncomplete,
    /// 13: no plan exists within the configured cost bound.
    SearchUnsolvableWithinBound,
    /// 20: the translator ran out of memory.
    TranslateOutOfMemory,
    /// 21: the translator ran out of time.
    TranslateOutOfTime,
    /// 22: the search ran out of memory.
    SearchOutOfMemory,
    /// 23: the search ran out of time.
    SearchOutOfTime,
    /// 24: the search ran out of memory and time.
    SearchOutOfMemoryAndTime,
    /// 30: the translator failed.
    TranslateCriticalError,
    /// 31: the translator rejected its input.
    TranslateInputError,
    /// 32: the search failed.
    SearchCriticalError,
    /// 33: the search rejected its input or options.
    SearchInputError,
    /// 34: the search does not support the task or options.
    SearchUnsupported,
    /// 35: the driver failed.
    DriverCriticalError,
    /// 36: the driver rejected its arguments.
    DriverInputError,
    /// 37: the driver does not support the request on this platform.
    DriverUnsupported,
}

/// Which part of Fast Downward ran out of a resource.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Component {
    /// The Python translator (PDDL to SAS+).
    Translator,
    /// The C++ search.
    Search,
}

impl fmt::Display for Component {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Component::Translator => "translator",
            Component::Search => "search",
        })
    }
}

/// What an exit code means for the solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Verdict {
    /// A plan was found; `then` names the limit hit afterwards, if any (anytime
    /// configurations keep improving until a limit stops them).
    Plan {
        /// The limit that ended the search after the plan was found.
        then: Option<Limit>,
    },
    /// The task has no plan.
    Unsolvable,
    /// The search ended without plan or proof.
    Incomplete,
    /// A component ran out of time or memory.
    OutOfResources {
        /// Which resource.
        limit: Limit,
        /// Which component.
        component: Component,
    },
    /// Fast Downward reported an error (codes 30–37).
    Error,
}

impl ExitCode {
    /// Every code, in numeric order.
    pub const ALL: [ExitCode; 21] = [
        ExitCode::Success,
        ExitCode::PlanFoundOutOfMemory,
        ExitCode::PlanFoundOutOfTime,
        ExitCode::PlanFoundOutOfMemoryAndTime,
        ExitCode::TranslateUnsolvable,
        ExitCode::SearchUnsolvable,
        ExitCode::SearchUnsolvedIncomplete,
        ExitCode::SearchUnsolvableWithinBound,
        ExitCode::TranslateOutOfMemory,
        ExitCode::TranslateOutOfTime,
        ExitCode::SearchOutOfMemory,
        ExitCode::SearchOutOfTime,
        ExitCode::SearchOutOfMemoryAndTime,
        ExitCode::TranslateCriticalError,
        ExitCode::TranslateInputError,
        ExitCode::SearchCriticalError,
        ExitCode::SearchInputError,
        ExitCode::SearchUnsupported,
        ExitCode::DriverCriticalError,
        ExitCode::DriverInputError,
        ExitCode::DriverUnsupported,
    ];

    /// The code for a process exit status, or `None` when Fast Downward does not define it.
    pub fn from_code(code: i32) -> Option<ExitCode> {
        ExitCode::ALL.into_iter().find(|c| c.code() == code)
    }

    /// The numeric exit status.
    pub fn code(self) -> i32 {
        match self {
            ExitCode::Success => 0,
            ExitCode::PlanFoundOutOfMemory => 1,
            ExitCode::PlanFoundOutOfTime => 2,
            ExitCode::PlanFoundOutOfMemoryAndTime => 3,
            ExitCode::TranslateUnsolvable => 10,
            ExitCode::SearchUnsolvable => 11,
            ExitCode::SearchUnsolvedIncomplete => 12,
            ExitCode::SearchUnsolvableWithinBound => 13,
            ExitCode::TranslateOutOfMemory => 20,
            ExitCode::TranslateOutOfTime => 21,
            ExitCode::SearchOutOfMemory => 22,
            ExitCode::SearchOutOfTime => 23,
            ExitCode::SearchOutOfMemoryAndTime => 24,
            ExitCode::TranslateCriticalError => 30,
            ExitCode::TranslateInputError => 31,
            ExitCode::SearchCriticalError => 32,
            ExitCode::SearchInputError => 33,
            ExitCode::SearchUnsupported => 34,
            ExitCode::DriverCriticalError => 35,
            ExitCode::DriverInputError => 36,
            ExitCode::DriverUnsupported => 37,
        }
    }

    /// What the code means for the solve.
    ///
    /// 13 (no plan within a cost bound) is [`Verdict::Incomplete`]: a bound set in the
    /// search options proves nothing about the task itself. 24 (memory and time) reports
    /// [`Limit::Memory`].
    pub fn verdict(self) -> Verdict {
        use ExitCode::*;
        let out = |limit, component| Verdict::OutOfResources { limit, component };
        match self {
            Success => Verdict::Plan { then: None },
            PlanFoundOutOfMemory | PlanFoundOutOfMemoryAndTime => Verdict::Plan {
                then: Some(Limit::Memory),
            },
            PlanFoundOutOfTime => Verdict::Plan {
                then: Some(Limit::Time),
            },
            TranslateUnsolvable | SearchUnsolvable => Verdict::Unsolvable,
            SearchUnsolvedIncomplete | SearchUnsolvableWithinBound => Verdict::Incomplete,
            TranslateOutOfMemory => out(Limit::Memory, Component::Translator),
            TranslateOutOfTime => out(Limit::Time, Component::Translator),
            SearchOutOfMemory | SearchOutOfMemoryAndTime => out(Limit::Memory, Component::Search),
            SearchOutOfTime => out(Limit::Time, Component::Search),
            TranslateCriticalError
            | TranslateInputError
            | SearchCriticalError
            | SearchInputError
            | SearchUnsupported
            | DriverCriticalError
            | DriverInputError
            | DriverUnsupported => Verdict::Error,
        }
    }

    /// True for the codes that say the input (the task, the search options or the
    /// driver's arguments) is wrong (31, 33, 36).
    pub fn is_input_error(self) -> bool {
        matches!(
            self,
            ExitCode::TranslateInputError | ExitCode::SearchInputError | ExitCode::DriverInputError
        )
    }

    /// True for the codes that say the request itself is unsupported (34, 37).
    pub fn is_unsupported(self) -> bool {
        matches!(
            self,
            ExitCode::SearchUnsupported | ExitCode::DriverUnsupported
        )
    }

    /// A one-line description, as Fast Downward documents it.
    pub fn description(self) -> &'static str {
        use ExitCode::*;
        match self {
            Success => "plan found",
            PlanFoundOutOfMemory => "plan found, then out of memory",
            PlanFoundOutOfTime => "plan found, then out of time",
            PlanFoundOutOfMemoryAndTime => "plan found, then out of memory and time",
            TranslateUnsolvable => "translator proved the task unsolvable",
            SearchUnsolvable => "search proved the task unsolvable",
            SearchUnsolvedIncomplete => "search ended without plan or proof",
            SearchUnsolvableWithinBound => "no plan within the cost bound",
            TranslateOutOfMemory => "translator out of memory",
            TranslateOutOfTime => "translator out of time",
            SearchOutOfMemory => "search out of memory",
            SearchOutOfTime => "search out of time",
            SearchOutOfMemoryAndTime => "search out of memory and time",
            TranslateCriticalError => "translator critical error",
            TranslateInputError => "translator input error",
            SearchCriticalError => "search critical error",
            SearchInputError => "search input error",
            SearchUnsupported => "search: unsupported feature",
            DriverCriticalError => "driver critical error",
            DriverInputError => "driver input error",
            DriverUnsupported => "driver: unsupported on this platform",
        }
    }
}

impl fmt::Display for ExitCode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.code(), self.description())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for c in ExitCode::ALL {
            assert_eq!(ExitCode::from_code(c.code()), Some(c));
        }
        for undefined in [-1, 4, 9, 14, 19, 25, 29, 38, 40, 137, 255] {
            assert_eq!(ExitCode::from_code(undefined), None, "{undefined}");
        }
    }

    #[test]
    fn verdicts_follow_the_groups_of_ten() {
        for c in ExitCode::ALL {
            let v = c.verdict();
            match c.code() {
                0..=3 => assert!(matches!(v, Verdict::Plan { .. }), "{c}"),
                10 | 11 => assert_eq!(v, Verdict::Unsolvable, "{c}"),
                12 | 13 => assert_eq!(v, Verdict::Incomplete, "{c}"),
                20..=24 => assert!(matches!(v, Verdict::OutOfResources { .. }), "{c}"),
                30..=37 => assert_eq!(v, Verdict::Error, "{c}"),
                _ => unreachable!("{c}"),
            }
        }
    }

    #[test]
    fn resource_codes_say_which_limit_and_component() {
        let cases = [
            (20, Limit::Memory, Component::Translator),
            (21, Limit::Time, Component::Translator),
            (22, Limit::Memory, Component::Search),
            (23, Limit::Time, Component::Search),
            (24, Limit::Memory, Component::Search),
        ];
        for (code, limit, component) in cases {
            let c = ExitCode::from_code(code).unwrap();
            assert_eq!(c.verdict(), Verdict::OutOfResources { limit, component });
        }
        assert_eq!(
            ExitCode::PlanFoundOutOfTime.verdict(),
            Verdict::Plan {
                then: Some(Limit::Time)
            }
        );
    }

    #[test]
    fn display_names_code_and_meaning() {
        assert_eq!(
            ExitCode::TranslateInputError.to_string(),
            "31 (translator input error)"
        );
        assert!(ExitCode::DriverUnsupported.is_unsupported());
        assert!(!ExitCode::SearchInputError.is_unsupported());
    }
}
