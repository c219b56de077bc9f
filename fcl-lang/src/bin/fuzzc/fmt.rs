//! `fuzzc fmt`: rewrite rule files in the canonical layout, or check that they are.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fcl_lang::format::format;

use crate::common::{read, report, EXIT_ERRORS, STDIN};

/// Arguments of `fuzzc fmt`.
#[derive(clap::Args)]
#[command(
    about = "Rewrite .fz files in the canonical layout, keeping every comment (--check for CI)",
    long_about = "Rewrite .fz files in the canonical layout.\n\n\
        The layout: four spaces per level; one blank line between controllers and around a \
        controller's settings, rule blocks and tables (at most one, where the source had one, \
        between variables and inside a block); terms one per line with their `=` aligned; a \
        controller's settings on one line; one rule per line (past 100 columns it continues \
        from `then` on a second line); tables as aligned columns; comments at the ends of \
        consecutive lines aligned; numbers exactly as written. Every `//`, `/* */` and `///` \
        comment is kept: a comment inside a one-line element moves to the line above it. \
        Formatting twice changes nothing, and the formatted file means exactly the same.",
    after_help = "Examples:\n  \
        fuzzc fmt rules/*.fz                 rewrite the files in place\n  \
        fuzzc fmt --check rules/*.fz         CI: exit 1 and show a diff if any would change\n  \
        fuzzc fmt --check rules/             every .fz file under rules/\n  \
        fuzzc fmt --stdout rules/pd.fz       print the formatted text\n  \
        fuzzc fmt - < messy.fz > tidy.fz     standard input to standard output\n\n\
        Exit codes: 0 done (or already formatted), 1 --check found files to reformat, \
        2 a file cannot be read or has a syntax error."
)]
pub struct Args {
    /// The `.fz` files, or directories to search for them; `-` reads standard input and writes
    /// standard output.
    #[arg(required = true, value_name = "FILES")]
    files: Vec<PathBuf>,
    /// Change nothing: print a diff for each file that is not formatted, exit 1 if any.
    #[arg(long, conflicts_with = "stdout")]
    check: bool,
    /// Print the formatted text instead of writing the files back.
    #[arg(long)]
    stdout: bool,
}

/// Exit code of `--check` when some file is not formatted.
const EXIT_UNFORMATTED: u8 = 1;

/// Formats each file; see [`Args`] for what happens to the result.
pub fn run(args: &Args) -> ExitCode {
    let mut failed = false;
    let mut unformatted = Vec::new();
    let mut files = Vec::new();
    for path in &args.files {
        if path.is_dir() {
            if let Err(e) = fz_files_in(path, &mut files) {
                errln!("error: cannot read {}: {e}", path.display());
                failed = true;
            }
        } else {
            files.push(path.clone());
        }
    }
    for path in &files {
        let Ok(file) = read(path) else {
            failed = true;
            continue;
        };
        let formatted = match format(&file) {
            Ok(text) => text,
            Err(d) => {
                report(&file, &[d]);
                failed = true;
                continue;
            }
        };
        let to_stdout = args.stdout || path.as_os_str() == STDIN;
        if args.check {
            if formatted != file.text {
                print_diff(&file.name, &file.text, &formatted);
                unformatted.push(file.name.clone());
            }
        } else if to_stdout {
            out!("{formatted}");
        } else if formatted != file.text {
            if let Err(e) = std::fs::write(path, &formatted) {
                errln!("error: cannot write {}: {e}", path.display());
                failed = true;
            } else {
                errln!("formatted {}", path.display());
            }
        }
    }
    if !unformatted.is_empty() {
        let n = unformatted.len();
        errln!(
            "{n} file{} would be reformatted: {}",
            if n == 1 { "" } else { "s" },
            unformatted.join(", ")
        );
        errln!("help: run `fuzzc fmt` on them to apply the changes shown above");
    }
    if failed {
        ExitCode::from(EXIT_ERRORS)
    } else if !unformatted.is_empty() {
        ExitCode::from(EXIT_UNFORMATTED)
    } else {
        ExitCode::SUCCESS
    }
}

/// Every `.fz` file under `dir`, in sorted order.
fn fz_files_in(dir: &Path, found: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    entries.sort();
    for path in entries {
        if path.is_dir() {
            fz_files_in(&path, found)?;
        } else if path.extension().is_some_and(|x| x == "fz") {
            found.push(path);
        }
    }
    Ok(())
}

/// A unified diff from the file as it is to the file formatted.
fn print_diff(name: &str, old: &str, new: &str) {
    let diff = similar::TextDiff::from_lines(old, new);
    out!(
        "{}",
        diff.unified_diff()
            .context_radius(2)
            .header(name, &format!("{name} (formatted)"))
    );
}
