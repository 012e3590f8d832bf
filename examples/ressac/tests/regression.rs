//! Stored-gauge regression test: short runs with Ressac's recommended set whose gauges are
//! compared with files kept in the repository, so "results unchanged" after a refactoring is
//! a test, not a sentence.
//!
//! - the dam break at a/20 (dx = 0.0073 m) to t = 0.3 s;
//! - the forced sloshing tank at 81 particles across (dx = 0.004938 m) to t = 0.5 s;
//! - both with the set's single-precision fluid pairs and with `run.pair_precision = "F64"`;
//! - the VOF dam break at 24 × 24 cells to t = 0.6 s and the VOF forced sloshing tank at
//!   32 × 16 cells to t = 4 s (past the stop at 3.43 s), compared as text: the VOF gauges
//!   must not move by a printed digit.
//!
//! Tolerance: every gauge value within 1e-7 of the stored one, relative to the larger of the
//! value and 1e-3 of its column's largest magnitude (gauges.csv prints 9 significant digits;
//! a change that keeps the arithmetic gives the same text). A change that is meant to alter
//! the results re-blesses the files with `RESSAC_BLESS=1 cargo test --release --test
//! regression` and says why in its commit.

mod common;

use common::*;
use ressac_examples::metrics::GaugeTable;
use ressac_examples::{recommended_set, run_file};
use std::path::{Path, PathBuf};

/// The relative tolerance on a gauge value (see the module docs).
const RELATIVE_TOLERANCE: f64 = 1e-7;

fn stored(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("regression")
        .join(format!("{name}.csv"))
}

/// The stored gauges of `name`, or `None` after storing `produced` as them (`RESSAC_BLESS`).
fn stored_or_bless(name: &str, produced: &str) -> Option<String> {
    let path = stored(name);
    if std::env::var_os("RESSAC_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, produced).unwrap();
        eprintln!("blessed {}", path.display());
        return None;
    }
    Some(
        std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (bless with RESSAC_BLESS=1)", path.display())),
    )
}

/// Runs the VOF `scene` with `overrides`; its `gauges.csv` must equal the stored text.
fn check_vof_against_stored(name: &str, scene: &str, overrides: &[&str]) {
    let dir = temp_dir(&format!("regression-{name}"));
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    run_file(&scenes().join(scene), &overrides, &dir, &mut |_, _| {}).expect("run");
    let produced = std::fs::read_to_string(dir.join("gauges.csv")).unwrap();
    let Some(expected) = stored_or_bless(name, &produced) else {
        return;
    };
    let differing = produced
        .lines()
        .zip(expected.lines())
        .position(|(a, b)| a != b);
    assert!(
        differing.is_none() && produced.lines().count() == expected.lines().count(),
        "{name}: gauges.csv differs from the stored file at line {differing:?}"
    );
}

/// Runs `scene` with Ressac's set and `overrides`, then compares its gauges with the stored file.
fn check_against_stored(name: &str, scene: &str, overrides: &[&str]) {
    let dir = temp_dir(&format!("regression-{name}"));
    let mut all = recommended_set().expect("recommended set");
    all.extend(overrides.iter().map(|s| s.to_string()));
    // VTK frames and surface files are not compared: leave them out.
    all.push("output.vtk_interval=0.0".into());
    all.push("output.surface_times=[]".into());
    run_file(&scenes().join(scene), &all, &dir, &mut |_, _| {}).expect("run");
    let produced = std::fs::read_to_string(dir.join("gauges.csv")).unwrap();
    let Some(expected_text) = stored_or_bless(name, &produced) else {
        return;
    };
    let path = stored(name);
    let expected = GaugeTable::parse(&path.display().to_string(), &expected_text).unwrap();
    let got = GaugeTable::parse("gauges.csv", &produced).unwrap();
    assert_eq!(
        got.columns, expected.columns,
        "{name}: gauge columns changed"
    );
    assert_eq!(
        got.rows.len(),
        expected.rows.len(),
        "{name}: number of gauge rows changed"
    );
    let scale: Vec<f64> = (0..expected.columns.len())
        .map(|k| {
            expected
                .rows
                .iter()
                .filter_map(|r| r[k])
                .fold(0.0f64, |m, v| m.max(v.abs()))
        })
        .collect();
    let mut worst = (0.0f64, String::new());
    for (row, (g, e)) in got.rows.iter().zip(&expected.rows).enumerate() {
        for (k, (a, b)) in g.iter().zip(e).enumerate() {
            let column = &expected.columns[k];
            match (a, b) {
                (Some(a), Some(b)) => {
                    let reference = b.abs().max(1e-3 * scale[k]);
                    let deviation = if reference > 0.0 {
                        (a - b).abs() / reference
                    } else {
                        (a - b).abs()
                    };
                    if deviation > worst.0 {
                        worst = (deviation, format!("{column} at row {row}: {a} vs {b}"));
                    }
                }
                (None, None) => {}
                _ => panic!("{name}: {column} at row {row}: {a:?} against stored {b:?}"),
            }
        }
    }
    eprintln!(
        "{name}: largest relative deviation {:.3e} ({})",
        worst.0, worst.1
    );
    assert!(
        worst.0 <= RELATIVE_TOLERANCE,
        "{name}: gauges differ from {}: {}",
        path.display(),
        worst.1
    );
}

#[test]
fn dam_break_a20_gauges_match_the_stored_run() {
    check_against_stored(
        "dam_break_a20_0.3s_f32",
        "dam_break.toml",
        &["resolution.spacing=0.0073", "run.end_time=0.3"],
    );
}

#[test]
fn dam_break_a20_gauges_in_f64_match_the_stored_run() {
    check_against_stored(
        "dam_break_a20_0.3s",
        "dam_break.toml",
        &[
            "resolution.spacing=0.0073",
            "run.end_time=0.3",
            "run.pair_precision=\"F64\"",
        ],
    );
}

#[test]
fn sloshing_81_across_gauges_match_the_stored_run() {
    check_against_stored(
        "sloshing_81_0.5s_f32",
        "sloshing.toml",
        &["resolution.spacing=0.004938", "run.end_time=0.5"],
    );
}

#[test]
fn sloshing_81_across_gauges_in_f64_match_the_stored_run() {
    check_against_stored(
        "sloshing_81_0.5s",
        "sloshing.toml",
        &[
            "resolution.spacing=0.004938",
            "run.end_time=0.5",
            "run.pair_precision=\"F64\"",
        ],
    );
}

#[test]
fn vof_dam_break_24_gauges_match_the_stored_run() {
    check_vof_against_stored(
        "vof_dam_break_24_0.6s",
        "vof_dam_break.toml",
        &[
            "vof.nx=24",
            "vof.ny=24",
            "run.end_time=0.6",
            "output.surface_times=[]",
        ],
    );
}

#[test]
fn vof_sloshing_32_gauges_match_the_stored_run() {
    check_vof_against_stored(
        "vof_sloshing_32_4s",
        "vof_sloshing.toml",
        &[
            "vof.nx=32",
            "vof.ny=16",
            "run.end_time=4.0",
            "output.surface_times=[]",
        ],
    );
}
