//! Criterion benchmarks of the SPH loop on the dam break (Ressac's default scheme: Wendland
//! C2, δ-SPH with the hydrostatic correction of Fourtakas, artificial viscosity, symplectic
//! integrator with one right-hand-side evaluation per step, generalised wall particles) at
//! about 5k, 20k and 80k fluid particles. The thread count is rayon's: run
//! `RAYON_NUM_THREADS=1 cargo bench -p ressac-examples` and `RAYON_NUM_THREADS=2 ...`.
//! - `neighbour_sort`: the counting sort of particles by cell (the neighbour-list build);
//! - `neighbour_traversal`: visiting every neighbour pair through the cell list;
//! - `kd_tree`: kiddo k-d tree build and fixed-radius queries, for comparison;
//! - `interaction_pass`: one fused interaction pass (run-time selected through the scene);
//! - `interaction_pass_static`: the same pass with the plugins chosen in Rust code;
//! - `time_step`: one full step (sort, dt, integrator, watchdogs).
//!
//! Throughput is reported per particle (particle-steps/s) and, for the passes, per pair
//! interaction.

use criterion::measurement::WallTime;
use criterion::{
    criterion_group, criterion_main, BenchmarkGroup, BenchmarkId, Criterion, Throughput,
};
use ressac_core::force::{ForceModel, FusedPass, PassOutput};
use ressac_core::neighbours::{kd_tree_pairs, ParticleSet};
use ressac_core::parallel::with_busy_workers;
use ressac_core::simulation::Simulation;
use ressac_core::{DVec2, Scene};
use ressac_examples::bench_case;
use std::time::Duration;

/// Output buffers of the interaction pass, apart from the simulation's own.
struct Buffers {
    acceleration: Vec<DVec2>,
    density_rate: Vec<f64>,
    neighbours: Vec<u32>,
}

impl Buffers {
    fn of(sim: &Simulation<DVec2>) -> Self {
        let p = &sim.system.particles;
        Self {
            acceleration: p.acceleration.clone(),
            density_rate: p.density_rate.clone(),
            neighbours: p.neighbours.clone(),
        }
    }
    fn output(&mut self) -> PassOutput<'_, DVec2> {
        PassOutput {
            acceleration: &mut self.acceleration,
            density_rate: &mut self.density_rate,
            neighbours: &mut self.neighbours,
        }
    }
}

type Group<'a> = BenchmarkGroup<'a, WallTime>;

fn benches(c: &mut Criterion) {
    let threads = rayon::current_num_threads();
    for n in [50usize, 100, 200] {
        let (scene, mut sim) = bench_case::dam_break(n);
        let particles = sim.system.particles.len() as u64;
        let tag = format!("{}k_particles/{threads}_threads", particles / 1000);
        let mut group = c.benchmark_group("sph");
        group
            .sample_size(10)
            .measurement_time(Duration::from_secs(3))
            .warm_up_time(Duration::from_millis(500));
        neighbour_benches(&mut group, &tag, &mut sim, threads);
        pass_benches(&mut group, &tag, &scene, &sim);
        group.throughput(Throughput::Elements(particles));
        // The step runs as `ressac run` runs it: on a pool worker, with the other workers
        // polling for work between the step's parallel regions.
        group.bench_function(BenchmarkId::new("time_step", &tag), |b| {
            with_busy_workers(true, || b.iter(|| sim.advance(f64::INFINITY).unwrap()))
        });
        group.finish();
    }
}

/// The neighbour-list build, the traversal of every neighbour pair and, on one thread, the
/// k-d tree for comparison.
fn neighbour_benches(group: &mut Group, tag: &str, sim: &mut Simulation<DVec2>, threads: usize) {
    let particles = sim.system.particles.len() as u64;
    let fluid = sim.system.particles.fluid_count;
    group.throughput(Throughput::Elements(particles));
    let (mut cells, mut order) = (Vec::new(), Vec::new());
    group.bench_function(BenchmarkId::new("neighbour_sort", tag), |b| {
        b.iter(|| {
            sim.system
                .sort(true, &mut cells, &mut order, &mut |_, _| {})
                .unwrap()
        })
    });
    let radius = sim.system.force.support_radius();
    let r2 = radius * radius;
    group.bench_function(BenchmarkId::new("neighbour_traversal", tag), |b| {
        b.iter(|| {
            let s = &sim.system;
            let mut count = 0usize;
            for i in 0..fluid {
                s.grid.for_each_neighbour(
                    s.particles.position[i],
                    &s.particles.position,
                    r2,
                    ParticleSet::Fluid,
                    |_, _, _| count += 1,
                );
            }
            count
        })
    });
    if threads == 1 {
        let points = sim.system.particles.position[..fluid].to_vec();
        group.throughput(Throughput::Elements(fluid as u64));
        group.bench_function(BenchmarkId::new("kd_tree", tag), |b| {
            b.iter(|| kd_tree_pairs::<DVec2, 2>(&points, radius).len())
        });
    }
}

/// One interaction pass, run-time selected (the scene's `Box<dyn ForceModel>`) and with its
/// plugins chosen in Rust code, per particle and per pair interaction.
fn pass_benches(group: &mut Group, tag: &str, scene: &Scene, sim: &Simulation<DVec2>) {
    let particles = sim.system.particles.len() as u64;
    let mut buffers = Buffers::of(sim);
    let stats = sim
        .system
        .force
        .evaluate(&bench_case::pass_input(sim), &mut buffers.output());
    group.throughput(Throughput::Elements(particles));
    group.bench_function(BenchmarkId::new("interaction_pass", tag), |b| {
        let inp = bench_case::pass_input(sim);
        b.iter(|| sim.system.force.evaluate(&inp, &mut buffers.output()))
    });
    let static_pass = bench_case::hard_coded_pass(scene);
    group.bench_function(BenchmarkId::new("interaction_pass_static", tag), |b| {
        let inp = bench_case::pass_input(sim);
        b.iter(|| {
            <FusedPass<_, _, _> as ForceModel<DVec2>>::evaluate(
                &static_pass,
                &inp,
                &mut buffers.output(),
            )
        })
    });
    group.throughput(Throughput::Elements(stats.interactions));
    group.bench_function(BenchmarkId::new("interaction_pass_pairs", tag), |b| {
        let inp = bench_case::pass_input(sim);
        b.iter(|| sim.system.force.evaluate(&inp, &mut buffers.output()))
    });
}

criterion_group!(sph, benches);
criterion_main!(sph);
