//! The compiler's rules on a kitchen written by hand: nearest or any instance, bindings
//! along the chain, no straight-back puts, closed receptacles, the next subgoal's place,
//! goals already true, and refusals.

use super::*;

/// A kitchen written by hand: two apples on the counter (a near and a far one), a
/// fridge (openable) and a plate (a receptacle object).
#[derive(Default)]
struct Kitchen {
    /// name -> (type, receptacle?, location, cost)
    instances: BTreeMap<String, (String, bool, String, u64)>,
    facts: BTreeSet<(String, Vec<String>)>,
}

impl Kitchen {
    fn new() -> Self {
        let mut k = Kitchen::default();
        for (name, t, rec, loc, cost) in [
            ("apple_near", "apple", false, "l1", 1),
            ("apple_far", "apple", false, "l2", 5),
            ("countertop_1", "countertop", true, "l1", 1),
            ("countertop_2", "countertop", true, "l2", 5),
            ("fridge_1", "fridge", true, "l3", 3),
            ("plate_1", "plate", false, "l1", 1),
        ] {
            k.instances
                .insert(name.into(), (t.into(), rec, loc.into(), cost));
        }
        k.set("atLocation", &["agent1", "l0"]);
        k.set("inReceptacle", &["apple_near", "countertop_1"]);
        k.set("inReceptacle", &["apple_far", "countertop_2"]);
        k.set("openable", &["fridge_1"]);
        k.set("isReceptacleObject", &["plate_1"]);
        k
    }

    fn set(&mut self, p: &str, args: &[&str]) {
        self.facts.insert((
            p.to_ascii_lowercase(),
            args.iter().map(|a| a.to_string()).collect(),
        ));
    }

    fn unset(&mut self, p: &str, args: &[&str]) {
        self.facts.remove(&(
            p.to_ascii_lowercase(),
            args.iter().map(|a| a.to_string()).collect(),
        ));
    }

    /// Picks `x` up from the receptacle `r` as the domain's step would.
    fn pick(&mut self, memory: &mut ChainMemory, x: &str, r: &str) {
        self.unset("inReceptacle", &[x, r]);
        self.set("holds", &["agent1", x]);
        let step = step("PickupObjectInReceptacle1", &["agent1", "l1", x, r]);
        memory.record(self, &[step], None);
    }

    fn of(&self, t: &str, receptacle: bool) -> Vec<String> {
        self.instances
            .iter()
            .filter(|(_, (ty, rec, _, _))| ty == t && *rec == receptacle)
            .map(|(n, _)| n.clone())
            .collect()
    }
}

impl HouseholdFacts for Kitchen {
    fn has_type(&self, t: &str) -> bool {
        self.instances.values().any(|(ty, ..)| ty == t)
    }
    fn objects(&self, t: &str) -> Vec<String> {
        self.of(t, false)
    }
    fn receptacle_objects(&self) -> Vec<String> {
        let mut out: Vec<String> = self
            .instances
            .iter()
            .filter(|(n, (_, rec, ..))| !rec && self.holds("isReceptacleObject", &[n.as_str()]))
            .map(|(n, _)| n.clone())
            .collect();
        out.sort();
        out
    }
    fn receptacles(&self, t: &str) -> Vec<String> {
        self.of(t, true)
    }
    fn type_of(&self, i: &str) -> Option<String> {
        self.instances.get(i).map(|(t, ..)| t.clone())
    }
    fn movable(&self, o: &str) -> bool {
        self.instances.get(o).is_some_and(|(_, rec, ..)| !rec)
    }
    fn holds(&self, p: &str, args: &[&str]) -> bool {
        self.facts.contains(&(
            p.to_ascii_lowercase(),
            args.iter().map(|a| a.to_string()).collect(),
        ))
    }
    fn agent(&self) -> Option<String> {
        Some("agent1".into())
    }
    fn held(&self) -> Vec<String> {
        self.facts
            .iter()
            .filter(|(p, _)| p == "holds")
            .map(|(_, a)| a[1].clone())
            .collect()
    }
    fn locations_of(&self, i: &str) -> Vec<String> {
        if self.held().iter().any(|h| h == i) {
            return Vec::new();
        }
        self.instances
            .get(i)
            .map(|(_, _, l, _)| l.clone())
            .into_iter()
            .collect()
    }
    fn cost_to(&self, i: &str) -> u64 {
        self.instances.get(i).map_or(u64::MAX, |(.., c)| *c)
    }
    fn declares(&self, p: &str) -> bool {
        p != "isToggled"
    }
}

fn step(action: &str, args: &[&str]) -> PlanStep {
    PlanStep {
        action: Name::new(action),
        args: args.iter().map(|a| Name::new(*a)).collect(),
        span: Span::default(),
    }
}

const NEAREST: Rules = Rules {
    choice: Choice::Nearest,
    closed_after_put: false,
};
const ANY: Rules = Rules {
    choice: Choice::Any,
    closed_after_put: true,
};

fn compile(
    k: &Kitchen,
    memory: &ChainMemory,
    rules: Rules,
    text: &str,
    next: Option<&str>,
) -> Result<CompiledSubgoal, CompileError> {
    let next = next.map(subgoal);
    compile_subgoal(k, memory, rules, &subgoal(text), next.as_ref())
}

/// `Verb(a,b)` as a subgoal.
fn subgoal(text: &str) -> Subgoal {
    let (verb, rest) = text.split_once('(').expect("Verb(args)");
    let args: Vec<&str> = rest.trim_end_matches(')').split(',').collect();
    Subgoal::new(verb, &args)
}

fn targets(goal: &CompiledSubgoal) -> Vec<String> {
    goal.options()
        .iter()
        .map(|o| format!("{}({})", o.predicate, o.args.join(",")))
        .collect()
}

#[test]
fn nearest_names_one_instance_and_any_names_them_all() {
    let k = Kitchen::new();
    let memory = ChainMemory::default();
    let near = compile(&k, &memory, NEAREST, "PickupObject(apple)", None).unwrap();
    assert_eq!(targets(&near), ["holds(agent1,apple_near)"]);
    assert_eq!(near.target(), Some("apple_near"));
    let any = compile(&k, &memory, ANY, "PickupObject(Apple)", None).unwrap();
    assert_eq!(
        targets(&any),
        ["holds(agent1,apple_far)", "holds(agent1,apple_near)"]
    );
    assert_eq!(any.target(), None, "a disjunction names no single target");
    assert!(matches!(any.condition, Condition::Or(ref v) if v.len() == 2));
}

#[test]
fn a_put_does_not_go_straight_back_and_binds_its_receptacle() {
    let mut k = Kitchen::new();
    let mut memory = ChainMemory::default();
    k.pick(&mut memory, "apple_near", "countertop_1");
    assert_eq!(
        memory.bindings().get("apple").map(String::as_str),
        Some("apple_near")
    );
    let put = compile(&k, &memory, NEAREST, "PutObject(apple,countertop)", None).unwrap();
    assert_eq!(targets(&put), ["inReceptacle(apple_near,countertop_2)"]);
    assert_eq!(put.receptacle(), Some("countertop_2"));
    // Carried out: the apple is placed, both instances bound.
    k.unset("holds", &["agent1", "apple_near"]);
    k.set("inReceptacle", &["apple_near", "countertop_2"]);
    let step = step(
        "PutObjectInReceptacle1",
        &["agent1", "l2", "appletype", "apple_near", "countertop_2"],
    );
    assert!(memory.record(&k, &[step], Some(&put)));
    assert_eq!(
        memory.bindings().get("countertop").map(String::as_str),
        Some("countertop_2")
    );
    // A new pickup takes the other apple, not the one just placed.
    let again = compile(&k, &memory, NEAREST, "PickupObject(apple)", None).unwrap();
    assert_eq!(again.target(), Some("apple_far"));
}

/// A compiled goal's conjuncts as text (`inReceptacle(a,b)`, `!opened(f)`).
fn conjuncts(goal: &CompiledSubgoal) -> Vec<String> {
    fn text(c: &Condition) -> String {
        match c {
            Condition::Atom(a) => {
                let args: Vec<String> = a.args.iter().map(|t| t.name().to_string()).collect();
                format!("{}({})", a.predicate, args.join(","))
            }
            Condition::Not(inner) => format!("!{}", text(inner)),
            other => format!("{other:?}"),
        }
    }
    match &goal.condition {
        Condition::And(all) => all.iter().map(text).collect(),
        one => vec![text(one)],
    }
}

#[test]
fn a_put_into_an_openable_receptacle_asks_it_closed_when_the_rules_say_so() {
    let mut k = Kitchen::new();
    let mut memory = ChainMemory::default();
    k.pick(&mut memory, "apple_far", "countertop_2");
    let open = compile(&k, &memory, NEAREST, "PutObject(apple,fridge)", None).unwrap();
    assert_eq!(
        conjuncts(&open),
        [
            "inReceptacle(apple_far,fridge_1)",
            "!inReceptacleObject(apple_far,plate_1)"
        ]
    );
    let closed = compile(&k, &memory, ANY, "PutObject(apple,fridge)", None).unwrap();
    assert_eq!(
        conjuncts(&closed),
        [
            "inReceptacle(apple_far,fridge_1)",
            "!inReceptacleObject(apple_far,plate_1)",
            "!opened(fridge_1)"
        ]
    );
    // No receptacle of the type: a receptacle object (the plate) takes it.
    let plate = compile(&k, &memory, NEAREST, "PutObject(apple,plate)", None).unwrap();
    assert_eq!(targets(&plate), ["inReceptacleObject(apple_far,plate_1)"]);
}

#[test]
fn a_put_into_a_receptacle_means_directly_in_it_not_in_a_bowl_there() {
    let mut k = Kitchen::new();
    let mut memory = ChainMemory::default();
    // The plate stands on the far counter; the domain's put into it would also make the
    // apple `inReceptacle` that counter.
    k.set("inReceptacle", &["plate_1", "countertop_2"]);
    k.pick(&mut memory, "apple_near", "countertop_1");
    let put = compile(&k, &memory, NEAREST, "PutObject(apple,countertop)", None).unwrap();
    assert_eq!(
        conjuncts(&put),
        [
            "inReceptacle(apple_near,countertop_2)",
            "!inReceptacleObject(apple_near,plate_1)"
        ]
    );
    // A receptacle object the apple was in before (the domain never deletes the fact)
    // is not refused: that goal could never hold again.
    k.set("inReceptacleObject", &["apple_near", "plate_1"]);
    let again = compile(&k, &memory, NEAREST, "PutObject(apple,countertop)", None).unwrap();
    assert_eq!(conjuncts(&again), ["inReceptacle(apple_near,countertop_2)"]);
    // A put into the plate itself asks for nothing more.
    k.unset("inReceptacleObject", &["apple_near", "plate_1"]);
    let into = compile(&k, &memory, NEAREST, "PutObject(apple,plate)", None).unwrap();
    assert_eq!(conjuncts(&into), ["inReceptacleObject(apple_near,plate_1)"]);
}

#[test]
fn going_somewhere_prefers_where_the_next_subgoal_acts() {
    let k = Kitchen::new();
    let memory = ChainMemory::default();
    let plain = compile(&k, &memory, NEAREST, "GotoLocation(countertop)", None).unwrap();
    assert_eq!(targets(&plain), ["atLocation(agent1,l1)"]);
    let mut far = Kitchen::new();
    far.unset("inReceptacle", &["apple_near", "countertop_1"]);
    far.instances.remove("apple_near");
    let towards = compile(
        &far,
        &memory,
        NEAREST,
        "GotoLocation(countertop)",
        Some("PickupObject(apple)"),
    )
    .unwrap();
    assert_eq!(targets(&towards), ["atLocation(agent1,l2)"]);
    assert_eq!(towards.target(), Some("countertop_2"));
}

#[test]
fn a_goal_already_true_is_no_candidate() {
    let mut k = Kitchen::new();
    k.set("isHot", &["apple_near"]);
    let memory = ChainMemory::default();
    let heat = compile(&k, &memory, NEAREST, "HeatObject(apple)", None).unwrap();
    assert_eq!(targets(&heat), ["isHot(apple_far)"]);
    // A sliced apple that was bound is the one picked up again (its slice).
    let mut memory = ChainMemory::default();
    k.set("isSliced", &["apple_far"]);
    k.set("sliceable", &["apple_far"]);
    let slice = step("SliceObject", &["agent1", "l2", "apple_far", "knife_1"]);
    memory.record(&k, &[slice], None);
    let pick = compile(&k, &memory, NEAREST, "PickupObject(applesliced)", None).unwrap();
    assert_eq!(pick.target(), Some("apple_far"));
}

#[test]
fn refusals_say_what_is_missing() {
    let k = Kitchen::new();
    let memory = ChainMemory::default();
    let refuse = |text: &str| {
        compile(&k, &memory, ANY, text, None)
            .unwrap_err()
            .to_string()
    };
    assert_eq!(refuse("PickupObject(sofa)"), "no sofa in this scene");
    assert_eq!(
        refuse("PickupObject(fridge)"),
        "no movable object of type fridge in this scene"
    );
    assert_eq!(
        refuse("SliceObject(apple)"),
        "no sliceable object of type apple in this scene"
    );
    assert_eq!(refuse("Juggle(apple)"), "`Juggle` is not a household verb");
    assert_eq!(
        refuse("PutObject(apple)"),
        "PutObject takes 2 argument(s), found 1"
    );
    let mut lamp = Kitchen::new();
    lamp.set("toggleable", &["apple_near"]);
    let undeclared = compile(&lamp, &memory, ANY, "ToggleObject(apple)", None);
    assert_eq!(
        undeclared.unwrap_err(),
        CompileError::Undeclared("isToggled".into())
    );
}
