//! Plan-prefix checking: does a piece of text start a valid plan?
//!
//! Constrained decoding asks, after each candidate token, whether the text generated so
//! far can still be completed into plan text that [`parse_plan`](super::parse_plan)
//! accepts, using only the eight actions (with their arities) and, when given, only the
//! types present in the scene; [`PlanGrammar::typed`] further keeps each argument to the
//! scene types that afford it (AI2-THOR's object knowledge: only pickupable things are
//! picked up, heated, cooled, cleaned or put; only receptacles take them, never the held
//! object itself; only sliceable things are sliced and toggleable ones toggled).
//! [`PlanGrammar::check`] answers [`PrefixState::Invalid`],
//! [`PrefixState::Partial`] (can go on, not a plan yet) or [`PrefixState::Complete`] (a
//! full plan that may also go on with another step).

use std::collections::BTreeSet;

use super::SubgoalAction;
use crate::scene::knowledge::{Knowledge, Property};

/// How far a text is from a valid plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PrefixState {
    /// No completion of the text is a valid plan.
    Invalid,
    /// The text starts a valid plan but is not one yet.
    Partial,
    /// The text is a valid plan (another step may still follow).
    Complete,
}

/// The plan language over the eight actions and a set of types.
///
/// ```
/// use roblm::subgoal::{PlanGrammar, PrefixState};
/// let g = PlanGrammar::new(["apple", "fridge", "countertop"]);
/// assert_eq!(g.check("0.GotoLocation(count"), PrefixState::Partial);
/// assert_eq!(g.check("0.GotoLocation(sink"), PrefixState::Invalid);
/// assert_eq!(g.check("0.PickupObject(apple)"), PrefixState::Complete);
/// ```
#[derive(Debug, Clone, Default)]
pub struct PlanGrammar {
    /// Allowed argument types; `None` allows any lower-case word.
    types: Option<BTreeSet<String>>,
    /// The types each kind of argument slot allows ([`PlanGrammar::typed`]).
    slots: Option<Slots>,
    /// Actions no step of which can be completed over these types (decided once, when
    /// the grammar is built, so decoding never enters a dead end).
    dead: Vec<SubgoalAction>,
}

/// Scene types by what they afford; a type the knowledge does not know is in every set.
#[derive(Debug, Clone, Default)]
struct Slots {
    /// Pickupable: picked up, heated, cooled, cleaned, put.
    objects: BTreeSet<String>,
    /// Receptacles: what things are put into or onto.
    receptacles: BTreeSet<String>,
    /// Sliceable.
    sliceable: BTreeSet<String>,
    /// Toggleable.
    toggleable: BTreeSet<String>,
}

/// Where a [`PrefixCursor`] stands in the plan language.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum At {
    /// Inside a step's index, `digits` of it matched.
    Index { digits: usize },
    /// Inside an action name (the cursor's buffer holds it so far).
    Action,
    /// Inside argument `done` of `action` (the buffer holds it so far).
    Args { action: SubgoalAction, done: usize },
    /// Right after a step's `)`.
    AfterStep,
    /// After the space that separates two steps.
    Between,
}

/// A position in the plan language after some text, to be fed more text: constrained
/// decoding keeps one per hypothesis and checks each candidate token from it, instead of
/// re-reading the whole text for every token.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PrefixCursor {
    step: usize,
    index: String,
    at: At,
    buffer: String,
    /// The step's first argument, once complete.
    first: String,
}

impl PlanGrammar {
    /// The grammar with arguments restricted to `types` (lower-cased).
    pub fn new<I, S>(types: I) -> Self
    where
        I: IntoIterator<Item = S>,
        S: AsRef<str>,
    {
        PlanGrammar {
            types: Some(
                types
                    .into_iter()
                    .map(|t| t.as_ref().to_lowercase())
                    .collect(),
            ),
            slots: None,
            dead: Vec::new(),
        }
        .with_dead_actions()
    }

    /// The grammar that allows any lower-case word as an argument.
    pub fn any_types() -> Self {
        PlanGrammar::default()
    }

    /// The grammar over `types` (lower-cased) with each argument slot kept to the types
    /// that afford it according to `knowledge`:
    ///
    /// ```
    /// use roblm::scene::knowledge::Knowledge;
    /// use roblm::subgoal::{PlanGrammar, PrefixState};
    /// let g = PlanGrammar::typed(["apple", "fridge", "knife"], Knowledge::builtin());
    /// assert_eq!(g.check("0.PickupObject(apple)"), PrefixState::Complete);
    /// assert_eq!(g.check("0.PickupObject(fridge)"), PrefixState::Invalid);
    /// assert_eq!(g.check("0.PutObject(apple,fridge)"), PrefixState::Complete);
    /// assert_eq!(g.check("0.PutObject(apple,knife)"), PrefixState::Invalid);
    /// assert_eq!(g.check("0.SliceObject(knife)"), PrefixState::Invalid);
    /// assert_eq!(g.check("0.GotoLocation(knife)"), PrefixState::Complete);
    /// ```
    pub fn typed<I, S>(types: I, knowledge: &Knowledge) -> Self
    where
        I: IntoIterator<Item = S>,
        S: AsRef<str>,
    {
        let mut grammar = PlanGrammar::new(types);
        let mut slots = Slots::default();
        for t in grammar.types.iter().flatten() {
            let entry = knowledge.get(t);
            let affords = |p: Property| entry.is_none_or(|e| e.has(p) || e.has_partially(p));
            for (set, p) in [
                (&mut slots.objects, Property::Pickupable),
                (&mut slots.receptacles, Property::Receptacle),
                (&mut slots.sliceable, Property::Sliceable),
                (&mut slots.toggleable, Property::Toggleable),
            ] {
                if affords(p) {
                    set.insert(t.clone());
                }
            }
        }
        grammar.slots = Some(slots);
        grammar.with_dead_actions()
    }

    /// With [`dead`](Self::dead) filled in for the grammar's types and slots.
    fn with_dead_actions(mut self) -> Self {
        self.dead = SubgoalAction::ALL
            .into_iter()
            .filter(|&a| !self.completable(a))
            .collect();
        self
    }

    /// Whether a step of `action` can be decoded: it is not dead.
    fn viable(&self, action: SubgoalAction) -> bool {
        !self.dead.contains(&action)
    }

    /// The types argument `slot` of `action` may take (`None`: any word).
    fn slot_types(&self, action: SubgoalAction, slot: usize) -> Option<&BTreeSet<String>> {
        let Some(slots) = &self.slots else {
            return self.types.as_ref();
        };
        Some(match (action, slot) {
            (SubgoalAction::GotoLocation, _) => return self.types.as_ref(),
            (SubgoalAction::PutObject, 1) => &slots.receptacles,
            (SubgoalAction::SliceObject, _) => &slots.sliceable,
            (SubgoalAction::ToggleObject, _) => &slots.toggleable,
            _ => &slots.objects,
        })
    }

    /// Whether some step of `action` can be completed (every slot has a type, the second
    /// one a type other than the first's).
    fn completable(&self, action: SubgoalAction) -> bool {
        let slot = |i| self.slot_types(action, i);
        if (0..action.arity()).any(|i| slot(i).is_some_and(BTreeSet::is_empty)) {
            return false;
        }
        match (action.arity(), slot(0)) {
            (2, Some(first)) => first.iter().any(|f| self.second_possible(action, f)),
            _ => true,
        }
    }

    /// Whether slot 1 of `action` has a type other than `first`.
    fn second_possible(&self, action: SubgoalAction, first: &str) -> bool {
        self.slots.is_none()
            || self
                .slot_types(action, 1)
                .is_none_or(|t| t.iter().any(|x| x != first))
    }

    /// Whether `arg` starts a type of the slot (in slot 1 of a typed grammar, one other
    /// than the step's `first` argument).
    fn arg_prefix_ok(&self, action: SubgoalAction, slot: usize, arg: &str, first: &str) -> bool {
        match self.slot_types(action, slot) {
            None => true,
            Some(types) => {
                let exclude = (self.slots.is_some() && slot == 1).then_some(first);
                types
                    .range::<str, _>((std::ops::Bound::Included(arg), std::ops::Bound::Unbounded))
                    .take_while(|t| t.starts_with(arg))
                    .any(|t| Some(t.as_str()) != exclude)
            }
        }
    }

    fn arg_complete(&self, action: SubgoalAction, slot: usize, arg: &str, first: &str) -> bool {
        !arg.is_empty()
            && self.slot_types(action, slot).is_none_or(|t| t.contains(arg))
            // Nothing is put into itself.
            && (self.slots.is_none() || slot == 0 || arg != first)
    }

    /// Checks `text` (see [`PrefixState`]). Steps are separated by exactly one space, as
    /// the models are trained to write them.
    pub fn check(&self, text: &str) -> PrefixState {
        let mut cursor = self.start();
        if self.feed(&mut cursor, text) {
            self.state(&cursor)
        } else {
            PrefixState::Invalid
        }
    }

    /// The cursor before any text.
    pub fn start(&self) -> PrefixCursor {
        PrefixCursor {
            step: 0,
            index: "0".to_string(),
            at: At::Index { digits: 0 },
            buffer: String::new(),
            first: String::new(),
        }
    }

    /// Where `cursor` stands: [`PrefixState::Complete`] right after a step, else
    /// [`PrefixState::Partial`] (a cursor only ever holds valid prefixes).
    pub fn state(&self, cursor: &PrefixCursor) -> PrefixState {
        match cursor.at {
            At::AfterStep => PrefixState::Complete,
            _ => PrefixState::Partial,
        }
    }

    /// Moves `cursor` over `text`; `false` (the cursor then undefined) when the text
    /// so far can no longer become a plan.
    pub fn feed(&self, cursor: &mut PrefixCursor, text: &str) -> bool {
        text.bytes().all(|b| self.feed_byte(cursor, b))
    }

    pub(crate) fn feed_byte(&self, cursor: &mut PrefixCursor, b: u8) -> bool {
        // Plans are ASCII.
        if !b.is_ascii() {
            return false;
        }
        let c = b as char;
        cursor.at = match cursor.at {
            At::Index { digits } => {
                if c == '.' && digits == cursor.index.len() {
                    cursor.buffer.clear();
                    At::Action
                } else if digits < cursor.index.len() && cursor.index.as_bytes()[digits] == b {
                    At::Index { digits: digits + 1 }
                } else {
                    return false;
                }
            }
            At::Action => {
                if c == '(' {
                    match SubgoalAction::ALL
                        .iter()
                        .find(|a| a.as_str() == cursor.buffer && self.viable(**a))
                    {
                        Some(&action) => {
                            cursor.buffer.clear();
                            At::Args { action, done: 0 }
                        }
                        None => return false,
                    }
                } else {
                    cursor.buffer.push(c);
                    let name = cursor.buffer.as_str();
                    if !SubgoalAction::ALL
                        .iter()
                        .any(|a| a.as_str().starts_with(name) && self.viable(*a))
                    {
                        return false;
                    }
                    At::Action
                }
            }
            At::Args { action, done } => match c {
                ',' | ')' => {
                    let last = done + 1 == action.arity();
                    if (c == ')') != last
                        || !self.arg_complete(action, done, &cursor.buffer, &cursor.first)
                        || (done == 0 && !last && !self.second_possible(action, &cursor.buffer))
                    {
                        return false;
                    }
                    if done == 0 {
                        std::mem::swap(&mut cursor.first, &mut cursor.buffer);
                    }
                    cursor.buffer.clear();
                    if last {
                        At::AfterStep
                    } else {
                        At::Args {
                            action,
                            done: done + 1,
                        }
                    }
                }
                c if c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' => {
                    cursor.buffer.push(c);
                    if !self.arg_prefix_ok(action, done, &cursor.buffer, &cursor.first) {
                        return false;
                    }
                    At::Args { action, done }
                }
                _ => return false,
            },
            At::AfterStep => {
                if c != ' ' {
                    return false;
                }
                cursor.step += 1;
                cursor.index = cursor.step.to_string();
                At::Between
            }
            At::Between => {
                if cursor.index.as_bytes()[0] == b {
                    At::Index { digits: 1 }
                } else {
                    return false;
                }
            }
        };
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subgoal::parse_plan;

    #[test]
    fn prefixes_of_a_valid_plan_are_partial_or_complete() {
        let text = "0.GotoLocation(countertop) 1.PickupObject(apple) 2.GotoLocation(fridge) \
                    3.CoolObject(apple) 4.GotoLocation(diningtable) 5.PutObject(apple,diningtable) \
                    6.GotoLocation(x) 7.GotoLocation(x) 8.GotoLocation(x) 9.GotoLocation(x) \
                    10.GotoLocation(x)";
        let g = PlanGrammar::new(["countertop", "apple", "fridge", "diningtable", "x"]);
        for end in 0..=text.len() {
            let state = g.check(&text[..end]);
            assert_ne!(state, PrefixState::Invalid, "{}", &text[..end]);
            assert_eq!(
                state == PrefixState::Complete,
                parse_plan(&text[..end]).is_ok() && text[..end].ends_with(')'),
                "{}",
                &text[..end]
            );
        }
    }

    #[test]
    fn feeding_pieces_agrees_with_checking_the_whole_text() {
        let g = PlanGrammar::new(["countertop", "apple", "fridge"]);
        let text = "0.GotoLocation(countertop) 1.PickupObject(apple) 2.PutObject(apple,fridge)";
        for split in 0..=text.len() {
            let mut cursor = g.start();
            assert!(g.feed(&mut cursor, &text[..split]));
            for piece in ["", "x", "(", ")", " ", "3.", "apple", ",", "fridge)"] {
                let mut c = cursor.clone();
                let fed = g.feed(&mut c, piece);
                let whole = g.check(&format!("{}{piece}", &text[..split]));
                assert_eq!(
                    fed,
                    whole != PrefixState::Invalid,
                    "{}|{piece}",
                    &text[..split]
                );
                if fed {
                    assert_eq!(g.state(&c), whole);
                }
            }
        }
    }

    #[test]
    fn typed_slots_leave_no_dead_ends() {
        let knowledge = Knowledge::builtin();
        // Nothing sliceable or toggleable; the mug is the only receptacle and the only
        // pickupable type, so nothing can be put anywhere.
        let g = PlanGrammar::typed(["mug", "countertop"], knowledge);
        assert_eq!(g.check("0.SliceObject"), PrefixState::Invalid);
        assert_eq!(g.check("0.Toggle"), PrefixState::Invalid);
        assert_eq!(
            g.check("0.PutObject(mug,countertop)"),
            PrefixState::Complete
        );
        assert_eq!(g.check("0.PutObject(mug,mug"), PrefixState::Invalid);
        let lone = PlanGrammar::typed(["mug"], knowledge);
        assert_eq!(lone.check("0.PutObject"), PrefixState::Invalid);
        assert_eq!(lone.check("0.PickupObject(mug)"), PrefixState::Complete);
        // Every valid prefix of every generated text has a continuation: checked over
        // all texts of a small alphabet up to a length.
        let pieces = [
            "0.",
            "1.",
            " ",
            "PutObject(",
            "PickupObject(",
            "SliceObject(",
            "mug",
            ",",
            ")",
            "countertop",
        ];
        let mut frontier = vec![String::new()];
        for _ in 0..5 {
            let mut next = Vec::new();
            for text in &frontier {
                let mut live = false;
                for p in pieces {
                    let t = format!("{text}{p}");
                    if g.check(&t) != PrefixState::Invalid {
                        live = true;
                        next.push(t);
                    }
                }
                assert!(
                    live || g.check(text) == PrefixState::Complete,
                    "dead end: {text}"
                );
            }
            frontier = next;
        }
    }

    #[test]
    fn rejects_what_the_parser_rejects() {
        let g = PlanGrammar::new(["apple", "fridge", "sink"]);
        for bad in [
            "1.",
            "0,",
            "0.Goto(",
            "0.GotoLocation(tv",
            "0.PutObject(apple)",
            "0.PickupObject(apple,",
            "0.PickupObject(apple)  ",
            "0.PickupObject(apple) 2",
            "0.PickupObject(apple)1",
            "0.PickupObject()",
            "0.\u{e9}",
            "0.GotoLocation(\u{e9}",
        ] {
            assert_eq!(g.check(bad), PrefixState::Invalid, "{bad}");
        }
        assert_eq!(
            PlanGrammar::any_types().check("0.GotoLocation(tv)"),
            PrefixState::Complete
        );
        assert_eq!(g.check(""), PrefixState::Partial);
    }
}
