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
