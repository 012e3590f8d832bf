//! The Euler-Cromer integrator on its own, on a system with a known solution: harmonic
//! oscillators `x'' = −ω² x` and an acoustic pair `ρ' = −κ v`, `v' = κ (1 − ρ)` (the
//! linearised continuity and momentum equations of a sound wave).

use ressac_core::integrator::{Integrator, OdeSystem};
use ressac_core::testing::OscillatorSystem;
use ressac_custom_physics::EulerCromer;

/// Two degrees of freedom: slot 0 is a mass on a spring (ω = 2), slot 1 carries the
/// acoustic pair (κ = 3) with the density.
fn oscillators() -> OscillatorSystem {
    OscillatorSystem::springs(&[2.0, 0.0], &[1.0, 0.0], &[0.0, 0.0]).with_density(1.1, 1, 3.0, 0.0)
}

fn energy(system: &OscillatorSystem) -> (f64, f64) {
    (system.spring_energy(0), system.sound_energy(0))
}

fn run(dt: f64, end: f64) -> OscillatorSystem {
    let mut system = oscillators();
    system.evaluate(0.0).unwrap();
    let mut integrator = EulerCromer;
    let steps = (end / dt).round() as usize;
    for k in 0..steps {
        integrator.step(&mut system, k as f64 * dt, dt).unwrap();
    }
    system
}

#[test]
fn euler_cromer_keeps_the_energy_of_both_oscillators_bounded() {
    // 300 periods of the spring at ω dt = 0.1: a forward-Euler step would multiply the
    // energy by (1 + ω² dt²) each step, e^(0.01 · 9425) ≈ 10^41.
    let (spring0, sound0) = energy(&oscillators());
    let end = 300.0 * 2.0 * std::f64::consts::PI / 2.0;
    let system = run(0.05, end);
    let (spring, sound) = energy(&system);
    assert!(
        (spring / spring0 - 1.0).abs() < 0.1,
        "spring energy ×{}",
        spring / spring0
    );
    assert!(
        (sound / sound0 - 1.0).abs() < 0.2,
        "acoustic energy ×{}",
        sound / sound0
    );
}

#[test]
fn euler_cromer_is_first_order() {
    let end: f64 = 1.0;
    let exact = (2.0 * end).cos();
    let errors: Vec<f64> = [0.01, 0.005, 0.0025]
        .iter()
        .map(|&dt| (run(dt, end).position[0] - exact).abs())
        .collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (1.6..2.5).contains(&ratio),
            "error ratio {ratio} ({errors:?})"
        );
    }
    assert_eq!(EulerCromer.order(), 1);
    assert_eq!(EulerCromer.evaluations_per_step(), 2);
}
