//! The sum-of-sines motion law (the sloshing law of case 1 is two terms).

use ressac_core::error::check_non_negative;
use ressac_core::motion::{Motion, VelocityJump};
use ressac_core::SceneError;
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

/// `X(t) = X0 + Σ_k A_k sin(2π f_k (t − start) + φ_k)` along `axis` for `start ≤ t ≤ end`;
/// before `start` the tank rests at X(start), after `end` at X(end), so X is continuous and
/// its velocity jumps at `start` and `end` (listed by `velocity_jumps`). Case 1 (Corrigan
/// 1994): `A (sin 2π f1 t − sin 2π f2 t)`, A = 7.5 mm, f1 = 1.598 Hz, f2 = 1.307 Hz,
/// 0 ≤ t ≤ 3.43 s (an impulsive start at X'(0⁺) = 2πA (f1 − f2) and stop).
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
    /// Constant displacement X0, m (the tank's position at rest when all phases are 0).
    #[serde(default)]
    pub offset: f64,
}

impl SumOfSines {
    fn along(&self, value: f64) -> [f64; 3] {
        let mut v = [0.0; 3];
        v[self.axis.min(2)] = value;
        v
    }
    fn active(&self, t: f64) -> bool {
        t >= self.start && t < self.end
    }
    /// The d-th derivative of the sum of the terms at t, without the window.
    fn terms_derivative(&self, t: f64, derivative: u32) -> f64 {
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
    fn sum(&self, t: f64, derivative: u32) -> f64 {
        if derivative == 0 {
            return self.offset + self.terms_derivative(t.clamp(self.start, self.end), 0);
        }
        if !self.active(t) {
            return 0.0;
        }
        self.terms_derivative(t, derivative)
    }
}

ressac_core::plugin_example!(
    "SumOfSines",
    "terms = [{ amplitude = 0.0075, frequency = 1.598 }, { amplitude = -0.0075, frequency = 1.307 }]\nend = 3.43"
);

#[typetag::serde(name = "SumOfSines")]
impl Motion for SumOfSines {
    fn validate(&self, dimension: usize) -> Result<(), SceneError> {
        if self.axis >= dimension {
            return Err(SceneError::invalid(
                "tank.motion.axis",
                self.axis,
                format!("must be an axis of the scene, 0 to {}", dimension - 1),
            ));
        }
        check_non_negative("tank.motion.start", self.start)?;
        if self.end <= self.start || !self.end.is_finite() {
            return Err(SceneError::invalid(
                "tank.motion.end",
                self.end,
                format!("must come after tank.motion.start = {} s", self.start),
            ));
        }
        for (k, term) in self.terms.iter().enumerate() {
            check_non_negative(&format!("tank.motion.terms[{k}].frequency"), term.frequency)?;
        }
        Ok(())
    }
    fn is_at_rest(&self) -> bool {
        // A term moves the tank only with a non-zero amplitude and frequency.
        self.terms
            .iter()
            .all(|term| term.amplitude == 0.0 || term.frequency == 0.0)
    }
    fn displacement(&self, t: f64) -> [f64; 3] {
        self.along(self.sum(t, 0))
    }
    fn velocity(&self, t: f64) -> [f64; 3] {
        self.along(self.sum(t, 1))
    }
    fn acceleration(&self, t: f64) -> [f64; 3] {
        self.along(self.sum(t, 2))
    }
    fn velocity_jumps(&self) -> Vec<VelocityJump> {
        [
            (self.start, self.terms_derivative(self.start, 1)),
            (self.end, -self.terms_derivative(self.end, 1)),
        ]
        .into_iter()
        .filter(|&(_, jump)| jump != 0.0)
        .map(|(time, jump)| VelocityJump {
            time,
            jump: self.along(jump),
        })
        .collect()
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
            offset: 0.0,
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
        // The tank rests where it stopped.
        assert_eq!(m.displacement(3.5)[0], m.displacement(3.43)[0]);
        assert_eq!(m.velocity(3.5)[0], 0.0);
        // derivatives consistent with finite differences
        let (t, e) = (1.1, 1e-5);
        let fd_v = (m.displacement(t + e)[0] - m.displacement(t - e)[0]) / (2.0 * e);
        let fd_a = (m.velocity(t + e)[0] - m.velocity(t - e)[0]) / (2.0 * e);
        assert!((fd_v - m.velocity(t)[0]).abs() < 1e-7);
        assert!((fd_a - m.acceleration(t)[0]).abs() < 1e-6);
    }

    #[test]
    fn a_window_with_an_offset_is_continuous_and_lists_its_velocity_jumps() {
        let m = SumOfSines {
            terms: vec![Sinusoid {
                amplitude: 0.01,
                frequency: 1.0,
                phase: 0.5,
            }],
            axis: 1,
            start: 0.2,
            end: 0.7,
            offset: 0.03,
        };
        let x = |t: f64| m.displacement(t)[1];
        let rest_before = 0.03 + 0.01 * 0.5f64.sin();
        assert!((x(0.0) - rest_before).abs() < 1e-15);
        assert!((x(0.2) - rest_before).abs() < 1e-15);
        let stop = 0.03 + 0.01 * (2.0 * PI * 0.5 + 0.5).sin();
        assert!((x(0.7) - stop).abs() < 1e-15 && (x(5.0) - stop).abs() < 1e-15);
        assert_eq!(m.displacement(0.4)[0], 0.0, "only the motion's axis moves");
        assert_eq!(m.velocity(0.1)[1], 0.0);
        assert_eq!(m.velocity(0.7)[1], 0.0);
        let jumps = m.velocity_jumps();
        assert_eq!(jumps.len(), 2);
        let w = 2.0 * PI;
        assert_eq!(jumps[0].time, 0.2);
        assert!((jumps[0].jump[1] - 0.01 * w * 0.5f64.cos()).abs() < 1e-12);
        assert!((jumps[0].jump[1] - m.velocity(0.2)[1]).abs() < 1e-15);
        assert_eq!(jumps[1].time, 0.7);
        assert!((jumps[1].jump[1] + 0.01 * w * (w * 0.5 + 0.5).cos()).abs() < 1e-12);
    }
}
