//! Runs a scene of this crate (default `scenes/custom.toml`) and prints what the plugins did.
//!
//! `custom-physics [scene.toml] [--out DIR] [--set key=value]...` (the run folder defaults to
//! `ressac-custom-physics` in the system's temporary folder); `custom-physics plugins` lists
//! the plugins this program knows, this crate's beside Ressac's, as `ressac plugins` does.

use ressac_core::integrator::OdeSystem;
use ressac_core::Vector;
use ressac_custom_physics::{run_2d, scene_from_file, stats};
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut scene = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/custom.toml");
    let mut out = None;
    let mut overrides = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => out = args.next().map(PathBuf::from),
            "--set" => overrides.extend(args.next()),
            "-h" | "--help" => {
                println!("custom-physics [scene.toml] [--out DIR] [--set key=value]...");
                println!("custom-physics plugins");
                return ExitCode::SUCCESS;
            }
            "plugins" => {
                ressac_custom_physics::link();
                print!(
                    "{}",
                    ressac_core::catalogue::render(&ressac_core::catalogue::catalogue())
                );
                return ExitCode::SUCCESS;
            }
            _ => scene = PathBuf::from(arg),
        }
    }
    match run(&scene, out, &overrides) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(path: &std::path::Path, out: Option<PathBuf>, overrides: &[String]) -> Result<(), String> {
    let scene = &scene_from_file(path, overrides).map_err(|e| e.to_string())?;
    println!("scene {} ({})", scene.name, path.display());
    let out = out.unwrap_or_else(|| std::env::temp_dir().join("ressac-custom-physics"));
    let (mut sim, log) = run_2d(scene, &out).map_err(|e| e.to_string())?;
    let system = &sim.system;
    let p = &system.particles;
    println!(
        "{} fluid + {} wall particles, {} steps to t = {:.4} s, dt in [{:.3e}, {:.3e}] s",
        p.fluid_count,
        p.boundary_count(),
        sim.step,
        sim.time,
        sim.time_steps.min_dt,
        sim.time_steps.max_dt
    );
    println!("interaction pass: {}", system.force.describe());
    for pass in &system.extra_passes {
        println!("extra pair pass:  {}", pass.name());
    }
    println!(
        "integrator:       {:?} (order {}, {} evaluation per step)",
        sim.integrator,
        sim.integrator.order(),
        sim.integrator.evaluations_per_step()
    );
    println!("equation of state: {:?}", system.eos);
    println!("wall model:       {:?}", scene.wall);
    let s = stats::snapshot();
    println!("what the plugins did:");
    println!(
        "  TruncatedGaussian: W(0) = {:.4e} m⁻², support {:.4e} m, up to {} neighbours",
        system.force.kernel_value(0.0),
        system.force.support_radius(),
        sim.full_neighbours
    );
    let rho0 = system.parameters.physical.density;
    println!(
        "  TaitBackground: {} pressure evaluations; p(ρ0) = {:.3} Pa, density at zero pressure {:.4} kg/m³",
        s.eos_particles,
        system.eos.pressure(rho0),
        system.eos.density(0.0)
    );
    println!(
        "  MorrisViscosity: {} passes, largest viscous acceleration {:.3e} m/s²",
        s.pass_calls, s.pass_max_acceleration
    );
    println!("  EulerCromer: {} steps", s.integrator_steps);
    println!(
        "  LennardJones: {} calls, {} fluid–wall contacts, largest wall acceleration {:.3e} m/s²",
        s.wall_calls, s.wall_contacts, s.wall_max_acceleration
    );
    println!("gauges:");
    println!("  {}", log.columns.join("  "));
    for row in &log.rows {
        let cells: Vec<String> = row
            .iter()
            .map(|v| v.map_or("-".into(), |v| format!("{v:.5e}")))
            .collect();
        println!("  {}", cells.join("  "));
    }
    // The viscous part of the accelerations: two evaluations of the final state, with and
    // without the extra passes.
    sim.system.evaluate(sim.time).map_err(|e| e.to_string())?;
    let with: Vec<_> = sim.system.particles.acceleration.clone();
    let passes = std::mem::take(&mut sim.system.extra_passes);
    sim.system.evaluate(sim.time).map_err(|e| e.to_string())?;
    let nf = sim.system.particles.fluid_count;
    let change = (0..nf)
        .map(|i| (with[i] - sim.system.particles.acceleration[i]).norm())
        .fold(0.0, f64::max);
    sim.system.extra_passes = passes;
    println!("the extra pass changes the final accelerations by up to {change:.3e} m/s²");
    println!("run folder: {}", out.display());
    Ok(())
}
