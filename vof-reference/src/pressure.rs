//! The variable-density pressure Poisson equation and its solver.
//!
//! The projection (Chorin 1968) makes the predicted face velocity `u*` divergence-free:
//! `u = u* − (Δt/ρ_f) ∇p` with `∇·u = 0` gives, in each fluid cell,
//!
//! ```text
//! Σ_faces (1/(ρ_f h²)) (p_cell − p_neighbour) = −(∇·u*)/Δt          (A p = b)
//! ```
//!
//! with `ρ_f` the face density (arithmetic mean of the two cells' mixture densities) and
//! `h = dx` or `dy`. Closed faces (walls, solids) drop out (zero normal velocity, Neumann);
//! an open top adds a ghost cell with p = 0 above the outlet face (Dirichlet). `A` is
//! symmetric positive semi-definite; in a closed tank it is singular (p is defined up to a
//! constant) and one cell, the top-left fluid cell, is pinned to p = 0. Because the right-hand
//! side of a closed tank sums to zero exactly (the wall fluxes vanish), the dropped equation
//! still holds at the solution.
//!
//! `A p = b` is solved by the conjugate gradient method preconditioned with the modified
//! incomplete Cholesky factorisation MIC(0) of the five-point matrix (Gustafsson 1978; the
//! variant with τ = 0.97 and the safety factor σ = 0.25 of Bridson, "Fluid Simulation for
//! Computer Graphics", 2008). It stops when `‖b − A p‖₂ ≤ tol ‖b‖₂`; the previous step's
//! pressure is the initial guess.

#![allow(clippy::needless_range_loop)] // index loops mirror the stencil formulas

use crate::grid::Grid;

/// Statistics of one solve.
#[derive(Debug, Clone, Copy, Default)]
pub struct SolveStats {
    pub iterations: usize,
    /// Final ‖r‖₂ / ‖b‖₂ (0 when b = 0).
    pub relative_residual: f64,
    pub converged: bool,
}

/// The assembled matrix, its preconditioner and the CG work vectors.
#[derive(Debug, Clone)]
pub struct PressureSolver {
    nx: usize,
    /// Diagonal of A.
    pub diag: Vec<f64>,
    /// A(k, k+1) (east neighbour), ≤ 0.
    pub ax: Vec<f64>,
    /// A(k, k+nx) (north neighbour), ≤ 0.
    pub ay: Vec<f64>,
    /// Unknown cells (fluid and not pinned).
    pub unknown: Vec<bool>,
    prec: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    s: Vec<f64>,
    q: Vec<f64>,
    /// Relative tolerance.
    pub tolerance: f64,
    /// Iteration cap.
    pub max_iterations: usize,
}

impl PressureSolver {
    pub fn new(grid: &Grid, tolerance: f64, max_iterations: usize) -> Self {
        let n = grid.cells();
        PressureSolver {
            nx: grid.nx,
            diag: vec![0.0; n],
            ax: vec![0.0; n],
            ay: vec![0.0; n],
            unknown: vec![false; n],
            prec: vec![0.0; n],
            r: vec![0.0; n],
            z: vec![0.0; n],
            s: vec![0.0; n],
            q: vec![0.0; n],
            tolerance,
            max_iterations,
        }
    }

    /// The cell pinned to p = 0 in a closed tank: the top-left fluid cell.
    pub fn pin_cell(grid: &Grid) -> Option<usize> {
        if grid.open_top {
            return None;
        }
        (0..grid.ny)
            .rev()
            .flat_map(|j| (0..grid.nx).map(move |i| (i, j)))
            .find_map(|(i, j)| grid.fluid(i as isize, j as isize).then(|| grid.c(i, j)))
    }

    /// Builds A from the face densities and the MIC(0) preconditioner.
    pub fn assemble(&mut self, grid: &Grid, rho_u: &[f64], rho_v: &[f64]) {
        let (nx, ny) = (grid.nx, grid.ny);
        let pin = Self::pin_cell(grid);
        for k in 0..grid.cells() {
            self.unknown[k] = !grid.solid[k] && Some(k) != pin;
            self.diag[k] = 0.0;
            self.ax[k] = 0.0;
            self.ay[k] = 0.0;
        }
        let (wx, wy) = (1.0 / (grid.dx * grid.dx), 1.0 / (grid.dy * grid.dy));
        for j in 0..ny {
            for i in 0..=nx {
                if !grid.u_open(i, j) {
                    continue;
                }
                let w = wx / rho_u[grid.u(i, j)];
                let (kw, ke) = (grid.c(i - 1, j), grid.c(i, j));
                self.diag[kw] += w;
                self.diag[ke] += w;
                if self.unknown[kw] && self.unknown[ke] {
                    self.ax[kw] = -w;
                }
            }
        }
        for j in 0..=ny {
            for i in 0..nx {
                if !grid.v_open(i, j) {
                    continue;
                }
                let w = wy / rho_v[grid.v(i, j)];
                let ks = grid.c(i, j - 1);
                self.diag[ks] += w;
                if j < ny {
                    let kn = grid.c(i, j);
                    self.diag[kn] += w;
                    if self.unknown[ks] && self.unknown[kn] {
                        self.ay[ks] = -w;
                    }
                }
            }
        }
        // MIC(0): L = (E + F) E⁻¹ ... stored as prec = 1/E, row by row.
        const TAU: f64 = 0.97;
        const SIGMA: f64 = 0.25;
        for k in 0..grid.cells() {
            if !self.unknown[k] {
                self.prec[k] = 0.0;
                continue;
            }
            let (i, _) = (k % nx, k / nx);
            let mut e = self.diag[k];
            if i > 0 && self.unknown[k - 1] {
                let a = self.ax[k - 1] * self.prec[k - 1];
                e -= a * a
                    + TAU * self.ax[k - 1] * self.ay[k - 1] * self.prec[k - 1] * self.prec[k - 1];
            }
            if k >= nx && self.unknown[k - nx] {
                let a = self.ay[k - nx] * self.prec[k - nx];
                e -= a * a
                    + TAU
                        * self.ay[k - nx]
                        * self.ax[k - nx]
                        * self.prec[k - nx]
                        * self.prec[k - nx];
            }
            if e < SIGMA * self.diag[k] {
                e = self.diag[k];
            }
            self.prec[k] = 1.0 / e.sqrt();
        }
    }

    /// y = A x on the unknowns (other entries of y are set to 0).
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        let nx = self.nx;
        let n = self.diag.len();
        for k in 0..n {
            if !self.unknown[k] {
                y[k] = 0.0;
                continue;
            }
            let mut s = self.diag[k] * x[k];
            if k % nx + 1 < nx {
                s += self.ax[k] * x[k + 1];
            }
            if k % nx > 0 {
                s += self.ax[k - 1] * x[k - 1];
            }
            if k + nx < n {
                s += self.ay[k] * x[k + nx];
            }
            if k >= nx {
                s += self.ay[k - nx] * x[k - nx];
            }
            y[k] = s;
        }
    }

    fn precondition(&mut self) {
        let nx = self.nx;
        let n = self.diag.len();
        // Forward: L q = r.
        for k in 0..n {
            if !self.unknown[k] {
                self.q[k] = 0.0;
                continue;
            }
            let mut t = self.r[k];
            if k % nx > 0 {
                t -= self.ax[k - 1] * self.prec[k - 1] * self.q[k - 1];
            }
            if k >= nx {
                t -= self.ay[k - nx] * self.prec[k - nx] * self.q[k - nx];
            }
            self.q[k] = t * self.prec[k];
        }
        // Backward: Lᵀ z = q.
        for k in (0..n).rev() {
            if !self.unknown[k] {
                self.z[k] = 0.0;
                continue;
            }
            let mut t = self.q[k];
            if k % nx + 1 < nx {
                t -= self.ax[k] * self.prec[k] * self.z[k + 1];
            }
            if k + nx < n {
                t -= self.ay[k] * self.prec[k] * self.z[k + nx];
            }
            self.z[k] = t * self.prec[k];
        }
    }

    /// Solves A x = b by MIC(0)-preconditioned CG, starting from the given x.
    pub fn solve(&mut self, b: &[f64], x: &mut [f64]) -> SolveStats {
        let n = self.diag.len();
        for k in 0..n {
            if !self.unknown[k] {
                x[k] = 0.0;
            }
        }
        let bnorm = dot_masked(b, b, &self.unknown).sqrt();
        let mut ax = std::mem::take(&mut self.s);
        self.apply(x, &mut ax);
        for k in 0..n {
            self.r[k] = if self.unknown[k] { b[k] - ax[k] } else { 0.0 };
        }
        self.s = ax;
        if bnorm == 0.0 {
            x.iter_mut().for_each(|v| *v = 0.0);
            return SolveStats {
                iterations: 0,
                relative_residual: 0.0,
                converged: true,
            };
        }
        let target = self.tolerance * bnorm;
        let mut rnorm = dot(&self.r, &self.r).sqrt();
        if rnorm <= target {
            return SolveStats {
                iterations: 0,
                relative_residual: rnorm / bnorm,
                converged: true,
            };
        }
        self.precondition();
        self.s.copy_from_slice(&self.z);
        let mut sigma = dot(&self.z, &self.r);
        for it in 1..=self.max_iterations {
            let s = std::mem::take(&mut self.s);
            let mut q = std::mem::take(&mut self.z);
            self.apply(&s, &mut q);
            let alpha = sigma / dot(&s, &q);
            for k in 0..n {
                x[k] += alpha * s[k];
                self.r[k] -= alpha * q[k];
            }
            self.s = s;
            self.z = q;
            rnorm = dot(&self.r, &self.r).sqrt();
            if rnorm <= target {
                return SolveStats {
                    iterations: it,
                    relative_residual: rnorm / bnorm,
                    converged: true,
                };
            }
            self.precondition();
            let sigma_new = dot(&self.z, &self.r);
            let beta = sigma_new / sigma;
            sigma = sigma_new;
            for k in 0..n {
                self.s[k] = self.z[k] + beta * self.s[k];
            }
        }
        SolveStats {
            iterations: self.max_iterations,
            relative_residual: rnorm / bnorm,
            converged: false,
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn dot_masked(a: &[f64], b: &[f64], m: &[bool]) -> f64 {
    a.iter()
        .zip(b)
        .zip(m)
        .filter(|(_, &m)| m)
        .map(|((x, y), _)| x * y)
        .sum()
}
