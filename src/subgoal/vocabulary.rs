//! Subgoal vocabularies: the verbs a world's subgoals are written in, as data.
//!
//! A [`SubgoalVocabulary`] lists [`Verb`]s; each verb has a name (`Deliver`), typed
//! argument [`Role`]s (what may fill each argument: any scene type, the types that
//! afford a property in the object knowledge, or a fixed set of types) and, when a
//! generic world is to compile it, its meaning: a goal-language template over the
//! roles (`at(?crate,?place)`, see [`crate::goal`]). The plan-text parser, the plan
//! grammar of constrained decoding and the worlds all read the vocabulary, so a robot
//! with its own verbs plugs them in without touching the planner. ALFRED's eight
//! household verbs are one such vocabulary ([`crate::household::vocabulary`]).
//!
//! A vocabulary also has a text form, one verb per line, that parses and prints
//! exactly (errors name the line and column):
//!
//! ```text
//! # verb(role, role: type|type, role!: ~Property) = meaning
//! Fetch(load: crate|pallet) = holding(?load)
//! Deliver(load: crate|pallet, place) = at(?load,?place)
//! Stack(top, under!: crate) = on(?top,?under)
//! ```
//!
//! `role` alone accepts any type, `role: a|b` those types, `role: ~Pickupable` the types
//! affording a property of the object knowledge; `!` after a role's name keeps it
//! distinct from the first argument; `= meaning` is optional.
//!
//! ```
//! use roblm::subgoal::{parse_plan, Accepts, Role, SubgoalVocabulary, Verb};
//! let vocabulary = SubgoalVocabulary::new(vec![
//!     Verb::new("Fetch", vec![Role::new("crate", Accepts::Any)])
//!         .with_meaning("holding(?crate)")
//!         .unwrap(),
//!     Verb::new("Deliver", vec![Role::new("crate", Accepts::Any), Role::new("place", Accepts::Any)])
//!         .with_meaning("at(?crate,?place)")
//!         .unwrap(),
//! ])
//! .unwrap();
//! let plan = parse_plan("0.Fetch(crate) 1.Deliver(crate,dock)", &vocabulary).unwrap();
//! let goal = vocabulary.verb("Deliver").unwrap().goal(&plan[1].args, |a| roblm::goal::Term::some(a));
//! assert_eq!(goal.unwrap().to_string(), "at(crate,dock)");
//! ```

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use crate::goal::{Goal, Literal, Term};
use crate::scene::knowledge::Property;

/// What may fill one argument of a verb.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Accepts {
    /// Any type of the scene.
    Any,
    /// The scene types that afford a property in the object knowledge (partially
    /// included; a type the knowledge does not know affords everything). Only the typed
    /// plan grammar ([`PlanGrammar::typed`](super::PlanGrammar::typed)) reads it.
    Affording(Property),
    /// These lower-case types only.
    Types(BTreeSet<String>),
}

/// One argument role of a verb.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Role {
    /// The role's name, as the meaning template refers to it (`?crate`).
    pub name: String,
    /// What may fill it.
    pub accepts: Accepts,
    /// Whether it must differ from the verb's first argument (nothing is put into
    /// itself); the typed plan grammar keeps to it.
    pub distinct_from_first: bool,
}

impl Role {
    /// A role named `name` accepting `accepts`.
    pub fn new(name: &str, accepts: Accepts) -> Role {
        Role {
            name: name.to_ascii_lowercase(),
            accepts,
            distinct_from_first: false,
        }
    }

    /// The same role, which must differ from the verb's first argument.
    pub fn distinct(mut self) -> Role {
        self.distinct_from_first = true;
        self
    }
}

/// An argument of a meaning template: a role's argument or a fixed goal term.
#[derive(Debug, Clone, PartialEq, Eq)]
enum TemplateArg {
    Role(usize),
    Term(Term),
}

/// A literal of a meaning template.
#[derive(Debug, Clone, PartialEq, Eq)]
struct TemplateLiteral {
    negated: bool,
    predicate: String,
    args: Vec<TemplateArg>,
}

/// A subgoal verb: its name, argument roles and (optionally) its meaning.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Verb {
    name: String,
    roles: Vec<Role>,
    meaning: Option<Vec<TemplateLiteral>>,
    description: String,
}

impl Verb {
    /// A verb named `name` (letters, digits and `_`, starting with a letter; checked by
    /// [`SubgoalVocabulary::new`]) with these roles, without a meaning.
    pub fn new(name: &str, roles: Vec<Role>) -> Verb {
        Verb {
            name: name.to_string(),
            roles,
            meaning: None,
            description: String::new(),
        }
    }

    /// With a one-line description for people (`help`, docs).
    pub fn described(mut self, description: &str) -> Verb {
        self.description = description.to_string();
        self
    }

    /// With its meaning: goal-language literals over the domain's predicates separated
    /// by white space, where `?role` stands for that role's argument and any other
    /// argument is a goal term (`apple`, `*receptacle`, `@agent1`):
    /// `holding(?crate) !blocked(?place)`.
    pub fn with_meaning(mut self, template: &str) -> Result<Verb, VocabularyError> {
        let bad = |message: String| VocabularyError::Meaning {
            verb: self.name.clone(),
            message,
        };
        let mut literals = Vec::new();
        for word in template.split_whitespace() {
            let (negated, rest) = match word.strip_prefix('!') {
                Some(r) => (true, r),
                None => (false, word),
            };
            let (predicate, args) = rest
                .strip_suffix(')')
                .and_then(|r| r.split_once('('))
                .ok_or_else(|| bad(format!("`{word}` is not `predicate(arg,...)`")))?;
            if predicate.is_empty() || !predicate.chars().all(is_name_char) {
                return Err(bad(format!("`{predicate}` is not a predicate name")));
            }
            let mut parsed = Vec::new();
            for arg in args.split(',').filter(|a| !a.is_empty()) {
                parsed.push(match arg.strip_prefix('?') {
                    Some(role) => TemplateArg::Role(
                        self.roles
                            .iter()
                            .position(|r| r.name.eq_ignore_ascii_case(role))
                            .ok_or_else(|| bad(format!("`{arg}` names no role of the verb")))?,
                    ),
                    None => TemplateArg::Term(fixed_term(arg).ok_or_else(|| {
                        bad(format!("`{arg}` is neither `?role` nor a goal term"))
                    })?),
                });
            }
            literals.push(TemplateLiteral {
                negated,
                predicate: predicate.to_string(),
                args: parsed,
            });
        }
        if literals.is_empty() {
            return Err(bad("the meaning has no literal".into()));
        }
        self.meaning = Some(literals);
        Ok(self)
    }

    /// The verb's name as plans write it.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its argument roles.
    pub fn roles(&self) -> &[Role] {
        &self.roles
    }

    /// How many arguments it takes.
    pub fn arity(&self) -> usize {
        self.roles.len()
    }

    /// Its description (empty when none was given).
    pub fn description(&self) -> &str {
        &self.description
    }

    /// Whether it has a meaning template.
    pub fn has_meaning(&self) -> bool {
        self.meaning.is_some()
    }

    /// The goal a subgoal of this verb with `args` asks for: the meaning with each role
    /// replaced by `term(arg)`. Two roles whose arguments give the same existential term
    /// stand for different instances (`Stack(box,box)` is two boxes). `None` when the
    /// verb has no meaning or `args` has the wrong length.
    pub fn goal(&self, args: &[String], term: impl Fn(&str) -> Term) -> Option<Goal> {
        let literals = self.meaning.as_ref()?;
        if args.len() != self.roles.len() {
            return None;
        }
        let mut used: BTreeMap<String, u32> = BTreeMap::new();
        let terms: Vec<Term> = args
            .iter()
            .map(|a| match term(a) {
                Term::Some { type_name, .. } => {
                    let n = used.entry(type_name.clone()).or_insert(0);
                    *n += 1;
                    Term::nth(&type_name, *n)
                }
                other => other,
            })
            .collect();
        Some(Goal::new(
            literals
                .iter()
                .map(|l| Literal {
                    negated: l.negated,
                    predicate: l.predicate.clone(),
                    args: l
                        .args
                        .iter()
                        .map(|a| match a {
                            TemplateArg::Role(i) => terms[*i].clone(),
                            TemplateArg::Term(t) => t.clone(),
                        })
                        .collect(),
                })
                .collect(),
        ))
    }
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '-'
}

/// A goal term written in a template: `@name`, `*type`, `type#n` or `type`.
fn fixed_term(text: &str) -> Option<Term> {
    let ok = |s: &str| !s.is_empty() && s.chars().all(is_name_char);
    if let Some(n) = text.strip_prefix('@') {
        return ok(n).then(|| Term::named(n));
    }
    if let Some(t) = text.strip_prefix('*') {
        return ok(t).then(|| Term::every(t));
    }
    match text.split_once('#') {
        Some((t, n)) => Some(Term::nth(t, n.parse().ok().filter(|&n| n >= 1)?)).filter(|_| ok(t)),
        None => ok(text).then(|| Term::some(text)),
    }
}

impl fmt::Display for Role {
    /// `name`, `name: a|b`, `name!: ~Pickupable`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name)?;
        if self.distinct_from_first {
            f.write_str("!")?;
        }
        match &self.accepts {
            Accepts::Any => Ok(()),
            Accepts::Affording(p) => write!(f, ": ~{}", p.name()),
            Accepts::Types(types) => {
                let types: Vec<&str> = types.iter().map(String::as_str).collect();
                write!(f, ": {}", types.join("|"))
            }
        }
    }
}

impl fmt::Display for Verb {
    /// `Deliver(load: crate|pallet, place) = at(?load,?place)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}(", self.name)?;
        for (i, r) in self.roles.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{r}")?;
        }
        f.write_str(")")?;
        if let Some(literals) = &self.meaning {
            f.write_str(" =")?;
            for l in literals {
                f.write_str(" ")?;
                if l.negated {
                    f.write_str("!")?;
                }
                write!(f, "{}(", l.predicate)?;
                for (i, a) in l.args.iter().enumerate() {
                    if i > 0 {
                        f.write_str(",")?;
                    }
                    match a {
                        TemplateArg::Role(r) => write!(f, "?{}", self.roles[*r].name)?,
                        TemplateArg::Term(t) => write!(f, "{t}")?,
                    }
                }
                f.write_str(")")?;
            }
        }
        Ok(())
    }
}

/// The verbs of one world, in a fixed order (reports list them in it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SubgoalVocabulary {
    verbs: Vec<Verb>,
}

impl SubgoalVocabulary {
    /// A vocabulary of these verbs. Names must be unique (compared without case) and
    /// start with a letter followed by letters, digits or `_`; every verb takes at
    /// least one argument and every role is named once.
    pub fn new(verbs: Vec<Verb>) -> Result<SubgoalVocabulary, VocabularyError> {
        let mut seen = BTreeSet::new();
        for v in &verbs {
            let mut chars = v.name.chars();
            let named = chars.next().is_some_and(|c| c.is_ascii_alphabetic())
                && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !named {
                return Err(VocabularyError::Name(v.name.clone()));
            }
            if !seen.insert(v.name.to_ascii_lowercase()) {
                return Err(VocabularyError::Duplicate(v.name.clone()));
            }
            if v.roles.is_empty() {
                return Err(VocabularyError::NoRoles(v.name.clone()));
            }
            let mut roles = BTreeSet::new();
            if let Some(r) = v.roles.iter().find(|r| !roles.insert(r.name.as_str())) {
                return Err(VocabularyError::Meaning {
                    verb: v.name.clone(),
                    message: format!("two roles are named `{}`", r.name),
                });
            }
        }
        if verbs.is_empty() {
            return Err(VocabularyError::Empty);
        }
        Ok(SubgoalVocabulary { verbs })
    }

    /// The verbs, in order.
    pub fn verbs(&self) -> &[Verb] {
        &self.verbs
    }

    /// The verb named `name` (compared without case).
    pub fn verb(&self, name: &str) -> Option<&Verb> {
        self.position(name).map(|i| &self.verbs[i])
    }

    /// The index of the verb named `name` (compared without case).
    pub fn position(&self, name: &str) -> Option<usize> {
        self.verbs
            .iter()
            .position(|v| v.name.eq_ignore_ascii_case(name))
    }

    /// The verbs' names, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.verbs.iter().map(|v| v.name.as_str())
    }
}

impl SubgoalVocabulary {
    /// Parses the text form (see the module doc); errors name the line and column.
    pub fn parse(text: &str) -> Result<SubgoalVocabulary, VocabularyError> {
        let mut verbs = Vec::new();
        for (n, line) in text.lines().enumerate() {
            let body = line.split('#').next().unwrap_or("");
            if body.trim().is_empty() {
                continue;
            }
            let at = |offset: usize, message: String| VocabularyError::Syntax {
                line: n + 1,
                column: line[..offset.min(line.len())].chars().count() + 1,
                message,
            };
            let indent = body.len() - body.trim_start().len();
            let (head, meaning) = match body.split_once('=') {
                Some((h, m)) => (h, Some((h.len() + 1, m))),
                None => (body, None),
            };
            let open = head.find('(').ok_or_else(|| {
                at(
                    head.trim_end().len(),
                    "expected `(` after the verb's name".into(),
                )
            })?;
            let close = head.rfind(')').filter(|&c| c > open).ok_or_else(|| {
                at(
                    head.trim_end().len(),
                    "expected `)` closing the roles".into(),
                )
            })?;
            if !head[close + 1..].trim().is_empty() {
                return Err(at(close + 1, "expected `=` or the end of the line".into()));
            }
            let name = head[..open].trim();
            let mut roles = Vec::new();
            let mut offset = open + 1;
            for part in head[open + 1..close].split(',') {
                let role_at = offset + (part.len() - part.trim_start().len());
                offset += part.len() + 1;
                let (role_name, accepts) = match part.split_once(':') {
                    Some((r, a)) => (r.trim(), Some(a.trim())),
                    None => (part.trim(), None),
                };
                let (role_name, distinct) = match role_name.strip_suffix('!') {
                    Some(r) => (r.trim_end(), true),
                    None => (role_name, false),
                };
                if role_name.is_empty() || !role_name.chars().all(is_name_char) {
                    return Err(at(role_at, format!("`{}` is not a role name", part.trim())));
                }
                let accepts = match accepts {
                    None => Accepts::Any,
                    Some(a) => match a.strip_prefix('~') {
                        Some(p) => Accepts::Affording(Property::parse(p).ok_or_else(|| {
                            at(
                                role_at,
                                format!("`{p}` is not a property of the object knowledge"),
                            )
                        })?),
                        None => {
                            let types: BTreeSet<String> = a
                                .split('|')
                                .map(|t| t.trim().to_ascii_lowercase())
                                .collect();
                            if types
                                .iter()
                                .any(|t| t.is_empty() || !t.chars().all(is_name_char))
                            {
                                return Err(at(role_at, format!("`{a}` is not `type|type...`")));
                            }
                            Accepts::Types(types)
                        }
                    },
                };
                let role = Role::new(role_name, accepts);
                roles.push(if distinct { role.distinct() } else { role });
            }
            let mut verb = Verb::new(name, roles);
            if let Some((start, m)) = meaning {
                verb = verb.with_meaning(m).map_err(|e| at(start, e.to_string()))?;
            }
            // The vocabulary's own checks, placed on this line.
            SubgoalVocabulary::new(vec![verb.clone()]).map_err(|e| at(indent, e.to_string()))?;
            if verbs
                .iter()
                .any(|v: &Verb| v.name.eq_ignore_ascii_case(&verb.name))
            {
                return Err(at(indent, format!("two verbs are named `{}`", verb.name)));
            }
            verbs.push(verb);
        }
        SubgoalVocabulary::new(verbs)
    }

    /// Reads the text form from a file (size-capped); errors name the file.
    pub fn from_file(
        path: impl AsRef<std::path::Path>,
    ) -> Result<SubgoalVocabulary, VocabularyError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = crate::input::read_text(path, crate::input::MAX_INPUT_BYTES).map_err(|e| {
            VocabularyError::File {
                file: file.clone(),
                message: e.to_string(),
            }
        })?;
        SubgoalVocabulary::parse(&text).map_err(|e| VocabularyError::File {
            file,
            message: e.to_string(),
        })
    }
}

impl std::str::FromStr for SubgoalVocabulary {
    type Err = VocabularyError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        SubgoalVocabulary::parse(text)
    }
}

impl fmt::Display for SubgoalVocabulary {
    /// The text form, one verb per line.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, v) in self.verbs.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{v}")?;
        }
        Ok(())
    }
}

/// Why a vocabulary or a verb's meaning is refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum VocabularyError {
    /// A vocabulary needs at least one verb.
    #[error("a subgoal vocabulary needs at least one verb")]
    Empty,
    /// A verb name is not a plan-text name.
    #[error("`{0}` is not a verb name (a letter, then letters, digits or `_`)")]
    Name(String),
    /// Two verbs share a name.
    #[error("two verbs are named `{0}`")]
    Duplicate(String),
    /// A verb takes no argument.
    #[error("verb `{0}` takes no argument (plan text writes at least one)")]
    NoRoles(String),
    /// A meaning template is malformed.
    #[error("verb `{verb}`: {message}")]
    Meaning {
        /// The verb.
        verb: String,
        /// What is wrong.
        message: String,
    },
    /// The text form is malformed.
    #[error("line {line}, column {column}: {message}")]
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A vocabulary file could not be read or parsed.
    #[error("{file}: {message}")]
    File {
        /// The file.
        file: String,
        /// What went wrong (a syntax error with its line and column).
        message: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    fn any(name: &str) -> Role {
        Role::new(name, Accepts::Any)
    }

    #[test]
    fn meanings_substitute_roles_and_number_repeated_types() {
        let stack = Verb::new("Stack", vec![any("top"), any("bottom")])
            .with_meaning("on(?top,?bottom) !holding(?top) clear(@table1)")
            .unwrap();
        let args = ["box".to_string(), "box".to_string()];
        let goal = stack.goal(&args, Term::some).unwrap();
        assert_eq!(
            goal.to_string(),
            "on(box,box#2) !holding(box) clear(@table1)"
        );
        let named = stack.goal(&args, Term::named).unwrap();
        assert_eq!(named.literals[0].args[0], Term::named("box"));
        assert_eq!(stack.goal(&args[..1], Term::some), None);
        assert_eq!(
            Verb::new("Wait", vec![any("t")]).goal(&args[..1], Term::some),
            None
        );
    }

    #[test]
    fn bad_meanings_and_vocabularies_are_refused_with_the_reason() {
        let v = || Verb::new("Fetch", vec![any("crate")]);
        for (template, says) in [
            ("holding(?box)", "`?box` names no role"),
            ("holding ?crate", "is not `predicate(arg,...)`"),
            ("(?crate)", "is not a predicate name"),
            ("holding(?crate,#2)", "neither `?role` nor a goal term"),
            ("", "no literal"),
        ] {
            let e = v().with_meaning(template).unwrap_err().to_string();
            assert!(
                e.starts_with("verb `Fetch`: ") && e.contains(says),
                "{template}: {e}"
            );
        }
        assert_eq!(
            SubgoalVocabulary::new(vec![v(), Verb::new("fetch", vec![any("x")])]),
            Err(VocabularyError::Duplicate("fetch".into()))
        );
        assert_eq!(
            SubgoalVocabulary::new(vec![Verb::new("0Go", vec![any("x")])]),
            Err(VocabularyError::Name("0Go".into()))
        );
        assert_eq!(
            SubgoalVocabulary::new(vec![Verb::new("Wait", vec![])]),
            Err(VocabularyError::NoRoles("Wait".into()))
        );
        assert_eq!(SubgoalVocabulary::new(vec![]), Err(VocabularyError::Empty));
        assert!(SubgoalVocabulary::new(vec![Verb::new("Go", vec![any("x"), any("x")])]).is_err());
        let ok = SubgoalVocabulary::new(vec![v(), Verb::new("Go_2", vec![any("to")])]).unwrap();
        assert_eq!(ok.position("GO_2"), Some(1));
        assert_eq!(ok.to_string(), "Fetch(crate)\nGo_2(to)");
    }

    #[test]
    fn the_text_form_parses_and_prints_exactly() {
        let text = "Fetch(load: crate|pallet) = holding(?load)\n\
                    Stack(top, under!: ~Receptacle) = on(?top,?under) !holding(?top) clear(@table1)\n\
                    GoTo(place)";
        let v: SubgoalVocabulary = text.parse().unwrap();
        assert_eq!(v.to_string(), text);
        let stack = v.verb("stack").unwrap();
        assert!(stack.roles()[1].distinct_from_first);
        assert_eq!(
            stack.roles()[1].accepts,
            Accepts::Affording(Property::Receptacle)
        );
        assert!(!v.verb("GoTo").unwrap().has_meaning());
        // Comments and blank lines are free.
        let commented = format!("# the warehouse\n\n{text} # last\n");
        assert_eq!(commented.parse::<SubgoalVocabulary>().unwrap(), v);
    }

    #[test]
    fn text_errors_name_line_and_column() {
        for (text, says) in [
            (
                "Fetch(load) = holding(?box)",
                "line 1, column 14: verb `Fetch`: `?box` names no role",
            ),
            (
                "\nFetch load",
                "line 2, column 11: expected `(` after the verb's name",
            ),
            (
                "Fetch(load",
                "line 1, column 11: expected `)` closing the roles",
            ),
            (
                "Fetch(load) x",
                "line 1, column 12: expected `=` or the end of the line",
            ),
            (
                "Fetch(load, 2 x)",
                "line 1, column 13: `2 x` is not a role name",
            ),
            (
                "Fetch(load: ~Edible)",
                "line 1, column 7: `Edible` is not a property",
            ),
            (
                "Fetch(load: a||b)",
                "line 1, column 7: `a||b` is not `type|type...`",
            ),
            (
                "Go(a)\n  go(b)",
                "line 2, column 3: two verbs are named `go`",
            ),
            ("3D(a)", "line 1, column 1: `3D` is not a verb name"),
            ("Wait()", "line 1, column 6: `` is not a role name"),
            ("# nothing", "a subgoal vocabulary needs at least one verb"),
        ] {
            let e = text.parse::<SubgoalVocabulary>().unwrap_err().to_string();
            assert!(e.starts_with(says), "{text:?}: {e}");
        }
    }
}
