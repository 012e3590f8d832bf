//! Dynamic boundary particles (Crespo, Gómez-Gesteira & Dalrymple 2007): wall particles that
//! obey the continuity equation and the equation of state like fluid particles but do not
//! move (or follow their body's motion); the pressure they build up repels the fluid.

use ressac_core::wall::{WallModel, WallPrepare};
use ressac_core::Vector;
use serde::{Deserialize, Serialize};

/// Dynamic boundary particles (Crespo et al. 2007, Comput. Mater. Contin. 5).
/// Boundary densities evolve by continuity with fluid neighbours; pressures come from the
/// EOS, with densities below ρ0 clamped to ρ0 so a wall never pulls fluid towards itself.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicBoundary {
    /// No viscous stress between fluid and wall.
    #[serde(default)]
    pub free_slip: bool,
}

impl<V: Vector> WallModel<V> for DynamicBoundary {
    fn boundary_density_evolves(&self) -> bool {
        true
    }
    fn wall_viscosity(&self) -> bool {
        !self.free_slip
    }
    fn prepare(&self, context: &mut WallPrepare<V>) {
        let rho0 = context.eos.density(0.0);
        let nf = context.fluid_count;
        for b in nf..context.density.len() {
            if context.density[b] < rho0 {
                context.density[b] = rho0;
                context.pressure[b] = 0.0;
            }
        }
    }
}

ressac_core::wall_plugin!(DynamicBoundary, "DynamicBoundary");
