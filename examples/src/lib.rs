//! The `ressac` command line's library: running a scene file (SPH or VOF) into a run folder,
//! the error metrics against experiment and reference, and the reports.

pub mod bench_case;
pub mod metrics;
pub mod plots;
pub mod stability;
pub mod validate;

use ressac_core::scene::parse_document;
use ressac_core::{Error, Scene, SceneError};
use serde_json::Value;
use std::path::Path;

/// Links the plugin crates so their scene names are registered.
pub fn link_plugins() {
    ressac_kernels::link();
    ressac_eos::link();
    ressac_integrators::link();
    ressac_boundaries::link();
}

/// Why `ressac run` failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input or I/O.
    #[error("{0}")]
    Input(String),
    /// The run started and stopped with a diagnosis (its folder holds what was measured).
    #[error("{0}")]
    Stopped(String),
}

impl From<SceneError> for CliError {
    fn from(e: SceneError) -> Self {
        CliError::Input(e.to_string())
    }
}

impl From<Error> for CliError {
    fn from(e: Error) -> Self {
        CliError::Input(e.to_string())
    }
}

/// Ressac's recommended plugin set as `--set` overrides (applied over a case's scene).
pub fn recommended_set() -> Result<Vec<String>, CliError> {
    Ok(validate::RESSAC_SET.iter().map(|s| s.to_string()).collect())
}

/// Reads a scene file, applies `key=value` overrides and validates it.
pub fn load_scene(path: &Path, overrides: &[String]) -> Result<Scene, CliError> {
    link_plugins();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("scene file {}: {e}", path.display())))?;
    Ok(Scene::from_toml(&text, overrides)?)
}

/// Runs a scene file into `out` and returns its summary (with the errors added).
pub fn run_file(
    path: &Path,
    overrides: &[String],
    out: &Path,
    progress: &mut (dyn FnMut(f64, f64) + Send),
) -> Result<Value, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("scene file {}: {e}", path.display())))?;
    run_text(&text, overrides, out, progress)
}

/// Runs a scene given as TOML text (SPH or VOF, from its `method`) into `out`.
pub fn run_text(
    text: &str,
    overrides: &[String],
    out: &Path,
    progress: &mut (dyn FnMut(f64, f64) + Send),
) -> Result<Value, CliError> {
    link_plugins();
    let document = parse_document(text, overrides)?;
    let method = document
        .get("method")
        .and_then(|m| m.as_str())
        .unwrap_or("sph")
        .to_string();
    match method.as_str() {
        "sph" => {
            let scene = Scene::from_document(document)?;
            let outcome =
                ressac_core::run::run_scene(&scene, out, &mut |p| progress(p.time, p.end_time))?;
            let mut summary = outcome.summary;
            let reference = case_reference(&scene);
            add_errors(&mut summary, out, reference.as_ref())?;
            if let Some(failure) = outcome.failure {
                return Err(CliError::Stopped(failure.to_string()));
            }
            Ok(summary)
        }
        "vof" => {
            let scene: ressac_vof::VofScene =
                document.try_into().map_err(|e: toml::de::Error| {
                    CliError::Input(format!(
                        "scene file: {}",
                        ressac_core::scene::one_line(&e.to_string())
                    ))
                })?;
            scene
                .validate()
                .map_err(|e| CliError::Input(e.to_string()))?;
            let mut vof_progress = |t: f64, end: f64| progress(t, end);
            ressac_vof::run(&scene, out, &mut vof_progress)
                .map_err(|e| CliError::Stopped(e.to_string()))?;
            let mut summary = read_summary(out)?;
            let reference = scene.water.first().map(|w| CaseReference {
                case: scene.case.name().to_string(),
                column_width: w.x_max - w.x_min,
                tank_width: scene.obstacle.first().map_or(scene.tank.width, |o| o.x_min),
                gravity: scene.fluids.gravity.abs(),
            });
            add_errors(&mut summary, out, reference.as_ref())?;
            Ok(summary)
        }
        other => Err(CliError::Input(format!(
            "scene field `method` = \"{other}\": unknown method (known: sph, vof)"
        ))),
    }
}

/// What error metrics need to know about a case.
#[derive(Clone, Debug)]
pub struct CaseReference {
    /// `dam_break`, `sloshing` or `obstacle`.
    pub case: String,
    /// Dam-break column width a, m.
    pub column_width: f64,
    /// The front is compared with Martin & Moyce up to this abscissa (the right wall, or
    /// the obstacle's left face), m.
    pub tank_width: f64,
    /// |g|.
    pub gravity: f64,
}

fn case_reference(scene: &Scene) -> Option<CaseReference> {
    let case = scene.case.clone()?;
    let column_width = scene.fluid.first().map(|b| b.max[0] - b.min[0])?;
    Some(CaseReference {
        case,
        column_width,
        tank_width: scene
            .obstacles
            .first()
            .map_or(scene.tank.size[0], |o| o.min[0]),
        gravity: scene.gravity_magnitude(),
    })
}

/// Reads a run folder's `summary.json`.
pub fn read_summary(dir: &Path) -> Result<Value, CliError> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    serde_json::from_str(&text).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))
}

/// Creates an output folder (and its parents).
pub fn create_output_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::Input(format!("{}: {e}", dir.display())))
}

/// A run of a series (validation matrix or stability suite): an embedded scene file and its
/// overrides, run into `dir`, or, with `reuse`, taken from `dir` when its `spec.json` records
/// the same scene and overrides and a `summary.json` exists. Returns the summary (when one
/// was written) and the failure message of a stopped run.
pub fn run_or_reuse(
    scene_name: &str,
    scene_text: &str,
    overrides: &[String],
    dir: &Path,
    reuse: bool,
    progress: &mut (dyn FnMut(f64, f64) + Send),
) -> Result<(Option<Value>, Option<String>), CliError> {
    let spec = serde_json::json!({ "scene": scene_name, "overrides": overrides });
    let recorded = std::fs::read_to_string(dir.join("spec.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(&t).ok());
    if reuse && recorded.as_ref() == Some(&spec) {
        if let Ok(summary) = read_summary(dir) {
            let failure = match summary.get("failure") {
                Some(Value::String(m)) => Some(m.clone()),
                Some(Value::Object(f)) => f
                    .get("message")
                    .and_then(|m| m.as_str())
                    .map(str::to_string),
                _ => None,
            };
            return Ok((Some(summary), failure));
        }
    }
    create_output_dir(dir)?;
    std::fs::write(dir.join("spec.json"), spec.to_string())
        .map_err(|e| CliError::Input(format!("{}: {e}", dir.display())))?;
    let outcome = run_text(scene_text, overrides, dir, progress);
    Ok((read_summary(dir).ok(), outcome.err().map(|e| e.to_string())))
}

/// Computes the case's errors from `gauges.csv` and writes them into `summary.json`.
pub fn add_errors(
    summary: &mut Value,
    out: &Path,
    reference: Option<&CaseReference>,
) -> Result<(), CliError> {
    let Some(reference) = reference else {
        return Ok(());
    };
    let table = metrics::GaugeTable::read(&out.join("gauges.csv")).map_err(CliError::Input)?;
    let mut errors = serde_json::Map::new();
    if reference.case == "dam_break" || reference.case == "obstacle" {
        let front = table.series("x_front");
        if let Some(e) = metrics::front_error(
            &front,
            reference.column_width,
            reference.gravity,
            reference.tank_width,
        ) {
            errors.insert("front_rms_raw".into(), e.raw.into());
            errors.insert("front_rms_shifted".into(), e.shifted.into());
            errors.insert("front_shift".into(), e.shift.into());
            errors.insert("front_stations_reached".into(), (e.reached as u64).into());
            errors.insert("front_stations".into(), (e.stations as u64).into());
        }
    }
    summary["errors"] = Value::Object(errors);
    let path = out.join("summary.json");
    std::fs::write(&path, serde_json::to_string_pretty(summary).expect("json"))
        .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    Ok(())
}
