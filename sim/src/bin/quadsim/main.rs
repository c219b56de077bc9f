//! quadsim: fly the quadrotor, reproduce the paper's tables, run the realistic study, replay
//! rotor commands open loop.
//!
//! Each subcommand lives in its own module with its own arguments; this file only dispatches.

// First, so that its macros are in scope in every module after it.
#[macro_use]
mod out;
mod fly;
mod replay;
mod tables;
mod tune;
mod view;

use std::path::Path;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use sim::mission::MissionError;

#[derive(Parser)]
#[command(
    name = "quadsim",
    version,
    about = "Quadrotor simulator flown by fuzzy controllers",
    after_help = "Exit codes: 0 done; 2 the run was refused or failed (a bad value, an unreadable file, a flight that could not be written); 64 a bad command line; 74 standard output could not be written.",
    subcommand_required = true
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Reproduce the paper's Table 1 (wind) and/or Table 2 (noise) on the `paper` vehicle.
    // `--dt -1` is a value to refuse with its limit, not an unknown flag.
    #[command(allow_negative_numbers = true)]
    Paper(tables::PaperArgs),
    /// The realistic study: Hummingbird, Dryden turbulence, motion-capture noise, fuzzy vs PID.
    // `--dt -1` is a value to refuse with its limit, not an unknown flag.
    #[command(allow_negative_numbers = true)]
    Study(tables::StudyArgs),
    /// Fly one mission with every option on the command line.
    // `--dt -1` is a value to refuse with its limit, not an unknown flag.
    #[command(allow_negative_numbers = true)]
    Fly(fly::FlyArgs),
    /// Fly a CSV of rotor-speed commands open loop (t,w1,w2,w3,w4) and write the trajectory.
    // `--dt -1` is a value to refuse with its limit, not an unknown flag.
    #[command(allow_negative_numbers = true)]
    Replay(replay::ReplayArgs),
    /// Tune a rule file's numbers (or the PID's gains) in closed loop and write the tuned file.
    #[command(allow_negative_numbers = true)]
    Tune(tune::TuneArgs),
    /// Turn recorded flights (flight CSVs or rotorpy-format trajectory CSVs) into one
    /// self-contained 3-D replay page.
    View(view::ViewArgs),
}

/// Any error the command line reports.
type Failure = Box<dyn std::error::Error>;

/// Exit code for a run refused or failed.
const EXIT_FAILED: u8 = 2;
/// Exit code for a bad command line (BSD `EX_USAGE`).
const EXIT_USAGE: u8 = 64;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout, usage errors to stderr, coloured on a terminal;
            // a failed write there has nowhere better to go.
            let _ = e.print();
            let code = if e.use_stderr() { EXIT_USAGE } else { 0 };
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Paper(args) => tables::paper(&args),
        Command::Study(args) => tables::study(&args),
        Command::Fly(args) => fly::run(&args),
        Command::Replay(args) => replay::run(&args),
        Command::Tune(args) => tune::run(&args),
        Command::View(args) => view::run(&args),
    };
    let code = match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            errln!("error: {e}");
            ExitCode::from(EXIT_FAILED)
        }
    };
    out::finish(code)
}

/// The command-line flag of each mission setting, for refusals in the user's terms.
const FLAGS: [(&str, &str); 7] = [
    ("dt", "--dt"),
    ("control_rate", "--control-rate"),
    ("hold_time", "--hold"),
    ("record_every", "--sample-every"),
    (
        "flight_time",
        "the flight (its planned duration plus --hold)",
    ),
    ("start", "--from"),
    ("goal", "--to"),
];

/// A refusal named by its flag.
fn as_flag(e: impl Into<MissionError>) -> Failure {
    match e.into() {
        MissionError::Setting(o) => {
            let flag = FLAGS
                .iter()
                .find(|(setting, _)| *setting == o.name)
                .map_or(o.name, |(_, flag)| *flag);
            o.renamed(flag).into()
        }
        other => other.into(),
    }
}

/// Creates an output directory and its parents.
fn create_dir(dir: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("cannot create output directory {}: {e}", dir.display()).into())
}
