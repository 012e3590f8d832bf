//! `ressac`: run a scene file into a run folder (`run`), the validation matrix and its report
//! (`validate`), the stability suite (`stability`).

use clap::{Parser, Subcommand};
use indicatif::MultiProgress;
use indicatif::{ProgressBar, ProgressStyle};
use ressac_examples::scenes::read_fragment;
use ressac_examples::validate::{validate, Mode, ValidateOptions};
use ressac_examples::{run_file, CliError};
use std::path::{Path, PathBuf};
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
        /// Apply a scene fragment: a TOML file of scene tables, such as Ressac's
        /// recommended plugin set `examples/scenes/sets/ressac.toml`. Its keys override the
        /// scene's, in the order of the file, before any `--set` (repeatable, applied in
        /// order).
        #[arg(long = "with", value_name = "FILE")]
        fragments: Vec<PathBuf>,
        /// Override a scene value, e.g. `--set resolution.spacing=0.005` (repeatable; after
        /// the fragments of `--with`).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// Replace the run an existing output folder holds (its files are deleted first);
        /// without it such a folder is refused.
        #[arg(long)]
        force: bool,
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
        /// Worker threads of each SPH run (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Keep run folders that already hold the same run (`spec.json` and `summary.json`)
        /// instead of running them again; the report uses their recorded wall times.
        #[arg(long)]
        reuse: bool,
        /// Leave out the report's stability section.
        #[arg(long)]
        no_stability: bool,
        /// No progress bars.
        #[arg(long)]
        quiet: bool,
    },
    /// Compare run folders of the Lobovsky (2014) dam break with the experiment: water
    /// levels, impact time and wall pressures, as markdown.
    Lobovsky {
        /// Run folders of `examples/scenes/lobovsky_dam_break.toml`.
        runs: Vec<PathBuf>,
    },
    /// Run the stiff and extreme cases, check each against its criterion and write
    /// `stability.md` and `stability.json` (rewritten as cases finish); exits with 1 when a
    /// case fails its criterion.
    Stability {
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Shorter runs of the long cases.
        #[arg(long)]
        quick: bool,
        /// Keep case folders that already hold the same run (`spec.json` and `summary.json`).
        #[arg(long)]
        reuse: bool,
        /// Run only these cases (comma-separated names, as in the table).
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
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

/// Sets a run bar to simulated time t of `end`.
fn show_time(bar: &ProgressBar, t: f64, end: f64) {
    bar.set_position((1000.0 * t / end) as u64);
    bar.set_message(format!("t = {t:.3} / {end} s"));
}

/// Two bars for a series of runs: the series (`label` k/n) and the current run.
struct SeriesBars {
    series: ProgressBar,
    run: ProgressBar,
}

impl SeriesBars {
    fn new(label: &str, quiet: bool) -> Self {
        let multi = MultiProgress::new();
        if quiet {
            multi.set_draw_target(indicatif::ProgressDrawTarget::hidden());
        }
        let series = multi.add(ProgressBar::new(0));
        series.set_style(
            ProgressStyle::with_template(&format!(
                "[{{elapsed_precise}}] {label} {{pos}}/{{len}} {{bar:30}} {{msg}}"
            ))
            .expect("template"),
        );
        let run = multi.add(progress_bar(quiet));
        Self { series, run }
    }
    fn start(&self, k: usize, n: usize, name: String) {
        self.series.set_length(n as u64);
        self.series.set_position(k as u64);
        self.series.set_message(name);
        self.run.set_position(0);
        self.run.reset_eta();
    }
    fn finish(&self) {
        self.run.finish_and_clear();
        self.series.finish_and_clear();
    }
}

/// Prints the report path, or the error.
fn report_outcome(result: Result<PathBuf, CliError>) -> ExitCode {
    match result {
        Ok(report) => {
            println!("report: {}", report.display());
            ExitCode::SUCCESS
        }
        Err(CliError::Interrupted(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(INTERRUPTED_EXIT)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// Exit code of `ressac stability` when a case fails its criterion.
const STABILITY_FAILED_EXIT: u8 = 1;

/// Exit code of a run stopped by SIGINT or SIGTERM (128 + SIGINT, as shells report it).
const INTERRUPTED_EXIT: u8 = 130;

/// On SIGINT or SIGTERM, every run stops at its next step and writes its gauges and
/// summary; a second signal exits at once.
fn stop_on_signals() {
    let handler = || {
        if ressac_core::run::stop_requested() {
            std::process::exit(INTERRUPTED_EXIT as i32);
        }
        eprintln!("\nstopping after the current step (send the signal again to quit now)");
        ressac_core::run::request_stop();
    };
    if let Err(e) = ctrlc::set_handler(handler) {
        eprintln!(
            "warning: no signal handler ({e}): an interrupted run keeps only its flushed gauges"
        );
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    stop_on_signals();
    match cli.command {
        Command::Lobovsky { runs } => {
            for dir in runs {
                match ressac_examples::metrics::GaugeTable::read(&dir.join("gauges.csv")) {
                    Ok(table) => {
                        let sampled = ressac_examples::lobovsky::sampled_sensors(&dir);
                        let errors = ressac_examples::lobovsky::compare(&table, &sampled, 1000.0);
                        println!(
                            "{}",
                            ressac_examples::lobovsky::markdown(
                                &dir.display().to_string(),
                                &errors
                            )
                        );
                    }
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(2);
                    }
                }
            }
            ExitCode::SUCCESS
        }
        Command::Stability {
            out,
            quick,
            reuse,
            only,
            quiet,
        } => {
            let bars = SeriesBars::new("cases", quiet);
            let run_bar = bars.run.clone();
            let mut update = move |t: f64, end: f64| show_time(&run_bar, t, end);
            let result = ressac_examples::stability::stability(
                quick,
                reuse,
                &only,
                &out,
                &mut |k, n, name| bars.start(k, n, name.to_string()),
                &mut update,
            );
            bars.finish();
            match result {
                Ok(outcome) if outcome.failed.is_empty() => {
                    println!(
                        "report: {} ({} cases, all pass)",
                        outcome.report.display(),
                        outcome.cases
                    );
                    ExitCode::SUCCESS
                }
                Ok(outcome) => {
                    println!("report: {}", outcome.report.display());
                    eprintln!(
                        "error: {} of {} cases failed their criterion: {}",
                        outcome.failed.len(),
                        outcome.cases,
                        outcome.failed.join(", ")
                    );
                    ExitCode::from(STABILITY_FAILED_EXIT)
                }
                Err(e) => report_outcome(Err(e)),
            }
        }
        Command::Validate {
            quick: _,
            full,
            out,
            threads,
            reuse,
            no_stability,
            quiet,
        } => {
            let mut options = ValidateOptions::new(if full { Mode::Full } else { Mode::Quick });
            options.threads = threads;
            options.reuse = reuse;
            options.stability = !no_stability;
            let bars = SeriesBars::new("runs", quiet);
            let run_bar = bars.run.clone();
            let mut update = move |t: f64, end: f64| show_time(&run_bar, t, end);
            let result = validate(
                &options,
                &out,
                &mut |k, n, name: &str| bars.start(k, n, name.to_string()),
                &mut update,
            );
            bars.finish();
            report_outcome(result)
        }
        Command::Run {
            scene,
            out,
            fragments,
            overrides,
            force,
            quiet,
        } => {
            if let Err(message) = claim_output_folder(&out, force) {
                eprintln!("error: {message}");
                return ExitCode::from(2);
            }
            run(&scene, &out, &fragments, overrides, quiet)
        }
    }
}

/// An output folder that holds another run (its `gauges.csv` or `summary.json`) is refused,
/// or with `force` emptied of its files, so that a run folder never mixes two runs.
fn claim_output_folder(out: &Path, force: bool) -> Result<(), String> {
    let holds_run = ["gauges.csv", "summary.json"]
        .iter()
        .any(|f| out.join(f).exists());
    if !holds_run {
        return Ok(());
    }
    if !force {
        return Err(format!(
            "--out {} holds another run (gauges.csv or summary.json): choose another folder, or give --force to replace it",
            out.display()
        ));
    }
    let entries = std::fs::read_dir(out).map_err(|e| format!("{}: {e}", out.display()))?;
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_file() {
            std::fs::remove_file(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        }
    }
    Ok(())
}

/// `ressac run`: the fragments' settings, then the `--set` overrides, over the scene file.
fn run(
    scene: &Path,
    out: &Path,
    fragments: &[PathBuf],
    overrides: Vec<String>,
    quiet: bool,
) -> ExitCode {
    let mut settings = Vec::new();
    for fragment in fragments {
        match read_fragment(fragment) {
            Ok(fragment_settings) => settings.extend(fragment_settings),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        }
    }
    settings.extend(overrides);
    let bar = progress_bar(quiet);
    let bar_handle = bar.clone();
    let mut update = move |t: f64, end: f64| show_time(&bar_handle, t, end);
    let result = run_file(scene, &settings, out, &mut update);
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
            eprintln!("({} in {})", kept_files(out), out.display());
            ExitCode::from(3)
        }
        Err(CliError::Interrupted(message)) => {
            eprintln!("error: {message}");
            eprintln!("({} in {})", kept_files(out), out.display());
            ExitCode::from(INTERRUPTED_EXIT)
        }
    }
}

/// The files a stopped run left, of those a user looks at first.
fn kept_files(out: &Path) -> String {
    let kept: Vec<&str> = ["gauges.csv", "summary.json", "failure_neighbourhood.vtp"]
        .into_iter()
        .filter(|f| out.join(f).exists())
        .collect();
    if kept.is_empty() {
        "no files".into()
    } else {
        kept.join(", ")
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
