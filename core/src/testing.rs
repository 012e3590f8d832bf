//! Reusable checks for plugin authors: kernel normalisation, lattice moments and gradient
//! consistency. Ressac's own kernel tests use them; a user's kernel should pass them too.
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
