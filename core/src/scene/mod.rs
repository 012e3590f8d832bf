//! Scene files: the description of a case (TOML), its validation, and the construction of a
//! [`Simulation`](crate::Simulation) from it.
//!
//! A scene names its geometry (tank, water blocks, obstacles), physical constants, plugin
//! choices with their parameters, run control, gauges and outputs. Values can be overridden
//! from the command line with `key=value` (dotted keys, TOML values). Every check runs before
//! any computation and reports the field and the value.
//!
//! - [`schema`]: the sections and the checks of their values;
//! - [`overrides`]: the TOML document and `--set` overrides;
//! - `geometry`: particle generation;
//! - `build`: the resolved parameters and the assembly of a simulation.

mod build;
pub mod document;
mod geometry;
pub mod overrides;
pub mod schema;
mod size;

pub use crate::parameters::ResolvedParameters;
pub use build::clone_via_json;
pub use geometry::motion_reach;
pub use overrides::{apply_override, one_line, parse_document};
pub use schema::{
    Block, OutputSpec, Physics, Resolution, RunControl, Tank, VtkPrecision, VTK_FIELDS,
};
pub use size::{available_memory_bytes, SizeEstimate};

use crate::eos::EquationOfState;
use crate::error::SceneError;
use crate::gauges::{GaugeContext, GaugePlugin};
use crate::integrator::Integrator;
use crate::pair_terms::{DiffusionChoice, ViscosityChoice};
use crate::plugin::KernelPlugin;
use crate::simulation::DensityFilter;
use crate::wall::WallPlugin;
use geometry::boxes_overlap;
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
    /// Air as a second particle phase filling the rest of the tank (none: single-phase, the
    /// space above the water is empty).
    #[serde(default)]
    pub air: Option<schema::Air>,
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

/// Most rows a gauge file may get over a run.
const MAX_ROWS: f64 = 1e7;

/// Most VTK frames a run may write.
const MAX_FRAMES: f64 = 1e5;

/// The reference cases a scene's `case` may name (its errors are computed against them).
pub const KNOWN_CASES: [&str; 4] = ["sloshing", "dam_break", "obstacle", "lobovsky"];

fn default_method() -> String {
    "sph".into()
}
fn default_dimension() -> usize {
    2
}

impl Scene {
    /// Parses and validates a scene from TOML text with `key=value` overrides.
    pub fn from_toml(text: &str, overrides: &[String]) -> Result<Self, SceneError> {
        let document = parse_document(text, overrides)?;
        Self::from_document(document)
    }

    /// Deserialises and validates a parsed document.
    pub fn from_document(document: toml::Value) -> Result<Self, SceneError> {
        document::check_document(&document, &document::SPH_TABLES)?;
        document::check_bare_choices(&document, &document::SPH_BARE_CHOICES)?;
        let mut scene: Scene = serde_path_to_error::deserialize(document.clone())
            .map_err(|e| document::type_error(&document, &e))?;
        scene.validate()?;
        Ok(scene)
    }

    /// Warnings for a valid but dubious scene (shown in the summary).
    pub fn warnings(&self) -> Vec<String> {
        let dx = self.resolution.spacing;
        let mut warnings = Vec::new();
        for (k, b) in self.fluid.iter().enumerate() {
            let thinnest = b.thinnest();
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
        self.physics.gravity_magnitude()
    }

    /// The reference sound speed c0: `physics.sound_speed`, or `sound_speed_factor ·
    /// sqrt(g H)` with H the tallest water block.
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

    /// Checks every value (each section's checks live beside its type) and calibrates the
    /// equation of state against the scene's reference state, once: the built simulations
    /// take copies of the calibrated law. The error names the field and the value.
    pub fn validate(&mut self) -> Result<(), SceneError> {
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
        if let Some(case) = &self.case {
            if !KNOWN_CASES.contains(&case.as_str()) {
                return Err(SceneError::invalid(
                    "case",
                    format!("{case:?}"),
                    format!(
                        "not a reference case; known: {} (leave it out for a scene of your own)",
                        KNOWN_CASES.join(", ")
                    ),
                ));
            }
        }
        self.physics.validate(d)?;
        self.resolution.validate()?;
        self.tank.validate(d, self.resolution.spacing)?;
        self.validate_blocks()?;
        if let Some(filter) = &self.density_filter {
            filter.validate()?;
        }
        if let Some(shifting) = &self.particle_shifting {
            shifting.validate()?;
        }
        self.run.validate()?;
        self.validate_precision()?;
        self.viscosity.validate()?;
        self.density_diffusion.validate()?;
        self.output.validate()?;
        if let Some(motion) = &self.tank.motion {
            motion.validate(d)?;
            self.validate_motion_values(&**motion)?;
            if self.run.relaxation_time > 0.0 && !motion.is_at_rest() {
                return Err(SceneError::invalid(
                    "run.relaxation_time",
                    self.run.relaxation_time,
                    "a relaxation before t = 0 needs walls at rest; this tank has a motion",
                ));
            }
        }
        self.validate_gauges()?;
        self.validate_time_scales()?;
        self.validate_size()?;
        let reference = self.resolved().eos_reference();
        self.eos.calibrate(reference)?;
        self.validate_air()
    }

    /// `run.pair_precision = "F32"` is a form of the half-stencil sweep of a single-phase
    /// pass.
    fn validate_precision(&self) -> Result<(), SceneError> {
        use crate::force::PairTraversal;
        use crate::single_precision::PairPrecision;
        if self.run.pair_precision != PairPrecision::F32 {
            return Ok(());
        }
        if self.run.pair_traversal == PairTraversal::Gather {
            return Err(SceneError::invalid(
                "run.pair_traversal",
                "\"Gather\"",
                "run.pair_precision = \"F32\" evaluates the pairs by the half-stencil sweep: \
                 use \"Auto\" or \"HalfStencil\", or \"F64\"",
            ));
        }
        if self.air.is_some() {
            return Err(SceneError::invalid(
                "run.pair_precision",
                "\"F32\"",
                "not available with [air] (two-phase): its pairs are evaluated in f64 only",
            ));
        }
        Ok(())
    }

    /// The air of a two-phase scene: its values, what it needs of the rest of the scene, and
    /// its law calibrated against its own reference state.
    fn validate_air(&mut self) -> Result<(), SceneError> {
        let Some(air) = &self.air else {
            return Ok(());
        };
        air.validate(self.physics.density)?;
        if !self.tank.roof {
            return Err(SceneError::invalid(
                "tank.roof",
                false,
                "a scene with [air] needs a closed tank (roof = true): the air fills the tank",
            ));
        }
        let refuse = |field: &str, value: &str, what: &str| {
            Err(SceneError::invalid(
                field,
                value,
                format!("not available with [air] (two-phase): {what}"),
            ))
        };
        if self.density_filter.is_some() {
            return refuse(
                "density_filter",
                "set",
                "the filter would average the densities of both phases",
            );
        }
        if self.particle_shifting.is_some() {
            return refuse(
                "particle_shifting",
                "set",
                "shifting would move particles across the interface",
            );
        }
        if !self.pair_passes.is_empty() {
            return refuse(
                "pair_passes",
                &format!("{} pass(es)", self.pair_passes.len()),
                "a pair pass sees the air as water",
            );
        }
        let reference = crate::eos::EosReference {
            density: air.density,
            sound_speed: self.air_sound_speed(),
        };
        if let Some(air) = &mut self.air {
            air.eos.calibrate(reference).map_err(|e| match e {
                SceneError::InvalidValue {
                    field,
                    value,
                    reason,
                } => SceneError::InvalidValue {
                    field: format!("air.{field}"),
                    value,
                    reason,
                },
                other => other,
            })?;
        }
        Ok(())
    }

    /// The air's reference sound speed (`air.sound_speed`, or the water's c0 times
    /// `sqrt(ρ_water / ρ_air)`); the water's c0 in a single-phase scene.
    pub fn air_sound_speed(&self) -> f64 {
        match &self.air {
            Some(air) => air.sound_speed.unwrap_or_else(|| {
                self.sound_speed() * (self.physics.density / air.density).sqrt()
            }),
            None => self.sound_speed(),
        }
    }

    /// The background pressure of a two-phase scene (`air.background_pressure`, or
    /// ρ_water g H with H the tallest water block); 0 in a single-phase scene.
    pub fn background_pressure(&self) -> f64 {
        match &self.air {
            Some(air) => air.background_pressure.unwrap_or_else(|| {
                self.physics.density * self.gravity_magnitude() * self.water_height()
            }),
            None => 0.0,
        }
    }

    /// Each gauge's parameters, and its name: a column of `gauges.csv` (and the file name of
    /// a gauge with its own interval), so it must be unique, not `t`, and free of the
    /// characters that would break a file name, or be lost when a cell is trimmed (a comma
    /// or a quote is fine: the CSV header quotes such a name).
    fn validate_gauges(&self) -> Result<(), SceneError> {
        let mut columns = std::collections::HashSet::new();
        for (index, g) in self.gauges.iter().enumerate() {
            let field = format!("gauges[{index}].name");
            let name = g.column();
            if name.is_empty() || name.chars().count() > 64 {
                return Err(SceneError::invalid(
                    field,
                    format!("{name:?}"),
                    "a gauge name must have 1 to 64 characters",
                ));
            }
            if let Some(c) = name
                .chars()
                .find(|c| c.is_control() || matches!(c, '/' | '\\') || c.is_whitespace())
            {
                return Err(SceneError::invalid(
                    field,
                    format!("{name:?}"),
                    format!("{c:?} cannot be part of a column or file name (use letters, digits, _ or -)"),
                ));
            }
            if !columns.insert(name.to_string()) || name == "t" {
                return Err(SceneError::invalid(
                    field,
                    format!("{name:?}"),
                    "duplicate or reserved column name",
                ));
            }
            let context = GaugeContext {
                index,
                dimension: self.dimension,
                tank_size: &self.tank.size,
                spacing: self.resolution.spacing,
                obstacles: &self.obstacles,
            };
            g.validate(&context)?;
            if let Some(interval) = g.build_2d().sample_interval() {
                if self.run.end_time / interval > MAX_ROWS {
                    return Err(SceneError::invalid(
                        format!("gauges[{index}].sample_interval"),
                        interval,
                        format!(
                            "asks for more than {MAX_ROWS:e} samples over run.end_time = {} s",
                            self.run.end_time
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// A motion's displacement, velocity and acceleration finite over the run (sampled).
    fn validate_motion_values(&self, motion: &dyn crate::motion::Motion) -> Result<(), SceneError> {
        let end = self.run.end_time;
        for k in 0..=200 {
            let t = end * k as f64 / 200.0;
            let values = [
                ("displacement", motion.displacement(t)),
                ("velocity", motion.velocity(t)),
                ("acceleration", motion.acceleration(t)),
            ];
            for (what, v) in values {
                if v.iter()
                    .any(|x| !x.is_finite() || x.abs() > document::LARGEST_MAGNITUDE)
                {
                    return Err(SceneError::invalid(
                        "tank.motion",
                        format!("{what} {v:?} at t = {t} s"),
                        "the motion must stay finite and of a physical size over the run",
                    ));
                }
            }
        }
        Ok(())
    }

    /// Output intervals and a fixed time step against the scene's CFL time step cfl·h/c0:
    /// shorter than a hundredth of it, every step would be cut into a hundred pieces or more
    /// (a run that seems to hang, or whose time step looks as if it collapsed).
    fn validate_time_scales(&self) -> Result<(), SceneError> {
        let c0 = self.sound_speed();
        if !(c0.is_finite() && c0 > 0.0) {
            return Err(SceneError::invalid(
                "physics.sound_speed",
                c0,
                "the reference sound speed must be positive and finite (check physics.gravity, the water height and physics.sound_speed_factor)",
            ));
        }
        let cfl_step = self.run.cfl * self.smoothing_length() / c0;
        let intervals = [
            ("run.gauge_interval", Some(self.run.gauge_interval)),
            ("output.vtk_interval", Some(self.output.vtk_interval)),
            ("run.fixed_time_step", self.run.fixed_time_step),
            (
                "run.checkpoint_interval",
                Some(self.run.checkpoint_interval),
            ),
        ];
        for (field, value) in intervals {
            if let Some(value) = value.filter(|v| *v > 0.0) {
                if value < 0.01 * cfl_step {
                    return Err(SceneError::invalid(
                        field,
                        value,
                        format!(
                            "shorter than a hundredth of the CFL time step cfl·h/c0 = {cfl_step:.3e} s"
                        ),
                    ));
                }
            }
        }
        let end = self.run.end_time;
        let counts = [
            (
                "run.gauge_interval",
                self.run.gauge_interval,
                MAX_ROWS,
                "gauge rows",
            ),
            (
                "output.vtk_interval",
                self.output.vtk_interval,
                MAX_FRAMES,
                "VTK frames",
            ),
        ];
        for (field, interval, most, what) in counts {
            if interval > 0.0 && end / interval > most {
                return Err(SceneError::invalid(
                    field,
                    interval,
                    format!(
                        "would write {} {what} over run.end_time = {end} s (at most {most:e})",
                        crate::error::significant_digits(end / interval, 3)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The water blocks and obstacles: inside the tank, thicker than a particle, apart.
    fn validate_blocks(&self) -> Result<(), SceneError> {
        let dx = self.resolution.spacing;
        if self.fluid.is_empty() {
            return Err(SceneError::invalid(
                "fluid",
                "[]",
                "at least one water block is needed",
            ));
        }
        for (k, b) in self.fluid.iter().enumerate() {
            b.validate("fluid", k, &self.tank.size)?;
            let thinnest = b.thinnest();
            if thinnest < dx {
                return Err(SceneError::invalid(
                    format!("fluid[{k}]"),
                    format!("min {:?} max {:?}", b.min, b.max),
                    format!("thinner ({thinnest} m) than one particle spacing ({dx} m)"),
                ));
            }
        }
        for (k, b) in self.obstacles.iter().enumerate() {
            b.validate("obstacles", k, &self.tank.size)?;
            if let Some(f) = self.fluid.iter().position(|w| boxes_overlap(b, w)) {
                return Err(SceneError::invalid(
                    format!("obstacles[{k}]"),
                    format!("min {:?} max {:?}", b.min, b.max),
                    format!("overlaps water block fluid[{f}]"),
                ));
            }
        }
        for kind in ["fluid", "obstacles"] {
            let blocks = if kind == "fluid" {
                &self.fluid
            } else {
                &self.obstacles
            };
            for (a, b) in blocks.iter().enumerate() {
                for (c, e) in blocks.iter().enumerate().skip(a + 1) {
                    if boxes_overlap(b, e) {
                        return Err(SceneError::invalid(
                            format!("{kind}[{c}]"),
                            format!("min {:?} max {:?}", e.min, e.max),
                            format!("overlaps {kind}[{a}] (their particles would lie on top of each other)"),
                        ));
                    }
                }
            }
        }
        Ok(())
    }
}
