//! Ground facts of the household domain and the world state as a set of them.
//!
//! Predicates keep the domain's spelling (`inReceptacle`); arguments are lower-case
//! PDDL names, so comparisons are exact.
//!
//! ```
//! use roblm::alfred::facts::{Fact, State};
//! let mut s = State::default();
//! s.insert(Fact::new("INRECEPTACLE", ["Apple_1", "fridge_1"]));
//! assert!(s.contains(&Fact::new("inReceptacle", ["apple_1", "FRIDGE_1"])));
//! assert_eq!(s.with("inReceptacle").count(), 1);
//! ```

use std::collections::BTreeSet;
use std::fmt;

use crate::pddl::ast::{Atom, Name, Span, Term};

/// The household domain's predicates, in its spelling.
pub const PREDICATES: [&str; 26] = [
    "atLocation",
    "receptacleAtLocation",
    "objectAtLocation",
    "openable",
    "opened",
    "inReceptacle",
    "isReceptacleObject",
    "inReceptacleObject",
    "wasInReceptacle",
    "receptacleType",
    "objectType",
    "holds",
    "holdsAny",
    "holdsAnyReceptacleObject",
    "isClean",
    "cleanable",
    "isHot",
    "heatable",
    "isCool",
    "coolable",
    "toggleable",
    "isOn",
    "isToggled",
    "sliceable",
    "isSliced",
    "checked",
];

/// A ground atom.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Fact {
    /// The predicate, in the domain's spelling when it is one of [`PREDICATES`].
    pub predicate: String,
    /// Lower-case object names.
    pub args: Vec<String>,
}

impl Fact {
    /// A fact; the predicate is respelled as the domain writes it, arguments lower-cased.
    pub fn new<S: AsRef<str>>(predicate: &str, args: impl IntoIterator<Item = S>) -> Self {
        let predicate = PREDICATES
            .iter()
            .find(|p| p.eq_ignore_ascii_case(predicate))
            .map(|p| p.to_string())
            .unwrap_or_else(|| predicate.to_string());
        Fact {
            predicate,
            args: args
                .into_iter()
                .map(|a| a.as_ref().to_ascii_lowercase())
                .collect(),
        }
    }

    /// The fact as a PDDL atom.
    pub fn to_atom(&self) -> Atom {
        Atom {
            predicate: Name::new(self.predicate.as_str()),
            args: self
                .args
                .iter()
                .map(|a| Term::Const(Name::new(a.as_str())))
                .collect(),
            span: Span::default(),
        }
    }

    /// A fact from a ground PDDL atom; `None` when an argument is a variable.
    pub fn from_atom(atom: &Atom) -> Option<Self> {
        let mut args = Vec::with_capacity(atom.args.len());
        for t in &atom.args {
            match t {
                Term::Const(n) => args.push(n.as_str().to_string()),
                Term::Var(_) => return None,
            }
        }
        Some(Fact::new(atom.predicate.original(), args))
    }
}

impl fmt::Display for Fact {
    /// `(inReceptacle apple_1 fridge_1)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}", self.predicate)?;
        for a in &self.args {
            write!(f, " {a}")?;
        }
        f.write_str(")")
    }
}

/// A set of true ground facts (closed world).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct State {
    facts: BTreeSet<Fact>,
}

impl State {
    /// Adds a fact; true when it was new.
    pub fn insert(&mut self, fact: Fact) -> bool {
        self.facts.insert(fact)
    }

    /// Removes a fact; true when it was there.
    pub fn remove(&mut self, fact: &Fact) -> bool {
        self.facts.remove(fact)
    }

    /// Whether the fact holds.
    pub fn contains(&self, fact: &Fact) -> bool {
        self.facts.contains(fact)
    }

    /// Whether `predicate(args...)` holds (predicate spelled as the domain does).
    pub fn holds(&self, predicate: &str, args: &[&str]) -> bool {
        self.facts
            .contains(&Fact::new(predicate, args.iter().copied()))
    }

    /// The facts of one predicate (domain spelling).
    pub fn with<'a>(&'a self, predicate: &'a str) -> impl Iterator<Item = &'a Fact> + 'a {
        self.facts.iter().filter(move |f| f.predicate == predicate)
    }

    /// All facts, sorted.
    pub fn iter(&self) -> impl Iterator<Item = &Fact> {
        self.facts.iter()
    }

    /// The number of facts.
    pub fn len(&self) -> usize {
        self.facts.len()
    }

    /// True when no fact holds.
    pub fn is_empty(&self) -> bool {
        self.facts.is_empty()
    }
}

impl FromIterator<Fact> for State {
    fn from_iter<I: IntoIterator<Item = Fact>>(iter: I) -> Self {
        State {
            facts: iter.into_iter().collect(),
        }
    }
}
