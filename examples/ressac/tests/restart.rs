//! Checkpoint and restart (release, coarse, short, one thread): a run stopped after a
//! checkpoint and continued from it with [`restart_scene`] leaves a run folder whose gauges,
//! sampled gauges, VTK frames (every field, walls included, in f64: the final particle
//! state) and free surfaces are byte for byte those of the run that was never stopped, and
//! whose summary has the same steps, time-step statistics and diagnostics.
//!
//! The cases cover both integrators whose steps depend on more than the particles
//! (predictor-corrector; position Verlet, which carries the previous evaluation's rates), a
//! gauge that remembers (the surge front), density diffusion, shifting and the Shepard
//! filter, the three wall models with per-wall arrays, and the sloshing tank in both frames
//! with a pressure probe of its own sampling interval.
//!
//! A run is killed by a panic out of its loop (what a killed process leaves: no summary,
//! the gauge rows flushed past the checkpoint), or interrupted, which writes a checkpoint
//! where it stops. Everything runs in one test, one case after the other: the interruption
//! is the process-wide stop request, which would stop any run of a test beside it.

mod common;

use common::*;
use ressac_core::run::{clear_stop_request, request_stop, restart_scene, run_scene, Progress};
use ressac_core::summary::{RunStatus, Summary};
use ressac_core::Scene;
use ressac_examples::link_plugins;
use std::path::Path;

/// Settings of every case: one thread, VTK frames of every field and the walls in f64, and a
/// checkpoint every `checkpoint` s.
fn common_settings(end: f64, checkpoint: f64) -> Vec<String> {
    [
        "run.threads=1".to_string(),
        format!("run.end_time={end}"),
        format!("run.checkpoint_interval={checkpoint}"),
        format!("output.vtk_interval={}", end / 4.0),
        "output.precision=\"f64\"".into(),
        "output.include_walls=true".into(),
        "output.fields=[\"velocity\",\"pressure\",\"density\",\"mass\",\"acceleration\",\"id\",\"body\"]"
            .into(),
    ]
    .into_iter()
    .collect()
}

/// The files of a run folder but its summary and checkpoint (which hold wall times), sorted.
fn compared_files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "summary.json" && n != "checkpoint.bin")
        .collect();
    names.sort();
    names
}

fn completed(summary: &Summary, what: &str) {
    assert_eq!(
        summary.status,
        RunStatus::Completed,
        "{what}: {:?}",
        summary.failure
    );
}

/// How the run that is restarted stops.
#[derive(Clone, Copy, PartialEq)]
enum Stop {
    /// Killed: the run panics out of its loop, leaving no summary and the gauge rows it had
    /// written past the checkpoint (flushed as the files are dropped), as a killed process
    /// leaves them flushed; the restart goes on from the last checkpoint.
    Kill,
    /// Asked to stop (SIGINT): the run writes a checkpoint where it stopped, and the restart
    /// goes on from there.
    Interrupt,
}

/// Runs `scene` (with `settings`) uninterrupted into one folder, and into another stopped at
/// the first step past `stop_at` (after the checkpoint at `checkpoint`) and then restarted;
/// compares the two folders.
fn restart_matches_uninterrupted(
    name: &str,
    scene: &str,
    settings: &[String],
    checkpoint: f64,
    stop_at: f64,
    how: Stop,
) {
    link_plugins();
    let scene = Scene::from_toml(scene, settings).unwrap();
    let whole = temp_dir(&format!("restart-{name}-whole"));
    let outcome = run_scene(&scene, &whole, &mut |_| {}).unwrap();
    completed(&outcome.summary, name);
    let uninterrupted = outcome.summary;
    assert!(uninterrupted.checkpoints.as_ref().unwrap().written >= 1);

    let stopped = temp_dir(&format!("restart-{name}-stopped"));
    let stopped_at = match how {
        Stop::Kill => {
            let mut kill = |p: Progress| {
                if p.time >= stop_at {
                    panic!("killed");
                }
            };
            let quiet = std::panic::take_hook();
            std::panic::set_hook(Box::new(|_| {}));
            let killed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                run_scene(&scene, &stopped, &mut kill)
            }));
            std::panic::set_hook(quiet);
            assert!(killed.is_err(), "{name}: the run was not killed");
            assert!(!stopped.join("summary.json").exists());
            checkpoint
        }
        Stop::Interrupt => {
            let mut stop = |p: Progress| {
                if p.time >= stop_at {
                    request_stop();
                }
            };
            let outcome = run_scene(&scene, &stopped, &mut stop).unwrap();
            clear_stop_request();
            assert_eq!(outcome.summary.status, RunStatus::Interrupted, "{name}");
            outcome.summary.simulated_time
        }
    };
    let rows_when_stopped = gauges(&stopped).rows.len();

    let outcome = restart_scene(&scene, &stopped, &mut |_| {}).unwrap();
    completed(&outcome.summary, name);
    let restarted = outcome.summary;
    let from = restarted.restarted_from.as_ref().expect("restarted_from");
    assert!(
        (from.time - stopped_at).abs() < 1e-9 && from.time >= checkpoint - 1e-9,
        "{name}: restarted from t = {} s",
        from.time
    );
    if how == Stop::Kill {
        // The killed run had written rows after the checkpoint, which the restart replaced.
        let rows_at_checkpoint = (checkpoint / scene.run.gauge_interval).round() as usize + 1;
        assert!(
            rows_when_stopped > rows_at_checkpoint,
            "{name}: killed with {rows_when_stopped} rows, the checkpoint has {rows_at_checkpoint}"
        );
    }

    if name.starts_with("dam-break") {
        // The front arrived before the checkpoint, and the gauge stays empty after it.
        let front = gauges(&whole).series("x_front");
        let last = front.last().expect("front values").0;
        assert!(last < checkpoint, "{name}: front reported up to {last} s");
    }
    let files = compared_files(&whole);
    assert_eq!(
        files,
        compared_files(&stopped),
        "{name}: the folders' files"
    );
    assert!(files.iter().any(|f| f.ends_with(".vtp")));
    for file in &files {
        let a = std::fs::read(whole.join(file)).unwrap();
        let b = std::fs::read(stopped.join(file)).unwrap();
        assert!(a == b, "{name}: {file} differs after the restart");
    }
    let same = |what: &str, a: serde_json::Value, b: serde_json::Value| {
        assert_eq!(a, b, "{name}: {what} of the summaries");
    };
    same("steps", json(&uninterrupted.steps), json(&restarted.steps));
    same(
        "rhs_evaluations",
        json(&uninterrupted.rhs_evaluations),
        json(&restarted.rhs_evaluations),
    );
    same(
        "time_step",
        json(&uninterrupted.time_step),
        json(&restarted.time_step),
    );
    same(
        "diagnostics",
        json(&uninterrupted.diagnostics),
        json(&restarted.diagnostics),
    );
    same(
        "mass_error",
        json(&uninterrupted.mass_error),
        json(&restarted.mass_error),
    );
    same(
        "warnings",
        json(&uninterrupted.warnings),
        json(&restarted.warnings),
    );
    same(
        "last checkpoint",
        json(&uninterrupted.checkpoints.as_ref().map(|c| c.last_step)),
        json(&restarted.checkpoints.as_ref().map(|c| c.last_step)),
    );
}

/// A summary field as a JSON value.
fn json<T: serde::Serialize>(value: &T) -> serde_json::Value {
    serde_json::to_value(value).unwrap()
}

#[test]
fn a_restarted_run_writes_the_files_of_the_uninterrupted_run_bit_for_bit() {
    let read = |file: &str| std::fs::read_to_string(scenes().join(file)).unwrap();
    let (dam_break_text, sloshing_text) = (read("dam_break.toml"), read("sloshing.toml"));
    let dam_break = |integrator: &str, extra: &[&str]| {
        let mut settings = vec![
            "resolution.spacing=0.01".to_string(),
            format!("integrator.type=\"{integrator}\""),
            "output.surface_times=[0.05, 0.1]".into(),
            // The surge front reaches this abscissa before the checkpoint: the gauge then
            // remembers that it arrived, and reports no more.
            "gauges.0.stop_at=0.155".into(),
        ];
        settings.extend(common_settings(0.12, 0.06));
        settings.extend(extra.iter().map(|s| s.to_string()));
        settings
    };
    // The paper's scheme: predictor-corrector, dynamic boundary particles.
    restart_matches_uninterrupted(
        "dam-break-pc",
        &dam_break_text,
        &dam_break("PredictorCorrector", &[]),
        0.06,
        0.08,
        Stop::Kill,
    );
    // Position Verlet, generalised walls, δ-SPH diffusion, shifting and the Shepard filter.
    restart_matches_uninterrupted(
        "dam-break-symplectic",
        &dam_break_text,
        &dam_break(
            "Symplectic",
            &[
                "wall.type=\"GeneralisedWall\"",
                "density_diffusion.type=\"Fourtakas\"",
                "density_diffusion.delta=0.1",
                "particle_shifting.type=\"Fickian\"",
                "density_filter.type=\"Shepard\"",
                "density_filter.interval=20",
            ],
        ),
        0.06,
        0.08,
        Stop::Kill,
    );
    // A run relaxed before t = 0 (`run.relaxation_time`): the restart builds without the
    // relaxation, since the checkpoint replaces the state.
    restart_matches_uninterrupted(
        "dam-break-relaxed",
        &dam_break_text,
        &dam_break("Symplectic", &["run.relaxation_time=0.01"]),
        0.06,
        0.08,
        Stop::Kill,
    );
    // Interrupted between two checkpoints, it keeps its state where it stopped.
    restart_matches_uninterrupted(
        "dam-break-symplectic-interrupted",
        &dam_break_text,
        &dam_break("Symplectic", &[]),
        0.06,
        0.08,
        Stop::Interrupt,
    );
    // The forced tank with moving walls and with fixed walls in the tank frame, the floor
    // probe sampled every 0.3 ms (the checkpoint falls between two samples).
    for (frame, integrator, wall) in [
        ("moving_walls", "PredictorCorrector", "GeneralisedWall"),
        ("tank_frame", "Symplectic", "ModifiedDynamicBoundary"),
    ] {
        let mut settings = vec![
            "resolution.spacing=0.01".to_string(),
            format!("tank.frame=\"{frame}\""),
            format!("integrator.type=\"{integrator}\""),
            format!("wall.type=\"{wall}\""),
            "gauges.6.sample_interval=0.0003".into(),
            "output.surface_times=[]".into(),
        ];
        settings.extend(common_settings(0.2, 0.1));
        restart_matches_uninterrupted(
            &format!("sloshing-{frame}"),
            &sloshing_text,
            &settings,
            0.1,
            0.14,
            Stop::Kill,
        );
    }
    // A 3D box shaken along x, moving walls, position Verlet.
    restart_matches_uninterrupted(
        "shaken-box-3d",
        SHAKEN_BOX_3D,
        &common_settings(0.06, 0.03),
        0.03,
        0.045,
        Stop::Kill,
    );
}

/// A 3D tank of still water shaken along x (moving walls), with a floor probe of its own
/// sampling interval.
const SHAKEN_BOX_3D: &str = r#"
name = "shaken_box_3d"
dimension = 3
[physics]
gravity = [0.0, 0.0, -9.81]
density = 1000.0
kinematic_viscosity = 1.0e-6
[resolution]
spacing = 0.01
[tank]
size = [0.1, 0.08, 0.1]
roof = true
frame = "moving_walls"
[tank.motion]
type = "SumOfSines"
axis = 0
start = 0.0
end = 1.0
terms = [{ amplitude = 0.005, frequency = 3.0 }]
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.08, 0.06]
[kernel]
type = "WendlandC2"
[eos]
type = "Tait"
[integrator]
type = "Symplectic"
[wall]
type = "GeneralisedWall"
[viscosity]
type = "Artificial"
alpha = 0.1
[density_diffusion]
type = "Fourtakas"
delta = 0.1
[run]
end_time = 0.06
[[gauges]]
type = "PressureProbe"
name = "p_floor"
position = [0.05, 0.04, 0.0]
sample_interval = 0.0003
[[gauges]]
type = "KineticEnergy"
name = "kinetic_energy"
"#;
