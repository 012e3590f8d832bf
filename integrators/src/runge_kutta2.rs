//! Heun's method (explicit trapezoid), second order with two evaluations per step.

use crate::updates::{kick, restart_from, Saved};
use ressac_core::integrator::{Integrator, OdeSystem};
use ressac_core::RunError;
use serde::{Deserialize, Serialize};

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
