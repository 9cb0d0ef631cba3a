//! Errors in the domain, problem or goal handed to the validator (not in the plan).

use std::fmt;

use crate::pddl::ast::Span;

/// Which input an [`Error`] points into.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Part {
    /// The domain.
    Domain,
    /// The problem.
    Problem,
    /// A condition given by the caller (see [`World::compile_goal`](super::World::compile_goal)).
    Query,
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Part::Domain => "domain",
            Part::Problem => "problem",
            Part::Query => "condition",
        })
    }
}

/// What is wrong; see [`Error`] for where.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A type that is not declared.
    #[error("unknown type `{0}`")]
    UnknownType(String),
    /// A predicate that is not declared.
    #[error("unknown predicate `{0}`")]
    UnknownPredicate(String),
    /// A function that is not declared.
    #[error("unknown function `{0}`")]
    UnknownFunction(String),
    /// An object or constant declared neither in the domain nor in the problem.
    #[error("unknown object `{0}`")]
    UnknownObject(String),
    /// A variable used outside the scope of its parameter or quantifier.
    #[error("unbound variable `?{0}`")]
    UnboundVariable(String),
    /// A predicate or function used with the wrong number of arguments.
    #[error("`{name}` takes {expected} arguments, found {found}")]
    Arity {
        /// The predicate or function.
        name: String,
        /// Its declared arity.
        expected: usize,
        /// The number of arguments found.
        found: usize,
    },
    /// An effect or an init fact on a derived predicate.
    #[error("derived predicate `{0}` cannot be set by an effect or the initial state")]
    DerivedSet(String),
    /// Derived predicates that depend negatively on themselves through a cycle.
    #[error("derived predicates are not stratified: `{0}` depends negatively on itself")]
    NotStratified(String),
    /// A numeric expression that cannot be evaluated (such as a variable in a metric).
    #[error("unsupported numeric expression: {0}")]
    Numeric(String),
    /// Two actions with the same name.
    #[error("action `{0}` is defined twice")]
    DuplicateAction(String),
    /// Quantifiers nested so deep over so many objects that one evaluation could visit
    /// more cases than the validator takes ([`MAX_CASES`](super::MAX_CASES)).
    #[error(
        "these quantifiers range over up to {0} cases, more than the {max} the validator evaluates",
        max = super::MAX_CASES
    )]
    TooLarge(u64),
}

/// An error in the domain, problem or goal given to the validator.
///
/// Carries which input ([`Part`]) and where in it ([`Span`], line 0 when the node was
/// built in code), so a caller can print `FILE:LINE:COL: message`.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct Error {
    /// The input the error is in.
    pub part: Part,
    /// Where in that input.
    pub span: Span,
    /// What is wrong.
    pub kind: ErrorKind,
}

impl Error {
    pub(crate) fn new(part: Part, span: Span, kind: ErrorKind) -> Self {
        Error { part, span, kind }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.span.is_synthetic() {
            write!(f, "{}: {}", self.part, self.kind)
        } else {
            write!(
                f,
                "{} {}:{}: {}",
                self.part, self.span.line, self.span.col, self.kind
            )
        }
    }
}

impl std::error::Error for Error {}
