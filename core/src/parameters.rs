//! The physical parameters of a run, resolved once from its scene (c0 from its factor, h from
//! h/dx): what the interaction pass, the equation of state and the simulation share.

use crate::eos::EosReference;

/// The physical parameters of a scene, derived once from its sections: what the
/// interaction pass ([`ForceSpec`](crate::force::ForceSpec)), the equation of state ([`EosReference`]) and the
/// simulation ([`SimParameters`](crate::simulation::SimParameters)) share.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedParameters {
    /// Space dimension.
    pub dimension: usize,
    /// Initial particle spacing dx, m.
    pub spacing: f64,
    /// Smoothing length h, m.
    pub smoothing_length: f64,
    /// Rest density ρ0, kg/m³.
    pub density: f64,
    /// Reference sound speed c0, m/s.
    pub sound_speed: f64,
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
    /// Gravity, m/s².
    pub gravity: Vec<f64>,
}

impl ResolvedParameters {
    /// The reference state of the equation of state.
    pub fn eos_reference(&self) -> EosReference {
        EosReference {
            density: self.density,
            sound_speed: self.sound_speed,
        }
    }
}
