//! The midpoint predictor-corrector (Monaghan 1989), the reference paper's integrator.

use crate::updates::{kick, restart_from, Saved};
use ressac_core::integrator::{Integrator, OdeSystem};
use ressac_core::RunError;
use serde::{Deserialize, Serialize};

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
