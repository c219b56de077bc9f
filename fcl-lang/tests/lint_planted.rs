//! Planted faults: random controllers (Ruspini partitions of triangles, the full rule table)
//! are clean; with a gap, a contradiction or an unused term planted, the linter reports it, and
//! the witness it gives for a gap is a point where the engine fires no rule.

use fcl_lang::lint::{check_source, FileReport, LintCode, Options};
use fcl_lang::{compile, Engine, SourceFile};
use proptest::prelude::*;

/// A random controller: per input the peaks of its terms (integers, increasing), and the
/// number of output terms.
#[derive(Debug, Clone)]
struct Shape {
    peaks: Vec<Vec<i32>>,
    outputs: usize,
}

fn shape() -> impl Strategy<Value = Shape> {
    prop::collection::vec(prop::collection::vec(1..=4i32, 1..=4), 1..=3).prop_flat_map(|gaps| {
        let peaks: Vec<Vec<i32>> = gaps
            .iter()
            .map(|g| {
                std::iter::once(0)
                    .chain(g.iter().scan(0, |acc, d| {
                        *acc += d;
                        Some(*acc)
                    }))
                    .collect()
            })
            .collect();
        let fewest = peaks.iter().map(Vec::len).min().unwrap_or(2);
        (Just(peaks), 2..=fewest.max(2)).prop_map(|(peaks, outputs)| Shape { peaks, outputs })
    })
}

fn triangles(peaks: &[i32]) -> Vec<String> {
    (0..peaks.len())
        .map(|j| {
            let a = peaks[j.saturating_sub(1)];
            let c = peaks[(j + 1).min(peaks.len() - 1)];
            format!("t{j} = triangle({a}, {}, {c})", peaks[j])
        })
        .collect()
}

/// One rule per combination of input terms: `(inputs' term indices, output term)`.
fn table(s: &Shape) -> Vec<(Vec<usize>, usize)> {
    let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
    for p in &s.peaks {
        rows = rows
            .into_iter()
            .flat_map(|r| {
                (0..p.len()).map(move |j| {
                    let mut r = r.clone();
                    r.push(j);
                    r
                })
            })
            .collect();
    }
    rows.into_iter()
        .map(|r| {
            let out = r.iter().sum::<usize>() % s.outputs;
            (r, out)
        })
        .collect()
}

fn text(s: &Shape, rules: &[String], extra_term: Option<usize>) -> String {
    let mut t = String::from("controller planted {\n");
    for (i, p) in s.peaks.iter().enumerate() {
        let mut terms = triangles(p);
        if extra_term == Some(i) {
            terms.push(format!(
                "extra = triangle(0, {}, {})",
                p[p.len() - 1],
                p[p.len() - 1]
            ));
        }
        t.push_str(&format!(
            "    input x{i} in [0, {}] {{ {} }}\n",
            p[p.len() - 1],
            terms.join("  ")
        ));
    }
    let out: Vec<i32> = (0..s.outputs as i32).collect();
    t.push_str(&format!(
        "    output y in [0, {}] {{ {} }}\n    rules {{\n",
        s.outputs - 1,
        triangles(&out).join("  ")
    ));
    for r in rules {
        t.push_str(&format!("        {r}\n"));
    }
    t.push_str("    }\n}\n");
    t
}

fn rule(condition: &[String], out: usize) -> String {
    format!("if {} then y is t{out}", condition.join(" and "))
}

fn propositions(terms: &[usize]) -> Vec<String> {
    terms
        .iter()
        .enumerate()
        .map(|(i, j)| format!("x{i} is t{j}"))
        .collect()
}

fn check(text: &str) -> FileReport {
    let report = check_source(&SourceFile::new("planted.fz", text), &Options::default());
    assert!(
        report.errors.is_empty(),
        "{}\n{text}",
        report.render_plain()
    );
    report
}

fn has(report: &FileReport, code: LintCode) -> bool {
    report.lints.iter().any(|l| l.code == code)
}

/// The witness of every FZW0101, from its structured field (the help line names the same point).
fn witnesses(report: &FileReport, inputs: usize) -> Vec<Vec<f64>> {
    report
        .lints
        .iter()
        .filter(|l| l.code == LintCode::CoverageGap)
        .map(|l| {
            let mut x = vec![f64::NAN; inputs];
            for (name, value) in &l.witness {
                let i: usize = name
                    .trim_start_matches('x')
                    .parse()
                    .expect("an input index");
                x[i] = *value;
                // The help names it (the exact analysis) or the message does (a search).
                let help = l.help.as_deref().expect("a help line");
                let named = format!("{name} = {value}");
                assert!(
                    help.contains(&named) || l.message.contains(&named),
                    "{help}"
                );
            }
            x
        })
        .collect()
}

fn assert_no_rule_fires(text: &str, x: &[f64]) {
    let controllers = compile(&SourceFile::new("planted.fz", text)).expect("compiles");
    let evaluation = Engine::new(&controllers[0])
        .eval_traced(x)
        .expect("evaluates");
    assert!(
        evaluation.rule_strengths.iter().all(|s| *s == 0.0),
        "a rule fires at the witness {x:?}: {:?}",
        evaluation.rule_strengths
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn complete_tables_are_clean(s in shape()) {
        let rules: Vec<String> = table(&s).iter().map(|(r, o)| rule(&propositions(r), *o)).collect();
        let report = check(&text(&s, &rules, None));
        for code in [LintCode::CoverageGap, LintCode::NeverFires, LintCode::PartitionHole,
                     LintCode::UnusedTerm, LintCode::DuplicateRule, LintCode::ContradictoryRules,
                     LintCode::SubsumedRule] {
            prop_assert!(!has(&report, code), "{code}:\n{}", report.render_plain());
        }
    }

    /// Deleting every rule about one term leaves a gap at its peak, where no other term of that
    /// input is positive.
    #[test]
    fn a_deleted_row_is_a_gap(s in shape(), pick in any::<prop::sample::Index>(), term in any::<prop::sample::Index>()) {
        let input = pick.index(s.peaks.len());
        let j = term.index(s.peaks[input].len());
        let rules: Vec<String> = table(&s)
            .iter()
            .filter(|(r, _)| r[input] != j)
            .map(|(r, o)| rule(&propositions(r), *o))
            .collect();
        prop_assume!(!rules.is_empty());
        let text = text(&s, &rules, None);
        let report = check(&text);
        prop_assert!(has(&report, LintCode::CoverageGap), "{}", report.render_plain());
        for x in witnesses(&report, s.peaks.len()) {
            assert_no_rule_fires(&text, &x);
        }
    }

    /// `very t and not t` is 0 where `t` is 1: a gap exactly at the term's peak (a point cell),
    /// found through hedges and `not`.
    #[test]
    fn a_hedged_contradiction_is_a_point_gap(s in shape(), pick in any::<prop::sample::Index>(), term in any::<prop::sample::Index>()) {
        let input = pick.index(s.peaks.len());
        let j = term.index(s.peaks[input].len());
        let rules: Vec<String> = table(&s)
            .iter()
            .map(|(r, o)| {
                let mut p = propositions(r);
                if r[input] == j {
                    p[input] = format!("x{input} is very t{j} and not (x{input} is t{j})");
                }
                rule(&p, *o)
            })
            .collect();
        let text = text(&s, &rules, None);
        let report = check(&text);
        prop_assert!(has(&report, LintCode::CoverageGap), "{}", report.render_plain());
        let witnesses = witnesses(&report, s.peaks.len());
        prop_assert!(witnesses.iter().any(|x| x[input] == f64::from(s.peaks[input][j])));
        for x in witnesses {
            assert_no_rule_fires(&text, &x);
        }
    }

    #[test]
    fn a_contradiction_is_reported(s in shape(), pick in any::<prop::sample::Index>()) {
        let table = table(&s);
        let (r, o) = &table[pick.index(table.len())];
        let mut rules: Vec<String> = table.iter().map(|(r, o)| rule(&propositions(r), *o)).collect();
        let mut swapped = propositions(r);
        swapped.reverse(); // the same condition written in another order
        rules.push(rule(&swapped, (o + 1) % s.outputs));
        let report = check(&text(&s, &rules, None));
        prop_assert!(has(&report, LintCode::ContradictoryRules), "{}", report.render_plain());
    }

    #[test]
    fn an_unused_term_is_reported(s in shape(), pick in any::<prop::sample::Index>()) {
        let input = pick.index(s.peaks.len());
        let rules: Vec<String> = table(&s).iter().map(|(r, o)| rule(&propositions(r), *o)).collect();
        let report = check(&text(&s, &rules, Some(input)));
        let unused: Vec<&str> = report
            .lints
            .iter()
            .filter(|l| l.code == LintCode::UnusedTerm)
            .map(|l| l.message.as_str())
            .collect();
        let expected = format!("term `extra` of input `x{input}` is not used by any rule");
        prop_assert_eq!(unused, vec![expected.as_str()]);
    }
}

/// A random condition over two inputs of three terms each, as `.fz` text.
fn condition() -> impl Strategy<Value = String> {
    let leaf = (
        0..2usize,
        0..3usize,
        prop::sample::select(vec![
            "",
            "not ",
            "very ",
            "somewhat ",
            "extremely ",
            "not very ",
        ]),
    )
        .prop_map(|(i, t, hedge)| format!("x{i} is {hedge}t{t}"));
    leaf.prop_recursive(3, 12, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a}) and ({b})")),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a}) or ({b})")),
            inner.prop_map(|a| format!("not ({a})")),
        ]
    })
}

/// Random terms on [0, 6]: triangles and trapezoids with integer corners, sometimes leaving holes.
fn input_terms() -> impl Strategy<Value = Vec<String>> {
    prop::collection::vec((0..=6i32, 0..=3i32, 0..=2i32, 0..=3i32), 3).prop_map(|ts| {
        ts.iter()
            .enumerate()
            .map(|(j, (a, rise, top, fall))| {
                let (b, c) = (a + rise, a + rise + top);
                let d = (c + fall).max(a + 1);
                format!("t{j} = trapezoid({a}, {b}, {}, {d})", c.min(d))
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Every reported gap's witness fires no rule, and when no gap is reported, no sampled
    /// point is without a firing rule (for the operators whose result class the analysis
    /// decides exactly).
    #[test]
    fn coverage_agrees_with_the_engine(
        terms in prop::collection::vec(input_terms(), 2),
        conditions in prop::collection::vec(condition(), 1..6),
        ops in prop::sample::select(vec![
            ("min", "max"), ("prod", "probsum"), ("einstein", "einstein_sum"),
            ("hamacher", "hamacher_sum"), ("lukasiewicz", "bounded_sum"), ("drastic", "drastic_sum"),
            ("nilpotent", "nilpotent_max"),
        ]),
    ) {
        let mut text = String::from("controller random {\n");
        for (i, t) in terms.iter().enumerate() {
            text.push_str(&format!("    input x{i} in [0, 6] {{ {} }}\n", t.join("  ")));
        }
        text.push_str(&format!(
            "    output y in [0, 1] {{ a = triangle(0, 0, 1)  b = triangle(0, 1, 1) }}\n    and = {}  or = {}\n    rules {{\n",
            ops.0, ops.1
        ));
        for (k, c) in conditions.iter().enumerate() {
            text.push_str(&format!("        if {c} then y is {}\n", if k % 2 == 0 { "a" } else { "b" }));
        }
        text.push_str("    }\n}\n");
        let report = check(&text);
        let controllers = compile(&SourceFile::new("random.fz", text.as_str())).expect("compiles");
        let engine = Engine::new(&controllers[0]);
        let gaps = witnesses(&report, 2);
        for x in &gaps {
            let strengths = engine.eval_traced(x).expect("evaluates").rule_strengths;
            // Exact arithmetic says 0; hamacher_sum and friends may leave a 1e-16 residue.
            prop_assert!(strengths.iter().all(|s| *s <= 1e-12), "fires at {x:?}: {strengths:?}\n{text}");
        }
        let class_exact = matches!(ops.0, "min" | "prod" | "einstein" | "hamacher");
        if gaps.is_empty() && class_exact {
            for i in 0..=60 {
                for j in 0..=60 {
                    let x = [f64::from(i) * 0.1 + 0.003, f64::from(j) * 0.1 + 0.007];
                    let strengths = engine.eval_traced(&x).expect("evaluates").rule_strengths;
                    prop_assert!(strengths.iter().any(|s| *s > 0.0), "no rule fires at {x:?}, no gap reported\n{text}\n{}", report.render_plain());
                }
            }
        }
    }
}

/// The corpus files, with one number replaced: legal but odd shapes and ranges (huge, tiny,
/// touching) must never make a lint panic or hang.
fn corpus() -> Vec<String> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/lint");
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/lint")
        .map(|e| e.expect("an entry").path())
        .filter(|p| {
            p.extension().is_some_and(|e| e == "fz") && !p.to_string_lossy().contains("FZW0502")
        })
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("readable"))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn lints_survive_odd_numbers(
        file in any::<prop::sample::Index>(),
        which in any::<prop::sample::Index>(),
        value in prop::sample::select(vec!["0", "-1e300", "1e300", "1e-300", "-0.000001", "7", "-7", "0.5", "10", "2.0000001"]),
    ) {
        let files = corpus();
        let text = &files[file.index(files.len())];
        // Byte ranges of the plain numbers outside comments.
        let mut numbers = Vec::new();
        for (offset, line) in text.split_inclusive('\n').scan(0, |o, l| { let start = *o; *o += l.len(); Some((start, l)) }) {
            let code = line.split("//").next().unwrap_or("");
            let bytes = code.as_bytes();
            let mut i = 0;
            while i < bytes.len() {
                if bytes[i].is_ascii_digit() && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_')) {
                    let start = i;
                    while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
                        i += 1;
                    }
                    numbers.push((offset + start, offset + i));
                } else {
                    i += 1;
                }
            }
        }
        prop_assume!(!numbers.is_empty());
        let (start, end) = numbers[which.index(numbers.len())];
        let mutated = format!("{}{value}{}", &text[..start], &text[end..]);
        // Errors are fine (the value may break an order); lints must simply come back.
        let report = check_source(&SourceFile::new("odd.fz", mutated.as_str()), &Options::default());
        let _ = report.render_plain();
        let _ = fcl_lang::lint::json::to_json(&[report]);
    }
}

/// Defects that the class analysis alone missed (issue 16, items 1 and 2): each is found, at the
/// right place, with a witness that the reference engine confirms. (A module here, not a test
/// binary of its own: each binary costs a build and a link.)
mod semantic {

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
}
