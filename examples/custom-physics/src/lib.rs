//! # A user's own physics for Ressac
//!
//! This crate adds plugins to Ressac without touching Ressac's crates, and runs a scene file
//! that names them (`scenes/custom.toml`):
//!
//! | physics | scene | type | trait |
//! |---|---|---|---|
//! | smoothing kernel | `[kernel] type = "TruncatedGaussian"` | [`TruncatedGaussian`] | `Kernel` + `kernel_plugin!` |
//! | equation of state | `[eos] type = "TaitBackground"` | [`TaitBackground`] | `EquationOfState` |
//! | pair force | `[[pair_passes]] type = "MorrisViscosity"` | [`MorrisViscosity`] | `ExtraPairPass` + `PairPassPlugin` |
//! | time integrator | `[integrator] type = "EulerCromer"` | [`EulerCromer`] | `Integrator` |
//! | gauge | `[[gauges]] type = "WallClearance"` | [`WallClearance`] | `Gauge` + `gauge_plugin!` |
//! | wall model | `[wall] type = "LennardJones"` | [`LennardJones`] | `WallModel` + `wall_plugin!` |
//!
//! Each type registers its scene name with one line (`ressac_core::kernel_plugin!`,
//! `wall_plugin!`, `gauge_plugin!`, or `#[typetag::serde(name = "...")]` on the impl); the
//! names are found once this crate is linked into the program ([`link`]). The scene is an
//! ordinary Ressac scene (the pair pass goes in its `[[pair_passes]]` array) and runs with
//! Ressac's own runner ([`run_2d`]). The guide is the module `ressac_core::guide`.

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
pub use pair::MorrisViscosity;
pub use wall::LennardJones;

use ressac_core::gauges::GaugeTable;
use ressac_core::run::run_built;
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

/// Reads a scene (TOML text with `key=value` overrides) that may name this crate's plugins
/// beside Ressac's.
pub fn scene_from_toml(text: &str, overrides: &[String]) -> Result<Scene, SceneError> {
    link();
    Scene::from_toml(text, overrides)
}

/// Reads a scene file.
pub fn scene_from_file(path: &Path, overrides: &[String]) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::Parse(format!("{}: {e}", path.display())))?;
    scene_from_toml(&text, overrides)
}

/// Runs a 2D scene into the run folder `out` with Ressac's own runner
/// ([`ressac_core::run::run_built`]: gauges, profiles, VTK and `summary.json` as for any
/// scene), and gives back the simulation at its end with the gauges it wrote. A run stopped
/// by a watchdog returns its error (its folder keeps what it measured).
pub fn run_2d(scene: &Scene, out: &Path) -> Result<(Simulation<DVec2>, GaugeTable), Error> {
    let sim = scene.build_2d()?;
    let (outcome, sim) = run_built(scene, sim, out, &mut |_| {}, &mut |_, _| {})?;
    if let Some(failure) = outcome.failure {
        return Err(failure.into());
    }
    let gauges = out.join("gauges.csv");
    let table = GaugeTable::read(&gauges).map_err(|e| Error::io(&gauges, e))?;
    Ok((sim, table))
}
