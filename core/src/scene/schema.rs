//! The sections of a scene file (`[physics]`, `[resolution]`, `[tank]`, `[[fluid]]`,
//! `[run]`, `[output]`), each with its defaults and the checks of its values beside it.

use crate::error::{check_non_negative, check_positive, check_vector, SceneError};
use crate::motion::Motion;
use crate::simulation::MotionFrame;
use serde::{Deserialize, Serialize};

/// Physical constants.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// Gravity vector, m/s² (one component per dimension), along the last axis and pointing
    /// down: `[0, -g]` in 2D, `[0, 0, -g]` in 3D (the vertical is the last axis).
    pub gravity: Vec<f64>,
    /// Rest density of the fluid ρ0, kg/m³.
    pub density: f64,
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
    /// Reference sound speed c0 in m/s; if absent, `sound_speed_factor · sqrt(g H)` with H
    /// the tallest water block.
    #[serde(default)]
    pub sound_speed: Option<f64>,
    /// Factor of `sqrt(g H)` giving c0 when `sound_speed` is absent (default 10: density
    /// varies by about 1 %).
    #[serde(default = "default_sound_speed_factor")]
    pub sound_speed_factor: f64,
}
fn default_sound_speed_factor() -> f64 {
    10.0
}

/// Particle spacing and smoothing length.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Resolution {
    /// Initial particle spacing dx, m.
    pub spacing: f64,
    /// h / dx (default 1.3).
    #[serde(default = "default_smoothing_ratio")]
    pub smoothing_ratio: f64,
    /// Layers of wall particles; default: enough to fill the kernel support.
    #[serde(default)]
    pub wall_layers: Option<usize>,
}
/// Most layers of wall particles a scene may ask for.
pub const MAX_WALL_LAYERS: usize = 32;

fn default_smoothing_ratio() -> f64 {
    1.3
}

/// The tank: an open or closed box with its bottom-left corner at the origin.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tank {
    /// Inner size in axis order, m. The last axis is the vertical (gravity points along it):
    /// (length, height) in 2D, (length, width, height) in 3D.
    pub size: Vec<f64>,
    /// Whether the tank has a roof.
    #[serde(default)]
    pub roof: bool,
    /// Prescribed motion of the tank.
    #[serde(default)]
    pub motion: Option<Box<dyn Motion>>,
    /// How the motion enters: `"moving_walls"` or `"tank_frame"`.
    #[serde(default)]
    pub frame: MotionFrame,
}

/// An axis-aligned box.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Block {
    /// Lower corner, m.
    pub min: Vec<f64>,
    /// Upper corner, m.
    pub max: Vec<f64>,
}

/// Run control.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunControl {
    /// End time, s.
    pub end_time: f64,
    /// CFL number (default 0.2).
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Gauge interval, s (default 0.01).
    #[serde(default = "default_gauge_interval")]
    pub gauge_interval: f64,
    /// Worker threads (default: all cores).
    #[serde(default)]
    pub threads: Option<usize>,
    /// Whether idle worker threads poll for work instead of sleeping between the parallel
    /// regions of a step (default true; see [`crate::parallel`]). Turn it off on a machine
    /// shared with other jobs.
    #[serde(default = "default_busy_workers")]
    pub busy_workers: bool,
    /// A fixed time step, s, instead of the adaptive one.
    #[serde(default)]
    pub fixed_time_step: Option<f64>,
    /// Watchdog density band as a fraction of ρ0 (default 0.3).
    #[serde(default = "default_density_band")]
    pub density_band: f64,
    /// Keep the fluid inside the tank's walls and out of the obstacles whatever the wall
    /// model does (default true): after every step a fluid particle past a wall's face is
    /// mirrored back across it and loses its velocity into the wall. Each correction is
    /// counted (`diagnostics.wall_guard` of summary.json), so a wall model that lets fluid
    /// through shows; `false` leaves the wall model alone (the particle then counts as
    /// outside the tank).
    #[serde(default = "default_wall_guard")]
    pub wall_guard: bool,
    /// Simulated time between two checkpoints of the run's whole state, s, from which
    /// `ressac run --restart` continues it (0 or absent: none; see [`crate::checkpoint`]).
    #[serde(default)]
    pub checkpoint_interval: f64,
    /// How the interaction pass visits the fluid pairs: `"Auto"` (default: the faster one
    /// for the dimension), `"HalfStencil"` (each pair once, both particles get their share)
    /// or `"Gather"` (each particle sums over all its neighbours). The results differ only
    /// by rounding ([`crate::force::PairTraversal`]).
    #[serde(default)]
    pub pair_traversal: crate::force::PairTraversal,
    /// The precision of the fluid–fluid pair arithmetic: `"F64"` (default) or `"F32"`
    /// (eight pairs per register; the state, the walls and every particle's sums stay
    /// `f64`, [`crate::single_precision`]). `"F32"` needs the half-stencil sweep and a
    /// single-phase scene.
    #[serde(default)]
    pub pair_precision: crate::single_precision::PairPrecision,
    /// Cells of the neighbour grid per kernel support radius, along each axis (1 to 3;
    /// absent: the faster one for the dimension, 1 in 2D and 2 in 3D, docs/performance.md):
    /// a particle's candidates are the particles of the `(2 n + 1)^d` cells around its own.
    /// Finer cells hold fewer candidates outside the support for more, shorter rows of
    /// cells to visit and `n^d` times the cells to sort into
    /// ([`crate::neighbours::CellGrid::with_reach`]); the pairs found are the same, the
    /// results differ only by the order of the additions.
    #[serde(default)]
    pub cells_per_support: Option<usize>,
    /// A damped run of this many seconds before t = 0 that lets the initial lattice settle
    /// into the discrete balance of the scheme (0 or absent: none). The fluid's velocities
    /// decay with the time constant `run.relaxation_time / 8` during it
    /// ([`crate::simulation::Simulation::relax`]); then they are set to zero and the run
    /// starts at t = 0 from the relaxed positions and densities. For states at rest (a tank
    /// of still water or of air over water): the initial lattice's pressure waves are
    /// otherwise the largest speeds of such a run. Refused with a tank motion that moves
    /// ([`crate::motion::Motion::is_at_rest`]).
    #[serde(default)]
    pub relaxation_time: f64,
}
fn default_wall_guard() -> bool {
    true
}
fn default_cfl() -> f64 {
    0.2
}
fn default_gauge_interval() -> f64 {
    0.01
}
fn default_density_band() -> f64 {
    0.3
}
fn default_busy_workers() -> bool {
    true
}

/// Output files.
#[derive(Clone, Debug, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Interval of VTK particle files, s (0 or absent: none).
    #[serde(default)]
    pub vtk_interval: f64,
    /// Particle fields in the VTK files: any of `velocity`, `pressure`, `density`, `mass`,
    /// `acceleration`, `id`, `body`, `phase` (0 water, 1 air, −1 walls; always written in a
    /// two-phase scene).
    #[serde(default)]
    pub fields: Vec<String>,
    /// Whether wall particles are written to the VTK files too.
    #[serde(default)]
    pub include_walls: bool,
    /// Times of the free-surface profiles `surface_<t>.csv`, s.
    #[serde(default)]
    pub surface_times: Vec<f64>,
    /// Also write the fluid particles' positions at each surface time, as `fluid_<t>.csv`
    /// (`x,y,pressure` in 2D, `x,y,z,pressure` in 3D; each particle stands for a cell of
    /// the particle spacing), for wet-region
    /// comparisons with other runs.
    #[serde(default)]
    pub fluid_snapshots: bool,
    /// Precision of the reals (points and fields) in the VTK files: `"f32"` (the default,
    /// what ParaView renders in) or `"f64"` (for post-processing that needs every digit).
    #[serde(default)]
    pub precision: VtkPrecision,
}

/// Precision of the reals of the VTK files.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum VtkPrecision {
    /// 32-bit floats (7 significant digits).
    #[default]
    F32,
    /// 64-bit floats.
    F64,
}

/// The VTK fields a scene may ask for.
pub const VTK_FIELDS: [&str; 8] = [
    "velocity",
    "pressure",
    "density",
    "mass",
    "acceleration",
    "id",
    "body",
    "phase",
];

impl Physics {
    /// Checks the constants for a scene of dimension `d`.
    pub fn validate(&self, d: usize) -> Result<(), SceneError> {
        check_vector("physics.gravity", &self.gravity, d)?;
        check_positive("physics.density", self.density)?;
        check_non_negative("physics.kinematic_viscosity", self.kinematic_viscosity)?;
        if let Some(c) = self.sound_speed {
            check_positive("physics.sound_speed", c)?;
        }
        check_positive("physics.sound_speed_factor", self.sound_speed_factor)?;
        // Weak compressibility needs c0 well above the flow speed (about sqrt(2 g H)); a
        // factor below 1 is a supersonic flow, one above 1000 only shrinks the time step.
        if !(1.0..=1000.0).contains(&self.sound_speed_factor) {
            return Err(SceneError::invalid(
                "physics.sound_speed_factor",
                self.sound_speed_factor,
                "must be in [1, 1000] (10 gives density variations of about 1 %)",
            ));
        }
        let g = self.gravity_magnitude();
        // The vertical is the last axis: the hydrostatic initial state, the wall layers
        // left out above an open top and every height gauge measure along it. A gravity
        // with a horizontal component (a tilted tank) would start the water out of
        // equilibrium and read heights along the wrong axis, so it is refused; a tank under
        // a horizontal acceleration is a `tank.motion` in the tank frame instead.
        let (vertical, horizontal) = self.gravity.split_last().expect("d components");
        if horizontal.iter().any(|&c| c.abs() > 1e-9 * g) || *vertical > 0.0 {
            let form = if d == 2 { "[0, -g]" } else { "[0, 0, -g]" };
            return Err(SceneError::invalid(
                "physics.gravity",
                format!("{:?}", self.gravity),
                format!(
                    "must point down the last axis, the vertical ({form}); a horizontal acceleration is a tank.motion with frame = \"tank_frame\""
                ),
            ));
        }
        if g > 1000.0 {
            return Err(SceneError::invalid(
                "physics.gravity",
                format!("{:?}", self.gravity),
                "more than 1000 m/s² (about 100 g)",
            ));
        }
        Ok(())
    }

    /// |g|.
    pub fn gravity_magnitude(&self) -> f64 {
        self.gravity.iter().map(|g| g * g).sum::<f64>().sqrt()
    }
}

impl Resolution {
    /// Checks dx, h/dx and the wall layers.
    pub fn validate(&self) -> Result<(), SceneError> {
        check_positive("resolution.spacing", self.spacing)?;
        check_positive("resolution.smoothing_ratio", self.smoothing_ratio)?;
        // Below h = dx a particle has fewer than about 12 neighbours in 2D (support 2h):
        // the sums of SPH are then no approximation of the integrals they stand for.
        if !(1.0..=4.0).contains(&self.smoothing_ratio) {
            return Err(SceneError::invalid(
                "resolution.smoothing_ratio",
                self.smoothing_ratio,
                "h/dx must be in [1, 4] (1.2 to 2 is usual)",
            ));
        }
        if let Some(layers) = self.wall_layers {
            if !(1..=MAX_WALL_LAYERS).contains(&layers) {
                return Err(SceneError::invalid(
                    "resolution.wall_layers",
                    layers,
                    format!("must be 1 to {MAX_WALL_LAYERS} (a kernel support of 3h at h = 4 dx needs 12)"),
                ));
            }
        }
        Ok(())
    }
}

impl Tank {
    /// Checks the size for dimension `d` against the spacing `dx`.
    pub fn validate(&self, d: usize, dx: f64) -> Result<(), SceneError> {
        check_vector("tank.size", &self.size, d)?;
        for (axis, &s) in self.size.iter().enumerate() {
            check_positive(&format!("tank.size[{axis}]"), s)?;
        }
        let smallest = self.size.iter().cloned().fold(f64::INFINITY, f64::min);
        if smallest / dx < 4.0 {
            return Err(SceneError::invalid(
                "resolution.spacing",
                dx,
                format!("fewer than 4 particles across the tank ({smallest} m)"),
            ));
        }
        Ok(())
    }
}

impl Block {
    /// Checks entry `k` of the `kind` array (`fluid`, `obstacles`): corners of `d`
    /// components, a positive extent on every axis, inside the tank `tank_size`.
    pub fn validate(&self, kind: &str, k: usize, tank_size: &[f64]) -> Result<(), SceneError> {
        let d = tank_size.len();
        check_vector(&format!("{kind}[{k}].min"), &self.min, d)?;
        check_vector(&format!("{kind}[{k}].max"), &self.max, d)?;
        for axis in 0..d {
            if self.max[axis] <= self.min[axis] {
                return Err(SceneError::invalid(
                    format!("{kind}[{k}].max"),
                    format!("{:?}", self.max),
                    format!("must exceed min {:?} on axis {axis}", self.min),
                ));
            }
            let tol = 1e-9 * tank_size[axis];
            if self.min[axis] < -tol || self.max[axis] > tank_size[axis] + tol {
                return Err(SceneError::invalid(
                    format!("{kind}[{k}]"),
                    format!("min {:?} max {:?}", self.min, self.max),
                    format!("lies outside the tank [0, {tank_size:?}]"),
                ));
            }
        }
        Ok(())
    }

    /// Whether coordinate `c` lies within the box's extent on axis `a` (faces included).
    pub fn contains(&self, a: usize, c: f64) -> bool {
        self.min[a] <= c && c <= self.max[a]
    }

    /// The smallest extent over the axes, m.
    pub fn thinnest(&self) -> f64 {
        self.min
            .iter()
            .zip(&self.max)
            .map(|(a, b)| b - a)
            .fold(f64::INFINITY, f64::min)
    }
}

impl RunControl {
    /// Checks the run control.
    pub fn validate(&self) -> Result<(), SceneError> {
        check_positive("run.end_time", self.end_time)?;
        // Below 0.01 a run takes a hundred times the steps it needs.
        if !(self.cfl >= 0.01 && self.cfl <= 1.0) {
            return Err(SceneError::invalid(
                "run.cfl",
                self.cfl,
                "must be in [0.01, 1]",
            ));
        }
        check_positive("run.gauge_interval", self.gauge_interval)?;
        check_positive("run.density_band", self.density_band)?;
        if !(self.relaxation_time.is_finite() && self.relaxation_time >= 0.0) {
            return Err(SceneError::invalid(
                "run.relaxation_time",
                self.relaxation_time,
                "must be zero (no relaxation) or a positive time in s",
            ));
        }
        if !(self.checkpoint_interval.is_finite() && self.checkpoint_interval >= 0.0) {
            return Err(SceneError::invalid(
                "run.checkpoint_interval",
                self.checkpoint_interval,
                "must be zero (no checkpoints) or a positive time in s",
            ));
        }
        if let Some(dt) = self.fixed_time_step {
            check_positive("run.fixed_time_step", dt)?;
            if dt > 0.1 * self.end_time {
                return Err(SceneError::invalid(
                    "run.fixed_time_step",
                    dt,
                    format!("larger than a tenth of run.end_time = {}", self.end_time),
                ));
            }
        }
        if let Some(n) = self.cells_per_support {
            if !(1..=crate::neighbours::MAX_REACH).contains(&n) {
                return Err(SceneError::invalid(
                    "run.cells_per_support",
                    n,
                    format!("must be 1 to {}", crate::neighbours::MAX_REACH),
                ));
            }
        }
        if let Some(t) = self.threads {
            if t == 0 || t > 1024 {
                return Err(SceneError::invalid(
                    "run.threads",
                    t,
                    "must be between 1 and 1024",
                ));
            }
        }
        Ok(())
    }
}

impl OutputSpec {
    /// Checks the output intervals, fields and times.
    pub fn validate(&self) -> Result<(), SceneError> {
        if !(self.vtk_interval.is_finite() && self.vtk_interval >= 0.0) {
            return Err(SceneError::invalid(
                "output.vtk_interval",
                self.vtk_interval,
                "must be zero (no VTK) or positive",
            ));
        }
        for f in &self.fields {
            if !VTK_FIELDS.contains(&f.as_str()) {
                return Err(SceneError::invalid(
                    "output.fields",
                    f,
                    format!("unknown field; known: {}", VTK_FIELDS.join(", ")),
                ));
            }
        }
        for &t in &self.surface_times {
            // Times after run.end_time are skipped (a shortened run keeps its scene file).
            if !(t.is_finite() && t >= 0.0) {
                return Err(SceneError::invalid(
                    "output.surface_times",
                    t,
                    "must be a time ≥ 0",
                ));
            }
        }
        Ok(())
    }
}

/// A second phase, air, filling the tank's free space with particles (`[air]`; two-phase
/// SPH after Colagrossi & Landrini 2003, see [`crate::two_phase`]). The tank must have a
/// roof; air particles take every site of a lattice fitted to the tank that is not inside a
/// water block or an obstacle, with the hydrostatic pressure of the air column above them.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Air {
    /// Rest density of the air, kg/m³ (default 1.2).
    #[serde(default = "default_air_density")]
    pub density: f64,
    /// The air's equation of state, calibrated with the air's density and sound speed
    /// (`[air.eos] type = "Tait"`, `gamma = 1.4` for an adiabatic gas).
    pub eos: Box<dyn crate::eos::EquationOfState>,
    /// Reference sound speed of the air, m/s. Default: the water's c0 times
    /// `sqrt(ρ_water / ρ_air)`, so that both phases have the same bulk modulus ρ c² and the
    /// air is compressed no more than the water by the same pressure (about 29 c0 for air
    /// and water: the time step is that much shorter).
    #[serde(default)]
    pub sound_speed: Option<f64>,
    /// The background pressure X added to both phases' laws, Pa. Default: ρ_water g H with
    /// H the tallest water block (one hydrostatic head), which keeps the pressure positive
    /// in the tensions of a breaking flow. Gauges report p − X.
    #[serde(default)]
    pub background_pressure: Option<f64>,
    /// The air lattice's spacing over the water's (`resolution.spacing`), from 1 (the
    /// default) to 2. The air is then fewer, heavier particles (each the volume of the
    /// coarser lattice's cell) evaluated with the water's kernel and h, so a tank mostly of
    /// air costs less per step; the water is resolved as before.
    #[serde(default = "default_air_spacing_factor")]
    pub spacing_factor: f64,
}
fn default_air_density() -> f64 {
    1.2
}
fn default_air_spacing_factor() -> f64 {
    1.0
}
/// Coarsest air lattice, in water spacings: at h = 2 dx it leaves the air about 12
/// neighbours in 2D.
pub const MAX_AIR_SPACING_FACTOR: f64 = 2.0;

impl Air {
    /// Checks the values that do not depend on the rest of the scene.
    pub fn validate(&self, water_density: f64) -> Result<(), SceneError> {
        check_positive("air.density", self.density)?;
        if self.density >= water_density {
            return Err(SceneError::invalid(
                "air.density",
                self.density,
                format!(
                    "the air must be lighter than the water (physics.density = {water_density})"
                ),
            ));
        }
        if let Some(c) = self.sound_speed {
            check_positive("air.sound_speed", c)?;
        }
        if let Some(x) = self.background_pressure {
            check_non_negative("air.background_pressure", x)?;
        }
        if !(1.0..=MAX_AIR_SPACING_FACTOR).contains(&self.spacing_factor) {
            return Err(SceneError::invalid(
                "air.spacing_factor",
                self.spacing_factor,
                format!("the air's lattice spacing over the water's must be from 1 to {MAX_AIR_SPACING_FACTOR}"),
            ));
        }
        Ok(())
    }
}
