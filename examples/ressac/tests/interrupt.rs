//! Interrupted runs keep what they computed: the `ressac` command, sent SIGINT or SIGTERM in
//! the middle of an SPH run, stops at the next step, writes whole gauges and a summary with
//! the status "interrupted", and exits with 130; `--reuse` does not take such a folder.

mod common;

use common::*;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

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
    let text = std::fs::read_to_string(&gauges).unwrap();
    assert!(text.ends_with('\n'));
    let width = text.lines().next().unwrap().split(',').count();
    assert!(text.lines().all(|l| l.split(',').count() == width));
    let last: f64 = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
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
