//! Optional stabilisation of the particle state between steps: the Shepard density filter
//! and Fickian particle shifting. A scene without them allocates and runs neither.

use super::Simulation;
use crate::neighbours::ParticleSet;
use crate::vector::Vector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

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
impl DensityFilter {
    /// Checks the interval.
    pub fn validate(&self) -> Result<(), crate::SceneError> {
        match *self {
            DensityFilter::Shepard { interval: 0 } => Err(crate::SceneError::invalid(
                "density_filter.interval",
                0,
                "must be at least 1 step",
            )),
            DensityFilter::Shepard { .. } => Ok(()),
        }
    }
}

impl ParticleShifting {
    /// Checks the coefficient and the largest shift.
    pub fn validate(&self) -> Result<(), crate::SceneError> {
        let ParticleShifting::Fickian {
            coefficient,
            max_fraction,
        } = *self;
        crate::error::check_positive("particle_shifting.coefficient", coefficient)?;
        crate::error::check_positive("particle_shifting.max_fraction", max_fraction)
    }
}

fn default_shift_coefficient() -> f64 {
    2.0
}
fn default_shift_fraction() -> f64 {
    0.1
}

impl<V: Vector> Simulation<V> {
    /// Replaces fluid densities by their Shepard-filtered values (the derivatives are then
    /// stale and re-evaluated by integrators that reuse them).
    pub(super) fn shepard_filter(&mut self) {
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
    pub(super) fn shift_particles(&mut self, coefficient: f64, max_fraction: f64, dt: f64) {
        let system = &mut self.system;
        let p = &system.particles;
        let nf = p.fluid_count;
        let radius = system.force.support_radius();
        let r2 = radius * radius;
        let h = system.parameters.physical.smoothing_length;
        let dx = system.parameters.physical.spacing;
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
}
