//! Measurements taken from the volume fraction field, all from the c = 0.5 interface.
//!
//! Cell values are located at the cell centres; "crossing" means the linear interpolation of
//! c between two neighbouring cell centres reaching 0.5. Exactly:
//!
//! * **Wall height** (`y_left`, `y_right`, `h_left`, `h_right`): in the wall-adjacent column
//!   (i = 0 or nx − 1), starting from the lowest fluid cell and going up through cells with
//!   c ≥ 0.5, the height y where c crosses 0.5 between the last such cell and the one above;
//!   the full fluid height when the water fills the column to the top. Empty when the lowest
//!   cell has c < 0.5. (It is the top of the water column standing on the floor: spray or
//!   drops above an air gap do not count.)
//! * **`x_front`**: in the floor-adjacent row (j = 0), the largest i with c ≥ 0.5 and the
//!   crossing to its right neighbour (the face of a solid cell when the neighbour is an
//!   obstacle). Empty once the water has reached the right wall (c ≥ 0.5 in the last cell),
//!   and stays empty after that.
//! * **`x_return`** (cases 2 and 3): after the front has reached the right wall, the column
//!   water depth `d_i = Σ_j c_ij dy`; going left from the right wall over the columns with
//!   `d_i ≥ return_depth` (default a/2 = 0.073 m), the x where `d` crosses `return_depth`
//!   (linear between column centres), 0 if every column qualifies. Empty before the impact
//!   or when the wall column is shallower than `return_depth`.
//! * **`roof_contact`** (case 1): 1 when any cell of the roof-adjacent row has c ≥ 0.5.
//! * **`mass`**: `Σ c ρ_w dx dy` (kg/m); **`kinetic_energy`**: the water's
//!   `Σ c ρ_w |u_cell|²/2 dx dy` (J/m, tank frame), `u_cell` the mean of the face velocities.
//! * **Surface points**: marching squares on the lattice of cell centres: one point per
//!   lattice edge whose two fluid end cells straddle c = 0.5, at the linear crossing.
//! * **Trapped air**: fluid cells with c < 0.5 connected (4-neighbour flood fill) to the top
//!   row are the open air; the other c < 0.5 cells are trapped. A pocket's area is
//!   `Σ (1 − c) dx dy`, its pressure the area-weighted mean of p.

use serde::Serialize;

use crate::grid::Grid;

/// Height of the standing water in column `i`, see the module docs.
pub fn column_height(g: &Grid, c: &[f64], i: usize) -> Option<f64> {
    let j0 = (0..g.ny).find(|&j| g.fluid(i as isize, j as isize))?;
    if c[g.c(i, j0)] < 0.5 {
        return None;
    }
    let mut j = j0;
    loop {
        let above = j + 1;
        if above >= g.ny || !g.fluid(i as isize, above as isize) {
            return Some(above as f64 * g.dy);
        }
        let (ca, cb) = (c[g.c(i, j)], c[g.c(i, above)]);
        if cb < 0.5 {
            return Some((j as f64 + 0.5 + (ca - 0.5) / (ca - cb)) * g.dy);
        }
        j = above;
    }
}

/// The state of the floor front.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Front {
    /// No floor cell has c ≥ 0.5.
    Dry,
    /// The front is at this x (m).
    At(f64),
    /// The right-wall floor cell has c ≥ 0.5.
    AtRightWall,
}

/// The floor front, see the module docs.
pub fn floor_front(g: &Grid, c: &[f64]) -> Front {
    let Some(i) = (0..g.nx)
        .rev()
        .find(|&i| g.fluid(i as isize, 0) && c[g.c(i, 0)] >= 0.5)
    else {
        return Front::Dry;
    };
    if i + 1 == g.nx {
        return Front::AtRightWall;
    }
    if !g.fluid(i as isize + 1, 0) {
        return Front::At((i + 1) as f64 * g.dx);
    }
    let (ca, cb) = (c[g.c(i, 0)], c[g.c(i + 1, 0)]);
    Front::At((i as f64 + 0.5 + (ca - 0.5) / (ca - cb)) * g.dx)
}

/// The returning wave front, see the module docs.
pub fn return_front(g: &Grid, c: &[f64], depth: f64) -> Option<f64> {
    let d = |i: usize| -> f64 {
        (0..g.ny)
            .filter(|&j| g.fluid(i as isize, j as isize))
            .map(|j| c[g.c(i, j)])
            .sum::<f64>()
            * g.dy
    };
    let mut right = d(g.nx - 1);
    if right < depth {
        return None;
    }
    for i in (0..g.nx - 1).rev() {
        let di = d(i);
        if di < depth {
            return Some((i as f64 + 0.5 + (depth - di) / (right - di)) * g.dx);
        }
        right = di;
    }
    Some(0.0)
}

/// Whether water (c ≥ 0.5) touches the roof row.
pub fn roof_contact(g: &Grid, c: &[f64]) -> bool {
    (0..g.nx).any(|i| g.fluid(i as isize, g.ny as isize - 1) && c[g.c(i, g.ny - 1)] >= 0.5)
}

/// Marching-squares points of the c = 0.5 contour.
pub fn surface_points(g: &Grid, c: &[f64]) -> Vec<(f64, f64)> {
    let mut pts = Vec::new();
    let cross = |a: f64, b: f64| (a >= 0.5) != (b >= 0.5);
    for j in 0..g.ny {
        for i in 0..g.nx {
            if !g.fluid(i as isize, j as isize) {
                continue;
            }
            let ca = c[g.c(i, j)];
            if i + 1 < g.nx && g.fluid(i as isize + 1, j as isize) {
                let cb = c[g.c(i + 1, j)];
                if cross(ca, cb) {
                    let s = (0.5 - ca) / (cb - ca);
                    pts.push(((i as f64 + 0.5 + s) * g.dx, (j as f64 + 0.5) * g.dy));
                }
            }
            if j + 1 < g.ny && g.fluid(i as isize, j as isize + 1) {
                let cb = c[g.c(i, j + 1)];
                if cross(ca, cb) {
                    let s = (0.5 - ca) / (cb - ca);
                    pts.push(((i as f64 + 0.5) * g.dx, (j as f64 + 0.5 + s) * g.dy));
                }
            }
        }
    }
    pts
}

/// The trapped air at one instant.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct AirPocket {
    pub t: f64,
    /// Number of separate trapped regions.
    pub regions: usize,
    /// Total trapped air area (m²).
    pub area: f64,
    /// Area-weighted mean pressure over all trapped air (Pa).
    pub mean_pressure: f64,
    /// Area of the largest region (m²).
    pub largest_area: f64,
    /// Mean pressure of the largest region (Pa).
    pub largest_mean_pressure: f64,
    /// Area-weighted mean pressure of the open (top-connected) air (Pa), the reference for
    /// the pocket's overpressure.
    pub open_air_pressure: f64,
}

/// Finds the trapped air pockets (flood fill), see the module docs.
pub fn air_pockets(g: &Grid, c: &[f64], p: &[f64], t: f64, label: &mut Vec<u32>) -> AirPocket {
    let n = g.cells();
    label.clear();
    label.resize(n, 0);
    let air = |k: usize| !g.solid[k] && c[k] < 0.5;
    let mut stack = Vec::new();
    let mut fill = |seed: usize, lab: u32, label: &mut Vec<u32>| -> (f64, f64) {
        let (mut area, mut pa) = (0.0, 0.0);
        stack.push(seed);
        label[seed] = lab;
        while let Some(k) = stack.pop() {
            let a = (1.0 - c[k]) * g.dx * g.dy;
            area += a;
            pa += a * p[k];
            let (i, j) = (k % g.nx, k / g.nx);
            let mut nb = |ii: usize, jj: usize| {
                let q = g.c(ii, jj);
                if label[q] == 0 && air(q) {
                    label[q] = lab;
                    stack.push(q);
                }
            };
            if i > 0 {
                nb(i - 1, j);
            }
            if i + 1 < g.nx {
                nb(i + 1, j);
            }
            if j > 0 {
                nb(i, j - 1);
            }
            if j + 1 < g.ny {
                nb(i, j + 1);
            }
        }
        (area, pa)
    };
    let (mut open_area, mut open_pa) = (0.0, 0.0);
    for i in 0..g.nx {
        let k = g.c(i, g.ny - 1);
        if label[k] == 0 && air(k) {
            let (a, pa) = fill(k, 1, label);
            open_area += a;
            open_pa += pa;
        }
    }
    let mut out = AirPocket {
        t,
        ..Default::default()
    };
    let mut next = 2;
    let mut total_pa = 0.0;
    for k in 0..n {
        if label[k] == 0 && air(k) {
            let (a, pa) = fill(k, next, label);
            next += 1;
            out.regions += 1;
            out.area += a;
            total_pa += pa;
            if a > out.largest_area {
                out.largest_area = a;
                out.largest_mean_pressure = pa / a.max(1e-300);
            }
        }
    }
    out.mean_pressure = if out.area > 0.0 {
        total_pa / out.area
    } else {
        0.0
    };
    out.open_air_pressure = if open_area > 0.0 {
        open_pa / open_area
    } else {
        0.0
    };
    out
}
