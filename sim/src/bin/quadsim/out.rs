//! quadsim's standard output and error, written so that nothing is lost and nothing panics.
//!
//! `println!` panics when stdout is a closed pipe (`quadsim paper | head -3`) or a full disk.
//! Here a closed pipe only silences the rest of the output: the run goes on and writes every
//! file it was asked for, then exits as it would have. Any other failure (`/dev/full`) is
//! remembered, the run goes on, and the exit is [`EXIT_IO`] with the reason on stderr.

use std::fmt;
use std::io::{ErrorKind, Write};
use std::process::ExitCode;
use std::sync::Mutex;

/// Exit code when standard output could not be written (BSD `EX_IOERR`).
pub const EXIT_IO: u8 = 74;

/// How standard output has fared so far.
enum Stdout {
    Open,
    /// The reader went away: print nothing more, fail nothing.
    Closed,
    /// A write failed for another reason; the message is reported at exit.
    Failed(String),
}

static STDOUT: Mutex<Stdout> = Mutex::new(Stdout::Open);

/// Writes to standard output (see the module doc); used by [`out!`] and [`outln!`].
pub fn stdout(args: fmt::Arguments<'_>) {
    let mut status = STDOUT.lock().unwrap_or_else(|e| e.into_inner());
    if !matches!(*status, Stdout::Open) {
        return;
    }
    let mut lock = std::io::stdout().lock();
    // Flushing at once catches the failure here, not in the exit's silent flush.
    if let Err(e) = lock.write_fmt(args).and_then(|()| lock.flush()) {
        *status = if e.kind() == ErrorKind::BrokenPipe {
            Stdout::Closed
        } else {
            Stdout::Failed(e.to_string())
        };
    }
}

/// Writes to standard error; a failure there leaves nowhere better to report it, so it is
/// dropped. Used by [`errln!`].
pub fn stderr(args: fmt::Arguments<'_>) {
    let _ = std::io::stderr().lock().write_fmt(args);
}

/// The exit code: `code`, unless standard output failed (other than by a closed pipe).
pub fn finish(code: ExitCode) -> ExitCode {
    let status = STDOUT.lock().unwrap_or_else(|e| e.into_inner());
    match &*status {
        Stdout::Failed(why) => {
            stderr(format_args!(
                "error: cannot write to standard output: {why}\n"
            ));
            ExitCode::from(EXIT_IO)
        }
        Stdout::Open | Stdout::Closed => code,
    }
}

/// `print!` through [`stdout`].
macro_rules! out {
    ($($arg:tt)*) => { $crate::out::stdout(format_args!($($arg)*)) };
}

/// `println!` through [`stdout`].
macro_rules! outln {
    () => { $crate::out::stdout(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::out::stdout(format_args!("{}\n", format_args!($($arg)*))) };
}

/// `eprintln!` through [`stderr`].
macro_rules! errln {
    ($($arg:tt)*) => { $crate::out::stderr(format_args!("{}\n", format_args!($($arg)*))) };
}
