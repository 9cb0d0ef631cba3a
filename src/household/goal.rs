//! Household requests as goals of the [goal language](crate::goal), and the vocabulary of
//! household goals in a scene.
//!
//! | request | goal |
//! |---|---|
//! | put an O in an R | `inReceptacle(o,r) !opened(*receptacle)` |
//! | ... a clean / hot / cool / sliced O | and `isClean(o)` / `isHot(o)` / `isCool(o)` / `isSliced(o)` |
//! | put two O in an R | `inReceptacle(o,r) inReceptacle(o#2,r)`, the states for each |
//! | put an O in an M (a movable receptacle) and the M in an R | `inReceptacleObject(o,m) inReceptacle(m,r)` |
//! | hold an O under a switched-on L | `holds(agent,o) isToggled(l) objectAtLocation(l,location) atLocation(agent,location)` |
//! | hold an O | `holds(agent,o)` |
//!
//! Every request that puts something somewhere also wants every receptacle closed
//! again, as ALFRED's tasks do. An R that is itself a movable receptacle (a plate) takes the object through
//! `inReceptacleObject`.
//!
//! ```
//! use roblm::household::{HouseholdGoal, ObjectState};
//! let g = HouseholdGoal::place("apple", "diningtable").with_state(ObjectState::Clean);
//! assert_eq!(
//!     g.to_goal().to_string(),
//!     "inReceptacle(apple,diningtable) isClean(apple) !opened(*receptacle)"
//! );
//! ```

use std::collections::BTreeSet;

use crate::goal::{Goal, GoalVocabulary, Literal, Term};
use crate::scene::knowledge::{Knowledge, Property};

/// A state an object is to be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ObjectState {
    /// Washed in a sink (`isClean`).
    Clean,
    /// Heated (`isHot`).
    Hot,
    /// Cooled (`isCool`).
    Cool,
    /// Sliced (`isSliced`).
    Sliced,
}

impl ObjectState {
    /// The household predicate.
    pub fn predicate(self) -> &'static str {
        match self {
            ObjectState::Clean => "isClean",
            ObjectState::Hot => "isHot",
            ObjectState::Cool => "isCool",
            ObjectState::Sliced => "isSliced",
        }
    }
}

/// A household request. See the [module docs](self).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HouseholdGoal {
    /// The object's type (lower-case).
    pub object: String,
    /// How many distinct objects (1 or 2).
    pub count: u32,
    /// The states each object must be in.
    pub states: Vec<ObjectState>,
    /// Where it goes (lower-case receptacle type); `None` for [`HouseholdGoal::look`].
    pub receptacle: Option<String>,
    /// The movable receptacle the object goes in first.
    pub via: Option<String>,
    /// The lamp to hold the object under (switched on).
    pub lamp: Option<String>,
}

impl HouseholdGoal {
    /// An `object` put in or on a `receptacle`.
    pub fn place(object: &str, receptacle: &str) -> Self {
        HouseholdGoal {
            object: object.to_ascii_lowercase(),
            count: 1,
            states: Vec::new(),
            receptacle: Some(receptacle.to_ascii_lowercase()),
            via: None,
            lamp: None,
        }
    }

    /// An `object` held by the agent.
    pub fn hold(object: &str) -> Self {
        HouseholdGoal {
            object: object.to_ascii_lowercase(),
            count: 1,
            states: Vec::new(),
            receptacle: None,
            via: None,
            lamp: None,
        }
    }

    /// An `object` held where a `lamp` is, the lamp switched on.
    pub fn look(object: &str, lamp: &str) -> Self {
        HouseholdGoal {
            object: object.to_ascii_lowercase(),
            count: 1,
            states: Vec::new(),
            receptacle: None,
            via: None,
            lamp: Some(lamp.to_ascii_lowercase()),
        }
    }

    /// With the object in this state too.
    pub fn with_state(mut self, state: ObjectState) -> Self {
        if !self.states.contains(&state) {
            self.states.push(state);
        }
        self
    }

    /// With `count` distinct objects (at least 1).
    pub fn with_count(mut self, count: u32) -> Self {
        self.count = count.max(1);
        self
    }

    /// Through a movable receptacle: the object in `via`, `via` in the receptacle.
    pub fn via(mut self, via: &str) -> Self {
        self.via = Some(via.to_ascii_lowercase());
        self
    }

    /// The goal, deciding with the built-in object knowledge whether a receptacle is a
    /// movable one (reached through `inReceptacleObject`).
    pub fn to_goal(&self) -> Goal {
        self.to_goal_with(Knowledge::builtin())
    }

    /// The goal, with `knowledge` deciding which receptacles are movable.
    pub fn to_goal_with(&self, knowledge: &Knowledge) -> Goal {
        let movable = |t: &str| knowledge.has(t, Property::Pickupable) == Some(true);
        let into = |inner: Term, outer: &str| {
            let p = if movable(outer) {
                "inReceptacleObject"
            } else {
                "inReceptacle"
            };
            Literal::atom(p, vec![inner, Term::some(outer)])
        };
        let objects: Vec<Term> = (1..=self.count.max(1))
            .map(|k| Term::nth(&self.object, k))
            .collect();
        let mut literals = Vec::new();
        if let Some(lamp) = &self.lamp {
            literals.push(Literal::atom(
                "holds",
                vec![Term::some("agent"), objects[0].clone()],
            ));
            literals.push(Literal::atom("isToggled", vec![Term::some(lamp)]));
            literals.push(Literal::atom(
                "objectAtLocation",
                vec![Term::some(lamp), Term::some("location")],
            ));
            literals.push(Literal::atom(
                "atLocation",
                vec![Term::some("agent"), Term::some("location")],
            ));
            for s in &self.states {
                literals.push(Literal::atom(s.predicate(), vec![objects[0].clone()]));
            }
            return Goal::new(literals);
        }
        if self.receptacle.is_none() {
            literals.push(Literal::atom(
                "holds",
                vec![Term::some("agent"), objects[0].clone()],
            ));
            for s in &self.states {
                literals.push(Literal::atom(s.predicate(), vec![objects[0].clone()]));
            }
            return Goal::new(literals);
        }
        for o in &objects {
            match (&self.via, &self.receptacle) {
                (Some(via), Some(r)) => {
                    literals.push(Literal::atom(
                        "inReceptacleObject",
                        vec![o.clone(), Term::some(via)],
                    ));
                    literals.push(into(Term::some(via), r));
                }
                (None, Some(r)) => literals.push(into(o.clone(), r)),
                _ => {}
            }
        }
        for o in &objects {
            for s in &self.states {
                literals.push(Literal::atom(s.predicate(), vec![o.clone()]));
            }
        }
        literals.push(Literal::not("opened", vec![Term::every("receptacle")]));
        literals.dedup();
        Goal::new(literals)
    }
}

/// What household goals may say in a scene of these (lower-case) types: each
/// predicate's argument kept to the types that afford it by `knowledge` (a type it does
/// not know affords everything), as the typed plan grammar keeps subgoal arguments:
///
/// | literal | arguments |
/// |---|---|
/// | `holds` | `agent`, a pickupable type |
/// | `atLocation` | `agent`, `location` |
/// | `objectAtLocation` | a toggleable type, `location` |
/// | `inReceptacle` | a pickupable type, a receptacle that is not pickupable |
/// | `inReceptacleObject` | a pickupable type, a pickupable receptacle |
/// | `isClean`, `isHot`, `isCool` | a pickupable type |
/// | `isSliced` | a sliceable type |
/// | `isToggled` | a toggleable type |
/// | `!opened` | `*receptacle` |
pub fn goal_vocabulary<S: AsRef<str>>(scene_types: &[S], knowledge: &Knowledge) -> GoalVocabulary {
    let affords = |t: &str, p: Property| {
        knowledge
            .get(t)
            .is_none_or(|e| e.has(p) || e.has_partially(p))
    };
    let lacks = |t: &str, p: Property| knowledge.get(t).is_none_or(|e| !e.has(p));
    let types: Vec<String> = scene_types
        .iter()
        .map(|t| t.as_ref().to_ascii_lowercase())
        .collect();
    let of = |ok: &dyn Fn(&str) -> bool| -> BTreeSet<String> {
        types.iter().filter(|t| ok(t)).cloned().collect()
    };
    let objects = of(&|t| affords(t, Property::Pickupable));
    let fixed = of(&|t| affords(t, Property::Receptacle) && lacks(t, Property::Pickupable));
    let movable = of(&|t| affords(t, Property::Receptacle) && affords(t, Property::Pickupable));
    let sliceable = of(&|t| affords(t, Property::Sliceable));
    let toggleable = of(&|t| affords(t, Property::Toggleable));
    let one = |t: &str| -> BTreeSet<String> { [t.to_string()].into() };
    let none = BTreeSet::new;
    let mut v = GoalVocabulary::default();
    v.add(
        "holds",
        false,
        vec![(one("agent"), none()), (objects.clone(), none())],
    );
    v.add(
        "atLocation",
        false,
        vec![(one("agent"), none()), (one("location"), none())],
    );
    v.add(
        "objectAtLocation",
        false,
        vec![(toggleable.clone(), none()), (one("location"), none())],
    );
    v.add(
        "inReceptacle",
        false,
        vec![(objects.clone(), none()), (fixed, none())],
    );
    v.add(
        "inReceptacleObject",
        false,
        vec![(objects.clone(), none()), (movable, none())],
    );
    for p in ["isClean", "isHot", "isCool"] {
        v.add(p, false, vec![(objects.clone(), none())]);
    }
    v.add("isSliced", false, vec![(sliceable, none())]);
    v.add("isToggled", false, vec![(toggleable, none())]);
    v.add("opened", true, vec![(none(), one("receptacle"))]);
    v
}

/// The pieces of household goal text a language model writes as whole tokens: each
/// predicate of [`goal_vocabulary`] with its `(` (`inReceptacle(`, `!opened(`), the
/// universal `*receptacle`, and the domain types goals name (`agent`, `location`).
pub fn goal_tokens() -> Vec<String> {
    let v = goal_vocabulary::<&str>(&[], Knowledge::builtin());
    let mut out = Vec::new();
    for f in v.forms.values() {
        if f.positive {
            out.push(format!("{}(", f.predicate));
        }
        if f.negated {
            out.push(format!("!{}(", f.predicate));
        }
        for a in &f.args {
            out.extend(a.every.iter().map(|t| format!("*{t}")));
        }
    }
    for t in ["agent", "location"] {
        out.push(t.to_string());
    }
    out.sort();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::goal::GoalGrammar;
    use crate::subgoal::PrefixState;

    #[test]
    fn every_kind_of_request_as_a_goal() {
        let two = HouseholdGoal::place("pillow", "sofa").with_count(2);
        assert_eq!(
            two.to_goal().to_string(),
            "inReceptacle(pillow,sofa) inReceptacle(pillow#2,sofa) !opened(*receptacle)"
        );
        let stack = HouseholdGoal::place("apple", "countertop")
            .via("plate")
            .with_state(ObjectState::Sliced);
        assert_eq!(
            stack.to_goal().to_string(),
            "inReceptacleObject(apple,plate) inReceptacle(plate,countertop) isSliced(apple) !opened(*receptacle)"
        );
        let look = HouseholdGoal::look("alarmclock", "desklamp");
        assert_eq!(
            look.to_goal().to_string(),
            "holds(agent,alarmclock) isToggled(desklamp) objectAtLocation(desklamp,location) atLocation(agent,location)"
        );
        // A plate as the destination is a movable receptacle.
        assert_eq!(
            HouseholdGoal::place("apple", "plate").to_goal().to_string(),
            "inReceptacleObject(apple,plate) !opened(*receptacle)"
        );
    }

    #[test]
    fn goal_tokens_cover_the_vocabulary() {
        let t = goal_tokens();
        for piece in [
            "inReceptacle(",
            "inReceptacleObject(",
            "!opened(",
            "*receptacle",
            "agent",
            "isSliced(",
        ] {
            assert!(t.iter().any(|x| x == piece), "{piece}: {t:?}");
        }
        assert!(!t.iter().any(|x| x == "opened("));
    }

    #[test]
    fn the_vocabulary_states_the_scene_s_goals_only() {
        let v = goal_vocabulary(
            &[
                "apple",
                "plate",
                "countertop",
                "desklamp",
                "alarmclock",
                "fridge",
            ],
            Knowledge::builtin(),
        );
        let g = GoalGrammar::new(v);
        for goal in [
            HouseholdGoal::place("apple", "fridge").with_state(ObjectState::Cool),
            HouseholdGoal::place("apple", "countertop")
                .via("plate")
                .with_state(ObjectState::Sliced),
            HouseholdGoal::look("alarmclock", "desklamp"),
            HouseholdGoal::place("apple", "countertop").with_count(2),
        ] {
            let text = goal.to_goal().to_string();
            assert_eq!(g.check(&text), PrefixState::Complete, "{text}");
        }
        for bad in [
            "inReceptacle(countertop,",
            "inReceptacle(apple,plate",
            "isSliced(alarmclock",
            "isToggled(apple",
            "holds(apple",
            "inReceptacle(apple,sofa",
        ] {
            assert_eq!(g.check(bad), PrefixState::Invalid, "{bad}");
        }
    }
}
