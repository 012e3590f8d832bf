//! Generalised wall particles (Adami, Hu & Adams 2012): wall pressure extrapolated from the
//! fluid with the hydrostatic and wall-acceleration term, no-slip by an extrapolated wall
//! velocity in the viscous term.

use ressac_core::neighbours::{CandidateRows, ParticleSet};
use ressac_core::wall::{WallModel, WallPrepare};
use ressac_core::Vector;
use serde::{Deserialize, Serialize};

/// Generalised wall particles (Adami, Hu & Adams 2012, J. Comput. Phys. 231, eq. 27):
/// `p_w = (Σ_f p_f W_wf + (g − a_w)·Σ_f ρ_f (x_w − x_f) W_wf) / Σ_f W_wf`, `ρ_w = ρ(p_w)`
/// from the inverse EOS, with `p_w` clamped at zero (a wall never pulls the fluid). The
/// continuity equation sees the wall's own velocity; no-slip walls
/// use the extrapolated velocity `v_w = 2 v_wall − Σ_f v_f W_wf / Σ_f W_wf` in the viscous
/// term only; free-slip walls have no viscous interaction. Wall particles without fluid
/// neighbours keep ρ0 and p = 0.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneralisedWall {
    /// No viscous stress between fluid and wall.
    #[serde(default)]
    pub free_slip: bool,
}

impl<V: Vector> WallModel<V> for GeneralisedWall {
    fn supports_two_phase(&self) -> bool {
        // The pressure is extrapolated from the fluid neighbours whatever their phase, and
        // the wall's density (from the water's law) only gives its volume m/ρ.
        true
    }
    fn wall_viscosity(&self) -> bool {
        !self.free_slip
    }
    fn needs_viscous_velocity(&self) -> bool {
        true
    }
    fn prepare(&self, c: &mut WallPrepare<V>) {
        use rayon::prelude::*;
        let nf = c.fluid_count;
        let rho0 = c.eos.density(0.0);
        let r2_max = c.support_radius * c.support_radius;
        let (fluid_velocity, wall_velocity) = c.velocity.split_at_mut(nf);
        let (fluid_density, wall_density) = c.density.split_at_mut(nf);
        let (fluid_pressure, wall_pressure) = c.pressure.split_at_mut(nf);
        let viscous: &mut [V] = c.viscous_velocity;
        let (fluid_velocity, fluid_density, fluid_pressure) =
            (&*fluid_velocity, &*fluid_density, &*fluid_pressure);
        let (grid, position, kernel, eos) = (c.grid, c.position, c.kernel, c.eos);
        let (tank_velocity, tank_acceleration, g) =
            (c.tank_velocity, c.tank_acceleration, c.body_acceleration);
        let free_slip = self.free_slip;
        wall_velocity
            .par_iter_mut()
            .zip(wall_density.par_iter_mut())
            .zip(wall_pressure.par_iter_mut())
            .zip(viscous.par_iter_mut())
            .enumerate()
            .with_min_len(512)
            // The wall particles are sorted by cell: a run of them shares its candidate rows.
            .for_each_init(
                CandidateRows::default,
                |rows, (k, (((v, rho), p), viscous_v))| {
                    let b = nf + k;
                    // Every wall particle, the obstacles' too, moves with the tank.
                    let (own_velocity, own_acceleration) = (tank_velocity, tank_acceleration);
                    let x = position[b];
                    let (mut sum_w, mut sum_p, mut hydro, mut sum_v) = (0.0, 0.0, 0.0, V::ZERO);
                    let effective = g - own_acceleration;
                    let fluid = ParticleSet::Fluid;
                    let wall = ParticleSet::Boundary;
                    grid.for_each_neighbour_of_sorted(
                        wall,
                        b,
                        x,
                        position,
                        r2_max,
                        fluid,
                        rows,
                        |j, d, r2| {
                            let w = kernel(r2.sqrt());
                            sum_w += w;
                            sum_p += fluid_pressure[j] * w;
                            // (g − a_w)·ρ_f (x_w − x_f) W
                            hydro += effective.dot(d) * fluid_density[j] * w;
                            sum_v += fluid_velocity[j] * w;
                        },
                    );
                    *v = own_velocity;
                    if sum_w > 0.0 {
                        // Clamped at zero: a wall never pulls the fluid (free-surface flows; a
                        // pressure below −B would also leave the inverse Tait law undefined).
                        *p = ((sum_p + hydro) / sum_w).max(0.0);
                        *rho = eos.density(*p);
                        *viscous_v = if free_slip {
                            own_velocity
                        } else {
                            own_velocity * 2.0 - sum_v * (1.0 / sum_w)
                        };
                    } else {
                        *p = 0.0;
                        *rho = rho0;
                        *viscous_v = own_velocity;
                    }
                },
            );
    }
}

ressac_core::wall_plugin!(GeneralisedWall, "GeneralisedWall");
