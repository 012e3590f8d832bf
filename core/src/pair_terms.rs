//! Pair terms of the fused interaction pass: viscosity and density diffusion.
//!
//! Each term is a small `Copy` type implementing [`ViscosityTerm`] or [`DiffusionTerm`]; the
//! pass is monomorphised over the chosen pair, so an absent term ([`NoViscosity`],
//! [`NoDiffusion`]) costs nothing. The scene picks them with [`ViscosityChoice`] and
//! [`DiffusionChoice`]. Physics that does not fit these two slots (surface tension, a user's
//! own viscosity law) is an [`crate::force::ExtraPairPass`] plugin.

use crate::lanes::{F64s, VLanes};
use crate::lanes32::{F32s, VLanes32};
use crate::vector::Vector;
use serde::{Deserialize, Serialize};

/// Everything a pair term may read about the pair (i, j), seen from particle i.
#[derive(Clone, Copy, Debug)]
pub struct PairData<V: Vector> {
    /// x_i − x_j.
    pub offset: V,
    /// |x_i − x_j|².
    pub distance_squared: f64,
    /// 1 / (|x_i − x_j|² + η²), η² = 0.01 h² (the softened inverse of the viscosity and
    /// diffusion terms).
    pub inverse_softened_distance_squared: f64,
    /// ∇_i W_ij.
    pub gradient: V,
    /// v_i − v_j.
    pub relative_velocity: V,
    /// ρ_i, ρ_j.
    pub density_i: f64,
    /// ρ_j.
    pub density_j: f64,
    /// m_j.
    pub mass_j: f64,
    /// 1/ρ_j.
    pub inverse_density_j: f64,
    /// 1/(ρ_i + ρ_j).
    pub inverse_density_sum: f64,
    /// c_i.
    pub sound_speed_i: f64,
    /// c_j.
    pub sound_speed_j: f64,
    /// h.
    pub smoothing_length: f64,
    /// μ_ij = h v_ij·x_ij / (r² + η²), η² = 0.01 h² (Monaghan 1992).
    pub mu: f64,
}

/// [`PairData`] of a batch of pairs (i, j_k) sharing particle i ([`crate::lanes`]).
#[derive(Clone, Copy, Debug)]
pub struct PairLanes<V: Vector> {
    /// x_i − x_j.
    pub offset: VLanes<V>,
    /// |x_i − x_j|².
    pub distance_squared: F64s,
    /// 1 / (|x_i − x_j|² + η²).
    pub inverse_softened_distance_squared: F64s,
    /// ∇_i W_ij.
    pub gradient: VLanes<V>,
    /// v_i − v_j.
    pub relative_velocity: VLanes<V>,
    /// ρ_i.
    pub density_i: f64,
    /// ρ_j.
    pub density_j: F64s,
    /// m_j.
    pub mass_j: F64s,
    /// 1/ρ_j.
    pub inverse_density_j: F64s,
    /// 1/(ρ_i + ρ_j).
    pub inverse_density_sum: F64s,
    /// c_i.
    pub sound_speed_i: f64,
    /// c_j.
    pub sound_speed_j: F64s,
    /// h.
    pub smoothing_length: f64,
    /// μ_ij.
    pub mu: F64s,
}

impl<V: Vector> PairLanes<V> {
    /// The pair of lane k.
    #[inline(always)]
    pub fn lane(&self, k: usize) -> PairData<V> {
        PairData {
            offset: self.offset.lane(k),
            distance_squared: self.distance_squared.lane(k),
            inverse_softened_distance_squared: self.inverse_softened_distance_squared.lane(k),
            gradient: self.gradient.lane(k),
            relative_velocity: self.relative_velocity.lane(k),
            density_i: self.density_i,
            density_j: self.density_j.lane(k),
            mass_j: self.mass_j.lane(k),
            inverse_density_j: self.inverse_density_j.lane(k),
            inverse_density_sum: self.inverse_density_sum.lane(k),
            sound_speed_i: self.sound_speed_i,
            sound_speed_j: self.sound_speed_j.lane(k),
            smoothing_length: self.smoothing_length,
            mu: self.mu.lane(k),
        }
    }
}

/// [`PairLanes`] in single precision (`run.pair_precision = "F32"`): the values of
/// [`LANES32`](crate::lanes32::LANES32) pairs (i, j_k), with the positions relative to a
/// common origin ([`crate::single_precision`]).
#[derive(Clone, Copy, Debug)]
pub struct PairLanes32<V: Vector> {
    /// x_i − x_j.
    pub offset: VLanes32<V>,
    /// r².
    pub distance_squared: F32s,
    /// 1/(r² + η²).
    pub inverse_softened_distance_squared: F32s,
    /// ∇_i W_ij.
    pub gradient: VLanes32<V>,
    /// v_i − v_j.
    pub relative_velocity: VLanes32<V>,
    /// ρ_i.
    pub density_i: f32,
    /// ρ_j.
    pub density_j: F32s,
    /// ρ_j − ρ_i, from the two densities' deviations from the rest density: exact to the
    /// deviations' rounding, where the difference of the two densities rounded to `f32`
    /// near 1000 kg/m³ would be off by up to 6e-5 kg/m³.
    pub density_difference: F32s,
    /// m_j.
    pub mass_j: F32s,
    /// 1/ρ_j.
    pub inverse_density_j: F32s,
    /// 1/(ρ_i + ρ_j).
    pub inverse_density_sum: F32s,
    /// c_i.
    pub sound_speed_i: f32,
    /// c_j.
    pub sound_speed_j: F32s,
    /// h.
    pub smoothing_length: f32,
    /// μ_ij = h v_ij·x_ij / (r² + η²).
    pub mu: F32s,
}

impl<V: Vector> PairLanes32<V> {
    /// Pair k's values in `f64` (for a term without a single-precision lane form).
    #[inline(always)]
    pub fn lane(&self, k: usize) -> PairData<V> {
        let w = |x: F32s| f64::from(x.lane(k));
        PairData {
            offset: self.offset.lane(k),
            distance_squared: w(self.distance_squared),
            inverse_softened_distance_squared: w(self.inverse_softened_distance_squared),
            gradient: self.gradient.lane(k),
            relative_velocity: self.relative_velocity.lane(k),
            density_i: f64::from(self.density_i),
            density_j: w(self.density_j),
            mass_j: w(self.mass_j),
            inverse_density_j: w(self.inverse_density_j),
            inverse_density_sum: w(self.inverse_density_sum),
            sound_speed_i: f64::from(self.sound_speed_i),
            sound_speed_j: w(self.sound_speed_j),
            smoothing_length: f64::from(self.smoothing_length),
            mu: w(self.mu),
        }
    }
}

/// A viscous acceleration on particle i from particle j, in the momentum-conserving form
/// `dv_i/dt += m_j f_ij`, `dv_j/dt −= m_i f_ij`, so the pass that visits each pair once
/// ([`crate::force`]) gives both particles their share of one evaluation.
pub trait ViscosityTerm<V: Vector>: Copy + Send + Sync + 'static {
    /// `f_ij`, the pair's acceleration per unit mass of the partner (antisymmetric:
    /// `f_ji = −f_ij`). Must not read `mass_j`.
    fn pair_force(&self, pair: &PairData<V>) -> V;
    /// `f_ij` of a batch of pairs. The default evaluates [`ViscosityTerm::pair_force`] lane by
    /// lane; a lane form must give the same bits.
    #[inline(always)]
    fn pair_force_lanes(&self, pairs: &PairLanes<V>) -> VLanes<V> {
        VLanes::from_vectors(|k| self.pair_force(&pairs.lane(k)))
    }
    /// [`ViscosityTerm::pair_force`] of a single-precision batch. The default evaluates the
    /// `f64` form pair by pair and rounds it; the built-in terms have `f32` lane forms.
    #[inline(always)]
    fn pair_force_lanes32(&self, pairs: &PairLanes32<V>) -> VLanes32<V> {
        let forces: [V; crate::lanes32::LANES32] =
            std::array::from_fn(|k| self.pair_force(&pairs.lane(k)));
        VLanes32::from_vectors(|k| forces[k])
    }
    /// Contribution to dv_i/dt: `m_j f_ij`.
    #[inline(always)]
    fn acceleration(&self, pair: &PairData<V>) -> V {
        self.pair_force(pair) * pair.mass_j
    }
}

/// A density-diffusion term (fluid–fluid pairs only) in the conservative form
/// `dρ_i/dt += φ_ij m_j/ρ_j`, `dρ_j/dt −= φ_ij m_i/ρ_i`.
pub trait DiffusionTerm<V: Vector>: Copy + Send + Sync + 'static {
    /// `φ_ij`, the pair's density flux (antisymmetric: `φ_ji = −φ_ij`). Must not read
    /// `mass_j`.
    fn density_flux(&self, pair: &PairData<V>) -> f64;
    /// `φ_ij` of a batch of pairs. The default evaluates [`DiffusionTerm::density_flux`] lane
    /// by lane; a lane form must give the same bits.
    #[inline(always)]
    fn density_flux_lanes(&self, pairs: &PairLanes<V>) -> F64s {
        F64s::from_fn(|k| self.density_flux(&pairs.lane(k)))
    }
    /// [`DiffusionTerm::density_flux`] of a single-precision batch (default: the `f64` form
    /// pair by pair, rounded).
    #[inline(always)]
    fn density_flux_lanes32(&self, pairs: &PairLanes32<V>) -> F32s {
        F32s::from_fn(|k| self.density_flux(&pairs.lane(k)) as f32)
    }
    /// Contribution to dρ_i/dt: `φ_ij m_j/ρ_j`.
    #[inline(always)]
    fn density_rate(&self, pair: &PairData<V>) -> f64 {
        self.density_flux(pair) * pair.mass_j * pair.inverse_density_j
    }
}

/// No viscosity.
#[derive(Clone, Copy, Debug)]
pub struct NoViscosity;
impl<V: Vector> ViscosityTerm<V> for NoViscosity {
    #[inline(always)]
    fn pair_force(&self, _: &PairData<V>) -> V {
        V::ZERO
    }
    #[inline(always)]
    fn pair_force_lanes(&self, _: &PairLanes<V>) -> VLanes<V> {
        VLanes::splat(V::ZERO)
    }
    #[inline(always)]
    fn pair_force_lanes32(&self, _: &PairLanes32<V>) -> VLanes32<V> {
        VLanes32::zero()
    }
}

/// Monaghan's artificial viscosity (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30):
/// `Π_ij = (−α c̄ μ_ij + β μ_ij²) / ρ̄` for approaching pairs, `dv_i/dt += −m_j Π_ij ∇_i W_ij`.
#[derive(Clone, Copy, Debug)]
pub struct ArtificialViscosity {
    /// Linear coefficient α.
    pub alpha: f64,
    /// Quadratic coefficient β.
    pub beta: f64,
}
impl<V: Vector> ViscosityTerm<V> for ArtificialViscosity {
    #[inline(always)]
    fn pair_force(&self, p: &PairData<V>) -> V {
        // Only approaching pairs (μ_ij < 0) are damped. min(μ, 0) makes Π vanish for the
        // others without a branch: approaching and receding pairs alternate unpredictably,
        // and a mispredicted branch per pair cost more than the arithmetic it skipped.
        let mu = p.mu.min(0.0);
        let c_mean = 0.5 * (p.sound_speed_i + p.sound_speed_j);
        // 1/ρ̄ = 2/(ρ_i + ρ_j).
        let pi = (-self.alpha * c_mean * mu + self.beta * mu * mu) * (2.0 * p.inverse_density_sum);
        p.gradient * (-pi)
    }
    #[inline(always)]
    fn pair_force_lanes(&self, p: &PairLanes<V>) -> VLanes<V> {
        let mu = p.mu.min(F64s::splat(0.0));
        let c_mean = 0.5 * (p.sound_speed_i + p.sound_speed_j);
        let pi = (-self.alpha * c_mean * mu + self.beta * mu * mu) * (2.0 * p.inverse_density_sum);
        p.gradient.scale(-pi)
    }
    #[inline(always)]
    fn pair_force_lanes32(&self, p: &PairLanes32<V>) -> VLanes32<V> {
        let (alpha, beta) = (self.alpha as f32, self.beta as f32);
        let mu = p.mu.min(F32s::splat(0.0));
        let c_mean = 0.5 * (p.sound_speed_i + p.sound_speed_j);
        let pi = (-alpha * c_mean * mu + beta * mu * mu) * (2.0 * p.inverse_density_sum);
        p.gradient.scale(-pi)
    }
}

/// Laminar viscosity in the form of Lo & Shao (2002), after Morris et al. (1997):
/// `dv_i/dt += m_j 4ν (x_ij·∇_i W_ij) / ((ρ_i + ρ_j)(r² + η²)) v_ij`.
#[derive(Clone, Copy, Debug)]
pub struct LaminarViscosity {
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
}
impl<V: Vector> ViscosityTerm<V> for LaminarViscosity {
    #[inline(always)]
    fn pair_force(&self, p: &PairData<V>) -> V {
        let coef = 4.0
            * self.kinematic_viscosity
            * p.offset.dot(p.gradient)
            * p.inverse_softened_distance_squared
            * p.inverse_density_sum;
        p.relative_velocity * coef
    }
    #[inline(always)]
    fn pair_force_lanes(&self, p: &PairLanes<V>) -> VLanes<V> {
        let coef = 4.0
            * self.kinematic_viscosity
            * p.offset.dot(p.gradient)
            * p.inverse_softened_distance_squared
            * p.inverse_density_sum;
        p.relative_velocity.scale(coef)
    }
    #[inline(always)]
    fn pair_force_lanes32(&self, p: &PairLanes32<V>) -> VLanes32<V> {
        let coef = (4.0 * self.kinematic_viscosity as f32)
            * p.offset.dot(p.gradient)
            * p.inverse_softened_distance_squared
            * p.inverse_density_sum;
        p.relative_velocity.scale(coef)
    }
}

/// The viscous stress between a fluid particle and the wall particles of a no-slip wall: the
/// fluid's physical viscosity in the laminar form of [`LaminarViscosity`], with the wall
/// particle's viscous velocity (the extrapolated no-slip velocity of Adami et al. 2012 for
/// generalised walls, the wall's own velocity otherwise), plus `scene_term_factor` times the
/// scene's viscosity term (the artificial viscosity's `wall_factor`, 0 by default). A
/// free-slip wall has no viscous interaction at all.
#[derive(Clone, Copy, Debug)]
pub struct WallFriction {
    /// The physical (laminar) part, ν of the fluid.
    pub laminar: LaminarViscosity,
    /// Factor of the scene's viscosity term at walls.
    pub scene_term_factor: f64,
}

impl WallFriction {
    /// The wall friction of a scene's viscosity choice and its fluid's ν.
    pub fn new(viscosity: ViscosityChoice, kinematic_viscosity: f64) -> Self {
        Self {
            laminar: LaminarViscosity {
                kinematic_viscosity,
            },
            scene_term_factor: match viscosity {
                ViscosityChoice::Artificial { wall_factor, .. } => wall_factor,
                // The laminar term is the physical part itself: not counted twice.
                ViscosityChoice::Laminar | ViscosityChoice::None => 0.0,
            },
        }
    }
}

/// No density diffusion.
#[derive(Clone, Copy, Debug)]
pub struct NoDiffusion;
impl<V: Vector> DiffusionTerm<V> for NoDiffusion {
    #[inline(always)]
    fn density_flux(&self, _: &PairData<V>) -> f64 {
        0.0
    }
    #[inline(always)]
    fn density_flux_lanes(&self, _: &PairLanes<V>) -> F64s {
        F64s::splat(0.0)
    }
    #[inline(always)]
    fn density_flux_lanes32(&self, _: &PairLanes32<V>) -> F32s {
        F32s::splat(0.0)
    }
}

/// δ-SPH density diffusion of Molteni & Colagrossi (2009, Comput. Phys. Commun. 180):
/// `dρ_i/dt += δ h c0 Σ_j 2 (ρ_j − ρ_i) (x_j − x_i)·∇_i W_ij / (r² + η²) · m_j/ρ_j`,
/// optionally with the hydrostatic part of ρ_j − ρ_i removed (Fourtakas et al. 2019,
/// Comput. Fluids 190), which keeps still water in hydrostatic balance.
///
/// The hydrostatic part is taken with the pair's own compressibility: at rest dp/dz = −ρ g
/// and dp = c² dρ, so dρ/dz = −ρ g / c², and the pair's difference is
/// `½ (ρ_i/c_i² + ρ_j/c_j²) g·(x_j − x_i)` (symmetric in i and j, so the flux stays
/// antisymmetric). The gradient ρ0 g / c0² of the incompressible limit is too steep by
/// (ρ/ρ0)^(γ−2) with Tait's law, 5 % at the floor of a tank whose water is compressed by 1 %
/// (c0 = 10 √(g h)), and still water's floor pressure then crept up by 0.07 % of ρ g h a
/// second (docs/validation.md).
#[derive(Clone, Copy, Debug)]
pub struct DensityDiffusion<V: Vector> {
    /// δ h c0.
    pub coefficient: f64,
    /// g for the hydrostatic correction, or zero without it.
    pub hydrostatic_gravity: V,
}
impl<V: Vector> DiffusionTerm<V> for DensityDiffusion<V> {
    #[inline(always)]
    fn density_flux(&self, p: &PairData<V>) -> f64 {
        // ρ_j − ρ_i of a fluid at hydrostatic rest: ½ (ρ_i/c_i² + ρ_j/c_j²) g·(x_j − x_i).
        let compressibility = 0.5
            * (p.density_i / (p.sound_speed_i * p.sound_speed_i)
                + p.density_j / (p.sound_speed_j * p.sound_speed_j));
        let hydrostatic = -self.hydrostatic_gravity.dot(p.offset) * compressibility;
        let difference = p.density_j - p.density_i - hydrostatic;
        // (x_j − x_i)·∇_i W_ij = −x_ij·∇_i W_ij (positive for a decreasing kernel).
        let projection = -p.offset.dot(p.gradient) * p.inverse_softened_distance_squared;
        self.coefficient * 2.0 * difference * projection
    }
    #[inline(always)]
    fn density_flux_lanes(&self, p: &PairLanes<V>) -> F64s {
        let compressibility = F64s::splat(0.5)
            * (F64s::splat(p.density_i / (p.sound_speed_i * p.sound_speed_i))
                + p.density_j / (p.sound_speed_j * p.sound_speed_j));
        let hydrostatic = -VLanes::splat(self.hydrostatic_gravity).dot(p.offset) * compressibility;
        let difference = p.density_j - p.density_i - hydrostatic;
        let projection = -p.offset.dot(p.gradient) * p.inverse_softened_distance_squared;
        self.coefficient * 2.0 * difference * projection
    }
    #[inline(always)]
    fn density_flux_lanes32(&self, p: &PairLanes32<V>) -> F32s {
        let compressibility = F32s::splat(0.5)
            * (F32s::splat(p.density_i / (p.sound_speed_i * p.sound_speed_i))
                + p.density_j / (p.sound_speed_j * p.sound_speed_j));
        let hydrostatic =
            -VLanes32::splat_vector(self.hydrostatic_gravity).dot(p.offset) * compressibility;
        let difference = p.density_difference - hydrostatic;
        let projection = -p.offset.dot(p.gradient) * p.inverse_softened_distance_squared;
        (2.0 * self.coefficient as f32) * difference * projection
    }
}

/// The viscosity named in a scene (`[viscosity] type = "Artificial"`).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "type", deny_unknown_fields)]
pub enum ViscosityChoice {
    /// No viscosity.
    None,
    /// Monaghan's artificial viscosity, between fluid particles (a numerical stabiliser).
    Artificial {
        /// α (typical 0.01–0.1).
        alpha: f64,
        /// β (usually 0 for free-surface flow).
        #[serde(default)]
        beta: f64,
        /// Factor of the artificial viscosity between fluid and wall particles of a no-slip
        /// wall (default 0: none; DualSPHysics calls it ViscoBoundFactor). The friction of a
        /// no-slip wall is the fluid's physical viscosity ([`WallFriction`]); an artificial
        /// viscosity at the wall acts as a strong, resolution-dependent friction.
        #[serde(default)]
        wall_factor: f64,
    },
    /// Laminar viscosity with the fluid's kinematic viscosity (`physics.kinematic_viscosity`).
    Laminar,
}

/// The density diffusion named in a scene (`[density_diffusion] type = "MolteniColagrossi"`).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "type", deny_unknown_fields)]
pub enum DiffusionChoice {
    /// No density diffusion.
    None,
    /// Molteni & Colagrossi (2009).
    MolteniColagrossi {
        /// δ (typical 0.1).
        delta: f64,
    },
    /// Molteni & Colagrossi with the hydrostatic correction of Fourtakas et al. (2019).
    Fourtakas {
        /// δ (typical 0.1).
        delta: f64,
    },
}

impl ViscosityChoice {
    /// Checks α and β.
    pub fn validate(&self) -> Result<(), crate::SceneError> {
        if let ViscosityChoice::Artificial {
            alpha,
            beta,
            wall_factor,
        } = *self
        {
            crate::error::check_non_negative("viscosity.alpha", alpha)?;
            crate::error::check_non_negative("viscosity.beta", beta)?;
            crate::error::check_non_negative("viscosity.wall_factor", wall_factor)?;
        }
        Ok(())
    }

    /// The kinematic viscosity that limits the time step (`dt ≤ 0.125 h² / ν`): the fluid's
    /// `nu` for the laminar term, none for the artificial viscosity, whose limit is part of
    /// the CFL criterion through the sound speed.
    pub fn time_step_viscosity(&self, nu: f64) -> f64 {
        match self {
            ViscosityChoice::Laminar => nu,
            _ => 0.0,
        }
    }
}

impl DiffusionChoice {
    /// Checks δ.
    pub fn validate(&self) -> Result<(), crate::SceneError> {
        match *self {
            DiffusionChoice::MolteniColagrossi { delta } | DiffusionChoice::Fourtakas { delta } => {
                crate::error::check_non_negative("density_diffusion.delta", delta)
            }
            DiffusionChoice::None => Ok(()),
        }
    }
}
