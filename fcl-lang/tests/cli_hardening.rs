//! Issue 18 end to end: `fuzzc` never panics on its output streams, refuses deep nesting, and
//! exits 64 for every usage error.

use std::fs::File;
use std::process::{Command as StdCommand, Stdio};

use assert_cmd::cargo::CommandCargoExt;
use assert_cmd::Command;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn fuzzc() -> Command {
    let mut cmd = Command::cargo_bin("fuzzc").expect("the fuzzc binary is built");
    cmd.current_dir(ROOT);
    cmd
}

fn std_fuzzc(args: &[&str]) -> StdCommand {
    let mut cmd = StdCommand::cargo_bin("fuzzc").expect("the fuzzc binary is built");
    cmd.current_dir(ROOT).args(args);
    cmd
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// One command line per subcommand that writes to standard output.
const WRITERS: &[&[&str]] = &[
    &["explain"],
    &["explain", "FZE0105"],
    &["check", "rules/tipper.fz"],
    &["check", "--format", "json", "rules/tipper.fz"],
    &[
        "eval",
        "rules/tipper.fz",
        "-i",
        "service=3",
        "-i",
        "food=8",
        "--trace",
    ],
    &["fmt", "--stdout", "rules/tipper.fz"],
    &["convert", "rules/pd.fz", "--to", "fcl"],
    &["expand", "rules/pd.fz"],
    &["--help"],
    &["--version"],
];

#[test]
fn a_full_disk_on_stdout_is_an_error_with_exit_74() {
    for args in WRITERS {
        let full = File::create("/dev/full").expect("/dev/full exists on Linux");
        let out = std_fuzzc(args)
            .stdout(full)
            .stderr(Stdio::piped())
            .output()
            .expect("runs");
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(74), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(
            stderr.contains("error: cannot write to standard output"),
            "{args:?}: {stderr}"
        );
    }
}

#[test]
fn a_closed_pipe_on_stdout_is_a_quiet_exit_0() {
    for args in WRITERS {
        // The reading end is closed before the child starts, so its first write fails.
        let (reader, writer) = std::io::pipe().expect("a pipe");
        drop(reader);
        let out = std_fuzzc(args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .expect("runs");
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        assert_eq!(stderr, "", "{args:?}: quiet");
    }
}

#[test]
fn a_full_disk_on_stderr_is_exit_74_not_a_panic() {
    let full = File::create("/dev/full").expect("/dev/full exists on Linux");
    let out = std_fuzzc(&["check", "fcl-lang/tests/bad/bad_range.fz"])
        .stdout(Stdio::piped())
        .stderr(full)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(74));
}

#[test]
fn usage_errors_exit_64_and_help_exits_0() {
    for args in [
        &["check", "--no-such-flag", "rules/tipper.fz"][..],
        &["eval", "rules/tipper.fz", "-i", "service"],
        &["plot"],
        &["no-such-subcommand"],
        &[],
    ] {
        let out = fuzzc().args(args).output().expect("runs");
        assert_eq!(
            out.status.code(),
            Some(64),
            "{args:?}: {}",
            text(&out.stderr)
        );
        assert!(text(&out.stderr).contains("error"), "{args:?}");
    }
    for args in [
        &["--help"][..],
        &["--version"],
        &["eval", "--help"],
        &["help"],
    ] {
        let out = fuzzc().args(args).output().expect("runs");
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert!(!out.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn convert_refuses_deep_fcl_instead_of_overflowing_the_stack() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_hardening");
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let condition = format!("{}x IS a{}", "(".repeat(4500), ")".repeat(4500));
    let path = dir.join("deep.fcl");
    std::fs::write(
        &path,
        format!(
            "FUNCTION_BLOCK deep\nVAR_INPUT x : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n\
             FUZZIFY x\n TERM a := (0, 0) (1, 1);\n RANGE := (0 .. 1);\nEND_FUZZIFY\n\
             DEFUZZIFY y\n TERM b := (0, 0) (1, 1);\n DEFAULT := 0;\n RANGE := (0 .. 1);\n\
             END_DEFUZZIFY\nRULEBLOCK r\n RULE 1 : IF {condition} THEN y IS b;\nEND_RULEBLOCK\n\
             END_FUNCTION_BLOCK\n"
        ),
    )
    .expect("written");
    let out = fuzzc()
        .arg("convert")
        .arg(&path)
        .args(["--to", "fz"])
        .output()
        .expect("runs");
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("condition nested 65 deep; the limit is 64"),
        "{stderr}"
    );
    assert!(stderr.contains("deep.fcl:14:78"), "{stderr}");
}

#[test]
fn csv_messages_name_a_directory_and_stay_on_one_line() {
    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "--csv", "rules"])
        .output()
        .expect("runs");
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("cannot read rules: it is a directory; --csv takes a CSV file"),
        "{stderr}"
    );
    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "--csv", "-"])
        .write_stdin("error,rate\n\"1\nfast\",0.5\n")
        .output()
        .expect("runs");
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains(r#""1\nfast" is not a number"#), "{stderr}");
    let out = fuzzc().args(["check", "rules"]).output().expect("runs");
    assert!(
        text(&out.stderr).contains("cannot read rules: it is a directory"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn a_range_whose_width_overflows_is_refused_by_check_and_plot() {
    let file = "fcl-lang/tests/fuzz_corpus/refused_fz_wide_range_points.fz";
    for args in [
        &["check", file][..],
        &["plot", file, "-o", "target/tmp/wide-plot"],
    ] {
        let out = fuzzc().args(args).output().expect("runs");
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("FZE0201"), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}
