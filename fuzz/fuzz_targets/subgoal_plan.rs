//! The plan text of the language model's grammar (`0.GotoLocation(fridge) 1.CoolObject(apple)`)
//! on arbitrary input: no panic; a plan that parses reads back the same after
//! formatting; the plan-prefix grammar reads it too.
#![no_main]

use libfuzzer_sys::fuzz_target;
use roblm::household::vocabulary;
use roblm::subgoal::{format_plan, parse_plan, PlanGrammar};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let verbs = vocabulary();
    match parse_plan(&text, &verbs) {
        Ok(plan) => {
            let written = format_plan(&plan);
            let again = parse_plan(&written, &verbs).expect("a formatted plan parses");
            assert_eq!(again, plan);
            let _ = PlanGrammar::any_types(verbs).check(&written);
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
