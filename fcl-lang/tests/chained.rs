//! Chained rules, conditions on outputs: read in file order (what the rules above concluded so
//! far, fuzzylite's order), through FLL both ways, refused by the FCL and `.fis` writers, and
//! linted through their flattened conditions or not at all.

use fcl_lang::formats::{fcl, fis, fll};
use fcl_lang::lint::{check_source, LintCode, Options};
use fcl_lang::{compile, Controller, Engine, SourceFile};

fn controller(text: &str) -> Controller {
    let file = SourceFile::new("chained.fz", text.to_string());
    let mut controllers = compile(&file).unwrap_or_else(|e| panic!("{e:?}"));
    controllers.remove(0)
}

/// `x` drives `power`; `inverse` reads `power`. `rules` is spliced in.
fn dimmer(rules: &str) -> String {
    format!(
        "controller dimmer {{
            input x in [0, 1] {{ dark = triangle(0, 0, 1)  bright = triangle(0, 1, 1) }}
            output power in [0, 1] {{ low = triangle(0, 0, 1)  high = triangle(0, 1, 1)  default = 0.5 }}
            output inverse in [0, 1] {{
                defuzzify = weighted_average  clamp = false
                low = constant(0.1)  high = constant(0.9)  default = 0.5
            }}
            aggregation = sum
            rules {{ {rules} }}
        }}"
    )
}

#[test]
fn a_condition_on_an_output_reads_the_rules_above_it() {
    let c = controller(&dimmer(
        "if x is dark then power is high
         if x is bright then power is low
         if power is low then inverse is high
         if power is high then inverse is low",
    ));
    assert!(c.reads_outputs());
    let engine = Engine::new(&c);
    for x in [0.0, 0.2, 0.5, 0.9, 1.0] {
        let out = engine.eval(&[x]).unwrap();
        // power is low to degree x and high to degree 1 - x; inverse weighs 0.9 by x, 0.1 by 1 - x.
        let want = 0.9 * x + 0.1 * (1.0 - x);
        assert!(
            (out[1] - want).abs() < 1e-15,
            "x = {x}: {} != {want}",
            out[1]
        );
    }
}

#[test]
fn a_read_above_every_conclusion_of_its_term_is_zero() {
    // The reading rules come first: nothing is concluded yet, so `inverse` falls back to its default.
    let c = controller(&dimmer(
        "if power is low then inverse is high
         if power is high then inverse is low
         if x is dark then power is high
         if x is bright then power is low",
    ));
    let engine = Engine::new(&c);
    let traced = engine.eval_traced(&[0.3]).unwrap();
    assert_eq!(traced.rule_strengths[..2], [0.0, 0.0]);
    assert_eq!(traced.outputs[1], 0.5);
}

#[test]
fn a_term_concluded_twice_is_read_as_the_aggregate_so_far() {
    // Under `aggregation = sum`, two conclusions of `power is low` are read as their sum, and a
    // read between them sees the first only.
    let c = controller(&dimmer(
        "if x is bright then power is low with 0.25
         if power is low then inverse is high
         if x is bright then power is low with 0.5
         if power is low then inverse is low",
    ));
    let traced = Engine::new(&c).eval_traced(&[0.8]).unwrap();
    let s = &traced.rule_strengths;
    assert!((s[1] - 0.2).abs() < 1e-15, "{s:?}");
    assert!((s[3] - 0.6).abs() < 1e-15, "{s:?}");
}

#[test]
fn fll_reads_and_writes_chained_rules() {
    let c = controller(&dimmer(
        "if x is dark then power is high
         if x is bright then power is low
         if power is very low or power is not high then inverse is high
         if power is high then inverse is low",
    ));
    let text = fll::write_with(
        &c,
        fll::WriteOptions {
            resolution: Some(1000),
        },
    )
    .unwrap();
    assert!(text.contains("if power is very low or power is not high then inverse is high"));
    let file = SourceFile::new("back.fll", text);
    let back = fll::read(&file).unwrap_or_else(|e| panic!("{e:?}"));
    assert!(back[0].reads_outputs());
    let (a, b) = (Engine::new(&c), Engine::new(&back[0]));
    for x in [0.0, 0.25, 0.5, 0.75, 1.0] {
        assert_eq!(
            a.eval(&[x]).unwrap()[1],
            b.eval(&[x]).unwrap()[1],
            "x = {x}"
        );
    }
}

#[test]
fn fcl_and_fis_refuse_chained_rules_naming_the_output() {
    let text = dimmer(
        "if x is dark then power is high
         if power is high then inverse is low",
    );
    // `aggregation = max`, which every FCL dialect can write.
    let c = controller(&text.replace("aggregation = sum", ""));
    for dialect in [
        fcl::Dialect::Iec,
        fcl::Dialect::JFuzzyLogic,
        fcl::Dialect::Fuzzylite,
    ] {
        let e = fcl::write_dialect(&c, dialect).unwrap_err();
        assert!(
            e.construct.contains("output `power`"),
            "{dialect:?}: {}",
            e.construct
        );
    }
    let e = fis::write(&c).unwrap_err();
    assert!(
        e.message.contains("condition on an output"),
        "{}",
        e.message
    );
}

fn lint_codes(text: &str) -> Vec<LintCode> {
    let file = SourceFile::new("chained.fz", text.to_string());
    let report = check_source(&file, &Options::default());
    assert!(report.errors.is_empty(), "{:?}", report.errors);
    report.lints.iter().map(|l| l.code).collect()
}

#[test]
fn lints_see_a_gap_through_a_chain() {
    // `power` has no rule at x in (0.5, 1]; `inverse` reads only `power`, so it has none either.
    let text = dimmer(
        "if x is dark and x is not bright then power is high
         if power is high then inverse is low",
    )
    .replace("dark = triangle(0, 0, 1)", "dark = triangle(0, 0, 0.5)");
    let gaps = lint_codes(&text)
        .into_iter()
        .filter(|c| *c == LintCode::parse("W0101").unwrap())
        .count();
    assert_eq!(gaps, 2);
}

#[test]
fn lints_over_the_input_space_skip_a_chain_they_cannot_flatten() {
    // A weighted conclusion read below has no condition of the same degree: the gap lints do
    // not guess (no finding), the term lints still run.
    let text = dimmer(
        "if x is dark then power is high with 0.5
         if power is high then inverse is low
         if x is dark then inverse is extra",
    );
    let file = SourceFile::new("chained.fz", text);
    let report = check_source(&file, &Options::default());
    assert!(
        !report.errors.is_empty(),
        "`extra` is not a term: an error, not a lint"
    );
    let text = dimmer(
        "if x is dark then power is high with 0.5
         if power is high then inverse is low",
    );
    let codes = lint_codes(&text);
    assert!(
        !codes.contains(&LintCode::parse("W0101").unwrap()),
        "{codes:?}"
    );
    // `power is low` and `inverse is high` are concluded by no rule: the term lints say so.
    assert!(
        codes.contains(&LintCode::parse("W0301").unwrap()),
        "{codes:?}"
    );
}
