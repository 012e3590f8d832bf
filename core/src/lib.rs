//! # Ressac core
//!
//! The core of Ressac, a weakly-compressible SPH (WCSPH) framework for free-surface flow:
//! the particle store, neighbour search, the plugin traits, the fused interaction pass,
//! time-step control, scenes and their validation, the simulation loop, gauges and output.
//!
//! Physics comes in plugins behind traits:
//! - [`kernel::Kernel`] (static in the pair loop) and [`plugin::KernelPlugin`] (its name in a
//!   scene file, registered with [`kernel_plugin!`]),
//! - [`eos::EquationOfState`] (evaluated once per particle, batched),
//! - [`integrator::Integrator`],
//! - [`wall::WallPlugin`] / [`wall::WallModel`],
//! - [`pair_terms::ViscosityTerm`] and [`pair_terms::DiffusionTerm`] (static in the pair loop),
//!   [`force::ExtraPairPass`] for any other pair physics,
//! - [`motion::Motion`] and [`gauges::GaugePlugin`].
//!
//! Scene files name plugins by their `type` through typetag; a plugin defined in a user's
//! crate registers itself the same way and is found by name once that crate is linked;
//! [`catalogue`] lists them all with their parameters. A run can be checkpointed and
//! continued ([`checkpoint`]).

pub mod catalogue;
pub mod checkpoint;
pub mod eos;
pub mod error;
pub mod force;
pub mod gauges;
pub mod guide;
pub mod integrator;
pub mod kernel;
pub mod lanes;
pub mod lanes32;
pub mod motion;
pub mod neighbours;
pub mod output;
pub mod pair_terms;
pub mod parallel;
pub mod parameters;
pub mod particles;
pub mod plugin;
pub mod run;
pub mod scene;
pub mod simulation;
pub mod single_precision;
pub mod summary;
pub mod testing;
pub mod two_phase;
pub mod vector;
pub mod wall;
pub mod watchdogs;

pub use error::{Error, RunError, SceneError};
pub use glam::{DVec2, DVec3};
pub use scene::Scene;
pub use simulation::Simulation;
pub use vector::Vector;
