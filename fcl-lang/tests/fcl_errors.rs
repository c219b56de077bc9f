//! Malformed FCL: each file in `tests/fcl/bad/` names the codes it must report on its first
//! line; the rendered diagnostics (file:line:col, snippet, help) are insta snapshots.

use std::collections::BTreeSet;

use fcl_lang::diag::render_all_plain;
use fcl_lang::formats::fcl;
use fcl_lang::{Code, SourceFile};

fn load(path: &std::path::Path) -> SourceFile {
    let name = format!(
        "tests/fcl/bad/{}",
        path.file_name().and_then(|n| n.to_str()).unwrap_or("")
    );
    SourceFile::new(name, std::fs::read_to_string(path).unwrap())
}

/// The `FZE0...` codes named on the first line.
fn announced(file: &SourceFile) -> BTreeSet<String> {
    let first = file.text.lines().next().unwrap_or("");
    first
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| {
            w.len() == 7 && w.starts_with("FZE") && w[3..].bytes().all(|b| b.is_ascii_digit())
        })
        .map(str::to_string)
        .collect()
}

#[test]
fn bad_fcl_files_render() {
    let mut seen = BTreeSet::new();
    insta::glob!("fcl/bad/*.fcl", |path| {
        let file = load(path);
        let errors = fcl::read(&file).expect_err("a bad file must not read");
        let codes: BTreeSet<String> = errors.iter().map(|d| d.code.as_str().to_string()).collect();
        let expected = announced(&file);
        assert!(
            !expected.is_empty(),
            "{}: name the codes on the first line",
            file.name
        );
        assert!(
            expected.is_subset(&codes),
            "{}: announces {expected:?}, reports {codes:?}",
            file.name
        );
        seen.extend(codes);
        insta::assert_snapshot!(render_all_plain(&errors, &file));
    });
    for code in [
        Code::ImportSyntax,
        Code::ImportUnsupported,
        Code::AmbiguousCondition,
        Code::ImportMissing,
        Code::ImportConflict,
    ] {
        assert!(
            seen.contains(code.as_str()),
            "no bad FCL file reports {code}"
        );
    }
}

mod never_panics {
    use fcl_lang::diag::render_all_plain;
    use fcl_lang::formats::fcl;
    use fcl_lang::SourceFile;
    use proptest::prelude::*;

    const FILES: [&str; 6] = [
        include_str!("fcl/iec_valve.fcl"),
        include_str!("fcl/jfl_shapes.fcl"),
        include_str!("fcl/jfl_defaults.fcl"),
        include_str!("fcl/fuzzylite_export.fcl"),
        include_str!("fcl/fuzzylite_sugeno.fcl"),
        include_str!("fcl/bad/multi_bad_values.fcl"),
    ];
    /// Pieces an edit may insert: FCL's own words and punctuation, and a few strangers.
    const PIECES: [&str; 24] = [
        ";",
        ":",
        ":=",
        "(",
        ")",
        ",",
        "..",
        "-",
        "1e308",
        "nan",
        "0",
        "IS",
        "NOT",
        "AND",
        "OR",
        "THEN",
        "WITH",
        "TERM",
        "END_FUZZIFY",
        "RULE 9 :",
        "(*",
        "//",
        "é",
        " ",
    ];

    proptest! {
        #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

        /// Mutated files are read or rejected with diagnostics that render; never a panic.
        #[test]
        fn mutated_files_never_panic(
            which in 0..FILES.len(),
            edits in prop::collection::vec((any::<prop::sample::Index>(), 0..3usize, 0..PIECES.len()), 1..6),
        ) {
            let mut text: Vec<char> = FILES[which].chars().collect();
            for (at, kind, piece) in edits {
                let i = at.index(text.len().max(1)).min(text.len());
                match kind {
                    0 if i < text.len() => { text.remove(i); }
                    1 => { for (k, c) in PIECES[piece].chars().enumerate() { text.insert(i + k, c); } }
                    _ if i < text.len() => { text.truncate(i); }
                    _ => {}
                }
            }
            let file = SourceFile::new("mutated.fcl", text.into_iter().collect::<String>());
            if let Err(errors) = fcl::read(&file) {
                prop_assert!(!errors.is_empty());
                let rendered = render_all_plain(&errors, &file);
                prop_assert!(rendered.contains("mutated.fcl:"), "{rendered}");
            }
        }
    }
}
