//! Snapshots of the generated code for the shipped rule files, formatted with prettyplease.
//!
//! A diff of these files is how a reviewer sees what a code generator change did.
#![cfg(feature = "codegen")]

use fcl_lang::codegen::{generate, Float, Options};
use fcl_lang::{compile, SourceFile};

fn expansion(file: &str, type_name: &str, float: Float) -> String {
    let path = format!("{}/../rules/{file}", env!("CARGO_MANIFEST_DIR"));
    let controllers = compile(&SourceFile::new(
        file,
        std::fs::read_to_string(path).unwrap(),
    ))
    .unwrap();
    let options = Options {
        type_name: type_name.to_string(),
        visibility: quote_pub(),
        float,
        lanes: true,
        tunable: false,
        source_path: Some(format!("rules/{file}")),
    };
    let tokens = generate(&controllers[0], &options).unwrap();
    prettyplease::unparse(&syn::parse2(tokens).expect("the generated code parses as a file"))
}

fn quote_pub() -> proc_macro2::TokenStream {
    "pub".parse().unwrap()
}

#[test]
fn tipper_expansion() {
    insta::assert_snapshot!(expansion("tipper.fz", "Tipper", Float::F64));
}

#[test]
fn pd_expansion() {
    insta::assert_snapshot!(expansion("pd.fz", "Pd", Float::F64));
}

#[test]
fn pd_f32_expansion_differs_only_in_types_and_literals() {
    let f64_code = expansion("pd.fz", "Pd", Float::F64);
    let f32_code = expansion("pd.fz", "Pd", Float::F32);
    assert_eq!(f64_code.lines().count(), f32_code.lines().count());
    assert!(f32_code.contains("pub error: f32") && !f32_code.contains("f64"));
}

/// A tunable controller's expansion: the parameter struct, `eval_with` beside `eval`, and the
/// select kept where the bounds let a flank become vertical.
#[test]
fn tunable_expansion() {
    let text = "controller t {
        input e in [-1, 1] {
            n = triangle(-1, -1, 0 in [-0.5, 0.5])
            p = triangle(0 in [-0.5, 0], 0.5 in [0, 1], 1)
        }
        output u in [-1, 1] {
            lo = singleton(-0.5 in [-1, 0])
            hi = singleton(0.5)
            defuzzify = weighted_average
        }
        rules { if e is n then u is lo with 0.8 in [0.5, 1]  if e is p then u is hi }
    }";
    let controllers = compile(&SourceFile::new("t.fz", text)).unwrap();
    let options = Options {
        type_name: "T".to_string(),
        visibility: quote_pub(),
        float: Float::F64,
        lanes: false,
        tunable: true,
        source_path: None,
    };
    let tokens = generate(&controllers[0], &options).unwrap();
    let code =
        prettyplease::unparse(&syn::parse2(tokens).expect("the generated code parses as a file"));
    insta::assert_snapshot!(code);
}

/// The generated code of one controller of a `.fz` text.
fn generated(text: &str) -> String {
    let controllers = compile(&SourceFile::new("sampled.fz", text)).unwrap();
    let options = Options {
        type_name: "Sampled".to_string(),
        visibility: quote_pub(),
        float: Float::F64,
        lanes: false,
        tunable: false,
        source_path: None,
    };
    generate(&controllers[0], &options).unwrap().to_string()
}

#[test]
fn curved_terms_of_a_sampled_output_are_tabulated_unless_the_table_is_too_large() {
    let file = |resolution: u32| {
        format!(
            "controller c {{\n input x in [0, 1] {{ a = ramp(1, 0)  b = ramp(0, 1) }}\n \
             output y in [0, 10] {{ g = gauss(2, 1)  bl = bell(6, 1.5, 2)  t = triangle(0, 5, 10)\n \
             resolution = {resolution} }}\n \
             rules {{ if x is a then y is g  if x is b then y is bl  if x is b then y is t }}\n}}\n"
        )
    };
    // 2 curved terms x 1000 samples: two tables, and no `exp` or `powf` left.
    let small = generated(&file(1000));
    assert_eq!(
        small.matches("const SAMPLED_MEMBERSHIP").count(),
        2,
        "{small}"
    );
    assert!(!small.contains("exp") && !small.contains("powf"), "{small}");
    // 2 x 100000 is over the limit: computed in the loop.
    let large = generated(&file(100_000));
    assert!(!large.contains("SAMPLED_MEMBERSHIP"));
    assert!(large.contains("exp"));
}
