//! Reading input files with a size cap: every file the library reads (PDDL, plans,
//! scene and ALFRED JSON, knowledge tables, layouts, Fast Downward's plan files) goes
//! through [`read_text`] or [`read_bytes`], so `/dev/zero` or a runaway file ends in a
//! clear error instead of filling the memory.
//!
//! ```
//! use roblm::input::{read_bytes, MAX_INPUT_BYTES};
//! let e = read_bytes("/dev/zero", 1024).unwrap_err();
//! assert_eq!(e.to_string(), "larger than 1024 bytes (the input size limit)");
//! assert!(MAX_INPUT_BYTES >= 1 << 20);
//! # Ok::<(), std::io::Error>(())
//! ```

use std::io::{self, Read};
use std::path::Path;

/// The largest input file read: 256 MiB (the largest IPC problem is 25 kB, an ALFRED
/// trajectory under 100 kB).
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

fn too_large(max: u64) -> io::Error {
    let size = if max % (1 << 20) == 0 {
        format!("{} MiB", max >> 20)
    } else {
        format!("{max} bytes")
    };
    io::Error::new(
        io::ErrorKind::FileTooLarge,
        format!("larger than {size} (the input size limit)"),
    )
}

/// Reads at most `max` bytes of `path`; a longer file (or an endless one, such as
/// `/dev/zero`) is an error of kind [`io::ErrorKind::FileTooLarge`].
pub fn read_bytes(path: impl AsRef<Path>, max: u64) -> io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    let hint = file.metadata().map_or(0, |m| m.len().min(max));
    let mut bytes = Vec::with_capacity(usize::try_from(hint).unwrap_or(0));
    file.take(max.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(too_large(max));
    }
    Ok(bytes)
}

/// [`read_bytes`] as UTF-8 text.
pub fn read_text(path: impl AsRef<Path>, max: u64) -> io::Result<String> {
    String::from_utf8(read_bytes(path, max)?)
        .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e.utf8_error()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_within_the_cap_are_read_whole() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x");
        std::fs::write(&p, "four").unwrap();
        assert_eq!(read_text(&p, 4).unwrap(), "four");
        assert_eq!(
            read_text(&p, 3).unwrap_err().kind(),
            io::ErrorKind::FileTooLarge
        );
        std::fs::write(&p, [0xff, 0xfe]).unwrap();
        assert_eq!(
            read_text(&p, 10).unwrap_err().kind(),
            io::ErrorKind::InvalidData
        );
        assert!(too_large(256 << 20).to_string().contains("256 MiB"));
    }
}
