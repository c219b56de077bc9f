//! Open-loop replay of a rotor-speed command sequence, and the CSV formats around it: the
//! validation path against rotorpy (`quadsim replay`).
//!
//! Command CSV: a header `t,w1,w2,w3,w4`, then one row per command: time (s, strictly
//! increasing) and four rotor speeds (rad/s). Each row is held (zero-order hold) from its time
//! until the next row's; the flight starts at the first row's time and ends at the last row's,
//! so the last row only marks the end. Physics steps lie on the grid `t0 + k dt`; a row whose
//! time falls between two grid points splits that step there, and an end off the grid ends
//! with a short step, so every switch happens at its own time (on-grid sequences fly exactly
//! the whole steps). The initial rotor speeds are clipped to the vehicle's range, as the motors
//! would. Refused before flying: a step longer than the motor time constant, more than
//! [`limits::MAX_STEPS`] steps or [`limits::MAX_SAMPLES`] samples, wind beyond
//! [`limits::MAX_WIND_SPEED`]; a state that turns non-finite is an error, never a file of NaNs.
//! Trajectory CSV: `t,x,y,z,vx,vy,vz,qx,qy,qz,qw,wx,wy,wz,
//! w1,w2,w3,w4` (quaternion scalar last, as rotorpy and scipy write it).

use std::io::Write;
use std::path::Path;

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};

use crate::dynamics::RotorCommand;
use crate::environment::Environment;
use crate::error::{validate_time_step, SimError};
use crate::integrate::Stepper;
use crate::limits;
use crate::state::State;
use crate::vehicle::Vehicle;

/// A command sequence: (time s, rotor speeds rad/s) rows, times strictly increasing.
pub type Commands = [(f64, Vector4<f64>)];

/// The trajectory CSV header.
pub const TRAJECTORY_HEADER: [&str; 18] = [
    "t", "x", "y", "z", "vx", "vy", "vz", "qx", "qy", "qz", "qw", "wx", "wy", "wz", "w1", "w2",
    "w3", "w4",
];

/// The command CSV header.
pub const COMMAND_HEADER: [&str; 5] = ["t", "w1", "w2", "w3", "w4"];

/// Flies `commands` open loop in still air from `initial` with RK4 steps of `dt` and returns the
/// state every `sample_every` seconds (a whole multiple of `dt`) plus the final state.
pub fn replay(
    vehicle: &Vehicle,
    initial: &State,
    commands: &Commands,
    dt: f64,
    sample_every: f64,
) -> Result<Vec<(f64, State)>, SimError> {
    replay_in(
        vehicle,
        initial,
        commands,
        &Environment::calm(),
        dt,
        sample_every,
    )
}

/// [`replay`] in a constant environment `env` (wind and external force).
pub fn replay_in(
    vehicle: &Vehicle,
    initial: &State,
    commands: &Commands,
    env: &Environment,
    dt: f64,
    sample_every: f64,
) -> Result<Vec<(f64, State)>, SimError> {
    vehicle.validate()?;
    validate_time_step("time step dt", dt)?;
    validate_time_step("sample interval", sample_every)?;
    let every = (sample_every / dt).round();
    if every < 1.0 || (every * dt - sample_every).abs() > 1e-9 * sample_every {
        return Err(SimError::setting(
            "sample interval",
            format!("{sample_every} s is not a whole multiple of the time step {dt} s"),
        ));
    }
    let every = every as u64;
    validate_commands(commands)?;
    limits::step_for(dt, vehicle.motor_time_constant, &vehicle.name)
        .map_err(|e| SimError::setting("time step dt", e.to_string()))?;
    if !initial.is_finite() {
        return Err(SimError::setting(
            "initial state",
            "it has a non-finite component".to_string(),
        ));
    }
    let wind = env.wind.norm();
    if !(wind <= limits::MAX_WIND_SPEED && env.external_force.norm() <= limits::MAX_FORCE) {
        return Err(SimError::setting(
            "environment",
            format!(
                "wind {} m/s and external force {} N; at most {} m/s and {} N",
                limits::show(wind),
                limits::show(env.external_force.norm()),
                limits::MAX_WIND_SPEED,
                limits::MAX_FORCE
            ),
        ));
    }
    let start = commands[0].0;
    let end = commands[commands.len() - 1].0;
    limits::work(
        "its duration",
        end - start,
        dt,
        ("sample interval", Some(sample_every)),
    )
    .map_err(|e| SimError::setting("command sequence", e.to_string()))?;
    // A tolerance keeps float times such as 0.3 = 300 x 0.001 on the grid.
    let on_grid = 1e-9 * dt;
    let steps = ((end - start) / dt - 1e-9).ceil().max(0.0) as u64;
    let mut out = Vec::with_capacity((steps / every + 2) as usize);
    let mut state = *initial;
    // The motors cannot spin outside their range, whatever the state says (rotorpy clips too).
    state.rotor_speeds = RotorCommand(state.rotor_speeds).clamped(vehicle);
    let stepper = Stepper::<f64>::new(vehicle);
    out.push((start, state));
    // `current` is the command row in force; a row's time that falls between two grid points
    // splits that step there, so every switch, and the end, happens at its own time.
    let mut current = 0;
    for k in 0..steps {
        let t = start + k as f64 * dt;
        let grid = start + (k + 1) as f64 * dt;
        let stop = if end < grid - on_grid { end } else { grid };
        let mut at = t;
        loop {
            while current + 1 < commands.len() && commands[current + 1].0 <= at + on_grid {
                current += 1;
            }
            let switch = commands.get(current + 1).map_or(f64::INFINITY, |c| c.0);
            let to = if switch < stop - on_grid {
                switch
            } else {
                stop
            };
            // A whole step keeps `dt` itself, so on-grid sequences fly the same bits as before.
            let h = if at == t && to == grid { dt } else { to - at };
            state = stepper.step(&state, &RotorCommand(commands[current].1), env, h);
            at = to;
            if to == stop {
                break;
            }
        }
        if !state.is_finite() {
            return Err(SimError::setting(
                "command sequence",
                format!(
                    "the state diverged (non-finite) at t = {} s; a smaller step dt may help",
                    limits::show(at)
                ),
            ));
        }
        let done = k + 1;
        if done % every == 0 || done == steps {
            out.push((at, state));
        }
    }
    Ok(out)
}

fn validate_commands(commands: &Commands) -> Result<(), SimError> {
    if commands.len() < 2 {
        return Err(SimError::setting(
            "command sequence",
            format!(
                "it has {} row(s); it needs at least two (the last row's time is the end of the flight)",
                commands.len()
            ),
        ));
    }
    for (i, (t, speeds)) in commands.iter().enumerate() {
        if !t.is_finite() || !speeds.iter().all(|w| w.is_finite()) {
            return Err(SimError::setting(
                "command sequence",
                format!("row {} has a non-finite value", i + 1),
            ));
        }
        if i > 0 && *t <= commands[i - 1].0 {
            return Err(SimError::setting(
                "command sequence",
                format!(
                    "row {} time {t} s is not after the previous row's {} s",
                    i + 1,
                    commands[i - 1].0
                ),
            ));
        }
    }
    Ok(())
}

/// Reads a command CSV file (see the module documentation); errors name the file and line.
pub fn read_command_csv(path: &Path) -> Result<Vec<(f64, Vector4<f64>)>, SimError> {
    let file = std::fs::File::open(path).map_err(|source| SimError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_command_csv(std::io::BufReader::new(file), path)
}

/// Parses command CSV text from `reader`; `path` is only used in error messages.
pub fn parse_command_csv(
    reader: impl std::io::Read,
    path: &Path,
) -> Result<Vec<(f64, Vector4<f64>)>, SimError> {
    let error = |line: u64, message: String| SimError::Csv {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut csv = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(reader);
    let mut rows: Vec<(f64, Vector4<f64>)> = Vec::new();
    let mut header_seen = false;
    for record in csv.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            error(line, format!("cannot read the line: {e}"))
        })?;
        let line = record.position().map_or(0, |p| p.line());
        if !header_seen {
            let names: Vec<&str> = record.iter().collect();
            if names != COMMAND_HEADER {
                return Err(error(
                    line,
                    format!(
                        "the header must be `{}`, found {}",
                        COMMAND_HEADER.join(","),
                        limits::quote(&names.join(","))
                    ),
                ));
            }
            header_seen = true;
            continue;
        }
        if record.len() != 5 {
            return Err(error(
                line,
                format!("expected 5 columns (t,w1,w2,w3,w4), found {}", record.len()),
            ));
        }
        let mut values = [0.0; 5];
        for (i, field) in record.iter().enumerate() {
            let value: f64 = field.parse().map_err(|_| {
                error(
                    line,
                    format!(
                        "column `{}` is {}, not a number",
                        COMMAND_HEADER[i],
                        limits::quote(field)
                    ),
                )
            })?;
            if !value.is_finite() {
                return Err(error(
                    line,
                    format!(
                        "column `{}` is {}; it must be finite",
                        COMMAND_HEADER[i],
                        limits::quote(field)
                    ),
                ));
            }
            values[i] = value;
        }
        let t = values[0];
        if let Some((previous, _)) = rows.last() {
            if t <= *previous {
                return Err(error(
                    line,
                    format!("time {t} s is not after the previous row's {previous} s (times must increase)"),
                ));
            }
        }
        rows.push((t, Vector4::new(values[1], values[2], values[3], values[4])));
    }
    if !header_seen {
        return Err(error(
            1,
            format!(
                "the file is empty; it needs the header `{}`",
                COMMAND_HEADER.join(",")
            ),
        ));
    }
    if rows.len() < 2 {
        return Err(error(
            csv.position().line(),
            format!(
                "{} command row(s); at least two are needed (the last row's time ends the flight)",
                rows.len()
            ),
        ));
    }
    Ok(rows)
}

/// Largest speed of an initial state, m/s, and body rate, rad/s: beyond any vehicle here,
/// well inside the arithmetic.
pub const MAX_INITIAL_SPEED: f64 = 1_000.0;

/// The first data row of a trajectory CSV file (header [`TRAJECTORY_HEADER`]): its time and
/// state, every value finite and bounded, the quaternion normalised.
pub fn read_state_csv(path: &Path) -> Result<(f64, State), SimError> {
    let file = std::fs::File::open(path).map_err(|source| SimError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_state_csv(std::io::BufReader::new(file), path)
}

/// Parses the first data row of trajectory CSV text from `reader`; `path` names it in errors.
pub fn parse_state_csv(reader: impl std::io::Read, path: &Path) -> Result<(f64, State), SimError> {
    let fail = |line: u64, message: String| SimError::Csv {
        path: path.to_path_buf(),
        line,
        message,
    };
    let unreadable = |e: csv::Error| {
        let line = e.position().map_or(1, |p| p.line());
        fail(line, format!("cannot read the line: {e}"))
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(reader);
    let header: Vec<String> = reader
        .headers()
        .map_err(unreadable)?
        .iter()
        .map(str::to_string)
        .collect();
    if header != TRAJECTORY_HEADER {
        return Err(fail(
            1,
            format!(
                "expected the header {}, found {}",
                TRAJECTORY_HEADER.join(","),
                limits::quote(&header.join(","))
            ),
        ));
    }
    let record = reader
        .records()
        .next()
        .ok_or_else(|| fail(2, "no data row after the header".into()))?
        .map_err(unreadable)?;
    let line = record.position().map_or(2, |p| p.line());
    if record.len() != 18 {
        return Err(fail(
            line,
            format!("expected 18 columns, found {}", record.len()),
        ));
    }
    let mut v = [0.0; 18];
    for (i, (field, slot)) in record.iter().zip(v.iter_mut()).enumerate() {
        *slot = field
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                fail(
                    line,
                    format!(
                        "column `{}` is {}, not a finite number",
                        TRAJECTORY_HEADER[i],
                        limits::quote(field)
                    ),
                )
            })?;
    }
    for (columns, limit, unit) in [
        (1..4, limits::MAX_DISTANCE, "m"),
        (4..7, MAX_INITIAL_SPEED, "m/s"),
        (11..14, MAX_INITIAL_SPEED, "rad/s"),
    ] {
        if let Some(i) = columns.into_iter().find(|&i| v[i].abs() > limit) {
            return Err(fail(
                line,
                format!(
                    "column `{}` is {} {unit}; at most {limit} {unit} in magnitude",
                    TRAJECTORY_HEADER[i],
                    limits::show(v[i])
                ),
            ));
        }
    }
    // Scaled by its largest component first, so that no square overflows (1e308 is a
    // legitimate, if odd, way to write a direction).
    let largest = v[7..11].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if largest == 0.0 {
        return Err(fail(line, "the quaternion is zero".into()));
    }
    let q = Quaternion::new(v[10], v[7], v[8], v[9]) / largest;
    Ok((
        v[0],
        State {
            position: Vector3::new(v[1], v[2], v[3]),
            velocity: Vector3::new(v[4], v[5], v[6]),
            attitude: UnitQuaternion::from_quaternion(q),
            body_rates: Vector3::new(v[11], v[12], v[13]),
            rotor_speeds: Vector4::new(v[14], v[15], v[16], v[17]),
        },
    ))
}

/// Writes a trajectory as CSV (header [`TRAJECTORY_HEADER`]) to `path`.
pub fn write_trajectory_csv(path: &Path, trajectory: &[(f64, State)]) -> Result<(), SimError> {
    let io = |source| SimError::Io {
        path: path.to_path_buf(),
        source,
    };
    // A file of NaNs would pass for a result; refuse it before anything is written.
    if let Some((t, _)) = trajectory
        .iter()
        .find(|(t, s)| !(t.is_finite() && s.is_finite()))
    {
        return Err(SimError::setting(
            "trajectory",
            format!(
                "it is not finite at t = {} s; nothing was written",
                limits::show(*t)
            ),
        ));
    }
    let file = std::fs::File::create(path).map_err(io)?;
    let mut out = std::io::BufWriter::new(file);
    write_trajectory(&mut out, trajectory).map_err(io)?;
    out.flush().map_err(io)
}

/// Writes a trajectory as CSV to any writer; numbers use Rust's shortest round-trip format, so
/// reading them back gives the same f64 bits.
pub fn write_trajectory(out: &mut impl Write, trajectory: &[(f64, State)]) -> std::io::Result<()> {
    writeln!(out, "{}", TRAJECTORY_HEADER.join(","))?;
    for (t, s) in trajectory {
        let q = s.attitude.quaternion();
        let values = [
            *t,
            s.position.x,
            s.position.y,
            s.position.z,
            s.velocity.x,
            s.velocity.y,
            s.velocity.z,
            q.i,
            q.j,
            q.k,
            q.w,
            s.body_rates.x,
            s.body_rates.y,
            s.body_rates.z,
            s.rotor_speeds[0],
            s.rotor_speeds[1],
            s.rotor_speeds[2],
            s.rotor_speeds[3],
        ];
        let mut first = true;
        for v in values {
            if !first {
                out.write_all(b",")?;
            }
            first = false;
            write!(out, "{v:?}")?;
        }
        out.write_all(b"\n")?;
    }
    Ok(())
}
