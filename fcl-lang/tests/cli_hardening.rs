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

/// The first line of a usage refusal (exit 64) of `args`.
fn usage_refusal(args: &[&str]) -> String {
    let out = std_fuzzc(args).output().unwrap();
    assert_eq!(out.status.code(), Some(64), "{args:?}");
    text(&out.stderr)
        .lines()
        .next()
        .unwrap_or_default()
        .to_string()
}

#[test]
fn plot_refuses_more_steps_than_a_surface_can_take_in_one_line() {
    // 1000 steps were 10^6 evaluations per surface (past 30 s on a sampled controller) and a
    // 100 MB SVG.
    let first = usage_refusal(&["plot", "rules/pd.fz", "-o", "/tmp", "--steps", "1000"]);
    assert!(first.contains("1000 is not in 2..=300"), "{first}");
    // A negative number is a value refused for what it is, not an unknown flag.
    let first = usage_refusal(&["check", "rules/pd.fz", "--weak-below", "-0.5"]);
    assert!(
        first.contains("`-0.5` is not a degree from 0 to 1"),
        "{first}"
    );
}

/// A flag value: usually an ordinary one, otherwise an extreme or a word.
fn flag_value(rng: &mut crate::fuzz_support::Rng, usual: &[&str]) -> String {
    const SPECIAL: &[&str] = &[
        "0", "-0", "1e308", "-1e308", "5e-324", "nan", "inf", "-inf", "abc", "", "-1", "1e999",
    ];
    if rng.below(3) > 0 {
        usual[rng.below(usual.len())].to_string()
    } else {
        SPECIAL[rng.below(SPECIAL.len())].to_string()
    }
}

/// The command-line fuzzing that stays (`scripts/fuzz-fuzzc` runs 10^5 cases): generated
/// flags and CSV batches on shipped controllers through the binary; no panic, a known exit
/// code, a usage refusal that starts with one `error:` line, and finite outputs from finite
/// controllers.
#[test]
fn generated_command_lines_end_in_a_known_way() {
    let mut rng = crate::fuzz_support::Rng::new(18);
    let dir = std::env::temp_dir().join(format!("fuzzc-cli-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out_dir = dir.to_string_lossy().into_owned();
    let files = ["rules/pd.fz", "rules/tipper.fz", "rules/paper.fz"];
    let mut codes = std::collections::BTreeMap::new();
    let mut batches_read = 0;
    for case in 0..56 {
        let file = files[rng.below(files.len())];
        let mut args: Vec<String> = match case % 7 {
            0 => vec!["check".into(), file.into(), "--weak-below".into()],
            1 => vec![
                "plot".into(),
                file.into(),
                "-o".into(),
                out_dir.clone(),
                "--steps".into(),
            ],
            2 => vec![
                "convert".into(),
                file.into(),
                "-o".into(),
                "-".into(),
                "--to".into(),
                "fll".into(),
                "--resolution".into(),
            ],
            3 => vec![
                "eval".into(),
                "rules/tipper.fz".into(),
                "-i".into(),
                "food=5".into(),
                "-i".into(),
            ],
            4 => vec![
                "eval".into(),
                "rules/pd.fz".into(),
                "-i".into(),
                "error=0".into(),
                "-i".into(),
            ],
            5 => vec!["explain".into()],
            _ => vec!["eval".into(), "rules/tipper.fz".into(), "--csv".into()],
        };
        let value = match case % 7 {
            0 => flag_value(&mut rng, &["0.1", "0.5", "1"]),
            1 => flag_value(&mut rng, &["2", "8", "300", "301"]),
            2 => flag_value(&mut rng, &["2", "200", "100000"]),
            3 => format!("service={}", flag_value(&mut rng, &["0", "5", "10", "11"])),
            4 => format!("rate={}", flag_value(&mut rng, &["0", "0.5", "-2"])),
            5 => flag_value(&mut rng, &["FZW0101", "FZE0304", "FZW9999"]),
            _ => {
                // A batch: the header sometimes short, long or reordered, cells anything.
                let header = ["service,food", "food,service", "service", "service,food,x"];
                let mut csv = header[rng.below(header.len())].to_string();
                for _ in 0..1 + rng.below(3) {
                    let (a, b) = (
                        flag_value(&mut rng, &["0", "5", "10"]),
                        flag_value(&mut rng, &["3", "8"]),
                    );
                    csv.push_str(&format!("\n{a},{b}"));
                }
                if rng.below(6) == 0 {
                    csv.push_str("\n\"1\n2\",3");
                }
                let path = dir.join(format!("batch{case}.csv"));
                std::fs::write(&path, csv + "\n").unwrap();
                path.to_string_lossy().into_owned()
            }
        };
        args.push(value);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = std_fuzzc(&refs).output().unwrap();
        let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
        let code = out.status.code();
        assert!(
            matches!(code, Some(0 | 1 | 2 | 64)) && !stderr.contains("panicked"),
            "{args:?}: {code:?} {stderr}"
        );
        *codes.entry(code).or_insert(0) += 1;
        if code == Some(64) {
            assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
        }
        if code == Some(0) && args[0] == "eval" && args[2] == "--csv" {
            batches_read += 1;
            // The last column is the output; the inputs are echoed as given.
            for row in stdout.lines().skip(1) {
                let tip = row.rsplit(',').next().unwrap_or_default();
                assert!(
                    tip.parse::<f64>().is_ok_and(f64::is_finite),
                    "{args:?}: {stdout}"
                );
            }
        } else if code == Some(0) && args[0] == "eval" {
            let value = stdout.split(" = ").nth(1).unwrap_or_default().trim();
            assert!(
                value.parse::<f64>().is_ok_and(f64::is_finite),
                "{args:?}: {stdout}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    // Not vacuous: both accepted and refused command lines.
    assert!(codes[&Some(0)] >= 10 && codes[&Some(64)] >= 5, "{codes:?}");
    assert!(batches_read >= 2, "{batches_read} CSV batches read");
}

#[test]
fn convert_refuses_an_unknown_controller_before_any_import_note() {
    // The import's notes (a renamed variable here) came first, then the usage error.
    let out = std_fuzzc(&[
        "convert",
        "fcl-lang/tests/fis/power_hedges.fis",
        "-o",
        "-",
        "--to",
        "fll",
        "-c",
        "nope",
    ])
    .output()
    .unwrap();
    assert_eq!(out.status.code(), Some(64));
    let stderr = text(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("error: ") && stderr.contains("`nope`"),
        "{stderr}"
    );
}
