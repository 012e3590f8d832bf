//! The quintic spline of Morris, Fox & Zhu (1997) with support 3h.

use ressac_core::kernel::Kernel;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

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

ressac_core::kernel_plugin!(QuinticSpline, "QuinticSpline");
