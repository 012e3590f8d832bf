//! The right-hand side of the SPH equations: [`SphSystem`] holds the particles, the
//! neighbour grid and the plugins, sorts the particles by cell and evaluates the
//! accelerations and density rates (equation of state, wall model, fused interaction pass,
//! extra pair passes) for the integrator.

use super::{MotionFrame, SimParameters, ELEMENTWISE_CHUNK};
use crate::eos::EquationOfState;
use crate::error::RunError;
use crate::force::{ExtraPairPass, ForceModel, PassInput, PassOutput, PassStats};
use crate::integrator::{OdeState, OdeSystem};
use crate::motion::Motion;
use crate::neighbours::{CellGrid, ParticleSet};
use crate::particles::Particles;
use crate::vector::Vector;
use crate::wall::{WallForces, WallModel, WallPrepare};
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// The right-hand side of the SPH equations with everything it reads.
pub struct SphSystem<V: Vector> {
    /// The particles.
    pub particles: Particles<V>,
    /// The neighbour grid.
    pub grid: CellGrid,
    /// The fused interaction pass.
    pub force: Box<dyn ForceModel<V>>,
    /// The equation of state (of the water in a two-phase scene, background pressure
    /// included).
    pub eos: Box<dyn EquationOfState>,
    /// The air's equation of state in a two-phase scene (background pressure included).
    pub air_eos: Option<Box<dyn EquationOfState>>,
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
    pub(crate) gravity: V,
    pub(crate) derivatives_current: bool,
    /// Statistics of the last evaluation.
    pub last_stats: PassStats,
    /// Number of right-hand-side evaluations so far.
    pub evaluations: u64,
    /// Total pair interactions so far.
    pub interactions: u64,
    pub(crate) interaction_time: Duration,
    pub(crate) boundary_time: Duration,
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
        let gravity = V::from_slice(&parameters.physical.gravity);
        let mut particles = particles;
        if wall.needs_viscous_velocity() {
            particles.viscous_velocity = vec![V::ZERO; particles.boundary_count()];
        }
        Self {
            particles,
            grid,
            force,
            eos,
            air_eos: None,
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

    /// The interaction pass's read-only input for the current particle state, with the wall
    /// model's flags and the given body acceleration (see [`Self::body_acceleration`]).
    pub fn pass_input(&self, body_acceleration: V) -> PassInput<'_, V> {
        let p = &self.particles;
        PassInput {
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
            body: &p.body,
        }
    }

    /// Moves the wall particles of the tank and its obstacles to X(t) in the moving-wall
    /// frame.
    fn apply_motion(&mut self, t: f64) {
        let (Some(motion), MotionFrame::MovingWalls) = (&self.motion, self.frame) else {
            return;
        };
        let displacement = V::from_slice(&motion.displacement(t));
        let velocity = V::from_slice(&motion.velocity(t));
        let nf = self.particles.fluid_count;
        let p = &mut self.particles;
        // The obstacles are fixed to the tank and move with it.
        for k in 0..p.boundary_count() {
            p.position[nf + k] = p.anchor[k] + displacement;
            p.velocity[nf + k] = velocity;
        }
    }

    /// Sorts fluid particles (and moving boundary particles) by cell; `moved(first, order)`
    /// is told of each reordering (see [`Integrator::reorder`](crate::integrator::Integrator::reorder)).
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
            if let Some(air) = &self.air_eos {
                // The air particles are among the fluid ones: their own law replaces the
                // water's (one pass over the fluid; a single-phase scene never gets here).
                // The water's batched law has already run over them too: its integer powers
                // cost less than splitting every slice by phase would.
                let nf = p.fluid_count;
                p.density[..nf]
                    .par_chunks(ELEMENTWISE_CHUNK)
                    .zip(p.pressure[..nf].par_chunks_mut(ELEMENTWISE_CHUNK))
                    .zip(p.sound_speed[..nf].par_chunks_mut(ELEMENTWISE_CHUNK))
                    .zip(p.pressure_term[..nf].par_chunks_mut(ELEMENTWISE_CHUNK))
                    .zip(p.body[..nf].par_chunks(ELEMENTWISE_CHUNK))
                    .for_each(|((((rho, pressure), c), term), body)| {
                        for k in 0..rho.len() {
                            if body[k] == crate::particles::AIR_BODY {
                                (pressure[k], c[k]) = air.state(rho[k]);
                                term[k] = pressure[k] / (rho[k] * rho[k]);
                            }
                        }
                    });
            }
        }
        let force = &*self.force;
        let kernel = |r: f64| force.kernel_value(r);
        let kernel_gradient = |r: f64| force.kernel_gradient_factor(r);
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
                kernel_gradient: &kernel_gradient,
                support_radius: force.support_radius(),
                ghost_offset: &p.ghost_offset,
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
        // The pass writes into buffers taken out of the particle store for its duration, so
        // that its input is the same read-only view that benchmarks and tests build.
        let mut acceleration = std::mem::take(&mut self.particles.acceleration);
        let mut density_rate = std::mem::take(&mut self.particles.density_rate);
        let mut neighbours = std::mem::take(&mut self.particles.neighbours);
        let stats = {
            let input = self.pass_input(body_acceleration);
            let mut output = PassOutput {
                acceleration: &mut acceleration,
                density_rate: &mut density_rate,
                neighbours: &mut neighbours,
            };
            let stats = force.evaluate(&input, &mut output);
            for pass in &self.extra_passes {
                pass.add(&input, force.support_radius(), &mut output);
            }
            stats
        };
        let wall_start = Instant::now();
        self.interaction_time += wall_start - interaction_start;
        self.wall.add_forces(
            &self.wall_forces(
                &kernel,
                &kernel_gradient,
                body_acceleration,
                tank_acceleration,
            ),
            &mut acceleration[..],
            &mut density_rate[..],
        );
        let p = &mut self.particles;
        p.acceleration = acceleration;
        p.density_rate = density_rate;
        p.neighbours = neighbours;
        self.boundary_time += wall_start.elapsed();
        self.last_stats = stats;
        self.interactions += stats.interactions;
        self.evaluations += 1;
        self.derivatives_current = true;
        Ok(())
    }
}

impl<V: Vector> SphSystem<V> {
    /// The potential energy of the wall model's forces at the current positions
    /// ([`WallModel::potential_energy`]), over the neighbour grid of the last evaluation.
    pub fn wall_potential_energy(&self) -> f64 {
        let force = &*self.force;
        let kernel = |r: f64| force.kernel_value(r);
        let kernel_gradient = |r: f64| force.kernel_gradient_factor(r);
        // The repulsion's potential does not depend on the accelerations.
        let walls = self.wall_forces(&kernel, &kernel_gradient, V::ZERO, V::ZERO);
        self.wall.potential_energy(&walls)
    }

    /// What the wall model's forces read: the particles at their current positions, over
    /// the neighbour grid of the last sort, with the kernel `kernel` and its gradient
    /// factor `kernel_gradient`, under the body acceleration `body_acceleration`, the tank's
    /// walls moving with `tank_acceleration`.
    fn wall_forces<'a>(
        &'a self,
        kernel: &'a (dyn Fn(f64) -> f64 + Sync),
        kernel_gradient: &'a (dyn Fn(f64) -> f64 + Sync),
        body_acceleration: V,
        tank_acceleration: V,
    ) -> WallForces<'a, V> {
        let p = &self.particles;
        WallForces {
            grid: &self.grid,
            fluid_count: p.fluid_count,
            position: &p.position,
            velocity: &p.velocity,
            mass: &p.mass,
            pressure: &p.pressure,
            density: &p.density,
            body_acceleration,
            tank_acceleration,
            kernel_gradient,
            spacing: self.parameters.physical.spacing,
            sound_speed: self.parameters.physical.sound_speed,
            kernel,
            support_radius: self.force.support_radius(),
        }
    }
}

/// `term = p / ρ²`, the pressure factor of the momentum equation's symmetric form
/// (Monaghan 1992).
fn pressure_terms(term: &mut [f64], pressure: &[f64], rho: &[f64]) {
    for ((t, &p), &r) in term.iter_mut().zip(pressure).zip(rho) {
        *t = p / (r * r);
    }
}
