//! Our own FLL controllers (tests/fll/*.fll) against the outputs fuzzylite 6 computed for them.
//!
//! Each `NAME.fll` has a `NAME.csv`: the inputs `scripts/conformance` chose (the centre and
//! corners of the input box, every term vertex, 300 random points) and fuzzylite 6's outputs on
//! them (Debian's libfuzzylite 6.0, `fuzzylite::macheps` set to 0 so that it compares exactly,
//! as we do; regenerate with `scripts/conformance --fixtures-only --update-fixtures`). A NaN is
//! fuzzylite's `default: nan` when no rule fires, where ours gives the output's default.
//! Tolerance: 1e-9 x the output's range (measured worst: 6e-15).

use std::path::{Path, PathBuf};

use fcl_lang::formats::fll;
use fcl_lang::{Engine, SourceFile};

fn fixtures() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fll");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/fll exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "fll"))
        .collect();
    files.sort();
    files
}

/// Column names and rows of a fixture CSV.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let names = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .filter(|l| !l.is_empty())
        .map(|l| {
            l.split(',')
                .map(|c| {
                    if c.contains("nan") {
                        f64::NAN
                    } else {
                        c.parse().expect("a number")
                    }
                })
                .collect()
        })
        .collect();
    (names, rows)
}

#[test]
fn fixtures_match_fuzzylite() {
    let files = fixtures();
    assert!(files.len() >= 7, "only {} fixtures", files.len());
    let mut checked = 0;
    for path in &files {
        let text = std::fs::read_to_string(path).expect("readable fixture");
        let file = SourceFile::new(path.display().to_string(), text);
        let controllers = fll::read(&file).unwrap_or_else(|d| {
            panic!("{}", fcl_lang::diag::render_all_plain(&d, &file));
        });
        let c = &controllers[0];
        let (names, rows) = read_csv(&path.with_extension("csv"));
        assert!(rows.len() >= 300, "{}: {} rows", path.display(), rows.len());
        let column = |name: &str| names.iter().position(|n| n == name);
        let inputs: Vec<usize> = c
            .inputs
            .iter()
            .map(|v| column(&v.name).unwrap_or_else(|| panic!("no column {}", v.name)))
            .collect();
        let outputs: Vec<usize> = c
            .outputs
            .iter()
            .map(|o| {
                column(&o.variable.name).unwrap_or_else(|| panic!("no column {}", o.variable.name))
            })
            .collect();
        let engine = Engine::new(c);
        // fuzzylite evaluated the rows in order, as one sequence (`lock-previous`).
        let mut memory = fcl_lang::engine::Memory::new(c);
        for (r, row) in rows.iter().enumerate() {
            let x: Vec<f64> = inputs.iter().map(|&i| row[i]).collect();
            let ours = engine.step(&mut memory, &x).expect("one value per input");
            for (o, &k) in c.outputs.iter().zip(&outputs) {
                let id = c.output(&o.variable.name).expect("the output").index();
                let theirs = row[k];
                let at = format!(
                    "{} row {} {:?} output {}",
                    path.display(),
                    r + 2,
                    x,
                    o.variable.name
                );
                if theirs.is_nan() {
                    // Our default there: NaN itself for `default = nan`.
                    assert!(
                        ours[id] == o.default || ours[id].is_nan() && o.default.is_nan(),
                        "{at}: no rule fired, expected our default {}, got {}",
                        o.default,
                        ours[id]
                    );
                } else {
                    let diff = (ours[id] - theirs).abs() / o.variable.range.width();
                    assert!(
                        diff <= 1e-9,
                        "{at}: fuzzylite {theirs}, ours {}, diff {diff:e} x range",
                        ours[id]
                    );
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 3000, "only {checked} values compared");
}
