//! `fuzzc`: check and evaluate `.fz` rule files.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use codespan_reporting::term::termcolor::{ColorChoice, StandardStream};
use fcl_lang::{compile, Controller, Engine, SourceFile};

/// Check and evaluate `.fz` fuzzy rule files.
#[derive(Parser)]
#[command(name = "fuzzc", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Report every language error in the files (exit 0 if clean, 2 on errors).
    Check {
        /// The `.fz` files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Evaluate a controller at one input point and print its outputs.
    Eval {
        /// The `.fz` file.
        file: PathBuf,
        /// The controller to evaluate (required when the file has several).
        #[arg(long, short)]
        controller: Option<String>,
        /// An input value, `name=value`; inputs not given are NaN (no membership).
        #[arg(long = "input", short, value_parser = parse_assignment)]
        inputs: Vec<(String, f64)>,
        /// Also print each rule's firing strength and each output term's activation.
        #[arg(long)]
        trace: bool,
    },
}

fn parse_assignment(text: &str) -> Result<(String, f64), String> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=VALUE, found `{text}`"))?;
    let value = value
        .trim()
        .parse::<f64>()
        .map_err(|_| format!("`{value}` is not a number"))?;
    Ok((name.trim().to_string(), value))
}

/// Exit code for language errors in an input file.
const EXIT_ERRORS: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check { files } => check(&files),
        Command::Eval {
            file,
            controller,
            inputs,
            trace,
        } => eval(&file, controller.as_deref(), &inputs, trace),
    }
}

fn read(path: &PathBuf) -> Result<SourceFile, ExitCode> {
    match std::fs::read_to_string(path) {
        Ok(text) => Ok(SourceFile::new(path.display().to_string(), text)),
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", path.display());
            Err(ExitCode::from(EXIT_ERRORS))
        }
    }
}

/// Compiles a file, printing its diagnostics; `None` if it has errors.
fn load(path: &PathBuf) -> Option<Vec<Controller>> {
    let file = read(path).ok()?;
    match compile(&file) {
        Ok(controllers) => Some(controllers),
        Err(diagnostics) => {
            // Colour only on a terminal; `Auto` still honours NO_COLOR and TERM=dumb there.
            let choice = if std::io::stderr().is_terminal() {
                ColorChoice::Auto
            } else {
                ColorChoice::Never
            };
            let mut stderr = StandardStream::stderr(choice);
            for d in &diagnostics {
                // A failed write to stderr leaves nothing better to report to.
                let _ = d.emit(&file, &mut stderr);
            }
            let n = diagnostics.len();
            let _ = writeln!(
                stderr,
                "{}: {n} error{}",
                path.display(),
                if n == 1 { "" } else { "s" }
            );
            None
        }
    }
}

fn check(files: &[PathBuf]) -> ExitCode {
    let mut failed = false;
    for path in files {
        match load(path) {
            Some(controllers) => {
                let names: Vec<&str> = controllers.iter().map(|c| c.name.as_str()).collect();
                println!("{}: ok ({})", path.display(), names.join(", "));
            }
            None => failed = true,
        }
    }
    if failed {
        ExitCode::from(EXIT_ERRORS)
    } else {
        ExitCode::SUCCESS
    }
}

fn eval(path: &PathBuf, name: Option<&str>, inputs: &[(String, f64)], trace: bool) -> ExitCode {
    let usage = ExitCode::from(64);
    let Some(controllers) = load(path) else {
        return ExitCode::from(EXIT_ERRORS);
    };
    let controller = match (name, controllers.as_slice()) {
        (None, [only]) => only,
        (None, _) => {
            let names: Vec<&str> = controllers.iter().map(|c| c.name.as_str()).collect();
            eprintln!(
                "error: {} has {} controllers; choose one with --controller ({})",
                path.display(),
                names.len(),
                names.join(", ")
            );
            return usage;
        }
        (Some(n), all) => match all.iter().find(|c| c.name == n) {
            Some(c) => c,
            None => {
                eprintln!("error: {} has no controller `{n}`", path.display());
                return usage;
            }
        },
    };
    let named: Vec<(&str, f64)> = inputs.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    for v in &controller.inputs {
        if !inputs.iter().any(|(n, _)| *n == v.name) {
            eprintln!(
                "warning: input `{}` not given; it is NaN (membership 0 in every term)",
                v.name
            );
        }
    }
    let engine = Engine::new(controller);
    let values = match engine.eval_named(&named) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {e}");
            return usage;
        }
    };
    for (o, value) in controller.outputs.iter().zip(&values) {
        println!("{} = {value}", o.variable.name);
    }
    if trace {
        let mut x = vec![f64::NAN; controller.inputs.len()];
        for (n, v) in &named {
            if let Some(id) = controller.input(n) {
                x[id.index()] = *v;
            }
        }
        if let Ok(evaluation) = engine.eval_traced(&x) {
            for (i, (rule, strength)) in controller
                .rules
                .iter()
                .zip(&evaluation.rule_strengths)
                .enumerate()
            {
                let text = fcl_lang::display::rule_text(controller, rule);
                println!("rule {:>3}  {strength:.6}  {text}", i + 1);
            }
            for (o, terms) in controller.outputs.iter().zip(&evaluation.term_activations) {
                for (t, a) in o.variable.terms.iter().zip(terms) {
                    println!("{}.{} activation {a:.6}", o.variable.name, t.name);
                }
            }
        }
    }
    ExitCode::SUCCESS
}
