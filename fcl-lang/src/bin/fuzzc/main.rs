//! `fuzzc`: check, evaluate, format, plot, convert and expand `.fz` rule files.
//!
//! Each subcommand lives in its own module with its own `Args`; this file only dispatches.

#[macro_use]
mod out;

mod check;
mod common;
mod convert;
mod eval;
mod expand;
mod explain;
mod fmt;
mod plot;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Check, evaluate, format, plot, convert and expand `.fz` fuzzy rule files.
#[derive(Parser)]
#[command(
    name = "fuzzc",
    version,
    about,
    long_about = "fuzzc: the everyday tool for .fz fuzzy rule bases.\n\n\
        A .fz file holds one or more `controller NAME { ... }` blocks: inputs and outputs with \
        ranges and membership terms, operator settings, `rules { if ... then ... }` and \
        two-input `table` blocks. Subcommands that work on one controller take \
        --controller NAME when the file has several. Errors point at file:line:col with a \
        snippet and a help line; `fuzzc explain CODE` describes a code at length.",
    after_help = "Examples:\n  \
        fuzzc check rules/*.fz\n  \
        fuzzc eval rules/tipper.fz -i service=3 -i food=8 --trace\n  \
        fuzzc eval rules/pd.fz --csv points.csv > results.csv\n  \
        fuzzc fmt --check rules/*.fz\n  \
        fuzzc plot rules/pd.fz -o plots/\n  \
        fuzzc expand rules/pd.fz --f32\n\n\
        Run `fuzzc help SUBCOMMAND` (or `fuzzc SUBCOMMAND --help`) for each one's options, \
        examples and exit codes."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    // Numeric flags take negative values (`--weak-below -1` is refused for its value, not read
    // as an unknown flag `-1`).
    /// Report every language error and lint in the files (exit 0 clean, 1 denied lints, 2 errors).
    #[command(allow_negative_numbers = true)]
    Check(check::Args),
    /// Print the long description of a code (FZE0105, FZW0101, ...) with an example.
    Explain(explain::Args),
    // The help of the subcommands below is on their `Args` (about, long_about, after_help).
    Eval(eval::Args),
    Fmt(fmt::Args),
    #[command(allow_negative_numbers = true)]
    Plot(plot::Args),
    Expand(expand::Args),
    /// Convert between .fz, FCL and FLL (by extension or --from/--to); what the target cannot
    /// express is an error.
    #[command(allow_negative_numbers = true)]
    Convert(convert::Args),
}

fn main() -> ExitCode {
    // clap's own exit code for a usage error is 2, which fuzzc uses for a file with errors.
    let code = match Cli::try_parse() {
        Ok(cli) => run(cli),
        Err(e) if e.use_stderr() => {
            out::check(out::Stream::Err, e.print());
            ExitCode::from(common::EXIT_USAGE)
        }
        // --help and --version.
        Err(e) => {
            out::check(out::Stream::Out, e.print());
            ExitCode::SUCCESS
        }
    };
    out::flush();
    code
}

fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Check(args) => check::run(&args),
        Command::Explain(args) => explain::run(&args),
        Command::Eval(args) => eval::run(&args),
        Command::Fmt(args) => fmt::run(&args),
        Command::Plot(args) => plot::run(&args),
        Command::Expand(args) => expand::run(&args),
        Command::Convert(args) => convert::run(&args),
    }
}
