//! `ressac`: run a scene file into a run folder.

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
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
        get("scene").as_str().unwrap_or("?"),
        get("method").as_str().unwrap_or("?"),
        get("steps"),
        get("wall_time_s").as_f64().unwrap_or(0.0),
        get("particle_steps_per_second").as_f64().unwrap_or(0.0),
        get("mass_error").as_f64().unwrap_or(0.0),
        get("errors"),
    )
}
