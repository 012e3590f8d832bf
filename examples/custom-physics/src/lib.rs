//! # A user's own physics for Ressac
//!
//! This crate adds plugins to Ressac without touching Ressac's crates, and runs a scene file
//! that names them (`scenes/custom.toml`):
//!
//! | physics | scene | type | trait |
//! |---|---|---|---|
//! | smoothing kernel | `[kernel] type = "TruncatedGaussian"` | [`TruncatedGaussian`] | `Kernel` + `KernelPlugin` |
//! | equation of state | `[eos] type = "TaitBackground"` | [`TaitBackground`] | `EquationOfState` |
//! | pair force | `[[pair_passes]] type = "MorrisViscosity"` | [`MorrisViscosity`] | `ExtraPairPass` (+ this crate's [`PairPassPlugin`]) |
//! | time integrator | `[integrator] type = "EulerCromer"` | [`EulerCromer`] | `Integrator` |
//! | gauge | `[[gauges]] type = "WallClearance"` | [`WallClearance`] | `GaugePlugin` + `Gauge` |
//! | wall model | `[wall] type = "LennardJones"` | [`LennardJones`] | `WallPlugin` + `WallModel` |
//!
//! Each type registers its scene name with `#[typetag::serde(name = "...")]`; the names are
//! found once this crate is linked into the program ([`link`]). The guide is the module
//! `ressac_core::guide`.
//!
//! Ressac's scene has no section for extra pair passes, and `ressac_core::run::run_scene`
//! builds its simulation internally. [`CustomScene`] therefore reads the scene text, takes out
//! its own `[[pair_passes]]` array, hands the rest to [`Scene::from_document`], and attaches
//! the passes after [`Scene::build_2d`]; [`run_2d`] is the time loop with gauges.

pub mod eos;
pub mod gauge;
pub mod integrator;
pub mod kernel;
pub mod pair;
pub mod stats;
pub mod wall;

pub use eos::TaitBackground;
pub use gauge::WallClearance;
pub use integrator::EulerCromer;
pub use kernel::TruncatedGaussian;
pub use pair::{MorrisViscosity, PairPassPlugin};
pub use wall::LennardJones;

use ressac_core::gauges::{Gauge, GaugeView};
use ressac_core::integrator::OdeSystem;
use ressac_core::output::RunFolder;
use ressac_core::scene::{one_line, parse_document};
use ressac_core::{DVec2, Error, Scene, SceneError, Simulation};
use std::path::Path;

/// Keeps this crate's plugin registrations in the final program, and links Ressac's bundled
/// plugin crates so a scene may mix both. Call it once before reading a scene.
pub fn link() {
    ressac_kernels::link();
    ressac_eos::link();
    ressac_integrators::link();
    ressac_boundaries::link();
}

/// The scene file of this crate: a Ressac scene plus a `[[pair_passes]]` array.
#[derive(Debug)]
pub struct CustomScene {
    /// The Ressac scene (every section but `pair_passes`).
    pub scene: Scene,
    /// The extra pair passes, in order.
    pub pair_passes: Vec<Box<dyn PairPassPlugin>>,
}

impl CustomScene {
    /// Parses and validates a scene with `key=value` overrides.
    pub fn from_toml(text: &str, overrides: &[String]) -> Result<Self, SceneError> {
        link();
        let mut document = parse_document(text, overrides)?;
        let passes = match document
            .as_table_mut()
            .and_then(|table| table.remove("pair_passes"))
        {
            Some(value) => value.try_into().map_err(|e: toml::de::Error| {
                SceneError::Parse(format!("pair_passes: {}", one_line(&e.to_string())))
            })?,
            None => Vec::new(),
        };
        Ok(Self {
            scene: Scene::from_document(document)?,
            pair_passes: passes,
        })
    }

    /// Reads a scene file.
    pub fn from_file(path: &Path, overrides: &[String]) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::Parse(format!("{}: {e}", path.display())))?;
        Self::from_toml(&text, overrides)
    }

    /// Builds the 2D simulation with the pair passes attached, and evaluates the initial
    /// derivatives again so that they include the passes.
    pub fn build_2d(&self) -> Result<Simulation<DVec2>, SceneError> {
        let mut sim = self.scene.build_2d()?;
        for pass in &self.pair_passes {
            pass.attach_2d(&self.scene, &mut sim)?;
        }
        if !self.pair_passes.is_empty() {
            sim.system
                .evaluate(sim.time)
                .map_err(|e| SceneError::Plugin {
                    plugin: "initial state".into(),
                    reason: e.to_string(),
                })?;
        }
        Ok(sim)
    }
}

/// Gauge rows of a run: `(t, one value per gauge)`.
#[derive(Clone, Debug, Default)]
pub struct GaugeLog {
    /// Column names (one per gauge of the scene).
    pub columns: Vec<String>,
    /// Rows.
    pub rows: Vec<(f64, Vec<Option<f64>>)>,
}

impl GaugeLog {
    /// The non-empty values of one column, with their times.
    pub fn series(&self, column: &str) -> Vec<(f64, f64)> {
        let Some(k) = self.columns.iter().position(|c| c == column) else {
            return Vec::new();
        };
        self.rows
            .iter()
            .filter_map(|(t, values)| values[k].map(|v| (*t, v)))
            .collect()
    }
}

/// The gauge view of a simulation (what a gauge may read).
pub fn gauge_view<'a>(
    scene: &Scene,
    sim: &'a Simulation<DVec2>,
    kernel: &'a dyn Fn(f64) -> f64,
) -> GaugeView<'a, DVec2> {
    GaugeView {
        time: sim.time,
        particles: &sim.system.particles,
        grid: &sim.system.grid,
        spacing: sim.system.parameters.spacing,
        support_radius: sim.system.force.support_radius(),
        kernel,
        tank_size: DVec2::new(scene.tank.size[0], scene.tank.size[1]),
        tank_roof: scene.tank.roof,
        tank_displacement: sim.system.tank_displacement(sim.time),
        reference_density: sim.system.parameters.reference_density,
        gravity: DVec2::from_slice(&sim.system.parameters.gravity),
    }
}

/// Runs a 2D scene to `run.end_time`, measuring the gauges every `run.gauge_interval` (and
/// writing `gauges.csv` into `out` when given). Returns the simulation at the end time and
/// the gauge rows. A run stopped by a watchdog returns its error.
pub fn run_2d(
    custom: &CustomScene,
    out: Option<&Path>,
) -> Result<(Simulation<DVec2>, GaugeLog), Error> {
    let scene = &custom.scene;
    let mut sim = custom.build_2d()?;
    let mut gauges: Vec<Box<dyn Gauge<DVec2>>> =
        scene.gauges.iter().map(|g| g.build_2d()).collect();
    let mut log = GaugeLog {
        columns: scene
            .gauges
            .iter()
            .map(|g| g.column().to_string())
            .collect(),
        rows: Vec::new(),
    };
    let mut folder = match out {
        Some(dir) => Some(RunFolder::create(dir, &log.columns)?),
        None => None,
    };
    let end = scene.run.end_time;
    let interval = scene.run.gauge_interval;
    let eps = 1e-9 * end.max(1.0);
    let mut k = 0u64;
    loop {
        if sim.time >= k as f64 * interval - eps {
            let force = &*sim.system.force;
            let kernel = |r: f64| force.kernel_value(r);
            let view = gauge_view(scene, &sim, &kernel);
            let values: Vec<Option<f64>> = gauges.iter_mut().map(|g| g.measure(&view)).collect();
            if let Some(folder) = folder.as_mut() {
                folder.gauge_row(sim.time, &values)?;
            }
            log.rows.push((sim.time, values));
            k += 1;
        }
        if sim.time >= end - eps {
            break;
        }
        sim.advance((k as f64 * interval).min(end))?;
    }
    if let Some(folder) = folder.as_mut() {
        folder.flush()?;
    }
    Ok((sim, log))
}
