//! The errors of each run of the matrix, by name:
//!
//! - `front_rms_raw`, `front_rms_shifted`, `front_shift` (dam break and obstacle): the front
//!   against Martin & Moyce, up to the right wall or the obstacle;
//! - `wall_height_rms_vs_vof` (sloshing): the RMS of the `y_left`, `y_right` differences
//!   against the finest VOF run over 0 ≤ t ≤ 3.5 s, over the water depth;
//!   `first_roof_contact`, s;
//! - `h_left_rms_vs_vof`, `h_right_rms_vs_vof` (obstacle): the wall heights against the
//!   finest VOF run, over the column height; `wet_region_difference_0.20` and `_0.35`: the
//!   area wet in only one of the run and the finest VOF run, over the water area;
//! - `level_rms_H1` … `level_rms_H4`, `level_inside_H2` … `_H4`, `level_rms_mean` (the mean
//!   over H2–H4), `impact_time`, `impact_time_error`, `peak_filtered_P1` … `_P4`,
//!   `plateau_P1` … `plateau_P4`, `plateau_ratio_P1` … `_P4` and `after_run_up_ratio_P1`
//!   … `_P4` (simulated over measured) (case 4, Lobovsky et al. 2014; [`crate::lobovsky`] defines them), against experiment;
//! - `profile_mean_<t>`, `profile_max_<t>` (every case): the mean and largest distance between
//!   the run's free surface and the finest VOF run's at each profile time
//!   ([`crate::metrics::curve_distance`]), over the case's length scale, and
//!   `profile_distance`, the mean of the mean distances over the profile times.

use super::wet_region::WetMask;
use super::{RunResult, COLUMN_WIDTH};
use crate::metrics::{
    curve_distance, first_contact, front_error, read_points, rms_difference, CsvError, GaugeTable,
};
use crate::CliError;
use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;

/// Water depth of the sloshing tank, m.
const SLOSHING_DEPTH: f64 = 0.12;
/// The times of the obstacle case's wet-region comparison, s.
pub const WET_REGION_TIMES: [f64; 2] = [0.20, 0.35];

/// The free-surface profile times of a case, s (the scenes' `output.surface_times`).
pub fn profile_times(case: &str) -> &'static [f64] {
    match case {
        "sloshing" => &[0.45, 0.60, 0.75, 0.96, 1.23, 1.65, 1.83, 2.00, 2.31],
        "obstacle" => &[0.20, 0.35],
        "lobovsky" => &[0.4, 0.6, 0.8],
        _ => &[0.2, 0.4, 0.6, 0.8],
    }
}

/// The length that scales a case's profile distances, m: the water depth of the sloshing
/// tank, the column width a of the dam breaks.
pub fn profile_scale(case: &str) -> f64 {
    match case {
        "sloshing" => SLOSHING_DEPTH,
        "lobovsky" => crate::lobovsky::DEPTH,
        _ => COLUMN_WIDTH,
    }
}

/// The finest completed VOF run of a case: the reference of the SPH runs.
struct VofReference {
    gauges: GaugeTable,
    dir: PathBuf,
}

/// Fills every result's `errors`; a run file that does not read is an error naming it.
pub fn compute(results: &mut [RunResult]) -> Result<(), CliError> {
    let mut references = HashMap::new();
    for case in super::CASES {
        if let Some(r) = super::finest_vof(results.iter().filter(|r| r.spec.case == case)) {
            let reference = VofReference {
                gauges: r.gauges()?,
                dir: r.dir.clone(),
            };
            references.insert(case, reference);
        }
    }
    for r in results.iter_mut() {
        let table = r.gauges()?;
        let mut errors = BTreeMap::new();
        let reference = references.get(r.spec.case);
        match r.spec.case {
            "sloshing" => sloshing_errors(&table, reference, &mut errors),
            "obstacle" => {
                front_errors(&table, 2.0 * COLUMN_WIDTH, &mut errors);
                obstacle_errors(r, &table, reference, &mut errors)?;
            }
            "lobovsky" => lobovsky_errors(r, &table, &mut errors)?,
            _ => front_errors(&table, 4.0 * COLUMN_WIDTH, &mut errors),
        }
        if let Some(reference) = reference {
            profile_errors(r, reference, &mut errors)?;
        }
        r.errors = errors;
    }
    Ok(())
}

/// The front against Martin & Moyce up to `limit` (the right wall, or the obstacle).
fn front_errors(table: &GaugeTable, limit: f64, errors: &mut BTreeMap<String, f64>) {
    let front = table.series("x_front");
    if let Some(f) = front_error(&front, COLUMN_WIDTH, 9.81, limit) {
        errors.insert("front_rms_raw".into(), f.raw);
        errors.insert("front_rms_shifted".into(), f.shifted);
        errors.insert("front_shift".into(), f.shift);
    }
}

fn sloshing_errors(
    table: &GaugeTable,
    reference: Option<&VofReference>,
    errors: &mut BTreeMap<String, f64>,
) {
    if let Some(reference) = reference {
        let difference = |column: &str| {
            rms_difference(&table.series(column), &reference.gauges.series(column), 3.5)
        };
        if let (Some(l), Some(r)) = (difference("y_left"), difference("y_right")) {
            errors.insert(
                "wall_height_rms_vs_vof".into(),
                ((l * l + r * r) / 2.0).sqrt() / SLOSHING_DEPTH,
            );
        }
    }
    if let Some(t) = first_contact(&table.series("roof_contact")) {
        errors.insert("first_roof_contact".into(), t);
    }
}

fn obstacle_errors(
    run: &RunResult,
    table: &GaugeTable,
    reference: Option<&VofReference>,
    errors: &mut BTreeMap<String, f64>,
) -> Result<(), CliError> {
    let Some(reference) = reference else {
        return Ok(());
    };
    let height = 2.0 * COLUMN_WIDTH;
    for column in ["h_left", "h_right"] {
        let difference = rms_difference(
            &table.series(column),
            &reference.gauges.series(column),
            10.0,
        );
        if let Some(d) = difference {
            errors.insert(format!("{column}_rms_vs_vof"), d / height);
        }
    }
    let tank = [4.0 * COLUMN_WIDTH, 4.0 * COLUMN_WIDTH];
    let water_area = 2.0 * COLUMN_WIDTH * COLUMN_WIDTH;
    for t in WET_REGION_TIMES {
        if let (Some(wet), Some(vof)) = (
            WetMask::read(&run.dir, t, tank).map_err(CliError::Input)?,
            WetMask::read(&reference.dir, t, tank).map_err(CliError::Input)?,
        ) {
            errors.insert(
                format!("wet_region_difference_{t:.2}"),
                wet.symmetric_difference(&vof) / water_area,
            );
        }
    }
    Ok(())
}

/// Case 4 against the experiment: water levels, impact time, peaks and plateaus (the
/// pressures from the probes' own-interval files when the run has them).
fn lobovsky_errors(
    run: &RunResult,
    table: &GaugeTable,
    errors: &mut BTreeMap<String, f64>,
) -> Result<(), CliError> {
    if table.rows.is_empty() {
        return Ok(());
    }
    let density = run.reference_density();
    let sampled = crate::lobovsky::sampled_sensors(&run.dir).map_err(input)?;
    let comparison = crate::lobovsky::compare(table, &sampled, density).map_err(input)?;
    let mut downstream = Vec::new();
    for level in &comparison.levels {
        if level.rms.is_finite() {
            errors.insert(format!("level_rms_{}", level.gauge), level.rms);
            if level.gauge != "H1" {
                downstream.push(level.rms);
            }
        }
        if let Some(share) = level.inside_envelope {
            errors.insert(format!("level_inside_{}", level.gauge), share);
        }
    }
    if downstream.len() == 3 {
        errors.insert(
            "level_rms_mean".into(),
            downstream.iter().sum::<f64>() / 3.0,
        );
    }
    if let (Some(simulated), measured) = comparison.impact_time {
        errors.insert("impact_time".into(), simulated);
        errors.insert("impact_time_error".into(), simulated - measured);
    }
    for sensor in &comparison.sensors {
        let name = &sensor.sensor;
        if sensor.peak_filtered.0.is_finite() {
            errors.insert(format!("peak_filtered_{name}"), sensor.peak_filtered.0);
        }
        if sensor.plateau.0.is_finite() {
            errors.insert(format!("plateau_{name}"), sensor.plateau.0);
            errors.insert(
                format!("plateau_ratio_{name}"),
                sensor.plateau.0 / sensor.plateau.1,
            );
        }
        if sensor.after_run_up.0.is_finite() {
            errors.insert(
                format!("after_run_up_ratio_{name}"),
                sensor.after_run_up.0 / sensor.after_run_up.1,
            );
        }
    }
    Ok(())
}

/// The distance of the run's free surface to the reference's at each profile time both have.
fn profile_errors(
    run: &RunResult,
    reference: &VofReference,
    errors: &mut BTreeMap<String, f64>,
) -> Result<(), CliError> {
    let scale = profile_scale(run.spec.case);
    let mut means = Vec::new();
    for &t in profile_times(run.spec.case) {
        let file = format!("surface_{t:.2}.csv");
        let (Some(surface), Some(vof)) = (
            read_points(&run.dir.join(&file)).map_err(input)?,
            read_points(&reference.dir.join(&file)).map_err(input)?,
        ) else {
            continue;
        };
        if let Some(d) = curve_distance(&surface, &vof) {
            errors.insert(format!("profile_mean_{t:.2}"), d.mean / scale);
            errors.insert(format!("profile_max_{t:.2}"), d.max / scale);
            means.push(d.mean / scale);
        }
    }
    if !means.is_empty() {
        errors.insert(
            "profile_distance".into(),
            means.iter().sum::<f64>() / means.len() as f64,
        );
    }
    Ok(())
}

/// A file of a run folder that does not read, as the command's input error.
fn input(e: CsvError) -> CliError {
    CliError::Input(e.to_string())
}

/// The main error of a run for its case (used for the Pareto plot and convergence orders):
/// dam break, the shifted front error; sloshing, the wall-height error against VOF;
/// obstacle, the mean wet-region difference, or the shifted front error without it; case 4,
/// the mean RMS of the water levels H2–H4 against experiment.
pub fn main_error(r: &RunResult) -> Option<f64> {
    let get = |key: &str| r.errors.get(key).copied();
    match r.spec.case {
        "sloshing" => get("wall_height_rms_vs_vof"),
        "obstacle" => match (
            get("wet_region_difference_0.20"),
            get("wet_region_difference_0.35"),
        ) {
            (Some(a), Some(b)) => Some(0.5 * (a + b)),
            _ => get("front_rms_shifted"),
        },
        "lobovsky" => get("level_rms_mean"),
        _ => get("front_rms_shifted"),
    }
}
