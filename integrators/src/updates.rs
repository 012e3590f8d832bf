//! The elementwise state updates the integrators share, in parallel chunks above a size.
//!
//! Each element's arithmetic is the same whatever the chunking, so results do not depend on
//! the thread count.

use rayon::prelude::*;
use ressac_core::integrator::OdeState;

/// From this many values on, the elementwise updates run in parallel chunks (below it a
/// task's overhead, about a microsecond with polling workers, costs more than the update).
const PARALLEL_UPDATE: usize = 4_096;
/// Values per parallel chunk.
const UPDATE_CHUNK: usize = 2_048;

/// The chunk length of an update over `len` values: [`UPDATE_CHUNK`] from
/// [`PARALLEL_UPDATE`] values on, otherwise one chunk of everything, which rayon runs on the
/// calling thread without a task.
pub(crate) fn chunk_len(len: usize) -> usize {
    if len >= PARALLEL_UPDATE {
        UPDATE_CHUNK
    } else {
        len.max(1)
    }
}

/// Resizes a per-particle buffer of the integrator to `len` values (a no-op between steps).
pub(crate) fn fit(buffer: &mut Vec<f64>, len: usize) {
    if buffer.len() != len {
        buffer.resize(len, 0.0);
    }
}

/// `y += dt · rate`, elementwise.
pub(crate) fn kick(y: &mut [f64], rate: &[f64], dt: f64) {
    let c = chunk_len(y.len());
    (y.par_chunks_mut(c), rate.par_chunks(c))
        .into_par_iter()
        .for_each(|(y, rate)| {
            for (y, r) in y.iter_mut().zip(rate) {
                *y += dt * r;
            }
        });
}

/// `y = start + dt · (rate + other_rate)` elementwise; `other_rate` may be empty (then only
/// `rate` counts).
pub(crate) fn restart_from(
    y: &mut [f64],
    start: &[f64],
    rate: &[f64],
    other_rate: &[f64],
    dt: f64,
) {
    let c = chunk_len(y.len());
    y.par_chunks_mut(c).enumerate().for_each(|(chunk, y)| {
        let range = chunk * c..chunk * c + y.len();
        let (start, rate) = (&start[range.clone()], &rate[range.clone()]);
        if other_rate.is_empty() {
            for ((y, s), r) in y.iter_mut().zip(start).zip(rate) {
                *y = s + dt * r;
            }
        } else {
            let other = &other_rate[range];
            for (((y, s), r), o) in y.iter_mut().zip(start).zip(rate).zip(other) {
                *y = s + dt * (r + o);
            }
        }
    });
}

/// Replaces `dst` by a copy of `src` (keeping its allocation).
pub(crate) fn copy_into(dst: &mut Vec<f64>, src: &[f64]) {
    dst.clear();
    dst.extend_from_slice(src);
}

/// The start-of-step state, kept between stages (allocated once, reused).
#[derive(Clone, Debug, Default)]
pub(crate) struct Saved {
    pub(crate) position: Vec<f64>,
    pub(crate) velocity: Vec<f64>,
    pub(crate) density: Vec<f64>,
    pub(crate) acceleration: Vec<f64>,
    pub(crate) density_rate: Vec<f64>,
}

impl Saved {
    /// Copies the state (and its derivatives when asked).
    pub(crate) fn store(&mut self, s: &OdeState, with_derivatives: bool) {
        copy_into(&mut self.position, s.position);
        copy_into(&mut self.velocity, s.velocity);
        copy_into(&mut self.density, s.density);
        if with_derivatives {
            copy_into(&mut self.acceleration, s.acceleration);
            copy_into(&mut self.density_rate, s.density_rate);
        }
    }
}
