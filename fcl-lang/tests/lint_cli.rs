//! `fuzzc check` with lints and `fuzzc explain`, end to end: exit codes, formats, flags.

use assert_cmd::Command;

fn fuzzc() -> Command {
    let mut c = Command::cargo_bin("fuzzc").expect("the fuzzc binary");
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

const GAP: &str = "tests/lint/W0101_triggers.fz";
const CLEAN: &str = "tests/lint/W0101_clean.fz";

fn stdout(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn warnings_exit_0_unless_denied() {
    let out = fuzzc().args(["check", GAP]).output().expect("runs");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stderr(&out).contains("warning[FZW0101]"));
    assert!(stderr(&out).contains("tests/lint/W0101_triggers.fz: 2 warnings"));
    assert!(
        !stderr(&out).contains('\u{1b}'),
        "no colour when not on a terminal"
    );

    let out = fuzzc()
        .args(["check", "--deny", "warnings", GAP])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("error[FZW0101]"));

    let out = fuzzc()
        .args([
            "check",
            "--deny",
            "FZW0101",
            "--allow",
            "partition-hole",
            GAP,
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(!stderr(&out).contains("FZW0201"));

    let out = fuzzc()
        .args([
            "check", "-D", "warnings", "-A", "FZW0101", "-A", "FZW0201", GAP,
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn clean_files_say_ok_and_errors_exit_2() {
    let out = fuzzc().args(["check", CLEAN]).output().expect("runs");
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(stdout(&out), "tests/lint/W0101_clean.fz: ok (c)\n");

    let out = fuzzc()
        .args([
            "check",
            "--deny",
            "warnings",
            "tests/bad/duplicate_term.fz",
            CLEAN,
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("error[FZE0103]"));

    let out = fuzzc()
        .args(["check", "no-such-file.fz"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn bad_codes_on_the_command_line_are_usage_errors() {
    for args in [
        ["--allow", "W9999"],
        ["--deny", "FZE0105"],
        ["--deny", "everything"],
    ] {
        let out = fuzzc()
            .arg("check")
            .args(args)
            .arg(CLEAN)
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(64), "{args:?}");
        assert!(
            stderr(&out).starts_with("error: "),
            "{args:?}: {}",
            stderr(&out)
        );
    }
}

#[test]
fn json_and_sarif_go_to_stdout() {
    let out = fuzzc()
        .args(["check", "--format", "json", GAP, CLEAN])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("JSON");
    assert_eq!(v["files"].as_array().map(Vec::len), Some(2));
    assert_eq!(v["files"][0]["diagnostics"][1]["code"], "FZW0101");
    assert_eq!(v["summary"]["warnings"], 2);
    assert!(stderr(&out).is_empty());

    let out = fuzzc()
        .args(["check", "--format", "sarif", "--deny", "warnings", GAP])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("SARIF");
    assert_eq!(v["runs"][0]["results"][0]["level"], "error");
}

#[test]
fn explain_prints_codes_and_rejects_unknown_ones() {
    let out = fuzzc().args(["explain", "FZW0101"]).output().expect("runs");
    assert_eq!(out.status.code(), Some(0));
    assert!(stdout(&out).contains("Example:"));
    let out = fuzzc().args(["explain", "FZE0105"]).output().expect("runs");
    assert!(stdout(&out).starts_with("FZE0105"));
    let out = fuzzc().args(["explain"]).output().expect("runs");
    assert!(stdout(&out).contains("FZW0903"));
    let out = fuzzc().args(["explain", "W1234"]).output().expect("runs");
    assert_eq!(out.status.code(), Some(64));
}

#[test]
fn json_witnesses_are_numbers_that_eval_confirms() {
    let out = fuzzc()
        .args(["check", "--format", "json", GAP])
        .output()
        .expect("runs");
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("JSON");
    let gap = v["files"][0]["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["code"] == "FZW0101")
        .expect("a gap");
    let interval = &gap["region"][0]["intervals"][0];
    assert_eq!(gap["region"][0]["input"], "x");
    assert_eq!(
        (interval["lo"].as_f64(), interval["hi"].as_f64()),
        (Some(4.0), Some(6.0))
    );
    let witness = &gap["witness"][0];
    assert_eq!(witness["input"], "x");
    let x = witness["value"].as_f64().expect("a number");
    assert!(x > 4.0 && x < 6.0);
    let out = fuzzc()
        .args(["eval", GAP, "-i", &format!("x={x}"), "--trace"])
        .output()
        .expect("runs");
    assert!(stdout(&out).contains("no rule fired"), "{}", stdout(&out));
}

#[test]
fn sarif_reports_an_unreadable_file_as_a_failed_invocation() {
    let out = fuzzc()
        .args([
            "check",
            "--format",
            "sarif",
            GAP,
            "tests/lint/no such file#.fz",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("SARIF");
    let invocation = &v["runs"][0]["invocations"][0];
    assert_eq!(invocation["executionSuccessful"], false);
    let note = &invocation["toolExecutionNotifications"][0];
    assert_eq!(note["level"], "error");
    assert_eq!(
        note["locations"][0]["physicalLocation"]["artifactLocation"]["uri"],
        "tests/lint/no%20such%20file%23.fz"
    );
    let result = &v["runs"][0]["results"][0];
    let index = result["ruleIndex"].as_u64().expect("an index") as usize;
    assert_eq!(
        v["runs"][0]["tool"]["driver"]["rules"][index]["id"],
        result["ruleId"]
    );
}

#[test]
fn fcl_and_fll_files_are_checked_and_evaluated_directly() {
    let out = fuzzc()
        .args(["check", "--format", "json", "tests/fcl/iec_valve.fcl"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("JSON");
    let gap = &v["files"][0]["diagnostics"][0];
    assert_eq!(gap["code"], "FZW0101");
    // The location is in the FCL file as written: the output's declaration.
    assert_eq!(gap["primary"]["line"], 11);
    // fuzzylite's answer for the fixture's first row (tests/fll/mamdani_linear.csv).
    let out = fuzzc()
        .args([
            "eval",
            "tests/fll/mamdani_linear.fll",
            "-i",
            "level=5",
            "-i",
            "trend=0",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let valve: f64 = stdout(&out)
        .lines()
        .find_map(|l| l.strip_prefix("valve = "))
        .expect("valve")
        .parse()
        .expect("a number");
    assert!(
        (valve - 50.000_000_000_000_07).abs() <= 1e-9 * 100.0,
        "{valve}"
    );
    // An imported file with an error points into it.
    let out = fuzzc()
        .args(["check", "tests/fcl/bad/accu_nsum.fcl"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("tests/fcl/bad/accu_nsum.fcl:"),
        "{}",
        stderr(&out)
    );
}

/// `.fis` files are read by extension, and any format from standard input with `--from`.
#[test]
fn fis_files_and_standard_input_with_from_are_read() {
    let fis = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fis/mfs_centroid.fis"
    ))
    .expect("fixture");
    // The toolkit's answer at (0, -5): the first row of tests/fis/mfs_centroid.csv.
    let power = |out: &std::process::Output| -> f64 {
        stdout(out)
            .lines()
            .find_map(|l| l.strip_prefix("power = "))
            .expect("power")
            .parse()
            .expect("a number")
    };
    let by_name = fuzzc()
        .args([
            "eval",
            "tests/fis/mfs_centroid.fis",
            "-i",
            "speed_error=0",
            "-i",
            "angle=-5",
        ])
        .output()
        .expect("runs");
    assert_eq!(by_name.status.code(), Some(0), "{}", stderr(&by_name));
    assert!((power(&by_name) - 28.224091360427728).abs() <= 1e-9 * 100.0);
    let piped = fuzzc()
        .args([
            "eval",
            "-",
            "--from",
            "fis",
            "-i",
            "speed_error=0",
            "-i",
            "angle=-5",
        ])
        .write_stdin(fis.clone())
        .output()
        .expect("runs");
    assert_eq!(power(&piped), power(&by_name));
    let checked = fuzzc()
        .args(["check", "-", "--from", "fis", "--format", "json"])
        .write_stdin(fis.clone())
        .output()
        .expect("runs");
    assert_eq!(checked.status.code(), Some(0), "{}", stderr(&checked));
    // Without --from, standard input is `.fz`: an error, exit 2.
    let unnamed = fuzzc()
        .args(["check", "-"])
        .write_stdin(fis)
        .output()
        .expect("runs");
    assert_eq!(unnamed.status.code(), Some(2));
}
