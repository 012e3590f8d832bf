//! The dimension abstraction.
//!
//! Every solver routine in Ressac is generic over a [`Vector`] type: `glam::DVec2` for 2D (the
//! tested target) and `glam::DVec3` for 3D. The trait carries the few operations the SPH loops
//! need, plus flat `f64` views of vector slices so that time integrators can be written once,
//! without knowing the dimension.

use glam::{DVec2, DVec3};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A position, velocity or acceleration in 2D or 3D space.
pub trait Vector:
    Copy
    + Send
    + Sync
    + Debug
    + Default
    + PartialEq
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + AddAssign
    + SubAssign
    + bytemuck::Pod
{
    /// Number of space dimensions.
    const DIM: usize;
    /// The zero vector.
    const ZERO: Self;
    /// Scalar product.
    fn dot(self, other: Self) -> f64;
    /// Squared Euclidean norm.
    fn norm_squared(self) -> f64 {
        self.dot(self)
    }
    /// Euclidean norm.
    fn norm(self) -> f64 {
        self.norm_squared().sqrt()
    }
    /// Component along `axis` (0 = x, 1 = y, 2 = z).
    fn component(self, axis: usize) -> f64;
    /// Builds a vector from its components.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Builds a vector from a slice of exactly `DIM` values.
    fn from_slice(values: &[f64]) -> Self {
        Self::from_fn(|axis| values[axis])
    }
    /// True when every component is finite.
    fn is_finite_vector(self) -> bool {
        (0..Self::DIM).all(|axis| self.component(axis).is_finite())
    }
    /// Components padded with zeros to three (for VTK output).
    fn to_array3(self) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (axis, value) in out.iter_mut().enumerate().take(Self::DIM) {
            *value = self.component(axis);
        }
        out
    }
    /// The vertical component (the last axis: y in 2D, z in 3D).
    fn vertical(self) -> f64 {
        self.component(Self::DIM - 1)
    }
    /// A flat view of a slice of vectors (DIM values per vector).
    fn flat(slice: &[Self]) -> &[f64] {
        bytemuck::cast_slice(slice)
    }
    /// A flat mutable view of a slice of vectors.
    fn flat_mut(slice: &mut [Self]) -> &mut [f64] {
        bytemuck::cast_slice_mut(slice)
    }
}

impl Vector for DVec2 {
    const DIM: usize = 2;
    const ZERO: Self = DVec2::ZERO;
    #[inline(always)]
    fn dot(self, other: Self) -> f64 {
        DVec2::dot(self, other)
    }
    #[inline(always)]
    fn component(self, axis: usize) -> f64 {
        self[axis]
    }
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        DVec2::new(f(0), f(1))
    }
}

impl Vector for DVec3 {
    const DIM: usize = 3;
    const ZERO: Self = DVec3::ZERO;
    #[inline(always)]
    fn dot(self, other: Self) -> f64 {
        DVec3::dot(self, other)
    }
    #[inline(always)]
    fn component(self, axis: usize) -> f64 {
        self[axis]
    }
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        DVec3::new(f(0), f(1), f(2))
    }
}
