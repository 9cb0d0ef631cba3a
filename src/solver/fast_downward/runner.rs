//! Running the planner as a child process: in its own process group, with its output in
//! files, watched until it exits, a deadline passes or the caller cancels.
//!
//! Fast Downward's driver starts the translator and the search as children of its own,
//! so stopping it means stopping the whole group: [`ChildGuard`] sends `SIGKILL` to the
//! group when the run is abandoned for any reason (deadline, cancellation, an error or
//! a panic on our side), and always reaps the driver.

use std::ffi::OsString;
use std::fs::File;
use std::path::Path;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use super::discovery::Planner;
use super::FdError;
use crate::search::CancelToken;

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// The driver exited with this status.
    Exited(i32),
    /// The driver was killed by this signal (not by us).
    Signalled(i32),
    /// Our deadline passed; the process group was killed.
    DeadlinePassed,
    /// The caller cancelled; the process group was killed.
    Cancelled,
}

/// A finished run: how it ended and what it printed.
#[derive(Debug, Clone)]
pub struct Finished {
    /// How it ended.
    pub ended: Ended,
    /// Its standard output.
    pub stdout: String,
    /// Its standard error.
    pub stderr: String,
}

/// How long to wait for a killed process group to go before calling it stuck.
const REAP_TIMEOUT: Duration = Duration::from_secs(5);
/// The longest pause between two looks at the child, the deadline and the token.
const MAX_POLL: Duration = Duration::from_millis(10);

/// Runs the planner with `args` in `dir` until it exits, `deadline` passes or `cancel`
/// is set. Output goes to `stdout.log` and `stderr.log` in `dir`.
pub fn run(
    planner: &Planner,
    args: &[OsString],
    dir: &Path,
    deadline: Option<Instant>,
    cancel: Option<&CancelToken>,
) -> Result<Finished, FdError> {
    let io = |what: &str| {
        let what = what.to_string();
        move |source| FdError::Io { what, source }
    };
    let stdout_path = dir.join("stdout.log");
    let stderr_path = dir.join("stderr.log");
    let stdout = File::create(&stdout_path).map_err(io("creating stdout.log"))?;
    let stderr = File::create(&stderr_path).map_err(io("creating stderr.log"))?;
    let mut command = Command::new(&planner.program);
    command
        .args(&planner.prefix_args)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr);
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        command.process_group(0);
    }
    log::debug!("running {:?}", command);
    let child = command.spawn().map_err(|source| FdError::Spawn {
        program: planner.program.display().to_string(),
        source,
    })?;
    let mut guard = ChildGuard::new(child);
    let ended = guard.watch(deadline, cancel)?;
    let read = |path: &Path| {
        std::fs::read(path)
            .map(|b| String::from_utf8_lossy(&b).into_owned())
            .unwrap_or_default()
    };
    Ok(Finished {
        ended,
        stdout: read(&stdout_path),
        stderr: read(&stderr_path),
    })
}

/// Owns the running driver; kills its process group unless it was reaped normally.
pub struct ChildGuard {
    child: Child,
    reaped: bool,
}

impl ChildGuard {
    /// Takes charge of a child started in its own process group.
    pub fn new(child: Child) -> ChildGuard {
        ChildGuard {
            child,
            reaped: false,
        }
    }

    /// Waits for the child, the deadline or the token, whichever comes first.
    pub fn watch(
        &mut self,
        deadline: Option<Instant>,
        cancel: Option<&CancelToken>,
    ) -> Result<Ended, FdError> {
        let mut pause = Duration::from_micros(500);
        loop {
            if let Some(status) = self.try_wait()? {
                return Ok(ended_by(status));
            }
            if cancel.is_some_and(CancelToken::is_cancelled) {
                self.kill()?;
                return Ok(Ended::Cancelled);
            }
            let now = Instant::now();
            if deadline.is_some_and(|d| now >= d) {
                self.kill()?;
                return Ok(Ended::DeadlinePassed);
            }
            let mut sleep = pause;
            if let Some(d) = deadline {
                sleep = sleep.min(d.saturating_duration_since(now));
            }
            std::thread::sleep(sleep);
            pause = (pause * 2).min(MAX_POLL);
        }
    }

    fn try_wait(&mut self) -> Result<Option<ExitStatus>, FdError> {
        match self.child.try_wait() {
            Ok(Some(status)) => {
                self.reaped = true;
                // Children the driver left behind (it was killed, or crashed) still
                // hold the group; take them down too.
                if status.code().is_none() {
                    self.signal_group();
                }
                Ok(Some(status))
            }
            Ok(None) => Ok(None),
            Err(source) => Err(FdError::Io {
                what: "waiting for the planner".into(),
                source,
            }),
        }
    }

    /// Kills the whole process group and reaps the driver.
    pub fn kill(&mut self) -> Result<(), FdError> {
        if self.reaped {
            return Ok(());
        }
        self.signal_group();
        let start = Instant::now();
        loop {
            match self.child.try_wait() {
                Ok(Some(_)) => {
                    self.reaped = true;
                    return Ok(());
                }
                Ok(None) if start.elapsed() < REAP_TIMEOUT => {
                    std::thread::sleep(Duration::from_millis(2))
                }
                Ok(None) => {
                    // Give up on it rather than block; Drop will not wait either.
                    self.reaped = true;
                    return Err(FdError::Unkillable {
                        pid: self.child.id(),
                    });
                }
                Err(source) => {
                    self.reaped = true;
                    return Err(FdError::Io {
                        what: "reaping the planner".into(),
                        source,
                    });
                }
            }
        }
    }

    fn signal_group(&mut self) {
        #[cfg(unix)]
        {
            // The child was started with `process_group(0)`, so its pid is the group id.
            match libc::pid_t::try_from(self.child.id()) {
                Ok(pgid) if pgid > 0 => {
                    // SAFETY: kill(2) takes plain integers and has no memory effects; a
                    // negative pid addresses the process group we created.
                    let rc = unsafe { libc::kill(-pgid, libc::SIGKILL) };
                    if rc != 0 {
                        log::debug!(
                            "killing process group {pgid}: {}",
                            std::io::Error::last_os_error()
                        );
                    }
                }
                _ => {
                    let _ = self.child.kill();
                }
            }
        }
        #[cfg(not(unix))]
        {
            let _ = self.child.kill();
        }
    }
}

impl Drop for ChildGuard {
    fn drop(&mut self) {
        if !self.reaped {
            if let Err(e) = self.kill() {
                log::warn!("stopping Fast Downward: {e}");
            }
        }
    }
}

/// Exit status helpers that read the same on every platform.
struct ExitCodeOf(ExitStatus);

impl ExitCodeOf {
    fn code(&self) -> Option<i32> {
        self.0.code()
    }

    fn signal(&self) -> Option<i32> {
        #[cfg(unix)]
        {
            use std::os::unix::process::ExitStatusExt;
            self.0.signal()
        }
        #[cfg(not(unix))]
        {
            None
        }
    }
}

fn ended_by(status: ExitStatus) -> Ended {
    let s = ExitCodeOf(status);
    match (s.code(), s.signal()) {
        (Some(code), _) => Ended::Exited(code),
        (None, Some(signal)) => Ended::Signalled(signal),
        (None, None) => Ended::Exited(-1),
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    fn shell(script: &str) -> (Planner, Vec<OsString>) {
        let planner = Planner {
            program: "/bin/sh".into(),
            prefix_args: vec!["-c".into(), script.into()],
            driver: "/bin/sh".into(),
        };
        (planner, Vec::new())
    }

    fn alive(pid: i32) -> bool {
        // SAFETY: signal 0 only checks that the process exists.
        unsafe { libc::kill(pid, 0) == 0 }
    }

    #[test]
    fn exit_status_and_output_are_kept() {
        let dir = tempfile::tempdir().unwrap();
        let (p, args) = shell("echo out; echo err >&2; exit 12");
        let f = run(&p, &args, dir.path(), None, None).unwrap();
        assert_eq!(f.ended, Ended::Exited(12));
        assert_eq!(f.stdout, "out\n");
        assert_eq!(f.stderr, "err\n");
    }

    #[test]
    fn the_deadline_kills_the_whole_group() {
        let dir = tempfile::tempdir().unwrap();
        // A grandchild that would outlive its parent, like FD's search under its driver.
        let (p, args) = shell("sleep 30 & echo $! > grandchild.pid; wait");
        let start = Instant::now();
        let deadline = Some(start + Duration::from_millis(300));
        let f = run(&p, &args, dir.path(), deadline, None).unwrap();
        assert_eq!(f.ended, Ended::DeadlinePassed);
        assert!(start.elapsed() < Duration::from_secs(5));
        let pid: i32 = std::fs::read_to_string(dir.path().join("grandchild.pid"))
            .unwrap()
            .trim()
            .parse()
            .unwrap();
        // Give init a moment to reap the orphan.
        let gone = (0..200).any(|_| {
            std::thread::sleep(Duration::from_millis(10));
            !alive(pid)
        });
        assert!(gone, "grandchild {pid} survived");
    }

    #[test]
    fn cancellation_stops_the_run() {
        let dir = tempfile::tempdir().unwrap();
        let (p, args) = shell("sleep 30");
        let token = CancelToken::new();
        let t = token.clone();
        let canceller = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(100));
            t.cancel();
        });
        let start = Instant::now();
        let f = run(&p, &args, dir.path(), None, Some(&token)).unwrap();
        canceller.join().unwrap();
        assert_eq!(f.ended, Ended::Cancelled);
        assert!(start.elapsed() < Duration::from_secs(5));
    }

    #[test]
    fn a_signal_is_reported() {
        let dir = tempfile::tempdir().unwrap();
        let (p, args) = shell("kill -SEGV $$");
        let f = run(&p, &args, dir.path(), None, None).unwrap();
        assert_eq!(f.ended, Ended::Signalled(libc::SIGSEGV));
    }

    #[test]
    fn a_missing_program_is_a_spawn_error() {
        let dir = tempfile::tempdir().unwrap();
        let p = Planner {
            program: dir.path().join("no-such-planner"),
            prefix_args: vec![],
            driver: dir.path().join("no-such-planner"),
        };
        assert!(matches!(
            run(&p, &[], dir.path(), None, None),
            Err(FdError::Spawn { .. })
        ));
    }

    #[test]
    fn dropping_the_guard_kills_the_child() {
        let mut command = Command::new("/bin/sh");
        command.args(["-c", "sleep 30"]);
        {
            use std::os::unix::process::CommandExt;
            command.process_group(0);
        }
        let child = command.spawn().unwrap();
        let pid = child.id() as i32;
        drop(ChildGuard::new(child));
        assert!(!alive(pid), "child {pid} still running after drop");
    }
}
