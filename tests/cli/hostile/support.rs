//! Running `roblm` on a hostile input the way a user would, and checking what it left.
//!
//! Every run gets a fresh working folder and a fresh `TMPDIR` (where Fast Downward's
//! `roblm-fd-*` folders go), a timeout after which it counts as hung, and its peak
//! memory from `wait4`. [`Run::assert_clean`] then checks that the temporary folder is
//! empty, that no process is left working in either folder, and that the working
//! folder holds only the files the test expects.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// A file of `tests/data/hostile/`.
pub fn data(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/hostile")
        .join(name)
        .display()
        .to_string()
}

/// A file of `tests/data/`.
pub fn test_data(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
        .display()
        .to_string()
}

/// The folders of one run: where it works and its `TMPDIR`.
pub struct Sandbox {
    pub work: tempfile::TempDir,
    pub tmp: tempfile::TempDir,
    /// Where fake planners live.
    bin: tempfile::TempDir,
    env: Vec<(String, String)>,
}

/// What a run did.
#[derive(Debug)]
pub struct Run {
    /// The exit code; `None` when a signal ended it.
    pub code: Option<i32>,
    /// The signal that ended it.
    pub signal: Option<i32>,
    pub stdout: String,
    pub stderr: String,
    /// Wall time from spawn to exit.
    pub wall: Duration,
    /// Peak resident memory in bytes.
    pub peak_bytes: u64,
}

/// The peak memory of `roblm --help`: what the binary takes before it reads anything
/// (with feature `lm` it links libtorch and starts at about 115 MB).
fn startup_bytes() -> u64 {
    static STARTUP: OnceLock<u64> = OnceLock::new();
    *STARTUP.get_or_init(|| {
        let run = Sandbox::new().run(&["--help"], secs(60));
        run.assert_code(0);
        run.peak_bytes
    })
}

impl Sandbox {
    pub fn new() -> Sandbox {
        Sandbox {
            work: tempfile::tempdir().expect("work folder"),
            tmp: tempfile::tempdir().expect("tmp folder"),
            bin: tempfile::tempdir().expect("bin folder"),
            env: Vec::new(),
        }
    }

    /// A path in the working folder.
    pub fn path(&self, name: &str) -> PathBuf {
        self.work.path().join(name)
    }

    /// Sets an environment variable for the runs.
    pub fn env(mut self, key: &str, value: impl Into<String>) -> Sandbox {
        self.env.push((key.into(), value.into()));
        self
    }

    fn command(&self, args: &[&str]) -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_roblm"));
        c.args(args)
            .current_dir(self.work.path())
            .env("TMPDIR", self.tmp.path())
            .env_remove("RUST_LOG")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        for (k, v) in &self.env {
            c.env(k, v);
        }
        c
    }

    /// Runs `roblm args`; fails the test when it runs past `timeout`.
    pub fn run(&self, args: &[&str], timeout: Duration) -> Run {
        self.run_with(args, timeout, |_| {})
    }

    /// Runs `roblm args` and calls `during(pid)` once it started (to signal it).
    pub fn run_with(&self, args: &[&str], timeout: Duration, during: impl FnOnce(i32)) -> Run {
        let start = Instant::now();
        // Reaped by `wait4` below, which also gives its peak memory.
        #[allow(clippy::zombie_processes)]
        let mut child = self.command(args).spawn().expect("roblm starts");
        let pid = child.id() as i32;
        let read = |mut r: Box<dyn Read + Send>| {
            std::thread::spawn(move || {
                let mut s = Vec::new();
                let _ = r.read_to_end(&mut s);
                String::from_utf8_lossy(&s).into_owned()
            })
        };
        let out = read(Box::new(child.stdout.take().expect("stdout")));
        let err = read(Box::new(child.stderr.take().expect("stderr")));
        during(pid);
        let (status, rusage) = loop {
            let mut status = 0;
            // SAFETY: wait4 writes an int and an rusage it is given; WNOHANG returns at once.
            let mut rusage: libc::rusage = unsafe { std::mem::zeroed() };
            let r = unsafe { libc::wait4(pid, &mut status, libc::WNOHANG, &mut rusage) };
            if r == pid {
                break (status, rusage);
            }
            if start.elapsed() > timeout {
                // SAFETY: kill takes plain integers.
                unsafe { libc::kill(pid, libc::SIGKILL) };
                panic!("roblm {args:?} still running after {timeout:?}: it hangs");
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let wall = start.elapsed();
        let (code, signal) = if libc::WIFEXITED(status) {
            (Some(libc::WEXITSTATUS(status)), None)
        } else {
            (None, Some(libc::WTERMSIG(status)))
        };
        let run = Run {
            code,
            signal,
            stdout: out.join().unwrap_or_default(),
            stderr: err.join().unwrap_or_default(),
            wall,
            // ru_maxrss is in kilobytes on Linux.
            peak_bytes: rusage.ru_maxrss as u64 * 1024,
        };
        assert_ne!(run.code, Some(101), "roblm panicked: {run:?}");
        assert_ne!(run.signal, Some(libc::SIGABRT), "roblm aborted: {run:?}");
        run
    }

    /// Asserts that nothing is left in `TMPDIR`, that no process works in either
    /// folder, and that the working folder holds exactly `expected` (sorted names).
    pub fn assert_clean(&self, expected: &[&str]) {
        let names = |dir: &Path| -> Vec<String> {
            let mut v: Vec<String> = std::fs::read_dir(dir)
                .map(|d| {
                    d.flatten()
                        .map(|e| e.file_name().to_string_lossy().into_owned())
                        .collect()
                })
                .unwrap_or_default();
            v.sort();
            v
        };
        // Killed processes may take a moment to be reaped by init.
        let mut procs = self.processes();
        for _ in 0..200 {
            if procs.is_empty() {
                break;
            }
            std::thread::sleep(Duration::from_millis(20));
            procs = self.processes();
        }
        assert!(procs.is_empty(), "processes left: {procs:?}");
        assert!(
            names(self.tmp.path()).is_empty(),
            "temporary files left: {:?}",
            names(self.tmp.path())
        );
        let mut want: Vec<String> = expected.iter().map(|s| s.to_string()).collect();
        want.sort();
        assert_eq!(names(self.work.path()), want, "files in the working folder");
    }

    /// Processes whose working folder lies in this sandbox.
    fn processes(&self) -> Vec<String> {
        let mut found = Vec::new();
        let Ok(entries) = std::fs::read_dir("/proc") else {
            return found;
        };
        for e in entries.flatten() {
            if let Ok(cwd) = std::fs::read_link(e.path().join("cwd")) {
                if cwd.starts_with(self.tmp.path()) || cwd.starts_with(self.work.path()) {
                    let cmd = std::fs::read_to_string(e.path().join("cmdline"))
                        .unwrap_or_default()
                        .replace('\0', " ");
                    found.push(format!("{}: {cmd}", e.file_name().to_string_lossy()));
                }
            }
        }
        found
    }

    /// Writes an executable shell script standing in for Fast Downward: it finds the
    /// value of `--plan-file` and runs `body` with it in `$plan`.
    pub fn fake_planner(&self, body: &str) -> String {
        let path = self.bin.path().join("fake-fast-downward");
        let script = format!(
            "#!/bin/sh\nplan=\"\"\nwhile [ $# -gt 0 ]; do\n  if [ \"$1\" = \"--plan-file\" ]; then plan=\"$2\"; fi\n  echo \"$1\" >> \"${{FAKE_ARGS:-/dev/null}}\"\n  shift\ndone\n{body}\n"
        );
        std::fs::write(&path, script).expect("write the fake planner");
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))
            .expect("make it executable");
        path.display().to_string()
    }
}

impl Run {
    /// Asserts the exit code, with the whole run in the message.
    /// The peak memory above the binary's own start-up footprint: what the run's
    /// input made it hold.
    pub fn grown_bytes(&self) -> u64 {
        self.peak_bytes.saturating_sub(startup_bytes())
    }

    pub fn assert_code(&self, code: i32) -> &Run {
        assert_eq!(self.code, Some(code), "{self:#?}");
        self
    }

    /// Asserts that stderr contains every one of `parts`.
    pub fn assert_stderr(&self, parts: &[&str]) -> &Run {
        for p in parts {
            assert!(
                self.stderr.contains(p),
                "stderr lacks {p:?}: {}",
                self.stderr
            );
        }
        self
    }

    /// Asserts the run ended within `limit * 1.2` plus 2 s for starting and stopping.
    pub fn assert_within(&self, limit: Duration) -> &Run {
        let bound = limit.mul_f64(1.2) + Duration::from_secs(2);
        assert!(
            self.wall <= bound,
            "ran {:?}, more than {bound:?}: {self:#?}",
            self.wall
        );
        self
    }
}

/// Fast Downward as the tests of the adapter find it (`None`, with a message, when it
/// is absent; under CI a missing planner fails).
pub fn real_fast_downward() -> Option<String> {
    match roblm::solver::fast_downward::Planner::discover() {
        Ok(p) => Some(p.driver.display().to_string()),
        Err(e) if std::env::var_os("CI").is_some() => {
            panic!("Fast Downward is required under CI: {e}")
        }
        Err(e) => {
            eprintln!("skipped: {e}");
            None
        }
    }
}

/// Seconds as a `Duration`.
pub fn secs(s: u64) -> Duration {
    Duration::from_secs(s)
}
