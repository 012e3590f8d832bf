//! Morris laminar viscosity as an extra pair pass (`[[pair_passes]] type = "MorrisViscosity"`).
//!
//! Morris, Fox & Zhu (1997, J. Comput. Phys. 136), with `μ = ρ ν`:
//! `dv_i/dt += Σ_j m_j ν (ρ_i + ρ_j) / (ρ_i ρ_j) · (x_ij·∇_i W_ij) / (r² + η²) · v_ij`,
//! `η² = 0.01 h²`. Since `x_ij·∇_i W_ij = F(r) r² ≤ 0`, each term pulls `v_i` towards `v_j`.
//!
//! The built-in viscosities are monomorphised into the fused pass; any other pair physics is
//! an [`ExtraPairPass`] that runs after it and adds to the accelerations, named in a scene's
//! `[[pair_passes]]` array through core's [`PairPassPlugin`].

use rayon::prelude::*;
use ressac_core::force::{ExtraPairPass, PairPassContext, PairPassPlugin, PassInput, PassOutput};
use ressac_core::neighbours::ParticleSet;
use ressac_core::pair_terms::ViscosityChoice;
use ressac_core::plugin::KernelPlugin;
use ressac_core::scene::clone_via_json;
use ressac_core::{DVec2, DVec3, SceneError, Vector};
use serde::{Deserialize, Serialize};
use std::fmt::Debug;

/// Scene entry: `[[pair_passes]] type = "MorrisViscosity"`, optional `kinematic_viscosity`
/// (m²/s, default `physics.kinematic_viscosity`) and `no_slip_walls` (default false: wall
/// particles are not in the sum).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MorrisViscosity {
    /// ν, m²/s; absent: the scene's `physics.kinematic_viscosity`.
    #[serde(default)]
    pub kinematic_viscosity: Option<f64>,
    /// Include wall particles (with their velocity and density) in the sum. Needs a wall
    /// model whose particles take part in the SPH sums.
    #[serde(default)]
    pub no_slip_walls: bool,
}

impl MorrisViscosity {
    /// The pass for a scene (its checks included): ν resolved, the kernel copied.
    pub fn build(&self, context: &PairPassContext) -> Result<MorrisPass, SceneError> {
        let plugin = "pair_passes.MorrisViscosity";
        let spec = context.spec;
        let nu = self.kinematic_viscosity.unwrap_or(spec.kinematic_viscosity);
        if !(nu.is_finite() && nu > 0.0) {
            return Err(SceneError::Plugin {
                plugin: plugin.into(),
                reason: format!(
                    "needs a kinematic viscosity > 0; neither pair_passes.kinematic_viscosity nor physics.kinematic_viscosity (= {}) provides one",
                    spec.kinematic_viscosity
                ),
            });
        }
        if spec.viscosity == ViscosityChoice::Laminar {
            return Err(SceneError::Plugin {
                plugin: plugin.into(),
                reason: "the scene's [viscosity] is already Laminar: the viscous stress would be counted twice".into(),
            });
        }
        if self.no_slip_walls && !context.boundary_in_sums {
            return Err(SceneError::Plugin {
                plugin: plugin.into(),
                reason: "no_slip_walls needs wall particles that take part in the SPH sums (e.g. wall type \"DynamicBoundary\"); this scene's wall model keeps them out".into(),
            });
        }
        let kernel: Box<dyn KernelPlugin> = clone_via_json(context.kernel)?;
        let h = spec.smoothing_length;
        let dim = spec.dimension;
        Ok(MorrisPass {
            kinematic_viscosity: nu,
            no_slip_walls: self.no_slip_walls,
            gradient_scale: kernel.normalisation_dyn(dim) / h.powi(dim as i32 + 1),
            inv_h: 1.0 / h,
            eta2: 0.01 * h * h,
            kernel,
        })
    }
}

#[typetag::serde(name = "MorrisViscosity")]
impl PairPassPlugin for MorrisViscosity {
    fn build_2d(
        &self,
        context: &PairPassContext,
    ) -> Result<Box<dyn ExtraPairPass<DVec2>>, SceneError> {
        Ok(Box::new(self.build(context)?))
    }
    fn build_3d(
        &self,
        context: &PairPassContext,
    ) -> Result<Box<dyn ExtraPairPass<DVec3>>, SceneError> {
        Ok(Box::new(self.build(context)?))
    }
}

/// The run-time pass. It evaluates the scene's kernel through [`ressac_core::kernel::DynKernel`] (one virtual
/// call per pair: an extra pass cannot be monomorphised over a kernel chosen at run time).
#[derive(Debug)]
pub struct MorrisPass {
    /// ν, m²/s.
    pub kinematic_viscosity: f64,
    /// Wall particles in the sum.
    pub no_slip_walls: bool,
    gradient_scale: f64,
    inv_h: f64,
    eta2: f64,
    kernel: Box<dyn KernelPlugin>,
}

impl MorrisPass {
    /// The viscous acceleration of fluid particle `i`.
    pub fn acceleration<V: Vector>(&self, i: usize, input: &PassInput<V>, radius: f64) -> V {
        let x_i = input.position[i];
        let v_i = input.velocity[i];
        let rho_i = input.density[i];
        let mut sum = V::ZERO;
        let mut visit = |j: usize, _offset: V, r2: f64| {
            if j == i {
                return;
            }
            let r = r2.sqrt();
            // ∇_i W_ij = F(r) (x_i − x_j), F = σ/h^(d+1) f'(q) / r
            let f = self.gradient_scale * self.kernel.shape_derivative_dyn(r * self.inv_h) / r;
            let rho_j = input.density[j];
            let coefficient = input.mass[j] * self.kinematic_viscosity * (rho_i + rho_j)
                / (rho_i * rho_j)
                * (f * r2)
                / (r2 + self.eta2);
            sum += (v_i - input.velocity[j]) * coefficient;
        };
        let r2_max = radius * radius;
        input
            .grid
            .for_each_neighbour(x_i, input.position, r2_max, ParticleSet::Fluid, &mut visit);
        if self.no_slip_walls {
            input.grid.for_each_neighbour(
                x_i,
                input.position,
                r2_max,
                ParticleSet::Boundary,
                &mut visit,
            );
        }
        sum
    }
}

impl<V: Vector> ExtraPairPass<V> for MorrisPass {
    fn name(&self) -> String {
        format!("MorrisViscosity(ν = {:e} m²/s)", self.kinematic_viscosity)
    }

    /// ν: the pass limits the time step as a laminar viscosity would (`dt ≤ 0.125 h² / ν`).
    fn time_step_viscosity(&self) -> f64 {
        self.kinematic_viscosity
    }

    fn add(&self, input: &PassInput<V>, support_radius: f64, output: &mut PassOutput<V>) {
        let largest = output.acceleration[..input.fluid_count]
            .par_iter_mut()
            .enumerate()
            .with_min_len(512)
            .map(|(i, a)| {
                let viscous = self.acceleration(i, input, support_radius);
                *a += viscous;
                viscous.norm()
            })
            .reduce(|| 0.0, f64::max);
        crate::stats::record_pass(largest);
    }
}
