//! Issue 18 at the library level: inputs that used to crash, hang or answer wrong in silence.

use fcl_lang::formats::{fcl, fll};
use fcl_lang::limits::MAX_NESTING;
use fcl_lang::{compile, Diagnostic, SourceFile};

/// An FCL controller whose one rule has `condition` as its condition.
fn fcl_with(condition: &str) -> SourceFile {
    SourceFile::new(
        "deep.fcl",
        format!(
            "FUNCTION_BLOCK deep\nVAR_INPUT x : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n\
             FUZZIFY x\n TERM a := (0, 0) (1, 1);\n RANGE := (0 .. 1);\nEND_FUZZIFY\n\
             DEFUZZIFY y\n TERM b := (0, 0) (1, 1);\n METHOD : COG;\n DEFAULT := 0;\n \
             RANGE := (0 .. 1);\nEND_DEFUZZIFY\n\
             RULEBLOCK r\n AND : MIN;\n RULE 1 : IF {condition} THEN y IS b;\nEND_RULEBLOCK\n\
             END_FUNCTION_BLOCK\n"
        ),
    )
}

/// An FLL controller whose one rule has `condition` as its condition.
fn fll_with(condition: &str) -> SourceFile {
    SourceFile::new(
        "deep.fll",
        format!(
            "Engine: deep\nInputVariable: x\n  range: 0 1\n  term: a Ramp 0 1\n\
             OutputVariable: y\n  range: 0 1\n  defuzzifier: Centroid 100\n  aggregation: Maximum\n  default: 0\n  \
             term: b Ramp 0 1\nRuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n  \
             rule: if {condition} then y is b\n"
        ),
    )
}

fn nested(open: &str, close: &str, depth: usize, inner: &str) -> String {
    format!("{}{inner}{}", open.repeat(depth), close.repeat(depth))
}

/// The nesting refusal among the diagnostics, rendered.
fn refusal(file: &SourceFile, errors: &[Diagnostic]) -> String {
    let d = errors
        .iter()
        .find(|d| d.message.contains("nested"))
        .unwrap_or_else(|| panic!("no nesting refusal in {errors:?}"));
    let text = d.render_plain(file);
    assert!(
        text.contains(&format!("the limit is {MAX_NESTING}")),
        "{text}"
    );
    text
}

#[test]
fn fcl_deep_parentheses_are_refused_not_a_stack_overflow() {
    let file = fcl_with(&nested("(", ")", 4500, "x IS a"));
    let errors = fcl::read(&file).expect_err("refused");
    let text = refusal(&file, &errors);
    assert!(text.contains("condition nested 65 deep"), "{text}");
    assert!(text.contains("deep.fcl:16:"), "{text}");
}

#[test]
fn fcl_long_not_chains_are_refused_not_a_stack_overflow() {
    let file = fcl_with(&format!("{}x IS a", "NOT ".repeat(12_500)));
    let errors = fcl::read(&file).expect_err("refused");
    refusal(&file, &errors);
}

#[test]
fn fcl_65_nots_are_refused_as_fz_refuses_them_and_64_convert_to_valid_fz() {
    let file = fcl_with(&format!("{}x IS a", "NOT ".repeat(MAX_NESTING + 1)));
    let errors = fcl::read(&file).expect_err("refused");
    refusal(&file, &errors);
    let file = fcl_with(&format!("{}x IS a", "NOT ".repeat(MAX_NESTING)));
    let controllers = fcl::read(&file).expect("64 NOTs are within the limit");
    let fz = fcl_lang::formats::fz::write_all(&controllers);
    compile(&SourceFile::new("back.fz", fz)).expect("the written .fz compiles");
    // `NOT (...)` counts once, as `not (...)` does in `.fz`.
    let file = fcl_with(&format!(
        "{}x IS a{}",
        "NOT (".repeat(MAX_NESTING),
        ")".repeat(MAX_NESTING)
    ));
    fcl::read(&file).expect("64 `NOT (` groups are within the limit");
}

#[test]
fn fll_deep_parentheses_are_refused_not_a_stack_overflow() {
    let file = fll_with(&nested("(", ")", 8400, "x is a"));
    let errors = fll::read(&file).expect_err("refused");
    let text = refusal(&file, &errors);
    assert!(text.contains("deep.fll:14:"), "{text}");
    let file = fll_with(&nested("(", ")", MAX_NESTING, "x is a"));
    fll::read(&file).expect("64 groups are within the limit");
    let file = fll_with(&nested("(", ")", MAX_NESTING + 1, "x is a"));
    fll::read(&file).expect_err("65 are not");
}

#[test]
fn fz_refuses_with_the_same_words() {
    let text = format!(
        "controller c {{\n input x in [0, 1] {{ a = ramp(0, 1) }}\n \
         output y in [0, 1] {{ b = ramp(0, 1) }}\n rules {{ if {} then y is b }}\n}}\n",
        nested("(", ")", MAX_NESTING + 1, "x is a")
    );
    let file = SourceFile::new("deep.fz", text);
    let errors = compile(&file).expect_err("refused");
    let text = refusal(&file, &errors);
    assert!(text.contains("condition nested 65 deep"), "{text}");
}

const SMALL: &str = "controller c {\n    input x in [0, 1] {\n        a = ramp(0, 1)\n    }\n    \
    output y in [0, 1] {\n        b = triangle(0, 0.5, 1)\n    }\n    rules {\n        \
    if x is a then y is b\n    }\n}\n";

#[test]
fn a_range_whose_width_overflows_is_refused_not_a_panic() {
    let text = "controller c {\n input x in [-1e308, 1e308] { a = points((-1e308, 0), (0, 1), (1e308, 0)) }\n \
                output y in [0, 1] { b = ramp(0, 1) }\n rules { if x is a then y is b }\n}\n";
    let file = SourceFile::new("wide.fz", text);
    let errors = compile(&file).expect_err("refused");
    let d = errors
        .iter()
        .find(|d| d.code == fcl_lang::Code::BadRange)
        .expect("a range error");
    assert!(d.message.contains("too wide"), "{}", d.message);
    let rendered = d.render_plain(&file);
    assert!(rendered.contains("[-1e308, 1e308]"), "{rendered}");
    assert!(rendered.contains("wide.fz:2:"), "{rendered}");
    // The same refusal through FLL, whose reader shares the checks.
    let fll_text = "Engine: e\nInputVariable: x\n  range: -1e308 1e308\n  term: a Ramp 0 1\n\
                    OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  \
                    defuzzifier: Centroid 100\n  default: 0\n  term: b Ramp 0 1\n\
                    RuleBlock: r\n  implication: Minimum\n  rule: if x is a then y is b\n";
    let errors = fll::read(&SourceFile::new("wide.fll", fll_text)).expect_err("refused");
    assert!(
        errors.iter().any(|d| d.message.contains("too wide")),
        "{errors:?}"
    );
}

#[test]
fn points_have_membership_zero_at_nan() {
    let p = fcl_lang::ir::Shape::Points(vec![(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)]);
    assert_eq!(p.membership(f64::NAN), 0.0);
}

#[test]
fn cr_only_line_ends_count_as_lines_and_snippets_stay_short() {
    let broken = SMALL.replace("triangle(0, 0.5, 1)", "triangle(1, 0.5, 0)");
    for ending in ["\r", "\r\n", "\n"] {
        let file = SourceFile::new("cr.fz", broken.replace('\n', ending));
        let errors = compile(&file).expect_err("shape out of order");
        let text = errors[0].render_plain(&file);
        assert!(text.contains("cr.fz:6:13"), "{ending:?}: {text}");
        assert!(text.lines().count() < 10, "{ending:?}: {text}");
        assert!(text.len() < 600, "{ending:?}: {} bytes", text.len());
    }
}

#[test]
fn a_very_long_line_is_cut_around_the_error() {
    let padding = " ".repeat(100_000);
    let text = SMALL.replace(
        "b = triangle(0, 0.5, 1)",
        &format!("{padding}b = triangle(1, 0.5, 0){padding}"),
    );
    let file = SourceFile::new("long.fz", text);
    let errors = compile(&file).expect_err("shape out of order");
    let rendered = errors[0].render_plain(&file);
    assert!(rendered.len() < 1000, "{} bytes", rendered.len());
    assert!(rendered.contains("…"), "{rendered}");
    assert!(rendered.contains("triangle(1, 0.5, 0)"), "{rendered}");
    assert!(
        rendered.contains(&format!("long.fz:6:{}", 100_000 + 13)),
        "{rendered}"
    );
}

#[test]
fn a_leading_byte_order_mark_is_skipped_by_every_reader() {
    compile(&SourceFile::new("bom.fz", format!("\u{feff}{SMALL}"))).expect("compiles");
    let broken = "\u{feff}controller 1c {}";
    let errors = compile(&SourceFile::new("bom.fz", broken)).expect_err("bad name");
    let file = SourceFile::new("bom.fz", "\u{feff}controller 1c {}");
    assert!(
        errors[0].location(&file).ends_with(":1:12"),
        "{}",
        errors[0].location(&file)
    );
    let fcl_text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fcl/iec_valve.fcl"
    ))
    .expect("fixture");
    fcl::read(&SourceFile::new("bom.fcl", format!("\u{feff}{fcl_text}"))).expect("FCL reads");
    let fll_text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fll/drastic.fll"
    ))
    .expect("fixture");
    fll::read(&SourceFile::new("bom.fll", format!("\u{feff}{fll_text}"))).expect("FLL reads");
}

#[test]
fn numbers_print_short_with_exponents_and_read_back() {
    use fcl_lang::display::number;
    assert_eq!(number(1e308), "1e308");
    assert_eq!(number(-2.5e-7), "-2.5e-7");
    assert_eq!(number(0.1), "0.1");
    assert_eq!(number(123456.0), "123456");
    let text = SMALL
        .replace("[0, 1] {\n        b", "[-1e300, 1e300] {\n        b")
        .replace("triangle(0, 0.5, 1)", "triangle(-1e300, 0, 1e300)");
    let controllers = compile(&SourceFile::new("big.fz", text)).expect("compiles");
    let fz = fcl_lang::formats::fz::write_all(&controllers);
    assert!(fz.contains("[-1e300, 1e300]"), "{fz}");
    let again = compile(&SourceFile::new("again.fz", fz)).expect("re-reads");
    assert_eq!(again[0].outputs[0].variable.range.hi, 1e300);
    let fcl_text =
        fcl::write_dialect(&controllers[0], fcl::Dialect::JFuzzyLogic).expect("writes FCL");
    assert!(fcl_text.contains("1e300"), "{fcl_text}");
    assert!(fcl_text.len() < 2000, "{fcl_text}");
    let back = fcl::read(&SourceFile::new("big.fcl", fcl_text)).expect("FCL re-reads");
    assert_eq!(back[0].outputs[0].variable.range.hi, 1e300);
}

fn eval_one(text: &str, x: f64) -> f64 {
    let controllers = compile(&SourceFile::new("e.fz", text)).expect("compiles");
    fcl_lang::Engine::new(&controllers[0])
        .eval(&[x])
        .expect("evaluates")[0]
}

#[test]
fn a_narrow_set_in_a_wide_output_range_keeps_its_centroid() {
    for range in ["[-1e16, 1e16]", "[-1e300, 1e300]"] {
        let text = format!(
            "controller c {{\n input x in [0, 1] {{ a = ramp(0, 1) }}\n \
             output y in {range} {{ b = triangle(0, 1, 2)  default = 7 }}\n \
             rules {{ if x is a then y is b }}\n}}\n"
        );
        assert_eq!(eval_one(&text, 1.0), 1.0, "{range}");
    }
}

#[test]
fn an_infinite_sugeno_conclusion_is_clamped_and_nan_stays_the_default() {
    let text = "controller c {\n input x in [0, 2] { a = ramp(0, 1) }\n \
                output y in [0, 10] { t = linear(1e308 * x)  defuzzify = weighted_average  default = 3 }\n \
                rules { if x is a then y is t }\n}\n";
    assert_eq!(
        eval_one(text, 2.0),
        10.0,
        "2e308 is +inf, clamped to the range"
    );
    let text = text.replace("linear(1e308 * x)", "linear(-1e308 * x)");
    assert_eq!(eval_one(&text, 2.0), 0.0);
}

#[test]
fn a_term_touching_the_range_only_at_its_end_gives_the_default_and_the_lint_says_so() {
    let text = "controller c {\n input x in [0, 1] { a = ramp(0, 1) }\n \
                output y in [-1, 1] { e = triangle(1, 1, 2)  m = triangle(-1, 0, 1)  default = 0.25 }\n \
                rules { if x is a then y is e  if x is not a then y is m }\n}\n";
    assert_eq!(
        eval_one(text, 1.0),
        0.25,
        "a set with no area has no centroid"
    );
    let file = SourceFile::new("edge.fz", text);
    let report = fcl_lang::lint::check_source(&file, &fcl_lang::lint::Options::default());
    let n0204 = report
        .lints
        .iter()
        .find(|l| l.code == fcl_lang::lint::LintCode::OutputFlankClipped)
        .expect("FZN0204 fires");
    assert!(
        n0204.message.contains("takes its default 0.25"),
        "{}",
        n0204.message
    );
}

#[test]
fn a_rule_repeated_many_times_is_one_duplicate_lint_listing_every_copy_and_evaluates_once() {
    let copies = 20_000;
    let rules = "if x is a then y is b\n".repeat(copies);
    let text = format!(
        "controller c {{\n input x in [0, 1] {{ a = ramp(0, 1) }}\n \
         output y in [0, 1] {{ b = triangle(0, 0.5, 1) }}\n rules {{\n{rules} }}\n}}\n"
    );
    let file = SourceFile::new("many.fz", text.clone());
    let report = fcl_lang::lint::check_source(&file, &fcl_lang::lint::Options::default());
    let duplicates: Vec<_> = report
        .lints
        .iter()
        .filter(|l| l.code == fcl_lang::lint::LintCode::DuplicateRule)
        .collect();
    assert_eq!(duplicates.len(), 1);
    let lint = duplicates[0];
    assert!(
        lint.message.starts_with("rule 2 repeats"),
        "{}",
        lint.message
    );
    assert!(lint.message.contains("of rule 1 "), "{}", lint.message);
    // Every later copy is listed, in order, one per line of the file.
    assert_eq!(lint.also.len(), copies - 2);
    let lines: Vec<usize> = lint.also.iter().map(|s| file.line_col(s.start).0).collect();
    assert_eq!(lines[0], 7);
    assert!(lines.windows(2).all(|w| w[1] == w[0] + 1));
    let note = lint.note.as_deref().expect("a note names the other places");
    assert_eq!(
        note,
        format!(
            "the same at {} more places, on lines 7, 8, 9, 10, 11, ... {}",
            copies - 2,
            copies + 4
        )
    );
    // The whole report stays a few lines however many copies there are.
    let shown: String = report.lints.iter().map(|l| l.render_plain(&file)).collect();
    assert!(shown.lines().count() < 40, "{shown}");
    assert!(!report
        .lints
        .iter()
        .any(|l| l.code == fcl_lang::lint::LintCode::SubsumedRule));
    assert!((eval_one(&text, 1.0) - 0.5).abs() < 1e-12);
}

#[test]
fn lint_controller_gives_every_copy_of_a_rule_its_own_lint() {
    let text = "controller c {\n input x in [0, 1] { a = ramp(0, 1) }\n \
                output y in [0, 1] { b = triangle(0, 0.5, 1) c = ramp(0, 1) }\n rules {\n\
                if x is a then y is b\n\
                if x is a then y is b\n\
                if x is a then y is c\n\
                if x is a then y is b\n\
                if x is a then y is c\n }\n}\n";
    let file = SourceFile::new("copies.fz", text);
    let syntax = fcl_lang::parse::parse(&file).unwrap();
    let (controllers, errors) = fcl_lang::lower::lower(&syntax);
    assert!(errors.is_empty());
    let found: Vec<(String, usize)> =
        fcl_lang::lint::lint_controller(&controllers[0], &syntax.controllers[0])
            .into_iter()
            .filter(|l| l.message.starts_with("rule "))
            .map(|l| (l.message, file.line_col(l.span.start).0))
            .collect();
    let first = "rule 1 (`if x is a then y is b`)";
    let expected = [
        (
            format!("rule 2 repeats the conclusion `y is b` of {first}"),
            6,
        ),
        (
            format!("rule 4 repeats the conclusion `y is b` of {first}"),
            8,
        ),
        (
            format!("rule 3 concludes `y is c` where {first} concludes `y is b`"),
            7,
        ),
        (
            format!("rule 5 concludes `y is c` where {first} concludes `y is b`"),
            9,
        ),
    ];
    assert_eq!(found, expected);
}

#[test]
fn an_allow_or_deny_on_one_copy_of_a_rule_applies_to_that_copy_only() {
    let text = "controller c {\n input x in [0, 1] { a = ramp(0, 1) }\n \
                output y in [0, 1] { b = triangle(0, 0.5, 1) }\n rules {\n\
                if x is a then y is b\n\
                if x is a then y is b\n\
                // fuzzc: allow(FZW0401) kept on purpose\n\
                if x is a then y is b\n\
                if x is a then y is b\n\
                // fuzzc: deny(FZW0401)\n\
                if x is a then y is b\n\
                if x is a then y is b\n }\n}\n";
    let file = SourceFile::new("copies.fz", text);
    let report = fcl_lang::lint::check_source(&file, &fcl_lang::lint::Options::default());
    let found: Vec<(usize, &str, Vec<usize>)> = report
        .lints
        .iter()
        .filter(|l| l.code == fcl_lang::lint::LintCode::DuplicateRule)
        .map(|l| {
            let also = l.also.iter().map(|s| file.line_col(s.start).0).collect();
            (file.line_col(l.span.start).0, l.severity.as_str(), also)
        })
        .collect();
    // Rule 2 (line 6) is a warning that also lists line 9 and 12; the allowed copy (line 8) is
    // gone; the denied copy (line 11) is an error of its own.
    assert_eq!(
        found,
        vec![(6, "warning", vec![9, 12]), (11, "error", vec![])],
        "{report:?}"
    );
    // Each names its own rule: the copies are folded where they are found and unfolded here.
    let denied = report.lints.iter().find(|l| l.severity.as_str() == "error");
    assert!(
        denied.is_some_and(|l| l.message.starts_with("rule 5 repeats the conclusion")),
        "{denied:?}"
    );
    // Machine formats list the other places too: JSON in `also`, SARIF as related locations.
    let reports = [report];
    let json: serde_json::Value =
        serde_json::from_str(&fcl_lang::lint::json::to_json(&reports)).unwrap();
    let duplicates: Vec<&serde_json::Value> = json["files"][0]["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["code"] == "FZW0401")
        .collect();
    let first = duplicates[0];
    let lines: Vec<u64> = first["also"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["line"].as_u64().unwrap())
        .collect();
    assert_eq!(lines, [9, 12]);
    assert!(duplicates[1].get("also").is_none());
    let sarif: serde_json::Value =
        serde_json::from_str(&fcl_lang::lint::json::to_sarif(&reports, &[])).unwrap();
    let result = sarif["runs"][0]["results"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["ruleId"] == "FZW0401")
        .unwrap();
    // The label's place first, then the copies.
    let related = &result["relatedLocations"];
    assert_eq!(related[0]["message"]["text"], "first concluded here");
    assert_eq!(related[2]["physicalLocation"]["region"]["startLine"], 12);
}

#[test]
fn fcl_units_and_docs_that_fz_cannot_write_do_not_break_the_fz_written() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fuzz_corpus/fcl_unit_breaks_fz_write.fcl"
    );
    let text = std::fs::read_to_string(path).expect("corpus file");
    let controllers = fcl::read(&SourceFile::new("odd.fcl", text)).expect("reads");
    let fz = fcl_lang::formats::fz::write_all(&controllers);
    compile(&SourceFile::new("odd.fz", fz.clone())).expect("the written .fz compiles");
    // A CR-only FCL file: docs and comments end at the lone `\r`.
    let iec = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fcl/iec_valve.fcl"
    ))
    .expect("fixture")
    .replace("VAR_INPUT", "/// the inputs\nVAR_INPUT")
    .replace("    level : REAL;", "    level : REAL; // unit: m")
    .replace('\n', "\r");
    let controllers = fcl::read(&SourceFile::new("cr.fcl", iec)).expect("reads");
    assert_eq!(controllers[0].inputs[0].unit.as_deref(), Some("m"));
    let fz = fcl_lang::formats::fz::write_all(&controllers);
    compile(&SourceFile::new("cr.fz", fz)).expect("the written .fz compiles");
}

#[test]
fn imported_docs_with_a_lone_cr_write_valid_fz() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fuzz_corpus/fll_doc_with_cr.fll"
    );
    let text = std::fs::read_to_string(path).expect("corpus file");
    let controllers = fll::read(&SourceFile::new("doc.fll", text)).expect("reads");
    let fz = fcl_lang::formats::fz::write_all(&controllers);
    compile(&SourceFile::new("doc.fz", fz)).expect("the written .fz compiles");
}

#[test]
fn a_rule_concluding_one_output_twice_writes_as_rules_that_read_back_the_same() {
    // FLL allows `then y is lo and y is hi`; `.fz` refuses it (FZE0304), so the writer splits it.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fuzz_corpus/fll_one_output_twice.fll"
    );
    let text = std::fs::read_to_string(path).expect("corpus file");
    let imported = fll::read(&SourceFile::new("twice.fll", text)).expect("reads");
    assert_eq!(imported[0].rules.len(), 1);
    let fz = fcl_lang::formats::fz::write_all(&imported);
    assert!(
        fz.contains("if x is a then y is lo\n") && fz.contains("if x is a then y is hi\n"),
        "{fz}"
    );
    let reread = compile(&SourceFile::new("twice.fz", fz.as_str())).expect("the .fz compiles");
    assert_eq!(reread[0].rules.len(), 2);
    let (a, b) = (
        fcl_lang::Engine::new(&imported[0]),
        fcl_lang::Engine::new(&reread[0]),
    );
    for i in 0..=20 {
        let x = f64::from(i) / 20.0;
        let (ya, yb) = (a.eval(&[x]).unwrap()[0], b.eval(&[x]).unwrap()[0]);
        // `default: nan`: NaN where no rule fires, in both readings.
        assert!(
            ya == yb || (ya.is_nan() && yb.is_nan()),
            "x = {x}: {ya} vs {yb}"
        );
    }
}

#[test]
fn copies_of_a_rule_are_compared_once_and_each_copy_is_still_reported() {
    // Rule 1 is more general than rule 2, which is pasted three times; rule 5 has rule 2's
    // condition written another way round, rule 6 the same propositions with a hedge on the
    // conclusion (another class: neither a copy of rule 2 nor subsumed by rule 1).
    let text = "controller c {\n input x in [0, 1] { a = ramp(0, 1) }\n \
                input z in [0, 1] { p = ramp(0, 1) }\n \
                output y in [0, 1] { b = triangle(0, 0.5, 1) }\n rules {\n\
                if x is a then y is b\n\
                if x is a and z is p then y is b\n\
                if x is a and z is p then y is b\n\
                if x is a and z is p then y is b\n\
                if z is p and x is a then y is b\n\
                if x is a and z is p then y is very b\n }\n}\n";
    let file = SourceFile::new("classes.fz", text);
    let report = fcl_lang::lint::check_source(&file, &fcl_lang::lint::Options::default());
    let lines = |code| -> Vec<usize> {
        report
            .lints
            .iter()
            .filter(|l| l.code == code)
            .map(|l| file.line_col(l.span.start).0)
            .collect()
    };
    assert_eq!(
        lines(fcl_lang::lint::LintCode::SubsumedRule),
        vec![7, 8, 9, 10],
        "{report:?}"
    );
    let duplicates: Vec<&fcl_lang::lint::Lint> = report
        .lints
        .iter()
        .filter(|l| l.code == fcl_lang::lint::LintCode::DuplicateRule)
        .collect();
    // Rules 3 and 4 are written like rule 2, rule 5 is equivalent, rule 6 concludes a hedged
    // `b` (weaker under `max`): one finding at rule 3, three more places.
    assert_eq!(duplicates.len(), 1, "{report:?}");
    assert_eq!(
        duplicates[0].primary_label,
        "same condition, same conclusion"
    );
    let also: Vec<usize> = duplicates[0]
        .also
        .iter()
        .map(|s| file.line_col(s.start).0)
        .collect();
    assert_eq!(also, vec![9, 10, 11]);
    let equivalent = fcl_lang::lint::check_source(
        &SourceFile::new(
            "equivalent.fz",
            "controller c {\n input x in [0, 1] { a = ramp(0, 1) }\n \
             input z in [0, 1] { p = ramp(0, 1) }\n \
             output y in [0, 1] { b = triangle(0, 0.5, 1) }\n rules {\n\
             if x is a and z is p then y is b\n\
             if z is p and x is a then y is b\n }\n}\n",
        ),
        &fcl_lang::lint::Options::default(),
    );
    let primaries: Vec<&str> = equivalent
        .lints
        .iter()
        .filter(|l| l.code == fcl_lang::lint::LintCode::DuplicateRule)
        .map(|l| l.primary_label.as_str())
        .collect();
    assert_eq!(primaries, vec!["an equivalent condition, same conclusion"]);
}
