//! Domain and problem parser, semantic checks and writer on arbitrary input.
//!
//! The input is split at the first NUL byte: the domain before, the problem after.
//! Nothing may panic; whatever parses must read back the same after writing.
#![no_main]

use libfuzzer_sys::fuzz_target;
use roblm::pddl;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let (domain_text, problem_text) = text.split_once('\0').unwrap_or((&text, ""));
    let domain = pddl::parse_domain(domain_text, "fuzz-domain");
    let problem = pddl::parse_problem(problem_text, "fuzz-problem");
    if let Ok(d) = &domain {
        let _ = pddl::check::check_domain(d);
        let again = pddl::parse_domain(&pddl::write_domain(d), "written").expect("written domain parses");
        assert_eq!(&again, d);
    }
    if let Ok(p) = &problem {
        let again = pddl::parse_problem(&pddl::write_problem(p), "written").expect("written problem parses");
        assert_eq!(&again, p);
    }
    if let (Ok(d), Ok(p)) = (&domain, &problem) {
        let _ = pddl::check::check_problem(d, p);
    }
    // Error messages must render for any input.
    if let Err(e) = domain {
        let _ = e.to_string();
    }
});
