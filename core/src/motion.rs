//! Prescribed rigid motions of wall bodies, and the body force of a tank-frame formulation.

use std::fmt::Debug;

/// A prescribed translation `X(t)` of the tank (its walls and obstacles, with the fluid
/// placed at X(0) at the start).
///
/// X must be continuous: the whole tank starts at X(0), and a jump of X later would move the
/// walls through the fluid. The velocity may jump (an impulsive start or stop): `velocity`
/// is then the value after the jump, and [`Motion::velocity_jumps`] must list the jumps, which
/// the tank-frame formulation applies to the fluid's relative velocity (in the laboratory
/// frame the walls simply take the new velocity).
#[typetag::serde(tag = "type")]
pub trait Motion: MotionClone + Debug + Send + Sync {
    /// Displacement X(t) from the rest position, m (components beyond the dimension ignored).
    fn displacement(&self, t: f64) -> [f64; 3];
    /// Velocity X'(t⁺), m/s.
    fn velocity(&self, t: f64) -> [f64; 3];
    /// Acceleration X''(t), m/s² (without the impulses of the velocity jumps).
    fn acceleration(&self, t: f64) -> [f64; 3];
    /// The jumps of X', in time order (none by default: a smooth motion).
    fn velocity_jumps(&self) -> Vec<VelocityJump> {
        Vec::new()
    }
    /// Checks the motion's parameters for a scene of dimension `dimension`, before any
    /// computation (the error names the field, `tank.motion.<field>`). Ressac also checks
    /// that X, X' and X'' stay finite over the run.
    fn validate(&self, _dimension: usize) -> Result<(), crate::SceneError> {
        Ok(())
    }
    /// True when X is constant for all t (a motion with no terms, as the stability suite's
    /// still-water cases make from the sloshing scene): such a tank is treated as at rest
    /// (it may be relaxed before t = 0). False by default.
    fn is_at_rest(&self) -> bool {
        false
    }
}

/// A jump of a motion's velocity X' at `time`: `jump` = X'(t⁺) − X'(t⁻), m/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityJump {
    /// When, s.
    pub time: f64,
    /// X'(t⁺) − X'(t⁻), m/s.
    pub jump: [f64; 3],
}

/// A copy of a motion behind its trait (a run's own copy of the scene's motion, without
/// re-reading a table). Every `Clone` motion has it.
pub trait MotionClone {
    /// A boxed copy.
    fn clone_box(&self) -> Box<dyn Motion>;
}

impl<T: Motion + Clone + 'static> MotionClone for T {
    fn clone_box(&self) -> Box<dyn Motion> {
        Box::new(self.clone())
    }
}
