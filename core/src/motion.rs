//! Prescribed rigid motions of wall bodies, and the body force of a tank-frame formulation.

use std::fmt::Debug;

/// A prescribed translation `X(t)` of a body of boundary particles.
#[typetag::serde(tag = "type")]
pub trait Motion: MotionClone + Debug + Send + Sync {
    /// Displacement X(t) from the rest position, m (components beyond the dimension ignored).
    fn displacement(&self, t: f64) -> [f64; 3];
    /// Velocity X'(t), m/s.
    fn velocity(&self, t: f64) -> [f64; 3];
    /// Acceleration X''(t), m/s².
    fn acceleration(&self, t: f64) -> [f64; 3];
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
