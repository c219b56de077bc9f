//! quadsim: fly the quadrotor, reproduce the paper's tables, run the realistic study, replay
//! rotor commands open loop.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, Parser, Subcommand, ValueEnum};
use nalgebra::Vector3;

use sim::control::ControllerKind;
use sim::environment::{ConstantWind, Dryden, NoWind, PaperForce, PaperForceProfile};
use sim::experiment::paper::{fly_paper_run, run_paper_table, PaperTable};
use sim::experiment::report::{paper_table_text, plot_paper_table, plot_study, study_text};
use sim::experiment::study::{fly_study_run, run_study, STUDY_WINDS};
use sim::experiment::surfaces::plot_paper_surfaces;
use sim::experiment::{AnyController, ExperimentError};
use sim::mission::{fly, MissionConfig};
use sim::path::StraightLine;
use sim::plot::{plot_path, plot_time_series, write_flight_csv, write_json};
use sim::replay::{replay_in, TRAJECTORY_HEADER};
use sim::sensor::{MotionCapture, PaperNoise, Perfect};
use sim::view::{read_track, write_page, Track};
use sim::{Disturbance, DragModel, Environment, Sensor, State, Vehicle};

#[derive(Parser)]
#[command(
    name = "quadsim",
    version,
    about = "Quadrotor simulator flown by fuzzy controllers"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Reproduce the paper's Table 1 (wind) and/or Table 2 (noise) on the `paper` vehicle.
    Paper(PaperArgs),
    /// The realistic study: Hummingbird, Dryden turbulence, motion-capture noise, fuzzy vs PID.
    Study(StudyArgs),
    /// Fly one mission with every option on the command line.
    #[command(allow_negative_numbers = true)]
    Fly(FlyArgs),
    /// Fly a CSV of rotor-speed commands open loop (t,w1,w2,w3,w4) and write the trajectory.
    Replay(ReplayArgs),
    /// Turn recorded flights (flight CSVs or rotorpy-format trajectory CSVs) into one
    /// self-contained 3-D replay page.
    View(ViewArgs),
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Which {
    /// Table 1: wind force 10-100 N.
    Wind,
    /// Table 2: sensor noise 1-10 % at 10 N.
    Noise,
    /// Both tables.
    Both,
}

#[derive(Args)]
struct Common {
    /// Experiment seed; each run's random stream is derived from (seed, table, row, run).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Output directory for JSON summaries and SVG plots.
    #[arg(short, long, default_value = "target/quadsim")]
    out: PathBuf,
    /// Controllers to fly, comma separated, each a column: paper-fuzzy, paper-fuzzy+observer,
    /// paper-fuzzy+observer+plan, fuzzy, pid (`all` for every one: the ablation).
    #[arg(long, value_delimiter = ',', value_parser = controller_kinds, default_value = "paper-fuzzy,fuzzy,pid")]
    controllers: Vec<Vec<ControllerKind>>,
    /// Leave the PID column out.
    #[arg(long)]
    no_pid: bool,
    /// Controller rate, Hz.
    #[arg(long, default_value_t = 500.0)]
    control_rate: f64,
    /// Physics step, s.
    #[arg(long, default_value_t = 0.001)]
    dt: f64,
}

#[derive(Args)]
struct PaperArgs {
    /// Which table.
    #[arg(value_enum, default_value = "both")]
    which: Which,
    /// Runs a row (the paper: 100).
    #[arg(long, default_value_t = 100)]
    runs: usize,
    #[command(flatten)]
    common: Common,
}

#[derive(Args)]
struct StudyArgs {
    /// Runs per wind speed.
    #[arg(long, default_value_t = 50)]
    runs: usize,
    /// Mean wind speeds, m/s (comma separated).
    #[arg(long, value_delimiter = ',', default_values_t = STUDY_WINDS)]
    winds: Vec<f64>,
    /// Vehicle.
    #[arg(long, default_value = "hummingbird")]
    vehicle: String,
    #[command(flatten)]
    common: Common,
}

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

/// One `--controllers` item: a controller's name, or `all`.
fn controller_kinds(name: &str) -> Result<Vec<ControllerKind>, String> {
    if name == "all" {
        return Ok(ControllerKind::ALL.to_vec());
    }
    ControllerKind::by_name(name)
        .map(|k| vec![k])
        .ok_or_else(|| {
            let known: Vec<&str> = ControllerKind::ALL.iter().map(|k| k.name()).collect();
            format!(
                "unknown controller `{name}` (known: {}, all)",
                known.join(", ")
            )
        })
}

/// The `--controller` of `fly`: one controller's name.
fn controller_kind(name: &str) -> Result<ControllerKind, String> {
    match controller_kinds(name)?.as_slice() {
        [one] => Ok(*one),
        _ => Err("name one controller, not `all`".into()),
    }
}

#[derive(Args)]
struct FlyArgs {
    /// Vehicle: hummingbird, crazyflie or paper.
    #[arg(long, default_value = "hummingbird")]
    vehicle: String,
    /// Override the vehicle's mass, kg.
    #[arg(long)]
    mass: Option<f64>,
    /// Controller: paper-fuzzy, paper-fuzzy+observer, paper-fuzzy+observer+plan, fuzzy, pid.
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

#[derive(Args)]
struct ReplayArgs {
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

#[derive(Args)]
struct ViewArgs {
    /// Flight CSVs (`quadsim fly`'s flight.csv) or trajectory CSVs (t,x,y,z,...,qw,...,w4);
    /// several share one scene, each in its own colour.
    #[arg(required = true)]
    flights: Vec<PathBuf>,
    /// Page to write. Default: the first CSV's path with the extension .html.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Vehicle drawn (arms, rotors): hummingbird, crazyflie or paper. Default: the `vehicle`
    /// of a summary.json beside the CSV (as `quadsim fly` writes), else hummingbird.
    #[arg(long)]
    vehicle: Option<String>,
    /// Names shown for the flights, comma separated. Default: each file's stem (its folder's
    /// name for a file called flight.csv).
    #[arg(long, value_delimiter = ',')]
    names: Vec<String>,
    /// Page title. Default: the flights' names.
    #[arg(long)]
    title: Option<String>,
}

/// Any error the command line reports.
type Failure = Box<dyn std::error::Error>;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Paper(args) => paper(&args),
        Command::Study(args) => study(&args),
        Command::Fly(args) => fly_one(&args),
        Command::Replay(args) => replay(&args),
        Command::View(args) => view(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// The controllers to fly, in the order given, each once.
fn controllers(common: &Common) -> Result<Vec<ControllerKind>, Failure> {
    let mut kinds: Vec<ControllerKind> = Vec::new();
    for kind in common.controllers.iter().flatten() {
        let dropped = common.no_pid && *kind == ControllerKind::Pid;
        if dropped || kinds.contains(kind) {
            continue;
        }
        kinds.push(*kind);
    }
    if kinds.is_empty() {
        return Err("no controller left to fly (--controllers without --no-pid's pid)".into());
    }
    Ok(kinds)
}

fn mission_config(common: &Common) -> Result<MissionConfig, Failure> {
    let config = MissionConfig {
        dt: common.dt,
        control_rate: common.control_rate,
        ..MissionConfig::default()
    };
    config.validate()?;
    Ok(config)
}

fn create_dir(dir: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("cannot create output directory {}: {e}", dir.display()).into())
}

fn in_pool<T: Send>(
    threads: Option<usize>,
    job: impl FnOnce() -> Result<T, ExperimentError> + Send,
) -> Result<T, Failure> {
    match threads {
        None => Ok(job()?),
        Some(0) => Err("--threads must be at least 1".into()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| ExperimentError::Threads(e.to_string()))?;
            Ok(pool.install(job)?)
        }
    }
}

fn paper(args: &PaperArgs) -> Result<(), Failure> {
    if args.runs == 0 {
        return Err("--runs must be at least 1".into());
    }
    let config = mission_config(&args.common)?;
    create_dir(&args.common.out)?;
    let tables: &[PaperTable] = match args.which {
        Which::Wind => &[PaperTable::Wind],
        Which::Noise => &[PaperTable::Noise],
        Which::Both => &[PaperTable::Wind, PaperTable::Noise],
    };
    let kinds = controllers(&args.common)?;
    let vehicle = Vehicle::paper();
    let built = AnyController::build_all(&kinds, &vehicle)?;
    println!(
        "vehicle `paper`: {:.1} kg, max thrust {:.0} N (thrust/weight {:.2}), max lateral force {:.0} N; 100 N = {:.0} % of it",
        vehicle.mass,
        vehicle.max_thrust(),
        vehicle.thrust_to_weight(),
        vehicle.max_lateral_force(),
        100.0 * 100.0 / vehicle.max_lateral_force()
    );
    let started = Instant::now();
    for &table in tables {
        let t0 = Instant::now();
        let result = in_pool(args.common.threads, || {
            run_paper_table(table, &built, args.runs, args.common.seed, &config)
        })?;
        let flights = result.rows.len() * args.runs * kinds.len();
        println!();
        print!("{}", paper_table_text(&result));
        println!("{flights} flights in {:.2} s", t0.elapsed().as_secs_f64());
        let json = args.common.out.join(format!("paper-{}.json", table.name()));
        write_json(&json, &result)?;
        let svg = args.common.out.join(format!("paper-{}.svg", table.name()));
        plot_paper_table(&svg, &result)?;
        println!("wrote {} and {}", json.display(), svg.display());
        // One flight of the hardest row, recorded, for a look at what the numbers mean.
        let recorded = MissionConfig {
            record_every: Some(0.01),
            ..config
        };
        let row = result.rows.len() - 1;
        let stem = format!("paper-{}-row{}-run0", table.name(), row + 1);
        let mut tracks = Vec::new();
        for (k, controller) in built.iter().enumerate() {
            let mut controller = controller.clone();
            let (plan, flight) =
                fly_paper_run(table, &mut controller, row, 0, args.common.seed, &recorded)?;
            if k == 0 {
                write_flight_csv(&args.common.out.join(format!("{stem}.csv")), &flight)?;
                plot_path(
                    &args.common.out.join(format!("{stem}-path.svg")),
                    &flight,
                    &plan,
                )?;
                plot_time_series(&args.common.out.join(format!("{stem}-series.svg")), &flight)?;
            }
            tracks.push(Track::from_flight(
                controller.kind().name(),
                &vehicle,
                &flight,
                &plan,
            ));
        }
        let title = format!(
            "quadsim paper: table {}, row {}, run 0 ({})",
            table.name(),
            row + 1,
            tracks
                .iter()
                .map(|t| t.name.as_str())
                .collect::<Vec<_>>()
                .join(" and ")
        );
        write_page(
            &args.common.out.join(format!("{stem}.html")),
            &tracks,
            &title,
        )?;
        println!(
            "wrote {stem}.csv, {stem}-path.svg, {stem}-series.svg ({} of the last row, run 0) and {stem}.html ({})",
            built[0].kind().name(),
            tracks.iter().map(|t| t.name.as_str()).collect::<Vec<_>>().join(" and ")
        );
    }
    if kinds.contains(&ControllerKind::PaperFuzzy) {
        let svg = args.common.out.join("paper-surfaces.svg");
        plot_paper_surfaces(&svg)?;
        println!(
            "wrote {} (the rule bases beside their PID planes)",
            svg.display()
        );
    }
    println!("\ntotal {:.2} s", started.elapsed().as_secs_f64());
    Ok(())
}

fn study(args: &StudyArgs) -> Result<(), Failure> {
    if args.runs == 0 {
        return Err("--runs must be at least 1".into());
    }
    if let Some(w) = args.winds.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
        return Err(format!("wind speeds must be finite and >= 0, got {w}").into());
    }
    let config = mission_config(&args.common)?;
    let vehicle = Vehicle::by_name(&args.vehicle)?;
    create_dir(&args.common.out)?;
    let kinds = controllers(&args.common)?;
    let built = AnyController::build_all(&kinds, &vehicle)?;
    let t0 = Instant::now();
    let result = in_pool(args.common.threads, || {
        run_study(
            &vehicle,
            &built,
            &args.winds,
            args.runs,
            args.common.seed,
            &config,
        )
    })?;
    print!("{}", study_text(&result));
    println!(
        "{} flights in {:.2} s",
        result.rows.len() * args.runs * kinds.len(),
        t0.elapsed().as_secs_f64()
    );
    let json = args.common.out.join("study.json");
    write_json(&json, &result)?;
    let svg = args.common.out.join("study.svg");
    plot_study(&svg, &result)?;
    println!("wrote {} and {}", json.display(), svg.display());
    // One mission of the windiest row, run 0, flown by each controller and recorded for a look.
    let recorded = MissionConfig {
        record_every: Some(0.01),
        ..config
    };
    let row = args.winds.len() - 1;
    let stem = format!("study-wind{}-run0", args.winds[row]);
    let mut tracks = Vec::new();
    for controller in &built {
        let mut controller = controller.clone();
        let name = controller.kind().name();
        let (plan, flight) = fly_study_run(
            &vehicle,
            &mut controller,
            &args.winds,
            row,
            0,
            args.common.seed,
            &recorded,
        )?;
        write_flight_csv(&args.common.out.join(format!("{stem}-{name}.csv")), &flight)?;
        tracks.push(Track::from_flight(name, &vehicle, &flight, &plan));
    }
    let names: Vec<&str> = tracks.iter().map(|t| t.name.as_str()).collect();
    let title = format!(
        "quadsim study: {} at {} m/s mean wind, run 0 ({})",
        vehicle.name,
        args.winds[row],
        names.join(" and ")
    );
    write_page(
        &args.common.out.join(format!("{stem}.html")),
        &tracks,
        &title,
    )?;
    println!(
        "wrote {stem}-{{{}}}.csv and {stem}.html (run 0 of the last wind speed)",
        names.join(",")
    );
    Ok(())
}

fn vector(values: &[f64], what: &str) -> Result<Vector3<f64>, Failure> {
    match values {
        [x, y, z] if values.iter().all(|v| v.is_finite()) => Ok(Vector3::new(*x, *y, *z)),
        _ => Err(format!("{what} must be three finite numbers x,y,z, got {values:?}").into()),
    }
}

fn fly_one(args: &FlyArgs) -> Result<(), Failure> {
    let mut vehicle = Vehicle::by_name(&args.vehicle)?;
    if let Some(mass) = args.mass {
        vehicle.mass = mass;
        vehicle.validate()?;
    }
    let config = MissionConfig {
        dt: args.dt,
        control_rate: args.control_rate,
        hold_time: args.hold,
        record_every: Some(args.sample_every),
        ..MissionConfig::default()
    };
    config.validate()?;
    for (name, v) in [
        ("--max-speed", args.max_speed),
        ("--max-accel", args.max_accel),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{name} must be a positive number, got {v}").into());
        }
    }
    let start = vector(&args.from, "--from")?;
    let goal = vector(&args.to, "--to")?;
    if start.z < 0.0 || goal.z < 0.0 {
        return Err("start and goal must be above the ground (z >= 0)".into());
    }
    let plan = StraightLine::minimum_jerk(start, goal, args.max_speed, args.max_accel);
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
    println!(
        "{} on `{}`: {:.2} m in {:.2} s planned, flew {:.2} s",
        kind.name(),
        vehicle.name,
        plan.length(),
        plan.duration,
        m.flight_time
    );
    match &flight.failure {
        Some(f) => println!("FAILED: {f}"),
        None => println!("no failure"),
    }
    println!(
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
    println!(
        "wrote flight.csv, summary.json, path.svg, series.svg, flight.html in {}",
        args.out.display()
    );
    Ok(())
}

/// The first data row of a trajectory CSV (header [`TRAJECTORY_HEADER`]) as a state.
fn read_initial_state(path: &Path) -> Result<State, Failure> {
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
            header.join(",")
        )
        .into());
    }
    let record = reader
        .records()
        .next()
        .ok_or_else(|| format!("{name}: no data row after the header"))?
        .map_err(|e| format!("{name}: {e}"))?;
    let mut v = [0.0; 18];
    for (i, (field, slot)) in record.iter().zip(v.iter_mut()).enumerate() {
        *slot = field
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                format!(
                    "{name}:2: column `{}` is `{field}`, not a finite number",
                    TRAJECTORY_HEADER[i]
                )
            })?;
    }
    if record.len() != 18 {
        return Err(format!("{name}:2: expected 18 columns, found {}", record.len()).into());
    }
    let q = nalgebra::Quaternion::new(v[10], v[7], v[8], v[9]);
    if q.norm() < 1e-9 {
        return Err(format!("{name}:2: the quaternion is zero").into());
    }
    Ok(State {
        position: Vector3::new(v[1], v[2], v[3]),
        velocity: Vector3::new(v[4], v[5], v[6]),
        attitude: nalgebra::UnitQuaternion::from_quaternion(q),
        body_rates: Vector3::new(v[11], v[12], v[13]),
        rotor_speeds: nalgebra::Vector4::new(v[14], v[15], v[16], v[17]),
    })
}

fn replay(args: &ReplayArgs) -> Result<(), Failure> {
    let mut vehicle = Vehicle::by_name(&args.vehicle)?;
    if args.no_aero {
        vehicle.drag = DragModel::None;
    }
    let wind = vector(&args.wind, "--wind")?;
    let commands = sim::read_command_csv(&args.commands)?;
    let Some(first) = commands.first() else {
        return Err(format!("{}: no commands", args.commands.display()).into());
    };
    let initial = match &args.initial_state {
        Some(path) => read_initial_state(path)?,
        None => {
            let mut s = State::hover_at(&vehicle, Vector3::zeros());
            s.rotor_speeds = first.1;
            s
        }
    };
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
    println!(
        "{} samples written to {}",
        trajectory.len(),
        args.output.display()
    );
    Ok(())
}

/// The name a flight CSV is shown under: its stem, or its folder's name for `flight.csv`.
fn flight_name(path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    if stem == "flight" {
        if let Some(dir) = path
            .parent()
            .and_then(Path::file_name)
            .map(|d| d.to_string_lossy().into_owned())
        {
            return dir;
        }
    }
    stem
}

/// The vehicle named in a summary.json beside `csv` (as `quadsim fly` writes), if any.
fn summary_vehicle(csv: &Path) -> Option<String> {
    let text = std::fs::read_to_string(csv.with_file_name("summary.json")).ok()?;
    let json: serde_json::Value = serde_json::from_str(&text).ok()?;
    json.get("vehicle")?.as_str().map(str::to_string)
}

fn view(args: &ViewArgs) -> Result<(), Failure> {
    if !args.names.is_empty() && args.names.len() != args.flights.len() {
        return Err(format!(
            "--names has {} names for {} flights",
            args.names.len(),
            args.flights.len()
        )
        .into());
    }
    let mut tracks = Vec::new();
    for (k, path) in args.flights.iter().enumerate() {
        let vehicle_name = match &args.vehicle {
            Some(v) => v.clone(),
            None => summary_vehicle(path).unwrap_or_else(|| "hummingbird".into()),
        };
        let vehicle = Vehicle::by_name(&vehicle_name)?;
        let name = args
            .names
            .get(k)
            .cloned()
            .unwrap_or_else(|| flight_name(path));
        tracks.push(read_track(path, &name, &vehicle)?);
    }
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| args.flights[0].with_extension("html"));
    let title = args.title.clone().unwrap_or_else(|| {
        tracks
            .iter()
            .map(|t| t.name.as_str())
            .collect::<Vec<_>>()
            .join(" vs ")
    });
    write_page(&output, &tracks, &title)?;
    let samples: usize = tracks.iter().map(Track::len).sum();
    println!(
        "{} flight{}, {samples} samples: wrote {} ({:.0} kB)",
        tracks.len(),
        if tracks.len() == 1 { "" } else { "s" },
        output.display(),
        std::fs::metadata(&output).map_or(0.0, |m| m.len() as f64 / 1e3)
    );
    Ok(())
}
