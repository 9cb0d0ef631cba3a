//! Case 3: output files are written by one writer: regular files replaced whole, links
//! followed and kept, special files written through, nothing left behind, and no old
//! answer left where a failed run puts none.

use std::os::unix::fs::FileTypeExt;

use crate::hostile::support::{data, secs, Sandbox};

fn domains(path: &str) -> String {
    crate::common::domain_file(path).display().to_string()
}

fn solve_blocks(s: &Sandbox, plan_file: &str) -> crate::hostile::support::Run {
    s.run(
        &[
            "solve",
            &domains("blocksworld/domain.pddl"),
            &domains("blocksworld/p01.pddl"),
            "--plan-file",
            plan_file,
        ],
        secs(60),
    )
}

#[test]
fn case_03_a_symlinked_plan_file_is_written_through_and_kept() {
    let s = Sandbox::new();
    std::fs::write(s.path("real.plan"), "old").unwrap();
    std::os::unix::fs::symlink("real.plan", s.path("link.plan")).unwrap();
    solve_blocks(&s, "link.plan").assert_code(0);
    let meta = std::fs::symlink_metadata(s.path("link.plan")).unwrap();
    assert!(meta.file_type().is_symlink(), "the link was replaced");
    let text = std::fs::read_to_string(s.path("real.plan")).unwrap();
    assert!(text.ends_with("; cost = 6\n"), "{text}");
    s.assert_clean(&["link.plan", "real.plan"]);
}

#[test]
fn case_03_a_special_file_is_written_through_never_replaced() {
    let s = Sandbox::new();
    solve_blocks(&s, "/dev/null").assert_code(0);
    let meta = std::fs::metadata("/dev/null").unwrap();
    assert!(meta.file_type().is_char_device(), "/dev/null was replaced");
    // A FIFO too: the plan arrives through it.
    let fifo = s.path("plan.fifo");
    let c = std::ffi::CString::new(fifo.display().to_string()).unwrap();
    // SAFETY: mkfifo reads a NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    solve_blocks(&s, "plan.fifo").assert_code(0);
    assert!(reader.join().unwrap().ends_with("; cost = 6\n"));
    let meta = std::fs::symlink_metadata(&fifo).unwrap();
    assert!(meta.file_type().is_fifo(), "the FIFO was replaced");
    s.assert_clean(&["plan.fifo"]);
}

#[test]
fn case_03_two_outputs_with_one_stem_do_not_share_a_temporary_file() {
    let s = Sandbox::new();
    let (a, b) = std::thread::scope(|scope| {
        let a = scope.spawn(|| solve_blocks(&s, "x.plan"));
        let b = scope.spawn(|| solve_blocks(&s, "x.txt"));
        (a.join().unwrap(), b.join().unwrap())
    });
    a.assert_code(0);
    b.assert_code(0);
    for f in ["x.plan", "x.txt"] {
        let text = std::fs::read_to_string(s.path(f)).unwrap();
        assert!(text.ends_with("; cost = 6\n"), "{f}: {text}");
    }
    s.assert_clean(&["x.plan", "x.txt"]);
}

#[test]
fn case_03_a_failed_write_leaves_nothing_behind() {
    let s = Sandbox::new();
    std::fs::create_dir(s.path("folder")).unwrap();
    solve_blocks(&s, "folder")
        .assert_code(2)
        .assert_stderr(&["--plan-file folder", "is a folder"]);
    solve_blocks(&s, "missing/x.plan")
        .assert_code(2)
        .assert_stderr(&["--plan-file missing/x.plan"]);
    s.assert_clean(&["folder"]);
    assert_eq!(std::fs::read_dir(s.path("folder")).unwrap().count(), 0);
}

#[test]
fn case_03_a_failed_solve_leaves_no_older_plan_file() {
    let s = Sandbox::new();
    std::fs::write(s.path("answer.plan"), "(stale)\n; cost = 1\n").unwrap();
    let switch = crate::hostile::support::test_data("fast_downward/switch_domain.pddl");
    let both = crate::hostile::support::test_data("fast_downward/switch_both.pddl");
    s.run(
        &["solve", &switch, &both, "--plan-file", "answer.plan"],
        secs(60),
    )
    .assert_code(10);
    s.assert_clean(&[]);
    // Bad input too: the run has no answer, so none is left that looks like one.
    std::fs::write(s.path("answer.plan"), "(stale)\n").unwrap();
    s.run(
        &[
            "solve",
            &data("twice_action_domain.pddl"),
            &data("twice_problem.pddl"),
            "--plan-file",
            "answer.plan",
        ],
        secs(60),
    )
    .assert_code(2);
    s.assert_clean(&[]);
}

#[test]
fn case_03_a_plan_file_gets_the_usual_mode_not_the_temporary_files() {
    use std::os::unix::fs::PermissionsExt;
    let umask = std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("Umask:"))
                .and_then(|v| u32::from_str_radix(v.trim(), 8).ok())
        })
        .unwrap_or(0o022);
    let s = Sandbox::new();
    solve_blocks(&s, "x.plan").assert_code(0);
    let mode = std::fs::metadata(s.path("x.plan"))
        .unwrap()
        .permissions()
        .mode()
        & 0o777;
    assert_eq!(mode, 0o666 & !umask);
    s.assert_clean(&["x.plan"]);
}
