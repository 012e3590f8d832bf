//! The benchmark cases shared by the criterion benchmarks (`benches/sph.rs`) and the
//! `step_scaling` example: the dam break (2D) and SPHERIC benchmark 2 (3D) with Ressac's
//! default plugin set at a chosen resolution, the interaction pass's input for its current
//! state, and the same pass with its plugins chosen in Rust code.

use crate::scenes::scene_text;
use ressac_core::force::{FusedPass, PassInput};
use ressac_core::kernel::KernelEval;
use ressac_core::pair_terms::{ArtificialViscosity, DensityDiffusion, WallFriction};
use ressac_core::simulation::Simulation;
use ressac_core::{DVec2, DVec3, Scene, Vector};
use ressac_kernels::WendlandC2;

/// The dimensions a benchmark case is built in: [`Scene::build_2d`] or [`Scene::build_3d`].
pub trait CaseDimension: Vector {
    /// Builds the simulation of `scene` (of this dimension).
    fn build(scene: &Scene) -> Simulation<Self>;
}

impl CaseDimension for DVec2 {
    fn build(scene: &Scene) -> Simulation<Self> {
        scene.build_2d().expect("the benchmark scene builds")
    }
}

impl CaseDimension for DVec3 {
    fn build(scene: &Scene) -> Simulation<Self> {
        scene.build_3d().expect("the benchmark scene builds")
    }
}

/// The dam break with `n` particles across the column (2n² fluid particles) and Ressac's
/// default set (Wendland C2, Tait, α = 0.1, δ-SPH with the hydrostatic correction of
/// Fourtakas, generalised walls, symplectic integrator with one evaluation per step),
/// advanced to t = 0.02 s so the column has begun to fall and the neighbourhoods are no
/// longer a perfect lattice.
pub fn dam_break(n: usize) -> (Scene, Simulation<DVec2>) {
    dam_break_with(n, &[])
}

/// [`dam_break`] with further scene overrides after Ressac's set (for example
/// `viscosity={ type = "None" }` to leave a term out).
pub fn dam_break_with(n: usize, extra: &[&str]) -> (Scene, Simulation<DVec2>) {
    case_with("dam_break.toml", 0.146 / n as f64, 0.02, extra)
}

/// The sloshing tank at the paper's finest SPH resolution (163×49 fluid particles) with
/// Ressac's set and further overrides (for example `tank.frame="tank_frame"`), advanced to
/// t = 0.02 s.
pub fn sloshing_with(extra: &[&str]) -> (Scene, Simulation<DVec2>) {
    case_with("sloshing.toml", 0.002454, 0.02, extra)
}

/// The spacings of the 3D benchmark sizes: SPHERIC benchmark 2 at dx = 0.04 m (the scene's
/// coarse setting: 10 850 fluid + 34 708 wall = 45 558 particles) and 0.02 m (85 400 fluid
/// + 128 088 wall = 213 488 particles).
pub const SPHERIC2_SPACINGS: [f64; 2] = [0.04, 0.02];

/// SPHERIC benchmark 2 (`spheric2_dam_break_3d.toml`: the MARIN dam break against a box,
/// 3.22 × 1 × 1 m, walled on five faces) at `spacing` with Ressac's set and further
/// overrides, advanced to t = 0.02 s like the 2D cases. 76 % (dx = 0.04 m) and 60 %
/// (0.02 m) of its particles are walls (four layers on five faces of a large tank; 14–39 %
/// in the 2D dam break).
pub fn spheric2_with(spacing: f64, extra: &[&str]) -> (Scene, Simulation<DVec3>) {
    case_with("spheric2_dam_break_3d.toml", spacing, 0.02, extra)
}

/// The shipped scene file `scene_file` at `spacing` with Ressac's set and `extra` overrides, advanced
/// to `start_time`.
fn case_with<V: CaseDimension>(
    scene_file: &str,
    spacing: f64,
    start_time: f64,
    extra: &[&str],
) -> (Scene, Simulation<V>) {
    crate::link_plugins();
    let mut overrides = vec![format!("resolution.spacing={spacing}")];
    overrides.extend(crate::recommended_set().expect("the embedded recommended set parses"));
    overrides.extend(extra.iter().map(|s| s.to_string()));
    let scene =
        Scene::from_toml(scene_text(scene_file), &overrides).expect("the benchmark scene parses");
    let mut sim = V::build(&scene);
    while sim.time < start_time {
        sim.advance(start_time).expect("the benchmark case runs");
    }
    (scene, sim)
}

/// The interaction pass's input for the simulation's current state, with the flags of its
/// wall model and the body acceleration at its current time.
pub fn pass_input<V: Vector>(sim: &Simulation<V>) -> PassInput<'_, V> {
    sim.system
        .pass_input(sim.system.body_acceleration(sim.time))
}

/// The interaction pass of [`dam_break`] or [`spheric2_with`] (in `V`'s dimension) with its
/// plugins chosen in Rust code instead of in the scene file (the reference of the
/// plugin-selection benchmark).
pub fn hard_coded_pass<V: Vector>(
    scene: &Scene,
) -> FusedPass<WendlandC2, ArtificialViscosity, DensityDiffusion<V>> {
    let spec = scene.force_spec();
    assert_eq!(
        scene.dimension,
        V::DIM,
        "the pass's dimension is the scene's"
    );
    FusedPass {
        kernel: KernelEval::new(WendlandC2, spec.smoothing_length, V::DIM),
        viscosity: ArtificialViscosity {
            alpha: 0.1,
            beta: 0.0,
        },
        wall_friction: WallFriction::new(spec.viscosity, spec.kinematic_viscosity),
        diffusion: DensityDiffusion {
            coefficient: 0.1 * spec.smoothing_length * spec.reference_sound_speed,
            // Fourtakas et al. (2019), with the pair's own ρ/c² (`DensityDiffusion`).
            hydrostatic_gravity: V::from_slice(&spec.gravity),
        },
        traversal: spec.traversal.resolve(V::DIM),
        description: String::new(),
    }
}
