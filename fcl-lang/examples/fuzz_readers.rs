//! The long fuzz run of issue 18: N generated inputs per reader (`.fz`, FCL, FLL), each through
//! what `fuzzc check`, `eval`, `fmt` and `convert` do on the library level (read, lint, format,
//! evaluate at random points, write every format and read it back). Counts panics, slow inputs
//! (over 30 s: a hang), non-finite outputs and written files that do not read back.
//!
//! `cargo run --release -p fcl-lang --example fuzz_readers -- [N] [SEED]` (default 100000, 1);
//! `scripts/fuzz-readers` runs it. Inputs that panic are saved to `target/fuzz-found/`.

#[path = "../tests/fuzz_support/mod.rs"]
mod fuzz_support;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

use fuzz_support::{exercise, mutate, seeds, soup, Reader, Rng};

/// An input slower than this counts as a hang.
const HANG: Duration = Duration::from_secs(30);
/// Resident memory above which the run stops, saving the input that is being read.
const MEMORY_LIMIT_KB: u64 = 4 << 20;

/// The input being exercised, for the memory watchdog.
static CURRENT: std::sync::Mutex<(String, &str)> = std::sync::Mutex::new((String::new(), ""));

fn resident_kb() -> u64 {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<u64>().ok())
        .map_or(0, |pages| pages * 4)
}

/// Stops the run once memory passes the limit (a runaway input), saving that input first.
fn watchdog(found: std::path::PathBuf) {
    std::thread::spawn(move || loop {
        std::thread::sleep(Duration::from_millis(100));
        if resident_kb() > MEMORY_LIMIT_KB {
            let (text, extension) = CURRENT.lock().map(|c| c.clone()).unwrap_or_default();
            let _ = std::fs::create_dir_all(&found);
            let path = found.join(format!("memory.{extension}"));
            let _ = std::fs::write(&path, text);
            eprintln!("memory above 4 GiB; the input is in {}", path.display());
            std::process::exit(2);
        }
    });
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    // An optional third argument (`fz`, `fcl`, `fll` or `fis`) runs that reader alone.
    let only = args.next();
    // Panics are counted, not printed one by one.
    std::panic::set_hook(Box::new(|_| {}));
    let found = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fuzz-found");
    watchdog(found.clone());
    let started = Instant::now();
    let mut failed = false;
    for reader in Reader::ALL {
        if only.as_deref().is_some_and(|o| o != reader.extension()) {
            continue;
        }
        let seeds = seeds(reader);
        let mut rng = Rng::new(seed ^ reader as u64);
        let (mut panics, mut hangs, mut non_finite, mut unreadable, mut accepted) = (0, 0, 0, 0, 0);
        let mut unreadable_imports = 0;
        let mut slowest = Duration::ZERO;
        let reader_started = Instant::now();
        for i in 0..n {
            let text = if i % 4 == 3 {
                soup(&mut rng)
            } else {
                let mut text = seeds[rng.below(seeds.len())].clone();
                for _ in 0..1 + rng.below(5) {
                    text = mutate(&text, &mut rng);
                }
                text
            };
            if let Ok(mut current) = CURRENT.lock() {
                *current = (text.clone(), reader.extension());
            }
            let mut case_rng = rng.clone();
            let t0 = Instant::now();
            let result = catch_unwind(AssertUnwindSafe(|| exercise(reader, &text, &mut case_rng)));
            let took = t0.elapsed();
            slowest = slowest.max(took);
            if took > HANG {
                hangs += 1;
            }
            match result {
                Ok(outcome) => {
                    accepted += usize::from(outcome.accepted);
                    non_finite += outcome.non_finite;
                    unreadable += outcome.unreadable_writes;
                    if outcome.unreadable_writes + outcome.unreadable_imports > 0 {
                        let _ = std::fs::create_dir_all(&found);
                        let name = format!("unreadable-{seed}-{i}.{}", reader.extension());
                        let _ = std::fs::write(found.join(name), &text);
                    }
                    unreadable_imports += outcome.unreadable_imports;
                }
                Err(_) => {
                    panics += 1;
                    let _ = std::fs::create_dir_all(&found);
                    let path = found.join(format!("{}-{i}.{}", seed, reader.extension()));
                    let _ = std::fs::write(path, &text);
                }
            }
            rng.next();
        }
        println!(
            "{:<4} inputs {n}  accepted {accepted}  panics {panics}  hangs(>30s) {hangs}  \
             non-finite outputs {non_finite}  unreadable .fz writes {unreadable}  \
             unreadable FCL/FLL/FIS writes {unreadable_imports}  slowest {:.3} s  \
             resident {} MB  time {:.1} s",
            reader.extension(),
            slowest.as_secs_f64(),
            resident_kb() / 1024,
            reader_started.elapsed().as_secs_f64()
        );
        failed |= panics + hangs + non_finite > 0;
    }
    println!("total wall time {:.1} s", started.elapsed().as_secs_f64());
    if failed {
        std::process::exit(1);
    }
}
