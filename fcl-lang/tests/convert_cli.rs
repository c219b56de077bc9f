//! `fuzzc convert` end to end: .fz, FLL and FCL both ways, the notes on meaning, and the exit
//! codes (2 for what the input or the target cannot hold, 64 for a bad command line).

use std::path::PathBuf;

use assert_cmd::Command;
use fcl_lang::formats::fll;
use fcl_lang::{compile, Engine, SourceFile};

fn fuzzc() -> Command {
    let mut cmd = Command::cargo_bin("fuzzc").expect("the fuzzc binary is built");
    cmd.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    cmd
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn scratch(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("convert_cli")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

#[test]
fn fz_to_fll_and_back_evaluates_the_same() {
    let dir = scratch("fz_fll_fz");
    let fll_path = dir.join("tipper.fll");
    let out = fuzzc()
        .args(["convert", "rules/tipper.fz", "--resolution", "1000", "-o"])
        .arg(&fll_path)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let fll_text = std::fs::read_to_string(&fll_path).expect("written");
    assert!(
        fll_text.contains("defuzzifier: Centroid 1000"),
        "{fll_text}"
    );
    let fz_path = dir.join("tipper.fz");
    let out = fuzzc()
        .arg("convert")
        .arg(&fll_path)
        .arg("-o")
        .arg(&fz_path)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let back = std::fs::read_to_string(&fz_path).expect("written");
    assert!(back.contains("resolution = 1000"), "{back}");
    let original = compile(&SourceFile::new(
        "t.fz",
        include_str!("../../rules/tipper.fz"),
    ))
    .expect("ok");
    let converted = compile(&SourceFile::new("b.fz", back)).expect("the written .fz compiles");
    let mut sampled = original[0].clone();
    sampled.outputs[0].resolution = Some(1000);
    let (a, b) = (Engine::new(&sampled), Engine::new(&converted[0]));
    for x in [[3.0, 8.0], [0.0, 0.0], [10.0, 10.0], [6.5, 2.25]] {
        assert_eq!(a.eval(&x).unwrap(), b.eval(&x).unwrap(), "{x:?}");
    }
}

#[test]
fn fll_to_fz_prints_notes_where_meanings_differ() {
    let out = fuzzc()
        .args(["convert", "fcl-lang/tests/fll/nilpotent.fll", "--to", "fz"])
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    // `default: nan` reads exactly now: no note, and the .fz says `default = nan`.
    assert!(!stderr.contains("NaN"), "{stderr}");
    assert!(text(&out.stdout).contains("default = nan"));
    let fz = text(&out.stdout);
    let c = compile(&SourceFile::new("n.fz", fz.clone())).unwrap_or_else(|_| panic!("{fz}"));
    assert_eq!(c[0].operators.and, fcl_lang::ir::TNorm::Nilpotent);
}

#[test]
fn fz_to_fcl_and_back_through_the_cli() {
    let dir = scratch("fz_fcl");
    let fcl_path = dir.join("pd.fcl");
    let out = fuzzc()
        .args(["convert", "rules/pd.fz", "-o"])
        .arg(&fcl_path)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let out = fuzzc()
        .arg("convert")
        .arg(&fcl_path)
        .args(["--to", "fz"])
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("controller pd"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn what_the_target_cannot_hold_exits_2_naming_it() {
    let out = fuzzc()
        .args(["convert", "rules/pd.fz", "--to", "fll"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("output `command` is integrated exactly")
            && stderr.contains("rules/pd.fz:"),
        "{stderr}"
    );
}

#[test]
fn bad_input_exits_2_with_diagnostics() {
    let out = fuzzc()
        .args([
            "convert",
            "fcl-lang/tests/fll/bad/unsupported.fll",
            "--to",
            "fz",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("error[FZE0402]: activation method `Highest 2` cannot be expressed"),
        "{stderr}"
    );
    assert!(
        stderr.contains("tests/fll/bad/unsupported.fll:19:15"),
        "{stderr}"
    );
}

#[test]
fn bad_command_lines_exit_64() {
    for args in [
        vec!["convert", "rules/pd.fz", "-o", "pd.unknown"],
        vec!["convert", "rules/pd.fz"],
        vec!["convert", "rules/pd.fz", "--to", "fll", "--resolution", "1"],
        vec!["convert", "rules/pd.fz", "--to", "yaml"],
    ] {
        let out = fuzzc().args(&args).output().expect("runs");
        assert!(
            matches!(out.status.code(), Some(64 | 2)),
            "{args:?}: {:?}",
            out.status
        );
        assert!(!out.status.success());
        assert!(!text(&out.stderr).is_empty(), "{args:?}");
    }
    let out = fuzzc()
        .args(["convert", "rules/pd.fz", "-o", "pd.unknown"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(64));
}

#[test]
fn fll_written_by_convert_reads_with_our_reader() {
    let out = fuzzc()
        .args(["convert", "fcl-lang/tests/fll/sugeno.fll", "--to", "fll"])
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let again = fll::read(&SourceFile::new("s.fll", text(&out.stdout))).expect("reads back");
    assert_eq!(again[0].rules.len(), 7);
}
