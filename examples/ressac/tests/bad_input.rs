//! Bad input: malformed scene files and command-line values get a one-line error that names
//! the field and the value, before any computation, and never a panic.

mod common;

use common::*;
use ressac_core::Scene;
use ressac_examples::link_plugins;

/// (what is wrong, scene text, overrides, words the message must contain)
fn cases() -> Vec<(&'static str, String, Vec<String>, Vec<&'static str>)> {
    let base = still_water_2d(0.008, 1.0, "DynamicBoundary");
    let edit = |from: &str, to: &str| {
        assert!(base.contains(from), "test scene lacks {from}");
        base.replacen(from, to, 1)
    };
    let set = |s: &str| vec![s.to_string()];
    vec![
        (
            "unknown kernel",
            edit("type = \"CubicSpline\"", "type = \"CubicSplien\""),
            vec![],
            vec!["CubicSplien", "CubicSpline", "WendlandC2"],
        ),
        (
            "unknown EOS",
            edit("type = \"Tait\"", "type = \"Tiat\""),
            vec![],
            vec!["Tiat", "Tait"],
        ),
        (
            "unknown integrator",
            edit("type = \"PredictorCorrector\"", "type = \"Leapfrogg\""),
            vec![],
            vec!["Leapfrogg", "Symplectic"],
        ),
        (
            "unknown wall model",
            edit("type = \"DynamicBoundary\"", "type = \"Magic\""),
            vec![],
            vec!["Magic", "DynamicBoundary"],
        ),
        (
            "negative spacing",
            base.clone(),
            set("resolution.spacing=-0.01"),
            vec!["resolution.spacing", "-0.01"],
        ),
        (
            "negative checkpoint interval",
            base.clone(),
            set("run.checkpoint_interval=-0.5"),
            vec!["run.checkpoint_interval", "-0.5", "positive time"],
        ),
        (
            "negative relaxation time",
            base.clone(),
            set("run.relaxation_time=-0.1"),
            vec!["run.relaxation_time", "-0.1", "positive time"],
        ),
        (
            "a relaxation before t = 0 in a moving tank",
            base.clone(),
            vec![
                "run.relaxation_time=0.1".to_string(),
                "tank.motion={type=\"SumOfSines\", end=1.0, terms=[{amplitude=0.01, frequency=1.0}]}"
                    .to_string(),
            ],
            vec!["run.relaxation_time", "0.1", "motion"],
        ),
        (
            "checkpoint interval below the time step",
            base.clone(),
            set("run.checkpoint_interval=1e-9"),
            vec!["run.checkpoint_interval", "1e-9", "CFL time step"],
        ),
        (
            "zero spacing",
            base.clone(),
            set("resolution.spacing=0"),
            vec!["resolution.spacing", "0"],
        ),
        (
            "NaN spacing",
            base.clone(),
            set("resolution.spacing=nan"),
            vec!["resolution.spacing", "NaN"],
        ),
        (
            "spacing as text",
            base.clone(),
            set("resolution.spacing=\"fine\""),
            vec!["spacing", "fine"],
        ),
        (
            "missing spacing",
            edit("spacing = 0.008\n", ""),
            vec![],
            vec!["spacing", "missing"],
        ),
        (
            "missing kernel",
            edit("[kernel]\ntype = \"CubicSpline\"\n", ""),
            vec![],
            vec!["kernel", "missing"],
        ),
        (
            "water outside the tank",
            edit("max = [0.4, 0.12]", "max = [0.5, 0.12]"),
            vec![],
            vec!["fluid[0]", "0.5", "outside the tank"],
        ),
        (
            "water below the floor",
            edit("min = [0.0, 0.0]", "min = [0.0, -0.05]"),
            vec![],
            vec!["fluid[0]", "-0.05"],
        ),
        (
            "inverted water block",
            edit("max = [0.4, 0.12]", "max = [0.4, -0.12]"),
            vec![],
            vec!["fluid[0].max", "-0.12"],
        ),
        (
            "obstacle in the water",
            format!("{base}\n[[obstacles]]\nmin = [0.1, 0.0]\nmax = [0.15, 0.05]\n"),
            vec![],
            vec!["obstacles[0]", "overlaps"],
        ),
        (
            "overlapping water blocks",
            format!("{base}\n[[fluid]]\nmin = [0.1, 0.0]\nmax = [0.2, 0.1]\n"),
            vec![],
            vec!["fluid[1]", "overlaps"],
        ),
        (
            "absurd fixed time step",
            base.clone(),
            set("run.fixed_time_step=100.0"),
            vec!["run.fixed_time_step", "100"],
        ),
        (
            "negative end time",
            base.clone(),
            set("run.end_time=-1"),
            vec!["run.end_time", "-1"],
        ),
        (
            "CFL above one",
            base.clone(),
            set("run.cfl=2.5"),
            vec!["run.cfl", "2.5"],
        ),
        (
            "zero threads",
            base.clone(),
            set("run.threads=0"),
            vec!["run.threads", "0"],
        ),
        (
            "neighbour cells finer than the grid allows",
            base.clone(),
            set("run.cells_per_support=4"),
            vec!["run.cells_per_support", "4", "1 to 3"],
        ),
        (
            "no neighbour cells per support",
            base.clone(),
            set("run.cells_per_support=0"),
            vec!["run.cells_per_support", "0"],
        ),
        (
            "3D gravity in 2D",
            base.clone(),
            set("physics.gravity=[0.0, 0.0, -9.81]"),
            vec!["physics.gravity", "2 components"],
        ),
        (
            "dimension four",
            base.clone(),
            set("dimension=4"),
            vec!["dimension", "4"],
        ),
        (
            "negative tank size",
            edit("size = [0.4, 0.2]", "size = [-0.4, 0.2]"),
            vec![],
            vec!["tank.size", "-0.4"],
        ),
        (
            "misspelt section",
            edit("[resolution]", "[resolutoin]"),
            vec![],
            vec!["resolutoin"],
        ),
        (
            "unknown VTK field",
            format!("{base}\n[output]\nfields = [\"vorticity\"]\n"),
            vec![],
            vec!["output.fields", "vorticity"],
        ),
        (
            "broken TOML",
            edit("[physics]", "[physics"),
            vec![],
            vec!["scene file"],
        ),
        (
            "override without =",
            base.clone(),
            set("resolution.spacing"),
            vec!["--set", "resolution.spacing"],
        ),
        (
            "override through a number",
            base.clone(),
            set("resolution.spacing.x=1"),
            vec!["--set", "not a table"],
        ),
        (
            "smoothing ratio 10",
            base.clone(),
            set("resolution.smoothing_ratio=10"),
            vec!["resolution.smoothing_ratio", "10"],
        ),
        (
            "negative viscosity",
            base.clone(),
            set("viscosity.alpha=-0.1"),
            vec!["viscosity.alpha", "-0.1"],
        ),
        (
            "negative sound speed",
            base.clone(),
            set("physics.sound_speed=-3"),
            vec!["physics.sound_speed", "-3"],
        ),
        (
            "billions of particles",
            base.clone(),
            set("resolution.spacing=1e-6"),
            vec!["resolution.spacing", "particles"],
        ),
        (
            "Tait gamma below one",
            base.clone(),
            set("eos.gamma=0.2"),
            vec!["eos.gamma", "0.2"],
        ),
        (
            "gauge interval far below the time step",
            base.clone(),
            set("run.gauge_interval=1e-9"),
            vec!["run.gauge_interval", "CFL time step"],
        ),
        (
            "VTK interval far below the time step",
            base.clone(),
            set("output.vtk_interval=1e-12"),
            vec!["output.vtk_interval", "CFL time step"],
        ),
        (
            "fixed time step far below the CFL step",
            base.clone(),
            set("run.fixed_time_step=1e-12"),
            vec!["run.fixed_time_step", "CFL time step"],
        ),
        (
            "CFL number of 1e-5 (the run would never advance)",
            base.clone(),
            set("run.cfl=1e-5"),
            vec!["run.cfl", "[0.01, 1]"],
        ),
        (
            "no gravity and no sound speed",
            base.clone(),
            set("physics.gravity=[0.0, 0.0]"),
            vec!["sound_speed", "gravity"],
        ),
        (
            "probe with three coordinates",
            edit("position = [0.2, 0.0]", "position = [0.2, 0.0, 0.1]"),
            vec![],
            vec!["gauges[0].position", "needs 2"],
        ),
        (
            "a gauge name with a slash (would break its file name gauge_<name>.csv)",
            base.clone(),
            set("gauges.1.name=\"y/left\""),
            vec!["gauges[1].name", "file name"],
        ),
        (
            "an empty gauge name",
            base.clone(),
            set("gauges.1.name=\"\""),
            vec!["gauges[1].name", "1 to 64"],
        ),
        (
            "a value of the wrong type inside a gauge",
            base.clone(),
            set("gauges.1.x=\"abc\""),
            vec!["gauges[1].x", "expected f64"],
        ),
        (
            "a gauge outside the tank",
            base.clone(),
            set("gauges.1.x=5.0"),
            vec!["gauges[1].x", "outside the tank"],
        ),
        (
            "a parameter under a choice that takes none",
            base.clone(),
            set("density_diffusion={type=\"None\", delta=0.1}"),
            vec!["density_diffusion.delta", "takes no parameters"],
        ),
        (
            "alpha under laminar viscosity",
            base.clone(),
            set("viscosity={type=\"Laminar\", alpha=0.1}"),
            vec!["viscosity.alpha", "takes no parameters"],
        ),
        (
            "two identical obstacles",
            base.clone(),
            set("obstacles=[{min=[0.1,0.17],max=[0.12,0.19]},{min=[0.1,0.17],max=[0.12,0.19]}]"),
            vec!["obstacles[1]", "overlaps obstacles[0]"],
        ),
        (
            "an unknown reference case",
            base.clone(),
            set("case=\"bogus\""),
            vec!["case", "bogus", "dam_break"],
        ),
        (
            "a support of one spacing",
            base.clone(),
            set("resolution.smoothing_ratio=0.5"),
            vec!["resolution.smoothing_ratio", "[1, 4]"],
        ),
        (
            "ten thousand wall layers",
            base.clone(),
            set("resolution.wall_layers=10000"),
            vec!["resolution.wall_layers", "10000"],
        ),
        (
            "a number far beyond any physical input, in three digits",
            base.clone(),
            set("run.end_time=1e300"),
            vec!["run.end_time", "= 1e300:", "range"],
        ),
        (
            "a huge integer",
            base.clone(),
            set("resolution.wall_layers=4611686018427387904"),
            vec!["resolution.wall_layers", "4.61e18"],
        ),
        (
            "a table given as a list (read positionally by serde otherwise)",
            base.clone(),
            set("run=[1.0, 0.2]"),
            vec!["`run`", "table"],
        ),
        (
            "moving walls over a motion whose grid does not fit in memory",
            base.clone(),
            set("tank.motion={type=\"SumOfSines\", end=1.0, terms=[{amplitude=1e6, frequency=1.0}]}"),
            vec!["tank.motion", "GB", "tank_frame"],
        ),
        (
            "a motion along an axis the scene does not have",
            base.clone(),
            set("tank.motion={type=\"SumOfSines\", end=1.0, axis=2, terms=[{amplitude=0.01, frequency=1.0}]}"),
            vec!["tank.motion.axis", "0 to 1"],
        ),
        (
            "a gauge interval that writes too many rows",
            base.clone(),
            vec!["run.end_time=1e6".into(), "run.gauge_interval=1e-3".into()],
            vec!["run.gauge_interval", "gauge rows"],
        ),
    ]
}

#[test]
fn every_malformed_scene_gets_a_one_line_error_naming_the_field() {
    link_plugins();
    let cases = cases();
    assert!(cases.len() >= 20);
    for (what, text, overrides, words) in cases {
        let result = std::panic::catch_unwind(|| Scene::from_toml(&text, &overrides).map(|_| ()));
        let outcome = result.unwrap_or_else(|_| panic!("{what}: panicked"));
        let message = match outcome {
            Ok(()) => panic!("{what}: accepted"),
            Err(e) => e.to_string(),
        };
        assert!(
            !message.contains('\n'),
            "{what}: multi-line message:\n{message}"
        );
        for w in words {
            assert!(
                message.contains(w),
                "{what}: message lacks `{w}`: {message}"
            );
        }
    }
}

#[test]
fn a_relaxation_is_accepted_in_a_tank_whose_motion_keeps_it_at_rest() {
    link_plugins();
    let base = still_water_2d(0.008, 1.0, "DynamicBoundary");
    let relaxation = "run.relaxation_time=0.1".to_string();
    let with_motion = |terms: &str| {
        vec![
            relaxation.clone(),
            format!("tank.motion={{type=\"SumOfSines\", end=1.0, terms={terms}}}"),
        ]
    };
    // No terms, or terms without amplitude or frequency: the tank never moves.
    for terms in [
        "[]",
        "[{amplitude=0.0, frequency=1.0}]",
        "[{amplitude=0.01, frequency=0.0}]",
    ] {
        let scene = Scene::from_toml(&base, &with_motion(terms));
        assert!(scene.is_ok(), "terms = {terms}: {:?}", scene.err());
    }
    // One moving term among still ones is a motion.
    let moving = Scene::from_toml(
        &base,
        &with_motion("[{amplitude=0.0, frequency=1.0}, {amplitude=0.01, frequency=1.0}]"),
    );
    let Err(error) = moving else {
        panic!("a moving tank was accepted for a relaxation");
    };
    let message = error.to_string();
    assert!(message.contains("run.relaxation_time"), "{message}");
    // A tabulated displacement is at rest when every row holds the same value.
    let dir = temp_dir("still_table");
    let table = dir.join("motion.csv");
    for (rows, at_rest) in [
        ("t,x\n0,0.01\n0.5,0.01\n1.0,0.01\n", true),
        ("t,x\n0,0\n0.5,0.001\n1.0,0.002\n", false),
    ] {
        std::fs::write(&table, rows).unwrap();
        let motion = format!(
            "\n[tank.motion]\ntype = \"Tabulated\"\nfile = {:?}\n",
            table.display().to_string()
        );
        let scene = Scene::from_toml(&(base.clone() + &motion), std::slice::from_ref(&relaxation));
        assert_eq!(scene.is_ok(), at_rest, "{rows}: {:?}", scene.err());
    }
}

#[test]
fn the_command_line_reports_a_bad_scene_with_exit_code_2_and_one_line() {
    let dir = temp_dir("badcli");
    let scene = dir.join("bad.toml");
    std::fs::write(&scene, still_water_2d(-0.008, 1.0, "DynamicBoundary")).unwrap();
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_ressac"))
        .args([
            "run",
            scene.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("resolution.spacing") && stderr.contains("-0.008"),
        "{stderr}"
    );
    assert!(
        !dir.join("out").join("gauges.csv").exists(),
        "nothing is computed"
    );
}

#[test]
fn a_tabulated_motion_with_a_bad_cell_is_refused_naming_its_line_before_any_computation() {
    let dir = temp_dir("badtable");
    let table = dir.join("motion.csv");
    let rows = "# tank displacement, m\nt,x\n0,0\n0.5,0.001\n1.0,O.002\n1.5,0.003\n";
    std::fs::write(&table, rows).unwrap();
    let scene = dir.join("moving.toml");
    let motion = format!(
        "[tank.motion]\ntype = \"Tabulated\"\nfile = {:?}\n",
        table.display().to_string()
    );
    std::fs::write(
        &scene,
        still_water_2d(0.02, 0.1, "DynamicBoundary") + &motion,
    )
    .unwrap();
    let run = |scene: &std::path::Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_ressac"))
            .arg("run")
            .arg(scene)
            .args(["--quiet", "--out"])
            .arg(dir.join("out"))
            .output()
            .unwrap()
    };
    let output = run(&scene);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    for part in [
        "tank.motion.file",
        &table.display().to_string(),
        "line 5, column \"x\": not a number: \"O.002\"",
    ] {
        assert!(stderr.contains(part), "{part} in {stderr}");
    }
    assert!(
        !dir.join("out").join("gauges.csv").exists(),
        "nothing is computed"
    );
    // The same table with the cell mended runs.
    std::fs::write(&table, rows.replace("O.002", "0.002")).unwrap();
    assert_eq!(run(&scene).status.code(), Some(0));
}

#[test]
fn a_folder_that_holds_another_run_is_refused_unless_forced_and_then_holds_one_run() {
    let dir = temp_dir("occupied");
    let out = dir.join("out");
    let run = |extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_ressac"))
            .arg("run")
            .arg(scenes().join("dam_break.toml"))
            .args([
                "--set",
                "resolution.spacing=0.0292",
                "--set",
                "run.end_time=0.02",
                "--quiet",
                "--out",
            ])
            .arg(&out)
            .args(extra)
            .output()
            .unwrap()
    };
    assert_eq!(run(&[]).status.code(), Some(0));
    // A frame no run of this scene writes, as an older, longer run would have left.
    let stale = out.join("particles_00099.vtp");
    std::fs::write(&stale, "old").unwrap();
    let refused = run(&[]);
    assert_eq!(refused.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(
        stderr.contains("holds another run") && stderr.contains("--force"),
        "{stderr}"
    );
    assert!(stale.exists(), "a refused run deletes nothing");
    assert_eq!(run(&["--force"]).status.code(), Some(0));
    assert!(
        !stale.exists(),
        "the forced run leaves no file of the older run"
    );
    assert!(out.join("summary.json").exists());
}
