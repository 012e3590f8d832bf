//! Smoothing kernels: the static [`Kernel`] trait used inside the pair loop and
//! [`KernelEval`], a kernel bound to a smoothing length and a dimension. A kernel's name in a
//! scene file is [`crate::plugin::KernelPlugin`].
//!
//! A kernel is written as `W(r, h) = σ_d / h^d · f(q)` with `q = r / h`, where `f` is the
//! dimensionless shape and `σ_d` the normalisation that makes `∫ W dV = 1` in `d` dimensions.
//! Its gradient is `∇_i W_ij = σ_d / h^(d+1) · f'(q) · (x_i − x_j) / r`.

use crate::lanes::F64s;
use crate::lanes32::F32s;
use std::fmt::Debug;

/// A smoothing kernel shape. Implementations are small `Copy` values: the pair loop is
/// monomorphised over them, so every call inlines.
pub trait Kernel: Copy + Send + Sync + Debug + 'static {
    /// Support radius in units of h: `f(q) = 0` for `q ≥ support()`.
    fn support(&self) -> f64;
    /// The dimensionless shape `f(q)`.
    fn shape(&self, q: f64) -> f64;
    /// Its derivative `f'(q)`.
    fn shape_derivative(&self, q: f64) -> f64;
    /// `f'(q) / q` for `q > 0`, the form the pair loop needs (`∇W` is along `x_ij / r`).
    /// The default divides; a kernel whose `f'` has a factor q (Wendland C2, the cubic
    /// spline's inner branch) overrides it to save a division per pair.
    #[inline(always)]
    fn shape_derivative_over_q(&self, q: f64) -> f64 {
        self.shape_derivative(q) / q
    }
    /// [`Kernel::shape_derivative_over_q`] of a batch of pairs ([`crate::lanes`]). The default
    /// evaluates it lane by lane; a kernel without branches inside its support can override
    /// it with lane arithmetic that the compiler vectorises (it must give the same bits).
    #[inline(always)]
    fn shape_derivative_over_q_lanes(&self, q: F64s) -> F64s {
        F64s::from_fn(|k| self.shape_derivative_over_q(q.lane(k)))
    }
    /// [`Kernel::shape_derivative_over_q`] of a single-precision batch
    /// (`run.pair_precision = "F32"`). The default evaluates the `f64` form lane by lane and
    /// rounds it; a kernel can override it with `f32` lane arithmetic.
    #[inline(always)]
    fn shape_derivative_over_q_lanes32(&self, q: F32s) -> F32s {
        F32s::from_fn(|k| self.shape_derivative_over_q(f64::from(q.lane(k))) as f32)
    }
    /// Normalisation `σ_d` for `dim` = 1, 2 or 3 dimensions.
    fn normalisation(&self, dim: usize) -> f64;
}

/// A kernel with its smoothing length and dimension folded into constants.
#[derive(Clone, Copy, Debug)]
pub struct KernelEval<K: Kernel> {
    /// The kernel shape.
    pub kernel: K,
    /// Smoothing length h.
    pub h: f64,
    inv_h: f64,
    value_scale: f64,
    /// `σ_d / h^(d+2)`: F(r) = this · f'(q)/q.
    gradient_over_q_scale: f64,
    /// Support radius in metres (support() · h).
    pub radius: f64,
    /// Its square.
    pub radius_squared: f64,
}

impl<K: Kernel> KernelEval<K> {
    /// Binds `kernel` to smoothing length `h` in `dim` dimensions.
    pub fn new(kernel: K, h: f64, dim: usize) -> Self {
        let sigma = kernel.normalisation(dim);
        let radius = kernel.support() * h;
        Self {
            kernel,
            h,
            inv_h: 1.0 / h,
            value_scale: sigma / h.powi(dim as i32),
            gradient_over_q_scale: sigma / h.powi(dim as i32 + 2),
            radius,
            radius_squared: radius * radius,
        }
    }

    /// `W(r)`.
    #[inline(always)]
    pub fn value(&self, r: f64) -> f64 {
        self.value_scale * self.kernel.shape(r * self.inv_h)
    }

    /// The scalar `F(r)` such that `∇_i W_ij = F(r) · (x_i − x_j)`; zero at r = 0.
    /// `F = σ_d / h^(d+1) · f'(q) / r = σ_d / h^(d+2) · f'(q) / q`.
    #[inline(always)]
    pub fn gradient_factor(&self, r: f64) -> f64 {
        if r <= 0.0 {
            return 0.0;
        }
        self.gradient_over_q_scale * self.kernel.shape_derivative_over_q(r * self.inv_h)
    }

    /// [`KernelEval::gradient_factor`] of a batch of pairs.
    #[inline(always)]
    pub fn gradient_factor_lanes(&self, r: F64s) -> F64s {
        let factor =
            self.gradient_over_q_scale * self.kernel.shape_derivative_over_q_lanes(r * self.inv_h);
        r.gt(F64s::splat(0.0)).select(factor, F64s::splat(0.0))
    }

    /// [`KernelEval::gradient_factor`] of a single-precision batch, with the constants
    /// rounded to `f32`.
    #[inline(always)]
    pub fn gradient_factor_lanes32(&self, r: F32s) -> F32s {
        let q = r * (self.inv_h as f32);
        let factor =
            (self.gradient_over_q_scale as f32) * self.kernel.shape_derivative_over_q_lanes32(q);
        r.gt(F32s::splat(0.0)).select(factor, F32s::splat(0.0))
    }
}

/// The dimension-erased view of a kernel, for code outside the pair loop (gauges, reports,
/// test helpers). Every [`Kernel`] has it.
pub trait DynKernel: Send + Sync + Debug {
    /// Support radius in units of h.
    fn support_dyn(&self) -> f64;
    /// The shape `f(q)`.
    fn shape_dyn(&self, q: f64) -> f64;
    /// The derivative `f'(q)`.
    fn shape_derivative_dyn(&self, q: f64) -> f64;
    /// The normalisation `σ_d`.
    fn normalisation_dyn(&self, dim: usize) -> f64;
    /// `W(r, h)` in `dim` dimensions.
    fn value_dyn(&self, r: f64, h: f64, dim: usize) -> f64 {
        self.normalisation_dyn(dim) / h.powi(dim as i32) * self.shape_dyn(r / h)
    }
}

impl<K: Kernel> DynKernel for K {
    fn support_dyn(&self) -> f64 {
        self.support()
    }
    fn shape_dyn(&self, q: f64) -> f64 {
        self.shape(q)
    }
    fn shape_derivative_dyn(&self, q: f64) -> f64 {
        self.shape_derivative(q)
    }
    fn normalisation_dyn(&self, dim: usize) -> f64 {
        self.normalisation(dim)
    }
}
