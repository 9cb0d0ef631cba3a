//! Value parsers shared by every command, so one option means the same everywhere: a
//! bad value is a usage error (exit 2) that names the option, never a panic.

use std::time::Duration;

/// `--time-limit SECS` and its kin: a positive, finite number of seconds small enough to
/// be a duration (`0`, `-1`, `NaN`, `inf` and `1e20` are refused).
pub fn seconds(text: &str) -> Result<Duration, String> {
    let s: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number of seconds"))?;
    if !(s.is_finite() && s > 0.0) {
        return Err(format!("`{text}`: must be a positive number of seconds"));
    }
    Duration::try_from_secs_f64(s)
        .map_err(|_| format!("`{text}`: too large (at most {} seconds)", u64::MAX))
}

/// A count that must be at least 1 (`--candidates`, `--beams`, `--top-k`...).
pub fn positive(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("`{text}` is not a positive whole number")),
    }
}

/// `--threads N`: 1 up to the machine's CPUs (a larger number only oversubscribes them,
/// and libtorch's thread pool fails outright for thousands).
pub fn threads(text: &str) -> Result<i32, String> {
    let n = positive(text)?;
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    if n > cpus {
        return Err(format!("{n}: this machine has {cpus} CPUs"));
    }
    i32::try_from(n).map_err(|_| format!("{n}: too many"))
}

/// A positive, finite number (`--temperature`).
pub fn positive_number(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!("`{text}`: must be a positive number")),
    }
}

/// A probability in (0, 1] (`--top-p`).
pub fn probability(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(p) if p > 0.0 && p <= 1.0 => Ok(p),
        _ => Err(format!("`{text}`: must be a number in (0, 1]")),
    }
}

/// `--memory-limit MB`: a positive number of megabytes, in bytes.
pub fn megabytes(text: &str) -> Result<u64, String> {
    let mb = positive(text)? as u64;
    mb.checked_mul(1 << 20)
        .ok_or_else(|| format!("`{text}`: too large"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_are_positive_finite_durations() {
        assert_eq!(seconds("1.5"), Ok(Duration::from_millis(1500)));
        for bad in ["0", "-1", "NaN", "inf", "1e20", "1e30", "x", ""] {
            assert!(seconds(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn counts_start_at_one() {
        assert_eq!(positive("3"), Ok(3));
        assert!(positive("0").is_err());
        assert!(positive("-2").is_err());
        assert!(threads("1").is_ok());
        assert!(threads("4096").is_err());
        assert_eq!(megabytes("2"), Ok(2 << 20));
        assert!(megabytes("0").is_err());
        assert_eq!(probability("1"), Ok(1.0));
        for bad in ["0", "NaN", "2", "-0.5"] {
            assert!(probability(bad).is_err(), "{bad}");
        }
        for bad in ["0", "NaN", "inf", "-1"] {
            assert!(positive_number(bad).is_err(), "{bad}");
        }
    }
}
