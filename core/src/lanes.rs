//! Fixed-width batches of `f64` for the pair loop.
//!
//! The half-stencil sweep ([`crate::force`]) evaluates its pairs [`LANES`] at a time: each
//! pair quantity is an [`F64s`], one value per pair, and each vector a [`VLanes`], one
//! [`F64s`] per axis (structure of arrays). On x86-64 with AVX (the workspace builds for the
//! CPU it is built on, `.cargo/config.toml`) an [`F64s`] is one 256-bit register and each
//! operation one instruction; elsewhere it is an array of four and the compiler vectorises
//! what it can.
//!
//! Each lane does exactly the arithmetic of the scalar code, in the same order and without
//! fused multiply-adds, so a batch gives bitwise the pair values of the pairs one by one:
//! the pair terms and kernels can offer a lane form ([`crate::pair_terms::ViscosityTerm`],
//! [`crate::kernel::Kernel`]) or fall back on their scalar form lane by lane. (The pass
//! then adds a particle's pair values per lane, [`F64s::sum_lanes`], in a fixed order.)

use crate::vector::Vector;
use std::marker::PhantomData;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// Pairs per batch: four `f64`, one 256-bit register. (The lane operations are written out
/// for four.)
pub const LANES: usize = 4;

/// Whether the lanes are AVX registers in this build. Without AVX the pair loops evaluate
/// their pairs one by one instead (the same pair values, added in another order): the
/// plain-array lanes were slower than the scalar code (dam break, dx = 0.005 m, 1 s, one
/// thread: 5.3 s against 4.8 s).
pub const LANES_ARE_VECTORS: bool = cfg!(all(target_arch = "x86_64", target_feature = "avx"));

/// One `f64` per pair of a batch: an AVX register where the build enables AVX
/// (`.cargo/config.toml` builds for the machine's own CPU), four `f64` elsewhere.
#[derive(Clone, Copy, Debug)]
pub struct F64s(backend::Lanes);

/// One flag per pair of a batch (a comparison's result).
#[derive(Clone, Copy, Debug)]
pub struct Mask(backend::Lanes);

impl F64s {
    /// Every lane `value`.
    #[inline(always)]
    pub fn splat(value: f64) -> Self {
        Self(backend::splat(value))
    }

    /// Lane k is `values[k]`.
    #[inline(always)]
    pub fn from_array(values: [f64; LANES]) -> Self {
        Self(backend::from_array(values))
    }

    /// Lane k is `f(k)`.
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        Self::from_array([f(0), f(1), f(2), f(3)])
    }

    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f64; LANES] {
        backend::to_array(self.0)
    }

    /// Lane k.
    #[inline(always)]
    pub fn lane(self, k: usize) -> f64 {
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

    /// Lane-wise minimum (as `f64::min` for numbers; NaN lanes are not specified).
    #[inline(always)]
    pub fn min(self, other: Self) -> Self {
        Self(backend::min(self.0, other.0))
    }

    /// Lane-wise maximum (as `f64::max` for numbers; NaN lanes are not specified).
    #[inline(always)]
    pub fn max(self, other: Self) -> Self {
        Self(backend::max(self.0, other.0))
    }

    /// The sum of the lanes, in a fixed order: (lane 0 + lane 1) + (lane 2 + lane 3).
    #[inline(always)]
    pub fn sum_lanes(self) -> f64 {
        let [a, b, c, d] = self.to_array();
        (a + b) + (c + d)
    }

    /// The largest lane (by `f64::max`, so NaN lanes are passed over).
    #[inline(always)]
    pub fn max_lanes(self) -> f64 {
        let [a, b, c, d] = self.to_array();
        a.max(b).max(c.max(d))
    }

    /// Lane-wise `self < other`.
    #[inline(always)]
    pub fn lt(self, other: Self) -> Mask {
        Mask(backend::lt(self.0, other.0))
    }

    /// Lane-wise `self > other`.
    #[inline(always)]
    pub fn gt(self, other: Self) -> Mask {
        Mask(backend::lt(other.0, self.0))
    }
}

/// For each mask of `N` comparisons (`M` = 2^N masks; bit k: lane k inside), the lanes that
/// are set, in order, then zeros: a candidate scan writes all `N` slots of a group and
/// counts only the kept ones (the `f64` and `f32` sweeps' compaction).
pub(crate) const fn compaction_table<const N: usize, const M: usize>() -> [[u8; N]; M] {
    assert!(M == 1 << N);
    let mut table = [[0u8; N]; M];
    let mut mask = 0;
    while mask < M {
        let (mut slot, mut lane) = (0, 0);
        while lane < N {
            if mask & (1 << lane) != 0 {
                table[mask][slot] = lane as u8;
                slot += 1;
            }
            lane += 1;
        }
        mask += 1;
    }
    table
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
impl F64s {
    /// The AVX register (for the conversions of [`crate::lanes32`]).
    #[inline(always)]
    pub(crate) fn register(self) -> std::arch::x86_64::__m256d {
        self.0
    }
}

impl Mask {
    /// Bit k set where lane k is set.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        backend::bits(self.0)
    }

    /// Lane k is `if_true`'s where the mask is set, `if_false`'s elsewhere.
    #[inline(always)]
    pub fn select(self, if_true: F64s, if_false: F64s) -> F64s {
        F64s(backend::select(self.0, if_true.0, if_false.0))
    }
}

macro_rules! lane_operator {
    ($trait:ident, $method:ident, $backend:ident) => {
        impl $trait for F64s {
            type Output = F64s;
            #[inline(always)]
            fn $method(self, other: F64s) -> F64s {
                F64s(backend::$backend(self.0, other.0))
            }
        }
        impl $trait<f64> for F64s {
            type Output = F64s;
            #[inline(always)]
            fn $method(self, other: f64) -> F64s {
                self.$method(F64s::splat(other))
            }
        }
        impl $trait<F64s> for f64 {
            type Output = F64s;
            #[inline(always)]
            fn $method(self, other: F64s) -> F64s {
                F64s::splat(self).$method(other)
            }
        }
    };
}
lane_operator!(Add, add, add);
lane_operator!(Sub, sub, sub);
lane_operator!(Mul, mul, mul);
lane_operator!(Div, div, div);

impl Neg for F64s {
    type Output = F64s;
    #[inline(always)]
    fn neg(self) -> F64s {
        F64s(backend::neg(self.0))
    }
}

impl AddAssign for F64s {
    #[inline(always)]
    fn add_assign(&mut self, other: F64s) {
        *self = *self + other;
    }
}

/// The lane operations on AVX registers. Each is the IEEE operation of the scalar code
/// (no fused multiply-add), so the lanes give the scalar bits.
#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
mod avx {
    use std::arch::x86_64::*;

    pub(super) type Lanes = __m256d;

    /// The x and y lanes of the 2D vectors `(xy[2 j_k], xy[2 j_k + 1])`: four 128-bit loads
    /// and a transpose instead of eight scalar loads.
    #[inline(always)]
    pub(super) fn gather_xy(xy: &[f64], js: [usize; 4]) -> [Lanes; 2] {
        let last = js[0].max(js[1]).max(js[2]).max(js[3]);
        assert!(2 * last + 1 < xy.len(), "2D gather outside the field");
        // SAFETY: every load reads xy[2 j], xy[2 j + 1] with 2 j + 1 < len (checked above);
        // the build enables AVX.
        unsafe {
            let load = |j: usize| _mm_loadu_pd(xy.as_ptr().add(2 * j));
            let even = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(load(js[0])), load(js[2]));
            let odd = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(load(js[1])), load(js[3]));
            [_mm256_unpacklo_pd(even, odd), _mm256_unpackhi_pd(even, odd)]
        }
    }

    /// The x and y lanes of four consecutive 2D vectors `xy[0..8]`.
    #[inline(always)]
    pub(super) fn load_xy(xy: &[f64]) -> [Lanes; 2] {
        assert!(xy.len() >= 8, "2D load outside the field");
        // SAFETY: two unaligned 256-bit loads of xy[0..8] (checked above); AVX is enabled.
        unsafe {
            let low = _mm256_loadu_pd(xy.as_ptr());
            let high = _mm256_loadu_pd(xy.as_ptr().add(4));
            let even = _mm256_permute2f128_pd::<0x20>(low, high);
            let odd = _mm256_permute2f128_pd::<0x31>(low, high);
            [_mm256_unpacklo_pd(even, odd), _mm256_unpackhi_pd(even, odd)]
        }
    }

    #[inline(always)]
    pub(super) fn splat(value: f64) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_set1_pd(value) }
    }
    #[inline(always)]
    pub(super) fn from_array(values: [f64; 4]) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_set_pd(values[3], values[2], values[1], values[0]) }
    }
    #[inline(always)]
    pub(super) fn to_array(lanes: Lanes) -> [f64; 4] {
        let mut out = [0.0; 4];
        // SAFETY: `out` holds four f64 (an unaligned store); the build enables AVX.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), lanes) };
        out
    }
    #[inline(always)]
    pub(super) fn add(a: Lanes, b: Lanes) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_add_pd(a, b) }
    }
    #[inline(always)]
    pub(super) fn sub(a: Lanes, b: Lanes) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_sub_pd(a, b) }
    }
    #[inline(always)]
    pub(super) fn mul(a: Lanes, b: Lanes) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_mul_pd(a, b) }
    }
    #[inline(always)]
    pub(super) fn div(a: Lanes, b: Lanes) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_div_pd(a, b) }
    }
    #[inline(always)]
    pub(super) fn neg(a: Lanes) -> Lanes {
        // −x flips the sign bit, as the scalar negation does.
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_xor_pd(a, _mm256_set1_pd(-0.0)) }
    }
    #[inline(always)]
    pub(super) fn sqrt(a: Lanes) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_sqrt_pd(a) }
    }
    #[inline(always)]
    pub(super) fn abs(a: Lanes) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), a) }
    }
    #[inline(always)]
    pub(super) fn min(a: Lanes, b: Lanes) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_min_pd(a, b) }
    }
    #[inline(always)]
    pub(super) fn max(a: Lanes, b: Lanes) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_max_pd(a, b) }
    }
    #[inline(always)]
    pub(super) fn lt(a: Lanes, b: Lanes) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(a, b) }
    }
    #[inline(always)]
    pub(super) fn bits(mask: Lanes) -> u32 {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_movemask_pd(mask) as u32 }
    }
    #[inline(always)]
    pub(super) fn select(mask: Lanes, if_true: Lanes, if_false: Lanes) -> Lanes {
        // SAFETY: this module is compiled only when the build enables AVX.
        unsafe { _mm256_blendv_pd(if_false, if_true, mask) }
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
use avx as backend;
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
use portable as backend;

/// The lane operations as plain arrays, for builds without AVX (compiled in every build, so
/// that the tests compare it with the AVX operations).
#[cfg_attr(
    all(target_arch = "x86_64", target_feature = "avx", not(test)),
    allow(dead_code)
)]
mod portable {
    pub(super) type Lanes = [f64; 4];

    #[inline(always)]
    fn zip(a: Lanes, b: Lanes, f: impl Fn(f64, f64) -> f64) -> Lanes {
        [f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])]
    }
    #[inline(always)]
    pub(super) fn splat(value: f64) -> Lanes {
        [value; 4]
    }
    #[inline(always)]
    pub(super) fn from_array(values: [f64; 4]) -> Lanes {
        values
    }
    #[inline(always)]
    pub(super) fn to_array(lanes: Lanes) -> [f64; 4] {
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
    pub(super) fn neg(a: Lanes) -> Lanes {
        a.map(|x| -x)
    }
    #[inline(always)]
    pub(super) fn sqrt(a: Lanes) -> Lanes {
        a.map(f64::sqrt)
    }
    #[inline(always)]
    pub(super) fn abs(a: Lanes) -> Lanes {
        a.map(f64::abs)
    }
    #[inline(always)]
    pub(super) fn min(a: Lanes, b: Lanes) -> Lanes {
        zip(a, b, f64::min)
    }
    #[inline(always)]
    pub(super) fn max(a: Lanes, b: Lanes) -> Lanes {
        zip(a, b, f64::max)
    }
    #[inline(always)]
    pub(super) fn lt(a: Lanes, b: Lanes) -> Lanes {
        zip(a, b, |x, y| if x < y { 1.0 } else { 0.0 })
    }
    #[inline(always)]
    pub(super) fn bits(mask: Lanes) -> u32 {
        (0..4).map(|k| u32::from(mask[k] != 0.0) << k).sum()
    }
    #[inline(always)]
    pub(super) fn select(mask: Lanes, if_true: Lanes, if_false: Lanes) -> Lanes {
        let pick = |k: usize| {
            if mask[k] != 0.0 {
                if_true[k]
            } else {
                if_false[k]
            }
        };
        [pick(0), pick(1), pick(2), pick(3)]
    }
}

/// One vector of `V` per pair of a batch, stored by axis. Axes beyond `V::DIM` are unused.
#[derive(Clone, Copy, Debug)]
pub struct VLanes<V: Vector> {
    axes: [F64s; 3],
    dimension: PhantomData<V>,
}

impl<V: Vector> VLanes<V> {
    /// Lane k is the vector `f(k)`.
    #[inline(always)]
    pub fn from_vectors(mut f: impl FnMut(usize) -> V) -> Self {
        let vectors = [f(0), f(1), f(2), f(3)];
        let mut axes = [F64s::splat(0.0); 3];
        for (axis, lanes) in axes.iter_mut().enumerate().take(V::DIM) {
            *lanes = F64s::from_fn(|k| vectors[k].component(axis));
        }
        Self {
            axes,
            dimension: PhantomData,
        }
    }

    /// Lane k is the vector `field[js[k]]`.
    ///
    /// # Panics
    /// If an index is outside `field`.
    #[inline(always)]
    pub fn gather(field: &[V], js: [usize; LANES]) -> Self {
        #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
        if V::DIM == 2 && std::mem::size_of::<V>() == 16 {
            // A 2D vector is its x then its y (`Vector::component`, checked in the tests).
            let [x, y] = backend::gather_xy(bytemuck::cast_slice(field), js);
            return Self::from_axes([F64s(x), F64s(y), F64s::splat(0.0)]);
        }
        let last = js[0].max(js[1]).max(js[2]).max(js[3]);
        assert!(last < field.len(), "gather outside the field");
        Self::from_vectors(|k| field[js[k]])
    }

    /// Lane k is the vector `group[k]` of LANES consecutive vectors.
    ///
    /// # Panics
    /// If `group` holds fewer than LANES vectors.
    #[inline(always)]
    pub fn load(group: &[V]) -> Self {
        #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
        if V::DIM == 2 && std::mem::size_of::<V>() == 16 {
            let [x, y] = backend::load_xy(bytemuck::cast_slice(&group[..LANES]));
            return Self::from_axes([F64s(x), F64s(y), F64s::splat(0.0)]);
        }
        Self::from_vectors(|k| group[k])
    }

    #[inline(always)]
    fn from_axes(axes: [F64s; 3]) -> Self {
        Self {
            axes,
            dimension: PhantomData,
        }
    }

    /// Every lane the zero vector.
    /// The lanes of one axis.
    #[inline(always)]
    pub fn axis(&self, axis: usize) -> F64s {
        self.axes[axis]
    }

    #[inline(always)]
    pub fn zero() -> Self {
        Self {
            axes: [F64s::splat(0.0); 3],
            dimension: PhantomData,
        }
    }

    /// The sum of the lanes' vectors, axis by axis in the order of [`F64s::sum_lanes`].
    #[inline(always)]
    pub fn sum_lanes(&self) -> V {
        V::from_fn(|axis| self.axes[axis].sum_lanes())
    }

    /// Every lane the vector `v`.
    #[inline(always)]
    pub fn splat(v: V) -> Self {
        Self::from_vectors(|_| v)
    }

    /// The vector of lane k.
    #[inline(always)]
    pub fn lane(&self, k: usize) -> V {
        V::from_fn(|axis| self.axes[axis].lane(k))
    }

    #[inline(always)]
    fn map_axes(self, mut f: impl FnMut(usize, F64s) -> F64s) -> Self {
        let mut axes = self.axes;
        for (axis, lanes) in axes.iter_mut().enumerate().take(V::DIM) {
            *lanes = f(axis, *lanes);
        }
        Self {
            axes,
            dimension: PhantomData,
        }
    }

    /// Lane-wise scalar product, summed over the axes in order (as `glam`'s `dot`).
    #[inline(always)]
    pub fn dot(self, other: Self) -> F64s {
        let mut sum = self.axes[0] * other.axes[0];
        for axis in 1..V::DIM {
            sum += self.axes[axis] * other.axes[axis];
        }
        sum
    }

    /// Each lane's vector times its lane of `scale`.
    #[inline(always)]
    pub fn scale(self, scale: F64s) -> Self {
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
    use glam::DVec3;

    #[test]
    fn lanes_give_the_scalar_arithmetic_bit_for_bit() {
        let a = [0.1, -2.5, 1e-300, 7.0];
        let b = [3.0, 0.3, 2.0, -1e-8];
        let (x, y) = (F64s::from_array(a), F64s::from_array(b));
        for k in 0..LANES {
            assert_eq!(((x * y + x) / y).lane(k), (a[k] * b[k] + a[k]) / b[k]);
            assert_eq!((x - y).abs().sqrt().lane(k), (a[k] - b[k]).abs().sqrt());
            assert_eq!((-x).lane(k).to_bits(), (-a[k]).to_bits());
            assert_eq!(x.min(y).lane(k), a[k].min(b[k]));
            assert_eq!(x.max(y).lane(k), a[k].max(b[k]));
            assert_eq!(
                x.lt(y).select(x, y).lane(k),
                if a[k] < b[k] { a[k] } else { b[k] }
            );
            assert_eq!(
                x.gt(y).select(x, y).lane(k),
                if a[k] > b[k] { a[k] } else { b[k] }
            );
        }
        assert_eq!(x.sum_lanes(), (a[0] + a[1]) + (a[2] + a[3]));
        assert_eq!(y.max_lanes(), 3.0);
        let with_nan = F64s::from_array([1.0, f64::NAN, 4.0, -2.0]);
        assert_eq!(with_nan.max_lanes(), 4.0);
        let vectors = VLanes::<DVec3>::from_vectors(|k| DVec3::new(a[k], b[k], 1.0));
        assert_eq!(
            vectors.sum_lanes(),
            DVec3::new(x.sum_lanes(), y.sum_lanes(), 4.0)
        );
        assert_eq!(VLanes::<DVec3>::zero().sum_lanes(), DVec3::ZERO);
    }

    /// The gathers and loads give each lane its vector, in 2D (transposed loads under AVX)
    /// and in 3D.
    #[test]
    fn gathers_and_loads_give_each_lane_its_vector() {
        use glam::DVec2;
        let planar: Vec<DVec2> = (0..9)
            .map(|k| DVec2::new(k as f64, -0.5 * k as f64))
            .collect();
        let spatial: Vec<DVec3> = planar.iter().map(|v| v.extend(1.0 + v.x)).collect();
        let js = [7, 0, 8, 3];
        let gathered = VLanes::gather(&planar, js);
        let loaded = VLanes::load(&planar[5..]);
        let gathered_3d = VLanes::gather(&spatial, js);
        let loaded_3d = VLanes::load(&spatial[5..]);
        for k in 0..LANES {
            assert_eq!(gathered.lane(k), planar[js[k]]);
            assert_eq!(loaded.lane(k), planar[5 + k]);
            assert_eq!(gathered_3d.lane(k), spatial[js[k]]);
            assert_eq!(loaded_3d.lane(k), spatial[5 + k]);
        }
    }

    /// The AVX operations and the plain arrays give the same bits on awkward values
    /// (subnormals, signed zeros, huge and tiny magnitudes).
    #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
    #[test]
    fn avx_and_portable_lanes_give_the_same_bits() {
        let values = [
            0.0,
            -0.0,
            1.0,
            -1.5,
            1e-310,
            -3e-320,
            1e300,
            7.0 / 3.0,
            2f64.sqrt(),
            -1e-12,
            0.1,
            4.0e15,
        ];
        let bits = |lanes: [f64; 4]| lanes.map(f64::to_bits);
        for w in values.windows(8) {
            let (a, b) = ([w[0], w[1], w[2], w[3]], [w[4], w[5], w[6], w[7]]);
            let (x, y) = (avx::from_array(a), avx::from_array(b));
            let (p, q) = (portable::from_array(a), portable::from_array(b));
            let pairs: [([f64; 4], [f64; 4]); 10] = [
                (
                    avx::to_array(avx::splat(a[0])),
                    portable::to_array(portable::splat(a[0])),
                ),
                (avx::to_array(avx::min(x, y)), portable::min(p, q)),
                (avx::to_array(avx::max(x, y)), portable::max(p, q)),
                (avx::to_array(avx::add(x, y)), portable::add(p, q)),
                (avx::to_array(avx::sub(x, y)), portable::sub(p, q)),
                (avx::to_array(avx::mul(x, y)), portable::mul(p, q)),
                (avx::to_array(avx::div(x, y)), portable::div(p, q)),
                (avx::to_array(avx::neg(x)), portable::neg(p)),
                (
                    avx::to_array(avx::sqrt(avx::abs(x))),
                    portable::sqrt(portable::abs(p)),
                ),
                (
                    avx::to_array(avx::select(avx::lt(x, y), x, y)),
                    portable::select(portable::lt(p, q), p, q),
                ),
            ];
            for (k, (fast, plain)) in pairs.iter().enumerate() {
                assert_eq!(bits(*fast), bits(*plain), "operation {k} on {a:?}, {b:?}");
            }
            assert_eq!(avx::bits(avx::lt(x, y)), portable::bits(portable::lt(p, q)));
        }
    }

    #[test]
    fn vector_lanes_dot_as_glam() {
        let u = VLanes::<DVec3>::from_vectors(|k| DVec3::new(k as f64 + 0.1, -0.7, 1.0 / 3.0));
        let v = VLanes::<DVec3>::from_vectors(|k| DVec3::new(0.3, k as f64 * 1e-3, 2.9));
        for k in 0..LANES {
            assert_eq!(u.dot(v).lane(k), u.lane(k).dot(v.lane(k)));
            assert_eq!(u.scale(F64s::splat(0.7)).lane(k), u.lane(k) * 0.7);
            assert_eq!(u.plus(v).lane(k), u.lane(k) + v.lane(k));
            assert_eq!(u.minus(v).lane(k), u.lane(k) - v.lane(k));
        }
    }
}
