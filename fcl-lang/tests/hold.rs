//! Outputs that keep their last value where no rule fires (`default = hold(v)`): the engine's
//! sequences, and how `.fz`, FLL, FCL and `.fis` read and write them.

use fcl_lang::engine::Memory;
use fcl_lang::formats::fcl::{self, Dialect};
use fcl_lang::formats::{fis, fll, fz};
use fcl_lang::{compile, Controller, Engine, SourceFile};

const HELD: &str = "controller held {
    input x in [0, 10] {
        a = triangle(0, 1, 2)
        b = triangle(5, 6, 7)
    }
    output y in [-1, 1] {
        lo = triangle(-1, -0.5, 0)
        hi = triangle(0, 0.5, 1)
        resolution = 200
        default = hold(nan)
    }
    output w in [-1, 1] {
        lo = constant(-0.5)
        hi = constant(0.75)
        defuzzify = weighted_average
        default = hold(0.25)
    }
    output plain in [-1, 1] {
        lo = constant(-0.5)
        hi = constant(0.75)
        defuzzify = weighted_average
        default = 0.125
    }

    rules {
        if x is a then y is lo, w is lo, plain is lo
        if x is b then y is hi, w is hi, plain is hi
    }
}
";

fn one(text: &str) -> Controller {
    let file = SourceFile::new("held.fz", text);
    compile(&file)
        .unwrap_or_else(|e| panic!("{}", fcl_lang::diag::render_all_plain(&e, &file)))
        .remove(0)
}

/// The outputs as bits, so that NaN compares equal to NaN.
fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn a_held_output_keeps_its_last_value_and_starts_from_its_default() {
    let c = one(HELD);
    assert!(c.holds());
    assert!(c.outputs[0].hold && c.outputs[1].hold && !c.outputs[2].hold);
    let engine = Engine::new(&c);
    let mut memory = Memory::new(&c);
    let mut step = |x: f64| engine.step(&mut memory, &[x]).unwrap();
    // Nothing fires at 4 before anything has: the defaults.
    let first = step(4.0);
    assert!(first[0].is_nan());
    assert_eq!(first[1..], [0.25, 0.125]);
    // `a` fully: the low values; then nothing: the held ones keep them, `plain` falls back.
    let low = step(1.0);
    assert_eq!(low[1..], [-0.5, -0.5]);
    assert!((low[0] + 0.5).abs() < 1e-15);
    assert_eq!(bits(&step(4.0)), bits(&[low[0], -0.5, 0.125]));
    // A NaN input reaches no rule either.
    assert_eq!(bits(&step(f64::NAN)), bits(&[low[0], -0.5, 0.125]));
    let high = step(6.0);
    assert_eq!(bits(&step(9.5)), bits(&[high[0], 0.75, 0.125]));
    // The stateless calls answer as the first step; `reset` forgets.
    assert_eq!(bits(&engine.eval(&[4.0]).unwrap()), bits(&first));
    memory.reset();
    assert_eq!(
        bits(&engine.step(&mut memory, &[4.0]).unwrap()),
        bits(&first)
    );
}

#[test]
fn fz_writes_and_formats_a_held_default() {
    let c = one(HELD);
    let text = fz::write(&c);
    assert!(text.contains("default = hold(nan)"), "{text}");
    assert!(text.contains("default = hold(0.25)"), "{text}");
    assert!(text.contains("default = 0.125"), "{text}");
    assert_eq!(fz::write(&one(&text)), text);
    // `hold` stays a name elsewhere: a term may be called so.
    let named = HELD
        .replacen("hi = constant(0.75)", "hold = constant(0.75)", 1)
        .replace("w is hi", "w is hold");
    assert_eq!(one(&named).outputs[1].variable.terms[1].name, "hold");
}

#[test]
fn hold_is_a_default_only() {
    let bad = HELD.replace(
        "        defuzzify = weighted_average\n        default = hold(0.25)",
        "        defuzzify = weighted_average\n        resolution = hold(3)",
    );
    let file = SourceFile::new("bad.fz", bad);
    let errors = compile(&file).unwrap_err();
    let text = fcl_lang::diag::render_all_plain(&errors, &file);
    assert!(
        text.contains("`resolution` cannot be `hold(...)`"),
        "{text}"
    );
}

#[test]
fn fll_lock_previous_is_hold_both_ways() {
    let c = one(HELD);
    let written = fll::write(&c).expect("writes");
    assert_eq!(
        written.matches("lock-previous: true").count(),
        2,
        "{written}"
    );
    assert_eq!(
        written.matches("lock-previous: false").count(),
        1,
        "{written}"
    );
    let again = fll::read(&SourceFile::new("held.fll", written)).expect("reads");
    assert_eq!(fz::write(&again[0]), fz::write(&c));
}

#[test]
fn fcl_no_change_is_hold_in_each_dialect() {
    // FCL has no resolution: the centroid is exact.
    let c = one(&HELD.replace("        resolution = 200\n", ""));
    // fuzzylite's `DEFAULT := v | NC` keeps the start value.
    let text = fcl::write_dialect(&c, Dialect::Fuzzylite).expect("writes");
    assert!(
        text.contains("DEFAULT := NaN | NC;") || text.contains("DEFAULT := nan | NC;"),
        "{text}"
    );
    assert!(text.contains("DEFAULT := 0.25 | NC;"), "{text}");
    let again = fcl::read(&SourceFile::new("held.fcl", text)).expect("reads");
    assert_eq!(fz::write(&again[0]), fz::write(&c));
    // IEC's `DEFAULT := NC` has no start value: written only where it is the `.fz` default (0
    // in range), refused with the reason otherwise.
    let error = fcl::write_dialect(&c, Dialect::Iec).unwrap_err();
    assert!(
        error.to_string().contains("hold(NaN)") || error.to_string().contains("hold(nan)"),
        "{}",
        error.to_string()
    );
    // IEC's COGS is not clamped (only fuzzylite's `LOCK : RANGE` says so).
    let zero = one(&HELD
        .replace("        resolution = 200\n", "")
        .replace(
            "defuzzify = weighted_average\n",
            "defuzzify = weighted_average\n        clamp = false\n",
        )
        .replace("hold(nan)", "hold(0)")
        .replace("hold(0.25)", "hold(0)"));
    let text = fcl::write_dialect(&zero, Dialect::Iec).expect("writes");
    assert_eq!(text.matches("DEFAULT := NC;").count(), 2, "{text}");
    let again = fcl::read(&SourceFile::new("held.fcl", text)).expect("reads");
    let holds = |c: &Controller| -> Vec<(bool, u64)> {
        c.outputs
            .iter()
            .map(|o| (o.hold, o.default.to_bits()))
            .collect()
    };
    assert_eq!(holds(&again[0]), holds(&zero));
}

#[test]
fn fcl_reads_no_change_and_lock_previous() {
    let block = |settings: &str| {
        format!(
            "FUNCTION_BLOCK f
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x RANGE := (0 .. 10); TERM a := TRIAN 0 1 2; END_FUZZIFY
DEFUZZIFY y RANGE := (2 .. 4); TERM lo := TRIAN 2 2.5 3; {settings} END_DEFUZZIFY
RULEBLOCK r RULE 1 : IF x IS a THEN y IS lo; END_RULEBLOCK
END_FUNCTION_BLOCK
"
        )
    };
    let read = |settings: &str| {
        let file = SourceFile::new("f.fcl", block(settings));
        fcl::read(&file)
            .unwrap_or_else(|e| panic!("{}", fcl_lang::diag::render_all_plain(&e, &file)))
            .remove(0)
    };
    // NC alone starts from 0 clamped into the range.
    let o = &read("DEFAULT := NC;").outputs[0];
    assert!(o.hold);
    assert_eq!(o.default, 2.0);
    let o = &read("DEFAULT := 3 | NC;").outputs[0];
    assert!(o.hold && o.default == 3.0);
    let o = &read("DEFAULT := 3; LOCK : PREVIOUS | RANGE;").outputs[0];
    assert!(o.hold && o.default == 3.0);
    let o = &read("DEFAULT := 3;").outputs[0];
    assert!(!o.hold);
    let file = SourceFile::new("f.fcl", block("DEFAULT := NC | 3;"));
    let text = fcl_lang::diag::render_all_plain(&fcl::read(&file).unwrap_err(), &file);
    assert!(text.contains("DEFAULT takes a number, `NC`"), "{text}");
}

#[test]
fn fis_has_no_state_and_says_so() {
    let c = one(HELD);
    let error = fis::write(&c).unwrap_err();
    assert!(
        error.to_string().contains("has no state"),
        "{}",
        error.to_string()
    );
}
