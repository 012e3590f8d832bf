//! Equations of state for Ressac: Tait (the paper's eq. 3) and the linear (stiffened) law.

use ressac_core::eos::{EosReference, EquationOfState};
use ressac_core::SceneError;
use serde::{Deserialize, Serialize};

/// Forces the linker to keep this crate's plugin registrations.
pub fn link() {}

fn default_gamma() -> f64 {
    7.0
}

/// Tait's equation (Batchelor 1967; Monaghan 1994), the paper's eq. (3):
/// `p = B ((ρ/ρ0)^γ − 1)` with `B = c0² ρ0 / γ`, so that `c(ρ0) = c0`.
/// Sound speed `c = c0 (ρ/ρ0)^((γ−1)/2)`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tait {
    /// Exponent γ (7 for water).
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// Clamp negative pressures to zero (no tension: free-surface flows where a stretched
    /// jet would otherwise pull itself into clumps; the tensile instability of Swegle et
    /// al. 1995).
    #[serde(default)]
    pub clamp_negative: bool,
    #[serde(skip)]
    rho0: f64,
    #[serde(skip)]
    c0: f64,
    #[serde(skip)]
    b: f64,
}

impl Tait {
    /// A calibrated Tait law.
    pub fn new(gamma: f64, rho0: f64, c0: f64) -> Self {
        Self {
            gamma,
            clamp_negative: false,
            rho0,
            c0,
            b: c0 * c0 * rho0 / gamma,
        }
    }
    /// The stiffness B = c0² ρ0 / γ.
    pub fn stiffness(&self) -> f64 {
        self.b
    }

    /// `x^((γ−1)/2)` for `x = ρ/ρ0`: c/c0.
    #[inline(always)]
    fn speed_power(&self, x: f64) -> f64 {
        x.powf(0.5 * (self.gamma - 1.0))
    }
}

#[typetag::serde(name = "Tait")]
impl EquationOfState for Tait {
    fn calibrate(&mut self, reference: EosReference) -> Result<(), SceneError> {
        if !(self.gamma.is_finite() && self.gamma >= 1.0) {
            return Err(SceneError::invalid(
                "eos.gamma",
                self.gamma,
                "must be at least 1",
            ));
        }
        let clamp = self.clamp_negative;
        *self = Tait::new(self.gamma, reference.density, reference.sound_speed);
        self.clamp_negative = clamp;
        Ok(())
    }
    #[inline]
    fn pressure(&self, rho: f64) -> f64 {
        self.state(rho).0
    }
    fn density(&self, p: f64) -> f64 {
        self.rho0 * (p / self.b + 1.0).powf(1.0 / self.gamma)
    }
    #[inline]
    fn sound_speed(&self, rho: f64) -> f64 {
        self.c0 * self.speed_power(rho / self.rho0)
    }
    #[inline]
    fn state(&self, rho: f64) -> (f64, f64) {
        // One `powf` for both: s = x^((γ−1)/2) gives c = c0 s and x^γ = x s² (the air's
        // γ = 1.4 is not an integer).
        let x = rho / self.rho0;
        let s = self.speed_power(x);
        let p = self.b * (x * s * s - 1.0);
        let p = if self.clamp_negative { p.max(0.0) } else { p };
        (p, self.c0 * s)
    }
    fn evaluate(&self, rho: &[f64], pressure: &mut [f64], sound_speed: &mut [f64]) {
        // γ = 7 is the common case: integer powers are much cheaper than powf.
        if self.gamma == 7.0 {
            let inv = 1.0 / self.rho0;
            for ((r, p), c) in rho
                .iter()
                .zip(pressure.iter_mut())
                .zip(sound_speed.iter_mut())
            {
                let x = r * inv;
                let x3 = x * x * x;
                let value = self.b * (x3 * x3 * x - 1.0);
                *p = if self.clamp_negative {
                    value.max(0.0)
                } else {
                    value
                };
                *c = self.c0 * x3;
            }
        } else {
            for ((r, p), c) in rho
                .iter()
                .zip(pressure.iter_mut())
                .zip(sound_speed.iter_mut())
            {
                (*p, *c) = self.state(*r);
            }
        }
    }
}

/// The linear (stiffened) law `p = p_b + c0² (ρ − ρ0)` with a constant sound speed c0 and an
/// optional background pressure `p_b` (default 0).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Linear {
    /// Background pressure p_b, Pa.
    #[serde(default)]
    pub background_pressure: f64,
    #[serde(skip)]
    rho0: f64,
    #[serde(skip)]
    c0: f64,
}

impl Linear {
    /// A calibrated linear law.
    pub fn new(background_pressure: f64, rho0: f64, c0: f64) -> Self {
        Self {
            background_pressure,
            rho0,
            c0,
        }
    }
}

#[typetag::serde(name = "Linear")]
impl EquationOfState for Linear {
    fn calibrate(&mut self, reference: EosReference) -> Result<(), SceneError> {
        if !self.background_pressure.is_finite() {
            return Err(SceneError::invalid(
                "eos.background_pressure",
                self.background_pressure,
                "must be finite",
            ));
        }
        self.rho0 = reference.density;
        self.c0 = reference.sound_speed;
        Ok(())
    }
    #[inline]
    fn pressure(&self, rho: f64) -> f64 {
        self.background_pressure + self.c0 * self.c0 * (rho - self.rho0)
    }
    fn density(&self, p: f64) -> f64 {
        self.rho0 + (p - self.background_pressure) / (self.c0 * self.c0)
    }
    #[inline]
    fn sound_speed(&self, _rho: f64) -> f64 {
        self.c0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference() -> EosReference {
        EosReference {
            density: 1000.0,
            sound_speed: 20.0,
        }
    }

    #[test]
    fn tait_matches_eq3_and_inverts() {
        let mut tait = Tait::new(7.0, 1.0, 1.0);
        tait.calibrate(reference()).unwrap();
        let b = 20.0 * 20.0 * 1000.0 / 7.0;
        assert!((tait.stiffness() - b).abs() < 1e-9);
        for rho in [990.0, 1000.0, 1003.0, 1020.0] {
            let p = tait.pressure(rho);
            assert!((p - b * ((rho / 1000.0_f64).powi(7) - 1.0)).abs() < 1e-9 * b);
            assert!((tait.density(p) - rho).abs() < 1e-9);
            // c² = dp/dρ by central difference
            let e = 1e-4;
            let dpdrho = (tait.pressure(rho + e) - tait.pressure(rho - e)) / (2.0 * e);
            assert!((tait.sound_speed(rho).powi(2) - dpdrho).abs() < 1e-5 * dpdrho);
        }
        assert_eq!(tait.pressure(1000.0), 0.0);
        assert!((tait.sound_speed(1000.0) - 20.0).abs() < 1e-12);
        let rho = [995.0, 1000.0, 1010.0];
        let (mut p, mut c) = ([0.0; 3], [0.0; 3]);
        tait.evaluate(&rho, &mut p, &mut c);
        for k in 0..3 {
            assert!((p[k] - tait.pressure(rho[k])).abs() < 1e-9 * b);
            assert!((c[k] - tait.sound_speed(rho[k])).abs() < 1e-12);
        }
    }

    /// A law with a non-integer γ (the air's 1.4) takes its x^γ from x^((γ−1)/2): the
    /// pressure stays Tait's to round-off, c² stays dp/dρ, and the batched evaluation
    /// gives the scalar functions' bits.
    #[test]
    fn tait_with_the_air_exponent_matches_eq3() {
        let mut tait = Tait::new(1.4, 1.0, 1.0);
        tait.calibrate(EosReference {
            density: 1.2,
            sound_speed: 340.0,
        })
        .unwrap();
        let b = tait.stiffness();
        let rho = [0.7, 1.0, 1.2, 1.25, 1.9];
        let (mut p, mut c) = ([0.0; 5], [0.0; 5]);
        tait.evaluate(&rho, &mut p, &mut c);
        for k in 0..rho.len() {
            let exact = b * ((rho[k] / 1.2_f64).powf(1.4) - 1.0);
            assert!(
                (tait.pressure(rho[k]) - exact).abs() < 1e-14 * b,
                "ρ = {}",
                rho[k]
            );
            assert_eq!(p[k].to_bits(), tait.pressure(rho[k]).to_bits());
            assert_eq!(c[k].to_bits(), tait.sound_speed(rho[k]).to_bits());
            assert_eq!(tait.state(rho[k]), (p[k], c[k]));
            assert!((tait.density(p[k]) - rho[k]).abs() < 1e-13);
            let e = 1e-6;
            let dpdrho = (tait.pressure(rho[k] + e) - tait.pressure(rho[k] - e)) / (2.0 * e);
            assert!((c[k] * c[k] - dpdrho).abs() < 1e-6 * dpdrho);
        }
        assert_eq!(tait.pressure(1.2), 0.0);
        assert_eq!(tait.sound_speed(1.2), 340.0);
    }

    #[test]
    fn linear_law_is_linear_and_inverts() {
        let mut eos = Linear::new(100.0, 0.0, 0.0);
        eos.calibrate(reference()).unwrap();
        assert_eq!(eos.pressure(1000.0), 100.0);
        assert!((eos.pressure(1001.0) - 100.0 - 400.0).abs() < 1e-9);
        assert!((eos.density(eos.pressure(1012.5)) - 1012.5).abs() < 1e-9);
        assert_eq!(eos.sound_speed(990.0), 20.0);
    }

    #[test]
    fn tait_rejects_bad_gamma() {
        let mut tait = Tait::new(0.5, 1.0, 1.0);
        let err = tait.calibrate(reference()).unwrap_err().to_string();
        assert!(err.contains("eos.gamma") && err.contains("0.5"), "{err}");
    }
}
