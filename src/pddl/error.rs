//! Errors and warnings of the PDDL front end.
//!
//! Every error names the file, line and column it comes from. Parse errors also say what
//! was expected, what was found, and carry the offending source line, which they print
//! under the message with a caret at the column:
//!
//! ```text
//! blocks.pddl:3:12: expected `)`, found `:effect`
//!    3 | (:action a :effect (p)
//!      |            ^
//! ```
//!
//! Semantic errors ([`crate::pddl::check`]) are separate variants, one per kind of
//! mistake, each with a [`Location`].

use std::fmt;

use crate::excerpt::Excerpt;

/// A place in a source file: file name, 1-based line and column (0 when unknown).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct Location {
    /// File name as given by the caller.
    pub file: String,
    /// 1-based line; 0 when the node was built in code.
    pub line: u32,
    /// 1-based column; 0 when the node was built in code.
    pub col: u32,
}

impl Location {
    /// The location of `span` in `file`.
    pub fn new(file: &str, span: crate::pddl::ast::Span) -> Self {
        Location {
            file: file.to_string(),
            line: span.line,
            col: span.col,
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.col)
    }
}

/// Errors of the PDDL front end.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The text does not parse.
    #[error("{file}:{line}:{col}: expected {expected}, found {found}{}", snippet(source_line, *col))]
    Parse {
        /// File name as given by the caller.
        file: String,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        col: u32,
        /// What the parser expected.
        expected: String,
        /// What it found.
        found: String,
        /// The text of the offending line (empty at the end of the input).
        source_line: String,
    },
    /// A file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A predicate is used but not declared.
    #[error("{at}: undeclared predicate `{name}`")]
    UndeclaredPredicate {
        /// Where it is used.
        at: Location,
        /// Its name, as written.
        name: String,
    },
    /// A function is used but not declared.
    #[error("{at}: undeclared function `{name}`")]
    UndeclaredFunction {
        /// Where it is used.
        at: Location,
        /// Its name, as written.
        name: String,
    },
    /// A type is used but not declared.
    #[error("{at}: undeclared type `{name}`")]
    UndeclaredType {
        /// Where it is used.
        at: Location,
        /// Its name, as written.
        name: String,
    },
    /// An object or constant is used but declared neither in the domain nor the problem.
    #[error("{at}: undeclared object or constant `{name}`")]
    UndeclaredObject {
        /// Where it is used.
        at: Location,
        /// Its name, as written.
        name: String,
    },
    /// A variable is used outside the parameters and quantifiers that bind it.
    #[error("{at}: unbound variable `?{name}`")]
    UnboundVariable {
        /// Where it is used.
        at: Location,
        /// Its name, as written (without `?`).
        name: String,
    },
    /// A predicate, function or action is given the wrong number of arguments.
    #[error("{at}: {what} `{name}` takes {expected} argument(s), given {found}")]
    WrongArity {
        /// Where it is used.
        at: Location,
        /// `predicate`, `function` or `action`.
        what: &'static str,
        /// Its name, as written.
        name: String,
        /// The declared number of parameters.
        expected: usize,
        /// The number of arguments given.
        found: usize,
    },
    /// A `:requirements` flag that PDDL does not define.
    #[error("{at}: unknown requirement `:{name}`")]
    UnknownRequirement {
        /// Where the requirements section is.
        at: Location,
        /// The flag, as written (without `:`).
        name: String,
    },
    /// An object or constant of the wrong type fills a parameter.
    #[error("{at}: `{name}` is of type {found}, expected {expected}")]
    TypeMismatch {
        /// Where it is used.
        at: Location,
        /// The object or constant, as written.
        name: String,
        /// The parameter's type.
        expected: String,
        /// The object's type.
        found: String,
    },
    /// The same name is declared twice where that is ambiguous.
    #[error("{at}: {what} `{name}` is declared twice")]
    Duplicate {
        /// Where the second declaration is.
        at: Location,
        /// `predicate`, `function`, `action`, `type`, `object` or `parameter`.
        what: &'static str,
        /// Its name, as written.
        name: String,
    },
    /// A construct of PDDL or of one of its extensions that is read but not planned with:
    /// numeric conditions and assignments, non-deterministic effects, preferences,
    /// durative actions. It points at the construct's keyword.
    #[error("{at}: {construct} is not supported: {reason}{}", snippet(source_line, at.col))]
    Unsupported {
        /// Where the construct's keyword is.
        at: Location,
        /// The construct, with its keyword (``numeric comparison `>=` ``).
        construct: String,
        /// What is supported instead.
        reason: &'static str,
        /// The text of the offending line.
        source_line: String,
    },
    /// An effect or the initial state sets a derived predicate (its atoms are computed).
    #[error("{at}: derived predicate `{name}` cannot be set by an effect or the initial state")]
    DerivedSet {
        /// Where it is set.
        at: Location,
        /// Its name, as written.
        name: String,
    },
}

impl Error {
    /// The file, line and column the error points at (line and column 0 for I/O errors).
    pub fn location(&self) -> Location {
        match self {
            Error::Parse {
                file, line, col, ..
            } => Location {
                file: file.clone(),
                line: *line,
                col: *col,
            },
            Error::Io { file, .. } => Location {
                file: file.clone(),
                line: 0,
                col: 0,
            },
            Error::UndeclaredPredicate { at, .. }
            | Error::UndeclaredFunction { at, .. }
            | Error::UndeclaredType { at, .. }
            | Error::UndeclaredObject { at, .. }
            | Error::UnboundVariable { at, .. }
            | Error::WrongArity { at, .. }
            | Error::UnknownRequirement { at, .. }
            | Error::TypeMismatch { at, .. }
            | Error::Duplicate { at, .. }
            | Error::DerivedSet { at, .. }
            | Error::Unsupported { at, .. } => at.clone(),
        }
    }

    /// The message without the location prefix and the source snippet.
    pub fn message(&self) -> String {
        let full = self.to_string();
        let first = full.lines().next().unwrap_or("");
        let prefix = self.location().to_string();
        first
            .strip_prefix(&prefix)
            .and_then(|s| s.strip_prefix(": "))
            .unwrap_or(first)
            .to_string()
    }
}

/// The source line with a caret under `col`, on lines of their own; empty without a line.
/// A long line shows a window around the column ([`crate::excerpt`]).
fn snippet(source_line: &str, col: u32) -> String {
    if source_line.is_empty() {
        return String::new();
    }
    let e = Excerpt::new(source_line, col as usize);
    format!("\n  | {}\n  | {}", e.line, e.caret)
}

/// A problem that does not stop the file from being used.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// Where it is.
    pub at: Location,
    /// What kind of warning.
    pub kind: WarningKind,
    /// A readable description (without the location).
    pub message: String,
}

/// The kinds of [`Warning`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum WarningKind {
    /// A domain uses a constant it does not declare; problems may declare it as an object
    /// (ALFRED's domain does this with `SinkBasinType` and others).
    ConstantFromProblem,
    /// The problem names a different domain than the one it is checked against.
    DomainNameMismatch,
    /// A name is declared more than once, harmlessly.
    Redeclared,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.at, self.message)
    }
}
