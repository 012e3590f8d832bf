//! A truncated, shifted Gaussian kernel: `f(q) = exp(−q²) − exp(−c²)` for `q < c`, zero
//! beyond, with the cut-off `c` (support in units of h) a scene parameter.
//!
//! The shift makes `f` continuous at the cut-off; the normalisation `σ_d` is the exact
//! inverse of `∫ f(|x|) dᵈx` over the ball of radius `c`, so `∫ W dV = 1` holds for the
//! truncated shape (not only for the infinite Gaussian).

use ressac_core::kernel::Kernel;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Scene name: `[kernel] type = "TruncatedGaussian"`, optional `cutoff` (default 3).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(try_from = "TruncatedGaussianSpec")]
pub struct TruncatedGaussian {
    /// Support radius in units of h.
    pub cutoff: f64,
    #[serde(skip)]
    tail: f64,
    #[serde(skip)]
    sigma: [f64; 3],
}

/// What the scene file holds; checked when the scene is read.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TruncatedGaussianSpec {
    #[serde(default = "default_cutoff")]
    cutoff: f64,
}

fn default_cutoff() -> f64 {
    3.0
}

impl TryFrom<TruncatedGaussianSpec> for TruncatedGaussian {
    type Error = String;
    fn try_from(spec: TruncatedGaussianSpec) -> Result<Self, String> {
        TruncatedGaussian::new(spec.cutoff)
    }
}

impl Default for TruncatedGaussian {
    fn default() -> Self {
        Self::new(default_cutoff()).expect("default cut-off")
    }
}

impl TruncatedGaussian {
    /// The kernel cut at `cutoff` (between 2 and 6 smoothing lengths).
    pub fn new(cutoff: f64) -> Result<Self, String> {
        if !(cutoff.is_finite() && (2.0..=6.0).contains(&cutoff)) {
            return Err(format!(
                "kernel.cutoff = {cutoff}: must be between 2 and 6 (support in units of h)"
            ));
        }
        let c = cutoff;
        let tail = (-c * c).exp();
        // ∫ f over the ball of radius c in 1, 2, 3 dimensions.
        let integral = [
            PI.sqrt() * erf(c) - 2.0 * c * tail,
            PI * (1.0 - tail) - PI * c * c * tail,
            PI.powf(1.5) * erf(c) - 2.0 * PI * c * tail - 4.0 / 3.0 * PI * c * c * c * tail,
        ];
        Ok(Self {
            cutoff,
            tail,
            sigma: integral.map(|i| 1.0 / i),
        })
    }
}

impl Kernel for TruncatedGaussian {
    #[inline(always)]
    fn support(&self) -> f64 {
        self.cutoff
    }
    #[inline(always)]
    fn shape(&self, q: f64) -> f64 {
        if q < self.cutoff {
            (-q * q).exp() - self.tail
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn shape_derivative(&self, q: f64) -> f64 {
        if q < self.cutoff {
            -2.0 * q * (-q * q).exp()
        } else {
            0.0
        }
    }
    fn normalisation(&self, dim: usize) -> f64 {
        self.sigma[dim.clamp(1, 3) - 1]
    }
}

ressac_core::kernel_plugin!(TruncatedGaussian, "TruncatedGaussian");

/// The error function, from the series `erf x = 2/√π e^(−x²) Σ 2ⁿ x^(2n+1) / (2n+1)!!`
/// (all terms positive: no cancellation), to about 1e-15 for `0 ≤ x ≤ 6`.
pub fn erf(x: f64) -> f64 {
    if x < 0.0 {
        return -erf(-x);
    }
    if x > 6.0 {
        return 1.0;
    }
    let mut term = x;
    let mut sum = x;
    let mut n = 0.0;
    while term > 1e-17 * sum {
        n += 1.0;
        term *= 2.0 * x * x / (2.0 * n + 1.0);
        sum += term;
    }
    2.0 / PI.sqrt() * (-x * x).exp() * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erf_matches_known_values() {
        assert!((erf(0.5) - 0.520_499_877_813_046_5).abs() < 1e-14);
        assert!((erf(1.0) - 0.842_700_792_949_714_9).abs() < 1e-14);
        assert!((erf(2.0) - 0.995_322_265_018_952_7).abs() < 1e-14);
        assert!((erf(3.0) - 0.999_977_909_503_001_4).abs() < 1e-14);
    }

    #[test]
    fn bad_cutoff_is_rejected() {
        assert!(TruncatedGaussian::new(1.0).is_err());
        assert!(TruncatedGaussian::new(f64::NAN).is_err());
        assert!(TruncatedGaussian::new(3.0).is_ok());
    }
}
