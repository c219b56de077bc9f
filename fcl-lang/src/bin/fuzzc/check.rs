//! `fuzzc check`: language errors and lints in rule files, as text, JSON or SARIF.

use std::path::PathBuf;
use std::process::ExitCode;

use fcl_lang::diag::Severity;
use fcl_lang::lint::json::Unreadable;
use fcl_lang::lint::{self, FileReport, Options};

use crate::common::{read_or_reason, stderr_stream, EXIT_ERRORS, EXIT_USAGE};

/// Exit code when a lint is denied (`--deny warnings`, `--deny CODE`, `// fuzzc: deny(...)`).
const EXIT_DENIED: u8 = 1;

/// How findings are printed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// Code frames on standard error (colour only on a terminal).
    Human,
    /// One JSON document on standard output (schema: fcl-lang/docs/lint-json.md).
    Json,
    /// A SARIF 2.1.0 log on standard output, for code-scanning tools.
    Sarif,
}

/// Arguments of `fuzzc check`.
#[derive(clap::Args)]
#[command(after_help = "\
Exit status: 0 when no file has errors or denied lints, 1 when a lint is denied (by --deny or a \
`// fuzzc: deny(...)` comment), 2 when a file has language errors or cannot be read.

Allow a lint for one item with a comment on the line before it (a reason is required):
    // fuzzc: allow(FZW0101) the default 0 is the safe command there
`fuzzc explain CODE` describes every code with an example.")]
pub struct Args {
    /// The `.fz` files (`-` for standard input).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// The files' format when their extension does not say (`-`: standard input).
    #[arg(long, value_enum)]
    from: Option<crate::convert::Format>,
    /// Do not report a lint: a code (FZW0101), a name (coverage-gap), `warnings` or `notes`.
    #[arg(long, short = 'A', value_name = "CODE")]
    allow: Vec<String>,
    /// Report a lint as an error (exit 1): a code, a name, `warnings` or `notes`.
    #[arg(long, short = 'D', value_name = "CODE")]
    deny: Vec<String>,
    /// Turn on an opt-in lint (FZW0503 table-not-monotone), or undo an --allow of a code.
    #[arg(long, short = 'W', value_name = "CODE")]
    warn: Vec<String>,
    /// FZW0105's threshold: report outputs decided only by conclusions weaker than this
    /// somewhere (default 0.01; 0 turns FZW0105 off).
    #[arg(long, value_name = "X", value_parser = parse_threshold)]
    weak_below: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value = "human")]
    format: Format,
}

fn parse_threshold(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(x) if (0.0..=1.0).contains(&x) => Ok(x),
        _ => Err(format!("`{text}` is not a degree from 0 to 1")),
    }
}

/// Checks and lints every file, prints the findings, returns 0, 1 or 2.
pub fn run(args: &Args) -> ExitCode {
    let mut options = Options {
        weak_below: args.weak_below,
        ..Options::default()
    };
    for (what, add) in args
        .allow
        .iter()
        .map(|a| {
            (
                a,
                Options::allow as fn(&mut Options, &str) -> Result<(), String>,
            )
        })
        .chain(args.deny.iter().map(|d| {
            (
                d,
                Options::deny as fn(&mut Options, &str) -> Result<(), String>,
            )
        }))
        .chain(args.warn.iter().map(|w| {
            (
                w,
                Options::warn as fn(&mut Options, &str) -> Result<(), String>,
            )
        }))
    {
        if let Err(why) = add(&mut options, what) {
            errln!("error: {why}");
            return ExitCode::from(EXIT_USAGE);
        }
    }
    let mut unreadable: Vec<Unreadable> = Vec::new();
    let mut reports: Vec<FileReport> = Vec::new();
    for path in &args.files {
        match read_or_reason(path) {
            Ok(file) => {
                let file = crate::common::with_from(file, args.from);
                reports.push(lint::check_source(&file, &options))
            }
            Err(reason) => {
                errln!("error: cannot read {}: {reason}", path.display());
                unreadable.push(Unreadable {
                    path: path.display().to_string(),
                    reason,
                });
            }
        }
    }
    match args.format {
        Format::Human => print_human(&reports),
        Format::Json => outln!("{}", lint::json::to_json(&reports)),
        Format::Sarif => outln!("{}", lint::json::to_sarif(&reports, &unreadable)),
    }
    if !unreadable.is_empty() || reports.iter().any(|r| !r.errors.is_empty()) {
        ExitCode::from(EXIT_ERRORS)
    } else if reports.iter().any(|r| r.count(Severity::Error) > 0) {
        ExitCode::from(EXIT_DENIED)
    } else {
        ExitCode::SUCCESS
    }
}

fn print_human(reports: &[FileReport]) {
    let mut stderr = stderr_stream();
    for r in reports {
        if r.errors.is_empty() && r.lints.is_empty() {
            let names = controller_names(r);
            outln!("{}: ok ({names})", r.file.name);
            continue;
        }
        crate::out::check(crate::out::Stream::Err, r.emit(&mut stderr));
        crate::common::flush_stderr(&mut stderr);
        errln!("{}", r.summary_line());
    }
}

fn controller_names(r: &FileReport) -> String {
    fcl_lang::formats::read_any(&r.file)
        .map(|cs| {
            cs.iter()
                .map(|c| c.name.clone())
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default()
}
