//! Prints how many statements the code generator emits for a controller.
//!
//! `cargo run -p fcl-lang --features codegen --example codegen_size -- FILE CONTROLLER`

fn main() {
    let mut args = std::env::args().skip(1);
    let (Some(path), Some(name)) = (args.next(), args.next()) else {
        eprintln!("usage: codegen_size FILE CONTROLLER");
        std::process::exit(64);
    };
    let text = std::fs::read_to_string(&path).expect("readable file");
    let file = fcl_lang::SourceFile::new(&path, text);
    let controllers = fcl_lang::compile(&file).expect("a valid rule file");
    let c = controllers
        .iter()
        .find(|c| c.name == name)
        .expect("a controller of that name");
    let options = fcl_lang::codegen::Options {
        type_name: "Generated".into(),
        visibility: Default::default(),
        float: Default::default(),
        lanes: false,
        tunable: false,
        source_path: None,
    };
    let tokens = fcl_lang::codegen::generate(c, &options)
        .expect("a supported controller")
        .to_string();
    println!(
        "{name}: {} statements, {} bytes of tokens",
        tokens.matches(" let ").count(),
        tokens.len()
    );
}
