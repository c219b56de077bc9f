//! jFuzzyLogic conformance: its own FCL files and stored outputs, read in place from
//! `../shared/conformance/jfuzzylogic` (see SOURCE.md there; not copied into the project).
//!
//! Every file is imported with [`fcl_lang::formats::fcl::read`] and evaluated by the exact
//! engine at the stored inputs, and the result is compared with jFuzzyLogic's to the tolerance
//! jFuzzyLogic's own tests use: 0.001 absolute for `tipper.txt`, `round(tip * 100)` equal for
//! `junit_tipper.txt`. Beside the exact engine, the test recomputes jFuzzyLogic's own sampled
//! centroid (1000 left ends `min + i * step`, `x += step`) from the same IR, to show that what
//! remains between the two is that sampling and nothing else.
//! `cargo test -p fcl-lang --test integration jfuzzylogic:: -- --nocapture` prints the table.

use std::path::PathBuf;

use fcl_lang::engine::numeric::aggregated;
use fcl_lang::engine::Activation;
use fcl_lang::formats::fcl;
use fcl_lang::ir::{Controller, Defuzzifier};
use fcl_lang::{Engine, SourceFile};

/// Where the shared conformance folder is: `$FUZZY_JFUZZYLOGIC_DIR`, else beside the checkout
/// (`../shared/...` from the project root, as on the development machine), else the
/// workplace's fixed `/work/shared/...` (a CI clone may live elsewhere).
fn find_dir() -> Option<PathBuf> {
    let candidates = [
        std::env::var_os("FUZZY_JFUZZYLOGIC_DIR").map(PathBuf::from),
        Some(
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/conformance/jfuzzylogic"),
        ),
        Some(PathBuf::from("/work/shared/conformance/jfuzzylogic")),
    ];
    candidates
        .into_iter()
        .flatten()
        .find(|d| d.join("SOURCE.md").is_file())
}

/// The folder, or `None` after saying loudly that the tests are skipped: the files are not
/// ours to copy into the project, so a machine without them cannot run this comparison.
fn available() -> Option<PathBuf> {
    let dir = find_dir();
    if dir.is_none() {
        eprintln!(
            "SKIPPED: jFuzzyLogic conformance files not found (set FUZZY_JFUZZYLOGIC_DIR, or put \
             them at ../shared/conformance/jfuzzylogic beside the checkout)"
        );
    }
    dir
}

fn dir() -> PathBuf {
    find_dir().expect("checked by available()")
}

fn load(name: &str) -> Controller {
    let path = dir().join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let file = SourceFile::new(name, text);
    match fcl::read(&file) {
        Ok(mut controllers) => {
            assert_eq!(controllers.len(), 1, "{name}: one function block");
            controllers.remove(0)
        }
        Err(errors) => panic!(
            "{name} cannot be imported:\n{}",
            fcl_lang::diag::render_all_plain(&errors, &file)
        ),
    }
}

/// jFuzzyLogic's centroid: the aggregated set at `x = min + i * step` (accumulated as
/// `x += step`), `i = 0..999`, over the output's universe.
fn jfuzzylogic_centroid(c: &Controller, inputs: &[f64]) -> f64 {
    let engine = Engine::new(c);
    let eval = engine.eval_traced(inputs).unwrap();
    let o = &c.outputs[0];
    assert_eq!(o.defuzzifier, Defuzzifier::Centroid);
    let mut acts = Vec::new();
    for (rule, strength) in c.rules.iter().zip(&eval.rule_strengths) {
        for q in &rule.consequents {
            let degree = strength * q.weight;
            if degree > 0.0 {
                acts.push(Activation {
                    shape: &o.variable.terms[q.term.index()].shape,
                    degree,
                });
            }
        }
    }
    let (lo, hi) = (o.variable.range.lo, o.variable.range.hi);
    let step = (hi - lo) / 1000.0;
    let (mut x, mut sum, mut weighted) = (lo, 0.0, 0.0);
    for _ in 0..1000 {
        let m = aggregated(x, &acts, c.operators.implication, c.operators.aggregation);
        sum += m;
        weighted += x * m;
        x += step;
    }
    if sum > 0.0 {
        weighted / sum
    } else {
        o.default
    }
}

struct Row {
    file: &'static str,
    rows: usize,
    exact: f64,
    sampled: f64,
    range: f64,
    tolerance: &'static str,
    pass: bool,
}

/// `service<TAB>food<TAB>tip` lines, full precision; tolerance 0.001 (jFuzzyLogic's EPSILON).
fn check_tipper() -> Row {
    let c = load("tipper.fcl");
    let text = std::fs::read_to_string(dir().join("tipper.txt")).unwrap();
    let engine = Engine::new(&c);
    let (mut rows, mut exact, mut sampled) = (0, 0.0f64, 0.0f64);
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let v: Vec<f64> = line
            .split('\t')
            .map(|f| f.trim().parse().unwrap())
            .collect();
        let ours = engine.eval(&v[..2]).unwrap()[0];
        exact = exact.max((ours - v[2]).abs());
        sampled = sampled.max((jfuzzylogic_centroid(&c, &v[..2]) - v[2]).abs());
        rows += 1;
    }
    Row {
        file: "tipper.fcl",
        rows,
        exact,
        sampled,
        range: c.outputs[0].variable.range.width(),
        tolerance: "|diff| <= 0.001",
        pass: rows == 121 && exact <= 0.001,
    }
}

/// Header line, then `service food tip` as integers x100; jFuzzyLogic checks round(tip * 100).
fn check_junit_tipper() -> Row {
    let c = load("junit_tipper.fcl");
    let text = std::fs::read_to_string(dir().join("junit_tipper.txt")).unwrap();
    let engine = Engine::new(&c);
    let (mut rows, mut exact, mut sampled, mut pass) = (0, 0.0f64, 0.0f64, true);
    for line in text.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let v: Vec<i64> = line
            .split('\t')
            .map(|f| f.trim().parse().unwrap())
            .collect();
        let inputs = [v[0] as f64 / 100.0, v[1] as f64 / 100.0];
        let ours = engine.eval(&inputs).unwrap()[0];
        let stored = v[2] as f64 / 100.0;
        if (ours * 100.0).round() as i64 != v[2] {
            pass = false;
            eprintln!("junit_tipper: tip{inputs:?} = {ours}, jFuzzyLogic rounds to {stored}");
        }
        exact = exact.max((ours - stored).abs());
        sampled = sampled.max((jfuzzylogic_centroid(&c, &inputs) - stored).abs());
        rows += 1;
    }
    Row {
        file: "junit_tipper.fcl",
        rows,
        exact,
        sampled,
        range: c.outputs[0].variable.range.width(),
        tolerance: "round(tip*100) equal",
        pass: pass && rows == 100,
    }
}

#[test]
fn jfuzzylogic_stored_results_agree() {
    if available().is_none() {
        return;
    }
    let rows = [check_tipper(), check_junit_tipper()];
    println!(
        "\n{:<18} {:>5} {:>14} {:>14} {:>22} {:>6}",
        "file", "rows", "exact/range", "sampled/range", "tolerance", "result"
    );
    for r in &rows {
        println!(
            "{:<18} {:>5} {:>14.3e} {:>14.3e} {:>22} {:>6}",
            r.file,
            r.rows,
            r.exact / r.range,
            r.sampled / r.range,
            r.tolerance,
            if r.pass { "pass" } else { "FAIL" }
        );
    }
    println!("(max |ours - jFuzzyLogic| / output range; `sampled` is jFuzzyLogic's left-end sampling recomputed on our IR)");
    // junit_tipper's stored values are rounded to 0.01, so only tipper.txt measures sampling.
    assert!(
        rows[0].sampled < 1e-12,
        "left-end sampling reproduces tipper.txt: {}",
        rows[0].sampled
    );
    for r in &rows {
        assert!(r.pass, "{} disagrees with jFuzzyLogic", r.file);
    }
}

#[test]
fn every_fcl_file_there_is_imported() {
    if available().is_none() {
        return;
    }
    let mut names: Vec<String> = std::fs::read_dir(dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".fcl"))
        .collect();
    names.sort();
    assert!(names.len() >= 3, "{names:?}");
    for name in &names {
        let c = load(name);
        assert_eq!(c.name, "tipper");
        assert_eq!(c.inputs.len(), 2);
        assert_eq!(c.outputs[0].variable.range.lo, 0.0);
        assert_eq!(c.outputs[0].variable.range.hi, 30.0);
    }
}

/// tipper_with.fcl has no stored results: its weights are read as written, and each weight
/// scales its rule's activation exactly as jFuzzyLogic does (`degreeOfSupport *= weight`).
#[test]
fn rule_weights_are_read() {
    if available().is_none() {
        return;
    }
    let with = load("tipper_with.fcl");
    let weights: Vec<f64> = with.rules.iter().map(|r| r.consequents[0].weight).collect();
    assert_eq!(weights, [0.8, 0.5, 0.9]);
    let engine = Engine::new(&with);
    let eval = engine.eval_traced(&[2.0, 8.0]).unwrap();
    // service 2: poor 0.5, good 1/3; food 8: delicious 0.5: rules fire at 0.5, 1/3, 0.
    assert_eq!(eval.rule_strengths, [0.5, 1.0 / 3.0, 0.0]);
    assert_eq!(eval.term_activations[0], [0.5 * 0.8, 1.0 / 3.0 * 0.5, 0.0]);
}
