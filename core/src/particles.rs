//! The particle store: structure of arrays.
//!
//! Fluid particles occupy indices `0..fluid_count`, boundary (wall) particles
//! `fluid_count..len`. Each set is kept sorted by neighbour-grid cell, so a particle's
//! neighbours are close in memory. `id` is the stable identity of a particle (its index at
//! creation), used for output and diagnostics.
//!
//! Arrays that only some physics needs are empty unless a plugin asks for them
//! (`anchor`, the rest position of boundary particles of moving bodies).

use crate::vector::Vector;

/// Body index of fluid particles.
pub const FLUID_BODY: u16 = u16::MAX;

/// All particles of a simulation.
#[derive(Clone, Debug, Default)]
pub struct Particles<V: Vector> {
    /// Number of fluid particles (they come first).
    pub fluid_count: usize,
    /// Positions, m.
    pub position: Vec<V>,
    /// Velocities, m/s (for boundary particles: the wall velocity).
    pub velocity: Vec<V>,
    /// Accelerations from the last right-hand-side evaluation (zero for boundary particles).
    pub acceleration: Vec<V>,
    /// Densities, kg/m³.
    pub density: Vec<f64>,
    /// Density rates from the last right-hand-side evaluation.
    pub density_rate: Vec<f64>,
    /// Pressures, Pa (from the equation of state or the wall model).
    pub pressure: Vec<f64>,
    /// Sound speeds, m/s.
    pub sound_speed: Vec<f64>,
    /// Masses, kg (kg/m in 2D).
    pub mass: Vec<f64>,
    /// Neighbours of each fluid particle in the last evaluation (fluid and wall).
    pub neighbours: Vec<u32>,
    /// Stable particle identities.
    pub id: Vec<u32>,
    /// Body index of boundary particles ([`FLUID_BODY`] for fluid).
    pub body: Vec<u16>,
    /// Rest positions of boundary particles that belong to moving bodies (empty otherwise).
    pub anchor: Vec<V>,
    /// Velocity of boundary particles in the viscous term, when the wall model sets one
    /// apart from the wall velocity (no-slip extrapolation; empty otherwise).
    pub viscous_velocity: Vec<V>,
    scratch_vector: Vec<V>,
    scratch_scalar: Vec<f64>,
    scratch_id: Vec<u32>,
    scratch_body: Vec<u16>,
}

impl<V: Vector> Particles<V> {
    /// Total number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Number of boundary particles.
    pub fn boundary_count(&self) -> usize {
        self.len() - self.fluid_count
    }

    /// Appends a particle; fluid particles must all be pushed before boundary ones.
    pub fn push(&mut self, position: V, velocity: V, density: f64, mass: f64, body: u16) {
        if body == FLUID_BODY {
            assert_eq!(
                self.fluid_count,
                self.len(),
                "fluid particles must come first"
            );
            self.fluid_count += 1;
        }
        self.id.push(self.position.len() as u32);
        self.neighbours.push(0);
        self.position.push(position);
        self.velocity.push(velocity);
        self.acceleration.push(V::ZERO);
        self.density.push(density);
        self.density_rate.push(0.0);
        self.pressure.push(0.0);
        self.sound_speed.push(0.0);
        self.mass.push(mass);
        self.body.push(body);
    }

    /// Reorders the particles of `range` so that slot `k` receives the particle that was at
    /// `range.start + order[k]`.
    ///
    /// `pressure`, `sound_speed` and `neighbours` are not moved: they are outputs of the
    /// right-hand-side evaluation, which every integrator runs after a sort and before they
    /// are read again (the EOS pass and the interaction pass overwrite them), so permuting
    /// them would be wasted memory traffic.
    pub fn permute(&mut self, range: std::ops::Range<usize>, order: &[u32]) {
        debug_assert_eq!(order.len(), range.len());
        let start = range.start;
        permute_slice(
            &mut self.position[range.clone()],
            order,
            &mut self.scratch_vector,
        );
        permute_slice(
            &mut self.velocity[range.clone()],
            order,
            &mut self.scratch_vector,
        );
        permute_slice(
            &mut self.acceleration[range.clone()],
            order,
            &mut self.scratch_vector,
        );
        permute_slice(
            &mut self.density[range.clone()],
            order,
            &mut self.scratch_scalar,
        );
        permute_slice(
            &mut self.density_rate[range.clone()],
            order,
            &mut self.scratch_scalar,
        );
        permute_slice(
            &mut self.mass[range.clone()],
            order,
            &mut self.scratch_scalar,
        );
        permute_slice(&mut self.id[range.clone()], order, &mut self.scratch_id);
        permute_slice(&mut self.body[range.clone()], order, &mut self.scratch_body);
        if start >= self.fluid_count {
            let local = start - self.fluid_count..range.end - self.fluid_count;
            if !self.anchor.is_empty() {
                permute_slice(
                    &mut self.anchor[local.clone()],
                    order,
                    &mut self.scratch_vector,
                );
            }
            if !self.viscous_velocity.is_empty() {
                permute_slice(
                    &mut self.viscous_velocity[local],
                    order,
                    &mut self.scratch_vector,
                );
            }
        }
    }
}

/// Gathers `data[order[k]]` into slot k, through `scratch`. The scratch only grows, so
/// permuting sets of different sizes (fluid, then walls) never refills it. Serial: a
/// parallel gather in rayon chunks measured slower at 24k and 89k particles on 1 and 2
/// threads (`neighbour_sort` benchmark), the gather being bound by memory traffic.
fn permute_slice<T: Copy>(data: &mut [T], order: &[u32], scratch: &mut Vec<T>) {
    let n = data.len();
    if n == 0 {
        return;
    }
    if scratch.len() < n {
        scratch.resize(n, data[0]);
    }
    let buffer = &mut scratch[..n];
    for (d, &k) in buffer.iter_mut().zip(order) {
        *d = data[k as usize];
    }
    data.copy_from_slice(buffer);
}
