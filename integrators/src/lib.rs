//! Time integrators for Ressac.
//!
//! - [`Symplectic`]: position Verlet (drift-kick-drift) evaluated once per step at the
//!   midpoint, with the midpoint velocity and density predicted from the last two
//!   evaluations: one right-hand-side evaluation per step, second order, and no growth of
//!   the acoustic mode.
//! - [`PredictorCorrector`]: the midpoint predictor-corrector used by SPH codes since
//!   Monaghan (1989): predict to t + dt/2 with the derivatives at t, correct with the
//!   derivatives at the midpoint; two evaluations per step, second order.
//! - [`RungeKutta2`]: Heun's method (explicit trapezoid); two evaluations, second order.
//!
//! All work on flat state slices (`OdeState`), so one implementation serves 2D and 3D.

use rayon::prelude::*;
use ressac_core::integrator::{reorder_strided, Integrator, OdeState, OdeSystem};
use ressac_core::RunError;
use serde::{Deserialize, Serialize};

/// Forces the linker to keep this crate's plugin registrations.
pub fn link() {}

/// Position Verlet (drift-kick-drift) with one right-hand-side evaluation per step, at the
/// midpoint:
/// `x½ = x + dt/2 v`, `ṽ½ = v + dt/2 ā`, `ρ̃½ = ρ + dt/2 D̄`; evaluate `a½, D½` at
/// `(x½, ṽ½, ρ̃½)`; `v' = v + dt a½`, `x' = x½ + dt/2 v'`, `ρ' = ρ + dt D½`.
///
/// The midpoint velocity and density that the evaluation needs are predicted with
/// `ā = 3/2 aₖ − 1/2 aₖ₋₁` (and the same for D) from the last two evaluations, which this
/// integrator keeps per particle (they follow the particles through the sort by cell,
/// [`Integrator::reorder`]). Second order; for the acoustic mode of weakly-compressible SPH
/// (`ρ̇ = −ω v`, `v̇ = ω ρ`) the amplification per step is below 1 for ω dt ≤ 0.5 (linear
/// analysis: 0.999988 at ω dt = 0.1), so the scheme neither grows sound waves nor damps the
/// slow, physical motion measurably. A kick-drift-kick variant that reused the end-of-step
/// evaluation for the density grew that mode by 1.0025 per step at ω dt = 0.1.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Symplectic {
    #[serde(skip)]
    start_velocity: Vec<f64>,
    #[serde(skip)]
    start_density: Vec<f64>,
    /// The acceleration and density rate of the evaluation before the last (per particle).
    #[serde(skip)]
    previous_acceleration: Vec<f64>,
    #[serde(skip)]
    previous_density_rate: Vec<f64>,
    #[serde(skip)]
    primed: bool,
    /// Spare buffers of the reorder (see `reorder_strided`), one per reordered array.
    #[serde(skip)]
    reorder_scratch: [Vec<f64>; 2],
}

#[typetag::serde(name = "Symplectic")]
impl Integrator for Symplectic {
    fn evaluations_per_step(&self) -> usize {
        1
    }
    fn order(&self) -> usize {
        2
    }
    fn step(&mut self, system: &mut dyn OdeSystem, t: f64, dt: f64) -> Result<(), RunError> {
        // Fresh derivatives (first step, or the state was changed from outside) restart the
        // extrapolation: the previous rates are taken equal to the current ones.
        let fresh = !system.derivatives_current();
        if fresh {
            system.evaluate(t)?;
        }
        let resized = {
            let s = system.state();
            self.previous_acceleration.len() != s.acceleration.len()
                || self.previous_density_rate.len() != s.density_rate.len()
        };
        if fresh || !self.primed || resized {
            let s = system.state();
            copy_into(&mut self.previous_acceleration, s.acceleration);
            copy_into(&mut self.previous_density_rate, s.density_rate);
            self.primed = true;
        }
        let half = 0.5 * dt;
        {
            let s = system.state();
            fit(&mut self.start_velocity, s.velocity.len());
            fit(&mut self.start_density, s.density.len());
            drift_and_predict(
                s.position,
                s.velocity,
                s.acceleration,
                &mut self.start_velocity,
                &mut self.previous_acceleration,
                half,
            );
            predict(
                s.density,
                s.density_rate,
                &mut self.start_density,
                &mut self.previous_density_rate,
                half,
            );
        }
        system.evaluate(t + half)?;
        let s = system.state();
        kick_and_drift(
            s.position,
            s.velocity,
            &self.start_velocity,
            s.acceleration,
            dt,
        );
        restart_from(s.density, &self.start_density, s.density_rate, &[], dt);
        Ok(())
    }
    fn reorder(&mut self, first: usize, order: &[u32], dim: usize) {
        let [acceleration_spare, density_spare] = &mut self.reorder_scratch;
        reorder_strided(
            &mut self.previous_acceleration,
            first,
            order,
            dim,
            acceleration_spare,
        );
        reorder_strided(
            &mut self.previous_density_rate,
            first,
            order,
            1,
            density_spare,
        );
    }
}

/// Resizes a per-particle buffer of the integrator to `len` values (a no-op between steps).
fn fit(buffer: &mut Vec<f64>, len: usize) {
    if buffer.len() != len {
        buffer.resize(len, 0.0);
    }
}

/// The first half of the step for positions and velocities, in one pass over the particles:
/// `v₀ = v`, `x += dt/2 v`, `v += dt/2 (3/2 a − 1/2 a_prev)`, `a_prev = a`.
fn drift_and_predict(
    x: &mut [f64],
    v: &mut [f64],
    a: &[f64],
    start_v: &mut [f64],
    previous: &mut [f64],
    half: f64,
) {
    let serial = |x: &mut [f64], v: &mut [f64], a: &[f64], v0: &mut [f64], ap: &mut [f64]| {
        for ((((x, v), a), v0), ap) in x.iter_mut().zip(v).zip(a).zip(v0).zip(ap) {
            *v0 = *v;
            *x += half * *v;
            *v += half * (1.5 * a - 0.5 * *ap);
            *ap = *a;
        }
    };
    if x.len() >= PARALLEL_UPDATE {
        x.par_chunks_mut(UPDATE_CHUNK)
            .zip(v.par_chunks_mut(UPDATE_CHUNK))
            .zip(a.par_chunks(UPDATE_CHUNK))
            .zip(start_v.par_chunks_mut(UPDATE_CHUNK))
            .zip(previous.par_chunks_mut(UPDATE_CHUNK))
            .for_each(|((((x, v), a), v0), ap)| serial(x, v, a, v0, ap));
    } else {
        serial(x, v, a, start_v, previous);
    }
}

/// The first half of the step for densities: `ρ₀ = ρ`, `ρ += dt/2 (3/2 D − 1/2 D_prev)`,
/// `D_prev = D`.
fn predict(rho: &mut [f64], d: &[f64], start: &mut [f64], previous: &mut [f64], half: f64) {
    let serial = |rho: &mut [f64], d: &[f64], r0: &mut [f64], dp: &mut [f64]| {
        for (((rho, d), r0), dp) in rho.iter_mut().zip(d).zip(r0).zip(dp) {
            *r0 = *rho;
            *rho += half * (1.5 * d - 0.5 * *dp);
            *dp = *d;
        }
    };
    if rho.len() >= PARALLEL_UPDATE {
        rho.par_chunks_mut(UPDATE_CHUNK)
            .zip(d.par_chunks(UPDATE_CHUNK))
            .zip(start.par_chunks_mut(UPDATE_CHUNK))
            .zip(previous.par_chunks_mut(UPDATE_CHUNK))
            .for_each(|(((rho, d), r0), dp)| serial(rho, d, r0, dp));
    } else {
        serial(rho, d, start, previous);
    }
}

/// The second half of the step for positions and velocities: `v = v₀ + dt a`,
/// `x += dt/2 v`.
fn kick_and_drift(x: &mut [f64], v: &mut [f64], start_v: &[f64], a: &[f64], dt: f64) {
    let half = 0.5 * dt;
    let serial = |x: &mut [f64], v: &mut [f64], v0: &[f64], a: &[f64]| {
        for (((x, v), v0), a) in x.iter_mut().zip(v).zip(v0).zip(a) {
            *v = v0 + dt * a;
            *x += half * *v;
        }
    };
    if x.len() >= PARALLEL_UPDATE {
        x.par_chunks_mut(UPDATE_CHUNK)
            .zip(v.par_chunks_mut(UPDATE_CHUNK))
            .zip(start_v.par_chunks(UPDATE_CHUNK))
            .zip(a.par_chunks(UPDATE_CHUNK))
            .for_each(|(((x, v), v0), a)| serial(x, v, v0, a));
    } else {
        serial(x, v, start_v, a);
    }
}

/// From this many values on, the elementwise updates run in parallel chunks (below it a
/// task's overhead, about a microsecond with polling workers, costs more than the update).
/// Each element's arithmetic is the same either way, so results do not depend on the thread
/// count.
const PARALLEL_UPDATE: usize = 4_096;
const UPDATE_CHUNK: usize = 2_048;

/// `y += dt · rate`, elementwise.
#[inline]
fn kick(y: &mut [f64], rate: &[f64], dt: f64) {
    let serial = |y: &mut [f64], rate: &[f64]| {
        for (y, r) in y.iter_mut().zip(rate) {
            *y += dt * r;
        }
    };
    if y.len() >= PARALLEL_UPDATE {
        y.par_chunks_mut(UPDATE_CHUNK)
            .zip(rate.par_chunks(UPDATE_CHUNK))
            .for_each(|(y, r)| serial(y, r));
    } else {
        serial(y, rate);
    }
}

/// The start-of-step state, kept between stages (allocated once, reused).
#[derive(Clone, Debug, Default)]
struct Saved {
    position: Vec<f64>,
    velocity: Vec<f64>,
    density: Vec<f64>,
    acceleration: Vec<f64>,
    density_rate: Vec<f64>,
}

impl Saved {
    fn store(&mut self, s: &OdeState, with_derivatives: bool) {
        copy_into(&mut self.position, s.position);
        copy_into(&mut self.velocity, s.velocity);
        copy_into(&mut self.density, s.density);
        if with_derivatives {
            copy_into(&mut self.acceleration, s.acceleration);
            copy_into(&mut self.density_rate, s.density_rate);
        }
    }
}

/// `y = start + dt · (rate + other_rate)` elementwise; `other_rate` may be empty (then only
/// `rate` counts).
fn restart_from(y: &mut [f64], start: &[f64], rate: &[f64], other_rate: &[f64], dt: f64) {
    let serial = |offset: usize, y: &mut [f64]| {
        let range = offset..offset + y.len();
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
    };
    if y.len() >= PARALLEL_UPDATE {
        y.par_chunks_mut(UPDATE_CHUNK)
            .enumerate()
            .for_each(|(c, y)| serial(c * UPDATE_CHUNK, y));
    } else {
        serial(0, y);
    }
}

fn copy_into(dst: &mut Vec<f64>, src: &[f64]) {
    dst.clear();
    dst.extend_from_slice(src);
}

/// Midpoint predictor-corrector: `y* = yⁿ + dt/2 f(yⁿ)`, `yⁿ⁺¹ = yⁿ + dt f(y*)`.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PredictorCorrector {
    #[serde(skip)]
    saved: Saved,
}

#[typetag::serde(name = "PredictorCorrector")]
impl Integrator for PredictorCorrector {
    fn evaluations_per_step(&self) -> usize {
        2
    }
    fn order(&self) -> usize {
        2
    }
    fn step(&mut self, system: &mut dyn OdeSystem, t: f64, dt: f64) -> Result<(), RunError> {
        system.evaluate(t)?;
        let half = 0.5 * dt;
        {
            let s = system.state();
            self.saved.store(&s, false);
            kick(s.position, s.velocity, half);
            kick(s.velocity, s.acceleration, half);
            kick(s.density, s.density_rate, half);
        }
        system.evaluate(t + half)?;
        let s = system.state();
        let saved = &self.saved;
        restart_from(s.position, &saved.position, s.velocity, &[], dt);
        restart_from(s.velocity, &saved.velocity, s.acceleration, &[], dt);
        restart_from(s.density, &saved.density, s.density_rate, &[], dt);
        Ok(())
    }
}

/// Heun's method: `k1 = f(yⁿ)`, `k2 = f(yⁿ + dt k1)`, `yⁿ⁺¹ = yⁿ + dt/2 (k1 + k2)`.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RungeKutta2 {
    #[serde(skip)]
    saved: Saved,
}

#[typetag::serde(name = "RungeKutta2")]
impl Integrator for RungeKutta2 {
    fn evaluations_per_step(&self) -> usize {
        2
    }
    fn order(&self) -> usize {
        2
    }
    fn step(&mut self, system: &mut dyn OdeSystem, t: f64, dt: f64) -> Result<(), RunError> {
        system.evaluate(t)?;
        {
            let s = system.state();
            self.saved.store(&s, true);
            kick(s.position, s.velocity, dt);
            kick(s.velocity, s.acceleration, dt);
            kick(s.density, s.density_rate, dt);
        }
        system.evaluate(t + dt)?;
        let s = system.state();
        let saved = &self.saved;
        let half = 0.5 * dt;
        // The predicted velocity is the position derivative of the second stage.
        restart_from(
            s.position,
            &saved.position,
            s.velocity,
            &saved.velocity,
            half,
        );
        restart_from(
            s.velocity,
            &saved.velocity,
            s.acceleration,
            &saved.acceleration,
            half,
        );
        restart_from(
            s.density,
            &saved.density,
            s.density_rate,
            &saved.density_rate,
            half,
        );
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    //! Order of accuracy on a system with a known solution: a harmonic oscillator
    //! `x'' = −ω² x` (position-only force, as the pressure force of SPH) and a decaying density
    //! `ρ' = −k (ρ − 1)`.
    use super::*;

    struct Oscillator {
        position: Vec<f64>,
        velocity: Vec<f64>,
        density: Vec<f64>,
        acceleration: Vec<f64>,
        density_rate: Vec<f64>,
        current: bool,
        evaluations: usize,
    }

    const OMEGA: f64 = 2.0;
    const DECAY: f64 = 1.5;

    impl Oscillator {
        fn new() -> Self {
            Self {
                position: vec![1.0, 0.0],
                velocity: vec![0.0, OMEGA],
                density: vec![2.0],
                acceleration: vec![0.0; 2],
                density_rate: vec![0.0],
                current: false,
                evaluations: 0,
            }
        }
    }

    impl OdeSystem for Oscillator {
        fn state(&mut self) -> OdeState<'_> {
            OdeState {
                position: &mut self.position,
                velocity: &mut self.velocity,
                density: &mut self.density,
                acceleration: &self.acceleration,
                density_rate: &self.density_rate,
            }
        }
        fn evaluate(&mut self, _t: f64) -> Result<(), RunError> {
            for k in 0..2 {
                self.acceleration[k] = -OMEGA * OMEGA * self.position[k];
            }
            self.density_rate[0] = -DECAY * (self.density[0] - 1.0);
            self.current = true;
            self.evaluations += 1;
            Ok(())
        }
        fn derivatives_current(&self) -> bool {
            self.current
        }
    }

    /// Error at t = 2 against the exact solution, and evaluations used.
    fn error(integrator: &mut dyn Integrator, steps: usize) -> (f64, usize) {
        let mut system = Oscillator::new();
        let end = 2.0;
        let dt = end / steps as f64;
        for k in 0..steps {
            integrator.step(&mut system, k as f64 * dt, dt).unwrap();
        }
        let exact_x = [(OMEGA * end).cos(), (OMEGA * end).sin()];
        let exact_rho = 1.0 + (-DECAY * end).exp();
        let e = (system.position[0] - exact_x[0])
            .abs()
            .max((system.position[1] - exact_x[1]).abs())
            .max((system.density[0] - exact_rho).abs());
        (e, system.evaluations)
    }

    fn observed_order(make: impl Fn() -> Box<dyn Integrator>) -> f64 {
        let (e1, _) = error(&mut *make(), 100);
        let (e2, _) = error(&mut *make(), 200);
        (e1 / e2).log2()
    }

    #[test]
    fn symplectic_is_second_order_with_one_evaluation_per_step() {
        let order = observed_order(|| Box::new(Symplectic::default()));
        assert!((order - 2.0).abs() < 0.15, "observed order {order}");
        let (_, evaluations) = error(&mut Symplectic::default(), 100);
        assert_eq!(evaluations, 101, "one per step plus the initial one");
    }

    #[test]
    fn predictor_corrector_is_second_order() {
        let order = observed_order(|| Box::new(PredictorCorrector::default()));
        assert!((order - 2.0).abs() < 0.15, "observed order {order}");
        let (_, evaluations) = error(&mut PredictorCorrector::default(), 100);
        assert_eq!(evaluations, 200);
    }

    #[test]
    fn runge_kutta2_is_second_order() {
        let order = observed_order(|| Box::new(RungeKutta2::default()));
        assert!((order - 2.0).abs() < 0.15, "observed order {order}");
    }

    #[test]
    fn a_first_order_scheme_would_be_caught() {
        // Symplectic Euler (kick then drift, no half steps) is first order in ρ: the order
        // measurement above must be able to tell.
        let mut errs = Vec::new();
        for steps in [100, 200] {
            let mut system = Oscillator::new();
            let dt = 2.0 / steps as f64;
            for _ in 0..steps {
                system.evaluate(0.0).unwrap();
                let s = system.state();
                kick(s.velocity, s.acceleration, dt);
                kick(s.density, s.density_rate, dt);
                kick(s.position, s.velocity, dt);
            }
            let exact_rho = 1.0 + (-DECAY * 2.0_f64).exp();
            errs.push((system.density[0] - exact_rho).abs());
        }
        let order = (errs[0] / errs[1]).log2();
        assert!((order - 1.0).abs() < 0.15, "Euler order {order}");
    }

    /// Sound waves of weakly-compressible SPH in their simplest form: `ρ̇ = −ω v`,
    /// `v̇ = ω (ρ − 1)` for independent particles (one value each), with energy
    /// `v² + (ρ − 1)²`.
    struct Acoustic {
        position: Vec<f64>,
        velocity: Vec<f64>,
        density: Vec<f64>,
        acceleration: Vec<f64>,
        density_rate: Vec<f64>,
        omega: Vec<f64>,
        current: bool,
    }

    impl Acoustic {
        fn new(omega: &[f64]) -> Self {
            let n = omega.len();
            Self {
                position: vec![0.0; n],
                velocity: vec![0.0; n],
                density: (0..n).map(|k| 1.0 + 0.01 * (k + 1) as f64).collect(),
                acceleration: vec![0.0; n],
                density_rate: vec![0.0; n],
                omega: omega.to_vec(),
                current: false,
            }
        }
        fn energy(&self, k: usize) -> f64 {
            self.velocity[k].powi(2) + (self.density[k] - 1.0).powi(2)
        }
        /// Reorders the particles as a sort by cell would, and tells the integrator.
        fn permute(&mut self, order: &[u32], integrator: &mut dyn Integrator) {
            for field in [
                &mut self.position,
                &mut self.velocity,
                &mut self.density,
                &mut self.acceleration,
                &mut self.density_rate,
                &mut self.omega,
            ] {
                let old = field.clone();
                for (k, &from) in order.iter().enumerate() {
                    field[k] = old[from as usize];
                }
            }
            integrator.reorder(0, order, 1);
        }
    }

    impl OdeSystem for Acoustic {
        fn state(&mut self) -> OdeState<'_> {
            OdeState {
                position: &mut self.position,
                velocity: &mut self.velocity,
                density: &mut self.density,
                acceleration: &self.acceleration,
                density_rate: &self.density_rate,
            }
        }
        fn evaluate(&mut self, _t: f64) -> Result<(), RunError> {
            for k in 0..self.omega.len() {
                self.acceleration[k] = self.omega[k] * (self.density[k] - 1.0);
                self.density_rate[k] = -self.omega[k] * self.velocity[k];
            }
            self.current = true;
            Ok(())
        }
        fn derivatives_current(&self) -> bool {
            self.current
        }
    }

    #[test]
    fn symplectic_does_not_grow_sound_waves() {
        // ω dt = 0.01 (a slow, physical wave), 0.1 and 0.3 (the stiffest modes of a run at
        // CFL 0.2 sit about there): none may grow; the slow one must keep its energy, the
        // fast ones are damped (the linear analysis gives 0.999988 and about 0.999 per step).
        let dt = 1e-3;
        let mut system = Acoustic::new(&[10.0, 100.0, 300.0]);
        let start: Vec<f64> = (0..3).map(|k| system.energy(k)).collect();
        let mut integrator = Symplectic::default();
        for k in 0..20_000 {
            integrator.step(&mut system, k as f64 * dt, dt).unwrap();
        }
        let ratio: Vec<f64> = (0..3).map(|k| system.energy(k) / start[k]).collect();
        assert!(ratio.iter().all(|r| *r <= 1.0), "energy grew: {ratio:?}");
        assert!(ratio[0] > 0.999, "slow wave lost energy: {ratio:?}");
        assert!(ratio[1] > 0.3, "ω dt = 0.1 over-damped: {ratio:?}");
    }

    #[test]
    fn symplectic_history_follows_a_reordering_of_the_particles() {
        let dt = 1e-3;
        let omegas = [100.0, 230.0, 310.0];
        let mut plain = Acoustic::new(&omegas);
        let mut sorted = Acoustic::new(&omegas);
        let (mut a, mut b) = (Symplectic::default(), Symplectic::default());
        for k in 0..400 {
            if k == 150 {
                sorted.permute(&[2, 0, 1], &mut b);
            }
            a.step(&mut plain, k as f64 * dt, dt).unwrap();
            b.step(&mut sorted, k as f64 * dt, dt).unwrap();
        }
        // Slot 0 of the sorted system holds particle 2, and so on: bit for bit.
        for (slot, from) in [2usize, 0, 1].iter().enumerate() {
            assert_eq!(sorted.density[slot], plain.density[*from]);
            assert_eq!(sorted.velocity[slot], plain.velocity[*from]);
        }
        // Without telling the integrator, the history would be wrong and the states differ.
        let mut forgetful = Acoustic::new(&omegas);
        let mut c = Symplectic::default();
        for k in 0..400 {
            if k == 150 {
                let mut ignore = RungeKutta2::default();
                forgetful.permute(&[2, 0, 1], &mut ignore);
            }
            c.step(&mut forgetful, k as f64 * dt, dt).unwrap();
        }
        assert_ne!(forgetful.density[0], plain.density[2]);
    }
}
