//! `quadsim replay`: rotor-speed commands flown open loop, the validation path against rotorpy.

use std::path::PathBuf;

use clap::Args;
use nalgebra::Vector3;

use sim::replay::replay_in;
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
            let (t, state) = sim::replay::read_state_csv(path)?;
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
    // Clipped as the motors would; said only once the replay is known to run.
    let clipped = RotorCommand(initial.rotor_speeds).clamped(&vehicle);
    let warning = (clipped != initial.rotor_speeds).then(|| {
        format!(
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
        )
    });
    initial.rotor_speeds = clipped;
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
    if let Some(warning) = warning {
        errln!("{warning}");
    }
    sim::write_trajectory_csv(&args.output, &trajectory)?;
    outln!(
        "{} samples written to {}",
        trajectory.len(),
        args.output.display()
    );
    Ok(())
}
