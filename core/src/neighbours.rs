//! Neighbour search.
//!
//! The default is a cell-linked list with particles *sorted by cell*: the grid's cells have
//! the size of the kernel support (plus a small margin) divided by the grid's *reach* n
//! (`run.cells_per_support`, 2 by default), each set of particles (fluid, then boundary) is
//! stored in cell order, and the candidates of a particle are the particles of the
//! `(2n + 1)^d` surrounding cells. Because cells are numbered x-fastest, the `2n + 1` cells of
//! a row hold one contiguous range of particles: a query visits `2n + 1` ranges in 2D and
//! `(2n + 1)²` in 3D. Finer cells (larger n) hold fewer candidates outside the support.
//!
//! The margin lets a neighbour list built at the start of a step stay exact during the
//! step's sub-stages, as long as no particle moves more than `margin / 2` within a step.
//!
//! A kiddo k-d tree ([`kd_tree_pairs`]) and brute force ([`brute_force_pairs`]) find the same
//! pairs; they serve as test oracles and for point queries.

use crate::particles::SORT_CHUNK;
use crate::vector::Vector;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;
use std::convert::Infallible;
use std::ops::Range;

/// Cell index of a particle outside the grid.
const OUTSIDE: u32 = u32::MAX;

/// A uniform grid of cells over the simulation domain, with the particles of each set (fluid,
/// boundary) sorted by cell.
#[derive(Clone, Debug)]
pub struct CellGrid {
    origin: [f64; 3],
    cell_size: f64,
    inv_cell_size: f64,
    dims: [usize; 3],
    dim: usize,
    /// Cells per support radius along each axis: a query visits the `(2 reach + 1)^d` cells
    /// around its own ([`CellGrid::with_reach`]).
    reach: usize,
    /// `fluid_start[c]..fluid_start[c + 1]` are the fluid particles of cell c.
    fluid_start: Vec<u32>,
    /// Same for boundary particles (global indices, offset by the fluid count).
    boundary_start: Vec<u32>,
    /// Scratch for the counting sort (kept to avoid allocating in a step).
    next_slot: Vec<u32>,
}

/// Which particle sets a query visits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParticleSet {
    /// Fluid particles only.
    Fluid,
    /// Boundary (wall) particles only.
    Boundary,
}

/// The most rows of cells a query visits: `(2 reach + 1)²` in 3D.
const MAX_ROWS: usize = (2 * MAX_REACH + 1) * (2 * MAX_REACH + 1);

/// The non-empty candidate rows of the last cell a run of queries fell in
/// ([`CellGrid::for_each_candidate_range_of_sorted`]). Particles sorted by cell come in runs
/// of one cell, whose queries visit the same rows: the rows are looked up once per run, and
/// a particle far from every candidate (a wall particle deep in the wall, a fluid particle
/// far from the walls) costs one comparison instead of a lookup per row. A cache holds
/// ranges of one sort of one grid: start a new one (`CandidateRows::default()`) for each
/// pass.
#[derive(Clone, Debug)]
pub struct CandidateRows {
    /// The rows' key: the set of the querying particles, the cell they were sorted into and
    /// the set queried; `None` before the first query.
    key: Option<(ParticleSet, usize, ParticleSet)>,
    count: usize,
    rows: [(u32, u32); MAX_ROWS],
    /// The cell the last querying particle was sorted into.
    sorted_cell: usize,
}

impl Default for CandidateRows {
    fn default() -> Self {
        Self {
            key: None,
            count: 0,
            rows: [(0, 0); MAX_ROWS],
            // No cell yet: the first query bisects.
            sorted_cell: usize::MAX,
        }
    }
}

impl CandidateRows {
    /// The cell that particle `k` was sorted into, given the cell starts of its set: a few
    /// cells on from the last query's (queries come in index order), else by bisection.
    #[inline(always)]
    fn cell_of_sorted(&mut self, starts: &[u32], k: usize) -> usize {
        // Cells walked before bisecting: consecutive particles are usually in one cell or
        // the next; a gap of empty cells (a row's end) or a new task's first query bisects.
        const WALK: usize = 4;
        let k = k as u32;
        let cells = starts.len() - 1;
        let mut cell = self.sorted_cell;
        if cell < cells && starts[cell] <= k {
            for _ in 0..WALK {
                if k < starts[cell + 1] {
                    self.sorted_cell = cell;
                    return cell;
                }
                cell += 1;
                if cell == cells {
                    break;
                }
            }
        }
        // The last cell starting at or before k (the starts never decrease).
        cell = starts.partition_point(|&s| s <= k).saturating_sub(1);
        self.sorted_cell = cell;
        cell
    }
}

impl CellGrid {
    /// A grid covering the box `[lower, upper]` with cells of at least `cell_size`.
    ///
    /// # Panics
    /// When `cell_size` is not a positive number, the box is not finite with `lower ≤ upper`,
    /// or the cells would number more than 2³² (the cell starts are `u32`). A scene never
    /// gets here with such values: its checks refuse them first (`resolution.spacing`, the
    /// tank, the memory estimate).
    pub fn new<V: Vector>(lower: V, upper: V, cell_size: f64) -> Self {
        Self::with_reach(lower, upper, cell_size, 1)
    }

    /// A grid covering the box `[lower, upper]` whose queries reach `reach` cells each way:
    /// for a support radius R, cells of at least R / `reach`. Finer cells hold fewer
    /// candidates outside the support (in 2D, the half stencil's area falls from 4.5 cells
    /// of R² to 12.5 of R²/4, 0.69 of it; in 3D from 13.5 R³ to 62.5 R³/8, 0.58) for more,
    /// shorter rows of cells to visit.
    ///
    /// # Panics
    /// As [`CellGrid::new`], and when `reach` is not 1 to [`MAX_REACH`].
    pub fn with_reach<V: Vector>(lower: V, upper: V, cell_size: f64, reach: usize) -> Self {
        assert!(
            (1..=MAX_REACH).contains(&reach),
            "CellGrid::with_reach: reach {reach} is not 1 to {MAX_REACH}"
        );
        assert!(
            cell_size.is_finite() && cell_size > 0.0,
            "CellGrid::new: cell size {cell_size} is not a positive number"
        );
        let mut origin = [0.0; 3];
        let mut dims = [1usize; 3];
        for axis in 0..V::DIM {
            origin[axis] = lower.component(axis);
            let extent = upper.component(axis) - lower.component(axis);
            assert!(
                extent.is_finite() && extent >= 0.0,
                "CellGrid::new: axis {axis} spans {} to {}, not a finite box",
                lower.component(axis),
                upper.component(axis)
            );
            let count = (extent / cell_size).ceil();
            assert!(
                count < u32::MAX as f64,
                "CellGrid::new: {count} cells along axis {axis} (extent {extent} m, cells of {cell_size} m)"
            );
            dims[axis] = (count as usize).max(1);
        }
        let cells = dims
            .iter()
            .try_fold(1usize, |n, &d| n.checked_mul(d))
            .filter(|&n| n < u32::MAX as usize)
            .unwrap_or_else(|| panic!("CellGrid::new: {dims:?} cells, more than 2^32"));
        Self {
            origin,
            cell_size,
            inv_cell_size: 1.0 / cell_size,
            dims,
            dim: V::DIM,
            reach,
            fluid_start: vec![0; cells + 1],
            boundary_start: vec![0; cells + 1],
            next_slot: vec![0; cells],
        }
    }

    /// The cell starts of the fluid and boundary sets (what the last sorts left), for a
    /// checkpoint.
    pub(crate) fn cell_starts(&self) -> (&[u32], &[u32]) {
        (&self.fluid_start, &self.boundary_start)
    }

    /// Puts back cell starts of [`CellGrid::cell_starts`]; false (and nothing changed) when
    /// they are not of this grid's size.
    pub(crate) fn set_cell_starts(&mut self, fluid: Vec<u32>, boundary: Vec<u32>) -> bool {
        let cells = self.cell_count() + 1;
        if fluid.len() != cells || boundary.len() != cells {
            return false;
        }
        self.fluid_start = fluid;
        self.boundary_start = boundary;
        true
    }

    /// The centre of the grid's box.
    pub fn centre<V: Vector>(&self) -> V {
        V::from_fn(|axis| self.origin[axis] + 0.5 * self.dims[axis] as f64 * self.cell_size)
    }

    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.dims.iter().product()
    }

    /// Cells per support radius along each axis ([`CellGrid::with_reach`]).
    pub fn reach(&self) -> usize {
        self.reach
    }

    /// Edge length of a cell.
    pub fn cell_size(&self) -> f64 {
        self.cell_size
    }

    /// Integer cell coordinates of a point (may lie outside the grid).
    #[inline(always)]
    fn coords<V: Vector>(&self, p: V) -> [i64; 3] {
        let mut c = [0i64; 3];
        for (axis, ci) in c.iter_mut().enumerate().take(V::DIM) {
            *ci = floor_to_i64((p.component(axis) - self.origin[axis]) * self.inv_cell_size);
        }
        c
    }

    /// Linear cell index of a point, or `None` when it lies outside the grid.
    #[inline(always)]
    pub fn cell_of<V: Vector>(&self, p: V) -> Option<usize> {
        let c = self.coords(p);
        let mut index = 0usize;
        // V::DIM, a constant, unrolls the loop; a negative coordinate wraps to a huge
        // unsigned one, so one comparison per axis checks both ends.
        for axis in (0..V::DIM).rev() {
            let coordinate = c[axis] as u64;
            if coordinate >= self.dims[axis] as u64 {
                return None;
            }
            index = index * self.dims[axis] + coordinate as usize;
        }
        Some(index)
    }

    /// Computes the counting-sort permutation of `positions` (one particle set) by cell:
    /// `order[k]` is the index of the particle that goes to slot k. Fills the set's cell
    /// starts, offset by `offset`. Returns the index of the first particle outside the grid.
    pub fn sort_set<V: Vector>(
        &mut self,
        positions: &[V],
        set: ParticleSet,
        offset: usize,
        cell_scratch: &mut Vec<u32>,
        order: &mut Vec<u32>,
    ) -> Result<(), usize> {
        let cells = self.cell_count();
        // Cell of each particle (u32::MAX outside the grid). The scratch only grows, so
        // sorting sets of different sizes never refills it.
        if cell_scratch.len() < positions.len() {
            cell_scratch.resize(positions.len(), 0);
        }
        let cell_of_particle = &mut cell_scratch[..positions.len()];
        let grid = &*self;
        let bin = |cells: &mut [u32], points: &[V]| {
            for (c, p) in cells.iter_mut().zip(points) {
                *c = grid.cell_of(*p).map_or(OUTSIDE, |c| c as u32);
            }
        };
        if positions.len() < 2 * SORT_CHUNK {
            bin(cell_of_particle, positions);
        } else {
            cell_of_particle
                .par_chunks_mut(SORT_CHUNK)
                .zip(positions.par_chunks(SORT_CHUNK))
                .for_each(|(c, p)| bin(c, p));
        }
        let start = match set {
            ParticleSet::Fluid => &mut self.fluid_start[..],
            ParticleSet::Boundary => &mut self.boundary_start[..],
        };
        let next_slot = &mut self.next_slot[..];
        // Particles per cell, in next_slot. The particles are in the previous step's cell
        // order, so equal cells come in runs: one addition per run, not a chain of
        // increments of the same counter (each waiting for the store before it).
        next_slot.fill(0);
        for_each_run(cell_of_particle, |first, cell, len| {
            if cell == OUTSIDE {
                return Err(first);
            }
            next_slot[cell as usize] += len as u32;
            Ok(())
        })?;
        // Exclusive prefix sum with the running total in a register (a sum through memory,
        // `start[c + 1] += start[c]`, made each cell wait for the previous store).
        let mut total = 0u32;
        for (first, slot) in start[..cells].iter_mut().zip(next_slot.iter_mut()) {
            let count = *slot;
            *slot = total;
            *first = total + offset as u32;
            total += count;
        }
        start[cells] = total + offset as u32;
        // Every slot is written by the scatter below, so old contents may stay.
        order.resize(positions.len(), 0);
        // Stable scatter: particles keep their relative order inside a cell, so the result
        // does not depend on threads or history beyond the previous order.
        let Ok(()) = for_each_run::<Infallible>(cell_of_particle, |first, cell, len| {
            let slot = &mut next_slot[cell as usize];
            let to = *slot as usize;
            for (k, entry) in order[to..to + len].iter_mut().enumerate() {
                *entry = (first + k) as u32;
            }
            *slot += len as u32;
            Ok(())
        });
        Ok(())
    }

    /// Calls `visit(range)` for each contiguous range of candidate neighbours of the point `p`
    /// in `set` (the particles of the `(2 reach + 1)^d` cells around it).
    #[inline(always)]
    pub fn for_each_candidate_range<V: Vector>(
        &self,
        p: V,
        set: ParticleSet,
        visit: impl FnMut(Range<usize>),
    ) {
        self.for_each_range_around(self.coords(p), set, visit);
    }

    /// [`CellGrid::for_each_candidate_range`] around the cell of coordinates `c`.
    #[inline(always)]
    fn for_each_range_around(
        &self,
        c: [i64; 3],
        set: ParticleSet,
        mut visit: impl FnMut(Range<usize>),
    ) {
        let start = match set {
            ParticleSet::Fluid => &self.fluid_start,
            ParticleSet::Boundary => &self.boundary_start,
        };
        let nx = self.dims[0] as i64;
        let ny = self.dims[1] as i64;
        let nz = self.dims[2] as i64;
        let r = self.reach as i64;
        let x0 = (c[0] - r).clamp(0, nx - 1) as usize;
        let x1 = (c[0] + r).clamp(0, nx - 1) as usize;
        if c[0] < -r || c[0] >= nx + r {
            return;
        }
        let (z_lo, z_hi) = if self.dim == 3 {
            (c[2] - r, c[2] + r)
        } else {
            (0, 0)
        };
        for z in z_lo.max(0)..=z_hi.min(nz - 1) {
            for y in (c[1] - r).max(0)..=(c[1] + r).min(ny - 1) {
                let row = (z as usize * self.dims[1] + y as usize) * self.dims[0];
                let first = start[row + x0] as usize;
                let last = start[row + x1 + 1] as usize;
                if last > first {
                    visit(first..last);
                }
            }
        }
    }

    /// [`CellGrid::for_each_candidate_range`] around the cell that particle `k` of `of` (its
    /// index among all particles) was sorted into, rather than the cell of its present
    /// position, through the rows of `cache`: no coordinates to compute, and a run of
    /// particles of one cell (they are sorted by cell) looks its rows up once. While no
    /// particle has moved more than the cells' margin since the sort (the assumption of the
    /// whole step, module docs), both give the same neighbours in the same order: a row of
    /// cells holds its particles in index order, rows come in index order, and a neighbour
    /// lies in the rows around either cell.
    #[inline(always)]
    pub fn for_each_candidate_range_of_sorted(
        &self,
        of: ParticleSet,
        k: usize,
        set: ParticleSet,
        cache: &mut CandidateRows,
        mut visit: impl FnMut(Range<usize>),
    ) {
        for &(first, last) in self.candidate_rows_of_sorted(of, k, set, cache) {
            visit(first as usize..last as usize);
        }
    }

    /// The non-empty rows of [`CellGrid::for_each_candidate_range_of_sorted`] as
    /// `(first, end)` index pairs, in order (empty when no particle of `set` lies in the
    /// cells around).
    #[inline(always)]
    pub fn candidate_rows_of_sorted<'c>(
        &self,
        of: ParticleSet,
        k: usize,
        set: ParticleSet,
        cache: &'c mut CandidateRows,
    ) -> &'c [(u32, u32)] {
        let starts = match of {
            ParticleSet::Fluid => &self.fluid_start,
            ParticleSet::Boundary => &self.boundary_start,
        };
        let cell = cache.cell_of_sorted(starts, k);
        let key = (of, cell, set);
        if cache.key != Some(key) {
            let [nx, ny, _] = self.dims;
            let coords = [
                (cell % nx) as i64,
                (cell / nx % ny) as i64,
                (cell / (nx * ny)) as i64,
            ];
            let mut count = 0;
            self.for_each_range_around(coords, set, |range| {
                cache.rows[count] = (range.start as u32, range.end as u32);
                count += 1;
            });
            cache.count = count;
            cache.key = Some(key);
        }
        &cache.rows[..cache.count]
    }

    /// [`CellGrid::for_each_neighbour`] of particle `k` of `of` at `p`, through the rows
    /// around the cell it was sorted into ([`CellGrid::for_each_candidate_range_of_sorted`]).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn for_each_neighbour_of_sorted<V: Vector>(
        &self,
        of: ParticleSet,
        k: usize,
        p: V,
        positions: &[V],
        radius_squared: f64,
        set: ParticleSet,
        cache: &mut CandidateRows,
        mut visit: impl FnMut(usize, V, f64),
    ) {
        self.for_each_candidate_range_of_sorted(of, k, set, cache, |range| {
            visit_within(p, positions, range, radius_squared, &mut visit)
        });
    }

    /// Calls `visit(j, x_i − x_j, r²)` for every particle j of `set` within `radius` of `p`.
    #[inline(always)]
    pub fn for_each_neighbour<V: Vector>(
        &self,
        p: V,
        positions: &[V],
        radius_squared: f64,
        set: ParticleSet,
        mut visit: impl FnMut(usize, V, f64),
    ) {
        self.for_each_candidate_range(p, set, |range| {
            visit_within(p, positions, range, radius_squared, &mut visit)
        });
    }
}

/// A box of cells `lo[a]..hi[a]` on each axis (unused axes `0..1`): one task of the
/// half-stencil sweep ([`CellGrid::half_sweep_phases`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellBlock {
    /// First cell on each axis.
    pub lo: [usize; 3],
    /// One past the last cell on each axis.
    pub hi: [usize; 3],
}

/// Reaches of a half-sweep block along x (and along y in 3D): a block is `BLOCK_REACHES ×
/// reach` cells wide there and `reach` cells along the last axis. Two is the least for
/// which the blocks of one colour write disjoint particles (see
/// [`CellGrid::half_sweep_phases`]). It is a constant, not a function of the thread count,
/// so that the order in which a particle's pair contributions are added is the same on any
/// number of threads.
const BLOCK_REACHES: usize = 2;

/// The largest reach a grid may have ([`CellGrid::with_reach`]).
pub const MAX_REACH: usize = 3;

/// The most ranges of cells ahead a particle of the half-stencil sweep has: `reach` rows of
/// its own plane and `reach (2 reach + 1)` rows of the planes ahead (3D).
const MAX_AHEAD: usize = MAX_REACH + MAX_REACH * (2 * MAX_REACH + 1);

impl CellGrid {
    /// The half-stencil sweep of the fluid set: visiting, for the particles of each cell,
    /// the later particles of their own cell and the particles of the cells "ahead" of it
    /// (x + 1..x + reach in its row; the cells x − reach..x + reach of the next `reach`
    /// rows; in 3D also the `(2 reach + 1)²` cells of each of the next `reach` planes)
    /// meets every pair of the stencil exactly once.
    ///
    /// The blocks (`BLOCK_REACHES`, 2, times `reach` cells along x, and along y in 3D, `reach`
    /// cells along the last axis) are returned by colour: 4 colours in 2D, 8 in 3D (the
    /// parity of the block index on each axis). A block's sweep writes only to the
    /// particles of its cells and of the cells ahead of them: x from `lo − reach` to
    /// `hi − 1 + reach`, the same for y in 3D, and the last axis `lo` to `hi − 1 + reach`.
    /// Two blocks of one colour are two blocks apart on some axis, so these sets do not
    /// overlap: the blocks of one colour can run in parallel, each writing its neighbours'
    /// sums directly. Blocks without fluid particles are left out.
    pub fn half_sweep_phases(&self) -> Vec<Vec<CellBlock>> {
        let [nx, ny, nz] = self.dims;
        let width = BLOCK_REACHES * self.reach;
        let thickness = self.reach;
        let (layers, blocks_y) = if self.dim == 3 {
            (nz.div_ceil(thickness), ny.div_ceil(width))
        } else {
            (ny.div_ceil(thickness), 1)
        };
        let blocks_x = nx.div_ceil(width);
        let colours = if self.dim == 3 { 8 } else { 4 };
        let mut phases = vec![Vec::new(); colours];
        for layer in 0..layers {
            for block_y in 0..blocks_y {
                for block_x in 0..blocks_x {
                    let lo_x = block_x * width;
                    let hi_x = (lo_x + width).min(nx);
                    let block = if self.dim == 3 {
                        let lo_y = block_y * width;
                        let lo_z = layer * thickness;
                        CellBlock {
                            lo: [lo_x, lo_y, lo_z],
                            hi: [hi_x, (lo_y + width).min(ny), (lo_z + thickness).min(nz)],
                        }
                    } else {
                        let lo_y = layer * thickness;
                        CellBlock {
                            lo: [lo_x, lo_y, 0],
                            hi: [hi_x, (lo_y + thickness).min(ny), 1],
                        }
                    };
                    if !self.block_has_fluid(&block) {
                        continue;
                    }
                    let colour = if self.dim == 3 {
                        (block_x % 2) + 2 * (block_y % 2) + 4 * (layer % 2)
                    } else {
                        (block_x % 2) + 2 * (layer % 2)
                    };
                    phases[colour].push(block);
                }
            }
        }
        phases
    }

    /// Fluid particles of cells `x0..=x1` of row (y, z): one contiguous range.
    #[inline(always)]
    fn fluid_row(&self, x0: usize, x1: usize, y: usize, z: usize) -> Range<usize> {
        let row = (z * self.dims[1] + y) * self.dims[0];
        self.fluid_start[row + x0] as usize..self.fluid_start[row + x1 + 1] as usize
    }

    fn block_has_fluid(&self, block: &CellBlock) -> bool {
        (block.lo[2]..block.hi[2]).any(|z| {
            (block.lo[1]..block.hi[1]).any(|y| {
                !self
                    .fluid_row(block.lo[0], block.hi[0] - 1, y, z)
                    .is_empty()
            })
        })
    }

    /// The half-stencil sweep of one block: calls `visit(i, own, ahead)` for every fluid
    /// particle i of the block's cells, in index order, where `own` holds the later
    /// particles of i's cell and of the next `reach` cells of its row (`i + 1..`) and
    /// `ahead` the ranges of the cells ahead ([`CellGrid::half_sweep_phases`]); every fluid
    /// pair of the stencil appears in exactly one call of one block.
    #[inline(always)]
    pub fn for_each_half_stencil(
        &self,
        block: &CellBlock,
        mut visit: impl FnMut(usize, Range<usize>, &[Range<usize>]),
    ) {
        let [nx, ny, nz] = self.dims;
        let r = self.reach;
        let mut ahead: [Range<usize>; MAX_AHEAD] = std::array::from_fn(|_| 0..0);
        for z in block.lo[2]..block.hi[2] {
            for y in block.lo[1]..block.hi[1] {
                for x in block.lo[0]..block.hi[0] {
                    let xl = x.saturating_sub(r);
                    let xr = (x + r).min(nx - 1);
                    let mut count = 0;
                    let mut push = |range: Range<usize>| {
                        if !range.is_empty() {
                            ahead[count] = range;
                            count += 1;
                        }
                    };
                    // The next rows of the own plane, then (3D) the rows of the planes ahead.
                    for yy in y + 1..=(y + r).min(ny - 1) {
                        push(self.fluid_row(xl, xr, yy, z));
                    }
                    if self.dim == 3 {
                        for zz in z + 1..=(z + r).min(nz - 1) {
                            for yy in y.saturating_sub(r)..=(y + r).min(ny - 1) {
                                push(self.fluid_row(xl, xr, yy, zz));
                            }
                        }
                    }
                    let cell = self.fluid_row(x, x, y, z);
                    let own_end = self.fluid_row(x, xr, y, z).end;
                    for i in cell {
                        visit(i, i + 1..own_end, &ahead[..count]);
                    }
                }
            }
        }
    }

    /// [`CellGrid::for_each_half_stencil`] with a visit that returns a value per particle
    /// (its pairs' largest signal speed): the largest over the block, 0 for an empty one.
    #[inline(always)]
    pub fn half_stencil_max(
        &self,
        block: &CellBlock,
        mut visit: impl FnMut(usize, Range<usize>, &[Range<usize>]) -> f64,
    ) -> f64 {
        let mut largest = 0.0f64;
        self.for_each_half_stencil(block, |i, own, ahead| {
            largest = largest.max(visit(i, own, ahead));
        });
        largest
    }

    /// The ranges of fluid particles a block's sweep may write to: its own cells and the
    /// cells ahead of them (the disjointness of one colour's blocks is tested on these).
    pub fn half_sweep_write_set(&self, block: &CellBlock) -> Vec<Range<usize>> {
        let [nx, ny, nz] = self.dims;
        let r = self.reach;
        let x0 = block.lo[0].saturating_sub(r);
        let x1 = (block.hi[0] - 1 + r).min(nx - 1);
        let mut ranges = Vec::new();
        let (y_lo, y_hi, z_lo, z_hi) = if self.dim == 3 {
            (
                block.lo[1].saturating_sub(r),
                (block.hi[1] - 1 + r).min(ny - 1),
                block.lo[2],
                (block.hi[2] - 1 + r).min(nz - 1),
            )
        } else {
            (block.lo[1], (block.hi[1] - 1 + r).min(ny - 1), 0, 0)
        };
        for z in z_lo..=z_hi {
            for y in y_lo..=y_hi {
                let range = self.fluid_row(x0, x1, y, z);
                if !range.is_empty() {
                    ranges.push(range);
                }
            }
        }
        ranges
    }
}

/// `x.floor() as i64` without the libm call that `f64::floor` becomes on a baseline x86-64
/// target (it showed as 1.6 % of a time step): truncate, then step down for negative
/// non-integers. NaN gives 0 and infinities saturate, as with `floor() as i64`.
#[inline(always)]
fn floor_to_i64(x: f64) -> i64 {
    let truncated = x as i64;
    if (truncated as f64) > x {
        truncated.saturating_sub(1)
    } else {
        truncated
    }
}

/// All unordered pairs `(i, j)`, `i < j`, closer than `radius`, by brute force.
pub fn brute_force_pairs<V: Vector>(points: &[V], radius: f64) -> Vec<(usize, usize)> {
    let r2 = radius * radius;
    let mut pairs = Vec::new();
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            if (points[i] - points[j]).norm_squared() < r2 {
                pairs.push((i, j));
            }
        }
    }
    pairs
}

/// All unordered pairs `(i, j)`, `i < j`, closer than `radius`, with a kiddo k-d tree.
pub fn kd_tree_pairs<V: Vector, const K: usize>(points: &[V], radius: f64) -> Vec<(usize, usize)> {
    assert_eq!(
        K,
        V::DIM,
        "k-d tree dimension must match the vector dimension"
    );
    let entries: Vec<[f64; K]> = points
        .iter()
        .map(|p| std::array::from_fn(|axis| p.component(axis)))
        .collect();
    let mut pairs = Vec::new();
    if entries.is_empty() {
        return pairs;
    }
    let tree = ImmutableKdTree::<f64, K>::new_from_slice(&entries).expect("k-d tree build");
    let r2 = radius * radius;
    for (i, q) in entries.iter().enumerate() {
        let found = tree
            .query(q)
            .within::<SquaredEuclidean<f64>>(r2)
            .unsorted()
            .execute();
        for item in found {
            let j = item.item as usize;
            // kiddo's radius is inclusive; keep the strict inequality of the SPH support.
            if j > i && item.distance < r2 {
                pairs.push((i, j));
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

/// All unordered pairs `(i, j)`, `i < j`, closer than `radius`, with the cell list (all
/// points treated as fluid).
pub fn cell_list_pairs<V: Vector>(points: &[V], radius: f64) -> Vec<(usize, usize)> {
    if points.is_empty() {
        return Vec::new();
    }
    let mut lower = points[0];
    let mut upper = points[0];
    for p in points {
        lower = V::from_fn(|a| lower.component(a).min(p.component(a)));
        upper = V::from_fn(|a| upper.component(a).max(p.component(a)));
    }
    let pad = V::from_fn(|_| radius);
    let mut grid = CellGrid::new(lower - pad, upper + pad, radius);
    let (mut cells, mut order) = (Vec::new(), Vec::new());
    grid.sort_set(points, ParticleSet::Fluid, 0, &mut cells, &mut order)
        .expect("points inside the padded grid");
    let sorted: Vec<V> = order.iter().map(|&k| points[k as usize]).collect();
    let r2 = radius * radius;
    let mut pairs = Vec::new();
    for (a, p) in sorted.iter().enumerate() {
        grid.for_each_neighbour(*p, &sorted, r2, ParticleSet::Fluid, |b, _, _| {
            let (i, j) = (order[a] as usize, order[b] as usize);
            if i < j {
                pairs.push((i, j));
            }
        });
    }
    pairs.sort_unstable();
    pairs
}

/// Calls `visit(j, p − x_j, r²)` for the particles j of `range` closer to `p` than the
/// radius.
#[inline(always)]
fn visit_within<V: Vector>(
    p: V,
    positions: &[V],
    range: Range<usize>,
    radius_squared: f64,
    visit: &mut impl FnMut(usize, V, f64),
) {
    for j in range {
        let d = p - positions[j];
        let r2 = d.norm_squared();
        if r2 < radius_squared {
            visit(j, d, r2);
        }
    }
}

/// Calls `visit(first, cell, len)` for each run of equal entries of `cells` (the run
/// `first..first + len`), in order; stops at the first error.
#[inline(always)]
fn for_each_run<E>(
    cells: &[u32],
    mut visit: impl FnMut(usize, u32, usize) -> Result<(), E>,
) -> Result<(), E> {
    let mut first = 0;
    while first < cells.len() {
        let cell = cells[first];
        let mut end = first + 1;
        while end < cells.len() && cells[end] == cell {
            end += 1;
        }
        visit(first, cell, end - first)?;
        first = end;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{floor_to_i64, CellGrid};
    use glam::DVec2;

    #[test]
    #[should_panic(expected = "more than 2^32")]
    fn a_grid_of_more_cells_than_its_starts_can_count_is_refused() {
        CellGrid::new(DVec2::ZERO, DVec2::splat(1.0), 1e-5);
    }

    #[test]
    #[should_panic(expected = "not a positive number")]
    fn a_grid_with_a_zero_cell_size_is_refused() {
        CellGrid::new(DVec2::ZERO, DVec2::splat(1.0), 0.0);
    }

    #[test]
    fn a_small_grid_has_the_cells_it_covers() {
        let grid = CellGrid::new(DVec2::ZERO, DVec2::new(1.0, 0.5), 0.1);
        assert_eq!(grid.cell_count(), 10 * 5);
    }

    #[test]
    fn floor_to_i64_is_floor() {
        for x in [
            -3.5, -3.0, -2.999, -1e-300, -0.0, 0.0, 1e-300, 0.5, 1.0, 2.7, 1e17, -1e17,
        ] {
            assert_eq!(floor_to_i64(x), x.floor() as i64, "x = {x}");
        }
        assert_eq!(floor_to_i64(f64::NAN), 0);
        assert_eq!(floor_to_i64(f64::INFINITY), i64::MAX);
        assert_eq!(floor_to_i64(f64::NEG_INFINITY), i64::MIN);
    }
}
