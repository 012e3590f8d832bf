//! `ressac`: run a scene file into a run folder (`run`, `rerun`), the validation matrix and
//! its report (`validate`), the stability suite (`stability`), the plugins this program knows
//! (`plugins`) and a scene checked without running it (`check`).

use clap::{Args, Parser, Subcommand};
use ressac_examples::progress::{closing_summary, ProgressMode, RunDisplay, SeriesDisplay};
use ressac_examples::run::{read_scene_file, recorded_scene, restart_observed};
use ressac_examples::scenes::read_fragment;
use ressac_examples::validate::{validate, Mode, ValidateOptions};
use ressac_examples::{run_observed, CliError};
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
    /// Run a scene file and write its run folder, or continue the run of a folder from its
    /// checkpoint (`--restart DIR`).
    Run {
        /// The scene file (TOML).
        #[arg(required_unless_present = "restart")]
        scene: Option<PathBuf>,
        /// Continue the SPH run in DIR from its checkpoint (`checkpoint.bin`, written every
        /// `run.checkpoint_interval` s), with the scene it holds, writing on into DIR; `--set`
        /// may change only run.end_time, run.checkpoint_interval, run.threads and
        /// run.busy_workers.
        #[arg(long, value_name = "DIR", conflicts_with_all = ["scene", "fragments", "out", "force"])]
        restart: Option<PathBuf>,
        #[command(flatten)]
        settings: SceneSettings,
        /// Output folder.
        #[arg(long, required_unless_present = "restart")]
        out: Option<PathBuf>,
        /// Replace the run an existing output folder holds (its files are deleted first);
        /// without it such a folder is refused.
        #[arg(long)]
        force: bool,
        /// No progress bar or progress lines (warnings and the closing summary remain).
        #[arg(long)]
        quiet: bool,
    },
    /// Run again the run a folder records (the scene as run, from its `summary.json`) into
    /// another folder; on one thread (`run.threads = 1`) it writes the same gauges.csv.
    Rerun {
        /// The run folder to reproduce.
        dir: PathBuf,
        /// Override a value of the recorded scene (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        #[command(flatten)]
        output: RunOutput,
    },
    /// List every plugin this program knows, by trait, with its parameters and defaults.
    Plugins,
    /// Check a scene without running it: print it with every default filled in, its
    /// particle count, memory and time step.
    Check {
        /// The scene file (TOML).
        scene: PathBuf,
        #[command(flatten)]
        settings: SceneSettings,
    },
    /// Run the four reference cases with SPH and VOF at three resolutions and write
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
        /// Run only these cases' matrices, comma-separated (dam_break, sloshing, obstacle,
        /// lobovsky; default: all). Two processes given disjoint cases and `--no-stability`
        /// (each would run the stability section into the same folder) can fill one output
        /// folder; a last `--reuse` run over all cases then writes the whole report.
        #[arg(long, value_delimiter = ',', value_name = "CASE,...")]
        cases: Vec<String>,
        /// Override a scene value of every SPH run, after its set (repeatable), for example
        /// `--set 'run.pair_precision="F32"'`; the report lists the overrides.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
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
    /// Fuzz the scene files: mutated shipped scenes through parsing, validation and a few
    /// steps; exits 1 when a case panics, hangs, writes NaN or is refused with a poor message.
    Fuzz {
        /// Number of cases.
        #[arg(long, default_value_t = 10_000)]
        cases: u64,
        /// Seed of the generator.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Index of the first case (replay case K with `--first K --cases 1`).
        #[arg(long, default_value_t = 0)]
        first: u64,
        /// Steps each accepted run takes before it is stopped.
        #[arg(long, default_value_t = 3)]
        steps: u64,
        /// Folder of the scratch run folders and of the failing scenes.
        #[arg(long)]
        out: PathBuf,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
}

/// A scene's fragments and overrides (`run`, `check`).
#[derive(Args)]
struct SceneSettings {
    /// Apply a scene fragment: a TOML file of scene tables, such as Ressac's recommended
    /// plugin set `examples/scenes/sets/ressac.toml`. Its keys override the scene's, in the
    /// order of the file, before any `--set` (repeatable, applied in order).
    #[arg(long = "with", value_name = "FILE")]
    fragments: Vec<PathBuf>,
    /// Override a scene value, e.g. `--set resolution.spacing=0.005` (repeatable; after the
    /// fragments of `--with`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    overrides: Vec<String>,
}

impl SceneSettings {
    /// The fragments' keys, then the overrides, as `key=value` settings.
    fn settings(self) -> Result<Vec<String>, CliError> {
        let mut settings = Vec::new();
        for fragment in &self.fragments {
            settings.extend(read_fragment(fragment)?);
        }
        settings.extend(self.overrides);
        Ok(settings)
    }
}

/// Where a run writes and what it shows (`run`, `rerun`).
#[derive(Args)]
struct RunOutput {
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
    /// Replace the run an existing output folder holds (its files are deleted first);
    /// without it such a folder is refused.
    #[arg(long)]
    force: bool,
    /// No progress bar or progress lines (warnings and the closing summary remain).
    #[arg(long)]
    quiet: bool,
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

/// Prints the report's path and which cases (`what`: how many of what) failed their
/// criterion; the exit code for it.
fn cases_failed(report: &std::path::Path, what: &str, failed: &[String]) -> ExitCode {
    println!("report: {}", report.display());
    eprintln!(
        "error: {what} failed their criterion: {}",
        failed.join(", ")
    );
    ExitCode::from(STABILITY_FAILED_EXIT)
}

/// Exit code of `ressac stability` when a case fails its criterion (and of `ressac
/// validate` when a case of its stability section does).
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

/// Writing to a closed pipe (`ressac plugins | head -3`) ends the program the way it ends
/// other Unix tools, by SIGPIPE (a shell reports status 141), rather than with the panic of
/// a `println!` that fails: Rust starts programs with SIGPIPE ignored, so this restores its
/// default action. The files a run has written stay whole, as for any kill.
#[cfg(unix)]
fn end_quietly_on_a_closed_pipe() {
    // SAFETY: sets the disposition of one signal to its default action; called first thing
    // in `main`, before any thread or handler exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    #[cfg(unix)]
    end_quietly_on_a_closed_pipe();
    let cli = Cli::parse();
    // The fuzz harness stops its own runs after a few steps through the stop request; a
    // signal there simply ends the process (its failures are written as they are found).
    if !matches!(cli.command, Command::Fuzz { .. }) {
        stop_on_signals();
    }
    match cli.command {
        Command::Fuzz {
            cases,
            seed,
            first,
            steps,
            out,
            quiet,
        } => {
            let mut options = ressac_examples::fuzz::FuzzOptions::new(cases, seed, &out);
            options.first = first;
            options.steps = steps;
            let bar = if quiet || !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
                indicatif::ProgressBar::hidden()
            } else {
                indicatif::ProgressBar::new(cases)
            };
            let result =
                ressac_examples::fuzz::fuzz(&options, &mut |done, _| bar.set_position(done));
            bar.finish_and_clear();
            match result {
                Ok(report) => {
                    print!("{}", report.text());
                    if report.failures.is_empty() {
                        ExitCode::SUCCESS
                    } else {
                        println!("failing scenes: {}", out.join("failures").display());
                        ExitCode::from(1)
                    }
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::Lobovsky { runs } => {
            for dir in runs {
                let compared = ressac_examples::metrics::GaugeTable::read(&dir.join("gauges.csv"))
                    .and_then(|table| {
                        let sampled = ressac_examples::lobovsky::sampled_sensors(&dir)?;
                        ressac_examples::lobovsky::compare(&table, &sampled, 1000.0)
                    });
                match compared {
                    Ok(errors) => {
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
            let mut display = SeriesDisplay::new("cases", ProgressMode::detect(quiet));
            let mut update = display.run_progress();
            let result = ressac_examples::stability::stability(
                quick,
                reuse,
                &only,
                &out,
                &mut |k, n, name| display.start(k, n, name),
                &mut update,
            );
            display.finish();
            match result {
                Ok(outcome) if outcome.failed.is_empty() => {
                    println!(
                        "report: {} ({} cases, all pass)",
                        outcome.report.display(),
                        outcome.cases
                    );
                    ExitCode::SUCCESS
                }
                Ok(outcome) => cases_failed(
                    &outcome.report,
                    &format!("{} of {} cases", outcome.failed.len(), outcome.cases),
                    &outcome.failed,
                ),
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
            cases,
            sets,
            quiet,
        } => {
            let mut options = ValidateOptions::new(if full { Mode::Full } else { Mode::Quick });
            options.threads = threads;
            options.cases = cases;
            options.sph_overrides = sets;
            options.reuse = reuse;
            options.stability = !no_stability;
            let mut display = SeriesDisplay::new("runs", ProgressMode::detect(quiet));
            let mut update = display.run_progress();
            let result = validate(
                &options,
                &out,
                &mut |k, n, name: &str| display.start(k, n, name),
                &mut update,
            );
            display.finish();
            match result {
                Ok(outcome) if !outcome.stability_failed.is_empty() => {
                    let failed = &outcome.stability_failed;
                    let what = format!("{} stability case(s) of the report", failed.len());
                    cases_failed(&outcome.report, &what, failed)
                }
                other => report_outcome(other.map(|outcome| outcome.report)),
            }
        }
        Command::Run {
            scene,
            restart,
            settings,
            out,
            force,
            quiet,
        } => {
            if let Some(dir) = restart {
                return restart_run(&dir, &settings.overrides, quiet);
            }
            let (Some(scene), Some(out)) = (scene, out) else {
                return input_error(&CliError::Input(
                    "`ressac run` needs a scene file and --out, or --restart DIR".into(),
                ));
            };
            let output = RunOutput { out, force, quiet };
            let scene = settings
                .settings()
                .and_then(|settings| Ok((read_scene_file(&scene)?, settings)));
            match scene {
                Ok((text, settings)) => run(&text, &settings, &output),
                Err(e) => input_error(&e),
            }
        }
        Command::Rerun {
            dir,
            overrides,
            output,
        } => match recorded_scene(&dir) {
            Ok(text) => run(&text, &overrides, &output),
            Err(e) => input_error(&e),
        },
        Command::Plugins => {
            ressac_examples::link_plugins();
            print!(
                "{}",
                ressac_core::catalogue::render(&ressac_core::catalogue::catalogue())
            );
            ExitCode::SUCCESS
        }
        Command::Check { scene, settings } => {
            let report = settings.settings().and_then(|settings| {
                ressac_examples::check::check_text(&read_scene_file(&scene)?, &settings)
            });
            match report {
                Ok(report) => {
                    print!("{report}");
                    ExitCode::SUCCESS
                }
                Err(e) => input_error(&e),
            }
        }
    }
}

/// Prints a bad-input error; exit code 2.
fn input_error(e: &CliError) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(2)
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

/// `ressac run` and `ressac rerun`: the scene text with its settings (fragments' keys, then
/// overrides) into the output folder, showing its progress; prints the closing summary.
fn run(text: &str, settings: &[String], output: &RunOutput) -> ExitCode {
    let out = &output.out;
    if let Err(message) = claim_output_folder(out, output.force) {
        eprintln!("error: {message}");
        return ExitCode::from(2);
    }
    let mut display = RunDisplay::new(ProgressMode::detect(output.quiet));
    let result = run_observed(text, settings, out, &mut display);
    display.finish();
    run_ended(result, out)
}

/// `ressac run --restart DIR`: the run of DIR continued from its checkpoint, with the
/// overrides of a restart's settings.
fn restart_run(dir: &Path, overrides: &[String], quiet: bool) -> ExitCode {
    let mut display = RunDisplay::new(ProgressMode::detect(quiet));
    let result = restart_observed(dir, overrides, &mut display);
    display.finish();
    run_ended(result, dir)
}

/// The closing summary of a run into `out`, or its error; the exit code.
fn run_ended(result: Result<serde_json::Value, CliError>, out: &Path) -> ExitCode {
    match result {
        Ok(summary) => {
            println!("{}", closing_summary(&summary, out));
            ExitCode::SUCCESS
        }
        Err(CliError::Input(message) | CliError::Output(message)) => {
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
    let kept: Vec<&str> = [
        "gauges.csv",
        "summary.json",
        "checkpoint.bin",
        "failure_neighbourhood.vtp",
    ]
    .into_iter()
    .filter(|f| out.join(f).exists())
    .collect();
    if kept.is_empty() {
        "no files".into()
    } else {
        kept.join(", ")
    }
}
