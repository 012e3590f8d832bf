//! Wall models and prescribed motions for Ressac.
//!
//! Wall models (scene `[wall] type = ...`), all made of the same wall particles:
//! - [`DynamicBoundary`]: dynamic boundary particles (Crespo, Gómez-Gesteira & Dalrymple
//!   2007): wall particles obey the continuity equation and the equation of state like fluid
//!   particles but do not move (or follow their body's motion); the pressure they build up
//!   as fluid approaches repels it.
//! - [`RepulsiveWall`]: wall particles exert a short-range repulsive force (Monaghan &
//!   Kajtar 2009) and take no part in the SPH sums.
//! - [`GeneralisedWall`]: generalised wall particles (Adami, Hu & Adams 2012): their
//!   pressure is extrapolated from the fluid, including the hydrostatic and wall-acceleration
//!   term, their density follows from the inverse EOS.
//!
//! Each has `free_slip` (no viscous stress between fluid and wall) and, for the generalised
//! wall, a no-slip velocity extrapolation.
//!
//! Motions (scene `[tank.motion] type = ...`):
//! - [`SumOfSines`]: `X(t) = Σ_k A_k sin(2π f_k t + φ_k)` inside a time window, zero outside
//!   (the sloshing law of case 1 is two terms).
//! - [`Tabulated`]: `X(t)` read from a CSV file (`t,x` or `t,x,y`).

use ressac_core::motion::Motion;
use ressac_core::neighbours::ParticleSet;
use ressac_core::wall::{WallForces, WallModel, WallPlugin, WallPrepare};
use ressac_core::{DVec2, DVec3, SceneError, Vector};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Forces the linker to keep this crate's plugin registrations.
pub fn link() {}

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

macro_rules! wall_plugin {
    ($type:ty, $name:literal) => {
        #[typetag::serde(name = $name)]
        impl WallPlugin for $type {
            fn build_2d(&self) -> Result<Box<dyn WallModel<DVec2>>, SceneError> {
                self.check()?;
                Ok(Box::new(self.clone()))
            }
            fn build_3d(&self) -> Result<Box<dyn WallModel<DVec3>>, SceneError> {
                self.check()?;
                Ok(Box::new(self.clone()))
            }
        }
    };
}

impl DynamicBoundary {
    fn check(&self) -> Result<(), SceneError> {
        Ok(())
    }
}
wall_plugin!(DynamicBoundary, "DynamicBoundary");

fn default_strength() -> f64 {
    0.02
}

/// Repulsive wall particles (Monaghan & Kajtar 2009, Comput. Phys. Commun. 180): a fluid
/// particle i feels from each wall particle b within the kernel support
/// `a_i = K · x_ib / r² · f(q)/f(0) · 2 m_b/(m_i + m_b)`, with `K = strength · c0²` and `f` the
/// kernel shape. Wall particles take no part in the SPH sums, so the fluid's kernel support
/// is truncated at the wall (a known pressure deficit of this model). With `free_slip =
/// false` a wall friction `−ν_w (v_i − v_b)` weighted by the same profile acts too.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RepulsiveWall {
    /// K / c0² (default 0.02 ≈ 2 g H / c0² for c0 = 10 √(g H)).
    #[serde(default = "default_strength")]
    pub strength: f64,
    /// No tangential friction.
    #[serde(default = "default_true")]
    pub free_slip: bool,
}

fn default_true() -> bool {
    true
}

impl RepulsiveWall {
    fn check(&self) -> Result<(), SceneError> {
        if !(self.strength.is_finite() && self.strength > 0.0) {
            return Err(SceneError::invalid(
                "wall.strength",
                self.strength,
                "must be positive",
            ));
        }
        Ok(())
    }
}
wall_plugin!(RepulsiveWall, "RepulsiveWall");

impl<V: Vector> WallModel<V> for RepulsiveWall {
    fn boundary_in_sums(&self) -> bool {
        false
    }
    fn wall_viscosity(&self) -> bool {
        false
    }
    fn add_forces(&self, c: &WallForces<V>, acceleration: &mut [V]) {
        let k = self.strength * c.sound_speed * c.sound_speed;
        let w0 = (c.kernel)(0.0);
        let r2_max = c.support_radius * c.support_radius;
        let floor2 = (0.1 * c.spacing) * (0.1 * c.spacing);
        // Friction rate chosen so that a layer at rest relaxes in about ten acoustic steps.
        let friction = if self.free_slip {
            0.0
        } else {
            c.sound_speed / c.spacing * 0.01
        };
        use rayon::prelude::*;
        acceleration[..c.fluid_count]
            .par_iter_mut()
            .enumerate()
            .with_min_len(512)
            .for_each(|(i, a)| {
                let x = c.position[i];
                let mut extra = V::ZERO;
                c.grid.for_each_neighbour(
                    x,
                    c.position,
                    r2_max,
                    ParticleSet::Boundary,
                    |b, d, r2| {
                        let r2 = r2.max(floor2);
                        let profile = (c.kernel)(r2.sqrt()) / w0;
                        let mass_ratio = 2.0 * c.mass[b] / (c.mass[i] + c.mass[b]);
                        extra += d * (k * profile * mass_ratio / r2);
                        if friction > 0.0 {
                            extra -= (c.velocity[i] - c.velocity[b]) * (friction * profile);
                        }
                    },
                );
                *a += extra;
            });
    }
}

/// Generalised wall particles (Adami, Hu & Adams 2012, J. Comput. Phys. 231, eq. 27):
/// `p_w = (Σ_f p_f W_wf + (g − a_w)·Σ_f ρ_f (x_w − x_f) W_wf) / Σ_f W_wf`, `ρ_w = ρ(p_w)`
/// from the inverse EOS, with `p_w` clamped at zero (a wall never pulls the fluid). The
/// continuity equation sees the wall's own velocity; no-slip walls
/// use the extrapolated velocity `v_w = 2 v_wall − Σ_f v_f W_wf / Σ_f W_wf` in the viscous
/// term only; free-slip walls have no viscous interaction. Wall particles without fluid
/// neighbours keep ρ0 and p = 0.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneralisedWall {
    /// No viscous stress between fluid and wall.
    #[serde(default)]
    pub free_slip: bool,
}

impl GeneralisedWall {
    fn check(&self) -> Result<(), SceneError> {
        Ok(())
    }
}
wall_plugin!(GeneralisedWall, "GeneralisedWall");

impl<V: Vector> WallModel<V> for GeneralisedWall {
    fn wall_viscosity(&self) -> bool {
        !self.free_slip
    }
    fn needs_viscous_velocity(&self) -> bool {
        true
    }
    fn prepare(&self, c: &mut WallPrepare<V>) {
        use rayon::prelude::*;
        let nf = c.fluid_count;
        let rho0 = c.eos.density(0.0);
        let r2_max = c.support_radius * c.support_radius;
        let (fluid_velocity, wall_velocity) = c.velocity.split_at_mut(nf);
        let (fluid_density, wall_density) = c.density.split_at_mut(nf);
        let (fluid_pressure, wall_pressure) = c.pressure.split_at_mut(nf);
        let viscous: &mut [V] = c.viscous_velocity;
        let (fluid_velocity, fluid_density, fluid_pressure) =
            (&*fluid_velocity, &*fluid_density, &*fluid_pressure);
        let (grid, position, kernel, eos, body) = (c.grid, c.position, c.kernel, c.eos, c.body);
        let (tank_velocity, tank_acceleration, g) =
            (c.tank_velocity, c.tank_acceleration, c.body_acceleration);
        let free_slip = self.free_slip;
        wall_velocity
            .par_iter_mut()
            .zip(wall_density.par_iter_mut())
            .zip(wall_pressure.par_iter_mut())
            .zip(viscous.par_iter_mut())
            .enumerate()
            .with_min_len(512)
            .for_each(|(k, (((v, rho), p), viscous_v))| {
                let b = nf + k;
                let (own_velocity, own_acceleration) = if body[b] == 0 {
                    (tank_velocity, tank_acceleration)
                } else {
                    (V::ZERO, V::ZERO)
                };
                let x = position[b];
                let (mut sum_w, mut sum_p, mut hydro, mut sum_v) = (0.0, 0.0, 0.0, V::ZERO);
                let effective = g - own_acceleration;
                grid.for_each_neighbour(x, position, r2_max, ParticleSet::Fluid, |j, d, r2| {
                    let w = kernel(r2.sqrt());
                    sum_w += w;
                    sum_p += fluid_pressure[j] * w;
                    // (g − a_w)·ρ_f (x_w − x_f) W
                    hydro += effective.dot(d) * fluid_density[j] * w;
                    sum_v += fluid_velocity[j] * w;
                });
                *v = own_velocity;
                if sum_w > 0.0 {
                    // Clamped at zero: a wall never pulls the fluid (free-surface flows; a
                    // pressure below −B would also leave the inverse Tait law undefined).
                    *p = ((sum_p + hydro) / sum_w).max(0.0);
                    *rho = eos.density(*p);
                    *viscous_v = if free_slip {
                        own_velocity
                    } else {
                        own_velocity * 2.0 - sum_v * (1.0 / sum_w)
                    };
                } else {
                    *p = 0.0;
                    *rho = rho0;
                    *viscous_v = own_velocity;
                }
            });
    }
}

/// One sinusoid of a [`SumOfSines`].
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Sinusoid {
    /// Amplitude, m.
    pub amplitude: f64,
    /// Frequency, Hz.
    pub frequency: f64,
    /// Phase, rad.
    #[serde(default)]
    pub phase: f64,
}

/// `X(t) = Σ_k A_k sin(2π f_k t + φ_k)` along `axis` for `start ≤ t ≤ end`, zero outside.
/// Case 1 (Corrigan 1994): `A (sin 2π f1 t − sin 2π f2 t)`, A = 7.5 mm, f1 = 1.598 Hz,
/// f2 = 1.307 Hz, 0 ≤ t ≤ 3.43 s.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SumOfSines {
    /// The terms.
    pub terms: Vec<Sinusoid>,
    /// Axis of the motion (0 = x).
    #[serde(default)]
    pub axis: usize,
    /// Start of the window, s.
    #[serde(default)]
    pub start: f64,
    /// End of the window, s.
    pub end: f64,
}

impl SumOfSines {
    fn along(&self, value: f64) -> [f64; 3] {
        let mut v = [0.0; 3];
        v[self.axis.min(2)] = value;
        v
    }
    fn active(&self, t: f64) -> bool {
        t >= self.start && t <= self.end
    }
    fn sum(&self, t: f64, derivative: u32) -> f64 {
        if !self.active(t) {
            return 0.0;
        }
        self.terms
            .iter()
            .map(|s| {
                let w = 2.0 * PI * s.frequency;
                let arg = w * (t - self.start) + s.phase;
                let base = match derivative % 4 {
                    0 => arg.sin(),
                    1 => arg.cos(),
                    2 => -arg.sin(),
                    _ => -arg.cos(),
                };
                s.amplitude * w.powi(derivative as i32) * base
            })
            .sum()
    }
}

#[typetag::serde(name = "SumOfSines")]
impl Motion for SumOfSines {
    fn displacement(&self, t: f64) -> [f64; 3] {
        self.along(self.sum(t, 0))
    }
    fn velocity(&self, t: f64) -> [f64; 3] {
        self.along(self.sum(t, 1))
    }
    fn acceleration(&self, t: f64) -> [f64; 3] {
        self.along(self.sum(t, 2))
    }
}

/// A displacement `X(t)` tabulated in a CSV file with a header and columns `t,x` (or
/// `t,x,y`), interpolated linearly; velocity and acceleration by central differences of the
/// table. Zero before the first and after the last row's values are held.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(try_from = "TabulatedFile", into = "TabulatedFile")]
pub struct Tabulated {
    file: String,
    times: Vec<f64>,
    values: Vec<[f64; 3]>,
}

/// The scene form of [`Tabulated`]: the path of its CSV file.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TabulatedFile {
    /// CSV path (relative to the working directory).
    pub file: String,
}

impl From<Tabulated> for TabulatedFile {
    fn from(t: Tabulated) -> Self {
        TabulatedFile { file: t.file }
    }
}

impl TryFrom<TabulatedFile> for Tabulated {
    type Error = String;
    fn try_from(spec: TabulatedFile) -> Result<Self, String> {
        let text = std::fs::read_to_string(&spec.file)
            .map_err(|e| format!("tank.motion.file = \"{}\": {e}", spec.file))?;
        let mut times = Vec::new();
        let mut values = Vec::new();
        for (n, line) in text.lines().enumerate().skip(1) {
            if line.trim().is_empty() || line.starts_with('#') {
                continue;
            }
            let fields: Result<Vec<f64>, _> =
                line.split(',').map(|f| f.trim().parse::<f64>()).collect();
            let fields = fields.map_err(|_| {
                format!(
                    "tank.motion.file = \"{}\" line {}: not numbers: {line}",
                    spec.file,
                    n + 1
                )
            })?;
            if fields.len() < 2 || fields.iter().any(|v| !v.is_finite()) {
                return Err(format!(
                    "tank.motion.file = \"{}\" line {}: need t,x[,y] finite values",
                    spec.file,
                    n + 1
                ));
            }
            if let Some(&last) = times.last() {
                if fields[0] <= last {
                    return Err(format!(
                        "tank.motion.file = \"{}\" line {}: times must increase",
                        spec.file,
                        n + 1
                    ));
                }
            }
            times.push(fields[0]);
            let mut v = [0.0; 3];
            for (axis, value) in fields[1..].iter().take(3).enumerate() {
                v[axis] = *value;
            }
            values.push(v);
        }
        if times.len() < 3 {
            return Err(format!(
                "tank.motion.file = \"{}\": needs at least 3 rows",
                spec.file
            ));
        }
        Ok(Tabulated {
            file: spec.file,
            times,
            values,
        })
    }
}

impl Tabulated {
    fn interpolate(&self, t: f64, series: impl Fn(usize) -> [f64; 3]) -> [f64; 3] {
        let n = self.times.len();
        if t <= self.times[0] {
            return series(0);
        }
        if t >= self.times[n - 1] {
            return series(n - 1);
        }
        let k = self.times.partition_point(|&x| x <= t) - 1;
        let s = (t - self.times[k]) / (self.times[k + 1] - self.times[k]);
        let (a, b) = (series(k), series(k + 1));
        std::array::from_fn(|i| a[i] + s * (b[i] - a[i]))
    }
    fn derivative(&self, k: usize, of: &dyn Fn(usize) -> [f64; 3]) -> [f64; 3] {
        let n = self.times.len();
        let (lo, hi) = (k.saturating_sub(1), (k + 1).min(n - 1));
        let dt = self.times[hi] - self.times[lo];
        let (a, b) = (of(lo), of(hi));
        std::array::from_fn(|i| (b[i] - a[i]) / dt)
    }
}

#[typetag::serde(name = "Tabulated")]
impl Motion for Tabulated {
    fn displacement(&self, t: f64) -> [f64; 3] {
        self.interpolate(t, |k| self.values[k])
    }
    fn velocity(&self, t: f64) -> [f64; 3] {
        let x = |k: usize| self.values[k];
        self.interpolate(t, |k| self.derivative(k, &x))
    }
    fn acceleration(&self, t: f64) -> [f64; 3] {
        let x = |k: usize| self.values[k];
        let v = |k: usize| self.derivative(k, &x);
        self.interpolate(t, |k| self.derivative(k, &v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sloshing() -> SumOfSines {
        SumOfSines {
            terms: vec![
                Sinusoid {
                    amplitude: 7.5e-3,
                    frequency: 1.598,
                    phase: 0.0,
                },
                Sinusoid {
                    amplitude: -7.5e-3,
                    frequency: 1.307,
                    phase: 0.0,
                },
            ],
            axis: 0,
            start: 0.0,
            end: 3.43,
        }
    }

    #[test]
    fn sloshing_law_has_the_documented_jump_and_peak() {
        let m = sloshing();
        assert_eq!(m.displacement(0.0)[0], 0.0);
        // X'(0+) = 2πA (f1 − f2) ≈ 0.0137 m/s
        let v0 = m.velocity(1e-12)[0];
        assert!(
            (v0 - 2.0 * PI * 7.5e-3 * (1.598 - 1.307)).abs() < 1e-9,
            "{v0}"
        );
        let peak = (0..3430)
            .map(|k| m.displacement(k as f64 * 1e-3)[0].abs())
            .fold(0.0, f64::max);
        assert!((peak - 0.015).abs() < 1e-3, "peak {peak}");
        assert_eq!(m.displacement(3.5)[0], 0.0);
        // derivatives consistent with finite differences
        let (t, e) = (1.1, 1e-5);
        let fd_v = (m.displacement(t + e)[0] - m.displacement(t - e)[0]) / (2.0 * e);
        let fd_a = (m.velocity(t + e)[0] - m.velocity(t - e)[0]) / (2.0 * e);
        assert!((fd_v - m.velocity(t)[0]).abs() < 1e-7);
        assert!((fd_a - m.acceleration(t)[0]).abs() < 1e-6);
    }

    #[test]
    fn tabulated_motion_reproduces_a_sampled_sine() {
        let path = std::env::temp_dir().join(format!("ressac-tab-{}.csv", std::process::id()));
        let mut text = String::from("t,x\n");
        for k in 0..=2000 {
            let t = k as f64 * 1e-3;
            text.push_str(&format!("{t},{}\n", 0.01 * (2.0 * PI * t).sin()));
        }
        std::fs::write(&path, text).unwrap();
        let m: Tabulated = TabulatedFile {
            file: path.display().to_string(),
        }
        .try_into()
        .unwrap();
        let t = 0.3217;
        assert!((m.displacement(t)[0] - 0.01 * (2.0 * PI * t).sin()).abs() < 1e-6);
        assert!((m.velocity(t)[0] - 0.02 * PI * (2.0 * PI * t).cos()).abs() < 1e-4);
        assert!((m.acceleration(t)[0] + 0.04 * PI * PI * (2.0 * PI * t).sin()).abs() < 1e-2);
        let missing: Result<Tabulated, _> = TabulatedFile {
            file: "/nonexistent.csv".into(),
        }
        .try_into();
        assert!(missing.unwrap_err().contains("/nonexistent.csv"));
        std::fs::remove_file(&path).unwrap();
    }
}
