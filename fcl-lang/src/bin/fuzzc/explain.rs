//! `fuzzc explain`: the long description of a code, or the list of every code.

use std::process::ExitCode;

use fcl_lang::lint::{explain, LintCode};
use fcl_lang::Code;

use crate::common::EXIT_USAGE;

/// Arguments of `fuzzc explain`.
#[derive(clap::Args)]
pub struct Args {
    /// A code (`FZW0101`, `FZE0105`) or a lint name (`coverage-gap`); without it, list every code.
    code: Option<String>,
}

/// Prints the description, or the list; exit 64 for an unknown code.
pub fn run(args: &Args) -> ExitCode {
    let Some(code) = &args.code else {
        outln!("Language errors (the file does not compile):");
        for c in Code::ALL {
            outln!("  {}  {}", c.as_str(), explain::error_summary(c));
        }
        outln!("\nLints (`fuzzc check`; allow with `// fuzzc: allow(CODE) reason`):");
        for c in LintCode::ALL {
            outln!(
                "  {}  {:<7}  {:<24} {}",
                c.as_str(),
                c.default_severity().as_str(),
                c.name(),
                c.summary()
            );
        }
        return ExitCode::SUCCESS;
    };
    match explain::explain(code) {
        Some(text) => {
            out!("{text}");
            ExitCode::SUCCESS
        }
        None => {
            errln!("error: `{code}` is not a code; `fuzzc explain` lists them all");
            ExitCode::from(EXIT_USAGE)
        }
    }
}
