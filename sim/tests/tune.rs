//! Closed-loop tuning: scores fly common random numbers, failures cost, a run is the same at
//! any thread count and never ends worse than it started; `quadsim tune` refuses bad input
//! before it flies and writes a tuned file that compiles.

use std::path::Path;
use std::process::Output;
use std::sync::atomic::AtomicBool;

use sim::control::pid::PdGains;
use sim::control::{FuzzyLaws, PidLaws};
use sim::tune::objective::FAILURE_COST;
use sim::tune::{
    tune, Candidate, Evaluator, Objective, Outcome, Part, Subject, SurfaceId, TuneSettings,
};

use crate::cli::{quadsim, scratch};

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// Two generations and the start.
fn two_generations(subject: &Subject) -> TuneSettings {
    let settings = TuneSettings {
        seed: 5,
        ..TuneSettings::default()
    };
    TuneSettings {
        budget: 1 + 2 * settings.population_for(subject.space().len()),
        ..settings
    }
}

fn small_run(threads: usize, subject: &Subject) -> Outcome {
    let objective = Objective::by_name("paper-wind").unwrap();
    pool(threads).install(|| {
        let mut evaluator = Evaluator::training(&objective, 1, 3).unwrap();
        let settings = two_generations(subject);
        tune(
            subject,
            &mut evaluator,
            &settings,
            &AtomicBool::new(false),
            &|_| {},
        )
        .unwrap()
    })
}

#[test]
fn a_run_is_the_same_bit_for_bit_at_any_thread_count_and_never_worse_than_its_start() {
    let subject = Subject::fuzzy_default();
    let (one, two) = (small_run(1, &subject), small_run(2, &subject));
    assert_eq!(one, two);
    let bits = |o: &Outcome| o.best.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&one), bits(&two));
    assert_eq!(one.evaluations, two_generations(&subject).budget);
    assert!(one.best_score.total <= one.start_score.total);
    assert_ne!(one.best, subject.space().start(), "the run moved nothing");
    let space = subject.space();
    for (x, d) in one.best.iter().zip(&space.dimensions) {
        assert!(
            d.lo <= *x && *x <= d.hi,
            "{} = {x} outside [{}, {}]",
            d.name,
            d.lo,
            d.hi
        );
    }
    // The history only improves.
    assert!(one.history.windows(2).all(|w| w[1].best <= w[0].best));
}

#[test]
fn every_candidate_flies_the_same_missions() {
    let objective = Objective::by_name("paper-noise").unwrap();
    let evaluator = Evaluator::training(&objective, 1, 9).unwrap();
    let laws = Candidate::Fuzzy(FuzzyLaws::default());
    let (a, b) = (
        evaluator.score(&laws).unwrap(),
        evaluator.score(&laws).unwrap(),
    );
    assert_eq!(a.total.to_bits(), b.total.to_bits());
    let pid = evaluator
        .score(&Candidate::Pid(PidLaws::default()))
        .unwrap();
    assert_ne!(a.total, pid.total);
    assert_eq!(a.parts[0].flights, 10);
}

#[test]
fn a_flight_that_fails_costs_twice_its_distance_and_is_counted() {
    let objective = Objective::by_name("paper-wind").unwrap();
    let evaluator = Evaluator::training(&objective, 1, 2).unwrap();
    // Attitude feedback of the wrong sign flips the vehicle.
    let wrong = PidLaws {
        tilt: PdGains {
            kp: -650.0,
            kd: -32.5,
            limit: 400.0,
        },
        ..PidLaws::default()
    };
    let score = evaluator.score(&Candidate::Pid(wrong)).unwrap();
    let part = &score.parts[0];
    assert_eq!(part.failures, part.flights, "{part:?}");
    assert_eq!(score.total, FAILURE_COST * 10.0);
}

#[test]
fn a_mix_starts_at_the_sum_of_its_weights() {
    let objective = Objective::by_name("mix").unwrap();
    assert_eq!(
        objective.parts.iter().map(|p| p.0).collect::<Vec<_>>(),
        Part::ALL
    );
    let mut evaluator = Evaluator::training(&objective, 1, 4).unwrap();
    let start = evaluator
        .score(&Candidate::Fuzzy(FuzzyLaws::default()))
        .unwrap();
    evaluator.scale_by(&start);
    let again = evaluator
        .score(&Candidate::Fuzzy(FuzzyLaws::default()))
        .unwrap();
    assert!((again.total - 3.0).abs() < 1e-12, "{}", again.total);
}

#[test]
fn a_subject_tunes_only_the_surfaces_it_names() {
    let Subject::Fuzzy { base, mut surfaces } = Subject::fuzzy_default() else {
        unreachable!()
    };
    surfaces.retain(|s| s.surface == SurfaceId::Tilt);
    let subject = Subject::Fuzzy { base, surfaces };
    let space = subject.space();
    assert!(space.dimensions.iter().all(|d| d.name.starts_with("tilt.")));
    let mut x = space.start();
    x[0] = 0.3;
    let Candidate::Fuzzy(laws) = subject.candidate(&x) else {
        unreachable!()
    };
    assert_eq!(laws.tilt.angle_knot, 0.3);
    assert_eq!(laws.lateral, base.lateral);
}

// The command line.

fn rules(file: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../rules")
        .join(file)
        .display()
        .to_string()
}

/// Runs `quadsim tune` with `args` and a small budget into `dir`; returns the output.
fn tune_cli(dir: &Path, args: &[&str]) -> Output {
    let report = dir.join("report");
    let mut all: Vec<&str> = vec!["tune"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--report-dir", report.to_str().unwrap()]);
    quadsim(&all)
}

fn refused(dir: &Path, args: &[&str], needle: &str) {
    let out = tune_cli(dir, args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(
        stderr.contains(needle),
        "{args:?}: no `{needle}` in\n{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!dir.join("out.fz").exists(), "{args:?} wrote its output");
}

#[test]
fn bad_input_is_refused_before_any_flight_and_writes_nothing() {
    let dir = scratch("tune-refused");
    let out = dir.join("out.fz");
    let o = out.to_str().unwrap();
    let position = rules("quad_position.fz");
    let p = position.as_str();
    let common = ["--budget", "30", "--runs", "1", "--held-out-runs", "0"];
    refused(
        &dir,
        &[p, "-o", o, "--objective", "paper-wind", "--budget", "0"],
        "--budget 0",
    );
    refused(
        &dir,
        &[p, "-o", o, "--objective", "paper-wind", "--budget", "5"],
        "need at least",
    );
    refused(
        &dir,
        &[p, "-o", o, "--objective", "windy"],
        "unknown objective `windy`",
    );
    let mut args = vec![p, "-o", o, "--objective", "study", "--controller", "roll"];
    args.extend_from_slice(&common);
    refused(&dir, &args, "unknown controller `roll`");
    let mut args = vec![p, "-o", "/nonexistent/dir/out.fz", "--objective", "study"];
    args.extend_from_slice(&common);
    refused(&dir, &args, "cannot write /nonexistent/dir/out.fz");
    // A bound that lets the inner peak pass the outer one breaks the partition's order.
    let text = std::fs::read_to_string(&position).unwrap();
    let broken = dir.join("broken.fz");
    std::fs::write(
        &broken,
        text.replace("in [0.05, 0.5] as ep_knot", "in [0.05, 1.5] as ep_knot"),
    )
    .unwrap();
    let mut args = vec![broken.to_str().unwrap(), "-o", o, "--objective", "study"];
    args.extend_from_slice(&common);
    refused(&dir, &args, "allow an invalid term");
    // Another layout than the compiled one cannot fly.
    let other = dir.join("other.fz");
    std::fs::write(
        &other,
        text.replace(
            "ze = triangle(-ep_knot, 0, ep_knot)",
            "ze = triangle(-ep_knot, 0, 0.3)",
        ),
    )
    .unwrap();
    let mut args = vec![other.to_str().unwrap(), "-o", o, "--objective", "study"];
    args.extend_from_slice(&common);
    refused(&dir, &args, "not laid out as the one compiled into quadsim");
}

#[test]
fn a_tuned_file_compiles_holds_its_record_and_is_the_same_at_any_thread_count() {
    let dir = scratch("tune-tuned");
    let attitude = rules("quad_attitude.fz");
    let mut files = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.join(format!("tuned-{threads}.fz"));
        let result = tune_cli(
            &dir,
            &[
                &attitude,
                "-o",
                out.to_str().unwrap(),
                "--objective",
                "paper-noise",
                "--controller",
                "yaw",
                "--budget",
                "21",
                "--runs",
                "1",
                "--held-out-runs",
                "1",
                "--threads",
                threads,
            ],
        );
        assert!(
            result.status.success(),
            "{}",
            String::from_utf8_lossy(&result.stderr)
        );
        files.push(std::fs::read_to_string(&out).unwrap());
    }
    assert_eq!(files[0], files[1]);
    let text = &files[0];
    let file = fcl_lang::SourceFile::new("tuned.fz", text.clone());
    assert_eq!(
        &fcl_lang::format::format(&file).unwrap(),
        text,
        "not in fmt layout"
    );
    let controllers = fcl_lang::compile(&file).unwrap();
    let original = std::fs::read_to_string(&attitude).unwrap();
    let hand = fcl_lang::compile(&fcl_lang::SourceFile::new("a.fz", original)).unwrap();
    // Only yaw moved, and its record is in its docs.
    assert_eq!(controllers[0].tunable_values(), hand[0].tunable_values());
    assert_ne!(controllers[1].tunable_values(), hand[1].tunable_values());
    let docs = controllers[1].doc.join("\n");
    assert!(docs.contains("Tuned by `quadsim tune`"), "{docs}");
    assert!(docs.contains("objective paper-noise"), "{docs}");
    assert!(
        docs.contains("Held out, paper-noise (1 a row, seed 1)"),
        "{docs}"
    );
    assert!(!controllers[0].doc.join("\n").contains("Tuned by"));
    for d in ["tuned-1.tune.json", "tuned-1.tune.svg"] {
        assert!(dir.join("report").join(d).exists(), "{d}");
    }
    // Tuning the tuned file again replaces its record rather than adding one.
    let again = dir.join("again.fz");
    let result = tune_cli(
        &dir,
        &[
            dir.join("tuned-1.fz").to_str().unwrap(),
            "-o",
            again.to_str().unwrap(),
            "--objective",
            "study",
            "--controller",
            "yaw",
            "--budget",
            "11",
            "--runs",
            "1",
            "--held-out-runs",
            "0",
        ],
    );
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let text = std::fs::read_to_string(&again).unwrap();
    assert_eq!(text.matches("Tuned by `quadsim tune`").count(), 1, "{text}");
    assert!(text.contains("objective study"));
}

#[test]
fn pid_gains_are_tuned_into_a_json_file() {
    let dir = scratch("tune-pid");
    let out = dir.join("pid.json");
    let result = tune_cli(
        &dir,
        &[
            "--pid",
            "-o",
            out.to_str().unwrap(),
            "--objective",
            "paper-wind",
            "--budget",
            "13",
            "--runs",
            "1",
            "--held-out-runs",
            "0",
        ],
    );
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let gains: PidLaws = serde_json::from_value(value["gains"].clone()).unwrap();
    assert_ne!(gains, PidLaws::default());
    assert!(value["tuning"][0]
        .as_str()
        .unwrap()
        .contains("objective paper-wind"));
}

#[test]
fn ctrl_c_keeps_the_best_so_far() {
    let dir = scratch("tune-interrupted");
    let out = dir.join("out.fz");
    let report = dir.join("report");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_quadsim"))
        .args([
            "tune",
            &rules("quad_position.fz"),
            "-o",
            out.to_str().unwrap(),
            "--objective",
            "paper-wind",
            "--budget",
            "100000",
            "--runs",
            "1",
            "--held-out-runs",
            "0",
            "--report-dir",
            report.to_str().unwrap(),
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // SIGINT once the run has said what it tunes (its Ctrl-C handler is in place by then).
    let stdout = child.stdout.take().unwrap();
    let mut lines = std::io::BufRead::lines(std::io::BufReader::new(stdout));
    let first = lines.next().unwrap().unwrap();
    assert!(first.starts_with("tuning "), "{first}");
    std::thread::sleep(std::time::Duration::from_millis(300));
    let status = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let rest: Vec<String> = lines.map_while(Result::ok).collect();
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    assert!(rest.iter().any(|l| l.starts_with("wrote")), "{rest:?}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("interrupted"), "{text}");
    fcl_lang::compile(&fcl_lang::SourceFile::new("out.fz", text)).unwrap();
}
