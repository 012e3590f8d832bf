//! `ressac`: run a scene file into a run folder.

use clap::{Parser, Subcommand};
use indicatif::MultiProgress;
use indicatif::{ProgressBar, ProgressStyle};
use ressac_examples::validate::{validate, Mode};
use ressac_examples::{run_file, CliError};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "ressac",
    version,
    about = "Ressac: WCSPH and VOF free-surface flow"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene file and write its run folder.
    Run {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Override a scene value, e.g. `--set resolution.spacing=0.005` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Run the three reference cases with SPH and VOF at three resolutions and write
    /// `report.md` with SVG plots.
    Validate {
        /// Coarse resolutions and short runs (minutes; the default).
        #[arg(long, conflicts_with = "full")]
        quick: bool,
        /// The paper's resolutions and finer (hours).
        #[arg(long)]
        full: bool,
        /// Output folder (run folders and the report).
        #[arg(long)]
        out: PathBuf,
        /// No progress bars.
        #[arg(long)]
        quiet: bool,
    },
    /// Run the stiff and extreme cases and write `stability.md`.
    Stability {
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Shorter runs of the long cases.
        #[arg(long)]
        quick: bool,
        /// No progress bars.
        #[arg(long)]
        quiet: bool,
    },
}

fn progress_bar(quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:40} {msg} (left ~{eta})")
            .expect("template"),
    );
    bar
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Stability { out, quick, quiet } => {
            let multi = MultiProgress::new();
            if quiet {
                multi.set_draw_target(indicatif::ProgressDrawTarget::hidden());
            }
            let cases = multi.add(ProgressBar::new(0));
            cases.set_style(
                ProgressStyle::with_template(
                    "[{elapsed_precise}] cases {pos}/{len} {bar:30} {msg}",
                )
                .expect("template"),
            );
            let run_bar = multi.add(progress_bar(quiet));
            let run_handle = run_bar.clone();
            let mut on_start = |k: usize, n: usize, name: &str| {
                cases.set_length(n as u64);
                cases.set_position(k as u64);
                cases.set_message(name.to_string());
                run_handle.set_position(0);
                run_handle.reset_eta();
            };
            let bar_handle = run_bar.clone();
            let mut update = move |t: f64, end: f64| {
                bar_handle.set_position((1000.0 * t / end) as u64);
                bar_handle.set_message(format!("t = {t:.3} / {end} s"));
            };
            let result =
                ressac_examples::stability::stability(quick, &out, &mut on_start, &mut update);
            run_bar.finish_and_clear();
            cases.finish_and_clear();
            match result {
                Ok(report) => {
                    println!("report: {}", report.display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::Validate {
            quick: _,
            full,
            out,
            quiet,
        } => {
            let mode = if full { Mode::Full } else { Mode::Quick };
            let multi = MultiProgress::new();
            if quiet {
                multi.set_draw_target(indicatif::ProgressDrawTarget::hidden());
            }
            let matrix = multi.add(ProgressBar::new(0));
            matrix.set_style(
                ProgressStyle::with_template("[{elapsed_precise}] runs {pos}/{len} {bar:30} {msg}")
                    .expect("template"),
            );
            let run_bar = multi.add(progress_bar(quiet));
            let run_handle = run_bar.clone();
            let mut on_start = |k: usize, n: usize, spec: &ressac_examples::validate::RunSpec| {
                matrix.set_length(n as u64);
                matrix.set_position(k as u64);
                matrix.set_message(spec.folder());
                run_handle.set_position(0);
                run_handle.reset_eta();
            };
            let bar_handle = run_bar.clone();
            let mut update = move |t: f64, end: f64| {
                bar_handle.set_position((1000.0 * t / end) as u64);
                bar_handle.set_message(format!("t = {t:.3} / {end} s"));
            };
            let result = validate(mode, &out, &mut on_start, &mut update);
            run_bar.finish_and_clear();
            matrix.finish_and_clear();
            match result {
                Ok(report) => {
                    println!("report: {}", report.display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::Run {
            scene,
            out,
            overrides,
            quiet,
        } => {
            let bar = progress_bar(quiet);
            let bar_handle = bar.clone();
            let mut update = move |t: f64, end: f64| {
                bar_handle.set_position((1000.0 * t / end) as u64);
                bar_handle.set_message(format!("t = {t:.3} / {end} s"));
            };
            let result = run_file(&scene, &overrides, &out, &mut update);
            bar.finish_and_clear();
            match result {
                Ok(summary) => {
                    println!("{}", brief(&summary));
                    ExitCode::SUCCESS
                }
                Err(CliError::Input(message)) => {
                    eprintln!("error: {message}");
                    ExitCode::from(2)
                }
                Err(CliError::Stopped(message)) => {
                    eprintln!("error: {message}");
                    eprintln!(
                        "(gauges so far, summary.json and failure_neighbourhood.vtp are in {})",
                        out.display()
                    );
                    ExitCode::from(3)
                }
            }
        }
    }
}

/// A few lines from the summary.
fn brief(summary: &serde_json::Value) -> String {
    let get = |k: &str| summary.get(k).cloned().unwrap_or_default();
    format!(
        "{} ({}): {} steps in {:.1} s, {:.3e} particle-steps/s; mass error {:.2e}; errors {}",
        get("scene")
            .as_str()
            .or(get("case").as_str())
            .unwrap_or("?"),
        get("method").as_str().unwrap_or("?"),
        get("steps"),
        get("wall_time_s").as_f64().unwrap_or(0.0),
        get("particle_steps_per_second")
            .as_f64()
            .or(get("cell_steps_per_second").as_f64())
            .unwrap_or(0.0),
        get("mass_error").as_f64().unwrap_or(0.0),
        get("errors"),
    )
}
