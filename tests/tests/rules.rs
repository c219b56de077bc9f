//! Every rule base shipped in `rules/` compiles and evaluates to finite, in-range outputs.

use fcl_lang::{compile, Engine, SourceFile};

#[test]
fn every_shipped_rule_file_compiles_and_evaluates() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../rules");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "fz"))
        .collect();
    paths.sort();
    assert!(
        paths.len() >= 2,
        "rules/ holds at least tipper.fz and pd.fz"
    );
    for path in paths {
        let file = SourceFile::new(
            path.display().to_string(),
            std::fs::read_to_string(&path).unwrap(),
        );
        let controllers = compile(&file)
            .unwrap_or_else(|e| panic!("{}", fcl_lang::diag::render_all_plain(&e, &file)));
        for c in &controllers {
            let engine = Engine::new(c);
            let n = c.inputs.len();
            // Every corner of the input box, then its centre.
            for corner in 0..=(1usize << n) {
                let x: Vec<f64> = c
                    .inputs
                    .iter()
                    .enumerate()
                    .map(|(i, v)| {
                        if corner == 1 << n {
                            0.5 * (v.range.lo + v.range.hi)
                        } else if corner >> i & 1 == 1 {
                            v.range.hi
                        } else {
                            v.range.lo
                        }
                    })
                    .collect();
                for (o, y) in c.outputs.iter().zip(engine.eval(&x).unwrap()) {
                    let r = o.variable.range;
                    assert!(
                        y.is_finite() && (r.lo..=r.hi).contains(&y),
                        "{}: {} = {y} at {x:?}",
                        c.name,
                        o.variable.name
                    );
                }
            }
        }
    }
}
