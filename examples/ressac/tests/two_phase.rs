//! Two-phase SPH (air and water as particles): air over water at rest keeps both phases'
//! hydrostatic pressure, a flat interface and small spurious speeds; each phase's mass is
//! conserved; the dam break with air follows the single-phase front and Martin & Moyce; the
//! scene checks refuse what does not hold two phases.

mod common;

use common::{gauges, scenes, temp_dir};
use ressac_core::run::run_scene;
use ressac_core::simulation::Simulation;
use ressac_core::{DVec2, Scene};
use ressac_examples::validate::{
    air_set, two_phase_smoothing, AIR_SPACING_FACTOR, TWO_PHASE_SMOOTHING_RATIO,
};
use ressac_examples::{link_plugins, load_scene, metrics};

const G: f64 = 9.81;

/// A closed 2D tank `width` × `height` with water `depth` deep and air above it.
fn air_over_water(width: f64, height: f64, depth: f64, spacing: f64, end_time: f64) -> String {
    air_over_water_in(&[width, height], depth, spacing, end_time)
}

/// A closed tank of inner `size` (2 or 3 axes, the last vertical) with water `depth` deep
/// and air above it, Ressac's set with generalised walls.
fn air_over_water_in(size: &[f64], depth: f64, spacing: f64, end_time: f64) -> String {
    let dimension = size.len();
    let list = |values: &[f64]| {
        let items: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
        format!("[{}]", items.join(", "))
    };
    let mut gravity = vec![0.0; dimension];
    gravity[dimension - 1] = -G;
    let mut water_top = size.to_vec();
    water_top[dimension - 1] = depth;
    format!(
        r#"
name = "air_over_water"
dimension = {dimension}
[physics]
gravity = {gravity}
density = 1000.0
kinematic_viscosity = 1.0e-6
[resolution]
spacing = {spacing}
smoothing_ratio = 1.6
[tank]
size = {size}
roof = true
[[fluid]]
min = {origin}
max = {water_top}
[air]
[air.eos]
type = "Tait"
gamma = 1.4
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
end_time = {end_time}
cfl = 0.5
"#,
        gravity = list(&gravity),
        size = list(size),
        origin = list(&vec![0.0; dimension]),
        water_top = list(&water_top),
    )
}

fn build(text: &str, overrides: &[&str]) -> (Scene, Simulation<DVec2>) {
    link_plugins();
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let scene = Scene::from_toml(text, &overrides).expect("valid scene");
    let sim = scene.build_2d().expect("simulation");
    (scene, sim)
}

/// What the state of air over water at rest shows.
#[derive(Debug)]
struct RestState {
    max_water_speed: f64,
    max_air_speed: f64,
    /// Highest and lowest top of the water over the columns away from the side walls.
    interface: (f64, f64),
    /// Largest |p − p_roof − p_hydrostatic| / (ρ_w g depth) of the water and of the air
    /// particles more than 3 dx from the walls and the interface (p_roof: the air's mean
    /// pressure level).
    water_pressure_error: f64,
    air_pressure_error: f64,
    /// The air's mean pressure level p_roof, Pa: a closed tank's drift (docs/two-phase.md).
    roof_level: f64,
}

fn rest_state(scene: &Scene, sim: &Simulation<DVec2>, depth: f64) -> RestState {
    let p = &sim.system.particles;
    let dx = scene.resolution.spacing;
    let (width, height) = (scene.tank.size[0], scene.tank.size[1]);
    let rho_w = scene.physics.density;
    let rho_a = scene.air.as_ref().unwrap().density;
    let scale = rho_w * G * depth;
    // The hydrostatic pressure at height y above the pressure at the roof.
    let hydrostatic = |y: f64| {
        if y > depth {
            rho_a * G * (height - y)
        } else {
            rho_a * G * (height - depth) + rho_w * G * (depth - y)
        }
    };
    let interior = |i: usize| {
        let x = p.position[i];
        let clear_of_interface = (x.y - depth).abs() > 3.0 * dx;
        x.x > 3.0 * dx
            && x.x < width - 3.0 * dx
            && x.y > 3.0 * dx
            && x.y < height - 3.0 * dx
            && clear_of_interface
    };
    // The pressure at the roof is the air's (a closed tank's level is set by the air's
    // density): the mean of p − hydrostatic over the air away from walls and interface.
    let air: Vec<usize> = (0..p.fluid_count)
        .filter(|&i| p.is_air(i) && interior(i))
        .collect();
    let roof = air
        .iter()
        .map(|&i| p.pressure[i] - hydrostatic(p.position[i].y))
        .sum::<f64>()
        / air.len() as f64;
    let mut state = RestState {
        max_water_speed: 0.0,
        max_air_speed: 0.0,
        interface: (f64::INFINITY, f64::NEG_INFINITY),
        water_pressure_error: 0.0,
        air_pressure_error: 0.0,
        roof_level: roof,
    };
    let columns = (width / dx).round() as usize;
    let mut tops = vec![f64::NEG_INFINITY; columns];
    for i in 0..p.fluid_count {
        let x = p.position[i];
        let speed = p.velocity[i].length();
        let error = (p.pressure[i] - roof - hydrostatic(x.y)).abs() / scale;
        if p.is_air(i) {
            state.max_air_speed = state.max_air_speed.max(speed);
            if interior(i) {
                state.air_pressure_error = state.air_pressure_error.max(error);
            }
        } else {
            state.max_water_speed = state.max_water_speed.max(speed);
            let column = ((x.x / dx) as usize).min(columns - 1);
            tops[column] = tops[column].max(x.y + 0.5 * dx);
            if interior(i) {
                state.water_pressure_error = state.water_pressure_error.max(error);
            }
        }
    }
    for &top in &tops[3..columns - 3] {
        state.interface = (state.interface.0.min(top), state.interface.1.max(top));
    }
    state
}

fn run_to<V: ressac_core::Vector>(sim: &mut Simulation<V>, end: f64) {
    while sim.time < end - 1e-12 {
        sim.advance(end).expect("the run completes");
    }
}

fn phase_masses<V: ressac_core::Vector>(sim: &Simulation<V>) -> (f64, f64) {
    let p = &sim.system.particles;
    (0..p.fluid_count).fold((0.0, 0.0), |(water, air), i| {
        if p.is_air(i) {
            (water, air + p.mass[i])
        } else {
            (water + p.mass[i], air)
        }
    })
}

/// Air over water at rest in a closed tank 0.12 × 0.2 m, 0.1 m of water, dx = 0.01 m, for
/// 2 s, with the two-phase set (Ressac's set at h = 2 dx, generalised walls, the air's
/// default sound speed). The pressure level is the air's at the roof (a closed tank's level
/// is the air's). Measured: see docs/two-phase.md, "Air over water at rest". At Ressac's
/// single-phase h = 1.6 dx the same tank reached 1.8 % (water) and 23 % (air) of √(g d) while
/// the particles along the interface rearranged, for about 1.5 s.
#[test]
fn air_over_water_stays_at_rest() {
    check_air_over_water_at_rest(&["run.relaxation_time=0.15"], 12 * 10, Settling::Relaxed);
}

/// The same tank started from its lattice without the relaxation: the initial state's
/// pressure waves move both phases at up to 3.5 % of √(g d) in the first 0.04 s (see
/// [`Settling::StartUp`]), and the bounds of the relaxed start hold from 0.05 s on.
#[test]
fn air_over_water_without_relaxation_settles_within_0_05_s() {
    check_air_over_water_at_rest(&[], 12 * 10, Settling::StartUp);
}

/// The same tank with the air on a lattice 1.5 times coarser than the water's
/// (`air.spacing_factor = 1.5`, the two-phase set's): 8 × 7 air particles fitted to the
/// 0.12 × 0.1 m above the water (a step of 0.015 × 0.0143 m). The coarser air settles
/// first: after the start-up of the fine air, its lattice and the water's rearrange where
/// they meet, with the air's speeds up to 6.0 % of √(g d) near 0.47 s and a step of the
/// pressure level by 30 Pa over 0.45–0.55 s (measured every 0.01 s); from 0.6 s the bounds
/// are those of the fine air (water 0.2–0.63 %, air under 0.3 %, the level within 0.3 Pa;
/// docs/two-phase.md).
#[test]
fn coarse_air_over_water_stays_at_rest() {
    check_air_over_water_at_rest(&["air.spacing_factor=1.5"], 8 * 7, Settling::Until(0.6));
}

/// The coarser air relaxed for 0.6 s before t = 0: the lattices' rearrangement happens
/// during the relaxation, and the bounds hold from the start.
#[test]
fn relaxed_coarse_air_over_water_stays_at_rest() {
    check_air_over_water_at_rest(
        &["air.spacing_factor=1.5", "run.relaxation_time=0.6"],
        8 * 7,
        Settling::Relaxed,
    );
}

/// How long a tank may take to settle before the 1 % bound on its speeds and the steady
/// pressure level apply.
#[derive(Clone, Copy)]
enum Settling {
    /// The lattice's start-up only: over the first 0.05 s the pressure waves of the initial
    /// state reach 3.5 % of √(g d) (measured every 0.01 s: 3.1 % in the water and 3.5 % in
    /// the air at 0.01–0.02 s, under 1 % from 0.05 s); they may reach 5 %. The level is
    /// taken at 0.5 s.
    StartUp,
    /// A relaxed start (`run.relaxation_time`): the 1 % bound from the first sample on,
    /// the level taken at 0.5 s.
    Relaxed,
    /// Until this time the speeds may reach 8 % of √(g d); the level is taken then.
    Until(f64),
}

/// The coarse air lattice fills the obstacle tank's free space box by box (the tank cut at
/// the faces of the water column and the obstacle): the air particles' volumes add up to the
/// free area, `ressac check` counts them, and none lies closer to a water or wall particle
/// than half of each lattice's step, f dx / 4 + dx / 2 at the least (a fitted box's step
/// may shrink to half of f dx).
#[test]
fn coarse_air_fills_the_free_space_and_keeps_clear_of_the_water_and_walls() {
    link_plugins();
    let text = std::fs::read_to_string(scenes().join("obstacle_two_phase.toml")).unwrap();
    for factor in [1.25, AIR_SPACING_FACTOR, 1.7, 2.0] {
        let overrides = [format!("air.spacing_factor={factor:?}")];
        let scene = Scene::from_toml(&text, &overrides).expect("valid scene");
        let dx = scene.resolution.spacing;
        let sites = scene.air_sites::<DVec2>();
        let area: f64 = sites.iter().map(|(_, v)| v).sum();
        let tank = scene.tank.size[0] * scene.tank.size[1];
        let taken: f64 = scene
            .fluid
            .iter()
            .chain(&scene.obstacles)
            .map(|b| (b.max[0] - b.min[0]) * (b.max[1] - b.min[1]))
            .sum();
        assert!(
            (area - (tank - taken)).abs() < 1e-9 * tank,
            "f = {factor}: the air's volumes add up to {area} m², the free area is {} m²",
            tank - taken
        );
        let sim = scene.build_2d().expect("the scene builds");
        let p = &sim.system.particles;
        assert_eq!(p.air_count(), sites.len());
        assert_eq!(scene.size_estimate().air_particles, sites.len() as f64);
        let (air, other): (Vec<usize>, Vec<usize>) = (0..p.len()).partition(|&i| p.is_air(i));
        let nearest = air
            .iter()
            .map(|&i| {
                other
                    .iter()
                    .map(|&j| (p.position[i] - p.position[j]).length())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::INFINITY, f64::min);
        let least = 0.25 * factor * dx + 0.5 * dx;
        assert!(
            nearest >= least * (1.0 - 1e-9),
            "f = {factor}: an air particle {:.3} dx from water or wall (least {:.3} dx)",
            nearest / dx,
            least / dx
        );
    }
}

/// Runs the closed tank of [`air_over_water_stays_at_rest`] with `overrides` for 2 s and
/// checks it every 0.01 s: the interface flat within dx/2, both phases hydrostatic, speeds
/// below 1 % of √(g d) (after `settling`), the pressure level steady, each phase's mass
/// kept.
fn check_air_over_water_at_rest(overrides: &[&str], expected_air: usize, settling: Settling) {
    let (speed_bound_until, settling_bound, level_from) = match settling {
        Settling::StartUp => (0.05, 0.05, 0.5),
        Settling::Relaxed => (0.0, 0.01, 0.5),
        Settling::Until(t) => (t, 0.08, t),
    };
    let (width, height, depth, dx) = (0.12, 0.2, 0.1, 0.01);
    let two_phase_h = two_phase_smoothing();
    let mut all = vec![two_phase_h.as_str()];
    all.extend_from_slice(overrides);
    let (scene, mut sim) = build(&air_over_water(width, height, depth, dx, 2.0), &all);
    let air_count = sim.system.particles.air_count();
    assert_eq!(
        air_count, expected_air,
        "the air fills the tank above the water"
    );
    // `ressac check` counts them from the geometry before the run.
    assert_eq!(scene.size_estimate().air_particles, air_count as f64);
    let masses = phase_masses(&sim);
    let reference_speed = (G * depth).sqrt();
    let mut settled_level = None;
    let mut t = 0.0;
    // Every 0.01 s: a start-up or settling peak lasts a few hundredths of a second.
    while t < 2.0 - 1e-9 {
        t += 0.01;
        run_to(&mut sim, t);
        let state = rest_state(&scene, &sim, depth);
        let context = format!("t = {t:.2} s: {state:?}");
        if std::env::var("TWO_PHASE_DEBUG").is_ok() {
            eprintln!("{context}");
        }
        assert!(
            (state.interface.0 - depth).abs() <= 0.5 * dx
                && (state.interface.1 - depth).abs() <= 0.5 * dx,
            "the interface is flat within dx/2: {context}"
        );
        if t > 0.25 {
            assert!(
                state.water_pressure_error < 0.02 && state.air_pressure_error < 0.005,
                "hydrostatic pressure in both phases: {context}"
            );
        }
        let speed_bound = if t < speed_bound_until - 1e-9 {
            settling_bound
        } else {
            0.01
        };
        assert!(
            state.max_water_speed < speed_bound * reference_speed
                && state.max_air_speed < speed_bound * reference_speed,
            "spurious speeds below {} % of √(g d) in both phases: {context}",
            100.0 * speed_bound
        );
        // The closed tank's pressure level, once settled, drifts by under 1 % of ρ_w g d
        // (measured: 2.5 Pa of 981 from 0.5 to 2 s).
        if t > level_from - 1e-9 {
            let settled = *settled_level.get_or_insert(state.roof_level);
            assert!(
                (state.roof_level - settled).abs() < 0.01 * 1000.0 * G * depth,
                "the air's pressure level {} Pa drifted from {settled} Pa at {level_from} s: {context}",
                state.roof_level
            );
        }
    }
    let (water, air) = phase_masses(&sim);
    assert!(
        (water - masses.0).abs() <= 1e-12 * masses.0 && (air - masses.1).abs() <= 1e-12 * masses.1,
        "each phase keeps its mass: water {water} (was {}), air {air} (was {})",
        masses.0,
        masses.1
    );
}

/// The two-phase pass conserves momentum between the phases: the pair force
/// `V_i V_j (p_i + p_j) ∇_i W_ij` and the viscous term are antisymmetric, so over the fluid
/// pairs alone (walls left out) Σ m_i (dv_i/dt − g) vanishes, with the water and air
/// particles' masses 1000 times apart. A force in the single-phase form `m_j (p_j/ρ_j²)…` on
/// one side only would leave it at the size of the largest single force.
#[test]
fn two_phase_pass_conserves_momentum_across_the_interface() {
    use ressac_core::force::PassOutput;
    let (_, mut sim) = build(&air_over_water(0.2, 0.2, 0.1, 0.01, 1.0), &[]);
    let n = sim.system.particles.len();
    // A disordered state: random velocities and densities 1 % apart.
    let mut seed = 12345u64;
    let mut random = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let p = &mut sim.system.particles;
    for i in 0..p.fluid_count {
        p.velocity[i] = DVec2::new(random(), random());
        p.density[i] *= 1.0 + 0.02 * random();
        p.pressure[i] *= 1.0 + 0.2 * random();
    }
    let gravity = DVec2::new(0.0, -G);
    let mut input = sim.system.pass_input(gravity);
    input.boundary_in_sums = false;
    let (mut acceleration, mut density_rate, mut neighbours) =
        (vec![DVec2::ZERO; n], vec![0.0; n], vec![0u32; n]);
    let mut output = PassOutput {
        acceleration: &mut acceleration,
        density_rate: &mut density_rate,
        neighbours: &mut neighbours,
    };
    sim.system.force.evaluate(&input, &mut output);
    let p = &sim.system.particles;
    let (mut total, mut largest) = (DVec2::ZERO, 0.0f64);
    for (a, m) in acceleration.iter().zip(&p.mass).take(p.fluid_count) {
        let force = (*a - gravity) * *m;
        total += force;
        largest = largest.max(force.length());
    }
    assert!(
        total.length() < 1e-10 * largest * p.fluid_count as f64,
        "Σ m (a − g) = {total:?} against the largest force {largest:.3e}"
    );
}

#[test]
fn scenes_with_air_that_cannot_hold_two_phases_are_refused() {
    link_plugins();
    let base = air_over_water(0.2, 0.2, 0.1, 0.01, 1.0);
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "an open tank",
            base.replacen("roof = true", "roof = false", 1),
            vec!["tank.roof", "closed tank"],
        ),
        (
            "air heavier than the water",
            base.replacen("[air]\n", "[air]\ndensity = 1200.0\n", 1),
            vec!["air.density", "lighter than the water"],
        ),
        (
            "a negative air sound speed",
            base.replacen("[air]\n", "[air]\nsound_speed = -3.0\n", 1),
            vec!["air.sound_speed"],
        ),
        (
            "an air lattice finer than the water's",
            base.replacen("[air]\n", "[air]\nspacing_factor = 0.5\n", 1),
            vec!["air.spacing_factor", "0.5", "from 1 to 2"],
        ),
        (
            "an air lattice too coarse for the kernel",
            base.replacen("[air]\n", "[air]\nspacing_factor = 3.0\n", 1),
            vec!["air.spacing_factor", "3", "from 1 to 2"],
        ),
        (
            "particle shifting",
            format!("{base}\n[particle_shifting]\ntype = \"Fickian\"\ncoefficient = 0.5\n"),
            vec!["particle_shifting", "two-phase"],
        ),
        (
            "an air law with a bad exponent",
            base.replacen("gamma = 1.4", "gamma = 0.5", 1),
            vec!["air.eos.gamma"],
        ),
    ];
    for (what, text, expected) in cases {
        let message = match Scene::from_toml(&text, &[]) {
            Ok(_) => panic!("{what}: the scene was accepted"),
            Err(e) => e.to_string(),
        };
        for part in expected {
            assert!(message.contains(part), "{what}: {message:?} lacks {part:?}");
        }
    }
    let dynamic = base.replacen(
        "type = \"GeneralisedWall\"",
        "type = \"DynamicBoundary\"",
        1,
    );
    let scene = Scene::from_toml(&dynamic, &[]).expect("valid until built");
    let message = scene
        .build_2d()
        .err()
        .expect("refused at build")
        .to_string();
    assert!(
        message.contains("wall.type") && message.contains("GeneralisedWall"),
        "{message}"
    );
}

/// Two front series `(t, x)` sampled at the same gauge times, compared where the reference's
/// front satisfies `keep`: the number of samples, and the RMS and the largest of their
/// difference in units of `a`.
fn fronts_apart(
    reference: &[(f64, f64)],
    other: &[(f64, f64)],
    a: f64,
    keep: impl Fn(f64) -> bool,
) -> (usize, f64, f64) {
    let apart: Vec<f64> = reference
        .iter()
        .zip(other)
        .filter(|((_, x), _)| keep(*x))
        .map(|((t, x), (s, y))| {
            assert!((t - s).abs() < 1e-9, "gauge times {t} and {s}");
            (y - x) / a
        })
        .collect();
    let rms = (apart.iter().map(|d| d * d).sum::<f64>() / apart.len().max(1) as f64).sqrt();
    let largest = apart.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    (apart.len(), rms, largest)
}

/// The dam break (a = 0.146 m) with Ressac's set at a/10 to 0.35 s, single-phase and with
/// air filling the tank, on the water's lattice and on the two-phase set's 1.5 times coarser
/// one: the air is pushed aside and the front still meets the single-phase bound against
/// Martin & Moyce. Measured (h = 2 dx): on the water's lattice, shifted error 0.0721 T
/// (single-phase 0.0533, bound 0.08), raw 0.154 (0.096: the front with air leads the
/// experiment by 0.136 T instead of 0.08), the two fronts 0.063 a RMS apart (at most
/// 0.094 a; bound one spacing, 0.1 a); on the coarser lattice 0.0710, 0.144 and 0.053 a
/// (at most 0.084 a); 0 particles outside; the three runs 11 s of one core (the air's
/// sound speed sets the step).
#[test]
fn two_phase_dam_break_front_follows_the_single_phase_one_and_martin_moyce() {
    link_plugins();
    let (a, dx, width) = (0.146, 0.0146, 0.584);
    let mut overrides = ressac_examples::recommended_set().unwrap();
    overrides.extend(
        [
            "resolution.spacing=0.0146",
            "run.end_time=0.35",
            "output.vtk_interval=0",
        ]
        .map(String::from),
    );
    // `air_spacing`: None single-phase, else the air lattice's factor.
    let front = |air_spacing: Option<f64>| {
        let mut overrides = overrides.clone();
        if let Some(factor) = air_spacing {
            overrides.push("air.eos={type=\"Tait\", gamma=1.4}".into());
            overrides.push("run.pair_precision=\"F64\"".into());
            overrides.push(two_phase_smoothing());
            overrides.push(format!("air.spacing_factor={factor:?}"));
        }
        let scene = load_scene(&scenes().join("dam_break.toml"), &overrides).unwrap();
        assert_eq!(scene.air.is_some(), air_spacing.is_some());
        let dir = temp_dir(&match air_spacing {
            Some(factor) => format!("dam-break-air-{factor}"),
            None => "dam-break-water".to_string(),
        });
        let outcome = run_scene(&scene, &dir, &mut |_| {}).expect("run");
        assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
        assert_eq!(
            outcome.summary.diagnostics.max_particles_outside_tank, 0,
            "air {air_spacing:?}"
        );
        gauges(&dir).series("x_front")
    };
    let water = front(None);
    for factor in [1.0, AIR_SPACING_FACTOR] {
        let with_air = front(Some(factor));
        let error = metrics::front_error(&with_air, a, 9.81, width).expect("front data");
        assert_eq!(error.reached, 14, "every station reached: {error:?}");
        assert!(
            error.shifted < 0.08,
            "air lattice {factor}: shifted front error {error:?}"
        );
        // The two fronts at the same gauge times, before the front reaches the far wall.
        let (samples, rms, largest) = fronts_apart(&water, &with_air, a, |x| x < width - dx);
        assert!(samples > 20, "{samples} common gauge times");
        if std::env::var("TWO_PHASE_DEBUG").is_ok() {
            eprintln!(
                "air lattice {factor}: {error:?}; fronts {rms:.4} a RMS apart, at most {largest:.4} a"
            );
        }
        assert!(
            rms < dx / a,
            "air lattice {factor}: the fronts {rms:.4} a RMS apart (bound one spacing, {:.3} a)",
            dx / a
        );
    }
}

/// A moving 3D case with the two-phase set's air: a small dam break (a = 0.05 m, tank
/// 4a × 4a, closed, dx = a/4, free-slip walls) in a tank 4 dx wide, against the same
/// dam break in 2D, to 0.15 s (the front near 3.6 a). Measured: the fronts 0.034 a RMS
/// apart (the 3D one ahead by 0.088 a at most, at 0.15 s; the quasi-2D runs of docs/3d.md
/// lead their 2D run the same way), shifted errors against Martin & Moyce 0.0627 (3D) and
/// 0.0635 (2D); 128 water, 285 air and 5 888 wall particles, 3 436 steps, 11 s of one core.
/// The mass is kept and no particle leaves the tank.
#[test]
fn two_phase_dam_break_in_3d_follows_the_2d_one() {
    link_plugins();
    let a = 0.05;
    let front = |dimension: usize| {
        // The validation's two-phase set for the dam break, then this case's own values.
        let mut overrides = air_set("dam_break");
        overrides.extend(
            [
                "resolution.spacing=0.0125",
                "run.end_time=0.15",
                "wall.free_slip=true",
                "output.vtk_interval=0",
                "output.surface_times=[]",
                "gauges=[{type=\"SurgeFront\", name=\"x_front\", max_height=0.025, stop_at=0.2}]",
            ]
            .map(String::from),
        );
        let scene_file = if dimension == 3 {
            overrides.push("tank.size=[0.2, 0.05, 0.2]".into());
            overrides.push("fluid=[{min=[0.0, 0.0, 0.0], max=[0.05, 0.05, 0.1]}]".into());
            "quasi_2d_dam_break_3d.toml"
        } else {
            overrides.push("tank.size=[0.2, 0.2]".into());
            overrides.push("fluid=[{min=[0.0, 0.0], max=[0.05, 0.1]}]".into());
            "dam_break.toml"
        };
        let scene = load_scene(&scenes().join(scene_file), &overrides).unwrap();
        assert_eq!(scene.dimension, dimension);
        let dir = temp_dir(&format!("dam-break-air-{dimension}d"));
        let outcome = run_scene(&scene, &dir, &mut |_| {}).expect("run");
        assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
        let summary = &outcome.summary;
        assert_eq!(
            summary.diagnostics.max_particles_outside_tank, 0,
            "{dimension}D"
        );
        assert!(
            summary.mass_error.abs() < 1e-12,
            "{dimension}D: mass error {}",
            summary.mass_error
        );
        gauges(&dir).series("x_front")
    };
    let (flat, deep) = (front(2), front(3));
    for (name, series) in [("2D", &flat), ("3D", &deep)] {
        let error = metrics::front_error(series, a, 9.81, 0.2).expect("front data");
        assert!(
            error.shifted < 0.08,
            "{name}: shifted front error {error:?}"
        );
    }
    let (samples, rms, largest) = fronts_apart(&flat, &deep, a, |_| true);
    assert!(samples >= 15, "{samples} common gauge times");
    if std::env::var("TWO_PHASE_DEBUG").is_ok() {
        eprintln!("3D against 2D: {rms:.4} a RMS, at most {largest:.4} a");
    }
    assert!(
        rms < 0.1,
        "the 3D front {rms:.4} a RMS from the 2D one (bound 0.1 a)"
    );
}

/// Air over water at rest in 3D: a closed tank 0.05 × 0.05 × 0.1 m, 0.05 m of water, dx =
/// 0.01 m (125 water and 125 air particles), Ressac's set, 0.3 s. Measured at 0.3 s: the top
/// water layer at 0.0448 m and the lowest air at 0.0556 m (the interface at 0.05 m); the
/// water's pressure within 3.4 % of ρ g d of the hydrostatic one from the air's level (mean
/// −0.4 %); the largest water speed at the checked times (every 0.05 s) 1.6–2.7 % of √(g d)
/// (bound 4 %; sampled every 0.01 s it peaks at 3.9 % at 0.02 s, the start-up); the air's
/// up to 27 % at 0.04 s and 17 % at 0.3 s (not checked: the first air layer settles at this
/// h = 1.6 dx, as in 2D); the air's level 80 Pa below the background by 0.3 s (the closed
/// tank's drift, docs/two-phase.md), which the check from the air's own level leaves out.
/// 18 s of one core.
#[test]
fn air_over_water_stays_at_rest_in_3d() {
    check_air_over_water_at_rest_in_3d(
        &[],
        RestIn3d {
            end_time: 0.3,
            sample_interval: 0.05,
            water_speed: 0.04,
            air_speed: None,
            water_pressure: 0.05,
        },
    );
}

/// The same tank with the two-phase set's h = 2 dx, relaxed for 0.6 s before t = 0
/// (`run.relaxation_time`), checked every 0.01 s to 0.5 s against the rest targets of the
/// 2D test (1 % of √(g d) in both phases). Measured to 1 s: the largest water speed 0.96 % of
/// √(g d) (at 0.25 s; 0.83 % over 0.6–1 s), the air's 0.64 % (at 0.4 s); unrelaxed at
/// h = 2 dx the start-up reaches 8.2 % (water) and 39 % (air) at 0.02 s, and relaxed at
/// h = 1.6 dx the air keeps 20–26 % (its first layer rearranges, as in 2D). 35 s of two
/// cores.
#[test]
fn relaxed_air_over_water_stays_at_rest_in_3d_at_h_2dx() {
    check_air_over_water_at_rest_in_3d(
        &["run.relaxation_time=0.6", "resolution.smoothing_ratio=2.0"],
        RestIn3d {
            end_time: 0.5,
            sample_interval: 0.01,
            water_speed: 0.01,
            air_speed: Some(0.01),
            water_pressure: 0.05,
        },
    );
}

/// What the 3D rest test runs and checks: bounds are fractions of √(g d) (speeds) and of
/// ρ g d (the water's pressure against hydrostatic at the end).
struct RestIn3d {
    end_time: f64,
    sample_interval: f64,
    water_speed: f64,
    air_speed: Option<f64>,
    water_pressure: f64,
}

fn check_air_over_water_at_rest_in_3d(overrides: &[&str], bounds: RestIn3d) {
    link_plugins();
    let (side, height, depth, dx) = (0.05, 0.1, 0.05, 0.01);
    let text = air_over_water_in(&[side, side, height], depth, dx, bounds.end_time);
    let overrides: Vec<String> = overrides.iter().map(|o| o.to_string()).collect();
    let scene = Scene::from_toml(&text, &overrides).expect("valid scene");
    let mut sim = scene.build_3d().expect("simulation");
    let p = &sim.system.particles;
    assert_eq!(p.air_count(), 125, "the air fills the tank above the water");
    let (water_mass, air_mass) = phase_masses(&sim);
    let reference_speed = (G * depth).sqrt();
    let mut t = 0.0;
    while t < bounds.end_time - 1e-9 {
        t += bounds.sample_interval;
        run_to(&mut sim, t);
        let p = &sim.system.particles;
        let fastest = |air: bool| {
            (0..p.fluid_count)
                .filter(|&i| p.is_air(i) == air)
                .map(|i| p.velocity[i].length())
                .fold(0.0, f64::max)
        };
        if std::env::var("TWO_PHASE_DEBUG").is_ok() {
            eprintln!(
                "t = {t:.2} s: water {:.4}, air {:.4} of √(g d)",
                fastest(false) / reference_speed,
                fastest(true) / reference_speed
            );
        }
        assert!(
            fastest(false) < bounds.water_speed * reference_speed,
            "t = {t:.2} s: largest water speed {} m/s",
            fastest(false)
        );
        if let Some(bound) = bounds.air_speed {
            assert!(
                fastest(true) < bound * reference_speed,
                "t = {t:.2} s: largest air speed {} m/s",
                fastest(true)
            );
        }
        for i in 0..p.fluid_count {
            let x = p.position[i];
            let inside = (0..3).all(|a| x[a] >= 0.0 && x[a] <= [side, side, height][a]);
            assert!(
                inside,
                "t = {t:.2} s: particle {i} at {x} is outside the tank"
            );
        }
    }
    let p = &sim.system.particles;
    let (rho_w, rho_a) = (1000.0, scene.air.as_ref().unwrap().density);
    // The air's pressure level, from its own particles (a closed tank's level is the air's).
    let air: Vec<usize> = (0..p.fluid_count).filter(|&i| p.is_air(i)).collect();
    let level = air
        .iter()
        .map(|&i| p.pressure[i] - rho_a * G * (height - p.position[i].z))
        .sum::<f64>()
        / air.len() as f64;
    let mut worst: f64 = 0.0;
    let (mut top_water, mut lowest_air) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..p.fluid_count {
        let z = p.position[i].z;
        if p.is_air(i) {
            lowest_air = lowest_air.min(z);
        } else {
            top_water = top_water.max(z);
            let hydrostatic = level + rho_a * G * (height - depth) + rho_w * G * (depth - z);
            worst = worst.max((p.pressure[i] - hydrostatic).abs() / (rho_w * G * depth));
        }
    }
    assert!(
        (top_water - (depth - 0.5 * dx)).abs() < 0.5 * dx
            && (lowest_air - (depth + 0.5 * dx)).abs() < 0.5 * dx,
        "the interface stays at {depth} m: top water {top_water} m, lowest air {lowest_air} m"
    );
    if std::env::var("TWO_PHASE_DEBUG").is_ok() {
        eprintln!("water pressure within {worst:.4} of ρ g d; top water {top_water}, lowest air {lowest_air}");
    }
    assert!(
        worst < bounds.water_pressure,
        "water pressure within {} of ρ g d of hydrostatic: {worst}",
        bounds.water_pressure
    );
    let (water_now, air_now) = phase_masses(&sim);
    assert!(
        (water_now - water_mass).abs() <= 1e-12 * water_mass
            && (air_now - air_mass).abs() <= 1e-12 * air_mass,
        "each phase keeps its mass"
    );
}

/// `examples/scenes/air_over_water.toml` (the closed tank of docs/two-phase.md's drift
/// table) builds with its air filling the free half of the tank.
#[test]
fn the_closed_tank_scene_file_fills_its_free_half_with_air() {
    let text = include_str!("../../scenes/air_over_water.toml");
    let (scene, sim) = build(text, &[]);
    let p = &sim.system.particles;
    assert_eq!(
        p.air_count(),
        16 * 16,
        "air above 0.08 m of water, dx = 0.005 m"
    );
    assert_eq!(p.fluid_count - p.air_count(), 16 * 16);
    assert_eq!(scene.resolution.smoothing_ratio, TWO_PHASE_SMOOTHING_RATIO);
}
