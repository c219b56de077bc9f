//! The one way `fuzzc` writes to standard output and standard error.
//!
//! As ripgrep does, a closed pipe (`fuzzc explain | head -c 10`) is a quiet, successful end:
//! the reader has all it wanted, so the process exits 0 without a message. Any other write
//! error (a full disk: `> /dev/full`) is reported on standard error, if it can still be written,
//! and the process exits 74 (BSD `EX_IOERR`). `println!` and friends panic instead, so nothing
//! in `fuzzc` uses them.

use std::io::{self, Write};

/// Exit code for an output that cannot be written (BSD `EX_IOERR`).
pub const EXIT_IOERR: u8 = 74;

/// Which standard stream a write went to, for the message.
#[derive(Clone, Copy)]
pub enum Stream {
    /// Standard output.
    Out,
    /// Standard error.
    Err,
}

/// Ends the process after a failed write: quietly on a closed pipe, else with exit 74.
pub fn failed(stream: Stream, e: &io::Error) -> ! {
    if e.kind() == io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    let name = match stream {
        Stream::Out => "standard output",
        Stream::Err => "standard error",
    };
    // Standard error may be the stream that failed; nothing better is left to report to.
    let _ = writeln!(io::stderr(), "error: cannot write to {name}: {e}");
    std::process::exit(i32::from(EXIT_IOERR));
}

/// Handles the result of a write to `stream` (such as a rendered diagnostic).
pub fn check(stream: Stream, result: io::Result<()>) {
    if let Err(e) = result {
        failed(stream, &e);
    }
}

/// Writes formatted text to standard output.
pub fn out_fmt(args: std::fmt::Arguments<'_>) {
    check(Stream::Out, io::stdout().lock().write_fmt(args));
}

/// Writes formatted text to standard error.
pub fn err_fmt(args: std::fmt::Arguments<'_>) {
    check(Stream::Err, io::stderr().lock().write_fmt(args));
}

/// Writes bytes to standard output.
pub fn out_bytes(bytes: &[u8]) {
    check(Stream::Out, io::stdout().lock().write_all(bytes));
}

/// Flushes standard output, which is line-buffered: the last write error shows here.
pub fn flush() {
    check(Stream::Out, io::stdout().lock().flush());
}

/// `print!` without the panic.
macro_rules! out {
    ($($arg:tt)*) => { $crate::out::out_fmt(format_args!($($arg)*)) };
}

/// `println!` without the panic.
macro_rules! outln {
    () => { $crate::out::out_fmt(format_args!("\n")) };
    ($($arg:tt)*) => {{
        $crate::out::out_fmt(format_args!($($arg)*));
        $crate::out::out_fmt(format_args!("\n"));
    }};
}

/// `eprintln!` without the panic.
macro_rules! errln {
    ($($arg:tt)*) => {{
        $crate::out::err_fmt(format_args!($($arg)*));
        $crate::out::err_fmt(format_args!("\n"));
    }};
}
