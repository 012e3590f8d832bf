//! Time integrators for Ressac, one file each; `updates` holds the elementwise updates they
//! share.
//!
//! - [`Symplectic`]: position Verlet (drift-kick-drift) evaluated once per step at the
//!   midpoint, with the midpoint velocity and density predicted from the last two
//!   evaluations: one right-hand-side evaluation per step, second order, and no growth of
//!   the acoustic mode.
//! - [`PredictorCorrector`]: the midpoint predictor-corrector used by SPH codes since
//!   Monaghan (1989): predict to t + dt/2 with the derivatives at t, correct with the
//!   derivatives at the midpoint; two evaluations per step, second order.
//! - [`RungeKutta2`]: Heun's method (explicit trapezoid); two evaluations, second order.
//!
//! All work on flat state slices (`OdeState`), so one implementation serves 2D and 3D.

mod predictor_corrector;
mod runge_kutta2;
mod symplectic;
mod updates;

pub use predictor_corrector::PredictorCorrector;
pub use runge_kutta2::RungeKutta2;
pub use symplectic::Symplectic;

/// Forces the linker to keep this crate's plugin registrations.
pub fn link() {}
