//! Our own `.fis` systems (tests/fis/*.fis) against the outputs Octave's fuzzy-logic-toolkit
//! 0.4.6 computed for them, their round trip through the writer, and the toolkit quirks we
//! do not follow.
//!
//! Each `NAME.fis` has a `NAME.csv` without a header: the inputs (21 points per input over the
//! ranges) and the toolkit's outputs there (`scripts/conformance-fis --update-fixtures`, sugeno
//! systems with `AggMethod='sum'`, MATLAB's rule). Tolerance: 1e-9 x the output's range
//! (measured worst: 9e-16).

use std::path::{Path, PathBuf};

use fcl_lang::formats::{fis, fz};
use fcl_lang::{Engine, SourceFile};

fn fixtures() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fis");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/fis exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "fis"))
        .collect();
    files.sort();
    files
}

fn read(path: &Path) -> fcl_lang::Controller {
    let text = std::fs::read_to_string(path).expect("readable fixture");
    let file = SourceFile::new(path.display().to_string(), text);
    let mut controllers = fis::read(&file)
        .unwrap_or_else(|d| panic!("{}", fcl_lang::diag::render_all_plain(&d, &file)));
    controllers.remove(0)
}

#[test]
fn fixtures_match_the_octave_toolkit() {
    let files = fixtures();
    assert!(files.len() >= 7, "only {} fixtures", files.len());
    let mut checked = 0;
    for path in &files {
        let c = read(path);
        let text = std::fs::read_to_string(path.with_extension("csv")).expect("a csv");
        let engine = Engine::new(&c);
        let n = c.inputs.len();
        for (r, line) in text.lines().enumerate() {
            let row: Vec<f64> = line
                .split(',')
                .map(|v| v.parse().expect("a number"))
                .collect();
            assert_eq!(
                row.len(),
                n + c.outputs.len(),
                "{} row {}",
                path.display(),
                r + 1
            );
            let ours = engine.eval(&row[..n]).expect("one value per input");
            for (k, o) in c.outputs.iter().enumerate() {
                let theirs = row[n + k];
                let diff = (ours[k] - theirs).abs() / o.variable.range.width();
                assert!(
                    diff <= 1e-9,
                    "{} row {} {:?} output {}: toolkit {theirs}, ours {}",
                    path.display(),
                    r + 1,
                    &row[..n],
                    o.variable.name,
                    ours[k]
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 3000, "only {checked} values compared");
}

#[test]
fn written_fis_reads_back_to_the_same_controller() {
    for path in fixtures() {
        let c = read(&path);
        let text = fis::write(&c).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let back = fis::read(&SourceFile::new("back.fis", text.clone()))
            .unwrap_or_else(|d| panic!("{}: {d:?}\n{text}", path.display()));
        assert_eq!(
            fz::write_all(&back),
            fz::write_all(std::slice::from_ref(&c)),
            "{}",
            path.display()
        );
    }
}

const ONE_RULE: &str = "[System]
Name='one-rule'
Type='mamdani'
NumInputs=1
NumOutputs=1
NumRules=1
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='x'
Range=[0 1]
NumMFs=1
MF1='any':'trapmf',[-1 0 1 2]

[Output1]
Name='y'
Range=[0 10]
NumMFs=1
MF1='low':'trimf',[0 2 4]

[Rules]
1, 1 (1) : 1
";

/// The toolkit's `max` of a single rule's row collapses the set to its height, so it answers the
/// middle of the range (5); MATLAB aggregates one set into itself: the triangle's centroid, 2.
#[test]
fn a_one_rule_system_has_the_centroid_of_its_one_set() {
    let c = fis::read(&SourceFile::new("one.fis", ONE_RULE)).expect("reads");
    let y = Engine::new(&c[0]).eval(&[0.5]).expect("evaluates")[0];
    assert!((y - 2.0).abs() < 1e-12, "{y}");
}

/// Where no rule fires MATLAB answers the middle of the output's range (the toolkit NaN).
#[test]
fn no_rule_firing_gives_the_middle_of_the_range() {
    let text = ONE_RULE.replace("[-1 0 1 2]", "[0.5 0.6 0.7 0.8]");
    let c = fis::read(&SourceFile::new("one.fis", text)).expect("reads");
    let y = Engine::new(&c[0]).eval(&[0.1]).expect("evaluates")[0];
    assert_eq!(y, 5.0);
}

/// Names `.fz` cannot write are rewritten, each with a note; the meaning is unchanged.
#[test]
fn names_are_mapped_with_one_note_each() {
    let import = fis::read_with_notes(&SourceFile::new("one.fis", ONE_RULE)).expect("reads");
    let c = &import.controllers[0];
    assert_eq!(c.name, "one_rule");
    let renames: Vec<&str> = import
        .notes
        .iter()
        .filter(|n| n.message.contains("is not a .fz name"))
        .map(|n| n.message.as_str())
        .collect();
    assert_eq!(renames.len(), 1, "{renames:?}");
    assert!(renames[0].contains("`one-rule`") && renames[0].contains("`one_rule`"));
}

/// A hedged conclusion and an unknown method are one error each, naming the line.
#[test]
fn unreadable_constructs_are_one_error_each() {
    let text = ONE_RULE
        .replace("1, 1 (1) : 1", "1, -1 (1) : 1")
        .replace("ImpMethod='min'", "ImpMethod='custom_implication'");
    let file = SourceFile::new("bad.fis", text);
    let errors = fis::read(&file).expect_err("refused");
    assert_eq!(errors.len(), 2, "{errors:?}");
    let rendered = fcl_lang::diag::render_all_plain(&errors, &file);
    assert!(rendered.contains("bad.fis:9:"), "{rendered}");
    assert!(rendered.contains("a negated conclusion"), "{rendered}");
}

/// Sugeno values are not clamped to the output range, as in MATLAB.
#[test]
fn sugeno_values_may_leave_the_range() {
    let text = ONE_RULE
        .replace("Type='mamdani'", "Type='sugeno'")
        .replace("DefuzzMethod='centroid'", "DefuzzMethod='wtaver'")
        .replace("MF1='low':'trimf',[0 2 4]", "MF1='far':'linear',[30 0]");
    let c = fis::read(&SourceFile::new("s.fis", text)).expect("reads");
    let y = Engine::new(&c[0]).eval(&[0.5]).expect("evaluates")[0];
    assert_eq!(y, 15.0);
}

/// `rules/*.fz` and the code generator's corpus, made MATLAB-shaped (mamdani outputs on
/// `samples = 101`, sugeno ones unclamped, defaults at the middle), survive `.fz -> .fis -> .fz`
/// or the writer names what `.fis` cannot hold.
#[test]
fn shipped_controllers_survive_fis_or_say_why_not() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(root.join("rules"))
        .expect("rules/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "fz"))
        .collect();
    paths.push(root.join("tests/fz/coverage.fz"));
    paths.push(root.join("tests/fz/sampled_grids.fz"));
    paths.sort();
    let (mut written, mut refused) = (0, 0);
    for path in paths {
        let text = std::fs::read_to_string(&path).expect("readable");
        let file = SourceFile::new(path.display().to_string(), text);
        let controllers = fcl_lang::compile(&file).expect("shipped files compile");
        // A .fis system has one defuzzifier: each output goes alone, with the rules that
        // conclude it.
        for mut c in controllers.iter().flat_map(one_per_output) {
            // `.fis` has no place for documentation and units (the writer keeps them as `%`
            // comments, which MATLAB and our reader skip).
            c.doc.clear();
            c.rules.iter_mut().for_each(|r| r.doc.clear());
            // Nor for tuning bounds: the writer writes the numbers and drops them.
            c.tunables.clear();
            let variables = c
                .inputs
                .iter_mut()
                .chain(c.outputs.iter_mut().map(|o| &mut o.variable));
            for v in variables {
                v.doc.clear();
                v.unit = None;
                v.terms.iter_mut().for_each(|t| t.doc.clear());
            }
            for o in &mut c.outputs {
                let weighted = o.defuzzifier.is_weighted();
                o.resolution = (!weighted).then_some(fis::SAMPLES);
                o.grid = fcl_lang::ir::Grid::Endpoints;
                o.clamp = !weighted;
                o.default = 0.5 * (o.variable.range.lo + o.variable.range.hi);
            }
            let name = format!(
                "{}::{}::{}",
                path.display(),
                c.name,
                c.outputs[0].variable.name
            );
            // MATLAB's sugeno systems weigh each rule on its own and ignore the implication.
            if c.outputs[0].defuzzifier.is_weighted() {
                c.operators.aggregation = fcl_lang::ir::Aggregation::Sum;
                c.operators.implication = fcl_lang::ir::Implication::Min;
            }
            // `.2` and `.05` read as `very` and `somewhat`, whichever way they were written.
            c.rules.iter_mut().for_each(power_as_word);
            // It comes back as the `constant` it stands for.
            if c.outputs[0].defuzzifier.is_weighted() {
                for t in &mut c.outputs[0].variable.terms {
                    if let fcl_lang::ir::Shape::Singleton { x } = t.shape {
                        t.shape = fcl_lang::ir::Shape::Constant { value: x };
                    }
                }
            }
            match fis::write(&c) {
                Ok(text) => {
                    let back = fis::read(&SourceFile::new("trip.fis", text.clone()))
                        .unwrap_or_else(|d| panic!("{name}: {d:?}\n{text}"));
                    assert_eq!(
                        fz::write_all(&back),
                        fz::write_all(std::slice::from_ref(&c)),
                        "{name}"
                    );
                    written += 1;
                }
                Err(e) => {
                    let known = [
                        "has no .fis membership function",
                        "a condition .fis cannot write",
                        "another method than the first output",
                        "no .fis name",
                        ".fis has no name",
                        "concludes one term in several rules",
                        "dsigmf",
                        "a hedged conclusion .fis cannot write",
                        "a condition on an output",
                        "is a Tsukamoto output",
                    ];
                    assert!(
                        known.iter().any(|k| e.message.contains(k)),
                        "{name}: unexpected export error: {}",
                        e.message
                    );
                    println!("{name}: {}", e.message);
                    refused += 1;
                }
            }
        }
    }
    println!("{written} written and read back, {refused} refused with a reason");
    assert!(written >= 10, "only {written} controllers written");
}

/// `power(2)` as `very` and `power(0.5)` as `somewhat`: the same degrees, read back so.
fn power_as_word(r: &mut fcl_lang::ir::Rule) {
    use fcl_lang::ir::{Expr, Hedge};
    fn word(h: &mut Hedge) {
        match *h {
            Hedge::Power(2.0) => *h = Hedge::Very,
            Hedge::Power(0.5) => *h = Hedge::Somewhat,
            _ => {}
        }
    }
    fn walk(e: &mut Expr) {
        match e {
            Expr::Is { hedges, .. } | Expr::Concluded { hedges, .. } => {
                hedges.iter_mut().for_each(word)
            }
            Expr::And(items, _) | Expr::Or(items, _) => items.iter_mut().for_each(walk),
            Expr::Not(inner, _) => walk(inner),
        }
    }
    walk(&mut r.antecedent);
    r.consequents
        .iter_mut()
        .for_each(|q| q.hedges.iter_mut().for_each(word));
}

/// The controller once per output, with only that output's conclusions.
fn one_per_output(c: &fcl_lang::Controller) -> Vec<fcl_lang::Controller> {
    (0..c.outputs.len())
        .map(|k| {
            let mut one = c.clone();
            one.outputs = vec![c.outputs[k].clone()];
            // The output's own aggregation becomes the controller's: it is the only one.
            one.operators = c.outputs[k].operators(c.operators);
            one.outputs[0].aggregation = None;
            one.rules = c
                .rules
                .iter()
                .filter_map(|r| {
                    let mut r = r.clone();
                    r.consequents.retain(|q| q.output.index() == k);
                    r.consequents
                        .iter_mut()
                        .for_each(|q| q.output = fcl_lang::ir::OutputId(0));
                    (!r.consequents.is_empty()).then_some(r)
                })
                .collect();
            one
        })
        .collect()
}

/// fuzzylite writes its own shapes into `.fis` files under names MATLAB does not have; they
/// read as those shapes, and the writer uses the same names.
#[test]
fn fuzzylites_fis_names_read_as_its_shapes() {
    use fcl_lang::ir::Shape;
    let text = ONE_RULE
        .replace(
            "NumMFs=1\nMF1='any':'trapmf',[-1 0 1 2]",
            "NumMFs=6\nMF1='r':'rampmf',[0 1]\nMF2='q':'rectmf',[0.2 0.4]\nMF3='c':'concavemf',[0.5 0.8]\nMF4='k':'cosinemf',[0.5 0.4]\nMF5='s':'spikemf',[0.5 0.2]\nMF6='d':'discretemf',[0 0 0.5 1 1 0]",
        )
        .replace("1, 1 (1) : 1", "1, 1 (1) : 1\n6, 1 (1) : 1")
        .replace("NumRules=1", "NumRules=2");
    let c = &fis::read(&SourceFile::new("fl.fis", text)).expect("reads")[0];
    let shapes: Vec<&Shape> = c.inputs[0].terms.iter().map(|t| &t.shape).collect();
    assert_eq!(
        shapes[0],
        &Shape::Ramp {
            start: 0.0,
            end: 1.0
        }
    );
    assert_eq!(
        shapes[1],
        &Shape::Rectangle {
            start: 0.2,
            end: 0.4
        }
    );
    assert_eq!(
        shapes[2],
        &Shape::Concave {
            inflection: 0.5,
            end: 0.8
        }
    );
    assert_eq!(
        shapes[3],
        &Shape::Cosine {
            center: 0.5,
            width: 0.4
        }
    );
    assert_eq!(
        shapes[4],
        &Shape::Spike {
            center: 0.5,
            width: 0.2
        }
    );
    assert_eq!(
        shapes[5],
        &Shape::Points(vec![(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)])
    );
    let written = fis::write(c).expect("writes");
    assert!(written.contains("'q':'rectmf',[0.2 0.4]"), "{written}");
}

/// A system type other than mamdani and sugeno (fuzzylite's `hybrid`, `tsukamoto`) is one
/// error: nothing after it is read on a guess.
#[test]
fn an_unknown_system_type_is_one_error() {
    let text = ONE_RULE.replace("Type='mamdani'", "Type='hybrid'");
    let errors = fis::read(&SourceFile::new("h.fis", text)).expect_err("refused");
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].message.contains("`hybrid`"));
}
