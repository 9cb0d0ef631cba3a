//! The PDDL abstract syntax tree: what a parsed domain, problem or plan holds.
//!
//! Names are case-insensitive in PDDL. A [`Name`] keeps the normalised (lower-case)
//! key, used for equality, hashing and ordering, and the original spelling, used for
//! messages and output. [`Span`]s record where a node came from for error messages;
//! they never take part in equality, so `parse(write(x)) == x` holds.
//!
//! ```
//! use roblm::pddl::ast::Name;
//! assert_eq!(Name::new("atLocation"), Name::new("ATLOCATION"));
//! assert_eq!(Name::new("atLocation").original(), "atLocation");
//! assert_eq!(Name::new("atLocation").as_str(), "atlocation");
//! ```

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};

/// A position in a source text (1-based line and column). Ignored by `==`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Span {
    /// 1-based line; 0 when the node was built in code.
    pub line: u32,
    /// 1-based column (in characters); 0 when the node was built in code.
    pub col: u32,
}

impl Span {
    /// A span at `line`, `col`.
    pub fn new(line: u32, col: u32) -> Self {
        Span { line, col }
    }

    /// True when the node was built in code rather than parsed.
    pub fn is_synthetic(&self) -> bool {
        self.line == 0
    }
}

impl PartialEq for Span {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}
impl Eq for Span {}
impl Hash for Span {
    fn hash<H: Hasher>(&self, _state: &mut H) {}
}

/// A case-insensitive PDDL name (without the `?` of variables or the `:` of keywords).
#[derive(Clone)]
pub struct Name {
    key: String,
    original: String,
}

impl Name {
    /// A name with this spelling; its key is the lower-case form.
    pub fn new(text: impl Into<String>) -> Self {
        let original = text.into();
        Name {
            key: original.to_lowercase(),
            original,
        }
    }

    /// The normalised (lower-case) key.
    pub fn as_str(&self) -> &str {
        &self.key
    }

    /// The spelling found in the source.
    pub fn original(&self) -> &str {
        &self.original
    }
}

impl PartialEq for Name {
    fn eq(&self, other: &Self) -> bool {
        self.key == other.key
    }
}
impl Eq for Name {}
impl Hash for Name {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.key.hash(state)
    }
}
impl PartialOrd for Name {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Name {
    fn cmp(&self, other: &Self) -> Ordering {
        self.key.cmp(&other.key)
    }
}
impl fmt::Debug for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.original)
    }
}
impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.original)
    }
}
impl From<&str> for Name {
    fn from(s: &str) -> Self {
        Name::new(s)
    }
}

/// The type given to a typed name: none (implicitly `object`), one type, or `(either ...)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub enum Type {
    /// No `- type` was written.
    #[default]
    Untyped,
    /// `- t`.
    Named(Name),
    /// `- (either t1 t2 ...)`.
    Either(Vec<Name>),
}

/// A name with its type: a parameter `?x - t`, an object `a - t`, or a type declaration `sub - super`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct TypedName {
    /// The name (for variables, without `?`).
    pub name: Name,
    /// Its type.
    pub ty: Type,
    /// Where it was declared.
    pub span: Span,
}

/// An argument of an atom or function term.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Term {
    /// A variable `?x` (stored without `?`).
    Var(Name),
    /// An object or constant.
    Const(Name),
}

impl Term {
    /// The name of the variable or constant.
    pub fn name(&self) -> &Name {
        match self {
            Term::Var(n) | Term::Const(n) => n,
        }
    }
}

/// `(predicate term ...)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Atom {
    /// The predicate.
    pub predicate: Name,
    /// Its arguments.
    pub args: Vec<Term>,
    /// Where the atom starts.
    pub span: Span,
}

/// `(function term ...)`, a numeric fluent such as `(distance ?a ?b)` or `(total-cost)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct FunctionTerm {
    /// The function.
    pub function: Name,
    /// Its arguments.
    pub args: Vec<Term>,
    /// Where the term starts.
    pub span: Span,
}

/// A binary arithmetic operator in a numeric expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BinaryOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
}

/// A numeric expression: a number, a function term or arithmetic on them.
#[derive(Debug, Clone, PartialEq)]
pub enum NumericExpr {
    /// A literal number (integers and decimals).
    Number(f64),
    /// A function term.
    Function(FunctionTerm),
    /// `(op a b)`.
    Binary(BinaryOp, Box<NumericExpr>, Box<NumericExpr>),
    /// `(- a)`.
    Negate(Box<NumericExpr>),
}

/// A goal description: preconditions, goals and the bodies of derived predicates.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Condition {
    /// An atom.
    Atom(Atom),
    /// `(= a b)`.
    Equal(Term, Term, Span),
    /// `(not c)`.
    Not(Box<Condition>),
    /// `(and c ...)`; `(and)` is true.
    And(Vec<Condition>),
    /// `(or c ...)`; `(or)` is false.
    Or(Vec<Condition>),
    /// `(imply a b)`.
    Imply(Box<Condition>, Box<Condition>),
    /// `(exists (params) c)`.
    Exists(Vec<TypedName>, Box<Condition>),
    /// `(forall (params) c)`.
    Forall(Vec<TypedName>, Box<Condition>),
}

/// Which way an assignment changes a function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AssignOp {
    /// `increase`
    Increase,
    /// `decrease`
    Decrease,
}

/// An action effect.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// `(and e ...)`.
    And(Vec<Effect>),
    /// An atom made true.
    Add(Atom),
    /// `(not atom)`: an atom made false.
    Delete(Atom),
    /// `(forall (params) e)`.
    Forall(Vec<TypedName>, Box<Effect>),
    /// `(when c e)`.
    When(Condition, Box<Effect>),
    /// `(increase f expr)` or `(decrease f expr)`.
    Assign(AssignOp, FunctionTerm, NumericExpr),
}

/// A predicate declaration `(name ?p - t ...)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct PredicateDecl {
    /// The predicate.
    pub name: Name,
    /// Its typed parameters.
    pub params: Vec<TypedName>,
    /// Where it was declared.
    pub span: Span,
}

/// A function declaration `(name ?p ...) [- number]`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct FunctionDecl {
    /// The function.
    pub name: Name,
    /// Its parameters; ALFRED leaves their types undeclared.
    pub params: Vec<TypedName>,
    /// The declared result type (`number`), if any.
    pub ty: Type,
    /// Where it was declared.
    pub span: Span,
}

/// An action schema.
#[derive(Debug, Clone, PartialEq)]
pub struct Action {
    /// The action's name.
    pub name: Name,
    /// Typed parameters.
    pub params: Vec<TypedName>,
    /// The precondition; `None` when absent.
    pub precondition: Option<Condition>,
    /// The effect; `None` when absent.
    pub effect: Option<Effect>,
    /// Where `(:action` starts.
    pub span: Span,
}

/// A derived predicate `(:derived (p ?x - t) body)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct DerivedPredicate {
    /// The head: predicate and typed parameters.
    pub head: PredicateDecl,
    /// The body.
    pub body: Condition,
    /// Where `(:derived` starts.
    pub span: Span,
}

/// A PDDL domain.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Domain {
    /// `(domain name)`.
    pub name: Name,
    /// Requirement flags, without the colon (`strips`, `adl`, `action-costs`...).
    pub requirements: Vec<Name>,
    /// Type declarations: each type with its parent (`Untyped` = `object`).
    pub types: Vec<TypedName>,
    /// Constants.
    pub constants: Vec<TypedName>,
    /// Predicates.
    pub predicates: Vec<PredicateDecl>,
    /// Functions.
    pub functions: Vec<FunctionDecl>,
    /// Actions, in source order.
    pub actions: Vec<Action>,
    /// Derived predicates, in source order.
    pub derived: Vec<DerivedPredicate>,
}

impl Default for Name {
    fn default() -> Self {
        Name::new("")
    }
}

/// A fact of the initial state.
#[derive(Debug, Clone, PartialEq)]
pub enum InitElement {
    /// A ground atom that holds.
    Atom(Atom),
    /// `(not atom)` in the initial state (allowed, and a no-op under the closed world).
    NotAtom(Atom),
    /// `(= (f args) value)`.
    FunctionValue(FunctionTerm, f64),
}

/// `minimize` or `maximize`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MetricDirection {
    /// `minimize`
    Minimize,
    /// `maximize`
    Maximize,
}

/// `(:metric direction expr)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Metric {
    /// Minimise or maximise.
    pub direction: MetricDirection,
    /// The expression, usually `(total-cost)`.
    pub expr: NumericExpr,
}

/// A PDDL problem.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Problem {
    /// `(problem name)`.
    pub name: Name,
    /// `(:domain name)`.
    pub domain: Name,
    /// Where the domain's name is written (synthetic when built in code).
    pub domain_span: Span,
    /// Requirement flags of the problem, if any.
    pub requirements: Vec<Name>,
    /// Objects.
    pub objects: Vec<TypedName>,
    /// The initial state.
    pub init: Vec<InitElement>,
    /// The goal; `And(vec![])` when trivially true.
    pub goal: Condition,
    /// The metric, if any.
    pub metric: Option<Metric>,
}

/// A condition is the simplest compiled goal a world can keep (see the planner's
/// `World::Goal`).
impl AsRef<Condition> for Condition {
    fn as_ref(&self) -> &Condition {
        self
    }
}

impl Default for Condition {
    fn default() -> Self {
        Condition::And(Vec::new())
    }
}

/// One step of a plan: `(action arg ...)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct PlanStep {
    /// The action's name.
    pub action: Name,
    /// Its (object) arguments.
    pub args: Vec<Name>,
    /// Where the step starts in the plan file.
    pub span: Span,
}

impl fmt::Display for PlanStep {
    /// IPC format: `(action arg ...)`, original spelling.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}", self.action)?;
        for a in &self.args {
            write!(f, " {a}")?;
        }
        f.write_str(")")
    }
}

/// A sequential plan.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct Plan {
    /// The steps, in order.
    pub steps: Vec<PlanStep>,
}
