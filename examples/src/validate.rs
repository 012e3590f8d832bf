//! `ressac validate`: the three reference cases with SPH (two plugin sets) and VOF, each at
//! three resolutions doubling the last, then `report.md` with SVG plots beside it.
//!
//! Errors (definitions of the reference cases document):
//! - dam break: RMS arrival-time error of the front against Martin & Moyce Table 2, raw and
//!   after the best constant shift (T units);
//! - sloshing: RMS of the `y_left`, `y_right` differences against the finest VOF run over
//!   0 ≤ t ≤ 3.5 s (or the run's end), divided by the water depth; first roof contact;
//! - obstacle: the front error as for the dam break, and the RMS of `h_left`, `h_right`
//!   against the finest VOF run divided by the column height;
//! - every run: mass error, wall time, particle-steps (or cell-steps) per second, and the
//!   observed order of convergence `log2(e_k / e_{k+1})` between successive resolutions.

use crate::metrics::{self, GaugeTable};
use crate::plots::{plot, Series, Style};
use crate::CliError;
use ressac_core::kernel::KernelEval;
use ressac_kernels::WendlandC2;
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The embedded scene files (so the binary validates from anywhere).
pub const SCENES: [(&str, &str); 6] = [
    ("dam_break.toml", include_str!("../scenes/dam_break.toml")),
    ("sloshing.toml", include_str!("../scenes/sloshing.toml")),
    ("obstacle.toml", include_str!("../scenes/obstacle.toml")),
    (
        "vof_dam_break.toml",
        include_str!("../scenes/vof_dam_break.toml"),
    ),
    (
        "vof_sloshing.toml",
        include_str!("../scenes/vof_sloshing.toml"),
    ),
    (
        "vof_obstacle.toml",
        include_str!("../scenes/vof_obstacle.toml"),
    ),
];

/// The embedded scene file `name`.
pub fn scene_text(name: &str) -> &'static str {
    SCENES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .expect("embedded scene")
}

/// Quick (the README's main job, minutes) or full (the paper's resolutions and finer, hours).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Coarse resolutions and shortened end times.
    Quick,
    /// The paper's resolutions and finer, full end times.
    Full,
}

/// One run of the matrix.
#[derive(Clone, Debug)]
pub struct RunSpec {
    /// `dam_break`, `sloshing` or `obstacle`.
    pub case: &'static str,
    /// `sph` or `vof`.
    pub method: &'static str,
    /// Plugin set name (`paper`, `ressac`) or the VOF scheme.
    pub set: &'static str,
    /// Resolution label.
    pub resolution: String,
    /// Resolution level (0 = coarsest).
    pub level: usize,
    /// Scene file name (embedded).
    pub scene: &'static str,
    /// Overrides.
    pub overrides: Vec<String>,
}

impl RunSpec {
    /// The run folder's name.
    pub fn folder(&self) -> String {
        format!(
            "{}_{}_{}_{}",
            self.case,
            self.method,
            self.set,
            self.resolution.replace(['/', ' ', '×'], "_")
        )
    }
}

/// The SPH plugin sets: the paper's scheme (the scene files' defaults) and Ressac's default
/// (Wendland C2, symplectic with one evaluation per step, artificial viscosity α = 0.1, δ-SPH
/// density diffusion of Molteni & Colagrossi with the hydrostatic correction of Fourtakas et
/// al. 2019, generalised wall particles with no-slip).
pub fn sph_sets() -> Vec<(&'static str, Vec<String>)> {
    vec![
        ("paper", vec![]),
        ("ressac", RESSAC_SET.iter().map(|s| s.to_string()).collect()),
    ]
}

/// Ressac's default plugin set, as scene overrides (used by the validation, the stability
/// suite and the benchmarks). The diffusion is Fourtakas': plain Molteni & Colagrossi smooths
/// the hydrostatic density gradient, and still water at rest for 10 s (sloshing tank, 81
/// across) lost 27 % of its floor pressure and 2 % of m g H; with the correction the floor
/// pressure stays within 2.5 % and the energy within 5e-4.
pub const RESSAC_SET: [&str; 6] = [
    "kernel.type=\"WendlandC2\"",
    "integrator.type=\"Symplectic\"",
    "viscosity.alpha=0.1",
    "density_diffusion.type=\"Fourtakas\"",
    "density_diffusion.delta=0.1",
    "wall.type=\"GeneralisedWall\"",
];

/// The run matrix of a mode.
pub fn matrix(mode: Mode) -> Vec<RunSpec> {
    let a = 0.146;
    let (column, column_end, slosh_div, slosh_end, grids, slosh_grids) = match mode {
        Mode::Quick => (
            vec![10, 20, 40],
            0.6,
            vec![20, 40, 81],
            2.0,
            vec![16, 32, 64],
            vec![(32, 16), (64, 32), (128, 64)],
        ),
        // The paper's resolutions (81 and 163 particles across the sloshing tank) and finer
        // for the dam breaks (a/80, 19 600 particles). The next doubling (326 across the tank,
        // VOF 256²) costs hours more each on two cores and is left out.
        Mode::Full => (
            vec![20, 40, 80],
            2.0,
            vec![41, 81, 163],
            4.0,
            vec![32, 64, 128],
            vec![(40, 20), (80, 40), (160, 80)],
        ),
    };
    let mut runs = Vec::new();
    for (case, scene, vof_scene, end) in [
        (
            "dam_break",
            "dam_break.toml",
            "vof_dam_break.toml",
            column_end,
        ),
        (
            "obstacle",
            "obstacle.toml",
            "vof_obstacle.toml",
            if mode == Mode::Quick { 0.5 } else { 1.0 },
        ),
    ] {
        for (set, extra) in sph_sets() {
            for (level, n) in column.iter().enumerate() {
                let mut overrides = vec![
                    format!("resolution.spacing={}", a / *n as f64),
                    format!("run.end_time={end}"),
                    "output.vtk_interval=0".into(),
                ];
                overrides.extend(extra.iter().cloned());
                runs.push(RunSpec {
                    case,
                    method: "sph",
                    set,
                    resolution: format!("a/{n}"),
                    level,
                    scene,
                    overrides,
                });
            }
        }
        for (level, n) in grids.iter().enumerate() {
            runs.push(RunSpec {
                case,
                method: "vof",
                set: "cicsam",
                resolution: format!("{n}x{n}"),
                level,
                scene: vof_scene,
                overrides: vec![
                    format!("nx={n}"),
                    format!("ny={n}"),
                    format!("end_time={end}"),
                    "vtk_interval=0".into(),
                ],
            });
        }
    }
    for (set, extra) in sph_sets() {
        for (level, n) in slosh_div.iter().enumerate() {
            let mut overrides = vec![
                format!("resolution.spacing={}", 0.4 / *n as f64),
                format!("run.end_time={slosh_end}"),
                "output.vtk_interval=0".into(),
            ];
            overrides.extend(extra.iter().cloned());
            runs.push(RunSpec {
                case: "sloshing",
                method: "sph",
                set,
                resolution: format!("{n}x{}", (0.12 * *n as f64 / 0.4).round()),
                level,
                scene: "sloshing.toml",
                overrides,
            });
        }
    }
    for (level, (nx, ny)) in slosh_grids.iter().enumerate() {
        runs.push(RunSpec {
            case: "sloshing",
            method: "vof",
            set: "cicsam",
            resolution: format!("{nx}x{ny}"),
            level,
            scene: "vof_sloshing.toml",
            overrides: vec![
                format!("nx={nx}"),
                format!("ny={ny}"),
                format!("end_time={slosh_end}"),
                "vtk_interval=0".into(),
            ],
        });
    }
    runs
}

/// The outcome of one run.
pub struct RunResult {
    /// What was run.
    pub spec: RunSpec,
    /// Its folder.
    pub dir: PathBuf,
    /// `summary.json` (also for stopped runs, when written).
    pub summary: Option<Value>,
    /// The failure, if any.
    pub failure: Option<String>,
    /// Case errors computed by the report.
    pub errors: serde_json::Map<String, Value>,
}

/// How `ressac validate` runs.
#[derive(Clone, Debug)]
pub struct ValidateOptions {
    /// Quick or full matrix.
    pub mode: Mode,
    /// Worker threads of each SPH run (`run.threads`); `None`: all cores.
    pub threads: Option<usize>,
    /// Keep a run folder that already holds this run (same scene and overrides in its
    /// `spec.json`, and a `summary.json`) instead of running it again.
    pub reuse: bool,
    /// Also run the stability suite (a short subset in quick mode) for the report's
    /// stability section.
    pub stability: bool,
}

impl ValidateOptions {
    /// The defaults of a mode: all cores, no reuse, with the stability section.
    pub fn new(mode: Mode) -> Self {
        Self {
            mode,
            threads: None,
            reuse: false,
            stability: true,
        }
    }
}

/// Runs the matrix into `out` and writes `out/report.md`. `on_start(k, n, name)` and
/// `progress(t, end)` drive progress bars.
pub fn validate(
    options: &ValidateOptions,
    out: &Path,
    on_start: &mut dyn FnMut(usize, usize, &str),
    progress: &mut (dyn FnMut(f64, f64) + Send),
) -> Result<PathBuf, CliError> {
    crate::create_output_dir(out)?;
    let mut specs = matrix(options.mode);
    if let Some(threads) = options.threads {
        for spec in specs.iter_mut().filter(|s| s.method == "sph") {
            spec.overrides.push(format!("run.threads={threads}"));
        }
    }
    let started = Instant::now();
    let mut results = Vec::new();
    for (k, spec) in specs.iter().enumerate() {
        on_start(k, specs.len(), &spec.folder());
        let dir = out.join(spec.folder());
        let (summary, failure) = crate::run_or_reuse(
            spec.scene,
            scene_text(spec.scene),
            &spec.overrides,
            &dir,
            options.reuse,
            progress,
        )?;
        results.push(RunResult {
            spec: spec.clone(),
            dir,
            summary,
            failure,
            errors: Default::default(),
        });
    }
    compute_case_errors(&mut results);
    let stability_table = if options.stability {
        let quick = options.mode == Mode::Quick;
        let list = crate::stability::cases(quick)
            .into_iter()
            .filter(|c| !quick || crate::stability::QUICK_REPORT_CASES.contains(&c.name.as_str()))
            .collect::<Vec<_>>();
        let dir = out.join("stability");
        crate::create_output_dir(&dir)?;
        let mut on_case = |k: usize, n: usize, name: &str| {
            on_start(
                specs.len() + k,
                specs.len() + n,
                &format!("stability/{name}"),
            )
        };
        Some(crate::stability::run_cases(
            &list,
            &dir,
            options.reuse,
            &mut on_case,
            progress,
        )?)
    } else {
        None
    };
    let report = write_report(
        options,
        out,
        &results,
        stability_table.as_deref(),
        started.elapsed().as_secs_f64(),
    )?;
    Ok(report)
}

fn gauges_of(r: &RunResult) -> GaugeTable {
    GaugeTable::read(&r.dir.join("gauges.csv")).unwrap_or_default()
}

/// RMS of `a − b` at b's sample times (a linearly interpolated) for t ≤ t_max.
pub fn rms_difference(a: &[(f64, f64)], b: &[(f64, f64)], t_max: f64) -> Option<f64> {
    let mut sum = 0.0;
    let mut n = 0usize;
    for &(t, vb) in b.iter().filter(|(t, _)| *t <= t_max + 1e-9) {
        if let Some(va) = interpolate(a, t) {
            sum += (va - vb) * (va - vb);
            n += 1;
        }
    }
    (n > 0).then(|| (sum / n as f64).sqrt())
}

fn interpolate(series: &[(f64, f64)], t: f64) -> Option<f64> {
    let k = series.partition_point(|(s, _)| *s < t);
    if k < series.len() && (series[k].0 - t).abs() < 1e-9 {
        return Some(series[k].1);
    }
    if k == 0 || k >= series.len() {
        return None;
    }
    let ((t0, v0), (t1, v1)) = (series[k - 1], series[k]);
    if t1 - t0 > 0.05 {
        return None; // a gap (empty cells): no value here
    }
    Some(v0 + (t - t0) / (t1 - t0) * (v1 - v0))
}

/// First time a 0/1 column is 1.
pub fn first_contact(series: &[(f64, f64)]) -> Option<f64> {
    series.iter().find(|(_, v)| *v >= 0.5).map(|(t, _)| *t)
}

fn compute_case_errors(results: &mut [RunResult]) {
    let a = 0.146;
    // Finest VOF run per case: the reference for sloshing and obstacle.
    let mut references = std::collections::HashMap::new();
    let mut reference_dirs = std::collections::HashMap::new();
    for case in ["sloshing", "obstacle", "dam_break"] {
        if let Some(r) = results
            .iter()
            .filter(|r| r.spec.case == case && r.spec.method == "vof" && r.failure.is_none())
            .max_by_key(|r| r.spec.level)
        {
            references.insert(case, gauges_of(r));
            reference_dirs.insert(case, r.dir.clone());
        }
    }
    for r in results.iter_mut() {
        let table = gauges_of(r);
        let mut e = serde_json::Map::new();
        if r.spec.case != "sloshing" {
            // The obstacle case's front is compared with Martin & Moyce up to the obstacle.
            let limit = if r.spec.case == "obstacle" {
                0.292
            } else {
                4.0 * a
            };
            if let Some(f) = metrics::front_error(&table.series("x_front"), a, 9.81, limit) {
                e.insert("front_rms_raw".into(), f.raw.into());
                e.insert("front_rms_shifted".into(), f.shifted.into());
                e.insert("front_shift".into(), f.shift.into());
                e.insert("front_stations_reached".into(), (f.reached as u64).into());
            }
        }
        let reference = references.get(r.spec.case);
        match r.spec.case {
            "sloshing" => {
                if let Some(refr) = reference {
                    let left = rms_difference(&table.series("y_left"), &refr.series("y_left"), 3.5);
                    let right =
                        rms_difference(&table.series("y_right"), &refr.series("y_right"), 3.5);
                    if let (Some(l), Some(rr)) = (left, right) {
                        e.insert(
                            "wall_height_rms_vs_vof".into(),
                            (((l * l + rr * rr) / 2.0).sqrt() / 0.12).into(),
                        );
                    }
                }
                e.insert(
                    "first_roof_contact".into(),
                    first_contact(&table.series("roof_contact")).map_or(Value::Null, Value::from),
                );
            }
            "obstacle" => {
                if let Some(refr) = reference {
                    let left =
                        rms_difference(&table.series("h_left"), &refr.series("h_left"), 10.0);
                    let right =
                        rms_difference(&table.series("h_right"), &refr.series("h_right"), 10.0);
                    if let Some(l) = left {
                        e.insert("h_left_rms_vs_vof".into(), (l / (2.0 * a)).into());
                    }
                    if let Some(rr) = right {
                        e.insert("h_right_rms_vs_vof".into(), (rr / (2.0 * a)).into());
                    }
                }
                if let Some(reference_dir) = reference_dirs.get("obstacle") {
                    for t in [0.20, 0.35] {
                        let tank = [4.0 * a, 4.0 * a];
                        if let (Some(run), Some(vof)) = (
                            WetMask::read(&r.dir, t, tank),
                            WetMask::read(reference_dir, t, tank),
                        ) {
                            e.insert(
                                format!("wet_region_difference_{t:.2}"),
                                (run.symmetric_difference(&vof) / (2.0 * a * a)).into(),
                            );
                        }
                    }
                }
            }
            _ => {}
        }
        r.errors = e;
    }
}

/// A wet region rasterised on a 1 mm grid over the tank (see the report's definition).
pub struct WetMask {
    columns: usize,
    cell: f64,
    wet: Vec<bool>,
}

impl WetMask {
    const CELL: f64 = 1e-3;

    /// An empty (dry) mask over a tank of `size`.
    pub fn new(size: [f64; 2]) -> Self {
        let columns = (size[0] / Self::CELL).ceil() as usize;
        let rows = (size[1] / Self::CELL).ceil() as usize;
        Self {
            columns,
            cell: Self::CELL,
            wet: vec![false; columns * rows],
        }
    }

    /// Wets the raster cells whose centres lie in the rectangle `[x0, x1] × [y0, y1]`.
    pub fn fill(&mut self, x0: f64, x1: f64, y0: f64, y1: f64) {
        let rows = self.wet.len() / self.columns;
        let first = |v: f64| ((v / self.cell - 0.5).ceil().max(0.0)) as usize;
        let last =
            |v: f64, n: usize| (((v / self.cell - 0.5).floor()) as isize).min(n as isize - 1);
        let (i1, j1) = (last(x1, self.columns), last(y1, rows));
        for j in first(y0) as isize..=j1 {
            for i in first(x0) as isize..=i1 {
                self.wet[j as usize * self.columns + i as usize] = true;
            }
        }
    }

    /// Wets the raster cells where the SPH colour function C(x) = Σ_j Δx² W(|x − x_j|, h)
    /// of the particles `points` (Wendland C2, h = 1.3 Δx) is at least 1/2: C = 1 inside the
    /// water and falls to 1/2 about at its free surface.
    pub fn fill_colour(&mut self, points: &[Vec<f64>], spacing: f64) {
        let kernel = KernelEval::new(WendlandC2, 1.3 * spacing, 2);
        let rows = self.wet.len() / self.columns;
        let mut colour = vec![0.0; self.wet.len()];
        let reach = (kernel.radius / self.cell).ceil() as isize;
        for p in points.iter().filter(|p| p.len() >= 2) {
            let (ci, cj) = ((p[0] / self.cell) as isize, (p[1] / self.cell) as isize);
            for j in (cj - reach).max(0)..=(cj + reach).min(rows as isize - 1) {
                for i in (ci - reach).max(0)..=(ci + reach).min(self.columns as isize - 1) {
                    let (x, y) = ((i as f64 + 0.5) * self.cell, (j as f64 + 0.5) * self.cell);
                    let r = ((x - p[0]).powi(2) + (y - p[1]).powi(2)).sqrt();
                    if r < kernel.radius {
                        colour[j as usize * self.columns + i as usize] +=
                            spacing * spacing * kernel.value(r);
                    }
                }
            }
        }
        for (wet, c) in self.wet.iter_mut().zip(colour) {
            *wet |= c >= 0.5;
        }
    }

    /// The wet region of the run in `dir` at time t: `fluid_<t>.csv` (SPH, the colour
    /// function of the particles, spacing from `summary.json`) or `fraction_<t>.csv` (VOF,
    /// cells with c ≥ 0.5).
    pub fn read(dir: &Path, t: f64, size: [f64; 2]) -> Option<Self> {
        let rows = |name: String| -> Option<Vec<Vec<f64>>> {
            let text = std::fs::read_to_string(dir.join(name)).ok()?;
            Some(
                text.lines()
                    .skip(1)
                    .filter_map(|l| l.split(',').map(|v| v.trim().parse().ok()).collect())
                    .collect(),
            )
        };
        let mut mask = Self::new(size);
        if let Some(points) = rows(format!("fluid_{t:.2}.csv")) {
            let summary = crate::read_summary(dir).ok()?;
            let spacing = summary["resolution"]["spacing"].as_f64()?;
            mask.fill_colour(&points, spacing);
        } else {
            let cells = rows(format!("fraction_{t:.2}.csv"))?;
            for c in cells.iter().filter(|c| c.len() >= 5 && c[4] >= 0.5) {
                let (hx, hy) = (0.5 * c[2], 0.5 * c[3]);
                mask.fill(c[0] - hx, c[0] + hx, c[1] - hy, c[1] + hy);
            }
        }
        Some(mask)
    }

    /// Wet area.
    pub fn area(&self) -> f64 {
        self.wet.iter().filter(|w| **w).count() as f64 * self.cell * self.cell
    }

    /// Area wet in exactly one of the two masks (same tank).
    pub fn symmetric_difference(&self, other: &Self) -> f64 {
        let count = self
            .wet
            .iter()
            .zip(&other.wet)
            .filter(|(a, b)| a != b)
            .count();
        count as f64 * self.cell * self.cell
    }
}

fn number(v: Option<&Value>, digits: usize) -> String {
    match v.and_then(|v| v.as_f64()) {
        Some(x) if x.abs() >= 1e5 || (x != 0.0 && x.abs() < 1e-3) => format!("{x:.2e}"),
        Some(x) => format!("{x:.digits$}"),
        None => "–".into(),
    }
}

/// The main error of a run for its case (used for the Pareto plot and convergence orders).
fn main_error(r: &RunResult) -> Option<f64> {
    let get = |key: &str| r.errors.get(key).and_then(|v| v.as_f64());
    match r.spec.case {
        "sloshing" => get("wall_height_rms_vs_vof"),
        "obstacle" => match (
            get("wet_region_difference_0.20"),
            get("wet_region_difference_0.35"),
        ) {
            (Some(a), Some(b)) => Some(0.5 * (a + b)),
            _ => get("front_rms_shifted"),
        },
        _ => get("front_rms_shifted"),
    }
}

fn pareto(points: &[(String, f64, f64)]) -> Vec<String> {
    points
        .iter()
        .filter(|(_, t, e)| {
            !points
                .iter()
                .any(|(_, t2, e2)| (t2 < t && e2 <= e) || (t2 <= t && e2 < e))
        })
        .map(|(l, _, _)| l.clone())
        .collect()
}

fn write_report(
    options: &ValidateOptions,
    out: &Path,
    results: &[RunResult],
    stability: Option<&str>,
    total: f64,
) -> Result<PathBuf, CliError> {
    let mode = options.mode;
    let mut md = String::new();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let _ = writeln!(
        md,
        "# Ressac validation report ({})\n",
        if mode == Mode::Quick { "quick" } else { "full" }
    );
    let run_time: f64 = results
        .iter()
        .filter_map(|r| r.summary.as_ref()?.get("wall_time_s")?.as_f64())
        .sum();
    let _ = writeln!(md, "{} runs on a machine with {cores} cores: {:.0} s of run wall time in all, this command {:.0} s{}. SPH runs used {}. Every run folder is beside this file.\n", results.len(), run_time, total, if options.reuse { " (`--reuse`: run folders that already held a run were kept, with their recorded wall times)" } else { "" }, match options.threads { Some(1) => "one thread each".to_string(), Some(n) => format!("{n} threads each"), None => format!("all {cores} cores") });
    let _ = writeln!(md, "## Error definitions\n");
    let _ = writeln!(md, "- **Dam-break front** (cases 2 and 3): for each Martin & Moyce (1952) Table 2 station `Z_i = x_front/a` inside the tank, the simulated arrival time is the first time `x_front` reaches `Z_i a` (linear interpolation between gauge rows), in units of `T = t sqrt(2g/a)`. *Raw*: RMS of `T_sim − T_exp`. *Shifted*: RMS after removing the best constant shift (the mean difference, also given), which absorbs the gate-opening delay of the experiment. Martin & Moyce's front lags simulations (the gate takes time to open), so a negative shift is expected.");
    let _ = writeln!(md, "- **Sloshing** (case 1): RMS of the `y_left`, `y_right` differences against the finest VOF run over 0 ≤ t ≤ min(3.5 s, end), divided by the water depth 0.12 m; first roof contact time.");
    let _ = writeln!(md, "- **Obstacle** (case 3): the front error over the stations before the obstacle (Z < 2), and the RMS of `h_left`, `h_right` against the finest VOF run divided by the column height 2a.");
    let _ = writeln!(md, "- **Mass error**: relative change of the total water mass. **Observed order**: `log2(e_k / e_(k+1))` between successive resolutions (each doubles the last).");
    let _ = writeln!(md, "- **Wet region** (case 3): at t = 0.20 and 0.35 s, the area of the symmetric difference between a run's wet region and the finest VOF run's, divided by the water area 2a². Both regions are rasterised on a 1 mm grid over the tank: SPH is wet where the colour function Σ_j Δx² W(|x − x_j|) of the fluid particles (`fluid_<t>.csv`; Wendland C2, h = 1.3 Δx) is at least 1/2, a VOF cell is wet where its water fraction c ≥ 0.5 (`fraction_<t>.csv`). The mean over the two times is the case's main error (Pareto front, observed order).\n");
    if mode == Mode::Quick {
        let _ = writeln!(md, "Quick mode shortens the runs: dam break to 0.6 s, obstacle to 0.5 s, sloshing to 2.0 s; resolutions a/10–a/40 and 20–81 particles across the sloshing tank.\n");
    }
    for (case, title) in [
        ("dam_break", "Case 2: dam break"),
        ("sloshing", "Case 1: sloshing"),
        ("obstacle", "Case 3: dam break with an obstacle"),
    ] {
        let runs: Vec<&RunResult> = results.iter().filter(|r| r.spec.case == case).collect();
        let _ = writeln!(md, "## {title}\n");
        case_table(&mut md, case, &runs);
        convergence(&mut md, &runs);
        reference_convergence(&mut md, case, &runs);
        case_plots(&mut md, out, case, &runs)?;
    }
    if let Some(table) = stability {
        let _ = writeln!(md, "## Stability: stiff and extreme cases\n");
        if mode == Mode::Quick {
            let _ = writeln!(md, "A short subset of `ressac stability` (run it for every case, or `validate --full`); the run folders are in `stability/`.\n");
        } else {
            let _ = writeln!(
                md,
                "Every case of `ressac stability`; the run folders are in `stability/`.\n"
            );
        }
        md.push_str(table);
        md.push('\n');
    }
    let _ = writeln!(md, "## Plugin sets and parameters\n");
    for (set, extra) in sph_sets() {
        let _ = writeln!(
            md,
            "- SPH `{set}`: scene file defaults{}",
            if extra.is_empty() {
                " (cubic spline, Tait γ = 7, predictor-corrector, artificial viscosity α = 0.1, dynamic boundary particles, no density diffusion)".to_string()
            } else {
                format!(" with {}", extra.join(", "))
            }
        );
    }
    let _ = writeln!(md, "- VOF `cicsam`: the VOF scene files' defaults (CICSAM, Courant 0.1); the full parameters are in each `summary.json`.\n");
    let _ = writeln!(md, "| run | plugins |\n|---|---|");
    for r in results {
        let plugins = r
            .summary
            .as_ref()
            .map(|s| {
                s.get("plugins")
                    .or_else(|| s.get("parameters"))
                    .cloned()
                    .unwrap_or_default()
            })
            .unwrap_or_default();
        let text = serde_json::to_string(&plugins)
            .unwrap_or_default()
            .replace('|', "/");
        let _ = writeln!(
            md,
            "| {} | `{}` |",
            r.spec.folder(),
            text.chars().take(600).collect::<String>()
        );
    }
    let path = out.join("report.md");
    std::fs::write(&path, md).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    Ok(path)
}

fn case_table(md: &mut String, case: &str, runs: &[&RunResult]) {
    let error_columns: &[(&str, &str)] = match case {
        "sloshing" => &[
            ("wall_height_rms_vs_vof", "y rms vs VOF / depth"),
            ("first_roof_contact", "first roof contact (s)"),
        ],
        "obstacle" => &[
            ("front_rms_raw", "front raw"),
            ("front_rms_shifted", "front shifted"),
            ("h_left_rms_vs_vof", "h_left rms vs VOF"),
            ("h_right_rms_vs_vof", "h_right rms vs VOF"),
            ("wet_region_difference_0.20", "wet-region diff 0.20 s"),
            ("wet_region_difference_0.35", "wet-region diff 0.35 s"),
        ],
        _ => &[
            ("front_rms_raw", "front raw"),
            ("front_rms_shifted", "front shifted"),
            ("front_shift", "shift"),
        ],
    };
    let _ = write!(md, "| method | set | resolution | particles / cells |");
    for (_, h) in error_columns {
        let _ = write!(md, " {h} |");
    }
    let _ = writeln!(
        md,
        " mass error | wall time (s) | steps | (particle or cell)-steps/s | status |"
    );
    let _ = write!(md, "|---|---|---|---|");
    for _ in error_columns {
        let _ = write!(md, "---|");
    }
    let _ = writeln!(md, "---|---|---|---|---|");
    for r in runs {
        let s = r.summary.as_ref();
        let count = s.and_then(|s| {
            s["resolution"]
                .get("particles")
                .or(s["resolution"].get("cells"))
                .cloned()
        });
        let _ = write!(
            md,
            "| {} | {} | {} | {} |",
            r.spec.method,
            r.spec.set,
            r.spec.resolution,
            count.map_or("–".into(), |c| c.to_string())
        );
        for (k, _) in error_columns {
            let _ = write!(md, " {} |", number(r.errors.get(*k), 3));
        }
        let speed = s.and_then(|s| {
            s.get("particle_steps_per_second")
                .or(s.get("cell_steps_per_second"))
        });
        let status = match &r.failure {
            Some(f) => format!("stopped: {}", f.replace('|', "/")),
            None => "completed".into(),
        };
        let _ = writeln!(
            md,
            " {} | {} | {} | {} | {} |",
            number(s.and_then(|s| s.get("mass_error")), 3),
            number(s.and_then(|s| s.get("wall_time_s")), 1),
            s.and_then(|s| s.get("steps"))
                .map_or("–".into(), |v| v.to_string()),
            number(speed, 0),
            status
        );
    }
    let _ = writeln!(md);
}

fn convergence(md: &mut String, runs: &[&RunResult]) {
    let mut groups: Vec<(&str, &str)> = runs.iter().map(|r| (r.spec.method, r.spec.set)).collect();
    groups.dedup();
    let _ = writeln!(md, "Observed order of convergence of the main error (dam break: shifted front error; sloshing: wall-height error against VOF; obstacle: mean wet-region difference against VOF, or the shifted front error where the wet regions are missing):\n");
    for (method, set) in groups {
        let errors: Vec<Option<f64>> = runs
            .iter()
            .filter(|r| r.spec.method == method && r.spec.set == set)
            .map(|r| main_error(r))
            .collect();
        let orders: Vec<String> = errors
            .windows(2)
            .map(|w| match (w[0], w[1]) {
                (Some(a), Some(b)) if a > 0.0 && b > 0.0 => format!("{:.2}", (a / b).log2()),
                _ => "–".into(),
            })
            .collect();
        let _ = writeln!(
            md,
            "- {method} {set}: {}",
            if orders.is_empty() {
                "–".into()
            } else {
                orders.join(", ")
            }
        );
    }
    let _ = writeln!(md);
}

fn reference_convergence(md: &mut String, case: &str, runs: &[&RunResult]) {
    let mut vof: Vec<&&RunResult> = runs
        .iter()
        .filter(|r| r.spec.method == "vof" && r.failure.is_none())
        .collect();
    vof.sort_by_key(|r| r.spec.level);
    if vof.len() < 2 {
        return;
    }
    let (fine, finer) = (gauges_of(vof[vof.len() - 2]), gauges_of(vof[vof.len() - 1]));
    let columns: &[(&str, f64)] = match case {
        "sloshing" => &[("y_left", 0.12), ("y_right", 0.12)],
        _ => &[("h_left", 0.292), ("h_right", 0.292), ("x_front", 0.146)],
    };
    let parts: Vec<String> = columns
        .iter()
        .filter_map(|(c, scale)| {
            rms_difference(&fine.series(c), &finer.series(c), 3.5)
                .map(|d| format!("{c}: {:.3}", d / scale))
        })
        .collect();
    let _ = writeln!(
        md,
        "VOF reference convergence: RMS change between the two finest grids ({} → {}), scaled by the depth or column size: {}\n",
        vof[vof.len() - 2].spec.resolution,
        vof[vof.len() - 1].spec.resolution,
        parts.join(", ")
    );
}

/// The trapped air pocket of the VOF obstacle runs (`air_pocket.csv`): the largest pocket's
/// area and its mean pressure above the open air, over time.
fn air_pocket_plots(md: &mut String, out: &Path, runs: &[&RunResult]) -> Result<(), CliError> {
    let mut area = Vec::new();
    let mut pressure = Vec::new();
    for r in runs.iter().filter(|r| r.spec.method == "vof") {
        let Ok(table) = GaugeTable::read(&r.dir.join("air_pocket.csv")) else {
            continue;
        };
        let open_air = table.series("open_air_pressure");
        let relative: Vec<(f64, f64)> = table
            .series("largest_mean_pressure")
            .into_iter()
            .zip(open_air)
            .filter(|((_, p), _)| *p != 0.0)
            .map(|((t, p), (_, p0))| (t, p - p0))
            .collect();
        area.push(Series {
            label: label(r),
            points: table.series("largest_area"),
            style: Style::Line,
        });
        pressure.push(Series {
            label: label(r),
            points: relative,
            style: Style::Line,
        });
    }
    if area.is_empty() {
        return Ok(());
    }
    let err = |e: String| CliError::Input(format!("plot: {e}"));
    for (file, title, y_label, series) in [
        (
            "obstacle_air_pocket_area.svg",
            "obstacle: largest trapped air pocket (VOF)",
            "area (m²)",
            &area,
        ),
        (
            "obstacle_air_pocket_pressure.svg",
            "obstacle: mean pressure of that pocket above the open air (VOF)",
            "pressure (Pa)",
            &pressure,
        ),
    ] {
        plot(
            &out.join(file),
            title,
            "t (s)",
            y_label,
            series,
            false,
            false,
        )
        .map_err(err)?;
        let _ = writeln!(md, "![{title}]({file})\n");
    }
    let _ = writeln!(md, "The single-phase SPH runs have no air, so they cannot show this pocket or its overpressure (the paper's conclusion).\n");
    Ok(())
}

fn label(r: &RunResult) -> String {
    format!("{} {} {}", r.spec.method, r.spec.set, r.spec.resolution)
}

fn case_plots(
    md: &mut String,
    out: &Path,
    case: &str,
    runs: &[&RunResult],
) -> Result<(), CliError> {
    let err = |e: String| CliError::Input(format!("plot: {e}"));
    let a: f64 = 0.146;
    let scale = (2.0 * 9.81 / a).sqrt();
    // Time series.
    let columns: Vec<&str> = match case {
        "sloshing" => vec!["y_left", "y_right"],
        _ => vec!["x_front", "h_left", "h_right"],
    };
    for column in columns {
        let mut series = Vec::new();
        for r in runs
            .iter()
            .filter(|r| r.failure.is_none() || r.summary.is_some())
        {
            let pts = gauges_of(r).series(column);
            let pts = if column == "x_front" {
                pts.into_iter().map(|(t, x)| (t * scale, x / a)).collect()
            } else {
                pts
            };
            series.push(Series {
                label: label(r),
                points: pts,
                style: Style::Line,
            });
        }
        if column == "x_front" {
            series.push(Series {
                label: "Martin & Moyce 1952".into(),
                points: metrics::martin_moyce()
                    .into_iter()
                    .map(|(z, t)| (t, z))
                    .collect(),
                style: Style::Points,
            });
            series.push(Series {
                label: "Koshizuka & Oka 1996".into(),
                points: metrics::koshizuka_oka()
                    .into_iter()
                    .map(|(z, t)| (t, z))
                    .collect(),
                style: Style::Points,
            });
        }
        let file = format!("{case}_{column}.svg");
        let (xl, yl) = if column == "x_front" {
            ("T = t sqrt(2g/a)", "Z = x_front / a")
        } else {
            ("t (s)", "height (m)")
        };
        plot(
            &out.join(&file),
            &format!("{case}: {column}"),
            xl,
            yl,
            &series,
            false,
            false,
        )
        .map_err(err)?;
        let _ = writeln!(md, "![{case} {column}]({file})\n");
    }
    if case == "obstacle" {
        air_pocket_plots(md, out, runs)?;
    }
    // Error against wall time.
    let mut points = Vec::new();
    let mut series = Vec::new();
    let mut groups: Vec<(&str, &str)> = runs.iter().map(|r| (r.spec.method, r.spec.set)).collect();
    groups.dedup();
    for (method, set) in groups {
        let pts: Vec<(f64, f64)> = runs
            .iter()
            .filter(|r| r.spec.method == method && r.spec.set == set)
            .filter_map(|r| {
                // The reference run itself (error 0 by definition) is not a point.
                let e = main_error(r).filter(|e| *e > 0.0)?;
                let t = r.summary.as_ref()?.get("wall_time_s")?.as_f64()?;
                points.push((label(r), t, e));
                Some((t, e))
            })
            .collect();
        series.push(Series {
            label: format!("{method} {set}"),
            points: pts,
            style: Style::Points,
        });
    }
    let file = format!("{case}_error_vs_time.svg");
    plot(
        &out.join(&file),
        &format!("{case}: error against wall time"),
        "wall time (s)",
        "error",
        &series,
        true,
        true,
    )
    .map_err(err)?;
    let _ = writeln!(md, "![{case} error against wall time]({file})\n");
    let _ = writeln!(
        md,
        "Pareto front (no other run is both faster and more accurate): {}\n",
        pareto(&points).join("; ")
    );
    // Free-surface profiles: finest run of each method/set.
    let times: &[f64] = match case {
        "sloshing" => &[0.45, 0.60, 0.75, 0.96, 1.23, 1.65, 1.83, 2.00, 2.31],
        "obstacle" => &[0.20, 0.35],
        _ => &[0.2, 0.4, 0.6, 0.8],
    };
    for &t in times {
        let mut series = Vec::new();
        for r in runs.iter().filter(|r| r.spec.level == 2) {
            let path = r.dir.join(format!("surface_{t:.2}.csv"));
            let Ok(text) = std::fs::read_to_string(&path) else {
                continue;
            };
            let pts: Vec<(f64, f64)> = text
                .lines()
                .skip(1)
                .filter_map(|l| {
                    let mut f = l.split(',');
                    Some((
                        f.next()?.trim().parse().ok()?,
                        f.next()?.trim().parse().ok()?,
                    ))
                })
                .collect();
            series.push(Series {
                label: label(r),
                points: pts,
                style: if r.spec.method == "vof" {
                    Style::Points
                } else {
                    Style::Dots
                },
            });
        }
        if series.is_empty() {
            continue;
        }
        let file = format!("{case}_profile_{t:.2}.svg");
        plot(
            &out.join(&file),
            &format!(
                "{case}: free surface at t = {t:.2} s (SPH surface particles, VOF c = 0.5 contour)"
            ),
            "x (m)",
            "y (m)",
            &series,
            false,
            false,
        )
        .map_err(err)?;
        let _ = writeln!(md, "![{case} profile {t:.2}]({file})\n");
    }
    Ok(())
}
