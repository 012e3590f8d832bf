//! Kernel properties: normalisation in 1D, 2D and 3D, lattice moments (partition of unity,
//! zero gradient sum, −I first moment), gradient consistency, positivity and compact support.

use ressac_core::kernel::{DynKernel, Kernel, KernelEval};
use ressac_core::testing::{gradient_consistency, lattice_moments, radial_integral};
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
