//! The simulation: particles, neighbour grid and resolved plugins, advanced step by step.
//!
//! A step is: sort particles by cell (neighbour search), choose dt from the three criteria
//! (CFL with the sound speed, force, viscous), let the integrator advance the state (it calls
//! [`SphSystem::evaluate`] once or more), then run the watchdogs.

use crate::eos::EquationOfState;
use crate::error::RunError;
use crate::force::{ExtraPairPass, ForceModel, PassInput, PassOutput, PassStats};
use crate::integrator::{Integrator, OdeState, OdeSystem};
use crate::motion::Motion;
use crate::neighbours::{CellGrid, ParticleSet};
use crate::particles::Particles;
use crate::vector::Vector;
use crate::wall::{WallForces, WallModel, WallPrepare};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// Particles per rayon task in the per-particle updates of an evaluation (equation of state,
/// p/ρ², the watchdogs' scan): a few microseconds of work, against about a microsecond per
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

/// Periodic density re-initialisation (a filter of the continuity density's noise).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "type", deny_unknown_fields)]
pub enum DensityFilter {
    /// Shepard filter (Colagrossi & Landrini 2003, J. Comput. Phys. 191) every `interval`
    /// steps: `ρ_i = Σ_j m_j W_ij / Σ_j (m_j/ρ_j) W_ij` over fluid neighbours, i included.
    Shepard {
        /// Steps between filters (typically 20–50).
        interval: u64,
    },
}

/// Particle shifting: small position corrections that keep the particle distribution
/// uniform (against the clumping of the tensile instability and the voids of violent
/// flows).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "type", deny_unknown_fields)]
pub enum ParticleShifting {
    /// Fickian shifting (Lind et al. 2012, J. Comput. Phys. 231) with the diffusion
    /// coefficient of Skillen et al. (2013, Comput. Methods Appl. Mech. Eng. 265):
    /// `δx_i = −A h |v_i| dt ∇C_i`, `∇C_i = Σ_j V_j ∇_i W_ij` over fluid and wall neighbours,
    /// limited to `max_fraction · dx` per step and switched off near the free surface
    /// (`C_i < 0.9` of the full-support value), where it would push particles out.
    Fickian {
        /// A (Skillen et al. use 2).
        #[serde(default = "default_shift_coefficient")]
        coefficient: f64,
        /// Largest shift per step as a fraction of dx.
        #[serde(default = "default_shift_fraction")]
        max_fraction: f64,
    },
}
fn default_shift_coefficient() -> f64 {
    2.0
}
fn default_shift_fraction() -> f64 {
    0.1
}

/// Fixed numerical parameters of a run.
#[derive(Clone, Debug)]
pub struct SimParameters {
    /// Initial particle spacing dx, m.
    pub spacing: f64,
    /// Smoothing length h, m.
    pub smoothing_length: f64,
    /// Reference density ρ0.
    pub reference_density: f64,
    /// Reference sound speed c0.
    pub reference_sound_speed: f64,
    /// Kinematic viscosity (for the viscous time-step criterion; 0 disables it).
    pub viscous_time_step_viscosity: f64,
    /// CFL number multiplying the time-step criteria.
    pub cfl: f64,
    /// A fixed time step instead of the adaptive one.
    pub fixed_time_step: Option<f64>,
    /// Gravity.
    pub gravity: Vec<f64>,
    /// Density band of the watchdog, as a fraction of ρ0 (e.g. 0.2 means 0.8–1.2 ρ0 passes).
    pub density_band: f64,
    /// Optional density re-initialisation.
    pub density_filter: Option<DensityFilter>,
    /// Optional particle shifting.
    pub particle_shifting: Option<ParticleShifting>,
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

/// The right-hand side of the SPH equations with everything it reads.
pub struct SphSystem<V: Vector> {
    /// The particles.
    pub particles: Particles<V>,
    /// The neighbour grid.
    pub grid: CellGrid,
    /// The fused interaction pass.
    pub force: Box<dyn ForceModel<V>>,
    /// The equation of state.
    pub eos: Box<dyn EquationOfState>,
    /// The wall model.
    pub wall: Box<dyn WallModel<V>>,
    /// User pair passes run after the fused pass.
    pub extra_passes: Vec<Box<dyn ExtraPairPass<V>>>,
    /// The tank's prescribed motion, if any (body 0).
    pub motion: Option<Box<dyn Motion>>,
    /// How the motion enters.
    pub frame: MotionFrame,
    /// Parameters.
    pub parameters: SimParameters,
    gravity: V,
    derivatives_current: bool,
    /// Statistics of the last evaluation.
    pub last_stats: PassStats,
    /// Number of right-hand-side evaluations so far.
    pub evaluations: u64,
    /// Total pair interactions so far.
    pub interactions: u64,
    interaction_time: Duration,
    boundary_time: Duration,
}

impl<V: Vector> SphSystem<V> {
    /// Assembles a system; particles must already carry their initial state.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        particles: Particles<V>,
        grid: CellGrid,
        force: Box<dyn ForceModel<V>>,
        eos: Box<dyn EquationOfState>,
        wall: Box<dyn WallModel<V>>,
        motion: Option<Box<dyn Motion>>,
        frame: MotionFrame,
        parameters: SimParameters,
    ) -> Self {
        let gravity = V::from_slice(&parameters.gravity);
        let mut particles = particles;
        if wall.needs_viscous_velocity() {
            particles.viscous_velocity = vec![V::ZERO; particles.boundary_count()];
        }
        Self {
            particles,
            grid,
            force,
            eos,
            wall,
            extra_passes: Vec::new(),
            motion,
            frame,
            parameters,
            gravity,
            derivatives_current: false,
            last_stats: PassStats::default(),
            evaluations: 0,
            interactions: 0,
            interaction_time: Duration::ZERO,
            boundary_time: Duration::ZERO,
        }
    }

    /// Number of particles whose density is integrated.
    fn integrated_density_count(&self) -> usize {
        if self.wall.boundary_density_evolves() {
            self.particles.len()
        } else {
            self.particles.fluid_count
        }
    }

    /// Displacement of the tank at time t (zero without motion).
    pub fn tank_displacement(&self, t: f64) -> V {
        match &self.motion {
            Some(m) => V::from_slice(&m.displacement(t)),
            None => V::ZERO,
        }
    }

    /// Velocity and acceleration of the tank's walls at time t in the computation's frame
    /// (zero in the tank frame).
    pub fn tank_kinematics(&self, t: f64) -> (V, V) {
        match (&self.motion, self.frame) {
            (Some(m), MotionFrame::MovingWalls) => (
                V::from_slice(&m.velocity(t)),
                V::from_slice(&m.acceleration(t)),
            ),
            _ => (V::ZERO, V::ZERO),
        }
    }

    /// The body acceleration felt by the fluid at time t.
    pub fn body_acceleration(&self, t: f64) -> V {
        match (&self.motion, self.frame) {
            (Some(m), MotionFrame::TankFrame) => self.gravity - V::from_slice(&m.acceleration(t)),
            _ => self.gravity,
        }
    }

    /// Moves the wall particles of the tank (body 0) to X(t) in the moving-wall frame.
    fn apply_motion(&mut self, t: f64) {
        let (Some(motion), MotionFrame::MovingWalls) = (&self.motion, self.frame) else {
            return;
        };
        let displacement = V::from_slice(&motion.displacement(t));
        let velocity = V::from_slice(&motion.velocity(t));
        let nf = self.particles.fluid_count;
        let p = &mut self.particles;
        for k in 0..p.boundary_count() {
            if p.body[nf + k] == 0 {
                p.position[nf + k] = p.anchor[k] + displacement;
                p.velocity[nf + k] = velocity;
            }
        }
    }

    /// Sorts fluid particles (and moving boundary particles) by cell; `moved(first, order)`
    /// is told of each reordering (see [`Integrator::reorder`]).
    pub fn sort(
        &mut self,
        include_boundary: bool,
        cells: &mut Vec<u32>,
        order: &mut Vec<u32>,
        moved: &mut dyn FnMut(usize, &[u32]),
    ) -> Result<(), usize> {
        let nf = self.particles.fluid_count;
        self.grid.sort_set(
            &self.particles.position[..nf],
            ParticleSet::Fluid,
            0,
            cells,
            order,
        )?;
        self.particles.permute(0..nf, order);
        moved(0, order);
        if include_boundary {
            let n = self.particles.len();
            self.grid
                .sort_set(
                    &self.particles.position[nf..],
                    ParticleSet::Boundary,
                    nf,
                    cells,
                    order,
                )
                .map_err(|k| nf + k)?;
            self.particles.permute(nf..n, order);
            moved(nf, order);
        }
        Ok(())
    }
}

impl<V: Vector> OdeSystem for SphSystem<V> {
    fn state(&mut self) -> OdeState<'_> {
        let nf = self.particles.fluid_count;
        let nd = self.integrated_density_count();
        let p = &mut self.particles;
        OdeState {
            position: V::flat_mut(&mut p.position[..nf]),
            velocity: V::flat_mut(&mut p.velocity[..nf]),
            density: &mut p.density[..nd],
            acceleration: V::flat(&p.acceleration[..nf]),
            density_rate: &p.density_rate[..nd],
        }
    }

    fn derivatives_current(&self) -> bool {
        self.derivatives_current
    }

    fn evaluate(&mut self, t: f64) -> Result<(), RunError> {
        let started = Instant::now();
        self.apply_motion(t);
        let body_acceleration = self.body_acceleration(t);
        let (tank_velocity, tank_acceleration) = self.tank_kinematics(t);
        {
            // Pressure, sound speed and p/ρ² of every particle in one region (each region
            // is a barrier for both threads); the walls' p/ρ² is redone after the wall model
            // has set their pressure and density.
            let p = &mut self.particles;
            let eos = &*self.eos;
            p.density
                .par_chunks(ELEMENTWISE_CHUNK)
                .zip(p.pressure.par_chunks_mut(ELEMENTWISE_CHUNK))
                .zip(p.sound_speed.par_chunks_mut(ELEMENTWISE_CHUNK))
                .zip(p.pressure_term.par_chunks_mut(ELEMENTWISE_CHUNK))
                .for_each(|(((rho, pressure), c), term)| {
                    eos.evaluate(rho, pressure, c);
                    pressure_terms(term, pressure, rho);
                });
        }
        let force = &*self.force;
        let kernel = |r: f64| force.kernel_value(r);
        {
            let p = &mut self.particles;
            let mut prepare = WallPrepare {
                grid: &self.grid,
                fluid_count: p.fluid_count,
                position: &p.position,
                velocity: &mut p.velocity,
                density: &mut p.density,
                viscous_velocity: &mut p.viscous_velocity,
                pressure: &mut p.pressure,
                mass: &p.mass,
                body: &p.body,
                tank_velocity,
                tank_acceleration,
                eos: &*self.eos,
                body_acceleration,
                kernel: &kernel,
                support_radius: force.support_radius(),
            };
            self.wall.prepare(&mut prepare);
        }
        {
            // A wall model sets only boundary entries (see `WallPrepare`).
            let p = &mut self.particles;
            let nf = p.fluid_count;
            let (term, pressure, rho) = (
                &mut p.pressure_term[nf..],
                &p.pressure[nf..],
                &p.density[nf..],
            );
            term.par_chunks_mut(ELEMENTWISE_CHUNK)
                .zip(pressure.par_chunks(ELEMENTWISE_CHUNK))
                .zip(rho.par_chunks(ELEMENTWISE_CHUNK))
                .for_each(|((term, pressure), rho)| pressure_terms(term, pressure, rho));
        }
        let interaction_start = Instant::now();
        self.boundary_time += interaction_start - started;
        let p = &mut self.particles;
        let input = PassInput {
            grid: &self.grid,
            fluid_count: p.fluid_count,
            position: &p.position,
            velocity: &p.velocity,
            density: &p.density,
            pressure: &p.pressure,
            pressure_term: &p.pressure_term,
            sound_speed: &p.sound_speed,
            mass: &p.mass,
            body_acceleration,
            boundary_in_sums: self.wall.boundary_in_sums(),
            boundary_density_evolves: self.wall.boundary_density_evolves(),
            wall_viscosity: self.wall.wall_viscosity(),
            viscous_velocity: &p.viscous_velocity,
        };
        let mut output = PassOutput {
            acceleration: &mut p.acceleration,
            density_rate: &mut p.density_rate,
            neighbours: &mut p.neighbours,
        };
        let stats = force.evaluate(&input, &mut output);
        for pass in &self.extra_passes {
            pass.add(&input, force.support_radius(), &mut output);
        }
        let wall_start = Instant::now();
        self.interaction_time += wall_start - interaction_start;
        let forces = WallForces {
            grid: &self.grid,
            fluid_count: p.fluid_count,
            position: &p.position,
            velocity: &p.velocity,
            mass: &p.mass,
            spacing: self.parameters.spacing,
            sound_speed: self.parameters.reference_sound_speed,
            kernel: &kernel,
            support_radius: force.support_radius(),
        };
        self.wall.add_forces(&forces, &mut p.acceleration[..]);
        self.boundary_time += wall_start.elapsed();
        self.last_stats = stats;
        self.interactions += stats.interactions;
        self.evaluations += 1;
        self.derivatives_current = true;
        Ok(())
    }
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
    boundary_moves: bool,
    /// Largest neighbour count of the initial state (a full kernel support).
    pub full_neighbours: u32,
    sort_cells: Vec<u32>,
    sort_order: Vec<u32>,
    filtered: Vec<f64>,
    shifts: Vec<V>,
    reference_dt: f64,
}

impl<V: Vector> Simulation<V> {
    /// Builds the simulation and evaluates the initial derivatives.
    pub fn new(
        mut system: SphSystem<V>,
        integrator: Box<dyn Integrator>,
    ) -> Result<Self, RunError> {
        let boundary_moves = system.motion.is_some() && system.frame == MotionFrame::MovingWalls;
        let (mut cells, mut order) = (Vec::new(), Vec::new());
        system
            .sort(true, &mut cells, &mut order, &mut |_, _| {})
            .map_err(|i| outside_domain(&system, 0, 0.0, i))?;
        system.evaluate(0.0)?;
        let mut sim = Self {
            system,
            integrator,
            time: 0.0,
            step: 0,
            time_steps: TimeStepStats {
                min_dt: f64::INFINITY,
                ..Default::default()
            },
            stage_times: StageTimes::default(),
            boundary_moves,
            full_neighbours: 0,
            sort_cells: cells,
            sort_order: order,
            filtered: Vec::new(),
            shifts: Vec::new(),
            reference_dt: 0.0,
        };
        sim.reference_dt = sim.adaptive_time_step().0;
        let nf = sim.system.particles.fluid_count;
        sim.full_neighbours = sim.system.particles.neighbours[..nf]
            .iter()
            .copied()
            .max()
            .unwrap_or(0);
        Ok(sim)
    }

    /// The adaptive time step from the last evaluation, and the criterion that bound it
    /// (0 = CFL, 1 = force, 2 = viscous). Criteria after Monaghan (1989) and Monaghan &
    /// Kos (1999): dt_cfl = h / max_i(c_i + max_j |μ_ij|), dt_f = sqrt(h / max|a_i|),
    /// dt_ν = 0.125 h² / ν; dt = CFL · min(...).
    pub fn adaptive_time_step(&self) -> (f64, usize) {
        let p = &self.system.parameters;
        let h = p.smoothing_length;
        let s = &self.system.last_stats;
        let signal = s.max_signal_speed.max(p.reference_sound_speed);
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
        let candidates = [dt_cfl, dt_force, dt_viscous];
        let (which, dt) =
            candidates
                .iter()
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |best, (k, &v)| if v < best.1 { (k, v) } else { best },
                );
        (p.cfl * dt, which)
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
        let (mut dt, which) = match self.system.parameters.fixed_time_step {
            Some(dt) => {
                self.time_steps.fixed += 1;
                (dt, 3)
            }
            None => self.adaptive_time_step(),
        };
        let remaining = limit - self.time;
        if remaining > 0.0 && dt >= remaining * (1.0 - 1e-9) {
            dt = remaining;
            self.time_steps.output_bound += 1;
        } else {
            match which {
                0 => self.time_steps.cfl_bound += 1,
                1 => self.time_steps.force_bound += 1,
                2 => self.time_steps.viscous_bound += 1,
                _ => {}
            }
        }
        if !(dt.is_finite() && dt > 0.0) || dt < 1e-6 * self.reference_dt {
            return Err(RunError {
                step: self.step,
                time: self.time,
                particle: "-".into(),
                quantity: "time step".into(),
                reason: format!(
                    "dt = {dt:.3e} s collapsed below 1e-6 of the initial {:.3e} s (max acceleration {:.3e} m/s², max signal speed {:.3e} m/s): the flow is blowing up",
                    self.reference_dt, self.system.last_stats.max_acceleration, self.system.last_stats.max_signal_speed
                ),
            });
        }
        self.time_steps.min_dt = self.time_steps.min_dt.min(dt);
        self.time_steps.max_dt = self.time_steps.max_dt.max(dt);
        let interaction_before = self.system.interaction_time;
        let boundary_before = self.system.boundary_time;
        self.integrator.step(&mut self.system, self.time, dt)?;
        self.time += dt;
        self.step += 1;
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
            self.watchdogs()?;
        }
        self.stage_times.watchdogs += integrated.elapsed();
        Ok(dt)
    }

    /// Replaces fluid densities by their Shepard-filtered values (the derivatives are then
    /// stale and re-evaluated by integrators that reuse them).
    fn shepard_filter(&mut self) {
        let system = &mut self.system;
        let p = &system.particles;
        let nf = p.fluid_count;
        let r2 = system.force.support_radius().powi(2);
        let force = &*system.force;
        let grid = &system.grid;
        self.filtered.resize(nf, 0.0);
        self.filtered
            .par_iter_mut()
            .enumerate()
            .with_min_len(crate::force::MIN_CHUNK)
            .for_each(|(i, out)| {
                let (mut num, mut den) = (0.0, 0.0);
                grid.for_each_neighbour(
                    p.position[i],
                    &p.position,
                    r2,
                    ParticleSet::Fluid,
                    |j, _, d2| {
                        let w = force.kernel_value(d2.sqrt());
                        num += p.mass[j] * w;
                        den += p.mass[j] / p.density[j] * w;
                    },
                );
                *out = if den > 0.0 { num / den } else { p.density[i] };
            });
        system.particles.density[..nf].copy_from_slice(&self.filtered);
        system.derivatives_current = false;
    }

    /// Applies Fickian particle shifting to the fluid positions. The stored derivatives are
    /// kept: the shifts are a small fraction of dx, below the accuracy of the step.
    fn shift_particles(&mut self, coefficient: f64, max_fraction: f64, dt: f64) {
        let system = &mut self.system;
        let p = &system.particles;
        let nf = p.fluid_count;
        let radius = system.force.support_radius();
        let r2 = radius * radius;
        let h = system.parameters.smoothing_length;
        let dx = system.parameters.spacing;
        let force = &*system.force;
        let grid = &system.grid;
        self.shifts.resize(nf, V::ZERO);
        self.shifts
            .par_iter_mut()
            .enumerate()
            .with_min_len(crate::force::MIN_CHUNK)
            .for_each(|(i, shift)| {
                let x = p.position[i];
                let mut concentration = force.kernel_value(0.0) * p.mass[i] / p.density[i];
                let mut gradient = V::ZERO;
                for set in [ParticleSet::Fluid, ParticleSet::Boundary] {
                    grid.for_each_neighbour(x, &p.position, r2, set, |j, d, d2| {
                        if j == i {
                            return;
                        }
                        let r = d2.sqrt();
                        let volume = p.mass[j] / p.density[j];
                        concentration += volume * force.kernel_value(r);
                        gradient += d * (volume * force.kernel_gradient_factor(r));
                    });
                }
                *shift = if concentration < 0.9 {
                    V::ZERO
                } else {
                    let mut s = gradient * (-coefficient * h * p.velocity[i].norm() * dt);
                    let limit = max_fraction * dx;
                    let n = s.norm();
                    if n > limit {
                        s = s * (limit / n);
                    }
                    s
                };
            });
        for (x, s) in system.particles.position[..nf].iter_mut().zip(&self.shifts) {
            *x += *s;
        }
    }

    /// Checks for non-finite values and densities outside the band around ρ0.
    fn watchdogs(&self) -> Result<(), RunError> {
        let p = &self.system.particles;
        let rho0 = self.system.parameters.reference_density;
        let band = self.system.parameters.density_band;
        let (lo, hi) = (rho0 * (1.0 - band), rho0 * (1.0 + band));
        let nf = p.fluid_count;
        // Low density stops the run only inside the bulk (at least 3/4 of a full kernel
        // support of neighbours): a splash or a thinning jet with a truncated support
        // legitimately loses continuity density without harming the flow.
        let bulk = (3 * self.full_neighbours / 4).max(1);
        let bad = (0..nf)
            .into_par_iter()
            .with_min_len(ELEMENTWISE_CHUNK)
            .find_first(|&i| {
                !(p.position[i].is_finite_vector()
                    && p.velocity[i].is_finite_vector()
                    && (p.density[i] >= lo || p.neighbours[i] < bulk)
                    && p.density[i] <= hi)
            });
        if let Some(i) = bad {
            let (quantity, reason) = if !p.position[i].is_finite_vector()
                || !p.velocity[i].is_finite_vector()
                || !p.density[i].is_finite()
            {
                (
                    "non-finite state",
                    format!(
                        "position {:?}, velocity {:?}, density {}: the step diverged (time step above the stability limit, or no viscosity to damp the pair instability)",
                        p.position[i], p.velocity[i], p.density[i]
                    ),
                )
            } else {
                (
                    "density",
                    format!(
                        "ρ = {:.2} kg/m³ outside [{lo:.1}, {hi:.1}] (ρ0 ± {:.0} %) at {:?} moving at {:?}: {}",
                        p.density[i],
                        band * 100.0,
                        p.position[i],
                        p.velocity[i],
                        if p.density[i] < rho0 {
                            "the fluid is being torn apart (tensile instability, or a splash leaving the bulk)"
                        } else {
                            "the sound speed is too low for this flow, or the particle is being crushed against a wall"
                        }
                    ),
                )
            };
            let mut reason = reason;
            if let Some(dt) = self.system.parameters.fixed_time_step {
                let signal = self
                    .system
                    .last_stats
                    .max_signal_speed
                    .max(self.system.parameters.reference_sound_speed);
                let limit = self.system.parameters.smoothing_length / signal;
                if dt > limit {
                    reason = format!(
                        "the fixed time step dt = {dt:.3e} s is above the CFL limit h/(c + |μ|) = {limit:.3e} s; {reason}"
                    );
                }
            }
            return Err(RunError {
                step: self.step,
                time: self.time,
                particle: p.id[i].to_string(),
                quantity: quantity.into(),
                reason,
            });
        }
        Ok(())
    }
}

/// `term = p / ρ²`, the pressure factor of the momentum equation's symmetric form
/// (Monaghan 1992).
fn pressure_terms(term: &mut [f64], pressure: &[f64], rho: &[f64]) {
    for ((t, &p), &r) in term.iter_mut().zip(pressure).zip(rho) {
        *t = p / (r * r);
    }
}

fn outside_domain<V: Vector>(
    system: &SphSystem<V>,
    step: u64,
    time: f64,
    index: usize,
) -> RunError {
    let p = &system.particles;
    RunError {
        step,
        time,
        particle: p.id[index].to_string(),
        quantity: "position".into(),
        reason: format!(
            "particle at {:?} with velocity {:?} left the simulation domain (it escaped through a wall or was ejected by a pressure spike)",
            p.position[index], p.velocity[index]
        ),
    }
}
