//! The wall guard: no fluid particle stays past a wall's face, whatever the wall model.
//!
//! Pressure-based wall models (dynamic, generalised, modified dynamic boundary particles)
//! repel the fluid through the pressure that the fluid builds up against them; a particle
//! whose own density fell well below ρ0 (a splash torn off the bulk, say) builds none until
//! it is compressed back, and can cross a wall's face under an impact. After every step the
//! guard mirrors such a particle back across the face it crossed (the tank's box, without a
//! top face when the tank is open, and each obstacle box, in the tank frame) and removes its
//! velocity into the wall relative to the wall (a perfectly inelastic wall: the guard never
//! adds energy). Every correction is counted and its depth recorded
//! ([`WallGuardRecord`], `diagnostics.wall_guard` of summary.json), so a wall model that
//! lets fluid through shows in every run; `run.wall_guard = false` turns the guard off.

use super::{MotionFrame, Simulation};
use crate::vector::Vector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Fluid particles per parallel chunk of the guard (a chunk takes about 10 µs).
const GUARD_CHUNK: usize = 2048;

/// The faces the guard keeps the fluid behind, in the tank frame: the tank box and the
/// obstacle boxes.
#[derive(Clone, Debug, PartialEq)]
pub struct WallFaces {
    /// The tank's lower faces per axis (0), m.
    pub lower: Vec<f64>,
    /// Its upper faces per axis (the inner size; +∞ on the vertical of an open tank), m.
    pub upper: Vec<f64>,
    /// Obstacle boxes (lower corner, upper corner), m.
    pub obstacles: Vec<(Vec<f64>, Vec<f64>)>,
}

/// What the guard corrected over a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WallGuardRecord {
    /// Particle corrections (a particle corrected at two steps counts twice).
    pub corrections: u64,
    /// Steps with at least one correction.
    pub steps: u64,
    /// Time of the first correction, s.
    pub first_time: Option<f64>,
    /// The deepest a particle had gone past a face when it was corrected, m.
    pub deepest: f64,
    /// The same, in particle spacings.
    pub deepest_over_spacing: f64,
}

/// `v` with its component `axis` replaced by `value`.
fn with_component<V: Vector>(v: V, axis: usize, value: f64) -> V {
    V::from_fn(|a| if a == axis { value } else { v.component(a) })
}

/// Puts `x` back behind a face it crossed: `(new position, new velocity, depth)` or `None`
/// when it is inside. `wall_velocity` is the walls' velocity in the computation's frame.
fn corrected<V: Vector>(faces: &WallFaces, x: V, v: V, wall_velocity: V) -> Option<(V, V, f64)> {
    let mut position = x;
    let mut velocity = v;
    let mut deepest: f64 = 0.0;
    // The tank box: each axis on its own (a corner crossing is two mirrors).
    for a in 0..V::DIM {
        let c = x.component(a);
        let (lower, upper) = (faces.lower[a], faces.upper[a]);
        let (mirrored, depth, outward) = if c < lower {
            (2.0 * lower - c, lower - c, -1.0)
        } else if c > upper {
            (2.0 * upper - c, c - upper, 1.0)
        } else {
            continue;
        };
        position = with_component(position, a, mirrored);
        let relative = velocity.component(a) - wall_velocity.component(a);
        if relative * outward > 0.0 {
            velocity = with_component(velocity, a, wall_velocity.component(a));
        }
        deepest = deepest.max(depth);
    }
    // An obstacle box: out through the face nearest to the particle.
    for (lo, hi) in &faces.obstacles {
        let inside = (0..V::DIM).all(|a| {
            let c = position.component(a);
            c > lo[a] && c < hi[a]
        });
        if !inside {
            continue;
        }
        let (axis, depth, outward) = (0..V::DIM)
            .flat_map(|a| {
                let c = position.component(a);
                [(a, c - lo[a], -1.0), (a, hi[a] - c, 1.0)]
            })
            .fold(
                (0, f64::INFINITY, 1.0),
                |best, f| if f.1 < best.1 { f } else { best },
            );
        let face = if outward < 0.0 { lo[axis] } else { hi[axis] };
        let c = position.component(axis);
        position = with_component(position, axis, 2.0 * face - c);
        // Into the obstacle is against the outward normal.
        let relative = velocity.component(axis) - wall_velocity.component(axis);
        if relative * outward < 0.0 {
            velocity = with_component(velocity, axis, wall_velocity.component(axis));
        }
        deepest = deepest.max(depth);
    }
    (deepest > 0.0).then_some((position, velocity, deepest))
}

/// The faces as fixed arrays, for the test that passes nearly every particle: inside the
/// tank's box and outside the box around all obstacles, a particle needs no correction
/// ([`corrected`] would return `None`); the rest (and any non-finite position) go through
/// [`corrected`].
struct ClearRegion {
    lower: [f64; 3],
    upper: [f64; 3],
    obstacles_lower: [f64; 3],
    obstacles_upper: [f64; 3],
}

impl ClearRegion {
    fn of<V: Vector>(faces: &WallFaces) -> Self {
        let mut region = Self {
            lower: [0.0; 3],
            upper: [0.0; 3],
            // No obstacles: an empty box, which holds no point.
            obstacles_lower: [f64::INFINITY; 3],
            obstacles_upper: [f64::NEG_INFINITY; 3],
        };
        for a in 0..V::DIM {
            region.lower[a] = faces.lower[a];
            region.upper[a] = faces.upper[a];
            for (lo, hi) in &faces.obstacles {
                region.obstacles_lower[a] = region.obstacles_lower[a].min(lo[a]);
                region.obstacles_upper[a] = region.obstacles_upper[a].max(hi[a]);
            }
        }
        region
    }

    /// Whether `x` surely needs no correction.
    #[inline(always)]
    fn holds<V: Vector>(&self, x: V) -> bool {
        let (mut in_tank, mut in_obstacles) = (true, true);
        for a in 0..V::DIM {
            let c = x.component(a);
            in_tank &= c >= self.lower[a] && c <= self.upper[a];
            in_obstacles &= c > self.obstacles_lower[a] && c < self.obstacles_upper[a];
        }
        in_tank && !in_obstacles
    }
}

impl<V: Vector> Simulation<V> {
    /// Applies the guard to every fluid particle (see the module docs).
    pub(super) fn guard_walls(&mut self) {
        let Some(faces) = &self.system.parameters.wall_faces else {
            return;
        };
        let shift = match self.system.frame {
            MotionFrame::MovingWalls => self.system.tank_displacement(self.time),
            MotionFrame::TankFrame => V::ZERO,
        };
        let (wall_velocity, _) = self.system.tank_kinematics(self.time);
        let spacing = self.system.parameters.physical.spacing;
        let p = &mut self.system.particles;
        let nf = p.fluid_count;
        let clear = ClearRegion::of::<V>(faces);
        // Each particle's correction is its own, and a sum of counts and a largest depth do
        // not depend on the chunking: the same on any thread count.
        let guard_chunk = |(x, v): (&mut [V], &mut [V])| {
            let mut count = 0u64;
            let mut deepest: f64 = 0.0;
            for (x, v) in x.iter_mut().zip(v.iter_mut()) {
                let in_frame = *x - shift;
                if clear.holds(in_frame) {
                    continue;
                }
                if let Some((xc, vc, depth)) = corrected(faces, in_frame, *v, wall_velocity) {
                    *x = xc + shift;
                    *v = vc;
                    count += 1;
                    deepest = deepest.max(depth);
                }
            }
            (count, deepest)
        };
        // Fewer particles than a chunk make one chunk, which rayon runs on this thread.
        let (count, deepest) = p.position[..nf]
            .par_chunks_mut(GUARD_CHUNK)
            .zip(p.velocity[..nf].par_chunks_mut(GUARD_CHUNK))
            .map(guard_chunk)
            .reduce(|| (0, 0.0), |a, b| (a.0 + b.0, a.1.max(b.1)));
        if count == 0 {
            return;
        }
        let record = &mut self.wall_guard;
        record.corrections += count;
        record.steps += 1;
        record.first_time.get_or_insert(self.time);
        if deepest > record.deepest {
            record.deepest = deepest;
            record.deepest_over_spacing = deepest / spacing;
        }
        // The integrator's stored rates stay: a correction moves a particle by its depth past
        // the face, a small fraction of the spacing, and re-evaluating would cost a step.
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    fn faces() -> WallFaces {
        WallFaces {
            lower: vec![0.0, 0.0],
            upper: vec![1.0, f64::INFINITY],
            obstacles: vec![(vec![0.4, 0.0], vec![0.5, 0.2])],
        }
    }

    #[test]
    fn the_clear_region_passes_only_particles_that_need_no_correction() {
        // A lattice over and around the tank, its faces and the obstacle's included: every
        // point the quick test passes is one the full test leaves alone, and most points
        // inside the tank are passed.
        let faces = faces();
        let clear = ClearRegion::of::<DVec2>(&faces);
        let (mut passed, mut inside) = (0, 0);
        for i in -20..=220 {
            for j in -20..=220 {
                let x = DVec2::new(i as f64 * 0.005, j as f64 * 0.005);
                let needs = corrected(&faces, x, DVec2::X, DVec2::ZERO).is_some();
                if clear.holds(x) {
                    assert!(!needs, "{x} passed but needs a correction");
                    passed += 1;
                }
                inside += usize::from(!needs);
            }
        }
        assert!(passed > inside * 9 / 10, "{passed} of {inside} passed");
        assert!(!clear.holds(DVec2::new(f64::NAN, 0.5)));
        // No obstacles: the tank's box alone.
        let open = ClearRegion::of::<DVec2>(&WallFaces {
            obstacles: Vec::new(),
            ..faces
        });
        assert!(open.holds(DVec2::new(0.45, 0.1)) && !open.holds(DVec2::new(1.01, 0.1)));
    }

    #[test]
    fn a_particle_past_a_face_is_mirrored_and_stops_going_into_the_wall() {
        let (x, v, depth) = corrected(
            &faces(),
            DVec2::new(1.003, 0.5),
            DVec2::new(2.0, -1.0),
            DVec2::ZERO,
        )
        .unwrap();
        assert!((x - DVec2::new(0.997, 0.5)).length() < 1e-12, "{x}");
        assert_eq!(v, DVec2::new(0.0, -1.0));
        assert!((depth - 0.003).abs() < 1e-12);
        // A particle already moving back keeps its velocity.
        let (_, v, _) = corrected(
            &faces(),
            DVec2::new(-0.01, 0.5),
            DVec2::new(0.5, 0.0),
            DVec2::ZERO,
        )
        .unwrap();
        assert_eq!(v, DVec2::new(0.5, 0.0));
        // Moving walls: the velocity into the wall is relative to the wall's.
        let (_, v, _) = corrected(
            &faces(),
            DVec2::new(-0.01, 0.5),
            DVec2::new(-0.5, 0.0),
            DVec2::new(0.3, 0.0),
        )
        .unwrap();
        assert_eq!(v, DVec2::new(0.3, 0.0));
    }

    #[test]
    fn inside_the_tank_and_above_an_open_top_nothing_moves() {
        assert!(corrected(&faces(), DVec2::new(0.2, 0.3), DVec2::X, DVec2::ZERO).is_none());
        assert!(corrected(&faces(), DVec2::new(0.2, 5.0), DVec2::Y, DVec2::ZERO).is_none());
        assert!(corrected(&faces(), DVec2::new(0.45, 0.25), DVec2::Y, DVec2::ZERO).is_none());
    }

    #[test]
    fn a_particle_in_an_obstacle_leaves_through_its_nearest_face() {
        // 0.01 below the top face, 0.04 from the left one.
        let (x, v, depth) = corrected(
            &faces(),
            DVec2::new(0.44, 0.19),
            DVec2::new(0.1, -2.0),
            DVec2::ZERO,
        )
        .unwrap();
        assert!((x - DVec2::new(0.44, 0.21)).length() < 1e-12, "{x}");
        assert_eq!(v, DVec2::new(0.1, 0.0));
        assert!((depth - 0.01).abs() < 1e-12);
        // In a corner of the tank: mirrored on both axes.
        let (x, _, _) = corrected(
            &faces(),
            DVec2::new(-0.002, -0.001),
            DVec2::ZERO,
            DVec2::ZERO,
        )
        .unwrap();
        assert!((x - DVec2::new(0.002, 0.001)).length() < 1e-12, "{x}");
    }
}
