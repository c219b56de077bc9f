//! Snapshot tests of the diagnostics for the corpus of bad rule files in `tests/bad/`.
//!
//! Every `tests/bad/*.fz` file must fail to compile; the plain rendering of all its diagnostics
//! is snapshotted. A file whose first line reads `// E0xxx: ...` must report that code, a
//! `multi_*` file must report several errors, and the corpus as a whole must cover every code.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use fcl_lang::diag::render_all_plain;
use fcl_lang::{compile, Code, Diagnostic, SourceFile};

/// The bad file at `path`, named relative to the crate so snapshots are machine independent.
fn load(path: &Path) -> SourceFile {
    let file_name = path
        .file_name()
        .and_then(|n| n.to_str())
        .expect("a UTF-8 file name");
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    SourceFile::new(format!("tests/bad/{file_name}"), text)
}

/// The diagnostics of a file that must not compile.
fn diagnostics(file: &SourceFile) -> Vec<Diagnostic> {
    match compile(file) {
        Ok(controllers) => panic!(
            "{} compiled to {} controller(s) but is in the bad corpus",
            file.name,
            controllers.len()
        ),
        Err(diagnostics) => {
            assert!(!diagnostics.is_empty(), "{}: empty error list", file.name);
            diagnostics
        }
    }
}

/// The code named by a first line such as `// FZE0105: ...`, if any.
fn announced_code(file: &SourceFile) -> Option<Code> {
    let first = file.text.lines().next()?;
    let word = first.strip_prefix("// ")?.split(':').next()?;
    let code = Code::ALL.iter().copied().find(|c| c.as_str() == word);
    assert!(
        code.is_some() || !(word.len() == 5 && word.starts_with('E')),
        "{}: `{word}` is not a known code",
        file.name
    );
    code
}

fn bad_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "fz"))
        .collect();
    files.sort();
    files
}

#[test]
fn bad_files_render() {
    insta::glob!("bad/*.fz", |path| {
        let file = load(path);
        assert!(
            file.text.starts_with("//"),
            "{}: a bad file starts with a `//` comment saying what it tests",
            file.name
        );
        let diagnostics = diagnostics(&file);
        let codes: BTreeSet<Code> = diagnostics.iter().map(|d| d.code).collect();
        if let Some(code) = announced_code(&file) {
            assert!(
                codes.contains(&code),
                "{}: announces {code} but reports {codes:?}",
                file.name
            );
        }
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        if stem.starts_with("multi_") {
            assert!(
                diagnostics.len() >= 2,
                "{}: a multi_ file shows that several errors are reported",
                file.name
            );
        }
        insta::assert_snapshot!(render_all_plain(&diagnostics, &file));
    });
}

#[test]
fn corpus_covers_every_code() {
    let files = bad_files();
    assert!(
        files.len() >= 30,
        "the corpus has only {} files",
        files.len()
    );
    let mut seen = BTreeSet::new();
    for path in &files {
        let file = load(path);
        seen.extend(diagnostics(&file).iter().map(|d| d.code));
    }
    // Codes of imported formats (FLL, FCL) cannot come from a `.fz` file: their own tests
    // (tests/fll_*.rs, tests/fcl_*.rs) cover them.
    let missing: Vec<&str> = Code::ALL
        .iter()
        .filter(|c| {
            !matches!(
                c,
                Code::ImportSyntax
                    | Code::ImportUnsupported
                    | Code::AmbiguousCondition
                    | Code::ImportMissing
                    | Code::ImportConflict
            )
        })
        .filter(|c| !seen.contains(*c))
        .map(|c| c.as_str())
        .collect();
    assert!(
        missing.is_empty(),
        "no file in tests/bad reports {}",
        missing.join(", ")
    );
}

#[test]
fn syntax_errors_come_in_several_variants() {
    let syntax = bad_files()
        .iter()
        .filter(|path| {
            let file = load(path);
            diagnostics(&file).iter().any(|d| d.code == Code::Syntax)
        })
        .count();
    assert!(syntax >= 8, "only {syntax} files report syntax errors");
}
