//! The integrators on systems with a known solution (`ressac_core::testing::OscillatorSystem`):
//! order of accuracy on a harmonic oscillator `x'' = −ω² x` (a position-only force, as the
//! pressure force of SPH) with a decaying density `ρ' = −λ (ρ − 1)`, and the behaviour of the
//! symplectic scheme on sound waves `ρ̇ = −ω v`, `v̇ = ω (ρ − 1)`.

use ressac_core::integrator::{Integrator, OdeSystem};
use ressac_core::testing::OscillatorSystem;
use ressac_integrators::{PredictorCorrector, RungeKutta2, Symplectic};

const OMEGA: f64 = 2.0;
const DECAY: f64 = 1.5;

/// Two springs a quarter period apart (a circle in the plane) and a decaying density.
fn oscillator() -> OscillatorSystem {
    OscillatorSystem::springs(&[OMEGA, OMEGA], &[1.0, 0.0], &[0.0, OMEGA])
        .with_density(2.0, 0, 0.0, DECAY)
}

/// Error at t = 2 against the exact solution, and evaluations used.
fn error(integrator: &mut dyn Integrator, steps: usize) -> (f64, usize) {
    let mut system = oscillator();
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
        let mut system = oscillator();
        let dt = 2.0 / steps as f64;
        for _ in 0..steps {
            system.evaluate(0.0).unwrap();
            for (v, a) in system.velocity.iter_mut().zip(&system.acceleration) {
                *v += dt * a;
            }
            for (rho, d) in system.density.iter_mut().zip(&system.density_rate) {
                *rho += dt * d;
            }
            for (x, v) in system.position.iter_mut().zip(&system.velocity) {
                *x += dt * v;
            }
        }
        let exact_rho = 1.0 + (-DECAY * 2.0_f64).exp();
        errs.push((system.density[0] - exact_rho).abs());
    }
    let order = (errs[0] / errs[1]).log2();
    assert!((order - 1.0).abs() < 0.15, "Euler order {order}");
}

/// Independent particles each carrying a sound wave of frequency ω_k (κ = −ω_k), started
/// at rest with a density excess of 0.01 (k + 1).
fn acoustic(omega: &[f64]) -> OscillatorSystem {
    let n = omega.len();
    let mut system = OscillatorSystem::springs(&vec![0.0; n], &vec![0.0; n], &vec![0.0; n]);
    for (k, w) in omega.iter().enumerate() {
        system = system.with_density(1.0 + 0.01 * (k + 1) as f64, k, -w, 0.0);
    }
    system
}

#[test]
fn symplectic_does_not_grow_sound_waves() {
    // ω dt = 0.01 (a slow, physical wave), 0.1 and 0.3 (the stiffest modes of a run at
    // CFL 0.2 sit about there): none may grow; the slow one must keep its energy, the
    // fast ones are damped (the linear analysis gives 0.999988 and about 0.999 per step).
    let dt = 1e-3;
    let mut system = acoustic(&[10.0, 100.0, 300.0]);
    let start: Vec<f64> = (0..3).map(|k| system.sound_energy(k)).collect();
    let mut integrator = Symplectic::default();
    for k in 0..20_000 {
        integrator.step(&mut system, k as f64 * dt, dt).unwrap();
    }
    let ratio: Vec<f64> = (0..3).map(|k| system.sound_energy(k) / start[k]).collect();
    assert!(ratio.iter().all(|r| *r <= 1.0), "energy grew: {ratio:?}");
    assert!(ratio[0] > 0.999, "slow wave lost energy: {ratio:?}");
    assert!(ratio[1] > 0.3, "ω dt = 0.1 over-damped: {ratio:?}");
}

#[test]
fn symplectic_history_follows_a_reordering_of_the_particles() {
    let dt = 1e-3;
    let omegas = [100.0, 230.0, 310.0];
    let mut plain = acoustic(&omegas);
    let mut sorted = acoustic(&omegas);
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
    let mut forgetful = acoustic(&omegas);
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
