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
        let k = self.strength * c.sound_speed * c.sound_speed;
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
}

ressac_core::wall_plugin!(RepulsiveWall, "RepulsiveWall");
