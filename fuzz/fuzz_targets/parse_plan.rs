//! Plan parser and writer on arbitrary input: no panic, and a parsed plan reads back
//! the same after writing.
#![no_main]

use libfuzzer_sys::fuzz_target;
use roblm::pddl;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match pddl::parse_plan(&text, "fuzz-plan") {
        Ok(plan) => {
            let again = pddl::parse_plan(&pddl::write_plan(&plan), "written").expect("written plan parses");
            assert_eq!(again, plan);
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
