//! The Wendland C2 kernel (Wendland 1995) with support 2h.

use ressac_core::kernel::Kernel;
use ressac_core::lanes::F64s;
use ressac_core::lanes32::F32s;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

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
    #[inline(always)]
    fn shape_derivative_over_q_lanes(&self, q: F64s) -> F64s {
        // The scalar form's arithmetic in every lane, without its branch.
        let t = 1.0 - 0.5 * q;
        let inside = -5.0 * t * t * t;
        q.lt(F64s::splat(2.0)).select(inside, F64s::splat(0.0))
    }
    #[inline(always)]
    fn shape_derivative_over_q_lanes32(&self, q: F32s) -> F32s {
        let t = 1.0 - 0.5 * q;
        let inside = -5.0 * t * t * t;
        q.lt(F32s::splat(2.0)).select(inside, F32s::splat(0.0))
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

ressac_core::kernel_plugin!(WendlandC2, "WendlandC2");
