//! The stability suite's criteria on small synthetic run folders (a `summary.json` and a
//! `gauges.csv` written by the test): each check passes when its value is inside the bound
//! and fails when it is not or cannot be measured, so a verdict cannot pass silently; and a
//! one-case suite writes its report with the verdict.

mod common;

use common::*;
use ressac_core::pair_terms::ViscosityChoice;
use ressac_core::Scene;
use ressac_examples::link_plugins;
use ressac_examples::stability::{
    stability, still_water_checks, CaseRun, Check, Criterion, Ending, DAM_BREAK_A, DAM_BREAK_ALPHA,
    STILL_WATER_DEPTH, STILL_WATER_SETTLING,
};
use serde_json::{json, Value};
use std::path::Path;

/// √(g h) of the still-water checks.
fn wave_speed() -> f64 {
    (9.81 * STILL_WATER_DEPTH).sqrt()
}

/// A summary of a completed run with these diagnostics and warnings.
fn summary(outside: usize, sustained: f64, warnings: &[&str]) -> Value {
    json!({
        "status": "completed",
        "failure": null,
        "parameters": { "gravity": [0.0, -9.81], "reference_density": 1000.0 },
        "warnings": warnings,
        "diagnostics": {
            "max_density_variation": 0.01,
            "sustained_density_variation": sustained,
            "max_particles_outside_tank": outside,
            "energy_drift": 0.0,
        },
        "wall_time_s": 1.0,
    })
}

/// Writes a run folder `dir/name` with `summary` and a gauges.csv of `columns` and `rows`.
fn folder(dir: &Path, name: &str, summary: &Value, columns: &str, rows: &[Vec<f64>]) -> CaseRun {
    let run = dir.join(name);
    std::fs::create_dir_all(&run).unwrap();
    std::fs::write(run.join("summary.json"), summary.to_string()).unwrap();
    let mut csv = format!("t,{columns}\n");
    for r in rows {
        let cells: Vec<String> = r.iter().map(|x| x.to_string()).collect();
        csv.push_str(&cells.join(","));
        csv.push('\n');
    }
    std::fs::write(run.join("gauges.csv"), csv).unwrap();
    CaseRun::read(&run)
}

/// Still-water gauges: a large start-up speed before the settling time, then `late_speed`
/// (in √(gh)) and `late_pressure` (in ρgh) at every later row.
fn still_rows(late_speed: f64, late_pressure: f64) -> Vec<Vec<f64>> {
    let rho_g_h = 1000.0 * 9.81 * STILL_WATER_DEPTH;
    (0..=20)
        .map(|k| {
            let t = 0.1 * k as f64;
            let (u, p) = if t < STILL_WATER_SETTLING - 1e-9 {
                (0.5, 0.7)
            } else {
                (late_speed, late_pressure)
            };
            vec![t, u * wave_speed(), p * rho_g_h]
        })
        .collect()
}

fn still_criterion() -> Criterion {
    Criterion::completes(still_water_checks())
}

#[test]
fn still_water_passes_inside_its_bounds_and_fails_outside_each_one() {
    let dir = temp_dir("stability-still");
    let criterion = still_criterion();
    let columns = "max_speed,p_floor";
    let ok = folder(
        &dir,
        "ok",
        &summary(0, 0.0, &[]),
        columns,
        &still_rows(0.008, 1.015),
    );
    let v = criterion.verdict(&ok, &dir);
    assert!(v.pass, "{}", v.measured());
    // The start-up transient before the settling time is not judged.
    assert!((v.measures[0].value.unwrap() - 0.008).abs() < 1e-12);
    assert!(
        v.measured().contains("0.00800 ≤ 0.0100"),
        "{}",
        v.measured()
    );

    let fast = folder(
        &dir,
        "fast",
        &summary(0, 0.0, &[]),
        columns,
        &still_rows(0.0123, 1.0),
    );
    let v = criterion.verdict(&fast, &dir);
    assert!(!v.pass);
    assert!(!v.measures[0].pass && v.measures[1].pass && v.measures[2].pass);
    assert!(
        v.measured()
            .contains("**max speed after 1 s / √(gh) 0.0123 > 0.0100**"),
        "{}",
        v.measured()
    );

    let low = folder(
        &dir,
        "low",
        &summary(0, 0.0, &[]),
        columns,
        &still_rows(0.005, 0.97),
    );
    let v = criterion.verdict(&low, &dir);
    assert!(!v.pass && !v.measures[1].pass, "{}", v.measured());
    assert!((v.measures[1].value.unwrap() - 0.03).abs() < 1e-9);

    let leaky = folder(
        &dir,
        "leaky",
        &summary(3, 0.0, &[]),
        columns,
        &still_rows(0.005, 1.0),
    );
    let v = criterion.verdict(&leaky, &dir);
    assert!(!v.pass && !v.measures[2].pass, "{}", v.measured());
    assert!(
        v.measured().contains("particles outside 3 > 0"),
        "{}",
        v.measured()
    );
}

#[test]
fn a_check_that_cannot_be_measured_fails() {
    let dir = temp_dir("stability-missing");
    // No max_speed or p_floor column, and a NaN speed.
    let run = folder(
        &dir,
        "no_columns",
        &summary(0, 0.0, &[]),
        "mass",
        &[vec![1.5, 1.0]],
    );
    let v = still_criterion().verdict(&run, &dir);
    assert!(!v.pass);
    assert!(v.measures[0].value.is_none() && v.measures[1].value.is_none());
    assert!(
        v.measured().contains("not measured (no max_speed gauge)"),
        "{}",
        v.measured()
    );
    let nan = folder(
        &dir,
        "nan",
        &summary(0, 0.0, &[]),
        "max_speed,p_floor",
        &[vec![1.5, f64::NAN, 1177.2]],
    );
    let v = still_criterion().verdict(&nan, &dir);
    assert!(!v.measures[0].pass, "{}", v.measured());
    // No rows after the settling time.
    let early = folder(
        &dir,
        "early",
        &summary(0, 0.0, &[]),
        "max_speed,p_floor",
        &[vec![0.5, 0.0, 1177.2]],
    );
    assert!(!still_criterion().verdict(&early, &dir).pass);
    // No folder at all.
    let absent = CaseRun::read(&dir.join("absent"));
    assert!(!still_criterion().verdict(&absent, &dir).pass);
}

#[test]
fn the_ending_is_part_of_the_verdict() {
    let dir = temp_dir("stability-ending");
    let mut stopped = summary(0, 0.0, &[]);
    stopped["status"] = json!("stopped");
    stopped["failure"] = json!({
        "message": "step 12 (t = 0.0123 s): density …",
        "step": 12, "time": 0.0123, "particle": "7", "quantity": "density", "reason": "…",
    });
    let stop = folder(
        &dir,
        "stop",
        &stopped,
        "max_speed,p_floor",
        &still_rows(0.0, 1.0),
    );
    // Expected to complete: a stop fails even when every check holds.
    let v = still_criterion().verdict(&stop, &dir);
    assert!(!v.pass && !v.ending_pass && v.measures.iter().all(|m| m.pass));
    assert!(v
        .measured()
        .contains("stopped at t = 0.0123 s: density (expected to complete)"));
    // Expected to stop with a density diagnosis: it does.
    let density_stop = Criterion {
        ending: Ending::StopsWith(&["density"]),
        checks: Vec::new(),
    };
    assert!(density_stop.verdict(&stop, &dir).pass);
    let energy_stop = Criterion {
        ending: Ending::StopsWith(&["energy"]),
        checks: Vec::new(),
    };
    assert!(!energy_stop.verdict(&stop, &dir).pass);
    // A run that completed where a stop was expected fails.
    let done = folder(
        &dir,
        "done",
        &summary(0, 0.0, &[]),
        "max_speed",
        &[vec![0.0, 0.0]],
    );
    let v = density_stop.verdict(&done, &dir);
    assert!(
        !v.pass && v.ending.contains("expected a density stop"),
        "{}",
        v.ending
    );
}

#[test]
fn the_soft_eos_must_raise_the_sound_speed_warning() {
    let dir = temp_dir("stability-soft");
    let criterion = Criterion {
        ending: Ending::Either,
        checks: vec![Check::SoundSpeedWarning],
    };
    let warning = "density varied by more than 6.0 % for 0.173 s (limit 2 % held for √(H/g)): the sound speed c0 = 5.08 m/s is too low";
    let warned = folder(
        &dir,
        "warned",
        &summary(0, 0.06, &[warning]),
        "mass",
        &[vec![0.0, 1.0]],
    );
    assert!(criterion.verdict(&warned, &dir).pass);
    let quiet = folder(
        &dir,
        "quiet",
        &summary(0, 0.015, &[]),
        "mass",
        &[vec![0.0, 1.0]],
    );
    let v = criterion.verdict(&quiet, &dir);
    assert!(
        !v.pass && v.measured().contains("0.0150 ≤ 0.0200"),
        "{}",
        v.measured()
    );
    // Above the limit without the warning in the summary: fails too.
    let unwarned = folder(
        &dir,
        "unwarned",
        &summary(0, 0.06, &[]),
        "mass",
        &[vec![0.0, 1.0]],
    );
    assert!(!criterion.verdict(&unwarned, &dir).pass);
}

#[test]
fn the_front_is_compared_with_the_reference_case() {
    let dir = temp_dir("stability-front");
    let a = 0.146;
    let front = |lag: f64| -> Vec<Vec<f64>> {
        (0..=10)
            .map(|k| {
                let t = 0.02 * k as f64;
                vec![t, a + 2.0 * (t - lag).max(0.0)]
            })
            .collect()
    };
    folder(
        &dir,
        "reference",
        &summary(0, 0.0, &[]),
        "x_front",
        &front(0.0),
    );
    let check = |tolerance| Check::SameFront {
        reference: "reference",
        a,
        tolerance,
    };
    // A 5 ms lag at 2 m/s is 0.01 m = 0.0685 a.
    let late = folder(
        &dir,
        "late",
        &summary(0, 0.0, &[]),
        "x_front",
        &front(0.005),
    );
    let m = check(0.1).measure(&late, &dir);
    assert!(m.pass, "{}", m.text);
    assert!((m.value.unwrap() - 0.01 / a).abs() < 1e-9);
    assert!(!check(0.05).measure(&late, &dir).pass);
    let same = check(1e-12).measure(
        &folder(&dir, "same", &summary(0, 0.0, &[]), "x_front", &front(0.0)),
        &dir,
    );
    assert!(same.pass && same.value == Some(0.0));
    // Without the reference's folder the check fails.
    let orphan = Check::SameFront {
        reference: "not_run",
        a,
        tolerance: 1.0,
    };
    let m = orphan.measure(&late, &dir);
    assert!(!m.pass && m.text.contains("not measured"), "{}", m.text);
}

#[test]
fn roof_impacts_are_counted_from_the_contact_gauge() {
    let dir = temp_dir("stability-roof");
    let rows: Vec<Vec<f64>> = [0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .enumerate()
        .map(|(k, c)| vec![0.1 * k as f64, *c])
        .collect();
    let run = folder(&dir, "roof", &summary(0, 0.0, &[]), "roof_contact", &rows);
    assert!(Check::RoofImpacts { at_least: 2 }.measure(&run, &dir).pass);
    let m = Check::RoofImpacts { at_least: 3 }.measure(&run, &dir);
    assert!(!m.pass && m.value == Some(2.0), "{}", m.text);
}

#[test]
fn a_one_case_suite_writes_its_verdict_and_its_report() {
    let dir = temp_dir("stability-suite");
    let outcome = stability(
        true,
        false,
        &["resolution_5_across".to_string()],
        &dir,
        &mut |_, _, _| {},
        &mut |_, _| {},
    )
    .expect("the suite runs");
    assert_eq!(outcome.cases, 1);
    assert!(outcome.failed.is_empty(), "{:?}", outcome.failed);
    let md = std::fs::read_to_string(dir.join("stability.md")).unwrap();
    assert!(md.contains("| resolution_5_across |"), "{md}");
    assert!(
        md.contains("| pass |") && md.contains("1 of 1 cases run: 1 pass, 0 FAIL"),
        "{md}"
    );
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("stability.json")).unwrap())
            .unwrap();
    assert_eq!(json["finished"], 1);
    assert_eq!(json["cases"][0]["verdict"], "pass");
    assert_eq!(json["cases"][0]["checks"][0]["pass"], true);
}

#[test]
fn the_command_exits_non_zero_when_a_case_fails_its_criterion() {
    let dir = temp_dir("stability-exit");
    let run = |case: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_ressac"))
            .args(["stability", "--quick", "--quiet", "--only", case, "--out"])
            .arg(dir.join(case))
            .output()
            .expect("ressac runs")
    };
    // Stops at step 8 with the diagnosis its criterion names: pass, exit 0.
    let pass = run("time_step_twice_cfl");
    assert_eq!(pass.status.code(), Some(0), "{pass:?}");
    // Shifting alone does not damp the acoustic noise (sustained density variation 7 %
    // against 2 %): FAIL, exit 1, named on stderr.
    let fail = run("no_stabilisation_plus_shifting");
    assert_eq!(fail.status.code(), Some(1), "{fail:?}");
    let stderr = String::from_utf8_lossy(&fail.stderr);
    assert!(
        stderr.contains("1 of 1 cases failed their criterion: no_stabilisation_plus_shifting"),
        "{stderr}"
    );
}

/// The suite's constants for its scenes (the still water's depth, the dam break's column and
/// the artificial viscosity from which the stiff cases scale α) are the scene files'.
#[test]
fn the_suites_scene_constants_are_the_scene_files() {
    link_plugins();
    let scene = |text: &str| Scene::from_toml(text, &[]).expect("the scene file parses");
    let sloshing = scene(include_str!("../../scenes/sloshing.toml"));
    assert_eq!(
        sloshing.fluid[0].max[1] - sloshing.fluid[0].min[1],
        STILL_WATER_DEPTH
    );
    let dam_break = scene(include_str!("../../scenes/dam_break.toml"));
    assert_eq!(
        dam_break.fluid[0].max[0] - dam_break.fluid[0].min[0],
        DAM_BREAK_A
    );
    match dam_break.viscosity {
        ViscosityChoice::Artificial { alpha, .. } => assert_eq!(alpha, DAM_BREAK_ALPHA),
        other => panic!("dam_break.toml's viscosity is {other:?}, not artificial"),
    }
}
