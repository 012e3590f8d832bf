//! `ressac fuzz`: structured fuzzing of scene files. Each case is a shipped scene (SPH or VOF,
//! coarsened so that a case costs milliseconds) with one to three mutations of its TOML
//! document — a key dropped, a value retyped, pushed to an extreme or made non-finite, a
//! plugin renamed, a table given an unknown key, an array entry duplicated or removed, a name
//! given a comma or a newline — run through parsing, validation, building and a few steps
//! into a run folder, exactly as `ressac run` runs a scene.
//!
//! A case fails when the scene is refused with a message that is not one line naming the
//! field (or prints a number with more than 20 digits), when anything panics, when a case
//! takes longer than the time limit (a hang), when an accepted run writes `NaN` or `inf` to
//! a file of its folder, or when it creates more particles than its size estimate said.
//! Everything else — refused with a good message, stopped with a diagnosis, ran its steps —
//! is a pass. Generation is deterministic from the seed, so a failure can be replayed with
//! `--seed S --first K --cases 1`; failing scenes are also written to the output folder.

use crate::run::run_text;
use crate::scenes::{scene_text, RECOMMENDED_SET};
use crate::CliError;
use ressac_core::scene::SizeEstimate;
use ressac_core::Scene;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How a fuzz campaign runs.
#[derive(Clone, Debug)]
pub struct FuzzOptions {
    /// Number of cases.
    pub cases: u64,
    /// Seed of the generator.
    pub seed: u64,
    /// Index of the first case (to replay one).
    pub first: u64,
    /// Steps each accepted run takes before it is stopped.
    pub steps: u64,
    /// Longest a case may take before it counts as a hang.
    pub time_limit: Duration,
    /// Largest accepted scene that is run (particles for SPH, cells for VOF); larger accepted
    /// scenes are only checked for their size estimate.
    pub largest_run: f64,
    /// Folder of the run folders and of the failing scenes.
    pub out: PathBuf,
}

impl FuzzOptions {
    /// `cases` cases from `seed`, 3 steps each, 20 s limit, runs up to 20 000 particles.
    pub fn new(cases: u64, seed: u64, out: &Path) -> Self {
        Self {
            cases,
            seed,
            first: 0,
            steps: 3,
            time_limit: Duration::from_secs(20),
            largest_run: 20_000.0,
            out: out.to_path_buf(),
        }
    }
}

/// What became of the cases.
#[derive(Clone, Debug, Default)]
pub struct FuzzReport {
    /// Cases run.
    pub cases: u64,
    /// Refused before any computation, with a good message.
    pub refused: u64,
    /// Accepted and ran their steps (or to their end).
    pub ran: u64,
    /// Accepted and stopped with a diagnosis.
    pub stopped: u64,
    /// Accepted but larger than [`FuzzOptions::largest_run`] (not run).
    pub too_large_to_run: u64,
    /// The failures.
    pub failures: Vec<FuzzFailure>,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// A failing case.
#[derive(Clone, Debug)]
pub struct FuzzFailure {
    /// Index of the case.
    pub case: u64,
    /// What failed.
    pub kind: &'static str,
    /// The message, panic or file content that failed.
    pub detail: String,
    /// The mutations applied.
    pub mutations: Vec<String>,
    /// The scene text of the case.
    pub scene: String,
}

impl FuzzReport {
    /// A few lines for a person.
    pub fn text(&self) -> String {
        let mut s = format!(
            "{} cases in {:.1} s: {} refused with a one-line message naming the field, {} ran their steps, {} stopped with a diagnosis, {} accepted but too large to run here; {} failures\n",
            self.cases,
            self.wall_time_s,
            self.refused,
            self.ran,
            self.stopped,
            self.too_large_to_run,
            self.failures.len()
        );
        for f in self.failures.iter().take(20) {
            let _ = writeln!(
                s,
                "  case {} [{}] after {}: {}",
                f.case,
                f.kind,
                f.mutations.join("; "),
                f.detail
            );
        }
        s
    }
}

/// The base scenes: every shipped scene, coarsened, and the SPH ones also with Ressac's set.
pub fn base_scenes() -> Vec<(String, String)> {
    let mut bases = Vec::new();
    let coarse = [
        ("dam_break.toml", scene_text("dam_break.toml"), "0.03"),
        ("sloshing.toml", scene_text("sloshing.toml"), "0.02"),
        ("obstacle.toml", scene_text("obstacle.toml"), "0.012"),
        (
            "free_sloshing.toml",
            include_str!("../../scenes/free_sloshing.toml"),
            "0.02",
        ),
        (
            "lobovsky_dam_break.toml",
            include_str!("../../scenes/lobovsky_dam_break.toml"),
            "0.04",
        ),
    ];
    let set = crate::scenes::fragment_overrides(RECOMMENDED_SET).expect("the shipped set parses");
    for (name, text, spacing) in coarse {
        let mut document = toml::from_str::<toml::Table>(text).expect("a shipped scene parses");
        set_path(
            &mut document,
            &["resolution", "spacing"],
            spacing.parse::<f64>().unwrap(),
        );
        set_path(&mut document, &["run", "threads"], 1_i64);
        bases.push((name.to_string(), toml::to_string(&document).unwrap()));
        let mut with_set = toml::Value::Table(document);
        for assignment in &set {
            ressac_core::scene::apply_override(&mut with_set, assignment).expect("set applies");
        }
        // The set's h/dx must not bring back the fine spacing.
        bases.push((
            format!("{name} + sets/ressac.toml"),
            toml::to_string(&with_set).unwrap(),
        ));
    }
    for (name, text, nx, ny) in [
        (
            "vof_dam_break.toml",
            scene_text("vof_dam_break.toml"),
            16,
            16,
        ),
        ("vof_sloshing.toml", scene_text("vof_sloshing.toml"), 16, 8),
        ("vof_obstacle.toml", scene_text("vof_obstacle.toml"), 24, 24),
        (
            "vof_free_sloshing.toml",
            include_str!("../../scenes/vof_free_sloshing.toml"),
            16,
            8,
        ),
    ] {
        let mut document = toml::from_str::<toml::Table>(text).expect("a shipped scene parses");
        set_path(&mut document, &["vof", "nx"], nx as i64);
        set_path(&mut document, &["vof", "ny"], ny as i64);
        bases.push((name.to_string(), toml::to_string(&document).unwrap()));
    }
    bases
}

fn set_path(table: &mut toml::Table, path: &[&str], value: impl Into<toml::Value>) {
    let (last, parents) = path.split_last().expect("a path");
    let mut node = table;
    for p in parents {
        node = node
            .get_mut(*p)
            .and_then(|v| v.as_table_mut())
            .expect("the shipped scene has the table");
    }
    node.insert(last.to_string(), value.into());
}

/// A small deterministic generator (SplitMix64).
struct Generator(u64);

impl Generator {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// One step of a path into a document.
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

fn path_text(path: &[Step]) -> String {
    let mut s = String::new();
    for step in path {
        match step {
            Step::Key(k) if s.is_empty() => s.push_str(k),
            Step::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Step::Index(i) => {
                let _ = write!(s, "[{i}]");
            }
        }
    }
    s
}

/// Every node of the document below the root, with its path.
fn nodes(value: &toml::Value, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match value {
        toml::Value::Table(table) => {
            for (k, v) in table {
                path.push(Step::Key(k.clone()));
                out.push(path.clone());
                nodes(v, path, out);
                path.pop();
            }
        }
        toml::Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                path.push(Step::Index(i));
                out.push(path.clone());
                nodes(v, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn node_mut<'a>(value: &'a mut toml::Value, path: &[Step]) -> Option<&'a mut toml::Value> {
    let mut node = value;
    for step in path {
        node = match step {
            Step::Key(k) => node.as_table_mut()?.get_mut(k)?,
            Step::Index(i) => node.as_array_mut()?.get_mut(*i)?,
        };
    }
    Some(node)
}

/// Plugin and choice names a mutation may swap in: every name registered in this program
/// (so that the rest of a table is checked against another plugin's fields), the
/// stabilisation choices and a bogus one.
pub fn plugin_names() -> Vec<String> {
    let mut names: Vec<String> = ressac_core::catalogue::catalogue()
        .into_iter()
        .flat_map(|group| group.plugins.into_iter().map(|p| p.name.to_string()))
        .collect();
    names.extend(["Shepard", "Fickian", "Bogus"].map(String::from));
    names
}

/// Values a retyping mutation may put anywhere.
fn odd_value(generator: &mut Generator) -> toml::Value {
    use toml::Value as V;
    let values = [
        V::String("abc".into()),
        V::String(String::new()),
        V::Boolean(true),
        V::Integer(0),
        V::Integer(-1),
        V::Integer(1 << 62),
        V::Integer(i64::MIN),
        V::Float(0.0),
        V::Float(-1.0),
        V::Float(1e300),
        V::Float(-1e300),
        V::Float(1e-300),
        V::Float(f64::NAN),
        V::Float(f64::INFINITY),
        V::Float(f64::NEG_INFINITY),
        V::Float(1e9),
        V::Float(1e-12),
        V::Float(1e10),
        V::Array(vec![]),
        V::Array(vec![V::Float(1.0)]),
        V::Array(vec![V::Float(1.0), V::Float(1e300), V::Float(-2.0)]),
        V::Table(toml::Table::new()),
    ];
    generator.pick(&values).clone()
}

/// Applies one mutation to `document`; returns its description.
fn mutate(document: &mut toml::Value, generator: &mut Generator, names: &[String]) -> String {
    let mut all = Vec::new();
    nodes(document, &mut Vec::new(), &mut all);
    let path = generator.pick(&all).clone();
    let where_ = path_text(&path);
    let (parent_path, last) = path.split_at(path.len() - 1);
    let kind = generator.below(100);
    let node = node_mut(document, &path).expect("a listed node");
    match kind {
        // Scale a number by a factor from physical to absurd: the most likely to be accepted
        // and reach the run.
        0..=29 => {
            let factors = [-1.0, 0.0, 1e-6, 1e-3, 0.1, 0.5, 2.0, 10.0, 1e3, 1e6];
            let factor = *generator.pick(&factors);
            match node {
                toml::Value::Float(x) => {
                    *x *= factor;
                    format!("{where_} ×{factor}")
                }
                toml::Value::Integer(n) => {
                    *n = (*n as f64 * factor).clamp(-1e18, 1e18) as i64;
                    format!("{where_} ×{factor}")
                }
                _ => {
                    *node = odd_value(generator);
                    format!("{where_} = {}", short(node))
                }
            }
        }
        30..=49 => {
            *node = odd_value(generator);
            format!("{where_} = {}", short(node))
        }
        50..=59 => {
            if let toml::Value::String(s) = node {
                let name = generator.pick(names).clone();
                let suffixes = ["", ",x", "\nx", "/x", " x", "\"x"];
                let suffix = *generator.pick(&suffixes);
                *s = if generator.below(2) == 0 {
                    name
                } else {
                    format!("{s}{suffix}")
                };
                format!("{where_} = {s:?}")
            } else {
                *node = odd_value(generator);
                format!("{where_} = {}", short(node))
            }
        }
        60..=74 => {
            let parent = node_mut(document, parent_path).expect("a listed node's parent");
            match (parent, &last[0]) {
                (toml::Value::Table(t), Step::Key(k)) => {
                    t.remove(k);
                }
                (toml::Value::Array(a), Step::Index(i)) => {
                    a.remove(*i);
                }
                _ => {}
            }
            format!("drop {where_}")
        }
        75..=84 => {
            let parent = node_mut(document, parent_path).expect("a listed node's parent");
            match (parent, &last[0]) {
                (toml::Value::Array(a), Step::Index(i)) => {
                    let copy = a[*i].clone();
                    a.push(copy);
                    format!("duplicate {where_}")
                }
                (toml::Value::Table(t), _) => {
                    t.insert("unknown_key".into(), toml::Value::Float(1.0));
                    format!("unknown key beside {where_}")
                }
                _ => format!("nothing at {where_}"),
            }
        }
        _ => {
            // A number nudged across a boundary: just below 0, just outside the tank.
            match node {
                toml::Value::Float(x) => {
                    let nudges = [-1e-9, 1e-9, -0.5, 0.5, 1.0];
                    let nudge = *generator.pick(&nudges);
                    *x += nudge;
                    format!("{where_} {nudge:+}")
                }
                toml::Value::Integer(n) => {
                    *n = n.saturating_add(*generator.pick(&[-1_i64, 1, 1000]));
                    format!("{where_} = {n}")
                }
                _ => {
                    *node = odd_value(generator);
                    format!("{where_} = {}", short(node))
                }
            }
        }
    }
}

fn short(value: &toml::Value) -> String {
    ressac_core::scene::overrides::short_value(value)
}

/// The case `index` of the campaign `seed`: its base scene's name, its text and mutations.
pub fn generate(
    seed: u64,
    index: u64,
    bases: &[(String, String)],
    names: &[String],
) -> (String, Vec<String>) {
    let mut generator = Generator(seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03));
    let (base_name, base) = generator.pick(bases);
    let mut document = toml::Value::Table(toml::from_str(base).expect("base parses"));
    let count = 1 + generator.below(3);
    let mut mutations = vec![format!("from {base_name}")];
    for _ in 0..count {
        mutations.push(mutate(&mut document, &mut generator, names));
    }
    let text = toml::to_string(&document).unwrap_or_else(|_| base.clone());
    (text, mutations)
}

/// Whether a refusal message is one line that says what and where: it names a field in
/// backquotes or as `field = value`, and prints no number of more than 20 digits.
fn good_message(message: &str) -> Result<(), String> {
    if message.contains('\n') {
        return Err("a message of several lines".into());
    }
    let longest_digits = message
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    if longest_digits > 20 {
        return Err(format!("a number of {longest_digits} digits"));
    }
    let names_a_field =
        message.contains('`') || message.contains(" = ") || message.contains("--set");
    if !names_a_field {
        return Err("names no field".into());
    }
    Ok(())
}

/// The first file of `dir` holding a `NaN` or `inf` token, with the line.
fn non_finite_output(dir: &Path) -> Option<String> {
    let entries = std::fs::read_dir(dir).ok()?;
    for entry in entries.flatten() {
        let path = entry.path();
        let text_file = path
            .extension()
            .is_some_and(|e| e == "csv" || e == "json" || e == "pvd");
        if !text_file {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        for line in text.lines() {
            let bad = line
                .split(|c: char| !c.is_ascii_alphanumeric())
                .any(|w| matches!(w.to_ascii_lowercase().as_str(), "nan" | "inf" | "infinity"));
            if bad {
                let name = path.file_name().unwrap_or_default().to_string_lossy();
                return Some(format!(
                    "{name}: {}",
                    line.chars().take(160).collect::<String>()
                ));
            }
        }
    }
    None
}

/// The particle counts an SPH summary reports against its scene's estimate.
fn estimate_exceeded(estimate: &SizeEstimate, summary: &serde_json::Value) -> Option<String> {
    let count = |key: &str| summary["resolution"][key].as_f64().unwrap_or(0.0);
    let (fluid, walls) = (count("fluid_particles"), count("boundary_particles"));
    let slack = |e: f64| 1.01 * e + 16.0;
    (fluid > slack(estimate.fluid_particles) || walls > slack(estimate.wall_particles)).then(|| {
        format!(
            "created {fluid} water and {walls} wall particles, estimated {} and {}",
            estimate.fluid_particles, estimate.wall_particles
        )
    })
}

/// How big an accepted scene is: its cells (VOF) or its particles with the estimate they
/// come from (SPH); `None` when it is refused.
fn accepted_size(text: &str) -> Option<(f64, Option<SizeEstimate>)> {
    let document = toml::from_str::<toml::Table>(text).ok()?;
    if document.get("method").and_then(|m| m.as_str()) == Some("vof") {
        let grid = document.get("vof")?;
        let nx = grid.get("nx")?.as_integer()? as f64;
        let ny = grid.get("ny")?.as_integer()? as f64;
        return Some((nx * ny, None));
    }
    let size = Scene::from_toml(text, &[]).ok()?.size_estimate();
    Some((size.particles(), Some(size)))
}

/// Runs a campaign. `progress(done, total)` is called after each case.
pub fn fuzz(
    options: &FuzzOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<FuzzReport, CliError> {
    crate::link_plugins();
    let bases = base_scenes();
    let names = plugin_names();
    let runs = options.out.join("runs");
    let failures_dir = options.out.join("failures");
    crate::create_output_dir(&options.out)?;
    let started = Instant::now();
    let mut report = FuzzReport::default();

    // The watchdog: a case that runs past the time limit is a hang; it cannot be stopped
    // from outside, so the scene is saved and the process exits.
    let current = Arc::new(AtomicU64::new(u64::MAX));
    let case_started = Arc::new(Mutex::new(Instant::now()));
    let done = Arc::new(AtomicBool::new(false));
    let watchdog = {
        let (current, case_started, done) = (current.clone(), case_started.clone(), done.clone());
        let limit = options.time_limit;
        let (seed, failures_dir, bases, names) = (
            options.seed,
            failures_dir.clone(),
            bases.clone(),
            names.clone(),
        );
        std::thread::spawn(move || {
            while !done.load(Ordering::SeqCst) {
                std::thread::sleep(Duration::from_millis(200));
                let case = current.load(Ordering::SeqCst);
                let elapsed = case_started.lock().map(|s| s.elapsed()).unwrap_or_default();
                if case != u64::MAX && elapsed > limit {
                    let (text, mutations) = generate(seed, case, &bases, &names);
                    let _ = std::fs::create_dir_all(&failures_dir);
                    let path = failures_dir.join(format!("hang_{seed}_{case}.toml"));
                    let _ = std::fs::write(&path, &text);
                    eprintln!(
                        "fuzz: case {case} (seed {seed}) has run for more than {} s: a hang; after {}; scene in {}",
                        limit.as_secs(),
                        mutations.join("; "),
                        path.display()
                    );
                    std::process::exit(1);
                }
            }
        })
    };

    let previous_hook = std::panic::take_hook();
    let panic_message = Arc::new(Mutex::new(String::new()));
    {
        let panic_message = panic_message.clone();
        std::panic::set_hook(Box::new(move |info| {
            if let Ok(mut m) = panic_message.lock() {
                *m = info.to_string().replace('\n', " ");
            }
        }));
    }

    for index in options.first..options.first + options.cases {
        let (text, mutations) = generate(options.seed, index, &bases, &names);
        if let Ok(mut s) = case_started.lock() {
            *s = Instant::now();
        }
        current.store(index, Ordering::SeqCst);
        let outcome = run_case(&text, &runs, options);
        current.store(u64::MAX, Ordering::SeqCst);
        ressac_core::run::clear_stop_request();
        report.cases += 1;
        let failure = match outcome {
            CaseOutcome::Refused => {
                report.refused += 1;
                None
            }
            CaseOutcome::Ran => {
                report.ran += 1;
                None
            }
            CaseOutcome::Stopped => {
                report.stopped += 1;
                None
            }
            CaseOutcome::TooLarge => {
                report.too_large_to_run += 1;
                None
            }
            CaseOutcome::Failed(kind, detail) => Some((kind, detail)),
            CaseOutcome::Panicked => Some((
                "panic",
                panic_message.lock().map(|m| m.clone()).unwrap_or_default(),
            )),
        };
        if let Some((kind, detail)) = failure {
            let _ = std::fs::create_dir_all(&failures_dir);
            let _ = std::fs::write(
                failures_dir.join(format!("{kind}_{}_{index}.toml", options.seed)),
                format!("# {}\n# {detail}\n{text}", mutations.join("; ")),
            );
            report.failures.push(FuzzFailure {
                case: index,
                kind,
                detail,
                mutations,
                scene: text,
            });
        }
        progress(report.cases, options.cases);
    }
    std::panic::set_hook(previous_hook);
    done.store(true, Ordering::SeqCst);
    let _ = watchdog.join();
    let _ = std::fs::remove_dir_all(&runs);
    report.wall_time_s = started.elapsed().as_secs_f64();
    Ok(report)
}

enum CaseOutcome {
    Refused,
    Ran,
    Stopped,
    TooLarge,
    Failed(&'static str, String),
    Panicked,
}

fn run_case(text: &str, runs: &Path, options: &FuzzOptions) -> CaseOutcome {
    let attempt = std::panic::catch_unwind(|| {
        let accepted = accepted_size(text);
        if accepted.is_some_and(|(size, _)| size > options.largest_run) {
            return CaseOutcome::TooLarge;
        }
        let estimate = accepted.and_then(|(_, estimate)| estimate);
        let _ = std::fs::remove_dir_all(runs);
        let mut steps = 0;
        let limit = options.steps;
        let mut stop_after_steps = |_t: f64, _end: f64| {
            steps += 1;
            if steps >= limit {
                ressac_core::run::request_stop();
            }
        };
        let result = run_text(text, &[], runs, &mut stop_after_steps);
        let checked_folder = || -> Option<CaseOutcome> {
            if let Some(line) = non_finite_output(runs) {
                return Some(CaseOutcome::Failed("non-finite output", line));
            }
            let summary = crate::read_summary(runs).ok()?;
            let exceeded = estimate_exceeded(estimate.as_ref()?, &summary)?;
            Some(CaseOutcome::Failed("size estimate", exceeded))
        };
        match result {
            Err(CliError::Input(message)) => match good_message(&message) {
                Ok(()) => CaseOutcome::Refused,
                Err(why) => CaseOutcome::Failed("message", format!("{why}: {message}")),
            },
            Err(CliError::Output(message)) => CaseOutcome::Failed("output error", message),
            Ok(_) | Err(CliError::Interrupted(_)) => checked_folder().unwrap_or(CaseOutcome::Ran),
            Err(CliError::Stopped(message)) => {
                if let Some(failed) = checked_folder() {
                    return failed;
                }
                if message.contains("step") {
                    CaseOutcome::Stopped
                } else {
                    CaseOutcome::Failed("diagnosis", message)
                }
            }
        }
    });
    attempt.unwrap_or(CaseOutcome::Panicked)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_poor_message_is_a_failure() {
        assert!(good_message("scene field `run.cfl` = 1e-5: must be in [0.01, 1]").is_ok());
        assert!(good_message("invalid VOF scene: courant = 0.9: must be at most 0.5").is_ok());
        assert!(good_message("scene file: invalid type: string, expected f64").is_err());
        assert!(good_message("scene field `a` = 1\nb").is_err());
        assert!(good_message(&format!("scene field `a` = {}", 1e300)).is_err());
    }

    #[test]
    fn a_nan_in_any_output_file_is_found() {
        let dir = std::env::temp_dir().join(format!("ressac-fuzz-nan-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("gauges.csv"), "t,h\n0,0.1\n0.01,0.2\n").unwrap();
        assert_eq!(non_finite_output(&dir), None);
        std::fs::write(dir.join("gauges.csv"), "t,h\n0,0.1\n0.01,NaN\n").unwrap();
        assert!(non_finite_output(&dir).is_some_and(|l| l.contains("gauges.csv")));
        std::fs::write(dir.join("gauges.csv"), "t,h\n0,inf\n").unwrap();
        assert!(non_finite_output(&dir).is_some());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
