//! The Euler-Cromer integrator on its own, on a system with a known solution: harmonic
//! oscillators `x'' = −ω² x` and an acoustic pair `ρ' = −κ v`, `v' = κ (1 − ρ)` (the
//! linearised continuity and momentum equations of a sound wave).

use ressac_core::integrator::{Integrator, OdeState, OdeSystem};
use ressac_core::RunError;
use ressac_custom_physics::EulerCromer;

/// Two degrees of freedom: particle 0 is a mass on a spring, particle 1 carries the
/// acoustic pair (its velocity and the density).
struct Oscillators {
    position: Vec<f64>,
    velocity: Vec<f64>,
    density: Vec<f64>,
    acceleration: Vec<f64>,
    density_rate: Vec<f64>,
    omega: f64,
    kappa: f64,
    current: bool,
}

impl Oscillators {
    fn new() -> Self {
        Self {
            position: vec![1.0, 0.0],
            velocity: vec![0.0, 0.0],
            density: vec![1.1],
            acceleration: vec![0.0; 2],
            density_rate: vec![0.0],
            omega: 2.0,
            kappa: 3.0,
            current: false,
        }
    }
    fn energy(&self) -> (f64, f64) {
        let spring = 0.5 * (self.velocity[0].powi(2) + (self.omega * self.position[0]).powi(2));
        let sound = 0.5 * (self.velocity[1].powi(2) + (self.density[0] - 1.0).powi(2));
        (spring, sound)
    }
}

impl OdeSystem for Oscillators {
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
        self.acceleration[0] = -self.omega * self.omega * self.position[0];
        self.acceleration[1] = self.kappa * (1.0 - self.density[0]);
        self.density_rate[0] = self.kappa * self.velocity[1];
        self.current = true;
        Ok(())
    }
    fn derivatives_current(&self) -> bool {
        self.current
    }
}

fn run(dt: f64, end: f64) -> Oscillators {
    let mut system = Oscillators::new();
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
    let (spring0, sound0) = Oscillators::new().energy();
    let end = 300.0 * 2.0 * std::f64::consts::PI / 2.0;
    let system = run(0.05, end);
    let (spring, sound) = system.energy();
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
