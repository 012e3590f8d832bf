//! Tait's equation with a background pressure:
//! `p = B ((ρ/ρ0)^γ − 1) + p_b`, `B = c0² ρ0 / γ`, `c = c0 (ρ/ρ0)^((γ−1)/2)`.
//!
//! Ressac's pressures are relative to the ambient pressure at the free surface: the scene
//! builds its initial state with `density(ρ0 g depth)`, and a free surface carries zero
//! pressure. With `p_b > 0` the pressure vanishes at `ρ0 (1 − p_b/B)^(1/γ)`, slightly below ρ0,
//! and every density is shifted by about `−p_b / c0²`; the flow of a free-surface case is the
//! same. The background pressure matters in closed domains, where it keeps the pressure
//! positive (against the tensile instability).

use ressac_core::eos::{EosReference, EquationOfState};
use ressac_core::SceneError;
use serde::{Deserialize, Serialize};

fn default_gamma() -> f64 {
    7.0
}

/// Scene name: `[eos] type = "TaitBackground"`, with `gamma` (default 7) and
/// `background_pressure` in Pa (default 0).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaitBackground {
    /// Exponent γ.
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// Background pressure p_b, Pa.
    #[serde(default)]
    pub background_pressure: f64,
    #[serde(skip)]
    rho0: f64,
    #[serde(skip)]
    c0: f64,
    #[serde(skip)]
    stiffness: f64,
}

impl TaitBackground {
    /// A calibrated law.
    pub fn new(gamma: f64, background_pressure: f64, reference: EosReference) -> Self {
        Self {
            gamma,
            background_pressure,
            rho0: reference.density,
            c0: reference.sound_speed,
            stiffness: reference.sound_speed * reference.sound_speed * reference.density / gamma,
        }
    }

    /// The stiffness B = c0² ρ0 / γ (zero before calibration).
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }
}

#[typetag::serde(name = "TaitBackground")]
impl EquationOfState for TaitBackground {
    fn calibrate(&mut self, reference: EosReference) -> Result<(), SceneError> {
        if !(self.gamma.is_finite() && self.gamma >= 1.0) {
            return Err(SceneError::invalid(
                "eos.gamma",
                self.gamma,
                "must be at least 1",
            ));
        }
        let b = reference.sound_speed * reference.sound_speed * reference.density / self.gamma;
        // density(0) must exist: p_b below B, so that zero pressure is reached at ρ > 0.
        if !(self.background_pressure.is_finite() && self.background_pressure.abs() < b) {
            return Err(SceneError::invalid(
                "eos.background_pressure",
                self.background_pressure,
                format!("must be finite and smaller in magnitude than B = c0² ρ0 / γ = {b:.4e} Pa"),
            ));
        }
        *self = Self::new(self.gamma, self.background_pressure, reference);
        Ok(())
    }

    fn pressure(&self, rho: f64) -> f64 {
        self.stiffness * ((rho / self.rho0).powf(self.gamma) - 1.0) + self.background_pressure
    }

    fn density(&self, p: f64) -> f64 {
        self.rho0 * ((p - self.background_pressure) / self.stiffness + 1.0).powf(1.0 / self.gamma)
    }

    fn sound_speed(&self, rho: f64) -> f64 {
        self.c0 * (rho / self.rho0).powf(0.5 * (self.gamma - 1.0))
    }

    fn evaluate(&self, rho: &[f64], pressure: &mut [f64], sound_speed: &mut [f64]) {
        crate::stats::record_eos(rho.len());
        for ((r, p), c) in rho
            .iter()
            .zip(pressure.iter_mut())
            .zip(sound_speed.iter_mut())
        {
            *p = self.pressure(*r);
            *c = self.sound_speed(*r);
        }
    }
}
