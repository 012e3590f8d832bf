//! The cubic B-spline of Monaghan & Lattanzio (1985), the reference paper's eq. (4).

use ressac_core::kernel::Kernel;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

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

ressac_core::kernel_plugin!(CubicSpline, "CubicSpline");
