//! The household domain and PDDL problems over a [`World`]: objects, the initial state
//! (static facts, the current [`State`], grid distances), a goal, and the task goals of
//! the seven ALFRED task types.
//!
//! Task goals follow ALFRED's meaning and are ground disjunctions over the instances of
//! the scene, leaving out the combinations already true in the initial state (an apple
//! that starts on the counter does not achieve "put an apple on the counter"):
//!
//! | task type | goal (every type but the first: and all receptacles closed) |
//! |---|---|
//! | `look_at_obj_in_light` | holds an O, stands at the location of a toggled T |
//! | `pick_and_place_simple` | an O in an R |
//! | `pick_clean/heat/cool_then_place_in_recep` | an O in an R, clean / hot / cool |
//! | `pick_two_obj_and_place` | two different O in the same R |
//! | `pick_and_place_with_movable_recep` | an O in an M (`inReceptacleObject`), that M in an R |
//!
//! With `object_sliced` the placed O must also be sliced. An R that is a movable
//! receptacle type (`Plate`) is reached through `inReceptacleObject`.

use std::sync::OnceLock;

use super::dataset::TaskType;
use super::facts::{Fact, State};
use super::world::{type_object_name, World, AGENT};
use super::Error;
use crate::pddl::ast::{
    Condition, Domain, FunctionTerm, InitElement, Metric, MetricDirection, Name, NumericExpr,
    Problem, Span, Term, Type, TypedName,
};

/// The household domain's PDDL text (shipped in the crate).
pub fn domain_text() -> &'static str {
    include_str!("../../domains/household/domain.pddl")
}

/// Type objects the domain declares as constants.
pub const DOMAIN_CONSTANTS: [&str; 5] = [
    "SinkBasinType",
    "MicrowaveType",
    "FridgeType",
    "KnifeType",
    "ButterKnifeType",
];

/// The household domain, parsed once.
pub fn domain() -> Result<Domain, Error> {
    static DOMAIN: OnceLock<Result<Domain, String>> = OnceLock::new();
    DOMAIN
        .get_or_init(|| {
            crate::pddl::parse_domain(domain_text(), "domains/household/domain.pddl")
                .map_err(|e| e.to_string())
        })
        .clone()
        .map_err(Error::Domain)
}

fn typed(name: &str, ty: &str) -> TypedName {
    TypedName {
        name: Name::new(name),
        ty: Type::Named(Name::new(ty)),
        span: Span::default(),
    }
}

/// A ground atom as a condition.
pub fn atom<S: AsRef<str>>(predicate: &str, args: impl IntoIterator<Item = S>) -> Condition {
    Condition::Atom(Fact::new(predicate, args).to_atom())
}

/// `(forall (?re - receptacle) (not (opened ?re)))`.
pub fn all_closed() -> Condition {
    Condition::Forall(
        vec![TypedName {
            name: Name::new("re"),
            ty: Type::Named(Name::new("receptacle")),
            span: Span::default(),
        }],
        Box::new(Condition::Not(Box::new(Condition::Atom(
            crate::pddl::ast::Atom {
                predicate: Name::new("opened"),
                args: vec![Term::Var(Name::new("re"))],
                span: Span::default(),
            },
        )))),
    )
}

/// A problem of `world` from `state` to `goal`, minimising `totalCost`.
pub fn problem(world: &World, state: &State, goal: Condition, name: &str) -> Problem {
    let mut objects = vec![typed(AGENT, "agent")];
    for l in 0..world.locations.len() {
        objects.push(typed(&world.location_name(l), "location"));
    }
    for r in &world.receptacles {
        objects.push(typed(&r.name, "receptacle"));
    }
    for o in &world.objects {
        objects.push(typed(&o.name, "object"));
    }
    let (mut otypes, mut rtypes) = world.type_sets();
    for t in [
        &world.params.object_target,
        &world.params.toggle_target,
        &world.params.mrecep_target,
    ] {
        if !t.is_empty() {
            otypes.insert(t.clone());
        }
    }
    if !world.params.parent_target.is_empty() {
        rtypes.insert(world.params.parent_target.clone());
    }
    let is_constant = |t: &str| {
        DOMAIN_CONSTANTS
            .iter()
            .any(|c| c.eq_ignore_ascii_case(&type_object_name(t)))
    };
    let mut declared = std::collections::HashSet::new();
    for t in otypes.iter().filter(|t| !is_constant(t)) {
        if declared.insert(t.to_ascii_lowercase()) {
            objects.push(typed(&type_object_name(t), "otype"));
        }
    }
    for t in rtypes.iter().filter(|t| !is_constant(t)) {
        if declared.insert(t.to_ascii_lowercase()) {
            objects.push(typed(&type_object_name(t), "rtype"));
        }
    }

    let mut init: Vec<InitElement> = Vec::new();
    let total_cost = || FunctionTerm {
        function: Name::new("totalCost"),
        args: Vec::new(),
        span: Span::default(),
    };
    init.push(InitElement::FunctionValue(total_cost(), 0.0));
    for f in world.static_facts().iter().chain(state.iter()) {
        init.push(InitElement::Atom(f.to_atom()));
    }
    let names: Vec<String> = (0..world.locations.len())
        .map(|l| world.location_name(l))
        .collect();
    for (a, row) in world.distances.iter().enumerate() {
        for (b, d) in row.iter().enumerate() {
            init.push(InitElement::FunctionValue(
                FunctionTerm {
                    function: Name::new("distance"),
                    args: vec![
                        Term::Const(Name::new(names[a].as_str())),
                        Term::Const(Name::new(names[b].as_str())),
                    ],
                    span: Span::default(),
                },
                *d as f64,
            ));
        }
    }
    Problem {
        name: Name::new(name),
        domain: Name::new("put_task"),
        requirements: Vec::new(),
        objects,
        init,
        goal,
        metric: Some(Metric {
            direction: MetricDirection::Minimize,
            expr: NumericExpr::Function(total_cost()),
        }),
    }
}

/// The problem of reaching the task goal from `state`.
pub fn task_problem(world: &World, state: &State) -> Problem {
    problem(world, state, task_goal(world), &problem_name(world))
}

/// Which instances can take a role of the task (the moved object, the lamp...).
type Role = dyn Fn(&super::world::Instance) -> bool;

/// [`task_problem`], or why the trajectory states no task its scene can have: a scene
/// without objects, an empty `pddl_params` target, a target with no instance of the
/// right kind, or no goal combination left (every one already holds at the start).
/// Without these checks the goal is an empty disjunction, `(:goal (or))`, which no
/// plan reaches.
pub fn checked_task_problem(world: &World, state: &State) -> Result<Problem, Error> {
    let field = |field: &str, message: String| Error::Json {
        file: world.file.clone(),
        field: field.into(),
        message,
    };
    if world.objects.iter().all(|o| !o.movable) {
        return Err(field(
            "scene.object_poses",
            "the scene has no movable objects".into(),
        ));
    }
    let p = &world.params;
    let look = world.task_type == TaskType::LookAtObjInLight;
    let mut needed: Vec<(&str, &str, &Role)> =
        vec![("pddl_params.object_target", &p.object_target, &|o| {
            o.movable
        })];
    if look {
        needed.push(("pddl_params.toggle_target", &p.toggle_target, &|o| {
            o.toggleable
        }));
    } else {
        needed.push(("pddl_params.parent_target", &p.parent_target, &|_| true));
    }
    if world.task_type == TaskType::PickAndPlaceWithMovableRecep {
        needed.push(("pddl_params.mrecep_target", &p.mrecep_target, &|o| {
            o.movable
        }));
    }
    for (name, value, fits) in needed {
        if value.trim().is_empty() {
            return Err(field(name, "is empty".into()));
        }
        let found = world
            .objects
            .iter()
            .chain(&world.receptacles)
            .any(|o| o.type_name.eq_ignore_ascii_case(value) && fits(o));
        if !found {
            return Err(field(
                name,
                format!("no instance of `{value}` in the scene can take this role"),
            ));
        }
    }
    let goal = task_goal(world);
    let alternatives = match &goal {
        Condition::And(parts) => parts.last(),
        other => Some(other),
    };
    if matches!(alternatives, Some(Condition::Or(v)) if v.is_empty()) {
        return Err(field(
            "pddl_params",
            "every combination of the task's instances already holds at the start: no task is left"
                .into(),
        ));
    }
    Ok(problem(world, state, goal, &problem_name(world)))
}

/// A problem name from the trajectory's folders (`trial_T2019..._pick_and_place...`).
pub fn problem_name(world: &World) -> String {
    let trial = world
        .file
        .parent()
        .and_then(|p| p.file_name())
        .and_then(|n| n.to_str())
        .unwrap_or("trajectory");
    let clean: String = trial
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("alfred_{}_{}", world.task_type, clean)
}

/// Object and receptacle instances of a type: `(pddl name, is object)`.
fn instances<'a>(
    world: &'a World,
    type_name: &'a str,
) -> impl Iterator<Item = (&'a str, bool)> + 'a {
    world
        .receptacles
        .iter()
        .map(|r| (r, false))
        .chain(world.objects.iter().map(|o| (o, true)))
        .filter(move |(i, _)| i.type_name.eq_ignore_ascii_case(type_name))
        .map(|(i, obj)| (i.name.as_str(), obj))
}

/// `o` is in or on `r` (an object receptacle goes through `inReceptacleObject`).
fn placed_in(o: &str, r: &str, r_is_object: bool) -> Fact {
    if r_is_object {
        Fact::new("inReceptacleObject", [o, r])
    } else {
        Fact::new("inReceptacle", [o, r])
    }
}

/// The task goal of the world's task type and parameters.
pub fn task_goal(world: &World) -> Condition {
    let p = &world.params;
    let init = world.initial_state();
    let objects: Vec<&str> = world
        .objects
        .iter()
        .filter(|o| o.movable && o.type_name.eq_ignore_ascii_case(&p.object_target))
        .map(|o| o.name.as_str())
        .collect();
    let parents: Vec<(&str, bool)> = instances(world, &p.parent_target).collect();
    let extra = |o: &str| -> Vec<Fact> {
        let mut v = Vec::new();
        match world.task_type {
            TaskType::PickCleanThenPlaceInRecep => v.push(Fact::new("isClean", [o])),
            TaskType::PickHeatThenPlaceInRecep => v.push(Fact::new("isHot", [o])),
            TaskType::PickCoolThenPlaceInRecep => v.push(Fact::new("isCool", [o])),
            _ => {}
        }
        if p.object_sliced {
            v.push(Fact::new("isSliced", [o]));
        }
        v
    };
    let mut disjuncts: Vec<Vec<Fact>> = Vec::new();
    match world.task_type {
        TaskType::LookAtObjInLight => {
            let lamps: Vec<&super::world::Instance> = world
                .objects
                .iter()
                .filter(|o| o.toggleable && o.type_name.eq_ignore_ascii_case(&p.toggle_target))
                .collect();
            for o in &objects {
                for t in &lamps {
                    let mut c = vec![
                        Fact::new("holds", [AGENT, o]),
                        Fact::new("isToggled", [&t.name]),
                        Fact::new("atLocation", [AGENT, &world.location_name(t.location)]),
                    ];
                    c.extend(extra(o));
                    disjuncts.push(c);
                }
            }
        }
        TaskType::PickTwoObjAndPlace => {
            for (r, r_obj) in &parents {
                for (i, a) in objects.iter().enumerate() {
                    for b in &objects[i + 1..] {
                        if a == r || b == r {
                            continue;
                        }
                        let mut c = vec![placed_in(a, r, *r_obj), placed_in(b, r, *r_obj)];
                        c.extend(extra(a));
                        c.extend(extra(b));
                        disjuncts.push(c);
                    }
                }
            }
        }
        TaskType::PickAndPlaceWithMovableRecep => {
            let movers: Vec<&str> = world
                .objects
                .iter()
                .filter(|m| m.movable && m.type_name.eq_ignore_ascii_case(&p.mrecep_target))
                .map(|m| m.name.as_str())
                .collect();
            for o in &objects {
                for m in &movers {
                    if o == m {
                        continue;
                    }
                    for (r, r_obj) in &parents {
                        let mut c = vec![
                            Fact::new("inReceptacleObject", [*o, *m]),
                            placed_in(m, r, *r_obj),
                        ];
                        c.extend(extra(o));
                        disjuncts.push(c);
                    }
                }
            }
        }
        _ => {
            for o in &objects {
                for (r, r_obj) in &parents {
                    if o == r {
                        continue;
                    }
                    let mut c = vec![placed_in(o, r, *r_obj)];
                    c.extend(extra(o));
                    disjuncts.push(c);
                }
            }
        }
    }
    disjuncts.retain(|c| !c.iter().all(|f| init.contains(f)));
    let alternatives = Condition::Or(
        disjuncts
            .into_iter()
            .map(|c| Condition::And(c.iter().map(|f| Condition::Atom(f.to_atom())).collect()))
            .collect(),
    );
    if world.task_type == TaskType::LookAtObjInLight {
        alternatives
    } else {
        Condition::And(vec![all_closed(), alternatives])
    }
}
