//! `fuzzc plot`: SVG plots of a file's membership functions and control surfaces.

use std::path::PathBuf;
use std::process::ExitCode;

use crate::common::{load, select, EXIT_ERRORS};

/// Arguments of `fuzzc plot`.
#[derive(clap::Args)]
#[command(
    about = "Write SVG plots of the membership functions and of two-input control surfaces",
    long_about = "Write SVG plots of every controller in a .fz file.\n\n\
        For each controller, NAME.svg shows each input and output in a panel of its own: every \
        term's membership function over the variable's range, labelled with its name at its \
        peak (singletons and constant Sugeno terms as sticks; linear Sugeno terms are listed). \
        For each controller with exactly two inputs, NAME-OUTPUT-surface.svg is the control \
        surface of each output: a heat map over the two input ranges, each cell evaluated at \
        its centre with the reference engine and coloured on the output's range (viridis, \
        with a scale). For each controller with one input, NAME-OUTPUT-response.svg is each \
        output over the input, at 10 x STEPS + 1 points.",
    after_help = "Examples:\n  \
        fuzzc plot rules/pd.fz                      writes pd.svg, pd-command-surface.svg\n  \
        fuzzc plot rules/tipper.fz -o plots/        into plots/ (created if missing)\n  \
        fuzzc plot many.fz --controller altitude --steps 100\n\n\
        Exit codes: 0 written, 2 the file cannot be read or has errors, or a plot cannot be \
        written, 64 bad arguments (unknown controller)."
)]
pub struct Args {
    /// The `.fz` file.
    file: PathBuf,
    /// Plot only this controller [default: every controller in the file].
    #[arg(long, short)]
    controller: Option<String>,
    /// The directory to write the SVG files into (created if missing).
    #[arg(long = "out-dir", short = 'o', value_name = "DIR", default_value = ".")]
    out_dir: PathBuf,
    /// Grid cells per input of a control surface (each is one evaluation); a one-input
    /// response is sampled at 10 x STEPS + 1 points.
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u32).range(2..=1000))]
    steps: u32,
}

/// Writes the plots and lists the files written.
pub fn run(args: &Args) -> ExitCode {
    let Some(controllers) = load(&args.file) else {
        return ExitCode::from(EXIT_ERRORS);
    };
    let chosen = match &args.controller {
        Some(name) => match select(&args.file, &controllers, Some(name)) {
            Ok(c) => vec![c],
            Err(code) => return code,
        },
        None => controllers.iter().collect(),
    };
    if let Err(e) = std::fs::create_dir_all(&args.out_dir) {
        errln!("error: cannot create {}: {e}", args.out_dir.display());
        return ExitCode::from(EXIT_ERRORS);
    }
    for controller in chosen {
        let plots = match fcl_lang::plot::plots(controller, args.steps as usize) {
            Ok(p) => p,
            Err(e) => {
                errln!("error: controller `{}`: {e}", controller.name);
                return ExitCode::from(EXIT_ERRORS);
            }
        };
        if controller.inputs.len() > 2 {
            errln!(
                "note: no control surface for `{}`: it has {} inputs (surfaces need two)",
                controller.name,
                controller.inputs.len(),
            );
        }
        for plot in plots {
            let path = args.out_dir.join(&plot.file_name);
            if let Err(e) = std::fs::write(&path, &plot.svg) {
                errln!("error: cannot write {}: {e}", path.display());
                return ExitCode::from(EXIT_ERRORS);
            }
            outln!("{}", path.display());
        }
    }
    ExitCode::SUCCESS
}
