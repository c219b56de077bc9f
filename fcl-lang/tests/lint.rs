//! The lints: for every code a file that triggers it and one that does not (`tests/lint/`), with
//! snapshots of the rendered text and of the JSON; the `fuzzc explain` examples; the shipped
//! rule files.
//!
//! A file `tests/lint/CODE_triggers[_what].fz` must report CODE; `CODE_clean[_what].fz` must not.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use fcl_lang::diag::Severity;
use fcl_lang::lint::{check_source, explain, json, FileReport, LintCode, Options};
use fcl_lang::{Code, SourceFile};

fn dir_files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "fz"))
        .collect();
    files.sort();
    files
}

/// The file, named relative to the crate so snapshots do not depend on the machine.
fn load(prefix: &str, path: &Path) -> SourceFile {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .expect("UTF-8 name");
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    SourceFile::new(format!("{prefix}/{name}"), text)
}

/// `W0101_triggers.fz` -> (FZW0101, true).
fn announced(path: &Path) -> (LintCode, bool) {
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .expect("UTF-8 name");
    let (code, kind) = stem
        .split_once('_')
        .unwrap_or_else(|| panic!("{stem}: name it CODE_triggers or CODE_clean"));
    let code = LintCode::parse(code).unwrap_or_else(|| panic!("{stem}: unknown code {code}"));
    // More files per code are named CODE_triggers_WHAT or CODE_clean_WHAT.
    match kind.split('_').next() {
        Some("triggers") => (code, true),
        Some("clean") => (code, false),
        _ => panic!("{stem}: name it CODE_triggers or CODE_clean"),
    }
}

fn codes(report: &FileReport) -> BTreeSet<LintCode> {
    report.lints.iter().map(|l| l.code).collect()
}

#[test]
fn lint_files_render() {
    insta::glob!("lint/*.fz", |path| {
        let file = load("tests/lint", path);
        let (code, triggers) = announced(path);
        let report = check_source(&file, &Options::default());
        assert!(
            report.errors.is_empty(),
            "{}: language errors:\n{}",
            file.name,
            report.render_plain()
        );
        let found = codes(&report);
        if triggers {
            assert!(
                found.contains(&code),
                "{}: {code} not reported, only {found:?}",
                file.name
            );
        } else {
            assert!(
                !found.contains(&code),
                "{}: {code} reported:\n{}",
                file.name,
                report.render_plain()
            );
        }
        insta::assert_snapshot!("text", report.render_plain());
        insta::assert_snapshot!("json", json::to_json(&[report]));
    });
}

#[test]
fn corpus_has_a_triggering_and_a_clean_file_per_code() {
    let files: BTreeSet<String> = dir_files("tests/lint")
        .iter()
        .filter_map(|p| p.file_stem()?.to_str().map(str::to_string))
        .collect();
    let missing: Vec<String> = LintCode::ALL
        .iter()
        // The files are named by the code without its `FZ` prefix (`W0101_triggers.fz`).
        .map(|c| &c.as_str()[2..])
        .flat_map(|c| [format!("{c}_triggers"), format!("{c}_clean")])
        .filter(|name| !files.contains(name))
        .collect();
    assert!(missing.is_empty(), "missing tests/lint files: {missing:?}");
}

#[test]
fn explain_examples_trigger_their_code() {
    for code in LintCode::ALL {
        let text = explain::explain(code.as_str()).expect("every lint is explained");
        assert!(text.contains(code.summary()), "{code}: summary missing");
        assert_eq!(explain::explain(code.name()), Some(text.clone()));
        let Some(example) = explain::lint_example(code) else {
            assert_eq!(code, LintCode::TooManyRules, "{code} has no example");
            continue;
        };
        assert!(
            text.contains(example.lines().next().unwrap_or("")),
            "{code}: example not shown"
        );
        let report = check_source(&SourceFile::new("example.fz", example), &Options::default());
        assert!(
            report.errors.is_empty(),
            "{code}: the example does not compile"
        );
        assert!(
            codes(&report).contains(&code),
            "{code}: the example does not trigger it"
        );
    }
    for code in Code::ALL {
        let text = explain::explain(code.as_str()).expect("every error is explained");
        assert!(text.starts_with(code.as_str()));
        if let Some(example) = explain::error_example(code) {
            let errors = fcl_lang::compile(&SourceFile::new("example.fz", example))
                .expect_err("the example of an error does not compile");
            assert!(
                errors.iter().any(|e| e.code == code),
                "{code}: example reports {errors:?}"
            );
        }
    }
    assert_eq!(explain::explain("W9999"), None);
}

/// Every shipped rule file is free of lints, except those allowed in the file with a reason.
#[test]
fn shipped_rules_are_clean() {
    let files = dir_files("../rules");
    assert!(!files.is_empty());
    for path in &files {
        let file = load("rules", path);
        let report = check_source(&file, &Options::default());
        assert!(
            report.errors.is_empty() && report.lints.is_empty(),
            "{} is not clean:\n{}",
            file.name,
            report.render_plain()
        );
    }
}

#[test]
fn command_line_levels_and_file_directives() {
    let text = "controller c {
    input x in [0, 10] { low = triangle(0, 0, 4)  high = triangle(6, 10, 10) }
    output y in [0, 1] { a = triangle(0, 0, 1)  b = triangle(0, 1, 1) }
    rules { if x is low then y is a  if x is high then y is b }
}";
    let file = SourceFile::new("gap.fz", text);
    let plain = check_source(&file, &Options::default());
    assert_eq!(plain.count(Severity::Error), 0);
    assert_eq!(
        plain.count(Severity::Warning),
        2,
        "{}",
        plain.render_plain()
    );

    let mut deny = Options::default();
    deny.deny("warnings").expect("a group");
    let denied = check_source(&file, &deny);
    assert_eq!(denied.count(Severity::Error), 2);

    let mut allow = deny.clone();
    allow.allow("FZW0201").expect("a code");
    allow.allow("coverage-gap").expect("a name");
    assert!(check_source(&file, &allow).lints.is_empty());

    // In the file: an allow on the input beats --deny warnings; a deny on the output beats
    // nothing and makes the gap an error.
    let directed = text
        .replace(
            "    input x",
            "    // fuzzc: allow(FZW0201) the middle is left to the default on purpose\n    input x",
        )
        .replace("    output y", "    // fuzzc: deny(FZW0101)\n    output y");
    let report = check_source(&SourceFile::new("gap.fz", directed), &Options::default());
    let found: Vec<(LintCode, Severity)> =
        report.lints.iter().map(|l| (l.code, l.severity)).collect();
    assert_eq!(found, vec![(LintCode::CoverageGap, Severity::Error)]);
}

#[test]
fn json_follows_the_documented_schema() {
    let text = "controller c {
    input x in [0, 1] { t = triangle(0, 0, 1)  u = triangle(0, 1, 1) }
    output y in [0, 1] { a = triangle(0, 0, 1)  b = triangle(0, 1, 1) }
    rules { if x is t then y is a  if x is u then y is b  if x is t then y is b }
}";
    let report = check_source(&SourceFile::new("c.fz", text), &Options::default());
    let value: serde_json::Value =
        serde_json::from_str(&json::to_json(&[report])).expect("valid JSON");
    assert_eq!(value["version"], 2);
    let d = &value["files"][0]["diagnostics"][0];
    assert_eq!(d["code"], "FZW0402");
    assert_eq!(d["name"], "contradictory-rules");
    assert_eq!(d["severity"], "warning");
    assert_eq!(d["controller"], "c");
    assert_eq!(d["primary"]["line"], 4);
    assert_eq!(d["labels"][0]["line"], 4);
    assert!(d["help"].is_string());
    assert_eq!(value["summary"]["warnings"], 1);
    let sarif: serde_json::Value = serde_json::from_str(&json::to_sarif(
        &[check_source(
            &SourceFile::new("c.fz", text),
            &Options::default(),
        )],
        &[],
    ))
    .expect("valid SARIF JSON");
    assert_eq!(sarif["version"], "2.1.0");
    assert_eq!(sarif["runs"][0]["results"][0]["ruleId"], "FZW0402");
    assert_eq!(
        sarif["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["region"]["startLine"],
        4
    );
}

#[test]
fn language_errors_come_without_lints() {
    let text = "controller c { input x in [0, 1] { t = triangle(0, 0, 1) } output y in [0, 1] { a = triangle(0, 0, 1) } rules { if x is warm then y is a } }";
    let report = check_source(&SourceFile::new("bad.fz", text), &Options::default());
    assert_eq!(report.errors.len(), 1);
    assert_eq!(report.errors[0].code, Code::UnknownTerm);
    assert!(report.lints.is_empty());
    assert!(report.render_plain().contains("error[FZE0105]"));
}

#[test]
fn an_allow_before_a_rules_block_covers_its_rules_only() {
    let text = "controller c {
    input x in [0, 1] { t = triangle(0, 0, 1)  u = triangle(0, 1, 1) }
    output y in [0, 1] { a = triangle(0, 0, 1)  b = triangle(0, 1, 1) }
    // fuzzc: allow(FZW0401) copies kept on purpose
    rules {
        if x is t then y is a
        if x is u then y is b
        if x is t then y is a
    }
    rules { if x is u then y is b }
    table y(x, x2) {
           t
        t: a
    }
    input x2 in [0, 1] { t = triangle(0, 0, 1)  u = triangle(0, 1, 1) }
}";
    let report = check_source(&SourceFile::new("block.fz", text), &Options::default());
    let found: Vec<LintCode> = report.lints.iter().map(|l| l.code).collect();
    // The first block's copy is allowed; the second block is separated by nothing but `}`, so
    // it joins the run: its copy of rule 2 is allowed too. The table is not covered.
    assert!(
        !found.contains(&LintCode::DuplicateRule),
        "{}",
        report.render_plain()
    );
    assert!(found.contains(&LintCode::TableMissingCells), "{found:?}");
}

#[test]
fn an_or_rule_subsumes_its_operands() {
    let text = "controller c {
    input x in [0, 1] { t = triangle(0, 0, 1)  u = triangle(0, 1, 1) }
    input z in [0, 1] { t = triangle(0, 0, 1)  u = triangle(0, 1, 1) }
    output y in [0, 1] { a = triangle(0, 0, 1)  b = triangle(0, 1, 1) }
    rules {
        if x is t or z is u then y is a
        if z is u and x is u then y is a with 0.5
        if x is t then y is b
        if x is u and z is t then y is b
    }
}";
    let report = check_source(&SourceFile::new("or.fz", text), &Options::default());
    let subsumed: Vec<&str> = report
        .lints
        .iter()
        .filter(|l| l.code == LintCode::SubsumedRule)
        .map(|l| l.message.as_str())
        .collect();
    assert_eq!(subsumed.len(), 1, "{}", report.render_plain());
    assert!(subsumed[0].starts_with("rule 2 never changes the result: rule 1"));
    // With a summing aggregation every rule adds: nothing is subsumed.
    let summing = text.replace("    rules {", "    aggregation = sum\n    rules {");
    let report = check_source(&SourceFile::new("or.fz", summing), &Options::default());
    assert!(!report
        .lints
        .iter()
        .any(|l| l.code == LintCode::SubsumedRule));
}
