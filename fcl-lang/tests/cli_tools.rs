//! `fuzzc eval --csv`, `fmt`, `plot`, `expand` and `--help` end to end: outputs, exit codes and
//! the messages for bad input.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use fcl_lang::{compile, Engine, SourceFile};

fn fuzzc() -> Command {
    let mut cmd = Command::cargo_bin("fuzzc").expect("the fuzzc binary is built");
    cmd.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    cmd
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A fresh directory for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fuzzc-tools-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

// ---- bad files, for every subcommand that reads one

#[test]
fn missing_file_is_exit_2_with_the_path() {
    for sub in ["eval", "fmt", "plot", "expand"] {
        let out = fuzzc()
            .args([sub, "rules/no-such-file.fz"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{sub}");
        let stderr = text(&out.stderr);
        assert!(
            stderr.contains("error: cannot read rules/no-such-file.fz: No such file"),
            "{sub}: {stderr}"
        );
    }
}

#[test]
fn unreadable_file_is_exit_2() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("unreadable");
    let file = dir.join("locked.fz");
    std::fs::copy("../rules/pd.fz", &file).unwrap();
    std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o000)).unwrap();
    if std::fs::read(&file).is_ok() {
        // Root (or a capability) reads through permissions: nothing to test here.
        eprintln!("skipped: this user can read a mode-000 file");
        return;
    }
    for sub in ["eval", "fmt", "expand"] {
        let out = fuzzc().args([sub, path_str(&file)]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{sub}");
        assert!(
            text(&out.stderr).contains("Permission denied"),
            "{sub}: {}",
            text(&out.stderr)
        );
    }
}

#[test]
fn non_utf8_file_is_exit_2_naming_the_byte() {
    let dir = scratch("utf8");
    let file = dir.join("latin1.fz");
    std::fs::write(&file, b"controller c {\n  // caf\xe9\n}\n").unwrap();
    for sub in ["eval", "fmt", "plot", "expand"] {
        let out = fuzzc().args([sub, path_str(&file)]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{sub}");
        let stderr = text(&out.stderr);
        assert!(
            stderr.contains("not UTF-8 text (invalid byte 0xe9 at line 2, byte 9)"),
            "{sub}: {stderr}"
        );
    }
}

#[test]
fn unknown_controller_is_exit_64_listing_the_names() {
    for sub in ["eval", "plot", "expand"] {
        let out = fuzzc()
            .args([sub, "rules/pd.fz", "--controller", "nope"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(64), "{sub}");
        assert!(
            text(&out.stderr).contains("rules/pd.fz has no controller `nope` (it has: pd)"),
            "{sub}: {}",
            text(&out.stderr)
        );
    }
}

#[test]
fn malformed_input_values_are_usage_errors() {
    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "--input", "error=fast"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(64),
        "a usage error, not 2 (file errors)"
    );
    assert!(text(&out.stderr).contains("`fast` is not a number"));

    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "-i", "error:0.3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(64));
    assert!(text(&out.stderr).contains("expected NAME=VALUE, found `error:0.3`"));

    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "-i", "eror=0.3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(64));
    assert!(text(&out.stderr).contains("controller `pd` has no input `eror`"));
}

// ---- eval --csv

#[test]
fn csv_batch_matches_the_engine_with_columns_in_any_order() {
    let input = "rate,error\n0.1,0.3\n-1,1\n 0.25 , -0.5 \n2,-7\n";
    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "--csv", "-"])
        .write_stdin(input)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let mut lines = stdout.lines();
    assert_eq!(lines.next(), Some("rate,error,command"));

    let pd = &compile(&SourceFile::new(
        "pd.fz",
        std::fs::read_to_string("../rules/pd.fz").unwrap(),
    ))
    .unwrap()[0];
    let engine = Engine::new(pd);
    let points = [(0.1, 0.3), (-1.0, 1.0), (0.25, -0.5), (2.0, -7.0)];
    for ((rate, error), line) in points.iter().zip(lines.by_ref()) {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), 3, "{line}");
        let command: f64 = fields[2].parse().unwrap();
        let expected = engine.eval(&[*error, *rate]).unwrap()[0];
        assert_eq!(command, expected, "{line}");
    }
    assert_eq!(lines.next(), None);
}

#[test]
fn csv_from_a_file_to_stdout() {
    let dir = scratch("csvfile");
    let csv = dir.join("points.csv");
    std::fs::write(&csv, "service,food\n3,8\n").unwrap();
    let out = fuzzc()
        .args(["eval", "rules/tipper.fz", "--csv", path_str(&csv)])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let tip: f64 = stdout
        .lines()
        .nth(1)
        .unwrap()
        .rsplit(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((tip - 18.005_890_519_277_8).abs() < 1e-9, "{stdout}");
}

#[test]
fn csv_with_wrong_columns_names_them() {
    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "--csv", "-"])
        .write_stdin("rate,eror,extra\n0.1,0.3,1\n")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty(), "no partial result");
    assert_eq!(
        text(&out.stderr),
        "error: <stdin>: unknown columns `eror`, `extra` and missing column `error`; \
         the header must name each input of `pd` once: `error`, `rate`\n"
    );

    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "--csv", "-"])
        .write_stdin("rate,error,rate\n0.1,0.3,1\n")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("column 3 repeats input `rate`"));
}

#[test]
fn csv_bad_values_name_row_and_column() {
    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "--csv", "-"])
        .write_stdin("error,rate\n0.1,0.2\n0.3,fast\n")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty(), "no partial result");
    assert_eq!(
        text(&out.stderr),
        "error: <stdin>: line 3 (row 2), column 2 (`rate`): `fast` is not a number\n"
    );

    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "--csv", "-"])
        .write_stdin("error,rate\n0.1\n")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("line 2 has 1 fields, the header has 2"));

    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "--csv", "-"])
        .write_stdin("")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("<stdin> is empty: its first line must be a header"));

    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "--csv", "no-such.csv"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot read no-such.csv"));
}

#[test]
fn csv_and_single_point_options_exclude_each_other() {
    let out = fuzzc()
        .args(["eval", "rules/pd.fz", "--csv", "-", "-i", "error=1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(64), "a usage error");
    assert!(text(&out.stderr).contains("cannot be used with"));
}

// ---- fmt

const MESSY: &str = "controller c{input x in[0,1]{lo=ramp(1,0) hi=ramp(0,1)} // why
output y in [0, 1] { o = triangle(0, 0.5, 1) } rules { if x is lo then y is o } }\n";

#[test]
fn fmt_check_fails_on_an_unformatted_file_and_changes_nothing() {
    let dir = scratch("fmtcheck");
    let file = dir.join("messy.fz");
    std::fs::write(&file, MESSY).unwrap();
    let out = fuzzc()
        .args(["fmt", "--check", path_str(&file)])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("(formatted)"), "{stdout}");
    assert!(
        stdout.contains("-controller c{input x in[0,1]{lo=ramp(1,0) hi=ramp(0,1)} // why"),
        "{stdout}"
    );
    assert!(stdout.contains("+    input x in [0, 1] {"), "{stdout}");
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains(&format!("1 file would be reformatted: {}", file.display())),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        MESSY,
        "--check writes nothing"
    );

    // Formatting writes the file; then the check passes and a second run changes nothing.
    let out = fuzzc().args(["fmt", path_str(&file)]).output().unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    let formatted = std::fs::read_to_string(&file).unwrap();
    assert_ne!(formatted, MESSY);
    assert!(formatted.contains("// why"));
    let out = fuzzc()
        .args(["fmt", "--check", path_str(&file)])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    assert!(out.stdout.is_empty());
}

#[test]
fn fmt_check_passes_on_the_shipped_rules() {
    let out = fuzzc()
        .args(["fmt", "--check", "rules/pd.fz", "rules/tipper.fz"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
}

#[test]
fn fmt_stdout_and_stdin() {
    let out = fuzzc()
        .args(["fmt", "-"])
        .write_stdin(MESSY)
        .output()
        .unwrap();
    assert!(out.status.success());
    let via_stdin = text(&out.stdout);
    assert!(
        via_stdin.starts_with("controller c {\n    input x in [0, 1] {\n"),
        "{via_stdin}"
    );

    let dir = scratch("fmtstdout");
    let file = dir.join("messy.fz");
    std::fs::write(&file, MESSY).unwrap();
    let out = fuzzc()
        .args(["fmt", "--stdout", path_str(&file)])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(text(&out.stdout), via_stdin);
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        MESSY,
        "--stdout writes nothing"
    );
}

#[test]
fn fmt_syntax_error_is_exit_2_with_location() {
    let out = fuzzc()
        .args(["fmt", "-"])
        .write_stdin("controller c {\n  input x in [0, 1] { lo = }\n}\n")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("error[FZE0001]"), "{stderr}");
    assert!(stderr.contains("<stdin>:2:28"), "{stderr}");
    assert!(out.stdout.is_empty());
}

// ---- plot

#[test]
fn plot_writes_well_formed_svgs_for_each_controller() {
    let dir = scratch("plot");
    let out_dir = dir.join("out");
    let out = fuzzc()
        .args([
            "plot",
            "rules/pd.fz",
            "-o",
            path_str(&out_dir),
            "--steps",
            "12",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    let listed: Vec<String> = text(&out.stdout).lines().map(str::to_string).collect();
    let variables = out_dir.join("pd.svg");
    let surface = out_dir.join("pd-command-surface.svg");
    assert_eq!(
        listed,
        [
            variables.display().to_string(),
            surface.display().to_string()
        ]
    );

    let svg = std::fs::read_to_string(&variables).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::trim))
        .collect();
    for label in [
        "input error in [-1, 1]",
        "input rate in [-1, 1]",
        "output command in [-1, 1]",
        "nb",
        "ze",
        "pb",
    ] {
        assert!(texts.contains(&label), "no `{label}` in {texts:?}");
    }
    let curves = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .count();
    assert!(curves >= 15, "one curve per term: {curves}");

    let svg = std::fs::read_to_string(&surface).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    let cells = doc.descendants().filter(|n| n.has_tag_name("rect")).count();
    assert!(
        cells >= 12 * 12 + 100,
        "12 x 12 cells and the scale: {cells}"
    );
}

#[test]
fn plot_draws_a_response_for_one_input_and_lists_sugeno_terms() {
    let dir = scratch("plot1");
    let file = dir.join("one.fz");
    std::fs::write(
        &file,
        "controller one { input x in [0, 1] m { lo = ramp(1, 0) hi = ramp(0, 1) }
         output y in [0, 10] { s = singleton(2) c = constant(20) l = linear(3 * x + 1)
         defuzzify = weighted_average }
         rules { if x is lo then y is s if x is hi then y is c } }",
    )
    .unwrap();
    let out = fuzzc()
        .args(["plot", path_str(&file), "-o", path_str(&dir)])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
    let response = std::fs::read_to_string(dir.join("one-y-response.svg")).unwrap();
    let doc = roxmltree::Document::parse(&response).expect("well-formed XML");
    let curves: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some("#0000FF"))
        .collect();
    assert_eq!(curves.len(), 1, "one output, one curve");
    let points = curves[0]
        .attribute("points")
        .unwrap()
        .split_whitespace()
        .count();
    assert_eq!(points, 601, "10 x 60 steps");
    let svg = std::fs::read_to_string(dir.join("one.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    let texts: Vec<&str> = doc
        .descendants()
        .filter_map(|n| n.text().map(str::trim))
        .collect();
    assert!(
        texts.contains(&"c = 20 (outside the range); l = linear in the inputs"),
        "{texts:?}"
    );
    assert!(!dir.join("one-y-surface.svg").exists());
}

// ---- expand

#[test]
fn expand_prints_rust_that_parses_and_names_the_type() {
    let out = fuzzc().args(["expand", "rules/pd.fz"]).output().unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    let code = text(&out.stdout);
    let file = syn::parse_file(&code).expect("the expansion parses");
    let names: Vec<String> = file
        .items
        .iter()
        .filter_map(|i| match i {
            syn::Item::Struct(s) => Some(s.ident.to_string()),
            _ => None,
        })
        .collect();
    assert_eq!(names, ["Pd", "PdInput", "PdOutput"]);
    assert!(
        code.contains("pub fn eval(input: &PdInput) -> PdOutput"),
        "{code}"
    );
    assert!(code.contains("pub error: f64"));
    let path = std::fs::canonicalize("../rules/pd.fz").unwrap();
    assert!(
        code.contains(&format!("include_bytes!({:?})", path.display().to_string())),
        "the file is tied to the build as the macro does: {code}"
    );

    let out = fuzzc()
        .args([
            "expand",
            "rules/pd.fz",
            "--f32",
            "--name",
            "Pd32",
            "-c",
            "pd",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    let code = text(&out.stdout);
    syn::parse_file(&code).expect("the expansion parses");
    assert!(code.contains("pub struct Pd32Input"));
    assert!(code.contains("pub error: f32"));
}

#[test]
fn expand_tunable_adds_the_parameter_struct_and_eval_with() {
    let out = fuzzc()
        .args([
            "expand",
            "tests/fz/tunable.fz",
            "-c",
            "tunable_straight",
            "--tunable",
            "--lanes",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    let code = text(&out.stdout);
    syn::parse_file(&code).expect("the expansion parses");
    assert!(code.contains("pub struct TunableStraightParams"), "{code}");
    assert!(code.contains("pub e_zero_a: f64"), "{code}");
    assert!(code.contains("pub fn eval_with("), "{code}");
    assert!(
        code.contains("pub fn eval_lanes_with<const N: usize>("),
        "{code}"
    );
    // Without the flag, nothing of it.
    let out = fuzzc()
        .args(["expand", "tests/fz/tunable.fz", "-c", "tunable_straight"])
        .output()
        .unwrap();
    assert!(!text(&out.stdout).contains("eval_with"));

    // A tunable number in a centroid output's term is refused, with the reason.
    let out = fuzzc()
        .args(["expand", "tests/ui/tunable_mamdani_output.fz", "--tunable"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("tunable numbers in the terms of an output defuzzified by area"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn converting_a_tunable_file_drops_the_bounds_with_a_note() {
    let out = fuzzc()
        .args(["convert", "tests/fz/lateral_tunable.fz", "--to", "fll"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(!text(&out.stdout).contains(" in ["));
    // The numbers as they stand.
    assert!(
        text(&out.stdout).contains("term: ns Triangle -1.2 -0.25 0"),
        "{}",
        text(&out.stdout)
    );
    assert!(
        text(&out.stderr)
            .contains("note: `lateral_tunable` has 8 tunable numbers; FLL has no tuning bounds"),
        "{}",
        text(&out.stderr)
    );
    let out = fuzzc()
        .args(["convert", "tests/fz/lateral_tunable.fz", "--to", "fz"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(text(&out.stdout).contains("ns = triangle(-1.2, -0.25 in [-0.6, -0.1], 0)"));
    assert!(text(&out.stderr).is_empty(), "{}", text(&out.stderr));
}

#[test]
fn eval_set_moves_a_tunable_number_inside_its_bounds_only() {
    let base = [
        "eval",
        "tests/fz/lateral_tunable.fz",
        "-i",
        "ep=0.3",
        "-i",
        "ev=0",
    ];
    let run = |extra: &[&str]| fuzzc().args(base).args(extra).output().unwrap();
    let value = |out: &std::process::Output| -> f64 {
        text(&out.stdout)
            .trim()
            .strip_prefix("accel = ")
            .expect("accel = VALUE")
            .parse()
            .unwrap()
    };
    let nominal = run(&[]);
    assert!(nominal.status.success());
    let moved = run(&["--set", "accel_ps_x=6"]);
    assert!(moved.status.success(), "{}", text(&moved.stderr));
    // The engine on the file with that number written in it.
    let file = std::fs::read_to_string("../tests/fz/lateral_tunable.fz").unwrap();
    let edited = file.replace(
        "ps = singleton(4.5 in [1, 8])",
        "ps = singleton(6 in [1, 8])",
    );
    assert_ne!(edited, file);
    let c = compile(&SourceFile::new("t.fz", edited)).unwrap().remove(0);
    let want = Engine::new(&c).eval(&[0.3, 0.0]).unwrap()[0];
    assert_eq!(value(&moved), want);
    assert_ne!(value(&moved), value(&nominal));

    for (args, message) in [
        (
            &["--set", "accel_ps_x=60"][..],
            "`accel_ps_x` = 60 is outside its bounds [1, 8]",
        ),
        (
            &["--set", "nope=1"][..],
            "has no tunable number `nope`; it has ep_ns_b, ep_ps_b",
        ),
        (
            &["--set", "accel_ps_x=2", "--set", "accel_ps_x=3"][..],
            "--set accel_ps_x is given twice",
        ),
    ] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(64), "{args:?}");
        assert!(text(&out.stderr).contains(message), "{}", text(&out.stderr));
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn expand_rejects_a_bad_type_name() {
    let out = fuzzc()
        .args(["expand", "rules/pd.fz", "--name", "not a type"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(64));
    assert!(text(&out.stderr).contains("`not a type` is not a valid type name"));
}

// ---- help

#[test]
fn help_lists_every_subcommand_and_each_has_examples() {
    let out = fuzzc().arg("--help").output().unwrap();
    assert!(out.status.success());
    let help = text(&out.stdout);
    for sub in ["check", "eval", "fmt", "plot", "expand"] {
        assert!(
            help.contains(&format!("  {sub} ")),
            "`{sub}` missing from\n{help}"
        );
        let out = fuzzc().args([sub, "--help"]).output().unwrap();
        assert!(out.status.success(), "{sub}");
        let help = text(&out.stdout);
        assert!(help.contains("Usage: fuzzc"), "{sub}: {help}");
        if sub != "check" {
            assert!(help.contains("Examples:"), "{sub}: {help}");
            assert!(help.contains("Exit codes:"), "{sub}: {help}");
        }
    }
}

#[test]
fn fmt_formats_the_good_files_when_one_is_bad() {
    let dir = scratch("fmtmixed");
    let good = dir.join("good.fz");
    let bad = dir.join("bad.fz");
    std::fs::write(&good, MESSY).unwrap();
    std::fs::write(&bad, "controller c {").unwrap();
    let out = fuzzc()
        .args(["fmt", path_str(&bad), path_str(&good)])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "a syntax error wins");
    let stderr = text(&out.stderr);
    assert!(stderr.contains("bad.fz: 1 error"), "{stderr}");
    assert!(
        stderr.contains(&format!("formatted {}", good.display())),
        "{stderr}"
    );
    assert_ne!(std::fs::read_to_string(&good).unwrap(), MESSY);
    assert_eq!(std::fs::read_to_string(&bad).unwrap(), "controller c {");
}

#[test]
fn expand_says_what_the_generator_cannot_compile() {
    let out = fuzzc().args(["expand", "-"]).output().unwrap();
    // `-` is standard input for every subcommand that reads a rule file; here it is empty.
    assert_eq!(out.status.code(), Some(2));

    let dir = scratch("expandcurved");
    let file = dir.join("curved.fz");
    std::fs::write(
        &file,
        "controller g { input x in [0, 1] { a = ramp(0, 1) }
         output y in [0, 1] { b = gauss(0.5, 0.1) } rules { if x is a then y is b } }",
    )
    .unwrap();
    let out = fuzzc().args(["expand", path_str(&file)]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("output `y` of controller `g`: the curved term `b` (gauss)"),
        "{stderr}"
    );
    assert!(stderr.contains("add `resolution = N`"), "{stderr}");
    assert!(out.stdout.is_empty());
}

#[test]
fn fmt_searches_directories_for_fz_files() {
    let dir = scratch("fmtdir");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("sub/messy.fz"), MESSY).unwrap();
    std::fs::copy("../rules/pd.fz", dir.join("pd.fz")).unwrap();
    std::fs::write(dir.join("notes.txt"), "not a rule file {").unwrap();
    let out = fuzzc()
        .args(["fmt", "--check", path_str(&dir)])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    let messy = dir.join("sub/messy.fz");
    assert!(
        stderr.contains(&format!("1 file would be reformatted: {}", messy.display())),
        "{stderr}"
    );
}
