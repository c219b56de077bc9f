//! FCL reader, one small file per dialect in `tests/fcl/`: each is read and compared with the
//! `.fz` text that means the same (IR equal modulo spans), or its mapped defaults are checked.

use crate::support;

use fcl_lang::formats::fcl::{self, MixedAndOr, ReadOptions};
use fcl_lang::ir::*;
use fcl_lang::{compile, Engine, SourceFile};
use support::strip;

fn file(name: &str) -> SourceFile {
    let path = format!("{}/tests/fcl/{name}", env!("CARGO_MANIFEST_DIR"));
    SourceFile::new(name, std::fs::read_to_string(path).unwrap())
}

fn read(name: &str) -> Controller {
    let f = file(name);
    match fcl::read(&f) {
        Ok(mut c) => c.remove(0),
        Err(e) => panic!("{}", fcl_lang::diag::render_all_plain(&e, &f)),
    }
}

fn fz(name: &str) -> Controller {
    let f = file(name);
    match compile(&f) {
        Ok(mut c) => c.remove(0),
        Err(e) => panic!("{}", fcl_lang::diag::render_all_plain(&e, &f)),
    }
}

/// The FCL file and its `.fz` twin give the same IR and the same outputs on a grid.
fn same_as_fz(fcl_name: &str, fz_name: &str) {
    let (a, b) = (read(fcl_name), fz(fz_name));
    assert_eq!(strip(&a), strip(&b));
    let (ea, eb) = (Engine::new(&a), Engine::new(&b));
    for i in 0..=20 {
        let inputs: Vec<f64> = a
            .inputs
            .iter()
            .enumerate()
            .map(|(k, v)| v.range.lo + v.range.width() * ((i * (k + 3)) % 21) as f64 / 20.0)
            .collect();
        assert_eq!(
            ea.eval(&inputs).unwrap(),
            eb.eval(&inputs).unwrap(),
            "{inputs:?}"
        );
    }
}

#[test]
fn iec_point_lists_singletons_and_cogs() {
    same_as_fz("iec_valve.fcl", "iec_valve.fz");
    let c = read("iec_valve.fcl");
    // No RANGE for inputs: the point lists' extent, as jFuzzyLogic infers it.
    assert_eq!((c.inputs[1].range.lo, c.inputs[1].range.hi), (0.0, 100.0));
}

#[test]
fn jfuzzylogic_shape_functions() {
    same_as_fz("jfl_shapes.fcl", "jfl_shapes.fz");
}

#[test]
fn jfuzzylogic_defaults_and_merged_rule_blocks() {
    let c = read("jfl_defaults.fcl");
    assert_eq!(
        c.operators,
        Operators {
            and: TNorm::Min,
            or: SNorm::Max,
            implication: Implication::Min,
            aggregation: Aggregation::Sum, // jFuzzyLogic's ACCU when none is written
        }
    );
    assert_eq!(c.outputs[0].defuzzifier, Defuzzifier::Centroid);
    assert_eq!(c.rules.len(), 2);
    assert_eq!(
        (
            c.outputs[0].variable.range.lo,
            c.outputs[0].variable.range.hi
        ),
        (0.0, 100.0)
    );
}

#[test]
fn fuzzylite_exporter_output() {
    // The fuzzylite export of rules/tipper.fz reads back as rules/tipper.fz.
    let a = read("fuzzylite_export.fcl");
    let tipper = SourceFile::new("tipper.fz", include_str!("../../rules/tipper.fz"));
    let mut b = compile(&tipper).unwrap().remove(0);
    b.doc.clear();
    for v in b
        .inputs
        .iter_mut()
        .chain(b.outputs.iter_mut().map(|o| &mut o.variable))
    {
        v.doc.clear();
        v.unit = None;
    }
    assert_eq!(strip(&a), strip(&b));
}

#[test]
fn fuzzylite_sugeno_constant_linear_hedges() {
    same_as_fz("fuzzylite_sugeno.fcl", "fuzzylite_sugeno.fz");
}

#[test]
fn de_morgan_partners_and_operator_names() {
    let text = |and: &str, or: &str| {
        format!(
            "FUNCTION_BLOCK t VAR_INPUT x : REAL; END_VAR VAR_OUTPUT y : REAL; END_VAR
             FUZZIFY x TERM a := (0, 0) (1, 1); END_FUZZIFY
             DEFUZZIFY y TERM b := (0, 0) (1, 1); DEFAULT := 0; END_DEFUZZIFY
             RULEBLOCK r {and} {or} ACCU : MAX; RULE 1 : IF x IS a THEN y IS b; END_RULEBLOCK
             END_FUNCTION_BLOCK"
        )
    };
    let ops = |and: &str, or: &str| {
        let c = fcl::read(&SourceFile::new("t.fcl", text(and, or)))
            .unwrap()
            .remove(0);
        (c.operators.and, c.operators.or)
    };
    assert_eq!(ops("AND : PROD;", ""), (TNorm::Prod, SNorm::ProbSum));
    assert_eq!(
        ops("AND : BDIF;", ""),
        (TNorm::Lukasiewicz, SNorm::BoundedSum)
    );
    assert_eq!(
        ops("", "OR : NIPMAX;"),
        (TNorm::Nilpotent, SNorm::NilpotentMax)
    );
    assert_eq!(
        ops("and : hamacher;", ""),
        (TNorm::Hamacher, SNorm::EinsteinSum)
    );
    assert_eq!(
        ops("AND : DPROD;", "OR : HSUM;"),
        (TNorm::Drastic, SNorm::HamacherSum)
    );
    assert_eq!(ops("AND : PROD;", "OR : MAX;"), (TNorm::Prod, SNorm::Max));
}

#[test]
fn mixed_and_or_is_rejected_unless_a_reading_is_chosen() {
    let text = "FUNCTION_BLOCK t VAR_INPUT x : REAL; z : REAL; END_VAR VAR_OUTPUT y : REAL; END_VAR
        FUZZIFY x TERM a := (0, 0) (1, 1); TERM b := (0, 1) (1, 0); END_FUZZIFY
        FUZZIFY z TERM c := (0, 0) (1, 1); END_FUZZIFY
        DEFUZZIFY y TERM o := (0, 0) (1, 1); DEFAULT := 0; END_DEFUZZIFY
        RULEBLOCK r ACCU : MAX; RULE 1 : IF x IS a OR x IS b AND z IS c THEN y IS o; END_RULEBLOCK
        END_FUNCTION_BLOCK";
    let f = SourceFile::new("t.fcl", text);
    let e = fcl::read(&f).unwrap_err();
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].code.as_str(), "FZE0403");
    let with = |mixed| {
        let c = fcl::read_with(
            &f,
            &ReadOptions {
                mixed_and_or: mixed,
                ..Default::default()
            },
        )
        .unwrap()
        .remove(0);
        // x = 1, z = 0: a = 1, b = 0, c = 0.
        Engine::new(&c)
            .eval_traced(&[1.0, 0.0])
            .unwrap()
            .rule_strengths[0]
    };
    assert_eq!(with(MixedAndOr::AndFirst), 1.0); // a OR (b AND c)
    assert_eq!(with(MixedAndOr::LeftToRight), 0.0); // (a OR b) AND c
}

#[test]
fn nan_default_is_nan_unless_a_value_is_given() {
    let text = "FUNCTION_BLOCK t VAR_INPUT x : REAL; END_VAR VAR_OUTPUT y : REAL; END_VAR
        FUZZIFY x RANGE := (0 .. 1); TERM a := Ramp 0 1; END_FUZZIFY
        DEFUZZIFY y RANGE := (0 .. 1); TERM b := Ramp 0 1; METHOD : COG; ACCU : MAX; DEFAULT := nan; END_DEFUZZIFY
        RULEBLOCK AND : MIN; OR : MAX; ACT : MIN; RULE 1 : if x is a then y is b END_RULEBLOCK
        END_FUNCTION_BLOCK";
    let f = SourceFile::new("t.fcl", text);
    let nan = fcl::read(&f).expect("reads").remove(0);
    assert!(nan.outputs[0].default.is_nan());
    assert!(Engine::new(&nan).eval(&[0.0]).unwrap()[0].is_nan());
    let c = fcl::read_with(
        &f,
        &ReadOptions {
            nan_default: Some(0.5),
            ..Default::default()
        },
    )
    .unwrap()
    .remove(0);
    assert_eq!(c.outputs[0].default, 0.5);
    assert_eq!(Engine::new(&c).eval(&[0.0]).unwrap(), [0.5]);
}

#[test]
fn several_function_blocks_and_docs_and_units() {
    let text = "/// First.\nFUNCTION_BLOCK one VAR_INPUT\n/// The input.\nx : REAL; // unit: m/s\nEND_VAR VAR_OUTPUT y : REAL; END_VAR
        FUZZIFY x TERM a := (0, 0) (1, 1); END_FUZZIFY
        DEFUZZIFY y TERM b := (0, 0) (1, 1); DEFAULT := 0; END_DEFUZZIFY
        RULEBLOCK r ACCU : MAX;\n/// Why.\nRULE 1 : IF x IS a THEN y IS b; END_RULEBLOCK END_FUNCTION_BLOCK
        FUNCTION_BLOCK two VAR_INPUT x : REAL; END_VAR VAR_OUTPUT y : REAL; END_VAR
        FUZZIFY x TERM a := (0, 0) (1, 1); END_FUZZIFY
        DEFUZZIFY y TERM b := (0, 0) (1, 1); DEFAULT := 0; END_DEFUZZIFY
        RULEBLOCK r ACCU : MAX; RULE 1 : IF x IS a THEN y IS b; END_RULEBLOCK END_FUNCTION_BLOCK";
    let c = fcl::read(&SourceFile::new("t.fcl", text)).unwrap();
    assert_eq!(c.len(), 2);
    assert_eq!(c[0].doc, ["First."]);
    assert_eq!(c[0].inputs[0].doc, ["The input."]);
    assert_eq!(c[0].inputs[0].unit.as_deref(), Some("m/s"));
    assert_eq!(c[0].rules[0].doc, ["Why."]);
    assert_eq!(c[1].name, "two");
}

#[test]
fn conclusions_weights_unnamed_block_and_hash_comments() {
    let text = "# a fuzzylite-style comment
        function_block
        var_input x : real; end_var
        var_output y : real; z : real; end_var
        fuzzify x term a := (0, 0) (1, 1); end_fuzzify
        defuzzify y term b := (0, 0) (1, 1); default := 0; end_defuzzify
        defuzzify z term c := (0, 0) (1, 1); default := 0; end_defuzzify
        ruleblock accu : max;
            rule 1 : if x is a then y is b with 0.5, z is c with 0.5;
            rule 2 : if x is a then y is b, z is c with 0.25;
        end_ruleblock
        end_function_block";
    let c = fcl::read(&SourceFile::new("my_block.fcl", text))
        .unwrap()
        .remove(0);
    assert_eq!(c.name, "my_block");
    let weights: Vec<Vec<f64>> = c
        .rules
        .iter()
        .map(|r| r.consequents.iter().map(|q| q.weight).collect())
        .collect();
    // A WITH after a conclusion followed by `,` is that conclusion's; after the last, the rule's.
    assert_eq!(weights, [vec![0.25, 0.5], vec![0.25, 0.25]]);
}

#[test]
fn unequal_weights_are_written_only_when_the_last_is_one() {
    let text = "controller w {
        input x in [0, 1] { a = ramp(0, 1) }
        output y in [0, 1] { b = ramp(0, 1) default = 0 }
        output z in [0, 1] { c = ramp(0, 1) default = 0 }
        rules {
            if x is a then y is b with 0.5, z is c
            if x is a then y is b, z is c with 0.5
        }
    }";
    let mut c = compile(&SourceFile::new("w.fz", text)).unwrap().remove(0);
    let err = fcl::write(&c).unwrap_err();
    assert!(err.to_string().contains("rule 2"), "{err}");
    c.rules.pop();
    let back = fcl::read(&SourceFile::new("w.fcl", fcl::write(&c).unwrap()))
        .unwrap()
        .remove(0);
    let weights: Vec<f64> = back.rules[0].consequents.iter().map(|q| q.weight).collect();
    assert_eq!(weights, [0.5, 1.0]);
}

#[test]
fn names_fcl_cannot_spell_are_export_errors() {
    let text = "controller c {
        input x in [0, 1] { a = ramp(0, 1) }
        output y in [0, 1] { b = ramp(0, 1) default = 0 }
        rules { if x is a then y is b }
    }";
    let mut c = compile(&SourceFile::new("c.fz", text)).unwrap().remove(0);
    c.inputs[0].terms[0].name = "then".into(); // an FCL keyword (possible in an FLL import)
    let e = fcl::write(&c).unwrap_err();
    assert!(
        e.construct.contains("FCL keyword") && e.location.contains("`x`"),
        "{e}"
    );
    c.inputs[0].terms[0].name = "low level".into();
    assert!(fcl::write(&c)
        .unwrap_err()
        .construct
        .contains("not an FCL identifier"));
}

#[test]
fn cosine_spike_concave_in_both_spellings() {
    let text = |cosine: &str| {
        format!(
            "FUNCTION_BLOCK t VAR_INPUT x : REAL; END_VAR VAR_OUTPUT y : REAL; END_VAR
             FUZZIFY x RANGE := (0 .. 10); TERM a := {cosine}; TERM b := Spike 5 2;
                 TERM c := Concave 5 8; END_FUZZIFY
             DEFUZZIFY y RANGE := (0 .. 1); TERM o := Ramp 0 1; METHOD : COG; ACCU : MAX;
                 DEFAULT := 0; END_DEFUZZIFY
             RULEBLOCK AND : MIN; OR : MAX; ACT : MIN;
                 RULE 1 : if x is a or x is b or x is c then y is o END_RULEBLOCK
             END_FUNCTION_BLOCK"
        )
    };
    let shapes = |cosine: &str| -> Result<Vec<Shape>, String> {
        fcl::read(&SourceFile::new("t.fcl", text(cosine)))
            .map(|mut c| {
                c.remove(0).inputs[0]
                    .terms
                    .iter()
                    .map(|t| t.shape.clone())
                    .collect()
            })
            .map_err(|e| e[0].message.clone())
    };
    let cosine = Shape::Cosine {
        center: 5.0,
        width: 4.0,
    };
    let rest = [
        Shape::Spike {
            center: 5.0,
            width: 2.0,
        },
        Shape::Concave {
            inflection: 5.0,
            end: 8.0,
        },
    ];
    // fuzzylite's class name (center, width) and jFuzzyLogic's keyword (net_max, offset).
    assert_eq!(
        shapes("Cosine 5 4").unwrap(),
        [std::slice::from_ref(&cosine), &rest[..]].concat()
    );
    assert_eq!(
        shapes("COSINE 2 5").unwrap(),
        [&[cosine], &rest[..]].concat()
    );
    assert!(shapes("CoSine 2 5").unwrap_err().contains("ambiguous"));
    // jFuzzyLogic's COSINE is (1 + cos(pi (x - offset) / net_max)) / 2 on offset +- net_max.
    let s = &shapes("COSINE 2 5").unwrap()[0];
    for x in [3.0, 4.0, 4.5, 5.0, 6.2, 7.0] {
        let expected = ((std::f64::consts::PI * (x - 5.0) / 2.0).cos() + 1.0) / 2.0;
        assert!((s.membership(x) - expected).abs() < 1e-15, "{x}");
    }
}

/// A mamdani output's `ACCU : MAX` must not become the aggregation of a COGS output that
/// concludes one term twice: fuzzylite adds those activations (its hybrid tipper gives tsTip
/// 18.333 at service 7.5, food 5, where MAX would give 15). The COGS output sums on its own
/// (`aggregation = sum` on that output) and the answer is fuzzylite's; with one conclusion per
/// term sum and max agree.
#[test]
fn a_cogs_output_does_not_take_another_outputs_accu() {
    let block = |rule4: &str| {
        format!(
            "FUNCTION_BLOCK hybrid
            VAR_INPUT service : REAL; food : REAL; END_VAR
            VAR_OUTPUT m : REAL; s : REAL; END_VAR
            FUZZIFY service RANGE := (0 .. 10);
                TERM poor := TRAPE 0 0 2.5 5; TERM good := TRIAN 2.5 5 7.5; TERM excellent := TRAPE 5 7.5 10 10;
            END_FUZZIFY
            FUZZIFY food RANGE := (0 .. 10);
                TERM rancid := TRAPE 0 0 2.5 7.5; TERM delicious := TRAPE 2.5 7.5 10 10;
            END_FUZZIFY
            DEFUZZIFY m RANGE := (0 .. 30);
                TERM cheap := TRIAN 0 5 10; TERM average := TRIAN 10 15 20; TERM generous := TRIAN 20 25 30;
                METHOD : COG; ACCU : MAX; DEFAULT := 0;
            END_DEFUZZIFY
            DEFUZZIFY s RANGE := (0 .. 30);
                TERM cheap := 5; TERM average := 15; TERM generous := 25;
                METHOD : COGS; DEFAULT := 0;
            END_DEFUZZIFY
            RULEBLOCK r AND : PROD; OR : ASUM; ACT : MIN;
                RULE 1 : if service is poor or food is rancid then m is cheap, s is cheap;
                RULE 2 : if service is good then m is average, s is average;
                RULE 3 : if service is excellent or food is delicious then s is generous with 0.5;
                RULE 4 : {rule4};
            END_RULEBLOCK
            END_FUNCTION_BLOCK"
        )
    };
    let twice = block("if service is excellent and food is delicious then s is generous");
    let c = fcl::read(&SourceFile::new("hybrid.fcl", twice))
        .expect("reads")
        .remove(0);
    assert_eq!(c.operators.aggregation, Aggregation::Max);
    assert_eq!(c.outputs[0].aggregation, None);
    assert_eq!(c.outputs[1].aggregation, Some(Aggregation::Sum));
    let y = Engine::new(&c).eval(&[7.5, 5.0]).unwrap();
    // s: cheap 0.5, generous 0.5 (rule 3, with 0.5) + 0.5 (rule 4, prod(1, 0.5)) = 1:
    // (5 x 0.5 + 25 x 1) / 1.5 = 18.333, fuzzylite's tsTip.
    assert!((y[1] - 55.0 / 3.0).abs() < 1e-12, "{y:?}");
    // Written back as fuzzylite's FCL, each DEFUZZIFY has its ACCU, and it reads the same.
    let written = fcl::write_dialect(&c, fcl::Dialect::Fuzzylite).expect("writes");
    assert!(written.contains("ACCU : UnboundedSum;"), "{written}");
    let again = fcl::read(&SourceFile::new("again.fcl", written))
        .expect("reads back")
        .remove(0);
    assert_eq!(again.outputs[1].aggregation, Some(Aggregation::Sum));
    assert_eq!(Engine::new(&again).eval(&[7.5, 5.0]).unwrap(), y);
    // IEC 61131-7 has one ACCU, in the rule block: refused with the reason.
    let iec = fcl::write_dialect(&c, fcl::Dialect::Iec).expect_err("one ACCU in IEC");
    assert!(
        iec.construct.contains("`aggregation = sum` of one output"),
        "{iec:?}"
    );
    // Once per term: sum and max agree, and the reading is exact.
    let once = block("if service is excellent and food is delicious then m is generous");
    let c = fcl::read(&SourceFile::new("hybrid.fcl", once))
        .expect("reads")
        .remove(0);
    let y = Engine::new(&c).eval(&[7.5, 5.0]).unwrap();
    // s: rancid 0.5, excellent 1, delicious 0.5: cheap 0.5 (or = asum(0, 0.5)), average 0,
    // generous 0.5 x asum(1, 0.5) = 0.5: (5 x 0.5 + 25 x 0.5) / 1 = 15.
    assert!((y[1] - 15.0).abs() < 1e-12, "{y:?}");
}

/// Names `.fz` cannot write (keywords here) are renamed with one note each, so that the
/// imported controller can be written as `.fz` and compiled again.
#[test]
fn keyword_names_are_renamed_with_a_note() {
    let text = "FUNCTION_BLOCK t
        VAR_INPUT input : REAL; END_VAR
        VAR_OUTPUT output : REAL; END_VAR
        FUZZIFY input RANGE := (0 .. 1); TERM table := TRIAN 0 0 1; TERM b := TRIAN 0 1 1; END_FUZZIFY
        DEFUZZIFY output RANGE := (0 .. 1); TERM lo := TRIAN 0 0 1; TERM hi := TRIAN 0 1 1;
            METHOD : COG; ACCU : MAX; DEFAULT := 0; END_DEFUZZIFY
        RULEBLOCK r AND : MIN; ACT : MIN;
            RULE 1 : IF input IS table THEN output IS hi;
        END_RULEBLOCK
        END_FUNCTION_BLOCK";
    let import = fcl::read_with_notes(&SourceFile::new("kw.fcl", text)).expect("reads");
    assert_eq!(import.notes.len(), 3, "{:?}", import.notes);
    let c = &import.controllers[0];
    assert_eq!(c.inputs[0].name, "input_");
    assert_eq!(c.inputs[0].terms[0].name, "table_");
    let fz = fcl_lang::formats::fz::write_all(&import.controllers);
    let again = compile(&SourceFile::new("kw.fz", fz.as_str())).expect("the .fz compiles");
    assert_eq!(
        Engine::new(&again[0]).eval(&[0.25]),
        Engine::new(c).eval(&[0.25])
    );
}

#[test]
fn a_rule_concluding_one_output_twice_reads_as_rules_with_its_condition() {
    // As jFuzzyLogic's own tests write it (`tests/junit3.fcl`): `THEN valve IS a, valve IS b`.
    let text = "FUNCTION_BLOCK twice\nVAR_INPUT x : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n\
                FUZZIFY x RANGE := (0 .. 1); TERM lo := (0, 1) (1, 0); TERM hi := (0, 0) (1, 1); END_FUZZIFY\n\
                DEFUZZIFY y RANGE := (0 .. 10); TERM a := TRIAN 0 2 4; TERM b := TRIAN 5 7 9; TERM c := TRIAN 6 8 10;\n\
                METHOD : COG; DEFAULT := 0; END_DEFUZZIFY\n\
                RULEBLOCK r AND : MIN; ACT : MIN; ACCU : MAX;\n\
                RULE 1 : IF x IS lo THEN y IS a, y IS b WITH 0.8;\n\
                RULE 2 : IF x IS hi THEN y IS c;\n\
                END_RULEBLOCK\nEND_FUNCTION_BLOCK\n";
    let import = fcl::read_with_notes(&SourceFile::new("twice.fcl", text)).expect("reads");
    assert!(
        import
            .notes
            .iter()
            .any(|n| n.message.contains("concludes `y` more than once")),
        "{:?}",
        import.notes
    );
    let imported = &import.controllers[0];
    assert_eq!(imported.rules.len(), 3);
    let split = compile(&SourceFile::new(
        "split.fz",
        "controller twice {\n input x in [0, 1] { lo = points((0, 1), (1, 0)) hi = points((0, 0), (1, 1)) }\n \
         output y in [0, 10] { a = triangle(0, 2, 4) b = triangle(5, 7, 9) c = triangle(6, 8, 10) }\n \
         rules {\n  if x is lo then y is a with 0.8\n  if x is lo then y is b with 0.8\n  \
         if x is hi then y is c\n }\n}\n",
    ))
    .expect("compiles");
    let (a, b) = (Engine::new(imported), Engine::new(&split[0]));
    for i in 0..=20 {
        let x = [f64::from(i) / 20.0];
        assert_eq!(a.eval(&x).unwrap(), b.eval(&x).unwrap(), "x = {}", x[0]);
    }
}

#[test]
fn jfuzzylogic_function_terms_are_weighted_sugeno_terms() {
    // jFuzzyLogic's `FUNCTION` terms (a singleton at the expression's value) under COGF or
    // COGS: the weighted average of the values, as its `DefuzzifierCenterOfGravityFunctions`.
    let fcl = |terms: &str, method: &str| {
        format!(
            "FUNCTION_BLOCK f\nVAR_INPUT a : REAL; b : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n\
             FUZZIFY a TERM lo := GAUSS 0 1; TERM hi := GAUSS 5 1; END_FUZZIFY\n\
             FUZZIFY b TERM lo := GAUSS 0 1; TERM hi := GAUSS 5 1; END_FUZZIFY\n\
             DEFUZZIFY y\n{terms}\nMETHOD : {method}; DEFAULT := 0; END_DEFUZZIFY\n\
             RULEBLOCK r AND : MIN; ACCU : MAX;\n\
             RULE 1 : IF a IS lo THEN y IS p;\nRULE 2 : IF a IS hi AND b IS lo THEN y IS q;\n\
             END_RULEBLOCK\nEND_FUNCTION_BLOCK\n"
        )
    };
    let terms =
        "TERM p := FUNCTION (a * 0.8);\nTERM q := FUNCTION (a * 0.6) + 1.2 + SIN(b) * 2 ^ 3;";
    for method in ["COGF", "COGS"] {
        let import =
            fcl::read_with_notes(&SourceFile::new("f.fcl", fcl(terms, method))).expect("reads");
        assert!(
            import.notes.iter().any(|n| n.message.contains("no RANGE")),
            "{:?}",
            import.notes
        );
        let engine = Engine::new(&import.controllers[0]);
        let g = |x: f64, c: f64| (-(x - c) * (x - c) / 2.0).exp();
        for (a, b) in [(0.5, 0.2), (3.0, 1.0), (4.5, -0.5)] {
            let (w1, w2) = (g(a, 0.0), g(a, 5.0).min(g(b, 0.0)));
            let (f1, f2) = (a * 0.8, a * 0.6 + 1.2 + b.sin() * 8.0);
            let want = (w1 * f1 + w2 * f2) / (w1 + w2);
            let got = engine.eval(&[a, b]).unwrap()[0];
            assert!(
                (got - want).abs() < 1e-12,
                "{method} at ({a}, {b}): {got} against {want}"
            );
        }
    }
    // A character of neither language, multi-byte: an error at its place, not a garbled text.
    let text = fcl(
        "TERM p := FUNCTION (a * 2) + é;\nTERM q := FUNCTION a;",
        "COGS",
    );
    let errors = fcl::read(&SourceFile::new("f.fcl", text.as_str())).unwrap_err();
    assert!(
        text[errors[0].span.start..].starts_with('é'),
        "{:?}",
        errors[0]
    );
    // Where jFuzzyLogic's grammar and ours differ: refused, at the place.
    for (term, what, at_text) in [
        ("TERM p := FUNCTION LOG(a);", "`LOG`", "LOG"),
        ("TERM p := FUNCTION LN(a);", "`LN`", "LN"),
        ("TERM p := FUNCTION a % 2;", "`%`", "% 2"),
        ("TERM p := FUNCTION a ^ 2 ^ 3;", "`a ^ b ^ c`", "^ 3"),
    ] {
        let text = fcl(&format!("{term}\nTERM q := FUNCTION a;"), "COGF");
        let errors = fcl::read(&SourceFile::new("f.fcl", text.as_str())).unwrap_err();
        assert!(
            errors.iter().any(|e| e.message.contains(what)),
            "{term}: {:?}",
            errors.iter().map(|e| &e.message).collect::<Vec<_>>()
        );
        let at = errors[0].span.start;
        assert!(text[at..].starts_with(at_text), "{term}: at {at}");
    }
}
