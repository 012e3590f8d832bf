//! Repulsive wall particles (Monaghan & Kajtar 2009): a short-range force from the wall
//! particles, which take no part in the SPH sums.

use ressac_core::neighbours::ParticleSet;
use ressac_core::wall::{WallForces, WallModel};
use ressac_core::{SceneError, Vector};
use serde::{Deserialize, Serialize};

fn default_strength() -> f64 {
    0.02
}

/// Repulsive wall particles (Monaghan & Kajtar 2009, Comput. Phys. Commun. 180): a fluid
/// particle i feels from each wall particle b within the kernel support
/// `a_i = K · x_ib / r² · f(q)/f(0) · 2 m_b/(m_i + m_b)`, with `K = strength · c0²` and `f` the
/// kernel shape. Wall particles take no part in the SPH sums, so the fluid's kernel support
/// is truncated at the wall (a known pressure deficit of this model). With `free_slip =
/// false` a wall friction `−ν_w (v_i − v_b)` weighted by the same profile acts too.
///
/// In 3D the sum runs over a plane of wall particles instead of a line: at the same K a flat
/// wall would push a fluid particle at dx/2 from its face 1.39 times (h = 1.3 dx) to 1.62
/// times (h = 1.6 dx) as hard as in 2D, while the pressure deficit of the truncated kernel
/// it has to balance is nearly the same (within 2.5 %). K is therefore scaled by
/// [`flat_wall_sum`] in 2D over the one in the run's dimension, so `strength` means the same
/// flat-wall force in both (in 2D the factor is 1).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RepulsiveWall {
    /// K / c0² (default 0.02 ≈ 2 g H / c0² for c0 = 10 √(g H)).
    #[serde(default = "default_strength")]
    pub strength: f64,
    /// No tangential friction.
    #[serde(default = "default_true")]
    pub free_slip: bool,
}

fn default_true() -> bool {
    true
}

impl RepulsiveWall {
    fn check_strength(&self) -> Result<(), SceneError> {
        if !(self.strength.is_finite() && self.strength > 0.0) {
            return Err(SceneError::invalid(
                "wall.strength",
                self.strength,
                "must be positive",
            ));
        }
        Ok(())
    }
}

/// `Σ_b y_b / r_b² · f(q_b)/f(0)` (times dx) over a lattice of wall particles of spacing
/// `spacing` filling the half-space below a flat face, for a fluid particle at `spacing / 2`
/// above the face, in `dim` = 2 or 3 dimensions: the flat-wall force of the model per unit K.
/// `profile(r)` is `f(r/h)/f(0)`, zero beyond `support_radius`.
pub fn flat_wall_sum(
    dim: usize,
    spacing: f64,
    support_radius: f64,
    profile: &dyn Fn(f64) -> f64,
) -> f64 {
    let reach = (support_radius / spacing).ceil() as i64 + 1;
    let tangential = if dim == 3 { -reach..=reach } else { 0..=0 };
    let mut sum = 0.0;
    for layer in 0..reach {
        // Height of the fluid particle above wall particle b: dx/2 + (layer + 1/2) dx.
        let y = (layer as f64 + 1.0) * spacing;
        for i in -reach..=reach {
            for k in tangential.clone() {
                let (s, t) = (i as f64 * spacing, k as f64 * spacing);
                let r2 = y * y + s * s + t * t;
                if r2 < support_radius * support_radius {
                    sum += y / r2 * profile(r2.sqrt());
                }
            }
        }
    }
    sum * spacing
}

impl RepulsiveWall {
    /// K = strength · c0², scaled to the 2D flat-wall force in 3D (see the type's doc).
    fn force_constant<V: Vector>(&self, c: &WallForces<V>) -> f64 {
        let w0 = (c.kernel)(0.0);
        let profile = |r: f64| (c.kernel)(r) / w0;
        let dimension_factor = if V::DIM == 2 {
            1.0
        } else {
            flat_wall_sum(2, c.spacing, c.support_radius, &profile)
                / flat_wall_sum(V::DIM, c.spacing, c.support_radius, &profile)
        };
        self.strength * c.sound_speed * c.sound_speed * dimension_factor
    }
}

impl<V: Vector> WallModel<V> for RepulsiveWall {
    fn validate(&self) -> Result<(), SceneError> {
        self.check_strength()
    }
    fn boundary_in_sums(&self) -> bool {
        false
    }
    fn wall_viscosity(&self) -> bool {
        false
    }
    fn add_forces(&self, c: &WallForces<V>, acceleration: &mut [V]) {
        let k = self.force_constant(c);
        let w0 = (c.kernel)(0.0);
        let r2_max = c.support_radius * c.support_radius;
        let floor2 = (0.1 * c.spacing) * (0.1 * c.spacing);
        // Friction rate chosen so that a layer at rest relaxes in about ten acoustic steps.
        let friction = if self.free_slip {
            0.0
        } else {
            c.sound_speed / c.spacing * 0.01
        };
        use rayon::prelude::*;
        acceleration[..c.fluid_count]
            .par_iter_mut()
            .enumerate()
            .with_min_len(512)
            .for_each(|(i, a)| {
                let x = c.position[i];
                let mut extra = V::ZERO;
                c.grid.for_each_neighbour(
                    x,
                    c.position,
                    r2_max,
                    ParticleSet::Boundary,
                    |b, d, r2| {
                        let r2 = r2.max(floor2);
                        let profile = (c.kernel)(r2.sqrt()) / w0;
                        let mass_ratio = 2.0 * c.mass[b] / (c.mass[i] + c.mass[b]);
                        extra += d * (k * profile * mass_ratio / r2);
                        if friction > 0.0 {
                            extra -= (c.velocity[i] - c.velocity[b]) * (friction * profile);
                        }
                    },
                );
                *a += extra;
            });
    }

    /// The repulsion derives from the pair potential `U(r) = m_i K m_r ∫_r^R f(s/h)/f(0) ds/s`
    /// (R the support radius, m_r the mass ratio, r floored at 0.1 dx as in the force); the
    /// wall friction is dissipative and has none. The integral is tabulated once per call.
    fn potential_energy(&self, c: &WallForces<V>) -> f64 {
        let k = self.force_constant(c);
        let w0 = (c.kernel)(0.0);
        let floor = 0.1 * c.spacing;
        let radius = c.support_radius;
        if radius <= floor {
            return 0.0;
        }
        // G[n] = ∫_{r_n}^R f(s/h)/f(0) ds/s on r_n = floor + n (R − floor)/N, trapezoids.
        const N: usize = 2048;
        let step = (radius - floor) / N as f64;
        let integrand = |r: f64| (c.kernel)(r) / w0 / r;
        let mut table = vec![0.0; N + 1];
        for n in (0..N).rev() {
            let (r0, r1) = (floor + n as f64 * step, floor + (n + 1) as f64 * step);
            table[n] = table[n + 1] + 0.5 * step * (integrand(r0) + integrand(r1));
        }
        let potential = |r: f64| {
            let x = ((r.max(floor) - floor) / step).min(N as f64);
            let n = (x as usize).min(N - 1);
            let t = x - n as f64;
            table[n] * (1.0 - t) + table[n + 1] * t
        };
        let r2_max = radius * radius;
        (0..c.fluid_count)
            .map(|i| {
                let mut u = 0.0;
                c.grid.for_each_neighbour(
                    c.position[i],
                    c.position,
                    r2_max,
                    ParticleSet::Boundary,
                    |b, _, r2| {
                        let mass_ratio = 2.0 * c.mass[b] / (c.mass[i] + c.mass[b]);
                        u += mass_ratio * potential(r2.sqrt());
                    },
                );
                c.mass[i] * k * u
            })
            .sum()
    }
}

ressac_core::wall_plugin!(RepulsiveWall, "RepulsiveWall");

#[cfg(test)]
mod tests {
    use super::{flat_wall_sum, RepulsiveWall};
    use ressac_core::neighbours::{CellGrid, ParticleSet};
    use ressac_core::wall::{WallForces, WallModel};
    use ressac_core::DVec3;

    /// Wendland C2's shape over its value at 0, at smoothing length h.
    fn wendland(h: f64) -> impl Fn(f64) -> f64 {
        move |r: f64| {
            let q = r / h;
            if q < 2.0 {
                (1.0 - 0.5 * q).powi(4) * (2.0 * q + 1.0)
            } else {
                0.0
            }
        }
    }

    #[test]
    fn a_plane_of_wall_particles_pushes_harder_than_a_line_by_the_dimension_factor() {
        // Hand sums (three layers within the support): 2D 0.5093, 3D 0.7095 at h = 1.3 dx;
        // 2D 0.8436, 3D 1.3698 at h = 1.6 dx.
        let dx = 0.01;
        for (ratio, two, three) in [(1.3, 0.5093, 0.7095), (1.6, 0.8436, 1.3698)] {
            let h = ratio * dx;
            let profile = wendland(h);
            let (s2, s3) = (
                flat_wall_sum(2, dx, 2.0 * h, &profile),
                flat_wall_sum(3, dx, 2.0 * h, &profile),
            );
            assert!((s2 - two).abs() < 1e-4, "2D h/dx {ratio}: {s2}");
            assert!((s3 - three).abs() < 1e-4, "3D h/dx {ratio}: {s3}");
            // Independent of the spacing at a fixed h/dx.
            let coarse = flat_wall_sum(3, 2.0 * dx, 4.0 * h, &wendland(2.0 * h));
            assert!((coarse - s3).abs() < 1e-12, "{coarse} against {s3}");
        }
    }

    #[test]
    fn the_repulsion_is_minus_the_gradient_of_its_potential_energy_in_3d() {
        // One fluid particle near the corner of a floor and a side wall (three layers of
        // wall particles each), the force of `add_forces` against central differences of
        // `potential_energy`.
        let dx = 0.01;
        let h = 1.3 * dx;
        let mut walls = Vec::new();
        for i in -6..=6 {
            for j in -6..=6 {
                for layer in 0..3 {
                    let depth = -(layer as f64 + 0.5) * dx;
                    let (x, y) = (i as f64 * dx, j as f64 * dx);
                    walls.push(DVec3::new(x, y, depth));
                    if i >= 0 {
                        // The side wall x ≤ 0, above the floor.
                        walls.push(DVec3::new(depth, y, x + 0.5 * dx));
                    }
                }
            }
        }
        let lower = DVec3::splat(-0.1);
        let mut grid = CellGrid::new(lower, DVec3::splat(0.1), 2.0 * h);
        let (mut scratch, mut order) = (Vec::new(), Vec::new());
        grid.sort_set(&walls, ParticleSet::Boundary, 1, &mut scratch, &mut order)
            .unwrap();
        let sorted_walls: Vec<DVec3> = order.iter().map(|&k| walls[k as usize]).collect();
        let fluid = DVec3::new(0.0063, 0.0021, 0.0071);
        grid.sort_set(&[fluid], ParticleSet::Fluid, 0, &mut scratch, &mut order)
            .unwrap();
        let profile = wendland(h);
        let kernel = |r: f64| 3.7 * profile(r);
        let mass = vec![1.0e-3; 1 + sorted_walls.len()];
        let velocity = vec![DVec3::ZERO; 1 + sorted_walls.len()];
        let wall = RepulsiveWall {
            strength: 0.02,
            free_slip: true,
        };
        let at = |x: DVec3| {
            let mut position = vec![x];
            position.extend(&sorted_walls);
            let forces = WallForces {
                grid: &grid,
                fluid_count: 1,
                position: &position,
                velocity: &velocity,
                mass: &mass,
                spacing: dx,
                sound_speed: 10.0,
                kernel: &kernel,
                support_radius: 2.0 * h,
            };
            let mut acceleration = vec![DVec3::ZERO; position.len()];
            wall.add_forces(&forces, &mut acceleration);
            (acceleration[0], wall.potential_energy(&forces))
        };
        let (acceleration, _) = at(fluid);
        assert!(acceleration.length() > 1.0, "{acceleration}");
        let e = 1e-7;
        for axis in 0..3 {
            let step = DVec3::AXES[axis] * e;
            let gradient = (at(fluid + step).1 - at(fluid - step).1) / (2.0 * e);
            let from_potential = -gradient / mass[0];
            assert!(
                (from_potential - acceleration[axis]).abs() < 2e-3 * acceleration.length(),
                "axis {axis}: −∇U/m = {from_potential}, a = {}",
                acceleration[axis]
            );
        }
    }
}
