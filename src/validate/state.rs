//! Ground atoms and states: interned ids, [`Fact`] and [`State`].

use std::borrow::Borrow;
use std::collections::{HashMap, HashSet};

/// An object (domain constant or problem object) of a [`World`](super::World).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObjectId(pub(crate) u32);

impl ObjectId {
    /// The dense index of this object in its world.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A predicate (basic or derived) of a [`World`](super::World).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PredicateId(pub(crate) u32);

impl PredicateId {
    /// The dense index of this predicate in its world.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A numeric function (fluent) of a [`World`](super::World).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FunctionId(pub(crate) u32);

impl FunctionId {
    /// The dense index of this function in its world.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A ground atom `(p o1 ... on)` of interned ids; also the key of a ground fluent
/// `(f o1 ... on)`.
///
/// Stored as one boxed slice (symbol first, then arguments) so that membership tests
/// can borrow a stack buffer instead of allocating.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Fact(Box<[u32]>);

impl Fact {
    /// A ground atom of `predicate` over `args`.
    pub fn new(predicate: PredicateId, args: &[ObjectId]) -> Self {
        Self::from_raw(predicate.0, args.iter().map(|a| a.0))
    }

    pub(crate) fn from_raw(symbol: u32, args: impl Iterator<Item = u32>) -> Self {
        Fact(std::iter::once(symbol).chain(args).collect())
    }

    pub(crate) fn from_key(key: &[u32]) -> Self {
        Fact(key.into())
    }

    pub(crate) fn key(&self) -> &[u32] {
        &self.0
    }

    /// The predicate (or, for a fluent key, the function index).
    pub fn predicate(&self) -> PredicateId {
        PredicateId(self.0[0])
    }

    /// The arguments.
    pub fn args(&self) -> impl ExactSizeIterator<Item = ObjectId> + '_ {
        self.0[1..].iter().map(|&a| ObjectId(a))
    }

    /// The number of arguments.
    pub fn arity(&self) -> usize {
        self.0.len() - 1
    }
}

impl Borrow<[u32]> for Fact {
    fn borrow(&self) -> &[u32] {
        &self.0
    }
}

/// A state of a [`World`](super::World): the basic atoms that hold (closed world), the
/// derived atoms they imply, and the values of the fluents that effects change (such as
/// `total-cost`); fluents no effect changes (such as `distance`) live in the world.
///
/// States are made by a world ([`World::initial_state`](super::World::initial_state),
/// [`World::apply`](super::World::apply), [`World::state_from_init`](super::World::state_from_init)),
/// which keeps the derived atoms consistent with the basic ones. Two states are equal when
/// their basic atoms and fluent values are equal.
#[derive(Debug, Clone, Default)]
pub struct State {
    pub(crate) basic: HashSet<Fact>,
    pub(crate) derived: HashSet<Fact>,
    /// Values of the fluents effects change; keys use function ids.
    pub(crate) fluents: HashMap<Fact, f64>,
}

impl PartialEq for State {
    fn eq(&self, other: &Self) -> bool {
        self.basic == other.basic && self.fluents == other.fluents
    }
}

impl State {
    /// The number of basic atoms that hold.
    pub fn len(&self) -> usize {
        self.basic.len()
    }

    /// True when no basic atom holds.
    pub fn is_empty(&self) -> bool {
        self.basic.is_empty()
    }

    /// Whether a ground atom holds (basic or derived).
    pub fn contains(&self, fact: &Fact) -> bool {
        self.basic.contains(fact) || self.derived.contains(fact)
    }

    /// The basic atoms that hold, in no particular order.
    pub fn facts(&self) -> impl Iterator<Item = &Fact> {
        self.basic.iter()
    }

    /// The derived atoms that hold, in no particular order.
    pub fn derived_facts(&self) -> impl Iterator<Item = &Fact> {
        self.derived.iter()
    }

    pub(crate) fn holds_key(&self, key: &[u32], derived: bool) -> bool {
        if derived {
            self.derived.contains(key)
        } else {
            self.basic.contains(key)
        }
    }
}
