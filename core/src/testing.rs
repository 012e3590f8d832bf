//! Reusable checks for plugin authors: kernel normalisation, lattice moments, gradient
//! consistency, and [`OscillatorSystem`], an ODE system with a known solution for
//! integrators. Ressac's own tests use them; a user's plugins should pass them too.
//!
//! ```
//! use ressac_core::kernel::Kernel;
//! use ressac_core::testing::{radial_integral, lattice_moments, gradient_consistency};
//!
//! #[derive(Clone, Copy, Debug)]
//! struct Gaussian; // truncated at q = 3, normalised to the untruncated integral
//! impl Kernel for Gaussian {
//!     fn support(&self) -> f64 { 3.0 }
//!     fn shape(&self, q: f64) -> f64 { if q < 3.0 { (-q * q).exp() } else { 0.0 } }
//!     fn shape_derivative(&self, q: f64) -> f64 { if q < 3.0 { -2.0 * q * (-q * q).exp() } else { 0.0 } }
//!     fn normalisation(&self, dim: usize) -> f64 { std::f64::consts::PI.powf(-(dim as f64) / 2.0) }
//! }
//! // Truncation at q = 3 loses about 1e-4 of the mass in 2D.
//! assert!((radial_integral(&Gaussian, 2) - 1.0).abs() < 2e-4);
//! let m = lattice_moments(&Gaussian, 2, 1.3);
//! assert!((m.moment[0][0] + 1.0).abs() < 1e-2);
//! assert!(gradient_consistency(&Gaussian) < 1e-6);
//! ```

use crate::error::RunError;
use crate::integrator::{Integrator, OdeState, OdeSystem};
use crate::kernel::DynKernel;
use std::f64::consts::PI;

/// `∫ W dV` over the support in `dim` dimensions, by composite Simpson quadrature in r
/// (h = 1; the result does not depend on h).
pub fn radial_integral(kernel: &dyn DynKernel, dim: usize) -> f64 {
    let support = kernel.support_dyn();
    let pieces = (support.ceil() as usize).max(1);
    let intervals = 2000; // per unit of q, even
    let mut total = 0.0;
    // Integrate piece by piece between integer q so kinks sit on nodes.
    for piece in 0..pieces {
        let a = piece as f64;
        let b = ((piece + 1) as f64).min(support);
        if b <= a {
            continue;
        }
        let step = (b - a) / intervals as f64;
        let f = |r: f64| {
            let shell = match dim {
                1 => 2.0,
                2 => 2.0 * PI * r,
                _ => 4.0 * PI * r * r,
            };
            shell * kernel.value_dyn(r, 1.0, dim)
        };
        let mut sum = f(a) + f(b);
        for k in 1..intervals {
            let r = a + k as f64 * step;
            sum += if k % 2 == 1 { 4.0 } else { 2.0 } * f(r);
        }
        total += sum * step / 3.0;
    }
    total
}

/// Sums over a regular lattice of spacing dx = h / `h_over_dx` around a lattice point i:
/// `Σ V_j W_ij` (≈ 1), `Σ V_j ∇W_ij` (= 0 by symmetry) and `Σ V_j (x_j − x_i) ⊗ ∇W_ij`
/// (≈ −I), where `∇W_ij` is the kernel gradient evaluated at `x_j − x_i` (that is `∇_j W_ij`;
/// with `∇_i W_ij` the same moment is `+I`).
#[derive(Clone, Debug)]
pub struct LatticeMoments {
    /// `Σ V_j W_ij`.
    pub sum_w: f64,
    /// `Σ V_j ∇_i W_ij`.
    pub sum_gradient: [f64; 3],
    /// `Σ V_j (x_j − x_i)_a (∇W(x_j − x_i))_b`.
    pub moment: [[f64; 3]; 3],
}

/// The lattice sums of [`LatticeMoments`] for `kernel` in `dim` dimensions.
pub fn lattice_moments(kernel: &dyn DynKernel, dim: usize, h_over_dx: f64) -> LatticeMoments {
    let h = 1.0;
    let dx = h / h_over_dx;
    let volume = dx.powi(dim as i32);
    let reach = (kernel.support_dyn() * h_over_dx).ceil() as i64 + 1;
    let mut out = LatticeMoments {
        sum_w: 0.0,
        sum_gradient: [0.0; 3],
        moment: [[0.0; 3]; 3],
    };
    let range = |active: bool| if active { -reach..=reach } else { 0..=0 };
    for k in range(dim >= 3) {
        for j in range(dim >= 2) {
            for i in range(true) {
                // x_j − x_i for the neighbour at lattice offset (i, j, k)
                let offset = [i as f64 * dx, j as f64 * dx, k as f64 * dx];
                let r =
                    (offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2]).sqrt();
                out.sum_w += volume * kernel.value_dyn(r, h, dim);
                if r == 0.0 {
                    continue;
                }
                // ∇W(x_j − x_i) = W'(r) (x_j − x_i) / r
                let dw = kernel.normalisation_dyn(dim) / h.powi(dim as i32 + 1)
                    * kernel.shape_derivative_dyn(r / h);
                let gradient = [dw * offset[0] / r, dw * offset[1] / r, dw * offset[2] / r];
                for (a, row) in out.moment.iter_mut().enumerate() {
                    out.sum_gradient[a] += volume * gradient[a];
                    for (entry, g) in row.iter_mut().zip(gradient) {
                        *entry += volume * offset[a] * g;
                    }
                }
            }
        }
    }
    out
}

/// Largest difference between `f'(q)` and a central finite difference of `f(q)` over the
/// support (away from the breakpoints at integer q), relative to `max |f'|`.
pub fn gradient_consistency(kernel: &dyn DynKernel) -> f64 {
    let support = kernel.support_dyn();
    let e = 1e-6;
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for k in 1..1000 {
        let q = support * k as f64 / 1000.0;
        if (q - q.round()).abs() < 1e-3 {
            continue;
        }
        let fd = (kernel.shape_dyn(q + e) - kernel.shape_dyn(q - e)) / (2.0 * e);
        let exact = kernel.shape_derivative_dyn(q);
        worst = worst.max((fd - exact).abs());
        scale = scale.max(exact.abs());
    }
    worst / scale.max(1e-300)
}

/// A small ODE system with a known solution, for integrator tests (Ressac's and a user's):
/// per velocity slot `i` a spring `v̇_i = −ω_i² x_i` (ω = 0: none); per density slot `k` an
/// acoustic pair with the velocity slot `sound_slot[k]`, `v̇ += κ_k (1 − ρ_k)`,
/// `ρ̇_k = κ_k v − λ_k (ρ_k − 1)` (the linearised continuity and momentum equations of a
/// sound wave, with an optional decay rate λ). It counts its evaluations.
#[derive(Clone, Debug, Default)]
pub struct OscillatorSystem {
    /// Positions, one value per velocity slot.
    pub position: Vec<f64>,
    /// Velocities.
    pub velocity: Vec<f64>,
    /// Densities.
    pub density: Vec<f64>,
    /// Accelerations of the last evaluation.
    pub acceleration: Vec<f64>,
    /// Density rates of the last evaluation.
    pub density_rate: Vec<f64>,
    /// Spring frequency ω of each velocity slot.
    pub spring: Vec<f64>,
    /// Coupling κ of each density slot with its velocity slot.
    pub sound: Vec<f64>,
    /// The velocity slot each density slot is coupled to.
    pub sound_slot: Vec<usize>,
    /// Decay rate λ of each density slot.
    pub decay: Vec<f64>,
    /// Whether the derivatives belong to the current state.
    pub current: bool,
    /// Evaluations so far.
    pub evaluations: usize,
}

impl OscillatorSystem {
    /// Springs of frequencies `spring` started at `position` and `velocity`, and no density.
    pub fn springs(spring: &[f64], position: &[f64], velocity: &[f64]) -> Self {
        let n = spring.len();
        Self {
            position: position.to_vec(),
            velocity: velocity.to_vec(),
            acceleration: vec![0.0; n],
            spring: spring.to_vec(),
            ..Self::default()
        }
    }

    /// Adds a density slot started at `density`, coupled to velocity slot `slot` by κ and
    /// decaying at λ.
    pub fn with_density(mut self, density: f64, slot: usize, kappa: f64, lambda: f64) -> Self {
        self.density.push(density);
        self.density_rate.push(0.0);
        self.sound.push(kappa);
        self.sound_slot.push(slot);
        self.decay.push(lambda);
        self
    }

    /// `½ (v_i² + ω_i² x_i²)`.
    pub fn spring_energy(&self, i: usize) -> f64 {
        0.5 * (self.velocity[i].powi(2) + (self.spring[i] * self.position[i]).powi(2))
    }

    /// `½ (v² + (ρ_k − 1)²)` of density slot k and its velocity slot.
    pub fn sound_energy(&self, k: usize) -> f64 {
        0.5 * (self.velocity[self.sound_slot[k]].powi(2) + (self.density[k] - 1.0).powi(2))
    }

    /// Reorders the slots as a sort by cell would (one velocity and one density slot per
    /// particle, each density slot coupled to its own particle), and tells the integrator.
    pub fn permute(&mut self, order: &[u32], integrator: &mut dyn Integrator) {
        for field in [
            &mut self.position,
            &mut self.velocity,
            &mut self.density,
            &mut self.acceleration,
            &mut self.density_rate,
            &mut self.spring,
            &mut self.sound,
            &mut self.decay,
        ] {
            let old = field.clone();
            for (k, &from) in order.iter().enumerate() {
                field[k] = old[from as usize];
            }
        }
        integrator.reorder(0, order, 1);
    }
}

impl OdeSystem for OscillatorSystem {
    fn state(&mut self) -> OdeState<'_> {
        OdeState {
            position: &mut self.position,
            velocity: &mut self.velocity,
            density: &mut self.density,
            acceleration: &self.acceleration,
            density_rate: &self.density_rate,
        }
    }
    fn evaluate(&mut self, _t: f64) -> Result<(), RunError> {
        for (i, a) in self.acceleration.iter_mut().enumerate() {
            *a = -self.spring[i] * self.spring[i] * self.position[i];
        }
        for k in 0..self.density.len() {
            let slot = self.sound_slot[k];
            let excess = self.density[k] - 1.0;
            self.acceleration[slot] -= self.sound[k] * excess;
            self.density_rate[k] = self.sound[k] * self.velocity[slot] - self.decay[k] * excess;
        }
        self.current = true;
        self.evaluations += 1;
        Ok(())
    }
    fn derivatives_current(&self) -> bool {
        self.current
    }
}
