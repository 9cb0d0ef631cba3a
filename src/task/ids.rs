//! Typed ids of a ground task: facts, operators, axioms and literals.

use std::fmt;

/// A ground fact (a state variable): an index into [`Task::facts`](super::Task::facts).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FactId(pub u32);

/// A ground operator: an index into [`Task::operators`](super::Task::operators).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct OpId(pub u32);

/// A ground axiom (one rule of a derived fact).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct AxiomId(pub u32);

impl FactId {
    /// The dense index.
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl OpId {
    /// The dense index.
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl AxiomId {
    /// The dense index.
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A fact or its negation, packed in one word (`fact << 1 | negated`).
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Literal(u32);

impl Literal {
    /// The literal "`fact` holds".
    #[inline]
    pub fn pos(fact: FactId) -> Self {
        Literal(fact.0 << 1)
    }
    /// The literal "`fact` does not hold".
    #[inline]
    pub fn neg(fact: FactId) -> Self {
        Literal(fact.0 << 1 | 1)
    }
    /// A literal of `fact` with the given sign.
    #[inline]
    pub fn new(fact: FactId, positive: bool) -> Self {
        if positive {
            Self::pos(fact)
        } else {
            Self::neg(fact)
        }
    }
    /// The fact.
    #[inline]
    pub fn fact(self) -> FactId {
        FactId(self.0 >> 1)
    }
    /// True for "`fact` holds".
    #[inline]
    pub fn is_positive(self) -> bool {
        self.0 & 1 == 0
    }
    /// The opposite literal.
    #[inline]
    pub fn negated(self) -> Self {
        Literal(self.0 ^ 1)
    }
    /// The packed word (dense: `2 * fact + negated`).
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl fmt::Debug for Literal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_positive() {
            write!(f, "+{}", self.fact().0)
        } else {
            write!(f, "-{}", self.fact().0)
        }
    }
}
