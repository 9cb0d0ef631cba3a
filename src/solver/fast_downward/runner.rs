//! Running the planner as a child process: in its own process group, its output
//! streamed and capped, watched until it exits, a deadline passes or the caller cancels.
//!
//! Fast Downward's driver starts the translator and the search as children of its own,
//! so stopping it means stopping the whole group: [`ChildGuard`] sends `SIGKILL` to the
//! group when the run is abandoned for any reason (deadline, cancellation, an error or
//! a panic on our side), and always reaps the driver. The group is also registered with
//! [`crate::cleanup`], so a signal that ends the whole process kills it too.
//!
//! Its standard output and error are read through pipes as they come: the first 64 kB
//! and the last 1 MB of each are kept, the middle counted and dropped, so a planner that
//! prints gigabytes costs neither memory nor disk.

use std::ffi::OsString;
use std::io::Read;
use std::path::Path;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::discovery::Planner;
use super::FdError;
use crate::cleanup::{self, Registration, SpawnError};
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
    /// The caller cancelled (or the process is being interrupted); the process group was
    /// killed.
    Cancelled,
}

/// A finished run: how it ended and what it printed.
#[derive(Debug, Clone)]
pub struct Finished {
    /// How it ended.
    pub ended: Ended,
    /// Its standard output (the middle of a very long one left out).
    pub stdout: String,
    /// Its standard error (likewise).
    pub stderr: String,
}

/// How long to wait for a killed process group to go before calling it stuck.
const REAP_TIMEOUT: Duration = Duration::from_secs(5);
/// The longest pause between two looks at the child, the deadline and the token.
const MAX_POLL: Duration = Duration::from_millis(10);
/// Bytes kept from the start of each output stream.
const HEAD_BYTES: usize = 64 << 10;
/// Bytes kept from the end of each output stream.
const TAIL_BYTES: usize = 1 << 20;

/// The start and the end of a stream, with the size of what was left out between.
#[derive(Debug, Default)]
struct Capture {
    head: Vec<u8>,
    tail: std::collections::VecDeque<u8>,
    dropped: u64,
}

impl Capture {
    fn push(&mut self, mut bytes: &[u8]) {
        if self.head.len() < HEAD_BYTES {
            let n = bytes.len().min(HEAD_BYTES - self.head.len());
            self.head.extend_from_slice(&bytes[..n]);
            bytes = &bytes[n..];
        }
        self.tail.extend(bytes);
        let over = self.tail.len().saturating_sub(TAIL_BYTES);
        if over > 0 {
            self.tail.drain(..over);
            self.dropped += over as u64;
        }
    }

    fn into_text(self) -> String {
        let mut bytes = self.head;
        if self.dropped > 0 {
            bytes.extend_from_slice(
                format!("\n[... {} bytes of output left out ...]\n", self.dropped).as_bytes(),
            );
        }
        bytes.extend(self.tail);
        String::from_utf8_lossy(&bytes).into_owned()
    }
}

/// Reads a stream to its end on a thread of its own.
fn capture(stream: Option<impl Read + Send + 'static>) -> Option<JoinHandle<String>> {
    let mut stream = stream?;
    Some(std::thread::spawn(move || {
        let mut capture = Capture::default();
        let mut buf = vec![0u8; 64 << 10];
        loop {
            match stream.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => capture.push(&buf[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(_) => break,
            }
        }
        capture.into_text()
    }))
}

/// Runs the planner with `args` in `dir` until it exits, `deadline` passes or `cancel`
/// is set.
pub fn run(
    planner: &Planner,
    args: &[OsString],
    dir: &Path,
    deadline: Option<Instant>,
    cancel: Option<&CancelToken>,
) -> Result<Finished, FdError> {
    let mut command = Command::new(&planner.program);
    command
        .args(&planner.prefix_args)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    log::debug!("running {:?}", command);
    let (mut child, registration) = match cleanup::spawn_group(&mut command) {
        Ok(started) => started,
        Err(SpawnError::Interrupted) => {
            return Ok(Finished {
                ended: Ended::Cancelled,
                stdout: String::new(),
                stderr: String::new(),
            })
        }
        Err(SpawnError::Io(source)) => {
            return Err(FdError::Spawn {
                program: planner.program.display().to_string(),
                source,
            })
        }
    };
    let stdout = capture(child.stdout.take());
    let stderr = capture(child.stderr.take());
    let mut guard = ChildGuard::new(child, registration);
    let ended = guard.watch(deadline, cancel);
    // The group is gone once the driver is reaped (its leftovers killed), so both pipes
    // reach their end and the readers finish.
    drop(guard);
    let join = |h: Option<JoinHandle<String>>| h.and_then(|h| h.join().ok()).unwrap_or_default();
    let (stdout, stderr) = (join(stdout), join(stderr));
    Ok(Finished {
        ended: ended?,
        stdout,
        stderr,
    })
}

/// Owns the running driver; kills its process group unless it was reaped normally.
pub struct ChildGuard {
    child: Child,
    reaped: bool,
    _registration: Option<Registration>,
}

impl ChildGuard {
    /// Takes charge of a child started in its own process group ([`cleanup::spawn_group`]).
    pub fn new(child: Child, registration: Registration) -> ChildGuard {
        ChildGuard {
            child,
            reaped: false,
            _registration: Some(registration),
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
            if cancel.is_some_and(CancelToken::is_cancelled) || cleanup::is_interrupted() {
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
                // Children the driver left behind (it was killed, crashed, or exited
                // early) still hold the group and its pipes; take them down too.
                self.signal_group();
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
        // The child was started with `process_group(0)`, so its pid is the group id.
        match i32::try_from(self.child.id()) {
            Ok(pgid) if pgid > 0 => cleanup::kill_group(pgid),
            _ => {
                let _ = self.child.kill();
            }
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
        let (child, registration) = cleanup::spawn_group(&mut command).unwrap();
        let pid = child.id() as i32;
        drop(ChildGuard::new(child, registration));
        assert!(!alive(pid), "child {pid} still running after drop");
    }

    #[test]
    fn long_output_keeps_its_start_and_end_only() {
        let dir = tempfile::tempdir().unwrap();
        // 8 MB on stdout: far more than is kept.
        let (p, args) =
            shell("echo first; head -c 8000000 /dev/zero | tr '\\0' x; echo; echo last");
        let f = run(&p, &args, dir.path(), None, None).unwrap();
        assert_eq!(f.ended, Ended::Exited(0));
        assert!(f.stdout.starts_with("first\n"), "{}", &f.stdout[..20]);
        assert!(f.stdout.ends_with("last\n"));
        assert!(f.stdout.contains("bytes of output left out"));
        assert!(f.stdout.len() < HEAD_BYTES + TAIL_BYTES + 100);
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "no log files"
        );
    }
}
