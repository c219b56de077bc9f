//! `quadsim fly`: one mission with every option on the command line.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use nalgebra::Vector3;

use sim::control::ControllerKind;
use sim::environment::{ConstantWind, Dryden, NoWind, PaperForce, PaperForceProfile};
use sim::experiment::AnyController;
use sim::mission::{fly, MissionConfig};
use sim::path::StraightLine;
use sim::plot::{plot_path, plot_time_series, write_flight_csv, write_json};
use sim::sensor::{MotionCapture, PaperNoise, Perfect};
use sim::view::{write_page, Track};
use sim::{limits, Disturbance, Sensor, Vehicle};

use crate::tables::controller_kind;
use crate::{as_flag, create_dir, Failure};

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum WindMode {
    /// Still air.
    None,
    /// Steady wind of --wind-speed m/s from --wind-heading, through drag.
    Constant,
    /// Dryden turbulence around a mean wind of --wind-speed m/s.
    Dryden,
    /// The paper's time-varying external force of --force N.
    Paper,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum NoiseMode {
    /// Perfect sensors.
    None,
    /// The paper's percentage noise (--noise-percent).
    Paper,
    /// Motion-capture-like lab noise.
    Mocap,
}

#[derive(Args)]
pub struct FlyArgs {
    /// Vehicle: hummingbird, crazyflie or paper.
    #[arg(long, default_value = "hummingbird")]
    vehicle: String,
    /// Override the vehicle's mass, kg.
    #[arg(long)]
    mass: Option<f64>,
    /// Controller: paper-fuzzy, paper-fuzzy+observer, paper-fuzzy+observer+plan, fuzzy,
    /// fuzzy-tuned, pid, pid-tuned.
    #[arg(long, value_parser = controller_kind, default_value = "fuzzy")]
    controller: ControllerKind,
    /// Wind mode.
    #[arg(long, value_enum, default_value = "none")]
    wind: WindMode,
    /// Mean wind speed for --wind constant/dryden, m/s.
    #[arg(long, default_value_t = 5.0)]
    wind_speed: f64,
    /// Direction the wind blows towards, degrees from +x towards +y.
    #[arg(long, default_value_t = 0.0)]
    wind_heading: f64,
    /// Paper force magnitude for --wind paper, N.
    #[arg(long, default_value_t = 10.0)]
    force: f64,
    /// Sensor noise mode.
    #[arg(long, value_enum, default_value = "none")]
    noise: NoiseMode,
    /// Noise percentage for --noise paper.
    #[arg(long, default_value_t = 1.0)]
    noise_percent: f64,
    /// Seed of the disturbance and the sensor noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Physics step, s.
    #[arg(long, default_value_t = 0.001)]
    dt: f64,
    /// Controller rate, Hz.
    #[arg(long, default_value_t = 500.0)]
    control_rate: f64,
    /// Start position x,y,z, m.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, default_values_t = [0.0, 0.0, 5.0])]
    from: Vec<f64>,
    /// Goal position x,y,z, m.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, default_values_t = [5.0, 3.0, 7.0])]
    to: Vec<f64>,
    /// Speed limit of the plan, m/s.
    #[arg(long, default_value_t = 2.0)]
    max_speed: f64,
    /// Acceleration limit of the plan, m/s^2.
    #[arg(long, default_value_t = 2.0)]
    max_accel: f64,
    /// Time flown after the plan ends, s.
    #[arg(long, default_value_t = 3.0)]
    hold: f64,
    /// Trajectory sample interval for the CSV and plots, s.
    #[arg(long, default_value_t = 0.01)]
    sample_every: f64,
    /// Output directory (flight.csv, summary.json, path.svg, series.svg).
    #[arg(short, long, default_value = "target/quadsim/fly")]
    out: PathBuf,
}

/// Three finite numbers as a vector, or a refusal naming the flag.
pub fn vector(values: &[f64], what: &str) -> Result<Vector3<f64>, Failure> {
    match values {
        [x, y, z] if values.iter().all(|v| v.is_finite()) => Ok(Vector3::new(*x, *y, *z)),
        _ => Err(format!(
            "{what} must be three finite numbers x,y,z, got {}",
            values
                .iter()
                .map(|v| limits::show(*v))
                .collect::<Vec<_>>()
                .join(",")
        )
        .into()),
    }
}

/// Flies the mission; every flag is checked, with its limit, before anything is flown.
pub fn run(args: &FlyArgs) -> Result<(), Failure> {
    let mut vehicle = Vehicle::by_name(&args.vehicle)?;
    if let Some(mass) = args.mass {
        // A hundredth to a hundred times the vehicle's own: any payload, no overflow.
        let nominal = vehicle.mass;
        vehicle.mass = limits::within("--mass", mass, nominal / 100.0, nominal * 100.0, "kg")?;
        vehicle.validate()?;
    }
    // The step first: a step too long for the motors also puts the control rate off its grid.
    limits::step_for(args.dt, vehicle.motor_time_constant, &vehicle.name)
        .map_err(|e| e.renamed("--dt"))?;
    let config = MissionConfig {
        dt: args.dt,
        control_rate: args.control_rate,
        hold_time: args.hold,
        record_every: Some(args.sample_every),
        ..MissionConfig::default()
    };
    config.validate().map_err(as_flag)?;
    limits::positive(
        "--sample-every",
        args.sample_every,
        limits::MAX_FLIGHT_TIME,
        "s",
    )?;
    limits::positive("--max-speed", args.max_speed, limits::MAX_PLAN_RATE, "m/s")?;
    limits::positive(
        "--max-accel",
        args.max_accel,
        limits::MAX_PLAN_RATE,
        "m/s^2",
    )?;
    let start = vector(&args.from, "--from")?;
    let goal = vector(&args.to, "--to")?;
    limits::position("--from", start.into())?;
    limits::position("--to", goal.into())?;
    if start.z < 0.0 || goal.z < 0.0 {
        return Err("start and goal must be above the ground (z >= 0)".into());
    }
    limits::within(
        "--wind-speed",
        args.wind_speed,
        0.0,
        limits::MAX_WIND_SPEED,
        "m/s",
    )?;
    limits::within(
        "--wind-heading",
        args.wind_heading,
        -360.0,
        360.0,
        "degrees",
    )?;
    limits::within("--force", args.force, 0.0, limits::MAX_FORCE, "N")?;
    limits::within("--noise-percent", args.noise_percent, 0.0, 100.0, "%")?;
    let plan = StraightLine::minimum_jerk(start, goal, args.max_speed, args.max_accel);
    config.validate_flight(&vehicle, &plan).map_err(as_flag)?;
    let heading = args.wind_heading.to_radians();
    let mean_wind = Vector3::new(heading.cos(), heading.sin(), 0.0) * args.wind_speed;
    let mut disturbance: Box<dyn Disturbance> = match args.wind {
        WindMode::None => Box::new(NoWind),
        WindMode::Constant => Box::new(ConstantWind { wind: mean_wind }),
        WindMode::Dryden => Box::new(Dryden::new(mean_wind, start.z.max(0.0), args.seed)?),
        WindMode::Paper => Box::new(PaperForce::new(
            args.force,
            PaperForceProfile::default(),
            args.seed,
        )?),
    };
    let sensor_seed = args.seed.wrapping_add(0x5eed);
    let mut sensor: Box<dyn Sensor> = match args.noise {
        NoiseMode::None => Box::new(Perfect),
        NoiseMode::Paper => Box::new(PaperNoise::new(args.noise_percent, sensor_seed)?),
        NoiseMode::Mocap => Box::new(MotionCapture::lab(sensor_seed)),
    };
    let kind = args.controller;
    let mut controller = AnyController::new(kind, &vehicle)?;
    let flight = fly(
        &vehicle,
        &plan,
        &mut controller,
        &mut disturbance,
        &mut sensor,
        &config,
    )?;
    create_dir(&args.out)?;
    let m = &flight.metrics;
    outln!(
        "{} on `{}`: {:.2} m in {:.2} s planned, flew {:.2} s",
        kind.name(),
        vehicle.name,
        plan.length(),
        plan.duration,
        m.flight_time
    );
    match &flight.failure {
        Some(f) => outln!("FAILED: {f}"),
        None => outln!("no failure"),
    }
    outln!(
        "paper error {:.4} m (path {:.4} m), arrival {}, final error {:.4} m, cross-track max {:.4} m rms {:.4} m, overshoot {:.4} m, settling {}",
        m.paper_error,
        m.path_length,
        m.arrival_time.map_or("never".into(), |t| format!("{t:.2} s")),
        m.final_error,
        m.max_cross_track,
        m.rms_cross_track,
        m.overshoot,
        m.settling_time.map_or("never".into(), |t| format!("{t:.2} s")),
    );
    write_flight_csv(&args.out.join("flight.csv"), &flight)?;
    let summary = serde_json::json!({
        "vehicle": vehicle.name,
        "controller": kind.name(),
        "start": [start.x, start.y, start.z],
        "goal": [goal.x, goal.y, goal.z],
        "planned_duration": plan.duration,
        "metrics": m,
        "failure": flight.failure,
    });
    write_json(&args.out.join("summary.json"), &summary)?;
    plot_path(&args.out.join("path.svg"), &flight, &plan)?;
    plot_time_series(&args.out.join("series.svg"), &flight)?;
    let track = Track::from_flight(kind.name(), &vehicle, &flight, &plan);
    write_page(
        &args.out.join("flight.html"),
        &[track],
        &format!("quadsim fly: {} on {}", kind.name(), vehicle.name),
    )?;
    outln!(
        "wrote flight.csv, summary.json, path.svg, series.svg, flight.html in {}",
        args.out.display()
    );
    Ok(())
}
