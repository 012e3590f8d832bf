//! A gauge: the smallest distance of a fluid particle to the tank's inner faces.

use ressac_core::gauges::{Gauge, GaugeView};
use ressac_core::Vector;
use serde::{Deserialize, Serialize};

/// Scene name: `[[gauges]] type = "WallClearance"`, `name = "..."`.
///
/// `min_i min_a (x_a, L_a − x_a)` over fluid particles `i` and axes `a` (tank frame), in
/// metres, where the top face counts only when the tank has a roof. Negative when a particle
/// is outside the tank; about `dx/2` for a fluid at rest against walls whose first layer of
/// particles is at `−dx/2`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallClearance {
    /// Column name.
    pub name: String,
}

impl<V: Vector> Gauge<V> for WallClearance {
    fn measure(&mut self, view: &GaugeView<V>) -> Option<f64> {
        let top = V::DIM - 1;
        (0..view.particles.fluid_count)
            .map(|i| {
                let x = view.tank_position(i);
                (0..V::DIM)
                    .map(|a| {
                        let low = x.component(a);
                        if a == top && !view.tank_roof {
                            low
                        } else {
                            low.min(view.tank_size.component(a) - x.component(a))
                        }
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .reduce(f64::min)
    }
}

ressac_core::gauge_plugin!(WallClearance, "WallClearance");
ressac_core::plugin_example!("WallClearance", "name = \"clearance\"");
