//! The report's SVG plots (plotters, SVG backend only: no system libraries): per case, the
//! gauge time series against each other and the experiments, the error against wall time
//! with its Pareto front, free-surface profiles and, for the obstacle case, the VOF runs'
//! trapped air pocket; then the drawing primitives ([`plot`] of [`Series`]).

use super::errors::{main_error, profile_times};
use super::{method_sets, RunResult, COLUMN_WIDTH};
use crate::metrics::{self, GaugeTable};
use crate::CliError;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

fn plot_error(e: String) -> CliError {
    CliError::Input(format!("plot: {e}"))
}

/// The plots of one case into `out`, each linked from `md`.
pub fn case_plots(
    md: &mut String,
    out: &Path,
    case: &str,
    runs: &[&RunResult],
) -> Result<(), CliError> {
    let columns: &[&str] = match case {
        "sloshing" => &["y_left", "y_right"],
        _ => &["x_front", "h_left", "h_right"],
    };
    for column in columns {
        time_series_plot(md, out, case, column, runs)?;
    }
    if case == "obstacle" {
        air_pocket_plots(md, out, runs)?;
    }
    error_against_time_plot(md, out, case, runs, &MAIN_ERROR)?;
    error_against_time_plot(md, out, case, runs, &PROFILE_ERROR)?;
    for &t in profile_times(case) {
        profile_plot(md, out, case, t, runs)?;
    }
    Ok(())
}

/// One gauge column of every run; the front in Martin & Moyce's units `Z(T)`, with the
/// experiment and Koshizuka & Oka.
fn time_series_plot(
    md: &mut String,
    out: &Path,
    case: &str,
    column: &str,
    runs: &[&RunResult],
) -> Result<(), CliError> {
    let a = COLUMN_WIDTH;
    let scale = (2.0 * 9.81 / a).sqrt();
    let front = column == "x_front";
    let mut series = Vec::new();
    for r in runs
        .iter()
        .filter(|r| r.failure.is_none() || r.summary.is_some())
    {
        let points = r.gauges().series(column);
        let points = if front {
            points
                .into_iter()
                .map(|(t, x)| (t * scale, x / a))
                .collect()
        } else {
            points
        };
        series.push(Series::line(r.label(), points));
    }
    if front {
        for (label, data) in [
            ("Martin & Moyce 1952", metrics::martin_moyce()),
            ("Koshizuka & Oka 1996", metrics::koshizuka_oka()),
        ] {
            let points = data.into_iter().map(|(z, t)| (t, z)).collect();
            series.push(Series {
                label: label.into(),
                points,
                style: Style::Points,
            });
        }
    }
    let file = format!("{case}_{column}.svg");
    let (x_label, y_label) = if front {
        ("T = t sqrt(2g/a)", "Z = x_front / a")
    } else {
        ("t (s)", "height (m)")
    };
    let title = format!("{case}: {column}");
    plot(
        &out.join(&file),
        &title,
        x_label,
        y_label,
        &series,
        false,
        false,
    )
    .map_err(plot_error)?;
    let _ = writeln!(md, "![{case} {column}]({file})\n");
    Ok(())
}

/// An error of the runs for the error-against-time plots: its file suffix, its axis label
/// per case and how to read it from a run.
struct ErrorKind {
    suffix: &'static str,
    label: fn(&str) -> &'static str,
    of: fn(&RunResult) -> Option<f64>,
}

/// The case's main error (see [`main_error`]).
const MAIN_ERROR: ErrorKind = ErrorKind {
    suffix: "error_vs_time",
    label: |case| match case {
        "sloshing" => "wall-height RMS vs finest VOF / depth",
        "obstacle" => "wet-region difference vs finest VOF / water area",
        _ => "shifted front RMS error (T units)",
    },
    of: main_error,
};

/// The mean free-surface distance to the finest VOF run over the profile times.
const PROFILE_ERROR: ErrorKind = ErrorKind {
    suffix: "profile_error_vs_time",
    label: |case| match case {
        "sloshing" => "mean surface distance vs finest VOF / depth",
        _ => "mean surface distance vs finest VOF / a",
    },
    of: |r| r.errors.get("profile_distance").copied(),
};

/// An error of each run against its wall time (log-log), and the Pareto front.
fn error_against_time_plot(
    md: &mut String,
    out: &Path,
    case: &str,
    runs: &[&RunResult],
    kind: &ErrorKind,
) -> Result<(), CliError> {
    let mut points = Vec::new();
    let mut series = Vec::new();
    for (method, set) in method_sets(runs) {
        let group: Vec<(f64, f64)> = runs
            .iter()
            .filter(|r| r.spec.method == method && r.spec.set == set)
            .filter_map(|r| {
                // The reference run itself (error 0 by definition) is not a point.
                let e = (kind.of)(r).filter(|e| *e > 0.0)?;
                let t = r.summary_number("wall_time_s")?;
                points.push((r.label(), t, e));
                Some((t, e))
            })
            .collect();
        series.push(Series {
            label: format!("{method} {set}"),
            points: group,
            style: Style::Points,
        });
    }
    if points.is_empty() {
        return Ok(());
    }
    let file = format!("{case}_{}.svg", kind.suffix);
    let label = (kind.label)(case);
    let title = format!("{case}: {label} against wall time");
    plot(
        &out.join(&file),
        &title,
        "wall time (s)",
        label,
        &series,
        true,
        true,
    )
    .map_err(plot_error)?;
    let _ = writeln!(md, "![{case}: {label} against wall time]({file})\n");
    let _ = writeln!(
        md,
        "Pareto front (no other run is both faster and more accurate): {}\n",
        pareto(&points).join("; ")
    );
    Ok(())
}

/// The labels of the runs no other run beats in both wall time and error.
fn pareto(points: &[(String, f64, f64)]) -> Vec<String> {
    points
        .iter()
        .filter(|(_, t, e)| {
            !points
                .iter()
                .any(|(_, t2, e2)| (t2 < t && e2 <= e) || (t2 <= t && e2 < e))
        })
        .map(|(l, _, _)| l.clone())
        .collect()
}

/// The free surface at time t of the finest run of each method and set (`surface_<t>.csv`).
fn profile_plot(
    md: &mut String,
    out: &Path,
    case: &str,
    t: f64,
    runs: &[&RunResult],
) -> Result<(), CliError> {
    let mut series = Vec::new();
    for r in runs.iter().filter(|r| r.spec.level == 2) {
        let Some(points) = metrics::read_points(&r.dir.join(format!("surface_{t:.2}.csv"))) else {
            continue;
        };
        series.push(Series {
            label: r.label(),
            points,
            style: if r.spec.method == "vof" {
                Style::Points
            } else {
                Style::Dots
            },
        });
    }
    if series.is_empty() {
        return Ok(());
    }
    let file = format!("{case}_profile_{t:.2}.svg");
    let title = format!("{case}: free surface at t = {t:.2} s (SPH colour C = 0.5, VOF c = 0.5)");
    plot(
        &out.join(&file),
        &title,
        "x (m)",
        "y (m)",
        &series,
        false,
        false,
    )
    .map_err(plot_error)?;
    let _ = writeln!(md, "![{case} profile {t:.2}]({file})\n");
    Ok(())
}

/// The trapped air pocket of the VOF obstacle runs (`air_pocket.csv`): the largest pocket's
/// area and its mean pressure above the open air, over time.
fn air_pocket_plots(md: &mut String, out: &Path, runs: &[&RunResult]) -> Result<(), CliError> {
    let mut area = Vec::new();
    let mut pressure = Vec::new();
    for r in runs.iter().filter(|r| r.spec.method == "vof") {
        let Ok(table) = GaugeTable::read(&r.dir.join("air_pocket.csv")) else {
            continue;
        };
        let open_air = table.series("open_air_pressure");
        let relative: Vec<(f64, f64)> = table
            .series("largest_mean_pressure")
            .into_iter()
            .zip(open_air)
            .filter(|((_, p), _)| *p != 0.0)
            .map(|((t, p), (_, p0))| (t, p - p0))
            .collect();
        area.push(Series::line(r.label(), table.series("largest_area")));
        pressure.push(Series::line(r.label(), relative));
    }
    if area.is_empty() {
        return Ok(());
    }
    for (file, title, y_label, series) in [
        (
            "obstacle_air_pocket_area.svg",
            "obstacle: largest trapped air pocket (VOF)",
            "area (m²)",
            &area,
        ),
        (
            "obstacle_air_pocket_pressure.svg",
            "obstacle: mean pressure of that pocket above the open air (VOF)",
            "pressure (Pa)",
            &pressure,
        ),
    ] {
        plot(
            &out.join(file),
            title,
            "t (s)",
            y_label,
            series,
            false,
            false,
        )
        .map_err(plot_error)?;
        let _ = writeln!(md, "![{title}]({file})\n");
    }
    let _ = writeln!(md, "The single-phase SPH runs have no air, so they cannot show this pocket or its overpressure (the paper's conclusion).\n");
    Ok(())
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug)]
pub enum Style {
    /// A polyline.
    Line,
    /// Markers.
    Points,
    /// Small dots (particle clouds).
    Dots,
}

/// One series of a plot.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// Drawing style.
    pub style: Style,
}

impl Series {
    /// A series drawn as a polyline.
    pub fn line(label: String, points: Vec<(f64, f64)>) -> Self {
        Self {
            label,
            points,
            style: Style::Line,
        }
    }
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn bounds(series: &[Series], log_x: bool, log_y: bool) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &(a, b) in &s.points {
            if !(a.is_finite() && b.is_finite()) || (log_x && a <= 0.0) || (log_y && b <= 0.0) {
                continue;
            }
            x = (x.0.min(a), x.1.max(a));
            y = (y.0.min(b), y.1.max(b));
        }
    }
    if !x.0.is_finite() {
        return ((0.0, 1.0), (0.0, 1.0));
    }
    let pad = |r: (f64, f64), log: bool| {
        if log {
            (r.0 / 1.5, r.1 * 1.5)
        } else {
            let d = (r.1 - r.0).max(1e-9) * 0.05;
            (r.0 - d, r.1 + d)
        }
    };
    (pad(x, log_x), pad(y, log_y))
}

/// Draws the series into an SVG file. `log_x`/`log_y` use logarithmic axes; `equal` keeps
/// the aspect ratio of the data (for free-surface profiles).
pub fn plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    log_x: bool,
    log_y: bool,
) -> Result<(), String> {
    let root = SVGBackend::new(path, (900, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let ((x0, x1), (y0, y1)) = bounds(series, log_x, log_y);
    let mut builder = ChartBuilder::on(&root);
    builder
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60);
    macro_rules! draw {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(x_label)
                .y_desc(y_label)
                .draw()
                .map_err(|e| e.to_string())?;
            for (k, s) in series.iter().enumerate() {
                let color = PALETTE[k % PALETTE.len()];
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|(a, b)| {
                        a.is_finite()
                            && b.is_finite()
                            && (!log_x || *a > 0.0)
                            && (!log_y || *b > 0.0)
                    })
                    .collect();
                let anno = match s.style {
                    Style::Line => chart
                        .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                        .map_err(|e| e.to_string())?,
                    Style::Points => chart
                        .draw_series(pts.into_iter().map(|p| Circle::new(p, 4, color.filled())))
                        .map_err(|e| e.to_string())?,
                    Style::Dots => chart
                        .draw_series(pts.into_iter().map(|p| Circle::new(p, 1, color.filled())))
                        .map_err(|e| e.to_string())?,
                };
                anno.label(s.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(3))
                });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(|e| e.to_string())?;
        }};
    }
    match (log_x, log_y) {
        (false, false) => draw!(builder
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?),
        (true, false) => draw!(builder
            .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
            .map_err(|e| e.to_string())?),
        (false, true) => draw!(builder
            .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
            .map_err(|e| e.to_string())?),
        (true, true) => draw!(builder
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(|e| e.to_string())?),
    }
    root.present().map_err(|e| e.to_string())
}
