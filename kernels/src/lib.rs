//! Smoothing kernels for Ressac: the paper's cubic spline (eq. 4), Wendland C2 and the
//! quintic spline, each with its normalisation in 1, 2 and 3 dimensions, one file each.
//!
//! Every kernel is a [`ressac_core::kernel::Kernel`] (static in the pair loop) registered
//! with [`ressac_core::kernel_plugin!`] under its type name (`[kernel] type = "CubicSpline"`).

mod cubic_spline;
mod quintic_spline;
mod wendland_c2;

pub use cubic_spline::CubicSpline;
pub use quintic_spline::QuinticSpline;
pub use wendland_c2::WendlandC2;

/// Forces the linker to keep this crate's plugin registrations (call once from a binary that
/// only names these kernels in scene files).
pub fn link() {}
