//! The simulation: particles, neighbour grid and resolved plugins, advanced step by step.
//!
//! A step is: sort particles by cell (neighbour search), choose dt from the three criteria
//! (CFL with the sound speed, force, viscous), let the integrator advance the state (it calls
//! [`SphSystem::evaluate`] once or more), then run the watchdogs.

mod checkpoint;
mod stabilisation;
mod system;
mod wall_guard;

pub use stabilisation::{DensityFilter, ParticleShifting};
pub use system::SphSystem;
pub use wall_guard::{WallFaces, WallGuardRecord};

use crate::error::RunError;
use crate::integrator::{Integrator, OdeSystem};
use crate::parameters::ResolvedParameters;
use crate::vector::Vector;
use crate::watchdogs::outside_domain;
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// Particles per rayon task in the per-particle updates of an evaluation (equation of state,
/// p/ρ²): a few microseconds of work, against about a microsecond per
/// task when the workers poll for work ([`crate::parallel`]).
const ELEMENTWISE_CHUNK: usize = 1024;

/// Steps between two watchdog passes.
pub const WATCHDOG_INTERVAL: u64 = 4;

/// How a prescribed tank motion enters the equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MotionFrame {
    /// Wall particles move with X(t) in the laboratory frame.
    #[default]
    MovingWalls,
    /// Walls stay fixed; the fluid feels the body force −X''(t) and starts with the relative
    /// velocity −X'(0⁺).
    TankFrame,
}

/// Fixed numerical parameters of a run.
#[derive(Clone, Debug)]
pub struct SimParameters {
    /// The physical parameters resolved from the scene (dx, h, ρ0, c0, ν, g).
    pub physical: ResolvedParameters,
    /// Kinematic viscosity (for the viscous time-step criterion; 0 disables it).
    pub viscous_time_step_viscosity: f64,
    /// CFL number multiplying the time-step criteria.
    pub cfl: f64,
    /// A fixed time step instead of the adaptive one.
    pub fixed_time_step: Option<f64>,
    /// Density band of the watchdog, as a fraction of ρ0 (e.g. 0.2 means 0.8–1.2 ρ0 passes).
    pub density_band: f64,
    /// Optional density re-initialisation.
    pub density_filter: Option<DensityFilter>,
    /// Optional particle shifting.
    pub particle_shifting: Option<ParticleShifting>,
    /// Where fluid becomes spray, for a tank with an open top (none with a roof).
    pub spray_limits: Option<SprayLimits>,
    /// The faces the wall guard keeps the fluid behind (`None`: no guard).
    pub wall_faces: Option<WallFaces>,
    /// The air of a two-phase scene (`None`: single-phase).
    pub air: Option<AirParameters>,
}

/// The air of a two-phase scene ([`crate::two_phase`]), as the run's checks and gauges read it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirParameters {
    /// Rest density of the air, kg/m³.
    pub density: f64,
    /// Reference sound speed of the air, m/s.
    pub sound_speed: f64,
    /// The background pressure X of both phases' laws, Pa (gauges report p − X).
    pub background_pressure: f64,
}

/// The box outside which a fluid particle of an open tank has left the tank over its top: per
/// axis, in the tank frame, the outer faces of the side walls (the inner size plus the wall
/// thickness on each side) and, on the vertical axis, the top of the neighbour grid. A
/// particle cannot reach the far side of a side wall through it without first sitting inside
/// the wall layers, which the run counts as a particle outside the tank (a leak); beyond the
/// outer face it came over the top.
#[derive(Clone, Debug, PartialEq)]
pub struct SprayLimits {
    /// Lower bound per axis, m (−∞ on the vertical: a fluid particle below the floor leaked).
    pub lower: Vec<f64>,
    /// Upper bound per axis, m.
    pub upper: Vec<f64>,
}

/// The fluid that left an open tank as spray and was taken out of the simulation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SprayRecord {
    /// Particles removed.
    pub particles: usize,
    /// Their mass, kg (kg/m in 2D).
    pub mass: f64,
    /// Time of the first removal, s.
    pub first_time: Option<f64>,
}

/// What bounds a time step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeStepCriterion {
    /// The CFL criterion (sound speed and viscous signal speed).
    Cfl,
    /// The force criterion sqrt(h / max|a|).
    Force,
    /// The viscous criterion 0.125 h² / ν.
    Viscous,
    /// `run.fixed_time_step`.
    Fixed,
}

/// Which criterion bound the time step, and how often.
#[derive(Clone, Debug, Default, Serialize)]
pub struct TimeStepStats {
    /// Steps bound by the CFL (sound speed + viscous signal) criterion.
    pub cfl_bound: u64,
    /// Steps bound by the force criterion.
    pub force_bound: u64,
    /// Steps bound by the viscous criterion.
    pub viscous_bound: u64,
    /// Steps shortened to land on an output time.
    pub output_bound: u64,
    /// Steps with a fixed dt.
    pub fixed: u64,
    /// Smallest dt used.
    pub min_dt: f64,
    /// Largest dt used.
    pub max_dt: f64,
}

impl TimeStepStats {
    /// No step taken yet.
    pub fn empty() -> Self {
        Self {
            min_dt: f64::INFINITY,
            ..Default::default()
        }
    }

    /// Counts a step bound by an adaptive `criterion` (fixed steps are counted apart).
    fn count(&mut self, criterion: TimeStepCriterion) {
        match criterion {
            TimeStepCriterion::Cfl => self.cfl_bound += 1,
            TimeStepCriterion::Force => self.force_bound += 1,
            TimeStepCriterion::Viscous => self.viscous_bound += 1,
            TimeStepCriterion::Fixed => {}
        }
    }
}

/// Wall-clock time per stage.
#[derive(Clone, Debug, Default)]
pub struct StageTimes {
    /// Particle sort and neighbour grid.
    pub neighbour_search: Duration,
    /// Interaction pass (and extra pair passes).
    pub interaction: Duration,
    /// Equation of state, wall models, motions.
    pub boundaries: Duration,
    /// Integrator updates (total step time minus the above).
    pub integration: Duration,
    /// Gauges and files.
    pub output: Duration,
    /// Watchdogs.
    pub watchdogs: Duration,
}

/// A simulation: the SPH system, its integrator, time and statistics.
pub struct Simulation<V: Vector> {
    /// The right-hand side and its data.
    pub system: SphSystem<V>,
    /// The time integrator.
    pub integrator: Box<dyn Integrator>,
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// Time-step statistics.
    pub time_steps: TimeStepStats,
    /// Stage timings.
    pub stage_times: StageTimes,
    /// Fluid that left an open tank over its top.
    pub spray: SprayRecord,
    /// What the wall guard corrected.
    pub wall_guard: WallGuardRecord,
    pub(crate) boundary_moves: bool,
    /// Largest neighbour count of the initial state (a full kernel support).
    pub full_neighbours: u32,
    sort_cells: Vec<u32>,
    sort_order: Vec<u32>,
    filtered: Vec<f64>,
    shifts: Vec<V>,
    /// The adaptive time step of the initial state (the reference of the collapse watchdog).
    pub(crate) reference_dt: f64,
    /// In the tank frame, the jumps of the tank velocity after t = 0 (time, X'(t⁺) − X'(t⁻)),
    /// which the fluid's relative velocity takes with the opposite sign; empty otherwise.
    velocity_jumps: Vec<(f64, V)>,
    /// The first of `velocity_jumps` not yet applied.
    next_velocity_jump: usize,
}

impl<V: Vector> Simulation<V> {
    /// Builds the simulation and evaluates the initial derivatives.
    pub fn new(system: SphSystem<V>, integrator: Box<dyn Integrator>) -> Result<Self, RunError> {
        let boundary_moves = system.motion.is_some() && system.frame == MotionFrame::MovingWalls;
        // The jump at t = 0 is the initial relative velocity −X'(0⁺), set by the scene.
        let velocity_jumps = match (&system.motion, system.frame) {
            (Some(m), MotionFrame::TankFrame) => m
                .velocity_jumps()
                .into_iter()
                .filter(|j| j.time > 0.0)
                .map(|j| (j.time, V::from_slice(&j.jump)))
                .collect(),
            _ => Vec::new(),
        };
        let mut sim = Self {
            system,
            integrator,
            time: 0.0,
            step: 0,
            time_steps: TimeStepStats::empty(),
            stage_times: StageTimes::default(),
            spray: SprayRecord::default(),
            wall_guard: WallGuardRecord::default(),
            boundary_moves,
            full_neighbours: 0,
            sort_cells: Vec::new(),
            sort_order: Vec::new(),
            filtered: Vec::new(),
            shifts: Vec::new(),
            reference_dt: 0.0,
            velocity_jumps,
            next_velocity_jump: 0,
        };
        sim.evaluate_initial_state()?;
        Ok(sim)
    }

    /// Sorts the particles, evaluates the derivatives at t = 0 and takes the time step and
    /// the fullest neighbourhood of that state, which the watchdogs compare the run against
    /// (a collapsing step, a thinning neighbourhood).
    fn evaluate_initial_state(&mut self) -> Result<(), RunError> {
        let (cells, order) = (&mut self.sort_cells, &mut self.sort_order);
        let integrator = &mut self.integrator;
        self.system
            .sort(true, cells, order, &mut |first, order| {
                integrator.reorder(first, order, V::DIM)
            })
            .map_err(|i| outside_domain(&self.system, 0, 0.0, i))?;
        self.system.evaluate(0.0)?;
        self.reference_dt = self.adaptive_time_step().0;
        let nf = self.system.particles.fluid_count;
        self.full_neighbours = self.system.particles.neighbours[..nf]
            .iter()
            .copied()
            .max()
            .unwrap_or(0);
        Ok(())
    }

    /// Runs the scheme for `duration` seconds of pseudo-time before t = 0 with the fluid's
    /// velocities decaying as `exp(−t/τ)`, τ = `duration / 8` (each step multiplies them by
    /// `exp(−dt/τ)`), then sets them to zero and restarts the clock, the step count and the
    /// run's statistics at 0 (`run.relaxation_time`). A lattice started with hydrostatic
    /// densities is not in the scheme's discrete balance (the kernel sums differ near
    /// walls and interfaces): undamped, that imbalance sends pressure waves through the
    /// tank at the start (in air over water at rest, 3.5 % of √(g d) in the first 0.04 s,
    /// docs/two-phase.md). The damped run lets positions and densities settle into that
    /// balance instead. The walls must be at rest (the scene checks refuse a moving tank).
    pub fn relax(&mut self, duration: f64) -> Result<(), RunError> {
        let damping_time = duration / 8.0;
        let nf = self.system.particles.fluid_count;
        while self.time < duration * (1.0 - 1e-12) {
            let dt = self.advance(duration)?;
            let keep = (-dt / damping_time).exp();
            for v in &mut self.system.particles.velocity[..nf] {
                *v = *v * keep;
            }
        }
        for v in &mut self.system.particles.velocity[..nf] {
            *v = V::ZERO;
        }
        self.time = 0.0;
        self.step = 0;
        self.time_steps = TimeStepStats::empty();
        self.stage_times = StageTimes::default();
        self.spray = SprayRecord::default();
        self.wall_guard = WallGuardRecord::default();
        self.evaluate_initial_state()
    }

    /// The adaptive time step from the last evaluation, and the criterion that bound it.
    /// Criteria after Monaghan (1989) and Monaghan & Kos (1999): dt_cfl = h / max_i(c_i +
    /// max_j |μ_ij|), dt_f = sqrt(h / max|a_i|), dt_ν = 0.125 h² / ν; dt = CFL · min(...).
    pub fn adaptive_time_step(&self) -> (f64, TimeStepCriterion) {
        let p = &self.system.parameters;
        let h = p.physical.smoothing_length;
        let s = &self.system.last_stats;
        let signal = s.max_signal_speed.max(p.physical.sound_speed);
        let dt_cfl = h / signal;
        let dt_force = if s.max_acceleration > 0.0 {
            (h / s.max_acceleration).sqrt()
        } else {
            f64::INFINITY
        };
        let dt_viscous = if p.viscous_time_step_viscosity > 0.0 {
            0.125 * h * h / p.viscous_time_step_viscosity
        } else {
            f64::INFINITY
        };
        let mut best = (dt_cfl, TimeStepCriterion::Cfl);
        for candidate in [
            (dt_force, TimeStepCriterion::Force),
            (dt_viscous, TimeStepCriterion::Viscous),
        ] {
            if candidate.0 < best.0 {
                best = candidate;
            }
        }
        (p.cfl * best.0, best.1)
    }

    /// Gives the fluid the relative velocity jump −ΔX' of every tank velocity jump reached
    /// (tank frame): the walls' impulsive start or stop, felt as an impulse by the fluid.
    fn apply_velocity_jumps(&mut self) {
        while let Some(&(t, jump)) = self.velocity_jumps.get(self.next_velocity_jump) {
            if t > self.time + 1e-12 * t.abs().max(1.0) {
                break;
            }
            let nf = self.system.particles.fluid_count;
            for v in &mut self.system.particles.velocity[..nf] {
                *v -= jump;
            }
            self.system.derivatives_current = false;
            self.next_velocity_jump += 1;
        }
    }

    /// Sorts every particle, boundary included, by cell and evaluates the derivatives again
    /// (after particles were removed: the boundary block moved). The integrator is not told
    /// of this reordering: its per-particle history has the old length, and it restarts the
    /// history when it sees the new one ([`Integrator::reorder`]).
    pub(crate) fn resort_all(&mut self) -> Result<(), RunError> {
        self.system
            .sort(
                true,
                &mut self.sort_cells,
                &mut self.sort_order,
                &mut |_, _| {},
            )
            .map_err(|i| outside_domain(&self.system, self.step, self.time, i))?;
        self.system.evaluate(self.time)
    }

    /// The time step [`Simulation::advance`] will take towards `limit`: the adaptive (or
    /// fixed) step, cut to end on `limit` or on the next velocity jump of the tank frame
    /// when it would pass them. Also the step's criterion, whether it was cut and the step
    /// before the cut.
    fn planned_step(&self, limit: f64) -> (f64, TimeStepCriterion, bool, f64) {
        let limit = match self.velocity_jumps.get(self.next_velocity_jump) {
            Some(&(t, _)) if t < limit => t,
            _ => limit,
        };
        let (dt, which) = match self.system.parameters.fixed_time_step {
            Some(dt) => (dt, TimeStepCriterion::Fixed),
            None => self.adaptive_time_step(),
        };
        let remaining = limit - self.time;
        if remaining > 0.0 && dt >= remaining * (1.0 - 1e-9) {
            (remaining, which, true, dt)
        } else {
            (dt, which, false, dt)
        }
    }

    /// The time the next [`Simulation::advance`] towards `limit` will reach (what gauges
    /// sampled between steps need to know before the step).
    pub fn next_step_end(&self, limit: f64) -> f64 {
        self.time + self.planned_step(limit).0
    }

    /// Advances one step, not beyond `limit` (an output time).
    pub fn advance(&mut self, limit: f64) -> Result<f64, RunError> {
        let step_start = Instant::now();
        let integrator = &mut self.integrator;
        self.system
            .sort(
                self.boundary_moves,
                &mut self.sort_cells,
                &mut self.sort_order,
                &mut |first, order| integrator.reorder(first, order, V::DIM),
            )
            .map_err(|i| outside_domain(&self.system, self.step, self.time, i))?;
        let sorted = Instant::now();
        self.stage_times.neighbour_search += sorted - step_start;
        // The sort does not change the step: it reads the last evaluation's statistics.
        let (dt, which, cut, uncut) = self.planned_step(limit);
        // The collapse watchdog reads the adaptive step, before it is cut to land on an
        // output time (a short output interval is not a collapse; a fixed step is chosen).
        if which != TimeStepCriterion::Fixed {
            self.check_time_step(uncut)?;
        }
        if which == TimeStepCriterion::Fixed {
            // Every fixed step counts as fixed, also when cut to land on an output time.
            self.time_steps.fixed += 1;
        }
        if cut {
            self.time_steps.output_bound += 1;
        } else {
            self.time_steps.count(which);
        }
        self.time_steps.min_dt = self.time_steps.min_dt.min(dt);
        self.time_steps.max_dt = self.time_steps.max_dt.max(dt);
        let interaction_before = self.system.interaction_time;
        let boundary_before = self.system.boundary_time;
        self.integrator.step(&mut self.system, self.time, dt)?;
        self.time += dt;
        self.step += 1;
        self.apply_velocity_jumps();
        self.guard_walls();
        if let Some(ParticleShifting::Fickian {
            coefficient,
            max_fraction,
        }) = self.system.parameters.particle_shifting
        {
            self.shift_particles(coefficient, max_fraction, dt);
        }
        if let Some(DensityFilter::Shepard { interval }) = self.system.parameters.density_filter {
            if interval > 0 && self.step.is_multiple_of(interval) {
                self.shepard_filter();
            }
        }
        let integrated = Instant::now();
        let interaction = self.system.interaction_time - interaction_before;
        let boundary = self.system.boundary_time - boundary_before;
        self.stage_times.interaction += interaction;
        self.stage_times.boundaries += boundary;
        self.stage_times.integration +=
            (integrated - sorted).saturating_sub(interaction + boundary);
        // Every fourth step: a diverging particle stays non-finite or out of band, and the
        // check then costs under 2 % of a step.
        if self.step.is_multiple_of(WATCHDOG_INTERVAL) {
            self.remove_spray()?;
            self.watchdogs()?;
        }
        self.stage_times.watchdogs += integrated.elapsed();
        Ok(dt)
    }
}
