//! The widest values and the most work a flight or a replay accepts, checked before anything is
//! flown, so a mistyped number is a one-line refusal naming the value and the limit, never a run
//! without end or a trajectory of NaNs.
//!
//! Each limit is far outside anything a quadrotor does and far inside what the arithmetic
//! survives: an hour of flight (longer than any battery), 10 km from the origin, 100 m/s of wind (a category-5 hurricane
//! is about 70 m/s), 10 kN of external force (100 times the paper's top row).

use std::fmt;

/// Shortest physics step, s: a microsecond (a thousandth of the default).
pub const MIN_STEP: f64 = 1e-6;
/// Longest flight (plan plus hold) or replay, s: an hour.
pub const MAX_FLIGHT_TIME: f64 = 3_600.0;
/// Most physics steps in one flight or replay: an hour at 0.1 ms (seconds of computing).
pub const MAX_STEPS: f64 = 36_000_000.0;
/// Most trajectory samples one flight or replay records: a million rows of CSV (about 300 MB),
/// half of what the replay page reads (`view::MAX_SAMPLES`).
pub const MAX_SAMPLES: f64 = 1_000_000.0;
/// Slowest controller rate, Hz.
pub const MIN_CONTROL_RATE: f64 = 1.0;
/// Largest distance of a start, goal or initial position from the origin along any axis, m.
pub const MAX_DISTANCE: f64 = 10_000.0;
/// Largest wind speed, m/s.
pub const MAX_WIND_SPEED: f64 = 100.0;
/// Largest external force, N.
pub const MAX_FORCE: f64 = 10_000.0;
/// Most runs a row of `quadsim paper` or `quadsim study` flies.
pub const MAX_RUNS: usize = 1_000_000;
/// Largest speed or acceleration limit of a plan (m/s, m/s^2): far beyond any vehicle here.
pub const MAX_PLAN_RATE: f64 = 1_000.0;
/// Relative tolerance of a control period on the physics grid (1 / 0.001 is not exactly 1000).
const CONTROL_GRID_TOLERANCE: f64 = 1e-9;

/// A number shown in a message: as written for ordinary magnitudes, in exponent form beyond
/// them (Rust's `{}` writes 1e308 with 309 digits).
pub fn show(x: f64) -> String {
    let magnitude = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e9).contains(&magnitude) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A text from an input file shown in a one-line message: in backticks, or escaped and quoted
/// when it holds a line break or another control character (a multi-line CSV field).
pub fn quote(text: &str) -> String {
    if text.chars().any(char::is_control) {
        format!("{text:?}")
    } else {
        format!("`{text}`")
    }
}

/// A value outside its allowed range: names the setting (or the flag), the value and the limit.
#[derive(Debug, Clone, PartialEq)]
pub struct OutOfRange {
    /// The setting's name (`dt`, `hold_time`) or, once renamed, the flag (`--dt`).
    pub name: &'static str,
    /// The value given.
    pub value: f64,
    /// Its unit (`s`, `Hz`, `m`), or empty.
    pub unit: &'static str,
    /// What would be accepted, e.g. "at least 1e-6 s".
    pub allowed: String,
}

impl fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let unit = if self.unit.is_empty() { "" } else { " " };
        write!(
            f,
            "{} is {}{unit}{}; it must be {}",
            self.name,
            show(self.value),
            self.unit,
            self.allowed
        )
    }
}

impl std::error::Error for OutOfRange {}

impl OutOfRange {
    /// The same refusal under another name (the command line's flag for a setting).
    pub fn renamed(self, name: &'static str) -> Self {
        OutOfRange { name, ..self }
    }
}

/// Checks `min <= value <= max` (and finiteness), in `unit`.
pub fn within(
    name: &'static str,
    value: f64,
    min: f64,
    max: f64,
    unit: &'static str,
) -> Result<f64, OutOfRange> {
    if value.is_finite() && value >= min && value <= max {
        return Ok(value);
    }
    let u = |x: f64| {
        if unit.is_empty() {
            show(x)
        } else {
            format!("{} {unit}", show(x))
        }
    };
    let allowed = if max == f64::MAX {
        format!("a finite number of at least {}", u(min))
    } else {
        format!("between {} and {}", u(min), u(max))
    };
    Err(OutOfRange {
        name,
        value,
        unit,
        allowed,
    })
}

/// Checks a positive value no larger than `max`.
pub fn positive(
    name: &'static str,
    value: f64,
    max: f64,
    unit: &'static str,
) -> Result<f64, OutOfRange> {
    if value.is_finite() && value > 0.0 && value <= max {
        return Ok(value);
    }
    Err(OutOfRange {
        name,
        value,
        unit,
        allowed: format!("positive and at most {} {unit}", show(max)),
    })
}

/// Checks that every coordinate of a position is within [`MAX_DISTANCE`] of the origin.
pub fn position(name: &'static str, p: [f64; 3]) -> Result<(), OutOfRange> {
    for x in p {
        within(name, x, -MAX_DISTANCE, MAX_DISTANCE, "m")?;
    }
    Ok(())
}

/// The number of physics steps of `dt` in one control period at `rate` Hz, if the period is
/// a whole number of steps; refuses rates slower than [`MIN_CONTROL_RATE`], faster than the
/// physics, or off its grid.
pub fn steps_per_control(rate: f64, dt: f64) -> Result<usize, OutOfRange> {
    let physics = 1.0 / dt;
    within("control_rate", rate, MIN_CONTROL_RATE, physics, "Hz")?;
    let per = (physics / rate).round();
    if ((per / physics) * rate - 1.0).abs() > CONTROL_GRID_TOLERANCE {
        return Err(OutOfRange {
            name: "control_rate",
            value: rate,
            unit: "Hz",
            allowed: format!(
                "the physics rate {} Hz divided by a whole number (the control period a whole number of {} s steps), e.g. {} or {} Hz",
                show(physics),
                show(dt),
                show(physics / per.max(1.0)),
                show(physics / (per + 1.0))
            ),
        });
    }
    Ok(per as usize)
}

/// Checks a physics step against a vehicle's fastest dynamics: RK4 on a first-order lag of time
/// constant `tau` diverges beyond `2.79 tau` and is inaccurate well before, so a step may be at
/// most `tau`.
pub fn step_for(dt: f64, tau: f64, vehicle: &str) -> Result<f64, OutOfRange> {
    within("dt", dt, MIN_STEP, f64::MAX, "s")?;
    if dt > tau {
        return Err(OutOfRange {
            name: "dt",
            value: dt,
            unit: "s",
            allowed: format!(
                "at most {} s, the motor time constant of `{vehicle}` (its fastest dynamics)",
                show(tau)
            ),
        });
    }
    Ok(dt)
}

/// Checks the work of one flight or replay of `duration` s (called `name`) at steps of `dt`,
/// recording a sample every `record_every` s (if at all; that setting called `record_name`).
pub fn work(
    name: &'static str,
    duration: f64,
    dt: f64,
    (record_name, record_every): (&'static str, Option<f64>),
) -> Result<(), OutOfRange> {
    within(name, duration, 0.0, MAX_FLIGHT_TIME, "s")?;
    let steps = duration / dt;
    if steps > MAX_STEPS {
        return Err(OutOfRange {
            name: "dt",
            value: dt,
            unit: "s",
            allowed: format!(
                "at least {} s for a {} s flight (at most {} steps)",
                show(duration / MAX_STEPS),
                show(duration),
                show(MAX_STEPS)
            ),
        });
    }
    if let Some(every) = record_every {
        if steps / (every / dt).round().max(1.0) > MAX_SAMPLES {
            return Err(OutOfRange {
                name: record_name,
                value: every,
                unit: "s",
                allowed: format!(
                    "at least {} s for a {} s flight (at most {} samples)",
                    show(duration / MAX_SAMPLES),
                    show(duration),
                    show(MAX_SAMPLES)
                ),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_stay_short() {
        assert_eq!(show(0.005), "0.005");
        assert_eq!(show(1e308), "1e308");
        assert_eq!(show(1e-300), "1e-300");
        assert_eq!(show(f64::NAN), "NaN");
        assert_eq!(show(-2.5), "-2.5");
    }

    #[test]
    fn quoted_text_stays_on_one_line() {
        assert_eq!(quote("five"), "`five`");
        assert_eq!(quote("47\n0"), "\"47\\n0\"");
    }

    #[test]
    fn a_control_period_off_the_physics_grid_is_refused() {
        assert_eq!(steps_per_control(500.0, 0.001), Ok(2));
        assert_eq!(steps_per_control(1000.0, 0.001), Ok(1));
        let e = steps_per_control(500.0, 0.0011).unwrap_err();
        assert!(e.to_string().contains("whole number"), "{e}");
        let e = steps_per_control(1e-9, 0.001).unwrap_err();
        assert_eq!(
            e.to_string(),
            "control_rate is 1e-9 Hz; it must be between 1 Hz and 1000 Hz"
        );
    }

    #[test]
    fn a_step_beyond_the_motor_lag_is_refused() {
        let e = step_for(0.02, 0.005, "hummingbird").unwrap_err();
        assert_eq!(
            e.renamed("--dt").to_string(),
            "--dt is 0.02 s; it must be at most 0.005 s, the motor time constant of `hummingbird` (its fastest dynamics)"
        );
        assert!(step_for(1e-300, 0.005, "x").is_err());
        assert_eq!(step_for(0.001, 0.005, "x"), Ok(0.001));
    }

    #[test]
    fn work_without_end_is_refused_before_it_starts() {
        let none = ("record_every", None);
        assert!(work("hold_time", 1e308, 0.001, none).is_err());
        assert!(work("hold_time", 10.0, 1e-6, none).is_ok());
        assert!(work("hold_time", 3_500.0, 5e-5, none).is_err());
        assert!(work("hold_time", 1000.0, 0.001, ("record_every", Some(1e-3))).is_ok());
        let e = work("hold_time", 3_500.0, 0.001, ("record_every", Some(1e-3))).unwrap_err();
        assert_eq!(e.name, "record_every");
    }
}
