//! What every subcommand shares: reading and compiling files, choosing a controller, exit codes.

use std::io::{IsTerminal, Read};
use std::path::Path;
use std::process::ExitCode;

use codespan_reporting::term::termcolor::{BufferedStandardStream, ColorChoice};
use fcl_lang::{Controller, Diagnostic, SourceFile};

/// Exit code for language errors in an input file, or a file that cannot be read.
pub const EXIT_ERRORS: u8 = 2;
/// Exit code for a bad command line (BSD `EX_USAGE`).
pub const EXIT_USAGE: u8 = 64;

/// The path that stands for standard input.
pub const STDIN: &str = "-";

/// Colour only on a terminal; `Auto` still honours NO_COLOR and TERM=dumb there.
///
/// Buffered: a diagnostic is dozens of small writes, and 10^5 of them unbuffered cost a minute
/// of system time. Flush it ([`flush_stderr`]) before writing to stderr any other way.
pub fn stderr_stream() -> BufferedStandardStream {
    let choice = if std::io::stderr().is_terminal() {
        ColorChoice::Auto
    } else {
        ColorChoice::Never
    };
    BufferedStandardStream::stderr(choice)
}

/// Flushes a stream from [`stderr_stream`], ending the process as [`crate::out`] does on error.
pub fn flush_stderr(stream: &mut BufferedStandardStream) {
    crate::out::check(crate::out::Stream::Err, std::io::Write::flush(stream));
}

/// Reads a file (or standard input for `-`) as UTF-8 text, printing the reason on failure.
pub fn read(path: &Path) -> Result<SourceFile, ExitCode> {
    read_or_reason(path).map_err(|why| {
        errln!("error: cannot read {}: {why}", path.display());
        ExitCode::from(EXIT_ERRORS)
    })
}

/// Reads a file (or standard input for `-`) as UTF-8 text, or says why it cannot.
pub fn read_or_reason(path: &Path) -> Result<SourceFile, String> {
    let fail = |why: String| why;
    if path.is_dir() {
        return Err(fail("it is a directory, not a rule file".to_string()));
    }
    let bytes = if path.as_os_str() == STDIN {
        let mut bytes = Vec::new();
        std::io::stdin()
            .read_to_end(&mut bytes)
            .map_err(|e| fail(e.to_string()))?;
        bytes
    } else {
        std::fs::read(path).map_err(|e| fail(e.to_string()))?
    };
    let name = if path.as_os_str() == STDIN {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    };
    match String::from_utf8(bytes) {
        Ok(text) => Ok(SourceFile::new(name, text)),
        Err(e) => {
            let bad = e.utf8_error().valid_up_to();
            let before = &e.as_bytes()[..bad];
            let line = before.iter().filter(|b| **b == b'\n').count() + 1;
            let column = bad
                - before
                    .iter()
                    .rposition(|b| *b == b'\n')
                    .map_or(0, |i| i + 1)
                + 1;
            Err(fail(format!(
                "not UTF-8 text (invalid byte 0x{:02x} at line {line}, byte {column}); \
                 rule files are UTF-8",
                e.as_bytes()[bad]
            )))
        }
    }
}

/// Prints diagnostics of one file to stderr, then `FILE: N errors`.
pub fn report(file: &SourceFile, diagnostics: &[Diagnostic]) {
    let mut stderr = stderr_stream();
    for d in diagnostics {
        crate::out::check(crate::out::Stream::Err, d.emit(file, &mut stderr));
    }
    flush_stderr(&mut stderr);
    let n = diagnostics.len();
    errln!("{}: {n} error{}", file.name, if n == 1 { "" } else { "s" });
}

/// The file read in the format `--from` names, else the one its extension says.
pub fn with_from(file: SourceFile, from: Option<crate::convert::Format>) -> SourceFile {
    match from {
        Some(f) => file.with_format(f.into()),
        None => file,
    }
}

/// Compiles a file (`.fz`, or FCL, FLL and `.fis` by extension or `--from`), printing its
/// diagnostics; `None` if it cannot be read or has errors.
pub fn load(path: &Path, from: Option<crate::convert::Format>) -> Option<Vec<Controller>> {
    let file = with_from(read(path).ok()?, from);
    match fcl_lang::formats::read_any(&file) {
        Ok(controllers) => Some(controllers),
        Err(diagnostics) => {
            report(&file, &diagnostics);
            None
        }
    }
}

/// The controller named `name`, or the file's only one; prints why not and gives the exit code.
pub fn select<'c>(
    path: &Path,
    controllers: &'c [Controller],
    name: Option<&str>,
) -> Result<&'c Controller, ExitCode> {
    let usage = ExitCode::from(EXIT_USAGE);
    let names = || {
        controllers
            .iter()
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    match (name, controllers) {
        (None, [only]) => Ok(only),
        (None, _) => {
            errln!(
                "error: {} has {} controllers; choose one with --controller ({})",
                path.display(),
                controllers.len(),
                names()
            );
            Err(usage)
        }
        (Some(n), all) => all.iter().find(|c| c.name == n).ok_or_else(|| {
            errln!(
                "error: {} has no controller `{n}` (it has: {})",
                path.display(),
                names()
            );
            usage
        }),
    }
}
