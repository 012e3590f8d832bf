//! The interaction pass with its fluid–fluid pairs in single precision
//! (`run.pair_precision = "F32"`).
//!
//! The fluid–fluid pairs of the half-stencil sweep are most of a step's work. Here they are
//! evaluated [`LANES32`] = 8 at a time in `f32` lanes ([`crate::lanes32`]), twice the pairs
//! per register of the `f64` sweep ([`crate::force`]), with the same terms: the kernel's and
//! the pair terms' single-precision lane forms ([`crate::kernel::Kernel`],
//! [`crate::pair_terms::ViscosityTerm`], [`crate::pair_terms::DiffusionTerm`]).
//!
//! What stays in `f64`: the particle state and its integration, the equation of state, the
//! wall models and the fluid–wall pairs (gathered by [`FusedPass`]), and every sum of a
//! particle's pairs once it leaves the lanes. Each pass first copies the fluid particles'
//! fields into structure-of-arrays `f32` arrays, with the positions taken relative to the
//! centre of the neighbour grid: a position is then rounded by at most 2⁻²⁴ of the grid's
//! half-width (1e-7 m in a 3.2 m tank, 2e-5 of the spacing at dx = 0.005 m), and a pair's
//! offset x_i − x_j, a difference of two such positions, by twice that.
//!
//! A particle keeps one `f32` partial sum per lane over its pairs (about three per lane in
//! 2D) and folds them in `f64` in a fixed order ([`F32s::sum_lanes`]); its partners' shares
//! are added in `f64`. The results are bitwise the same on any number of threads, as with
//! `f64`, and differ from the `f64` pass by the rounding of the pair arithmetic (measured
//! in docs/performance.md, "Precision").

use crate::force::{
    half_stencil_pass, ForceModel, FusedPass, PassInput, PassOutput, PassStats, SharedSums,
    MIN_CHUNK, PAIR_BATCH,
};
use crate::kernel::Kernel;
use crate::lanes::{compaction_table, VLanes, LANES};
use crate::lanes32::{gather_records, AxisArrays, F32s, VLanes32, LANES32};
use crate::neighbours::CellBlock;
use crate::pair_terms::{DiffusionTerm, PairLanes32, ViscosityTerm};
use crate::vector::Vector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::Mutex;

/// The precision of the fluid–fluid pair arithmetic (`run.pair_precision`).
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
pub enum PairPrecision {
    /// Double precision throughout.
    #[default]
    F64,
    /// The fluid–fluid pairs in single precision, eight per register (this module).
    F32,
}

/// The slots of a particle's single-precision record: v (three axes, the unused ones
/// zero), ρ, ρ − ρ0, m, c and p/ρ², in one 32-byte row, so that a batch reads eight rows
/// instead of gathering each field.
const VELOCITY: usize = 0;
const DENSITY: usize = 3;
const DENSITY_DEVIATION: usize = 4;
const MASS: usize = 5;
const SOUND_SPEED: usize = 6;
const PRESSURE_TERM: usize = 7;

/// The fluid particles' fields as the single-precision sweep reads them.
#[derive(Debug, Default)]
struct SingleFields {
    /// Positions relative to the origin (for the candidate scan).
    position: AxisArrays,
    /// One record per particle (the slots above).
    records: Vec<[f32; LANES32]>,
}

impl SingleFields {
    /// Copies the fluid particles' fields of `input`, rounded to `f32`.
    fn fill<V: Vector>(&mut self, input: &PassInput<V>, origin: V, rest_density: f64) {
        let nf = input.fluid_count;
        self.position.fill_from(&input.position[..nf], origin);
        self.records.resize(nf, [0.0; LANES32]);
        self.records
            .par_iter_mut()
            .enumerate()
            .with_min_len(MIN_CHUNK)
            .for_each(|(k, record)| {
                let v = input.velocity[k];
                for axis in 0..V::DIM {
                    record[VELOCITY + axis] = v.component(axis) as f32;
                }
                record[DENSITY] = input.density[k] as f32;
                record[DENSITY_DEVIATION] = (input.density[k] - rest_density) as f32;
                record[MASS] = input.mass[k] as f32;
                record[SOUND_SPEED] = input.sound_speed[k] as f32;
                record[PRESSURE_TERM] = input.pressure_term[k] as f32;
            });
    }

    /// Particle k's position (relative to the origin) in every lane.
    #[inline(always)]
    fn position_lanes<V: Vector>(&self, k: usize) -> VLanes32<V> {
        VLanes32::from_axes(std::array::from_fn(|axis| {
            F32s::splat(if axis < V::DIM {
                self.position.axes[axis][k]
            } else {
                0.0
            })
        }))
    }
}

/// What the sweep reads: the single-precision fields and the `f64` positions (a pair's
/// offset is taken in `f64`, then rounded).
struct SweepData<'a, V: Vector> {
    fields: &'a SingleFields,
    position: &'a [V],
}

/// What every pair of fluid particle i reads about i, in single precision.
struct SingleContext<V: Vector> {
    index: usize,
    /// x_i in `f64`.
    x: V,
    /// x_i relative to the fields' origin, in `f32` (for the candidate scan).
    position: VLanes32<V>,
    velocity: VLanes32<V>,
    density: f32,
    /// ρ_i − ρ0.
    density_deviation: f32,
    sound_speed: f32,
    pressure_term: f32,
    mass: f32,
    /// m_i / ρ_i.
    volume: f32,
    smoothing_length: f32,
    /// η² = 0.01 h².
    softening_squared: f32,
}

/// Particle i's lane sums over its pairs.
struct SingleSums<V: Vector> {
    acceleration: VLanes32<V>,
    density_rate: F32s,
    signal: F32s,
    pairs: u32,
}

/// The compaction of a group of eight candidates ([`compaction_table`]).
const COMPACTED_LANES32: [[u8; LANES32]; 1 << LANES32] =
    compaction_table::<LANES32, { 1 << LANES32 }>();

/// [`FusedPass`] with its fluid–fluid pairs in single precision (module docs).
pub struct SinglePrecisionPass<K: Kernel, Vis, Diff> {
    /// The `f64` pass: its kernel and pair terms, and its fluid–wall pairs.
    pub pass: FusedPass<K, Vis, Diff>,
    /// ρ0, from which the density deviations are taken.
    rest_density: f64,
    fields: Mutex<SingleFields>,
}

impl<K: Kernel, Vis, Diff> SinglePrecisionPass<K, Vis, Diff> {
    /// The single-precision form of `pass`, for a fluid of rest density `rest_density`.
    pub fn new(pass: FusedPass<K, Vis, Diff>, rest_density: f64) -> Self {
        Self {
            pass,
            rest_density,
            fields: Mutex::new(SingleFields::default()),
        }
    }
}

impl<V, K, Vis, Diff> ForceModel<V> for SinglePrecisionPass<K, Vis, Diff>
where
    V: Vector,
    K: Kernel,
    Vis: ViscosityTerm<V>,
    Diff: DiffusionTerm<V>,
{
    fn describe(&self) -> String {
        format!(
            "{}, fluid pairs in f32",
            ForceModel::<V>::describe(&self.pass)
        )
    }

    fn support_radius(&self) -> f64 {
        self.pass.kernel.radius
    }

    fn kernel_value(&self, r: f64) -> f64 {
        self.pass.kernel.value(r)
    }

    fn kernel_gradient_factor(&self, r: f64) -> f64 {
        self.pass.kernel.gradient_factor(r)
    }

    fn evaluate(&self, input: &PassInput<V>, output: &mut PassOutput<V>) -> PassStats {
        let mut fields = self.fields.lock().unwrap_or_else(|e| e.into_inner());
        fields.fill(input, input.grid.centre::<V>(), self.rest_density);
        let data = SweepData {
            fields: &fields,
            position: input.position,
        };
        let mut stats = half_stencil_pass(
            input,
            output,
            |block, shared| self.sweep_block(input, &data, block, shared),
            |i, sweep, wall_rows| self.pass.fluid_particle(i, input, Some(sweep), wall_rows),
        );
        stats.interactions += self.pass.boundary_entries(input, output);
        stats
    }
}

impl<K: Kernel, Vis, Diff> SinglePrecisionPass<K, Vis, Diff> {
    /// The pairs of one block of the half-stencil sweep; returns their largest signal speed.
    fn sweep_block<V: Vector>(
        &self,
        input: &PassInput<V>,
        data: &SweepData<V>,
        block: &CellBlock,
        shared: &SharedSums<V>,
    ) -> f64
    where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        input.grid.half_stencil_max(block, |i, own, ahead| {
            self.sweep_particle(data, shared, i, own, ahead)
        })
    }

    /// The pairs of fluid particle i with the rest of its own cell and the cells ahead,
    /// eight at a time; the last group is padded with i itself, whose pair with i
    /// contributes exactly nothing (zero offset, so zero gradient) and is not counted.
    #[inline(always)]
    fn sweep_particle<V: Vector>(
        &self,
        data: &SweepData<V>,
        shared: &SharedSums<V>,
        i: usize,
        own: std::ops::Range<usize>,
        ahead: &[std::ops::Range<usize>],
    ) -> f64
    where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let h = self.pass.kernel.h;
        let fields = data.fields;
        let record = &fields.records[i];
        let density = record[DENSITY];
        let context = SingleContext {
            index: i,
            x: data.position[i],
            position: fields.position_lanes(i),
            velocity: VLanes32::from_axes(std::array::from_fn(|axis| {
                F32s::splat(record[VELOCITY + axis])
            })),
            density,
            density_deviation: record[DENSITY_DEVIATION],
            sound_speed: record[SOUND_SPEED],
            pressure_term: record[PRESSURE_TERM],
            mass: record[MASS],
            volume: record[MASS] / density,
            smoothing_length: h as f32,
            softening_squared: (0.01 * h * h) as f32,
        };
        let r2_max = self.pass.kernel.radius_squared as f32;
        let mut sums = SingleSums {
            acceleration: VLanes32::zero(),
            density_rate: F32s::splat(0.0),
            signal: F32s::splat(0.0),
            pairs: 0,
        };
        let mut batch = [0u32; PAIR_BATCH + LANES32];
        let mut count = 0usize;
        for range in std::iter::once(own).chain(ahead.iter().cloned()) {
            self.scan(
                data, &context, range, r2_max, &mut batch, &mut count, &mut sums, shared,
            );
        }
        let whole = self.add_whole_groups(data, &context, &batch[..count], &mut sums, shared);
        let rest = count - whole;
        if rest > 0 {
            let mut group = [i as u32; LANES32];
            group[..rest].copy_from_slice(&batch[whole..count]);
            self.add_pairs(data, &context, &group, rest, &mut sums, shared);
        }
        // SAFETY: i lies in the block, which only this task writes in this phase.
        unsafe {
            shared.add(
                i,
                sums.acceleration.sum_lanes(),
                sums.density_rate.sum_lanes(),
                sums.pairs,
            )
        };
        sums.signal.max_lanes()
    }

    /// Appends to the batch the particles of `range` inside the support of i (eight
    /// distances at a time, without a branch per candidate), and evaluates the batch's whole
    /// groups of eight whenever it holds `PAIR_BATCH` or more, keeping the rest.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn scan<V: Vector>(
        &self,
        data: &SweepData<V>,
        i: &SingleContext<V>,
        range: std::ops::Range<usize>,
        r2_max: f32,
        batch: &mut [u32; PAIR_BATCH + LANES32],
        count: &mut usize,
        sums: &mut SingleSums<V>,
        shared: &SharedSums<V>,
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let fields = data.fields;
        let radius = F32s::splat(r2_max);
        let mut j = range.start;
        while j < range.end {
            // Eight candidates from j on; those past the range's end (the arrays have
            // LANES32 of padding) are masked out.
            let offsets = i.position.minus(VLanes32::load(&fields.position, j));
            let in_range = match range.end - j {
                left if left >= LANES32 => u32::MAX,
                left => (1u32 << left) - 1,
            };
            let inside = offsets.dot(offsets).lt(radius).bits() & in_range;
            let compacted = &COMPACTED_LANES32[inside as usize];
            let slots = &mut batch[*count..*count + LANES32];
            for k in 0..LANES32 {
                slots[k] = j as u32 + u32::from(compacted[k]);
            }
            *count += inside.count_ones() as usize;
            j += LANES32;
            self.flush_if_full(data, i, batch, count, sums, shared);
        }
    }

    /// Evaluates the whole groups of eight of a batch holding `PAIR_BATCH` or more pairs and
    /// moves the rest to its front.
    #[inline(always)]
    fn flush_if_full<V: Vector>(
        &self,
        data: &SweepData<V>,
        i: &SingleContext<V>,
        batch: &mut [u32; PAIR_BATCH + LANES32],
        count: &mut usize,
        sums: &mut SingleSums<V>,
        shared: &SharedSums<V>,
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        if *count < PAIR_BATCH {
            return;
        }
        let whole = self.add_whole_groups(data, i, &batch[..*count], sums, shared);
        batch.copy_within(whole..*count, 0);
        *count -= whole;
    }

    /// Evaluates the whole groups of eight at the front of `batch`; returns how many pairs
    /// they hold.
    #[inline(always)]
    fn add_whole_groups<V: Vector>(
        &self,
        data: &SweepData<V>,
        i: &SingleContext<V>,
        batch: &[u32],
        sums: &mut SingleSums<V>,
        shared: &SharedSums<V>,
    ) -> usize
    where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let groups = batch.chunks_exact(LANES32);
        let whole = batch.len() - groups.remainder().len();
        for group in groups {
            let group: &[u32; LANES32] = group.try_into().expect("eight slots");
            self.add_pairs(data, i, group, LANES32, sums, shared);
        }
        whole
    }

    /// The pairs (i, j_k) of a group of eight, the first `valid` of them real: i's shares
    /// to its lane sums, j's to `shared`. The terms of [`FusedPass`]'s half-stencil sweep:
    /// continuity (paper eq. 14), momentum (eq. 13), viscosity and density diffusion, in
    /// their two-sided form.
    #[inline(always)]
    fn add_pairs<V: Vector>(
        &self,
        data: &SweepData<V>,
        i: &SingleContext<V>,
        js: &[u32; LANES32],
        valid: usize,
        sums: &mut SingleSums<V>,
        shared: &SharedSums<V>,
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        // x_i − x_j in f64, then rounded: a pair's offset keeps f32's relative precision
        // however far from the origin the pair lies.
        let x_i = VLanes::splat(i.x);
        let low: [usize; LANES] = std::array::from_fn(|k| js[k] as usize);
        let high: [usize; LANES] = std::array::from_fn(|k| js[LANES + k] as usize);
        let offset = VLanes32::narrow(
            x_i.minus(VLanes::gather(data.position, low)),
            x_i.minus(VLanes::gather(data.position, high)),
        );
        let r2 = offset.dot(offset);
        let gradient = offset.scale(self.pass.kernel.gradient_factor_lanes32(r2.sqrt()));
        let columns = gather_records(&data.fields.records, js);
        let velocity_j = VLanes32::from_axes([
            columns[VELOCITY],
            columns[VELOCITY + 1],
            columns[VELOCITY + 2],
        ]);
        let relative_velocity = i.velocity.minus(velocity_j);
        let rho_j = columns[DENSITY];
        let inverse_softened = 1.0 / (r2 + i.softening_squared);
        // One division for 1/ρ_j and 1/(ρ_i + ρ_j), as in the f64 pass.
        let density_sum = i.density + rho_j;
        let reciprocal = 1.0 / (rho_j * density_sum);
        let mass_j = columns[MASS];
        let pairs = PairLanes32 {
            offset,
            distance_squared: r2,
            inverse_softened_distance_squared: inverse_softened,
            gradient,
            relative_velocity,
            density_i: i.density,
            density_j: rho_j,
            density_difference: columns[DENSITY_DEVIATION] - i.density_deviation,
            mass_j,
            inverse_density_j: density_sum * reciprocal,
            inverse_density_sum: rho_j * reciprocal,
            sound_speed_i: i.sound_speed,
            sound_speed_j: columns[SOUND_SPEED],
            smoothing_length: i.smoothing_length,
            mu: i.smoothing_length * relative_velocity.dot(offset) * inverse_softened,
        };
        let pressure_j = columns[PRESSURE_TERM];
        let signal = F32s::splat(i.sound_speed).max(pairs.sound_speed_j) + pairs.mu.abs();
        let divergence = relative_velocity.dot(gradient);
        let force = gradient
            .scale(-(i.pressure_term + pressure_j))
            .plus(self.pass.viscosity.pair_force_lanes32(&pairs));
        let flux = self.pass.diffusion.density_flux_lanes32(&pairs);
        sums.acceleration = sums.acceleration.plus(force.scale(mass_j));
        sums.density_rate += mass_j * divergence + flux * (mass_j * pairs.inverse_density_j);
        sums.signal = sums.signal.max(signal);
        sums.pairs += valid as u32;
        let acceleration_j = force.scale(F32s::splat(-i.mass)).to_vectors();
        let density_rate_j = (i.mass * divergence - flux * i.volume).to_array();
        for k in 0..valid {
            debug_assert_ne!(js[k] as usize, i.index);
            // SAFETY: j lies in i's cell or a cell ahead of it, which only this block writes
            // in this phase (`CellGrid::half_sweep_phases`).
            unsafe {
                shared.add(
                    js[k] as usize,
                    acceleration_j[k],
                    f64::from(density_rate_j[k]),
                    1,
                )
            };
        }
    }
}
