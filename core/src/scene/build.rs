//! From a validated scene to a [`Simulation`]: the physical parameters resolved once
//! ([`ResolvedParameters`], of which the interaction pass and the simulation take their
//! views), the neighbour grid sized for the tank and its motion, and the plugins' run-time
//! copies.

use super::Scene;
use crate::eos::{BackgroundPressure, EosReference, EquationOfState};
use crate::error::SceneError;
use crate::force::{ExtraPairPass, ForceModel, ForceSpec, PairPassContext, PairPassPlugin};
use crate::neighbours::CellGrid;
use crate::parameters::ResolvedParameters;
use crate::plugin::KernelPlugin;
use crate::simulation::{
    AirParameters, MotionFrame, SimParameters, Simulation, SphSystem, SprayLimits, WallFaces,
};
use crate::two_phase::TwoPhaseSpec;
use crate::vector::Vector;
use crate::wall::{WallModel, WallPlugin};
use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

impl Scene {
    /// The scene's physical parameters, resolved (c0 from its factor, h from h/dx).
    pub fn resolved(&self) -> ResolvedParameters {
        ResolvedParameters {
            dimension: self.dimension,
            spacing: self.resolution.spacing,
            smoothing_length: self.smoothing_length(),
            density: self.physics.density,
            sound_speed: self.sound_speed(),
            kinematic_viscosity: self.physics.kinematic_viscosity,
            gravity: self.physics.gravity.clone(),
        }
    }

    /// The EOS reference state of this scene.
    pub fn eos_reference(&self) -> EosReference {
        self.resolved().eos_reference()
    }

    /// The interaction-pass parameters.
    pub fn force_spec(&self) -> ForceSpec {
        ForceSpec {
            traversal: self.run.pair_traversal,
            precision: self.run.pair_precision,
            two_phase: self.air.as_ref().map(|air| TwoPhaseSpec {
                air_density: air.density,
                air_sound_speed: self.air_sound_speed(),
                background_pressure: self.background_pressure(),
            }),
            ..ForceSpec::new(&self.resolved(), self.viscosity, self.density_diffusion)
        }
    }

    /// Builds the 2D simulation. The scene must have `dimension = 2` and be validated
    /// ([`Scene::from_toml`] and [`Scene::from_document`] validate).
    pub fn build_2d(&self) -> Result<Simulation<DVec2>, SceneError> {
        self.build::<DVec2>(true)
    }

    /// Builds the 3D simulation. The scene must have `dimension = 3` and be validated.
    pub fn build_3d(&self) -> Result<Simulation<DVec3>, SceneError> {
        self.build::<DVec3>(true)
    }

    /// [`Scene::build_2d`] and [`Scene::build_3d`] without the relaxation before t = 0
    /// (`run.relaxation_time`): for a restart, whose checkpoint replaces the state.
    pub(crate) fn build_2d_for_restart(&self) -> Result<Simulation<DVec2>, SceneError> {
        self.build::<DVec2>(false)
    }

    /// [`Scene::build_2d_for_restart`] in 3D.
    pub(crate) fn build_3d_for_restart(&self) -> Result<Simulation<DVec3>, SceneError> {
        self.build::<DVec3>(false)
    }

    /// The plugins of this scene for dimension `V`, then the simulation, relaxed before
    /// t = 0 when `relax` and the scene asks for it.
    fn build<V: PluginDimension>(&self, relax: bool) -> Result<Simulation<V>, SceneError> {
        let spec = self.force_spec();
        let force = V::force_model(&*self.kernel, &spec);
        let wall = V::wall_model(&*self.wall)?;
        let context = PairPassContext {
            spec: &spec,
            kernel: &*self.kernel,
            boundary_in_sums: wall.boundary_in_sums(),
        };
        let passes = self
            .pair_passes
            .iter()
            .map(|p| V::pair_pass(&**p, &context))
            .collect::<Result<_, _>>()?;
        self.build_with(force, wall, passes, relax)
    }

    fn build_with<V: Vector>(
        &self,
        force: Box<dyn ForceModel<V>>,
        wall: Box<dyn WallModel<V>>,
        extra_passes: Vec<Box<dyn ExtraPairPass<V>>>,
        relax: bool,
    ) -> Result<Simulation<V>, SceneError> {
        if self.dimension != V::DIM {
            return Err(SceneError::invalid(
                "dimension",
                self.dimension,
                format!("this build is for {}D", V::DIM),
            ));
        }
        if self.air.is_some() && !wall.supports_two_phase() {
            return Err(SceneError::invalid(
                "wall.type",
                format!("{:?}", self.wall),
                "does not hold two phases: a scene with [air] needs \"GeneralisedWall\" (its wall pressure is extrapolated from the fluid around it, whatever the phase)",
            ));
        }
        // The scene's laws were calibrated by `validate`; the run takes copies (both phases'
        // with the background pressure in a two-phase scene).
        let (eos, air_eos): (Box<dyn EquationOfState>, Option<Box<dyn EquationOfState>>) =
            match &self.air {
                None => (self.eos.clone_box(), None),
                Some(air) => {
                    let background = |law: &dyn EquationOfState| -> Box<dyn EquationOfState> {
                        Box::new(BackgroundPressure {
                            pressure: self.background_pressure(),
                            law: law.clone_box(),
                        })
                    };
                    (background(&*self.eos), Some(background(&*air.eos)))
                }
            };
        let integrator = self.integrator.clone_box();
        let motion = self.tank.motion.as_ref().map(|m| m.clone_box());
        let mut particles = self.generate_phases::<V>(
            &*eos,
            air_eos.as_deref(),
            motion.is_some() && self.tank.frame == MotionFrame::MovingWalls,
        );
        if wall.needs_ghost_nodes() {
            particles.ghost_offset = self.ghost_offsets(&particles);
        }
        // The fluid starts at rest in the laboratory: in the tank frame its relative velocity
        // is −X'(0⁺); with moving walls the whole tank (walls, obstacles, fluid) starts at X(0).
        let nf = particles.fluid_count;
        match (&motion, self.tank.frame) {
            (Some(m), MotionFrame::TankFrame) => {
                let initial_velocity = -V::from_slice(&m.velocity(0.0));
                for v in &mut particles.velocity[..nf] {
                    *v = initial_velocity;
                }
            }
            (Some(m), MotionFrame::MovingWalls) => {
                let start = V::from_slice(&m.displacement(0.0));
                for x in &mut particles.position {
                    *x += start;
                }
            }
            (None, _) => {}
        }
        let grid = self.neighbour_grid::<V>(force.support_radius());
        let resolved = self.resolved();
        let pass_viscosity = extra_passes
            .iter()
            .map(|p| p.time_step_viscosity())
            .fold(0.0, f64::max);
        let parameters = SimParameters {
            viscous_time_step_viscosity: self
                .viscosity
                .time_step_viscosity(resolved.kinematic_viscosity)
                .max(pass_viscosity),
            cfl: self.run.cfl,
            fixed_time_step: self.run.fixed_time_step,
            density_band: self.run.density_band,
            density_filter: self.density_filter,
            particle_shifting: self.particle_shifting,
            spray_limits: self.spray_limits(),
            wall_faces: self.run.wall_guard.then(|| self.wall_faces()),
            air: self.air.as_ref().map(|air| AirParameters {
                density: air.density,
                sound_speed: self.air_sound_speed(),
                background_pressure: self.background_pressure(),
            }),
            physical: resolved,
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
        system.air_eos = air_eos;
        let mut sim = Simulation::new(system, integrator).map_err(|e| SceneError::Plugin {
            plugin: "initial state".into(),
            reason: e.to_string(),
        })?;
        if relax && self.run.relaxation_time > 0.0 {
            sim.relax(self.run.relaxation_time)
                .map_err(|e| SceneError::Plugin {
                    plugin: "run.relaxation_time".into(),
                    reason: format!("the relaxation before t = 0 failed: {e}"),
                })?;
        }
        Ok(sim)
    }

    /// Where the fluid of an open tank becomes spray (see [`SprayLimits`]): the side walls'
    /// outer faces, and 45 % of the tank height above its top (inside the grid's 50 %
    /// headroom).
    fn spray_limits(&self) -> Option<SprayLimits> {
        if self.tank.roof {
            return None;
        }
        let thickness = self.wall_layers() as f64 * self.resolution.spacing;
        let up = self.dimension - 1;
        let (lower, upper) = (0..self.dimension)
            .map(|a| {
                let size = self.tank.size[a];
                if a == up {
                    (f64::NEG_INFINITY, 1.45 * size)
                } else {
                    (-thickness, size + thickness)
                }
            })
            .unzip();
        Some(SprayLimits { lower, upper })
    }

    /// The faces of the tank box (no top face when it is open) and of the obstacles, in the
    /// tank frame.
    fn wall_faces(&self) -> WallFaces {
        let up = self.dimension - 1;
        let upper = (0..self.dimension)
            .map(|a| {
                if a == up && !self.tank.roof {
                    f64::INFINITY
                } else {
                    self.tank.size[a]
                }
            })
            .collect();
        WallFaces {
            lower: vec![0.0; self.dimension],
            upper,
            obstacles: self
                .obstacles
                .iter()
                .map(|o| (o.min.clone(), o.max.clone()))
                .collect(),
        }
    }

    /// The neighbour grid over [`Scene::grid_box`].
    fn neighbour_grid<V: Vector>(&self, support: f64) -> CellGrid {
        let grid = self.grid_box(support);
        CellGrid::with_reach(
            V::from_slice(&grid.lower),
            V::from_slice(&grid.upper),
            grid.cell_size,
            grid.reach,
        )
    }
}

/// The dimension-specific constructors of the plugin traits (each has a 2D and a 3D method),
/// so that one generic build serves both dimensions.
trait PluginDimension: Vector {
    fn force_model(kernel: &dyn KernelPlugin, spec: &ForceSpec) -> Box<dyn ForceModel<Self>>;
    fn wall_model(wall: &dyn WallPlugin) -> Result<Box<dyn WallModel<Self>>, SceneError>;
    fn pair_pass(
        pass: &dyn PairPassPlugin,
        context: &PairPassContext,
    ) -> Result<Box<dyn ExtraPairPass<Self>>, SceneError>;
}

impl PluginDimension for DVec2 {
    fn force_model(kernel: &dyn KernelPlugin, spec: &ForceSpec) -> Box<dyn ForceModel<Self>> {
        kernel.force_model_2d(spec)
    }
    fn wall_model(wall: &dyn WallPlugin) -> Result<Box<dyn WallModel<Self>>, SceneError> {
        wall.build_2d()
    }
    fn pair_pass(
        pass: &dyn PairPassPlugin,
        context: &PairPassContext,
    ) -> Result<Box<dyn ExtraPairPass<Self>>, SceneError> {
        pass.build_2d(context)
    }
}

impl PluginDimension for DVec3 {
    fn force_model(kernel: &dyn KernelPlugin, spec: &ForceSpec) -> Box<dyn ForceModel<Self>> {
        kernel.force_model_3d(spec)
    }
    fn wall_model(wall: &dyn WallPlugin) -> Result<Box<dyn WallModel<Self>>, SceneError> {
        wall.build_3d()
    }
    fn pair_pass(
        pass: &dyn PairPassPlugin,
        context: &PairPassContext,
    ) -> Result<Box<dyn ExtraPairPass<Self>>, SceneError> {
        pass.build_3d(context)
    }
}

/// A fresh copy of a serialisable plugin object, through its scene form (for a plugin that
/// is not `Clone`; Ressac's own plugin traits copy with `clone_box`).
pub fn clone_via_json<T: ?Sized + Serialize>(value: &T) -> Result<Box<T>, SceneError>
where
    Box<T>: for<'de> Deserialize<'de>,
{
    let json = serde_json::to_value(value).map_err(|e| SceneError::Parse(e.to_string()))?;
    serde_json::from_value(json).map_err(|e| SceneError::Parse(e.to_string()))
}
