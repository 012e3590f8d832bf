//! `report.md` of `ressac validate`: the error definitions, a section per case (its table of
//! runs, observed orders of convergence, the VOF reference's own convergence and the plots),
//! the stability section and the plugin sets of every run.

use super::errors::{main_error, profile_times};
use super::{method_sets, plots, sph_sets, Mode, RunResult, ValidateOptions};
use crate::metrics::rms_difference;
use crate::CliError;
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The definitions of the errors, as the report states them.
const ERROR_DEFINITIONS: [&str; 7] = [
    "**Dam-break front** (cases 2 and 3): for each Martin & Moyce (1952) Table 2 station `Z_i = x_front/a` inside the tank, the simulated arrival time is the first time `x_front` reaches `Z_i a` (linear interpolation between gauge rows), in units of `T = t sqrt(2g/a)`. *Raw*: RMS of `T_sim − T_exp`. *Shifted*: RMS after removing the best constant shift (the mean difference, also given), which absorbs the gate-opening delay of the experiment. Martin & Moyce's front lags simulations (the gate takes time to open), so a negative shift is expected.",
    "**Sloshing** (case 1): RMS of the `y_left`, `y_right` differences against the finest VOF run over 0 ≤ t ≤ min(3.5 s, end), divided by the water depth 0.12 m; first roof contact time.",
    "**Obstacle** (case 3): the front error over the stations before the obstacle (Z < 2), and the RMS of `h_left`, `h_right` against the finest VOF run divided by the column height 2a.",
    "**Dam break with wall pressures** (case 4, Lobovsky et al. 2014, H = 0.3 m; against experiment, in `t* = t sqrt(g/H)`): *level RMS* is the RMS of `h/H` against the mean of the experiment's two series at gauges H2–H4 (one at H1) over its samples with t* ≤ 7, the simulated level (the depth of the water column connected to the floor) interpolated linearly; *inside* the share of those samples inside the two series' envelope; the case's main error is the mean level RMS over H2–H4. *Impact*: the first t* at which sensor P1 reads `p/(ρgH)` ≥ 0.5 (experiment 2.445). *Peak*: the largest `p/(ρgH)` after a centred moving average over 0.02 t*. *Plateau*: the mean `p/(ρgH)` over t* = 3–5 (experiment, impact event 5: P1 0.724, P2 0.685, P3 0.639, P4 0.533), given as simulated over measured. The sensors are 4 mm faces on the right wall at y = 3, 15, 30 and 80 mm, sampled at 20 kHz.",
    "**Outside the tank / guard corrections**: the most fluid particles past a wall's face by more than half a spacing at a gauge sample, and the corrections of the wall guard, which puts a fluid particle that crossed a wall's face back behind it after the step (`run.wall_guard`, on by default): what the wall model alone let through. **Mass error**: relative change of the total water mass. **Observed order**: `ln(e_k / e_(k+1)) / ln(Δx_k / Δx_(k+1))` between successive resolutions.",
    "**Free-surface distance** (every case): at each profile time, the distance between the run's free surface and the finest VOF run's c = 0.5 contour (`surface_<t>.csv` of both), over the case's length (the water depth 0.12 m for sloshing, a for the dam breaks). SPH's surface is the level set C = 0.5 of the colour function Σ_j V_j W(|x − x_j|), with the wall particles counted as water and crossings made mostly by wall particles dropped, sampled on a lattice of spacing Δx/2; VOF's is the c = 0.5 contour by marching squares on the cell centres. The distance of a point to a curve is to the nearest segment between two close samples; *mean* is the mean of the two one-sided mean distances, *max* the largest point distance either way (Hausdorff). The table's *surface distance vs VOF* is the mean over the profile times.",
    "**Wet region** (case 3): at t = 0.20 and 0.35 s, the area of the symmetric difference between a run's wet region and the finest VOF run's, divided by the water area 2a². Both regions are rasterised on a 1 mm grid over the tank: SPH is wet where the colour function Σ_j Δx² W(|x − x_j|) of the fluid particles (`fluid_<t>.csv`; Wendland C2, h = 1.3 Δx) is at least 1/2, a VOF cell is wet where its water fraction c ≥ 0.5 (`fraction_<t>.csv`). The mean over the two times is the case's main error (Pareto front, observed order).\n",
];

/// Writes `out/report.md` for the matrix `results` (and the stability table, if run) after
/// `total` seconds of the command.
pub fn write(
    options: &ValidateOptions,
    out: &Path,
    results: &[RunResult],
    stability: Option<&str>,
    total: f64,
) -> Result<PathBuf, CliError> {
    let mode = options.mode;
    let mut md = String::new();
    introduction(&mut md, options, results, total);
    for (case, title) in [
        ("dam_break", "Case 2: dam break"),
        ("sloshing", "Case 1: sloshing"),
        ("obstacle", "Case 3: dam break with an obstacle"),
        (
            "lobovsky",
            "Case 4: dam break with wall pressures (Lobovsky et al. 2014)",
        ),
    ] {
        let runs: Vec<&RunResult> = results.iter().filter(|r| r.spec.case == case).collect();
        if runs.is_empty() {
            // A case left out by `--cases`.
            continue;
        }
        let _ = writeln!(md, "## {title}\n");
        case_table(&mut md, case, &runs);
        profile_table(&mut md, case, &runs);
        convergence(&mut md, &runs);
        reference_convergence(&mut md, case, &runs)?;
        plots::case_plots(&mut md, out, case, &runs)?;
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
    plugin_sets(&mut md, results);
    let path = out.join("report.md");
    std::fs::write(&path, md).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    Ok(path)
}

/// The title, what ran where and for how long, and the error definitions.
fn introduction(md: &mut String, options: &ValidateOptions, results: &[RunResult], total: f64) {
    let mode = options.mode;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let _ = writeln!(
        md,
        "# Ressac validation report ({})\n",
        if mode == Mode::Quick { "quick" } else { "full" }
    );
    let run_time: f64 = results
        .iter()
        .filter_map(|r| r.summary_number("wall_time_s"))
        .sum();
    let reuse = if options.reuse {
        " (`--reuse`: run folders that already held a run were kept, with their recorded wall times)"
    } else {
        ""
    };
    let threads = match options.threads {
        Some(1) => "one thread each".to_string(),
        Some(n) => format!("{n} threads each"),
        None => format!("all {cores} cores"),
    };
    let _ = writeln!(md, "{} runs on a machine with {cores} cores: {:.0} s of run wall time in all, this command {:.0} s{reuse}. SPH runs used {threads}. Every run folder is beside this file.\n", results.len(), run_time, total);
    if !options.sph_overrides.is_empty() {
        let listed: Vec<String> = options
            .sph_overrides
            .iter()
            .map(|o| format!("`{o}`"))
            .collect();
        let _ = writeln!(
            md,
            "Every SPH run with `--set` {} after its set.\n",
            listed.join(", ")
        );
    }
    let _ = writeln!(md, "## Error definitions\n");
    for definition in ERROR_DEFINITIONS {
        let _ = writeln!(md, "- {definition}");
    }
    if mode == Mode::Quick {
        let _ = writeln!(md, "Quick mode shortens the runs: dam break to 0.6 s, obstacle to 0.5 s, sloshing to 2.0 s; resolutions a/10–a/30 and 20–61 particles across the sloshing tank, VOF 12²–48² (obstacle 14²–56²) and 16×8–64×32 cells; case 4 runs to t* = 8 at H/10–H/40, VOF 40×15 and 81×30 cells. The two-phase set `ressac_air` (Ressac's set with air particles) runs the dam break and the obstacle case at a/10 to 0.5 s and the sloshing tank at 40×12 to 2.0 s.\n");
    }
}

/// The plugin sets and, per run, the plugins its summary records.
fn plugin_sets(md: &mut String, results: &[RunResult]) {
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
}

/// The error columns of a case's table: (error name, header).
fn error_columns(case: &str) -> &'static [(&'static str, &'static str)] {
    match case {
        "sloshing" => &[
            ("wall_height_rms_vs_vof", "y rms vs VOF / depth"),
            ("first_roof_contact", "first roof contact (s)"),
            ("profile_distance", "surface distance vs VOF"),
        ],
        "obstacle" => &[
            ("front_rms_raw", "front raw"),
            ("front_rms_shifted", "front shifted"),
            ("h_left_rms_vs_vof", "h_left rms vs VOF"),
            ("h_right_rms_vs_vof", "h_right rms vs VOF"),
            ("wet_region_difference_0.20", "wet-region diff 0.20 s"),
            ("wet_region_difference_0.35", "wet-region diff 0.35 s"),
            ("profile_distance", "surface distance vs VOF"),
        ],
        "lobovsky" => &[
            ("level_rms_H2", "H2 rms"),
            ("level_rms_H3", "H3 rms"),
            ("level_rms_H4", "H4 rms"),
            ("level_rms_mean", "mean H2–H4"),
            ("impact_time", "impact t* (exp 2.445)"),
            ("peak_filtered_P1", "P1 peak (exp 2.76)"),
            ("plateau_ratio_P1", "P1 plateau / exp"),
            ("plateau_ratio_P2", "P2 plateau / exp"),
            ("plateau_ratio_P4", "P4 plateau / exp"),
            ("after_run_up_ratio_P1", "P1 after run-up / exp"),
            ("after_run_up_ratio_P4", "P4 after run-up / exp"),
            ("profile_distance", "surface distance vs VOF"),
        ],
        _ => &[
            ("front_rms_raw", "front raw"),
            ("front_rms_shifted", "front shifted"),
            ("front_shift", "shift"),
            ("profile_distance", "surface distance vs VOF"),
        ],
    }
}

/// The table of a case's runs: size, errors, mass error, cost and outcome.
fn case_table(md: &mut String, case: &str, runs: &[&RunResult]) {
    let columns = error_columns(case);
    let _ = write!(md, "| method | set | resolution | particles / cells |");
    for (_, header) in columns {
        let _ = write!(md, " {header} |");
    }
    let _ = writeln!(
        md,
        " mass error | outside the tank / guard corrections | wall time (s) | steps | (particle or cell)-steps/s | status |"
    );
    let _ = writeln!(
        md,
        "|---|---|---|---|{}---|---|---|---|---|---|",
        "---|".repeat(columns.len())
    );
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
        for (key, _) in columns {
            let _ = write!(md, " {} |", number(r.errors.get(*key).copied(), 3));
        }
        let speed = r
            .summary_number("particle_steps_per_second")
            .or(r.summary_number("cell_steps_per_second"));
        let status = match &r.failure {
            Some(f) => format!("stopped: {}", f.replace('|', "/")),
            None => "completed".into(),
        };
        // Outside the tank, and the wall guard's corrections (particles it put back behind
        // a wall's face: what the wall model alone let through).
        let outside = match (
            s.and_then(|s| s.pointer("/diagnostics/max_particles_outside_tank")),
            s.and_then(|s| s.pointer("/diagnostics/wall_guard/corrections")),
        ) {
            (Some(o), Some(c)) => format!("{o} / {c}"),
            (Some(o), None) => o.to_string(),
            _ => "–".into(),
        };
        let _ = writeln!(
            md,
            " {} | {outside} | {} | {} | {} | {} |",
            number(r.summary_number("mass_error"), 3),
            number(r.summary_number("wall_time_s"), 1),
            s.and_then(|s| s.get("steps"))
                .map_or("–".into(), Value::to_string),
            number(speed, 0),
            status
        );
    }
    let _ = writeln!(md);
}

/// The free-surface distance of every run to the finest VOF run at each profile time.
fn profile_table(md: &mut String, case: &str, runs: &[&RunResult]) {
    let has = |r: &RunResult, t: f64| r.errors.contains_key(&format!("profile_mean_{t:.2}"));
    // The profile times some run reached (quick runs end before the last ones).
    let times: Vec<f64> = profile_times(case)
        .iter()
        .copied()
        .filter(|&t| runs.iter().any(|r| has(r, t)))
        .collect();
    if times.is_empty() {
        return;
    }
    let measured = |r: &&&RunResult| times.iter().any(|&t| has(r, t));
    let scale = match case {
        "sloshing" => "depth",
        "lobovsky" => "H",
        _ => "a",
    };
    let _ = writeln!(
        md,
        "Free-surface distance to the finest VOF run, mean / max, over the {scale}:\n"
    );
    let _ = write!(md, "| method | set | resolution |");
    for t in &times {
        let _ = write!(md, " t = {t:.2} s |");
    }
    let _ = writeln!(md, "\n|---|---|---|{}", "---|".repeat(times.len()));
    for r in runs.iter().filter(|r| measured(r)) {
        let _ = write!(
            md,
            "| {} | {} | {} |",
            r.spec.method, r.spec.set, r.spec.resolution
        );
        for &t in &times {
            let get = |kind: &str| r.errors.get(&format!("profile_{kind}_{t:.2}")).copied();
            let _ = write!(
                md,
                " {} / {} |",
                number(get("mean"), 3),
                number(get("max"), 3)
            );
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md);
}

/// Observed orders of the main error and of the free-surface distance between successive
/// resolutions, per method and set.
fn convergence(md: &mut String, runs: &[&RunResult]) {
    let _ = writeln!(md, "Observed order of convergence of the main error (dam break: shifted front error; sloshing: wall-height error against VOF; obstacle: mean wet-region difference against VOF, or the shifted front error where the wet regions are missing), then of the free-surface distance to the finest VOF run:\n");
    let profile = |r: &RunResult| r.errors.get("profile_distance").copied();
    for (method, set) in method_sets(runs) {
        let group: Vec<&&RunResult> = runs
            .iter()
            .filter(|r| r.spec.method == method && r.spec.set == set)
            .collect();
        let orders = |error: &dyn Fn(&RunResult) -> Option<f64>| -> String {
            let points: Vec<(Option<f64>, Option<f64>)> =
                group.iter().map(|r| (spacing(r), error(r))).collect();
            let orders: Vec<String> = points
                .windows(2)
                .map(|w| match (w[0], w[1]) {
                    ((Some(h0), Some(a)), (Some(h1), Some(b))) if a > 0.0 && b > 0.0 && h0 > h1 => {
                        format!("{:.2}", (a / b).ln() / (h0 / h1).ln())
                    }
                    _ => "–".into(),
                })
                .collect();
            if orders.is_empty() {
                "–".into()
            } else {
                orders.join(", ")
            }
        };
        let _ = writeln!(
            md,
            "- {method} {set}: main error {}; surface distance {}",
            orders(&|r| main_error(r)),
            orders(&profile)
        );
    }
    let _ = writeln!(md);
}

/// A run's spacing (SPH) or cell width (VOF), m, from its summary.
fn spacing(r: &RunResult) -> Option<f64> {
    let resolution = r.summary.as_ref()?.get("resolution")?;
    resolution
        .get("spacing")
        .or(resolution.get("dx"))
        .and_then(Value::as_f64)
}

/// How much the VOF reference itself changes between its two finest grids.
fn reference_convergence(md: &mut String, case: &str, runs: &[&RunResult]) -> Result<(), CliError> {
    let mut vof: Vec<&&RunResult> = runs
        .iter()
        .filter(|r| r.spec.method == "vof" && r.failure.is_none())
        .collect();
    vof.sort_by_key(|r| r.spec.level);
    let [.., fine, finer] = vof[..] else {
        return Ok(());
    };
    let (fine_gauges, finer_gauges) = (fine.gauges()?, finer.gauges()?);
    let columns: &[(&str, f64)] = match case {
        "sloshing" => &[("y_left", 0.12), ("y_right", 0.12)],
        "lobovsky" => &[("H2", 0.3), ("H3", 0.3), ("H4", 0.3)],
        _ => &[("h_left", 0.292), ("h_right", 0.292), ("x_front", 0.146)],
    };
    let parts: Vec<String> = columns
        .iter()
        .filter_map(|(c, scale)| {
            rms_difference(&fine_gauges.series(c), &finer_gauges.series(c), 3.5)
                .map(|d| format!("{c}: {:.3}", d / scale))
        })
        .collect();
    let _ = writeln!(
        md,
        "VOF reference convergence: RMS change between the two finest grids ({} → {}), scaled by the depth or column size: {}\n",
        fine.spec.resolution,
        finer.spec.resolution,
        parts.join(", ")
    );
    Ok(())
}

/// A number for a table: three (or `digits`) decimals, scientific when very large or small.
fn number(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) if x.abs() >= 1e5 || (x != 0.0 && x.abs() < 1e-3) => format!("{x:.2e}"),
        Some(x) => format!("{x:.digits$}"),
        None => "–".into(),
    }
}
