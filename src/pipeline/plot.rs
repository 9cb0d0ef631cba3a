//! Grouped bar charts of evaluation accuracies, as SVG (the paper's Figure 5: accuracy
//! per task type and context).
//!
//! ```no_run
//! use roblm::pipeline::plot::{grouped_bars, Series};
//! let groups = vec!["pick_and_place_simple".to_string(), "look_at_obj_in_light".to_string()];
//! let series = vec![Series { name: "graph full plan".into(), values: vec![0.8, 0.9] }];
//! grouped_bars("accuracy.svg".as_ref(), "Full-plan accuracy", &groups, &series).unwrap();
//! ```

use std::path::Path;

use plotters::prelude::*;

use super::eval::EvalReport;
use super::Error;

/// One bar per group.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend entry.
    pub name: String,
    /// One value in [0, 1] per group.
    pub values: Vec<f64>,
}

fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Plot {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Draws `series` as grouped bars over `groups` into an SVG file at `path`.
pub fn grouped_bars(
    path: &Path,
    title: &str,
    groups: &[String],
    series: &[Series],
) -> Result<(), Error> {
    if groups.is_empty() || series.is_empty() {
        return Err(plot_error(path, "nothing to plot"));
    }
    if let Some(s) = series.iter().find(|s| s.values.len() != groups.len()) {
        let msg = format!(
            "series `{}` has {} values for {} groups",
            s.name,
            s.values.len(),
            groups.len()
        );
        return Err(plot_error(path, msg));
    }
    let m = series.len() as u32;
    let width = (groups.len() as u32 * (m + 1) * 18).clamp(640, 2400);
    let stride = m + 1;
    let span = groups.len() as u32 * stride;
    let root = SVGBackend::new(path, (width, 480)).into_drawing_area();
    let draw = || -> Result<(), Box<dyn std::error::Error + '_>> {
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(70)
            .y_label_area_size(48)
            .build_cartesian_2d(0u32..span, 0f64..1.05)?;
        let label = |x: &u32| -> String {
            let (g, j) = ((*x / stride) as usize, *x % stride);
            if j == m / 2 {
                groups.get(g).map(|s| short(s)).unwrap_or_default()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(span as usize + 1)
            .x_label_formatter(&label)
            .y_desc("accuracy")
            .draw()?;
        for (j, s) in series.iter().enumerate() {
            let color = Palette99::pick(j).to_rgba();
            let bars = s.values.iter().enumerate().map(move |(g, v)| {
                let x = g as u32 * stride + j as u32;
                Rectangle::new([(x, 0.0), (x + 1, v.clamp(0.0, 1.0))], color.filled())
            });
            chart
                .draw_series(bars)?
                .label(s.name.clone())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 10, y + 5)], color.filled())
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| plot_error(path, e))
}

/// Task-type names shortened for axis labels (`pick_and_place_simple` -> `pick place simple`).
fn short(task_type: &str) -> String {
    task_type
        .split('_')
        .filter(|w| !matches!(*w, "and" | "then" | "in" | "obj" | "with" | "at"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Reads one accuracy of a group.
type Metric = fn(&super::eval::GroupReport) -> f64;

/// The accuracies of one or more reports (one per context) per task type: action,
/// argument and full-plan accuracy of each report as bars.
pub fn plot_reports(path: &Path, reports: &[EvalReport]) -> Result<(), Error> {
    let mut groups: Vec<String> = reports
        .iter()
        .flat_map(|r| r.by_task_type.keys().cloned())
        .collect();
    groups.sort();
    groups.dedup();
    // Reports are told apart by context, and by model and target when those differ.
    let differ = |f: fn(&EvalReport) -> &str| reports.iter().any(|r| f(r) != f(&reports[0]));
    let (models, targets) = (differ(|r| &r.model), differ(|r| &r.target));
    let mut series = Vec::new();
    for r in reports {
        let mut label = r.context.clone();
        if models {
            let short = r
                .model
                .rsplit('/')
                .find(|s| !s.is_empty())
                .unwrap_or(&r.model);
            label = format!("{short} {label}");
        }
        if targets {
            label = format!("{label} ({})", r.target);
        }
        let metrics: [(&str, Metric); 3] = [
            ("action", |g| g.action_accuracy),
            ("argument", |g| g.argument_accuracy),
            ("full plan", |g| g.full_plan_accuracy),
        ];
        for (name, get) in metrics {
            series.push(Series {
                name: format!("{label} {name}"),
                values: groups
                    .iter()
                    .map(|g| r.by_task_type.get(g).map_or(0.0, get))
                    .collect(),
            });
        }
    }
    grouped_bars(
        path,
        "Subgoal accuracy per task type and context",
        &groups,
        &series,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_an_svg_with_every_group_and_series() {
        let dir = std::env::temp_dir().join(format!("roblm-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bars.svg");
        let groups = vec![
            "pick_and_place_simple".to_string(),
            "look_at_obj_in_light".to_string(),
        ];
        let series = vec![
            Series {
                name: "none".into(),
                values: vec![0.4, 0.6],
            },
            Series {
                name: "graph".into(),
                values: vec![0.9, 1.0],
            },
        ];
        grouped_bars(&path, "accuracy", &groups, &series).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("pick place simple"));
        assert!(svg.contains("look light"));
        assert!(svg.contains("graph"));
        // Two series x two groups bars, plus legend boxes.
        assert!(svg.matches("<rect").count() >= 4);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn mismatched_series_are_an_error() {
        let groups = vec!["a".to_string()];
        let series = vec![Series {
            name: "x".into(),
            values: vec![0.1, 0.2],
        }];
        let e = grouped_bars(Path::new("/nonexistent/x.svg"), "t", &groups, &series).unwrap_err();
        assert!(e.to_string().contains("2 values for 1 groups"));
        assert!(grouped_bars(Path::new("x.svg"), "t", &[], &[]).is_err());
    }
}
