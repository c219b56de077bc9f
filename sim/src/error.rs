//! The simulator's error type: every message names the bad value and what would be accepted.

use std::path::PathBuf;

/// Everything the simulator library can reject.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A vehicle parameter is out of its physical range.
    #[error("vehicle `{vehicle}`: {message}")]
    InvalidVehicle {
        /// Name of the vehicle whose parameters were rejected.
        vehicle: String,
        /// What is wrong and what would be accepted.
        message: String,
    },
    /// `Vehicle::by_name` got a name it does not know.
    #[error("unknown vehicle `{name}` (known vehicles: {known})")]
    UnknownVehicle {
        /// The name asked for.
        name: String,
        /// The names that exist, comma separated.
        known: String,
    },
    /// A simulation setting (time step, sample interval, duration, noise level...) is out of range.
    #[error("invalid {what}: {message}")]
    InvalidSetting {
        /// The setting, e.g. "time step dt".
        what: &'static str,
        /// What is wrong and what would be accepted.
        message: String,
    },
    /// A CSV file (rotor commands, an initial state) is malformed; `line` is 1-based as an
    /// editor shows it.
    #[error("{}:{line}: {message}", path.display())]
    Csv {
        /// The file being read.
        path: PathBuf,
        /// 1-based line number of the offending line.
        line: u64,
        /// What is wrong with that line.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file being read or written.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
}

impl SimError {
    /// Shorthand for an [`SimError::InvalidSetting`].
    pub fn setting(what: &'static str, message: impl Into<String>) -> Self {
        SimError::InvalidSetting {
            what,
            message: message.into(),
        }
    }
}

/// Checks that a time step is a positive finite number of seconds.
pub fn validate_time_step(what: &'static str, dt: f64) -> Result<(), SimError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(SimError::setting(
            what,
            format!("{dt} s; it must be a positive finite number of seconds (the default physics step is 0.001 s)"),
        ))
    }
}
