//! The staggered (MAC) grid.
//!
//! The tank `[0, W] × [0, H]` is cut into `nx × ny` cells of size `dx × dy`. Following
//! Harlow & Welch (1965):
//!
//! * cell-centred: volume fraction `c` and pressure `p`, cell `(i, j)` at
//!   `((i + ½) dx, (j + ½) dy)`, index `j nx + i`;
//! * x-velocity `u` on the vertical faces, face `(i, j)` at `(i dx, (j + ½) dy)` for
//!   `i = 0..=nx`, index `j (nx + 1) + i`; face `i` lies between cells `i − 1` and `i`;
//! * y-velocity `v` on the horizontal faces, face `(i, j)` at `((i + ½) dx, j dy)` for
//!   `j = 0..=ny`, index `j nx + i`; face `j` lies between cells `j − 1` and `j`.
//!
//! A cell is *solid* when its centre lies inside an obstacle rectangle. A face is *open*
//! (its velocity is an unknown) when both cells beside it are fluid; the tank walls and the
//! faces of solid cells are closed and carry zero normal velocity. With an open top, the faces
//! `j = ny` above fluid cells are open too: they are the pressure outlet (p = 0 in a ghost
//! cell above the tank).

/// Geometry and the solid mask of the MAC grid.
#[derive(Debug, Clone)]
pub struct Grid {
    pub nx: usize,
    pub ny: usize,
    pub dx: f64,
    pub dy: f64,
    /// `true` for solid (obstacle) cells, indexed like cells.
    pub solid: Vec<bool>,
    /// Whether the top boundary is a p = 0 outlet.
    pub open_top: bool,
}

impl Grid {
    /// A grid with no solid cells.
    pub fn new(nx: usize, ny: usize, width: f64, height: f64, open_top: bool) -> Self {
        Grid {
            nx,
            ny,
            dx: width / nx as f64,
            dy: height / ny as f64,
            solid: vec![false; nx * ny],
            open_top,
        }
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.nx * self.ny
    }
    /// Cell index.
    #[inline]
    pub fn c(&self, i: usize, j: usize) -> usize {
        j * self.nx + i
    }
    /// u-face index.
    #[inline]
    pub fn u(&self, i: usize, j: usize) -> usize {
        j * (self.nx + 1) + i
    }
    /// v-face index.
    #[inline]
    pub fn v(&self, i: usize, j: usize) -> usize {
        j * self.nx + i
    }
    /// Number of u-faces.
    pub fn nu(&self) -> usize {
        (self.nx + 1) * self.ny
    }
    /// Number of v-faces.
    pub fn nv(&self) -> usize {
        self.nx * (self.ny + 1)
    }
    /// Whether cell `(i, j)` (possibly out of range) is a fluid cell.
    #[inline]
    pub fn fluid(&self, i: isize, j: isize) -> bool {
        i >= 0
            && j >= 0
            && (i as usize) < self.nx
            && (j as usize) < self.ny
            && !self.solid[j as usize * self.nx + i as usize]
    }
    /// Whether u-face `(i, j)` is open (both neighbours fluid).
    #[inline]
    pub fn u_open(&self, i: usize, j: usize) -> bool {
        i > 0
            && i < self.nx
            && self.fluid(i as isize - 1, j as isize)
            && self.fluid(i as isize, j as isize)
    }
    /// Whether v-face `(i, j)` is open (both neighbours fluid, or the outlet above a fluid cell).
    #[inline]
    pub fn v_open(&self, i: usize, j: usize) -> bool {
        if j == 0 {
            false
        } else if j == self.ny {
            self.open_top && self.fluid(i as isize, j as isize - 1)
        } else {
            self.fluid(i as isize, j as isize - 1) && self.fluid(i as isize, j as isize)
        }
    }
    /// Marks cells whose centre lies in the rectangle as solid.
    pub fn add_solid_rect(&mut self, x0: f64, x1: f64, y0: f64, y1: f64) {
        for j in 0..self.ny {
            for i in 0..self.nx {
                let (x, y) = ((i as f64 + 0.5) * self.dx, (j as f64 + 0.5) * self.dy);
                if x > x0 && x < x1 && y > y0 && y < y1 {
                    let k = self.c(i, j);
                    self.solid[k] = true;
                }
            }
        }
    }
    /// Fraction of cell `(i, j)` covered by the rectangle (exact area intersection).
    pub fn cover_fraction(&self, i: usize, j: usize, x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
        let (cx0, cy0) = (i as f64 * self.dx, j as f64 * self.dy);
        let ox = (x1.min(cx0 + self.dx) - x0.max(cx0)).max(0.0);
        let oy = (y1.min(cy0 + self.dy) - y0.max(cy0)).max(0.0);
        ox * oy / (self.dx * self.dy)
    }
    /// The divergence of the face velocity field in cell `(i, j)` (1/s).
    #[inline]
    pub fn divergence(&self, u: &[f64], v: &[f64], i: usize, j: usize) -> f64 {
        (u[self.u(i + 1, j)] - u[self.u(i, j)]) / self.dx
            + (v[self.v(i, j + 1)] - v[self.v(i, j)]) / self.dy
    }
    /// Velocity interpolated to the centre of cell `(i, j)`.
    #[inline]
    pub fn centre_velocity(&self, u: &[f64], v: &[f64], i: usize, j: usize) -> (f64, f64) {
        (
            0.5 * (u[self.u(i, j)] + u[self.u(i + 1, j)]),
            0.5 * (v[self.v(i, j)] + v[self.v(i, j + 1)]),
        )
    }
}
