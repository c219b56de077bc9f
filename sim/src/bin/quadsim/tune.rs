//! `quadsim tune`: moves a rule file's tunable numbers (or the PID's gains) on the simulator
//! and writes the tuned file, its JSON report and the SVG of its best score.
//!
//! The simulator flies the surfaces compiled into it (`rules/quad_position.fz`,
//! `rules/quad_attitude.fz`) with run-time numbers, so a file is tunable when its controllers
//! are laid out as those (any numbers, any bounds, any docs); `cargo run` flies the tuned file
//! once it replaces (or is compiled beside) the hand-written one.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use clap::Args;
use fcl_lang::ir::Tunable;
use fcl_lang::{Controller, SourceFile};
use indicatif::{ProgressBar, ProgressStyle};

use sim::control::pid::TunedGains;
use sim::control::{FuzzyLaws, PidLaws};
use sim::experiment::surfaces::plot_cascade_surfaces;
use sim::limits;
use sim::tune::held_out::{held_out, HeldOutPart};
use sim::tune::objective::FAILURE_COST;
use sim::tune::subject::{set_surface_values, surface_values};
use sim::tune::{
    tune, Candidate, Evaluator, Objective, Outcome, Subject, SurfaceId, TuneSettings, TunedSurface,
};

use crate::tables::in_pool;
use crate::Failure;

/// The rule files compiled into the simulator, as they were when it was built.
const COMPILED: [(&str, &str); 2] = [
    (
        "rules/quad_position.fz",
        include_str!("../../../../rules/quad_position.fz"),
    ),
    (
        "rules/quad_attitude.fz",
        include_str!("../../../../rules/quad_attitude.fz"),
    ),
];

#[derive(Args)]
pub struct TuneArgs {
    /// Rule files to tune: the cascade's (`rules/quad_position.fz`, `rules/quad_attitude.fz`)
    /// or files laid out as they are, with any numbers and bounds.
    files: Vec<PathBuf>,
    /// Tune only this controller of the files (lateral, vertical, tilt, yaw; repeat for more);
    /// the others fly at their files' numbers. Default: every one the files hold.
    #[arg(long = "controller", value_name = "NAME")]
    controllers: Vec<String>,
    /// Tune the PID baseline's gains and output limits instead (no FILE; `-o` names the JSON
    /// file of gains).
    #[arg(long)]
    pid: bool,
    /// What to minimise: paper-wind, paper-noise, study, or mix (all three, each relative to
    /// where the run started).
    #[arg(long)]
    objective: String,
    /// Candidate evaluations, the start's included (each flies every training mission).
    #[arg(long, default_value_t = 1000)]
    budget: usize,
    /// Seed of the optimiser and of the training missions.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output file, one per FILE in their order (with --pid: one JSON file).
    #[arg(short = 'o', long = "output", value_name = "OUT", required = true)]
    outputs: Vec<PathBuf>,
    /// Training missions a table row.
    #[arg(long, default_value_t = 4)]
    runs: usize,
    /// Held-out missions a table row, flown after tuning by the tables' own protocol.
    #[arg(long, default_value_t = 20)]
    held_out_runs: usize,
    /// Experiment seed of the held-out tables (`quadsim paper --seed`); training missions
    /// never coincide with them, whatever the seeds.
    #[arg(long, default_value_t = 1)]
    held_out_seed: u64,
    /// Candidates a generation (default: CMA-ES's 4 + 3 ln n, at least 10).
    #[arg(long)]
    population: Option<usize>,
    /// Initial step size, in bound widths.
    #[arg(long, default_value_t = 0.15)]
    step: f64,
    /// Significant digits of the tuned numbers (0: every digit); they are scored as rounded.
    #[arg(long, default_value_t = 4)]
    digits: u32,
    /// Worker threads (default: all cores). The tuned file does not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Directory of the JSON report and the SVG of the best score.
    #[arg(long, default_value = "target/quadsim/tune")]
    report_dir: PathBuf,
}

/// Set by Ctrl-C: the run stops after the current generation and keeps its best so far.
static STOP: AtomicBool = AtomicBool::new(false);

/// One file being tuned: its text, its controllers and where its output goes.
struct Input {
    path: PathBuf,
    file: SourceFile,
    controllers: Vec<Controller>,
    output: PathBuf,
}

pub fn run(args: &TuneArgs) -> Result<(), Failure> {
    let objective = Objective::by_name(&args.objective).ok_or_else(|| {
        format!(
            "unknown objective `{}` (known: {})",
            args.objective,
            Objective::NAMES.join(", ")
        )
    })?;
    if args.budget == 0 {
        return Err("--budget 0: a run needs at least the start and one generation".into());
    }
    limits::within("--runs", args.runs as f64, 1.0, 10_000.0, "")?;
    limits::within(
        "--held-out-runs",
        args.held_out_runs as f64,
        0.0,
        100_000.0,
        "",
    )?;
    limits::within("--step", args.step, 1e-6, 1.0, "")?;
    limits::within("--digits", args.digits as f64, 0.0, 17.0, "")?;
    if let Some(p) = args.population {
        limits::within("--population", p as f64, 4.0, 100_000.0, "")?;
    }
    if let Some(n) = args.threads {
        limits::within("--threads", n as f64, 1.0, 1024.0, "")?;
    }
    let (subject, inputs) = if args.pid {
        if !args.files.is_empty() || !args.controllers.is_empty() {
            return Err("--pid tunes the PID's gains: give no FILE and no --controller".into());
        }
        if args.outputs.len() != 1 {
            return Err("--pid writes one file of gains: give one -o".into());
        }
        let base = PidLaws::default();
        (Subject::Pid { base }, Vec::new())
    } else {
        fuzzy_subject(args)?
    };
    let settings = TuneSettings {
        budget: args.budget,
        seed: args.seed,
        population: args.population,
        step: args.step,
        digits: (args.digits > 0).then_some(args.digits),
    };
    let population = settings.population_for(subject.space().len());
    if args.budget < population + 1 {
        return Err(format!(
            "--budget {}: the start and one generation of {population} need at least {}",
            args.budget,
            population + 1
        )
        .into());
    }
    for out in &args.outputs {
        check_writable(out)?;
    }
    crate::create_dir(&args.report_dir)?;
    check_writable(&args.report_dir.join(report_name(&args.outputs[0], "json")))?;

    let mut evaluator = in_pool(args.threads, || {
        Evaluator::training(&objective, args.runs, args.seed)
    })?;
    let space = subject.space();
    let flights_each = evaluator.flights();
    // Ctrl-C stops the run after its current generation; a second one ends the process at once.
    // In place before the run says what it tunes, so that a Ctrl-C after that line is handled.
    let _ = ctrlc::set_handler(|| {
        if STOP.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    outln!(
        "tuning {} numbers ({}) on {} ({} training flights a candidate), budget {} evaluations, population {population}",
        space.len(),
        space
            .dimensions
            .iter()
            .map(|d| d.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        args.objective,
        flights_each,
        args.budget
    );
    let bar = ProgressBar::new(args.budget as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30} {pos}/{len} evaluations, best {msg}, {elapsed} elapsed, ETA {eta}",
        )
        .expect("a valid template"),
    );
    bar.enable_steady_tick(Duration::from_millis(500));
    let started = Instant::now();
    // Off a terminal the bar is hidden: a line at every tenth of the budget instead.
    let terminal = std::io::stderr().is_terminal();
    let tenths = AtomicUsize::new(0);
    let outcome = in_pool(args.threads, || {
        tune(&subject, &mut evaluator, &settings, &STOP, &|p| {
            bar.set_length(p.budget as u64);
            bar.set_position(p.evaluations as u64);
            bar.set_message(format!("{:.6}", p.best));
            let tenth = 10 * p.evaluations / p.budget.max(1);
            if !terminal && tenths.fetch_max(tenth, Ordering::Relaxed) < tenth {
                errln!(
                    "{}/{} evaluations, best {:.6}, {:.0} s",
                    p.evaluations,
                    p.budget,
                    p.best,
                    started.elapsed().as_secs_f64()
                );
            }
        })
    })?;
    bar.finish_and_clear();
    let tuning_time = started.elapsed().as_secs_f64();
    let flights = outcome.evaluations * flights_each;
    if outcome.interrupted {
        errln!(
            "interrupted: keeping the best of {} evaluations",
            outcome.evaluations
        );
    }
    outln!(
        "training score {:.6} -> {:.6} after {} evaluations ({flights} flights in {tuning_time:.1} s, {:.0} flights/s; stopped: {})",
        outcome.start_score.total,
        outcome.best_score.total,
        outcome.evaluations,
        flights as f64 / tuning_time,
        outcome.termination.join(", ")
    );
    for d in space.dimensions.iter().zip(&outcome.best) {
        outln!(
            "  {:<22} {:>10} -> {}",
            d.0.name,
            number(d.0.start),
            number(*d.1)
        );
    }
    let best = subject.candidate(&outcome.best);
    let start = subject.candidate(&space.start());
    let held = if args.held_out_runs > 0 {
        let parts = in_pool(args.threads, || {
            held_out(
                &objective,
                &[start, best],
                args.held_out_runs,
                args.held_out_seed,
            )
        })?;
        for p in &parts {
            outln!(
                "held out, {} ({} a row, seed {}): {} {:.6} -> {:.6}; missed flights {} -> {}",
                p.part.name(),
                p.runs,
                p.seed,
                p.part.metric_name(),
                p.mean[0],
                p.mean[1],
                p.misses[0],
                p.misses[1]
            );
        }
        parts
    } else {
        Vec::new()
    };
    let record = Record {
        args,
        outcome: &outcome,
        flights_each,
        held: &held,
    };
    match (&best, inputs.is_empty()) {
        (Candidate::Pid(gains), true) => {
            let text = serde_json::to_string_pretty(&TunedGains {
                tuning: record.lines(),
                gains: *gains,
            })?;
            write_atomically(&args.outputs[0], &(text + "\n"))?;
        }
        (Candidate::Fuzzy(laws), false) => {
            for input in &inputs {
                let text = tuned_text(input, laws, &subject, &record)?;
                write_atomically(&input.output, &text)?;
            }
        }
        _ => unreachable!("the subject's candidates are its own kind"),
    }
    for out in &args.outputs {
        outln!("wrote {}", out.display());
    }
    let report = Report {
        objective: &objective,
        settings: &settings,
        space: &space,
        training_runs: args.runs,
        flights_each,
        flights,
        tuning_seconds: tuning_time,
        outcome: &outcome,
        held_out: &held,
    };
    let json = args.report_dir.join(report_name(&args.outputs[0], "json"));
    sim::plot::write_json(&json, &report)?;
    let svg = args.report_dir.join(report_name(&args.outputs[0], "svg"));
    plot_history(&svg, &outcome, &args.objective)?;
    // The tuned laws beside the shipped tuned laws of the other kind.
    let surfaces = args
        .report_dir
        .join(report_name(&args.outputs[0], "surfaces.svg"));
    let (fuzzy, pid) = match best {
        Candidate::Fuzzy(laws) => (laws, PidLaws::tuned()),
        Candidate::Pid(gains) => (FuzzyLaws::tuned(), gains),
    };
    plot_cascade_surfaces(&surfaces, &fuzzy, &pid)?;
    outln!(
        "wrote {}, {} and {} (the fuzzy surfaces beside the PID laws, {})",
        json.display(),
        svg.display(),
        surfaces.display(),
        if args.pid {
            "the shipped fuzzy-tuned ones beside these gains"
        } else {
            "these beside the shipped pid-tuned gains"
        }
    );
    Ok(())
}

/// The fuzzy subject of the files: every surface they hold starts at their numbers, and the
/// chosen ones move within their bounds.
fn fuzzy_subject(args: &TuneArgs) -> Result<(Subject, Vec<Input>), Failure> {
    if args.files.is_empty() {
        return Err("name a rule file to tune (or --pid)".into());
    }
    if args.outputs.len() != args.files.len() {
        return Err(format!(
            "{} files and {} outputs: give one -o per FILE, in order",
            args.files.len(),
            args.outputs.len()
        )
        .into());
    }
    let compiled = compiled_controllers()?;
    let mut inputs = Vec::new();
    let mut base = FuzzyLaws::default();
    let mut found: Vec<(SurfaceId, Vec<(f64, f64)>)> = Vec::new();
    for (path, output) in args.files.iter().zip(&args.outputs) {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let file = SourceFile::new(path.display().to_string(), text);
        let controllers = fcl_lang::compile(&file).map_err(|diagnostics| {
            format!(
                "{} does not compile:\n{}",
                path.display(),
                fcl_lang::diag::render_all_plain(&diagnostics, &file).trim_end()
            )
        })?;
        for c in &controllers {
            let Some(surface) = SurfaceId::by_name(&c.name) else {
                continue;
            };
            if found.iter().any(|(s, _)| *s == surface) {
                return Err(format!("controller `{}` is in two of the files", c.name).into());
            }
            let reference = compiled
                .iter()
                .find(|r| r.name == c.name)
                .expect("the compiled files hold every surface");
            layout_matches(c, reference).map_err(|why| {
                format!(
                    "{}: controller `{}` is not laid out as the one compiled into quadsim ({}): {why}\nhelp: quadsim flies the compiled surfaces with run-time numbers; change the numbers and bounds of a copy of {}, or edit that file and rebuild",
                    path.display(),
                    c.name,
                    surface.file(),
                    surface.file()
                )
            })?;
            set_surface_values(&mut base, surface, &c.tunable_values())
                .expect("the layout matches");
            found.push((surface, c.tunables.iter().map(|t| (t.lo, t.hi)).collect()));
        }
        inputs.push(Input {
            path: path.clone(),
            file,
            controllers,
            output: output.clone(),
        });
    }
    if found.is_empty() {
        let held: Vec<String> = inputs
            .iter()
            .flat_map(|i| i.controllers.iter().map(|c| format!("`{}`", c.name)))
            .collect();
        return Err(format!(
            "none of the files' controllers ({}) is one quadsim flies (lateral, vertical, tilt, yaw)",
            held.join(", ")
        )
        .into());
    }
    for name in &args.controllers {
        if !found.iter().any(|(s, _)| s.name() == name) {
            let known: Vec<&str> = found.iter().map(|(s, _)| s.name()).collect();
            return Err(format!(
                "unknown controller `{name}`: the files hold {}",
                known.join(", ")
            )
            .into());
        }
    }
    let surfaces = found
        .into_iter()
        .filter(|(s, _)| {
            args.controllers.is_empty() || args.controllers.iter().any(|n| n == s.name())
        })
        .map(|(surface, bounds)| TunedSurface { surface, bounds })
        .collect();
    Ok((Subject::Fuzzy { base, surfaces }, inputs))
}

/// The controllers of the rule files compiled into quadsim.
fn compiled_controllers() -> Result<Vec<Controller>, Failure> {
    let mut all = Vec::new();
    for (name, text) in COMPILED {
        let file = SourceFile::new(name, text);
        all.extend(
            fcl_lang::compile(&file)
                .map_err(|_| format!("the compiled {name} does not compile (a build defect)"))?,
        );
    }
    Ok(all)
}

/// Whether `c` is `reference` with other numbers: the same text once both hold `c`'s numbers
/// and bounds and neither has docs; otherwise the first line that differs.
fn layout_matches(c: &Controller, reference: &Controller) -> Result<(), String> {
    let names = |c: &Controller| {
        c.tunables
            .iter()
            .map(|t| t.name.clone())
            .collect::<Vec<_>>()
    };
    if names(c) != names(reference) {
        return Err(format!(
            "its tunable numbers are [{}], the compiled one's [{}]",
            names(c).join(", "),
            names(reference).join(", ")
        ));
    }
    let mut same = reference.clone();
    for (t, mine) in same.tunables.iter_mut().zip(&c.tunables) {
        t.lo = mine.lo;
        t.hi = mine.hi;
    }
    let same = same
        .with_values(&c.tunable_values())
        .map_err(|e| e.to_string())?;
    let skeleton = |c: &Controller| {
        fcl_lang::formats::fz::write(c)
            .lines()
            .filter(|l| !l.trim_start().starts_with("///"))
            .map(str::to_string)
            .collect::<Vec<_>>()
    };
    let (mine, theirs) = (skeleton(c), skeleton(&same));
    match mine.iter().zip(&theirs).find(|(a, b)| a != b) {
        Some((a, b)) => Err(format!("`{}` where it has `{}`", a.trim(), b.trim())),
        None if mine.len() != theirs.len() => Err("it has a different number of lines".into()),
        None => Ok(()),
    }
}

/// Refuses an output that cannot be written, before any flight is flown.
fn check_writable(path: &Path) -> Result<(), Failure> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if path.is_dir() {
        return Err(format!("cannot write {}: it is a directory", path.display()).into());
    }
    let probe = dir.join(format!(".quadsim-tune-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .and_then(|()| std::fs::remove_file(&probe))
        .map_err(|e| format!("cannot write {}: {e}", path.display()).into())
}

/// Writes `text` to `path` through a temporary file beside it, so that a failed write leaves
/// whatever was there.
fn write_atomically(path: &Path, text: &str) -> Result<(), Failure> {
    let tmp = path.with_extension("quadsim-tune.tmp");
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            format!("cannot write {}: {e}", path.display()).into()
        })
}

/// `{stem}.tune.{ext}` of the first output (never the output itself).
fn report_name(output: &Path, ext: &str) -> String {
    let stem = output
        .file_stem()
        .map_or("tune".into(), |s| s.to_string_lossy().into_owned());
    format!("{stem}.tune.{ext}")
}

/// A number in the files' round-trip form.
fn number(x: f64) -> String {
    fcl_lang::display::number(x)
}

/// What the tuned file's docs record.
struct Record<'a> {
    args: &'a TuneArgs,
    outcome: &'a Outcome,
    flights_each: usize,
    held: &'a [HeldOutPart],
}

/// The first line of a tuning record, by which a later run finds and replaces it.
const RECORD_MARK: &str = "Tuned by `quadsim tune`";

impl Record<'_> {
    fn lines(&self) -> Vec<String> {
        let a = self.args;
        let o = self.outcome;
        let mut lines = vec![
            format!(
                "{RECORD_MARK} (CMA-ES): objective {}, budget {} evaluations ({} flown{}, population {}), optimiser and training seed {}.",
                a.objective,
                a.budget,
                o.evaluations,
                if o.interrupted { ", interrupted" } else { "" },
                o.population,
                a.seed
            ),
            format!(
                "Training ({} a row, {} flights a candidate): score {} -> {} ({}).",
                a.runs,
                self.flights_each,
                short(o.start_score.total),
                short(o.best_score.total),
                if o.start_score.parts.len() > 1 {
                    "relative to the start"
                } else {
                    "m"
                }
            ),
        ];
        for p in self.held {
            lines.push(format!(
                "Held out, {} ({} a row, seed {}): {} {} -> {} m, {} -> {} missed.",
                p.part.name(),
                p.runs,
                p.seed,
                p.part.metric_name().split(" (").next().unwrap_or(""),
                short(p.mean[0]),
                short(p.mean[1]),
                p.misses[0],
                p.misses[1]
            ));
        }
        lines
    }
}

/// `text` broken at spaces into lines of at most `width` characters (a longer word alone).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split(' ') {
        let line = lines.last_mut().expect("one line at least");
        if !line.is_empty() && line.len() + 1 + word.len() > width {
            lines.push(word.to_string());
        } else {
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
    }
    lines
}

/// Four significant digits.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

/// The file's text with its tuned controllers' numbers moved, each one's docs ending in the
/// tuning record, in `fuzzc fmt` layout.
fn tuned_text(
    input: &Input,
    laws: &FuzzyLaws,
    subject: &Subject,
    record: &Record<'_>,
) -> Result<String, Failure> {
    let Subject::Fuzzy { surfaces, .. } = subject else {
        unreachable!("a file is tuned with a fuzzy subject");
    };
    let tuned: Vec<SurfaceId> = surfaces.iter().map(|t| t.surface).collect();
    let mut changes: Vec<(&Tunable, f64)> = Vec::new();
    for c in &input.controllers {
        let Some(surface) = SurfaceId::by_name(&c.name).filter(|s| tuned.contains(s)) else {
            continue;
        };
        changes.extend(c.tunables.iter().zip(surface_values(laws, surface)));
    }
    let text = fcl_lang::tune::retune_text(&input.file.text, &changes);
    // The record goes at the end of each tuned controller's docs, replacing an older one.
    let retuned = SourceFile::new(input.path.display().to_string(), text.clone());
    let controllers =
        fcl_lang::compile(&retuned).map_err(|_| "the tuned file does not compile (a defect)")?;
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut starts: Vec<usize> = controllers
        .iter()
        .filter(|c| SurfaceId::by_name(&c.name).is_some_and(|s| tuned.contains(&s)))
        .map(|c| retuned.line_col(c.span.start).0 - 1)
        .collect();
    starts.sort_unstable_by(|a, b| b.cmp(a));
    let record_lines = record.lines();
    for mut at in starts {
        let mut first_doc = at;
        while first_doc > 0 && lines[first_doc - 1].trim_start().starts_with("///") {
            first_doc -= 1;
        }
        if let Some(mark) = (first_doc..at).find(|&i| lines[i].contains(RECORD_MARK)) {
            // The old record runs to the controller line, with the blank doc line before it.
            let from = if mark > first_doc && lines[mark - 1].trim() == "///" {
                mark - 1
            } else {
                mark
            };
            lines.drain(from..at);
            at = from;
        }
        let has_docs = at > 0 && lines[at - 1].trim_start().starts_with("///");
        let mut block: Vec<String> = Vec::new();
        if has_docs {
            block.push("///".into());
        }
        block.extend(
            record_lines
                .iter()
                .flat_map(|l| wrap(l, 96))
                .map(|l| format!("/// {l}")),
        );
        lines.splice(at..at, block);
    }
    let mut text = lines.join("\n");
    text.push('\n');
    let formatted = fcl_lang::format::format(&SourceFile::new("tuned", text))
        .map_err(|d| format!("the tuned file does not format (a defect): {}", d.message))?;
    // The written file must hold exactly the tuned numbers.
    let check = SourceFile::new("tuned", formatted.clone());
    let back =
        fcl_lang::compile(&check).map_err(|_| "the tuned file does not compile (a defect)")?;
    for c in &back {
        if let Some(surface) = SurfaceId::by_name(&c.name).filter(|s| tuned.contains(s)) {
            if c.tunable_values() != surface_values(laws, surface) {
                return Err(
                    format!("the tuned file lost `{}`'s numbers (a defect)", c.name).into(),
                );
            }
        }
    }
    Ok(formatted)
}

/// The JSON report.
#[derive(serde::Serialize)]
struct Report<'a> {
    objective: &'a Objective,
    settings: &'a TuneSettings,
    space: &'a sim::tune::Space,
    training_runs: usize,
    flights_each: usize,
    flights: usize,
    tuning_seconds: f64,
    outcome: &'a Outcome,
    held_out: &'a [HeldOutPart],
}

/// The best score against evaluations (and each generation's best), as an SVG.
fn plot_history(path: &Path, outcome: &Outcome, objective: &str) -> Result<(), Failure> {
    use plotters::prelude::*;
    let plot_error = |e: &dyn std::fmt::Display| format!("cannot plot {}: {e}", path.display());
    let mut points: Vec<(f64, f64)> = vec![(1.0, outcome.start_score.total)];
    points.extend(
        outcome
            .history
            .iter()
            .map(|h| (h.evaluations as f64, h.best)),
    );
    let generation: Vec<(f64, f64)> = outcome
        .history
        .iter()
        .filter(|h| h.generation_best.is_finite() && h.generation_best < FAILURE_COST * 100.0)
        .map(|h| (h.evaluations as f64, h.generation_best))
        .collect();
    let x_max = points.last().map_or(2.0, |p| p.0.max(2.0));
    let y_max = points
        .iter()
        .chain(&generation)
        .map(|p| p.1)
        .fold(0.0_f64, f64::max)
        .min(outcome.start_score.total * 3.0)
        .max(1e-9);
    let root = SVGBackend::new(path, (800, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("quadsim tune: {objective}"), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..x_max, 0.0..y_max * 1.05)
        .map_err(|e| plot_error(&e))?;
    chart
        .configure_mesh()
        .x_desc("evaluations")
        .y_desc("training score")
        .draw()
        .map_err(|e| plot_error(&e))?;
    chart
        .draw_series(
            generation
                .iter()
                .map(|&(x, y)| Circle::new((x, y.min(y_max)), 2, BLUE.mix(0.4).filled())),
        )
        .map_err(|e| plot_error(&e))?
        .label("best of the generation")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, BLUE.mix(0.4).filled()));
    chart
        .draw_series(LineSeries::new(points, RED.stroke_width(2)))
        .map_err(|e| plot_error(&e))?
        .label("best so far")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()
        .map_err(|e| plot_error(&e))?;
    root.present().map_err(|e| plot_error(&e))?;
    Ok(())
}
