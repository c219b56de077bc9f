//! Tunable numbers (`in [lo, hi]` after a shape parameter or a weight): named and placed in
//! the IR, moved by `Controller::with_values`, written back into the text by `retune_text`
//! and kept by the `.fz` writer and the formatter.

use fcl_lang::ir::{Shape, Site};
use fcl_lang::tune::{retune_text, TuneError};
use fcl_lang::{compile, Engine, SourceFile};

const FILE: &str = "controller c {
    input e in [-1, 1] {
        neg  = triangle(-2, -1, 0 in [-0.3, 0.3])
        zero = triangle(-1 in [-1, -0.2], 0, 1 in [0.2, 1])
        pos  = points((0, 0), (1 in [0.5, 1.5], 1 in [0.5, 1]))
    }
    input d in [-1, 1] {
        any = triangle(-2, 0, 2)
    }
    output u in [-1, 1] {
        down = singleton(-1 in [-1, -0.5])
        hold = singleton(0)
        up   = linear(0.5 in [0, 1] * e - 0.2 in [0.1, 0.3] * d - 0.1 in [-0.5, 0.5])
        defuzzify = weighted_average
    }

    rules {
        if e is neg then u is down with 0.9 in [0.5, 1]
        if e is zero then u is hold
        if e is pos and d is any then u is up
    }
}
";

fn controller(text: &str) -> fcl_lang::Controller {
    compile(&SourceFile::new("t.fz", text))
        .unwrap_or_else(|e| panic!("compiles: {e:?}"))
        .remove(0)
}

#[test]
fn every_bounded_number_is_named_and_placed_in_the_order_written() {
    let c = controller(FILE);
    let names: Vec<&str> = c.tunables.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "e_neg_c",
            "e_zero_a",
            "e_zero_c",
            "e_pos_x2",
            "e_pos_y2",
            "u_down_x",
            "u_up_e",
            "u_up_d",
            "u_up_constant",
            "rule1_u_weight",
        ]
    );
    assert_eq!(
        c.tunable_values(),
        [0.0, -1.0, 1.0, 1.0, 1.0, -1.0, 0.5, 0.2, 0.1, 0.9]
    );
    // `- 0.2 in [0.1, 0.3] * d` is the number 0.2 in [0.1, 0.3], whose place holds its
    // negation: the coefficient -0.2.
    let d = &c.tunables[7];
    assert!(d.sites[0].negated);
    assert_eq!((d.lo, d.hi), (0.1, 0.3));
    assert_eq!(c.value_at(d.sites[0].site), -0.2);
    let k = &c.tunables[8];
    assert!(k.sites[0].negated);
    assert_eq!((k.lo, k.hi), (-0.5, 0.5));
    assert!(c.tunables.iter().all(|t| t.sites.len() == 1 && !t.named));
    assert!(matches!(
        c.tunables[3].sites[0].site,
        Site::Input { slot: 2, .. }
    ));
    assert!(matches!(
        c.tunables[4].sites[0].site,
        Site::Input { slot: 3, .. }
    ));
    assert!(matches!(
        c.tunables[8].sites[0].site,
        Site::Output { slot: 2, .. }
    ));
    assert!(matches!(
        c.tunables[9].sites[0].site,
        Site::Weight { consequent: 0, .. }
    ));
}

/// The text with every tuning bound cut out (a variable's own `in [lo, hi]` range stays).
fn without_bounds(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let trimmed = line.trim_start();
        let declares = trimmed.starts_with("input ") || trimmed.starts_with("output ");
        let mut rest = line;
        if declares {
            let range_end = rest.find(']').expect("a range") + 1;
            out.push_str(&rest[..range_end]);
            rest = &rest[range_end..];
        }
        while let Some(at) = rest.find(" in [") {
            out.push_str(&rest[..at]);
            let close = rest[at..].find(']').expect("bounds close");
            rest = &rest[at + close + 1..];
        }
        out.push_str(rest);
        out.push('\n');
    }
    out
}

#[test]
fn the_bounds_change_nothing_but_the_list_of_tunables() {
    let plain = controller(&without_bounds(FILE));
    assert!(plain.tunables.is_empty());
    let mut bounded = controller(FILE);
    bounded.tunables.clear();
    assert_eq!(
        fcl_lang::formats::fz::write(&plain),
        fcl_lang::formats::fz::write(&bounded)
    );
}

#[test]
fn with_values_moves_exactly_the_tunable_numbers() {
    let c = controller(FILE);
    let mut values = c.tunable_values();
    values[1] = -0.5; // e_zero_a
    values[6] = 0.25; // u_up_e
    values[9] = 0.6; // rule1_u_weight
    let moved = c.with_values(&values).expect("inside the bounds");
    assert_eq!(moved.tunable_values(), values);
    assert_eq!(
        moved.inputs[0].terms[1].shape,
        Shape::Triangle {
            a: -0.5,
            b: 0.0,
            c: 1.0
        }
    );
    assert_eq!(moved.rules[0].consequents[0].weight, 0.6);
    // Everything else is the same controller.
    let mut back = moved.clone();
    back = back.with_values(&c.tunable_values()).expect("inside");
    assert_eq!(back, c);
    // And the engine sees the new numbers: zero's left flank moved from -1 to -0.5.
    let at = [-0.75, 0.0];
    let before = Engine::new(&c).eval(&at).expect("evaluates")[0];
    let after = Engine::new(&moved).eval(&at).expect("evaluates")[0];
    assert_ne!(before, after);
}

#[test]
fn with_values_refuses_a_wrong_length_and_values_outside_the_bounds() {
    let c = controller(FILE);
    assert_eq!(
        c.with_values(&[0.0]),
        Err(TuneError::Length {
            expected: 10,
            found: 1
        })
    );
    let mut values = c.tunable_values();
    values[0] = 0.31;
    let err = c.with_values(&values).unwrap_err();
    assert_eq!(
        err.to_string(),
        "`e_neg_c` = 0.31 is outside its bounds [-0.3, 0.3]"
    );
    values[0] = f64::NAN;
    assert!(matches!(
        c.with_values(&values),
        Err(TuneError::OutOfBounds { .. })
    ));
}

#[test]
fn retuned_text_changes_only_the_numbers_and_compiles_to_the_moved_controller() {
    let c = controller(FILE);
    let mut values = c.tunable_values();
    values[0] = 0.125;
    values[7] = 0.25; // the number after `-`: the coefficient is -0.25
    values[8] = -0.375; // after `-` too: the constant is 0.375
    values[9] = 0.5;
    let changes: Vec<_> = c.tunables.iter().zip(values.iter().copied()).collect();
    let text = retune_text(FILE, &changes);
    assert!(text.contains("neg  = triangle(-2, -1, 0.125 in [-0.3, 0.3])"));
    assert!(text.contains("- 0.25 in [0.1, 0.3] * d - -0.375 in [-0.5, 0.5])"));
    assert!(text.contains("with 0.5 in [0.5, 1]"));
    let again = controller(&text);
    assert_eq!(again.tunable_values(), values);
    let moved = c.with_values(&values).expect("inside");
    assert_eq!(
        fcl_lang::formats::fz::write(&again),
        fcl_lang::formats::fz::write(&moved)
    );
}

#[test]
fn the_fz_writer_keeps_the_bounds() {
    let c = controller(FILE);
    let text = fcl_lang::formats::fz::write(&c);
    assert!(
        text.contains("zero = triangle(-1 in [-1, -0.2], 0, 1 in [0.2, 1])"),
        "{text}"
    );
    assert!(text.contains("with 0.9 in [0.5, 1]"), "{text}");
    let again = controller(&text);
    assert_eq!(again.tunable_values(), c.tunable_values());
    let bounds = |c: &fcl_lang::Controller| -> Vec<(String, f64, f64)> {
        c.tunables
            .iter()
            .map(|t| (t.name.clone(), t.lo, t.hi))
            .collect()
    };
    assert_eq!(bounds(&again), bounds(&c));
}

#[test]
fn bounds_a_tuner_could_leave_the_term_valid_in_are_accepted() {
    // Two shoulders that may meet (b == c is a valid trapezoid) and a ramp whose ends stay apart.
    let text = "controller c {
        input e in [-1, 1] {
            t = trapezoid(-1, -0.2 in [-0.5, 0], 0.2 in [0, 0.5], 1)
            r = ramp(0 in [-0.5, 0.1], 0.5 in [0.2, 0.9])
            g = gauss(0, 0.3 in [0.05, 1])
        }
        output u in [0, 1] { a = triangle(0, 0.5, 1) }
        rules { if e is t then u is a  if e is r then u is a  if e is g then u is a }
    }";
    assert_eq!(controller(text).tunables.len(), 5);
}

#[test]
fn a_negative_first_coefficient_keeps_its_bounds_through_the_fz_writer() {
    // The first term's `-` is the literal's sign, a later one an operator: the writer must
    // write the bounds each way (a fuzzing find).
    let text = "controller c {
        input x in [0, 10] { a = triangle(0, 5, 10) }
        output u in [-20, 20] {
            l = linear(-1 in [-2, 0] * x - 3 in [1, 4])
            defuzzify = weighted_average
        }
        rules { if x is a then u is l }
    }";
    let c = controller(text);
    let written = fcl_lang::formats::fz::write(&c);
    assert!(
        written.contains("l = linear(-1 in [-2, 0] * x - 3 in [1, 4])"),
        "{written}"
    );
    let again = controller(&written);
    assert_eq!(again.tunable_values(), c.tunable_values());
    assert_eq!(
        again
            .tunables
            .iter()
            .map(|t| (t.lo, t.hi))
            .collect::<Vec<_>>(),
        [(-2.0, 0.0), (1.0, 4.0)]
    );
}

const TIED: &str = "controller c {
    input e in [-1, 1] {
        nb = trapezoid(-1, -1, -0.6 in [-0.8, -0.4] as outer, -0.2 in [-0.35, -0.05] as inner)
        ns = triangle(outer, inner, 0)
        ze = triangle(inner, 0, -inner)
        ps = triangle(0, -inner, -outer)
        pb = trapezoid(-inner, -outer, 1, 1)
    }
    output u in [-10, 10] {
        lo   = singleton(-5 in [-8, -2] as push)
        hi   = singleton(-push)
        line = linear(2 in [1, 3] as gain * e - gain)
        defuzzify = weighted_average
    }

    rules {
        if e is nb then u is lo with 0.9 in [0.5, 1] as sure
        if e is ns or e is ze or e is ps then u is line
        if e is pb then u is hi with sure
    }
}
";

#[test]
fn a_named_number_is_one_tunable_at_every_place_that_names_it() {
    let c = controller(TIED);
    let names: Vec<&str> = c.tunables.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(names, ["outer", "inner", "push", "gain", "sure"]);
    assert!(c.tunables.iter().all(|t| t.named));
    let places: Vec<usize> = c.tunables.iter().map(|t| t.sites.len()).collect();
    // outer: nb, ns, ps (negated), pb (negated); inner: nb, ns, ze twice, ps, pb; push: lo,
    // hi; gain: the coefficient and the constant; sure: two weights.
    assert_eq!(places, [4, 6, 2, 2, 2]);
    assert_eq!(c.tunable_values(), [-0.6, -0.2, -5.0, 2.0, 0.9]);
    // The places hold the value or its negation, as written.
    assert_eq!(
        c.inputs[0].terms[2].shape,
        Shape::Triangle {
            a: -0.2,
            b: 0.0,
            c: 0.2
        }
    );
    assert_eq!(
        c.outputs[0].variable.terms[1].shape,
        Shape::Singleton { x: 5.0 }
    );
    assert_eq!(
        c.outputs[0].variable.terms[2].shape,
        Shape::Linear {
            coefficients: vec![2.0],
            constant: -2.0
        }
    );
    assert_eq!(c.rules[2].consequents[0].weight, 0.9);

    // Moving one moves all of its places.
    let moved = c
        .with_values(&[-0.5, -0.1, -4.0, 1.5, 0.6])
        .expect("inside");
    assert_eq!(
        moved.inputs[0].terms[4].shape,
        Shape::Trapezoid {
            a: 0.1,
            b: 0.5,
            c: 1.0,
            d: 1.0
        }
    );
    assert_eq!(
        moved.outputs[0].variable.terms[1].shape,
        Shape::Singleton { x: 4.0 }
    );
    assert_eq!(
        moved.outputs[0].variable.terms[2].shape,
        Shape::Linear {
            coefficients: vec![1.5],
            constant: -1.5
        }
    );
    assert_eq!(moved.rules[2].consequents[0].weight, 0.6);

    // The text keeps the names; only the declarations change.
    let changes: Vec<_> = c
        .tunables
        .iter()
        .zip([-0.5, -0.1, -4.0, 1.5, 0.6])
        .collect();
    let text = retune_text(TIED, &changes);
    assert!(text.contains("-0.5 in [-0.8, -0.4] as outer, -0.1 in [-0.35, -0.05] as inner)"));
    assert!(text.contains("ze = triangle(inner, 0, -inner)"));
    assert!(text.contains("with 0.6 in [0.5, 1] as sure"));
    assert_eq!(
        controller(&text).tunable_values(),
        [-0.5, -0.1, -4.0, 1.5, 0.6]
    );

    // The `.fz` writer writes the declarations and the names; the formatter keeps them.
    let written = fcl_lang::formats::fz::write(&c);
    // Blanks aside: the writer aligns a block's `=` (the formatter's layout).
    let flat = written.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(flat.contains("hi = singleton(-push)"), "{written}");
    assert!(
        flat.contains("line = linear(2 in [1, 3] as gain * e - gain)"),
        "{written}"
    );
    assert!(
        written.contains("if e is pb then u is hi with sure"),
        "{written}"
    );
    let again = controller(&written);
    assert_eq!(again.tunable_values(), c.tunable_values());
    assert_eq!(
        again
            .tunables
            .iter()
            .map(|t| t.sites.len())
            .collect::<Vec<_>>(),
        places
    );
    let formatted = fcl_lang::format::format(&SourceFile::new("t.fz", TIED)).expect("formats");
    assert_eq!(formatted, TIED);
}

#[test]
fn names_must_be_declared_once_and_bounds_hold_at_every_place() {
    let errors = |text: &str| -> Vec<String> {
        match compile(&SourceFile::new("t.fz", text)) {
            Ok(_) => Vec::new(),
            Err(e) => e
                .iter()
                .map(|d| format!("{}: {}", d.code.as_str(), d.message))
                .collect(),
        }
    };
    let unknown = TIED.replace("hi   = singleton(-push)", "hi   = singleton(-puhs)");
    assert_eq!(
        errors(&unknown),
        ["FZE0114: `puhs` is not a declared tunable number"]
    );
    let twice = TIED.replace("as gain * e", "as push * e");
    assert!(
        errors(&twice).contains(&"FZE0113: tunable number `push` is declared twice".to_string()),
        "{:?}",
        errors(&twice)
    );
    // Inner bounds reaching -0.5 let the inner knot pass the outer one (which may be -0.4):
    // nb's shoulder and ns's feet would cross.
    let broken = TIED.replace(
        "as outer, -0.2 in [-0.35, -0.05]",
        "as outer, -0.2 in [-0.5, -0.05]",
    );
    let found = errors(&broken);
    assert!(
        found
            .iter()
            .any(|e| e.starts_with("FZE0202: the bounds of `")
                && e.contains("allow an invalid term")),
        "{found:?}"
    );
}
