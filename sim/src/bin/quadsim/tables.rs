//! `quadsim paper` and `quadsim study`: the paper's tables and the realistic study, with the
//! options they share.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};

use sim::control::ControllerKind;
use sim::control::{FuzzyLaws, PidLaws};
use sim::experiment::paper::{fly_paper_run, run_paper_table, PaperTable};
use sim::experiment::report::{paper_table_text, plot_paper_table, plot_study, study_text};
use sim::experiment::study::{fly_study_run, run_study, STUDY_WINDS};
use sim::experiment::surfaces::{plot_cascade_surfaces, plot_paper_surfaces};
use sim::experiment::{AnyController, ExperimentError};
use sim::mission::MissionConfig;
use sim::plot::{plot_path, plot_time_series, write_flight_csv, write_json};
use sim::view::{write_page, Track};
use sim::{limits, Vehicle};

use crate::{as_flag, create_dir, Failure};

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
    /// Worker threads (default: all cores; at most 1024). Results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Output directory for JSON summaries and SVG plots.
    #[arg(short, long, default_value = "target/quadsim")]
    out: PathBuf,
    /// Controllers to fly, comma separated, each a column: paper-fuzzy, paper-fuzzy+observer,
    /// paper-fuzzy+observer+plan, fuzzy, fuzzy-tuned, pid, pid-tuned (`all` for every one).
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
pub struct PaperArgs {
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
pub struct StudyArgs {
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
pub fn controller_kind(name: &str) -> Result<ControllerKind, String> {
    match controller_kinds(name)?.as_slice() {
        [one] => Ok(*one),
        _ => Err("name one controller, not `all`".into()),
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

/// The mission settings of `common`, checked against `vehicle` (flags named in refusals).
fn mission_config(common: &Common, vehicle: &Vehicle) -> Result<MissionConfig, Failure> {
    let config = MissionConfig {
        dt: common.dt,
        control_rate: common.control_rate,
        ..MissionConfig::default()
    };
    // The step first: a step too long for the motors also puts the control rate off its grid.
    limits::step_for(config.dt, vehicle.motor_time_constant, &vehicle.name)
        .map_err(|e| e.renamed("--dt"))?;
    config.validate().map_err(as_flag)?;
    if let Some(n) = common.threads {
        limits::within("--threads", n as f64, 1.0, MAX_THREADS as f64, "")?;
    }
    Ok(config)
}

/// With both tuned controllers flown, the figure of their surfaces side by side.
fn tuned_surfaces(kinds: &[ControllerKind], common: &Common) -> Result<(), Failure> {
    if kinds.contains(&ControllerKind::FuzzyTuned) && kinds.contains(&ControllerKind::PidTuned) {
        let svg = common.out.join("tuned-surfaces.svg");
        plot_cascade_surfaces(&svg, &FuzzyLaws::tuned(), &PidLaws::tuned())?;
        outln!(
            "wrote {} (the tuned fuzzy surfaces beside the tuned PID's laws)",
            svg.display()
        );
    }
    Ok(())
}

/// Most worker threads: far more than cores, far fewer than the system's limit.
const MAX_THREADS: usize = 1024;

/// Checks `--runs`.
fn runs(n: usize) -> Result<usize, Failure> {
    limits::within("--runs", n as f64, 1.0, limits::MAX_RUNS as f64, "")?;
    Ok(n)
}

/// Runs `job` on `threads` worker threads (rayon's default pool when not given).
pub(crate) fn in_pool<T: Send, E: Into<Failure> + Send>(
    threads: Option<usize>,
    job: impl FnOnce() -> Result<T, E> + Send,
) -> Result<T, Failure> {
    match threads {
        None => job().map_err(Into::into),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| ExperimentError::Threads(e.to_string()))?;
            pool.install(job).map_err(Into::into)
        }
    }
}

pub fn paper(args: &PaperArgs) -> Result<(), Failure> {
    runs(args.runs)?;
    let vehicle = Vehicle::paper();
    let config = mission_config(&args.common, &vehicle)?;
    create_dir(&args.common.out)?;
    let tables: &[PaperTable] = match args.which {
        Which::Wind => &[PaperTable::Wind],
        Which::Noise => &[PaperTable::Noise],
        Which::Both => &[PaperTable::Wind, PaperTable::Noise],
    };
    let kinds = controllers(&args.common)?;
    let built = AnyController::build_all(&kinds, &vehicle)?;
    outln!(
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
        outln!();
        out!("{}", paper_table_text(&result));
        let wall = t0.elapsed().as_secs_f64();
        outln!(
            "{flights} flights in {wall:.2} s ({:.0} s simulated, {:.0}x real time)",
            result.simulated_seconds,
            result.simulated_seconds / wall
        );
        let json = args.common.out.join(format!("paper-{}.json", table.name()));
        write_json(&json, &result)?;
        let svg = args.common.out.join(format!("paper-{}.svg", table.name()));
        plot_paper_table(&svg, &result)?;
        outln!("wrote {} and {}", json.display(), svg.display());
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
        outln!(
            "wrote {stem}.csv, {stem}-path.svg, {stem}-series.svg ({} of the last row, run 0) and {stem}.html ({})",
            built[0].kind().name(),
            tracks.iter().map(|t| t.name.as_str()).collect::<Vec<_>>().join(" and ")
        );
    }
    tuned_surfaces(&kinds, &args.common)?;
    if kinds.contains(&ControllerKind::PaperFuzzy) {
        let svg = args.common.out.join("paper-surfaces.svg");
        plot_paper_surfaces(&svg)?;
        outln!(
            "wrote {} (the rule bases beside their PID planes)",
            svg.display()
        );
    }
    outln!("\ntotal {:.2} s", started.elapsed().as_secs_f64());
    Ok(())
}

pub fn study(args: &StudyArgs) -> Result<(), Failure> {
    runs(args.runs)?;
    for &w in &args.winds {
        limits::within("--winds", w, 0.0, limits::MAX_WIND_SPEED, "m/s")?;
    }
    limits::within("--winds (count)", args.winds.len() as f64, 1.0, 1000.0, "")?;
    let vehicle = Vehicle::by_name(&args.vehicle)?;
    let config = mission_config(&args.common, &vehicle)?;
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
    out!("{}", study_text(&result));
    outln!(
        "{} flights in {:.2} s",
        result.rows.len() * args.runs * kinds.len(),
        t0.elapsed().as_secs_f64()
    );
    let json = args.common.out.join("study.json");
    write_json(&json, &result)?;
    let svg = args.common.out.join("study.svg");
    plot_study(&svg, &result)?;
    outln!("wrote {} and {}", json.display(), svg.display());
    tuned_surfaces(&kinds, &args.common)?;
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
    outln!(
        "wrote {stem}-{{{}}}.csv and {stem}.html (run 0 of the last wind speed)",
        names.join(",")
    );
    Ok(())
}
