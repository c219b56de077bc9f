//! `fuzzc plot`: SVG plots of a file's membership functions and control surfaces.

use std::path::PathBuf;
use std::process::ExitCode;

use crate::common::{load, select, EXIT_ERRORS, EXIT_USAGE};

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
        with a scale). A controller with three or more inputs gets the same surface over two of \
        them (--axes, default the first two) with the others held at reference values (--at \
        NAME=VALUE, default the middle of each range), as MATLAB's gensurf does. For each \
        controller with one input, NAME-OUTPUT-response.svg is each output over the input, at \
        10 x STEPS + 1 points.",
    after_help = "Examples:\n  \
        fuzzc plot rules/pd.fz                      writes pd.svg, pd-command-surface.svg\n  \
        fuzzc plot rules/tipper.fz -o plots/        into plots/ (created if missing)\n  \
        fuzzc plot many.fz --controller altitude --steps 100\n  \
        fuzzc plot big.fz --axes x1,x3 --at x0=0.5 --at x2=-1\n\n\
        Exit codes: 0 written, 2 the file cannot be read or has errors, or a plot cannot be \
        written, 64 bad arguments (unknown controller, an --axes or --at name that is not an \
        input, an --at on an axis)."
)]
pub struct Args {
    /// The `.fz` file.
    file: PathBuf,
    /// The file's format when its extension does not say (`-`: standard input).
    #[arg(long, value_enum)]
    from: Option<crate::convert::Format>,
    /// Plot only this controller [default: every controller in the file].
    #[arg(long, short)]
    controller: Option<String>,
    /// The directory to write the SVG files into (created if missing).
    #[arg(long = "out-dir", short = 'o', value_name = "DIR", default_value = ".")]
    out_dir: PathBuf,
    /// Grid cells per input of a control surface (each is one evaluation; at most 300, 90,000
    /// cells and an SVG of about 10 MB); a one-input response is sampled at 10 x STEPS + 1
    /// points.
    // 1000 made 10^6 evaluations per surface and a 100 MB SVG: past a minute for a sampled
    // controller.
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u32).range(2..=300))]
    steps: u32,
    /// For 3+ inputs: the two inputs of the surface, `A,B` [default: the first two].
    #[arg(long, value_name = "A,B", value_parser = parse_axes)]
    axes: Option<(String, String)>,
    /// For 3+ inputs: an input held fixed, `NAME=VALUE` [default: the middle of its range].
    #[arg(long, value_name = "NAME=VALUE", value_parser = parse_at)]
    at: Vec<(String, f64)>,
}

fn parse_axes(text: &str) -> Result<(String, String), String> {
    match text.split_once(',') {
        Some((a, b)) if !a.trim().is_empty() && !b.trim().is_empty() => {
            Ok((a.trim().to_string(), b.trim().to_string()))
        }
        _ => Err(format!("expected two input names, `A,B`, found `{text}`")),
    }
}

fn parse_at(text: &str) -> Result<(String, f64), String> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=VALUE, found `{text}`"))?;
    match value.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok((name.trim().to_string(), v)),
        _ => Err(format!("`{value}` is not a finite number")),
    }
}

/// The axes and the fixed values of a 3+ input controller's surface, or the usage error.
fn slice(args: &Args, c: &fcl_lang::Controller) -> Result<((usize, usize), Vec<f64>), String> {
    let index = |name: &str| {
        c.inputs
            .iter()
            .position(|v| v.name == name)
            .ok_or_else(|| format!("controller `{}` has no input `{name}`", c.name))
    };
    let axes = match &args.axes {
        Some((a, b)) => (index(a)?, index(b)?),
        None => (0, 1),
    };
    if axes.0 == axes.1 {
        return Err(format!("--axes names `{}` twice", c.inputs[axes.0].name));
    }
    let mut at = fcl_lang::plot::range_middles(c);
    for (name, value) in &args.at {
        let i = index(name)?;
        if i == axes.0 || i == axes.1 {
            return Err(format!(
                "`{name}` is an axis of the surface; --at fixes the other inputs"
            ));
        }
        at[i] = *value;
    }
    Ok((axes, at))
}

/// Writes the plots and lists the files written.
pub fn run(args: &Args) -> ExitCode {
    let Some(controllers) = load(&args.file, args.from) else {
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
        let sliced = if controller.inputs.len() > 2 {
            match slice(args, controller) {
                Ok(s) => Some(s),
                Err(why) => {
                    errln!("error: {why}");
                    return ExitCode::from(EXIT_USAGE);
                }
            }
        } else {
            None
        };
        let slice = sliced.as_ref().map(|(axes, at)| (*axes, at.as_slice()));
        let plots = match fcl_lang::plot::plots_sliced(controller, args.steps as usize, slice) {
            Ok(p) => p,
            Err(e) => {
                errln!("error: controller `{}`: {e}", controller.name);
                return ExitCode::from(EXIT_ERRORS);
            }
        };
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
