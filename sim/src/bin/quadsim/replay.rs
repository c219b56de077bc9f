//! `quadsim replay`: rotor-speed commands flown open loop, the validation path against rotorpy.

use std::path::{Path, PathBuf};

use clap::Args;
use nalgebra::Vector3;

use sim::replay::{replay_in, TRAJECTORY_HEADER};
use sim::{DragModel, Environment, RotorCommand, State, Vehicle};

use crate::fly::vector;
use crate::Failure;
use sim::limits;

#[derive(Args)]
pub struct ReplayArgs {
    /// Command CSV: header t,w1,w2,w3,w4 then rows (time s, rotor speeds rad/s).
    commands: PathBuf,
    /// Trajectory CSV to write.
    #[arg(short, long)]
    output: PathBuf,
    /// Vehicle.
    #[arg(long, default_value = "hummingbird")]
    vehicle: String,
    /// Physics step, s.
    #[arg(long, default_value_t = 0.001)]
    dt: f64,
    /// Output sample interval, s (a whole multiple of dt).
    #[arg(long, default_value_t = 0.01)]
    sample_every: f64,
    /// Start from the first data row of this trajectory CSV (the format replay writes; the
    /// quaternion is normalised). Default: level at rest at the origin, rotors at the first
    /// command's speeds.
    #[arg(long)]
    initial_state: Option<PathBuf>,
    /// Constant wind WX,WY,WZ, m/s, world frame (write `--wind=-1,2,0` for a leading minus).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, default_values_t = [0.0, 0.0, 0.0])]
    wind: Vec<f64>,
    /// Fly without aerodynamics (rotorpy's aero=False): drag model None.
    #[arg(long)]
    no_aero: bool,
}

/// Largest speed of an initial state, m/s, and body rate, rad/s: beyond any vehicle here,
/// well inside the arithmetic.
const MAX_INITIAL_SPEED: f64 = 1_000.0;

/// The first data row of a trajectory CSV (header [`TRAJECTORY_HEADER`]): its time and state.
fn read_initial_state(path: &Path) -> Result<(f64, State), Failure> {
    let name = path.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| format!("{name}: {e}"))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| format!("{name}: {e}"))?
        .iter()
        .map(str::to_string)
        .collect();
    if header != TRAJECTORY_HEADER {
        return Err(format!(
            "{name}:1: expected the header {}, found {}",
            TRAJECTORY_HEADER.join(","),
            limits::quote(&header.join(","))
        )
        .into());
    }
    let record = reader
        .records()
        .next()
        .ok_or_else(|| format!("{name}: no data row after the header"))?
        .map_err(|e| format!("{name}: {e}"))?;
    let line = record.position().map_or(2, |p| p.line());
    if record.len() != 18 {
        return Err(format!("{name}:{line}: expected 18 columns, found {}", record.len()).into());
    }
    let mut v = [0.0; 18];
    for (i, (field, slot)) in record.iter().zip(v.iter_mut()).enumerate() {
        *slot = field
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                format!(
                    "{name}:{line}: column `{}` is {}, not a finite number",
                    TRAJECTORY_HEADER[i],
                    limits::quote(field)
                )
            })?;
    }
    let bounded = |columns: std::ops::Range<usize>, limit: f64, unit: &str| match columns
        .clone()
        .find(|&i| v[i].abs() > limit)
    {
        Some(i) => Err(format!(
            "{name}:{line}: column `{}` is {} {unit}; at most {limit} {unit} in magnitude",
            TRAJECTORY_HEADER[i],
            limits::show(v[i])
        )),
        None => Ok(()),
    };
    bounded(1..4, limits::MAX_DISTANCE, "m")?;
    bounded(4..7, MAX_INITIAL_SPEED, "m/s")?;
    bounded(11..14, MAX_INITIAL_SPEED, "rad/s")?;
    // Scaled by its largest component first, so that no square overflows (1e308 is a
    // legitimate, if odd, way to write a direction).
    let largest = v[7..11].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if largest == 0.0 {
        return Err(format!("{name}:{line}: the quaternion is zero").into());
    }
    let q = nalgebra::Quaternion::new(v[10], v[7], v[8], v[9]) / largest;
    Ok((
        v[0],
        State {
            position: Vector3::new(v[1], v[2], v[3]),
            velocity: Vector3::new(v[4], v[5], v[6]),
            attitude: nalgebra::UnitQuaternion::from_quaternion(q),
            body_rates: Vector3::new(v[11], v[12], v[13]),
            rotor_speeds: nalgebra::Vector4::new(v[14], v[15], v[16], v[17]),
        },
    ))
}

/// Replays the command file; every flag and the initial state are checked before flying.
pub fn run(args: &ReplayArgs) -> Result<(), Failure> {
    let mut vehicle = Vehicle::by_name(&args.vehicle)?;
    if args.no_aero {
        vehicle.drag = DragModel::None;
    }
    limits::step_for(args.dt, vehicle.motor_time_constant, &vehicle.name)
        .map_err(|e| e.renamed("--dt"))?;
    limits::positive(
        "--sample-every",
        args.sample_every,
        limits::MAX_FLIGHT_TIME,
        "s",
    )?;
    let wind = vector(&args.wind, "--wind")?;
    for w in wind.iter() {
        limits::within(
            "--wind",
            *w,
            -limits::MAX_WIND_SPEED,
            limits::MAX_WIND_SPEED,
            "m/s",
        )?;
    }
    limits::within(
        "--wind (speed)",
        wind.norm(),
        0.0,
        limits::MAX_WIND_SPEED,
        "m/s",
    )?;
    let commands = sim::read_command_csv(&args.commands)?;
    let Some(first) = commands.first() else {
        return Err(format!("{}: no commands", args.commands.display()).into());
    };
    let mut initial = match &args.initial_state {
        Some(path) => {
            let (t, state) = read_initial_state(path)?;
            // The state is where the flight starts: at the first command's time.
            if (t - first.0).abs() > 1e-9 * args.dt {
                return Err(format!(
                    "{}: the initial state is at t = {} s, but the commands start at t = {} s; \
                     the two must agree",
                    path.display(),
                    limits::show(t),
                    limits::show(first.0)
                )
                .into());
            }
            state
        }
        None => {
            let mut s = State::hover_at(&vehicle, Vector3::zeros());
            s.rotor_speeds = first.1;
            s
        }
    };
    let clipped = RotorCommand(initial.rotor_speeds).clamped(&vehicle);
    if clipped != initial.rotor_speeds {
        errln!(
            "warning: initial rotor speeds {} rad/s clipped to `{}`'s range [{}, {}] rad/s",
            initial
                .rotor_speeds
                .iter()
                .map(|w| limits::show(*w))
                .collect::<Vec<_>>()
                .join(", "),
            vehicle.name,
            vehicle.rotor_speed_min,
            vehicle.rotor_speed_max
        );
        initial.rotor_speeds = clipped;
    }
    let env = Environment {
        wind,
        external_force: Vector3::zeros(),
    };
    let trajectory = replay_in(
        &vehicle,
        &initial,
        &commands,
        &env,
        args.dt,
        args.sample_every,
    )?;
    sim::write_trajectory_csv(&args.output, &trajectory)?;
    outln!(
        "{} samples written to {}",
        trajectory.len(),
        args.output.display()
    );
    Ok(())
}
