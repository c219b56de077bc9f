//! FLL files with mistakes: every error at once, with the same rendering as `.fz` diagnostics
//! (snapshots of `tests/fll/bad/*.fll`), and the notes on meaning that a clean file gets.

use fcl_lang::formats::fll;
use fcl_lang::{Code, SourceFile};

fn load(path: &std::path::Path) -> SourceFile {
    let name = path.file_name().expect("a file").to_string_lossy();
    SourceFile::new(
        format!("tests/fll/bad/{name}"),
        std::fs::read_to_string(path).expect("readable"),
    )
}

#[test]
fn bad_fll_files_render() {
    insta::glob!("fll/bad/*.fll", |path| {
        let file = load(path);
        let errors = fll::read(&file).expect_err("a bad file must not read");
        insta::assert_snapshot!(fcl_lang::diag::render_all_plain(&errors, &file));
    });
}

#[test]
fn bad_files_report_several_errors_each_and_both_import_codes() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fll/bad");
    let mut codes = std::collections::BTreeSet::new();
    for entry in std::fs::read_dir(dir).expect("tests/fll/bad") {
        let file = load(&entry.expect("entry").path());
        let errors = fll::read(&file).expect_err("bad");
        assert!(errors.len() >= 3, "{}: {} errors", file.name, errors.len());
        codes.extend(errors.iter().map(|d| d.code));
    }
    for code in [
        Code::ImportSyntax,
        Code::ImportUnsupported,
        Code::UnknownTerm,
        Code::ShapeOrder,
    ] {
        assert!(codes.contains(&code), "no bad file reports {code}");
    }
}

const CLEAN: &str = "Engine: clean
InputVariable: x
  enabled: true
  range: 0 1
  lock-range: false
  term: low Ramp 1 0
  term: high Ramp 0 1
OutputVariable: y
  enabled: true
  range: -1 1
  lock-range: false
  accumulation: Maximum
  defuzzifier: Bisector
  default: nan
  term: a Triangle -1 0 1
RuleBlock: r
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  activation: AlgebraicProduct
  rule: if x is low or x is not high then y is a with 0.5
";

#[test]
fn differences_in_meaning_are_notes() {
    let import = fll::read_with_notes(&SourceFile::new("clean.fll", CLEAN)).expect("reads");
    let messages: Vec<&str> = import.notes.iter().map(|n| n.message.as_str()).collect();
    assert_eq!(messages.len(), 3, "{messages:#?}");
    // `default: nan` is read exactly, as `default = nan`.
    assert!(import.controllers[0].outputs[0].default.is_nan());
    assert!(messages
        .iter()
        .any(|m| m.contains("input `x`") && m.contains("clamped")));
    // An output's `lock-range: false` is read exactly, as `clamp = false`.
    assert!(!import.controllers[0].outputs[0].clamp);
    assert!(messages.iter().any(|m| m.contains("Bisector")));
    let c = &import.controllers[0];
    // fuzzylite 5's names: `activation` was the implication, `accumulation` the aggregation;
    // a defuzzifier without a resolution samples at pyfuzzylite 8's default, 1000, with a note
    // (fuzzylite 6 takes 100, but its writer always states the number).
    assert_eq!(c.operators.implication, fcl_lang::ir::Implication::Prod);
    assert_eq!(c.operators.aggregation, fcl_lang::ir::Aggregation::Max);
    assert_eq!(c.outputs[0].resolution, Some(1000));
    assert!(messages.iter().any(|m| m.contains("no resolution stated")));
    assert_eq!(c.rules[0].consequents[0].weight, 0.5);
}

/// One-line FLL, statements separated by `;` (fuzzylite's `FllExporter(indent, "; ")`), reads
/// as the same controller; a `;` inside a comment stays in the comment.
#[test]
fn semicolons_separate_statements() {
    let one_line = CLEAN.lines().map(str::trim).collect::<Vec<_>>().join("; ");
    let lines = fll::read(&SourceFile::new("lines.fll", CLEAN)).expect("reads");
    let joined = fll::read(&SourceFile::new("one.fll", one_line.as_str())).expect("reads");
    assert_eq!(
        fcl_lang::formats::fz::write_all(&lines),
        fcl_lang::formats::fz::write_all(&joined)
    );
    let commented = CLEAN.replace("Engine: clean", "# a doc; with a semicolon\nEngine: clean");
    let read = fll::read(&SourceFile::new("doc.fll", commented.as_str())).expect("reads");
    assert_eq!(read[0].doc, vec!["a doc; with a semicolon".to_string()]);
    // A statement without `:` is an error pointing at that statement, not the whole line.
    let broken = "Engine: e; oops; InputVariable: x";
    let errors = fll::read(&SourceFile::new("bad.fll", broken)).expect_err("refused");
    let syntax = errors
        .iter()
        .find(|d| d.code == Code::ImportSyntax)
        .expect("a syntax error");
    assert_eq!(&broken[syntax.span.range()], "oops");
}

/// A construct refused in every rule that uses it is one error, the other places as labels.
#[test]
fn a_construct_refused_in_several_rules_is_one_error() {
    let text = "Engine: negated
InputVariable: x
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: y
  range: 0 1
  defuzzifier: Centroid 100
  aggregation: Maximum
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: z
  range: 0 1
  defuzzifier: Centroid 100
  aggregation: Maximum
  term: lo Ramp 1 0
  term: hi Ramp 0 1
RuleBlock: r
  conjunction: Minimum
  implication: Minimum
  rule: if x is lo then y is hi
  rule: if x is hi then z is not hi
  rule: if x is lo or x is hi then z is not lo
  rule: if x is hi and x is lo then y is lo and z is not hi
";
    let errors = fll::read(&SourceFile::new("negated.fll", text)).expect_err("refused");
    assert_eq!(errors.len(), 1, "{errors:#?}");
    assert!(
        errors[0].message.contains("(3 places)"),
        "{}",
        errors[0].message
    );
    assert_eq!(errors[0].labels.len(), 2);
}

/// fuzzylite carries a conclusion's hedges on to the later conclusions of its rule: the reader
/// reads them so (with a note), and the writer splits a rule whose earlier conclusion is hedged,
/// so that the file means in fuzzylite what the `.fz` says.
#[test]
fn hedged_conclusions_survive_fll_both_ways() {
    let fz = "controller h {
        input x in [0, 1] { lo = ramp(1, 0)  hi = ramp(0, 1) }
        output y in [0, 1] { a = triangle(0, 0.5, 1)  resolution = 100 }
        output z in [0, 1] { b = triangle(0, 0.5, 1)  resolution = 100 }
        rules { if x is lo then y is very a, z is b }
    }";
    let c = fcl_lang::compile(&SourceFile::new("h.fz", fz)).expect("compiles");
    let text = fll::write(&c[0]).expect("writes");
    assert_eq!(text.matches("rule:").count(), 2, "{text}");
    let back = fll::read(&SourceFile::new("h.fll", text)).expect("reads");
    let hedges = |c: &fcl_lang::Controller| -> Vec<Vec<fcl_lang::ir::Hedge>> {
        c.rules
            .iter()
            .flat_map(|r| r.consequents.iter().map(|q| q.hedges.clone()))
            .collect()
    };
    assert_eq!(hedges(&back[0]), hedges(&c[0]));
    // Read as fuzzylite means it: `z` carries `very` from `y`.
    let carried = "Engine: h
InputVariable: x
  range: 0 1
  term: lo Ramp 1 0
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  term: a Triangle 0 0.5 1
OutputVariable: z
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  term: b Triangle 0 0.5 1
RuleBlock: r
  implication: Minimum
  rule: if x is lo then y is very a and z is b
";
    let import = fll::read_with_notes(&SourceFile::new("c.fll", carried)).expect("reads");
    let q = &import.controllers[0].rules[0].consequents;
    assert_eq!(q[1].hedges, vec![fcl_lang::ir::Hedge::Very]);
    assert!(import
        .notes
        .iter()
        .any(|n| n.message.contains("carries the hedges")));
}

/// pyfuzzylite 8's `juggler.fll` defines one term name nine times: its rules take the last
/// (fuzzylite 6 the first). The reader follows pyfuzzylite 8 and renames the earlier ones.
#[test]
fn a_term_defined_twice_is_the_last_for_the_rules_and_the_earlier_one_renamed() {
    let text = "Engine: twice
InputVariable: x
  range: 0 1
  term: low Ramp 1 0
  term: low Ramp 0 1
  term: low_2 Triangle 0 0.5 1
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: 0
  term: a Triangle 0 0.25 0.5
  term: a Triangle 0.5 0.75 1
RuleBlock: r
  conjunction: Minimum
  implication: Minimum
  rule: if x is low then y is a
";
    let import = fll::read_with_notes(&SourceFile::new("twice.fll", text)).expect("reads");
    let c = &import.controllers[0];
    let names: Vec<&str> = c.inputs[0].terms.iter().map(|t| t.name.as_str()).collect();
    // `low_2` is taken further down: the first `low` becomes `low_3`.
    assert_eq!(names, vec!["low_3", "low", "low_2"]);
    let outputs: Vec<&str> = c.outputs[0]
        .variable
        .terms
        .iter()
        .map(|t| t.name.as_str())
        .collect();
    assert_eq!(outputs, vec!["a_2", "a"]);
    // The rule reads the second `low` (rising) and concludes the second `a`.
    let q = &c.rules[0].consequents[0];
    assert_eq!(q.term.index(), 1);
    let y = fcl_lang::Engine::new(c).eval(&[0.9]).unwrap()[0];
    assert!(y > 0.5, "{y}");
    let renamed: Vec<&str> = import
        .notes
        .iter()
        .map(|n| n.message.as_str())
        .filter(|m| m.contains("is defined again below"))
        .collect();
    assert_eq!(renamed.len(), 2, "{:?}", import.notes);
}
