//! Interrupted runs keep what they computed: the `ressac` command, sent SIGINT or SIGTERM in
//! the middle of an SPH run, stops at the next step, writes whole gauges and a summary with
//! the status "interrupted", and exits with 130; `--reuse` does not take such a folder.
//! Killed with SIGKILL (SPH at two times, VOF once), a run leaves only whole files (the
//! `.pvd` lists only `.vtp` files that parse), gauges flushed to within about a second of
//! wall time of the kill, and a folder that `--reuse` runs again (removing any temporary
//! file the kill left).

mod common;
mod whole_files;

use common::*;
use ressac_core::gauges::GaugeTable;
use ressac_examples::run::folder_is_whole;
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use whole_files::*;

fn interrupted_run(signal: &str) {
    let dir = temp_dir(&format!("interrupt-{signal}"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_ressac"))
        .arg("run")
        .arg(scenes().join("dam_break.toml"))
        .args([
            "--set",
            "resolution.spacing=0.0073",
            "--set",
            "run.end_time=20.0",
            "--set",
            "output.vtk_interval=0",
            "--set",
            "run.threads=1",
            "--quiet",
            "--out",
        ])
        .arg(&*dir)
        .stderr(Stdio::null())
        .stdout(Stdio::null())
        .spawn()
        .expect("the ressac binary starts");
    // Wait for the first flushed gauge rows (the gauges are flushed every second).
    let started = Instant::now();
    let gauges = dir.join("gauges.csv");
    while std::fs::read_to_string(&gauges).map_or(0, |t| t.lines().count()) < 3 {
        assert!(started.elapsed() < Duration::from_secs(60), "no gauge rows");
        std::thread::sleep(Duration::from_millis(100));
    }
    let sent = Command::new("kill")
        .args([format!("-{signal}"), child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(sent.success());
    let status = child.wait().expect("the run ends");
    assert_eq!(status.code(), Some(130), "{signal}: exit status {status}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    let stopped_at = summary["simulated_time"].as_f64().unwrap();
    assert!(
        stopped_at > 0.0 && stopped_at < 20.0,
        "stopped at {stopped_at}"
    );
    let last = *whole_csv_times(&gauges).last().unwrap();
    assert!(
        stopped_at - last <= 0.01 + 1e-9,
        "gauges end at {last} s, run at {stopped_at} s"
    );
}

#[test]
fn sigint_stops_the_run_with_its_gauges_and_an_interrupted_summary() {
    interrupted_run("INT");
}

#[test]
fn sigterm_stops_the_run_with_its_gauges_and_an_interrupted_summary() {
    interrupted_run("TERM");
}

/// Starts `ressac run <scene> --set <overrides> --quiet --out <dir>`.
fn start_run(scene: &str, overrides: &[&str], dir: &Path) -> Child {
    let mut command = Command::new(env!("CARGO_BIN_EXE_ressac"));
    command.arg("run").arg(scenes().join(scene));
    for o in overrides {
        command.args(["--set", o]);
    }
    command
        .args(["--quiet", "--out"])
        .arg(dir)
        .stderr(Stdio::null())
        .stdout(Stdio::null())
        .spawn()
        .expect("the ressac binary starts")
}

/// The time of the last whole row of `gauges.csv` (None before the first row).
fn last_gauge_time(gauges: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(gauges).ok()?;
    let whole = &text[..text.rfind('\n')? + 1];
    let table = GaugeTable::parse("gauges.csv", whole).expect("whole rows read");
    table.rows.last()?[0]
}

/// Watches `gauges.csv` from its first flushed rows for `run_for`, sends SIGKILL, and checks
/// that the gauges were flushed at least every 1.5 s of wall time up to the kill (so that
/// they reach to within about a second of where the run was) and that every file left is
/// whole. Gives the time of the last gauge row.
fn kill_and_check(mut child: Child, dir: &Path, run_for: Duration) -> f64 {
    let gauges = dir.join("gauges.csv");
    let started = Instant::now();
    while std::fs::read_to_string(&gauges).map_or(0, |t| t.lines().count()) < 3 {
        assert!(started.elapsed() < Duration::from_secs(60), "no gauge rows");
        std::thread::sleep(Duration::from_millis(20));
    }
    let first_rows = Instant::now();
    // The instants at which the last gauge row was seen to change, and its time then.
    let mut changes: Vec<(Instant, f64)> = Vec::new();
    while first_rows.elapsed() < run_for {
        let last = last_gauge_time(&gauges).expect("gauge rows");
        if changes.last().is_none_or(|&(_, t)| t != last) {
            changes.push((Instant::now(), last));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().expect("SIGKILL is sent");
    let killed = Instant::now();
    let status = child.wait().expect("the run ends");
    assert_eq!(status.signal(), Some(9), "exit status {status}");
    let flushes: Vec<Instant> = changes.iter().map(|&(at, _)| at).collect();
    for pair in flushes
        .windows(2)
        .chain([[*flushes.last().unwrap(), killed].as_slice()])
    {
        let gap = pair[1] - pair[0];
        assert!(
            gap <= Duration::from_millis(1500),
            "{gap:?} of wall time without new gauge rows"
        );
    }
    assert_folder_whole(dir, true);
    let times = whole_csv_times(&gauges);
    assert!(
        times.windows(2).all(|w| w[0] < w[1]),
        "gauge times increase"
    );
    let last = *times.last().unwrap();
    assert!(
        last >= changes.last().unwrap().1,
        "gauges lost flushed rows"
    );
    assert!(
        !folder_is_whole(dir),
        "a killed run's folder is taken as whole"
    );
    last
}

/// The run the reuse test kills after 1.2 s of gauge rows and then runs again to its end
/// (about 5 s of one core).
const SPH_KILLED: &[&str] = &[
    "resolution.spacing=0.0146",
    "run.end_time=10.0",
    "run.threads=1",
];

/// A run still going when it is killed after 2.5 s of gauge rows on any machine (the one
/// above once ended within them).
const SPH_KILLED_LATER: &[&str] = &[
    "resolution.spacing=0.0146",
    "run.end_time=60.0",
    "run.threads=1",
];

#[test]
fn sigkill_leaves_whole_files_and_reuse_runs_the_scene_again() {
    let dir = temp_dir("sigkill-reuse");
    let overrides: Vec<String> = SPH_KILLED.iter().map(|o| o.to_string()).collect();
    // The folder of a series' run: its spec.json is written before the run.
    let spec = serde_json::json!({ "scene": "dam_break", "overrides": overrides });
    std::fs::write(dir.join("spec.json"), spec.to_string()).unwrap();
    let child = start_run("dam_break.toml", SPH_KILLED, &dir);
    let last = kill_and_check(child, &dir, Duration::from_millis(1200));
    assert!(last > 0.0 && last < 10.0, "gauges end at {last} s");
    // A temporary file of a write the kill cut short, left for the next run to remove.
    std::fs::write(dir.join(".tmp-particles_00099.vtp"), "<?xml").unwrap();
    let scene_text = std::fs::read_to_string(scenes().join("dam_break.toml")).unwrap();
    let mut progress_calls = 0;
    let (summary, failure) = ressac_examples::run_or_reuse(
        "dam_break",
        &scene_text,
        &overrides,
        &dir,
        true,
        &mut |_, _| progress_calls += 1,
    )
    .unwrap();
    assert!(progress_calls > 0, "--reuse took the killed run's folder");
    assert_eq!(failure, None);
    assert_eq!(summary.unwrap()["status"], "completed");
    assert_folder_whole(&dir, false);
    assert!(folder_is_whole(&dir));
    progress_calls = 0;
    ressac_examples::run_or_reuse(
        "dam_break",
        &scene_text,
        &overrides,
        &dir,
        true,
        &mut |_, _| progress_calls += 1,
    )
    .unwrap();
    assert_eq!(progress_calls, 0, "a whole folder is reused");
}

#[test]
fn sigkill_later_in_an_sph_run_leaves_whole_files() {
    let dir = temp_dir("sigkill-later");
    let child = start_run("dam_break.toml", SPH_KILLED_LATER, &dir);
    kill_and_check(child, &dir, Duration::from_millis(2500));
}

#[test]
fn sigkill_in_a_vof_run_leaves_whole_files() {
    let dir = temp_dir("sigkill-vof");
    let child = start_run(
        "vof_dam_break.toml",
        &[
            "vof.nx=32",
            "vof.ny=32",
            "run.end_time=2.0",
            "output.vtk_interval=0.02",
        ],
        &dir,
    );
    kill_and_check(child, &dir, Duration::from_millis(1500));
    assert!(
        !file_names(&dir).iter().any(|n| n == "summary.json"),
        "a killed VOF run has no summary"
    );
}
