//! `ressac stability`: the stiff and extreme cases of the reference cases document. Every
//! case must end with bounded physical results or stop with a diagnosis; the table gives the
//! outcome, the largest density variation, the energy drift, the wall leakage and the wall
//! time, plus the warnings each run raised.

use crate::metrics::GaugeTable;
use crate::scenes::scene_text;
use crate::CliError;
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One case of the suite.
pub struct StabilityCase {
    /// Folder and table name.
    pub name: String,
    /// What it tests.
    pub purpose: &'static str,
    /// Scene file.
    pub scene: &'static str,
    /// Overrides.
    pub overrides: Vec<String>,
}

fn case(
    name: impl Into<String>,
    purpose: &'static str,
    scene: &'static str,
    overrides: &[&str],
) -> StabilityCase {
    StabilityCase {
        name: name.into(),
        purpose,
        scene,
        overrides: overrides.iter().map(|s| s.to_string()).collect(),
    }
}

/// The cases; `quick` shortens the long ones.
pub fn cases(quick: bool) -> Vec<StabilityCase> {
    let mut list = still_water_cases(quick);
    list.extend(stiff_eos_cases());
    list.extend(scale_cases());
    list.extend(violent_sloshing_cases(quick));
    list.extend(stabilisation_cases());
    list.extend(time_step_and_resolution_cases(quick));
    // Ressac's recommended set on the cases that stress stabilisation.
    for base in ["violent_sloshing", "no_stabilisation"] {
        if let Some(c) = list.iter().find(|c| c.name == base) {
            let mut overrides = c.overrides.clone();
            overrides.extend(recommended_set());
            if base == "no_stabilisation" {
                overrides.push("viscosity.type=\"None\"".into());
            }
            list.push(StabilityCase {
                name: format!("{base}_ressac_set"),
                purpose: "the same with Ressac's default plugin set",
                scene: c.scene,
                overrides,
            });
        }
    }
    list
}

fn recommended_set() -> Vec<String> {
    crate::recommended_set().expect("the embedded recommended set parses")
}

/// The dam break at a/20 to 0.6 s without VTK output, then `extra`.
fn dam_break_a20<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut overrides = vec![
        "resolution.spacing=0.0073",
        "run.end_time=0.6",
        "output.vtk_interval=0",
    ];
    overrides.extend_from_slice(extra);
    overrides
}

/// The sloshing tank at rest (2 s in quick mode, else 10 s) with the wall model `wall`.
fn still_water_cases(quick: bool) -> Vec<StabilityCase> {
    let still = |wall: &str, extra: &[&str]| -> Vec<String> {
        let mut overrides: Vec<String> = [
            "tank.motion.terms=[]",
            if quick {
                "run.end_time=2.0"
            } else {
                "run.end_time=10.0"
            },
            "output.vtk_interval=0",
            "output.surface_times=[]",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        overrides.push(format!("wall.type=\"{wall}\""));
        overrides.extend(extra.iter().map(|s| s.to_string()));
        overrides
    };
    let mut list = Vec::new();
    for (name, wall) in [
        ("still_water_dynamic_boundary", "DynamicBoundary"),
        ("still_water_generalised_wall", "GeneralisedWall"),
        ("still_water_repulsive_wall", "RepulsiveWall"),
    ] {
        list.push(StabilityCase {
            name: name.into(),
            purpose: "sloshing tank at rest, paper scheme: speed < 1 % sqrt(gh), floor pressure within 2 %, no leakage",
            scene: "sloshing.toml",
            overrides: still(wall, &[]),
        });
    }
    let mut ressac_still = still("GeneralisedWall", &[]);
    ressac_still.extend(recommended_set());
    list.push(StabilityCase {
        name: "still_water_ressac_set".into(),
        purpose: "sloshing tank at rest, Ressac's default set",
        scene: "sloshing.toml",
        overrides: ressac_still,
    });
    list.push(StabilityCase {
        name: "still_water_symplectic_without_diffusion".into(),
        purpose: "at rest with the one-evaluation symplectic scheme and no density diffusion",
        scene: "sloshing.toml",
        overrides: still("DynamicBoundary", &["integrator.type=\"Symplectic\""]),
    });
    list
}

/// The dam break with stiffer and softer equations of state.
fn stiff_eos_cases() -> Vec<StabilityCase> {
    let mut list = Vec::new();
    for factor in [10, 20, 40, 80] {
        let factor_override = format!("physics.sound_speed_factor={factor}");
        list.push(case(
            format!("stiff_eos_c0_{factor}"),
            "dam break with a stiff EOS: bounded, same front",
            "dam_break.toml",
            &dam_break_a20(&[&factor_override]),
        ));
    }
    list.push(case(
        "soft_eos_c0_3",
        "c0 = 3 sqrt(g 2a): must warn that density varies by more than 1 %",
        "dam_break.toml",
        &dam_break_a20(&["physics.sound_speed_factor=3"]),
    ));
    list
}

/// The dam break at a = 0.146 m and at a hundred times that size (Froude similarity).
fn scale_cases() -> Vec<StabilityCase> {
    vec![
        case(
            "scale_small",
            "Froude similarity, a = 0.146 m, a/20",
            "dam_break.toml",
            &[
                "resolution.spacing=0.0073",
                "run.end_time=0.3",
                "output.vtk_interval=0",
                "output.surface_times=[]",
            ],
        ),
        case(
            "scale_large",
            "Froude similarity, a = 14.6 m, a/20 (times scale by 10)",
            "dam_break.toml",
            &[
                "resolution.spacing=0.73",
                "run.end_time=3.0",
                "run.gauge_interval=0.1",
                "tank.size=[58.4, 58.4]",
                "fluid.0.max=[14.6, 29.2]",
                "gauges.0.max_height=7.3",
                "gauges.0.stop_at=58.4",
                "gauges.2.x=58.4",
                "gauges.3.trigger_x=57.0",
                "output.vtk_interval=0",
                "output.surface_times=[]",
            ],
        ),
    ]
}

/// Case 1 with four times the amplitude, with the paper's scheme alone and with each
/// stabilisation added.
fn violent_sloshing_cases(quick: bool) -> Vec<StabilityCase> {
    let violent = [
        "tank.motion.terms=[{ amplitude = 0.03, frequency = 1.598 }, { amplitude = -0.03, frequency = 1.307 }]",
        if quick { "run.end_time=2.5" } else { "run.end_time=4.0" },
        "output.vtk_interval=0",
    ];
    let mut list = vec![case(
        "violent_sloshing",
        "case 1 with A × 4: repeated roof impacts",
        "sloshing.toml",
        &violent,
    )];
    for (name, purpose, extra) in [
        (
            "violent_sloshing_plus_diffusion",
            "violent sloshing, paper scheme plus δ-SPH density diffusion δ = 0.1",
            &[
                "density_diffusion.type=\"MolteniColagrossi\"",
                "density_diffusion.delta=0.1",
            ][..],
        ),
        (
            "violent_sloshing_plus_shepard",
            "violent sloshing, paper scheme plus a Shepard density filter every 30 steps",
            &[
                "density_filter.type=\"Shepard\"",
                "density_filter.interval=30",
            ][..],
        ),
        (
            "violent_sloshing_plus_shifting",
            "violent sloshing, paper scheme plus Fickian particle shifting",
            &["particle_shifting.type=\"Fickian\""][..],
        ),
    ] {
        list.push(case(
            name,
            purpose,
            "sloshing.toml",
            &[&violent[..], extra].concat(),
        ));
    }
    list
}

/// The dam break without artificial viscosity or density diffusion, then with each
/// stabilisation alone.
fn stabilisation_cases() -> Vec<StabilityCase> {
    let no_viscosity = "viscosity.type=\"None\"";
    [
        (
            "no_stabilisation",
            "no artificial viscosity, no density diffusion",
            &[no_viscosity][..],
        ),
        (
            "no_stabilisation_plus_viscosity",
            "the same with artificial viscosity α = 0.1 back",
            &[][..],
        ),
        (
            "no_stabilisation_plus_diffusion",
            "the same with δ-SPH density diffusion only",
            &[
                no_viscosity,
                "density_diffusion.type=\"MolteniColagrossi\"",
                "density_diffusion.delta=0.1",
            ][..],
        ),
        (
            "no_stabilisation_plus_shifting",
            "the same with Fickian particle shifting only",
            &[no_viscosity, "particle_shifting.type=\"Fickian\""][..],
        ),
        (
            "no_stabilisation_plus_shepard",
            "the same with a Shepard density filter every 30 steps only",
            &[
                no_viscosity,
                "density_filter.type=\"Shepard\"",
                "density_filter.interval=30",
            ][..],
        ),
    ]
    .into_iter()
    .map(|(name, purpose, extra)| case(name, purpose, "dam_break.toml", &dam_break_a20(extra)))
    .collect()
}

/// A fixed time step above the CFL limit, and the coarsest and finest resolutions.
fn time_step_and_resolution_cases(quick: bool) -> Vec<StabilityCase> {
    // dt = 2 h / c0: twice the acoustic CFL limit (CFL number 1).
    let a = 0.146;
    let h = 1.3 * 0.0073;
    let c0 = 10.0 * (9.81f64 * 2.0 * a).sqrt();
    let fixed = format!("run.fixed_time_step={}", 2.0 * h / c0);
    vec![
        case(
            "time_step_twice_cfl",
            "a fixed dt of twice the CFL limit h/c0",
            "dam_break.toml",
            &dam_break_a20(&[&fixed]),
        ),
        case(
            "resolution_5_across",
            "5 particles across the column: must warn",
            "dam_break.toml",
            &[
                "resolution.spacing=0.0292",
                "run.end_time=0.6",
                "output.vtk_interval=0",
            ],
        ),
        case(
            "resolution_160_across",
            "160 particles across the column",
            "dam_break.toml",
            &[
                "resolution.spacing=0.0009125",
                if quick {
                    "run.end_time=0.03"
                } else {
                    "run.end_time=0.15"
                },
                "output.vtk_interval=0",
                "output.surface_times=[]",
            ],
        ),
    ]
}

/// The Froude-similarity check: max |Z_small(T) − Z_large(T)| over common T.
pub fn froude_difference(small: &Path, large: &Path) -> Option<f64> {
    let scaled = |dir: &Path, a: f64| -> Vec<(f64, f64)> {
        let s = (2.0 * 9.81 / a).sqrt();
        GaugeTable::read(&dir.join("gauges.csv"))
            .ok()
            .map(|t| t.series("x_front"))
            .unwrap_or_default()
            .into_iter()
            .map(|(t, x)| (t * s, x / a))
            .collect()
    };
    let (a, b) = (scaled(small, 0.146), scaled(large, 14.6));
    let mut worst: Option<f64> = None;
    for &(t, z) in &b {
        let k = a.partition_point(|(s, _)| *s < t);
        if k == 0 || k >= a.len() {
            continue;
        }
        let ((t0, z0), (t1, z1)) = (a[k - 1], a[k]);
        let zi = z0 + (t - t0) / (t1 - t0) * (z1 - z0);
        worst = Some(worst.unwrap_or(0.0).max((zi - z).abs()));
    }
    worst
}

/// The cases of the quick validation report's stability section (about a minute on two
/// cores): the ones that show a blow-up, a warning or a diagnosis, and the Froude check.
pub const QUICK_REPORT_CASES: [&str; 11] = [
    "still_water_ressac_set",
    "still_water_symplectic_without_diffusion",
    "stiff_eos_c0_40",
    "soft_eos_c0_3",
    "scale_small",
    "scale_large",
    "no_stabilisation",
    "no_stabilisation_plus_diffusion",
    "time_step_twice_cfl",
    "resolution_5_across",
    "no_stabilisation_ressac_set",
];

/// Runs the suite (or the cases named in `only`) into `out` and writes `out/stability.md`.
pub fn stability(
    quick: bool,
    reuse: bool,
    only: &[String],
    out: &Path,
    on_start: &mut dyn FnMut(usize, usize, &str),
    progress: &mut (dyn FnMut(f64, f64) + Send),
) -> Result<PathBuf, CliError> {
    crate::create_output_dir(out)?;
    let mut list = cases(quick);
    if !only.is_empty() {
        if let Some(unknown) = only.iter().find(|n| !list.iter().any(|c| &c.name == *n)) {
            return Err(CliError::Input(format!(
                "--only: no stability case is named `{unknown}`"
            )));
        }
        list.retain(|c| only.contains(&c.name));
    }
    let table = run_cases(&list, out, reuse, on_start, progress)?;
    let md = format!("# Ressac stability suite\n\n{table}");
    let path = out.join("stability.md");
    std::fs::write(&path, md).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    Ok(path)
}

/// Runs `list` into sub-folders of `out` and returns the Markdown table of outcomes (with
/// its legend and, when both scale cases ran, the Froude-similarity line).
pub fn run_cases(
    list: &[StabilityCase],
    out: &Path,
    reuse: bool,
    on_start: &mut dyn FnMut(usize, usize, &str),
    progress: &mut (dyn FnMut(f64, f64) + Send),
) -> Result<String, CliError> {
    let mut md = String::new();
    let _ = writeln!(md, "Each case either completes with bounded results or stops with a diagnosis. Energy drift: change of Σ ½ m v² − m g·x over the run, relative to Σ m g H (H the tank height); leakage: the largest number of fluid particles found outside the tank at a gauge time.\n");
    let _ = writeln!(md, "| case | purpose | outcome | max density variation | energy drift | leakage | wall time (s) | warnings |\n|---|---|---|---|---|---|---|---|");
    for (k, c) in list.iter().enumerate() {
        on_start(k, list.len(), &c.name);
        let dir = out.join(&c.name);
        let (summary, failure) = crate::run_or_reuse(
            c.scene,
            scene_text(c.scene),
            &c.overrides,
            &dir,
            reuse,
            progress,
        )?;
        let outcome = match &failure {
            None => "completed".to_string(),
            Some(e) => format!("stopped: {}", e.replace('|', "/")),
        };
        let get = |path: &[&str]| -> String {
            let mut v = summary.as_ref();
            for p in path {
                v = v.and_then(|x| x.get(*p));
            }
            match v {
                Some(Value::Number(n)) => format!("{:.3e}", n.as_f64().unwrap_or(0.0)),
                Some(other) => other.to_string(),
                None => "–".into(),
            }
        };
        let warnings = summary
            .as_ref()
            .and_then(|s| s.get("warnings"))
            .and_then(|w| w.as_array())
            .map(|w| {
                w.iter()
                    .filter_map(|x| x.as_str())
                    .collect::<Vec<_>>()
                    .join("; ")
            })
            .unwrap_or_default();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            c.name,
            c.purpose,
            outcome,
            get(&["diagnostics", "max_density_variation"]),
            get(&["diagnostics", "energy_drift"]),
            get(&["diagnostics", "max_particles_outside_tank"]),
            get(&["wall_time_s"]),
            warnings.replace('|', "/")
        );
    }
    if let Some(d) = froude_difference(&out.join("scale_small"), &out.join("scale_large")) {
        let _ = writeln!(md, "\nFroude similarity: the largest difference of Z(T) between a = 0.146 m and a = 14.6 m (same particles per a) is {d:.4} (target ≤ 0.02).");
    }
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quick_report_cases_exist_and_names_are_unique() {
        for quick in [true, false] {
            let list = cases(quick);
            for name in QUICK_REPORT_CASES {
                assert!(
                    list.iter().any(|c| c.name == name),
                    "{name} (quick {quick})"
                );
            }
            let mut names: Vec<&str> = list.iter().map(|c| c.name.as_str()).collect();
            names.sort_unstable();
            let before = names.len();
            names.dedup();
            assert_eq!(names.len(), before, "duplicate case names");
        }
    }
}
