//! Running a scene into a run folder: the time loop with gauges, profiles and VTK output at
//! their times, the watchdogs' diagnosis on failure, and `summary.json`.
//!
//! [`run_scene`] builds the simulation of a scene and runs it; [`run_built`] runs one the
//! caller built (with extra passes attached, say) and gives it back. Both write the same run
//! folder and call a hook on the [`Summary`] before `summary.json` is written, so a caller
//! adds what it computes from `gauges.csv` (its `errors`) and the file is written once.
//!
//! With `run.checkpoint_interval` set, a run writes its whole state to `checkpoint.bin`
//! ([`crate::checkpoint`]) every that much simulated time; [`restart_scene`] and
//! [`restart_built`] continue the run of a folder from it, cutting its gauge files back to
//! the checkpoint, so that the folder at the end is the uninterrupted run's.

use crate::checkpoint::{self, CheckpointHeader, StateError, StateReader, StateWriter};
use crate::error::{Error, RunError};
use crate::gauges::{free_surface, Gauge, GaugeView};
use crate::output::{write_atomically, write_vtp, RunFolder, StreamedCsv};
use crate::parallel::with_busy_workers;
use crate::scene::Scene;
use crate::simulation::Simulation;
use crate::summary::{CheckpointSummary, RestartRecord, Summary};
use crate::vector::Vector;
use std::any::Any;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Progress callback arguments.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Simulated time, s.
    pub time: f64,
    /// End time, s.
    pub end_time: f64,
    /// Steps so far.
    pub step: u64,
    /// The last time step, s.
    pub dt: f64,
}

/// What a finished (or stopped) run reports.
#[derive(Debug)]
pub struct RunOutcome {
    /// The content of `summary.json`.
    pub summary: Summary,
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
    run_scene_with_summary_hook(scene, out, progress, &mut |_, _| {})
}

/// [`run_scene`], calling `complete_summary(summary, out)` once the run has ended (also when
/// it stopped), after `gauges.csv` is flushed and before `summary.json` is written.
pub fn run_scene_with_summary_hook(
    scene: &Scene,
    out: &Path,
    progress: &mut (dyn FnMut(Progress) + Send),
    complete_summary: &mut (dyn FnMut(&mut Summary, &Path) + Send),
) -> Result<RunOutcome, Error> {
    build_and_drive(scene, out, None, progress, complete_summary)
}

/// Continues the run in the folder `dir` from its checkpoint (`checkpoint.bin`, see
/// [`crate::checkpoint`]) to `scene.run.end_time`, writing on into the same folder: the gauge
/// files are cut back to the checkpoint and go on from there, so that at the end the folder
/// holds what the uninterrupted run writes (on one thread, bit for bit), and `summary.json`
/// names the checkpoint in `restarted_from`. `scene` must be the checkpoint's scene: it may
/// differ only in [`checkpoint::RESTART_SETTINGS`] (a later end time, say); the scene a
/// checkpoint holds is [`checkpoint::read_header`]'s. A folder without a checkpoint, a
/// damaged one, one of another format version or of another scene is an
/// [`Error::Checkpoint`] that says which, before anything is computed.
pub fn restart_scene(
    scene: &Scene,
    dir: &Path,
    progress: &mut (dyn FnMut(Progress) + Send),
) -> Result<RunOutcome, Error> {
    restart_scene_with_summary_hook(scene, dir, progress, &mut |_, _| {})
}

/// [`restart_scene`] with the summary hook of [`run_scene_with_summary_hook`].
pub fn restart_scene_with_summary_hook(
    scene: &Scene,
    dir: &Path,
    progress: &mut (dyn FnMut(Progress) + Send),
    complete_summary: &mut (dyn FnMut(&mut Summary, &Path) + Send),
) -> Result<RunOutcome, Error> {
    let resume = Resume::load(scene, dir)?;
    build_and_drive(scene, dir, Some(&resume), progress, complete_summary)
}

/// Continues the run in `dir` from its checkpoint, as [`restart_scene`] does, with a
/// simulation the caller built from `scene` as for [`run_built`] (the same extra passes: the
/// checkpoint overwrites its state, not its plugins).
pub fn restart_built<V: Vector>(
    scene: &Scene,
    sim: Simulation<V>,
    dir: &Path,
    progress: &mut (dyn FnMut(Progress) + Send),
    complete_summary: &mut (dyn FnMut(&mut Summary, &Path) + Send),
) -> Result<(RunOutcome, Simulation<V>), Error> {
    let resume = Resume::load(scene, dir)?;
    with_run_threads(scene, dir, |threads| {
        let context = RunContext {
            scene,
            out: dir,
            threads,
            build_time: Duration::ZERO,
        };
        drive(&context, sim, Some(&resume), progress, complete_summary)
    })
}

/// Builds the simulation of `scene` and drives it into `out`, afresh or from `resume`.
fn build_and_drive(
    scene: &Scene,
    out: &Path,
    resume: Option<&Resume>,
    progress: &mut (dyn FnMut(Progress) + Send),
    complete_summary: &mut (dyn FnMut(&mut Summary, &Path) + Send),
) -> Result<RunOutcome, Error> {
    with_run_threads(scene, out, |threads| {
        let build_start = Instant::now();
        let run = |build_time| RunContext {
            scene,
            out,
            threads,
            build_time,
        };
        // A restart's checkpoint replaces the state: no relaxation before it.
        if scene.dimension == 2 {
            let sim = match resume {
                Some(_) => scene.build_2d_for_restart()?,
                None => scene.build_2d()?,
            };
            let context = run(build_start.elapsed());
            drive(&context, sim, resume, progress, complete_summary).map(|(outcome, _)| outcome)
        } else {
            let sim = match resume {
                Some(_) => scene.build_3d_for_restart()?,
                None => scene.build_3d()?,
            };
            let context = run(build_start.elapsed());
            drive(&context, sim, resume, progress, complete_summary).map(|(outcome, _)| outcome)
        }
    })
}

/// Runs a simulation built by the caller from `scene` (for example with extra pair passes
/// attached) exactly as [`run_scene_with_summary_hook`] runs the one it builds: the same
/// worker threads, the gauges of `scene.gauges`, the same run folder. Gives the simulation
/// back at its end (or where it stopped); `build_time_s` of the summary is 0.
pub fn run_built<V: Vector>(
    scene: &Scene,
    sim: Simulation<V>,
    out: &Path,
    progress: &mut (dyn FnMut(Progress) + Send),
    complete_summary: &mut (dyn FnMut(&mut Summary, &Path) + Send),
) -> Result<(RunOutcome, Simulation<V>), Error> {
    with_run_threads(scene, out, |threads| {
        let context = RunContext {
            scene,
            out,
            threads,
            build_time: Duration::ZERO,
        };
        drive(&context, sim, None, progress, complete_summary)
    })
}

/// Runs `work` on a pool of `run.threads` workers (all cores by default), busy between
/// parallel sections when `run.busy_workers` is set.
fn with_run_threads<R: Send>(
    scene: &Scene,
    out: &Path,
    work: impl FnOnce(usize) -> Result<R, Error> + Send,
) -> Result<R, Error> {
    let threads = scene.run.threads.unwrap_or_else(rayon::current_num_threads);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::io(out, e))?;
    pool.install(|| with_busy_workers(scene.run.busy_workers, || work(threads)))
}

/// What a run is of, where it writes, and what it records beside the simulation's state.
pub(crate) struct RunContext<'a> {
    pub(crate) scene: &'a Scene,
    pub(crate) out: &'a Path,
    pub(crate) threads: usize,
    pub(crate) build_time: Duration,
}

/// What a gauge may read of a simulation of `scene` at its current time; `kernel` is the
/// interaction pass's kernel W(r).
pub fn gauge_view<'a, V: Vector>(
    scene: &'a Scene,
    sim: &'a Simulation<V>,
    kernel: &'a dyn Fn(f64) -> f64,
) -> GaugeView<'a, V> {
    let system = &sim.system;
    GaugeView {
        time: sim.time,
        particles: &system.particles,
        grid: &system.grid,
        spacing: system.parameters.physical.spacing,
        support_radius: system.force.support_radius(),
        kernel,
        tank_size: V::from_slice(&scene.tank.size),
        tank_roof: scene.tank.roof,
        tank_displacement: match system.frame {
            crate::simulation::MotionFrame::MovingWalls => system.tank_displacement(sim.time),
            crate::simulation::MotionFrame::TankFrame => V::ZERO,
        },
        reference_density: system.parameters.physical.density,
        gravity: V::from_slice(&system.parameters.physical.gravity),
        obstacles: &scene.obstacles,
        background_pressure: scene.background_pressure(),
    }
}

/// The gauges of `scene.gauges` in the simulation's dimension.
fn build_gauges<V: Vector>(scene: &Scene) -> Vec<Box<dyn Gauge<V>>> {
    let built: Box<dyn Any> = if V::DIM == 2 {
        Box::new(
            scene
                .gauges
                .iter()
                .map(|g| g.build_2d())
                .collect::<Vec<_>>(),
        )
    } else {
        Box::new(
            scene
                .gauges
                .iter()
                .map(|g| g.build_3d())
                .collect::<Vec<_>>(),
        )
    };
    *built
        .downcast::<Vec<Box<dyn Gauge<V>>>>()
        .expect("simulations are in DVec2 or DVec3")
}

/// Set when the process is asked to stop (see [`request_stop`]).
static STOP_REQUESTED: AtomicBool = AtomicBool::new(false);

/// Asks every run of the process to stop at its next step (for a SIGINT or SIGTERM handler):
/// the run writes the gauges so far and its `summary.json` with the status "interrupted".
pub fn request_stop() {
    STOP_REQUESTED.store(true, Ordering::SeqCst);
}

/// Withdraws a [`request_stop`], so that the next run of the process runs (a series that
/// stops runs on purpose, such as the fuzz harness, starts each one afresh).
pub fn clear_stop_request() {
    STOP_REQUESTED.store(false, Ordering::SeqCst);
}

/// Whether [`request_stop`] was called.
pub fn stop_requested() -> bool {
    STOP_REQUESTED.load(Ordering::SeqCst)
}

/// Wall time between two flushes of `gauges.csv`, so that a killed run keeps its gauges to
/// within about this much of where it stopped.
const GAUGE_FLUSH_INTERVAL: Duration = Duration::from_secs(1);

/// Diagnostics sampled at gauge times.
#[derive(Default)]
pub(crate) struct Diagnostics {
    pub(crate) max_density_variation: f64,
    /// (t, the bulk |ρ/ρ0 − 1| of [`bulk_variation`]) at every gauge sample, in time order.
    pub(crate) density_variation_samples: Vec<(f64, f64)>,
    /// Every fluid particle's |ρ/ρ0 − 1| of the current sample (a buffer kept between
    /// samples).
    variations: Vec<f64>,
    pub(crate) max_outside_tank: usize,
    /// The deepest a fluid particle went past a tank wall's face, at a gauge sample.
    pub(crate) deepest_wall_penetration: Option<WallPenetration>,
    pub(crate) initial_mass: f64,
    pub(crate) final_mass: f64,
    initial_energy: Option<f64>,
    energy_scale: f64,
    pub(crate) energy_drift: f64,
    pub(crate) max_energy_growth: f64,
}

impl Diagnostics {
    fn save_state(&self, w: &mut StateWriter) {
        w.tag(b"DIAG");
        w.f64(self.max_density_variation);
        let (times, values): (Vec<f64>, Vec<f64>) =
            self.density_variation_samples.iter().copied().unzip();
        w.f64s(&times);
        w.f64s(&values);
        w.usize(self.max_outside_tank);
        match &self.deepest_wall_penetration {
            None => w.bool(false),
            Some(d) => {
                w.bool(true);
                w.f64(d.time);
                w.usize(d.particle);
                w.f64s(&d.position);
                w.usize(d.axis);
                w.f64(d.depth);
                w.f64(d.depth_over_spacing);
            }
        }
        w.f64(self.initial_mass);
        w.f64(self.final_mass);
        w.option_f64(self.initial_energy);
        w.f64(self.energy_scale);
        w.f64(self.energy_drift);
        w.f64(self.max_energy_growth);
    }

    fn restore_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        r.tag(b"DIAG")?;
        self.max_density_variation = r.f64()?;
        let (times, values) = (r.f64s()?, r.f64s()?);
        if times.len() != values.len() {
            return Err(StateError::new(
                "the density-variation samples have more times than values or fewer",
            ));
        }
        self.density_variation_samples = times.into_iter().zip(values).collect();
        self.max_outside_tank = r.usize()?;
        self.deepest_wall_penetration = if r.bool()? {
            Some(WallPenetration {
                time: r.f64()?,
                particle: r.usize()?,
                position: r.f64s()?,
                axis: r.usize()?,
                depth: r.f64()?,
                depth_over_spacing: r.f64()?,
            })
        } else {
            None
        };
        self.initial_mass = r.f64()?;
        self.final_mass = r.f64()?;
        self.initial_energy = r.option_f64()?;
        self.energy_scale = r.f64()?;
        self.energy_drift = r.f64()?;
        self.max_energy_growth = r.f64()?;
        Ok(())
    }

    /// The largest bulk density variation that the flow holds at every gauge sample of some
    /// interval of length `window`: the largest, over the samples, of the smallest variation
    /// in the `window` that follows it (the smallest of the whole run when it is shorter). An
    /// impact peak shorter than `window` does not count.
    pub(crate) fn sustained_density_variation(&self, window: f64) -> f64 {
        let samples = &self.density_variation_samples;
        let Some(&(last_time, _)) = samples.last() else {
            return 0.0;
        };
        let smallest_from = |start: usize| {
            let end_time = samples[start].0 + window;
            samples[start..]
                .iter()
                .take_while(|(t, _)| *t <= end_time)
                .map(|&(_, v)| v)
                .fold(f64::INFINITY, f64::min)
        };
        if samples[0].0 + window > last_time {
            return smallest_from(0);
        }
        (0..samples.len())
            .take_while(|&i| samples[i].0 + window <= last_time)
            .map(smallest_from)
            .fold(0.0, f64::max)
    }
}

/// The |ρ/ρ0 − 1| that all but [`OUTLIER_SHARE`] of the fluid particles stay below (0 with no
/// fluid): the flow's compression, without the few particles squeezed at a wall or an impact.
fn bulk_variation(variations: &mut [f64]) -> f64 {
    if variations.is_empty() {
        return 0.0;
    }
    let rank = ((1.0 - OUTLIER_SHARE) * (variations.len() - 1) as f64).round() as usize;
    *variations.select_nth_unstable_by(rank, f64::total_cmp).1
}

/// Where and when a fluid particle went deepest past a tank wall's face (tank frame).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WallPenetration {
    /// Simulated time of the gauge sample, s.
    pub time: f64,
    /// The particle's id (its index in the initial fluid).
    pub particle: usize,
    /// Its position in the tank frame, m.
    pub position: Vec<f64>,
    /// The axis of the wall it went past (0 = x, the last = vertical).
    pub axis: usize,
    /// How far past the wall's face, m.
    pub depth: f64,
    /// The same in particle spacings (more than 0.5 counts the particle outside the tank).
    pub depth_over_spacing: f64,
}

/// Share of the fluid particles left out of a sample's density variation.
pub const OUTLIER_SHARE: f64 = 0.01;

fn sample_diagnostics<V: Vector>(
    view: &GaugeView<V>,
    wall_energy: f64,
    diagnostics: &mut Diagnostics,
) {
    let p = view.particles;
    let rho0 = view.reference_density;
    let size = view.tank_size;
    let mut variation: f64 = 0.0;
    let mut variations = std::mem::take(&mut diagnostics.variations);
    variations.clear();
    let mut outside = 0;
    let slack = 0.5 * view.spacing;
    // Mechanical energy Σ ½ m v² − m g·x (laboratory frame) and mass, in the same pass, plus
    // the potential energy of the wall model's forces (repulsive walls).
    let mut energy = wall_energy;
    let mut mass = 0.0;
    for i in 0..p.fluid_count {
        // The weakly-compressible check is the water's: the air of a two-phase scene is a
        // gas, whose density may vary (a trapped pocket is compressed).
        if !p.is_air(i) {
            let v = (p.density[i] / rho0 - 1.0).abs();
            variation = variation.max(v);
            variations.push(v);
        }
        let x = view.tank_position(i);
        // Above an open top there is no wall to be inside of: a jet that rises over a side
        // wall's top edge is spray (taken out once it passes the wall's outer face), not a
        // leak.
        let above_open_top = !view.tank_roof && x.vertical() > size.vertical();
        if !above_open_top {
            // How far past the nearest wall face the particle is (≤ 0 inside the tank).
            let (depth, axis) = (0..V::DIM)
                .map(|a| {
                    let c = x.component(a);
                    let top_open = a == V::DIM - 1 && !view.tank_roof;
                    let past_far_face = if top_open {
                        f64::NEG_INFINITY
                    } else {
                        c - size.component(a)
                    };
                    ((-c).max(past_far_face), a)
                })
                .fold(
                    (f64::NEG_INFINITY, 0),
                    |best, d| if d.0 > best.0 { d } else { best },
                );
            if depth > slack {
                outside += 1;
            }
            let deeper = diagnostics
                .deepest_wall_penetration
                .as_ref()
                .is_none_or(|d| depth > d.depth);
            if depth > 0.0 && deeper {
                diagnostics.deepest_wall_penetration = Some(WallPenetration {
                    time: view.time,
                    particle: p.id.get(i).map_or(i, |&id| id as usize),
                    position: (0..V::DIM).map(|a| x.component(a)).collect(),
                    axis,
                    depth,
                    depth_over_spacing: depth / view.spacing,
                });
            }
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
    diagnostics
        .density_variation_samples
        .push((view.time, bulk_variation(&mut variations)));
    diagnostics.variations = variations;
    diagnostics.max_outside_tank = diagnostics.max_outside_tank.max(outside);
    diagnostics.final_mass = mass;
}

/// The output times of a run: gauge rows every `run.gauge_interval`, VTK frames every
/// `output.vtk_interval` (none when 0) and the listed free-surface times, each counted by the
/// outputs written so far.
struct OutputSchedule {
    end: f64,
    eps: f64,
    gauge_interval: f64,
    vtk_interval: f64,
    surface_times: Vec<f64>,
    gauges_written: u64,
    vtk_written: u64,
    surfaces_written: usize,
}

impl OutputSchedule {
    fn new(scene: &Scene) -> Self {
        let end = scene.run.end_time;
        let mut surface_times: Vec<f64> = scene
            .output
            .surface_times
            .iter()
            .copied()
            .filter(|&t| t <= end)
            .collect();
        surface_times.sort_by(f64::total_cmp);
        Self {
            end,
            eps: 1e-9 * end.max(1.0),
            gauge_interval: scene.run.gauge_interval,
            vtk_interval: scene.output.vtk_interval,
            surface_times,
            gauges_written: 0,
            vtk_written: 0,
            surfaces_written: 0,
        }
    }

    fn save_state(&self, w: &mut StateWriter) {
        w.tag(b"SCHD");
        w.u64(self.gauges_written);
        w.u64(self.vtk_written);
        w.usize(self.surfaces_written);
    }

    fn restore_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        r.tag(b"SCHD")?;
        self.gauges_written = r.u64()?;
        self.vtk_written = r.u64()?;
        self.surfaces_written = r.usize()?;
        if self.surfaces_written > self.surface_times.len() {
            return Err(StateError::new(format!(
                "{} free surfaces written, but the scene asks for {} before run.end_time",
                self.surfaces_written,
                self.surface_times.len()
            )));
        }
        Ok(())
    }

    /// The free-surface times written so far.
    fn surfaces_done(&self) -> &[f64] {
        &self.surface_times[..self.surfaces_written]
    }

    fn gauge_row_due(&self, time: f64) -> bool {
        time >= self.gauges_written as f64 * self.gauge_interval - self.eps
    }

    /// The next free-surface time, if it has come.
    fn surface_due(&self, time: f64) -> Option<f64> {
        let next = *self.surface_times.get(self.surfaces_written)?;
        (time >= next - self.eps).then_some(next)
    }

    fn vtk_due(&self, time: f64) -> bool {
        self.vtk_interval > 0.0 && time >= self.vtk_written as f64 * self.vtk_interval - self.eps
    }

    fn at_end(&self, time: f64) -> bool {
        time >= self.end - self.eps
    }

    /// The time of the next gauge row.
    fn next_gauge_time(&self) -> f64 {
        self.gauges_written as f64 * self.gauge_interval
    }

    /// The time the simulation may advance to before the next output that is landed on:
    /// VTK frames, free surfaces and the end. Gauge rows are not landed on: a step that
    /// passes a row's time has the gauges read before and after it, and the row is
    /// interpolated linearly in time between the two ([`DueOutputs::write`]). Landing on
    /// every row cost one extra step per row, most of them tiny (down to 1e-7 s).
    fn next_stop(&self) -> f64 {
        let mut limit = self.end;
        if self.vtk_interval > 0.0 {
            limit = limit.min(self.vtk_written as f64 * self.vtk_interval);
        }
        if let Some(&t) = self.surface_times.get(self.surfaces_written) {
            limit = limit.min(t);
        }
        limit
    }
}

/// The time loop: outputs at their times, advancing between them, until the end time or a
/// failure; then the run folder's last files. Starts afresh, or from the checkpoint `resume`
/// (whose state replaces the simulation's). Gives the simulation back.
fn drive<V: Vector>(
    context: &RunContext,
    mut sim: Simulation<V>,
    resume: Option<&Resume>,
    progress: &mut (dyn FnMut(Progress) + Send),
    complete_summary: &mut (dyn FnMut(&mut Summary, &Path) + Send),
) -> Result<(RunOutcome, Simulation<V>), Error> {
    let scene = context.scene;
    let mut run = match resume {
        None => RunState::fresh(scene, context.out, &sim)?,
        Some(resume) => RunState::resume(scene, context.out, &mut sim, resume)?,
    };
    let mut checkpoints = Checkpointing::new(scene, run.schedule.eps, sim.time)?;
    let wall_before = Duration::from_secs_f64(resume.map_or(0.0, |r| r.header.wall_time));
    // A tank that does not move (or moves by zero) injects no energy.
    let forced = scene
        .tank
        .motion
        .as_ref()
        .is_some_and(|m| crate::scene::motion_reach(&**m, run.schedule.end) > 0.0);
    let started = Instant::now();
    let mut last_flush = started;
    // The gauges' readings before the last step, when it passed a gauge row's time.
    let mut before_step: Option<(f64, Vec<Option<f64>>)> = None;
    let failure = loop {
        let output_start = Instant::now();
        let mut outputs = DueOutputs {
            scene,
            folder: &mut run.folder,
            schedule: &mut run.schedule,
            gauges: &mut run.gauges,
            diagnostics: &mut run.diagnostics,
        };
        let energy_failure = outputs.write(&sim, before_step.take(), forced)?;
        if energy_failure.is_some() {
            sim.stage_times.output += output_start.elapsed();
            break energy_failure;
        }
        if checkpoints.due(sim.time) {
            checkpoints.write(&mut run, &sim, wall_before + started.elapsed())?;
        }
        sim.stage_times.output += output_start.elapsed();
        if run.schedule.at_end(sim.time) {
            break None;
        }
        if last_flush.elapsed() >= GAUGE_FLUSH_INTERVAL {
            run.flush()?;
            last_flush = Instant::now();
        }
        if stop_requested() {
            let mut interrupted = RunError::interrupted(sim.step, sim.time);
            // A checkpointing run keeps the state it stopped in: a restart goes on from here.
            if checkpoints.interval > 0.0 && checkpoints.last.is_none_or(|l| l.1 != sim.step) {
                checkpoints.write(&mut run, &sim, wall_before + started.elapsed())?;
            }
            if checkpoints.interval > 0.0 {
                interrupted.reason.push_str(&format!(
                    "; {} holds its state, from which `ressac run --restart` continues it",
                    checkpoint::FILE_NAME
                ));
            }
            break Some(interrupted);
        }
        let time_before = sim.time;
        let stop = run.schedule.next_stop().min(checkpoints.next_time());
        // A step that will pass the next gauge row's time: the gauges are read now, and the
        // row is interpolated after the step.
        before_step = (run.schedule.next_gauge_time() < sim.next_step_end(stop) - run.schedule.eps)
            .then(|| (sim.time, measure_gauges(scene, &sim, &mut run.gauges)));
        let dt = match sim.advance(stop) {
            Ok(dt) => dt,
            Err(e) => break Some(e),
        };
        if let Some(stall) =
            progress_check(&sim, time_before, dt, run.schedule.end, started.elapsed())
        {
            break Some(stall);
        }
        run.sampled.sample(&mut run.gauges, scene, &sim)?;
        progress(Progress {
            time: sim.time,
            end_time: run.schedule.end,
            step: sim.step,
            dt,
        });
    };
    let wall_time = wall_before + started.elapsed();
    run.flush()?;
    if let Some(error) = &failure {
        dump_neighbourhood(&sim, error, run.folder.dir())?;
    }
    let mut summary = Summary::of_run(context, &sim, &run.diagnostics, wall_time, failure.as_ref());
    summary.restarted_from = resume.map(Resume::record);
    summary.checkpoints = checkpoints.summary();
    complete_summary(&mut summary, run.folder.dir());
    run.folder.summary(&summary)?;
    Ok((RunOutcome { summary, failure }, sim))
}

/// What a run keeps beside the simulation: its folder's files, output schedule, gauges and
/// diagnostics (all of it in a checkpoint).
struct RunState<V: Vector> {
    folder: RunFolder,
    sampled: SampledGauges,
    schedule: OutputSchedule,
    diagnostics: Diagnostics,
    gauges: Vec<Box<dyn Gauge<V>>>,
    /// The gauges' columns, in the scene's order.
    columns: Vec<String>,
}

/// The gauges' columns of `scene`.
fn gauge_columns(scene: &Scene) -> Vec<String> {
    scene
        .gauges
        .iter()
        .map(|g| g.column().to_string())
        .collect()
}

impl<V: Vector> RunState<V> {
    /// A new run in `out` (its earlier run's files deleted), with the sampled gauges' first
    /// sample of the initial state.
    fn fresh(scene: &Scene, out: &Path, sim: &Simulation<V>) -> Result<Self, Error> {
        let mut gauges = build_gauges::<V>(scene);
        let columns = gauge_columns(scene);
        let folder = RunFolder::create(out, &columns)?;
        let mut sampled = SampledGauges::open(&gauges, &columns, folder.dir())?;
        sampled.sample(&mut gauges, scene, sim)?;
        Ok(Self {
            folder,
            sampled,
            schedule: OutputSchedule::new(scene),
            diagnostics: Diagnostics::default(),
            gauges,
            columns,
        })
    }

    /// The run of `out` at its checkpoint `resume`: the simulation's state and the run's are
    /// read whole first, and only then are the folder's files cut back to the checkpoint.
    fn resume(
        scene: &Scene,
        out: &Path,
        sim: &mut Simulation<V>,
        resume: &Resume,
    ) -> Result<Self, Error> {
        let mut gauges = build_gauges::<V>(scene);
        let columns = gauge_columns(scene);
        let mut schedule = OutputSchedule::new(scene);
        let mut diagnostics = Diagnostics::default();
        let mut r = StateReader::new(&resume.payload[resume.body..]);
        let (gauges_length, vtk_entries, sampled) = (|| {
            sim.restore_state(&mut r)?;
            schedule.restore_state(&mut r)?;
            r.tag(b"FOLD")?;
            let gauges_length = r.u64()?;
            let frames = r.usize()?;
            let mut vtk_entries = Vec::with_capacity(frames.min(r.remaining()));
            for _ in 0..frames {
                vtk_entries.push((r.f64()?, r.str()?));
            }
            if vtk_entries.len() as u64 != schedule.vtk_written {
                return Err(StateError::new(format!(
                    "{} VTK frames listed, {} written",
                    vtk_entries.len(),
                    schedule.vtk_written
                )));
            }
            diagnostics.restore_state(&mut r)?;
            r.tag(b"GAUG")?;
            let count = r.usize()?;
            if count != gauges.len() {
                return Err(StateError::new(format!(
                    "{count} gauges, where the scene has {}",
                    gauges.len()
                )));
            }
            for (gauge, column) in gauges.iter_mut().zip(&columns) {
                let saved = r.str()?;
                if saved != *column {
                    return Err(StateError::new(format!(
                        "gauge {saved:?} where the scene has {column:?}"
                    )));
                }
                let mut state = StateReader::new(r.bytes()?);
                gauge
                    .restore_state(&mut state)
                    .map_err(|e| StateError::new(format!("gauge {column:?}: {e}")))?;
                state.finish(&format!("state of gauge {column:?}"))?;
            }
            let sampled = SampledGauges::read_state(&gauges, &mut r)?;
            r.tag(b"END.")?;
            r.finish("checkpoint")?;
            Ok((gauges_length, vtk_entries, sampled))
        })()
        .map_err(|e| resume.error(e))?;
        // Every gauge file must be there, at least as long as at the checkpoint, before any
        // file is changed.
        StreamedCsv::check_resumable(&out.join("gauges.csv"), gauges_length)?;
        for state in &sampled {
            let path = out.join(format!("gauge_{}.csv", columns[state.index]));
            StreamedCsv::check_resumable(&path, state.length)?;
        }
        let folder = RunFolder::resume(out, gauges_length, vtk_entries, schedule.surfaces_done())?;
        let sampled = SampledGauges::reopen(sampled, &columns, folder.dir())?;
        Ok(Self {
            folder,
            sampled,
            schedule,
            diagnostics,
            gauges,
            columns,
        })
    }

    /// Writes the gauge rows waiting.
    fn flush(&mut self) -> Result<(), Error> {
        self.folder.flush()?;
        self.sampled.flush()
    }

    /// Writes the run's state (after [`RunState::flush`], so that the files' lengths are the
    /// lengths on disk), in the order [`RunState::resume`] reads it.
    fn save_state(&self, w: &mut StateWriter) {
        self.schedule.save_state(w);
        w.tag(b"FOLD");
        w.u64(self.folder.gauges_length());
        let frames = self.folder.vtk_entries();
        w.usize(frames.len());
        for (t, name) in frames {
            w.f64(*t);
            w.str(name);
        }
        self.diagnostics.save_state(w);
        w.tag(b"GAUG");
        w.usize(self.gauges.len());
        for (gauge, column) in self.gauges.iter().zip(&self.columns) {
            w.str(column);
            let mut state = StateWriter::new();
            gauge.save_state(&mut state);
            w.bytes(&state.into_bytes());
        }
        self.sampled.save_state(w);
        w.tag(b"END.");
    }
}

/// A checkpoint read for a restart and checked against the scene it continues.
struct Resume {
    path: PathBuf,
    header: CheckpointHeader,
    payload: Vec<u8>,
    /// Where the simulation's state starts in the payload.
    body: usize,
}

impl Resume {
    /// Reads the checkpoint of `dir` and checks that `scene` continues it: the same
    /// dimension, the same scene but for [`checkpoint::RESTART_SETTINGS`], an end time not
    /// before the checkpoint's time.
    fn load(scene: &Scene, dir: &Path) -> Result<Self, Error> {
        let (path, payload) = checkpoint::read_file(dir)?;
        let mut r = StateReader::new(&payload);
        let header = CheckpointHeader::read(&mut r).map_err(|e| checkpoint::error(&path, e))?;
        let body = payload.len() - r.remaining();
        let fail = |reason: String| Err(checkpoint::error(&path, reason));
        if header.dimension != scene.dimension {
            return fail(format!(
                "a {}D run's, and the scene is {}D",
                header.dimension, scene.dimension
            ));
        }
        let text = toml::to_string(scene)
            .map_err(|e| checkpoint::error(&path, format!("the scene does not serialise: {e}")))?;
        if let Some(difference) = checkpoint::scene_difference(&header.scene, &text) {
            return fail(format!(
                "of another scene: {difference} (a restart may change only {})",
                checkpoint::RESTART_SETTINGS.join(", ")
            ));
        }
        if scene.run.end_time < header.time * (1.0 - 1e-12) {
            return fail(format!(
                "run.end_time = {} s is before the checkpoint's time, {} s",
                scene.run.end_time, header.time
            ));
        }
        Ok(Self {
            path,
            header,
            payload,
            body,
        })
    }

    fn error(&self, reason: impl std::fmt::Display) -> Error {
        checkpoint::error(&self.path, reason)
    }

    fn record(&self) -> RestartRecord {
        RestartRecord {
            checkpoint: self
                .path
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
            time: self.header.time,
            step: self.header.step,
            format_version: checkpoint::FORMAT_VERSION,
            wall_time_before_s: self.header.wall_time,
        }
    }
}

/// When a run writes its checkpoints (at the first output time on or after each multiple of
/// `run.checkpoint_interval`, and when it is asked to stop: the steps are not cut for them,
/// so checkpoints change nothing of the run), and what they cost.
struct Checkpointing {
    interval: f64,
    eps: f64,
    /// Multiples of the interval passed; the next checkpoint is due at the one after.
    passed: u64,
    /// The scene as run, which each checkpoint holds (TOML).
    scene: String,
    written: u64,
    last: Option<(f64, u64, u64, Duration)>,
    write_time: Duration,
    particles: usize,
}

impl Checkpointing {
    /// The checkpoints of a run of `scene` at `time` (0, or a restart's time).
    fn new(scene: &Scene, eps: f64, time: f64) -> Result<Self, Error> {
        let interval = scene.run.checkpoint_interval;
        let text = if interval > 0.0 {
            toml::to_string(scene).map_err(|e| Error::Checkpoint {
                path: checkpoint::FILE_NAME.into(),
                reason: format!("the scene does not serialise, so no checkpoint can hold it: {e}"),
            })?
        } else {
            String::new()
        };
        Ok(Self {
            interval,
            eps,
            passed: Self::passed(interval, eps, time),
            scene: text,
            written: 0,
            last: None,
            write_time: Duration::ZERO,
            particles: 0,
        })
    }

    fn passed(interval: f64, eps: f64, time: f64) -> u64 {
        if interval > 0.0 {
            ((time + eps) / interval).floor() as u64
        } else {
            0
        }
    }

    fn due(&self, time: f64) -> bool {
        self.interval > 0.0 && time >= self.next_time() - self.eps
    }

    /// The next checkpoint's time (infinite without an interval): the steps land on it, so
    /// a checkpoint holds the state at a multiple of the interval.
    fn next_time(&self) -> f64 {
        if self.interval > 0.0 {
            (self.passed + 1) as f64 * self.interval
        } else {
            f64::INFINITY
        }
    }

    /// Writes `checkpoint.bin` of the run's current state through a temporary file, after
    /// flushing the gauge files (the checkpoint records their lengths).
    fn write<V: Vector>(
        &mut self,
        run: &mut RunState<V>,
        sim: &Simulation<V>,
        wall_time: Duration,
    ) -> Result<(), Error> {
        let started = Instant::now();
        run.flush()?;
        let mut w = StateWriter::new();
        CheckpointHeader {
            dimension: V::DIM,
            time: sim.time,
            step: sim.step,
            wall_time: wall_time.as_secs_f64(),
            scene: self.scene.clone(),
        }
        .write(&mut w);
        sim.save_state(&mut w);
        run.save_state(&mut w);
        let bytes = checkpoint::file_bytes(&w.into_bytes());
        write_atomically(&run.folder.dir().join(checkpoint::FILE_NAME), &bytes)?;
        let took = started.elapsed();
        self.passed = Self::passed(self.interval, self.eps, sim.time);
        self.written += 1;
        self.write_time += took;
        self.particles = sim.system.particles.len();
        self.last = Some((sim.time, sim.step, bytes.len() as u64, took));
        Ok(())
    }

    /// The summary's record of the checkpoints written (none without an interval).
    fn summary(&self) -> Option<CheckpointSummary> {
        (self.interval > 0.0).then(|| CheckpointSummary {
            file: checkpoint::FILE_NAME.into(),
            interval: self.interval,
            written: self.written,
            last_time: self.last.map(|l| l.0),
            last_step: self.last.map(|l| l.1),
            bytes: self.last.map_or(0, |l| l.2),
            bytes_per_particle: self
                .last
                .map_or(0.0, |l| l.2 as f64 / self.particles.max(1) as f64),
            write_time_s: self.write_time.as_secs_f64(),
            last_write_time_s: self.last.map_or(0.0, |l| l.3.as_secs_f64()),
        })
    }
}

/// Wall time after which [`progress_check`] judges a run's pace.
const PACE_GRACE: Duration = Duration::from_secs(60);

/// Longest projected wall time of a run, s: 30 days.
const LONGEST_PROJECTED_WALL_TIME: f64 = 30.0 * 86_400.0;

/// The progress check: a step that leaves the time where it was (dt below the resolution of
/// t) can never reach the end, and a run whose pace, after [`PACE_GRACE`], projects more than
/// [`LONGEST_PROJECTED_WALL_TIME`] in all is stopped with the pace it keeps.
fn progress_check<V: Vector>(
    sim: &Simulation<V>,
    time_before: f64,
    dt: f64,
    end: f64,
    elapsed: Duration,
) -> Option<RunError> {
    let stall = |reason: String| RunError {
        step: sim.step,
        time: sim.time,
        particle: "-".into(),
        quantity: "progress".into(),
        reason,
    };
    if sim.time <= time_before {
        return Some(stall(format!(
            "the step did not advance the time (dt = {:.3e} s is below the resolution of t = {} s): the run cannot reach run.end_time",
            dt, sim.time
        )));
    }
    let wall = elapsed.as_secs_f64();
    if elapsed >= PACE_GRACE && sim.time > 0.0 {
        let projected = wall * end / sim.time;
        if projected > LONGEST_PROJECTED_WALL_TIME {
            return Some(stall(format!(
                "at its pace ({:.3e} simulated s per wall-clock s, dt = {:.3e} s) the run would take {:.0} days to reach run.end_time = {end} s; shorten it or coarsen the spacing",
                sim.time / wall,
                dt,
                projected / 86_400.0
            )));
        }
    }
    None
}

/// The gauges with a sampling interval of their own ([`Gauge::sample_interval`]): each
/// measured after every step and written to `gauge_<column>.csv` at every multiple of its
/// interval, linear in time between the steps around it.
struct SampledGauges {
    gauges: Vec<SampledGauge>,
}

/// A sampled gauge's state in a checkpoint.
struct SampledState {
    index: usize,
    interval: f64,
    next: u64,
    length: u64,
    previous: Option<(f64, Option<f64>)>,
}

struct SampledGauge {
    index: usize,
    interval: f64,
    /// The next multiple of the interval to write.
    next: u64,
    /// The previous step's time and value.
    previous: Option<(f64, Option<f64>)>,
    file: StreamedCsv,
}

impl SampledGauges {
    fn open<V: Vector>(
        gauges: &[Box<dyn Gauge<V>>],
        columns: &[String],
        dir: &Path,
    ) -> Result<Self, Error> {
        let mut sampled = Vec::new();
        for (index, gauge) in gauges.iter().enumerate() {
            let Some(interval) = gauge.sample_interval() else {
                continue;
            };
            let path = dir.join(format!("gauge_{}.csv", columns[index]));
            let file = StreamedCsv::create(&path, ["t", columns[index].as_str()])?;
            sampled.push(SampledGauge {
                index,
                interval,
                next: 0,
                previous: None,
                file,
            });
        }
        Ok(Self { gauges: sampled })
    }

    /// Reads the sampling state that [`SampledGauges::save_state`] wrote, checked against
    /// the scene's gauges: each sampled gauge's index, interval, next multiple, previous step
    /// and file length.
    fn read_state<V: Vector>(
        gauges: &[Box<dyn Gauge<V>>],
        r: &mut StateReader,
    ) -> Result<Vec<SampledState>, StateError> {
        r.tag(b"SMPL")?;
        let count = r.usize()?;
        let expected: Vec<(usize, f64)> = gauges
            .iter()
            .enumerate()
            .filter_map(|(i, g)| g.sample_interval().map(|interval| (i, interval)))
            .collect();
        if count != expected.len() {
            return Err(StateError::new(format!(
                "{count} gauges with a sample interval, where the scene has {}",
                expected.len()
            )));
        }
        let mut states = Vec::with_capacity(count);
        for (index, interval) in expected {
            let (saved_index, next, length) = (r.usize()?, r.u64()?, r.u64()?);
            let previous = if r.bool()? {
                Some((r.f64()?, r.option_f64()?))
            } else {
                None
            };
            if saved_index != index {
                return Err(StateError::new(format!(
                    "the sampled gauge {saved_index} where the scene's is gauges[{index}]"
                )));
            }
            states.push(SampledState {
                index,
                interval,
                next,
                length,
                previous,
            });
        }
        Ok(states)
    }

    /// Opens the gauge files of a run continued from a checkpoint, each cut back to its
    /// length then, with its sampling state.
    fn reopen(states: Vec<SampledState>, columns: &[String], dir: &Path) -> Result<Self, Error> {
        let mut gauges = Vec::with_capacity(states.len());
        for state in states {
            let path = dir.join(format!("gauge_{}.csv", columns[state.index]));
            gauges.push(SampledGauge {
                index: state.index,
                interval: state.interval,
                next: state.next,
                previous: state.previous,
                file: StreamedCsv::resume(&path, state.length)?,
            });
        }
        Ok(Self { gauges })
    }

    /// Writes each sampled gauge's sampling state and file length (after a flush).
    fn save_state(&self, w: &mut StateWriter) {
        w.tag(b"SMPL");
        w.usize(self.gauges.len());
        for g in &self.gauges {
            w.usize(g.index);
            w.u64(g.next);
            w.u64(g.file.written_length());
            w.bool(g.previous.is_some());
            if let Some((t, v)) = g.previous {
                w.f64(t);
                w.option_f64(v);
            }
        }
    }

    /// Measures each sampled gauge now and writes the multiples of its interval passed since
    /// the previous step.
    fn sample<V: Vector>(
        &mut self,
        gauges: &mut [Box<dyn Gauge<V>>],
        scene: &Scene,
        sim: &Simulation<V>,
    ) -> Result<(), Error> {
        if self.gauges.is_empty() {
            return Ok(());
        }
        let force = &*sim.system.force;
        let kernel = |r: f64| force.kernel_value(r);
        let view = gauge_view(scene, sim, &kernel);
        for g in &mut self.gauges {
            let now = (sim.time, gauges[g.index].measure(&view));
            let earlier = g.previous.unwrap_or(now);
            loop {
                let t = g.next as f64 * g.interval;
                if t > now.0 + 1e-12 * now.0.max(1.0) {
                    break;
                }
                let value = reading_at(earlier, now, t);
                let cell = value.map_or(String::new(), |v| format!("{v:.8e}"));
                g.file.row([format!("{t:.9}"), cell])?;
                g.next += 1;
            }
            g.previous = Some(now);
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<(), Error> {
        for g in &mut self.gauges {
            g.file.flush()?;
        }
        Ok(())
    }
}

/// Every gauge's reading of the simulation's current state.
fn measure_gauges<V: Vector>(
    scene: &Scene,
    sim: &Simulation<V>,
    gauges: &mut [Box<dyn Gauge<V>>],
) -> Vec<Option<f64>> {
    let force = &*sim.system.force;
    let kernel = |r: f64| force.kernel_value(r);
    let view = gauge_view(scene, sim, &kernel);
    gauges.iter_mut().map(|g| g.measure(&view)).collect()
}

/// A gauge's reading at `t` between two readings `earlier` and `later` (time, value),
/// linear in time: `None` when one end has no value, unless `t` is the later end's time.
/// Shared by the gauge rows and the gauges sampled at their own interval.
fn reading_at(earlier: (f64, Option<f64>), later: (f64, Option<f64>), t: f64) -> Option<f64> {
    let ((t0, v0), (t1, v1)) = (earlier, later);
    match (v0, v1) {
        (Some(a), Some(b)) if t1 > t0 => Some(a + (b - a) * (t - t0) / (t1 - t0)),
        (_, b) if (t1 - t).abs() <= 1e-12 * t1.max(1.0) => b,
        _ => None,
    }
}

/// The outputs due at the simulation's current time, and what they write into.
struct DueOutputs<'a, V: Vector> {
    scene: &'a Scene,
    folder: &'a mut RunFolder,
    schedule: &'a mut OutputSchedule,
    gauges: &'a mut [Box<dyn Gauge<V>>],
    diagnostics: &'a mut Diagnostics,
}

impl<V: Vector> DueOutputs<'_, V> {
    /// Writes the gauge rows, free surfaces and VTK frame due now. A gauge row whose time
    /// the last step passed is interpolated linearly between the readings `before` the step
    /// (time, values) and now; where one of the two has no value, the nearer one's is taken,
    /// or the other's when the nearer has none.
    /// Returns the energy watchdog's failure: without a driving motion the mechanical
    /// energy can only fall, so growth beyond 5 % of Σ m g H is an instability.
    fn write(
        &mut self,
        sim: &Simulation<V>,
        before: Option<(f64, Vec<Option<f64>>)>,
        forced: bool,
    ) -> Result<Option<RunError>, Error> {
        let force = &*sim.system.force;
        let kernel = |r: f64| force.kernel_value(r);
        let view = gauge_view(self.scene, sim, &kernel);
        let mut failure = None;
        if self.schedule.gauge_row_due(sim.time) {
            let now: Vec<Option<f64>> = self.gauges.iter_mut().map(|g| g.measure(&view)).collect();
            while self.schedule.gauge_row_due(sim.time) {
                let t = self.schedule.next_gauge_time();
                let values = match &before {
                    Some((t0, earlier)) if sim.time - t > self.schedule.eps && sim.time > *t0 => {
                        // A gauge with no value at one end reads the nearer end's, or the
                        // other end's when the nearer has none: a gauge that gives a value
                        // once (a front's arrival at its wall) keeps it in the row.
                        let nearer_is_earlier = t - t0 < sim.time - t;
                        earlier
                            .iter()
                            .zip(&now)
                            .map(|(&a, &b)| {
                                reading_at((*t0, a), (sim.time, b), t).or(if nearer_is_earlier {
                                    a.or(b)
                                } else {
                                    b.or(a)
                                })
                            })
                            .collect()
                    }
                    _ => now.clone(),
                };
                self.folder.gauge_row(t, &values)?;
                self.schedule.gauges_written += 1;
            }
            sample_diagnostics(&view, sim.system.wall_potential_energy(), self.diagnostics);
            if self.schedule.gauges_written == 1 {
                self.diagnostics.initial_mass = self.diagnostics.final_mass;
            }
            if !forced {
                failure = sim.check_energy(self.diagnostics.energy_drift).err();
            }
        }
        while let Some(t) = self.schedule.surface_due(sim.time) {
            self.folder.surface(t, &free_surface(&view))?;
            if self.scene.output.fluid_snapshots {
                let p = &sim.system.particles;
                let nf = p.fluid_count;
                let fluid: Vec<V> = (0..nf).map(|i| view.tank_position(i)).collect();
                let background = view.background_pressure;
                let pressure: Vec<f64> = p.pressure[..nf].iter().map(|&x| x - background).collect();
                let phases: Option<Vec<u8>> = self
                    .scene
                    .air
                    .is_some()
                    .then(|| (0..nf).map(|i| u8::from(p.is_air(i))).collect());
                self.folder.fluid(t, &fluid, &pressure, phases.as_deref())?;
            }
            self.schedule.surfaces_written += 1;
        }
        if self.schedule.vtk_due(sim.time) {
            let output = &self.scene.output;
            self.folder.vtk(sim.time, &sim.system.particles, output)?;
            self.schedule.vtk_written += 1;
        }
        Ok(failure)
    }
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
    let file = crate::output::VtpFile {
        time: Some(sim.time),
        precision: crate::scene::VtkPrecision::F64,
    };
    write_vtp(
        &dir.join("failure_neighbourhood.vtp"),
        p,
        &indices,
        &fields,
        file,
    )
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
