//! Volume fraction transport in prescribed velocity fields.

use ressac_vof::advect::{advect, AdvectWork, Cicsam, Upwind, VolumeFractionScheme};
use ressac_vof::grid::Grid;
use ressac_vof::plic::{self, Plic};

/// Face velocities of the Rider-Kothe single vortex at time t,
/// ψ = sin²(πx) sin²(πy) cos(πt/T)/π on the unit square, from ψ at the cell corners so that
/// the discrete divergence is exactly zero.
fn vortex(g: &Grid, t: f64, period: f64, u: &mut [f64], v: &mut [f64]) {
    use std::f64::consts::PI;
    let psi = |x: f64, y: f64| {
        (PI * x).sin().powi(2) * (PI * y).sin().powi(2) * (PI * t / period).cos() / PI
    };
    for j in 0..g.ny {
        for i in 0..=g.nx {
            let x = i as f64 * g.dx;
            u[g.u(i, j)] = (psi(x, (j + 1) as f64 * g.dy) - psi(x, j as f64 * g.dy)) / g.dy;
        }
    }
    for j in 0..=g.ny {
        for i in 0..g.nx {
            let y = j as f64 * g.dy;
            v[g.v(i, j)] = -(psi((i + 1) as f64 * g.dx, y) - psi(i as f64 * g.dx, y)) / g.dx;
        }
    }
}

/// Exact area fraction of the disc of radius r at (x0, y0) in each cell (sub-sampled).
fn disc(g: &Grid, x0: f64, y0: f64, r: f64) -> Vec<f64> {
    let n = 12;
    let mut c = vec![0.0; g.cells()];
    for j in 0..g.ny {
        for i in 0..g.nx {
            let mut s = 0;
            for a in 0..n {
                for b in 0..n {
                    let x = (i as f64 + (a as f64 + 0.5) / n as f64) * g.dx - x0;
                    let y = (j as f64 + (b as f64 + 0.5) / n as f64) * g.dy - y0;
                    if x * x + y * y < r * r {
                        s += 1;
                    }
                }
            }
            c[g.c(i, j)] = s as f64 / (n * n) as f64;
        }
    }
    c
}

/// Carries a disc through the reversing vortex (period T) and returns the L1 shape error
/// Σ|c − c₀| dx dy relative to the disc area, the relative volume change, and the largest
/// bound violation.
fn vortex_error(n: usize, scheme: &dyn VolumeFractionScheme, period: f64) -> (f64, f64, f64) {
    let g = Grid::new(n, n, 1.0, 1.0, false);
    let c0 = disc(&g, 0.5, 0.75, 0.15);
    let mut c = c0.clone();
    let (mut u, mut v) = (vec![0.0; g.nu()], vec![0.0; g.nv()]);
    let mut work = AdvectWork::new(&g);
    let dt = 0.1 * g.dx; // |u| ≤ 1: cell Courant number ≤ 0.2, face Courant ≤ 0.1
    let steps = (period / dt).round() as usize;
    let dt = period / steps as f64;
    let mut worst = 0.0f64;
    for s in 0..steps {
        vortex(&g, (s as f64 + 0.5) * dt, period, &mut u, &mut v);
        advect(&g, &mut c, &u, &v, dt, scheme, s % 2 == 1, &mut work);
        for &x in &c {
            worst = worst.max(-x).max(x - 1.0);
        }
    }
    let area: f64 = c0.iter().sum();
    let err: f64 = c.iter().zip(&c0).map(|(a, b)| (a - b).abs()).sum::<f64>() / area;
    let vol = (c.iter().sum::<f64>() - area) / area;
    (err, vol, worst)
}

/// The disc returns to its start; the shape error falls with the grid size, CICSAM beats
/// upwind, the volume is conserved and c stays in [0, 1].
#[test]
fn vortex_disc_returns_and_converges() {
    let cicsam = Cicsam { k_gamma: 1.0 };
    let mut errs = Vec::new();
    for n in [32, 64, 128] {
        let (e, vol, worst) = vortex_error(n, &cicsam, 2.0);
        println!("CICSAM single vortex T = 2, {n}x{n}: L1 shape error / area = {e:.4}, volume change {vol:.2e}");
        assert!(vol.abs() < 1e-10, "volume change {vol:e} on {n}^2");
        assert!(worst <= 1e-6, "bounds violated by {worst:e} on {n}^2");
        errs.push(e);
    }
    assert!(
        errs[1] < 0.8 * errs[0] && errs[2] < 0.8 * errs[1],
        "shape error does not decrease: {errs:?}"
    );
    assert!(errs[2] < 0.1, "128^2 shape error {} too large", errs[2]);
    let (eu, _, _) = vortex_error(64, &Upwind, 2.0);
    println!("upwind single vortex T = 2, 64x64: L1 shape error / area = {eu:.4}");
    assert!(
        errs[1] < 0.5 * eu,
        "CICSAM {} not clearly better than upwind {eu}",
        errs[1]
    );
}

/// A square translated diagonally keeps its sharp edges:
/// after moving 10 cells, the interface is at most ~3 cells thick.
#[test]
fn translated_square_stays_sharp() {
    let n = 64;
    let g = Grid::new(n, n, 1.0, 1.0, false);
    let mut c = vec![0.0; g.cells()];
    for j in 10..26 {
        for i in 10..26 {
            c[g.c(i, j)] = 1.0;
        }
    }
    // Uniform velocity (1, 1); the boundary faces are closed by the grid (no flux), which
    // does not matter here because the square stays away from them.
    let (u, v) = (vec![1.0; g.nu()], vec![1.0; g.nv()]);
    let mut work = AdvectWork::new(&g);
    let dt = 0.05 * g.dx;
    let area0: f64 = c.iter().sum();
    for s in 0..200 {
        advect(
            &g,
            &mut c,
            &u,
            &v,
            dt,
            &Cicsam { k_gamma: 1.0 },
            s % 2 == 1,
            &mut work,
        );
    }
    let area: f64 = c.iter().sum();
    assert!((area - area0).abs() / area0 < 1e-10);
    // Along the row through the square's centre the transition 0.01 < c < 0.99 spans few cells.
    let j = 28;
    let mixed = (0..n)
        .filter(|&i| c[g.c(i, j)] > 0.01 && c[g.c(i, j)] < 0.99)
        .count();
    assert!(mixed <= 6, "interface smeared over {mixed} cells");
}

/// The same vortex with the geometric PLIC scheme: bounded, conservative, converging, and
/// at least as accurate as CICSAM on the 64² grid.
#[test]
fn vortex_disc_plic() {
    let mut errs = Vec::new();
    for n in [32, 64, 128] {
        let (e, vol, worst) = vortex_error(n, &Plic, 2.0);
        println!("PLIC single vortex T = 2, {n}x{n}: L1 shape error / area = {e:.4}, volume change {vol:.2e}");
        assert!(vol.abs() < 1e-10 && worst <= 1e-6);
        errs.push(e);
    }
    assert!(
        errs[1] < 0.8 * errs[0] && errs[2] < 0.8 * errs[1],
        "shape error does not decrease: {errs:?}"
    );
    let (ec, _, _) = vortex_error(64, &Cicsam { k_gamma: 1.0 }, 2.0);
    assert!(errs[1] <= ec, "PLIC {} worse than CICSAM {ec}", errs[1]);
}

/// The PLIC line constant inverts the area formula for normals in every quadrant.
#[test]
fn plic_area_inverse() {
    for k in 0..72 {
        let th = k as f64 * 5.0_f64.to_radians() + 0.01;
        let (a, b) = (th.cos(), th.sin());
        for q in 1..20 {
            let c = q as f64 / 20.0;
            let beta = plic::line_constant(a, b, c);
            let back = plic::area(a, b, beta);
            assert!((back - c).abs() < 1e-12, "theta {th}, c {c}: area {back}");
        }
    }
    // A horizontal interface at height 0.3: water below.
    assert!((plic::area(0.0, 1.0, 0.3) - 0.3).abs() < 1e-15);
    assert!((plic::area(0.0, -1.0, -0.3) - 0.7).abs() < 1e-15);
}
