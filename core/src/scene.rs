//! Scene files: the description of a case (TOML), its validation, and the construction of a
//! [`Simulation`] from it.
//!
//! A scene names its geometry (tank, water blocks, obstacles), physical constants, plugin
//! choices with their parameters, run control, gauges and outputs. Values can be overridden
//! from the command line with `key=value` (dotted keys, TOML values). Every check runs before
//! any computation and reports the field and the value.

use crate::eos::{EosReference, EquationOfState};
use crate::error::SceneError;
use crate::force::ForceSpec;
use crate::gauges::GaugePlugin;
use crate::integrator::Integrator;
use crate::motion::Motion;
use crate::neighbours::CellGrid;
use crate::pair_terms::{DiffusionChoice, ViscosityChoice};
use crate::particles::{Particles, FLUID_BODY};
use crate::plugin::KernelPlugin;
use crate::simulation::{DensityFilter, MotionFrame, SimParameters, Simulation, SphSystem};
use crate::vector::Vector;
use crate::wall::WallPlugin;
use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

/// A complete scene.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Name of the scene (used in summaries).
    pub name: String,
    /// Solver: `"sph"` (the default) for this scene type.
    #[serde(default = "default_method")]
    pub method: String,
    /// Which reference case this scene is, for error computation: `"sloshing"`,
    /// `"dam_break"`, `"obstacle"`, or absent.
    #[serde(default)]
    pub case: Option<String>,
    /// Space dimension, 2 or 3.
    #[serde(default = "default_dimension")]
    pub dimension: usize,
    /// Physical constants.
    pub physics: Physics,
    /// Particle spacing and smoothing length.
    pub resolution: Resolution,
    /// The tank.
    pub tank: Tank,
    /// Water blocks (boxes filled with fluid particles at rest, hydrostatic pressure).
    pub fluid: Vec<Block>,
    /// Rigid obstacles (boxes filled with boundary particles).
    #[serde(default)]
    pub obstacles: Vec<Block>,
    /// Smoothing kernel.
    pub kernel: Box<dyn KernelPlugin>,
    /// Equation of state.
    pub eos: Box<dyn EquationOfState>,
    /// Time integrator.
    pub integrator: Box<dyn Integrator>,
    /// Wall model.
    pub wall: Box<dyn WallPlugin>,
    /// Viscosity term.
    pub viscosity: ViscosityChoice,
    /// Density diffusion term.
    pub density_diffusion: DiffusionChoice,
    /// Optional periodic density re-initialisation.
    #[serde(default)]
    pub density_filter: Option<DensityFilter>,
    /// Optional particle shifting.
    #[serde(default)]
    pub particle_shifting: Option<crate::simulation::ParticleShifting>,
    /// User pair passes run after the fused interaction pass.
    #[serde(default)]
    pub pair_passes: Vec<Box<dyn crate::force::PairPassPlugin>>,
    /// Run control.
    pub run: RunControl,
    /// Gauges, one column each in `gauges.csv`.
    #[serde(default)]
    pub gauges: Vec<Box<dyn GaugePlugin>>,
    /// Output files.
    #[serde(default)]
    pub output: OutputSpec,
}

fn default_method() -> String {
    "sph".into()
}
fn default_dimension() -> usize {
    2
}

/// Physical constants.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// Gravity vector, m/s² (one component per dimension).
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
fn default_smoothing_ratio() -> f64 {
    1.3
}

/// The tank: an open or closed box with its bottom-left corner at the origin.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tank {
    /// Inner size (width, height) in 2D or (width, height, depth)... in axis order, m.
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
    /// `acceleration`, `id`, `body`.
    #[serde(default)]
    pub fields: Vec<String>,
    /// Whether wall particles are written to the VTK files too.
    #[serde(default)]
    pub include_walls: bool,
    /// Times of the free-surface profiles `surface_<t>.csv`, s.
    #[serde(default)]
    pub surface_times: Vec<f64>,
    /// Also write the fluid particles' positions at each surface time, as `fluid_<t>.csv`
    /// (`x,y`; each particle stands for a square of the particle spacing), for wet-region
    /// comparisons with other runs.
    #[serde(default)]
    pub fluid_snapshots: bool,
}

/// The VTK fields a scene may ask for.
pub const VTK_FIELDS: [&str; 7] = [
    "velocity",
    "pressure",
    "density",
    "mass",
    "acceleration",
    "id",
    "body",
];

/// Sets `key` (dotted path) to `raw` (a TOML value; bare words are taken as strings) in a
/// parsed scene document.
pub fn apply_override(document: &mut toml::Value, assignment: &str) -> Result<(), SceneError> {
    let (key, raw) = assignment.split_once('=').ok_or_else(|| {
        SceneError::invalid(
            "--set",
            assignment,
            "expected key=value, e.g. resolution.spacing=0.005",
        )
    })?;
    let key = key.trim();
    let raw = raw.trim();
    if key.is_empty() {
        return Err(SceneError::invalid("--set", assignment, "empty key"));
    }
    let value: toml::Value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
        Ok(mut table) => table.remove("v").expect("parsed key"),
        Err(_) => toml::Value::String(raw.to_string()),
    };
    let mut node = document;
    let parts: Vec<&str> = key.split('.').collect();
    for (k, part) in parts.iter().enumerate() {
        let last = k + 1 == parts.len();
        node = match node {
            toml::Value::Table(table) => {
                if last {
                    table.insert(part.to_string(), value);
                    return Ok(());
                }
                table
                    .entry(part.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            }
            toml::Value::Array(items) => {
                let index: usize = part.parse().map_err(|_| {
                    SceneError::invalid(format!("--set {key}"), part, "expected an array index")
                })?;
                let len = items.len();
                let item = items.get_mut(index).ok_or_else(|| {
                    SceneError::invalid(
                        format!("--set {key}"),
                        index,
                        format!("array has {len} entries"),
                    )
                })?;
                if last {
                    *item = value;
                    return Ok(());
                }
                item
            }
            _ => {
                return Err(SceneError::invalid(
                    format!("--set {key}"),
                    part,
                    "this key is not a table",
                ))
            }
        };
    }
    Ok(())
}

/// Parses a scene document (TOML text) with overrides, without validating it.
pub fn parse_document(text: &str, overrides: &[String]) -> Result<toml::Value, SceneError> {
    let mut document: toml::Value = toml::from_str::<toml::Table>(text)
        .map(toml::Value::Table)
        .map_err(|e| SceneError::Parse(one_line(&e.to_string())))?;
    for assignment in overrides {
        apply_override(&mut document, assignment)?;
    }
    Ok(document)
}

/// Collapses a multi-line parser message into one line.
pub fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| {
            !l.is_empty() && !l.starts_with('|') && !l.chars().all(|c| c == '^' || c == ' ')
        })
        .collect::<Vec<_>>()
        .join(" ")
}

impl Scene {
    /// Parses and validates a scene from TOML text with `key=value` overrides.
    pub fn from_toml(text: &str, overrides: &[String]) -> Result<Self, SceneError> {
        let document = parse_document(text, overrides)?;
        Self::from_document(document)
    }

    /// Deserialises and validates a parsed document.
    pub fn from_document(document: toml::Value) -> Result<Self, SceneError> {
        let scene: Scene = document
            .try_into()
            .map_err(|e: toml::de::Error| SceneError::Parse(one_line(&e.to_string())))?;
        scene.validate()?;
        Ok(scene)
    }

    /// Warnings for a valid but dubious scene (shown in the summary).
    pub fn warnings(&self) -> Vec<String> {
        let dx = self.resolution.spacing;
        let mut warnings = Vec::new();
        for (k, b) in self.fluid.iter().enumerate() {
            let thinnest = (0..self.dimension)
                .map(|a| b.max[a] - b.min[a])
                .fold(f64::INFINITY, f64::min);
            if thinnest / dx < 10.0 {
                warnings.push(format!(
                    "fluid[{k}] is only {:.1} particles across its smallest side ({thinnest} m at spacing {dx} m): fewer than about 10 particles resolve neither its pressure field nor its free surface",
                    thinnest / dx
                ));
            }
        }
        warnings
    }

    /// Tallest water block, m.
    pub fn water_height(&self) -> f64 {
        let axis = self.dimension - 1;
        self.fluid
            .iter()
            .map(|b| b.max[axis] - b.min[axis])
            .fold(0.0, f64::max)
    }

    /// |g|.
    pub fn gravity_magnitude(&self) -> f64 {
        self.physics
            .gravity
            .iter()
            .map(|g| g * g)
            .sum::<f64>()
            .sqrt()
    }

    /// The reference sound speed c0.
    pub fn sound_speed(&self) -> f64 {
        self.physics.sound_speed.unwrap_or_else(|| {
            self.physics.sound_speed_factor
                * (self.gravity_magnitude() * self.water_height()).sqrt()
        })
    }

    /// Smoothing length h.
    pub fn smoothing_length(&self) -> f64 {
        self.resolution.spacing * self.resolution.smoothing_ratio
    }

    /// Layers of wall particles.
    pub fn wall_layers(&self) -> usize {
        self.resolution.wall_layers.unwrap_or_else(|| {
            (self.kernel.support_dyn() * self.resolution.smoothing_ratio).ceil() as usize
        })
    }

    /// Checks every value; the error names the field and the value.
    pub fn validate(&self) -> Result<(), SceneError> {
        let d = self.dimension;
        if self.method != "sph" {
            return Err(SceneError::invalid(
                "method",
                &self.method,
                "this scene type is for method = \"sph\"",
            ));
        }
        if d != 2 && d != 3 {
            return Err(SceneError::invalid("dimension", d, "must be 2 or 3"));
        }
        let positive = |field: &str, v: f64| -> Result<(), SceneError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SceneError::invalid(
                    field,
                    v,
                    "must be a positive finite number",
                ))
            }
        };
        let vector = |field: &str, v: &[f64]| -> Result<(), SceneError> {
            if v.len() != d {
                return Err(SceneError::invalid(
                    field,
                    format!("{v:?}"),
                    format!("needs {d} components (dimension = {d})"),
                ));
            }
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(SceneError::invalid(
                    field,
                    format!("{v:?}"),
                    format!("component {x} is not finite"),
                ));
            }
            Ok(())
        };
        vector("physics.gravity", &self.physics.gravity)?;
        positive("physics.density", self.physics.density)?;
        if !(self.physics.kinematic_viscosity.is_finite()
            && self.physics.kinematic_viscosity >= 0.0)
        {
            return Err(SceneError::invalid(
                "physics.kinematic_viscosity",
                self.physics.kinematic_viscosity,
                "must be zero or positive",
            ));
        }
        if let Some(c) = self.physics.sound_speed {
            positive("physics.sound_speed", c)?;
        }
        positive(
            "physics.sound_speed_factor",
            self.physics.sound_speed_factor,
        )?;
        positive("resolution.spacing", self.resolution.spacing)?;
        positive(
            "resolution.smoothing_ratio",
            self.resolution.smoothing_ratio,
        )?;
        if !(0.5..=4.0).contains(&self.resolution.smoothing_ratio) {
            return Err(SceneError::invalid(
                "resolution.smoothing_ratio",
                self.resolution.smoothing_ratio,
                "h/dx outside [0.5, 4]",
            ));
        }
        if let Some(0) = self.resolution.wall_layers {
            return Err(SceneError::invalid(
                "resolution.wall_layers",
                0,
                "at least one layer is needed",
            ));
        }
        vector("tank.size", &self.tank.size)?;
        for (axis, &s) in self.tank.size.iter().enumerate() {
            positive(&format!("tank.size[{axis}]"), s)?;
        }
        let dx = self.resolution.spacing;
        let smallest = self.tank.size.iter().cloned().fold(f64::INFINITY, f64::min);
        if smallest / dx < 4.0 {
            return Err(SceneError::invalid(
                "resolution.spacing",
                dx,
                format!("fewer than 4 particles across the tank ({smallest} m)"),
            ));
        }
        let cells = self.tank.size.iter().map(|s| s / dx).product::<f64>();
        if cells > 5.0e7 {
            return Err(SceneError::invalid(
                "resolution.spacing",
                dx,
                format!("would create about {cells:.2e} particles"),
            ));
        }
        if self.fluid.is_empty() {
            return Err(SceneError::invalid(
                "fluid",
                "[]",
                "at least one water block is needed",
            ));
        }
        let check_block = |kind: &str, k: usize, b: &Block| -> Result<(), SceneError> {
            vector(&format!("{kind}[{k}].min"), &b.min)?;
            vector(&format!("{kind}[{k}].max"), &b.max)?;
            for axis in 0..d {
                if b.max[axis] <= b.min[axis] {
                    return Err(SceneError::invalid(
                        format!("{kind}[{k}].max"),
                        format!("{:?}", b.max),
                        format!("must exceed min {:?} on axis {axis}", b.min),
                    ));
                }
                let tol = 1e-9 * self.tank.size[axis];
                if b.min[axis] < -tol || b.max[axis] > self.tank.size[axis] + tol {
                    return Err(SceneError::invalid(
                        format!("{kind}[{k}]"),
                        format!("min {:?} max {:?}", b.min, b.max),
                        format!("lies outside the tank [0, {:?}]", self.tank.size),
                    ));
                }
            }
            Ok(())
        };
        for (k, b) in self.fluid.iter().enumerate() {
            check_block("fluid", k, b)?;
            let thinnest = (0..d)
                .map(|a| b.max[a] - b.min[a])
                .fold(f64::INFINITY, f64::min);
            if thinnest < dx {
                return Err(SceneError::invalid(
                    format!("fluid[{k}]"),
                    format!("min {:?} max {:?}", b.min, b.max),
                    format!("thinner ({thinnest} m) than one particle spacing ({dx} m)"),
                ));
            }
        }
        for (k, b) in self.obstacles.iter().enumerate() {
            check_block("obstacles", k, b)?;
            for (f, w) in self.fluid.iter().enumerate() {
                if boxes_overlap(b, w) {
                    return Err(SceneError::invalid(
                        format!("obstacles[{k}]"),
                        format!("min {:?} max {:?}", b.min, b.max),
                        format!("overlaps water block fluid[{f}]"),
                    ));
                }
            }
        }
        for (a, b) in self.fluid.iter().enumerate() {
            for (c, e) in self.fluid.iter().enumerate().skip(a + 1) {
                if boxes_overlap(b, e) {
                    return Err(SceneError::invalid(
                        format!("fluid[{c}]"),
                        format!("min {:?} max {:?}", e.min, e.max),
                        format!("overlaps fluid[{a}]"),
                    ));
                }
            }
        }
        if let Some(DensityFilter::Shepard { interval: 0 }) = self.density_filter {
            return Err(SceneError::invalid(
                "density_filter.interval",
                0,
                "must be at least 1 step",
            ));
        }
        if let Some(crate::simulation::ParticleShifting::Fickian {
            coefficient,
            max_fraction,
        }) = self.particle_shifting
        {
            positive("particle_shifting.coefficient", coefficient)?;
            positive("particle_shifting.max_fraction", max_fraction)?;
        }
        positive("run.end_time", self.run.end_time)?;
        if !(self.run.cfl > 0.0 && self.run.cfl <= 1.0) {
            return Err(SceneError::invalid(
                "run.cfl",
                self.run.cfl,
                "must be in (0, 1]",
            ));
        }
        positive("run.gauge_interval", self.run.gauge_interval)?;
        positive("run.density_band", self.run.density_band)?;
        if let Some(dt) = self.run.fixed_time_step {
            positive("run.fixed_time_step", dt)?;
            if dt > 0.1 * self.run.end_time {
                return Err(SceneError::invalid(
                    "run.fixed_time_step",
                    dt,
                    format!(
                        "larger than a tenth of run.end_time = {}",
                        self.run.end_time
                    ),
                ));
            }
        }
        if let Some(t) = self.run.threads {
            if t == 0 || t > 1024 {
                return Err(SceneError::invalid(
                    "run.threads",
                    t,
                    "must be between 1 and 1024",
                ));
            }
        }
        if let ViscosityChoice::Artificial { alpha, beta } = self.viscosity {
            if !(alpha.is_finite() && alpha >= 0.0) {
                return Err(SceneError::invalid(
                    "viscosity.alpha",
                    alpha,
                    "must be zero or positive",
                ));
            }
            if !(beta.is_finite() && beta >= 0.0) {
                return Err(SceneError::invalid(
                    "viscosity.beta",
                    beta,
                    "must be zero or positive",
                ));
            }
        }
        match self.density_diffusion {
            DiffusionChoice::MolteniColagrossi { delta } | DiffusionChoice::Fourtakas { delta }
                if !(delta.is_finite() && delta >= 0.0) =>
            {
                return Err(SceneError::invalid(
                    "density_diffusion.delta",
                    delta,
                    "must be zero or positive",
                ));
            }
            _ => {}
        }
        if !(self.output.vtk_interval.is_finite() && self.output.vtk_interval >= 0.0) {
            return Err(SceneError::invalid(
                "output.vtk_interval",
                self.output.vtk_interval,
                "must be zero (no VTK) or positive",
            ));
        }
        for f in &self.output.fields {
            if !VTK_FIELDS.contains(&f.as_str()) {
                return Err(SceneError::invalid(
                    "output.fields",
                    f,
                    format!("unknown field; known: {}", VTK_FIELDS.join(", ")),
                ));
            }
        }
        for &t in &self.output.surface_times {
            // Times after run.end_time are skipped (a shortened run keeps its scene file).
            if !(t.is_finite() && t >= 0.0) {
                return Err(SceneError::invalid(
                    "output.surface_times",
                    t,
                    "must be a time ≥ 0",
                ));
            }
        }
        let mut columns = std::collections::HashSet::new();
        for g in &self.gauges {
            g.validate(d)?;
            if !columns.insert(g.column().to_string()) || g.column() == "t" {
                return Err(SceneError::invalid(
                    "gauges.name",
                    g.column(),
                    "duplicate or reserved column name",
                ));
            }
        }
        // The EOS must calibrate against this scene's reference state.
        let mut eos: Box<dyn EquationOfState> = clone_via_json(&*self.eos)?;
        eos.calibrate(self.eos_reference())?;
        Ok(())
    }

    /// The EOS reference state of this scene.
    pub fn eos_reference(&self) -> EosReference {
        EosReference {
            density: self.physics.density,
            sound_speed: self.sound_speed(),
        }
    }

    /// The interaction-pass parameters.
    pub fn force_spec(&self) -> ForceSpec {
        ForceSpec {
            dimension: self.dimension,
            smoothing_length: self.smoothing_length(),
            reference_density: self.physics.density,
            reference_sound_speed: self.sound_speed(),
            kinematic_viscosity: self.physics.kinematic_viscosity,
            gravity: self.physics.gravity.clone(),
            viscosity: self.viscosity,
            diffusion: self.density_diffusion,
        }
    }

    /// Builds the 2D simulation. The scene must have `dimension = 2`.
    pub fn build_2d(&self) -> Result<Simulation<DVec2>, SceneError> {
        let spec = self.force_spec();
        let force = self.kernel.force_model_2d(&spec);
        let wall = self.wall.build_2d()?;
        let passes = self
            .pair_passes
            .iter()
            .map(|p| p.build_2d(&spec))
            .collect::<Result<_, _>>()?;
        self.build_with(force, wall, passes)
    }

    /// Builds the 3D simulation. The scene must have `dimension = 3`.
    pub fn build_3d(&self) -> Result<Simulation<DVec3>, SceneError> {
        let spec = self.force_spec();
        let force = self.kernel.force_model_3d(&spec);
        let wall = self.wall.build_3d()?;
        let passes = self
            .pair_passes
            .iter()
            .map(|p| p.build_3d(&spec))
            .collect::<Result<_, _>>()?;
        self.build_with(force, wall, passes)
    }

    fn build_with<V: Vector>(
        &self,
        force: Box<dyn crate::force::ForceModel<V>>,
        wall: Box<dyn crate::wall::WallModel<V>>,
        extra_passes: Vec<Box<dyn crate::force::ExtraPairPass<V>>>,
    ) -> Result<Simulation<V>, SceneError> {
        if self.dimension != V::DIM {
            return Err(SceneError::invalid(
                "dimension",
                self.dimension,
                format!("this build is for {}D", V::DIM),
            ));
        }
        let mut eos: Box<dyn EquationOfState> = clone_via_json(&*self.eos)?;
        eos.calibrate(self.eos_reference())?;
        let integrator: Box<dyn Integrator> = clone_via_json(&*self.integrator)?;
        let motion: Option<Box<dyn Motion>> = match &self.tank.motion {
            Some(m) => Some(clone_via_json(&**m)?),
            None => None,
        };
        let particles = self.generate_particles::<V>(
            &*eos,
            motion.is_some() && self.tank.frame == MotionFrame::MovingWalls,
        );
        let initial_velocity = match (&motion, self.tank.frame) {
            (Some(m), MotionFrame::TankFrame) => -V::from_slice(&m.velocity(1e-12)),
            _ => V::ZERO,
        };
        let mut particles = particles;
        for v in &mut particles.velocity[..particles.fluid_count] {
            *v = initial_velocity;
        }
        let dx = self.resolution.spacing;
        let layers = self.wall_layers() as f64;
        let support = force.support_radius();
        let margin = V::from_fn(|_| (layers + 2.0) * dx + support);
        let mut upper = V::from_slice(&self.tank.size);
        if !self.tank.roof {
            // Room above an open tank for splashes.
            let axis = V::DIM - 1;
            upper = V::from_fn(|a| {
                if a == axis {
                    upper.component(a) * 1.5
                } else {
                    upper.component(a)
                }
            });
        }
        let reach = self
            .tank
            .motion
            .as_ref()
            .map_or(0.0, |m| motion_reach(&**m, self.run.end_time));
        let reach = V::from_fn(|_| reach);
        let grid = CellGrid::new(-margin - reach, upper + margin + reach, support * 1.05);
        let parameters = SimParameters {
            spacing: dx,
            smoothing_length: self.smoothing_length(),
            reference_density: self.physics.density,
            reference_sound_speed: self.sound_speed(),
            viscous_time_step_viscosity: if self.viscosity == ViscosityChoice::Laminar {
                self.physics.kinematic_viscosity
            } else {
                0.0
            },
            cfl: self.run.cfl,
            fixed_time_step: self.run.fixed_time_step,
            gravity: self.physics.gravity.clone(),
            density_band: self.run.density_band,
            density_filter: self.density_filter,
            particle_shifting: self.particle_shifting,
        };
        let mut system = SphSystem::new(
            particles,
            grid,
            force,
            eos,
            wall,
            motion,
            self.tank.frame,
            parameters,
        );
        system.extra_passes = extra_passes;
        Simulation::new(system, integrator).map_err(|e| SceneError::Plugin {
            plugin: "initial state".into(),
            reason: e.to_string(),
        })
    }

    /// Fluid particles on a lattice that fills each water block exactly (spacing within a few
    /// per cent of dx on each axis), with hydrostatic
    /// pressure below the block's top and density from the inverse EOS (mass ρ dx^d); wall
    /// particles in `wall_layers` layers outside the tank's inner box and filling the
    /// obstacles.
    pub fn generate_particles<V: Vector>(
        &self,
        eos: &dyn EquationOfState,
        tank_moves: bool,
    ) -> Particles<V> {
        let dx = self.resolution.spacing;
        let d = V::DIM;
        let up = d - 1;
        let g = self.gravity_magnitude();
        let rho0 = self.physics.density;
        let volume = dx.powi(d as i32);
        let mut particles = Particles::default();
        for block in &self.fluid {
            let top = block.max[up];
            let mut points = Vec::new();
            let cell = fitted_lattice(&block.min, &block.max, dx, |x: V| points.push(x));
            for x in points {
                let p = rho0 * g * (top - x.vertical());
                let rho = eos.density(p);
                particles.push(x, V::ZERO, rho, rho * cell, FLUID_BODY);
            }
        }
        // Hydrostatic density of a wall particle: below the top of the nearest water column.
        let water_top = |x: V| -> f64 {
            let mut best = (f64::INFINITY, 0.0);
            for b in &self.fluid {
                let mut dist: f64 = 0.0;
                for a in 0..up {
                    let c = x.component(a);
                    dist = dist.max((b.min[a] - c).max(c - b.max[a]).max(0.0));
                }
                if dist < best.0 {
                    best = (dist, b.max[up]);
                }
            }
            best.1
        };
        let wall_density = |x: V| -> f64 {
            let depth = water_top(x) - x.vertical();
            if depth > 0.0 {
                eos.density(rho0 * g * depth)
            } else {
                rho0
            }
        };
        // Wall particles: per axis, `layers` coordinates outside each face at (k + ½) dx,
        // and the interior coordinates of a lattice fitted to the tank; every combination
        // with at least one outside coordinate is a wall particle (no layers above an open
        // top).
        let layers = self.wall_layers();
        let size = &self.tank.size;
        let axes: Vec<Vec<(f64, bool)>> = (0..d)
            .map(|a| {
                let count = (size[a] / dx).round().max(1.0) as usize;
                let step = size[a] / count as f64;
                let mut c: Vec<(f64, bool)> = (0..layers)
                    .rev()
                    .map(|k| (-(k as f64 + 0.5) * dx, true))
                    .collect();
                c.extend((0..count).map(|k| ((k as f64 + 0.5) * step, false)));
                if a != up || self.tank.roof {
                    c.extend((0..layers).map(|k| (size[a] + (k as f64 + 0.5) * dx, true)));
                }
                c
            })
            .collect();
        let total: usize = axes.iter().map(Vec::len).product();
        for flat in 0..total {
            let mut rest = flat;
            let mut outside = false;
            let x = V::from_fn(|a| {
                let (coordinate, out) = axes[a][rest % axes[a].len()];
                rest /= axes[a].len();
                outside |= out;
                coordinate
            });
            if outside {
                particles.push(x, V::ZERO, wall_density(x), rho0 * volume, 0);
            }
        }
        for (k, block) in self.obstacles.iter().enumerate() {
            let mut points = Vec::new();
            let cell = fitted_lattice(&block.min, &block.max, dx, |x: V| points.push(x));
            for x in points {
                particles.push(x, V::ZERO, wall_density(x), rho0 * cell, 1 + k as u16);
            }
        }
        if tank_moves {
            particles.anchor = particles.position[particles.fluid_count..].to_vec();
        }
        particles
    }
}

/// A lattice that fills the box exactly: `round(extent / dx)` points per axis at the
/// spacing `extent / count` (within a few per cent of dx), so a water block has exactly
/// its depth. Returns the cell volume.
fn fitted_lattice<V: Vector>(min: &[f64], max: &[f64], dx: f64, visit: impl FnMut(V)) -> f64 {
    let d = V::DIM;
    let counts: Vec<usize> = (0..d)
        .map(|a| ((max[a] - min[a]) / dx).round().max(1.0) as usize)
        .collect();
    let spacing: Vec<f64> = (0..d)
        .map(|a| (max[a] - min[a]) / counts[a] as f64)
        .collect();
    lattice_with(min, &counts, &spacing, visit);
    spacing.iter().product()
}

fn lattice_with<V: Vector>(
    min: &[f64],
    counts: &[usize],
    spacing: &[f64],
    mut visit: impl FnMut(V),
) {
    let total: usize = counts.iter().product();
    for flat in 0..total {
        let mut rest = flat;
        let x = V::from_fn(|a| {
            let k = rest % counts[a];
            rest /= counts[a];
            min[a] + (k as f64 + 0.5) * spacing[a]
        });
        visit(x);
    }
}

fn boxes_overlap(a: &Block, b: &Block) -> bool {
    a.min
        .iter()
        .zip(&a.max)
        .zip(b.min.iter().zip(&b.max))
        .all(|((a0, a1), (b0, b1))| a0 < b1 && b0 < a1)
}

/// Largest displacement of a motion over [0, end], sampled.
pub fn motion_reach(motion: &dyn Motion, end: f64) -> f64 {
    (0..=2000)
        .map(|k| {
            let d = motion.displacement(end * k as f64 / 2000.0);
            d.iter().map(|x| x.abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// A fresh copy of a serialisable plugin object (plugins hold run-time state).
pub fn clone_via_json<T: ?Sized + Serialize>(value: &T) -> Result<Box<T>, SceneError>
where
    Box<T>: for<'de> Deserialize<'de>,
{
    let json = serde_json::to_value(value).map_err(|e| SceneError::Parse(e.to_string()))?;
    serde_json::from_value(json).map_err(|e| SceneError::Parse(e.to_string()))
}
