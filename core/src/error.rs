//! Errors: scene errors (bad input, found before any computation) and run errors (a run that
//! stopped, with the step, time, particle and reason).

use thiserror::Error;

/// A problem with a scene, reported before any computation. The message names the field and
/// the value.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SceneError {
    /// A field holds a value outside its allowed range.
    #[error("scene field `{field}` = {value}: {reason}")]
    InvalidValue {
        /// Dotted path of the field (e.g. `resolution.spacing`).
        field: String,
        /// The value as written.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// The scene file could not be parsed (syntax, missing field, wrong type, unknown plugin).
    #[error("scene file: {0}")]
    Parse(String),
    /// A plugin cannot be used as configured.
    #[error("plugin `{plugin}`: {reason}")]
    Plugin {
        /// The plugin's name.
        plugin: String,
        /// Why it cannot be used.
        reason: String,
    },
}

impl SceneError {
    /// Shorthand for [`SceneError::InvalidValue`].
    pub fn invalid(
        field: impl Into<String>,
        value: impl ToString,
        reason: impl Into<String>,
    ) -> Self {
        SceneError::InvalidValue {
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

/// Why a run stopped.
#[derive(Debug, Error, Clone)]
#[error("run stopped at step {step}, t = {time:.6} s, particle {particle}: {quantity}: {reason}")]
pub struct RunError {
    /// Step number at which the failure was detected.
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
    /// The particle's stable id (its index at creation), or `-` when no single particle is at fault.
    pub particle: String,
    /// The quantity that failed (e.g. `density`, `position`, `time step`).
    pub quantity: String,
    /// What went wrong and the likely cause.
    pub reason: String,
}

impl RunError {
    /// The [`RunError::quantity`] of a run that stopped because it was asked to.
    pub const INTERRUPTED: &'static str = "interrupted";

    /// The stop of a run asked to stop (SIGINT or SIGTERM) at `step`, `time`.
    pub fn interrupted(step: u64, time: f64) -> Self {
        Self {
            step,
            time,
            particle: "-".into(),
            quantity: Self::INTERRUPTED.into(),
            reason: "the run was interrupted (SIGINT or SIGTERM); gauges.csv and summary.json hold it up to here".into(),
        }
    }

    /// Whether the run stopped because it was asked to, not on a diagnosis.
    pub fn is_interrupted(&self) -> bool {
        self.quantity == Self::INTERRUPTED
    }
}

/// Any error of Ressac.
#[derive(Debug, Error)]
pub enum Error {
    /// Bad input.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A failed run.
    #[error(transparent)]
    Run(#[from] RunError),
    /// A file of the run folder could not be written: the file and the system's reason
    /// (`could not write OUT/particles_00012.vtp: No space left on device (os error 28)`).
    #[error("could not write {path}: {message}")]
    Write {
        /// The file.
        path: String,
        /// The system message.
        message: String,
    },
    /// File output.
    #[error("output {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The system message.
        message: String,
    },
}

impl Error {
    /// The failed write of `path`.
    pub fn write(path: &std::path::Path, err: std::io::Error) -> Self {
        Error::Write {
            path: path.display().to_string(),
            message: err.to_string(),
        }
    }

    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: &std::path::Path, err: impl std::fmt::Display) -> Self {
        Error::Io {
            path: path.display().to_string(),
            message: err.to_string(),
        }
    }
}

/// `Ok` for a positive finite number, otherwise an error naming `field` and the value.
pub fn check_positive(field: &str, v: f64) -> Result<(), SceneError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SceneError::invalid(
            field,
            v,
            "must be a positive finite number",
        ))
    }
}

/// `Ok` for a vector of `d` finite components.
pub fn check_vector(field: &str, v: &[f64], d: usize) -> Result<(), SceneError> {
    if v.len() != d {
        return Err(SceneError::invalid(
            field,
            format!("{v:?}"),
            format!("needs {d} components (dimension = {d})"),
        ));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(SceneError::invalid(
            field,
            format!("{v:?}"),
            format!("component {x} is not finite"),
        ));
    }
    Ok(())
}

/// `Ok` for zero or a positive finite number.
pub fn check_non_negative(field: &str, v: f64) -> Result<(), SceneError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(SceneError::invalid(field, v, "must be zero or positive"))
    }
}
