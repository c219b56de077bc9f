//! Evaluates a controller with the reference engine on input rows read from standard input.
//!
//! `cargo run -p fcl-lang --example eval_stdin -- FILE < rows` prints one line of outputs per
//! row of whitespace-separated input values.

use std::io::BufRead;

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: eval_stdin FILE < rows");
        std::process::exit(64);
    };
    let text = std::fs::read_to_string(&path).expect("readable file");
    let file = fcl_lang::SourceFile::new(&path, text);
    let controllers = fcl_lang::compile(&file).expect("a valid rule file");
    let engine = fcl_lang::Engine::new(&controllers[0]);
    for line in std::io::stdin().lock().lines() {
        let line = line.expect("readable input");
        let values: Vec<f64> = line
            .split_whitespace()
            .map(|v| v.parse().expect("a number"))
            .collect();
        if values.is_empty() {
            continue;
        }
        let outputs = engine.eval(&values).expect("one value per input");
        let text: Vec<String> = outputs.iter().map(|v| format!("{v:.17e}")).collect();
        println!("{}", text.join(" "));
    }
}
