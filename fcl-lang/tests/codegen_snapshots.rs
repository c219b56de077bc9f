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
