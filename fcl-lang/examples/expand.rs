//! Prints the generated code for a controller, formatted.
//!
//! `cargo run -p fcl-lang --features codegen --example expand -- FILE CONTROLLER [f32]`

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [path, name, rest @ ..] = args.as_slice() else {
        eprintln!("usage: expand FILE CONTROLLER [f32]");
        std::process::exit(64);
    };
    let text = std::fs::read_to_string(path).expect("readable file");
    let file = fcl_lang::SourceFile::new(path, text);
    let controllers = fcl_lang::compile(&file).expect("a valid rule file");
    let c = controllers
        .iter()
        .find(|c| &c.name == name)
        .expect("a controller of that name");
    let float = if rest.first().is_some_and(|f| f == "f32") {
        fcl_lang::codegen::Float::F32
    } else {
        fcl_lang::codegen::Float::F64
    };
    let options = fcl_lang::codegen::Options {
        type_name: "Generated".into(),
        visibility: Default::default(),
        float,
        lanes: false,
        tunable: false,
        source_path: None,
    };
    print!(
        "{}",
        fcl_lang::codegen::generate(c, &options).expect("a supported controller")
    );
}
