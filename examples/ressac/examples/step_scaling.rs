//! Cost per particle-step against size and thread count, measured *interleaved*: every
//! round times a few steps of each dam-break size on a 1-thread pool and on a 2-thread pool,
//! with idle workers sleeping (rayon's default) and polling for work (`run.busy_workers`,
//! the default of `ressac run`), so a slow phase of a shared machine hits every
//! configuration alike and the ratios (speed-up, growth of the cost from 5k to 80k fluid
//! particles) stay meaningful where back-to-back criterion runs drift by ±20 %. A perfectly
//! parallel reference workload, timed in the same rounds, gives the machine's own 2-thread
//! speed-up at the time. The speed-up is given twice: as the ratio of the overall medians,
//! and as the median of the per-round ratios, which pairs samples taken a second apart.
//! The cost per particle-step is given over all particles and over fluid particles (a
//! wall particle costs a fraction of a fluid one, and the walls' share of the dam break
//! falls from 33 % at 5k fluid particles to 11 % at 80k).
//!
//! The scheme is the benchmarks' (Ressac's default set: Wendland C2, Tait, α = 0.1, δ-SPH with
//! the hydrostatic correction of Fourtakas, generalised walls, the symplectic integrator with
//! one right-hand-side evaluation per step).
//!
//! Two more tables compare, the same way, the interaction pass built from the scene file
//! (run-time plugin selection, `Box<dyn ForceModel>`) with the same plugins chosen in Rust
//! code (`FusedPass<WendlandC2, ArtificialViscosity, DensityDiffusion>`), and the step with
//! the full set against the step without density diffusion, without viscosity, with the
//! gather pass instead of the half-stencil sweep and without moving walls.
//!
//! With `--3d` the same scaling table, stage times and leave-out table follow for SPHERIC
//! benchmark 2 in 3D (`spheric2_dam_break_3d.toml` with Ressac's set) at dx = 0.04 m
//! (45 558 particles, 10 850 fluid) and 0.02 m (213 488 particles, 85 400 fluid), the
//! leave-out table at 0.04 m; `--only-3d` prints the 3D tables alone. They are opt-in: the
//! 213k case takes tens of seconds to set up and a round of it several seconds.
//!
//! The set evaluates the fluid pairs in single precision (`run.pair_precision = "F32"`);
//! with `--f64` the scaling tables are measured in double precision. The plugin-selection
//! table compares `f64` passes (the Rust-code pass is the `f64` `FusedPass`).
//!
//! `cargo run --release -p ressac-examples --example step_scaling -- [ROUNDS] [n,n,...]
//! [--3d | --only-3d] [--f64] [--leave-out]` (defaults: 20 rounds, n = 50,100,200 particles
//! across the column, 2n² fluid particles; 2D only; `--leave-out`: the leave-out tables
//! alone).

use ressac_core::force::{FusedPass, PassOutput};
use ressac_core::parallel::with_busy_workers;
use ressac_core::simulation::Simulation;
use ressac_core::{DVec2, DVec3, Vector};
use ressac_examples::bench_case;
use std::time::Instant;

/// Steps timed per configuration and round, after one untimed step that brings the
/// configuration's particles back into the caches (the other configurations of the round
/// evicted them; in a run, each step finds the previous step's data there).
const STEPS_PER_ROUND: usize = 5;

/// Interleaved timing of the run-time selected pass against the hard-coded one, on 2 threads.
fn plugin_selection(pool: &rayon::ThreadPool, rounds: usize, sizes: &[usize]) {
    use ressac_core::force::ForceModel;
    println!();
    println!("Interaction pass, run-time selection against plugins chosen in Rust code (2 threads; median (min) ms):");
    println!("| particles | scene file | Rust code | difference of medians | of minima |");
    println!("|---|---|---|---|---|");
    for &n in sizes {
        let (scene, sim) = bench_case::dam_break_with(n, &["run.pair_precision=\"F64\""]);
        let hard_coded = bench_case::hard_coded_pass(&scene);
        let input = bench_case::pass_input(&sim);
        let s = &sim.system;
        let p = &s.particles;
        let (mut acceleration, mut density_rate, mut neighbours) = (
            p.acceleration.clone(),
            p.density_rate.clone(),
            p.neighbours.clone(),
        );
        let (mut dynamic, mut fixed) = (Vec::new(), Vec::new());
        pool.install(|| {
            for _ in 0..rounds {
                for _ in 0..3 {
                    let mut output = PassOutput {
                        acceleration: &mut acceleration,
                        density_rate: &mut density_rate,
                        neighbours: &mut neighbours,
                    };
                    let start = Instant::now();
                    s.force.evaluate(&input, &mut output);
                    dynamic.push(start.elapsed().as_secs_f64());
                    let start = Instant::now();
                    <FusedPass<_, _, _> as ForceModel<DVec2>>::evaluate(
                        &hard_coded,
                        &input,
                        &mut output,
                    );
                    fixed.push(start.elapsed().as_secs_f64());
                }
            }
        });
        let (dmin, fmin) = (minimum(&dynamic), minimum(&fixed));
        let (dmed, fmed) = (median(&mut dynamic), median(&mut fixed));
        println!(
            "| {} | {:.3} ({:.3}) | {:.3} ({:.3}) | {:+.1} % | {:+.1} % |",
            p.len(),
            dmed * 1e3,
            dmin * 1e3,
            fmed * 1e3,
            fmin * 1e3,
            100.0 * (dmed / fmed - 1.0),
            100.0 * (dmin / fmin - 1.0)
        );
    }
}

/// The ceiling of the machine's 2-thread speed-up: perfectly parallel floating-point work
/// (eight independent multiply-add chains per item, nothing read from memory), about 8 ms on
/// one thread. On a virtual machine it shows what the host gives a second vCPU in the same
/// rounds as the steps (the host may place the two vCPUs on one physical core's two
/// hyper-threads, or run other guests' work beside them).
fn reference_workload() -> f64 {
    use rayon::prelude::*;
    (0..200_000u32)
        .into_par_iter()
        .with_min_len(1024)
        .map(|i| {
            let mut chains = [0.0f64; 8];
            for (k, c) in chains.iter_mut().enumerate() {
                *c = f64::from(i) + k as f64;
            }
            for _ in 0..20 {
                for c in chains.iter_mut() {
                    *c = *c * 0.999 + 1e-3;
                }
            }
            chains.iter().sum::<f64>()
        })
        .sum()
}

/// "Leave out what a scene does not need", timed: the step of the 20k dam break with Ressac's
/// full set, without density diffusion and without viscosity, and the sloshing tank at
/// 163×49 with moving wall particles against fixed walls in the tank frame, interleaved on 2
/// threads with busy workers. A term left out is a zero-sized type in the monomorphised
/// pass (no arithmetic, no per-particle array); fixed walls skip the walls' re-sort and have
/// no anchor array.
fn leave_out(pool: &rayon::ThreadPool, rounds: usize) {
    // The full set twice: the difference between the two is the resolution of the comparison.
    let terms: Vec<(&str, Simulation<DVec2>)> = vec![
        (
            "dam break, full set",
            bench_case::dam_break_with(100, &[]).1,
        ),
        (
            "dam break, full set, a second copy",
            bench_case::dam_break_with(100, &[]).1,
        ),
        (
            "dam break, no density diffusion",
            bench_case::dam_break_with(100, &["density_diffusion={ type = \"None\" }"]).1,
        ),
        (
            "dam break, no viscosity",
            bench_case::dam_break_with(100, &["viscosity={ type = \"None\" }"]).1,
        ),
        (
            "dam break, neighbour cells of one support (run.cells_per_support = 1)",
            bench_case::dam_break_with(100, &["run.cells_per_support=1"]).1,
        ),
        (
            "dam break, neighbour cells of half a support (run.cells_per_support = 2)",
            bench_case::dam_break_with(100, &["run.cells_per_support=2"]).1,
        ),
        (
            "dam break, gather pass (each pair from both sides)",
            bench_case::dam_break_with(
                100,
                &[
                    "run.pair_traversal=\"Gather\"",
                    "run.pair_precision=\"F64\"",
                ],
            )
            .1,
        ),
    ];
    let walls: Vec<(&str, Simulation<DVec2>)> = vec![
        (
            "sloshing 163×49, moving walls",
            bench_case::sloshing_with(&[]).1,
        ),
        (
            "sloshing 163×49, moving walls, a second copy",
            bench_case::sloshing_with(&[]).1,
        ),
        (
            "sloshing 163×49, fixed walls (tank frame)",
            bench_case::sloshing_with(&["tank.frame=\"tank_frame\""]).1,
        ),
    ];
    println!();
    print_leave_out_header();
    compare_steps(pool, rounds, terms);
    compare_steps(pool, rounds, walls);
}

fn print_leave_out_header() {
    println!("Leaving physics out (2 threads, busy workers; median (lower quartile) ms/step):");
    println!(
        "| scene | ms/step | against the first row of its case | sort / pass / walls, ms per step | anchor array, bytes | pass |"
    );
    println!("|---|---|---|---|---|---|");
}

/// The leave-out table in 3D: SPHERIC benchmark 2 at the smaller 3D size with the full set,
/// without density diffusion, without viscosity and with the gather pass (its walls do not
/// move, so there is no fixed-wall row).
fn leave_out_3d(pool: &rayon::ThreadPool, rounds: usize) {
    let dx = bench_case::SPHERIC2_SPACINGS[0];
    let variants: Vec<(&str, Simulation<DVec3>)> = vec![
        (
            "SPHERIC 2 (3D), full set",
            bench_case::spheric2_with(dx, &[]).1,
        ),
        (
            "SPHERIC 2 (3D), full set, a second copy",
            bench_case::spheric2_with(dx, &[]).1,
        ),
        (
            "SPHERIC 2 (3D), no density diffusion",
            bench_case::spheric2_with(dx, &["density_diffusion={ type = \"None\" }"]).1,
        ),
        (
            "SPHERIC 2 (3D), no viscosity",
            bench_case::spheric2_with(dx, &["viscosity={ type = \"None\" }"]).1,
        ),
        (
            "SPHERIC 2 (3D), neighbour cells of one support (run.cells_per_support = 1)",
            bench_case::spheric2_with(dx, &["run.cells_per_support=1"]).1,
        ),
        (
            "SPHERIC 2 (3D), neighbour cells of half a support (run.cells_per_support = 2)",
            bench_case::spheric2_with(dx, &["run.cells_per_support=2"]).1,
        ),
        (
            "SPHERIC 2 (3D), gather pass (each pair from both sides)",
            bench_case::spheric2_with(
                dx,
                &[
                    "run.pair_traversal=\"Gather\"",
                    "run.pair_precision=\"F64\"",
                ],
            )
            .1,
        ),
    ];
    println!();
    println!(
        "3D, SPHERIC 2 at dx = {dx} m ({} particles, {} fluid).",
        variants[0].1.system.particles.len(),
        variants[0].1.system.particles.fluid_count
    );
    print_leave_out_header();
    compare_steps(pool, rounds, variants);
}

/// Times `STEPS_PER_ROUND` steps of `sim` on `pool` (idle workers polling when `busy`), after
/// one untimed warm-up step left out of the stage times too, and appends the step times, s,
/// to `samples`.
fn time_steps<V: Vector>(
    pool: &rayon::ThreadPool,
    busy: bool,
    sim: &mut Simulation<V>,
    samples: &mut Vec<f64>,
) {
    pool.install(|| {
        with_busy_workers(busy, || {
            let stage_times = sim.stage_times.clone();
            sim.advance(f64::INFINITY).expect("benchmark case runs");
            sim.stage_times = stage_times;
            for _ in 0..STEPS_PER_ROUND {
                let start = Instant::now();
                sim.advance(f64::INFINITY).expect("benchmark case runs");
                samples.push(start.elapsed().as_secs_f64());
            }
        })
    });
}

/// Times the step of each variant in interleaved rounds and prints one row per variant.
fn compare_steps<V: Vector>(
    pool: &rayon::ThreadPool,
    rounds: usize,
    mut variants: Vec<(&str, Simulation<V>)>,
) {
    for (_, sim) in variants.iter_mut() {
        sim.stage_times = Default::default();
    }
    let mut times = vec![Vec::new(); variants.len()];
    for _ in 0..rounds {
        for ((_, sim), samples) in variants.iter_mut().zip(times.iter_mut()) {
            time_steps(pool, true, sim, samples);
        }
    }
    let first = median(&mut times[0].clone());
    for ((name, sim), samples) in variants.iter().zip(times.iter_mut()) {
        let med = median(samples);
        let anchor = sim.system.particles.anchor.capacity() * std::mem::size_of::<V>();
        let steps = samples.len() as f64;
        let per_step = |d: std::time::Duration| d.as_secs_f64() * 1e3 / steps;
        let t = &sim.stage_times;
        println!(
            "| {name} | {:.3} ({:.3}) | {:+.1} % | {:.3} / {:.3} / {:.3} | {anchor} | {} |",
            med * 1e3,
            quantile(samples, 0.25) * 1e3,
            100.0 * (med / first - 1.0),
            per_step(t.neighbour_search),
            per_step(t.interaction),
            per_step(t.boundaries),
            sim.system.force.describe()
        );
    }
}

/// The speed-up of each round: the median time of its `per_round` samples in `base` over the
/// median of its samples in `other` (both in round order). A round lasts a second or two, so
/// both sides of a ratio see the same phase of a shared machine, where the ratio of the
/// overall medians may pair a slow phase of one with a fast phase of the other.
fn round_ratios(base: &[f64], other: &[f64], per_round: usize) -> Vec<f64> {
    base.chunks(per_round)
        .zip(other.chunks(per_round))
        .map(|(b, o)| median(&mut b.to_vec()) / median(&mut o.to_vec()))
        .collect()
}

fn minimum(values: &[f64]) -> f64 {
    values.iter().copied().fold(f64::INFINITY, f64::min)
}

fn median(values: &mut [f64]) -> f64 {
    quantile(values, 0.5)
}

/// The q-quantile (nearest rank) of the samples.
fn quantile(values: &mut [f64], q: f64) -> f64 {
    values.sort_by(|a, b| a.total_cmp(b));
    values[((values.len() - 1) as f64 * q).round() as usize]
}

/// The timed configurations: (index into the pools, idle workers poll for work instead of
/// sleeping: `run.busy_workers`).
const CONFIGURATIONS: [(usize, bool); 3] = [(0, false), (1, false), (1, true)];

/// How a configuration is named in the tables.
fn configuration_label(pools: &[rayon::ThreadPool], c: usize) -> String {
    let (pool, busy) = CONFIGURATIONS[c];
    match (pools[pool].current_num_threads(), busy) {
        (1, _) => "1".to_string(),
        (t, true) => format!("{t}, busy workers"),
        (t, false) => format!("{t}, sleeping workers"),
    }
}

/// The samples of the interleaved rounds.
struct Samples {
    /// `steps[size][configuration]`: seconds per step.
    steps: Vec<Vec<Vec<f64>>>,
    /// `reference[pool]`: seconds per run of the machine's reference workload.
    reference: Vec<Vec<f64>>,
}

/// Times `rounds` rounds of the reference workload on each pool and of the steps of each
/// size in each configuration. `sims[size][configuration]` keep their stage timings.
fn time_rounds<V: Vector>(
    pools: &[rayon::ThreadPool],
    sims: &mut [Vec<Simulation<V>>],
    rounds: usize,
) -> Samples {
    let mut samples = Samples {
        steps: vec![vec![Vec::new(); CONFIGURATIONS.len()]; sims.len()],
        reference: vec![Vec::new(); pools.len()],
    };
    for _ in 0..rounds {
        for (pool, reference) in pools.iter().zip(samples.reference.iter_mut()) {
            pool.install(|| {
                let start = Instant::now();
                std::hint::black_box(reference_workload());
                reference.push(start.elapsed().as_secs_f64());
            });
        }
        for (per_configuration_sims, per_configuration) in
            sims.iter_mut().zip(samples.steps.iter_mut())
        {
            for ((&(pool, busy), step_samples), sim) in CONFIGURATIONS
                .iter()
                .zip(per_configuration.iter_mut())
                .zip(per_configuration_sims.iter_mut())
            {
                time_steps(&pools[pool], busy, sim, step_samples);
            }
        }
    }
    samples
}

/// The smallest size's cost per particle-step in one configuration: median, lower quartile,
/// and median per fluid particle.
#[derive(Clone, Copy, Default)]
struct BaseCost {
    median: f64,
    quartile: f64,
    fluid: f64,
}

/// The scaling table: a row per size and configuration.
fn print_scaling_table<V: Vector>(
    pools: &[rayon::ThreadPool],
    sims: &[Vec<Simulation<V>>],
    steps: &mut [Vec<Vec<f64>>],
    rounds: usize,
) {
    println!(
        "{rounds} rounds × {STEPS_PER_ROUND} steps per configuration, interleaved; median (min) of the step times"
    );
    println!("| particles (fluid) | threads | ms/step: median (min) [lower quartile] | particle-steps/s: median (min) [lower quartile] | fluid particle-steps/s (median) | cost/particle-step vs smallest: median [lower quartile] | cost/fluid particle-step vs smallest (median) | speed-up: median [lower quartile] | speed-up per round: median [quartiles] |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut base = [BaseCost::default(); CONFIGURATIONS.len()];
    for (k, (per_configuration_sims, per_configuration)) in
        sims.iter().zip(steps.iter_mut()).enumerate()
    {
        let sim = &per_configuration_sims[0];
        let particles = sim.system.particles.len() as f64;
        let fluid = sim.system.particles.fluid_count as f64;
        let one_thread = median(&mut per_configuration[0].clone());
        let one_thread_quartile = quantile(&mut per_configuration[0].clone(), 0.25);
        // Before the samples are sorted below: the speed-up within each round.
        let paired: Vec<Vec<f64>> = per_configuration
            .iter()
            .map(|samples| round_ratios(&per_configuration[0], samples, STEPS_PER_ROUND))
            .collect();
        for (c, samples) in per_configuration.iter_mut().enumerate() {
            let min = minimum(samples);
            let med = median(samples);
            let quartile = quantile(samples, 0.25);
            if k == 0 {
                base[c] = BaseCost {
                    median: med / particles,
                    quartile: quartile / particles,
                    fluid: med / fluid,
                };
            }
            let speed_up = (c != 0).then(|| {
                let mut ratios = paired[c].clone();
                (
                    format!(
                        "{:.2} [{:.2}]",
                        one_thread / med,
                        one_thread_quartile / quartile
                    ),
                    format!(
                        "{:.2} [{:.2}–{:.2}]",
                        median(&mut ratios),
                        quantile(&mut ratios, 0.25),
                        quantile(&mut ratios, 0.75)
                    ),
                )
            });
            let (speed_up, per_round) = speed_up.unwrap_or(("–".into(), "–".into()));
            println!(
                "| {particles} ({fluid}) | {} | {:.3} ({:.3}) [{:.3}] | {:.3e} ({:.3e}) [{:.3e}] | {:.3e} | {:+.1} % [{:+.1} %] | {:+.1} % | {speed_up} | {per_round} |",
                configuration_label(pools, c),
                med * 1e3,
                min * 1e3,
                quartile * 1e3,
                particles / med,
                particles / min,
                particles / quartile,
                fluid / med,
                100.0 * (med / particles / base[c].median - 1.0),
                100.0 * (quartile / particles / base[c].quartile - 1.0),
                100.0 * (med / fluid / base[c].fluid - 1.0),
            );
        }
    }
}

/// The machine's own 2-thread speed-up on the reference workload.
fn print_reference(reference: &mut [Vec<f64>]) {
    // The per-round ratios first: the medians below sort the samples.
    let mut reference_ratios = round_ratios(&reference[0], &reference[1], 1);
    let (one, two) = reference.split_at_mut(1);
    let (one, two) = (&mut one[0], &mut two[0]);
    println!(
        "Machine reference (independent multiply-add chains, no memory traffic, one parallel region): 1 thread {:.3} ms, 2 threads {:.3} ms (medians); speed-up {:.2} [lower quartiles {:.2}]; per round {:.2} [{:.2}–{:.2}]",
        median(one) * 1e3,
        median(two) * 1e3,
        median(one) / median(two),
        quantile(one, 0.25) / quantile(two, 0.25),
        median(&mut reference_ratios),
        quantile(&mut reference_ratios, 0.25),
        quantile(&mut reference_ratios, 0.75)
    );
}

/// The stage times per step of every size and configuration.
fn print_stage_times<V: Vector>(
    pools: &[rayon::ThreadPool],
    sims: &[Vec<Simulation<V>>],
    rounds: usize,
) {
    println!();
    println!(
        "Stage times per step, ms (sort; interaction pass; EOS and walls; integrator; watchdogs):"
    );
    for per_configuration_sims in sims {
        for (c, sim) in per_configuration_sims.iter().enumerate() {
            let steps = (rounds * STEPS_PER_ROUND) as f64;
            let t = &sim.stage_times;
            let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3 / steps;
            println!(
                "{} particles, {} thread(s): {:.3}; {:.3}; {:.3}; {:.3}; {:.3}",
                sim.system.particles.len(),
                configuration_label(pools, c),
                ms(t.neighbour_search),
                ms(t.interaction),
                ms(t.boundaries),
                ms(t.integration),
                ms(t.watchdogs)
            );
        }
    }
}

/// The scaling table, the machine reference and the stage times of `sims` (one simulation
/// per size and configuration, identical states: the step is deterministic on any number of
/// threads, so each keeps its own stage timings).
fn scaling<V: Vector>(
    pools: &[rayon::ThreadPool],
    rounds: usize,
    mut sims: Vec<Vec<Simulation<V>>>,
) {
    for sim in sims.iter_mut().flatten() {
        sim.stage_times = Default::default();
    }
    let mut samples = time_rounds(pools, &mut sims, rounds);
    print_scaling_table(pools, &sims, &mut samples.steps, rounds);
    print_reference(&mut samples.reference);
    print_stage_times(pools, &sims, rounds);
}

/// The command line, for `--help` and for a malformed one.
const USAGE: &str =
    "usage: step_scaling [ROUNDS] [n,n,...] [--3d | --only-3d] [--f64] [--leave-out]
  ROUNDS      interleaved rounds per configuration (default 20)
  n,n,...     particles across the dam-break column, 2 n² fluid particles (default 50,100,200)
  --3d        also SPHERIC benchmark 2 in 3D; --only-3d: the 3D tables alone
  --f64       the scaling tables with the fluid pairs in double precision
  --leave-out the leave-out tables alone";

/// Prints what is wrong with the command line and the usage, and exits with status 2.
fn refuse(what: &str) -> ! {
    eprintln!("step_scaling: {what}\n{USAGE}");
    std::process::exit(2)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return;
    }
    let (flags, positional): (Vec<&String>, Vec<&String>) =
        args.iter().partition(|a| a.starts_with("--"));
    let (mut two_d, mut three_d) = (true, false);
    let mut only_leave_out = false;
    let mut precision: Vec<&str> = Vec::new();
    for flag in flags {
        match flag.as_str() {
            "--3d" => three_d = true,
            "--only-3d" => (two_d, three_d) = (false, true),
            "--f64" => precision.push("run.pair_precision=\"F64\""),
            "--leave-out" => only_leave_out = true,
            other => refuse(&format!("unknown option {other}")),
        }
    }
    if !precision.is_empty() {
        println!(
            "Fluid pairs in double precision (run.pair_precision = \"F64\") in the scaling tables."
        );
    }
    let rounds: usize = positional.first().map_or(20, |a| match a.parse() {
        Ok(rounds) if rounds > 0 => rounds,
        _ => refuse(&format!(
            "ROUNDS must be a positive whole number, not {a:?}"
        )),
    });
    let sizes: Vec<usize> = positional.get(1).map_or(vec![50, 100, 200], |a| {
        a.split(',')
            .map(|n| match n.parse() {
                Ok(n) if n > 0 => n,
                _ => refuse(&format!(
                    "each n must be a positive whole number, not {n:?}"
                )),
            })
            .collect()
    });
    if positional.len() > 2 {
        refuse(&format!("unexpected argument {:?}", positional[2]));
    }
    let pools: Vec<rayon::ThreadPool> = [1, 2]
        .iter()
        .map(|&t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .expect("thread pool")
        })
        .collect();
    if only_leave_out {
        if two_d {
            leave_out(&pools[1], rounds);
        }
        if three_d {
            leave_out_3d(&pools[1], rounds);
        }
        return;
    }
    if two_d {
        let sims: Vec<Vec<Simulation<DVec2>>> = sizes
            .iter()
            .map(|&n| {
                CONFIGURATIONS
                    .iter()
                    .map(|_| bench_case::dam_break_with(n, &precision).1)
                    .collect()
            })
            .collect();
        scaling(&pools, rounds, sims);
        // Both comparisons run on the 2-thread pool.
        plugin_selection(&pools[1], rounds, &sizes);
        leave_out(&pools[1], rounds);
    }
    if three_d {
        println!();
        println!(
            "3D: SPHERIC benchmark 2 with Ressac's set at dx = {:?} m.",
            bench_case::SPHERIC2_SPACINGS
        );
        let sims: Vec<Vec<Simulation<DVec3>>> = bench_case::SPHERIC2_SPACINGS
            .iter()
            .map(|&dx| {
                CONFIGURATIONS
                    .iter()
                    .map(|_| bench_case::spheric2_with(dx, &precision).1)
                    .collect()
            })
            .collect();
        scaling(&pools, rounds, sims);
        leave_out_3d(&pools[1], rounds);
    }
}
