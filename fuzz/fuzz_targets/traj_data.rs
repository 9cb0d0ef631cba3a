//! ALFRED `traj_data.json` on arbitrary input: no panic in loading it, in reading its
//! expert plan and samples, or in parsing the object ids and locations it names; a
//! loaded trajectory has only finite coordinates within the bound.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use roblm::alfred::dataset::MAX_COORDINATE;
use roblm::alfred::ids::{alfred_name, pddl_name, GridPose, ObjectId};
use roblm::alfred::Trajectory;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let file = Path::new("split/task/trial/traj_data.json");
    let t = match Trajectory::from_json(&text, file) {
        Ok(t) => t,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let ok = |v: f64| v.is_finite() && v.abs() <= MAX_COORDINATE;
    let a = &t.scene.init_action;
    assert!(ok(a.x) && ok(a.y) && ok(a.z));
    for p in &t.scene.object_poses {
        assert!(ok(p.position.x) && ok(p.position.y) && ok(p.position.z));
        let _ = p.type_name();
    }
    match t.expert_subgoals(file) {
        Ok(subgoals) => {
            let text = roblm::subgoal::format_plan(&subgoals);
            let _ = roblm::subgoal::parse_plan(&text, &roblm::household::vocabulary());
        }
        Err(issue) => {
            let _ = issue.to_string();
        }
    }
    let _ = t.samples(file);
    for step in &t.plan.high_pddl {
        let _ = step.discrete_action.to_subgoal();
        let pa = &step.planner_action;
        for id in [&pa.object_id, &pa.receptacle_object_id, &pa.clean_object_id]
            .into_iter()
            .flatten()
        {
            if let Some(o) = ObjectId::parse(id) {
                assert!(o.position.iter().all(|&v| ok(v)));
                let _ = ObjectId::format(&o.type_name, o.position);
            }
            let _ = alfred_name(&pddl_name(id));
        }
        for c in [
            &pa.coordinate_object_id,
            &pa.coordinate_receptacle_object_id,
        ]
        .into_iter()
        .flatten()
        {
            if let Some(p) = c.position() {
                assert!(p.iter().all(|&v| ok(v)), "{p:?}");
            }
        }
        if let Some(g) = pa.location.as_deref().and_then(GridPose::parse) {
            let _ = (g.metres(), g.rotation_deg(), g.alfred());
        }
    }
});
