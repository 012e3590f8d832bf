//! Misused plugins: an unknown name lists the names that are linked (the user's and
//! Ressac's), bad parameters name the field and the value, and a plugin that needs something
//! the scene does not provide stops the build of the simulation, before any step.

use ressac_custom_physics::scene_from_toml;
use std::path::Path;

fn text() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/custom.toml");
    std::fs::read_to_string(path).unwrap()
}

fn edit(from: &str, to: &str) -> String {
    let base = text();
    assert!(base.contains(from), "scene lacks {from}");
    base.replacen(from, to, 1)
}

fn load_error(text: &str, overrides: &[&str]) -> String {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    scene_from_toml(text, &overrides)
        .map(|_| ())
        .expect_err("the scene must be rejected")
        .to_string()
}

fn build_error(text: &str, overrides: &[&str]) -> String {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let scene = scene_from_toml(text, &overrides).expect("the scene itself is valid");
    match scene.build_2d() {
        Ok(_) => panic!("the build must fail"),
        Err(e) => e.to_string(),
    }
}

fn contains_all(message: &str, words: &[&str]) {
    for w in words {
        assert!(message.contains(w), "`{w}` missing from: {message}");
    }
    assert!(!message.contains('\n'), "one line: {message}");
}

#[test]
fn an_unknown_plugin_name_lists_the_linked_ones() {
    let kernel = load_error(
        &edit(
            "type = \"TruncatedGaussian\"",
            "type = \"TruncatedGausian\"",
        ),
        &[],
    );
    contains_all(
        &kernel,
        &[
            "TruncatedGausian",
            "TruncatedGaussian",
            "CubicSpline",
            "WendlandC2",
        ],
    );
    let eos = load_error(
        &edit("type = \"TaitBackground\"", "type = \"TaitBackgrund\""),
        &[],
    );
    contains_all(&eos, &["TaitBackgrund", "TaitBackground", "Tait", "Linear"]);
    let integrator = load_error(&edit("type = \"EulerCromer\"", "type = \"Euler\""), &[]);
    contains_all(&integrator, &["Euler", "EulerCromer", "Symplectic"]);
    let wall = load_error(&edit("type = \"LennardJones\"", "type = \"LJ\""), &[]);
    contains_all(&wall, &["LJ", "LennardJones", "DynamicBoundary"]);
    let gauge = load_error(
        &edit("type = \"WallClearance\"", "type = \"Clearance\""),
        &[],
    );
    contains_all(&gauge, &["Clearance", "WallClearance", "PressureProbe"]);
    let pass = load_error(
        &edit("type = \"MorrisViscosity\"", "type = \"Morris\""),
        &[],
    );
    contains_all(&pass, &["pair_passes", "Morris", "MorrisViscosity"]);
}

#[test]
fn bad_plugin_parameters_name_the_field_and_the_value() {
    let cutoff = load_error(&text(), &["kernel.cutoff=1.0"]);
    contains_all(&cutoff, &["cutoff", "1"]);
    let background = load_error(&text(), &["eos.background_pressure=1e9"]);
    contains_all(&background, &["eos.background_pressure", "1e9"]);
    let unknown = load_error(&text(), &["wall.stiffness=3.0"]);
    contains_all(&unknown, &["stiffness", "strength"]);
}

#[test]
fn a_plugin_missing_what_it_needs_fails_when_the_simulation_is_built() {
    // Morris viscosity needs a viscosity: none in the pass, none in the scene.
    let no_viscosity = build_error(&text(), &["physics.kinematic_viscosity=0.0"]);
    contains_all(
        &no_viscosity,
        &[
            "MorrisViscosity",
            "kinematic viscosity",
            "physics.kinematic_viscosity",
        ],
    );
    // No-slip walls need wall particles in the SPH sums; the Lennard-Jones wall keeps them
    // out.
    let no_slip = build_error(&text(), &["pair_passes.0.no_slip_walls=true"]);
    contains_all(
        &no_slip,
        &["no_slip_walls", "wall particles", "DynamicBoundary"],
    );
    // The Lennard-Jones wall checks its exponents when its model is built.
    let exponents = build_error(&text(), &["wall.repulsive_exponent=2.0"]);
    contains_all(
        &exponents,
        &["wall.repulsive_exponent", "2", "attractive_exponent"],
    );
    // The same pass is accepted with a wall model that provides what it needs.
    let scene = scene_from_toml(
        &text(),
        &[
            "pair_passes.0.no_slip_walls=true".to_string(),
            "wall={type=\"DynamicBoundary\"}".to_string(),
            "resolution.wall_layers=4".to_string(),
        ],
    )
    .unwrap();
    let sim = scene
        .build_2d()
        .expect("DynamicBoundary provides wall particles in the sums");
    assert_eq!(sim.step, 0);
    assert_eq!(sim.system.extra_passes.len(), 1);
}
