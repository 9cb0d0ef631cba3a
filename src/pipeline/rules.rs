//! A keyword-based [`SubgoalProposer`]: reads the goal sentence with a few rules, no
//! language model. Useful without libtorch, as a baseline, and as the model for writing
//! other proposers.
//!
//! It finds the types the sentence names (matching one to three words against the
//! scene's types, with a few everyday synonyms and plurals), takes the first as the
//! object and the last as the destination, and writes ALFRED's usual step pattern for
//! the verbs it finds: clean (sink), heat (microwave), cool (fridge), slice (knife),
//! look at under a lamp, two objects, an object inside a container.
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
//!     best.text,
//!     "0.GotoLocation(apple) 1.PickupObject(apple) 2.GotoLocation(sinkbasin) 3.CleanObject(apple) \
//!      4.GotoLocation(diningtable) 5.PutObject(apple,diningtable)"
//! );
//! ```

use crate::subgoal::{
    format_plan, Proposal, ProposalRequest, ProposerError, Subgoal, SubgoalAction, SubgoalProposer,
};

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
    "microwave",
];
const COOL: &[&str] = &["cool", "cooled", "cold", "chill", "chilled", "chilling"];
const SLICE: &[&str] = &["slice", "sliced", "cut", "chop", "chopped", "slices"];
const LOOK: &[&str] = &[
    "look", "examine", "inspect", "view", "read", "check", "study",
];
const TWO: &[&str] = &["two", "both", "pair"];

/// The keyword-based proposer. See the [module docs](self).
#[derive(Debug, Clone, Default)]
pub struct RuleProposer;

impl RuleProposer {
    /// The proposer.
    pub fn new() -> Self {
        RuleProposer
    }

    /// The subgoals the rules write for `goal` among `types` (lower-case; empty = all ALFRED types).
    pub fn subgoals(&self, goal: &str, types: &[String]) -> Vec<Subgoal> {
        // Every ALFRED type is recognised, so that a type the scene lacks reaches the
        // world, which says so ("no sofa in this scene"); a synonym prefers the scene's.
        let in_scene = |t: &str| types.is_empty() || types.iter().any(|s| s == t);
        let known = |t: &str| ALFRED_TYPES.contains(&t) || types.iter().any(|s| s == t);
        let words: Vec<String> = goal
            .split(|c: char| !c.is_alphanumeric())
            .filter(|w| !w.is_empty())
            .map(str::to_lowercase)
            .collect();
        let has = |set: &[&str]| words.iter().any(|w| set.contains(&w.as_str()));
        let mentioned = mentioned_types(&words, &known, &in_scene);
        let appliance = |t: &str| matches!(t, "sinkbasin" | "sink" | "microwave" | "fridge");
        let lamp = |t: &str| matches!(t, "desklamp" | "floorlamp");
        let knife = |t: &str| matches!(t, "knife" | "butterknife");
        let movables: Vec<&str> = mentioned
            .iter()
            .map(String::as_str)
            .filter(|t| !appliance(t) && !lamp(t) && !knife(t))
            .collect();
        let Some(&object) = movables.first() else {
            return Vec::new();
        };
        let mut out = Vec::new();
        let go = |out: &mut Vec<Subgoal>, t: &str| {
            out.push(Subgoal::new(SubgoalAction::GotoLocation, &[t]))
        };
        let act = |out: &mut Vec<Subgoal>, a: SubgoalAction, args: &[&str]| {
            out.push(Subgoal::new(a, args))
        };

        if has(LOOK) {
            let lamp_type = mentioned
                .iter()
                .find(|t| lamp(t))
                .map(String::as_str)
                .or_else(|| ["desklamp", "floorlamp"].into_iter().find(|t| in_scene(t)))
                .unwrap_or("desklamp");
            go(&mut out, object);
            act(&mut out, SubgoalAction::PickupObject, &[object]);
            go(&mut out, lamp_type);
            act(&mut out, SubgoalAction::ToggleObject, &[lamp_type]);
            return out;
        }

        // The destination: the last type named after the object (an appliance too).
        let destination = mentioned
            .iter()
            .map(String::as_str)
            .rfind(|t| *t != object && !lamp(t) && !knife(t))
            .filter(|t| {
                !(appliance(t)
                    && (has(CLEAN) || has(HEAT) || has(COOL))
                    && !words.iter().any(|w| w == "put" || w == "place"))
            });
        if has(SLICE) {
            let k = mentioned
                .iter()
                .find(|t| knife(t))
                .map(String::as_str)
                .or_else(|| ["knife", "butterknife"].into_iter().find(|t| in_scene(t)))
                .unwrap_or("knife");
            go(&mut out, k);
            act(&mut out, SubgoalAction::PickupObject, &[k]);
            go(&mut out, object);
            act(&mut out, SubgoalAction::SliceObject, &[object]);
            let drop = destination.unwrap_or("countertop");
            go(&mut out, drop);
            act(&mut out, SubgoalAction::PutObject, &[k, drop]);
        }
        go(&mut out, object);
        act(&mut out, SubgoalAction::PickupObject, &[object]);
        if has(CLEAN) {
            go(&mut out, "sinkbasin");
            act(&mut out, SubgoalAction::CleanObject, &[object]);
        }
        if has(HEAT) {
            go(&mut out, "microwave");
            act(&mut out, SubgoalAction::HeatObject, &[object]);
        }
        if has(COOL) {
            go(&mut out, "fridge");
            act(&mut out, SubgoalAction::CoolObject, &[object]);
        }
        let Some(destination) = destination else {
            return out;
        };
        // "a pencil in a mug on the desk": the middle type is a container.
        if movables.len() >= 3 && movables.last() == Some(&destination) {
            let container = movables[1];
            go(&mut out, container);
            act(&mut out, SubgoalAction::PutObject, &[object, container]);
            act(&mut out, SubgoalAction::PickupObject, &[container]);
            go(&mut out, destination);
            act(
                &mut out,
                SubgoalAction::PutObject,
                &[container, destination],
            );
            return out;
        }
        go(&mut out, destination);
        act(&mut out, SubgoalAction::PutObject, &[object, destination]);
        if has(TWO) {
            go(&mut out, object);
            act(&mut out, SubgoalAction::PickupObject, &[object]);
            go(&mut out, destination);
            act(&mut out, SubgoalAction::PutObject, &[object, destination]);
        }
        out
    }
}

/// The types a sentence names, in order of mention, without repeats.
fn mentioned_types(
    words: &[String],
    known: &dyn Fn(&str) -> bool,
    in_scene: &dyn Fn(&str) -> bool,
) -> Vec<String> {
    let mut found: Vec<String> = Vec::new();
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
                matched = Some((t.clone(), n));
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
                    matched = Some((t.to_string(), 1));
                }
            }
        }
        match matched {
            Some((t, n)) => {
                if !found.contains(&t) {
                    found.push(t);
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
        let subgoals = self.subgoals(&request.goal, &request.scene_types);
        if subgoals.is_empty() || request.max_candidates == 0 {
            return Ok(Vec::new());
        }
        Ok(vec![Proposal {
            text: format_plan(&subgoals),
            subgoals,
            score: 0.0,
        }])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
