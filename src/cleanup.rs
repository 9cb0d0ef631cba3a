//! What an interrupted process must not leave behind: child process groups and
//! temporary files or folders.
//!
//! Destructors do not run when a process is stopped by a signal, so the Fast Downward
//! adapter and the output writer also register what they create here while it exists:
//! the planner's process group ([`spawn_group`]) and its temporary folder, an output's
//! temporary file ([`temp_path`]). [`interrupt`] (the `roblm` command line calls it on
//! `SIGINT`, `SIGTERM` and `SIGHUP`, from a thread of its own) kills every registered
//! group, removes every registered path, and refuses later registrations, so nothing is
//! started after it. A [`Registration`] ends when dropped, as its owner removes the
//! thing itself on every ordinary path.
//!
//! ```
//! let dir = tempfile::tempdir()?;
//! let file = dir.path().join("half-written.tmp");
//! std::fs::write(&file, "...")?;
//! let registration = roblm::cleanup::temp_path(file.clone());
//! assert!(registration.is_ok());
//! drop(registration); // the owner removes the file itself from here on
//! # Ok::<(), std::io::Error>(())
//! ```

use std::collections::HashMap;
use std::path::PathBuf;
#[cfg(feature = "fast-downward")]
use std::process::{Child, Command};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard, OnceLock};

#[derive(Debug)]
enum Entry {
    Path(PathBuf),
    #[cfg(feature = "fast-downward")]
    Group(i32),
}

#[derive(Debug, Default)]
struct Registry {
    next: u64,
    entries: HashMap<u64, Entry>,
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

fn registry() -> MutexGuard<'static, Registry> {
    static REGISTRY: OnceLock<Mutex<Registry>> = OnceLock::new();
    REGISTRY
        .get_or_init(Mutex::default)
        .lock()
        // A panic while holding the lock leaves the map consistent (inserts and removes
        // are single operations): keep using it.
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The process is being interrupted: nothing may be registered or started any more.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the process is being interrupted")]
pub struct Interrupted;

/// One registered thing; dropping it unregisters it (its owner cleans up itself).
#[derive(Debug)]
#[must_use = "dropping the registration unregisters at once"]
pub struct Registration(u64);

impl Drop for Registration {
    fn drop(&mut self) {
        registry().entries.remove(&self.0);
    }
}

fn register(registry: &mut Registry, entry: Entry) -> Registration {
    let id = registry.next;
    registry.next += 1;
    registry.entries.insert(id, entry);
    Registration(id)
}

/// Registers a temporary file or folder to remove on [`interrupt`].
pub fn temp_path(path: PathBuf) -> Result<Registration, Interrupted> {
    let mut r = registry();
    if is_interrupted() {
        return Err(Interrupted);
    }
    Ok(register(&mut r, Entry::Path(path)))
}

/// Spawns `command` in a process group of its own and registers the group, as one step
/// (feature `fast-downward`: killing the group takes `libc`)
/// that [`interrupt`] cannot fall between: an interruption either comes first (nothing
/// is started) or finds the group registered.
#[cfg(feature = "fast-downward")]
pub fn spawn_group(command: &mut Command) -> Result<(Child, Registration), SpawnError> {
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        command.process_group(0);
    }
    let mut r = registry();
    if is_interrupted() {
        return Err(SpawnError::Interrupted);
    }
    let child = command.spawn().map_err(SpawnError::Io)?;
    // The child leads its own group: its pid is the group id.
    let pgid = i32::try_from(child.id()).unwrap_or(0);
    let registration = register(&mut r, Entry::Group(pgid));
    Ok((child, registration))
}

/// Why [`spawn_group`] started nothing.
#[cfg(feature = "fast-downward")]
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SpawnError {
    /// The process is being interrupted.
    #[error("the process is being interrupted")]
    Interrupted,
    /// The program could not be started.
    #[error(transparent)]
    Io(std::io::Error),
}

/// True once [`interrupt`] was called.
pub fn is_interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Kills every registered process group (`SIGKILL`), removes every registered path, and
/// refuses registrations from now on. Safe to call from any thread, more than once.
pub fn interrupt() {
    let mut r = registry();
    INTERRUPTED.store(true, Ordering::SeqCst);
    let entries: Vec<Entry> = r.entries.drain().map(|(_, e)| e).collect();
    #[cfg(feature = "fast-downward")]
    for e in &entries {
        if let Entry::Group(pgid) = e {
            kill_group(*pgid);
        }
    }
    #[cfg_attr(not(feature = "fast-downward"), allow(irrefutable_let_patterns))]
    for e in &entries {
        if let Entry::Path(path) = e {
            let removed = if path.is_dir() {
                std::fs::remove_dir_all(path)
            } else {
                std::fs::remove_file(path)
            };
            if let Err(err) = removed {
                if err.kind() != std::io::ErrorKind::NotFound {
                    log::debug!("removing {}: {err}", path.display());
                }
            }
        }
    }
}

/// Sends `SIGKILL` to a process group.
#[cfg(feature = "fast-downward")]
pub(crate) fn kill_group(pgid: i32) {
    #[cfg(unix)]
    if pgid > 0 {
        // SAFETY: kill(2) takes plain integers and has no memory effects; a negative pid
        // addresses the process group.
        let rc = unsafe { libc::kill(-pgid, libc::SIGKILL) };
        if rc != 0 {
            log::debug!(
                "killing process group {pgid}: {}",
                std::io::Error::last_os_error()
            );
        }
    }
    #[cfg(not(unix))]
    let _ = pgid;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registrations_end_when_dropped() {
        let r = temp_path(PathBuf::from("/nonexistent/roblm-test")).unwrap();
        let id = r.0;
        assert!(registry().entries.contains_key(&id));
        drop(r);
        assert!(!registry().entries.contains_key(&id));
    }
}
