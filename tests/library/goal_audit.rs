//! `docs/eval/goal-audit-valid-seen.tsv` and `goal-audit-held-out.tsv`, the goal misses
//! of `valid_seen` and of held-out `train` trajectories read by hand
//! (docs/evaluation.md): every row's class is one of the five, and (with `../shared`)
//! every row names a real trajectory of its split (held out by training, for the
//! second), one of its annotations' sentences, and the task goal the library reads from
//! that trajectory's label, so the audits cannot drift from the data they class.

use crate::common;

use std::collections::BTreeMap;
use std::path::PathBuf;

use roblm::alfred::dataset::is_held_out;
use roblm::alfred::goal::dataset_goal;
use roblm::alfred::Trajectory;

const CLASSES: [&str; 5] = ["readable", "ambiguous", "other-words", "unsaid", "garbled"];

struct Row {
    line: usize,
    trajectory: String,
    sentence: String,
    label: String,
    class: String,
}

/// The audit of `valid_seen`.
const VALID_SEEN: &str = "docs/eval/goal-audit-valid-seen.tsv";
/// The audit of the held-out `train` trajectories.
const HELD_OUT: &str = "docs/eval/goal-audit-held-out.tsv";

fn rows(file: &str) -> Vec<Row> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(file);
    let text = std::fs::read_to_string(&path).expect("the audit is in the repository");
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#') && !l.is_empty());
    let (_, header) = lines.next().expect("a header line");
    assert_eq!(header, "trajectory\tsentence\tlabel\tclass\tnote");
    lines
        .map(|(i, l)| {
            let fields: Vec<&str> = l.split('\t').collect();
            assert_eq!(fields.len(), 5, "line {}: {l:?}", i + 1);
            assert!(!fields[4].trim().is_empty(), "line {}: no note", i + 1);
            Row {
                line: i + 1,
                trajectory: fields[0].into(),
                sentence: fields[1].into(),
                label: fields[2].into(),
                class: fields[3].into(),
            }
        })
        .collect()
}

#[test]
fn every_audited_miss_has_a_class_and_appears_once() {
    for (file, at_least) in [(VALID_SEEN, 190), (HELD_OUT, 170)] {
        let rows = rows(file);
        assert!(rows.len() >= at_least, "{file}: {} rows", rows.len());
        let mut seen = BTreeMap::new();
        for row in &rows {
            assert!(
                CLASSES.contains(&row.class.as_str()),
                "{file}:{}: class {:?}",
                row.line,
                row.class
            );
            let key = (row.trajectory.clone(), row.sentence.clone());
            if let Some(first) = seen.insert(key, row.line) {
                panic!("{file}:{} repeats line {first}", row.line);
            }
        }
    }
}

#[test]
fn every_audited_miss_is_a_request_of_its_split_with_its_label() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    for (file, split) in [(VALID_SEEN, "valid_seen"), (HELD_OUT, "train")] {
        let split = shared.join("alfred/json_2.1.0").join(split);
        for row in rows(file) {
            let at = format!("{file}:{}", row.line);
            let path = split.join(&row.trajectory).join("traj_data.json");
            let trajectory =
                Trajectory::load(&path).unwrap_or_else(|e| panic!("{at}: {}: {e}", path.display()));
            if file == HELD_OUT {
                assert!(is_held_out(&path), "{at}: {} is trained on", row.trajectory);
            }
            assert!(
                trajectory
                    .requests()
                    .iter()
                    .any(|(sentence, _)| *sentence == row.sentence),
                "{at}: {:?} is no annotation of {}",
                row.sentence,
                row.trajectory
            );
            let task = trajectory
                .dataset_task()
                .unwrap_or_else(|| panic!("{at}: {} has no label", row.trajectory));
            let goal = dataset_goal(&task).unwrap_or_else(|e| panic!("{at}: {e}"));
            assert_eq!(goal.to_string(), row.label, "{at}");
        }
    }
}
