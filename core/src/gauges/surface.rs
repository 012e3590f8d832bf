//! The free-surface points of the profiles `surface_<t>.csv`.

use super::GaugeView;
use crate::neighbours::ParticleSet;
use crate::vector::Vector;

/// Free-surface particles: fluid particles whose kernel sum `Σ_j V_j W_ij` over fluid and
/// boundary neighbours (including themselves) is below `threshold` (0.75 by default) of the
/// full-support value; the points written to `surface_<t>.csv`, in the tank frame.
pub fn free_surface_points<V: Vector>(view: &GaugeView<V>, threshold: f64) -> Vec<V> {
    let p = view.particles;
    let r2 = view.support_radius * view.support_radius;
    let mut points = Vec::new();
    for i in 0..p.fluid_count {
        let mut sum = 0.0;
        for set in [ParticleSet::Fluid, ParticleSet::Boundary] {
            view.grid
                .for_each_neighbour(p.position[i], &p.position, r2, set, |j, _, d2| {
                    sum += (view.kernel)(d2.sqrt()) * p.mass[j] / p.density[j];
                });
        }
        if sum < threshold {
            points.push(view.tank_position(i));
        }
    }
    points
}
