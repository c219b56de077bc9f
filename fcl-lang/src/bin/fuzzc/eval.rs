//! `fuzzc eval`: a controller at one input point (optionally with its trace) or over a CSV batch.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fcl_lang::{Controller, Engine};

use crate::common::{load, select, EXIT_ERRORS, EXIT_USAGE, STDIN};

/// Arguments of `fuzzc eval`.
#[derive(clap::Args)]
#[command(
    about = "Evaluate a controller at one point (--input) or over a CSV batch (--csv)",
    long_about = "Evaluate a controller with the reference engine (exact, f64).\n\n\
        With --input, at one point: prints `OUTPUT = VALUE` per output, and with --trace each \
        rule's firing strength and each output term's activation. Every input must be given \
        exactly once (else a usage error, exit 64). Inputs outside their range are clamped \
        to it.\n\n\
        With --csv, over a batch: the CSV's header names the controller's inputs, in any order \
        (every input exactly once, no other column); each row is one point, in order: an output \
        with `default = hold(v)` keeps its last value from row to row. Standard output \
        gets a CSV with the input columns as given followed by one column per output.\n\n\
        With --set, a tunable number of the file (`NUMBER in [lo, hi]`, named as in the \
        README: `e_zero_a`, `rule3_u_weight`) takes another value inside its bounds first, as a \
        tuner would give it.",
    after_help = "Examples:\n  \
        fuzzc eval rules/tipper.fz --input service=3 --input food=8\n  \
        fuzzc eval rules/tipper.fz -i service=3 -i food=8 --trace\n  \
        fuzzc eval rules/pd.fz --csv points.csv > results.csv\n  \
        printf 'rate,error\\n0.1,0.3\\n' | fuzzc eval rules/pd.fz --csv -\n  \
        fuzzc eval tuned.fz -i e=0.2 --set e_zero_a=-0.4\n\n\
        Exit codes: 0 evaluated, 2 the rule file or the CSV cannot be read or has errors \
        (missing or extra columns, a value that is not a number: the message names the row \
        and column), 64 bad arguments (unknown controller, input or tunable number, an input \
        missing or given twice, a --set value outside its bounds)."
)]
pub struct Args {
    /// The `.fz` file.
    file: PathBuf,
    /// The file's format when its extension does not say (`-`: standard input).
    #[arg(long, value_enum)]
    from: Option<crate::convert::Format>,
    /// The controller to evaluate (required when the file has several).
    #[arg(long, short)]
    controller: Option<String>,
    /// An input value, `NAME=VALUE` (repeat for each input).
    #[arg(long = "input", short, value_name = "NAME=VALUE", value_parser = parse_assignment)]
    inputs: Vec<(String, f64)>,
    /// Evaluate every row of a CSV file (`-` for standard input) and print a CSV of the results.
    #[arg(long, value_name = "IN.csv", conflicts_with_all = ["inputs", "trace"])]
    csv: Option<PathBuf>,
    /// Also print each rule's firing strength and each output term's activation.
    #[arg(long)]
    trace: bool,
    /// A tunable number's value, `NAME=VALUE`, inside its bounds (repeat for several).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_assignment)]
    set: Vec<(String, f64)>,
}

/// The controller with the `--set` values given to its tunable numbers.
fn with_set(c: &Controller, set: &[(String, f64)]) -> Result<Controller, String> {
    let mut values = c.tunable_values();
    let mut seen = vec![false; values.len()];
    for (name, value) in set {
        let Some(k) = c.tunables.iter().position(|t| t.name == *name) else {
            let names: Vec<&str> = c.tunables.iter().map(|t| t.name.as_str()).collect();
            return Err(match names.is_empty() {
                true => format!("--set {name}: `{}` has no tunable numbers", c.name),
                false => format!(
                    "--set {name}: `{}` has no tunable number `{name}`; it has {}",
                    c.name,
                    names.join(", ")
                ),
            });
        };
        if std::mem::replace(&mut seen[k], true) {
            return Err(format!("--set {name} is given twice"));
        }
        values[k] = *value;
    }
    c.with_values(&values).map_err(|e| format!("--set: {e}"))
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

/// Evaluates at one point or over a CSV batch.
pub fn run(args: &Args) -> ExitCode {
    let Some(controllers) = load(&args.file, args.from) else {
        return ExitCode::from(EXIT_ERRORS);
    };
    let controller = match select(&args.file, &controllers, args.controller.as_deref()) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let moved;
    let controller = if args.set.is_empty() {
        controller
    } else {
        match with_set(controller, &args.set) {
            Ok(c) => {
                moved = c;
                &moved
            }
            Err(message) => {
                errln!("error: {message}");
                return ExitCode::from(EXIT_USAGE);
            }
        }
    };
    match &args.csv {
        Some(path) => match batch(controller, path) {
            Ok(()) => ExitCode::SUCCESS,
            Err(message) => {
                errln!("error: {message}");
                ExitCode::from(EXIT_ERRORS)
            }
        },
        None => point(controller, args),
    }
}

/// One point: `name = value` per output, then the trace if asked.
fn point(controller: &Controller, args: &Args) -> ExitCode {
    let named: Vec<(&str, f64)> = args.inputs.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    // A repeated input is a usage error, not "the last one wins" in silence.
    for (i, (name, value)) in named.iter().enumerate() {
        if let Some((_, first)) = named[..i].iter().find(|(n, _)| n == name) {
            errln!(
                "error: input `{name}` given twice (--input {name}={first} and --input \
                 {name}={value}); give each input once"
            );
            return ExitCode::from(EXIT_USAGE);
        }
    }
    // An input left out would be NaN, and the answer the default: refuse instead.
    let missing: Vec<String> = controller
        .inputs
        .iter()
        .filter(|v| !named.iter().any(|(n, _)| *n == v.name))
        .map(|v| format!("`{}`", v.name))
        .collect();
    if !missing.is_empty() && named.iter().all(|(n, _)| controller.input(n).is_some()) {
        errln!(
            "error: input{} {} not given; `{}` needs every input: add --input NAME=VALUE for each",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            controller.name
        );
        return ExitCode::from(EXIT_USAGE);
    }
    let engine = Engine::new(controller);
    let values = match engine.eval_named(&named) {
        Ok(v) => v,
        Err(e) => {
            errln!("error: {e}");
            return ExitCode::from(EXIT_USAGE);
        }
    };
    for (o, value) in controller.outputs.iter().zip(&values) {
        outln!("{} = {value}", o.variable.name);
    }
    if args.trace {
        let mut x = vec![f64::NAN; controller.inputs.len()];
        for (n, v) in &named {
            if let Some(id) = controller.input(n) {
                x[id.index()] = *v;
            }
        }
        if let Ok(evaluation) = engine.eval_traced(&x) {
            trace(controller, &x, &evaluation);
        }
    }
    ExitCode::SUCCESS
}

/// The inputs' memberships (at the clamped value), each rule's strength, each output term's
/// activation, and which outputs fell back to their default because nothing fired.
fn trace(controller: &Controller, x: &[f64], evaluation: &fcl_lang::engine::Evaluation) {
    for (v, &value) in controller.inputs.iter().zip(x) {
        let at = value.clamp(v.range.lo, v.range.hi);
        let clamped = if at == value {
            String::new()
        } else {
            format!(" (clamped from {value})")
        };
        for t in &v.terms {
            outln!(
                "{}.{} membership {:.6} at {} = {at}{clamped}",
                v.name,
                t.name,
                t.shape.membership(at),
                v.name
            );
        }
    }
    for (i, (rule, strength)) in controller
        .rules
        .iter()
        .zip(&evaluation.rule_strengths)
        .enumerate()
    {
        let text = fcl_lang::display::rule_text(controller, rule);
        outln!("rule {:>3}  {strength:.6}  {text}", i + 1);
    }
    for (o, terms) in controller.outputs.iter().zip(&evaluation.term_activations) {
        for (t, a) in o.variable.terms.iter().zip(terms) {
            outln!("{}.{} activation {a:.6}", o.variable.name, t.name);
        }
        if terms.iter().all(|a| *a == 0.0) {
            outln!(
                "{}: no rule fired, so it is its default {}",
                o.variable.name,
                o.default
            );
        }
    }
}

/// Every row of the CSV at `path`, evaluated; the results as CSV on standard output.
fn batch(controller: &Controller, path: &Path) -> Result<(), String> {
    let name = if path.as_os_str() == STDIN {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    };
    if path.is_dir() {
        return Err(format!(
            "cannot read {name}: it is a directory; --csv takes a CSV file (or `-` for standard \
             input)"
        ));
    }
    let source: Box<dyn Read> = if path.as_os_str() == STDIN {
        Box::new(std::io::stdin().lock())
    } else {
        Box::new(std::fs::File::open(path).map_err(|e| format!("cannot read {name}: {e}"))?)
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(source);
    let header = reader
        .headers()
        .map_err(|e| format!("{name}: {}", csv_error(&e)))?
        .clone();
    if header.is_empty() {
        return Err(format!(
            "{name} is empty: its first line must be a header naming the inputs"
        ));
    }
    let columns = input_columns(controller, &header).map_err(|e| format!("{name}: {e}"))?;

    // Written only once every row is read: a bad row leaves no half-written result.
    let mut writer = csv::Writer::from_writer(Vec::new());
    let mut out_header: Vec<&str> = header.iter().collect();
    out_header.extend(controller.outputs.iter().map(|o| o.variable.name.as_str()));
    let write_failed = |e: csv::Error| format!("cannot write the results: {e}");
    writer.write_record(&out_header).map_err(write_failed)?;

    let engine = Engine::new(controller);
    // The rows are a sequence: an output with `default = hold(v)` keeps its value across them.
    let mut memory = fcl_lang::engine::Memory::new(controller);
    let mut x = vec![0.0; controller.inputs.len()];
    for record in reader.records() {
        let record = record.map_err(|e| format!("{name}: {}", csv_error(&e)))?;
        let line = record.position().map_or(0, |p| p.line());
        let row = record.position().map_or(0, |p| p.record());
        for (column, (text, input)) in record.iter().zip(&columns).enumerate() {
            x[*input] = text.parse::<f64>().map_err(|_| {
                format!(
                    "{name}: line {line} (row {row}), column {} ({}): {} is not a number",
                    column + 1,
                    quoted(&header[column]),
                    quoted(text)
                )
            })?;
        }
        let values = engine.step(&mut memory, &x).map_err(|e| e.to_string())?;
        let mut row: Vec<String> = record.iter().map(str::to_string).collect();
        row.extend(values.iter().map(f64::to_string));
        writer.write_record(&row).map_err(write_failed)?;
    }
    let table = writer
        .into_inner()
        .map_err(|e| format!("cannot write the results: {e}"))?;
    crate::out::out_bytes(&table);
    Ok(())
}

/// For each CSV column, the index of the input it names; every input exactly once.
fn input_columns(
    controller: &Controller,
    header: &csv::StringRecord,
) -> Result<Vec<usize>, String> {
    let inputs = || {
        controller
            .inputs
            .iter()
            .map(|v| format!("`{}`", v.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut columns = Vec::new();
    let mut unknown = Vec::new();
    for (k, name) in header.iter().enumerate() {
        match controller.input(name) {
            Some(id) if columns.contains(&id.index()) => {
                return Err(format!("column {} repeats input `{name}`", k + 1));
            }
            Some(id) => columns.push(id.index()),
            None => unknown.push(quoted(name)),
        }
    }
    let missing: Vec<String> = controller
        .inputs
        .iter()
        .enumerate()
        .filter(|(i, _)| !columns.contains(i))
        .map(|(_, v)| format!("`{}`", v.name))
        .collect();
    let mut problems = Vec::new();
    if !unknown.is_empty() {
        problems.push(format!(
            "unknown column{} {}",
            if unknown.len() == 1 { "" } else { "s" },
            unknown.join(", ")
        ));
    }
    if !missing.is_empty() {
        problems.push(format!(
            "missing column{} {}",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", ")
        ));
    }
    if problems.is_empty() {
        Ok(columns)
    } else {
        Err(format!(
            "{}; the header must name each input of `{}` once: {}",
            problems.join(" and "),
            controller.name,
            inputs()
        ))
    }
}

/// A CSV value for a message: in backticks, or escaped as a Rust string if it holds a line
/// break, a control character or a backtick, so that a message stays one line.
fn quoted(text: &str) -> String {
    if text.chars().any(|c| c.is_control() || c == '`') {
        format!("{text:?}")
    } else {
        format!("`{text}`")
    }
}

/// A CSV reading error in words, with its line where it has one.
fn csv_error(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths {
            pos,
            expected_len,
            len,
        } => format!(
            "line {} has {len} fields, the header has {expected_len}",
            pos.as_ref().map_or(0, |p| p.line())
        ),
        csv::ErrorKind::Utf8 { pos, .. } => format!(
            "line {} is not UTF-8 text",
            pos.as_ref().map_or(0, |p| p.line())
        ),
        _ => e.to_string(),
    }
}
