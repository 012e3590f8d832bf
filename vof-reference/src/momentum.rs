//! The momentum predictor: advection, viscous stress and body forces on the MAC faces.
//!
//! Both fluids share one velocity field (the one-fluid formulation, paper eqs. 15-17):
//!
//! ```text
//! ∂u/∂t + (u·∇)u = −∇p/ρ + ∇·(μ (∇u + ∇uᵀ))/ρ + g + a_frame
//! ρ = c ρ_w + (1 − c) ρ_a,    μ = c μ_w + (1 − c) μ_a
//! ```
//!
//! The predictor `u* = uⁿ + Δt (−(u·∇)u + ∇·τ/ρ_f + g + a_frame)` is explicit (forward
//! Euler; the Courant number is ≤ 0.1 for the volume fraction anyway). Pressure is left to
//! the projection ([`crate::pressure`]). Gravity enters `u*` on every face and is removed by
//! the projection, which then returns the total pressure: for water at rest the discrete
//! solution is exactly `(p_{j+1} − p_j)/dy = −ρ_f g` on every vertical face, so a fluid at
//! rest with a level interface stays at rest to the solver tolerance (gravity and the pressure
//! gradient live on the same faces with the same ρ_f: the balanced-force property).
//!
//! * Advection, mass-consistent: on the staggered control volume of each face, momentum
//!   `ρu` is transported with the mass fluxes `M = U ρ̂` (`U` the interpolated advecting
//!   velocity, `ρ̂` the density of the upwind control volume) and the upwind MUSCL velocity
//!   `q̂` (van Leer's limiter), and the control-volume density with the same mass fluxes:
//!
//!   ```text
//!   ρ* = ρⁿ − Δt D(M),   ρ* u_adv = ρⁿ uⁿ − Δt D(M q̂)   ⇒   u_adv = uⁿ − Δt [D(M q̂) − uⁿ D(M)]/ρ*
//!   ```
//!
//!   (`D` the discrete divergence over the control volume). A light (air) control volume that
//!   receives a heavy (water) flux is thereby weighted by that flux, and its new velocity is a
//!   weighted mean of the incoming and present velocities instead of an uncontrolled
//!   acceleration: the velocity advection is bounded at the 1000:1 interface. This follows
//!   the idea of Rudman (1998, Int. J. Numer. Meth. Fluids 28:357) in the staggered-grid form
//!   of Desjardins & Moureau (2010, CTR Annual Research Briefs) and Vaudor et al. (2017,
//!   Comput. Fluids 152:204), with the densities taken from the cell mixtures at the start of
//!   the step instead of a transported staggered density.
//! * Viscosity: the full stress `τ = μ (∇u + ∇uᵀ)` with μ at cell centres for the normal
//!   stresses and the mean of the neighbouring fluid cells at the cell corners for the shear
//!   stress; divided by the face density.
//! * Walls: normal velocity 0; for the tangential velocity, a ghost value mirrored across the
//!   wall, `+u` (free slip: zero shear) or `−u` (no slip: zero velocity on the wall). An open
//!   top uses zero-gradient ghosts. Faces touching a solid obstacle cell are held at zero.

use crate::grid::Grid;

/// Boundary data for the ghost values.
#[derive(Debug, Clone, Copy)]
pub struct Walls {
    /// +1 free slip, −1 no slip.
    pub slip: f64,
    pub open_top: bool,
}

struct Fields<'a> {
    g: &'a Grid,
    u: &'a [f64],
    v: &'a [f64],
    w: Walls,
}

impl Fields<'_> {
    #[inline]
    fn u(&self, i: isize, j: isize) -> f64 {
        let (nx, ny) = (self.g.nx as isize, self.g.ny as isize);
        if i < 0 {
            return -self.u(-i, j);
        }
        if i > nx {
            return -self.u(2 * nx - i, j);
        }
        if j < 0 {
            return self.w.slip * self.u(i, -1 - j);
        }
        if j >= ny {
            let m = self.u(i, 2 * ny - 1 - j);
            return if self.w.open_top { m } else { self.w.slip * m };
        }
        self.u[self.g.u(i as usize, j as usize)]
    }
    #[inline]
    fn v(&self, i: isize, j: isize) -> f64 {
        let (nx, ny) = (self.g.nx as isize, self.g.ny as isize);
        if j < 0 {
            return -self.v(i, -j);
        }
        if j > ny {
            let m = self.v(i, 2 * ny - j);
            return if self.w.open_top { self.v(i, ny) } else { -m };
        }
        if i < 0 {
            return self.w.slip * self.v(-1 - i, j);
        }
        if i >= nx {
            return self.w.slip * self.v(2 * nx - 1 - i, j);
        }
        self.v[self.g.v(i as usize, j as usize)]
    }
}

/// Van Leer's limited slope (harmonic mean of one-sided differences, 0 at extrema).
#[inline]
fn van_leer(a: f64, b: f64) -> f64 {
    if a * b <= 0.0 {
        0.0
    } else {
        2.0 * a * b / (a + b)
    }
}

/// Upwind MUSCL face value between `q0` and `q1` for the advecting velocity `a`.
#[inline]
fn muscl(qm: f64, q0: f64, q1: f64, q2: f64, a: f64) -> f64 {
    if a >= 0.0 {
        q0 + 0.5 * van_leer(q0 - qm, q1 - q0)
    } else {
        q1 - 0.5 * van_leer(q2 - q1, q1 - q0)
    }
}

/// Dynamic viscosity at corner `(I, J)`: mean over the fluid cells around it.
#[inline]
fn mu_corner(g: &Grid, mu: &[f64], ci: isize, cj: isize) -> f64 {
    let mut s = 0.0;
    let mut n = 0.0;
    for (a, b) in [(ci - 1, cj - 1), (ci, cj - 1), (ci - 1, cj), (ci, cj)] {
        if g.fluid(a, b) {
            s += mu[g.c(a as usize, b as usize)];
            n += 1.0;
        }
    }
    if n > 0.0 {
        s / n
    } else {
        0.0
    }
}

/// Inputs of the predictor.
pub struct Predictor<'a> {
    pub grid: &'a Grid,
    pub walls: Walls,
    /// Face densities from the new volume fraction (viscous term).
    pub rho_u: &'a [f64],
    pub rho_v: &'a [f64],
    /// Face densities at the start of the step (momentum transport).
    pub rho_u_old: &'a [f64],
    pub rho_v_old: &'a [f64],
    /// Cell dynamic viscosity.
    pub mu: &'a [f64],
    /// Uniform body force (m/s²): gravity plus frame acceleration.
    pub body: (f64, f64),
}

impl Predictor<'_> {
    /// Computes `(us, vs)` from `(u, v)` over one step `dt`.
    pub fn predict(&self, u: &[f64], v: &[f64], dt: f64, us: &mut [f64], vs: &mut [f64]) {
        let g = self.grid;
        let f = Fields {
            g,
            u,
            v,
            w: self.walls,
        };
        let (dx, dy) = (g.dx, g.dy);
        let (nx, ny) = (g.nx, g.ny);
        let mu = self.mu;
        let ru = |i: isize, j: isize| self.rho_u_old[g.u(i as usize, j as usize)];
        let rv = |i: isize, j: isize| self.rho_v_old[g.v(i as usize, j as usize)];
        let mu_c = |i: isize, j: isize| {
            let (i, j) = (i.clamp(0, nx as isize - 1), j.clamp(0, ny as isize - 1));
            mu[g.c(i as usize, j as usize)]
        };
        // Shear stress at corner (I, J).
        let txy = |ci: isize, cj: isize| {
            mu_corner(g, mu, ci, cj)
                * ((f.u(ci, cj) - f.u(ci, cj - 1)) / dy + (f.v(ci, cj) - f.v(ci - 1, cj)) / dx)
        };
        for j in 0..ny {
            for i in 0..=nx {
                let k = g.u(i, j);
                if !g.u_open(i, j) {
                    us[k] = 0.0;
                    continue;
                }
                let (ii, jj) = (i as isize, j as isize);
                // Mass fluxes M = a ρ̂ and momentum fluxes M q̂ at the cell centres i-1 (west)
                // and i (east), ρ̂ the upwind control volume's density.
                let fx = |c: isize| {
                    let a = 0.5 * (f.u(c, jj) + f.u(c + 1, jj));
                    let up = if a >= 0.0 { c } else { c + 1 };
                    let m = a * ru(up.clamp(0, nx as isize), jj);
                    (
                        m,
                        m * muscl(
                            f.u(c - 1, jj),
                            f.u(c, jj),
                            f.u(c + 1, jj),
                            f.u(c + 2, jj),
                            a,
                        ),
                    )
                };
                // ... and at the corners (i, j) (south) and (i, j+1) (north).
                let fy = |cj: isize| {
                    let a = 0.5 * (f.v(ii - 1, cj) + f.v(ii, cj));
                    let up = if a >= 0.0 { cj - 1 } else { cj };
                    let m = a * ru(ii, up.clamp(0, ny as isize - 1));
                    (
                        m,
                        m * muscl(
                            f.u(ii, cj - 2),
                            f.u(ii, cj - 1),
                            f.u(ii, cj),
                            f.u(ii, cj + 1),
                            a,
                        ),
                    )
                };
                let ((mw, fw), (me, fe)) = (fx(ii - 1), fx(ii));
                let ((ms, fs), (mn, fn_)) = (fy(jj), fy(jj + 1));
                let q = u[k];
                let rho_new = self.rho_u_old[k] - dt * ((me - mw) / dx + (mn - ms) / dy);
                let rho_new = rho_new.max(0.5 * self.rho_u_old[k]);
                let adv = ((fe - fw) / dx + (fn_ - fs) / dy
                    - q * ((me - mw) / dx + (mn - ms) / dy))
                    / rho_new;
                let txx_e = 2.0 * mu_c(ii, jj) * (f.u(ii + 1, jj) - q) / dx;
                let txx_w = 2.0 * mu_c(ii - 1, jj) * (q - f.u(ii - 1, jj)) / dx;
                let visc = (txx_e - txx_w) / dx + (txy(ii, jj + 1) - txy(ii, jj)) / dy;
                us[k] = q + dt * (-adv + visc / self.rho_u[k] + self.body.0);
            }
        }
        for j in 0..=ny {
            for i in 0..nx {
                let k = g.v(i, j);
                if !g.v_open(i, j) {
                    vs[k] = 0.0;
                    continue;
                }
                let (ii, jj) = (i as isize, j as isize);
                // Mass and momentum fluxes at the cell centres j-1 (south) and j (north).
                let fy = |c: isize| {
                    let a = 0.5 * (f.v(ii, c) + f.v(ii, c + 1));
                    let up = if a >= 0.0 { c } else { c + 1 };
                    let m = a * rv(ii, up.clamp(0, ny as isize));
                    (
                        m,
                        m * muscl(
                            f.v(ii, c - 1),
                            f.v(ii, c),
                            f.v(ii, c + 1),
                            f.v(ii, c + 2),
                            a,
                        ),
                    )
                };
                // ... and at the corners (i, j) (west) and (i+1, j) (east).
                let fx = |ci: isize| {
                    let a = 0.5 * (f.u(ci, jj - 1) + f.u(ci, jj));
                    let up = if a >= 0.0 { ci - 1 } else { ci };
                    let m = a * rv(up.clamp(0, nx as isize - 1), jj);
                    (
                        m,
                        m * muscl(
                            f.v(ci - 2, jj),
                            f.v(ci - 1, jj),
                            f.v(ci, jj),
                            f.v(ci + 1, jj),
                            a,
                        ),
                    )
                };
                let ((ms, fs), (mn, fn_)) = (fy(jj - 1), fy(jj));
                let ((mw, fw), (me, fe)) = (fx(ii), fx(ii + 1));
                let q = v[k];
                let rho_new = self.rho_v_old[k] - dt * ((me - mw) / dx + (mn - ms) / dy);
                let rho_new = rho_new.max(0.5 * self.rho_v_old[k]);
                let adv = ((fe - fw) / dx + (fn_ - fs) / dy
                    - q * ((me - mw) / dx + (mn - ms) / dy))
                    / rho_new;
                let tyy_n = 2.0 * mu_c(ii, jj) * (f.v(ii, jj + 1) - q) / dy;
                let tyy_s = 2.0 * mu_c(ii, jj - 1) * (q - f.v(ii, jj - 1)) / dy;
                let visc = (txy(ii + 1, jj) - txy(ii, jj)) / dx + (tyy_n - tyy_s) / dy;
                vs[k] = q + dt * (-adv + visc / self.rho_v[k] + self.body.1);
            }
        }
    }
}
