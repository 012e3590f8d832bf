//! `ressac stability`: the stiff and extreme cases of the reference cases document.
//!
//! Every case carries a [`Criterion`]: how the run must end (complete, or stop with a named
//! diagnosis) and the checks its run folder must pass, each a measured value against a
//! bound read from `summary.json` or `gauges.csv` (the largest speed of still water after it
//! has settled, the floor pressure against ρ g h, the particles in the wall layers, the
//! dam-break front against the c0 = 10 √(g 2a) run, the sound-speed warning, …). The verdict
//! of a case is *pass* only when its run ended as stated and every check holds; the command
//! exits non-zero when a case fails.
//!
//! The report (`stability.md`, a table, and `stability.json`, the same verdicts with every
//! measured value and bound) is rewritten after each case, so an interrupted suite leaves
//! the verdicts of the cases it finished.

use crate::metrics::{interpolate, GaugeTable};
use crate::scenes::scene_text;
use crate::CliError;
use ressac_core::summary::SUSTAINED_DENSITY_VARIATION_LIMIT;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Water depth of the sloshing tank at rest, m (`examples/scenes/sloshing.toml`).
pub const STILL_WATER_DEPTH: f64 = 0.12;
/// Column width a of the dam break, m (`examples/scenes/dam_break.toml`).
pub const DAM_BREAK_A: f64 = 0.146;
/// Still water is judged after this time, s. The fluid starts on a square lattice with the
/// hydrostatic pressure of a continuum, which is not the equilibrium of the discrete SPH
/// sums near the free surface and the walls: the particles relax towards a near-hexagonal
/// arrangement and start acoustic and sloshing oscillations (first sloshing period of the
/// tank 0.83 s, acoustic crossing of the depth h/c0 = 0.011 s) that the artificial viscosity
/// damps. One second covers the relaxation and a first sloshing period.
pub const STILL_WATER_SETTLING: f64 = 1.0;
/// The relaxation before t = 0 of Ressac's set at rest, s (`run.relaxation_time`; the
/// velocities decay with τ = 0.125 s meanwhile). Measured in the quick suite (2 s), with the
/// δ-SPH term's earlier constant hydrostatic gradient: the largest speed after 1 s was
/// 0.92 / 0.47 / 0.25 % √(gh) relaxed for 0.5 / 1 / 2 s, 1.36 % unrelaxed (with each pair's
/// own gradient, 0.75 % relaxed for 1 s).
pub const STILL_WATER_RELAXATION: f64 = 1.0;

/// How a case's run must end.
#[derive(Clone, Debug, PartialEq)]
pub enum Ending {
    /// It reaches its end time.
    Completes,
    /// A watchdog stops it with a diagnosis whose `quantity` (summary.json's
    /// `failure.quantity`) is one of these.
    StopsWith(&'static [&'static str]),
    /// Either (the checks decide).
    Either,
    /// It reaches its end time, or a watchdog stops it with one of these diagnoses (a flow
    /// at the edge of what its sound speed holds, where either outcome is honest).
    CompletesOrStopsWith(&'static [&'static str]),
}

/// One measured quantity of a run against its bound.
#[derive(Clone, Debug, PartialEq)]
pub enum Check {
    /// The largest `max_speed` gauge value at t ≥ `after`, over √(g depth), at most `bound`.
    MaxSpeed {
        /// Water depth, m.
        depth: f64,
        /// Settling time, s.
        after: f64,
        /// Bound on max |u| / √(g depth).
        bound: f64,
    },
    /// The largest |p_floor / (ρ0 g depth) − 1| at t ≥ `after` at most `tolerance`.
    FloorPressure {
        /// Water depth, m.
        depth: f64,
        /// Settling time, s.
        after: f64,
        /// Bound on the relative deviation.
        tolerance: f64,
    },
    /// No fluid particle outside the tank (through a wall or inside its layers) at any
    /// gauge time (`diagnostics.max_particles_outside_tank` = 0).
    NoLeakage,
    /// The largest |ρ/ρ0 − 1| of a fluid particle at most `bound`.
    DensityVariation {
        /// Bound on max |ρ/ρ0 − 1|.
        bound: f64,
    },
    /// The sustained density variation above [`SUSTAINED_DENSITY_VARIATION_LIMIT`] and the
    /// sound-speed warning in the summary.
    SoundSpeedWarning,
    /// The sustained density variation at most [`SUSTAINED_DENSITY_VARIATION_LIMIT`]: no
    /// sound-speed warning.
    QuietDensity,
    /// A warning of the summary contains `text`.
    Warns(&'static str),
    /// The diagnosis of the stop (its reason) contains `text`.
    Diagnosis(&'static str),
    /// The `x_front` gauge within `tolerance` · a of the case `reference`'s (run in the same
    /// suite folder) at every common gauge time.
    SameFront {
        /// Name of the reference case.
        reference: &'static str,
        /// Column width a, m.
        a: f64,
        /// Bound on max |x − x_ref| / a.
        tolerance: f64,
    },
    /// The Froude-similarity difference ([`froude_difference`]) between the case `small`
    /// and this one at most `tolerance`.
    FroudeSimilar {
        /// Name of the small-scale case.
        small: &'static str,
        /// Bound on max |Z_small(T) − Z_large(T)|.
        tolerance: f64,
    },
    /// The `roof_contact` gauge goes from 0 to 1 at least `at_least` times.
    RoofImpacts {
        /// Fewest separate impacts.
        at_least: usize,
    },
}

/// What a case must show: how its run ends and the checks its folder passes.
#[derive(Clone, Debug, PartialEq)]
pub struct Criterion {
    /// How the run must end.
    pub ending: Ending,
    /// Every check must hold.
    pub checks: Vec<Check>,
}

impl Criterion {
    /// Completes, and every check holds.
    pub fn completes(checks: Vec<Check>) -> Self {
        Self {
            ending: Ending::Completes,
            checks,
        }
    }
}

/// A run folder of the suite as the criteria read it.
#[derive(Clone, Debug, Default)]
pub struct CaseRun {
    /// The folder (gauges.csv).
    pub dir: PathBuf,
    /// Its summary.json, when one was written.
    pub summary: Option<Value>,
    /// The failure message of a run that stopped.
    pub failure: Option<String>,
}

impl CaseRun {
    /// Reads a finished run folder (its summary gives the failure, if any).
    pub fn read(dir: &Path) -> Self {
        let summary = crate::read_summary(dir).ok();
        let failure = summary
            .as_ref()
            .and_then(|s| s.get("failure"))
            .and_then(|f| match f {
                Value::String(m) => Some(m.clone()),
                Value::Object(o) => o.get("message").and_then(Value::as_str).map(String::from),
                _ => None,
            });
        Self {
            dir: dir.to_path_buf(),
            summary,
            failure,
        }
    }

    fn number(&self, path: &[&str]) -> Option<f64> {
        let mut v = self.summary.as_ref()?;
        for p in path {
            v = v.get(*p)?;
        }
        v.as_f64()
    }

    fn gravity(&self) -> f64 {
        self.summary
            .as_ref()
            .and_then(|s| s.pointer("/parameters/gravity"))
            .and_then(Value::as_array)
            .map(|g| {
                g.iter()
                    .filter_map(Value::as_f64)
                    .map(|x| x * x)
                    .sum::<f64>()
                    .sqrt()
            })
            .unwrap_or(9.81)
    }

    fn density(&self) -> f64 {
        self.number(&["parameters", "reference_density"])
            .unwrap_or(1000.0)
    }

    fn warnings(&self) -> Vec<String> {
        self.summary
            .as_ref()
            .and_then(|s| s.get("warnings"))
            .and_then(Value::as_array)
            .map(|w| {
                w.iter()
                    .filter_map(|x| x.as_str().map(String::from))
                    .collect()
            })
            .unwrap_or_default()
    }

    fn gauges(&self) -> Result<GaugeTable, String> {
        Ok(GaugeTable::read(&self.dir.join("gauges.csv"))?)
    }

    /// The failure's quantity (`density`, `energy`, `time step`, …), else its message.
    fn failure_quantity(&self) -> Option<String> {
        let from_summary = self
            .summary
            .as_ref()
            .and_then(|s| s.pointer("/failure/quantity"))
            .and_then(Value::as_str)
            .map(String::from);
        from_summary.or_else(|| self.failure.clone())
    }

    /// Whether a watchdog stopped the run with one of `quantities`.
    fn stopped_on(&self, quantities: &[&str]) -> bool {
        self.failure_quantity()
            .is_some_and(|q| quantities.iter().any(|w| q == *w))
    }

    fn failure_time(&self) -> Option<f64> {
        self.number(&["failure", "time"])
    }
}

/// The result of one check: the measured value against the bound, in words.
#[derive(Clone, Debug, PartialEq)]
pub struct Measure {
    /// Whether it holds.
    pub pass: bool,
    /// The measured value, when one could be measured.
    pub value: Option<f64>,
    /// The bound.
    pub bound: f64,
    /// `measured op bound` in words.
    pub text: String,
}

impl Measure {
    fn at_most(label: &str, value: f64, bound: f64) -> Self {
        Self::compared(label, value, bound, value <= bound, ["≤", ">"])
    }
    fn at_least(label: &str, value: f64, bound: f64) -> Self {
        Self::compared(label, value, bound, value >= bound, ["≥", "<"])
    }
    /// `label value op bound`, with the operator of a pass or of a failure.
    fn compared(label: &str, value: f64, bound: f64, pass: bool, operators: [&str; 2]) -> Self {
        let operator = if pass { operators[0] } else { operators[1] };
        Self {
            pass,
            value: Some(value),
            bound,
            text: format!("{label} {} {operator} {}", sig(value), sig(bound)),
        }
    }
    fn missing(label: &str, bound: f64, why: String) -> Self {
        Self {
            pass: false,
            value: None,
            bound,
            text: format!("{label}: not measured ({why})"),
        }
    }
}

/// Three significant digits, without exponent for ordinary magnitudes.
fn sig(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    if x.fract() == 0.0 && x.abs() < 1e5 {
        // Counts and whole bounds.
        return format!("{x:.0}");
    }
    let magnitude = x.abs().log10().floor() as i32;
    if (-3..5).contains(&magnitude) {
        let decimals = (2 - magnitude).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.2e}")
    }
}

impl Check {
    /// The check in words (the table's criterion column).
    pub fn describe(&self) -> String {
        match self {
            Check::MaxSpeed {
                depth,
                after,
                bound,
            } => format!(
                "max speed ≤ {} √(gh) after {after} s (h = {depth} m)",
                percent(*bound)
            ),
            Check::FloorPressure {
                after, tolerance, ..
            } => format!(
                "floor pressure within {} of ρgh after {after} s",
                percent(*tolerance)
            ),
            Check::NoLeakage => "0 particles outside the tank or in its wall layers".into(),
            Check::DensityVariation { bound } => format!("max |ρ/ρ0 − 1| ≤ {}", percent(*bound)),
            Check::SoundSpeedWarning => format!(
                "sustained density variation > {} (the sound-speed warning)",
                percent(SUSTAINED_DENSITY_VARIATION_LIMIT)
            ),
            Check::QuietDensity => format!(
                "sustained density variation ≤ {} (no sound-speed warning)",
                percent(SUSTAINED_DENSITY_VARIATION_LIMIT)
            ),
            Check::Warns(text) => format!("warns \"…{text}…\""),
            Check::Diagnosis(text) => format!("the diagnosis says \"…{text}…\""),
            Check::SameFront {
                reference,
                tolerance,
                ..
            } => format!("front within {tolerance} a of {reference}'s"),
            Check::FroudeSimilar { small, tolerance } => {
                format!("max |ΔZ(T)| against {small} ≤ {tolerance}")
            }
            Check::RoofImpacts { at_least } => format!("≥ {at_least} roof impacts"),
        }
    }

    /// Measures the check on `run`; `suite` is the folder that holds the other cases (for
    /// the checks against a reference case).
    pub fn measure(&self, run: &CaseRun, suite: &Path) -> Measure {
        match self {
            Check::MaxSpeed {
                depth,
                after,
                bound,
            } => {
                let label = format!("max speed after {after} s / √(gh)");
                let scale = (run.gravity() * depth).sqrt();
                match settled_max(run, "max_speed", *after, |u| u.abs() / scale) {
                    Ok(v) => Measure::at_most(&label, v, *bound),
                    Err(why) => Measure::missing(&label, *bound, why),
                }
            }
            Check::FloorPressure {
                depth,
                after,
                tolerance,
            } => {
                let label = format!("max |p_floor/ρgh − 1| after {after} s");
                let reference = run.density() * run.gravity() * depth;
                match settled_max(run, "p_floor", *after, |p| (p / reference - 1.0).abs()) {
                    Ok(v) => Measure::at_most(&label, v, *tolerance),
                    Err(why) => Measure::missing(&label, *tolerance, why),
                }
            }
            Check::NoLeakage => {
                let label = "particles outside";
                match run.number(&["diagnostics", "max_particles_outside_tank"]) {
                    Some(n) => Measure::at_most(label, n, 0.0),
                    None => Measure::missing(label, 0.0, "no summary".into()),
                }
            }
            Check::DensityVariation { bound } => {
                let label = "max |ρ/ρ0 − 1|";
                match run.number(&["diagnostics", "max_density_variation"]) {
                    Some(v) => Measure::at_most(label, v, *bound),
                    None => Measure::missing(label, *bound, "no summary".into()),
                }
            }
            Check::SoundSpeedWarning => {
                let label = "sustained density variation";
                let limit = SUSTAINED_DENSITY_VARIATION_LIMIT;
                match run.number(&["diagnostics", "sustained_density_variation"]) {
                    Some(v) => {
                        let warned = run.warnings().iter().any(|w| w.contains("sound speed"));
                        let mut m = Measure {
                            pass: v > limit && warned,
                            value: Some(v),
                            bound: limit,
                            text: format!(
                                "{label} {} {} {}",
                                sig(v),
                                if v > limit { ">" } else { "≤" },
                                sig(limit)
                            ),
                        };
                        if !warned {
                            m.text.push_str(", no sound-speed warning");
                        }
                        m
                    }
                    None => Measure::missing(label, limit, "no summary".into()),
                }
            }
            Check::QuietDensity => {
                let label = "sustained density variation";
                match run.number(&["diagnostics", "sustained_density_variation"]) {
                    Some(v) => Measure::at_most(label, v, SUSTAINED_DENSITY_VARIATION_LIMIT),
                    None => Measure::missing(
                        label,
                        SUSTAINED_DENSITY_VARIATION_LIMIT,
                        "no summary".into(),
                    ),
                }
            }
            Check::Diagnosis(text) => {
                let reason = run
                    .summary
                    .as_ref()
                    .and_then(|s| s.pointer("/failure/reason"))
                    .and_then(Value::as_str)
                    .map(String::from)
                    .or_else(|| run.failure.clone());
                let found = reason.as_deref().is_some_and(|r| r.contains(text));
                Measure {
                    pass: found,
                    value: Some(if found { 1.0 } else { 0.0 }),
                    bound: 1.0,
                    text: match (found, reason) {
                        (true, _) => format!("diagnosis \"…{text}…\""),
                        (false, Some(_)) => format!("the diagnosis does not say \"…{text}…\""),
                        (false, None) => "no diagnosis".into(),
                    },
                }
            }
            Check::Warns(text) => {
                let found = run.warnings().iter().any(|w| w.contains(text));
                Measure {
                    pass: found,
                    value: Some(if found { 1.0 } else { 0.0 }),
                    bound: 1.0,
                    text: if found {
                        format!("warned \"…{text}…\"")
                    } else {
                        format!("no warning \"…{text}…\"")
                    },
                }
            }
            Check::SameFront {
                reference,
                a,
                tolerance,
            } => {
                let label = format!("max |x_front − {reference}| / a");
                let other = CaseRun::read(&suite.join(reference));
                match front_difference(run, &other, *a) {
                    Ok(d) => Measure::at_most(&label, d, *tolerance),
                    Err(why) => Measure::missing(&label, *tolerance, why),
                }
            }
            Check::FroudeSimilar { small, tolerance } => {
                let label = format!("max |ΔZ(T)| against {small}");
                match froude_difference(&suite.join(small), &run.dir) {
                    Ok(Some(d)) => Measure::at_most(&label, d, *tolerance),
                    Ok(None) => {
                        Measure::missing(&label, *tolerance, format!("no common front of {small}"))
                    }
                    Err(why) => Measure::missing(&label, *tolerance, why),
                }
            }
            Check::RoofImpacts { at_least } => {
                let label = "roof impacts";
                match run.gauges() {
                    Ok(table) => {
                        let series = table.series("roof_contact");
                        if series.is_empty() {
                            return Measure::missing(
                                label,
                                *at_least as f64,
                                "no roof_contact gauge".into(),
                            );
                        }
                        let impacts = series
                            .windows(2)
                            .filter(|w| w[0].1 < 0.5 && w[1].1 >= 0.5)
                            .count()
                            + usize::from(series[0].1 >= 0.5);
                        Measure::at_least(label, impacts as f64, *at_least as f64)
                    }
                    Err(why) => Measure::missing(label, *at_least as f64, why),
                }
            }
        }
    }

    /// The cases this check reads besides its own.
    fn reference(&self) -> Option<&'static str> {
        match self {
            Check::SameFront { reference, .. } => Some(reference),
            Check::FroudeSimilar { small, .. } => Some(small),
            _ => None,
        }
    }
}

fn percent(x: f64) -> String {
    format!("{} %", sig(100.0 * x))
}

/// The largest `f(value)` of a gauge column at t ≥ `after`.
fn settled_max(
    run: &CaseRun,
    column: &str,
    after: f64,
    f: impl Fn(f64) -> f64,
) -> Result<f64, String> {
    let table = run.gauges()?;
    if !table.columns.iter().any(|c| c == column) {
        return Err(format!("no {column} gauge"));
    }
    let values: Vec<f64> = table
        .series(column)
        .into_iter()
        .filter(|(t, _)| *t >= after - 1e-9)
        .map(|(_, v)| f(v))
        .collect();
    if values.is_empty() {
        return Err(format!("no {column} row at t ≥ {after} s"));
    }
    // A NaN fails the check (it is larger than any bound for the reader).
    Ok(values.into_iter().fold(
        0.0,
        |m, v| if v.is_nan() { f64::INFINITY } else { m.max(v) },
    ))
}

/// max |x_front − x_front_ref| / a over the gauge times of `run` at which the reference's
/// front is defined.
fn front_difference(run: &CaseRun, reference: &CaseRun, a: f64) -> Result<f64, String> {
    let front = run.gauges()?.series("x_front");
    let reference_front = reference
        .gauges()
        .map_err(|e| format!("reference: {e}"))?
        .series("x_front");
    let mut worst: Option<f64> = None;
    for (t, x) in front {
        if let Some(r) = interpolate(&reference_front, t) {
            worst = Some(worst.unwrap_or(0.0).max((x - r).abs() / a));
        }
    }
    worst.ok_or_else(|| "no common x_front time".into())
}

/// The verdict of a case.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// The run ended as stated and every check holds.
    pub pass: bool,
    /// How it ended, against the stated ending.
    pub ending: String,
    /// Whether the ending was as stated.
    pub ending_pass: bool,
    /// Each check's measure.
    pub measures: Vec<Measure>,
}

impl Verdict {
    /// The table's measured column: the ending (when it is not as stated, or is a stop) and
    /// every check, failures marked.
    pub fn measured(&self) -> String {
        let mut parts = Vec::new();
        if !self.ending_pass || !self.ending.starts_with("completed") {
            parts.push(mark(self.ending_pass, &self.ending));
        }
        parts.extend(self.measures.iter().map(|m| mark(m.pass, &m.text)));
        parts.join("; ")
    }
}

fn mark(pass: bool, text: &str) -> String {
    if pass {
        text.to_string()
    } else {
        format!("**{text}**")
    }
}

impl Criterion {
    /// The criterion in words.
    pub fn describe(&self) -> String {
        let mut parts = vec![match self.ending {
            Ending::Completes => "completes".to_string(),
            Ending::StopsWith(q) => format!("stops with a {} diagnosis", q.join(" or ")),
            Ending::Either => "completes or stops".to_string(),
            Ending::CompletesOrStopsWith(q) => {
                format!("completes or stops with a {} diagnosis", q.join(" or "))
            }
        }];
        parts.extend(self.checks.iter().map(Check::describe));
        parts.join("; ")
    }

    /// The verdict on `run`; `suite` holds the reference cases.
    pub fn verdict(&self, run: &CaseRun, suite: &Path) -> Verdict {
        let stopped = run.failure.is_some()
            || run
                .summary
                .as_ref()
                .and_then(|s| s.get("status"))
                .and_then(Value::as_str)
                .is_some_and(|s| s != "completed");
        let how = if !stopped {
            "completed".to_string()
        } else {
            let quantity = run
                .failure_quantity()
                .unwrap_or_else(|| "no summary".into());
            match run.failure_time() {
                Some(t) => format!("stopped at t = {} s: {quantity}", sig(t)),
                None => format!("stopped: {quantity}"),
            }
        };
        let ending_pass = match self.ending {
            Ending::Completes => !stopped,
            Ending::StopsWith(quantities) => stopped && run.stopped_on(quantities),
            Ending::Either => run.summary.is_some(),
            Ending::CompletesOrStopsWith(quantities) => {
                run.summary.is_some() && (!stopped || run.stopped_on(quantities))
            }
        };
        let ending = match (&self.ending, ending_pass) {
            (Ending::Completes, false) => format!("{how} (expected to complete)"),
            (Ending::StopsWith(q), false) => {
                format!("{how} (expected a {} stop)", q.join(" or "))
            }
            (Ending::CompletesOrStopsWith(q), false) => {
                format!("{how} (expected to complete or a {} stop)", q.join(" or "))
            }
            _ => how,
        };
        let measures: Vec<Measure> = self.checks.iter().map(|c| c.measure(run, suite)).collect();
        Verdict {
            pass: ending_pass && measures.iter().all(|m| m.pass),
            ending,
            ending_pass,
            measures,
        }
    }
}

/// One case of the suite.
#[derive(Clone, Debug)]
pub struct StabilityCase {
    /// Folder and table name.
    pub name: String,
    /// What it tests.
    pub purpose: &'static str,
    /// Scene file.
    pub scene: &'static str,
    /// Overrides.
    pub overrides: Vec<String>,
    /// What its run must show.
    pub criterion: Criterion,
}

fn case(
    name: impl Into<String>,
    purpose: &'static str,
    scene: &'static str,
    overrides: &[&str],
    criterion: Criterion,
) -> StabilityCase {
    StabilityCase {
        name: name.into(),
        purpose,
        scene,
        overrides: overrides.iter().map(|s| s.to_string()).collect(),
        criterion,
    }
}

/// The cases; `quick` shortens the long ones.
pub fn cases(quick: bool) -> Vec<StabilityCase> {
    let mut list = still_water_cases(quick);
    list.extend(stiff_eos_cases(quick));
    list.extend(scale_cases());
    list.extend(violent_sloshing_cases(quick));
    list.extend(stabilisation_cases());
    list.extend(time_step_and_resolution_cases(quick));
    // Ressac's recommended set on the cases that stress stabilisation: a case's scene and
    // overrides with the set applied over them.
    let with_set = |list: &[StabilityCase], base: &str| {
        list.iter().find(|c| c.name == base).map(|c| {
            let mut overrides = c.overrides.clone();
            overrides.extend(recommended_set());
            (c.scene, overrides)
        })
    };
    if let Some((scene, mut overrides)) = with_set(&list, "violent_sloshing") {
        // The roof impacts reach 2.4-3.2 m/s, a Mach number of 0.22-0.29 at the scene's
        // c0 = 10 √(g h): a weakly compressible impact compresses by about v/c0, twice that
        // in a corner, so the density watchdog (ρ0 ± 30 %) may stop the run there, and
        // whether it does depends on the step (measured: CFL 0.5 stops at 1.48 s in the
        // quick run and completes to 4 s; CFL 0.3 stops at 1.48 s, CFL 0.6 at 1.15 s). The
        // same set at c0 = 20 √(g h), the sound speed the rule c0 ≥ 10 |u|max asks for, must
        // complete with the density within 20 % (measured: 7.0 % to 1.5 s, 12.9 % to 4 s).
        let impacts = || vec![Check::NoLeakage, Check::RoofImpacts { at_least: 2 }];
        list.push(StabilityCase {
            name: "violent_sloshing_ressac_set".into(),
            purpose: "the same with Ressac's default plugin set, at the scene's c0 = 10 √(g h)",
            scene,
            overrides: overrides.clone(),
            criterion: Criterion {
                ending: Ending::CompletesOrStopsWith(&["density"]),
                checks: impacts(),
            },
        });
        overrides.push("physics.sound_speed_factor=20".into());
        let mut checks = impacts();
        checks.push(Check::DensityVariation { bound: 0.2 });
        list.push(StabilityCase {
            name: "violent_sloshing_ressac_set_c0_20".into(),
            purpose: "Ressac's set with the sound speed sized to the impacts, c0 = 20 √(g h)",
            scene,
            overrides,
            criterion: Criterion::completes(checks),
        });
    }
    if let Some((scene, mut overrides)) = with_set(&list, "no_stabilisation") {
        overrides.push("viscosity={type=\"None\"}".into());
        list.push(StabilityCase {
            name: "no_stabilisation_ressac_set".into(),
            purpose: "the same with Ressac's default plugin set",
            scene,
            overrides,
            criterion: Criterion::completes(vec![Check::NoLeakage, Check::QuietDensity]),
        });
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

/// The checks of still water: the largest speed and the floor pressure after the settling
/// time, and no particle in the wall layers.
pub fn still_water_checks() -> Vec<Check> {
    vec![
        Check::MaxSpeed {
            depth: STILL_WATER_DEPTH,
            after: STILL_WATER_SETTLING,
            bound: 0.01,
        },
        Check::FloorPressure {
            depth: STILL_WATER_DEPTH,
            after: STILL_WATER_SETTLING,
            tolerance: 0.02,
        },
        Check::NoLeakage,
    ]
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
        (
            "still_water_modified_dynamic_boundary",
            "ModifiedDynamicBoundary",
        ),
        ("still_water_repulsive_wall", "RepulsiveWall"),
    ] {
        list.push(StabilityCase {
            name: name.into(),
            purpose: "sloshing tank at rest, paper scheme with this wall model",
            scene: "sloshing.toml",
            overrides: still(wall, &[]),
            criterion: Criterion::completes(still_water_checks()),
        });
    }
    let mut ressac_still = still("GeneralisedWall", &[]);
    ressac_still.extend(recommended_set());
    // The square lattice rearranges during the first second or two with every scheme;
    // a relaxed start (`run.relaxation_time`) lets it do so before t = 0.
    let mut ressac_relaxed = ressac_still.clone();
    ressac_relaxed.push(format!("run.relaxation_time={STILL_WATER_RELAXATION}"));
    list.push(StabilityCase {
        name: "still_water_ressac_set".into(),
        purpose: "sloshing tank at rest, Ressac's default set, relaxed for 1 s before t = 0",
        scene: "sloshing.toml",
        overrides: ressac_relaxed,
        criterion: Criterion::completes(still_water_checks()),
    });
    list.push(StabilityCase {
        name: "still_water_ressac_set_unrelaxed".into(),
        purpose: "the same started on the square lattice at t = 0",
        scene: "sloshing.toml",
        overrides: ressac_still,
        criterion: Criterion::completes(still_water_checks()),
    });
    list.push(StabilityCase {
        name: "still_water_symplectic_without_diffusion".into(),
        purpose: "at rest with the one-evaluation symplectic scheme and no density diffusion",
        scene: "sloshing.toml",
        overrides: still("DynamicBoundary", &["integrator.type=\"Symplectic\""]),
        criterion: Criterion::completes(still_water_checks()),
    });
    list
}

/// In quick mode, a stiff-EOS dam break stops at 0.3 s, when its front reaches the far wall.
fn stop_at_the_far_wall_when_quick(overrides: &mut [&str], quick: bool) {
    if quick {
        for o in overrides
            .iter_mut()
            .filter(|o| o.starts_with("run.end_time="))
        {
            *o = "run.end_time=0.3";
        }
    }
}

/// The scene's artificial viscosity α at c0 = 10 √(g 2a) (`dam_break.toml`).
pub const DAM_BREAK_ALPHA: f64 = 0.1;

/// The dam break with stiffer and softer equations of state; in quick mode the stiff runs
/// stop at 0.3 s, when the front reaches the far wall (the front comparison ends there).
///
/// The stiff runs hold the artificial viscosity's α c0 fixed (α = 0.1 × 10 / factor): Π ∝
/// α c0 h acts as a kinematic viscosity ν ≈ α c0 h / 8 in 2D (Monaghan 2005, Rep. Prog.
/// Phys. 68, 1703), so at a fixed α a stiffer law is a more viscous flow, and its front
/// lags for that reason alone (0.12 / 0.28 / 0.52 a at c0 = 20 / 40 / 80, docs/validation.md).
/// At a fixed ν the case isolates what it is for: the compressibility.
fn stiff_eos_cases(quick: bool) -> Vec<StabilityCase> {
    let mut list = Vec::new();
    for factor in [10, 20, 40, 80] {
        let factor_override = format!("physics.sound_speed_factor={factor}");
        let alpha_override = format!(
            "viscosity.alpha={}",
            DAM_BREAK_ALPHA * 10.0 / f64::from(factor)
        );
        let mut overrides = dam_break_a20(&[&factor_override, &alpha_override]);
        stop_at_the_far_wall_when_quick(&mut overrides, quick);
        let mut checks = vec![Check::NoLeakage, Check::QuietDensity];
        if factor != 10 {
            checks.push(Check::SameFront {
                reference: "stiff_eos_c0_10",
                a: DAM_BREAK_A,
                tolerance: 0.1,
            });
        }
        list.push(case(
            format!("stiff_eos_c0_{factor}"),
            if factor == 10 {
                "dam break, the paper's c0 = 10 sqrt(g 2a): the reference front"
            } else {
                "dam break with a stiffer EOS at the same α c0: bounded, the same front as c0 = 10"
            },
            "dam_break.toml",
            &overrides,
            Criterion::completes(checks),
        ));
    }
    let mut fixed_alpha = dam_break_a20(&["physics.sound_speed_factor=40"]);
    stop_at_the_far_wall_when_quick(&mut fixed_alpha, quick);
    list.push(case(
        "stiff_eos_c0_40_fixed_alpha",
        "c0 = 40 sqrt(g 2a) at the scene's α = 0.1: bounded (its front lags, four times as viscous)",
        "dam_break.toml",
        &fixed_alpha,
        Criterion::completes(vec![Check::NoLeakage, Check::QuietDensity]),
    ));
    list.push(case(
        "soft_eos_c0_3",
        "c0 = 3 sqrt(g 2a): must warn that the sound speed is too low",
        "dam_break.toml",
        &dam_break_a20(&["physics.sound_speed_factor=3"]),
        Criterion {
            ending: Ending::Either,
            checks: vec![Check::SoundSpeedWarning],
        },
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
            Criterion::completes(vec![Check::NoLeakage]),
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
            Criterion::completes(vec![
                Check::NoLeakage,
                Check::FroudeSimilar {
                    small: "scale_small",
                    tolerance: 0.02,
                },
            ]),
        ),
    ]
}

/// Case 1 with four times the amplitude, with the paper's scheme alone and with each
/// stabilisation added.
fn violent_sloshing_cases(quick: bool) -> Vec<StabilityCase> {
    let violent = [
        "tank.motion.terms=[{ amplitude = 0.03, frequency = 1.598 }, { amplitude = -0.03, frequency = 1.307 }]",
        // Quick: to 1.5 s, past the second roof impact (at 1.14 s with the paper's scheme).
        if quick { "run.end_time=1.5" } else { "run.end_time=4.0" },
        "output.vtk_interval=0",
    ];
    let checks =
        || Criterion::completes(vec![Check::NoLeakage, Check::RoofImpacts { at_least: 2 }]);
    let mut list = vec![case(
        "violent_sloshing",
        "case 1 with A × 4: repeated roof impacts",
        "sloshing.toml",
        &violent,
        checks(),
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
            checks(),
        ));
    }
    list
}

/// The dam break without artificial viscosity or density diffusion, then with each
/// stabilisation alone.
fn stabilisation_cases() -> Vec<StabilityCase> {
    let no_viscosity = "viscosity={type=\"None\"}";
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
    .map(|(name, purpose, extra)| {
        // Without any damping the acoustic noise of the impact stays: the run must report
        // it; each stabilisation must keep the density variation below the limit.
        let criterion = if name == "no_stabilisation" {
            Criterion {
                ending: Ending::Either,
                checks: vec![Check::SoundSpeedWarning, Check::NoLeakage],
            }
        } else {
            Criterion::completes(vec![Check::NoLeakage, Check::QuietDensity])
        };
        case(
            name,
            purpose,
            "dam_break.toml",
            &dam_break_a20(extra),
            criterion,
        )
    })
    .collect()
}

/// A fixed time step above the CFL limit, and the coarsest and finest resolutions.
fn time_step_and_resolution_cases(quick: bool) -> Vec<StabilityCase> {
    // dt = 2 h / c0: twice the acoustic CFL limit (CFL number 1).
    let a = DAM_BREAK_A;
    let h = 1.3 * 0.0073;
    let c0 = 10.0 * (9.81f64 * 2.0 * a).sqrt();
    let fixed = format!("run.fixed_time_step={}", 2.0 * h / c0);
    vec![
        case(
            "time_step_twice_cfl",
            "a fixed dt of twice the CFL limit h/c0",
            "dam_break.toml",
            &dam_break_a20(&[&fixed]),
            Criterion {
                ending: Ending::StopsWith(&["density", "non-finite state"]),
                checks: vec![Check::Diagnosis("above the CFL limit")],
            },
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
            Criterion {
                ending: Ending::Either,
                checks: vec![Check::Warns("particles across")],
            },
        ),
        case(
            "resolution_160_across",
            "160 particles across the column",
            "dam_break.toml",
            &[
                "resolution.spacing=0.0009125",
                if quick {
                    "run.end_time=0.015"
                } else {
                    "run.end_time=0.15"
                },
                "output.vtk_interval=0",
                "output.surface_times=[]",
            ],
            Criterion::completes(vec![Check::NoLeakage]),
        ),
    ]
}

/// The Froude-similarity check: max |Z_small(T) − Z_large(T)| over common T (`None`
/// without one); a `gauges.csv` that does not read, or has no `x_front`, is an error.
pub fn froude_difference(small: &Path, large: &Path) -> Result<Option<f64>, String> {
    let scaled = |dir: &Path, a: f64| -> Result<Vec<(f64, f64)>, String> {
        let s = (2.0 * 9.81 / a).sqrt();
        let front = GaugeTable::read(&dir.join("gauges.csv"))?.required_series("x_front")?;
        Ok(front.into_iter().map(|(t, x)| (t * s, x / a)).collect())
    };
    let (a, b) = (scaled(small, 0.146)?, scaled(large, 14.6)?);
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
    Ok(worst)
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

/// What a run of the suite found.
#[derive(Clone, Debug)]
pub struct SuiteOutcome {
    /// `stability.md`.
    pub report: PathBuf,
    /// The cases that ran.
    pub cases: usize,
    /// The names of the cases that failed their criterion.
    pub failed: Vec<String>,
}

/// Runs the suite (or the cases named in `only`, with the cases their checks compare
/// against) into `out`; `out/stability.md` and `out/stability.json` are rewritten after
/// each case.
pub fn stability(
    quick: bool,
    reuse: bool,
    only: &[String],
    out: &Path,
    on_start: &mut dyn FnMut(usize, usize, &str),
    progress: &mut (dyn FnMut(f64, f64) + Send),
) -> Result<SuiteOutcome, CliError> {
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
    let title = format!(
        "# Ressac stability suite{}\n\n",
        if quick { " (--quick)" } else { "" }
    );
    let (_, cases, failed) = run_suite(&list, out, reuse, &title, on_start, progress)?;
    Ok(SuiteOutcome {
        report: out.join("stability.md"),
        cases,
        failed,
    })
}

/// Runs `list` into sub-folders of `out` and returns the Markdown table of verdicts (with
/// its legend) and the names of the cases that failed their criterion. `out/stability.md`
/// holds the table after every case.
pub fn run_cases(
    list: &[StabilityCase],
    out: &Path,
    reuse: bool,
    on_start: &mut dyn FnMut(usize, usize, &str),
    progress: &mut (dyn FnMut(f64, f64) + Send),
) -> Result<(String, Vec<String>), CliError> {
    let title = "# Ressac stability cases\n\n";
    let (table, _, failed) = run_suite(list, out, reuse, title, on_start, progress)?;
    Ok((table, failed))
}

/// `list` with each reference case a check reads placed before the first case that reads
/// it: from the list, or else from [`cases`] in the mode (quick or not) whose version of the
/// reading case the list holds.
fn with_references(list: &[StabilityCase]) -> Vec<StabilityCase> {
    let (quick, full) = (cases(true), cases(false));
    let mut sorted: Vec<StabilityCase> = Vec::new();
    for c in list {
        let same = |o: &&StabilityCase| o.name == c.name && o.overrides == c.overrides;
        let mode = if quick.iter().any(|o| same(&o)) {
            &quick
        } else {
            &full
        };
        for reference in c.criterion.checks.iter().filter_map(Check::reference) {
            if sorted.iter().any(|s| s.name == reference) {
                continue;
            }
            let found = list.iter().chain(mode).find(|o| o.name == reference);
            if let Some(r) = found {
                sorted.push(r.clone());
            }
        }
        if !sorted.iter().any(|s| s.name == c.name) {
            sorted.push(c.clone());
        }
    }
    sorted
}

/// One finished case of the report.
struct Row {
    name: String,
    purpose: &'static str,
    criterion: String,
    verdict: Verdict,
    summary: Option<Value>,
}

fn run_suite(
    list: &[StabilityCase],
    out: &Path,
    reuse: bool,
    title: &str,
    on_start: &mut dyn FnMut(usize, usize, &str),
    progress: &mut (dyn FnMut(f64, f64) + Send),
) -> Result<(String, usize, Vec<String>), CliError> {
    let list = with_references(list);
    let mut rows: Vec<Row> = Vec::new();
    let mut table = report_table(&rows, list.len(), None);
    write_report(out, title, &table, &rows, list.len(), None)?;
    for (k, c) in list.iter().enumerate() {
        on_start(k, list.len(), &c.name);
        let dir = out.join(&c.name);
        let (summary, failure) = match crate::run_or_reuse(
            c.scene,
            scene_text(c.scene),
            &c.overrides,
            &dir,
            reuse,
            progress,
        ) {
            Ok(result) => result,
            Err(e) => {
                let note = match &e {
                    CliError::Interrupted(_) => format!("interrupted during `{}`", c.name),
                    _ => format!("stopped by an error during `{}`: {e}", c.name),
                };
                let table = report_table(&rows, list.len(), Some(&note));
                write_report(out, title, &table, &rows, list.len(), Some(&note))?;
                return Err(e);
            }
        };
        let run = CaseRun {
            dir: dir.clone(),
            summary: summary.clone(),
            failure,
        };
        let verdict = c.criterion.verdict(&run, out);
        rows.push(Row {
            name: c.name.clone(),
            purpose: c.purpose,
            criterion: c.criterion.describe(),
            verdict,
            summary,
        });
        table = report_table(&rows, list.len(), None);
        write_report(out, title, &table, &rows, list.len(), None)?;
    }
    let failed = rows
        .iter()
        .filter(|r| !r.verdict.pass)
        .map(|r| r.name.clone())
        .collect();
    Ok((table, rows.len(), failed))
}

/// The Markdown table of the finished cases, its legend and its tally.
fn report_table(rows: &[Row], planned: usize, interrupted: Option<&str>) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "Each case states a criterion: how its run must end and the values it must keep, measured from its `summary.json` and `gauges.csv`; *measured* gives each value against its bound (failures in bold). Energy drift: change of Σ ½ m v² − m g·x over the run, relative to Σ m g H (H the tank height). Still water is judged after {STILL_WATER_SETTLING} s: the particles start on a square lattice and relax.\n");
    let failed = rows.iter().filter(|r| !r.verdict.pass).count();
    let _ = writeln!(
        md,
        "{} of {planned} cases run: {} pass, {failed} FAIL{}.\n",
        rows.len(),
        rows.len() - failed,
        match interrupted {
            Some(note) => format!(" ({note})"),
            None if rows.len() < planned => " (running)".to_string(),
            None => String::new(),
        }
    );
    let _ = writeln!(md, "| case | purpose | criterion | verdict | measured | max density variation | energy drift | wall time (s) | warnings |\n|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let get = |path: &str| -> String {
            match r.summary.as_ref().and_then(|s| s.pointer(path)) {
                Some(Value::Number(n)) => sig(n.as_f64().unwrap_or(0.0)),
                Some(other) => other.to_string(),
                None => "–".into(),
            }
        };
        let warnings = r
            .summary
            .as_ref()
            .and_then(|s| s.get("warnings"))
            .and_then(Value::as_array)
            .map(|w| {
                w.iter()
                    .filter_map(|x| x.as_str())
                    .collect::<Vec<_>>()
                    .join("; ")
            })
            .unwrap_or_default();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.name,
            cell(r.purpose),
            cell(&r.criterion),
            if r.verdict.pass { "pass" } else { "**FAIL**" },
            cell(&r.verdict.measured()),
            get("/diagnostics/max_density_variation"),
            get("/diagnostics/energy_drift"),
            get("/wall_time_s"),
            cell(&warnings)
        );
    }
    md
}

/// Text for a Markdown table cell: `|` escaped, on one line.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

/// Writes `out/stability.md` (title and table) and `out/stability.json`.
fn write_report(
    out: &Path,
    title: &str,
    table: &str,
    rows: &[Row],
    planned: usize,
    interrupted: Option<&str>,
) -> Result<(), CliError> {
    let cases: Vec<Value> = rows
        .iter()
        .map(|r| {
            json!({
                "name": r.name,
                "purpose": r.purpose,
                "criterion": r.criterion,
                "verdict": if r.verdict.pass { "pass" } else { "fail" },
                "ending": r.verdict.ending,
                "ending_as_stated": r.verdict.ending_pass,
                "checks": r.verdict.measures.iter().map(|m| json!({
                    "measured": m.text,
                    "value": m.value,
                    "bound": m.bound,
                    "pass": m.pass,
                })).collect::<Vec<_>>(),
                "wall_time_s": r.summary.as_ref().and_then(|s| s.get("wall_time_s")).cloned(),
            })
        })
        .collect();
    let report = json!({
        "planned": planned,
        "finished": rows.len(),
        "failed": rows.iter().filter(|r| !r.verdict.pass).count(),
        "interrupted": interrupted,
        "cases": cases,
    });
    write_atomically(&out.join("stability.md"), &format!("{title}{table}"))?;
    write_atomically(
        &out.join("stability.json"),
        &serde_json::to_string_pretty(&report).expect("the report serialises"),
    )
}

/// Writes `text` to a temporary name beside `path`, then renames it (a reader never sees a
/// half-written report).
fn write_atomically(path: &Path, text: &str) -> Result<(), CliError> {
    let temporary = path.with_extension("tmp");
    std::fs::write(&temporary, text)
        .and_then(|()| std::fs::rename(&temporary, path))
        .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))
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

    #[test]
    fn every_reference_a_check_reads_is_a_case_and_runs_before_its_user() {
        for quick in [true, false] {
            let list = cases(quick);
            for c in &list {
                for r in c.criterion.checks.iter().filter_map(Check::reference) {
                    assert!(list.iter().any(|o| o.name == r), "{r}");
                }
            }
            let only: Vec<StabilityCase> = cases(quick)
                .into_iter()
                .filter(|c| c.name == "stiff_eos_c0_40" || c.name == "scale_large")
                .collect();
            let sorted = with_references(&only);
            let order: Vec<&str> = sorted.iter().map(|c| c.name.as_str()).collect();
            assert_eq!(
                order,
                [
                    "stiff_eos_c0_10",
                    "stiff_eos_c0_40",
                    "scale_small",
                    "scale_large"
                ]
            );
        }
    }

    #[test]
    fn three_significant_digits() {
        assert_eq!(sig(0.012345), "0.0123");
        assert_eq!(sig(1.0), "1");
        assert_eq!(sig(1.5), "1.50");
        assert_eq!(sig(123.4), "123");
        assert_eq!(sig(0.0), "0");
        assert_eq!(sig(1.5e-7), "1.50e-7");
    }
}
