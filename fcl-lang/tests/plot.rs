//! `fcl_lang::plot`: control surfaces agree with the engine; the SVGs are well-formed documents.
#![cfg(feature = "plot")]

use fcl_lang::ir::OutputId;
use fcl_lang::plot::{plots, surface, surface_svg, variables_svg};
use fcl_lang::{compile, Controller, Engine, SourceFile};

fn shipped(name: &str) -> Controller {
    let path = format!("{}/../rules/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    compile(&SourceFile::new(name, text)).unwrap().remove(0)
}

#[test]
fn surface_values_are_the_engine_at_cell_centres() {
    for name in ["pd.fz", "tipper.fz"] {
        let c = shipped(name);
        let s = surface(&c, OutputId(0), 7).unwrap();
        let (x, y) = (&c.inputs[0].range, &c.inputs[1].range);
        assert_eq!(s.xs.len(), 7);
        assert_eq!(s.ys.len(), 7);
        // Centres: half a cell in from each end, evenly spaced.
        let dx = x.width() / 7.0;
        assert!((s.xs[0] - (x.lo + dx / 2.0)).abs() < 1e-12);
        assert!((s.xs[6] - (x.hi - dx / 2.0)).abs() < 1e-12);
        assert!((s.ys[3] - 0.5 * (y.lo + y.hi)).abs() < 1e-12);
        let engine = Engine::new(&c);
        for (i, j) in [(0, 0), (6, 0), (0, 6), (3, 3), (2, 5), (6, 6)] {
            let expected = engine.eval(&[s.xs[i], s.ys[j]]).unwrap()[0];
            assert_eq!(s.values[j][i], expected, "{name} at ({i}, {j})");
        }
    }
    // pd is antisymmetric: command(-e, -r) = -command(e, r), so the grid's corners are opposite.
    let s = surface(&shipped("pd.fz"), OutputId(0), 8).unwrap();
    assert!((s.values[0][0] + s.values[7][7]).abs() < 1e-12);
    assert!(
        s.values[7][7] > 0.5,
        "large error and rate: a large command"
    );
}

#[test]
fn surfaces_need_two_inputs() {
    let c = compile(&SourceFile::new(
        "one.fz",
        "controller one { input x in [0, 1] { t = ramp(0, 1) }
         output y in [0, 1] { o = triangle(0, 0.5, 1) } rules { if x is t then y is o } }",
    ))
    .unwrap()
    .remove(0);
    assert!(surface(&c, OutputId(0), 5).is_none());
    assert!(surface_svg(&c, &surface(&shipped("pd.fz"), OutputId(0), 3).unwrap()).is_err());
}

#[test]
fn svgs_are_well_formed_with_labels_and_cells() {
    let c = shipped("tipper.fz");
    let svg = variables_svg(&c).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    let texts: Vec<&str> = doc
        .descendants()
        .filter_map(|n| n.text().map(str::trim))
        .collect();
    for label in [
        "controller tipper: membership functions",
        "input service in [0, 10]",
        "output tip in [0, 30] %",
        "poor",
        "delicious",
        "generous",
    ] {
        assert!(texts.contains(&label), "no `{label}` in {texts:?}");
    }

    let s = surface(&c, OutputId(0), 10).unwrap();
    let svg = surface_svg(&c, &s).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    let filled: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("fill").is_some_and(|f| f != "none"))
        .collect();
    // 100 cells, the 100 steps of the scale and the background.
    assert!(filled.len() >= 200, "{}", filled.len());
    let texts: Vec<&str> = doc
        .descendants()
        .filter_map(|n| n.text().map(str::trim))
        .collect();
    assert!(
        texts.contains(&"controller tipper: tip % over service and food"),
        "{texts:?}"
    );
}

#[test]
fn one_input_response_is_the_engine_at_even_points() {
    let c = compile(&SourceFile::new(
        "one.fz",
        "controller one { input x in [-2, 2] { lo = ramp(2, -2) hi = ramp(-2, 2) }
         output y in [0, 1] { a = constant(0) b = linear(0.25 * x + 0.5) defuzzify = weighted_average }
         rules { if x is lo then y is a if x is hi then y is b } }",
    ))
    .unwrap()
    .remove(0);
    let points = fcl_lang::plot::response(&c, OutputId(0), 8).unwrap();
    assert_eq!(points.len(), 9);
    assert_eq!(points[0].0, -2.0);
    assert_eq!(points[8].0, 2.0);
    let engine = Engine::new(&c);
    for (x, y) in &points {
        assert_eq!(*y, engine.eval(&[*x]).unwrap()[0], "at {x}");
    }
    // Weighted average of 0 and 0.25 x + 0.5 with weights (2 - x) / 4 and (x + 2) / 4.
    let at_one = (0.75 * 0.75) / 1.0;
    assert!((points[6].1 - at_one).abs() < 1e-12, "{points:?}");
    assert!(fcl_lang::plot::response(&shipped("pd.fz"), OutputId(0), 8).is_none());
    let names: Vec<String> = plots(&c, 5)
        .unwrap()
        .into_iter()
        .map(|p| p.file_name)
        .collect();
    assert_eq!(names, ["one.svg", "one-y-response.svg"]);
}

#[test]
fn three_input_surfaces_are_slices_with_the_other_inputs_fixed() {
    let text = "controller c {
        input a in [0, 1] { lo = triangle(0, 0, 1)  hi = triangle(0, 1, 1) }
        input b in [-2, 2] { lo = triangle(-2, -2, 2)  hi = triangle(-2, 2, 2) }
        input k in [0, 10] { lo = triangle(0, 0, 10)  hi = triangle(0, 10, 10) }
        output y in [0, 1] { z = triangle(0, 0, 1)  o = triangle(0, 1, 1) }
        rules {
            if a is hi and k is hi then y is o
            if a is lo or b is lo then y is z
        }
    }";
    let c = compile(&SourceFile::new("c.fz", text)).unwrap().remove(0);
    // Over k and a, with b at 1.5.
    let at = [f64::NAN, 1.5, f64::NAN];
    let s = fcl_lang::plot::surface_slice(&c, OutputId(0), 5, (2, 0), &at).unwrap();
    let engine = Engine::new(&c);
    for (i, j) in [(0, 0), (4, 1), (2, 3)] {
        let expected = engine.eval(&[s.ys[j], 1.5, s.xs[i]]).unwrap()[0];
        assert_eq!(s.values[j][i], expected);
    }
    let svg = surface_svg(&c, &s).unwrap();
    assert!(
        svg.contains("over k and a, at b = 1.5"),
        "the caption names the fixed input"
    );
    // The same axis twice, or an axis out of range, is no surface.
    assert!(fcl_lang::plot::surface_slice(&c, OutputId(0), 5, (1, 1), &at).is_none());
    assert!(fcl_lang::plot::surface_slice(&c, OutputId(0), 5, (0, 3), &at).is_none());
    // plots() of a 3-input controller draws the default slice (first two inputs, k at 5).
    let middles = fcl_lang::plot::range_middles(&c);
    let all = fcl_lang::plot::plots_sliced(&c, 4, Some(((0, 1), &middles))).unwrap();
    assert!(all.iter().any(|p| p.file_name == "c-y-surface.svg"));
}

#[test]
fn surfaces_with_no_value_or_values_past_the_range_are_drawn_not_a_panic() {
    // A NaN default (no rule fires where `x` is between its terms) and unclamped weighted
    // outputs far outside their range: grey cells and the end colours, and the caption says so.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fz/sampled_grids.fz"
    ))
    .unwrap();
    let controllers = compile(&SourceFile::new("sampled_grids.fz", text)).unwrap();
    let c = controllers
        .iter()
        .find(|c| c.name == "unclamped_nan_default")
        .expect("the controller");
    for output in 0..c.outputs.len() as u32 {
        let s = surface(c, OutputId(output), 12).unwrap();
        assert!(s.values.iter().flatten().any(|z| z.is_nan()));
        let svg = surface_svg(c, &s).unwrap();
        roxmltree::Document::parse(&svg).expect("well-formed XML");
        assert!(svg.contains("#C8C8C8"), "no grey cell");
        assert!(svg.contains("(grey: no value)"));
        assert!(!svg.contains("NaN"), "NaN written into the SVG");
    }
    let out_of_range = surface(c, OutputId(1), 12).unwrap();
    assert!(out_of_range.values.iter().flatten().any(|z| z.abs() > 1.0));
}
