//! The goal-text prefix grammar: does a piece of text start a goal a world can state?
//!
//! A [`GoalVocabulary`] lists the literal forms a world's goals may take: each
//! predicate, whether it may be negated, and for each argument the types an existential
//! term (`apple`, `apple#2`) or a universal one (`*receptacle`) may have there.
//! [`GoalGrammar`] checks text against it byte by byte, as constrained decoding needs:
//! predicates and types of the vocabulary only, `type#k` only after `type#(k-1)` (so
//! instances are numbered in order of appearance, and never past the instances the
//! world has: [`GoalVocabulary::limit_instances`]), no term twice in one literal, no
//! literal twice. A [`GoalCursor`] holds the position after some text and is fed the
//! next piece, as [`PrefixCursor`](crate::subgoal::PrefixCursor) is for plans.
//!
//! ```
//! use std::collections::BTreeSet;
//! use roblm::goal::{GoalGrammar, GoalVocabulary};
//! use roblm::subgoal::PrefixState;
//! let mut v = GoalVocabulary::default();
//! let objects: BTreeSet<String> = ["apple", "mug"].map(String::from).into();
//! let places: BTreeSet<String> = ["fridge", "countertop"].map(String::from).into();
//! v.add("isCool", false, vec![(objects.clone(), BTreeSet::new())]);
//! v.add("inReceptacle", false, vec![(objects, BTreeSet::new()), (places, BTreeSet::new())]);
//! let g = GoalGrammar::new(v);
//! assert_eq!(g.check("isCool(apple) inReceptacle(apple,fri"), PrefixState::Partial);
//! assert_eq!(g.check("isCool(apple) inReceptacle(apple,fridge)"), PrefixState::Complete);
//! assert_eq!(g.check("isCool(apple#2"), PrefixState::Invalid); // no `apple` before it
//! assert_eq!(g.check("isHot("), PrefixState::Invalid);
//! ```

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use super::parse::{is_predicate_char, is_type_char};

/// How far a text is from a valid sentence of a grammar (a goal here, a plan in
/// the subgoal module's `PlanGrammar`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PrefixState {
    /// No completion of the text is valid.
    Invalid,
    /// The text starts a valid sentence but is not one yet.
    Partial,
    /// The text is valid (more may still follow).
    Complete,
}

/// The most instances of one type a goal may name (`type#9`).
pub const MAX_INSTANCES: u32 = 9;

/// The types one argument of a literal form may take.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ArgForm {
    /// Types of existential terms (`apple`, `apple#2`).
    pub some: BTreeSet<String>,
    /// Types of universal terms (`*receptacle`).
    pub every: BTreeSet<String>,
}

/// One predicate a goal may state, and how.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LiteralForm {
    /// The predicate as the domain spells it.
    pub predicate: String,
    /// Whether it may be stated positively.
    pub positive: bool,
    /// Whether it may be stated negated (`!opened(...)`).
    pub negated: bool,
    /// Its arguments.
    pub args: Vec<ArgForm>,
}

/// The literal forms a world's goals may take, by predicate. See the [module docs](self).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct GoalVocabulary {
    /// Predicate spelling -> its form.
    pub forms: BTreeMap<String, LiteralForm>,
    /// Type -> the most distinct instances of it a goal may name (`apple#2` needs two
    /// apples); a type not listed may take up to [`MAX_INSTANCES`].
    pub most_instances: BTreeMap<String, u32>,
}

impl GoalVocabulary {
    /// Allows `predicate` (negated when `negated`) with these argument types, each as
    /// `(existential types, universal types)`. Adding a predicate twice widens its form.
    pub fn add(
        &mut self,
        predicate: &str,
        negated: bool,
        args: Vec<(BTreeSet<String>, BTreeSet<String>)>,
    ) -> &mut Self {
        let form = self
            .forms
            .entry(predicate.to_string())
            .or_insert_with(|| LiteralForm {
                predicate: predicate.to_string(),
                positive: false,
                negated: false,
                args: vec![ArgForm::default(); args.len()],
            });
        if negated {
            form.negated = true;
        } else {
            form.positive = true;
        }
        for (slot, (some, every)) in form.args.iter_mut().zip(args) {
            slot.some.extend(some);
            slot.every.extend(every);
        }
        self
    }

    /// Lets goals name at most `most` distinct instances of `type_name` (a world with one
    /// apple cannot be asked for two). The first instance is never refused here: which
    /// types a goal may name at all is the forms' business.
    pub fn limit_instances(&mut self, type_name: &str, most: u32) -> &mut Self {
        self.most_instances.insert(type_name.to_string(), most);
        self
    }

    /// The most instances of `type_name` a goal may name.
    fn most_instances(&self, type_name: &str) -> u32 {
        self.most_instances
            .get(type_name)
            .map_or(MAX_INSTANCES, |&m| m.min(MAX_INSTANCES))
    }

    /// Whether some literal of `form` can be completed: every argument has a type.
    fn viable(form: &LiteralForm) -> bool {
        form.args
            .iter()
            .all(|a| !a.some.is_empty() || !a.every.is_empty())
    }
}

/// The goal language over a [`GoalVocabulary`], or over any predicates and types
/// ([`GoalGrammar::any`]). See the [module docs](self).
#[derive(Debug, Clone, Default)]
pub struct GoalGrammar {
    /// `None`: any predicate, any type, any arity.
    vocabulary: Option<GoalVocabulary>,
}

/// Where a [`GoalCursor`] stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum At {
    /// At the start of a literal: `!` or a predicate's first letter.
    Start,
    /// Inside a predicate name (the buffer holds it so far).
    Predicate { negated: bool },
    /// At the start of argument `slot`.
    TermStart { slot: usize },
    /// Inside a type name (existential, or universal after `*`).
    Type { slot: usize, every: bool },
    /// After `#`: the instance number's digit.
    Index { slot: usize },
    /// After a complete term: `,` or `)`.
    AfterTerm { slot: usize },
    /// After a literal's `)`.
    AfterLiteral,
}

/// A position in the goal language after some text. See the [module docs](self).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GoalCursor {
    at: At,
    buffer: String,
    /// The literal being read: its predicate, negation and terms so far.
    predicate: String,
    negated: bool,
    terms: Vec<String>,
    /// The type of the term being read (for `#k`).
    term_type: String,
    /// Completed literals, as text (shared until one is added: decoding clones a cursor
    /// for every token it tries).
    literals: Arc<BTreeSet<String>>,
    /// The highest instance number used of each type (`apple` is 1; shared likewise).
    instances: Arc<BTreeMap<String, u32>>,
}

impl GoalGrammar {
    /// The grammar of a vocabulary.
    pub fn new(vocabulary: GoalVocabulary) -> Self {
        GoalGrammar {
            vocabulary: Some(vocabulary),
        }
    }

    /// The grammar of any goal text: every predicate, type and arity (still no term
    /// twice in a literal, no literal twice, instances numbered in order).
    pub fn any() -> Self {
        GoalGrammar { vocabulary: None }
    }

    /// The most instances of `type_name` a goal may name.
    fn most_instances(&self, type_name: &str) -> u32 {
        self.vocabulary
            .as_ref()
            .map_or(MAX_INSTANCES, |v| v.most_instances(type_name))
    }

    /// The vocabulary (`None` for [`GoalGrammar::any`]).
    pub fn vocabulary(&self) -> Option<&GoalVocabulary> {
        self.vocabulary.as_ref()
    }

    /// Checks a whole text: [`PrefixState::Complete`] after a literal (another may
    /// follow after a space), [`PrefixState::Partial`] inside one.
    pub fn check(&self, text: &str) -> PrefixState {
        let mut c = self.start();
        if self.feed(&mut c, text) {
            self.state(&c)
        } else {
            PrefixState::Invalid
        }
    }

    /// The cursor before any text.
    pub fn start(&self) -> GoalCursor {
        GoalCursor {
            at: At::Start,
            buffer: String::new(),
            predicate: String::new(),
            negated: false,
            terms: Vec::new(),
            term_type: String::new(),
            literals: Arc::default(),
            instances: Arc::default(),
        }
    }

    /// Where `cursor` stands.
    pub fn state(&self, cursor: &GoalCursor) -> PrefixState {
        if cursor.at == At::AfterLiteral {
            PrefixState::Complete
        } else {
            PrefixState::Partial
        }
    }

    /// Moves `cursor` over `text`; `false` (the cursor then undefined) when the text can
    /// no longer become a goal of the vocabulary.
    pub fn feed(&self, cursor: &mut GoalCursor, text: &str) -> bool {
        text.bytes().all(|b| self.feed_byte(cursor, b))
    }

    /// The viable form of `predicate` (every argument has some type).
    fn form(&self, predicate: &str) -> Option<&LiteralForm> {
        self.vocabulary
            .as_ref()?
            .forms
            .get(predicate)
            .filter(|f| GoalVocabulary::viable(f))
    }

    /// Whether some predicate allowed with `negated` starts with `name`.
    fn predicate_prefix(&self, name: &str, negated: bool) -> bool {
        let Some(v) = &self.vocabulary else {
            return true;
        };
        v.forms.values().any(|f| {
            GoalVocabulary::viable(f)
                && f.predicate.starts_with(name)
                && if negated { f.negated } else { f.positive }
        })
    }

    /// Whether `name` is a whole predicate allowed with `negated`.
    fn predicate_ok(&self, name: &str, negated: bool) -> bool {
        if self.vocabulary.is_none() {
            return !name.is_empty();
        }
        self.form(name)
            .is_some_and(|f| if negated { f.negated } else { f.positive })
    }

    /// The literal's arity (`None`: any).
    fn arity(&self, predicate: &str) -> Option<usize> {
        self.vocabulary.as_ref()?;
        Some(self.form(predicate).map_or(0, |f| f.args.len()))
    }

    /// The types of argument `slot` (`None`: any type).
    fn types(
        &self,
        predicate: &str,
        slot: usize,
        every: bool,
    ) -> Option<Option<&BTreeSet<String>>> {
        self.vocabulary.as_ref()?;
        Some(
            self.form(predicate)
                .and_then(|f| f.args.get(slot))
                .map(|a| if every { &a.every } else { &a.some }),
        )
    }

    /// Whether a type of argument `slot` starts with `name` (`whole`: is `name`).
    fn type_ok(&self, c: &GoalCursor, slot: usize, every: bool, name: &str, whole: bool) -> bool {
        match self.types(&c.predicate, slot, every) {
            None => !name.is_empty() || !whole,
            Some(None) => false,
            Some(Some(set)) if whole => set.contains(name),
            Some(Some(set)) => set
                .range::<str, _>((std::ops::Bound::Included(name), std::ops::Bound::Unbounded))
                .next()
                .is_some_and(|t| t.starts_with(name)),
        }
    }

    pub(crate) fn feed_byte(&self, c: &mut GoalCursor, b: u8) -> bool {
        if !b.is_ascii() {
            return false;
        }
        let ch = b as char;
        c.at = match c.at {
            At::Start => {
                c.buffer.clear();
                if ch == '!' {
                    At::Predicate { negated: true }
                } else if ch.is_ascii_alphabetic() {
                    c.buffer.push(ch);
                    if !self.predicate_prefix(&c.buffer, false) {
                        return false;
                    }
                    At::Predicate { negated: false }
                } else {
                    return false;
                }
            }
            At::Predicate { negated } => {
                if ch == '(' {
                    if !self.predicate_ok(&c.buffer, negated) {
                        return false;
                    }
                    c.predicate = std::mem::take(&mut c.buffer);
                    c.negated = negated;
                    c.terms.clear();
                    if self.arity(&c.predicate) == Some(0) {
                        // `p()`: the next byte must close it.
                        At::AfterTerm { slot: usize::MAX }
                    } else {
                        At::TermStart { slot: 0 }
                    }
                } else if is_predicate_char(ch)
                    && (ch.is_ascii_alphabetic() || !c.buffer.is_empty())
                {
                    c.buffer.push(ch);
                    if !self.predicate_prefix(&c.buffer, negated) {
                        return false;
                    }
                    At::Predicate { negated }
                } else {
                    return false;
                }
            }
            At::TermStart { slot } => {
                c.buffer.clear();
                if ch == ')' && slot == 0 && self.vocabulary.is_none() {
                    return close_literal(c);
                }
                if ch == '*' {
                    match self.types(&c.predicate, slot, true) {
                        Some(None) => return false,
                        Some(Some(set)) if set.is_empty() => return false,
                        _ => {}
                    }
                    At::Type { slot, every: true }
                } else if is_type_char(ch) {
                    c.buffer.push(ch);
                    if !self.type_ok(c, slot, false, &c.buffer, false) {
                        return false;
                    }
                    At::Type { slot, every: false }
                } else {
                    return false;
                }
            }
            At::Type { slot, every } => {
                if is_type_char(ch) {
                    c.buffer.push(ch);
                    if !self.type_ok(c, slot, every, &c.buffer, false) {
                        return false;
                    }
                    At::Type { slot, every }
                } else if !self.type_ok(c, slot, every, &c.buffer, true) {
                    return false;
                } else if ch == '#' && !every {
                    // Only a type named before can take another instance: one named
                    // already (`apple#2` again) or the next, where the world has it.
                    let named = named_instances(c, &c.buffer);
                    if named == 0 || (named < 2 && self.most_instances(&c.buffer) < 2) {
                        return false;
                    }
                    c.term_type = c.buffer.clone();
                    At::Index { slot }
                } else {
                    let term = if every {
                        format!("*{}", c.buffer)
                    } else {
                        c.buffer.clone()
                    };
                    if !push_term(c, term) {
                        return false;
                    }
                    return self.after_term(c, slot, ch);
                }
            }
            At::Index { slot } => {
                let Some(k) = ch.to_digit(10).filter(|k| (2..=MAX_INSTANCES).contains(k)) else {
                    return false;
                };
                // `type#k` only once `type#(k-1)` has been named, and a new instance
                // only where the world has that many.
                let named = named_instances(c, &c.term_type);
                if k > named + 1 || (k > named && k > self.most_instances(&c.term_type)) {
                    return false;
                }
                let term = format!("{}#{k}", c.term_type);
                if !push_term(c, term) {
                    return false;
                }
                At::AfterTerm { slot }
            }
            At::AfterTerm { slot } => return self.after_term(c, slot, ch),
            At::AfterLiteral => {
                if ch != ' ' {
                    return false;
                }
                At::Start
            }
        };
        true
    }

    /// After a complete term of `slot` (`usize::MAX`: inside `p(`): `,` to the next
    /// argument or `)` after the last.
    fn after_term(&self, c: &mut GoalCursor, slot: usize, ch: char) -> bool {
        let arity = self.arity(&c.predicate);
        let done = c.terms.len();
        match ch {
            ',' if slot != usize::MAX && arity.is_none_or(|a| done < a) => {
                c.at = At::TermStart { slot: slot + 1 };
                true
            }
            ')' if arity.is_none_or(|a| done == a) => close_literal(c),
            _ => false,
        }
    }
}

/// Adds a complete term to the literal; `false` when the literal has it already.
fn push_term(c: &mut GoalCursor, term: String) -> bool {
    if c.terms.contains(&term) {
        return false;
    }
    c.terms.push(term);
    true
}

/// Ends the literal; `false` when the goal has it already.
fn close_literal(c: &mut GoalCursor) -> bool {
    let text = format!(
        "{}{}({})",
        if c.negated { "!" } else { "" },
        c.predicate,
        c.terms.join(",")
    );
    if c.literals.contains(&text) {
        return false;
    }
    Arc::make_mut(&mut c.literals).insert(text);
    for t in &c.terms {
        if let Some((ty, k)) = split_instance(t) {
            if c.instances.get(ty).is_none_or(|&used| used < k) {
                Arc::make_mut(&mut c.instances).insert(ty.to_string(), k);
            }
        }
    }
    c.at = At::AfterLiteral;
    true
}

/// `apple` -> ("apple", 1), `apple#2` -> ("apple", 2); universals and names -> None.
fn split_instance(term: &str) -> Option<(&str, u32)> {
    if term.starts_with('*') || term.starts_with('@') {
        return None;
    }
    match term.split_once('#') {
        Some((t, k)) => Some((t, k.parse().ok()?)),
        None => Some((term, 1)),
    }
}

/// The highest instance of `ty` named so far: in completed literals or in this one.
fn named_instances(c: &GoalCursor, ty: &str) -> u32 {
    let used = c.instances.get(ty).copied().unwrap_or(0);
    let here = c
        .terms
        .iter()
        .filter_map(|t| instance_of(t, ty))
        .max()
        .unwrap_or(0);
    used.max(here)
}

fn instance_of(term: &str, ty: &str) -> Option<u32> {
    split_instance(term)
        .filter(|(t, _)| *t == ty)
        .map(|(_, k)| k)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::goal::Goal;

    fn set(items: &[&str]) -> BTreeSet<String> {
        items.iter().map(|s| s.to_string()).collect()
    }

    fn grammar() -> GoalGrammar {
        let mut v = GoalVocabulary::default();
        let objects = set(&["apple", "mug"]);
        v.add(
            "holds",
            false,
            vec![(set(&["agent"]), set(&[])), (objects.clone(), set(&[]))],
        );
        v.add(
            "inReceptacle",
            false,
            vec![
                (objects.clone(), set(&[])),
                (set(&["fridge", "mug"]), set(&[])),
            ],
        );
        v.add("opened", true, vec![(set(&[]), set(&["receptacle"]))]);
        v.add("isCool", false, vec![(objects, set(&[]))]);
        v.add("isSliced", false, vec![(set(&[]), set(&[]))]);
        GoalGrammar::new(v)
    }

    #[test]
    fn prefixes_of_goals_are_partial_and_goals_complete() {
        let g = grammar();
        let text = "isCool(apple) inReceptacle(apple,fridge) inReceptacle(apple#2,mug) !opened(*receptacle)";
        for end in 0..=text.len() {
            let state = g.check(&text[..end]);
            assert_ne!(state, PrefixState::Invalid, "{}", &text[..end]);
            let complete = text[..end].ends_with(')');
            assert_eq!(state == PrefixState::Complete, complete, "{}", &text[..end]);
            if complete {
                assert!(text[..end].parse::<Goal>().is_ok());
            }
        }
    }

    #[test]
    fn rejects_what_the_vocabulary_does_not_allow() {
        let g = grammar();
        for bad in [
            "isHot(",
            "!isCool(",
            "opened(",
            "isSliced(",
            "isCool(fridge",
            "isCool(apple#3)",
            "isCool(apple#1",
            "isCool(apple#0",
            "isCool(apple#",
            "inReceptacle(mug#",
            "inReceptacle(mug,mug)",
            "isCool(apple) isCool(apple)",
            "isCool(apple)  ",
            "isCool(apple),",
            "!opened(receptacle",
            "!opened(*fridge",
            "isCool(*apple",
            "holds(agent)",
            "isCool(apple,",
            "isCool(\u{e9}",
        ] {
            assert_eq!(g.check(bad), PrefixState::Invalid, "{bad}");
        }
        assert_eq!(
            g.check("isCool(apple) isCool(apple#2)"),
            PrefixState::Complete
        );
        assert_eq!(
            g.check("inReceptacle(apple,mug) inReceptacle(mug#2,fridge)"),
            PrefixState::Complete
        );
        assert_eq!(g.check(""), PrefixState::Partial);
    }

    #[test]
    fn goals_name_no_more_instances_than_the_world_has() {
        let mut g = grammar();
        let Some(v) = g.vocabulary.as_mut() else {
            panic!("the test grammar has a vocabulary");
        };
        v.limit_instances("apple", 1).limit_instances("mug", 2);
        for bad in [
            "isCool(apple) isCool(apple#",
            "isCool(apple) isCool(apple#2)",
            "inReceptacle(apple,mug) isCool(mug#2) isCool(mug#3",
        ] {
            assert_eq!(g.check(bad), PrefixState::Invalid, "{bad}");
        }
        // Named instances are named again, at the limit as below it.
        for good in [
            "inReceptacle(apple,mug) inReceptacle(mug#2,fridge)",
            "inReceptacle(apple,mug) inReceptacle(mug#2,fridge) isCool(mug#2)",
            "inReceptacle(apple,mug) isCool(mug) isCool(mug#2) inReceptacle(mug#2,fridge)",
        ] {
            assert_eq!(g.check(good), PrefixState::Complete, "{good}");
        }
        assert_eq!(
            g.check("inReceptacle(apple,mug) isCool(mug#2) isCool(mug#"),
            PrefixState::Partial
        );
        // The first instance of a type is the forms' business, whatever its limit.
        if let Some(v) = g.vocabulary.as_mut() {
            v.limit_instances("apple", 0);
        }
        assert_eq!(g.check("isCool(apple)"), PrefixState::Complete);
    }

    #[test]
    fn feeding_pieces_agrees_with_checking_the_whole_text() {
        let g = grammar();
        let text = "holds(agent,apple) inReceptacle(apple#2,fridge)";
        for split in 0..=text.len() {
            let mut cursor = g.start();
            assert!(g.feed(&mut cursor, &text[..split]));
            for piece in [
                "",
                "x",
                "(",
                ")",
                " ",
                "#2",
                "apple",
                ",",
                "fridge)",
                "!opened(*",
            ] {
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
}
