//! Smoothing kernels for Ressac: the paper's cubic spline (eq. 4), Wendland C2 and the
//! quintic spline, each with its normalisation in 1, 2 and 3 dimensions.
//!
//! Every kernel is a [`ressac_core::kernel::Kernel`] (static in the pair loop) and a
//! [`ressac_core::kernel::KernelPlugin`] named in scene files by its type name
//! (`[kernel] type = "CubicSpline"`).

use ressac_core::force::{ForceModel, ForceSpec};
use ressac_core::kernel::{Kernel, KernelPlugin};
use ressac_core::{DVec2, DVec3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Forces the linker to keep this crate's plugin registrations (call once from a binary that
/// only names these kernels in scene files).
pub fn link() {}

/// The cubic B-spline of Monaghan & Lattanzio (1985), the paper's eq. (4):
/// `f(q) = 2/3 − q² + q³/2` for `q < 1`, `(2 − q)³/6` for `1 ≤ q < 2`; support 2h.
/// Normalisation: 1 (1D), 15/(7π) (2D), 3/(2π) (3D).
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CubicSpline;

impl Kernel for CubicSpline {
    #[inline(always)]
    fn support(&self) -> f64 {
        2.0
    }
    #[inline(always)]
    fn shape(&self, q: f64) -> f64 {
        if q < 1.0 {
            2.0 / 3.0 - q * q + 0.5 * q * q * q
        } else if q < 2.0 {
            let t = 2.0 - q;
            t * t * t / 6.0
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn shape_derivative(&self, q: f64) -> f64 {
        if q < 1.0 {
            -2.0 * q + 1.5 * q * q
        } else if q < 2.0 {
            let t = 2.0 - q;
            -0.5 * t * t
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn shape_derivative_over_q(&self, q: f64) -> f64 {
        if q < 1.0 {
            -2.0 + 1.5 * q
        } else if q < 2.0 {
            let t = 2.0 - q;
            -0.5 * t * t / q
        } else {
            0.0
        }
    }
    fn normalisation(&self, dim: usize) -> f64 {
        match dim {
            1 => 1.0,
            2 => 15.0 / (7.0 * PI),
            _ => 3.0 / (2.0 * PI),
        }
    }
}

/// The Wendland C2 kernel (Wendland 1995), in the scaling with support 2h:
/// `f(q) = (1 − q/2)⁴ (2q + 1)` for `q < 2`. Normalisation: 7/(4π) (2D), 21/(16π) (3D); in 1D
/// the same polynomial is normalised by 3/4 (the 1D Wendland C2 is a different polynomial;
/// this kernel is meant for 2D and 3D).
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WendlandC2;

impl Kernel for WendlandC2 {
    #[inline(always)]
    fn support(&self) -> f64 {
        2.0
    }
    #[inline(always)]
    fn shape(&self, q: f64) -> f64 {
        if q < 2.0 {
            let t = 1.0 - 0.5 * q;
            let t2 = t * t;
            t2 * t2 * (2.0 * q + 1.0)
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn shape_derivative(&self, q: f64) -> f64 {
        if q < 2.0 {
            // d/dq [(1 − q/2)⁴ (2q + 1)] = −5 q (1 − q/2)³
            let t = 1.0 - 0.5 * q;
            -5.0 * q * t * t * t
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn shape_derivative_over_q(&self, q: f64) -> f64 {
        if q < 2.0 {
            let t = 1.0 - 0.5 * q;
            -5.0 * t * t * t
        } else {
            0.0
        }
    }
    fn normalisation(&self, dim: usize) -> f64 {
        match dim {
            // ∫_{-2}^{2} (1 − |q|/2)⁴ (2|q| + 1) dq = 4/3.
            1 => 0.75,
            2 => 7.0 / (4.0 * PI),
            _ => 21.0 / (16.0 * PI),
        }
    }
}

/// The quintic spline of Morris et al. (1997):
/// `f(q) = (3 − q)⁵ − 6 (2 − q)⁵ + 15 (1 − q)⁵` (terms present while their base is positive);
/// support 3h. Normalisation: 1/120 (1D), 7/(478π) (2D), 1/(120π) (3D).
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuinticSpline;

impl Kernel for QuinticSpline {
    #[inline(always)]
    fn support(&self) -> f64 {
        3.0
    }
    #[inline(always)]
    fn shape(&self, q: f64) -> f64 {
        let p5 = |x: f64| if x > 0.0 { x * x * x * x * x } else { 0.0 };
        p5(3.0 - q) - 6.0 * p5(2.0 - q) + 15.0 * p5(1.0 - q)
    }
    #[inline(always)]
    fn shape_derivative(&self, q: f64) -> f64 {
        let p4 = |x: f64| if x > 0.0 { x * x * x * x } else { 0.0 };
        -5.0 * (p4(3.0 - q) - 6.0 * p4(2.0 - q) + 15.0 * p4(1.0 - q))
    }
    fn normalisation(&self, dim: usize) -> f64 {
        match dim {
            1 => 1.0 / 120.0,
            2 => 7.0 / (478.0 * PI),
            _ => 1.0 / (120.0 * PI),
        }
    }
}

macro_rules! kernel_plugin {
    ($type:ty, $name:literal) => {
        #[typetag::serde(name = $name)]
        impl KernelPlugin for $type {
            fn force_model_2d(&self, spec: &ForceSpec) -> Box<dyn ForceModel<DVec2>> {
                spec.build(*self)
            }
            fn force_model_3d(&self, spec: &ForceSpec) -> Box<dyn ForceModel<DVec3>> {
                spec.build(*self)
            }
        }
    };
}

kernel_plugin!(CubicSpline, "CubicSpline");
kernel_plugin!(WendlandC2, "WendlandC2");
kernel_plugin!(QuinticSpline, "QuinticSpline");
