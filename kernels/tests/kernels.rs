//! Kernel properties: normalisation in 1D, 2D and 3D, lattice moments (partition of unity,
//! zero gradient sum, −I first moment), gradient consistency, positivity and compact support.

use ressac_core::catalogue::catalogue;
use ressac_core::kernel::{DynKernel, Kernel, KernelEval};
use ressac_core::testing::{gradient_consistency, lattice_moments, radial_integral};
use ressac_core::DVec3;
use ressac_kernels::{CubicSpline, QuinticSpline, WendlandC2};

fn kernels() -> Vec<(&'static str, Box<dyn DynKernel>)> {
    vec![
        ("CubicSpline", Box::new(CubicSpline)),
        ("WendlandC2", Box::new(WendlandC2)),
        ("QuinticSpline", Box::new(QuinticSpline)),
    ]
}

#[test]
fn every_kernel_integrates_to_one_in_2d_and_3d() {
    for (name, k) in kernels() {
        for dim in [1, 2, 3] {
            let integral = radial_integral(&*k, dim);
            assert!(
                (integral - 1.0).abs() < 1e-6,
                "{name} in {dim}D: ∫W dV = {integral}"
            );
        }
    }
}

#[test]
fn a_wrong_normalisation_is_detected() {
    // The check must fail for a kernel normalised with the 2D constant in 3D.
    #[derive(Clone, Copy, Debug)]
    struct Wrong;
    impl Kernel for Wrong {
        fn support(&self) -> f64 {
            2.0
        }
        fn shape(&self, q: f64) -> f64 {
            CubicSpline.shape(q)
        }
        fn shape_derivative(&self, q: f64) -> f64 {
            CubicSpline.shape_derivative(q)
        }
        fn normalisation(&self, _dim: usize) -> f64 {
            CubicSpline.normalisation(2)
        }
    }
    assert!((radial_integral(&Wrong, 3) - 1.0).abs() > 1e-2);
}

#[test]
fn lattice_moments_are_partition_of_unity_zero_gradient_and_minus_identity() {
    // At h/dx = 1.3 (Ressac's default) the lattice sums are within 3 % of their continuous
    // values; at h/dx = 2 within 0.5 %.
    for (name, k) in kernels() {
        for (dim, h_over_dx, tolerance) in [
            (2, 1.3, 3e-2),
            (3, 1.3, 3e-2),
            (2, 2.0, 5e-3),
            (3, 2.0, 5e-3),
        ] {
            let m = lattice_moments(&*k, dim, h_over_dx);
            assert!(
                (m.sum_w - 1.0).abs() < tolerance,
                "{name} {dim}D h/dx {h_over_dx}: Σ V W = {}",
                m.sum_w
            );
            for a in 0..3 {
                assert!(
                    m.sum_gradient[a].abs() < 1e-10,
                    "{name} {dim}D: Σ V ∇W = {:?}",
                    m.sum_gradient
                );
                for b in 0..3 {
                    let expected = if a == b && a < dim { -1.0 } else { 0.0 };
                    assert!(
                        (m.moment[a][b] - expected).abs() < tolerance,
                        "{name} {dim}D h/dx {h_over_dx}: moment[{a}][{b}] = {}",
                        m.moment[a][b]
                    );
                }
            }
        }
    }
}

#[test]
fn derivatives_match_finite_differences() {
    for (name, k) in kernels() {
        let e = gradient_consistency(&*k);
        assert!(e < 1e-6, "{name}: relative derivative error {e}");
    }
}

#[test]
fn kernels_are_positive_decreasing_and_compactly_supported() {
    for (name, k) in kernels() {
        let s = k.support_dyn();
        let mut last = f64::INFINITY;
        for i in 0..=300 {
            let q = s * i as f64 / 300.0;
            let w = k.shape_dyn(q);
            assert!(w >= 0.0, "{name}: f({q}) = {w}");
            assert!(w <= last + 1e-15, "{name} not decreasing at q = {q}");
            last = w;
        }
        assert_eq!(k.shape_dyn(s), 0.0, "{name}");
        assert_eq!(k.shape_dyn(s + 0.1), 0.0, "{name}");
        assert_eq!(k.shape_derivative_dyn(s + 0.1), 0.0, "{name}");
    }
}

#[test]
fn kernel_eval_gradient_factor_is_the_radial_derivative() {
    let eval = KernelEval::new(WendlandC2, 0.01, 2);
    for r in [0.001, 0.005, 0.013, 0.019] {
        let e = 1e-8;
        let dwdr = (eval.value(r + e) - eval.value(r - e)) / (2.0 * e);
        let f = eval.gradient_factor(r);
        assert!((f * r - dwdr).abs() < 1e-5 * dwdr.abs().max(1.0), "r = {r}");
    }
    assert_eq!(eval.gradient_factor(0.0), 0.0);
    assert_eq!(eval.value(0.021), 0.0);
}

/// The division-free `f'(q)/q` overrides agree with `f'(q)/q` on every branch, and the
/// bound gradient factor is `dW/dr / r` for every kernel (central differences of W).
#[test]
fn shape_derivative_over_q_matches_the_derivative_for_every_kernel() {
    fn check<K: Kernel>(name: &str, k: K) {
        let s = k.support();
        for i in 1..=400 {
            let q = (s + 0.2) * i as f64 / 400.0;
            let direct = k.shape_derivative(q) / q;
            let over_q = k.shape_derivative_over_q(q);
            assert!(
                (direct - over_q).abs() <= 1e-13 * direct.abs().max(1.0),
                "{name}: f'(q)/q at q = {q}: {direct} against {over_q}"
            );
        }
        let h = 0.01;
        for dim in [2, 3] {
            let eval = KernelEval::new(k, h, dim);
            for i in 1..40 {
                let r = s * h * i as f64 / 40.0;
                let e = 1e-8;
                let dwdr = (eval.value(r + e) - eval.value(r - e)) / (2.0 * e);
                let f = eval.gradient_factor(r);
                let scale = eval.value(0.0) / h;
                assert!(
                    (f * r - dwdr).abs() < 1e-5 * scale,
                    "{name} {dim}D at r = {r}: F r = {} against dW/dr = {dwdr}",
                    f * r
                );
            }
        }
    }
    check("CubicSpline", CubicSpline);
    check("WendlandC2", WendlandC2);
    check("QuinticSpline", QuinticSpline);
}

/// The lane forms of `f'(q)/q` and of the gradient factor (four distances at a time) give
/// the scalar forms' bits for every kernel, inside the support, on its edge and beyond it.
#[test]
fn lane_forms_give_the_scalar_bits_for_every_kernel() {
    use ressac_core::lanes::{F64s, LANES};
    fn check<K: Kernel>(name: &str, k: K) {
        let s = k.support();
        let eval = KernelEval::new(k, 0.013, 2);
        for i in 0..100 {
            let q = F64s::from_fn(|lane| (s + 0.3) * (4 * i + lane) as f64 / 400.0);
            let r = q * 0.013;
            let over_q = k.shape_derivative_over_q_lanes(q);
            let factor = eval.gradient_factor_lanes(r);
            for lane in 0..LANES {
                let (q, r) = (q.lane(lane), r.lane(lane));
                if q > 0.0 {
                    let scalar = k.shape_derivative_over_q(q);
                    assert_eq!(
                        over_q.lane(lane).to_bits(),
                        scalar.to_bits(),
                        "{name} f'/q({q})"
                    );
                }
                let scalar = eval.gradient_factor(r);
                assert_eq!(
                    factor.lane(lane).to_bits(),
                    scalar.to_bits(),
                    "{name} F({r})"
                );
            }
        }
    }
    check("CubicSpline", CubicSpline);
    check("WendlandC2", WendlandC2);
    check("QuinticSpline", QuinticSpline);
}

/// The lattice sums at the centre particle i of a finite 3D cubic block of particles of
/// spacing dx, through the pair loop's [`KernelEval`] (value and gradient factor, `DVec3`
/// positions): `Σ V_j W_ij`, `Σ V_j ∇_i W_ij` and `Σ V_j (x_j − x_i) ⊗ ∇_j W_ij` (with
/// `∇_j W_ij = −∇_i W_ij`), V_j = dx³. The block reaches one spacing past the support on
/// every side, so i is interior.
fn interior_sums_3d<K: Kernel>(kernel: K, h_over_dx: f64) -> (f64, DVec3, [[f64; 3]; 3]) {
    let dx = 0.01;
    let h = h_over_dx * dx;
    let eval = KernelEval::new(kernel, h, 3);
    let reach = (eval.radius / dx).ceil() as i64 + 1;
    let volume = dx * dx * dx;
    // An offset origin, so the sums do not rely on x_i = 0.
    let x_i = DVec3::new(0.37, -0.21, 0.05);
    let (mut sum_w, mut sum_gradient, mut moment) = (0.0, DVec3::ZERO, [[0.0; 3]; 3]);
    for a in -reach..=reach {
        for b in -reach..=reach {
            for c in -reach..=reach {
                let x_j = x_i + dx * DVec3::new(a as f64, b as f64, c as f64);
                let x_ij = x_i - x_j;
                let r = x_ij.length();
                sum_w += volume * eval.value(r);
                // ∇_i W_ij = F(r) x_ij, as in the pair loop.
                let gradient_i = eval.gradient_factor(r) * x_ij;
                sum_gradient += volume * gradient_i;
                let (x_ji, gradient_j) = (-x_ij, -gradient_i);
                for (p, row) in moment.iter_mut().enumerate() {
                    for (q, entry) in row.iter_mut().enumerate() {
                        *entry += volume * x_ji[p] * gradient_j[q];
                    }
                }
            }
        }
    }
    (sum_w, sum_gradient, moment)
}

/// What is wrong with the 3D interior sums of `kernel` at h = `h_over_dx` dx: each sum
/// against its continuous value (1, 0, −I) within `tolerance`; empty when all hold.
fn interior_sum_errors<K: Kernel>(kernel: K, h_over_dx: f64, tolerance: f64) -> Vec<String> {
    let (sum_w, sum_gradient, moment) = interior_sums_3d(kernel, h_over_dx);
    let mut errors = Vec::new();
    if (sum_w - 1.0).abs() > tolerance {
        errors.push(format!("Σ V W = {sum_w}"));
    }
    // By the lattice's symmetry the gradient sum vanishes to rounding; the scale is the
    // largest single term, V |∇W| ~ V σ / h⁴.
    let gradient_scale = 0.01f64.powi(3) / (h_over_dx * 0.01).powi(4);
    if sum_gradient.abs().max_element() > 1e-12 * gradient_scale {
        errors.push(format!("Σ V ∇W = {sum_gradient}"));
    }
    for (p, row) in moment.iter().enumerate() {
        for (q, entry) in row.iter().enumerate() {
            let expected = if p == q { -1.0 } else { 0.0 };
            if (entry - expected).abs() > tolerance {
                errors.push(format!("moment[{p}][{q}] = {entry}"));
            }
        }
    }
    errors
}

/// Every shipped kernel, by the names the plugin registry holds: a kernel added to the crate
/// and registered without being added here fails the interior-sum test below.
fn shipped_kernel_names() -> Vec<String> {
    ressac_kernels::link();
    let group = catalogue()
        .into_iter()
        .find(|g| g.role == "kernel")
        .expect("a kernel group");
    let mut names: Vec<String> = group.plugins.into_iter().map(|p| p.name).collect();
    names.sort();
    names
}

/// Tolerances of the 3D interior sums (|Σ V W − 1| and each moment entry against −I), per
/// kernel at h = 1.3 dx and 1.6 dx. Measured (`Σ V W − 1`, `moment[0][0] + 1`): cubic spline
/// −2.7e-3, 6.5e-3 at 1.3 and 2.2e-3, 6.7e-4 at 1.6; quintic spline −1.2e-4, 1.7e-4 and
/// 8.3e-5, 1.4e-4; Wendland C2 9.5e-3, 2.1e-2 and 2.7e-3, 1.1e-4. Each tolerance is about
/// 1.5 × the larger error, so a 3D normalisation constant off by more than 3 % (the 2D
/// constant, or a constant for the support-h scaling, are off by 30 % and more) fails.
fn interior_tolerances(name: &str) -> [(f64, f64); 2] {
    match name {
        "CubicSpline" => [(1.3, 1.0e-2), (1.6, 4.0e-3)],
        "QuinticSpline" => [(1.3, 1.0e-3), (1.6, 1.0e-3)],
        "WendlandC2" => [(1.3, 3.0e-2), (1.6, 5.0e-3)],
        other => panic!("no tolerance for kernel {other}"),
    }
}

/// The failures of `kernel` (named `name`) at both spacings.
fn interior_failures<K: Kernel>(name: &str, kernel: K) -> Vec<String> {
    let mut failures = Vec::new();
    for (h_over_dx, tolerance) in interior_tolerances(name) {
        let errors = interior_sum_errors(kernel, h_over_dx, tolerance);
        if !errors.is_empty() {
            failures.push(format!("{name} 3D h/dx {h_over_dx}: {}", errors.join(", ")));
        }
    }
    failures
}

#[test]
fn every_shipped_kernel_sums_to_one_with_zero_gradient_and_minus_identity_in_3d() {
    assert_eq!(
        shipped_kernel_names(),
        ["CubicSpline", "QuinticSpline", "WendlandC2"],
        "a kernel is registered that this test does not check"
    );
    let mut failures = interior_failures("CubicSpline", CubicSpline);
    failures.extend(interior_failures("QuinticSpline", QuinticSpline));
    failures.extend(interior_failures("WendlandC2", WendlandC2));
    assert!(failures.is_empty(), "{failures:?}");
}

#[test]
fn the_interior_sums_catch_a_3d_normalisation_off_by_three_percent() {
    // Each shipped kernel's shape with its 3D constant 3 % high, and 3 % low: every one
    // fails the interior sums at one spacing at least.
    #[derive(Clone, Copy, Debug)]
    struct Scaled<K: Kernel>(K, f64);
    impl<K: Kernel> Kernel for Scaled<K> {
        fn support(&self) -> f64 {
            self.0.support()
        }
        fn shape(&self, q: f64) -> f64 {
            self.0.shape(q)
        }
        fn shape_derivative(&self, q: f64) -> f64 {
            self.0.shape_derivative(q)
        }
        fn normalisation(&self, dim: usize) -> f64 {
            self.0.normalisation(dim) * if dim == 3 { self.1 } else { 1.0 }
        }
    }
    for factor in [1.03, 0.97] {
        assert!(!interior_failures("CubicSpline", Scaled(CubicSpline, factor)).is_empty());
        assert!(!interior_failures("QuinticSpline", Scaled(QuinticSpline, factor)).is_empty());
        assert!(!interior_failures("WendlandC2", Scaled(WendlandC2, factor)).is_empty());
    }
}

/// The single-precision lane form of the gradient factor follows the `f64` form to `f32`
/// rounding (a few units in the last place of the largest factor) for every kernel, and is
/// zero at r = 0 and beyond the support.
#[test]
fn single_precision_gradient_factor_follows_the_f64_form() {
    use ressac_core::lanes32::{F32s, LANES32};
    fn check<K: Kernel>(name: &str, k: K) {
        let (h, s) = (0.013, k.support());
        let eval = KernelEval::new(k, h, 2);
        let largest = (0..=1000)
            .map(|i| eval.gradient_factor(s * h * i as f64 / 1000.0).abs())
            .fold(0.0, f64::max);
        for i in 0..100 {
            let r = F32s::from_fn(|lane| ((s + 0.3) * h * (8 * i + lane) as f64 / 800.0) as f32);
            let factor = eval.gradient_factor_lanes32(r);
            for lane in 0..LANES32 {
                let r = f64::from(r.lane(lane));
                let exact = eval.gradient_factor(r);
                let single = f64::from(factor.lane(lane));
                assert!(
                    (single - exact).abs() <= 4e-7 * largest,
                    "{name} F({r}) = {single} against {exact}"
                );
                if r == 0.0 || r >= s * h {
                    assert_eq!(single, 0.0, "{name} F({r})");
                }
            }
        }
    }
    check("CubicSpline", CubicSpline);
    check("WendlandC2", WendlandC2);
    check("QuinticSpline", QuinticSpline);
}
