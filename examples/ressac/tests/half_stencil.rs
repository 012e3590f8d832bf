//! The half-stencil sweep of the interaction pass (each fluid pair evaluated once, both
//! particles given their share) against the gather (each pair evaluated from both sides):
//! the same dv/dt, dρ/dt, neighbour counts and time-step quantities on a moving 2D dam break
//! and a 3D dam break against a box (and in the two-phase pass on the obstacle case with
//! air), the blocks of one colour writing disjoint particles,
//! every pair met exactly once on neighbour grids of 1 to 3 cells per support (the same sums
//! to rounding on two of them), and bitwise the same results on 1 and 2 threads.

use ressac_core::force::{ForceModel, PassOutput, PassStats};
use ressac_core::neighbours::{brute_force_pairs, CellGrid};
use ressac_core::simulation::Simulation;
use ressac_core::vector::Vector;
use ressac_core::{DVec2, DVec3, Scene};
use ressac_examples::scenes::scene_text;
use ressac_examples::{link_plugins, recommended_set};

fn scene(text: &str, overrides: &[String]) -> Scene {
    link_plugins();
    let mut all = recommended_set().expect("the recommended set parses");
    // The f64 passes (the single-precision tests override this).
    all.push("run.pair_precision=\"F64\"".into());
    all.extend(overrides.iter().cloned());
    Scene::from_toml(text, &all).expect("the scene parses")
}

/// The 2D dam break at a/20, advanced to t = 0.15 s (the surge is running, the
/// neighbourhoods are disordered).
fn dam_break_2d(traversal: &str) -> (Scene, Simulation<DVec2>) {
    dam_break_2d_with(traversal, 1)
}

/// [`dam_break_2d`] on a neighbour grid of `cells` cells per support.
fn dam_break_2d_with(traversal: &str, cells: usize) -> (Scene, Simulation<DVec2>) {
    let s = scene(
        scene_text("dam_break.toml"),
        &[
            "resolution.spacing=0.0073".into(),
            format!("run.pair_traversal=\"{traversal}\""),
            format!("run.cells_per_support={cells}"),
        ],
    );
    let mut sim = s.build_2d().expect("the dam break builds");
    while sim.time < 0.15 {
        sim.advance(0.15).expect("the dam break runs");
    }
    (s, sim)
}

/// The SPHERIC 2 dam break against a box at dx = 0.08 m, advanced to t = 0.1 s.
fn dam_break_3d(traversal: &str) -> (Scene, Simulation<DVec3>) {
    dam_break_3d_with(traversal, 2)
}

/// [`dam_break_3d`] on a neighbour grid of `cells` cells per support.
fn dam_break_3d_with(traversal: &str, cells: usize) -> (Scene, Simulation<DVec3>) {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/spheric2_dam_break_3d.toml"
    ))
    .expect("the SPHERIC 2 scene is shipped");
    let s = scene(
        &text,
        &[
            "resolution.spacing=0.08".into(),
            format!("run.pair_traversal=\"{traversal}\""),
            format!("run.cells_per_support={cells}"),
        ],
    );
    let mut sim = s.build_3d().expect("the 3D scene builds");
    while sim.time < 0.1 {
        sim.advance(0.1).expect("the 3D scene runs");
    }
    (s, sim)
}

/// The obstacle case with air as particles (`obstacle_two_phase.toml`) at a/10, advanced
/// to t = 0.1 s (the surge is running; air and water meet over the whole interface).
fn two_phase_obstacle(traversal: &str) -> (Scene, Simulation<DVec2>) {
    link_plugins();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/obstacle_two_phase.toml"
    ))
    .expect("the two-phase obstacle scene is shipped");
    let overrides = [
        "resolution.spacing=0.0146".to_string(),
        format!("run.pair_traversal=\"{traversal}\""),
    ];
    let s = Scene::from_toml(&text, &overrides).expect("the scene parses");
    let mut sim = s.build_2d().expect("the two-phase scene builds");
    assert!(sim.system.particles.air_count() > 0);
    while sim.time < 0.1 {
        sim.advance(0.1).expect("the two-phase scene runs");
    }
    (s, sim)
}

struct Evaluation<V> {
    acceleration: Vec<V>,
    density_rate: Vec<f64>,
    neighbours: Vec<u32>,
    stats: PassStats,
}

fn evaluate<V: Vector>(force: &dyn ForceModel<V>, sim: &Simulation<V>) -> Evaluation<V> {
    let n = sim.system.particles.position.len();
    let mut out = Evaluation {
        acceleration: vec![V::ZERO; n],
        density_rate: vec![0.0; n],
        neighbours: vec![0; n],
        stats: PassStats::default(),
    };
    let input = sim
        .system
        .pass_input(sim.system.body_acceleration(sim.time));
    out.stats = force.evaluate(
        &input,
        &mut PassOutput {
            acceleration: &mut out.acceleration,
            density_rate: &mut out.density_rate,
            neighbours: &mut out.neighbours,
        },
    );
    out
}

/// The two traversals on one state: the same sums to rounding, the same counts.
fn assert_same_sums<V: Vector>(gather: &Evaluation<V>, half: &Evaluation<V>, nf: usize) {
    let scale_a = gather.acceleration[..nf]
        .iter()
        .map(|a| a.norm())
        .fold(0.0, f64::max);
    let scale_d = gather.density_rate[..nf]
        .iter()
        .map(|d| d.abs())
        .fold(0.0, f64::max);
    assert!(
        scale_a > 1.0 && scale_d > 1.0,
        "a moving flow: {scale_a} {scale_d}"
    );
    for i in 0..nf {
        let da = (gather.acceleration[i] - half.acceleration[i]).norm();
        let dd = (gather.density_rate[i] - half.density_rate[i]).abs();
        assert!(
            da <= 1e-11 * scale_a && dd <= 1e-11 * scale_d,
            "particle {i}: dv/dt {:?} against {:?}, dρ/dt {} against {}",
            gather.acceleration[i],
            half.acceleration[i],
            gather.density_rate[i],
            half.density_rate[i]
        );
    }
    assert_eq!(gather.neighbours[..nf], half.neighbours[..nf]);
    assert_eq!(gather.stats.interactions, half.stats.interactions);
    assert_eq!(gather.stats.min_neighbours, half.stats.min_neighbours);
    let relative = |a: f64, b: f64| (a - b).abs() / a.abs().max(1e-300);
    assert!(relative(gather.stats.max_signal_speed, half.stats.max_signal_speed) < 1e-12);
    assert!(relative(gather.stats.max_acceleration, half.stats.max_acceleration) < 1e-11);
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
        .install(f)
}

fn assert_bitwise<V: Vector>(a: &Evaluation<V>, b: &Evaluation<V>) {
    assert!(
        a.acceleration == b.acceleration,
        "dv/dt differs between thread counts"
    );
    assert!(
        a.density_rate
            .iter()
            .zip(&b.density_rate)
            .all(|(x, y)| x.to_bits() == y.to_bits()),
        "dρ/dt differs between thread counts"
    );
    assert_eq!(a.stats, b.stats);
}

/// Both traversals on the gather run's state give the same sums, and the half-stencil
/// sweep the same bits on 1 and 2 threads.
fn check_traversals<V: Vector>(gather_sim: &Simulation<V>, half_sim: &Simulation<V>) {
    let nf = gather_sim.system.particles.fluid_count;
    let gather = evaluate(&*gather_sim.system.force, gather_sim);
    let half = evaluate(&*half_sim.system.force, gather_sim);
    assert_same_sums(&gather, &half, nf);
    let one = in_pool(1, || evaluate(&*half_sim.system.force, gather_sim));
    let two = in_pool(2, || evaluate(&*half_sim.system.force, gather_sim));
    assert_bitwise(&one, &two);
    assert_bitwise(&one, &half);
}

#[test]
fn half_stencil_sweep_gives_the_gather_sums_in_2d_on_any_thread_count() {
    check_traversals(&dam_break_2d("Gather").1, &dam_break_2d("HalfStencil").1);
}

#[test]
fn two_phase_half_stencil_sweep_gives_the_gather_sums_on_any_thread_count() {
    // The two-phase pass's pair terms (volume-weighted pressure force and continuity,
    // diffusion within a phase, viscosity across) in their two-sided form.
    check_traversals(
        &two_phase_obstacle("Gather").1,
        &two_phase_obstacle("HalfStencil").1,
    );
}

#[test]
fn half_stencil_sweep_gives_the_gather_sums_in_3d_on_any_thread_count() {
    check_traversals(&dam_break_3d("Gather").1, &dam_break_3d("HalfStencil").1);
}

/// Every pair of the stencil once, and the blocks of one colour write disjoint particles.
fn check_sweep<V: Vector>(grid: &CellGrid, positions: &[V], nf: usize, radius: f64) {
    let mut found = Vec::new();
    for phase in grid.half_sweep_phases() {
        let mut owner = vec![usize::MAX; nf];
        for (b, block) in phase.iter().enumerate() {
            for range in grid.half_sweep_write_set(block) {
                for k in range {
                    assert_eq!(owner[k], usize::MAX, "particle {k} written by two blocks");
                    owner[k] = b;
                }
            }
            grid.for_each_half_stencil(block, |i, own, ahead| {
                for j in std::iter::once(own).chain(ahead.iter().cloned()).flatten() {
                    assert_eq!(owner[i], b, "particle {i} outside its block's write set");
                    assert_eq!(owner[j], b, "particle {j} outside the block's write set");
                    if (positions[i] - positions[j]).norm_squared() < radius * radius {
                        found.push((i.min(j), i.max(j)));
                    }
                }
            });
        }
    }
    found.sort_unstable();
    let expected = brute_force_pairs(&positions[..nf], radius);
    assert_eq!(found.len(), expected.len(), "pairs met once each");
    assert_eq!(found, expected);
}

#[test]
fn half_stencil_blocks_meet_every_pair_once_and_write_disjoint_particles() {
    // Every grid reach: the blocks, their colours and the rows ahead depend on it.
    for cells in 1..=3 {
        let (_, sim) = dam_break_2d_with("HalfStencil", cells);
        assert_eq!(sim.system.grid.reach(), cells);
        let nf = sim.system.particles.fluid_count;
        let radius = sim.system.force.support_radius();
        check_sweep(&sim.system.grid, &sim.system.particles.position, nf, radius);
        let (_, sim) = dam_break_3d_with("HalfStencil", cells);
        assert_eq!(sim.system.grid.reach(), cells);
        let nf = sim.system.particles.fluid_count;
        let radius = sim.system.force.support_radius();
        check_sweep(&sim.system.grid, &sim.system.particles.position, nf, radius);
    }
}

#[test]
fn the_grid_reach_changes_the_sums_only_by_rounding() {
    // One state of the running 2D dam break evaluated on a grid of two cells per support,
    // then sorted into a grid of one cell per support and evaluated again (walls and fluid
    // pairs): the same pairs, so each fluid particle's dv/dt and dρ/dt agree to rounding and
    // its neighbour count exactly.
    use ressac_core::integrator::OdeSystem;
    let (_, mut sim) = dam_break_2d_with("HalfStencil", 2);
    let reach_one = dam_break_scene_grid(1);
    assert_eq!((sim.system.grid.reach(), reach_one.reach()), (2, 1));
    let by_id = |sim: &mut Simulation<DVec2>| {
        let t = sim.time;
        sim.system.evaluate(t).expect("the pass evaluates");
        let p = &sim.system.particles;
        let mut rows: Vec<(u32, DVec2, f64, u32)> = (0..p.fluid_count)
            .map(|i| {
                (
                    p.id[i],
                    p.acceleration[i],
                    p.density_rate[i],
                    p.neighbours[i],
                )
            })
            .collect();
        rows.sort_unstable_by_key(|r| r.0);
        rows
    };
    let two = by_id(&mut sim);
    sim.system.grid = reach_one;
    sim.system
        .sort(true, &mut Vec::new(), &mut Vec::new(), &mut |_, _| {})
        .expect("the particles lie in the grid");
    let one = by_id(&mut sim);
    let scale_a = one.iter().map(|r| r.1.length()).fold(0.0, f64::max);
    let scale_d = one.iter().map(|r| r.2.abs()).fold(0.0, f64::max);
    assert!(
        scale_a > 1.0 && scale_d > 1.0,
        "a moving state ({scale_a}, {scale_d})"
    );
    let mut moved = 0;
    for (a, b) in one.iter().zip(&two) {
        assert_eq!(
            (a.0, a.3),
            (b.0, b.3),
            "particle {} and its neighbour count",
            a.0
        );
        assert!(
            (a.1 - b.1).length() <= 1e-11 * scale_a,
            "dv/dt of particle {}",
            a.0
        );
        assert!(
            (a.2 - b.2).abs() <= 1e-11 * scale_d,
            "dρ/dt of particle {}",
            a.0
        );
        moved += usize::from(a.1 != b.1 || a.2 != b.2);
    }
    // Another order of the additions: some sums must differ in their last bits, or this
    // test compared a grid with itself.
    assert!(moved > 0, "the two grids gave bitwise the same sums");
}

/// The neighbour grid of the 2D dam break's scene with `cells` cells per support.
fn dam_break_scene_grid(cells: usize) -> CellGrid {
    let s = scene(
        scene_text("dam_break.toml"),
        &[
            "resolution.spacing=0.0073".into(),
            format!("run.cells_per_support={cells}"),
        ],
    );
    s.build_2d().expect("the dam break builds").system.grid
}

/// The largest |dv/dt| and |dρ/dt| of `e`'s fluid particles.
fn scales<V: Vector>(e: &Evaluation<V>, nf: usize) -> (f64, f64) {
    let a = e.acceleration[..nf]
        .iter()
        .map(|a| a.norm())
        .fold(0.0, f64::max);
    let d = e.density_rate[..nf]
        .iter()
        .map(|d| d.abs())
        .fold(0.0, f64::max);
    (a, d)
}

/// The single-precision pass (`run.pair_precision = "F32"`) on the state of an `f64` run:
/// its sums follow the `f64` half-stencil sweep's to `f32` rounding (bounds about five times
/// the largest difference measured), it is not the `f64` pass under another name, it meets
/// the same pairs but for a few on the support's edge, and it gives the same bits on 1 and
/// 2 threads.
fn check_single_precision<V: Vector>(
    sim: &Simulation<V>,
    single: &dyn ForceModel<V>,
    bound_acceleration: f64,
    bound_density_rate: f64,
) {
    let nf = sim.system.particles.fluid_count;
    let double = evaluate(&*sim.system.force, sim);
    let one = in_pool(1, || evaluate(single, sim));
    let two = in_pool(2, || evaluate(single, sim));
    assert_bitwise(&one, &two);
    assert!(single.describe().contains("f32"), "{}", single.describe());
    let (scale_a, scale_d) = scales(&double, nf);
    let (mut worst_a, mut worst_d) = (0.0f64, 0.0f64);
    for i in 0..nf {
        worst_a = worst_a.max((double.acceleration[i] - one.acceleration[i]).norm() / scale_a);
        worst_d = worst_d.max((double.density_rate[i] - one.density_rate[i]).abs() / scale_d);
    }
    println!(
        "largest f32 − f64 difference: dv/dt {worst_a:.2e}, dρ/dt {worst_d:.2e} of the largest"
    );
    assert!(
        worst_a > 0.0 && worst_d > 0.0,
        "the F32 pass gave the f64 bits"
    );
    assert!(
        worst_a < bound_acceleration && worst_d < bound_density_rate,
        "f32 against f64: dv/dt {worst_a:.2e}, dρ/dt {worst_d:.2e} of the largest"
    );
    let pairs = double.stats.interactions as f64;
    let missed = (double.stats.interactions as f64 - one.stats.interactions as f64).abs();
    assert!(missed <= 1e-4 * pairs, "{missed} of {pairs} pairs differ");
    let relative = |a: f64, b: f64| (a - b).abs() / a.abs();
    assert!(relative(double.stats.max_signal_speed, one.stats.max_signal_speed) < 1e-5);
}

fn single_precision_scene(text: &str, spacing: &str) -> Scene {
    scene(
        text,
        &[
            format!("resolution.spacing={spacing}"),
            "run.pair_precision=\"F32\"".into(),
        ],
    )
}

#[test]
fn single_precision_pass_follows_the_f64_sums_in_2d_on_any_thread_count() {
    let (_, sim) = dam_break_2d("HalfStencil");
    let single = single_precision_scene(scene_text("dam_break.toml"), "0.0073");
    let single = single
        .build_2d()
        .expect("the F32 dam break builds")
        .system
        .force;
    check_single_precision(&sim, &*single, 1.5e-5, 1e-4);
}

#[test]
fn single_precision_pass_follows_the_f64_sums_in_3d_on_any_thread_count() {
    let (_, sim) = dam_break_3d("HalfStencil");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/spheric2_dam_break_3d.toml"
    ))
    .expect("the SPHERIC 2 scene is shipped");
    let single = single_precision_scene(&text, "0.08");
    let single = single
        .build_3d()
        .expect("the F32 3D scene builds")
        .system
        .force;
    check_single_precision(&sim, &*single, 1.5e-5, 1e-4);
}
