//! The watchdogs of a run: non-finite states, densities outside their band, particles that
//! leave the domain, time-step collapse and energy growth without forcing stop the run with the step, time, particle,
//! quantity and likely cause ([`RunError`]).

use crate::error::RunError;
use crate::simulation::{MotionFrame, Simulation, SphSystem};
use crate::vector::Vector;
use rayon::prelude::*;

/// Particles per rayon task of the watchdogs' scan.
const SCAN_CHUNK: usize = 1024;

/// Largest growth of the mechanical energy, as a fraction of Σ m |g| H, that an unforced run
/// may show before the energy watchdog stops it.
pub const ENERGY_GROWTH_LIMIT: f64 = 0.05;

impl<V: Vector> Simulation<V> {
    /// Takes the fluid particles that left an open tank over its top (outside
    /// [`SprayLimits`](crate::simulation::SprayLimits)) out of the simulation and records
    /// them as spray, so that a jet over a wall is not mistaken for a leak; re-sorts the
    /// particles when it removed any.
    pub(crate) fn remove_spray(&mut self) -> Result<(), RunError> {
        let Some(limits) = &self.system.parameters.spray_limits else {
            return Ok(());
        };
        let shift = match self.system.frame {
            MotionFrame::MovingWalls => self.system.tank_displacement(self.time),
            MotionFrame::TankFrame => V::ZERO,
        };
        let p = &self.system.particles;
        let outside: Vec<usize> = (0..p.fluid_count)
            .filter(|&i| {
                let x = p.position[i] - shift;
                (0..V::DIM).any(|a| {
                    let c = x.component(a);
                    c < limits.lower[a] || c > limits.upper[a]
                })
            })
            .collect();
        if outside.is_empty() {
            return Ok(());
        }
        for &i in outside.iter().rev() {
            self.spray.mass += self.system.particles.mass[i];
            self.system.particles.remove_fluid(i);
        }
        self.spray.particles += outside.len();
        self.spray.first_time.get_or_insert(self.time);
        self.resort_all()
    }

    /// The energy watchdog of an unforced run: without a driving motion the mechanical energy
    /// can only fall, so a growth `drift` (relative to Σ m |g| H) beyond
    /// [`ENERGY_GROWTH_LIMIT`] is an instability.
    pub fn check_energy(&self, drift: f64) -> Result<(), RunError> {
        if drift <= ENERGY_GROWTH_LIMIT {
            return Ok(());
        }
        Err(RunError {
            step: self.step,
            time: self.time,
            particle: "-".into(),
            quantity: "energy".into(),
            reason: format!(
                "mechanical energy grew by {:.1} % of m g H without any forcing: the scheme is unstable (time step above the stability limit, or no dissipation)",
                100.0 * drift
            ),
        })
    }

    /// Stops a run whose time step is not finite and positive or collapsed below 1e-6 of the
    /// initial one.
    pub(crate) fn check_time_step(&self, dt: f64) -> Result<(), RunError> {
        if dt.is_finite() && dt > 0.0 && dt >= 1e-6 * self.reference_dt {
            return Ok(());
        }
        let stats = &self.system.last_stats;
        Err(RunError {
            step: self.step,
            time: self.time,
            particle: "-".into(),
            quantity: "time step".into(),
            reason: format!(
                "dt = {dt:.3e} s collapsed below 1e-6 of the initial {:.3e} s (max acceleration {:.3e} m/s², max signal speed {:.3e} m/s): the flow is blowing up",
                self.reference_dt, stats.max_acceleration, stats.max_signal_speed
            ),
        })
    }

    /// Checks for non-finite values and densities outside the band around ρ0.
    pub(crate) fn watchdogs(&self) -> Result<(), RunError> {
        let p = &self.system.particles;
        let rho0 = self.system.parameters.physical.density;
        let band = self.system.parameters.density_band;
        let (lo, hi) = (rho0 * (1.0 - band), rho0 * (1.0 + band));
        let nf = p.fluid_count;
        // Low density stops the run only inside the bulk (at least 3/4 of a full kernel
        // support of neighbours): a splash or a thinning jet with a truncated support
        // legitimately loses continuity density without harming the flow.
        let bulk = (3 * self.full_neighbours / 4).max(1);
        // The air of a two-phase scene has its own band around its own ρ0.
        let air_band = self
            .system
            .parameters
            .air
            .map(|air| (air.density * (1.0 - band), air.density * (1.0 + band)));
        let band_of = |i: usize| match air_band {
            Some(air) if p.is_air(i) => air,
            _ => (lo, hi),
        };
        let is_bad = |i: usize| {
            let (lo, hi) = band_of(i);
            !(p.position[i].is_finite_vector()
                && p.velocity[i].is_finite_vector()
                && (p.density[i] >= lo || p.neighbours[i] < bulk)
                && p.density[i] <= hi)
        };
        // The first bad particle: a plain loop per chunk, the first chunk's find wins (an
        // item-by-item parallel search took 0.04 ms per step at 20k particles, this 0.006–0.01).
        let bad = (0..nf.div_ceil(SCAN_CHUNK))
            .into_par_iter()
            .find_map_first(|chunk| {
                (chunk * SCAN_CHUNK..((chunk + 1) * SCAN_CHUNK).min(nf)).find(|&i| is_bad(i))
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
                let (lo, hi) = band_of(i);
                let rho0 = if p.is_air(i) { 0.5 * (lo + hi) } else { rho0 };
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
                    .max(self.system.parameters.physical.sound_speed);
                let limit = self.system.parameters.physical.smoothing_length / signal;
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

/// The error of a particle that left the neighbour grid.
pub(crate) fn outside_domain<V: Vector>(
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
