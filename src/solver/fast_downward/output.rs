//! Reading Fast Downward's log: statistics for [`Stats`], and the lines that explain
//! an error.
//!
//! The translator prints `Translator facts: N`, `Translator operators: N` and closes
//! with `Done! [Xs CPU, Ys wall-clock]`; the search prints `Expanded N state(s).`,
//! `Generated N state(s).`, `Evaluated N state(s).` and `Total time: Xs`, each line
//! behind a `[t=..., ... KB]` prefix. Iterated (anytime) searches print these once per
//! iteration and, when they finish, once more after `Cumulative statistics:`.

use crate::search::Stats;

/// Fills the counters and stage times that the log reports; leaves the others alone.
pub fn read_stats(log: &str, stats: &mut Stats) {
    let lines: Vec<&str> = log.lines().map(strip_search_prefix).collect();
    if let Some(n) = last_number(&lines, "Translator facts:") {
        stats.facts = n;
    }
    if let Some(n) = last_number(&lines, "Translator operators:") {
        stats.ground_actions = n;
    }
    if let Some(s) = lines
        .iter()
        .rev()
        .find_map(|l| l.strip_prefix("Done! ["))
        .and_then(wall_clock_seconds)
    {
        stats.ground_s = s;
    }
    // Iterated searches: the cumulative block if it was printed, else the sum of the
    // iterations that finished.
    let search_lines = match lines
        .iter()
        .rposition(|l| l.starts_with("Cumulative statistics"))
    {
        Some(i) => &lines[i..],
        None => &lines[..],
    };
    let total = |prefix: &str| -> Option<u64> {
        let values: Vec<u64> = search_lines
            .iter()
            .filter_map(|l| l.strip_prefix(prefix))
            .filter_map(leading_number)
            .collect();
        // Saturating: a log's counts are its own claims, and a sum must never wrap.
        (!values.is_empty()).then(|| values.iter().fold(0u64, |a, &b| a.saturating_add(b)))
    };
    if let Some(n) = total("Expanded ") {
        stats.expanded = n;
    }
    if let Some(n) = total("Generated ") {
        stats.generated = n;
    }
    if let Some(n) = total("Evaluated ") {
        stats.evaluated = n;
    }
    if let Some(s) = lines
        .iter()
        .rev()
        .find_map(|l| l.strip_prefix("Total time: "))
        .and_then(|rest| rest.trim().strip_suffix('s'))
        .and_then(|n| n.parse::<f64>().ok())
    {
        stats.search_s = s;
    }
}

/// Drops the `[t=0.0037s, 10544 KB] ` prefix of search log lines.
fn strip_search_prefix(line: &str) -> &str {
    let line = line.trim();
    if line.starts_with("[t=") {
        if let Some(end) = line.find("] ") {
            return &line[end + 2..];
        }
    }
    line
}

fn leading_number(text: &str) -> Option<u64> {
    let text = text.trim_start();
    let end = text
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(text.len());
    text[..end].parse().ok()
}

fn last_number(lines: &[&str], prefix: &str) -> Option<u64> {
    lines
        .iter()
        .rev()
        .find_map(|l| l.strip_prefix(prefix))
        .and_then(leading_number)
}

/// `0.020s CPU, 0.021s wall-clock]` -> 0.021.
fn wall_clock_seconds(text: &str) -> Option<f64> {
    let (_, wall) = text.split_once(", ")?;
    wall.strip_suffix("s wall-clock]")?.parse().ok()
}

/// The lines of the planner's output that explain a failure: its standard error, and
/// the end of its standard output without the driver's own progress lines. At most
/// `max_lines` lines of each.
pub fn error_message(stdout: &str, stderr: &str, max_lines: usize) -> String {
    let is_chatter = |l: &&str| {
        let l = l.trim();
        l.is_empty()
            || l.starts_with("INFO ")
            || l.ends_with(" exit code: 0")
            || l.starts_with("Driver aborting")
            || l.starts_with("Remove intermediate file")
            || l.starts_with("[t=")
    };
    let tail = |text: &str| -> Vec<String> {
        let kept: Vec<&str> = text.lines().filter(|l| !is_chatter(l)).collect();
        let start = kept.len().saturating_sub(max_lines);
        kept[start..]
            .iter()
            .map(|l| l.trim_end().to_string())
            .collect()
    };
    let mut lines = tail(stderr);
    for l in tail(stdout) {
        if !lines.contains(&l) {
            lines.push(l);
        }
    }
    if lines.is_empty() {
        return "no output".into();
    }
    lines.join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    const LOG: &str = "\
Parsing...
Translator facts: 30
Translator operators: 32
Done! [0.020s CPU, 0.021s wall-clock]
translate exit code: 0
[t=0.003745s, 10544 KB] Expanded 12 state(s).
[t=0.003745s, 10544 KB] Evaluated 13 state(s).
[t=0.003745s, 10544 KB] Generated 30 state(s).
[t=0.003745s, 10544 KB] Search time: 0.000647s
[t=0.003745s, 10544 KB] Total time: 0.003745s
";

    #[test]
    fn reads_translator_and_search_figures() {
        let mut s = Stats::default();
        read_stats(LOG, &mut s);
        assert_eq!((s.facts, s.ground_actions), (30, 32));
        assert_eq!((s.expanded, s.evaluated, s.generated), (12, 13, 30));
        assert!((s.ground_s - 0.021).abs() < 1e-9);
        assert!((s.search_s - 0.003745).abs() < 1e-9);
    }

    #[test]
    fn iterations_are_summed_unless_cumulative_figures_exist() {
        let log = "[t=1s, 1 KB] Expanded 10 state(s).\n[t=2s, 1 KB] Expanded 5 state(s).\n";
        let mut s = Stats::default();
        read_stats(log, &mut s);
        assert_eq!(s.expanded, 15);
        let log = format!(
            "{log}[t=3s, 1 KB] Cumulative statistics:\n[t=3s, 1 KB] Expanded 16 state(s).\n"
        );
        read_stats(&log, &mut s);
        assert_eq!(s.expanded, 16);
    }

    /// Found by the fd_output fuzz target: iteration counts whose sum overflows u64
    /// panicked (debug) or wrapped (release).
    #[test]
    fn counts_that_overflow_when_summed_saturate() {
        let log = "[t=1s, 1 KB] Expanded 18446744073709551615 state(s).\n\
                   [t=2s, 1 KB] Expanded 7 state(s).\n";
        let mut s = Stats::default();
        read_stats(log, &mut s);
        assert_eq!(s.expanded, u64::MAX);
    }

    #[test]
    fn a_log_without_figures_changes_nothing() {
        let mut s = Stats {
            total_s: 1.5,
            ..Default::default()
        };
        read_stats("Parsing...\nsomething odd\n", &mut s);
        assert_eq!(
            s,
            Stats {
                total_s: 1.5,
                ..Default::default()
            }
        );
    }

    #[test]
    fn error_messages_keep_the_planner_lines_only() {
        let stdout = "INFO     Running translator.\nParsing...\n'increase' expects two arguments\nGot: (increase (totalcost) 1)\ntranslate exit code: 31\n\nDriver aborting after translate\nINFO     Planner time: 0.11s\n";
        let m = error_message(stdout, "", 10);
        assert!(m.contains("'increase' expects two arguments"), "{m}");
        assert!(m.contains("translate exit code: 31"), "{m}");
        assert!(!m.contains("INFO"), "{m}");
        assert_eq!(error_message("", "", 10), "no output");
        assert_eq!(error_message("", "a\nb\nc\n", 2), "b\nc");
    }
}
