//! Names and conversions: ids of a [`World`] to names and back, states to PDDL atoms
//! and init elements, steps to text.

use super::{GroundAction, World};
use crate::pddl::ast::{Atom, FunctionTerm, InitElement, Name, Span, Term};
use crate::validate::state::{Fact, FunctionId, ObjectId, PredicateId, State};

impl World {
    /// The object of this name (case-insensitive).
    pub fn object(&self, name: &str) -> Option<ObjectId> {
        self.object_index
            .get(&name.to_lowercase())
            .map(|&o| ObjectId(o))
    }

    /// The name of an object, as declared.
    pub fn object_name(&self, object: ObjectId) -> &Name {
        &self.syms.objects[object.index()]
    }

    /// All objects, in declaration order (domain constants first).
    pub fn objects(&self) -> impl ExactSizeIterator<Item = ObjectId> {
        (0..self.syms.objects.len() as u32).map(ObjectId)
    }

    /// The objects of a type (subtypes included), or `None` for an unknown type.
    pub fn objects_of_type(&self, ty: &str) -> Option<impl Iterator<Item = ObjectId> + '_> {
        let &t = self.type_index.get(&ty.to_lowercase())?;
        Some(self.type_members[t as usize].iter().map(|&o| ObjectId(o)))
    }

    /// The predicate of this name (case-insensitive).
    pub fn predicate(&self, name: &str) -> Option<PredicateId> {
        self.predicate_index
            .get(&name.to_lowercase())
            .map(|&p| PredicateId(p))
    }

    /// All predicates, in declaration order.
    pub fn predicates(&self) -> impl ExactSizeIterator<Item = PredicateId> {
        (0..self.syms.predicates.len() as u32).map(PredicateId)
    }

    /// The name of a predicate, as declared.
    pub fn predicate_name(&self, predicate: PredicateId) -> &Name {
        &self.syms.predicates[predicate.index()]
    }

    /// Whether a predicate is derived.
    pub fn is_derived(&self, predicate: PredicateId) -> bool {
        self.derived[predicate.index()]
    }

    /// The function of this name (case-insensitive).
    pub fn function(&self, name: &str) -> Option<FunctionId> {
        self.function_index
            .get(&name.to_lowercase())
            .map(|&f| FunctionId(f))
    }

    /// The value of a ground fluent in `state`, if defined.
    pub fn fluent(&self, state: &State, function: FunctionId, args: &[ObjectId]) -> Option<f64> {
        let key: Vec<u32> = std::iter::once(function.0)
            .chain(args.iter().map(|a| a.0))
            .collect();
        if self.function_arity.get(function.index()) != Some(&args.len()) {
            return None;
        }
        self.fluent_value(state, &key)
    }

    /// A fact as a PDDL atom with the declared spellings.
    pub fn to_atom(&self, fact: &Fact) -> Atom {
        Atom {
            predicate: self.syms.predicates[fact.predicate().index()].clone(),
            args: fact
                .args()
                .map(|o| Term::Const(self.syms.objects[o.index()].clone()))
                .collect(),
            span: Span::default(),
        }
    }

    /// A fact as PDDL text, such as `(on a b)`.
    pub fn fact_text(&self, fact: &Fact) -> String {
        let mut s = format!("({}", self.syms.predicates[fact.predicate().index()]);
        for o in fact.args() {
            s.push(' ');
            s.push_str(self.syms.objects[o.index()].original());
        }
        s.push(')');
        s
    }

    /// The state as a problem's `:init`: its basic atoms (sorted) and the values of all
    /// fluents, static ones included, so a new problem can start from it.
    pub fn to_init(&self, state: &State) -> Vec<InitElement> {
        let mut facts: Vec<&Fact> = state.basic.iter().collect();
        facts.sort();
        let mut init: Vec<InitElement> = facts
            .into_iter()
            .map(|f| InitElement::Atom(self.to_atom(f)))
            .collect();
        let mut fluents: Vec<(&Fact, f64)> = self
            .static_fluents
            .iter()
            .chain(state.fluents.iter())
            .map(|(k, v)| (k, *v))
            .collect();
        fluents.sort_by(|a, b| a.0.cmp(b.0));
        for (key, value) in fluents {
            let term = FunctionTerm {
                function: self.syms.functions[key.key()[0] as usize].clone(),
                args: key
                    .args()
                    .map(|o| Term::Const(self.syms.objects[o.index()].clone()))
                    .collect(),
                span: Span::default(),
            };
            init.push(InitElement::FunctionValue(term, value));
        }
        init
    }

    /// The text of a step for messages: `(action arg ...)` with declared spellings.
    pub fn action_text(&self, action: &GroundAction) -> String {
        let schema = &self.actions[action.action];
        let mut s = format!("({}", schema.name);
        for &o in &action.args {
            s.push(' ');
            s.push_str(self.syms.objects[o as usize].original());
        }
        s.push(')');
        s
    }
}
