//! Snapshots of the IR of every example rule file in `rules/`, one snapshot per file.

use std::path::PathBuf;

use fcl_lang::{compile, Controller, SourceFile};

/// The example files, sorted by name.
fn rule_files() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../rules");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "fz"))
        .collect();
    files.sort();
    files
}

fn file_name(path: &std::path::Path) -> &str {
    path.file_name()
        .and_then(|n| n.to_str())
        .expect("a UTF-8 file name")
}

/// Compiles one example, named `rules/<file>` so the IR does not depend on the machine.
fn compile_example(path: &std::path::Path) -> Vec<Controller> {
    let name = format!("rules/{}", file_name(path));
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let file = SourceFile::new(name, text);
    compile(&file).unwrap_or_else(|errors| {
        panic!(
            "{} does not compile:\n{}",
            file.name,
            fcl_lang::diag::render_all_plain(&errors, &file)
        )
    })
}

#[test]
fn example_ir() {
    let files = rule_files();
    assert!(!files.is_empty(), "no .fz files in rules/");
    // `quadsim tune` writes the tuned files: their IR is the hand-written files' with other
    // numbers (sim's tests check that), and a snapshot of it would change with every run.
    for path in files
        .iter()
        .filter(|p| !file_name(p).ends_with("_tuned.fz"))
    {
        let controllers = compile_example(path);
        let name = file_name(path);
        insta::with_settings!({
            description => format!("IR of rules/{name}"),
            omit_expression => true,
        }, {
            insta::assert_debug_snapshot!(name, controllers);
        });
    }
}

#[test]
fn example_ir_is_deterministic() {
    for path in &rule_files() {
        let first = compile_example(path);
        let second = compile_example(path);
        assert_eq!(
            first,
            second,
            "{} compiles differently twice",
            path.display()
        );
        assert_eq!(
            format!("{first:#?}"),
            format!("{second:#?}"),
            "{} prints differently twice",
            path.display()
        );
    }
}
