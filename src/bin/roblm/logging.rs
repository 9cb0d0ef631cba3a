//! The command line's `log` output: records on stderr with the seconds since the start,
//! at the level `RUST_LOG` names (`error`, `warn`, `info`, `debug`, `trace`, `off`), else
//! at the command's default.

use log::LevelFilter;

/// Writes every enabled record to stderr.
struct StderrLog(std::time::Instant);

impl log::Log for StderrLog {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::max_level()
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!(
                "[{:7.1} s {}] {}",
                self.0.elapsed().as_secs_f64(),
                record.level(),
                record.args()
            );
        }
    }
    fn flush(&self) {}
}

/// The level `RUST_LOG` asks for, if it names one.
fn requested() -> Option<LevelFilter> {
    std::env::var("RUST_LOG").ok()?.trim().parse().ok()
}

/// Installs the logger at `RUST_LOG`'s level, else at `default`.
pub fn install(default: LevelFilter) {
    let logger = Box::leak(Box::new(StderrLog(std::time::Instant::now())));
    if log::set_logger(logger).is_ok() {
        log::set_max_level(requested().unwrap_or(default));
    }
}

/// Sets the level for a command whose default differs (unless `RUST_LOG` names one);
/// only `roblm-lm`'s `train` has one.
#[allow(dead_code)]
pub fn command_default(level: LevelFilter) {
    if requested().is_none() {
        log::set_max_level(level);
    }
}
