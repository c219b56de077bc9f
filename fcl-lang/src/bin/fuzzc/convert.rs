//! `fuzzc convert`: between `.fz`, FCL, FLL and `.fis`, never changing a meaning silently.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fcl_lang::formats::{fcl, fis, fll, fz, Note};
use fcl_lang::{compile, Controller, SourceFile, Span};

use crate::common::{read, report, select, stderr_stream, EXIT_ERRORS, EXIT_USAGE};

/// A rule-base format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Our language.
    Fz,
    /// IEC 61131-7 Fuzzy Control Language.
    Fcl,
    /// fuzzylite's FuzzyLite Language.
    Fll,
    /// MATLAB's and Octave's fuzzy inference system.
    Fis,
}

impl From<Format> for fcl_lang::formats::Format {
    fn from(f: Format) -> Self {
        match f {
            Format::Fz => fcl_lang::formats::Format::Fz,
            Format::Fcl => fcl_lang::formats::Format::Fcl,
            Format::Fll => fcl_lang::formats::Format::Fll,
            Format::Fis => fcl_lang::formats::Format::Fis,
        }
    }
}

/// The FCL dialects `fuzzc convert` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Dialect {
    /// IEC 61131-7: point lists and singletons.
    Iec,
    /// jFuzzyLogic's shape functions and operators.
    Jfuzzylogic,
    /// fuzzylite's FCL exporter.
    Fuzzylite,
}

/// Arguments of `fuzzc convert`.
#[derive(clap::Args)]
pub struct Args {
    /// The file to convert (`-`: standard input, with --from).
    input: PathBuf,
    /// Where to write (omitted or `-`: standard output).
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// The input's format (default: from its extension).
    #[arg(long, value_enum)]
    from: Option<Format>,
    /// The output's format (default: from its extension).
    #[arg(long, value_enum)]
    to: Option<Format>,
    /// The controller to write when the input has several and the target holds one (FLL, `.fis`).
    #[arg(long, short)]
    controller: Option<String>,
    /// The FCL dialect to write.
    #[arg(long, value_enum, default_value = "iec")]
    dialect: Dialect,
    /// Sample outputs that ours integrates exactly at N midpoints (FLL has no exact integration).
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    resolution: Option<u32>,
}

fn format_of(path: &Path, flag: Option<Format>, role: &str) -> Result<Format, ExitCode> {
    if let Some(f) = flag {
        return Ok(f);
    }
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("fz") => Ok(Format::Fz),
        Some("fcl") => Ok(Format::Fcl),
        Some("fll") => Ok(Format::Fll),
        Some("fis") => Ok(Format::Fis),
        _ => {
            errln!(
                "error: cannot tell the format of {} from its extension; name it with --{role} fz|fcl|fll|fis",
                path.display()
            );
            Err(ExitCode::from(EXIT_USAGE))
        }
    }
}

/// Reads, converts and writes; exit 2 for errors in the input or what the target cannot hold.
pub fn run(args: &Args) -> ExitCode {
    match convert(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(code) => code,
    }
}

fn convert(args: &Args) -> Result<(), ExitCode> {
    let from = format_of(&args.input, args.from, "from")?;
    let stdout = Path::new("-");
    let target = args.output.as_deref().unwrap_or(stdout);
    let to = if target == stdout && args.to.is_none() {
        errln!("error: writing to standard output needs --to fz|fcl|fll|fis");
        return Err(ExitCode::from(EXIT_USAGE));
    } else {
        format_of(target, args.to, "to")?
    };
    let file = read(&args.input)?;
    let (controllers, notes) = import(&file, from)?;
    // A --controller the file does not have is a usage error, said alone: the notes on what
    // the import read come after it is known which controller is converted.
    if args.controller.is_some() {
        select(&args.input, &controllers, args.controller.as_deref())?;
    }
    let mut stderr = stderr_stream();
    for note in &notes {
        crate::out::check(
            crate::out::Stream::Err,
            note.rendered().emit(&file, &mut stderr),
        );
    }
    crate::common::flush_stderr(&mut stderr);
    let text = match to {
        Format::Fz => fz::write_all(&controllers),
        Format::Fll => {
            let c = select(&args.input, &controllers, args.controller.as_deref())?;
            let options = fll::WriteOptions {
                resolution: args.resolution,
            };
            fll::write_with(c, options)
                .map_err(|e| export_error(&file, "FLL", &e.message, e.span))?
        }
        Format::Fis => {
            let c = select(&args.input, &controllers, args.controller.as_deref())?;
            fis::write(c).map_err(|e| export_error(&file, ".fis", &e.message, e.span))?
        }
        Format::Fcl => {
            let dialect = match args.dialect {
                Dialect::Iec => fcl::Dialect::Iec,
                Dialect::Jfuzzylogic => fcl::Dialect::JFuzzyLogic,
                Dialect::Fuzzylite => fcl::Dialect::Fuzzylite,
            };
            let chosen: Vec<&Controller> = match &args.controller {
                Some(_) => vec![select(
                    &args.input,
                    &controllers,
                    args.controller.as_deref(),
                )?],
                None => controllers.iter().collect(),
            };
            let mut text = String::new();
            for c in chosen {
                let block = fcl::write_dialect(c, dialect)
                    .map_err(|e| export_error(&file, "FCL", &e.to_string(), None))?;
                text.push_str(&block);
            }
            text
        }
    };
    if to != Format::Fz {
        // The other formats have no syntax for tuning bounds: the numbers stand as written.
        for c in controllers.iter().filter(|c| !c.tunables.is_empty()) {
            errln!(
                "note: `{}` has {} tunable number{}; {} has no tuning bounds, so their `in [lo, hi]` are not written",
                c.name,
                c.tunables.len(),
                if c.tunables.len() == 1 { "" } else { "s" },
                match to {
                    Format::Fcl => "FCL",
                    Format::Fll => "FLL",
                    _ => ".fis",
                }
            );
        }
    }
    if target == stdout {
        out!("{text}");
    } else if let Err(e) = std::fs::write(target, text) {
        errln!("error: cannot write {}: {e}", target.display());
        return Err(ExitCode::from(EXIT_ERRORS));
    }
    Ok(())
}

/// The file's controllers and, for an imported format, the notes on how it was read.
fn import(file: &SourceFile, from: Format) -> Result<(Vec<Controller>, Vec<Note>), ExitCode> {
    let result = match from {
        Format::Fz => compile(file).map(|controllers| (controllers, Vec::new())),
        Format::Fll | Format::Fis | Format::Fcl => match from {
            Format::Fll => fll::read_with_notes(file),
            Format::Fcl => fcl::read_with_notes(file),
            _ => fis::read_with_notes(file),
        }
        .map(|import| (import.controllers, import.notes)),
    };
    result.map_err(|diagnostics| {
        report(file, &diagnostics);
        ExitCode::from(EXIT_ERRORS)
    })
}

fn location(file: &SourceFile, span: Span) -> String {
    let (line, col) = file.line_col(span.start);
    format!("{}:{line}:{col}", file.name)
}

fn export_error(file: &SourceFile, format: &str, message: &str, span: Option<Span>) -> ExitCode {
    match span {
        Some(span) => errln!(
            "error: cannot write {format}: {message}\n  --> {}",
            location(file, span)
        ),
        None => errln!("error: cannot write {format}: {message}"),
    }
    ExitCode::from(EXIT_ERRORS)
}
