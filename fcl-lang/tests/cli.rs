//! `fuzzc` end to end: exit codes, messages and outputs of the binary.

use std::process::{Command, Output};

fn fuzzc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fuzzc"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .expect("fuzzc runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn check_accepts_the_shipped_rules() {
    let out = fuzzc(&["check", "rules/tipper.fz", "rules/pd.fz"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(
        text(&out.stdout),
        "rules/tipper.fz: ok (tipper)\nrules/pd.fz: ok (pd)\n"
    );
}

#[test]
fn check_reports_errors_with_location_and_exit_code_2() {
    let dir = std::env::temp_dir().join(format!("fuzzc-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.fz");
    std::fs::write(
        &bad,
        "controller c {\n  input x in [0, 1] { a = triangel(0, 0.5, 1) }\n}\n",
    )
    .unwrap();
    let out = fuzzc(&["check", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("error[FZE0107]: unknown term shape `triangel`"),
        "{stderr}"
    );
    assert!(stderr.contains("bad.fz:2:27"), "{stderr}");
    assert!(stderr.contains("did you mean `triangle`?"), "{stderr}");
    assert!(
        stderr.contains("error[FZE0112]"),
        "collects every error: {stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn eval_prints_outputs_and_trace() {
    let out = fuzzc(&[
        "eval",
        "rules/tipper.fz",
        "-i",
        "service=3",
        "-i",
        "food=8",
        "--trace",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let tip: f64 = stdout
        .lines()
        .next()
        .unwrap()
        .strip_prefix("tip = ")
        .unwrap()
        .parse()
        .unwrap();
    assert!((tip - 18.005_890_519_277_8).abs() < 1e-9, "{stdout}");
    assert!(
        stdout.contains("tip.generous activation 0.500000"),
        "{stdout}"
    );
    assert!(
        stdout.contains("rule   2  0.411112  if service is good then tip is average"),
        "{stdout}"
    );
}

#[test]
fn bad_arguments_are_messages_and_exit_codes() {
    let out = fuzzc(&["eval", "rules/tipper.fz", "-i", "service"]);
    assert_eq!(
        out.status.code(),
        Some(64),
        "a usage error, not 2 (file errors)"
    );
    assert!(text(&out.stderr).contains("expected NAME=VALUE"));

    let out = fuzzc(&["eval", "rules/tipper.fz", "-i", "servce=3"]);
    assert_eq!(out.status.code(), Some(64));
    assert!(text(&out.stderr).contains("has no input `servce`"));

    let out = fuzzc(&["eval", "rules/tipper.fz", "--controller", "nope"]);
    assert_eq!(out.status.code(), Some(64));
    assert!(text(&out.stderr).contains("has no controller `nope`"));

    let out = fuzzc(&["check", "rules/does-not-exist.fz"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot read rules/does-not-exist.fz"));
}

#[test]
fn missing_or_repeated_inputs_are_usage_errors() {
    let out = fuzzc(&["eval", "rules/pd.fz", "-i", "rate=0.2"]);
    assert_eq!(out.status.code(), Some(64));
    assert!(
        text(&out.stderr).contains("input `error` not given"),
        "{}",
        text(&out.stderr)
    );
    assert_eq!(text(&out.stdout), "", "no answer from a NaN input");

    let out = fuzzc(&[
        "eval",
        "rules/tipper.fz",
        "-i",
        "service=3",
        "-i",
        "service=4",
        "-i",
        "food=8",
    ]);
    assert_eq!(out.status.code(), Some(64));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("input `service` given twice"), "{stderr}");
    assert_eq!(text(&out.stdout), "");
}
