//! Defects that the class analysis alone missed (issue 16, items 1 and 2): each is found, at the right
//! place, with a witness that the reference engine confirms.

use fcl_lang::lint::{check_source, Lint, LintCode, Options};
use fcl_lang::{compile, Engine, SourceFile};

fn lints(text: &str) -> (Vec<Lint>, SourceFile) {
    let file = SourceFile::new("planted.fz", text);
    let report = check_source(&file, &Options::default());
    assert!(report.errors.is_empty(), "{}", report.render_plain());
    (report.lints, file)
}

fn find(lints: &[Lint], code: LintCode) -> &Lint {
    lints
        .iter()
        .find(|l| l.code == code)
        .unwrap_or_else(|| panic!("no {code} in {lints:#?}"))
}

/// The witness as the engine's input vector, and the engine's trace there.
fn at_witness(text: &str, lint: &Lint) -> fcl_lang::Evaluation {
    let controllers = compile(&SourceFile::new("planted.fz", text)).expect("compiles");
    let c = &controllers[0];
    assert_eq!(
        lint.witness.len(),
        c.inputs.len(),
        "a value for every input"
    );
    let x: Vec<f64> = c
        .inputs
        .iter()
        .map(|v| {
            let (_, value) = lint
                .witness
                .iter()
                .find(|(name, _)| *name == v.name)
                .expect("named");
            assert!(
                v.range.lo <= *value && *value <= v.range.hi,
                "inside the range"
            );
            *value
        })
        .collect();
    Engine::new(c).eval_traced(&x).expect("evaluates")
}

const LUKASIEWICZ_TABLE: &str = "controller c {
    and = lukasiewicz
    input e in [-1, 1] { n = triangle(-1, -1, 0.2)  z = triangle(-1, 0.2, 1)  p = triangle(0.2, 1, 1) }
    input d in [-1, 1] { n = triangle(-1, -1, 0.3)  z = triangle(-1, 0.3, 1)  p = triangle(0.3, 1, 1) }
    output u in [-1, 1] { neg = triangle(-1, -1, 0)  zero = triangle(-1, 0, 1)  pos = triangle(0, 1, 1) }
    table u(e, d) {
           n     z     p
        n: neg   neg   zero
        z: neg   zero  pos
        p: zero  pos   pos
    }
}";

#[test]
fn a_gap_under_lukasiewicz_is_found_with_a_point_where_nothing_fires() {
    let (found, _) = lints(LUKASIEWICZ_TABLE);
    let gap = find(&found, LintCode::CoverageGap);
    let trace = at_witness(LUKASIEWICZ_TABLE, gap);
    assert!(trace.rule_strengths.iter().all(|s| *s == 0.0), "{trace:?}");
    assert_eq!(trace.outputs[0], 0.0, "the default");
    // The same table under min has no gap: the analysis is exact there and says nothing more.
    let (found, _) = lints(&LUKASIEWICZ_TABLE.replace("and = lukasiewicz", "and = min"));
    assert!(found
        .iter()
        .all(|l| l.code != LintCode::CoverageGap && l.code != LintCode::CoverageApproximate));
}

#[test]
fn a_rule_that_always_fires_is_reported_at_its_condition() {
    let text = "controller c {
    input e in [0, 10] { n = triangle(0, 0, 5)  z = triangle(0, 5, 10)  p = triangle(5, 10, 10) }
    output y in [0, 1] { a = triangle(0, 0, 1)  b = triangle(0, 1, 1) }
    rules {
        if e is n then y is a
        if e is z then y is a
        if e is p then y is b
        if e is not n or e is not p then y is b
    }
}";
    let (found, file) = lints(text);
    let always = find(&found, LintCode::AlwaysFires);
    assert_eq!(file.line_col(always.span.start).0, 8);
    assert!(always.message.contains("rule 4"), "{}", always.message);
    // Every input gives it strength 1.
    let c = &compile(&file).expect("compiles")[0];
    for k in 0..=100 {
        let trace = Engine::new(c)
            .eval_traced(&[k as f64 / 10.0])
            .expect("evaluates");
        assert_eq!(trace.rule_strengths[3], 1.0);
    }
}

#[test]
fn a_contradiction_through_de_morgan_is_seen() {
    let text = "controller c {
    input e in [-1, 1] { n = triangle(-1, -1, 0.5)  p = triangle(-0.5, 1, 1) }
    input d in [-1, 1] { n = triangle(-1, -1, 0.5)  p = triangle(-0.5, 1, 1) }
    output u in [-1, 1] { neg = triangle(-1, -1, 0)  pos = triangle(0, 1, 1) }
    rules {
        if e is p and d is p then u is pos
        if e is n or d is n then u is neg
        if not (e is not p or d is not p) then u is neg
    }
}";
    let (found, file) = lints(text);
    let contradiction = find(&found, LintCode::ContradictoryRules);
    assert_eq!(file.line_col(contradiction.span.start).0, 8);
    assert_eq!(
        contradiction.primary_label,
        "an equivalent condition, different term"
    );
    // Under operators that are not dual, De Morgan does not hold and nothing is claimed.
    let (found, _) = lints(&text.replace("rules {", "and = prod  or = max  rules {"));
    assert!(found.iter().all(|l| l.code != LintCode::ContradictoryRules));
}

#[test]
fn an_output_decided_by_gaussian_tails_is_reported_with_its_weakest_point() {
    let text = include_str!("lint/W0105_triggers.fz");
    let (found, _) = lints(text);
    let weak = find(&found, LintCode::WeakDecision);
    let trace = at_witness(text, weak);
    let strongest = trace.rule_strengths.iter().copied().fold(0.0, f64::max);
    assert!(strongest > 0.0 && strongest < 0.01, "{strongest}");
    // The witness is the missing cell's corner.
    let at: Vec<f64> = weak.witness.iter().map(|(_, x)| *x).collect();
    assert_eq!(at, [1.0, -1.0]);
    // A lower threshold, or 0, turns it off.
    let file = SourceFile::new("planted.fz", text);
    for threshold in [0.001, 0.0] {
        let options = Options {
            weak_below: Some(threshold),
            ..Options::default()
        };
        let report = check_source(&file, &options);
        assert!(report
            .lints
            .iter()
            .all(|l| l.code != LintCode::WeakDecision));
    }
}

#[test]
fn the_weak_decision_search_stays_within_its_budget_on_many_inputs() {
    // 16 curved inputs: a full grid would be 49^16 points; the search thins it to its budget.
    let inputs: String = (0..16)
        .map(|i| format!("input x{i} in [0, 1] {{ a = gauss(0, 0.3)  b = gauss(1, 0.3) }}\n"))
        .collect();
    let rules: String = (0..16)
        .map(|i| format!("if x{i} is a then y is lo\n"))
        .collect();
    let text = format!(
        "controller c {{ {inputs} output y in [0, 1] {{ lo = triangle(0, 0, 1)  hi = triangle(0, 1, 1) }}
         rules {{ {rules} if x0 is b then y is hi }} }}"
    );
    let (found, _) = lints(&text);
    // Every x at 1 leaves only `x0 is b` strong, so nothing is weak; the check ends.
    assert!(
        found.iter().all(|l| l.code != LintCode::CoverageGap),
        "{found:#?}"
    );
}
