//! Finding the Fast Downward planner on this machine.
//!
//! [`Planner::discover`] tries, in order:
//!
//! 1. the `FAST_DOWNWARD` environment variable (a driver script, an executable, or the
//!    folder holding `fast-downward.py`);
//! 2. `fast-downward.py`, then `fast-downward`, on `PATH`;
//! 3. the `up_fast_downward` Python package (PyPI `up-fast-downward`, which ships the
//!    driver and the `downward` binary) in the active virtualenv (`VIRTUAL_ENV`), in a
//!    `.venv` of the current folder or one above it, or in `python3`'s packages.
//!
//! A `.py` driver runs under the Python of the virtualenv that holds it, else `python3`.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The environment variable naming the planner.
pub const ENV_VAR: &str = "FAST_DOWNWARD";

/// The driver script's file name.
pub const DRIVER_SCRIPT: &str = "fast-downward.py";

/// How to start Fast Downward's driver.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Planner {
    /// The program to run: a Python interpreter, or the driver itself.
    pub program: PathBuf,
    /// Arguments before the driver's own (the script, when `program` is Python).
    pub prefix_args: Vec<OsString>,
    /// The driver as the user or the discovery named it (for messages).
    pub driver: PathBuf,
}

/// Fast Downward could not be found or used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum DiscoveryError {
    /// Nothing was found anywhere.
    #[error(
        "Fast Downward not found (tried: {}); install it with `pip install up-fast-downward` \
         (or `bash scripts/setup_fast_downward.sh`), or set {ENV_VAR} to fast-downward.py",
        tried.join("; ")
    )]
    NotFound {
        /// Where it looked.
        tried: Vec<String>,
    },
    /// An explicit path does not name a usable driver.
    #[error("Fast Downward driver {path}: {reason}")]
    Unusable {
        /// The path given.
        path: PathBuf,
        /// Why it cannot be used.
        reason: String,
    },
}

impl Planner {
    /// The driver at `path`: `fast-downward.py`, an executable wrapper, or a folder
    /// containing `fast-downward.py` (the `downward` folder of `up_fast_downward`).
    pub fn at(path: impl AsRef<Path>) -> Result<Planner, DiscoveryError> {
        let path = path.as_ref();
        let unusable = |reason: &str| DiscoveryError::Unusable {
            path: path.to_path_buf(),
            reason: reason.to_string(),
        };
        let path = if path.is_dir() {
            let script = path.join(DRIVER_SCRIPT);
            if !script.is_file() {
                return Err(unusable(&format!("folder without {DRIVER_SCRIPT}")));
            }
            script
        } else if path.is_file() {
            path.to_path_buf()
        } else {
            return Err(unusable("no such file"));
        };
        if path.extension().is_some_and(|e| e == "py") {
            let python = python_for(&path).ok_or_else(|| unusable("no python3 to run it"))?;
            Ok(Planner {
                program: python,
                prefix_args: vec![path.clone().into_os_string()],
                driver: path,
            })
        } else if is_executable(&path) {
            Ok(Planner {
                program: path.clone(),
                prefix_args: Vec::new(),
                driver: path,
            })
        } else {
            Err(unusable("not executable"))
        }
    }

    /// Finds the planner (see the module docs for the order).
    pub fn discover() -> Result<Planner, DiscoveryError> {
        let mut tried = Vec::new();
        if let Some(value) = std::env::var_os(ENV_VAR).filter(|v| !v.is_empty()) {
            // An explicit setting that does not work is reported, not skipped.
            return Planner::at(PathBuf::from(value));
        }
        tried.push(format!("${ENV_VAR} (unset)"));
        for name in [DRIVER_SCRIPT, "fast-downward"] {
            if let Some(found) = find_on_path(name) {
                return Planner::at(found);
            }
            tried.push(format!("{name} on PATH"));
        }
        for venv in candidate_venvs() {
            if let Some(script) = package_driver_in_venv(&venv) {
                log::debug!("Fast Downward found in {}", venv.display());
                return Planner::at(script);
            }
            tried.push(format!("up_fast_downward in {}", venv.display()));
        }
        if let Some(python) = find_on_path("python3") {
            if let Some(script) = package_driver_via_python(&python) {
                return Planner::at(script);
            }
            tried.push(format!("up_fast_downward for {}", python.display()));
        }
        Err(DiscoveryError::NotFound { tried })
    }
}

fn is_executable(path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        path.metadata()
            .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
    }
    #[cfg(not(unix))]
    {
        path.is_file()
    }
}

fn find_on_path(name: &str) -> Option<PathBuf> {
    let paths = std::env::var_os("PATH")?;
    std::env::split_paths(&paths)
        .map(|dir| dir.join(name))
        .find(|candidate| is_executable(candidate))
}

/// The interpreter of the virtualenv holding `script`, else `python3` on `PATH`.
fn python_for(script: &Path) -> Option<PathBuf> {
    script
        .ancestors()
        .find(|dir| dir.join("pyvenv.cfg").is_file())
        .map(|venv| venv.join("bin").join("python"))
        .filter(|p| is_executable(p))
        .or_else(|| find_on_path("python3"))
}

/// `$VIRTUAL_ENV`, then `.venv` in the current folder and each folder above it.
fn candidate_venvs() -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Some(v) = std::env::var_os("VIRTUAL_ENV").filter(|v| !v.is_empty()) {
        out.push(PathBuf::from(v));
    }
    if let Ok(cwd) = std::env::current_dir() {
        out.extend(
            cwd.ancestors()
                .map(|d| d.join(".venv"))
                .filter(|d| d.is_dir()),
        );
    }
    out
}

/// `<venv>/lib/python3.*/site-packages/up_fast_downward/downward/fast-downward.py`.
fn package_driver_in_venv(venv: &Path) -> Option<PathBuf> {
    let lib = std::fs::read_dir(venv.join("lib")).ok()?;
    let mut found: Vec<PathBuf> = lib
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with("python"))
        .map(|e| {
            e.path()
                .join("site-packages/up_fast_downward/downward")
                .join(DRIVER_SCRIPT)
        })
        .filter(|p| p.is_file())
        .collect();
    found.sort();
    found.pop()
}

/// Asks `python` where `up_fast_downward` lives, without importing it (its
/// `__init__` needs the `unified_planning` package, the driver does not).
fn package_driver_via_python(python: &Path) -> Option<PathBuf> {
    const LOCATE: &str = "import importlib.util\n\
        s = importlib.util.find_spec('up_fast_downward')\n\
        print(list(s.submodule_search_locations)[0] if s and s.submodule_search_locations else '')";
    let out = Command::new(python).arg("-c").arg(LOCATE).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let dir = String::from_utf8(out.stdout).ok()?;
    let dir = dir.trim();
    if dir.is_empty() {
        return None;
    }
    let script = Path::new(dir).join("downward").join(DRIVER_SCRIPT);
    script.is_file().then_some(script)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn explicit_paths_are_checked() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("nope.py");
        assert!(matches!(
            Planner::at(&missing),
            Err(DiscoveryError::Unusable { reason, .. }) if reason == "no such file"
        ));
        assert!(matches!(
            Planner::at(dir.path()),
            Err(DiscoveryError::Unusable { .. })
        ));
        let plain = dir.path().join("planner");
        std::fs::write(&plain, "").unwrap();
        assert!(matches!(
            Planner::at(&plain),
            Err(DiscoveryError::Unusable { reason, .. }) if reason == "not executable"
        ));
    }

    #[test]
    fn a_folder_with_the_driver_script_runs_it_under_python() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(DRIVER_SCRIPT), "").unwrap();
        std::fs::write(dir.path().join("pyvenv.cfg"), "").unwrap();
        std::fs::create_dir(dir.path().join("bin")).unwrap();
        let python = dir.path().join("bin/python");
        std::fs::write(&python, "").unwrap();
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&python, std::fs::Permissions::from_mode(0o755)).unwrap();
        }
        let p = Planner::at(dir.path()).unwrap();
        assert_eq!(p.program, python);
        assert_eq!(
            p.prefix_args,
            [dir.path().join(DRIVER_SCRIPT).into_os_string()]
        );
    }

    #[test]
    fn the_package_layout_is_found_in_a_venv() {
        let venv = tempfile::tempdir().unwrap();
        assert_eq!(package_driver_in_venv(venv.path()), None);
        let dir = venv
            .path()
            .join("lib/python3.11/site-packages/up_fast_downward/downward");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(DRIVER_SCRIPT), "").unwrap();
        assert_eq!(
            package_driver_in_venv(venv.path()),
            Some(dir.join(DRIVER_SCRIPT))
        );
    }
}
