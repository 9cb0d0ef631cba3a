//! Writing output files: the one writer every command uses for plans, problems,
//! reports, plots and logs.
//!
//! What is at the path decides how it is written:
//!
//! - nothing, or a regular file: the text goes to a temporary file with a unique name in
//!   the same folder (`.NAME.XXXXXX.tmp`, so two outputs never share one), which is then
//!   renamed over the path. A reader sees the old file or the whole new one, never half
//!   of one; a failure leaves the old file and removes the temporary one, and so does an
//!   interruption ([`crate::cleanup`]). A replaced file keeps its permissions.
//! - a symbolic link: it is followed and its target written as above; the link stays.
//! - a special file (`/dev/null`, `/dev/stdout`, a FIFO, a terminal): written through,
//!   never replaced.
//! - a folder: an error.
//!
//! [`discard`] removes an earlier output (a regular file only), so that a run that ends
//! without an answer leaves none that looks like its own.
//!
//! ```
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("p01.plan");
//! roblm::output::write(&path, b"(pick-up a)\n; cost = 1\n")?;
//! assert_eq!(std::fs::read_to_string(&path)?, "(pick-up a)\n; cost = 1\n");
//! assert_eq!(std::fs::read_dir(dir.path())?.count(), 1); // no temporary file left
//! roblm::output::write("/dev/null", b"anything")?;      // written through, not replaced
//! # Ok::<(), std::io::Error>(())
//! ```

use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::cleanup::{self, Registration};

/// How a path is written.
enum Target {
    /// Through a temporary file renamed over `path` (`mode`: permissions to keep).
    Replace { path: PathBuf, mode: Option<u32> },
    /// Written in place: a special file.
    Through(PathBuf),
}

fn io_error(kind: io::ErrorKind, message: String) -> io::Error {
    io::Error::new(kind, message)
}

#[cfg(unix)]
fn mode_of(meta: &std::fs::Metadata) -> Option<u32> {
    use std::os::unix::fs::PermissionsExt;
    Some(meta.permissions().mode() & 0o7777)
}

#[cfg(not(unix))]
fn mode_of(_meta: &std::fs::Metadata) -> Option<u32> {
    None
}

/// Follows symbolic links to the path that is really written.
fn resolve(path: &Path) -> io::Result<PathBuf> {
    let mut current = path.to_path_buf();
    // A chain longer than this is a loop (the kernel's own limit is 40).
    for _ in 0..40 {
        match std::fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = std::fs::read_link(&current)?;
                current = match current.parent() {
                    Some(parent) if link.is_relative() => parent.join(link),
                    _ => link,
                };
            }
            Ok(_) => return Ok(current),
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(current),
            Err(e) => return Err(e),
        }
    }
    Err(io_error(
        io::ErrorKind::InvalidInput,
        "too many levels of symbolic links".into(),
    ))
}

fn target(path: &Path) -> io::Result<Target> {
    let real = resolve(path)?;
    match std::fs::metadata(&real) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Target::Replace {
            path: real,
            mode: None,
        }),
        Err(e) => Err(e),
        Ok(meta) if meta.is_dir() => {
            Err(io_error(io::ErrorKind::InvalidInput, "is a folder".into()))
        }
        Ok(meta) if meta.is_file() => Ok(Target::Replace {
            mode: mode_of(&meta),
            path: real,
        }),
        Ok(_) => Ok(Target::Through(real)),
    }
}

/// An output being written: a temporary file to rename, or a special file.
pub struct Output {
    inner: Inner,
}

enum Inner {
    Temp {
        file: TempFile,
        path: PathBuf,
        _registration: Registration,
    },
    Through(File),
}

/// A temporary file of its own, removed when dropped unless renamed into place.
struct TempFile {
    file: File,
    path: PathBuf,
    renamed: bool,
}

impl TempFile {
    /// A new file `PREFIX` + six characters + `.tmp` in `folder`, created exclusively
    /// (`mode` on unix: the permissions asked for, less the umask).
    fn create(folder: &Path, prefix: &std::ffi::OsStr, mode: u32) -> io::Result<TempFile> {
        use std::sync::atomic::{AtomicU64, Ordering};
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        const LETTERS: &[u8] = b"abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos() as u64)
            .unwrap_or(0);
        let mut seed = nanos ^ (u64::from(std::process::id()) << 32);
        for _ in 0..1000 {
            // SplitMix64 over the time, the pid and a counter: distinct names in one
            // process, unlikely collisions across processes (retried when they happen).
            seed =
                seed.wrapping_add(0x9E37_79B9_7F4A_7C15 ^ COUNTER.fetch_add(1, Ordering::Relaxed));
            let mut z = seed;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            let mut name = prefix.to_os_string();
            let tail: String = (0..6)
                .map(|i| LETTERS[((z >> (i * 8)) % LETTERS.len() as u64) as usize] as char)
                .collect();
            name.push(tail);
            name.push(".tmp");
            let path = folder.join(name);
            let mut options = OpenOptions::new();
            options.write(true).create_new(true);
            #[cfg(unix)]
            {
                use std::os::unix::fs::OpenOptionsExt;
                options.mode(mode);
            }
            #[cfg(not(unix))]
            let _ = mode;
            match options.open(&path) {
                Ok(file) => {
                    return Ok(TempFile {
                        file,
                        path,
                        renamed: false,
                    })
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            }
        }
        Err(io_error(
            io::ErrorKind::AlreadyExists,
            format!("no free temporary name in {}", folder.display()),
        ))
    }

    /// Renames the file over `to`.
    fn rename(mut self, to: &Path) -> io::Result<()> {
        std::fs::rename(&self.path, to)?;
        self.renamed = true;
        Ok(())
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if !self.renamed {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

impl Output {
    /// Starts writing `path` (see the module documentation); nothing is visible there
    /// until [`commit`](Self::commit), except for a special file.
    pub fn create(path: impl AsRef<Path>) -> io::Result<Output> {
        let inner = match target(path.as_ref())? {
            Target::Through(real) => {
                Inner::Through(OpenOptions::new().write(true).truncate(true).open(real)?)
            }
            Target::Replace { path, mode } => {
                let name = path
                    .file_name()
                    .ok_or_else(|| io_error(io::ErrorKind::InvalidInput, "no file name".into()))?;
                let folder = match path.parent() {
                    Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                    _ => PathBuf::from("."),
                };
                let mut prefix = std::ffi::OsString::from(".");
                prefix.push(name);
                prefix.push(".");
                // A new file gets the usual 0666 less the umask, a replaced one its old
                // permissions (restored exactly below).
                let file = TempFile::create(&folder, &prefix, mode.unwrap_or(0o666))?;
                let registration = cleanup::temp_path(file.path.clone())
                    .map_err(|e| io_error(io::ErrorKind::Interrupted, e.to_string()))?;
                if let Some(mode) = mode {
                    // The creation mode is masked by the umask; restore the old mode exactly.
                    #[cfg(unix)]
                    {
                        use std::os::unix::fs::PermissionsExt;
                        file.file
                            .set_permissions(std::fs::Permissions::from_mode(mode))?;
                    }
                    #[cfg(not(unix))]
                    let _ = mode;
                }
                Inner::Temp {
                    file,
                    path,
                    _registration: registration,
                }
            }
        };
        Ok(Output { inner })
    }

    /// The path the data goes to before [`commit`](Self::commit): the temporary file, or
    /// the special file itself (for writers that need a path, such as a plotting
    /// backend).
    pub fn write_path(&self) -> Option<&Path> {
        match &self.inner {
            Inner::Temp { file, .. } => Some(&file.path),
            Inner::Through(_) => None,
        }
    }

    /// Makes the output visible at its path: renames the temporary file over it.
    pub fn commit(self) -> io::Result<()> {
        match self.inner {
            Inner::Through(mut f) => f.flush(),
            Inner::Temp {
                file,
                path,
                _registration,
            } => {
                if let Err(e) = file.file.sync_all() {
                    // Some file systems cannot sync; the rename is what matters.
                    log::debug!("syncing {}: {e}", file.path.display());
                }
                file.rename(&path)
            }
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.inner {
            Inner::Temp { file, .. } => file.file.write(buf),
            Inner::Through(f) => f.write(buf),
        }
    }
    fn flush(&mut self) -> io::Result<()> {
        match &mut self.inner {
            Inner::Temp { file, .. } => file.file.flush(),
            Inner::Through(f) => f.flush(),
        }
    }
}

/// Writes `bytes` to `path` (see the module documentation).
pub fn write(path: impl AsRef<Path>, bytes: &[u8]) -> io::Result<()> {
    let mut out = Output::create(path)?;
    out.write_all(bytes)?;
    out.commit()
}

/// Lets `fill` write the output through a path (for writers that only take one), then
/// commits it. A special file is given to `fill` as it is.
pub fn write_with<E: From<io::Error>>(
    path: impl AsRef<Path>,
    fill: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    let path = path.as_ref();
    let out = Output::create(path)?;
    match out.write_path() {
        Some(tmp) => fill(tmp)?,
        None => fill(&resolve(path)?)?,
    }
    Ok(out.commit()?)
}

/// Removes an earlier output at `path` (following symbolic links) when it is a regular
/// file; special files and folders are left alone. Nothing there is fine.
pub fn discard(path: impl AsRef<Path>) -> io::Result<()> {
    let real = resolve(path.as_ref())?;
    match std::fs::metadata(&real) {
        Ok(meta) if meta.is_file() => match std::fs::remove_file(&real) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => Err(e),
            _ => Ok(()),
        },
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_regular_file_is_replaced_whole() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.plan");
        std::fs::write(&p, "old").unwrap();
        write(&p, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(names(dir.path()), ["x.plan"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_written_through_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("real.plan");
        std::fs::write(&target, "old").unwrap();
        let link = dir.path().join("link.plan");
        std::os::unix::fs::symlink("real.plan", &link).unwrap();
        write(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        assert_eq!(names(dir.path()), ["link.plan", "real.plan"]);
    }

    #[cfg(unix)]
    #[test]
    fn permissions_are_kept_and_new_files_follow_the_umask() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x");
        std::fs::write(&p, "old").unwrap();
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o640)).unwrap();
        write(&p, b"new").unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
        let q = dir.path().join("fresh");
        write(&q, b"x").unwrap();
        let mode = std::fs::metadata(&q).unwrap().permissions().mode() & 0o777;
        assert_ne!(mode, 0o600, "the temporary file's private mode leaked");
    }

    #[test]
    fn a_failed_write_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x");
        let r: Result<(), io::Error> = write_with(&p, |_| Err(io::Error::other("boom")));
        assert!(r.is_err());
        assert!(names(dir.path()).is_empty());
        assert!(write(dir.path(), b"x").is_err(), "a folder is refused");
    }

    #[test]
    fn discard_removes_regular_files_only() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("old.plan");
        std::fs::write(&p, "old").unwrap();
        discard(&p).unwrap();
        assert!(!p.exists());
        discard(&p).unwrap();
        discard("/dev/null").unwrap();
        assert!(Path::new("/dev/null").exists());
    }
}
