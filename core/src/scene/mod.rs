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
mod geometry;
pub mod overrides;
pub mod schema;

pub use crate::parameters::ResolvedParameters;
pub use build::clone_via_json;
pub use geometry::motion_reach;
pub use overrides::{apply_override, one_line, parse_document};
pub use schema::{Block, OutputSpec, Physics, Resolution, RunControl, Tank, VTK_FIELDS};

use crate::eos::EquationOfState;
use crate::error::SceneError;
use crate::gauges::GaugePlugin;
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

impl Scene {
    /// Parses and validates a scene from TOML text with `key=value` overrides.
    pub fn from_toml(text: &str, overrides: &[String]) -> Result<Self, SceneError> {
        let document = parse_document(text, overrides)?;
        Self::from_document(document)
    }

    /// Deserialises and validates a parsed document.
    pub fn from_document(document: toml::Value) -> Result<Self, SceneError> {
        let mut scene: Scene = document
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
        self.viscosity.validate()?;
        self.density_diffusion.validate()?;
        self.output.validate()?;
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
        self.validate_time_scales()?;
        let reference = self.resolved().eos_reference();
        self.eos.calibrate(reference)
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
        Ok(())
    }
}
