//! Gauges: measurements written to `gauges.csv` at a fixed interval.
//!
//! Every gauge is a scene object (`[[gauges]] type = "SurfaceHeight"`) with the name of its
//! column. How each one measures is stated on its type, so that a result can be compared with
//! another code's. Positions are taken in the tank frame (the tank's displacement is removed).

use crate::error::SceneError;
use crate::neighbours::{CellGrid, ParticleSet};
use crate::particles::Particles;
use crate::vector::Vector;
use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};
use std::fmt::Debug;

/// What a gauge can read.
pub struct GaugeView<'a, V: Vector> {
    /// Simulated time, s.
    pub time: f64,
    /// The particles.
    pub particles: &'a Particles<V>,
    /// The neighbour grid (valid for the current particle order).
    pub grid: &'a CellGrid,
    /// Initial particle spacing, m.
    pub spacing: f64,
    /// Kernel support radius, m.
    pub support_radius: f64,
    /// Kernel `W(r)`.
    pub kernel: &'a dyn Fn(f64) -> f64,
    /// Tank inner size.
    pub tank_size: V,
    /// Whether the tank has a roof.
    pub tank_roof: bool,
    /// Current tank displacement X(t) (zero in the tank frame or without motion).
    pub tank_displacement: V,
    /// Reference density ρ0.
    pub reference_density: f64,
    /// Gravity.
    pub gravity: V,
}

impl<V: Vector> GaugeView<'_, V> {
    /// Position of fluid particle i in the tank frame.
    pub fn tank_position(&self, i: usize) -> V {
        self.particles.position[i] - self.tank_displacement
    }
}

/// A gauge at run time.
pub trait Gauge<V: Vector>: Send {
    /// Measures; `None` when the quantity does not exist at this time (empty CSV cell).
    fn measure(&mut self, view: &GaugeView<V>) -> Option<f64>;
}

/// A gauge named in a scene file.
#[typetag::serde(tag = "type")]
pub trait GaugePlugin: Debug + Send + Sync {
    /// Column name in `gauges.csv`.
    fn column(&self) -> &str;
    /// Checks the gauge's parameters against the dimension.
    fn validate(&self, _dimension: usize) -> Result<(), SceneError> {
        Ok(())
    }
    /// The 2D gauge.
    fn build_2d(&self) -> Box<dyn Gauge<DVec2>>;
    /// The 3D gauge.
    fn build_3d(&self) -> Box<dyn Gauge<DVec3>>;
}

macro_rules! generic_gauge_plugin {
    ($type:ty, $name:literal) => {
        #[typetag::serde(name = $name)]
        impl GaugePlugin for $type {
            fn column(&self) -> &str {
                &self.name
            }
            fn validate(&self, dimension: usize) -> Result<(), SceneError> {
                self.check(dimension)
            }
            fn build_2d(&self) -> Box<dyn Gauge<DVec2>> {
                Box::new(self.clone())
            }
            fn build_3d(&self) -> Box<dyn Gauge<DVec3>> {
                Box::new(self.clone())
            }
        }
    };
}

/// Height of the free surface above the floor at abscissa `x` (tank frame):
/// `max(y_i) + dx/2` over fluid particles with `|x_i − x| ≤ dx`. At a wall (`x = 0` or
/// `x = L`) this is the first column of particles. Empty when no particle is in the window.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceHeight {
    /// Column name.
    pub name: String,
    /// Abscissa, m.
    pub x: f64,
}

impl SurfaceHeight {
    fn check(&self, _dimension: usize) -> Result<(), SceneError> {
        finite(&self.name, "x", self.x)
    }
}

impl<V: Vector> Gauge<V> for SurfaceHeight {
    fn measure(&mut self, view: &GaugeView<V>) -> Option<f64> {
        let dx = view.spacing;
        let mut top: Option<f64> = None;
        for i in 0..view.particles.fluid_count {
            let p = view.tank_position(i);
            if (p.component(0) - self.x).abs() <= 2.0 * dx {
                let y = p.vertical() + 0.5 * dx;
                top = Some(top.map_or(y, |t: f64| t.max(y)));
            }
        }
        top
    }
}
generic_gauge_plugin!(SurfaceHeight, "SurfaceHeight");

/// Surge front on the floor: `max(x_i) + dx/2` over fluid particles lower than `max_height`
/// above the floor (tank frame). Empty once the front has reached `stop_at` (the right wall).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurgeFront {
    /// Column name.
    pub name: String,
    /// Only particles below this height count, m.
    pub max_height: f64,
    /// The front stops being reported when it reaches this abscissa (usually the wall), m.
    pub stop_at: f64,
    #[serde(skip)]
    arrived: bool,
}

impl SurgeFront {
    fn check(&self, _dimension: usize) -> Result<(), SceneError> {
        finite(&self.name, "max_height", self.max_height)?;
        finite(&self.name, "stop_at", self.stop_at)
    }
}

impl<V: Vector> Gauge<V> for SurgeFront {
    fn measure(&mut self, view: &GaugeView<V>) -> Option<f64> {
        if self.arrived {
            return None;
        }
        let dx = view.spacing;
        let front = (0..view.particles.fluid_count)
            .map(|i| view.tank_position(i))
            .filter(|p| p.vertical() < self.max_height)
            .map(|p| p.component(0) + 0.5 * dx)
            .fold(f64::NEG_INFINITY, f64::max);
        if !front.is_finite() {
            return None;
        }
        if front >= self.stop_at - view.spacing {
            self.arrived = true;
            return Some(self.stop_at);
        }
        Some(front)
    }
}
generic_gauge_plugin!(SurgeFront, "SurgeFront");

/// Front of the wave returning to the left after the surge hit the right wall:
/// `min(x_i) − dx/2` over fluid particles moving left faster than `min_speed`, higher than
/// `min_height` above the floor. Reported only once some fluid has reached
/// `trigger_x` (the right wall region).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReturnFront {
    /// Column name.
    pub name: String,
    /// Abscissa the surge must reach first, m.
    pub trigger_x: f64,
    /// Smallest leftward speed of particles that count, m/s.
    pub min_speed: f64,
    /// Lowest height of particles that count, m.
    #[serde(default)]
    pub min_height: f64,
    #[serde(skip)]
    triggered: bool,
}

impl ReturnFront {
    fn check(&self, _dimension: usize) -> Result<(), SceneError> {
        finite(&self.name, "trigger_x", self.trigger_x)?;
        finite(&self.name, "min_speed", self.min_speed)?;
        finite(&self.name, "min_height", self.min_height)
    }
}

impl<V: Vector> Gauge<V> for ReturnFront {
    fn measure(&mut self, view: &GaugeView<V>) -> Option<f64> {
        let dx = view.spacing;
        let n = view.particles.fluid_count;
        if !self.triggered {
            self.triggered =
                (0..n).any(|i| view.tank_position(i).component(0) + 0.5 * dx >= self.trigger_x);
            if !self.triggered {
                return None;
            }
        }
        let front = (0..n)
            .filter(|&i| view.particles.velocity[i].component(0) < -self.min_speed)
            .map(|i| view.tank_position(i))
            .filter(|p| p.vertical() >= self.min_height)
            .map(|p| p.component(0) - 0.5 * dx)
            .fold(f64::INFINITY, f64::min);
        front.is_finite().then_some(front)
    }
}
generic_gauge_plugin!(ReturnFront, "ReturnFront");

/// Pressure at a point x: Shepard interpolation over fluid particles of their pressure
/// carried hydrostatically to the probe, `Σ (p_j + ρ_j g·(x − x_j)) W_j V_j / Σ W_j V_j`
/// (V_j = m_j/ρ_j), as Adami et al. (2012) extrapolate to walls; a probe on a wall then reads
/// the wall pressure although the nearest fluid particles sit half a spacing away. Empty
/// when no fluid particle is within the kernel support.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressureProbe {
    /// Column name.
    pub name: String,
    /// Probe position (tank frame), m.
    pub position: Vec<f64>,
}

impl PressureProbe {
    fn check(&self, dimension: usize) -> Result<(), SceneError> {
        if self.position.len() != dimension {
            return Err(SceneError::invalid(
                format!("gauges.{}.position", self.name),
                format!("{:?}", self.position),
                format!("needs {dimension} coordinates"),
            ));
        }
        for &c in &self.position {
            finite(&self.name, "position", c)?;
        }
        Ok(())
    }
}

impl<V: Vector> Gauge<V> for PressureProbe {
    fn measure(&mut self, view: &GaugeView<V>) -> Option<f64> {
        let x = V::from_slice(&self.position) + view.tank_displacement;
        let p = view.particles;
        let (mut weighted, mut weights) = (0.0, 0.0);
        let r2 = view.support_radius * view.support_radius;
        view.grid
            .for_each_neighbour(x, &p.position, r2, ParticleSet::Fluid, |j, _, d2| {
                let w = (view.kernel)(d2.sqrt()) * p.mass[j] / p.density[j];
                let carried = p.pressure[j] + p.density[j] * view.gravity.dot(x - p.position[j]);
                weighted += w * carried;
                weights += w;
            });
        (weights > 0.0).then(|| weighted / weights)
    }
}
generic_gauge_plugin!(PressureProbe, "PressureProbe");

/// Roof contact: 1 when a fluid particle centre comes within `gap · dx` of the roof (tank
/// frame), else 0. The default gap of 1.5 dx is the equilibrium distance of fluid from a wall
/// of wall particles, so a contact is fluid pressing against the roof.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoofContact {
    /// Column name.
    pub name: String,
    /// Contact distance in particle spacings (default 1.5).
    #[serde(default = "default_roof_gap")]
    pub gap: f64,
}
fn default_roof_gap() -> f64 {
    1.5
}
impl RoofContact {
    fn check(&self, _dimension: usize) -> Result<(), SceneError> {
        if self.gap.is_finite() && self.gap > 0.0 {
            Ok(())
        } else {
            Err(SceneError::invalid(
                format!("gauges.{}.gap", self.name),
                self.gap,
                "must be positive",
            ))
        }
    }
}
impl<V: Vector> Gauge<V> for RoofContact {
    fn measure(&mut self, view: &GaugeView<V>) -> Option<f64> {
        let roof = view.tank_size.vertical();
        let limit = roof - self.gap * view.spacing;
        let touching =
            (0..view.particles.fluid_count).any(|i| view.tank_position(i).vertical() >= limit);
        Some(if touching { 1.0 } else { 0.0 })
    }
}
generic_gauge_plugin!(RoofContact, "RoofContact");

/// Largest fluid speed `max_i |v_i|` in the laboratory frame, m/s.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaxSpeed {
    /// Column name.
    pub name: String,
}
impl MaxSpeed {
    fn check(&self, _dimension: usize) -> Result<(), SceneError> {
        Ok(())
    }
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
generic_gauge_plugin!(MaxSpeed, "MaxSpeed");

/// Total mass of the fluid particles, kg (kg/m in 2D).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TotalMass {
    /// Column name.
    pub name: String,
}
impl TotalMass {
    fn check(&self, _dimension: usize) -> Result<(), SceneError> {
        Ok(())
    }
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
generic_gauge_plugin!(TotalMass, "TotalMass");

/// Kinetic energy of the fluid in the laboratory frame, `Σ ½ m_i |v_i|²`, J (J/m in 2D).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KineticEnergy {
    /// Column name.
    pub name: String,
}
impl KineticEnergy {
    fn check(&self, _dimension: usize) -> Result<(), SceneError> {
        Ok(())
    }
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
generic_gauge_plugin!(KineticEnergy, "KineticEnergy");

fn finite(gauge: &str, field: &str, value: f64) -> Result<(), SceneError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(SceneError::invalid(
            format!("gauges.{gauge}.{field}"),
            value,
            "must be a finite number",
        ))
    }
}

/// Free-surface particles: fluid particles whose kernel sum `Σ_j V_j W_ij` over fluid and
/// boundary neighbours (including themselves) is below `threshold` (0.75 by default) of the
/// full-support value; the points written to `surface_<t>.csv`, in the tank frame.
pub fn free_surface_points<V: Vector>(view: &GaugeView<V>, threshold: f64) -> Vec<V> {
    let p = view.particles;
    let r2 = view.support_radius * view.support_radius;
    let mut points = Vec::new();
    for i in 0..p.fluid_count {
        let mut sum = 0.0;
        for set in [ParticleSet::Fluid, ParticleSet::Boundary] {
            view.grid
                .for_each_neighbour(p.position[i], &p.position, r2, set, |j, _, d2| {
                    sum += (view.kernel)(d2.sqrt()) * p.mass[j] / p.density[j];
                });
        }
        if sum < threshold {
            points.push(view.tank_position(i));
        }
    }
    points
}
