//! Running a scene into a run folder: the time loop with gauges, profiles and VTK output at
//! their times, the watchdogs' diagnosis on failure, and `summary.json`.

use crate::error::{Error, RunError};
use crate::gauges::{free_surface_points, Gauge, GaugeView};
use crate::output::{write_vtp, RunFolder};
use crate::parallel::with_busy_workers;
use crate::scene::Scene;
use crate::simulation::Simulation;
use crate::vector::Vector;
use serde_json::json;
use std::path::Path;
use std::time::Instant;

/// Progress callback arguments.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Simulated time, s.
    pub time: f64,
    /// End time, s.
    pub end_time: f64,
    /// Steps so far.
    pub step: u64,
}

/// What a finished (or stopped) run reports.
#[derive(Debug)]
pub struct RunOutcome {
    /// The content of `summary.json`.
    pub summary: serde_json::Value,
    /// The error that stopped the run, if any.
    pub failure: Option<RunError>,
}

/// Runs `scene` and writes its run folder in `out`. A run stopped by a watchdog still
/// writes its gauges so far, `summary.json` (status "stopped", with the diagnosis) and
/// `failure_neighbourhood.vtp`; the outcome then carries the error.
pub fn run_scene(
    scene: &Scene,
    out: &Path,
    progress: &mut (dyn FnMut(Progress) + Send),
) -> Result<RunOutcome, Error> {
    let threads = scene.run.threads.unwrap_or_else(rayon::current_num_threads);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::io(out, e))?;
    pool.install(|| {
        with_busy_workers(scene.run.busy_workers, || {
            let build_start = Instant::now();
            if scene.dimension == 2 {
                let sim = scene.build_2d()?;
                let gauges = scene.gauges.iter().map(|g| g.build_2d()).collect();
                drive(scene, sim, gauges, out, progress, threads, build_start)
            } else {
                let sim = scene.build_3d()?;
                let gauges = scene.gauges.iter().map(|g| g.build_3d()).collect();
                drive(scene, sim, gauges, out, progress, threads, build_start)
            }
        })
    })
}

fn gauge_view<'a, V: Vector>(
    scene: &Scene,
    sim: &'a Simulation<V>,
    kernel: &'a dyn Fn(f64) -> f64,
) -> GaugeView<'a, V> {
    let system = &sim.system;
    GaugeView {
        time: sim.time,
        particles: &system.particles,
        grid: &system.grid,
        spacing: system.parameters.spacing,
        support_radius: system.force.support_radius(),
        kernel,
        tank_size: V::from_slice(&scene.tank.size),
        tank_roof: scene.tank.roof,
        tank_displacement: match system.frame {
            crate::simulation::MotionFrame::MovingWalls => system.tank_displacement(sim.time),
            crate::simulation::MotionFrame::TankFrame => V::ZERO,
        },
        reference_density: system.parameters.reference_density,
        gravity: V::from_slice(&system.parameters.gravity),
    }
}

/// Diagnostics sampled at gauge times.
#[derive(Default)]
struct Diagnostics {
    max_density_variation: f64,
    max_outside_tank: usize,
    initial_mass: f64,
    final_mass: f64,
    initial_energy: Option<f64>,
    energy_scale: f64,
    energy_drift: f64,
    max_energy_growth: f64,
}

fn sample_diagnostics<V: Vector>(view: &GaugeView<V>, diagnostics: &mut Diagnostics) {
    let p = view.particles;
    let rho0 = view.reference_density;
    let size = view.tank_size;
    let mut variation: f64 = 0.0;
    let mut outside = 0;
    let slack = 0.5 * view.spacing;
    // Mechanical energy Σ ½ m v² − m g·x (laboratory frame) and mass, in the same pass.
    let mut energy = 0.0;
    let mut mass = 0.0;
    for i in 0..p.fluid_count {
        variation = variation.max((p.density[i] / rho0 - 1.0).abs());
        let x = view.tank_position(i);
        let out = (0..V::DIM).any(|a| {
            let c = x.component(a);
            let top_open = a == V::DIM - 1 && !view.tank_roof;
            c < -slack || (!top_open && c > size.component(a) + slack)
        });
        if out {
            outside += 1;
        }
        energy += 0.5 * p.mass[i] * p.velocity[i].norm_squared()
            - p.mass[i] * view.gravity.dot(p.position[i]);
        mass += p.mass[i];
    }
    // The energy drift is relative to Σ m |g| H (H the tank height).
    let initial = *diagnostics.initial_energy.get_or_insert(energy);
    diagnostics.energy_scale = (mass * view.gravity.norm() * size.vertical()).max(1e-300);
    diagnostics.energy_drift = (energy - initial) / diagnostics.energy_scale;
    diagnostics.max_energy_growth = diagnostics.max_energy_growth.max(diagnostics.energy_drift);
    diagnostics.max_density_variation = diagnostics.max_density_variation.max(variation);
    diagnostics.max_outside_tank = diagnostics.max_outside_tank.max(outside);
    diagnostics.final_mass = mass;
}

fn drive<V: Vector>(
    scene: &Scene,
    mut sim: Simulation<V>,
    mut gauges: Vec<Box<dyn Gauge<V>>>,
    out: &Path,
    progress: &mut (dyn FnMut(Progress) + Send),
    threads: usize,
    build_start: Instant,
) -> Result<RunOutcome, Error> {
    let build_time = build_start.elapsed();
    let columns: Vec<String> = scene
        .gauges
        .iter()
        .map(|g| g.column().to_string())
        .collect();
    let mut folder = RunFolder::create(out, &columns)?;
    let end = scene.run.end_time;
    let interval = scene.run.gauge_interval;
    let vtk_interval = scene.output.vtk_interval;
    let mut surface_times: Vec<f64> = scene
        .output
        .surface_times
        .iter()
        .copied()
        .filter(|&t| t <= end)
        .collect();
    surface_times.sort_by(f64::total_cmp);
    let mut gauge_k: u64 = 0;
    let mut vtk_k: u64 = 0;
    let mut surface_k = 0usize;
    let mut diagnostics = Diagnostics::default();
    let eps = 1e-9 * end.max(1.0);
    let started = Instant::now();
    let mut failure = None;
    // A tank that does not move (or moves by zero) injects no energy.
    let forced = scene
        .tank
        .motion
        .as_ref()
        .is_some_and(|m| crate::scene::motion_reach(&**m, end) > 0.0);
    loop {
        // Outputs due at the current time.
        let output_start = Instant::now();
        {
            let force = &*sim.system.force;
            let kernel = |r: f64| force.kernel_value(r);
            let view = gauge_view(scene, &sim, &kernel);
            if sim.time >= gauge_k as f64 * interval - eps {
                let values: Vec<Option<f64>> =
                    gauges.iter_mut().map(|g| g.measure(&view)).collect();
                folder.gauge_row(sim.time, &values)?;
                sample_diagnostics(&view, &mut diagnostics);
                if gauge_k == 0 {
                    diagnostics.initial_mass = diagnostics.final_mass;
                }
                gauge_k += 1;
                // Without a driving motion the mechanical energy can only fall: growth beyond
                // 5 % of Σ m g H is an instability.
                if !forced && diagnostics.energy_drift > 0.05 {
                    failure = Some(RunError {
                        step: sim.step,
                        time: sim.time,
                        particle: "-".into(),
                        quantity: "energy".into(),
                        reason: format!(
                            "mechanical energy grew by {:.1} % of m g H without any forcing: the scheme is unstable (time step above the stability limit, or no dissipation)",
                            100.0 * diagnostics.energy_drift
                        ),
                    });
                }
            }
            while surface_k < surface_times.len() && sim.time >= surface_times[surface_k] - eps {
                folder.surface(surface_times[surface_k], &free_surface_points(&view, 0.75))?;
                if scene.output.fluid_snapshots {
                    let fluid = &sim.system.particles.position[..sim.system.particles.fluid_count];
                    folder.points("fluid", surface_times[surface_k], fluid)?;
                }
                surface_k += 1;
            }
            if vtk_interval > 0.0 && sim.time >= vtk_k as f64 * vtk_interval - eps {
                folder.vtk(
                    sim.time,
                    &sim.system.particles,
                    &scene.output.fields,
                    scene.output.include_walls,
                )?;
                vtk_k += 1;
            }
        }
        sim.stage_times.output += output_start.elapsed();
        if failure.is_some() || sim.time >= end - eps {
            break;
        }
        let mut limit = (gauge_k as f64 * interval).min(end);
        if vtk_interval > 0.0 {
            limit = limit.min(vtk_k as f64 * vtk_interval);
        }
        if surface_k < surface_times.len() {
            limit = limit.min(surface_times[surface_k]);
        }
        if let Err(e) = sim.advance(limit) {
            failure = Some(e);
            break;
        }
        progress(Progress {
            time: sim.time,
            end_time: end,
            step: sim.step,
        });
    }
    let wall_time = started.elapsed().as_secs_f64();
    folder.flush()?;
    if let Some(error) = &failure {
        dump_neighbourhood(&sim, error, folder.dir())?;
    }
    let summary = summary_json(
        scene,
        &sim,
        &diagnostics,
        wall_time,
        build_time.as_secs_f64(),
        threads,
        failure.as_ref(),
    );
    folder.summary(&summary)?;
    Ok(RunOutcome { summary, failure })
}

fn dump_neighbourhood<V: Vector>(
    sim: &Simulation<V>,
    error: &RunError,
    dir: &Path,
) -> Result<(), Error> {
    let p = &sim.system.particles;
    let Some(index) = p.id.iter().position(|id| id.to_string() == error.particle) else {
        return Ok(());
    };
    let centre = p.position[index];
    let radius = 3.0 * sim.system.force.support_radius();
    let indices: Vec<usize> = (0..p.len())
        .filter(|&j| {
            let d = p.position[j] - centre;
            !d.is_finite_vector() || d.norm() < radius
        })
        .collect();
    let fields: Vec<String> = [
        "velocity",
        "pressure",
        "density",
        "acceleration",
        "id",
        "body",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    write_vtp(&dir.join("failure_neighbourhood.vtp"), p, &indices, &fields)
}

/// Peak resident memory of the process, bytes (Linux; 0 elsewhere).
pub fn peak_memory_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| {
                l.split_whitespace()
                    .nth(1)
                    .and_then(|v| v.parse::<u64>().ok())
            })
        })
        .map_or(0, |kb| kb * 1024)
}

fn summary_json<V: Vector>(
    scene: &Scene,
    sim: &Simulation<V>,
    diagnostics: &Diagnostics,
    wall_time: f64,
    build_time: f64,
    threads: usize,
    failure: Option<&RunError>,
) -> serde_json::Value {
    let system = &sim.system;
    let p = &system.particles;
    let n = p.len() as f64;
    let steps = sim.step as f64;
    let st = &sim.stage_times;
    let total = (st.neighbour_search
        + st.interaction
        + st.boundaries
        + st.integration
        + st.output
        + st.watchdogs)
        .as_secs_f64()
        .max(1e-12);
    let mass_error = if diagnostics.initial_mass > 0.0 {
        (diagnostics.final_mass - diagnostics.initial_mass) / diagnostics.initial_mass
    } else {
        0.0
    };
    let mut warnings = scene.warnings();
    if diagnostics.max_density_variation > 0.01 {
        warnings.push(format!(
            "density varied by {:.1} % (more than 1 %): the sound speed c0 = {:.2} m/s is too low for this flow to be weakly compressible",
            100.0 * diagnostics.max_density_variation,
            system.parameters.reference_sound_speed
        ));
    }
    json!({
        "scene": scene.name,
        "case": scene.case,
        "method": "sph",
        "dimension": scene.dimension,
        "status": if failure.is_some() { "stopped" } else { "completed" },
        "failure": failure.map(|e| json!({
            "message": e.to_string(),
            "step": e.step, "time": e.time, "particle": e.particle,
            "quantity": e.quantity, "reason": e.reason,
        })),
        "resolution": {
            "spacing": system.parameters.spacing,
            "smoothing_length": system.parameters.smoothing_length,
            "fluid_particles": p.fluid_count,
            "boundary_particles": p.boundary_count(),
            "particles": p.len(),
        },
        "plugins": {
            "kernel": serde_json::to_value(&scene.kernel).ok(),
            "eos": serde_json::to_value(&scene.eos).ok(),
            "integrator": serde_json::to_value(&scene.integrator).ok(),
            "wall": serde_json::to_value(&scene.wall).ok(),
            "viscosity": scene.viscosity,
            "density_diffusion": scene.density_diffusion,
            "motion": scene.tank.motion.as_ref().and_then(|m| serde_json::to_value(m).ok()),
            "motion_frame": scene.tank.frame,
            "interaction_pass": system.force.describe(),
            "evaluations_per_step": sim.integrator.evaluations_per_step(),
        },
        "parameters": {
            "reference_density": system.parameters.reference_density,
            "sound_speed": system.parameters.reference_sound_speed,
            "gravity": scene.physics.gravity,
            "kinematic_viscosity": scene.physics.kinematic_viscosity,
            "smoothing_ratio": scene.resolution.smoothing_ratio,
            "wall_layers": scene.wall_layers(),
            "cfl": scene.run.cfl,
            "fixed_time_step": scene.run.fixed_time_step,
            "end_time": scene.run.end_time,
            "gauge_interval": scene.run.gauge_interval,
        },
        "threads": threads,
        "simulated_time": sim.time,
        "wall_time_s": wall_time,
        "build_time_s": build_time,
        "steps": sim.step,
        "rhs_evaluations": system.evaluations,
        "particle_steps_per_second": if wall_time > 0.0 { n * steps / wall_time } else { 0.0 },
        "interactions_per_second": if wall_time > 0.0 { system.interactions as f64 / wall_time } else { 0.0 },
        "peak_memory_bytes": peak_memory_bytes(),
        "stage_share": {
            "neighbour_search": st.neighbour_search.as_secs_f64() / total,
            "interaction": st.interaction.as_secs_f64() / total,
            "boundaries": st.boundaries.as_secs_f64() / total,
            "integration": st.integration.as_secs_f64() / total,
            "output": st.output.as_secs_f64() / total,
            "watchdogs": st.watchdogs.as_secs_f64() / total,
        },
        "time_step": sim.time_steps,
        "mass_error": mass_error,
        "warnings": warnings,
        "diagnostics": {
            "energy_drift": diagnostics.energy_drift,
            "max_energy_growth": diagnostics.max_energy_growth,
            "max_density_variation": diagnostics.max_density_variation,
            "max_particles_outside_tank": diagnostics.max_outside_tank,
            "min_neighbours": system.last_stats.min_neighbours.1,
        },
        "errors": {},
    })
}
