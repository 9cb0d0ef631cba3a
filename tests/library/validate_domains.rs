//! The validator on the project's own classic domains: the shipped plans are valid with
//! the right cost, and broken plans are rejected with the right reason.

use crate::common;

use roblm::pddl::{parse_domain_file, parse_plan, parse_plan_file, parse_problem_file};
use roblm::validate::{Report, Validator};

fn validator(domain: &str, problem: &str) -> Validator {
    let d = parse_domain_file(common::domain_file(&format!("{domain}/domain.pddl"))).unwrap();
    let p = parse_problem_file(common::domain_file(&format!("{domain}/{problem}.pddl"))).unwrap();
    Validator::new(&d, &p).unwrap()
}

fn shipped(domain: &str, problem: &str) -> Report {
    let plan = parse_plan_file(common::domain_file(&format!("{domain}/{problem}.plan"))).unwrap();
    validator(domain, problem).validate(&plan)
}

fn check(domain: &str, problem: &str, plan: &str) -> String {
    let plan = parse_plan(plan, "plan").unwrap();
    validator(domain, problem).validate(&plan).to_string()
}

#[test]
fn shipped_plans_are_valid_with_their_costs() {
    let expected = [
        ("blocksworld", "p01", 6.0),
        ("blocksworld", "p02", 8.0),
        ("blocksworld", "p03", 10.0),
        ("gripper", "p01", 5.0),
        ("gripper", "p02", 11.0),
        ("logistics-costs", "p01", 53.0),
        ("logistics-costs", "p02", 92.0),
        ("briefcase", "p01", 7.0),
        ("briefcase", "p02", 4.0),
        ("warehouse", "p01", 10.0),
        ("warehouse", "p02", 23.0),
        ("warehouse", "p03", 20.0),
    ];
    for (domain, problem, cost) in expected {
        let report = shipped(domain, problem);
        assert_eq!(report.cost(), Some(cost), "{domain}/{problem}: {report}");
    }
}

#[test]
fn blocksworld_names_the_false_precondition() {
    let plan = "(unstack c a)\n(putdown c)\n(pickup a)\n(pickup b)\n";
    assert_eq!(
        check("blocksworld", "p01", plan),
        "invalid: step 4 (pickup b): precondition (arm-empty) is false"
    );
    // Case-insensitive names, comments and a cost line are fine.
    let plan = "; found by hand\n(UNSTACK C A)\n(PutDown c)\n(pickup B) ; b next\n\
                (stack b c)\n(pickup a)\n(stack a b)\n; cost = 6 (unit cost)\n";
    assert_eq!(check("blocksworld", "p01", plan), "valid, cost 6");
    assert_eq!(
        check("blocksworld", "p01", "(unstack c a)\n(putdown c)\n"),
        "invalid: goal not reached: (on a b) is false"
    );
}

#[test]
fn plan_errors_are_invalid_plans() {
    assert_eq!(
        check("gripper", "p01", "(pick ball1 rooma)\n"),
        "invalid: step 1 (pick ball1 rooma): `pick` takes 3 arguments, got 2"
    );
    assert_eq!(
        check("gripper", "p01", "(move rooma roomc)\n"),
        "invalid: step 1 (move rooma roomc): unknown object `roomc`"
    );
    assert_eq!(
        check("gripper", "p01", "(teleport ball1)\n"),
        "invalid: step 1 (teleport ball1): unknown action `teleport`"
    );
    assert_eq!(
        check("gripper", "p01", "(pick rooma ball1 left)\n"),
        "invalid: step 1 (pick rooma ball1 left): `rooma` is not of type ball (parameter ?b)"
    );
    // A gripper holds one ball.
    assert_eq!(
        check(
            "gripper",
            "p01",
            "(pick ball1 rooma left)\n(pick ball2 rooma left)\n"
        ),
        "invalid: step 2 (pick ball2 rooma left): precondition (free left) is false"
    );
}

#[test]
fn costs_come_from_the_fluents() {
    // Flying costs twice the distance: a detour by air shows in the cost.
    let plan = "(load-truck pk t1 l1)\n(drive t1 l1 a1 c1)\n(unload pk t1 a1)\n\
                (load-airplane pk plane a1)\n(fly plane a1 a2)\n(fly plane a2 a1)\n\
                (fly plane a1 a2)\n(unload pk plane a2)\n(load-truck pk t2 a2)\n\
                (drive t2 a2 l2 c2)\n(unload pk t2 l2)\n";
    assert_eq!(check("logistics-costs", "p01", plan), "valid, cost 133");
    // Equality in a precondition.
    assert_eq!(
        check("logistics-costs", "p01", "(fly plane a1 a1)\n"),
        "invalid: step 1 (fly plane a1 a1): precondition (not (= a1 a1)) is false"
    );
    // A truck cannot leave its city; `a2` is an airport, a location too.
    assert_eq!(
        check("logistics-costs", "p01", "(drive t1 l1 a2 c1)\n"),
        "invalid: step 1 (drive t1 l1 a2 c1): precondition (in-city a2 c1) is false"
    );
    // An airplane cannot land in a town.
    assert_eq!(
        check("logistics-costs", "p01", "(fly plane a1 l2)\n"),
        "invalid: step 1 (fly plane a1 l2): `l2` is not of type airport (parameter ?to)"
    );
}

#[test]
fn briefcase_moves_its_contents_and_derives_delivery() {
    // Forgetting to take the document out: it rides home again, undelivered.
    let plan = "(put-in doc home)\n(put-in book home)\n(move home office)\n\
                (move office shop)\n(take-out book)\n(move shop home)\n";
    assert_eq!(
        check("briefcase", "p01", plan),
        "invalid: goal not reached: (all-delivered) is false"
    );
    let v = validator("briefcase", "p01");
    let world = v.world();
    let end = world
        .run(world.initial_state(), &parse_plan(plan, "plan").unwrap())
        .unwrap();
    let doc_home = roblm::pddl::parse_problem(
        "(define (problem q) (:domain briefcase) (:goal (and (at doc home) (in doc) \
         (not (delivered doc)) (delivered book))))",
        "q",
    )
    .unwrap()
    .goal;
    assert!(world.check(&end, &doc_home).unwrap());
    // An object left outside does not travel.
    let plan = "(put-in book home)\n(move home office)\n(put-in doc office)\n";
    assert_eq!(
        check("briefcase", "p01", plan),
        "invalid: step 3 (put-in doc office): precondition (at doc office) is false"
    );
    // Moving needs two different places (`home` is a domain constant).
    assert_eq!(
        check("briefcase", "p01", "(move home home)\n"),
        "invalid: step 1 (move home home): precondition (not (= home home)) is false"
    );
}

#[test]
fn conditional_effects_read_the_state_before_the_step() {
    let d = parse_domain_file(common::data("validate/swap_domain.pddl")).unwrap();
    let p = parse_problem_file(common::data("validate/swap_problem.pddl")).unwrap();
    let v = Validator::new(&d, &p).unwrap();
    // One swap exchanges r1 and r2; reading effects one after the other would copy.
    let swap = parse_plan("(swap r1 r2)\n", "plan").unwrap();
    assert_eq!(v.validate(&swap).to_string(), "valid, cost 1");
    // Swapping equal values keeps them: the adds win over the deletes.
    let same = parse_plan("(swap r1 r2)\n(swap r1 r3)\n", "plan").unwrap();
    assert_eq!(v.validate(&same).to_string(), "valid, cost 2");
    let twice = parse_plan("(swap r1 r2)\n(swap r2 r1)\n", "plan").unwrap();
    assert_eq!(
        v.validate(&twice).to_string(),
        "invalid: goal not reached: (holds r1 two) is false"
    );
}
