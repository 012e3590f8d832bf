//! Prescribed motions of the tank or a body.

pub mod sum_of_sines;
pub mod tabulated;
