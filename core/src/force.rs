//! The fused WCSPH interaction pass.
//!
//! One pass over the neighbours of every fluid particle computes, together:
//! - the continuity equation (paper eq. 14): `dρ_i/dt = Σ_j m_j (v_i − v_j)·∇_i W_ij`,
//! - the momentum equation (paper eq. 13):
//!   `dv_i/dt = g − Σ_j m_j (p_i/ρ_i² + p_j/ρ_j²) ∇_i W_ij`,
//! - the chosen viscosity and density-diffusion terms ([`crate::pair_terms`]),
//! - the time-step quantities (largest acceleration, largest `c_i + max_j |μ_ij|`).
//!
//! Two traversals of the fluid–fluid pairs give the same sums ([`PairTraversal`]):
//! - the **gather**: each fluid particle sums over all its neighbours and writes only its own
//!   entries; every pair is evaluated twice, once from each side;
//! - the **half-stencil sweep** (the default): every pair is evaluated once and both particles
//!   get their share (the pair terms are antisymmetric: `m_j f_ij` to i, `−m_i f_ij` to j).
//!   The cells are swept in blocks of 4 colours (8 in 3D, [`CellGrid::half_sweep_phases`]);
//!   the blocks of one colour write disjoint particles, so they run in parallel and add
//!   their shares straight into the sums, and each particle's sum is added up in the same
//!   order on any number of threads.
//!
//! Both give bitwise the same result on any number of threads (they differ from each other
//! by the rounding of a different summation order). Fluid–wall pairs are gathered from the
//! fluid side in both.
//!
//! In the half-stencil sweep and the fluid–wall gather the candidates inside the support are
//! compacted into batches and evaluated four pairs at a time ([`crate::lanes`]), with the
//! arithmetic of the pairs one by one; a particle keeps one partial sum per lane and adds
//! them up in a fixed order when its pairs are done. The pass is monomorphised over the
//! kernel and the two pair terms:
//! [`ForceSpec::build`] turns a run-time choice into one concrete loop.

use crate::kernel::{Kernel, KernelEval};
use crate::lanes::{compaction_table, F64s, VLanes, LANES, LANES_ARE_VECTORS};
use crate::neighbours::{CandidateRows, CellBlock, CellGrid, ParticleSet};
use crate::pair_terms::{
    ArtificialViscosity, DensityDiffusion, DiffusionChoice, DiffusionTerm, LaminarViscosity,
    NoDiffusion, NoViscosity, PairData, PairLanes, ViscosityChoice, ViscosityTerm, WallFriction,
};
use crate::single_precision::{PairPrecision, SinglePrecisionPass};
use crate::vector::Vector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Smallest number of particles a rayon task handles: about 60 µs of pair sums, so a task's
/// overhead (about a microsecond) stays small, while the tasks left when one thread runs out
/// of work are short enough to balance the two threads on a 5k-particle pass (the mean pass
/// time fell by 4 % at 5k and 20k fluid particles against 512).
pub const MIN_CHUNK: usize = 128;
/// Largest number of particles a rayon task handles. Rayon's adaptive splitting alone leaves
/// about a quarter of the particles per task on 2 threads; on a shared machine, a thread
/// descheduled in the middle of such a task holds the whole pass back, while smaller tasks
/// let the other thread steal the rest.
pub const MAX_CHUNK: usize = 2048;

/// Largest number of blocks a rayon task of the half-stencil sweep handles (a block holds
/// about 2 × 3.2 × 3.2 ≈ 20 particles in 2D at h = 1.6 dx): small enough for the two threads
/// to share a phase of a 1.7k-particle run evenly.
pub const SWEEP_MAX_BLOCKS: usize = 16;

/// Fluid particles per task of the half-stencil pass's finishing loop (wall pairs, body
/// force, statistics): about 40 tasks at 20k particles.
const FINISH_CHUNK: usize = 512;

/// Candidates compacted before they are evaluated in the half-stencil sweep.
pub(crate) const PAIR_BATCH: usize = 64;

/// The fluid particles' sums (dv/dt, dρ/dt, neighbour count) as raw pointers, written by
/// the blocks of one colour of the half-stencil sweep in parallel. Sound because the blocks
/// of one colour write disjoint particles ([`CellGrid::half_sweep_phases`], tested in
/// `tests/half_stencil.rs`) and nothing else touches the sums during a phase.
pub(crate) struct SharedSums<V> {
    acceleration: *mut V,
    density_rate: *mut f64,
    neighbours: *mut u32,
    len: usize,
}

// SAFETY: the pointers are only written through `add`, under the disjointness above.
unsafe impl<V: Send> Send for SharedSums<V> {}
unsafe impl<V: Sync> Sync for SharedSums<V> {}

impl<V: Vector> SharedSums<V> {
    /// The sums over the fluid particles' entries of a pass's output.
    pub(crate) fn new(
        acceleration: &mut [V],
        density_rate: &mut [f64],
        neighbours: &mut [u32],
    ) -> Self {
        assert!(acceleration.len() == density_rate.len() && density_rate.len() == neighbours.len());
        Self {
            acceleration: acceleration.as_mut_ptr(),
            density_rate: density_rate.as_mut_ptr(),
            neighbours: neighbours.as_mut_ptr(),
            len: acceleration.len(),
        }
    }

    /// Adds to particle k's sums.
    ///
    /// # Safety
    /// No other thread reads or writes particle k's entries during the call.
    #[inline(always)]
    pub(crate) unsafe fn add(&self, k: usize, acceleration: V, density_rate: f64, neighbours: u32) {
        assert!(k < self.len, "half-stencil sweep wrote outside the fluid");
        // SAFETY: k is in bounds (checked) and the caller holds k exclusively.
        unsafe {
            *self.acceleration.add(k) += acceleration;
            *self.density_rate.add(k) += density_rate;
            *self.neighbours.add(k) += neighbours;
        }
    }
}

/// The frame of a half-stencil pass over the fluid particles' entries of `output`: zeroes
/// them, runs `sweep_block` on every block of each colour in parallel (each adds its pairs'
/// shares through the [`SharedSums`] and returns their largest signal speed), then gives
/// each fluid particle's sweep result (dv/dt, dρ/dt, neighbour count) to `finish`, which
/// adds the rest (its wall neighbours, the body force) and returns the particle's entries
/// and statistics. The statistics' signal speed includes the pairs'.
pub(crate) fn half_stencil_pass<V: Vector>(
    input: &PassInput<V>,
    output: &mut PassOutput<V>,
    sweep_block: impl Fn(&CellBlock, &SharedSums<V>) -> f64 + Sync,
    finish: impl Fn(usize, (V, f64, u32), &mut CandidateRows) -> (V, f64, PassStats) + Sync,
) -> PassStats {
    let nf = input.fluid_count;
    let acceleration = &mut output.acceleration[..nf];
    let density_rate = &mut output.density_rate[..nf];
    let neighbours = &mut output.neighbours[..nf];
    acceleration.fill(V::ZERO);
    density_rate.fill(0.0);
    neighbours.fill(0);
    let shared = SharedSums::new(acceleration, density_rate, neighbours);
    let mut pair_signal = 0.0f64;
    for phase in input.grid.half_sweep_phases() {
        let phase_signal = phase
            .par_iter()
            .with_max_len(SWEEP_MAX_BLOCKS)
            .map(|block| sweep_block(block, &shared))
            .reduce(|| 0.0, f64::max);
        pair_signal = pair_signal.max(phase_signal);
    }
    // Plain loops over chunks: the per-particle adaptors of a zipped parallel iterator
    // cost about as much as the finishing of a particle far from the walls.
    let mut stats = acceleration
        .par_chunks_mut(FINISH_CHUNK)
        .zip(density_rate.par_chunks_mut(FINISH_CHUNK))
        .zip(neighbours.par_chunks_mut(FINISH_CHUNK))
        .enumerate()
        .map(|(chunk, ((acc, rate), count))| {
            let mut rows = CandidateRows::default();
            let mut stats = PassStats::empty();
            let first = chunk * FINISH_CHUNK;
            for (k, ((acc, rate), count)) in acc.iter_mut().zip(rate).zip(count).enumerate() {
                let (a, d, s) = finish(first + k, (*acc, *rate, *count), &mut rows);
                *acc = a;
                *rate = d;
                *count = s.min_neighbours.1;
                stats = stats.merge(s);
            }
            stats
        })
        .reduce(PassStats::empty, PassStats::merge);
    stats.max_signal_speed = stats.max_signal_speed.max(pair_signal);
    stats
}

/// Lane k is `field[js[k]]`.
///
/// # Safety
/// Every index of `js` is below `field.len()`.
#[inline(always)]
pub(crate) unsafe fn gather_lanes(field: &[f64], js: [usize; LANES]) -> F64s {
    // SAFETY: the caller guarantees the indices.
    F64s::from_fn(|k| unsafe { *field.get_unchecked(js[k]) })
}

/// How many of `len` items go through the lanes: whole groups of LANES where the lanes are
/// vector registers, none elsewhere.
#[inline(always)]
pub(crate) fn lane_part(len: usize) -> usize {
    if LANES_ARE_VECTORS {
        len / LANES * LANES
    } else {
        0
    }
}

/// The compaction of a group of LANES candidates ([`compaction_table`]).
const COMPACTED_LANES: [[u8; LANES]; 1 << LANES] = compaction_table::<LANES, { 1 << LANES }>();

/// Appends to `batch[*count..]` the particles of `range` within `r2_max` of `x_i`, their
/// distances computed LANES at a time (the candidates of a cell row are contiguous), and
/// calls `flush` on the batch whenever it holds `PAIR_BATCH` or more. Without a branch per
/// candidate: each is written and counted only if inside (about a third of the candidates
/// are outside, in no predictable order).
#[inline(always)]
pub(crate) fn scan_candidates<V: Vector>(
    positions: &[V],
    range: std::ops::Range<usize>,
    x_i: V,
    r2_max: f64,
    batch: &mut [u32; PAIR_BATCH + LANES],
    count: &mut usize,
    mut flush: impl FnMut(&[u32]),
) {
    let x_lanes = VLanes::splat(x_i);
    let radius_lanes = F64s::splat(r2_max);
    let (grouped, rest) = positions[range.clone()].split_at(lane_part(range.len()));
    let mut j = range.start;
    for group in grouped.chunks_exact(LANES) {
        let offsets = x_lanes.minus(VLanes::load(group));
        let inside = offsets.dot(offsets).lt(radius_lanes).bits();
        // All LANES slots are written (the batch has LANES spare); the inside ones first,
        // and only they are counted.
        let compacted = &COMPACTED_LANES[inside as usize];
        let slots = &mut batch[*count..*count + LANES];
        for k in 0..LANES {
            slots[k] = j as u32 + u32::from(compacted[k]);
        }
        *count += inside.count_ones() as usize;
        j += LANES;
        if *count >= PAIR_BATCH {
            flush(&batch[..*count]);
            *count = 0;
        }
    }
    for x_j in rest {
        let r2 = (x_i - *x_j).norm_squared();
        batch[*count] = j as u32;
        *count += usize::from(r2 < r2_max);
        j += 1;
    }
    if *count >= PAIR_BATCH {
        flush(&batch[..*count]);
        *count = 0;
    }
}

/// The candidates of `rows` (`(first, end)` index ranges, as from
/// [`CellGrid::candidate_rows_of_sorted`]) inside the support of `x_i`, in batches
/// ([`scan_candidates`]): `flush` gets each batch as it fills, then the rest (possibly
/// empty).
#[inline(always)]
pub(crate) fn scan_rows<V: Vector>(
    positions: &[V],
    rows: &[(u32, u32)],
    x_i: V,
    r2_max: f64,
    mut flush: impl FnMut(&[u32]),
) {
    let mut batch = [0u32; PAIR_BATCH + LANES];
    let mut count = 0usize;
    for &(first, last) in rows {
        let range = first as usize..last as usize;
        scan_candidates(
            positions, range, x_i, r2_max, &mut batch, &mut count, &mut flush,
        );
    }
    flush(&batch[..count]);
}

/// What the interaction pass reads.
pub struct PassInput<'a, V: Vector> {
    /// The neighbour grid (particles sorted by cell).
    pub grid: &'a CellGrid,
    /// Number of fluid particles (indices `0..fluid_count`).
    pub fluid_count: usize,
    /// Positions of all particles.
    pub position: &'a [V],
    /// Velocities of all particles (wall velocity for boundary particles).
    pub velocity: &'a [V],
    /// Densities.
    pub density: &'a [f64],
    /// Pressures.
    pub pressure: &'a [f64],
    /// p/ρ² (the pressure term of the momentum equation, computed once per particle).
    pub pressure_term: &'a [f64],
    /// Sound speeds.
    pub sound_speed: &'a [f64],
    /// Masses.
    pub mass: &'a [f64],
    /// Body acceleration added to every fluid particle (gravity, tank-frame inertia).
    pub body_acceleration: V,
    /// Whether boundary particles take part in the sums of fluid particles.
    pub boundary_in_sums: bool,
    /// Whether boundary particles evolve their density by continuity (dynamic boundaries).
    pub boundary_density_evolves: bool,
    /// Whether the viscosity term acts on fluid–wall pairs (false: free-slip walls).
    pub wall_viscosity: bool,
    /// Velocities of boundary particles in the viscous term (indexed from the first boundary
    /// particle), or empty to use `velocity`.
    pub viscous_velocity: &'a [V],
    /// Body index of every particle ([`crate::particles::AIR_BODY`] marks the air of a
    /// two-phase scene; only the two-phase pass reads it).
    pub body: &'a [u16],
}

/// What the interaction pass writes.
pub struct PassOutput<'a, V: Vector> {
    /// dv/dt of every particle (only fluid entries are written).
    pub acceleration: &'a mut [V],
    /// dρ/dt of every particle (boundary entries only when their density evolves).
    pub density_rate: &'a mut [f64],
    /// Neighbour count of every fluid particle.
    pub neighbours: &'a mut [u32],
}

/// Time-step and cost quantities gathered by a pass.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PassStats {
    /// max_i |dv_i/dt|.
    pub max_acceleration: f64,
    /// max_i (c_i + max_j |μ_ij|), the signal speed of the CFL criterion.
    pub max_signal_speed: f64,
    /// Number of pair interactions evaluated.
    pub interactions: u64,
    /// Index of the fluid particle with the fewest neighbours, and their number.
    pub min_neighbours: (usize, u32),
}

impl PassStats {
    pub(crate) fn merge(self, other: Self) -> Self {
        Self {
            max_acceleration: self.max_acceleration.max(other.max_acceleration),
            max_signal_speed: self.max_signal_speed.max(other.max_signal_speed),
            interactions: self.interactions + other.interactions,
            min_neighbours: if other.min_neighbours.1 < self.min_neighbours.1 {
                other.min_neighbours
            } else {
                self.min_neighbours
            },
        }
    }
    pub(crate) fn empty() -> Self {
        Self {
            min_neighbours: (0, u32::MAX),
            ..Self::default()
        }
    }
}

/// A right-hand-side evaluator: the monomorphised interaction pass behind a trait object
/// (one virtual call per evaluation, none per pair).
pub trait ForceModel<V: Vector>: Send + Sync {
    /// A one-line description (kernel, viscosity, diffusion and their parameters).
    fn describe(&self) -> String;
    /// Kernel support radius, m.
    fn support_radius(&self) -> f64;
    /// `W(r)` of the pass's kernel (for gauges and diagnostics).
    fn kernel_value(&self, r: f64) -> f64;
    /// `F(r)` of the pass's kernel, with `∇_i W_ij = F(r) (x_i − x_j)` (zero at r = 0).
    fn kernel_gradient_factor(&self, r: f64) -> f64;
    /// Evaluates dv/dt and dρ/dt.
    fn evaluate(&self, input: &PassInput<V>, output: &mut PassOutput<V>) -> PassStats;
}

/// How the interaction pass visits the fluid–fluid pairs (`run.pair_traversal`).
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
pub enum PairTraversal {
    /// The faster one for the dimension (measured, docs/performance.md).
    #[default]
    Auto,
    /// Each particle sums over all its neighbours: every pair is evaluated twice.
    Gather,
    /// Every pair is evaluated once and both particles get their share.
    HalfStencil,
}

impl PairTraversal {
    /// The traversal `Auto` stands for in `dimension`.
    pub fn resolve(self, _dimension: usize) -> Self {
        match self {
            PairTraversal::Auto => PairTraversal::HalfStencil,
            other => other,
        }
    }
}

/// The parameters of the interaction pass that do not depend on the kernel.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ForceSpec {
    /// Space dimension.
    pub dimension: usize,
    /// Smoothing length h, m.
    pub smoothing_length: f64,
    /// Reference density ρ0.
    pub reference_density: f64,
    /// Reference sound speed c0.
    pub reference_sound_speed: f64,
    /// Kinematic viscosity ν (laminar viscosity).
    pub kinematic_viscosity: f64,
    /// Gravity, m/s² (for the hydrostatic correction of density diffusion).
    pub gravity: Vec<f64>,
    /// Viscosity term.
    pub viscosity: ViscosityChoice,
    /// Density-diffusion term.
    pub diffusion: DiffusionChoice,
    /// How the fluid–fluid pairs are visited.
    #[serde(default)]
    pub traversal: PairTraversal,
    /// The air of a two-phase scene (none: single-phase).
    #[serde(default)]
    pub two_phase: Option<crate::two_phase::TwoPhaseSpec>,
    /// The precision of the fluid–fluid pairs ([`crate::single_precision`]).
    #[serde(default)]
    pub precision: PairPrecision,
}

impl ForceSpec {
    /// The spec of a scene's resolved parameters and pair terms.
    pub fn new(
        resolved: &crate::parameters::ResolvedParameters,
        viscosity: ViscosityChoice,
        diffusion: DiffusionChoice,
    ) -> Self {
        Self {
            dimension: resolved.dimension,
            smoothing_length: resolved.smoothing_length,
            reference_density: resolved.density,
            reference_sound_speed: resolved.sound_speed,
            kinematic_viscosity: resolved.kinematic_viscosity,
            gravity: resolved.gravity.clone(),
            viscosity,
            diffusion,
            traversal: PairTraversal::Auto,
            two_phase: None,
            precision: PairPrecision::F64,
        }
    }

    /// The monomorphised pass for `kernel` with this spec's pair terms.
    pub fn build<K: Kernel, V: Vector>(&self, kernel: K) -> Box<dyn ForceModel<V>> {
        assert_eq!(self.dimension, V::DIM, "ForceSpec dimension");
        let eval = KernelEval::new(kernel, self.smoothing_length, V::DIM);
        match self.viscosity {
            ViscosityChoice::None => self.with_viscosity::<K, V, _>(eval, NoViscosity),
            ViscosityChoice::Artificial { alpha, beta, .. } => {
                self.with_viscosity::<K, V, _>(eval, ArtificialViscosity { alpha, beta })
            }
            ViscosityChoice::Laminar => self.with_viscosity::<K, V, _>(
                eval,
                LaminarViscosity {
                    kinematic_viscosity: self.kinematic_viscosity,
                },
            ),
        }
    }

    fn with_viscosity<K: Kernel, V: Vector, Vis: ViscosityTerm<V>>(
        &self,
        kernel: KernelEval<K>,
        viscosity: Vis,
    ) -> Box<dyn ForceModel<V>> {
        let description = format!(
            "kernel {:?}, h = {:.4e} m, viscosity {:?}, density diffusion {:?}, pairs {:?}",
            kernel.kernel,
            self.smoothing_length,
            self.viscosity,
            self.diffusion,
            self.traversal.resolve(V::DIM)
        );
        let wall_friction = WallFriction::new(self.viscosity, self.kinematic_viscosity);
        let traversal = self.traversal.resolve(V::DIM);
        let water_sound_speed = self.reference_sound_speed;
        macro_rules! pass {
            ($diffusion:expr) => {{
                let pass = FusedPass {
                    kernel,
                    viscosity,
                    wall_friction,
                    diffusion: $diffusion(water_sound_speed),
                    traversal,
                    description,
                };
                match (&self.two_phase, self.precision) {
                    (None, PairPrecision::F64) => Box::new(pass) as Box<dyn ForceModel<V>>,
                    // The scene refuses F32 with the gather or with air.
                    (None, PairPrecision::F32) => {
                        Box::new(SinglePrecisionPass::new(pass, self.reference_density))
                    }
                    (Some(air), _) => Box::new(crate::two_phase::TwoPhasePass::new(
                        pass,
                        $diffusion(air.air_sound_speed),
                        air,
                    )),
                }
            }};
        }
        match self.diffusion {
            DiffusionChoice::None => pass!(|_| NoDiffusion),
            DiffusionChoice::MolteniColagrossi { delta } => {
                pass!(|c0| self.density_diffusion::<V>(delta, false, c0))
            }
            DiffusionChoice::Fourtakas { delta } => {
                pass!(|c0| self.density_diffusion::<V>(delta, true, c0))
            }
        }
    }

    /// The δ-SPH term of a phase of sound speed `c0` (its hydrostatic correction takes each
    /// pair's own ρ/c², [`DensityDiffusion`]).
    fn density_diffusion<V: Vector>(
        &self,
        delta: f64,
        hydrostatic: bool,
        c0: f64,
    ) -> DensityDiffusion<V> {
        let g = V::from_slice(&self.gravity);
        DensityDiffusion {
            coefficient: delta * self.smoothing_length * c0,
            hydrostatic_gravity: if hydrostatic { g } else { V::ZERO },
        }
    }
}

/// The interaction pass for one kernel and one pair of terms.
pub struct FusedPass<K: Kernel, Vis, Diff> {
    /// Kernel bound to h and the dimension.
    pub kernel: KernelEval<K>,
    /// Viscosity term (between fluid particles).
    pub viscosity: Vis,
    /// Viscous stress between fluid and no-slip wall particles.
    pub wall_friction: WallFriction,
    /// Density-diffusion term.
    pub diffusion: Diff,
    /// How the fluid–fluid pairs are visited (`Auto` is read as the gather).
    pub traversal: PairTraversal,
    /// Human-readable description.
    pub description: String,
}

/// What every pair of particle i shares, read once per particle: particle i's values and
/// the pass constants.
pub(crate) struct PairContext<V: Vector> {
    /// h.
    pub(crate) smoothing_length: f64,
    /// η² = 0.01 h², the softening of 1/r² in μ_ij and the pair terms.
    pub(crate) softening_squared: f64,
    pub(crate) index: usize,
    pub(crate) velocity: V,
    pub(crate) density: f64,
    pub(crate) sound_speed: f64,
    /// p_i / ρ_i².
    pub(crate) pressure_term: f64,
    /// m_i / ρ_i.
    pub(crate) volume: f64,
}

/// The sums of one fluid particle over its neighbours.
struct Sums<V: Vector> {
    acceleration: V,
    density_rate: f64,
    max_mu: f64,
    neighbours: u32,
}

/// Particle i's sums over the pairs it evaluates in lanes: one partial sum per lane, kept
/// in registers while i's batches are evaluated (adding each pair to one scalar sum chains
/// every addition on the one before), and folded into i's [`Sums`] when i's pairs are
/// done, in a fixed order ([`F64s::sum_lanes`]): the same bits on any thread count.
#[derive(Clone, Copy)]
struct LaneSums<V: Vector> {
    acceleration: VLanes<V>,
    density_rate: F64s,
    max_mu: F64s,
    pairs: u32,
}

impl<V: Vector> LaneSums<V> {
    #[inline(always)]
    fn zero() -> Self {
        Self {
            acceleration: VLanes::zero(),
            density_rate: F64s::splat(0.0),
            max_mu: F64s::splat(0.0),
            pairs: 0,
        }
    }

    /// Adds LANES pairs' shares.
    #[inline(always)]
    fn add(&mut self, acceleration: VLanes<V>, density_rate: F64s, mu: F64s) {
        self.acceleration = self.acceleration.plus(acceleration);
        self.density_rate += density_rate;
        self.max_mu = self.max_mu.max(mu);
        self.pairs += LANES as u32;
    }
}

impl<V: Vector> Sums<V> {
    /// Adds the lanes' sums, folded (after the pairs evaluated one by one).
    #[inline(always)]
    fn absorb(&mut self, lanes: &LaneSums<V>) {
        self.acceleration += lanes.acceleration.sum_lanes();
        self.density_rate += lanes.density_rate.sum_lanes();
        self.max_mu = self.max_mu.max(lanes.max_mu.max_lanes());
        self.neighbours += lanes.pairs;
    }
}

impl<K: Kernel, Vis, Diff> FusedPass<K, Vis, Diff> {
    /// Adds the pair (i, j) to the sums of i; `FLUID` tells whether j is a fluid particle
    /// (a constant, so each neighbour loop is compiled without the other set's branches).
    #[inline(always)]
    fn add_pair<V: Vector, const FLUID: bool>(
        &self,
        input: &PassInput<V>,
        i: &PairContext<V>,
        sums: &mut Sums<V>,
        j: usize,
        offset: V,
        r2: f64,
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        if FLUID && j == i.index {
            return;
        }
        sums.neighbours += 1;
        let pair = self.pair_data(input, i, j, offset, r2);
        let (gradient, relative_velocity, m_j) =
            (pair.gradient, pair.relative_velocity, pair.mass_j);
        sums.max_mu = sums.max_mu.max(pair.mu.abs());
        // Continuity, eq. (14).
        sums.density_rate += m_j * relative_velocity.dot(gradient);
        // Momentum, eq. (13).
        // A wall never draws the fluid in: a fluid particle in tension (p < 0, at a free
        // surface or in spray) that moves towards a wall particle takes no suction from it
        // (the wall models keep the wall's own pressure ≥ 0); without this, spray in tension
        // is drawn into a wall. Moving away, the tension holds it as the fluid around it would.
        let own_term = if FLUID || relative_velocity.dot(offset) >= 0.0 {
            i.pressure_term
        } else {
            i.pressure_term.max(0.0)
        };
        sums.acceleration -= gradient * (m_j * (own_term + input.pressure_term[j]));
        if FLUID {
            sums.acceleration += self.viscosity.acceleration(&pair);
            sums.density_rate += self.diffusion.density_rate(&pair);
        } else if input.wall_viscosity {
            sums.acceleration += self.wall_friction_acceleration(input, i, j, &pair);
        }
    }

    /// The viscous acceleration of fluid particle i from wall particle j of a no-slip wall
    /// ([`WallFriction`]), with the wall particle's viscous velocity when the wall model sets
    /// one.
    #[inline(always)]
    pub(crate) fn wall_friction_acceleration<V: Vector>(
        &self,
        input: &PassInput<V>,
        i: &PairContext<V>,
        j: usize,
        pair: &PairData<V>,
    ) -> V
    where
        Vis: ViscosityTerm<V>,
    {
        let viscous_pair = if input.viscous_velocity.is_empty() {
            *pair
        } else {
            let v_wall = input.viscous_velocity[j - input.fluid_count];
            let relative_velocity = i.velocity - v_wall;
            PairData {
                relative_velocity,
                mu: i.smoothing_length
                    * relative_velocity.dot(pair.offset)
                    * pair.inverse_softened_distance_squared,
                ..*pair
            }
        };
        let friction = &self.wall_friction;
        let mut acceleration = friction.laminar.acceleration(&viscous_pair);
        if friction.scene_term_factor > 0.0 {
            acceleration += self.viscosity.acceleration(&viscous_pair) * friction.scene_term_factor;
        }
        acceleration
    }

    /// What every pair of fluid particle i reads about i.
    #[inline(always)]
    pub(crate) fn context<V: Vector>(&self, i: usize, input: &PassInput<V>) -> PairContext<V> {
        let h = self.kernel.h;
        PairContext {
            smoothing_length: h,
            softening_squared: 0.01 * h * h,
            index: i,
            velocity: input.velocity[i],
            density: input.density[i],
            sound_speed: input.sound_speed[i],
            pressure_term: input.pressure_term[i],
            volume: input.mass[i] / input.density[i],
        }
    }

    /// Sums over the neighbours of fluid particle i; returns (dv_i/dt, dρ_i/dt, stats).
    /// With `fluid_sums` (the half-stencil sweep's results for i: dv/dt, dρ/dt, neighbour
    /// count) only the wall neighbours are added to them; without, the fluid neighbours
    /// are gathered too.
    #[inline(always)]
    pub(crate) fn fluid_particle<V: Vector>(
        &self,
        i: usize,
        input: &PassInput<V>,
        fluid_sums: Option<(V, f64, u32)>,
        wall_rows: &mut CandidateRows,
    ) -> (V, f64, PassStats)
    where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let x_i = input.position[i];
        let r2_max = self.kernel.radius_squared;
        let mut sums = match fluid_sums {
            Some((acceleration, density_rate, neighbours)) => Sums {
                acceleration,
                density_rate,
                max_mu: 0.0,
                neighbours,
            },
            None => {
                let particle = self.context(i, input);
                let mut sums = Sums {
                    acceleration: V::ZERO,
                    density_rate: 0.0,
                    max_mu: 0.0,
                    neighbours: 0,
                };
                input.grid.for_each_neighbour(
                    x_i,
                    input.position,
                    r2_max,
                    ParticleSet::Fluid,
                    |j, d, r2| self.add_pair::<V, true>(input, &particle, &mut sums, j, d, r2),
                );
                sums
            }
        };
        let rows = if input.boundary_in_sums {
            let (fluid, wall) = (ParticleSet::Fluid, ParticleSet::Boundary);
            input
                .grid
                .candidate_rows_of_sorted(fluid, i, wall, wall_rows)
        } else {
            &[]
        };
        // Most fluid particles have no wall particle in the cells around.
        if !rows.is_empty() {
            let particle = self.context(i, input);
            let mut lanes = LaneSums::zero();
            scan_rows(input.position, rows, x_i, r2_max, |batch| {
                self.evaluate_wall_batch(input, &particle, x_i, batch, &mut sums, &mut lanes)
            });
            sums.absorb(&lanes);
        }
        let acceleration = sums.acceleration + input.body_acceleration;
        let stats = PassStats {
            max_acceleration: acceleration.norm(),
            max_signal_speed: input.sound_speed[i] + sums.max_mu,
            interactions: sums.neighbours as u64,
            min_neighbours: (i, sums.neighbours),
        };
        (acceleration, sums.density_rate, stats)
    }

    /// Everything the pair terms read about the pair (i, j), j a fluid or a wall particle.
    #[inline(always)]
    pub(crate) fn pair_data<V: Vector>(
        &self,
        input: &PassInput<V>,
        i: &PairContext<V>,
        j: usize,
        offset: V,
        r2: f64,
    ) -> PairData<V> {
        let h = i.smoothing_length;
        let gradient = offset * self.kernel.gradient_factor(r2.sqrt());
        let relative_velocity = i.velocity - input.velocity[j];
        let rho_j = input.density[j];
        // 1/(r² + η²), shared by μ_ij and the pair terms.
        let inverse_softened = 1.0 / (r2 + i.softening_squared);
        // One division for 1/ρ_j and 1/(ρ_i + ρ_j): r = 1/(ρ_j (ρ_i + ρ_j)).
        let density_sum = i.density + rho_j;
        let reciprocal = 1.0 / (rho_j * density_sum);
        PairData {
            offset,
            distance_squared: r2,
            inverse_softened_distance_squared: inverse_softened,
            gradient,
            relative_velocity,
            density_i: i.density,
            density_j: rho_j,
            mass_j: input.mass[j],
            inverse_density_j: density_sum * reciprocal,
            inverse_density_sum: rho_j * reciprocal,
            sound_speed_i: i.sound_speed,
            sound_speed_j: input.sound_speed[j],
            smoothing_length: h,
            mu: h * relative_velocity.dot(offset) * inverse_softened,
        }
    }

    /// The fluid pair (i, j) of the half-stencil sweep, evaluated once: i's share goes to
    /// `sums`, j's to `shared`. The same terms as [`FusedPass::add_pair`] for a fluid j, in
    /// their two-sided form; `sums.max_mu` holds the largest `max(c_i, c_j) + |μ_ij|` (the
    /// signal speed of the pair).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add_symmetric_pair<V: Vector>(
        &self,
        input: &PassInput<V>,
        i: &PairContext<V>,
        mass_i: f64,
        sums: &mut Sums<V>,
        shared: &SharedSums<V>,
        j: usize,
        offset: V,
        r2: f64,
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let pair = self.pair_data(input, i, j, offset, r2);
        let (gradient, m_j) = (pair.gradient, pair.mass_j);
        sums.max_mu = sums
            .max_mu
            .max(i.sound_speed.max(pair.sound_speed_j) + pair.mu.abs());
        // Continuity, eq. (14): v_ij·∇_i W_ij is the same seen from j (both factors change
        // sign).
        let divergence = pair.relative_velocity.dot(gradient);
        // Momentum, eq. (13), and viscosity: dv_i/dt += m_j f_ij, dv_j/dt −= m_i f_ij.
        let force = gradient * -(i.pressure_term + input.pressure_term[j])
            + self.viscosity.pair_force(&pair);
        let flux = self.diffusion.density_flux(&pair);
        sums.neighbours += 1;
        sums.acceleration += force * m_j;
        sums.density_rate += m_j * divergence + flux * (m_j * pair.inverse_density_j);
        // SAFETY: j lies in a cell ahead of i's, which only this block writes in this phase
        // (`CellGrid::half_sweep_phases`).
        unsafe { shared.add(j, force * -mass_i, mass_i * divergence - flux * i.volume, 1) };
    }

    /// Adds the wall pairs (i, j) of a batch to i's sums: LANES at a time into its lane sums,
    /// the rest one by one ([`FusedPass::add_pair`] for a wall j).
    #[inline(always)]
    fn evaluate_wall_batch<V: Vector>(
        &self,
        input: &PassInput<V>,
        particle: &PairContext<V>,
        x_i: V,
        batch: &[u32],
        sums: &mut Sums<V>,
        lanes: &mut LaneSums<V>,
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let (grouped, rest) = batch.split_at(lane_part(batch.len()));
        for group in grouped.chunks_exact(LANES) {
            let js: [usize; LANES] = std::array::from_fn(|k| group[k] as usize);
            self.add_wall_pairs_lanes(input, particle, x_i, lanes, js);
        }
        for &j in rest {
            let j = j as usize;
            let offset = x_i - input.position[j];
            let r2 = offset.norm_squared();
            self.add_pair::<V, false>(input, particle, sums, j, offset, r2);
        }
    }

    /// [`FusedPass::add_pair`] for the wall pairs (i, j_k) of a batch: the same terms, added
    /// to i's lane sums.
    #[inline(always)]
    fn add_wall_pairs_lanes<V: Vector>(
        &self,
        input: &PassInput<V>,
        i: &PairContext<V>,
        x_i: V,
        lanes: &mut LaneSums<V>,
        js: [usize; LANES],
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let pairs = self.pair_lanes(input, i, x_i, js);
        let (gradient, relative_velocity, mass_j) =
            (pairs.gradient, pairs.relative_velocity, pairs.mass_j);
        let density_rate = mass_j * relative_velocity.dot(gradient);
        // The no-suction rule of `add_pair`: i's tension counts only while it moves away.
        let approaching = relative_velocity.dot(pairs.offset).lt(F64s::splat(0.0));
        let own_term = approaching.select(
            F64s::splat(i.pressure_term.max(0.0)),
            F64s::splat(i.pressure_term),
        );
        // SAFETY: `pair_lanes` checked the indices against every field.
        let pressure_j = unsafe { gather_lanes(input.pressure_term, js) };
        let pressure_force = gradient.scale(mass_j * (own_term + pressure_j));
        let friction = if input.wall_viscosity {
            Some(self.wall_friction_lanes(input, i, js, &pairs))
        } else {
            None
        };
        let acceleration = match friction {
            Some(friction) => friction.minus(pressure_force),
            None => VLanes::zero().minus(pressure_force),
        };
        lanes.add(acceleration, density_rate, pairs.mu.abs());
    }

    /// [`FusedPass::wall_friction_acceleration`] for the wall pairs of a batch.
    #[inline(always)]
    pub(crate) fn wall_friction_lanes<V: Vector>(
        &self,
        input: &PassInput<V>,
        i: &PairContext<V>,
        js: [usize; LANES],
        pairs: &PairLanes<V>,
    ) -> VLanes<V>
    where
        Vis: ViscosityTerm<V>,
    {
        let viscous_pairs = if input.viscous_velocity.is_empty() {
            *pairs
        } else {
            let nf = input.fluid_count;
            let walls: [usize; LANES] = std::array::from_fn(|k| js[k] - nf);
            let v_wall = VLanes::gather(input.viscous_velocity, walls);
            let relative_velocity = VLanes::splat(i.velocity).minus(v_wall);
            PairLanes {
                relative_velocity,
                mu: i.smoothing_length
                    * relative_velocity.dot(pairs.offset)
                    * pairs.inverse_softened_distance_squared,
                ..*pairs
            }
        };
        let friction = &self.wall_friction;
        let mut acceleration = friction
            .laminar
            .pair_force_lanes(&viscous_pairs)
            .scale(viscous_pairs.mass_j);
        if friction.scene_term_factor > 0.0 {
            acceleration = acceleration.plus(
                self.viscosity
                    .pair_force_lanes(&viscous_pairs)
                    .scale(viscous_pairs.mass_j)
                    .scale(F64s::splat(friction.scene_term_factor)),
            );
        }
        acceleration
    }

    /// The [`PairLanes`] of the pairs (i, j_k): [`FusedPass::pair_data`] for a batch.
    #[inline(always)]
    pub(crate) fn pair_lanes<V: Vector>(
        &self,
        input: &PassInput<V>,
        i: &PairContext<V>,
        x_i: V,
        js: [usize; LANES],
    ) -> PairLanes<V> {
        // One bounds check for the batch instead of one per lane and field: a check is a
        // branch, and the vectoriser works only on code without branches.
        let last = js[0].max(js[1]).max(js[2]).max(js[3]);
        let n = input.position.len();
        assert!(
            last < n
                && input.velocity.len() == n
                && input.density.len() == n
                && input.mass.len() == n
                && input.sound_speed.len() == n
                && input.pressure_term.len() == n,
            "pair batch outside the particles"
        );
        // SAFETY: the indices are checked against every field just above.
        let gather = |field: &[f64]| unsafe { gather_lanes(field, js) };
        let gather_vectors = |field: &[V]| VLanes::gather(field, js);
        let offset = VLanes::splat(x_i).minus(gather_vectors(input.position));
        let r2 = offset.dot(offset);
        let gradient = offset.scale(self.kernel.gradient_factor_lanes(r2.sqrt()));
        let relative_velocity = VLanes::splat(i.velocity).minus(gather_vectors(input.velocity));
        let rho_j = gather(input.density);
        let inverse_softened = 1.0 / (r2 + i.softening_squared);
        let density_sum = i.density + rho_j;
        let reciprocal = 1.0 / (rho_j * density_sum);
        let mass_j = gather(input.mass);
        PairLanes {
            offset,
            distance_squared: r2,
            inverse_softened_distance_squared: inverse_softened,
            gradient,
            relative_velocity,
            density_i: i.density,
            density_j: rho_j,
            mass_j,
            inverse_density_j: density_sum * reciprocal,
            inverse_density_sum: rho_j * reciprocal,
            sound_speed_i: i.sound_speed,
            sound_speed_j: gather(input.sound_speed),
            smoothing_length: i.smoothing_length,
            mu: i.smoothing_length * relative_velocity.dot(offset) * inverse_softened,
        }
    }

    /// [`FusedPass::add_symmetric_pair`] for the pairs (i, j_k) of a batch ([`crate::lanes`]):
    /// the same terms evaluated lane by lane in the same order; i's shares go to its lane
    /// sums, j's to `shared` in the order of the batch.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add_symmetric_pairs_lanes<V: Vector>(
        &self,
        input: &PassInput<V>,
        i: &PairContext<V>,
        x_i: V,
        mass_i: f64,
        lanes: &mut LaneSums<V>,
        shared: &SharedSums<V>,
        js: [usize; LANES],
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let pairs = self.pair_lanes(input, i, x_i, js);
        let (gradient, mass_j) = (pairs.gradient, pairs.mass_j);
        // SAFETY: `pair_lanes` checked the indices against every field.
        let pressure_j = unsafe { gather_lanes(input.pressure_term, js) };
        let signal = F64s::splat(i.sound_speed).max(pairs.sound_speed_j) + pairs.mu.abs();
        let divergence = pairs.relative_velocity.dot(gradient);
        let force = gradient
            .scale(-(i.pressure_term + pressure_j))
            .plus(self.viscosity.pair_force_lanes(&pairs));
        let flux = self.diffusion.density_flux_lanes(&pairs);
        let acceleration_i = force.scale(mass_j);
        let density_rate_i = mass_j * divergence + flux * (mass_j * pairs.inverse_density_j);
        let acceleration_j = force.scale(F64s::splat(-mass_i));
        let density_rate_j = mass_i * divergence - flux * i.volume;
        lanes.add(acceleration_i, density_rate_i, signal);
        for (k, &j) in js.iter().enumerate() {
            // SAFETY: as in `add_symmetric_pair`.
            unsafe { shared.add(j, acceleration_j.lane(k), density_rate_j.lane(k), 1) };
        }
    }

    /// Sweeps one block of the half-stencil sweep: every pair whose first particle lies in
    /// the block. Returns the largest signal speed of its pairs.
    fn sweep_block<V: Vector>(
        &self,
        input: &PassInput<V>,
        block: &CellBlock,
        shared: &SharedSums<V>,
    ) -> f64
    where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        input.grid.half_stencil_max(block, |i, own, ahead| {
            self.sweep_particle(input, shared, i, own, ahead)
        })
    }

    /// The pairs of fluid particle i in the half-stencil sweep: with the rest of its own
    /// cell (`own`) and the cells ahead. Adds i's sums and its partners' shares; returns
    /// the largest signal speed of its pairs.
    #[inline(always)]
    fn sweep_particle<V: Vector>(
        &self,
        input: &PassInput<V>,
        shared: &SharedSums<V>,
        i: usize,
        own: std::ops::Range<usize>,
        ahead: &[std::ops::Range<usize>],
    ) -> f64
    where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let r2_max = self.kernel.radius_squared;
        let positions = input.position;
        let x_i = positions[i];
        let particle = self.context(i, input);
        let mut sums = Sums {
            acceleration: V::ZERO,
            density_rate: 0.0,
            max_mu: 0.0,
            neighbours: 0,
        };
        // The candidates inside the support are first compacted into a batch, then evaluated.
        let mut lanes = LaneSums::zero();
        let mut batch = [0u32; PAIR_BATCH + LANES];
        let mut count = 0usize;
        for range in std::iter::once(own).chain(ahead.iter().cloned()) {
            scan_candidates(
                positions,
                range,
                x_i,
                r2_max,
                &mut batch,
                &mut count,
                |full| {
                    self.evaluate_batch(input, shared, &particle, x_i, full, &mut sums, &mut lanes)
                },
            );
        }
        let last = &batch[..count];
        self.evaluate_batch(input, shared, &particle, x_i, last, &mut sums, &mut lanes);
        sums.absorb(&lanes);
        // SAFETY: i lies in the block, which only this task writes in this phase.
        unsafe { shared.add(i, sums.acceleration, sums.density_rate, sums.neighbours) };
        sums.max_mu
    }

    /// Evaluates the pairs (i, j) of a batch of candidates inside the support: LANES pairs
    /// at a time into i's lane sums, the rest one by one into `sums` (the same arithmetic
    /// per pair either way).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn evaluate_batch<V: Vector>(
        &self,
        input: &PassInput<V>,
        shared: &SharedSums<V>,
        particle: &PairContext<V>,
        x_i: V,
        batch: &[u32],
        sums: &mut Sums<V>,
        lanes: &mut LaneSums<V>,
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let mass_i = input.mass[particle.index];
        let (grouped, rest) = batch.split_at(lane_part(batch.len()));
        for group in grouped.chunks_exact(LANES) {
            let js: [usize; LANES] = std::array::from_fn(|k| group[k] as usize);
            self.add_symmetric_pairs_lanes(input, particle, x_i, mass_i, lanes, shared, js);
        }
        for &j in rest {
            let j = j as usize;
            let offset = x_i - input.position[j];
            let r2 = offset.norm_squared();
            self.add_symmetric_pair(input, particle, mass_i, sums, shared, j, offset, r2);
        }
    }

    /// The fluid particles' sums by the half-stencil sweep (fluid pairs) and a gather of
    /// their wall neighbours.
    fn evaluate_half_stencil<V: Vector>(
        &self,
        input: &PassInput<V>,
        output: &mut PassOutput<V>,
    ) -> PassStats
    where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        half_stencil_pass(
            input,
            output,
            |block, shared| self.sweep_block(input, block, shared),
            |i, sweep, wall_rows| self.fluid_particle(i, input, Some(sweep), wall_rows),
        )
    }

    /// Continuity for a boundary particle whose density evolves (dynamic boundaries): the
    /// sum runs over fluid neighbours only, since wall particles of one rigid body have no
    /// relative velocity.
    #[inline(always)]
    fn boundary_particle<V: Vector>(&self, b: usize, input: &PassInput<V>) -> (f64, u64) {
        let x_b = input.position[b];
        let v_b = input.velocity[b];
        let mut density_rate = 0.0;
        let mut count = 0u64;
        input.grid.for_each_neighbour(
            x_b,
            input.position,
            self.kernel.radius_squared,
            ParticleSet::Fluid,
            |j, offset, r2| {
                let gradient = offset * self.kernel.gradient_factor(r2.sqrt());
                density_rate += input.mass[j] * (v_b - input.velocity[j]).dot(gradient);
                count += 1;
            },
        );
        (density_rate, count)
    }
}

impl<V, K, Vis, Diff> ForceModel<V> for FusedPass<K, Vis, Diff>
where
    V: Vector,
    K: Kernel,
    Vis: ViscosityTerm<V>,
    Diff: DiffusionTerm<V>,
{
    fn describe(&self) -> String {
        self.description.clone()
    }

    fn support_radius(&self) -> f64 {
        self.kernel.radius
    }

    fn kernel_value(&self, r: f64) -> f64 {
        self.kernel.value(r)
    }

    fn kernel_gradient_factor(&self, r: f64) -> f64 {
        self.kernel.gradient_factor(r)
    }

    fn evaluate(&self, input: &PassInput<V>, output: &mut PassOutput<V>) -> PassStats {
        let nf = input.fluid_count;
        let mut stats = if self.traversal == PairTraversal::HalfStencil {
            self.evaluate_half_stencil(input, output)
        } else {
            output.acceleration[..nf]
                .par_iter_mut()
                .zip(output.density_rate[..nf].par_iter_mut())
                .zip(output.neighbours[..nf].par_iter_mut())
                .enumerate()
                .with_min_len(MIN_CHUNK)
                .with_max_len(MAX_CHUNK)
                .map_init(CandidateRows::default, |rows, (i, ((acc, rate), count))| {
                    let (a, d, s) = self.fluid_particle(i, input, None, rows);
                    *acc = a;
                    *rate = d;
                    *count = s.min_neighbours.1;
                    s
                })
                .reduce(PassStats::empty, PassStats::merge)
        };
        stats.interactions += self.boundary_entries(input, output);
        stats
    }
}

impl<K: Kernel, Vis: Sync, Diff: Sync> FusedPass<K, Vis, Diff> {
    /// Writes the boundary entries of the pass's output: no acceleration, and the
    /// continuity rate of boundary particles whose density evolves (zero otherwise).
    /// Returns the fluid–boundary pairs it evaluated.
    pub(crate) fn boundary_entries<V: Vector>(
        &self,
        input: &PassInput<V>,
        output: &mut PassOutput<V>,
    ) -> u64 {
        let nf = input.fluid_count;
        output.acceleration[nf..].fill(V::ZERO);
        let rate_boundary = &mut output.density_rate[nf..];
        if !input.boundary_density_evolves {
            rate_boundary.fill(0.0);
            return 0;
        }
        rate_boundary
            .par_iter_mut()
            .enumerate()
            .with_min_len(MIN_CHUNK)
            .map(|(k, rate)| {
                let (d, count) = self.boundary_particle(nf + k, input);
                *rate = d;
                count
            })
            .sum()
    }
}

/// A user-supplied pair pass that runs after the fused pass and adds to its results (surface
/// tension, a new viscosity law, ...). It gets the neighbour grid and the particle fields and
/// writes only fluid entries. Coarse-grained: one virtual call per evaluation.
pub trait ExtraPairPass<V: Vector>: Send + Sync {
    /// Name for summaries.
    fn name(&self) -> String;
    /// Adds to dv/dt and dρ/dt of fluid particles.
    fn add(&self, input: &PassInput<V>, support_radius: f64, output: &mut PassOutput<V>);
    /// The kinematic viscosity ν of a viscous pass, for the time-step criterion
    /// `dt ≤ 0.125 h² / ν` (default 0: the pass does not limit the step).
    fn time_step_viscosity(&self) -> f64 {
        0.0
    }
}

/// What a pair pass may read when it is built: the interaction-pass parameters, the scene's
/// kernel and whether the wall model puts wall particles in the SPH sums.
pub struct PairPassContext<'a> {
    /// The interaction-pass parameters (h, ρ0, c0, ν, g, the built-in pair terms).
    pub spec: &'a ForceSpec,
    /// The scene's kernel (dimension-erased: a pass built at run time cannot be
    /// monomorphised over it).
    pub kernel: &'a (dyn crate::plugin::KernelPlugin + 'static),
    /// Whether wall particles take part in the SPH sums of fluid particles.
    pub boundary_in_sums: bool,
}

/// An extra pair pass named in a scene file (`[[pair_passes]] type = "..."`). It is built
/// with the scene's parameters and runs after the fused interaction pass in every
/// evaluation, the first included; a viscous pass reports its ν through
/// [`ExtraPairPass::time_step_viscosity`] so the time step respects it.
#[typetag::serde(tag = "type")]
pub trait PairPassPlugin: std::fmt::Debug + Send + Sync {
    /// The 2D pass; an error here stops the run before any computation.
    fn build_2d(
        &self,
        context: &PairPassContext,
    ) -> Result<Box<dyn ExtraPairPass<glam::DVec2>>, crate::SceneError>;
    /// The 3D pass.
    fn build_3d(
        &self,
        _context: &PairPassContext,
    ) -> Result<Box<dyn ExtraPairPass<glam::DVec3>>, crate::SceneError> {
        Err(crate::SceneError::Plugin {
            plugin: format!("{self:?}"),
            reason: "not available in 3D".into(),
        })
    }
}
