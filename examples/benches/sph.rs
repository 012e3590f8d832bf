//! Criterion benchmarks of the SPH loop on the dam break (Ressac's default scheme: Wendland
//! C2, δ-SPH of Molteni & Colagrossi, artificial viscosity, symplectic integrator with one
//! right-hand-side evaluation per step, generalised wall particles) at about 5k, 20k and 80k
//! fluid particles. The thread count is rayon's: run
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

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use ressac_core::force::{FusedPass, PassInput, PassOutput};
use ressac_core::kernel::KernelEval;
use ressac_core::neighbours::{kd_tree_pairs, ParticleSet};
use ressac_core::pair_terms::{ArtificialViscosity, DensityDiffusion};
use ressac_core::simulation::Simulation;
use ressac_core::{DVec2, Scene};
use ressac_kernels::WendlandC2;
use std::time::Duration;

const DAM_BREAK: &str = include_str!("../scenes/dam_break.toml");

/// The dam break with `n` particles across the column (2n² fluid particles), default scheme.
fn simulation(n: usize) -> (Scene, Simulation<DVec2>) {
    ressac_examples::link_plugins();
    let overrides: Vec<String> = [
        format!("resolution.spacing={}", 0.146 / n as f64),
        "kernel.type=\"WendlandC2\"".into(),
        "integrator.type=\"Symplectic\"".into(),
        "viscosity.alpha=0.1".into(),
        "density_diffusion.type=\"MolteniColagrossi\"".into(),
        "density_diffusion.delta=0.1".into(),
        "wall.type=\"GeneralisedWall\"".into(),
    ]
    .to_vec();
    let scene = Scene::from_toml(DAM_BREAK, &overrides).unwrap();
    let mut sim = scene.build_2d().unwrap();
    // Let the column start to fall so the neighbourhoods are not a perfect lattice.
    while sim.time < 0.02 {
        sim.advance(0.02).unwrap();
    }
    (scene, sim)
}

fn input(sim: &Simulation<DVec2>) -> PassInput<'_, DVec2> {
    let s = &sim.system;
    let p = &s.particles;
    PassInput {
        grid: &s.grid,
        fluid_count: p.fluid_count,
        position: &p.position,
        velocity: &p.velocity,
        density: &p.density,
        pressure: &p.pressure,
        pressure_term: &p.pressure_term,
        sound_speed: &p.sound_speed,
        mass: &p.mass,
        body_acceleration: DVec2::new(0.0, -9.81),
        boundary_in_sums: true,
        boundary_density_evolves: false,
        wall_viscosity: true,
        viscous_velocity: &p.viscous_velocity,
    }
}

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

fn benches(c: &mut Criterion) {
    let threads = rayon::current_num_threads();
    {
        for n in [50usize, 100, 200] {
            {
                let (scene, mut sim) = simulation(n);
                let particles = sim.system.particles.len() as u64;
                let fluid = sim.system.particles.fluid_count;
                let tag = format!("{}k_particles/{threads}_threads", particles / 1000);
                let mut group = c.benchmark_group("sph");
                group
                    .sample_size(10)
                    .measurement_time(Duration::from_secs(3))
                    .warm_up_time(Duration::from_millis(500));

                group.throughput(Throughput::Elements(particles));
                let (mut cells, mut order) = (Vec::new(), Vec::new());
                group.bench_function(BenchmarkId::new("neighbour_sort", &tag), |b| {
                    b.iter(|| {
                        sim.system
                            .sort(true, &mut cells, &mut order, &mut |_, _| {})
                            .unwrap()
                    })
                });

                let radius = sim.system.force.support_radius();
                let r2 = radius * radius;
                group.bench_function(BenchmarkId::new("neighbour_traversal", &tag), |b| {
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
                    group.bench_function(BenchmarkId::new("kd_tree", &tag), |b| {
                        b.iter(|| kd_tree_pairs::<DVec2, 2>(&points, radius).len())
                    });
                }

                // One pass, run-time selected (the scene's Box<dyn ForceModel>).
                let mut buffers = Buffers::of(&sim);
                let stats = sim
                    .system
                    .force
                    .evaluate(&input(&sim), &mut buffers.output());
                group.throughput(Throughput::Elements(particles));
                group.bench_function(BenchmarkId::new("interaction_pass", &tag), |b| {
                    let inp = input(&sim);
                    b.iter(|| sim.system.force.evaluate(&inp, &mut buffers.output()))
                });
                let spec = scene.force_spec();
                let static_pass = FusedPass {
                    kernel: KernelEval::new(WendlandC2, spec.smoothing_length, 2),
                    viscosity: ArtificialViscosity {
                        alpha: 0.1,
                        beta: 0.0,
                    },
                    diffusion: DensityDiffusion {
                        coefficient: 0.1 * spec.smoothing_length * spec.reference_sound_speed,
                        hydrostatic_gradient: DVec2::ZERO,
                    },
                    description: String::new(),
                };
                group.bench_function(BenchmarkId::new("interaction_pass_static", &tag), |b| {
                    let inp = input(&sim);
                    b.iter(|| {
                        use ressac_core::force::ForceModel;
                        <FusedPass<_, _, _> as ForceModel<DVec2>>::evaluate(
                            &static_pass,
                            &inp,
                            &mut buffers.output(),
                        )
                    })
                });
                group.throughput(Throughput::Elements(stats.interactions));
                group.bench_function(BenchmarkId::new("interaction_pass_pairs", &tag), |b| {
                    let inp = input(&sim);
                    b.iter(|| sim.system.force.evaluate(&inp, &mut buffers.output()))
                });

                group.throughput(Throughput::Elements(particles));
                group.bench_function(BenchmarkId::new("time_step", &tag), |b| {
                    b.iter(|| sim.advance(f64::INFINITY).unwrap())
                });
                group.finish();
            }
        }
    }
}

criterion_group!(sph, benches);
criterion_main!(sph);
