//! The `.fz` fuzzy rule language: grammar, IR, diagnostics and the reference engine.
//!
//! The pipeline, in the order it runs:
//!
//! ```
//! # use fcl_lang::*;
//! let file = SourceFile::new("tipper.fz", include_str!("../../rules/tipper.fz"));
//! let syntax = parse::parse(&file).map_err(|d| vec![d]).unwrap();   // text -> syntax tree
//! let (controllers, mut errors) = lower::lower(&syntax);             // names -> ids
//! errors.extend(check::check(&controllers));                          // values
//! assert!(errors.is_empty());
//! let tipper = Engine::new(&controllers[0]);                           // evaluate
//! let tip = tipper.eval(&[6.5, 9.8]).unwrap()[0];
//! assert!(tip > 15.0 && tip < 25.0);
//! ```
//!
//! [`compile`] runs the first three steps and returns the controllers or every error found.
#![warn(missing_docs)]

pub mod ast;
pub mod check;
#[cfg(feature = "codegen")]
pub mod codegen;
pub mod diag;
pub mod display;
pub mod engine;
mod excerpt;
pub mod format;
pub mod formats;
pub mod formula;
pub mod ir;
pub mod limits;
pub mod lint;
pub mod lower;
pub mod membership;
pub mod operators;
pub mod parse;
#[cfg(feature = "plot")]
pub mod plot;
pub mod span;
pub mod tune;

pub use diag::{Code, Diagnostic};
pub use engine::{Engine, EngineError, Evaluation};
pub use ir::Controller;
pub use span::{SourceFile, Span};

/// Parses, lowers and checks a file: its controllers, or every error found (sorted by position).
pub fn compile(file: &SourceFile) -> Result<Vec<Controller>, Vec<Diagnostic>> {
    let syntax = parse::parse(file).map_err(|d| vec![d])?;
    let (controllers, mut errors) = lower::lower(&syntax);
    errors.extend(check::check(&controllers));
    if errors.is_empty() {
        Ok(controllers)
    } else {
        errors.sort_by_key(|d| (d.span.start, d.code));
        Err(errors)
    }
}
