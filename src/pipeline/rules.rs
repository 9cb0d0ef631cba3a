//! A keyword-based [`SubgoalProposer`]: reads the request with a few rules, no language
//! model. Useful without libtorch, as a baseline, and as the model for writing other
//! proposers.
//!
//! It finds the types the sentence names (matching one to three words against the
//! scene's types, with a few everyday synonyms and plurals), takes the first as the
//! object and the last as the destination, and reads from the verbs and counts what is
//! asked ([`Reading`]): clean (sink), heat (microwave), cool (fridge), slice (knife),
//! look at under a lamp, two objects ("two", "both", "a pair", "a couple"), an object
//! inside a container. The reading is the proposal's goal (a household goal) and
//! ALFRED's usual step pattern for it its subgoals.
//!
//! ```
//! use roblm::pipeline::rules::RuleProposer;
//! use roblm::subgoal::{ProposalRequest, SubgoalProposer};
//! let request = ProposalRequest {
//!     goal: "Put a washed apple on the dining table".into(),
//!     scene_types: ["apple", "diningtable", "sinkbasin", "fridge"].map(String::from).to_vec(),
//!     max_candidates: 1,
//!     ..Default::default()
//! };
//! let best = &RuleProposer::new().propose(&request).unwrap()[0];
//! assert_eq!(
//!     best.goal.as_ref().unwrap().to_string(),
//!     "inReceptacle(apple,diningtable) isClean(apple) !opened(*receptacle)"
//! );
//! assert_eq!(
//!     roblm::subgoal::format_plan(&best.subgoals),
//!     "0.GotoLocation(apple) 1.PickupObject(apple) 2.GotoLocation(sinkbasin) 3.CleanObject(apple) \
//!      4.GotoLocation(diningtable) 5.PutObject(apple,diningtable)"
//! );
//! ```

use crate::goal::Goal;
use crate::household::HouseholdAction;
use crate::household::{HouseholdGoal, ObjectState};
use crate::scene::knowledge::{Knowledge, Property};
use crate::subgoal::{Proposal, ProposalRequest, ProposerError, Subgoal, SubgoalProposer};

/// Everyday words for ALFRED types.
const SYNONYMS: &[(&str, &[&str])] = &[
    ("refrigerator", &["fridge"]),
    ("freezer", &["fridge"]),
    ("couch", &["sofa"]),
    ("tv", &["television"]),
    ("keys", &["keychain"]),
    ("key", &["keychain"]),
    ("remote", &["remotecontrol"]),
    ("counter", &["countertop"]),
    ("sink", &["sinkbasin", "sink"]),
    ("tub", &["bathtubbasin", "bathtub"]),
    ("bathtub", &["bathtubbasin", "bathtub"]),
    ("stove", &["stoveburner"]),
    ("burner", &["stoveburner"]),
    ("trash", &["garbagecan"]),
    ("garbage", &["garbagecan"]),
    ("bin", &["garbagecan"]),
    ("lamp", &["desklamp", "floorlamp"]),
    ("light", &["desklamp", "floorlamp"]),
    (
        "table",
        &["diningtable", "coffeetable", "sidetable", "desk"],
    ),
    ("phone", &["cellphone"]),
    ("soap", &["soapbar", "soapbottle"]),
    ("sponge", &["dishsponge"]),
    ("clock", &["alarmclock"]),
    ("bottle", &["winebottle", "soapbottle", "spraybottle"]),
    ("card", &["creditcard"]),
    ("laptop", &["laptop"]),
    ("dresser", &["dresser"]),
    ("shelf", &["shelf"]),
    ("drawer", &["drawer"]),
    ("cabinet", &["cabinet"]),
    ("knife", &["knife", "butterknife"]),
];

/// ALFRED's types, for sentences asked without a scene.
const ALFRED_TYPES: &[&str] = &[
    "alarmclock",
    "apple",
    "armchair",
    "baseballbat",
    "basketball",
    "bathtubbasin",
    "bed",
    "book",
    "bowl",
    "box",
    "bread",
    "butterknife",
    "cabinet",
    "candle",
    "cart",
    "cd",
    "cellphone",
    "cloth",
    "coffeemachine",
    "coffeetable",
    "countertop",
    "creditcard",
    "cup",
    "desk",
    "desklamp",
    "diningtable",
    "dishsponge",
    "drawer",
    "dresser",
    "egg",
    "floorlamp",
    "fork",
    "fridge",
    "garbagecan",
    "glassbottle",
    "handtowel",
    "handtowelholder",
    "houseplant",
    "kettle",
    "keychain",
    "knife",
    "ladle",
    "laptop",
    "lettuce",
    "microwave",
    "mug",
    "newspaper",
    "ottoman",
    "pan",
    "papertowelroll",
    "pen",
    "pencil",
    "peppershaker",
    "pillow",
    "plate",
    "plunger",
    "pot",
    "potato",
    "remotecontrol",
    "safe",
    "saltshaker",
    "shelf",
    "sidetable",
    "sinkbasin",
    "soapbar",
    "soapbottle",
    "sofa",
    "spatula",
    "spoon",
    "spraybottle",
    "statue",
    "stoveburner",
    "teddybear",
    "television",
    "tennisracket",
    "tissuebox",
    "toilet",
    "toiletpaper",
    "toiletpaperhanger",
    "tomato",
    "towel",
    "towelholder",
    "vase",
    "watch",
    "wateringcan",
    "winebottle",
];

const CLEAN: &[&str] = &[
    "clean", "cleaned", "wash", "washed", "rinse", "rinsed", "rinsing", "washing",
];
const HEAT: &[&str] = &[
    "heat",
    "heated",
    "hot",
    "warm",
    "warmed",
    "cook",
    "cooked",
    "microwaved",
];
const COOL: &[&str] = &["cool", "cooled", "cold", "chill", "chilled", "chilling"];
const SLICE: &[&str] = &["slice", "sliced", "cut", "chop", "chopped", "slices"];
const LOOK: &[&str] = &[
    "look", "examine", "inspect", "view", "read", "check", "study",
];
const TWO: &[&str] = &["two", "both", "pair", "couple", "second"];

/// The keyword-based proposer. See the [module docs](self).
#[derive(Debug, Clone, Default)]
pub struct RuleProposer;

impl RuleProposer {
    /// The proposer.
    pub fn new() -> Self {
        RuleProposer
    }

    /// What the rules read in `sentence` among `types` (lower-case; empty = all ALFRED
    /// types); `None` when it names no object.
    pub fn read(&self, sentence: &str, types: &[String]) -> Option<Reading> {
        // Every ALFRED type is recognised, so that a type the scene lacks reaches the
        // world, which says so ("no sofa in this scene"); a synonym prefers the scene's.
        let in_scene = |t: &str| types.is_empty() || types.iter().any(|s| s == t);
        let known = |t: &str| ALFRED_TYPES.contains(&t) || types.iter().any(|s| s == t);
        let words: Vec<String> = sentence
            .split(|c: char| !c.is_alphanumeric())
            .filter(|w| !w.is_empty())
            .map(str::to_lowercase)
            .collect();
        let named = mentioned_types(&words, &known, &in_scene);
        let mentioned: Vec<String> = named.iter().map(|n| n.type_name.clone()).collect();
        let source = |t: &str| named.iter().any(|n| n.type_name == t && n.source);
        let put = words.iter().any(|w| w == "put" || w == "place");
        // "Microwave the potato" heats it; "put the egg in the microwave" does not.
        let microwave_verb = words.iter().any(|w| w == "microwave")
            && !(put && mentioned.last().is_some_and(|t| t == "microwave"));
        let has = |set: &[&str]| {
            words.iter().any(|w| set.contains(&w.as_str())) || (microwave_verb && set == HEAT)
        };
        let appliance = |t: &str| matches!(t, "sinkbasin" | "sink" | "microwave" | "fridge");
        let lamp = |t: &str| matches!(t, "desklamp" | "floorlamp");
        // A knife is the tool of a slicing request, else an object like another.
        let slicing = has(SLICE);
        let knife = |t: &str| slicing && matches!(t, "knife" | "butterknife");
        let knowledge = Knowledge::builtin();
        let pickupable = |t: &str| knowledge.has(t, Property::Pickupable) != Some(false);
        let container =
            |t: &str| pickupable(t) && knowledge.has(t, Property::Receptacle) != Some(false);
        let movables: Vec<&str> = mentioned
            .iter()
            .map(String::as_str)
            .filter(|t| !appliance(t) && !lamp(t) && !knife(t) && pickupable(t))
            .collect();
        // Nothing one can pick up: the first thing named, so that the world can say
        // what it lacks ("no sofa in this scene").
        let object = movables
            .first()
            .copied()
            .or_else(|| {
                mentioned
                    .iter()
                    .map(String::as_str)
                    .find(|t| !appliance(t) && !lamp(t) && !knife(t))
            })?
            .to_string();
        let mut reading = Reading {
            object: object.clone(),
            count: 1,
            states: Vec::new(),
            destination: None,
            via: None,
            lamp: None,
            knife: None,
        };
        if has(LOOK) {
            // A lamp named by its type ("the light of a floor lamp") before one a
            // synonym stands for ("light").
            let lamps = || named.iter().filter(|n| lamp(&n.type_name));
            reading.lamp = Some(
                lamps()
                    .find(|n| n.spelled)
                    .or_else(|| lamps().next())
                    .map(|n| n.type_name.as_str())
                    .or_else(|| ["desklamp", "floorlamp"].into_iter().find(|t| in_scene(t)))
                    .unwrap_or("desklamp")
                    .to_string(),
            );
            return Some(reading);
        }
        // The destination: the last type named after the object (an appliance too).
        reading.destination = mentioned
            .iter()
            .map(String::as_str)
            .rfind(|t| *t != object && !lamp(t) && !knife(t) && !source(t))
            .filter(|t| !(appliance(t) && (has(CLEAN) || has(HEAT) || has(COOL)) && !put))
            .map(str::to_string);
        if slicing {
            reading.states.push(ObjectState::Sliced);
            reading.knife = Some(
                mentioned
                    .iter()
                    .find(|t| knife(t))
                    .map(String::as_str)
                    .or_else(|| ["knife", "butterknife"].into_iter().find(|t| in_scene(t)))
                    .unwrap_or("knife")
                    .to_string(),
            );
        }
        for (set, state) in [
            (CLEAN, ObjectState::Clean),
            (HEAT, ObjectState::Hot),
            (COOL, ObjectState::Cool),
        ] {
            if has(set) {
                reading.states.push(state);
            }
        }
        // "a pencil in a mug on the desk": a movable container between the object and
        // the destination.
        let via = movables
            .iter()
            .skip(1)
            .find(|t| Some(**t) != reading.destination.as_deref() && container(t) && !source(t))
            .filter(|_| reading.destination.is_some());
        if let Some(via) = via {
            reading.via = Some(via.to_string());
        } else if has(TWO) {
            reading.count = 2;
        }
        Some(reading)
    }

    /// The subgoals the rules write for `sentence` among `types` (see [`read`](Self::read)).
    pub fn subgoals(&self, sentence: &str, types: &[String]) -> Vec<Subgoal> {
        self.read(sentence, types)
            .map(|r| r.subgoals())
            .unwrap_or_default()
    }
}

/// What the rules read in a request: the object, how many, the states it must be in,
/// where it goes (through which container), or the lamp to hold it under.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reading {
    /// The object's type.
    pub object: String,
    /// How many distinct objects.
    pub count: u32,
    /// States the object must be in (sliced first, then clean, hot, cool).
    pub states: Vec<ObjectState>,
    /// Where it goes.
    pub destination: Option<String>,
    /// The container it goes in on the way.
    pub via: Option<String>,
    /// The lamp to hold it under (a "look at" request).
    pub lamp: Option<String>,
    /// The knife that slices it.
    pub knife: Option<String>,
}

impl Reading {
    /// The household goal of the reading: hold the object under the lamp, put it (them)
    /// at the destination, else hold it, in its states.
    pub fn goal(&self) -> Goal {
        let mut g = match (&self.lamp, &self.destination) {
            (Some(lamp), _) => HouseholdGoal::look(&self.object, lamp),
            (None, Some(d)) => {
                let mut g = HouseholdGoal::place(&self.object, d).with_count(self.count);
                if let Some(via) = &self.via {
                    g = g.via(via);
                }
                g
            }
            (None, None) => HouseholdGoal::hold(&self.object),
        };
        for s in &self.states {
            g = g.with_state(*s);
        }
        g.to_goal()
    }

    /// ALFRED's usual step pattern for the reading.
    pub fn subgoals(&self) -> Vec<Subgoal> {
        let mut out = Vec::new();
        let go = |out: &mut Vec<Subgoal>, t: &str| {
            out.push(Subgoal::new(HouseholdAction::GotoLocation, &[t]))
        };
        let act = |out: &mut Vec<Subgoal>, a: HouseholdAction, args: &[&str]| {
            out.push(Subgoal::new(a, args))
        };
        let object = self.object.as_str();
        if let Some(lamp) = &self.lamp {
            go(&mut out, object);
            act(&mut out, HouseholdAction::PickupObject, &[object]);
            go(&mut out, lamp);
            act(&mut out, HouseholdAction::ToggleObject, &[lamp]);
            return out;
        }
        if let Some(k) = &self.knife {
            go(&mut out, k);
            act(&mut out, HouseholdAction::PickupObject, &[k]);
            go(&mut out, object);
            act(&mut out, HouseholdAction::SliceObject, &[object]);
            let drop = self.destination.as_deref().unwrap_or("countertop");
            go(&mut out, drop);
            act(&mut out, HouseholdAction::PutObject, &[k, drop]);
        }
        let once = |out: &mut Vec<Subgoal>| {
            go(out, object);
            act(out, HouseholdAction::PickupObject, &[object]);
            for (state, appliance, action) in [
                (
                    ObjectState::Clean,
                    "sinkbasin",
                    HouseholdAction::CleanObject,
                ),
                (ObjectState::Hot, "microwave", HouseholdAction::HeatObject),
                (ObjectState::Cool, "fridge", HouseholdAction::CoolObject),
            ] {
                if self.states.contains(&state) {
                    go(out, appliance);
                    act(out, action, &[object]);
                }
            }
        };
        once(&mut out);
        let Some(destination) = self.destination.as_deref() else {
            return out;
        };
        if let Some(container) = &self.via {
            go(&mut out, container);
            act(&mut out, HouseholdAction::PutObject, &[object, container]);
            act(&mut out, HouseholdAction::PickupObject, &[container]);
            go(&mut out, destination);
            act(
                &mut out,
                HouseholdAction::PutObject,
                &[container, destination],
            );
            return out;
        }
        go(&mut out, destination);
        act(&mut out, HouseholdAction::PutObject, &[object, destination]);
        for _ in 1..self.count {
            once(&mut out);
            go(&mut out, destination);
            act(&mut out, HouseholdAction::PutObject, &[object, destination]);
        }
        out
    }
}

/// A type a sentence names.
struct Named {
    type_name: String,
    /// Named as where something comes from ("from the dresser").
    source: bool,
    /// Spelled out at least once ("floor lamp"), not only read from a synonym ("light").
    spelled: bool,
}

/// The types a sentence names, in order of mention, without repeats.
fn mentioned_types(
    words: &[String],
    known: &dyn Fn(&str) -> bool,
    in_scene: &dyn Fn(&str) -> bool,
) -> Vec<Named> {
    let mut found: Vec<Named> = Vec::new();
    let mut i = 0;
    while i < words.len() {
        let mut matched = None;
        // Longest match first: "butter knife", "dining table", "soap bar".
        for n in (1..=3).rev() {
            if i + n > words.len() {
                continue;
            }
            let joined: String = words[i..i + n].concat();
            let singular = joined.strip_suffix('s').unwrap_or(&joined).to_string();
            let candidates = [joined.clone(), singular];
            if let Some(t) = candidates.iter().find(|c| known(c)) {
                matched = Some((t.clone(), n, true));
                break;
            }
            if n == 1 {
                let syn = SYNONYMS
                    .iter()
                    .find(|(w, _)| candidates.iter().any(|c| c == w))
                    .and_then(|(_, ts)| {
                        ts.iter()
                            .find(|t| in_scene(t) && known(t))
                            .or_else(|| ts.iter().find(|t| known(t)))
                    });
                if let Some(t) = syn {
                    matched = Some((t.to_string(), 1, false));
                }
            }
        }
        match matched {
            Some((type_name, n, spelled)) => {
                let source = words[i.saturating_sub(3)..i].iter().any(|w| w == "from")
                    && !words[i.saturating_sub(3)..i]
                        .iter()
                        .any(|w| matches!(w.as_str(), "to" | "in" | "into" | "on" | "onto"));
                match found.iter_mut().find(|f| f.type_name == type_name) {
                    Some(f) => f.spelled |= spelled,
                    None => found.push(Named {
                        type_name,
                        source,
                        spelled,
                    }),
                }
                i += n;
            }
            None => i += 1,
        }
    }
    found
}

impl SubgoalProposer for RuleProposer {
    fn name(&self) -> &str {
        "rules"
    }

    fn propose(&self, request: &ProposalRequest) -> Result<Vec<Proposal>, ProposerError> {
        let Some(reading) = self.read(&request.goal, &request.scene_types) else {
            return Ok(Vec::new());
        };
        if request.max_candidates == 0 {
            return Ok(Vec::new());
        }
        Ok(vec![
            Proposal::new(reading.subgoals(), 0.0).with_goal(reading.goal())
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::subgoal::format_plan;

    fn text(goal: &str, types: &[&str]) -> String {
        let types: Vec<String> = types.iter().map(|s| s.to_string()).collect();
        format_plan(&RuleProposer::new().subgoals(goal, &types))
    }

    #[test]
    fn simple_placement() {
        assert_eq!(
            text("Put the keys on the couch.", &["keychain", "sofa", "armchair"]),
            "0.GotoLocation(keychain) 1.PickupObject(keychain) 2.GotoLocation(sofa) 3.PutObject(keychain,sofa)"
        );
    }

    #[test]
    fn heated_and_cooled_objects() {
        assert!(text(
            "Put a heated potato in the fridge",
            &["potato", "fridge", "microwave"]
        )
        .contains("3.HeatObject(potato) 4.GotoLocation(fridge) 5.PutObject(potato,fridge)"));
        assert!(text(
            "chill a tomato and put it on the counter",
            &["tomato", "fridge", "countertop"]
        )
        .contains("3.CoolObject(tomato) 4.GotoLocation(countertop)"));
    }

    #[test]
    fn look_at_under_a_lamp() {
        assert_eq!(
            text("Examine a watch by the light of a lamp", &["watch", "floorlamp"]),
            "0.GotoLocation(watch) 1.PickupObject(watch) 2.GotoLocation(floorlamp) 3.ToggleObject(floorlamp)"
        );
        // "light" stands for either lamp; the one spelled out wins, wherever it comes.
        let both = ["creditcard", "desklamp", "floorlamp"];
        for (sentence, lamp) in [
            (
                "Examine a credit card by the light of a floor lamp.",
                "floorlamp",
            ),
            (
                "Look at the card under the light of the desk lamp",
                "desklamp",
            ),
            ("Look at the card under the light", "desklamp"),
        ] {
            assert!(
                text(sentence, &both).ends_with(&format!("ToggleObject({lamp})")),
                "{sentence}"
            );
        }
    }

    #[test]
    fn multi_word_types_and_containers() {
        assert_eq!(
            text("put a pencil in a mug on the desk", &["pencil", "mug", "desk"]),
            "0.GotoLocation(pencil) 1.PickupObject(pencil) 2.GotoLocation(mug) 3.PutObject(pencil,mug) \
             4.PickupObject(mug) 5.GotoLocation(desk) 6.PutObject(mug,desk)"
        );
        assert!(text(
            "place the soap bar in the bath tub",
            &["soapbar", "bathtubbasin"]
        )
        .ends_with("PutObject(soapbar,bathtubbasin)"));
    }

    #[test]
    fn two_objects_and_slices() {
        let t = text("put two apples in the fridge", &["apple", "fridge"]);
        assert_eq!(t.matches("PutObject(apple,fridge)").count(), 2);
        let t = text(
            "put a slice of bread on the table",
            &["bread", "knife", "diningtable"],
        );
        assert!(t.starts_with("0.GotoLocation(knife) 1.PickupObject(knife) 2.GotoLocation(bread) 3.SliceObject(bread)"));
    }

    fn goal(sentence: &str, types: &[&str]) -> String {
        let types: Vec<String> = types.iter().map(|s| s.to_string()).collect();
        RuleProposer::new()
            .read(sentence, &types)
            .map(|r| r.goal().to_string())
            .unwrap_or_default()
    }

    #[test]
    fn counts_states_and_lamps_are_read_into_the_goal() {
        assert_eq!(
            goal("Place a couple of pillows on the sofa", &["pillow", "sofa"]),
            "inReceptacle(pillow,sofa) inReceptacle(pillow#2,sofa) !opened(*receptacle)"
        );
        assert_eq!(
            goal("put both cds in the safe", &["cd", "safe"]),
            "inReceptacle(cd,safe) inReceptacle(cd#2,safe) !opened(*receptacle)"
        );
        assert_eq!(
            goal(
                "Put a chilled slice of apple on the table",
                &["apple", "knife", "diningtable", "fridge"]
            ),
            "inReceptacle(apple,diningtable) isSliced(apple) isCool(apple) !opened(*receptacle)"
        );
        assert_eq!(
            goal("Examine a watch by the light of a lamp", &["watch", "floorlamp"]),
            "holds(agent,watch) isToggled(floorlamp) objectAtLocation(floorlamp,location) atLocation(agent,location)"
        );
        assert_eq!(
            goal(
                "put a pencil in a mug on the desk",
                &["pencil", "mug", "desk"]
            ),
            "inReceptacleObject(pencil,mug) inReceptacle(mug,desk) !opened(*receptacle)"
        );
        assert_eq!(goal("pick up the apple", &["apple"]), "holds(agent,apple)");
    }

    #[test]
    fn sources_are_no_destinations_and_knives_are_objects_unless_slicing() {
        assert_eq!(
            goal(
                "move the phone from the dresser to the bed",
                &["cellphone", "dresser", "bed"]
            ),
            "inReceptacle(cellphone,bed) !opened(*receptacle)"
        );
        assert_eq!(
            goal(
                "Put a clean butter knife in a drawer.",
                &["butterknife", "drawer", "sinkbasin"]
            ),
            "inReceptacle(butterknife,drawer) isClean(butterknife) !opened(*receptacle)"
        );
    }

    #[test]
    fn nothing_known_gives_no_proposal() {
        let request = ProposalRequest {
            goal: "dance".into(),
            max_candidates: 3,
            ..Default::default()
        };
        assert!(RuleProposer::new().propose(&request).unwrap().is_empty());
        // A type the scene lacks is still named, so the world can say it is absent.
        assert!(text("sit on the sofa", &["apple"]).starts_with("0.GotoLocation(sofa)"));
    }
}
