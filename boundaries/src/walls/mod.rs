//! Wall models: how wall particles act on the fluid.

pub mod dynamic_boundary;
pub mod generalised_wall;
pub mod modified_dynamic_boundary;
pub mod repulsive_wall;
