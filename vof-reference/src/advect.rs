//! Volume fraction transport: ∂c/∂t + ∇·(c u) = 0 (paper eq. 19).
//!
//! # Time and space discretisation
//!
//! The update is explicit and conservative: each face `f` carries the volume flux
//! `F_f = Co_f c_f` (in cell volumes), where `Co_f = u_f Δt / h` is the signed face Courant
//! number and `c_f` the face value given by a [`FaceScheme`]. The two directions are swept
//! one after the other (x then y on even steps, y then x on odd steps, Strang-like
//! alternation), with the divergence correction of Weymouth & Yue (2010, J. Comput. Phys.
//! 229:2853):
//!
//! ```text
//! c* = c − (F_{i+½} − F_{i−½}) + c_c (Co_{i+½} − Co_{i−½})
//! ```
//!
//! with `c_c = 1` if the cell's volume fraction at the start of the step exceeds ½, else 0.
//! Over both sweeps the correction adds `c_c Δt ∇·u`, which vanishes for the discretely
//! divergence-free field left by the projection, so the total volume is conserved to the
//! pressure solver's tolerance; within one sweep it stops a one-dimensional compression from
//! pushing `c` above 1. Whatever still leaves `[0, 1]` (round-off, multi-dimensional
//! overshoots of the compressive scheme) is clipped and the clipped amount is counted: it is
//! the only mass the scheme creates or destroys and it is reported as such.
//!
//! # CICSAM (Ubbink 1997; Ubbink & Issa 1999, J. Comput. Phys. 153:26)
//!
//! For a face with donor cell D (upwind of the face), acceptor A (downwind) and the cell U
//! upwind of D, the normalised donor value (Leonard 1991, paper eq. 20) is
//! `c̃_D = (c_D − c_U)/(c_A − c_U)`. With the donor's outflow Courant number `Co_D`:
//!
//! * Hyper-C (Leonard's downwind-biased limiter on the CBC boundary, paper eq. 22):
//!   `c̃_HC = min(1, c̃_D / Co_D)` for `0 ≤ c̃_D ≤ 1`, else `c̃_D`;
//! * ULTIMATE-QUICKEST (paper eq. 21):
//!   `c̃_UQ = min((8 Co_D c̃_D + (1 − Co_D)(6 c̃_D + 3))/8, c̃_HC)` for `0 ≤ c̃_D ≤ 1`,
//!   else `c̃_D`;
//! * blend (paper eq. 24): `c̃_f = γ_f c̃_HC + (1 − γ_f) c̃_UQ`, with θ_f the angle between the
//!   interface normal ∇c and the vector joining D to A (paper eq. 25) and
//!   `γ_f = min(k_γ (cos 2θ_f + 1)/2, 1) = min(k_γ cos² θ_f, 1)` (Ubbink's form; the paper's
//!   printed eq. 26 is garbled). The compressive Hyper-C acts where the interface is parallel
//!   to the face, the less compressive UQ where the interface is aligned with the flow.
//!
//! The face value is then `c_f = c_U + c̃_f (c_A − c_U)`. A missing U (wall or solid) is
//! replaced by D itself, which makes the face upwind. Ubbink's implicit (Crank-Nicolson)
//! predictor-corrector for boundedness is replaced by the small explicit Courant number
//! (0.1, as in the paper) and the counted clipping.
//!
//! [`Upwind`] (donor cell) is a diffusive scheme behind the same [`FaceScheme`] trait; the
//! geometric [`crate::plic::Plic`] implements the sweep-level [`VolumeFractionScheme`] trait.

use crate::grid::Grid;

/// A face-value rule for the volume fraction, in the donor/acceptor/upwind form.
pub trait FaceScheme {
    /// Name written in `summary.json`.
    fn name(&self) -> &'static str;
    /// The face value from the upwind `cu`, donor `cd` and acceptor `ca` cell values, the
    /// donor's outflow Courant number `co` and cos² of the angle between ∇c and the face normal.
    fn face_value(&self, cu: f64, cd: f64, ca: f64, co: f64, cos2: f64) -> f64;
}

/// CICSAM with blending factor `k_gamma`.
#[derive(Debug, Clone, Copy)]
pub struct Cicsam {
    pub k_gamma: f64,
}

impl FaceScheme for Cicsam {
    fn name(&self) -> &'static str {
        "cicsam"
    }
    #[inline]
    fn face_value(&self, cu: f64, cd: f64, ca: f64, co: f64, cos2: f64) -> f64 {
        let denom = ca - cu;
        if denom.abs() < 1e-12 {
            return cd;
        }
        let cdt = (cd - cu) / denom;
        if !(0.0..=1.0).contains(&cdt) {
            return cd;
        }
        let co = co.clamp(1e-12, 1.0);
        let hc = (cdt / co).min(1.0);
        let uq = ((8.0 * co * cdt + (1.0 - co) * (6.0 * cdt + 3.0)) / 8.0).min(hc);
        let gamma = (self.k_gamma * cos2).min(1.0);
        let cft = gamma * hc + (1.0 - gamma) * uq;
        cu + cft * denom
    }
}

/// First-order donor-cell upwind.
#[derive(Debug, Clone, Copy)]
pub struct Upwind;

impl FaceScheme for Upwind {
    fn name(&self) -> &'static str {
        "upwind"
    }
    #[inline]
    fn face_value(&self, _cu: f64, cd: f64, _ca: f64, _co: f64, _cos2: f64) -> f64 {
        cd
    }
}

/// What one advection step clipped.
#[derive(Debug, Clone, Copy, Default)]
pub struct ClipStats {
    /// Σ |clipped amount| over cells and sweeps, in cell volumes.
    pub total: f64,
    /// Σ signed clipped amount (added volume), in cell volumes.
    pub net: f64,
    /// Largest single-cell clipped amount.
    pub max: f64,
}

/// Scratch space reused from step to step (no allocation inside a step).
#[derive(Debug, Clone)]
pub struct AdvectWork {
    cc: Vec<f64>,
    gx: Vec<f64>,
    gy: Vec<f64>,
    flux: Vec<f64>,
    co: Vec<f64>,
}

impl AdvectWork {
    pub fn new(grid: &Grid) -> Self {
        let n = grid.cells();
        let nf = grid.nu().max(grid.nv());
        AdvectWork {
            cc: vec![0.0; n],
            gx: vec![0.0; n],
            gy: vec![0.0; n],
            flux: vec![0.0; nf],
            co: vec![0.0; nf],
        }
    }
}

impl AdvectWork {
    /// Sets the Courant number and flux of face `f` for the current sweep.
    #[inline]
    pub(crate) fn set(&mut self, f: usize, co: f64, flux: f64) {
        self.co[f] = co;
        self.flux[f] = flux;
    }
}

/// Central-difference gradient of `c` in each fluid cell (one-sided beside walls and solids).
fn gradient(grid: &Grid, c: &[f64], gx: &mut [f64], gy: &mut [f64]) {
    let (nx, ny) = (grid.nx as isize, grid.ny as isize);
    for j in 0..ny {
        for i in 0..nx {
            let k = grid.c(i as usize, j as usize);
            let val = |ii: isize, jj: isize| {
                grid.fluid(ii, jj)
                    .then(|| c[grid.c(ii as usize, jj as usize)])
            };
            let d = |a: Option<f64>, b: Option<f64>, h: f64| match (a, b) {
                (Some(a), Some(b)) => (b - a) / (2.0 * h),
                (None, Some(b)) => (b - c[k]) / h,
                (Some(a), None) => (c[k] - a) / h,
                (None, None) => 0.0,
            };
            gx[k] = d(val(i - 1, j), val(i + 1, j), grid.dx);
            gy[k] = d(val(i, j - 1), val(i, j + 1), grid.dy);
        }
    }
}

#[inline]
fn cos2(gn: f64, gt: f64) -> f64 {
    let g2 = gn * gn + gt * gt;
    if g2 > 1e-30 {
        gn * gn / g2
    } else {
        1.0
    }
}

/// A conservative volume fraction transport: fills, for one direction sweep, the signed face
/// Courant numbers `w.co` and the face volume fluxes `w.flux` (in cell volumes) from `c` and
/// the face velocities `vel` of that direction (`u` when `x_dir`, else `v`).
pub trait VolumeFractionScheme {
    /// Name written in `summary.json`.
    fn name(&self) -> &'static str;
    /// Computes the fluxes of one sweep.
    fn fluxes(&self, grid: &Grid, c: &[f64], vel: &[f64], dt: f64, x_dir: bool, w: &mut AdvectWork);
}

impl VolumeFractionScheme for Cicsam {
    fn name(&self) -> &'static str {
        FaceScheme::name(self)
    }
    fn fluxes(
        &self,
        grid: &Grid,
        c: &[f64],
        vel: &[f64],
        dt: f64,
        x_dir: bool,
        w: &mut AdvectWork,
    ) {
        algebraic_fluxes(self, grid, c, vel, dt, x_dir, w);
    }
}

impl VolumeFractionScheme for Upwind {
    fn name(&self) -> &'static str {
        FaceScheme::name(self)
    }
    fn fluxes(
        &self,
        grid: &Grid,
        c: &[f64],
        vel: &[f64],
        dt: f64,
        x_dir: bool,
        w: &mut AdvectWork,
    ) {
        algebraic_fluxes(self, grid, c, vel, dt, x_dir, w);
    }
}

/// Advances `c` by one step `dt` in the face velocity field `(u, v)` (assumed discretely
/// divergence-free). `odd` selects the sweep order. Returns the clipping of this step.
#[allow(clippy::too_many_arguments)]
pub fn advect(
    grid: &Grid,
    c: &mut [f64],
    u: &[f64],
    v: &[f64],
    dt: f64,
    scheme: &dyn VolumeFractionScheme,
    odd: bool,
    work: &mut AdvectWork,
) -> ClipStats {
    for (k, cc) in work.cc.iter_mut().enumerate() {
        *cc = if c[k] > 0.5 { 1.0 } else { 0.0 };
    }
    let mut stats = ClipStats::default();
    for sweep in 0..2 {
        let x_dir = (sweep == 0) != odd;
        scheme.fluxes(grid, c, if x_dir { u } else { v }, dt, x_dir, work);
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let k = grid.c(i, j);
                if grid.solid[k] {
                    continue;
                }
                let (f0, f1) = if x_dir {
                    (grid.u(i, j), grid.u(i + 1, j))
                } else {
                    (grid.v(i, j), grid.v(i, j + 1))
                };
                c[k] += -(work.flux[f1] - work.flux[f0]) + work.cc[k] * (work.co[f1] - work.co[f0]);
            }
        }
        for (k, ck) in c.iter_mut().enumerate() {
            if grid.solid[k] {
                continue;
            }
            let clip = if *ck < 0.0 {
                -*ck
            } else if *ck > 1.0 {
                1.0 - *ck
            } else {
                continue;
            };
            *ck += clip;
            stats.total += clip.abs();
            stats.net += clip;
            stats.max = stats.max.max(clip.abs());
        }
    }
    stats
}

/// Fluxes of a [`FaceScheme`] (donor/acceptor face values) for one sweep.
fn algebraic_fluxes(
    scheme: &dyn FaceScheme,
    grid: &Grid,
    c: &[f64],
    vel: &[f64],
    dt: f64,
    x_dir: bool,
    w: &mut AdvectWork,
) {
    gradient(grid, c, &mut w.gx, &mut w.gy);
    if x_dir {
        sweep_x(grid, c, vel, dt, scheme, w);
    } else {
        sweep_y(grid, c, vel, dt, scheme, w);
    }
}

fn sweep_x(
    grid: &Grid,
    c: &[f64],
    u: &[f64],
    dt: f64,
    scheme: &dyn FaceScheme,
    w: &mut AdvectWork,
) {
    let (nx, ny) = (grid.nx, grid.ny);
    let r = dt / grid.dx;
    for j in 0..ny {
        for i in 0..=nx {
            let f = grid.u(i, j);
            if !grid.u_open(i, j) {
                w.flux[f] = 0.0;
                w.co[f] = 0.0;
                continue;
            }
            let un = u[f];
            let (d, a, up) = if un >= 0.0 {
                (i - 1, i, i as isize - 2)
            } else {
                (i, i - 1, i as isize + 1)
            };
            let (kd, ka) = (grid.c(d, j), grid.c(a, j));
            let cu = if grid.fluid(up, j as isize) {
                c[grid.c(up as usize, j)]
            } else {
                c[kd]
            };
            let co_d = (u[grid.u(d + 1, j)].max(0.0) - u[grid.u(d, j)].min(0.0)) * r;
            let gxf = 0.5 * (w.gx[kd] + w.gx[ka]);
            let gyf = 0.5 * (w.gy[kd] + w.gy[ka]);
            let cf = scheme.face_value(cu, c[kd], c[ka], co_d, cos2(gxf, gyf));
            w.co[f] = un * r;
            w.flux[f] = un * r * cf;
        }
    }
}

fn sweep_y(
    grid: &Grid,
    c: &[f64],
    v: &[f64],
    dt: f64,
    scheme: &dyn FaceScheme,
    w: &mut AdvectWork,
) {
    let (nx, ny) = (grid.nx, grid.ny);
    let r = dt / grid.dy;
    for j in 0..=ny {
        for i in 0..nx {
            let f = grid.v(i, j);
            if !grid.v_open(i, j) {
                w.flux[f] = 0.0;
                w.co[f] = 0.0;
                continue;
            }
            let vn = v[f];
            w.co[f] = vn * r;
            if j == ny {
                // Outlet: air (c = 0) flows in; outflow carries the top cell's value upwind.
                let kd = grid.c(i, ny - 1);
                w.flux[f] = if vn > 0.0 { vn * r * c[kd] } else { 0.0 };
                continue;
            }
            let (d, a, up) = if vn >= 0.0 {
                (j - 1, j, j as isize - 2)
            } else {
                (j, j - 1, j as isize + 1)
            };
            let (kd, ka) = (grid.c(i, d), grid.c(i, a));
            let cu = if grid.fluid(i as isize, up) {
                c[grid.c(i, up as usize)]
            } else {
                c[kd]
            };
            let vtop = if d + 1 == ny && !grid.v_open(i, ny) {
                0.0
            } else {
                v[grid.v(i, d + 1)]
            };
            let co_d = (vtop.max(0.0) - v[grid.v(i, d)].min(0.0)) * r;
            let gxf = 0.5 * (w.gx[kd] + w.gx[ka]);
            let gyf = 0.5 * (w.gy[kd] + w.gy[ka]);
            let cf = scheme.face_value(cu, c[kd], c[ka], co_d, cos2(gyf, gxf));
            w.flux[f] = vn * r * cf;
        }
    }
}
