//! ALFRED's eight high-level actions: the household subgoal vocabulary.
//!
//! [`HouseholdAction`] names them for the code that compiles them (the household
//! worlds, the rule proposer, the evaluation's per-action tables);
//! [`vocabulary`] is the same eight as a [`SubgoalVocabulary`], with the argument roles
//! the typed plan grammar keeps to (only pickupable things are picked up, heated,
//! cooled, cleaned or put; only receptacles take them, never the held object itself;
//! only sliceable things are sliced and toggleable ones toggled).

use std::fmt;
use std::sync::{Arc, OnceLock};

use crate::scene::knowledge::Property;
use crate::subgoal::{Accepts, Role, Subgoal, SubgoalVocabulary, Verb};

/// The eight ALFRED high-level actions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum HouseholdAction {
    /// Go to where an instance of a type is.
    GotoLocation,
    /// Pick up an object.
    PickupObject,
    /// Put the held object into or onto a receptacle.
    PutObject,
    /// Cool an object (in a fridge).
    CoolObject,
    /// Heat an object (in a microwave).
    HeatObject,
    /// Clean an object (in a sink).
    CleanObject,
    /// Slice an object (holding a knife).
    SliceObject,
    /// Toggle an object (e.g. turn on a lamp).
    ToggleObject,
}

impl HouseholdAction {
    /// All eight actions, in a fixed order (the vocabulary's).
    pub const ALL: [HouseholdAction; 8] = [
        HouseholdAction::GotoLocation,
        HouseholdAction::PickupObject,
        HouseholdAction::PutObject,
        HouseholdAction::CoolObject,
        HouseholdAction::HeatObject,
        HouseholdAction::CleanObject,
        HouseholdAction::SliceObject,
        HouseholdAction::ToggleObject,
    ];

    /// The action's name as ALFRED writes it (`GotoLocation`).
    pub fn as_str(&self) -> &'static str {
        match self {
            HouseholdAction::GotoLocation => "GotoLocation",
            HouseholdAction::PickupObject => "PickupObject",
            HouseholdAction::PutObject => "PutObject",
            HouseholdAction::CoolObject => "CoolObject",
            HouseholdAction::HeatObject => "HeatObject",
            HouseholdAction::CleanObject => "CleanObject",
            HouseholdAction::SliceObject => "SliceObject",
            HouseholdAction::ToggleObject => "ToggleObject",
        }
    }

    /// Parses an action name, case-insensitively.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL
            .iter()
            .copied()
            .find(|a| a.as_str().eq_ignore_ascii_case(name))
    }

    /// The household action of `subgoal`, when its verb is one.
    pub fn of(subgoal: &Subgoal) -> Option<Self> {
        Self::from_name(&subgoal.action)
    }

    /// How many arguments the action takes (`PutObject` two, the others one).
    pub fn arity(&self) -> usize {
        match self {
            HouseholdAction::PutObject => 2,
            _ => 1,
        }
    }
}

impl fmt::Display for HouseholdAction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl AsRef<str> for HouseholdAction {
    fn as_ref(&self) -> &str {
        self.as_str()
    }
}

/// The household vocabulary: the eight actions with their argument roles (built once).
pub fn vocabulary() -> Arc<SubgoalVocabulary> {
    static VOCABULARY: OnceLock<Arc<SubgoalVocabulary>> = OnceLock::new();
    VOCABULARY
        .get_or_init(|| {
            let object = || Role::new("object", Accepts::Affording(Property::Pickupable));
            let verbs = HouseholdAction::ALL.map(|a| {
                let roles = match a {
                    HouseholdAction::GotoLocation => vec![Role::new("place", Accepts::Any)],
                    HouseholdAction::PutObject => vec![
                        object(),
                        Role::new("receptacle", Accepts::Affording(Property::Receptacle))
                            .distinct(),
                    ],
                    HouseholdAction::SliceObject => {
                        vec![Role::new("object", Accepts::Affording(Property::Sliceable))]
                    }
                    HouseholdAction::ToggleObject => {
                        vec![Role::new(
                            "object",
                            Accepts::Affording(Property::Toggleable),
                        )]
                    }
                    _ => vec![object()],
                };
                Verb::new(a.as_str(), roles)
            });
            // Eight distinct letter-only names with one or two roles: always valid.
            Arc::new(
                SubgoalVocabulary::new(verbs.to_vec())
                    .unwrap_or_else(|e| unreachable!("the household vocabulary: {e}")),
            )
        })
        .clone()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vocabulary_lists_the_eight_actions_with_their_arities() {
        let v = vocabulary();
        assert_eq!(
            v.names().collect::<Vec<_>>(),
            HouseholdAction::ALL.map(|a| a.as_str())
        );
        for a in HouseholdAction::ALL {
            assert_eq!(v.verb(a.as_str()).map(|v| v.arity()), Some(a.arity()));
        }
        assert_eq!(
            HouseholdAction::of(&Subgoal::new("putobject", &["a", "b"])),
            Some(HouseholdAction::PutObject)
        );
    }
}
