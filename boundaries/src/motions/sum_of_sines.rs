//! The sum-of-sines motion law (the sloshing law of case 1 is two terms).

use ressac_core::motion::Motion;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One sinusoid of a [`SumOfSines`].
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Sinusoid {
    /// Amplitude, m.
    pub amplitude: f64,
    /// Frequency, Hz.
    pub frequency: f64,
    /// Phase, rad.
    #[serde(default)]
    pub phase: f64,
}

/// `X(t) = Σ_k A_k sin(2π f_k t + φ_k)` along `axis` for `start ≤ t ≤ end`, zero outside.
/// Case 1 (Corrigan 1994): `A (sin 2π f1 t − sin 2π f2 t)`, A = 7.5 mm, f1 = 1.598 Hz,
/// f2 = 1.307 Hz, 0 ≤ t ≤ 3.43 s.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SumOfSines {
    /// The terms.
    pub terms: Vec<Sinusoid>,
    /// Axis of the motion (0 = x).
    #[serde(default)]
    pub axis: usize,
    /// Start of the window, s.
    #[serde(default)]
    pub start: f64,
    /// End of the window, s.
    pub end: f64,
}

impl SumOfSines {
    fn along(&self, value: f64) -> [f64; 3] {
        let mut v = [0.0; 3];
        v[self.axis.min(2)] = value;
        v
    }
    fn active(&self, t: f64) -> bool {
        t >= self.start && t <= self.end
    }
    fn sum(&self, t: f64, derivative: u32) -> f64 {
        if !self.active(t) {
            return 0.0;
        }
        self.terms
            .iter()
            .map(|s| {
                let w = 2.0 * PI * s.frequency;
                let arg = w * (t - self.start) + s.phase;
                let base = match derivative % 4 {
                    0 => arg.sin(),
                    1 => arg.cos(),
                    2 => -arg.sin(),
                    _ => -arg.cos(),
                };
                s.amplitude * w.powi(derivative as i32) * base
            })
            .sum()
    }
}

#[typetag::serde(name = "SumOfSines")]
impl Motion for SumOfSines {
    fn displacement(&self, t: f64) -> [f64; 3] {
        self.along(self.sum(t, 0))
    }
    fn velocity(&self, t: f64) -> [f64; 3] {
        self.along(self.sum(t, 1))
    }
    fn acceleration(&self, t: f64) -> [f64; 3] {
        self.along(self.sum(t, 2))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sloshing() -> SumOfSines {
        SumOfSines {
            terms: vec![
                Sinusoid {
                    amplitude: 7.5e-3,
                    frequency: 1.598,
                    phase: 0.0,
                },
                Sinusoid {
                    amplitude: -7.5e-3,
                    frequency: 1.307,
                    phase: 0.0,
                },
            ],
            axis: 0,
            start: 0.0,
            end: 3.43,
        }
    }

    #[test]
    fn sloshing_law_has_the_documented_jump_and_peak() {
        let m = sloshing();
        assert_eq!(m.displacement(0.0)[0], 0.0);
        // X'(0+) = 2πA (f1 − f2) ≈ 0.0137 m/s
        let v0 = m.velocity(1e-12)[0];
        assert!(
            (v0 - 2.0 * PI * 7.5e-3 * (1.598 - 1.307)).abs() < 1e-9,
            "{v0}"
        );
        let peak = (0..3430)
            .map(|k| m.displacement(k as f64 * 1e-3)[0].abs())
            .fold(0.0, f64::max);
        assert!((peak - 0.015).abs() < 1e-3, "peak {peak}");
        assert_eq!(m.displacement(3.5)[0], 0.0);
        // derivatives consistent with finite differences
        let (t, e) = (1.1, 1e-5);
        let fd_v = (m.displacement(t + e)[0] - m.displacement(t - e)[0]) / (2.0 * e);
        let fd_a = (m.velocity(t + e)[0] - m.velocity(t - e)[0]) / (2.0 * e);
        assert!((fd_v - m.velocity(t)[0]).abs() < 1e-7);
        assert!((fd_a - m.acceleration(t)[0]).abs() < 1e-6);
    }
}
