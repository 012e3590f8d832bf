//! `summary.json`, the record of one SPH run: what was run (scene, plugins, parameters,
//! resolution), how it ended, how long it took and where the time went, the diagnostics
//! sampled at gauge times, the checkpoints written and the one the run continued from, and
//! the errors against the case's reference data that the caller adds. [`crate::run`] fills it in at the end of a run; readers deserialise it with serde.
//!
//! Numbers that are not finite (the smallest time step of a run that took none) are written
//! as `null`.

use crate::error::RunError;
use crate::pair_terms::{DiffusionChoice, ViscosityChoice};
use crate::run::{peak_memory_bytes, Diagnostics, RunContext, WallPenetration};
use crate::scene::Scene;
use crate::simulation::{MotionFrame, Simulation, SprayRecord, StageTimes, TimeStepStats};
use crate::vector::Vector;
use serde::{Deserialize, Serialize};
use std::time::Duration;

/// The content of `summary.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Summary {
    /// The scene's name.
    pub scene: String,
    /// The reference case the scene is (`dam_break`, `sloshing`, `obstacle`), if any.
    pub case: Option<String>,
    /// `sph`.
    pub method: String,
    /// Space dimension, 2 or 3.
    pub dimension: usize,
    /// Whether the run reached its end time.
    pub status: RunStatus,
    /// The diagnosis of a stopped run.
    pub failure: Option<FailureSummary>,
    /// Particle spacing and counts.
    pub resolution: ResolutionSummary,
    /// The plugins as the scene named them, and the interaction pass they made.
    pub plugins: PluginSummary,
    /// The physical and run-control parameters in effect.
    pub parameters: ParameterSummary,
    /// Worker threads.
    pub threads: usize,
    /// Simulated time reached, s.
    pub simulated_time: f64,
    /// Wall time of the time loop, s.
    pub wall_time_s: f64,
    /// Wall time spent building the simulation, s, with its relaxation before t = 0
    /// (`run.relaxation_time`); 0 when the caller built it.
    pub build_time_s: f64,
    /// Time steps taken.
    pub steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Particles × steps per second of wall time.
    pub particle_steps_per_second: f64,
    /// Pair interactions per second of wall time.
    pub interactions_per_second: f64,
    /// Peak resident memory of the process, bytes (0 where unknown).
    pub peak_memory_bytes: u64,
    /// Share of the stage times in their sum.
    pub stage_share: StageShare,
    /// Which criterion bound the time step, and the extreme steps.
    pub time_step: TimeStepSummary,
    /// Relative change of the fluid mass between the first and the last gauge time.
    pub mass_error: f64,
    /// The scene's warnings and those the run raised.
    pub warnings: Vec<String>,
    /// Diagnostics sampled at gauge times.
    pub diagnostics: DiagnosticsSummary,
    /// Errors against the case's reference data, added by the caller that knows the data
    /// (empty otherwise).
    #[serde(default)]
    pub errors: CaseErrors,
    /// What was run and by which program, to run it again.
    #[serde(default)]
    pub run_record: RunRecord,
    /// The checkpoint this run continued from (`ressac run --restart`), if it did.
    #[serde(default)]
    pub restarted_from: Option<RestartRecord>,
    /// The checkpoints this run wrote (with `run.checkpoint_interval` set).
    #[serde(default)]
    pub checkpoints: Option<CheckpointSummary>,
}

/// The checkpoint a run continued from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RestartRecord {
    /// Its file in the run folder.
    pub checkpoint: String,
    /// The simulated time it holds, s.
    pub time: f64,
    /// The steps taken up to it.
    pub step: u64,
    /// Its format version.
    pub format_version: u32,
    /// Wall time of the run up to it, s (included in `wall_time_s`).
    pub wall_time_before_s: f64,
}

/// The checkpoints a run wrote (the file holds the last one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckpointSummary {
    /// The file, in the run folder.
    pub file: String,
    /// `run.checkpoint_interval`, s.
    pub interval: f64,
    /// Checkpoints written by this run (since its restart, for a restarted run).
    pub written: u64,
    /// Simulated time of the last one, s.
    pub last_time: Option<f64>,
    /// Step of the last one.
    pub last_step: Option<u64>,
    /// Size of the last one, bytes.
    pub bytes: u64,
    /// Its size per particle (fluid and wall), bytes.
    pub bytes_per_particle: f64,
    /// Wall time spent writing checkpoints, s (part of the output stage).
    pub write_time_s: f64,
    /// Wall time of the last write, s.
    pub last_write_time_s: f64,
}

/// What a run folder needs to be run again: the scene as run and the program that ran it.
/// `ressac rerun DIR` reads it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The scene as run (after every `--with` fragment and `--set` override), as TOML with
    /// every default filled in.
    pub scene: String,
    /// The overrides as given (`key=value`, a fragment's keys first), already in `scene`.
    pub overrides: Vec<String>,
    /// The Ressac version (`CARGO_PKG_VERSION`).
    pub version: String,
    /// The git commit the program was built from, or "unknown".
    pub commit: String,
    /// Hardware threads of the machine (`run.threads` defaults to them).
    pub machine_threads: usize,
}

impl RunRecord {
    /// The record of a run of `scene` by this version of Ressac; the caller that read the
    /// scene adds the overrides and, when its build knows it, the commit.
    pub fn of(scene: &Scene) -> Self {
        Self::new(toml::to_string(scene).unwrap_or_else(|e| format!("# not serialisable: {e}")))
    }

    /// The record of a run of the scene `scene` (TOML text) by this version of Ressac.
    pub fn new(scene: String) -> Self {
        Self {
            scene,
            overrides: Vec::new(),
            version: env!("CARGO_PKG_VERSION").into(),
            commit: "unknown".into(),
            machine_threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
        }
    }
}

/// Sustained density variation above which a run warns that its sound speed is too low.
/// A sound speed c0 = 10 √(g H) keeps the hydrostatic compression at g H / c0² = 1 %
/// (Monaghan 1994, J. Comput. Phys. 110); the flow may add as much again before the weakly
/// compressible assumption is in doubt.
pub const SUSTAINED_DENSITY_VARIATION_LIMIT: f64 = 0.02;

impl Summary {
    /// The summary of a run that ended after `wall_time` (with `failure` if it stopped); its
    /// `errors` are left empty for the caller.
    pub(crate) fn of_run<V: Vector>(
        context: &RunContext,
        sim: &Simulation<V>,
        diagnostics: &Diagnostics,
        wall_time: Duration,
        failure: Option<&RunError>,
    ) -> Summary {
        let scene = context.scene;
        let system = &sim.system;
        let wall_time = wall_time.as_secs_f64();
        let per_second = |count: f64| {
            if wall_time > 0.0 {
                count / wall_time
            } else {
                0.0
            }
        };
        // Spray taken out of an open tank is mass that left, not mass lost by the scheme.
        let mass_error = if diagnostics.initial_mass > 0.0 {
            (diagnostics.final_mass + sim.spray.mass - diagnostics.initial_mass)
                / diagnostics.initial_mass
        } else {
            0.0
        };
        let mut warnings = scene.warnings();
        // The window is the gravity time √(H/g) of the depth H that sets c0.
        let window = (scene.water_height() / scene.gravity_magnitude().max(1e-300)).sqrt();
        let sustained_density_variation = diagnostics.sustained_density_variation(window);
        if sustained_density_variation > SUSTAINED_DENSITY_VARIATION_LIMIT {
            warnings.push(format!(
                "density varied by more than {:.1} % for {:.3} s (limit {:.0} % held for √(H/g)): the sound speed c0 = {:.2} m/s is too low for this flow to be weakly compressible; raise physics.sound_speed_factor",
                100.0 * sustained_density_variation,
                window,
                100.0 * SUSTAINED_DENSITY_VARIATION_LIMIT,
                system.parameters.physical.sound_speed
            ));
        }
        Summary {
            scene: scene.name.clone(),
            case: scene.case.clone(),
            method: "sph".into(),
            dimension: scene.dimension,
            status: match failure {
                Some(e) if e.is_interrupted() => RunStatus::Interrupted,
                Some(_) => RunStatus::Stopped,
                None => RunStatus::Completed,
            },
            failure: failure.map(FailureSummary::from),
            resolution: ResolutionSummary::of(sim),
            plugins: PluginSummary::of(scene, sim),
            parameters: ParameterSummary::of(scene, sim),
            threads: context.threads,
            simulated_time: sim.time,
            wall_time_s: wall_time,
            build_time_s: context.build_time.as_secs_f64(),
            steps: sim.step,
            rhs_evaluations: system.evaluations,
            particle_steps_per_second: per_second(system.particles.len() as f64 * sim.step as f64),
            interactions_per_second: per_second(system.interactions as f64),
            peak_memory_bytes: peak_memory_bytes(),
            stage_share: (&sim.stage_times).into(),
            time_step: (&sim.time_steps).into(),
            mass_error,
            warnings,
            diagnostics: DiagnosticsSummary {
                energy_drift: diagnostics.energy_drift,
                max_energy_growth: diagnostics.max_energy_growth,
                max_density_variation: diagnostics.max_density_variation,
                sustained_density_variation,
                max_particles_outside_tank: diagnostics.max_outside_tank,
                deepest_wall_penetration: diagnostics.deepest_wall_penetration.clone(),
                wall_guard: sim.wall_guard.clone(),
                spray: sim.spray.clone(),
                min_neighbours: system.last_stats.min_neighbours.1,
            },
            errors: Default::default(),
            run_record: RunRecord::of(scene),
            restarted_from: None,
            checkpoints: None,
        }
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// It reached its end time.
    Completed,
    /// A watchdog stopped it.
    Stopped,
    /// It was asked to stop (SIGINT or SIGTERM) before its end time.
    Interrupted,
}

/// The diagnosis of a stopped run (the fields of [`RunError`] and its message).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FailureSummary {
    /// The whole message.
    pub message: String,
    /// Step at which the failure was detected.
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
    /// The particle's stable id, or `-`.
    pub particle: String,
    /// The quantity that failed.
    pub quantity: String,
    /// What went wrong and the likely cause.
    pub reason: String,
}

impl From<&RunError> for FailureSummary {
    fn from(error: &RunError) -> Self {
        Self {
            message: error.to_string(),
            step: error.step,
            time: error.time,
            particle: error.particle.clone(),
            quantity: error.quantity.clone(),
            reason: error.reason.clone(),
        }
    }
}

/// Particle spacing and counts.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ResolutionSummary {
    /// Particle spacing Δx, m.
    pub spacing: f64,
    /// Smoothing length h, m.
    pub smoothing_length: f64,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Wall and obstacle particles.
    pub boundary_particles: usize,
    /// All particles.
    pub particles: usize,
}

impl ResolutionSummary {
    /// The resolution of a simulation.
    pub fn of<V: Vector>(sim: &Simulation<V>) -> Self {
        let system = &sim.system;
        let p = &system.particles;
        Self {
            spacing: system.parameters.physical.spacing,
            smoothing_length: system.parameters.physical.smoothing_length,
            fluid_particles: p.fluid_count,
            boundary_particles: p.boundary_count(),
            particles: p.len(),
        }
    }
}

/// The plugins as the scene named them (their scene-file tables) and the interaction pass
/// they made.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PluginSummary {
    /// `[kernel]`.
    pub kernel: Option<serde_json::Value>,
    /// `[eos]`.
    pub eos: Option<serde_json::Value>,
    /// `[integrator]`.
    pub integrator: Option<serde_json::Value>,
    /// `[wall]`.
    pub wall: Option<serde_json::Value>,
    /// `[viscosity]`.
    pub viscosity: ViscosityChoice,
    /// `[density_diffusion]`.
    pub density_diffusion: DiffusionChoice,
    /// `[tank.motion]`, if the tank moves.
    pub motion: Option<serde_json::Value>,
    /// How the tank motion enters the equations.
    pub motion_frame: MotionFrame,
    /// The interaction pass's own description.
    pub interaction_pass: String,
    /// Right-hand-side evaluations per time step of the integrator.
    pub evaluations_per_step: usize,
}

impl PluginSummary {
    /// The plugins of `scene` and the pass `sim` runs.
    pub fn of<V: Vector>(scene: &Scene, sim: &Simulation<V>) -> Self {
        Self {
            kernel: serde_json::to_value(&scene.kernel).ok(),
            eos: serde_json::to_value(&scene.eos).ok(),
            integrator: serde_json::to_value(&scene.integrator).ok(),
            wall: serde_json::to_value(&scene.wall).ok(),
            viscosity: scene.viscosity,
            density_diffusion: scene.density_diffusion,
            motion: scene
                .tank
                .motion
                .as_ref()
                .and_then(|m| serde_json::to_value(m).ok()),
            motion_frame: scene.tank.frame,
            interaction_pass: sim.system.force.describe(),
            evaluations_per_step: sim.integrator.evaluations_per_step(),
        }
    }
}

/// The physical and run-control parameters in effect.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ParameterSummary {
    /// Rest density ρ0, kg/m³.
    pub reference_density: f64,
    /// Reference sound speed c0, m/s.
    pub sound_speed: f64,
    /// Gravity vector, m/s².
    pub gravity: Vec<f64>,
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
    /// h / Δx.
    pub smoothing_ratio: f64,
    /// Layers of wall particles.
    pub wall_layers: usize,
    /// CFL number.
    pub cfl: f64,
    /// The fixed time step, s, if any.
    pub fixed_time_step: Option<f64>,
    /// End time, s.
    pub end_time: f64,
    /// Interval between gauge rows, s.
    pub gauge_interval: f64,
}

impl ParameterSummary {
    /// The parameters of `scene` as `sim` uses them.
    pub fn of<V: Vector>(scene: &Scene, sim: &Simulation<V>) -> Self {
        let parameters = &sim.system.parameters;
        Self {
            reference_density: parameters.physical.density,
            sound_speed: parameters.physical.sound_speed,
            gravity: scene.physics.gravity.clone(),
            kinematic_viscosity: scene.physics.kinematic_viscosity,
            smoothing_ratio: scene.resolution.smoothing_ratio,
            wall_layers: scene.wall_layers(),
            cfl: scene.run.cfl,
            fixed_time_step: scene.run.fixed_time_step,
            end_time: scene.run.end_time,
            gauge_interval: scene.run.gauge_interval,
        }
    }
}

/// Each stage's share of the summed stage times.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StageShare {
    /// Particle sort and neighbour grid.
    pub neighbour_search: f64,
    /// Interaction pass (and extra pair passes).
    pub interaction: f64,
    /// Equation of state, wall models, motions.
    pub boundaries: f64,
    /// Integrator updates.
    pub integration: f64,
    /// Gauges and files.
    pub output: f64,
    /// Watchdogs.
    pub watchdogs: f64,
}

impl From<&StageTimes> for StageShare {
    fn from(times: &StageTimes) -> Self {
        let total = (times.neighbour_search
            + times.interaction
            + times.boundaries
            + times.integration
            + times.output
            + times.watchdogs)
            .as_secs_f64()
            .max(1e-12);
        let share = |d: std::time::Duration| d.as_secs_f64() / total;
        Self {
            neighbour_search: share(times.neighbour_search),
            interaction: share(times.interaction),
            boundaries: share(times.boundaries),
            integration: share(times.integration),
            output: share(times.output),
            watchdogs: share(times.watchdogs),
        }
    }
}

/// Which criterion bound the time step, how often, and the extreme steps.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TimeStepSummary {
    /// Steps bound by the CFL criterion.
    pub cfl_bound: u64,
    /// Steps bound by the force criterion.
    pub force_bound: u64,
    /// Steps bound by the viscous criterion.
    pub viscous_bound: u64,
    /// Steps shortened to land on an output time.
    pub output_bound: u64,
    /// Steps with a fixed dt.
    pub fixed: u64,
    /// Smallest dt used, s (`None` before the first step).
    pub min_dt: Option<f64>,
    /// Largest dt used, s.
    pub max_dt: Option<f64>,
}

impl From<&TimeStepStats> for TimeStepSummary {
    fn from(stats: &TimeStepStats) -> Self {
        let finite = |x: f64| x.is_finite().then_some(x);
        Self {
            cfl_bound: stats.cfl_bound,
            force_bound: stats.force_bound,
            viscous_bound: stats.viscous_bound,
            output_bound: stats.output_bound,
            fixed: stats.fixed,
            min_dt: finite(stats.min_dt),
            max_dt: finite(stats.max_dt),
        }
    }
}

/// Diagnostics sampled at gauge times.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct DiagnosticsSummary {
    /// Change of the mechanical energy Σ ½ m v² − m g·x (plus the potential energy of a wall
    /// model's forces, for repulsive walls) at the end, relative to Σ m |g| H (H the tank
    /// height).
    pub energy_drift: f64,
    /// The largest such change over the run.
    pub max_energy_growth: f64,
    /// The largest |ρ/ρ0 − 1| of a fluid particle.
    pub max_density_variation: f64,
    /// The largest density variation that the flow holds for a gravity time √(H/g) (H the
    /// depth that sets c0), each sample's variation being the |ρ/ρ0 − 1| that 99 % of the
    /// fluid particles stay below: what the sound-speed warning reads.
    #[serde(default)]
    pub sustained_density_variation: f64,
    /// The largest number of fluid particles outside the tank (through a wall or inside its
    /// layers; fluid above an open top is not outside).
    pub max_particles_outside_tank: usize,
    /// The deepest a fluid particle went past a tank wall's face at a gauge sample (absent
    /// when none did): where and when a wall lets water in.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deepest_wall_penetration: Option<WallPenetration>,
    /// The fluid particles the wall guard put back behind a wall's face (`run.wall_guard`).
    #[serde(default)]
    pub wall_guard: crate::simulation::WallGuardRecord,
    /// Fluid that left an open tank over its top and was taken out of the run.
    #[serde(default)]
    pub spray: SprayRecord,
    /// The fewest neighbours of a fluid particle in the last interaction pass.
    pub min_neighbours: u32,
}

/// Errors of a dam-break front against Martin & Moyce (1952), in `T = t sqrt(2g/a)` units;
/// absent fields were not computed.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CaseErrors {
    /// RMS of the arrival-time differences.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub front_rms_raw: Option<f64>,
    /// RMS after removing the best constant shift.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub front_rms_shifted: Option<f64>,
    /// That shift (negative: the simulation is early).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub front_shift: Option<f64>,
    /// Stations the simulated front reached.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub front_stations_reached: Option<usize>,
    /// Stations inside the tank.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub front_stations: Option<usize>,
}
