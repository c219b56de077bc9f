//! Fuzzing that stays: every reader (`.fz`, FCL, FLL) on random text and on mutations of the
//! real rule files (and of FCL/FLL written by our own writers). No panic; anything read
//! evaluates to finite values and (for `.fz` input) writes back as `.fz` that reads again; what
//! FCL/FLL input writes back is re-read without panic, a refusal only counted by the long run; a
//! refusal is a diagnostic of bounded size. The crashing inputs found so far are kept in
//! `fuzz_corpus/`.
//!
//! Budget: 120 cases per property, 360 inputs per reader (under 20 s in the test profile on an
//! idle 2-core machine); the long run is `scripts/fuzz-readers`.

use crate::fuzz_support;

use fuzz_support::{exercise, mutate, seeds, soup, Reader, Rng};
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 120,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn check_mutations(reader: Reader, seed: u64, edits: usize) {
    let seeds = seeds(reader);
    assert!(!seeds.is_empty(), "no seed files for {reader:?}");
    let mut rng = Rng::new(seed);
    let mut text = seeds[rng.below(seeds.len())].clone();
    for _ in 0..edits {
        text = mutate(&text, &mut rng);
    }
    let outcome = exercise(reader, &text, &mut rng);
    assert_eq!(
        outcome.non_finite, 0,
        "non-finite output for seed {seed}:\n{text}"
    );
    assert_eq!(
        outcome.unreadable_writes + outcome.unreadable_imports,
        0,
        "a written file does not read back, seed {seed}:\n{text}"
    );
}

fn check_soup(reader: Reader, seed: u64) {
    let mut rng = Rng::new(seed);
    let text = soup(&mut rng);
    let outcome = exercise(reader, &text, &mut rng);
    assert_eq!(outcome.non_finite, 0, "{text}");
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn fz_mutations(seed in any::<u64>(), edits in 1usize..6) {
        check_mutations(Reader::Fz, seed, edits);
    }

    #[test]
    fn fcl_mutations(seed in any::<u64>(), edits in 1usize..6) {
        check_mutations(Reader::Fcl, seed, edits);
    }

    #[test]
    fn fll_mutations(seed in any::<u64>(), edits in 1usize..6) {
        check_mutations(Reader::Fll, seed, edits);
    }

    #[test]
    fn fis_mutations(seed in any::<u64>(), edits in 1usize..6) {
        check_mutations(Reader::Fis, seed, edits);
    }

    #[test]
    fn fz_soup(seed in any::<u64>()) {
        check_soup(Reader::Fz, seed);
    }

    #[test]
    fn fcl_soup(seed in any::<u64>()) {
        check_soup(Reader::Fcl, seed);
    }

    #[test]
    fn fll_soup(seed in any::<u64>()) {
        check_soup(Reader::Fll, seed);
    }

    #[test]
    fn fis_soup(seed in any::<u64>()) {
        check_soup(Reader::Fis, seed);
    }

    #[test]
    fn any_bytes_in_every_reader(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let mut rng = Rng::new(bytes.len() as u64);
        for reader in Reader::ALL {
            exercise(reader, &text, &mut rng);
        }
    }
}

/// Every file in `fuzz_corpus/` (inputs that once crashed, hung or misled a reader): no panic,
/// and a refusal is a diagnostic.
#[test]
fn the_corpus_of_past_crashes_reads_without_panic() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fuzz_corpus");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .expect("the corpus directory")
        .map(|e| e.expect("an entry").path())
        .collect();
    paths.sort();
    assert!(paths.len() >= 6, "corpus: {paths:?}");
    for path in paths {
        let reader = match path.extension().and_then(|x| x.to_str()) {
            Some("fz") => Reader::Fz,
            Some("fcl") => Reader::Fcl,
            Some("fll") => Reader::Fll,
            Some("fis") => Reader::Fis,
            _ => continue,
        };
        let bytes = std::fs::read(&path).expect("readable");
        let text = String::from_utf8_lossy(&bytes);
        let outcome = exercise(reader, &text, &mut Rng::new(1));
        assert_eq!(outcome.non_finite, 0, "{}", path.display());
        assert_eq!(
            outcome.unreadable_writes + outcome.unreadable_imports,
            0,
            "{}: a written file does not read back",
            path.display()
        );
        let refused = path
            .file_stem()
            .and_then(|s| s.to_str())
            .is_some_and(|s| s.starts_with("refused_"));
        assert_eq!(!outcome.accepted, refused, "{}", path.display());
    }
}
