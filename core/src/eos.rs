//! The equation-of-state plugin trait.
//!
//! In weakly-compressible SPH the pressure is an explicit function of density. Ressac
//! evaluates it once per particle per right-hand-side evaluation, before the pair loop, so an
//! equation of state never runs per pair; the batched [`EquationOfState::evaluate`] is
//! monomorphised inside each implementation.

use crate::error::SceneError;
use std::fmt::Debug;

/// The reference state an equation of state is calibrated against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EosReference {
    /// Reference (rest) density ρ0, kg/m³.
    pub density: f64,
    /// Reference sound speed c0, m/s.
    pub sound_speed: f64,
}

/// An equation of state `p(ρ)` named in a scene file (`[eos] type = "Tait"`).
#[typetag::serde(tag = "type")]
pub trait EquationOfState: EosClone + Debug + Send + Sync {
    /// Calibrates the law against the reference state; called once before a run.
    /// Returns an error naming the offending parameter when the law cannot be built.
    fn calibrate(&mut self, reference: EosReference) -> Result<(), SceneError>;
    /// Pressure at density `rho`.
    fn pressure(&self, rho: f64) -> f64;
    /// Density at pressure `p` (the inverse law, used to set hydrostatic initial states).
    fn density(&self, p: f64) -> f64;
    /// Sound speed `sqrt(dp/dρ)` at density `rho`.
    fn sound_speed(&self, rho: f64) -> f64;
    /// Pressure and sound speed at density `rho` together (a law whose two share work, as
    /// Tait's `powf`, overrides it).
    fn state(&self, rho: f64) -> (f64, f64) {
        (self.pressure(rho), self.sound_speed(rho))
    }
    /// Pressures and sound speeds for a slice of densities.
    fn evaluate(&self, rho: &[f64], pressure: &mut [f64], sound_speed: &mut [f64]) {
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

/// A copy of an equation of state behind its trait (a run's own copy of the scene's
/// calibrated law). Every `Clone` equation of state has it.
pub trait EosClone {
    /// A boxed copy, calibration included.
    fn clone_box(&self) -> Box<dyn EquationOfState>;
}

impl<T: EquationOfState + Clone + 'static> EosClone for T {
    fn clone_box(&self) -> Box<dyn EquationOfState> {
        Box::new(self.clone())
    }
}

/// Any equation of state plus a constant background pressure: `p = p_inner(ρ) + X`
/// (`[eos] type = "BackgroundPressure"`, `pressure = X`, `[eos.law]` the inner law). The
/// sound speed is the inner law's. A two-phase scene wraps both phases' laws in it with the
/// air's `background_pressure` ([`crate::two_phase`]), so that the pressure stays positive.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BackgroundPressure {
    /// The background pressure X, Pa.
    pub pressure: f64,
    /// The inner law.
    pub law: Box<dyn EquationOfState>,
}

impl Clone for BackgroundPressure {
    fn clone(&self) -> Self {
        Self {
            pressure: self.pressure,
            law: self.law.clone_box(),
        }
    }
}

#[typetag::serde(name = "BackgroundPressure")]
impl EquationOfState for BackgroundPressure {
    fn calibrate(&mut self, reference: EosReference) -> Result<(), SceneError> {
        if !self.pressure.is_finite() || self.pressure < 0.0 {
            return Err(SceneError::invalid(
                "eos.pressure",
                self.pressure,
                "the background pressure must be finite and at least 0",
            ));
        }
        self.law.calibrate(reference)
    }
    #[inline]
    fn pressure(&self, rho: f64) -> f64 {
        self.law.pressure(rho) + self.pressure
    }
    fn density(&self, p: f64) -> f64 {
        self.law.density(p - self.pressure)
    }
    #[inline]
    fn sound_speed(&self, rho: f64) -> f64 {
        self.law.sound_speed(rho)
    }
    fn state(&self, rho: f64) -> (f64, f64) {
        let (p, c) = self.law.state(rho);
        (p + self.pressure, c)
    }
    fn evaluate(&self, rho: &[f64], pressure: &mut [f64], sound_speed: &mut [f64]) {
        self.law.evaluate(rho, pressure, sound_speed);
        for p in pressure.iter_mut() {
            *p += self.pressure;
        }
    }
}
crate::plugin_example!(
    "BackgroundPressure",
    "pressure = 1000.0\nlaw = { type = \"Tait\", gamma = 7.0 }"
);
