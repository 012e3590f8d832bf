//! Euler-Cromer (semi-implicit Euler): each variable is advanced with the newest value of
//! the variable driving it.
//!
//! `v' = v + dt a(x, v, ρ)`, `x' = x + dt v'`, then `ρ' = ρ + dt D(x', v', ρ)`. The density
//! rate is taken after the velocity update, so that the acoustic pair (ρ, v) is advanced the
//! symplectic way too (with `D(x, v, ρ)` of the old velocities the scheme would be forward
//! Euler for sound waves and amplify them). First order; two right-hand-side evaluations per
//! step (one at the start, one after the drift).

use ressac_core::integrator::{Integrator, OdeSystem};
use ressac_core::RunError;
use serde::{Deserialize, Serialize};

/// Scene name: `[integrator] type = "EulerCromer"` (no parameters).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EulerCromer;

#[typetag::serde(name = "EulerCromer")]
impl Integrator for EulerCromer {
    fn evaluations_per_step(&self) -> usize {
        2
    }
    fn order(&self) -> usize {
        1
    }
    fn step(&mut self, system: &mut dyn OdeSystem, t: f64, dt: f64) -> Result<(), RunError> {
        // The stored derivatives may belong to a state whose density has changed since
        // (the last step updated ρ after its evaluation): evaluate at the current state.
        system.evaluate(t)?;
        {
            let s = system.state();
            for (v, a) in s.velocity.iter_mut().zip(s.acceleration) {
                *v += dt * a;
            }
            for (x, v) in s.position.iter_mut().zip(s.velocity.iter()) {
                *x += dt * v;
            }
        }
        system.evaluate(t + dt)?;
        let s = system.state();
        for (rho, rate) in s.density.iter_mut().zip(s.density_rate) {
            *rho += dt * rate;
        }
        crate::stats::record_step();
        Ok(())
    }
}
