//! Fast Downward's files on arbitrary input, split at the first NUL byte: the part
//! before is a plan file (`sas_plan`), the part after its log. No panic in reading the
//! plan, its cost line, the statistics or the error message.
#![no_main]

use libfuzzer_sys::fuzz_target;
use roblm::search::Stats;
use roblm::solver::fast_downward::output::{error_message, read_stats};
use roblm::solver::fast_downward::plan_file::PlanFile;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let (plan, log) = text.split_once('\0').unwrap_or((&text, ""));
    match PlanFile::parse(plan, "sas_plan") {
        Ok(p) => {
            for s in &p.steps {
                let _ = s.to_string();
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
    let mut stats = Stats::default();
    read_stats(log, &mut stats);
    let _ = error_message(log, plan, 20);
});
