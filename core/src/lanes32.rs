//! Fixed-width batches of `f32` for the single-precision pair sweep
//! (`run.pair_precision = "F32"`, [`crate::single_precision`]).
//!
//! The counterpart of [`crate::lanes`] at half the width per value: an [`F32s`] holds
//! [`LANES32`] = 8 pairs' values, one 256-bit register on x86-64 with AVX2 (the workspace
//! builds for the CPU it is built on, `.cargo/config.toml`), an array of eight elsewhere.
//! Vectors are structure of arrays ([`VLanes32`], one [`F32s`] per axis), and the loads
//! read the structure-of-arrays copies the single-precision pass makes of the particle
//! fields. Sums leave the lanes in `f64` ([`F32s::sum_lanes`], a fixed order), so a
//! particle's total is added up in double precision.

use crate::lanes::{F64s, VLanes};
use crate::vector::Vector;
use std::marker::PhantomData;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// Pairs per single-precision batch: eight `f32`, one 256-bit register.
pub const LANES32: usize = 8;

/// One `f32` per pair of a batch.
#[derive(Clone, Copy, Debug)]
pub struct F32s(backend::Lanes);

/// One flag per pair of a batch (a comparison's result).
#[derive(Clone, Copy, Debug)]
pub struct Mask32(backend::Lanes);

impl F32s {
    /// Every lane `value`.
    #[inline(always)]
    pub fn splat(value: f32) -> Self {
        Self(backend::splat(value))
    }

    /// Lane k is `values[k]`.
    #[inline(always)]
    pub fn from_array(values: [f32; LANES32]) -> Self {
        Self(backend::from_array(values))
    }

    /// Lane k is `f(k)`.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f32) -> Self {
        Self::from_array(std::array::from_fn(f))
    }

    /// Lanes k..k + 8 of `field` (`field.len() ≥ 8`).
    #[inline(always)]
    pub fn load(field: &[f32]) -> Self {
        Self(backend::load(&field[..LANES32]))
    }

    /// The four lanes of `low` then the four of `high`, rounded to `f32`.
    #[inline(always)]
    pub fn narrow(low: F64s, high: F64s) -> Self {
        #[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
        {
            use std::arch::x86_64::*;
            // SAFETY: this branch is compiled only when the build enables AVX2.
            unsafe {
                let low = _mm256_cvtpd_ps(low.register());
                let high = _mm256_cvtpd_ps(high.register());
                Self(_mm256_insertf128_ps::<1>(_mm256_castps128_ps256(low), high))
            }
        }
        #[cfg(not(all(target_arch = "x86_64", target_feature = "avx2")))]
        Self::from_fn(|k| {
            if k < 4 {
                low.lane(k) as f32
            } else {
                high.lane(k - 4) as f32
            }
        })
    }

    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f32; LANES32] {
        backend::to_array(self.0)
    }

    /// Lane k.
    #[inline(always)]
    pub fn lane(self, k: usize) -> f32 {
        self.to_array()[k]
    }

    /// Square root of every lane.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        Self(backend::sqrt(self.0))
    }

    /// Absolute value of every lane.
    #[inline(always)]
    pub fn abs(self) -> Self {
        Self(backend::abs(self.0))
    }

    /// Lane-wise minimum (as `f32::min` for numbers).
    #[inline(always)]
    pub fn min(self, other: Self) -> Self {
        Self(backend::min(self.0, other.0))
    }

    /// Lane-wise maximum (as `f32::max` for numbers).
    #[inline(always)]
    pub fn max(self, other: Self) -> Self {
        Self(backend::max(self.0, other.0))
    }

    /// The sum of the lanes in `f64`, in a fixed order:
    /// ((l0 + l1) + (l2 + l3)) + ((l4 + l5) + (l6 + l7)).
    #[inline(always)]
    pub fn sum_lanes(self) -> f64 {
        let l = self.to_array().map(f64::from);
        ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]))
    }

    /// The largest lane in `f64` (by `f64::max`, so NaN lanes are passed over).
    #[inline(always)]
    pub fn max_lanes(self) -> f64 {
        self.to_array()
            .iter()
            .fold(f64::NEG_INFINITY, |m, &v| m.max(f64::from(v)))
    }

    /// Lane-wise `self < other`.
    #[inline(always)]
    pub fn lt(self, other: Self) -> Mask32 {
        Mask32(backend::lt(self.0, other.0))
    }

    /// Lane-wise `self > other`.
    #[inline(always)]
    pub fn gt(self, other: Self) -> Mask32 {
        Mask32(backend::lt(other.0, self.0))
    }
}

impl Mask32 {
    /// Bit k set where lane k is set.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        backend::bits(self.0)
    }

    /// Lane k is `if_true`'s where the mask is set, `if_false`'s elsewhere.
    #[inline(always)]
    pub fn select(self, if_true: F32s, if_false: F32s) -> F32s {
        F32s(backend::select(self.0, if_true.0, if_false.0))
    }
}

macro_rules! lane_operator {
    ($trait:ident, $method:ident, $backend:ident) => {
        impl $trait for F32s {
            type Output = F32s;
            #[inline(always)]
            fn $method(self, other: F32s) -> F32s {
                F32s(backend::$backend(self.0, other.0))
            }
        }
        impl $trait<f32> for F32s {
            type Output = F32s;
            #[inline(always)]
            fn $method(self, other: f32) -> F32s {
                self.$method(F32s::splat(other))
            }
        }
        impl $trait<F32s> for f32 {
            type Output = F32s;
            #[inline(always)]
            fn $method(self, other: F32s) -> F32s {
                F32s::splat(self).$method(other)
            }
        }
    };
}
lane_operator!(Add, add, add);
lane_operator!(Sub, sub, sub);
lane_operator!(Mul, mul, mul);
lane_operator!(Div, div, div);

impl Neg for F32s {
    type Output = F32s;
    #[inline(always)]
    fn neg(self) -> F32s {
        F32s::splat(-0.0) - self
    }
}

impl AddAssign for F32s {
    #[inline(always)]
    fn add_assign(&mut self, other: F32s) {
        *self = *self + other;
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
mod avx2 {
    use std::arch::x86_64::*;

    pub(super) type Lanes = __m256;

    // SAFETY (every function): this module is compiled only when the build enables AVX2.
    #[inline(always)]
    pub(super) fn splat(value: f32) -> Lanes {
        unsafe { _mm256_set1_ps(value) }
    }
    #[inline(always)]
    pub(super) fn from_array(values: [f32; 8]) -> Lanes {
        // SAFETY: an unaligned load of eight f32.
        unsafe { _mm256_loadu_ps(values.as_ptr()) }
    }
    #[inline(always)]
    pub(super) fn load(values: &[f32]) -> Lanes {
        assert!(values.len() >= 8);
        // SAFETY: eight f32 are readable (checked above).
        unsafe { _mm256_loadu_ps(values.as_ptr()) }
    }
    /// # Safety
    /// Every index is below `records.len()`.
    #[inline(always)]
    pub(super) unsafe fn gather_records(records: &[[f32; 8]], js: &[u32; 8]) -> [Lanes; 8] {
        // SAFETY: each load reads one whole record of the slice (the caller's guarantee).
        unsafe {
            let row = |k: usize| _mm256_loadu_ps(records.as_ptr().add(js[k] as usize).cast());
            let (r0, r1, r2, r3) = (row(0), row(1), row(2), row(3));
            let (r4, r5, r6, r7) = (row(4), row(5), row(6), row(7));
            // Pairs of rows interleaved, then quadruples, then the 128-bit halves swapped.
            let (t0, t1) = (_mm256_unpacklo_ps(r0, r1), _mm256_unpackhi_ps(r0, r1));
            let (t2, t3) = (_mm256_unpacklo_ps(r2, r3), _mm256_unpackhi_ps(r2, r3));
            let (t4, t5) = (_mm256_unpacklo_ps(r4, r5), _mm256_unpackhi_ps(r4, r5));
            let (t6, t7) = (_mm256_unpacklo_ps(r6, r7), _mm256_unpackhi_ps(r6, r7));
            let q0 = _mm256_shuffle_ps::<0x44>(t0, t2);
            let q1 = _mm256_shuffle_ps::<0xEE>(t0, t2);
            let q2 = _mm256_shuffle_ps::<0x44>(t1, t3);
            let q3 = _mm256_shuffle_ps::<0xEE>(t1, t3);
            let q4 = _mm256_shuffle_ps::<0x44>(t4, t6);
            let q5 = _mm256_shuffle_ps::<0xEE>(t4, t6);
            let q6 = _mm256_shuffle_ps::<0x44>(t5, t7);
            let q7 = _mm256_shuffle_ps::<0xEE>(t5, t7);
            [
                _mm256_permute2f128_ps::<0x20>(q0, q4),
                _mm256_permute2f128_ps::<0x20>(q1, q5),
                _mm256_permute2f128_ps::<0x20>(q2, q6),
                _mm256_permute2f128_ps::<0x20>(q3, q7),
                _mm256_permute2f128_ps::<0x31>(q0, q4),
                _mm256_permute2f128_ps::<0x31>(q1, q5),
                _mm256_permute2f128_ps::<0x31>(q2, q6),
                _mm256_permute2f128_ps::<0x31>(q3, q7),
            ]
        }
    }
    #[inline(always)]
    pub(super) fn to_array(lanes: Lanes) -> [f32; 8] {
        let mut out = [0.0; 8];
        // SAFETY: `out` holds eight f32 (an unaligned store).
        unsafe { _mm256_storeu_ps(out.as_mut_ptr(), lanes) };
        out
    }
    #[inline(always)]
    pub(super) fn add(a: Lanes, b: Lanes) -> Lanes {
        unsafe { _mm256_add_ps(a, b) }
    }
    #[inline(always)]
    pub(super) fn sub(a: Lanes, b: Lanes) -> Lanes {
        unsafe { _mm256_sub_ps(a, b) }
    }
    #[inline(always)]
    pub(super) fn mul(a: Lanes, b: Lanes) -> Lanes {
        unsafe { _mm256_mul_ps(a, b) }
    }
    #[inline(always)]
    pub(super) fn div(a: Lanes, b: Lanes) -> Lanes {
        unsafe { _mm256_div_ps(a, b) }
    }
    #[inline(always)]
    pub(super) fn sqrt(a: Lanes) -> Lanes {
        unsafe { _mm256_sqrt_ps(a) }
    }
    #[inline(always)]
    pub(super) fn abs(a: Lanes) -> Lanes {
        unsafe { _mm256_andnot_ps(_mm256_set1_ps(-0.0), a) }
    }
    #[inline(always)]
    pub(super) fn min(a: Lanes, b: Lanes) -> Lanes {
        unsafe { _mm256_min_ps(a, b) }
    }
    #[inline(always)]
    pub(super) fn max(a: Lanes, b: Lanes) -> Lanes {
        unsafe { _mm256_max_ps(a, b) }
    }
    #[inline(always)]
    pub(super) fn lt(a: Lanes, b: Lanes) -> Lanes {
        unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(a, b) }
    }
    #[inline(always)]
    pub(super) fn bits(mask: Lanes) -> u32 {
        unsafe { _mm256_movemask_ps(mask) as u32 }
    }
    #[inline(always)]
    pub(super) fn select(mask: Lanes, if_true: Lanes, if_false: Lanes) -> Lanes {
        unsafe { _mm256_blendv_ps(if_false, if_true, mask) }
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
use avx2 as backend;
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx2")))]
use portable as backend;

#[cfg_attr(all(target_arch = "x86_64", target_feature = "avx2"), allow(dead_code))]
mod portable {
    pub(super) type Lanes = [f32; 8];

    #[inline(always)]
    fn zip(a: Lanes, b: Lanes, f: impl Fn(f32, f32) -> f32) -> Lanes {
        std::array::from_fn(|k| f(a[k], b[k]))
    }
    #[inline(always)]
    pub(super) fn splat(value: f32) -> Lanes {
        [value; 8]
    }
    #[inline(always)]
    pub(super) fn from_array(values: [f32; 8]) -> Lanes {
        values
    }
    #[inline(always)]
    pub(super) fn load(values: &[f32]) -> Lanes {
        std::array::from_fn(|k| values[k])
    }
    /// # Safety
    /// Every index is below `records.len()`.
    #[inline(always)]
    pub(super) unsafe fn gather_records(records: &[[f32; 8]], js: &[u32; 8]) -> [Lanes; 8] {
        std::array::from_fn(|c| std::array::from_fn(|k| records[js[k] as usize][c]))
    }
    #[inline(always)]
    pub(super) fn to_array(lanes: Lanes) -> [f32; 8] {
        lanes
    }
    #[inline(always)]
    pub(super) fn add(a: Lanes, b: Lanes) -> Lanes {
        zip(a, b, |x, y| x + y)
    }
    #[inline(always)]
    pub(super) fn sub(a: Lanes, b: Lanes) -> Lanes {
        zip(a, b, |x, y| x - y)
    }
    #[inline(always)]
    pub(super) fn mul(a: Lanes, b: Lanes) -> Lanes {
        zip(a, b, |x, y| x * y)
    }
    #[inline(always)]
    pub(super) fn div(a: Lanes, b: Lanes) -> Lanes {
        zip(a, b, |x, y| x / y)
    }
    #[inline(always)]
    pub(super) fn sqrt(a: Lanes) -> Lanes {
        a.map(f32::sqrt)
    }
    #[inline(always)]
    pub(super) fn abs(a: Lanes) -> Lanes {
        a.map(f32::abs)
    }
    #[inline(always)]
    pub(super) fn min(a: Lanes, b: Lanes) -> Lanes {
        zip(a, b, f32::min)
    }
    #[inline(always)]
    pub(super) fn max(a: Lanes, b: Lanes) -> Lanes {
        zip(a, b, f32::max)
    }
    #[inline(always)]
    pub(super) fn lt(a: Lanes, b: Lanes) -> Lanes {
        zip(a, b, |x, y| if x < y { 1.0 } else { 0.0 })
    }
    #[inline(always)]
    pub(super) fn bits(mask: Lanes) -> u32 {
        (0..8).map(|k| u32::from(mask[k] != 0.0) << k).sum()
    }
    #[inline(always)]
    pub(super) fn select(mask: Lanes, if_true: Lanes, if_false: Lanes) -> Lanes {
        std::array::from_fn(|k| {
            if mask[k] != 0.0 {
                if_true[k]
            } else {
                if_false[k]
            }
        })
    }
}

/// Lane k of column c is `records[js[k]][c]`: eight records of eight `f32` read as eight
/// batches, one per column (eight loads and a transpose where the lanes are registers,
/// instead of one gather per column).
#[inline(always)]
pub fn gather_records(records: &[[f32; LANES32]], js: &[u32; LANES32]) -> [F32s; LANES32] {
    let last = js.iter().copied().max().unwrap_or(0) as usize;
    assert!(last < records.len(), "record gather outside the field");
    // SAFETY: every index is below `records.len()` (checked above).
    unsafe { backend::gather_records(records, js) }.map(F32s)
}

/// A particle field of vectors in single precision, one array per axis (the layout the
/// loads of [`VLanes32`] read).
#[derive(Clone, Debug, Default)]
pub struct AxisArrays {
    /// Axis a's components, particle by particle (the unused axes are empty).
    pub axes: [Vec<f32>; 3],
}

impl AxisArrays {
    /// Refills the arrays with `values[k] − origin`, rounded to `f32`, on `V`'s axes,
    /// followed by [`LANES32`] NaN (so that a load of eight may start at any particle).
    pub fn fill_from<V: Vector>(&mut self, values: &[V], origin: V) {
        for axis in 0..3 {
            let out = &mut self.axes[axis];
            out.clear();
            if axis < V::DIM {
                let o = origin.component(axis);
                out.extend(values.iter().map(|v| (v.component(axis) - o) as f32));
                out.extend([f32::NAN; LANES32]);
            }
        }
    }
}

/// One vector per pair of a batch in single precision: an [`F32s`] per axis.
#[derive(Clone, Copy, Debug)]
pub struct VLanes32<V: Vector> {
    axes: [F32s; 3],
    dimension: PhantomData<V>,
}

impl<V: Vector> VLanes32<V> {
    /// Axis a's lanes are `axes[a]` (the unused axes ignored).
    #[inline(always)]
    pub fn from_axes(axes: [F32s; 3]) -> Self {
        Self {
            axes,
            dimension: PhantomData,
        }
    }

    /// Every lane zero.
    #[inline(always)]
    pub fn zero() -> Self {
        Self::from_axes([F32s::splat(0.0); 3])
    }

    /// Every lane `v`, rounded to `f32`.
    #[inline(always)]
    pub fn splat_vector(v: V) -> Self {
        Self::from_axes(std::array::from_fn(|axis| {
            F32s::splat(if axis < V::DIM {
                v.component(axis) as f32
            } else {
                0.0
            })
        }))
    }

    /// Lane k is `f(k)`, rounded to `f32`.
    #[inline(always)]
    pub fn from_vectors(f: impl FnMut(usize) -> V) -> Self {
        let vectors: [V; LANES32] = std::array::from_fn(f);
        let mut axes = [F32s::splat(0.0); 3];
        for (axis, lanes) in axes.iter_mut().enumerate().take(V::DIM) {
            *lanes = F32s::from_fn(|k| vectors[k].component(axis) as f32);
        }
        Self::from_axes(axes)
    }

    /// The four vectors of `low` then the four of `high`, rounded to `f32`.
    #[inline(always)]
    pub fn narrow(low: VLanes<V>, high: VLanes<V>) -> Self {
        let mut axes = [F32s::splat(0.0); 3];
        for (axis, lanes) in axes.iter_mut().enumerate().take(V::DIM) {
            *lanes = F32s::narrow(low.axis(axis), high.axis(axis));
        }
        Self::from_axes(axes)
    }

    /// Lane k is vector `start + k` of `field`.
    #[inline(always)]
    pub fn load(field: &AxisArrays, start: usize) -> Self {
        let mut axes = [F32s::splat(0.0); 3];
        for (axis, lanes) in axes.iter_mut().enumerate().take(V::DIM) {
            *lanes = F32s::load(&field.axes[axis][start..]);
        }
        Self::from_axes(axes)
    }

    /// Lane k's vector in `f64`.
    #[inline(always)]
    pub fn lane(&self, k: usize) -> V {
        V::from_fn(|axis| f64::from(self.axes[axis].lane(k)))
    }

    /// The lanes as `f64` vectors.
    #[inline(always)]
    pub fn to_vectors(&self) -> [V; LANES32] {
        let axes = self.axes.map(F32s::to_array);
        std::array::from_fn(|k| V::from_fn(|axis| f64::from(axes[axis][k])))
    }

    /// The sum of the lanes, axis by axis in `f64` ([`F32s::sum_lanes`]).
    #[inline(always)]
    pub fn sum_lanes(&self) -> V {
        V::from_fn(|axis| self.axes[axis].sum_lanes())
    }

    #[inline(always)]
    fn map_axes(self, mut f: impl FnMut(usize, F32s) -> F32s) -> Self {
        let mut axes = self.axes;
        for (axis, lanes) in axes.iter_mut().enumerate().take(V::DIM) {
            *lanes = f(axis, *lanes);
        }
        Self::from_axes(axes)
    }

    /// Lane-wise dot product.
    #[inline(always)]
    pub fn dot(self, other: Self) -> F32s {
        let mut sum = self.axes[0] * other.axes[0];
        for axis in 1..V::DIM {
            sum += self.axes[axis] * other.axes[axis];
        }
        sum
    }

    /// Lane k scaled by `scale`'s lane k.
    #[inline(always)]
    pub fn scale(self, scale: F32s) -> Self {
        self.map_axes(|_, lanes| lanes * scale)
    }

    /// Lane-wise sum.
    #[inline(always)]
    pub fn plus(self, other: Self) -> Self {
        self.map_axes(|axis, lanes| lanes + other.axes[axis])
    }

    /// Lane-wise difference.
    #[inline(always)]
    pub fn minus(self, other: Self) -> Self {
        self.map_axes(|axis, lanes| lanes - other.axes[axis])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec3};

    #[test]
    fn lanes_give_the_scalar_f32_arithmetic_bit_for_bit() {
        let a: [f32; 8] = [0.1, -2.5, 1e-30, 7.0, 3.5, -0.0, 1e8, 2.0];
        let b: [f32; 8] = [3.0, 0.3, 2.0, -1e-8, 3.5, 4.0, -1.0, 0.25];
        let (x, y) = (F32s::from_array(a), F32s::from_array(b));
        for k in 0..LANES32 {
            assert_eq!(((x * y + x) / y).lane(k), (a[k] * b[k] + a[k]) / b[k]);
            assert_eq!((x - y).abs().sqrt().lane(k), (a[k] - b[k]).abs().sqrt());
            assert_eq!((-x).lane(k).to_bits(), (-a[k]).to_bits());
            assert_eq!(x.min(y).lane(k), a[k].min(b[k]));
            assert_eq!(x.max(y).lane(k), a[k].max(b[k]));
            let below = if a[k] < b[k] { a[k] } else { b[k] };
            assert_eq!(x.lt(y).select(x, y).lane(k), below);
            let above = if a[k] > b[k] { a[k] } else { b[k] };
            assert_eq!(x.gt(y).select(x, y).lane(k), above);
        }
        let w = a.map(f64::from);
        assert_eq!(
            x.sum_lanes(),
            ((w[0] + w[1]) + (w[2] + w[3])) + ((w[4] + w[5]) + (w[6] + w[7]))
        );
        assert_eq!(x.max_lanes(), 1e8);
        assert_eq!(x.lt(y).bits(), 0b0010_0111);
        let (low, high) = (
            F64s::from_array([0.1, -2.5, 1e-300, 7.0]),
            F64s::from_array([1.0 / 3.0, 1e40, -0.0, 2.0]),
        );
        let narrowed = F32s::narrow(low, high).to_array();
        let expected = [0.1, -2.5, 1e-300, 7.0, 1.0 / 3.0, 1e40, -0.0, 2.0].map(|x: f64| x as f32);
        assert_eq!(narrowed.map(f32::to_bits), expected.map(f32::to_bits));
    }

    #[test]
    fn record_gathers_give_each_lane_its_record() {
        let records: Vec<[f32; 8]> = (0..12)
            .map(|r| std::array::from_fn(|c| (10 * r + c) as f32))
            .collect();
        let js = [11, 0, 5, 5, 3, 9, 1, 2];
        let columns = gather_records(&records, &js);
        for (c, column) in columns.iter().enumerate() {
            for k in 0..LANES32 {
                assert_eq!(column.lane(k), records[js[k] as usize][c]);
            }
        }
    }

    #[test]
    fn loads_give_each_lane_its_vector() {
        let planar: Vec<DVec2> = (0..11)
            .map(|k| DVec2::new(k as f64, -0.5 * k as f64))
            .collect();
        let spatial: Vec<DVec3> = planar.iter().map(|v| v.extend(1.0 + v.x)).collect();
        let (mut planar32, mut spatial32) = (AxisArrays::default(), AxisArrays::default());
        planar32.fill_from(&planar, DVec2::new(1.0, 0.0));
        spatial32.fill_from(&spatial, DVec3::ZERO);
        let loaded = VLanes32::<DVec2>::load(&planar32, 2).to_vectors();
        let loaded_3d = VLanes32::<DVec3>::load(&spatial32, 3);
        for k in 0..LANES32 {
            assert_eq!(loaded[k], planar[2 + k] - DVec2::new(1.0, 0.0));
            assert_eq!(loaded_3d.lane(k), spatial[3 + k]);
        }
        // The padding after the particles: a load may start at the last one.
        let tail = VLanes32::<DVec2>::load(&planar32, 10);
        assert_eq!(tail.lane(0), planar[10] - DVec2::new(1.0, 0.0));
        assert!(tail.lane(1).x.is_nan());
    }
}
