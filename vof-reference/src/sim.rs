//! The simulation state, the time step and [`run`].

use std::f64::consts::PI;
use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use crate::advect::{advect, AdvectWork, Cicsam, Upwind, VolumeFractionScheme};
use crate::gauges::{self, AirPocket};
use crate::grid::Grid;
use crate::momentum::{Predictor, Walls};
use crate::output::{self, Csv};
use crate::plic::Plic;
use crate::pressure::{PressureSolver, SolveStats};
use crate::scene::{AdvectionScheme, Case, Motion, Top, VofScene, WallCondition};
use crate::VofError;

/// The tank law X(t) = A (sin 2π f1 t − sin 2π f2 t) on [0, t_stop], with X' and X''.
fn motion_law(m: &Motion, t: f64) -> (f64, f64, f64) {
    if t < 0.0 || t > m.t_stop {
        return (0.0, 0.0, 0.0);
    }
    let (w1, w2) = (2.0 * PI * m.f1, 2.0 * PI * m.f2);
    let a = m.amplitude;
    (
        a * ((w1 * t).sin() - (w2 * t).sin()),
        a * (w1 * (w1 * t).cos() - w2 * (w2 * t).cos()),
        -a * (w1 * w1 * (w1 * t).sin() - w2 * w2 * (w2 * t).sin()),
    )
}

/// What one step did.
#[derive(Debug, Clone, Copy, Default)]
pub struct StepStats {
    pub dt: f64,
    pub pressure: SolveStats,
    pub clip: crate::advect::ClipStats,
}

/// The state of a VOF run.
pub struct Simulation {
    pub grid: Grid,
    /// Water volume fraction (cells).
    pub c: Vec<f64>,
    /// Face velocities (m/s, tank frame).
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    /// Pressure (cells, Pa).
    pub p: Vec<f64>,
    /// Time (s) and step count.
    pub t: f64,
    pub step: usize,
    us: Vec<f64>,
    vs: Vec<f64>,
    rho_u: Vec<f64>,
    rho_v: Vec<f64>,
    rho_u_old: Vec<f64>,
    rho_v_old: Vec<f64>,
    mu: Vec<f64>,
    rhs: Vec<f64>,
    phi: Vec<f64>,
    solver: PressureSolver,
    work: AdvectWork,
    scheme: Box<dyn VolumeFractionScheme>,
    walls: Walls,
    scene: VofScene,
    nu_max: f64,
}

impl Simulation {
    /// Builds the grid and the initial state (validates the scene first).
    pub fn new(scene: &VofScene) -> Result<Self, VofError> {
        scene.validate()?;
        let (nx, ny) = (scene.nx as usize, scene.ny as usize);
        let mut grid = Grid::new(
            nx,
            ny,
            scene.tank.width,
            scene.tank.height,
            scene.tank.top == Top::Open,
        );
        for r in &scene.obstacle {
            grid.add_solid_rect(r.x_min, r.x_max, r.y_min, r.y_max);
        }
        if grid.solid.iter().all(|&s| s) {
            return Err(VofError::Invalid("obstacle: every cell is solid".into()));
        }
        let mut c = vec![0.0; grid.cells()];
        for j in 0..ny {
            for i in 0..nx {
                let k = grid.c(i, j);
                if grid.solid[k] {
                    continue;
                }
                let f: f64 = scene
                    .water
                    .iter()
                    .map(|r| grid.cover_fraction(i, j, r.x_min, r.x_max, r.y_min, r.y_max))
                    .sum();
                c[k] = f.min(1.0);
            }
        }
        let scheme: Box<dyn VolumeFractionScheme> = match scene.advection {
            AdvectionScheme::Cicsam => Box::new(Cicsam {
                k_gamma: scene.k_gamma,
            }),
            AdvectionScheme::Upwind => Box::new(Upwind),
            AdvectionScheme::Plic => Box::new(Plic),
        };
        let fl = scene.fluids;
        let nu_max = fl
            .water_kinematic_viscosity
            .max(fl.air_dynamic_viscosity / fl.air_density);
        let solver = PressureSolver::new(&grid, scene.tolerance, scene.max_iterations);
        let work = AdvectWork::new(&grid);
        let walls = Walls {
            slip: if scene.tank.walls == WallCondition::FreeSlip {
                1.0
            } else {
                -1.0
            },
            open_top: grid.open_top,
        };
        let (nu, nv, n) = (grid.nu(), grid.nv(), grid.cells());
        let mut sim = Simulation {
            grid,
            c,
            u: vec![0.0; nu],
            v: vec![0.0; nv],
            p: vec![0.0; n],
            t: 0.0,
            step: 0,
            us: vec![0.0; nu],
            vs: vec![0.0; nv],
            rho_u: vec![0.0; nu],
            rho_v: vec![0.0; nv],
            rho_u_old: vec![0.0; nu],
            rho_v_old: vec![0.0; nv],
            mu: vec![0.0; n],
            rhs: vec![0.0; n],
            phi: vec![0.0; n],
            solver,
            work,
            scheme,
            walls,
            scene: scene.clone(),
            nu_max,
        };
        sim.update_properties();
        // Initial pressure: the incompressible pressure of the fluid at rest under gravity
        // (hydrostatic where the water is level), from one projection of u* = g with Δt = 1.
        let body = sim.body_force(0.0);
        sim.fill_body(body);
        let st = sim.project_into_p(1.0)?;
        if !st.converged {
            return Err(sim.solver_error(st));
        }
        sim.u.iter_mut().for_each(|x| *x = 0.0);
        sim.v.iter_mut().for_each(|x| *x = 0.0);
        // Tank start: the relative velocity jumps by −X'(0⁺).
        if let Some(m) = scene.motion {
            let (_, xd, _) = motion_law(&m, 0.0);
            sim.impulse(-xd)?;
        }
        Ok(sim)
    }

    fn solver_error(&self, st: SolveStats) -> VofError {
        VofError::PressureSolver {
            step: self.step,
            t: self.t,
            iterations: st.iterations,
            residual: st.relative_residual,
            tolerance: self.solver.tolerance,
        }
    }

    /// Gravity plus the frame force at time t.
    fn body_force(&self, t: f64) -> (f64, f64) {
        let ax = self
            .scene
            .motion
            .map(|m| -motion_law(&m, t).2)
            .unwrap_or(0.0);
        (ax, -self.scene.fluids.gravity)
    }

    fn fill_body(&mut self, body: (f64, f64)) {
        let g = &self.grid;
        for j in 0..g.ny {
            for i in 0..=g.nx {
                self.us[g.u(i, j)] = if g.u_open(i, j) { body.0 } else { 0.0 };
            }
        }
        for j in 0..=g.ny {
            for i in 0..g.nx {
                self.vs[g.v(i, j)] = if g.v_open(i, j) { body.1 } else { 0.0 };
            }
        }
    }

    /// Mixture properties from c (paper eq. 17) and the face densities.
    fn update_properties(&mut self) {
        let g = &self.grid;
        let fl = self.scene.fluids;
        let mu_w = fl.water_density * fl.water_kinematic_viscosity;
        let rho = |c: f64| c * fl.water_density + (1.0 - c) * fl.air_density;
        for k in 0..g.cells() {
            self.mu[k] = self.c[k] * mu_w + (1.0 - self.c[k]) * fl.air_dynamic_viscosity;
        }
        for j in 0..g.ny {
            for i in 0..=g.nx {
                let f = g.u(i, j);
                let l = (i > 0 && g.fluid(i as isize - 1, j as isize))
                    .then(|| rho(self.c[g.c(i - 1, j)]));
                let r =
                    (i < g.nx && g.fluid(i as isize, j as isize)).then(|| rho(self.c[g.c(i, j)]));
                self.rho_u[f] = match (l, r) {
                    (Some(a), Some(b)) => 0.5 * (a + b),
                    (Some(a), None) | (None, Some(a)) => a,
                    (None, None) => fl.air_density,
                };
            }
        }
        for j in 0..=g.ny {
            for i in 0..g.nx {
                let f = g.v(i, j);
                let b = (j > 0 && g.fluid(i as isize, j as isize - 1))
                    .then(|| rho(self.c[g.c(i, j - 1)]));
                let a =
                    (j < g.ny && g.fluid(i as isize, j as isize)).then(|| rho(self.c[g.c(i, j)]));
                self.rho_v[f] = match (b, a) {
                    (Some(x), Some(y)) => 0.5 * (x + y),
                    (Some(x), None) | (None, Some(x)) => x,
                    (None, None) => fl.air_density,
                };
            }
        }
    }

    /// Solves for `x` with `A x = −∇·(us, vs)/dt` and sets `(u, v) = (us, vs) − dt ∇x/ρ_f`.
    fn project(&mut self, dt: f64, into_p: bool) -> Result<SolveStats, VofError> {
        let g = &self.grid;
        self.solver.assemble(g, &self.rho_u, &self.rho_v);
        for j in 0..g.ny {
            for i in 0..g.nx {
                let k = g.c(i, j);
                self.rhs[k] = if g.solid[k] {
                    0.0
                } else {
                    -g.divergence(&self.us, &self.vs, i, j) / dt
                };
            }
        }
        let x = if into_p { &mut self.p } else { &mut self.phi };
        if !into_p {
            x.iter_mut().for_each(|v| *v = 0.0);
        }
        let st = self.solver.solve(&self.rhs, x);
        let x: &[f64] = if into_p { &self.p } else { &self.phi };
        for j in 0..g.ny {
            for i in 0..=g.nx {
                let f = g.u(i, j);
                self.u[f] = if g.u_open(i, j) {
                    self.us[f] - dt / self.rho_u[f] * (x[g.c(i, j)] - x[g.c(i - 1, j)]) / g.dx
                } else {
                    0.0
                };
            }
        }
        for j in 0..=g.ny {
            for i in 0..g.nx {
                let f = g.v(i, j);
                self.v[f] = if !g.v_open(i, j) {
                    0.0
                } else {
                    let above = if j == g.ny { 0.0 } else { x[g.c(i, j)] };
                    self.vs[f] - dt / self.rho_v[f] * (above - x[g.c(i, j - 1)]) / g.dy
                };
            }
        }
        Ok(st)
    }

    fn project_into_p(&mut self, dt: f64) -> Result<SolveStats, VofError> {
        self.project(dt, true)
    }

    /// Adds `du` to every open u-face and projects impulsively (the pressure impulse is not
    /// kept in p).
    fn impulse(&mut self, du: f64) -> Result<(), VofError> {
        let g = &self.grid;
        for j in 0..g.ny {
            for i in 0..=g.nx {
                let f = g.u(i, j);
                self.us[f] = if g.u_open(i, j) { self.u[f] + du } else { 0.0 };
            }
        }
        self.vs.copy_from_slice(&self.v);
        let st = self.project(1.0, false)?;
        if !st.converged {
            return Err(self.solver_error(st));
        }
        Ok(())
    }

    /// The stable time step (before clamping to output instants).
    pub fn stable_dt(&self) -> f64 {
        let g = &self.grid;
        let umax = self.u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let vmax = self.v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let co = self.scene.courant;
        let h = g.dx.min(g.dy);
        let mut dt = self.scene.dt_max;
        let rate = umax / g.dx + vmax / g.dy;
        if rate > 0.0 {
            dt = dt.min(co / rate);
        }
        let (bx, by) = self.body_force(self.t);
        let f = (bx * bx + by * by).sqrt();
        if f > 0.0 {
            dt = dt.min((2.0 * co * h / f).sqrt());
        }
        dt.min(h * h / (4.0 * self.nu_max))
    }

    /// Advances by `dt`.
    pub fn step(&mut self, dt: f64) -> Result<StepStats, VofError> {
        let odd = self.step % 2 == 1;
        self.rho_u_old.copy_from_slice(&self.rho_u);
        self.rho_v_old.copy_from_slice(&self.rho_v);
        let clip = advect(
            &self.grid,
            &mut self.c,
            &self.u,
            &self.v,
            dt,
            self.scheme.as_ref(),
            odd,
            &mut self.work,
        );
        self.update_properties();
        let body = self.body_force(self.t + 0.5 * dt);
        let pred = Predictor {
            grid: &self.grid,
            walls: self.walls,
            rho_u: &self.rho_u,
            rho_v: &self.rho_v,
            rho_u_old: &self.rho_u_old,
            rho_v_old: &self.rho_v_old,
            mu: &self.mu,
            body,
        };
        pred.predict(&self.u, &self.v, dt, &mut self.us, &mut self.vs);
        let st = self.project_into_p(dt)?;
        if !st.converged {
            return Err(self.solver_error(st));
        }
        let t_old = self.t;
        self.t += dt;
        self.step += 1;
        if let Some(m) = self.scene.motion {
            if t_old < m.t_stop && self.t >= m.t_stop - 1e-12 {
                // The tank stops: X' jumps from X'(t_stop⁻) to 0.
                let (_, xd, _) = motion_law(&m, m.t_stop);
                self.impulse(xd)?;
            }
        }
        let bad = self
            .u
            .iter()
            .chain(&self.v)
            .any(|x| !x.is_finite() || x.abs() > 1e3)
            || self.c.iter().any(|x| !x.is_finite());
        if bad {
            return Err(VofError::Diverged {
                step: self.step,
                t: self.t,
                what: "non-finite volume fraction or a velocity above 1000 m/s".into(),
            });
        }
        Ok(StepStats {
            dt,
            pressure: st,
            clip,
        })
    }

    /// Water mass Σ c ρ_w dx dy (kg/m).
    pub fn water_mass(&self) -> f64 {
        let g = &self.grid;
        self.c.iter().sum::<f64>() * self.scene.fluids.water_density * g.dx * g.dy
    }

    /// Water kinetic energy Σ c ρ_w |u|²/2 dx dy (J/m).
    pub fn kinetic_energy(&self) -> f64 {
        let g = &self.grid;
        let mut e = 0.0;
        for j in 0..g.ny {
            for i in 0..g.nx {
                let (uc, vc) = g.centre_velocity(&self.u, &self.v, i, j);
                e += self.c[g.c(i, j)] * (uc * uc + vc * vc);
            }
        }
        0.5 * e * self.scene.fluids.water_density * g.dx * g.dy
    }

    /// Largest face speed (m/s).
    pub fn max_speed(&self) -> f64 {
        self.u
            .iter()
            .chain(&self.v)
            .fold(0.0f64, |m, x| m.max(x.abs()))
    }

    /// Largest |∇·u| over fluid cells (1/s).
    pub fn max_divergence(&self) -> f64 {
        let g = &self.grid;
        let mut m = 0.0f64;
        for j in 0..g.ny {
            for i in 0..g.nx {
                if !g.solid[g.c(i, j)] {
                    m = m.max(g.divergence(&self.u, &self.v, i, j).abs());
                }
            }
        }
        m
    }
}

/// Pressure solver statistics of a run.
#[derive(Debug, Clone, Serialize)]
pub struct SolverSummary {
    pub method: &'static str,
    pub tolerance: f64,
    pub solves: usize,
    pub mean_iterations: f64,
    pub max_iterations: usize,
    pub max_relative_residual: f64,
}

/// The resolution block of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Resolution {
    pub nx: usize,
    pub ny: usize,
    pub dx: f64,
    pub dy: f64,
    pub cells: usize,
    pub solid_cells: usize,
}

/// What [`run`] returns and writes as `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct VofSummary {
    pub case: &'static str,
    pub method: &'static str,
    pub resolution: Resolution,
    /// Every scheme choice and parameter (the full scene plus the fixed choices).
    pub parameters: serde_json::Value,
    pub wall_time_s: f64,
    pub steps: usize,
    pub simulated_time: f64,
    pub cell_steps_per_second: f64,
    pub dt_min: f64,
    pub dt_max: f64,
    pub mass_initial: f64,
    pub mass_final: f64,
    /// (final − initial)/initial water mass.
    pub mass_error: f64,
    /// Largest |m(t) − m(0)|/m(0) over the gauge rows.
    pub max_mass_error: f64,
    /// Largest single-cell clipped volume fraction in any step.
    pub max_clipping: f64,
    /// Σ |clipped| ρ_w dx dy over the run, relative to the initial mass.
    pub clipped_mass_relative: f64,
    pub pressure_solver: SolverSummary,
    pub max_speed: f64,
    pub final_max_divergence: f64,
    /// Case 1: first time with `roof_contact` = 1 (null if none).
    pub first_roof_contact: Option<f64>,
    /// Cases 2 and 3: first time the floor front reaches the right wall.
    pub front_at_right_wall: Option<f64>,
    /// Case 3: the trapped air at the gauge row nearest 0.35 s.
    pub air_pocket_at_0_35: Option<AirPocket>,
    /// Case 3: trapped air time series (also in `air_pocket.csv`).
    pub air_pocket: Option<Vec<AirPocket>>,
    /// How each gauge is measured.
    pub gauge_definitions: serde_json::Value,
    pub files: Vec<String>,
}

fn gauge_definitions(scene: &VofScene) -> serde_json::Value {
    let mut d = serde_json::json!({
        "interface": "c = 0.5, linear interpolation of c between cell centres",
        "mass": "sum of c * rho_w * dx * dy over fluid cells (kg/m)",
        "kinetic_energy": "water only: sum of c * rho_w * |u_cell|^2 / 2 * dx * dy (J/m), tank frame, u_cell = mean of face velocities",
        "surface": "marching squares on the lattice of cell centres: one point per lattice edge whose ends straddle c = 0.5",
    });
    let m = d.as_object_mut().expect("object");
    let h = "in the wall-adjacent cell column, from the lowest fluid cell up through cells with c >= 0.5: the height where c crosses 0.5 to the cell above (empty if the lowest cell has c < 0.5)";
    match scene.case {
        Case::Sloshing => {
            m.insert("y_left".into(), h.into());
            m.insert("y_right".into(), h.into());
            m.insert(
                "roof_contact".into(),
                "1 if any cell of the roof-adjacent row has c >= 0.5".into(),
            );
        }
        _ => {
            m.insert("x_front".into(), "floor-adjacent row: largest x where c crosses 0.5 (to the right of the last cell with c >= 0.5); empty from the moment that cell is the right-wall cell".into());
            m.insert("h_left".into(), h.into());
            m.insert("h_right".into(), h.into());
            m.insert(
                "x_return".into(),
                format!("after the front reached the right wall: going left from the right wall over columns whose water depth sum_j c dy >= {} m, the x where the depth crosses it (0 if all columns qualify; empty if the wall column is shallower)", scene.return_depth).into(),
            );
            if scene.case == Case::Obstacle {
                m.insert("air_pocket".into(), "c < 0.5 fluid cells not 4-connected to the top row; area = sum (1 - c) dx dy, pressure = area-weighted mean p".into());
            }
        }
    }
    d
}

fn is_event(t: f64, interval: f64) -> bool {
    let k = (t / interval).round();
    (t - k * interval).abs() < 1e-9
}

/// Runs a scene to its end, writing the run folder into `out_dir`; `progress(t, end_time)`
/// is called at every gauge row.
pub fn run(
    scene: &VofScene,
    out_dir: &Path,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<VofSummary, VofError> {
    scene.validate()?;
    std::fs::create_dir_all(out_dir).map_err(|e| output::io_err(out_dir, e))?;
    let wall = Instant::now();
    let mut sim = Simulation::new(scene)?;
    let g = sim.grid.clone();
    let end = scene.end_time;
    let gi = scene.gauge_interval;
    let profiles = scene.profile_times_or_default();
    let mut profile_done = vec![false; profiles.len()];
    let header = match scene.case {
        Case::Sloshing => "t,y_left,y_right,roof_contact,mass,kinetic_energy",
        _ => "t,x_front,h_left,h_right,x_return,mass,kinetic_energy",
    };
    let mut gauges_csv = Csv::create(&out_dir.join("gauges.csv"), header)?;
    let mut pocket_csv = if scene.case == Case::Obstacle {
        Some(Csv::create(
            &out_dir.join("air_pocket.csv"),
            "t,regions,area,mean_pressure,largest_area,largest_mean_pressure,open_air_pressure",
        )?)
    } else {
        None
    };
    let mut files = vec!["gauges.csv".to_string(), "summary.json".to_string()];
    if pocket_csv.is_some() {
        files.push("air_pocket.csv".into());
    }
    let m0 = sim.water_mass();
    let mut max_mass_err = 0.0f64;
    let mut first_roof = None;
    let mut front_wall: Option<f64> = None;
    let mut pockets = Vec::new();
    let mut labels = Vec::new();
    let mut vtk = Vec::new();
    let mut vtk_count = 0usize;
    let (mut solves, mut iters_total, mut iters_max, mut res_max) =
        (0usize, 0usize, 0usize, 0.0f64);
    let (mut clip_max, mut clip_total) = (0.0f64, 0.0f64);
    let (mut dt_min, mut dt_max) = (f64::INFINITY, 0.0f64);
    let mut max_speed = 0.0f64;

    let mut observe = |sim: &Simulation,
                       gauges_csv: &mut Csv,
                       pocket_csv: &mut Option<Csv>,
                       files: &mut Vec<String>,
                       profile_done: &mut Vec<bool>|
     -> Result<(), VofError> {
        let t = sim.t;
        let c = &sim.c;
        if is_event(t, gi) {
            let mass = sim.water_mass();
            max_mass_err = max_mass_err.max(((mass - m0) / m0).abs());
            let ke = sim.kinetic_energy();
            let row = match scene.case {
                Case::Sloshing => {
                    let roof = gauges::roof_contact(&g, c);
                    if roof && first_roof.is_none() {
                        first_roof = Some(t);
                    }
                    format!(
                        "{t:.4},{},{},{},{mass:.6},{ke:.6e}",
                        output::opt(gauges::column_height(&g, c, 0)),
                        output::opt(gauges::column_height(&g, c, g.nx - 1)),
                        roof as u8
                    )
                }
                _ => {
                    let front = if front_wall.is_some() {
                        None
                    } else {
                        match gauges::floor_front(&g, c) {
                            gauges::Front::At(x) => Some(x),
                            gauges::Front::Dry => None,
                            gauges::Front::AtRightWall => {
                                front_wall = Some(t);
                                None
                            }
                        }
                    };
                    let ret =
                        front_wall.and_then(|_| gauges::return_front(&g, c, scene.return_depth));
                    format!(
                        "{t:.4},{},{},{},{},{mass:.6},{ke:.6e}",
                        output::opt(front),
                        output::opt(gauges::column_height(&g, c, 0)),
                        output::opt(gauges::column_height(&g, c, g.nx - 1)),
                        output::opt(ret)
                    )
                }
            };
            gauges_csv.line(&row)?;
            gauges_csv.flush()?;
            if let Some(pc) = pocket_csv {
                let a = gauges::air_pockets(&g, c, &sim.p, t, &mut labels);
                pc.line(&format!(
                    "{t:.4},{},{:.6e},{:.4},{:.6e},{:.4},{:.4}",
                    a.regions,
                    a.area,
                    a.mean_pressure,
                    a.largest_area,
                    a.largest_mean_pressure,
                    a.open_air_pressure
                ))?;
                pockets.push(a);
            }
        }
        for (k, &tp) in profiles.iter().enumerate() {
            if !profile_done[k] && (t - tp).abs() < 1e-9 {
                profile_done[k] = true;
                let name = format!("surface_{tp:.2}.csv");
                output::write_surface(&out_dir.join(&name), &gauges::surface_points(&g, c))?;
                files.push(name);
                if scene.fraction_snapshots {
                    let name = format!("fraction_{tp:.2}.csv");
                    output::write_fraction(&out_dir.join(&name), &g, c)?;
                    files.push(name);
                }
            }
        }
        if scene.vtk_interval > 0.0 && is_event(t, scene.vtk_interval) {
            let name = format!("vof_{vtk_count:05}.vti");
            output::write_vti(&out_dir.join(&name), &g, c, &sim.p, &sim.u, &sim.v)?;
            vtk.push((t, name));
            vtk_count += 1;
            output::write_pvd(&out_dir.join("vof.pvd"), &vtk)?;
        }
        Ok(())
    };

    observe(
        &sim,
        &mut gauges_csv,
        &mut pocket_csv,
        &mut files,
        &mut profile_done,
    )?;
    progress(0.0, end);
    while sim.t < end - 1e-12 {
        // Next instant that must be hit exactly.
        let t = sim.t;
        let next_mult = |iv: f64| ((t / iv + 1e-9).floor() + 1.0) * iv;
        let mut t_next = end.min(next_mult(gi));
        if scene.vtk_interval > 0.0 {
            t_next = t_next.min(next_mult(scene.vtk_interval));
        }
        for &tp in &profiles {
            if tp > t + 1e-12 {
                t_next = t_next.min(tp);
            }
        }
        if let Some(m) = scene.motion {
            if m.t_stop > t + 1e-12 {
                t_next = t_next.min(m.t_stop);
            }
        }
        let mut dt = sim.stable_dt();
        if t + dt > t_next - 1e-12 {
            dt = t_next - t;
        } else if t + 1.5 * dt > t_next {
            dt = 0.5 * (t_next - t);
        }
        let st = sim.step(dt)?;
        if (sim.t - t_next).abs() < 1e-9 {
            sim.t = t_next;
        }
        solves += 1;
        iters_total += st.pressure.iterations;
        iters_max = iters_max.max(st.pressure.iterations);
        res_max = res_max.max(st.pressure.relative_residual);
        clip_max = clip_max.max(st.clip.max);
        clip_total += st.clip.total;
        dt_min = dt_min.min(dt);
        dt_max = dt_max.max(dt);
        max_speed = max_speed.max(sim.max_speed());
        let before = sim.t;
        observe(
            &sim,
            &mut gauges_csv,
            &mut pocket_csv,
            &mut files,
            &mut profile_done,
        )?;
        if is_event(before, gi) {
            progress(before, end);
        }
    }
    gauges_csv.flush()?;
    if let Some(pc) = pocket_csv.as_mut() {
        pc.flush()?;
    }
    if !vtk.is_empty() {
        files.push("vof.pvd".into());
    }
    let wall_time = wall.elapsed().as_secs_f64();
    let m1 = sim.water_mass();
    let cells = g.cells() - g.solid.iter().filter(|&&s| s).count();
    let mut params = serde_json::to_value(scene).map_err(|e| VofError::Io(e.to_string()))?;
    if let Some(o) = params.as_object_mut() {
        o.insert("profile_times".into(), serde_json::json!(profiles));
        o.insert(
            "fixed_choices".into(),
            serde_json::json!({
                "grid": "uniform staggered MAC",
                "projection": "Chorin fractional step, explicit Euler predictor",
                "momentum_advection": "mass-consistent transport of rho u on the staggered control volumes: upwind control-volume density, MUSCL velocity with van Leer limiter",
                "viscosity": "full stress mu (grad u + grad u^T), explicit",
                "gravity": "face-centred body force removed by the projection (total pressure, balanced force)",
                "face_density": "arithmetic mean of the two cells' mixture densities",
                "volume_fraction": format!("{} with Weymouth-Yue split sweeps (alternating order), clipping counted", sim.scheme.name()),
                "pressure_solver": "MIC(0)-preconditioned conjugate gradient (tau = 0.97, sigma = 0.25), warm start",
                "closed_tank_gauge": "top-left fluid cell pinned to p = 0",
                "open_top": "ghost cell p = 0 above the outlet, air inflow",
                "obstacle_walls": "zero velocity on the faces of solid cells",
            }),
        );
    }
    let pocket_035 = if scene.case == Case::Obstacle {
        pockets
            .iter()
            .min_by(|a, b| (a.t - 0.35).abs().total_cmp(&(b.t - 0.35).abs()))
            .copied()
    } else {
        None
    };
    let summary = VofSummary {
        case: scene.case.name(),
        method: "vof",
        resolution: Resolution {
            nx: g.nx,
            ny: g.ny,
            dx: g.dx,
            dy: g.dy,
            cells,
            solid_cells: g.cells() - cells,
        },
        parameters: params,
        wall_time_s: wall_time,
        steps: sim.step,
        simulated_time: sim.t,
        cell_steps_per_second: (cells * sim.step) as f64 / wall_time.max(1e-9),
        dt_min,
        dt_max,
        mass_initial: m0,
        mass_final: m1,
        mass_error: (m1 - m0) / m0,
        max_mass_error: max_mass_err,
        max_clipping: clip_max,
        clipped_mass_relative: clip_total * scene.fluids.water_density * g.dx * g.dy / m0,
        pressure_solver: SolverSummary {
            method: "MIC(0)-PCG",
            tolerance: scene.tolerance,
            solves,
            mean_iterations: iters_total as f64 / solves.max(1) as f64,
            max_iterations: iters_max,
            max_relative_residual: res_max,
        },
        max_speed,
        final_max_divergence: sim.max_divergence(),
        first_roof_contact: first_roof,
        front_at_right_wall: front_wall,
        air_pocket_at_0_35: pocket_035,
        air_pocket: (scene.case == Case::Obstacle).then_some(pockets),
        gauge_definitions: gauge_definitions(scene),
        files,
    };
    let json = serde_json::to_string_pretty(&summary).map_err(|e| VofError::Io(e.to_string()))?;
    output::write_file(&out_dir.join("summary.json"), &json)?;
    Ok(summary)
}
