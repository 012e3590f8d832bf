//! Two-phase SPH: air and water as particles, in the formulation of Colagrossi & Landrini
//! (2003, J. Comput. Phys. 191, "Numerical simulation of interfacial flows by smoothed
//! particle hydrodynamics").
//!
//! A scene with an `[air]` section fills the tank's free space with air particles. They are
//! fluid particles like the water's (integrated, sorted and searched with them) whose body
//! index is [`AIR_BODY`]: the phase costs no per-particle array, and a single-phase scene
//! runs the single-phase pass ([`crate::force::FusedPass`]) untouched.
//!
//! With a density ratio of about 1000 the single-phase forms, whose sums weigh every
//! neighbour by its mass, would smear the interface over the kernel. The two-phase pass
//! weighs neighbours by their volume `V_j = m_j / ρ_j` instead:
//! - continuity: `dρ_i/dt = ρ_i Σ_j V_j (v_i − v_j)·∇_i W_ij`, so a particle's density is
//!   changed only by the divergence of the velocity around it, whatever the phase of its
//!   neighbours;
//! - momentum: `dv_i/dt = −(1/ρ_i) Σ_j V_j (p_i + p_j) ∇_i W_ij + g + viscosity`. The force
//!   between i and j, `V_i V_j (p_i + p_j) ∇_i W_ij`, is antisymmetric: momentum is
//!   conserved across the interface;
//! - each phase has its own equation of state, both offset by one background pressure `X`
//!   that keeps the pressure positive (`p = p_phase(ρ) + X`), so the `(p_i + p_j)` form never
//!   turns into a tension that would pull the phases into each other;
//! - density diffusion acts between particles of the same phase only (with each phase's own
//!   ρ0 and c0); the scene's viscosity term acts between all pairs, so the phases share their
//!   velocity at the interface.
//!
//! Wall particles take part with their volume `m_j / ρ_j` and their pressure from the wall
//! model. Only wall models that give every wall particle a pressure extrapolated from the
//! fluid around it (the generalised walls of Adami et al. 2012) are consistent with two
//! phases; the scene checks refuse the others.

use crate::force::{
    gather_lanes, half_stencil_pass, lane_part, scan_candidates, scan_rows, FusedPass, PairContext,
    PairTraversal, PassInput, PassOutput, PassStats, SharedSums, MAX_CHUNK, MIN_CHUNK, PAIR_BATCH,
};
use crate::kernel::Kernel;
use crate::lanes::{F64s, VLanes, LANES};
use crate::neighbours::{CandidateRows, CellBlock, ParticleSet};
use crate::pair_terms::{DiffusionTerm, ViscosityTerm};
use crate::particles::AIR_BODY;
use crate::vector::Vector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The air's parameters in the interaction pass.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct TwoPhaseSpec {
    /// Rest density of the air, kg/m³.
    pub air_density: f64,
    /// Reference sound speed of the air, m/s.
    pub air_sound_speed: f64,
    /// The background pressure X added to both phases' laws, Pa.
    pub background_pressure: f64,
}

/// The two-phase interaction pass: the single-phase pass's kernel and pair terms, evaluated
/// in the volume form of Colagrossi & Landrini (2003) (see the module docs). The fluid pairs
/// are visited as the single-phase pass's traversal says: each pair once by the half-stencil
/// sweep (the default), or by a gather over each fluid particle's neighbours; the wall
/// neighbours are gathered.
pub struct TwoPhasePass<K: Kernel, Vis, Diff> {
    /// The kernel, the viscosity, the wall friction and the water's density diffusion.
    water: FusedPass<K, Vis, Diff>,
    /// The air's density diffusion (its own ρ0 and c0).
    air_diffusion: Diff,
    description: String,
}

impl<K: Kernel, Vis, Diff> TwoPhasePass<K, Vis, Diff> {
    /// The pass of `water`'s kernel and terms with the air's diffusion term.
    pub fn new(water: FusedPass<K, Vis, Diff>, air_diffusion: Diff, air: &TwoPhaseSpec) -> Self {
        let description = format!(
            "two-phase (Colagrossi & Landrini 2003): air ρ0 = {} kg/m³, c0 = {:.4} m/s, background pressure {:.4e} Pa; kernel {:?}, h = {:.4e} m, pairs {:?}",
            air.air_density,
            air.air_sound_speed,
            air.background_pressure,
            water.kernel.kernel,
            water.kernel.h,
            water.traversal
        );
        Self {
            water,
            air_diffusion,
            description,
        }
    }
}

/// The sums of one fluid particle of the two-phase pass.
struct TwoPhaseSums<V: Vector> {
    /// Σ_j V_j (p_i + p_j) ∇_i W_ij (divided by ρ_i at the end).
    pressure_force: V,
    /// Viscous acceleration.
    viscous: V,
    /// Σ_j V_j v_ij·∇_i W_ij (times ρ_i at the end).
    divergence: f64,
    /// Density diffusion rate.
    diffusion: f64,
    max_mu: f64,
    neighbours: u32,
}

/// What the two-phase pairs of fluid particle i read about i beyond its [`PairContext`],
/// read once per particle.
struct SweepParticle {
    /// Whether i is air.
    air: bool,
    /// p_i (with the background pressure).
    pressure: f64,
    /// m_i.
    mass: f64,
    /// 1/ρ_i, so that the pairs multiply instead of dividing.
    inverse_density: f64,
}

/// The sums of fluid particle i over its pairs in the half-stencil sweep: the pairs
/// evaluated one by one in `acceleration` and the scalars, those evaluated in lanes in one
/// partial sum per lane (`lane_*`), folded in by [`SweepSums::fold_lanes`] in a fixed order
/// when i's pairs are done (the same bits on any thread count).
struct SweepSums<V: Vector> {
    acceleration: V,
    density_rate: f64,
    neighbours: u32,
    /// The largest `max(c_i, c_j) + |μ_ij|` of its pairs.
    max_signal: f64,
    lane_acceleration: VLanes<V>,
    lane_density_rate: F64s,
    lane_signal: F64s,
}

impl<V: Vector> SweepSums<V> {
    fn zero() -> Self {
        Self {
            acceleration: V::ZERO,
            density_rate: 0.0,
            neighbours: 0,
            max_signal: 0.0,
            lane_acceleration: VLanes::zero(),
            lane_density_rate: F64s::splat(0.0),
            lane_signal: F64s::splat(0.0),
        }
    }

    /// Adds the lanes' partial sums to the scalar sums.
    #[inline(always)]
    fn fold_lanes(&mut self) {
        self.acceleration += self.lane_acceleration.sum_lanes();
        self.density_rate += self.lane_density_rate.sum_lanes();
        self.max_signal = self.max_signal.max(self.lane_signal.max_lanes());
    }
}

impl<V: Vector> TwoPhaseSums<V> {
    /// Empty sums that start the count at `neighbours`.
    fn new(neighbours: u32) -> Self {
        Self {
            pressure_force: V::ZERO,
            viscous: V::ZERO,
            divergence: 0.0,
            diffusion: 0.0,
            max_mu: 0.0,
            neighbours,
        }
    }

    /// dv_i/dt, dρ_i/dt and the statistics of fluid particle i from these sums, added to
    /// the pair sweep's `acceleration` and `density_rate` for i (zero after a gather).
    #[inline(always)]
    fn finish(
        self,
        i: usize,
        particle: &crate::force::PairContext<V>,
        acceleration: V,
        density_rate: f64,
        input: &PassInput<V>,
    ) -> (V, f64, PassStats) {
        let rho_i = particle.density;
        let acceleration = acceleration + self.viscous - self.pressure_force * (1.0 / rho_i)
            + input.body_acceleration;
        let density_rate = density_rate + rho_i * self.divergence + self.diffusion;
        let stats = PassStats {
            max_acceleration: acceleration.norm(),
            max_signal_speed: particle.sound_speed + self.max_mu,
            interactions: self.neighbours as u64,
            min_neighbours: (i, self.neighbours),
        };
        (acceleration, density_rate, stats)
    }

    /// The terms every neighbour adds, fluid or wall: continuity, the pressure force with
    /// `p_i + p_j = pressure_sum`, the neighbour count and |μ_ij|.
    #[inline(always)]
    fn add_neighbour(&mut self, pair: &crate::pair_terms::PairData<V>, pressure_sum: f64) {
        let volume_j = pair.mass_j * pair.inverse_density_j;
        self.neighbours += 1;
        self.max_mu = self.max_mu.max(pair.mu.abs());
        self.divergence += volume_j * pair.relative_velocity.dot(pair.gradient);
        self.pressure_force += pair.gradient * (volume_j * pressure_sum);
    }
}

impl<K: Kernel, Vis, Diff> TwoPhasePass<K, Vis, Diff> {
    /// The density-diffusion term of the air (`air`) or of the water: each phase diffuses
    /// with its own ρ0 and c0.
    #[inline(always)]
    fn diffusion_of(&self, air: bool) -> &Diff {
        if air {
            &self.air_diffusion
        } else {
            &self.water.diffusion
        }
    }

    /// dv_i/dt, dρ_i/dt and the statistics of fluid particle i.
    #[inline(always)]
    fn fluid_particle<V: Vector>(
        &self,
        i: usize,
        input: &PassInput<V>,
        wall_rows: &mut CandidateRows,
    ) -> (V, f64, PassStats)
    where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let water = &self.water;
        let x_i = input.position[i];
        let particle = water.context(i, input);
        let air_i = input.body[i] == AIR_BODY;
        let p_i = input.pressure[i];
        let diffusion = self.diffusion_of(air_i);
        let r2_max = water.kernel.radius_squared;
        let mut sums = TwoPhaseSums::new(0);
        input.grid.for_each_neighbour(
            x_i,
            input.position,
            r2_max,
            ParticleSet::Fluid,
            |j, offset, r2| {
                if j == i {
                    return;
                }
                let pair = water.pair_data(input, &particle, j, offset, r2);
                sums.add_neighbour(&pair, p_i + input.pressure[j]);
                sums.viscous += water.viscosity.acceleration(&pair);
                if (input.body[j] == AIR_BODY) == air_i {
                    sums.diffusion += diffusion.density_rate(&pair);
                }
            },
        );
        self.add_walls(i, &particle, input, &mut sums, wall_rows);
        sums.finish(i, &particle, V::ZERO, 0.0, input)
    }

    /// Adds the wall neighbours of fluid particle i to its sums (when wall particles take
    /// part in the sums).
    #[inline(always)]
    fn add_walls<V: Vector>(
        &self,
        i: usize,
        particle: &crate::force::PairContext<V>,
        input: &PassInput<V>,
        sums: &mut TwoPhaseSums<V>,
        wall_rows: &mut CandidateRows,
    ) where
        Vis: ViscosityTerm<V>,
    {
        if !input.boundary_in_sums {
            return;
        }
        let water = &self.water;
        let x_i = input.position[i];
        let r2_max = water.kernel.radius_squared;
        let (fluid, wall) = (ParticleSet::Fluid, ParticleSet::Boundary);
        let rows = input
            .grid
            .candidate_rows_of_sorted(fluid, i, wall, wall_rows);
        if rows.is_empty() {
            return;
        }
        scan_rows(input.position, rows, x_i, r2_max, |batch| {
            self.wall_batch(input, particle, x_i, batch, sums)
        });
    }

    /// The wall pairs (i, j) of a batch: LANES at a time, the rest one by one.
    #[inline(always)]
    fn wall_batch<V: Vector>(
        &self,
        input: &PassInput<V>,
        particle: &PairContext<V>,
        x_i: V,
        batch: &[u32],
        sums: &mut TwoPhaseSums<V>,
    ) where
        Vis: ViscosityTerm<V>,
    {
        let water = &self.water;
        let p_i = input.pressure[particle.index];
        let (grouped, rest) = batch.split_at(lane_part(batch.len()));
        for group in grouped.chunks_exact(LANES) {
            let js: [usize; LANES] = std::array::from_fn(|k| group[k] as usize);
            self.wall_pairs_lanes(input, particle, x_i, js, sums);
        }
        for &j in rest {
            let j = j as usize;
            let offset = x_i - input.position[j];
            let pair = water.pair_data(input, particle, j, offset, offset.norm_squared());
            // A wall never draws the fluid in (as in the single-phase pass).
            let own = if pair.relative_velocity.dot(offset) >= 0.0 {
                p_i
            } else {
                p_i.max(0.0)
            };
            sums.add_neighbour(&pair, own + input.pressure[j]);
            if input.wall_viscosity {
                sums.viscous += water.wall_friction_acceleration(input, particle, j, &pair);
            }
        }
    }

    /// The wall pairs (i, j_k) of a batch in lanes: the arithmetic of the scalar remainder
    /// of [`TwoPhasePass::wall_batch`], added to the sums in the batch's order.
    #[inline(always)]
    fn wall_pairs_lanes<V: Vector>(
        &self,
        input: &PassInput<V>,
        particle: &PairContext<V>,
        x_i: V,
        js: [usize; LANES],
        sums: &mut TwoPhaseSums<V>,
    ) where
        Vis: ViscosityTerm<V>,
    {
        let water = &self.water;
        let p_i = input.pressure[particle.index];
        let pairs = water.pair_lanes(input, particle, x_i, js);
        let last = js[0].max(js[1]).max(js[2]).max(js[3]);
        assert!(
            last < input.pressure.len(),
            "wall batch outside the particles"
        );
        // SAFETY: checked just above.
        let pressure_j = unsafe { gather_lanes(input.pressure, js) };
        let approaching = pairs
            .relative_velocity
            .dot(pairs.offset)
            .lt(F64s::splat(0.0));
        let own = approaching.select(F64s::splat(p_i.max(0.0)), F64s::splat(p_i));
        let pressure_sum = own + pressure_j;
        let volume_j = pairs.mass_j * pairs.inverse_density_j;
        let divergence = volume_j * pairs.relative_velocity.dot(pairs.gradient);
        let pressure_force = pairs.gradient.scale(volume_j * pressure_sum);
        let mu = pairs.mu.abs();
        let friction = if input.wall_viscosity {
            Some(water.wall_friction_lanes(input, particle, js, &pairs))
        } else {
            None
        };
        for k in 0..LANES {
            sums.neighbours += 1;
            sums.max_mu = sums.max_mu.max(mu.lane(k));
            sums.divergence += divergence.lane(k);
            sums.pressure_force += pressure_force.lane(k);
            if let Some(friction) = &friction {
                sums.viscous += friction.lane(k);
            }
        }
    }

    /// Sweeps one block of the half-stencil sweep: every fluid pair whose first particle
    /// lies in the block, evaluated once, each particle's share added to its own entries:
    /// dv/dt (the pressure force `V_i V_j (p_i + p_j) ∇_i W_ij` is −1/m_i of it for i and
    /// +1/m_j for j; the viscous force `f_ij` gives m_j f_ij to i and −m_i f_ij to j), dρ/dt
    /// (`ρ_i V_j v_ij·∇_i W_ij` and `ρ_j V_i v_ij·∇_i W_ij`, the same divergence seen from
    /// both sides; the diffusion flux within a phase, +V_j to i and −V_i to j) and the
    /// neighbour counts. Returns the largest signal speed of its pairs.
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
        let water = &self.water;
        let r2_max = water.kernel.radius_squared;
        let positions = input.position;
        input.grid.half_stencil_max(block, |i, own, ahead| {
            let x_i = positions[i];
            let particle = water.context(i, input);
            let phase_i = SweepParticle {
                air: input.body[i] == AIR_BODY,
                pressure: input.pressure[i],
                mass: input.mass[i],
                inverse_density: 1.0 / particle.density,
            };
            let mut sums = SweepSums::zero();
            // The candidates inside the support are compacted into a batch, then evaluated
            // LANES pairs at a time (the same bits as one by one).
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
                        self.sweep_batch(input, shared, &particle, &phase_i, x_i, full, &mut sums)
                    },
                );
            }
            self.sweep_batch(
                input,
                shared,
                &particle,
                &phase_i,
                x_i,
                &batch[..count],
                &mut sums,
            );
            sums.fold_lanes();
            // SAFETY: i lies in the block, which only this task writes in this phase.
            unsafe { shared.add(i, sums.acceleration, sums.density_rate, sums.neighbours) };
            sums.max_signal
        })
    }

    /// The fluid pairs (i, j) of a batch of the half-stencil sweep: LANES at a time, the
    /// rest one by one.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn sweep_batch<V: Vector>(
        &self,
        input: &PassInput<V>,
        shared: &SharedSums<V>,
        particle: &PairContext<V>,
        phase_i: &SweepParticle,
        x_i: V,
        batch: &[u32],
        sums: &mut SweepSums<V>,
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let (grouped, rest) = batch.split_at(lane_part(batch.len()));
        for group in grouped.chunks_exact(LANES) {
            let js: [usize; LANES] = std::array::from_fn(|k| group[k] as usize);
            self.sweep_pairs_lanes(input, shared, particle, phase_i, x_i, js, sums);
        }
        for &j in rest {
            self.sweep_pair(input, shared, particle, phase_i, x_i, j as usize, sums);
        }
    }

    /// One fluid pair (i, j) of the half-stencil sweep, evaluated once; i's shares go to
    /// `sums`, j's to `shared` (see [`TwoPhasePass::sweep_block`]).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn sweep_pair<V: Vector>(
        &self,
        input: &PassInput<V>,
        shared: &SharedSums<V>,
        particle: &PairContext<V>,
        phase_i: &SweepParticle,
        x_i: V,
        j: usize,
        sums: &mut SweepSums<V>,
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let water = &self.water;
        let (air_i, p_i, mass_i) = (phase_i.air, phase_i.pressure, phase_i.mass);
        let (rho_i, volume_i) = (particle.density, particle.volume);
        let inverse_rho_i = phase_i.inverse_density;
        let offset = x_i - input.position[j];
        let r2 = offset.norm_squared();
        let pair = water.pair_data(input, particle, j, offset, r2);
        let rho_j = pair.density_j;
        let volume_j = pair.mass_j * pair.inverse_density_j;
        let pressure_gradient = pair.gradient * (p_i + input.pressure[j]);
        let divergence = pair.relative_velocity.dot(pair.gradient);
        let viscous = water.viscosity.pair_force(&pair);
        sums.acceleration += viscous * pair.mass_j - pressure_gradient * (volume_j * inverse_rho_i);
        sums.density_rate += rho_i * volume_j * divergence;
        let acceleration_j =
            pressure_gradient * (volume_i * pair.inverse_density_j) - viscous * mass_i;
        let mut rate_j = rho_j * volume_i * divergence;
        if (input.body[j] == AIR_BODY) == air_i {
            let flux = self.diffusion_of(air_i).density_flux(&pair);
            sums.density_rate += flux * volume_j;
            rate_j -= flux * volume_i;
        }
        sums.max_signal = sums
            .max_signal
            .max(particle.sound_speed.max(pair.sound_speed_j) + pair.mu.abs());
        sums.neighbours += 1;
        // SAFETY: j lies in a cell ahead of i's, which only this block writes in this phase
        // (`CellGrid::half_sweep_phases`).
        unsafe { shared.add(j, acceleration_j, rate_j, 1) };
    }

    /// [`TwoPhasePass::sweep_pair`] for the pairs (i, j_k) of a batch: the same arithmetic
    /// lane by lane, the shares added in the batch's order.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn sweep_pairs_lanes<V: Vector>(
        &self,
        input: &PassInput<V>,
        shared: &SharedSums<V>,
        particle: &PairContext<V>,
        phase_i: &SweepParticle,
        x_i: V,
        js: [usize; LANES],
        sums: &mut SweepSums<V>,
    ) where
        Vis: ViscosityTerm<V>,
        Diff: DiffusionTerm<V>,
    {
        let water = &self.water;
        let (air_i, p_i, mass_i) = (phase_i.air, phase_i.pressure, phase_i.mass);
        let (rho_i, volume_i) = (particle.density, particle.volume);
        let pairs = water.pair_lanes(input, particle, x_i, js);
        let last = js[0].max(js[1]).max(js[2]).max(js[3]);
        assert!(
            last < input.pressure.len() && last < input.body.len(),
            "pair batch outside the particles"
        );
        // SAFETY: checked just above.
        let pressure_j = unsafe { gather_lanes(input.pressure, js) };
        let rho_j = pairs.density_j;
        let volume_j = pairs.mass_j * pairs.inverse_density_j;
        let pressure_gradient = pairs.gradient.scale(p_i + pressure_j);
        let divergence = pairs.relative_velocity.dot(pairs.gradient);
        let viscous = water.viscosity.pair_force_lanes(&pairs);
        let acceleration_i = viscous
            .scale(pairs.mass_j)
            .minus(pressure_gradient.scale(volume_j * phase_i.inverse_density));
        let acceleration_j = pressure_gradient
            .scale(F64s::splat(volume_i) * pairs.inverse_density_j)
            .minus(viscous.scale(F64s::splat(mass_i)));
        // Density diffusion within a phase only: the lanes whose j is of i's phase.
        // SAFETY: j < body.len() (checked above).
        let same_phase = F64s::from_fn(|k| {
            let air_j = unsafe { *input.body.get_unchecked(js[k]) } == AIR_BODY;
            if air_j == air_i {
                1.0
            } else {
                0.0
            }
        })
        .gt(F64s::splat(0.5));
        let flux = same_phase.select(
            self.diffusion_of(air_i).density_flux_lanes(&pairs),
            F64s::splat(0.0),
        );
        let rate_i = rho_i * volume_j * divergence + flux * volume_j;
        let rate_j = rho_j * volume_i * divergence - flux * volume_i;
        let signal = F64s::splat(particle.sound_speed).max(pairs.sound_speed_j) + pairs.mu.abs();
        sums.lane_acceleration = sums.lane_acceleration.plus(acceleration_i);
        sums.lane_density_rate += rate_i;
        sums.lane_signal = sums.lane_signal.max(signal);
        sums.neighbours += LANES as u32;
        for (k, &j) in js.iter().enumerate() {
            // SAFETY: as in `sweep_pair`.
            unsafe { shared.add(j, acceleration_j.lane(k), rate_j.lane(k), 1) };
        }
    }

    /// The fluid particles' entries by the half-stencil sweep (fluid pairs) and a gather of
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
            |i, (acceleration, density_rate, count), wall_rows| {
                let particle = self.water.context(i, input);
                let mut sums = TwoPhaseSums::new(count);
                self.add_walls(i, &particle, input, &mut sums, wall_rows);
                sums.finish(i, &particle, acceleration, density_rate, input)
            },
        )
    }
}

impl<V, K, Vis, Diff> crate::force::ForceModel<V> for TwoPhasePass<K, Vis, Diff>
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
        self.water.kernel.radius
    }

    fn kernel_value(&self, r: f64) -> f64 {
        self.water.kernel.value(r)
    }

    fn kernel_gradient_factor(&self, r: f64) -> f64 {
        self.water.kernel.gradient_factor(r)
    }

    fn evaluate(&self, input: &PassInput<V>, output: &mut PassOutput<V>) -> PassStats {
        if self.water.traversal == PairTraversal::HalfStencil {
            let mut stats = self.evaluate_half_stencil(input, output);
            stats.interactions += self.water.boundary_entries(input, output);
            return stats;
        }
        let nf = input.fluid_count;
        let mut stats = output.acceleration[..nf]
            .par_iter_mut()
            .zip(output.density_rate[..nf].par_iter_mut())
            .zip(output.neighbours[..nf].par_iter_mut())
            .enumerate()
            .with_min_len(MIN_CHUNK)
            .with_max_len(MAX_CHUNK)
            .map_init(CandidateRows::default, |rows, (i, ((acc, rate), count))| {
                let (a, d, s) = self.fluid_particle(i, input, rows);
                *acc = a;
                *rate = d;
                *count = s.min_neighbours.1;
                s
            })
            .reduce(PassStats::empty, PassStats::merge);
        stats.interactions += self.water.boundary_entries(input, output);
        stats
    }
}
