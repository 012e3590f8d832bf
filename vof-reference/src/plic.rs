//! A geometric alternative to CICSAM: piecewise-linear interface calculation (PLIC).
//!
//! In each mixed cell the interface is a straight line `m·ξ = β` in cell-local coordinates
//! `ξ = (x/dx − i, y/dy − j) ∈ [0, 1]²`, water on the side `m·ξ ≤ β`:
//!
//! * the normal `m = −∇c` comes from Youngs' 3 × 3 stencil (Youngs 1982): the
//!   Sobel-weighted differences `(Σ_right − Σ_left)/8` with weights 1, 2, 1 (a missing
//!   neighbour, wall or solid, takes the cell's own value);
//! * `β` is chosen so that the water area under the line equals `c`, inverting the analytic
//!   area formula of Scardovelli & Zaleski (2000, J. Comput. Phys. 164:228) for the unit
//!   square (after reflecting the normal into the first quadrant and normalising
//!   `|m₁| + |m₂| = 1`, with `m₁ ≤ m₂`):
//!
//!   ```text
//!   A(α) = α²/(2 m₁ m₂)            0 ≤ α < m₁
//!        = (α − m₁/2)/m₂            m₁ ≤ α ≤ m₂
//!        = 1 − (1 − α)²/(2 m₁ m₂)   m₂ < α ≤ 1
//!   ```
//!
//! * the flux through a face in a sweep is the water area of the donor cell inside the strip
//!   of width `|Co|` next to the face (the strip is mapped to a unit square by scaling the
//!   normal component across it), as in Weymouth & Yue (2010).
//!
//! The sweeps, the divergence correction and the clipping are those of [`crate::advect`].

use crate::advect::{AdvectWork, VolumeFractionScheme};
use crate::grid::Grid;

/// Youngs-normal PLIC with exact strip fluxes.
#[derive(Debug, Clone, Copy)]
pub struct Plic;

/// Area fraction of `{a ξ + b η ≤ β}` in the unit square, for any signs of `a`, `b`.
pub fn area(a: f64, b: f64, beta: f64) -> f64 {
    // Reflect ξ → 1 − ξ (and η) for negative components.
    let beta = beta - a.min(0.0) - b.min(0.0);
    let (a, b) = (a.abs(), b.abs());
    let s = a + b;
    if s < 1e-300 {
        return if beta >= 0.0 { 1.0 } else { 0.0 };
    }
    let al = beta / s;
    if al <= 0.0 {
        return 0.0;
    }
    if al >= 1.0 {
        return 1.0;
    }
    let (m1, m2) = (a.min(b) / s, a.max(b) / s);
    if al < m1 {
        al * al / (2.0 * m1 * m2)
    } else if al <= m2 {
        (al - 0.5 * m1) / m2
    } else {
        1.0 - (1.0 - al) * (1.0 - al) / (2.0 * m1 * m2)
    }
}

/// The line constant β with `area(a, b, β) = c`.
pub fn line_constant(a: f64, b: f64, c: f64) -> f64 {
    let s = a.abs() + b.abs();
    let (m1, m2) = (a.abs().min(b.abs()) / s, a.abs().max(b.abs()) / s);
    let v1 = 0.5 * m1 / m2;
    let al = if c < v1 {
        (2.0 * m1 * m2 * c).sqrt()
    } else if c <= 1.0 - v1 {
        c * m2 + 0.5 * m1
    } else {
        1.0 - (2.0 * m1 * m2 * (1.0 - c)).sqrt()
    };
    al * s + a.min(0.0) + b.min(0.0)
}

/// Youngs' normal `m = −∇c` of cell (i, j) in cell-local coordinates.
fn youngs(g: &Grid, c: &[f64], i: usize, j: usize) -> (f64, f64) {
    let c0 = c[g.c(i, j)];
    let val = |di: isize, dj: isize| {
        let (ii, jj) = (i as isize + di, j as isize + dj);
        if g.fluid(ii, jj) {
            c[g.c(ii as usize, jj as usize)]
        } else {
            c0
        }
    };
    let gx =
        (val(1, 1) + 2.0 * val(1, 0) + val(1, -1) - val(-1, 1) - 2.0 * val(-1, 0) - val(-1, -1))
            / 8.0;
    let gy =
        (val(1, 1) + 2.0 * val(0, 1) + val(-1, 1) - val(1, -1) - 2.0 * val(0, -1) - val(-1, -1))
            / 8.0;
    if gx.abs() + gy.abs() < 1e-12 {
        (0.0, 1.0)
    } else {
        (-gx, -gy)
    }
}

/// Water volume (in cell volumes) that donor cell (i, j) sends through its face in a sweep:
/// the strip of width `w` (a Courant number) at the high side (`high`) or the low side.
fn strip_volume(g: &Grid, c: &[f64], i: usize, j: usize, w: f64, high: bool, x_dir: bool) -> f64 {
    const EPS: f64 = 1e-12;
    let cd = c[g.c(i, j)];
    if cd <= EPS {
        return 0.0;
    }
    if cd >= 1.0 - EPS {
        return w;
    }
    let (a, b) = youngs(g, c, i, j);
    let beta = line_constant(a, b, cd);
    let x0 = if high { 1.0 - w } else { 0.0 };
    let frac = if x_dir {
        area(a * w, b, beta - a * x0)
    } else {
        area(a, b * w, beta - b * x0)
    };
    w * frac
}

impl VolumeFractionScheme for Plic {
    fn name(&self) -> &'static str {
        "plic"
    }

    fn fluxes(&self, g: &Grid, c: &[f64], vel: &[f64], dt: f64, x_dir: bool, w: &mut AdvectWork) {
        let (nx, ny) = (g.nx, g.ny);
        if x_dir {
            let r = dt / g.dx;
            for j in 0..ny {
                for i in 0..=nx {
                    let f = g.u(i, j);
                    let co = if g.u_open(i, j) { vel[f] * r } else { 0.0 };
                    let flux = if co > 0.0 {
                        strip_volume(g, c, i - 1, j, co, true, true)
                    } else if co < 0.0 {
                        -strip_volume(g, c, i, j, -co, false, true)
                    } else {
                        0.0
                    };
                    w.set(f, co, flux);
                }
            }
        } else {
            let r = dt / g.dy;
            for j in 0..=ny {
                for i in 0..nx {
                    let f = g.v(i, j);
                    let co = if g.v_open(i, j) { vel[f] * r } else { 0.0 };
                    let flux = if co > 0.0 {
                        strip_volume(g, c, i, j - 1, co, true, false)
                    } else if co < 0.0 && j < ny {
                        -strip_volume(g, c, i, j, -co, false, false)
                    } else {
                        0.0 // closed, or air entering through the outlet
                    };
                    w.set(f, co, flux);
                }
            }
        }
    }
}
