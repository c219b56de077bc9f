//! Generated code against the reference engine, on the shipped rule files.

use fcl_lang::{compile, Controller, Engine, SourceFile};
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Tipper = "../rules/tipper.fz");
fuzzy_controller!(Pd = "../rules/pd.fz" :: pd);
fuzzy_controller!(Pd32 = "../rules/pd.fz", f32);

fn engine_controller(name: &str) -> Controller {
    let path = format!("{}/../rules/{name}", env!("CARGO_MANIFEST_DIR"));
    compile(&SourceFile::new(
        name,
        std::fs::read_to_string(path).unwrap(),
    ))
    .unwrap()
    .remove(0)
}

#[test]
fn tipper_agrees() {
    let c = engine_controller("tipper.fz");
    let engine = Engine::new(&c);
    for (s, f) in [
        (3.0, 8.0),
        (0.0, 0.0),
        (10.0, 10.0),
        (5.0, 5.0),
        (f64::NAN, 2.0),
    ] {
        let got = Tipper::eval(&TipperInput {
            service: s,
            food: f,
        })
        .tip;
        let want = engine.eval(&[s, f]).unwrap()[0];
        assert!(
            (got - want).abs() <= 1e-12 * 30.0,
            "({s}, {f}): {got} vs {want}"
        );
    }
}

#[test]
fn pd_agrees() {
    let c = engine_controller("pd.fz");
    let engine = Engine::new(&c);
    for (e, r) in [
        (0.3, -0.1),
        (0.25, 0.25),
        (1.0, 1.0),
        (-0.7, 0.2),
        (0.1, 0.0),
    ] {
        let got = Pd::eval(&PdInput { error: e, rate: r }).command;
        let want = engine.eval(&[e, r]).unwrap()[0];
        assert!(
            (got - want).abs() <= 1e-12 * 2.0,
            "({e}, {r}): {got} vs {want}"
        );
        let got32 = Pd32::eval(&Pd32Input {
            error: e as f32,
            rate: r as f32,
        })
        .command;
        assert!(
            (f64::from(got32) - want).abs() <= 1e-5 * 2.0,
            "f32 ({e}, {r}): {got32} vs {want}"
        );
    }
}

/// The README's example program is `tests/examples/readme.rs` (built by `cargo test`), with
/// the rule file's path as seen from this crate.
#[test]
fn the_readme_example_is_the_example_program() {
    let readme = include_str!("../../README.md");
    let start = readme
        .find("```rust\nuse fuzzy_macros::fuzzy_controller;")
        .expect("the example in the README")
        + "```rust\n".len();
    let length = readme[start..].find("```").expect("its end");
    let example = include_str!("../examples/readme.rs");
    assert_eq!(
        readme[start..start + length].replace("\"rules/pd.fz\"", "\"../rules/pd.fz\""),
        example
    );
}

/// The README's example, as a user crate writes it.
mod readme {
    use fuzzy_macros::fuzzy_controller;

    fuzzy_controller!(pub Pd = "../rules/pd.fz");

    #[test]
    fn the_five_line_example_compiles_and_runs() {
        let command = Pd::eval(&PdInput {
            error: 0.3,
            rate: -0.1,
        })
        .command;
        assert!(command > 0.0 && command < 1.0, "{command}");
        let (_, strengths) = Pd::eval_traced(&PdInput {
            error: 0.3,
            rate: -0.1,
        });
        assert_eq!(strengths.len(), Pd::RULE_COUNT);
    }
}

/// `fuzzy_controller!` on FCL and FLL files directly, against fuzzylite's own outputs for the
/// FLL fixture and against the engine on the FCL import. The fixtures have coverage gaps on
/// purpose, which the macro reports as warnings; the module allows them.
#[allow(deprecated)]
mod imported {
    use fcl_lang::{formats, Engine, SourceFile};
    use fuzzy_macros::fuzzy_controller;

    fuzzy_controller!(FromFll = "../fcl-lang/tests/fll/mamdani_linear.fll");
    fuzzy_controller!(FromFcl = "../fcl-lang/tests/fcl/iec_valve.fcl");
    fuzzy_controller!(FromFis = "../fcl-lang/tests/fis/sugeno_wtaver.fis");

    /// A MATLAB/Octave `.fis` system compiled by the macro gives Octave's fuzzy-logic-toolkit's
    /// answers (its stored outputs, `scripts/conformance-fis`), unclamped Sugeno values included.
    #[test]
    fn a_fis_file_compiles_to_the_octave_toolkits_answers() {
        let csv = include_str!("../../fcl-lang/tests/fis/sugeno_wtaver.csv");
        let mut rows = 0;
        for line in csv.lines() {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            let out: [f64; 2] = FromFis::eval(&FromFisInput::from([v[0], v[1]])).into();
            let ranges = FromFis::OUTPUT_RANGES;
            for k in 0..2 {
                let tolerance = 1e-9 * (ranges[k].1 - ranges[k].0);
                assert!(
                    (out[k] - v[2 + k]).abs() <= tolerance,
                    "{line}: output {k} is {} (Octave {})",
                    out[k],
                    v[2 + k]
                );
            }
            rows += 1;
        }
        assert!(rows > 400);
    }

    #[test]
    fn an_fll_file_compiles_to_fuzzylites_answers() {
        let csv = include_str!("../../fcl-lang/tests/fll/mamdani_linear.csv");
        let mut rows = 0;
        for line in csv.lines().skip(1) {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            let out: [f64; 2] = FromFll::eval(&FromFllInput::from([v[0], v[1]])).into();
            let ranges = FromFll::OUTPUT_RANGES;
            for k in 0..2 {
                let tolerance = 1e-9 * (ranges[k].1 - ranges[k].0);
                assert!(
                    (out[k] - v[2 + k]).abs() <= tolerance,
                    "{line}: output {k} is {} (fuzzylite {})",
                    out[k],
                    v[2 + k]
                );
            }
            rows += 1;
        }
        assert!(rows > 10);
    }

    #[test]
    fn an_fcl_file_compiles_to_the_engines_answers() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../fcl-lang/tests/fcl/iec_valve.fcl"
        );
        let file = SourceFile::new("iec_valve.fcl", std::fs::read_to_string(path).unwrap());
        let controllers = formats::read_any(&file).expect("imports");
        let engine = Engine::new(&controllers[0]);
        let ranges = FromFcl::INPUT_RANGES;
        for i in 0..=20 {
            let t = i as f64 / 20.0;
            let x: Vec<f64> = ranges.iter().map(|(lo, hi)| lo + t * (hi - lo)).collect();
            let mut input = [0.0; FromFcl::INPUT_COUNT];
            input.copy_from_slice(&x);
            let got: [f64; FromFcl::OUTPUT_COUNT] =
                FromFcl::eval(&FromFclInput::from(input)).into();
            let want = engine.eval(&x).unwrap();
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() <= 1e-12 * 100.0, "{x:?}: {g} vs {w}");
            }
        }
    }
}
