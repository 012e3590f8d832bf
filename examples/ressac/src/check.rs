//! `ressac check`: a scene read with its fragments and overrides, checked as a run would
//! check it, and printed with every default filled in, with its size (particles or cells,
//! memory) and its time step, without building or running anything.

use crate::run::{load_text, LoadedScene};
use crate::CliError;
use ressac_core::error::significant_digits;
use ressac_core::Scene;
use std::fmt::Write as _;

/// The report of `ressac check` on a scene given as TOML text with overrides: the resolved
/// scene (TOML), then its size and time step as `#` comments. A bad scene is the error a
/// run would stop with.
pub fn check_text(text: &str, overrides: &[String]) -> Result<String, CliError> {
    let scene = load_text(text, overrides)?;
    let mut report = scene.resolved_toml();
    if !report.ends_with('\n') {
        report.push('\n');
    }
    report.push_str("\n# --- estimate ---\n");
    match &scene {
        LoadedScene::Sph(scene) => sph_estimate(scene, &mut report),
        LoadedScene::Vof(scene) => {
            let v = &scene.vof;
            let cells = v.nx * v.ny;
            let _ = writeln!(
                report,
                "# cells: {} × {} = {cells}\n# time step: at most vof.dt_max = {} s (vof.courant {} sets it in the run); at least {} steps to run.end_time = {} s",
                v.nx,
                v.ny,
                v.dt_max,
                v.courant,
                (scene.run.end_time / v.dt_max).ceil(),
                scene.run.end_time,
            );
        }
    }
    for warning in match &scene {
        LoadedScene::Sph(scene) => scene.warnings(),
        LoadedScene::Vof(_) => Vec::new(),
    } {
        let _ = writeln!(report, "# warning: {warning}");
    }
    Ok(report)
}

/// The particle counts, memory and initial time step of an SPH scene.
fn sph_estimate(scene: &Scene, report: &mut String) {
    let size = scene.size_estimate();
    let rounded = |x: f64| significant_digits(x, 3);
    let air = if size.air_particles > 0.0 {
        format!(" + {} air", rounded(size.air_particles))
    } else {
        String::new()
    };
    let _ = writeln!(
        report,
        "# particles: {} fluid{air} + {} wall = {}\n# neighbour grid: {} cells\n# memory: about {} MB",
        rounded(size.fluid_particles),
        rounded(size.wall_particles),
        rounded(size.particles()),
        rounded(size.grid_cells),
        rounded(size.bytes / 1e6),
    );
    let (dt, bound) = initial_time_step(scene);
    let steps = (scene.run.end_time / dt).ceil();
    let _ = writeln!(
        report,
        "# time step: {} s ({bound}), about {} steps to run.end_time = {} s ({} particle-steps)",
        rounded(dt),
        rounded(steps),
        scene.run.end_time,
        rounded(steps * size.particles()),
    );
}

/// The time step of the fluid at rest, and what bounds it: `run.fixed_time_step`, or cfl ·
/// min(h / c0, √(h / |g|), 0.125 h² / ν) as the adaptive step starts (the flow's speeds and
/// accelerations shorten it later).
fn initial_time_step(scene: &Scene) -> (f64, &'static str) {
    if let Some(dt) = scene.run.fixed_time_step {
        return (dt, "run.fixed_time_step");
    }
    let h = scene.smoothing_length();
    let nu = scene
        .viscosity
        .time_step_viscosity(scene.physics.kinematic_viscosity);
    let g = scene.gravity_magnitude();
    // The air's sound speed is the water's in a single-phase scene.
    let air_faster = scene.air_sound_speed() > scene.sound_speed();
    let candidates = [
        if air_faster {
            (
                h / scene.air_sound_speed(),
                "CFL: cfl · h / c0 of the air at rest",
            )
        } else {
            (h / scene.sound_speed(), "CFL: cfl · h / c0 at rest")
        },
        (
            if g > 0.0 {
                (h / g).sqrt()
            } else {
                f64::INFINITY
            },
            "force: cfl · √(h / |g|) at rest",
        ),
        (
            if nu > 0.0 {
                0.125 * h * h / nu
            } else {
                f64::INFINITY
            },
            "viscous: cfl · 0.125 h² / ν",
        ),
    ];
    let (dt, bound) = candidates
        .into_iter()
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("three candidates");
    (scene.run.cfl * dt, bound)
}
