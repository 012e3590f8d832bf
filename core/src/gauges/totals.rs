//! Whole-fluid measurements: mass, kinetic energy, largest speed.

use super::{Gauge, GaugeView};
use crate::vector::Vector;
use serde::{Deserialize, Serialize};

/// Largest fluid speed `max_i |v_i|` in the laboratory frame, m/s.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaxSpeed {
    /// Column name.
    pub name: String,
}
impl<V: Vector> Gauge<V> for MaxSpeed {
    fn measure(&mut self, view: &GaugeView<V>) -> Option<f64> {
        let p = view.particles;
        Some(
            p.velocity[..p.fluid_count]
                .iter()
                .map(|v| v.norm())
                .fold(0.0, f64::max),
        )
    }
}
crate::gauge_plugin!(MaxSpeed, "MaxSpeed");
crate::plugin_example!("MaxSpeed", "name = \"max_speed\"");

/// Total mass of the fluid particles, kg (kg/m in 2D).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TotalMass {
    /// Column name.
    pub name: String,
}
impl<V: Vector> Gauge<V> for TotalMass {
    fn measure(&mut self, view: &GaugeView<V>) -> Option<f64> {
        Some(
            view.particles.mass[..view.particles.fluid_count]
                .iter()
                .sum(),
        )
    }
}
crate::gauge_plugin!(TotalMass, "TotalMass");
crate::plugin_example!("TotalMass", "name = \"mass\"");

/// Kinetic energy of the fluid in the laboratory frame, `Σ ½ m_i |v_i|²`, J (J/m in 2D).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KineticEnergy {
    /// Column name.
    pub name: String,
}
impl<V: Vector> Gauge<V> for KineticEnergy {
    fn measure(&mut self, view: &GaugeView<V>) -> Option<f64> {
        let p = view.particles;
        Some(
            (0..p.fluid_count)
                .map(|i| 0.5 * p.mass[i] * p.velocity[i].norm_squared())
                .sum(),
        )
    }
}
crate::gauge_plugin!(KineticEnergy, "KineticEnergy");
crate::plugin_example!("KineticEnergy", "name = \"kinetic_energy\"");
