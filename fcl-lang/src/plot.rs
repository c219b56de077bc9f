//! SVG plots (feature `plot`): every variable's terms, the control surface of a two-input
//! controller as a heat map and the response curve of a one-input controller, both computed
//! with the reference [`Engine`].

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::engine::Engine;
use crate::ir::{Controller, OutputId, Shape, Variable};

/// Width of every plot, in pixels.
const WIDTH: u32 = 900;
/// Height of one variable's panel, in pixels.
const PANEL_HEIGHT: u32 = 300;
/// Samples per term across a variable's range (vertices are added exactly).
const SAMPLES: usize = 600;

/// Term colours: matplotlib's "tab10" qualitative palette, readable on white.
const TERM_COLORS: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// Why a plot could not be drawn.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlotError {
    /// The drawing library failed.
    #[error("cannot draw the plot: {0}")]
    Draw(String),
}

fn draw_error<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// One output evaluated on a grid of cell centres over two inputs, the others held fixed.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// The output shown.
    pub output: OutputId,
    /// The inputs along the horizontal and the vertical axis.
    pub axes: (usize, usize),
    /// Every input's value where it is not an axis (the axes' entries are unused), as MATLAB's
    /// `gensurf` holds the other inputs at reference values.
    pub at: Vec<f64>,
    /// Cell centres along the first input.
    pub xs: Vec<f64>,
    /// Cell centres along the second input.
    pub ys: Vec<f64>,
    /// `values[j][i]` is the output at `(xs[i], ys[j])`.
    pub values: Vec<Vec<f64>>,
}

/// `n` cell centres splitting `[lo, hi]` evenly.
fn centres(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let width = (hi - lo) / n as f64;
    (0..n).map(|i| lo + (i as f64 + 0.5) * width).collect()
}

/// The output on a `steps` x `steps` grid, or `None` unless the controller has two inputs.
pub fn surface(controller: &Controller, output: OutputId, steps: usize) -> Option<Surface> {
    if controller.inputs.len() != 2 {
        return None;
    }
    surface_slice(controller, output, steps, (0, 1), &[f64::NAN; 2])
}

/// The middle of every input's range: the default point for the inputs a slice holds fixed.
pub fn range_middles(controller: &Controller) -> Vec<f64> {
    controller
        .inputs
        .iter()
        .map(|v| 0.5 * (v.range.lo + v.range.hi))
        .collect()
}

/// The output over inputs `axes` on a `steps` x `steps` grid, every other input `i` at
/// `at[i]`; `None` when an axis is not an input, the axes are the same, or `at` has not one
/// value per input.
pub fn surface_slice(
    controller: &Controller,
    output: OutputId,
    steps: usize,
    axes: (usize, usize),
    at: &[f64],
) -> Option<Surface> {
    let n = controller.inputs.len();
    if axes.0 >= n || axes.1 >= n || axes.0 == axes.1 || at.len() != n {
        return None;
    }
    let (x, y) = (&controller.inputs[axes.0], &controller.inputs[axes.1]);
    let steps = steps.max(1);
    let xs = centres(x.range.lo, x.range.hi, steps);
    let ys = centres(y.range.lo, y.range.hi, steps);
    let engine = Engine::new(controller);
    let mut point = at.to_vec();
    let values = ys
        .iter()
        .map(|&yv| {
            xs.iter()
                .map(|&xv| {
                    point[axes.0] = xv;
                    point[axes.1] = yv;
                    engine
                        .eval(&point)
                        .map_or(f64::NAN, |out| out[output.index()])
                })
                .collect()
        })
        .collect();
    Some(Surface {
        output,
        axes,
        at: at.to_vec(),
        xs,
        ys,
        values,
    })
}

/// The points of a term's curve over `[lo, hi]`: an even grid plus each vertex and both sides
/// of it, so corners and jumps are drawn where they are.
fn curve(shape: &Shape, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let nudge = (hi - lo) * 1e-9;
    let mut xs: Vec<f64> = (0..=SAMPLES)
        .map(|i| lo + (hi - lo) * i as f64 / SAMPLES as f64)
        .collect();
    for b in shape.breakpoints() {
        xs.extend([b - nudge, b, b + nudge]);
    }
    xs.retain(|x| (lo..=hi).contains(x));
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs.into_iter().map(|x| (x, shape.membership(x))).collect()
}

/// Where to write a term's name: the middle of its highest points.
fn peak(points: &[(f64, f64)]) -> (f64, f64) {
    let top = points.iter().map(|p| p.1).fold(0.0, f64::max);
    let high: Vec<f64> = points
        .iter()
        .filter(|p| p.1 >= top - 1e-9)
        .map(|p| p.0)
        .collect();
    let x = match (high.first(), high.last()) {
        (Some(a), Some(b)) => 0.5 * (a + b),
        _ => 0.0,
    };
    (x, top)
}

/// A short form of a number for labels: `0.5`, `-10`, `1e-3`.
fn short(x: f64) -> String {
    let text = format!("{x}");
    if text.len() <= 8 {
        text
    } else {
        format!("{x:.4}")
    }
}

/// One panel: a variable's terms over its range, each labelled at its peak.
fn variable_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    kind: &str,
    v: &Variable,
) -> Result<(), PlotError> {
    let (lo, hi) = (v.range.lo, v.range.hi);
    let unit = v.unit.as_deref().map_or(String::new(), |u| format!(" {u}"));
    let caption = format!("{kind} {} in [{}, {}]{unit}", v.name, short(lo), short(hi));
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(32)
        .y_label_area_size(44)
        .build_cartesian_2d(lo..hi, 0.0..1.15)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .x_desc(format!("{}{unit}", v.name))
        .y_desc("membership")
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .y_labels(6)
        .draw()
        .map_err(draw_error)?;
    let mut sugeno = Vec::new();
    for (k, term) in v.terms.iter().enumerate() {
        let (r, g, b) = TERM_COLORS[k % TERM_COLORS.len()];
        let color = RGBColor(r, g, b);
        let points = match term.shape {
            // A point of full membership: a stick, where it lies in the range.
            Shape::Singleton { x } | Shape::Constant { value: x } => {
                if !(lo..=hi).contains(&x) {
                    sugeno.push(format!("{} = {} (outside the range)", term.name, short(x)));
                    continue;
                }
                vec![(x, 0.0), (x, 1.0)]
            }
            // Other Sugeno value functions depend on the inputs: no curve over this variable.
            ref shape if shape.is_sugeno() => {
                sugeno.push(format!("{} = {} in the inputs", term.name, shape.keyword()));
                continue;
            }
            ref shape => curve(shape, lo, hi),
        };
        let (px, py) = peak(&points);
        // A peak at a range end would put half its label outside the plot.
        let margin = 0.02 * (hi - lo);
        let px = px.clamp(lo + margin, hi - margin);
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))
            .map_err(draw_error)?;
        chart
            .draw_series(std::iter::once(Text::new(
                term.name.clone(),
                (px, py + 0.04),
                ("sans-serif", 14).into_font().color(&color).pos(
                    plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Bottom,
                    ),
                ),
            )))
            .map_err(draw_error)?;
    }
    if !sugeno.is_empty() {
        chart
            .draw_series(std::iter::once(Text::new(
                sugeno.join("; "),
                (lo, 1.12),
                ("sans-serif", 13).into_font(),
            )))
            .map_err(draw_error)?;
    }
    Ok(())
}

/// Every input and output of the controller, one panel each, top to bottom.
pub fn variables_svg(controller: &Controller) -> Result<String, PlotError> {
    let panels = controller.inputs.len() + controller.outputs.len();
    let height = PANEL_HEIGHT * panels.max(1) as u32 + 40;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_error)?;
        let root = root
            .titled(
                &format!("controller {}: membership functions", controller.name),
                ("sans-serif", 22),
            )
            .map_err(draw_error)?;
        let areas = root.split_evenly((panels.max(1), 1));
        let variables = controller
            .inputs
            .iter()
            .map(|v| ("input", v))
            .chain(controller.outputs.iter().map(|o| ("output", &o.variable)));
        for (area, (kind, v)) in areas.iter().zip(variables) {
            variable_panel(area, kind, v)?;
        }
        root.present().map_err(draw_error)?;
    }
    Ok(svg)
}

/// A surface as a heat map over the two inputs, coloured on the output's range, with a scale.
pub fn surface_svg(controller: &Controller, surface: &Surface) -> Result<String, PlotError> {
    let (Some(x), Some(y)) = (
        controller.inputs.get(surface.axes.0),
        controller.inputs.get(surface.axes.1),
    ) else {
        return Err(PlotError::Draw(format!(
            "controller `{}` has no inputs {} and {}",
            controller.name, surface.axes.0, surface.axes.1
        )));
    };
    // The inputs held fixed, for the caption.
    let fixed: Vec<String> = controller
        .inputs
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != surface.axes.0 && *i != surface.axes.1)
        .map(|(i, v)| format!("{} = {}", v.name, crate::display::number(surface.at[i])))
        .collect();
    let fixed = if fixed.is_empty() {
        String::new()
    } else {
        format!(", at {}", fixed.join(", "))
    };
    // An output whose default is NaN has cells with no value: grey, and the caption says so.
    let no_value = surface.values.iter().flatten().any(|z| z.is_nan());
    let fixed = if no_value {
        format!("{fixed} (grey: no value)")
    } else {
        fixed
    };
    let output = &controller.outputs[surface.output.index()].variable;
    let (zlo, zhi) = (output.range.lo, output.range.hi);
    let cell = |centres: &[f64], lo: f64, hi: f64| (hi - lo) / centres.len().max(1) as f64;
    let (dx, dy) = (
        cell(&surface.xs, x.range.lo, x.range.hi),
        cell(&surface.ys, y.range.lo, y.range.hi),
    );
    let unit = |v: &Variable| v.unit.as_deref().map_or(String::new(), |u| format!(" {u}"));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, 760)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_error)?;
        let (main, scale) = root.split_horizontally(WIDTH - 130);
        let mut chart = ChartBuilder::on(&main)
            .caption(
                format!(
                    "controller {}: {}{} over {} and {}{fixed}",
                    controller.name,
                    output.name,
                    unit(output),
                    x.name,
                    y.name
                ),
                ("sans-serif", 20),
            )
            .margin(16)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(x.range.lo..x.range.hi, y.range.lo..y.range.hi)
            .map_err(draw_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .x_desc(format!("{}{}", x.name, unit(x)))
            .y_desc(format!("{}{}", y.name, unit(y)))
            .draw()
            .map_err(draw_error)?;
        let cells = surface
            .ys
            .iter()
            .zip(&surface.values)
            .flat_map(|(yc, row)| {
                surface.xs.iter().zip(row).map(move |(xc, z)| {
                    // Unclamped outputs may leave the range: their cells take the end's colour.
                    let color = if z.is_nan() {
                        RGBColor(200, 200, 200)
                    } else {
                        ViridisRGB.get_color_normalized(z.clamp(zlo, zhi), zlo, zhi)
                    };
                    Rectangle::new(
                        [
                            (xc - dx / 2.0, yc - dy / 2.0),
                            (xc + dx / 2.0, yc + dy / 2.0),
                        ],
                        color.filled(),
                    )
                })
            });
        chart.draw_series(cells).map_err(draw_error)?;

        let mut bar = ChartBuilder::on(&scale)
            .margin_top(60)
            .margin_bottom(56)
            .margin_right(10)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..1.0, zlo..zhi)
            .map_err(draw_error)?;
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .y_desc(format!("{}{}", output.name, unit(output)))
            .draw()
            .map_err(draw_error)?;
        let steps = 100;
        let dz = (zhi - zlo) / steps as f64;
        bar.draw_series((0..steps).map(|k| {
            let z = zlo + k as f64 * dz;
            Rectangle::new(
                [(0.0, z), (1.0, z + dz)],
                ViridisRGB
                    .get_color_normalized(z + dz / 2.0, zlo, zhi)
                    .filled(),
            )
        }))
        .map_err(draw_error)?;
        root.present().map_err(draw_error)?;
    }
    Ok(svg)
}

/// The outputs of a one-input controller over its input, evaluated at `steps + 1` even points
/// with the reference engine; `None` unless the controller has one input.
pub fn response(
    controller: &Controller,
    output: OutputId,
    steps: usize,
) -> Option<Vec<(f64, f64)>> {
    let [x] = controller.inputs.as_slice() else {
        return None;
    };
    let steps = steps.max(1);
    let engine = Engine::new(controller);
    Some(
        (0..=steps)
            .map(|i| {
                let xv = x.range.lo + x.range.width() * i as f64 / steps as f64;
                let out = engine.eval(&[xv]).map_or(f64::NAN, |o| o[output.index()]);
                (xv, out)
            })
            .collect(),
    )
}

/// A one-input controller's output over its input as a line: its transfer curve.
pub fn response_svg(
    controller: &Controller,
    output: OutputId,
    points: &[(f64, f64)],
) -> Result<String, PlotError> {
    let [x] = controller.inputs.as_slice() else {
        return Err(PlotError::Draw(format!(
            "controller `{}` does not have one input",
            controller.name
        )));
    };
    let y = &controller.outputs[output.index()].variable;
    let unit = |v: &Variable| v.unit.as_deref().map_or(String::new(), |u| format!(" {u}"));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "controller {}: {}{} over {}",
                    controller.name,
                    y.name,
                    unit(y),
                    x.name
                ),
                ("sans-serif", 20),
            )
            .margin(16)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(x.range.lo..x.range.hi, y.range.lo..y.range.hi)
            .map_err(draw_error)?;
        chart
            .configure_mesh()
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .x_desc(format!("{}{}", x.name, unit(x)))
            .y_desc(format!("{}{}", y.name, unit(y)))
            .draw()
            .map_err(draw_error)?;
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                BLUE.stroke_width(2),
            ))
            .map_err(draw_error)?;
        root.present().map_err(draw_error)?;
    }
    Ok(svg)
}

/// A plot to write: a file name (without directory) and its SVG text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Plot {
    /// `NAME.svg` for the variables, `NAME-OUTPUT-surface.svg` for a surface,
    /// `NAME-OUTPUT-response.svg` for a one-input response.
    pub file_name: String,
    /// The SVG document.
    pub svg: String,
}

/// Every plot of a controller: its variables, and per output a surface on a `steps` x `steps`
/// grid if it has two inputs, or its response at `10 steps + 1` points if it has one.
pub fn plots(controller: &Controller, steps: usize) -> Result<Vec<Plot>, PlotError> {
    plots_sliced(controller, steps, None)
}

/// [`plots`], and for a controller with three or more inputs a surface over the inputs
/// `slice.0` with the others at `slice.1` (one value per input).
pub fn plots_sliced(
    controller: &Controller,
    steps: usize,
    slice: Option<((usize, usize), &[f64])>,
) -> Result<Vec<Plot>, PlotError> {
    let mut plots = vec![Plot {
        file_name: format!("{}.svg", controller.name),
        svg: variables_svg(controller)?,
    }];
    for (k, o) in controller.outputs.iter().enumerate() {
        let id = OutputId(k as u32);
        let sliced = match slice {
            Some((axes, at)) if controller.inputs.len() > 2 => {
                surface_slice(controller, id, steps, axes, at)
            }
            _ => None,
        };
        if let Some(s) = sliced.or_else(|| surface(controller, id, steps)) {
            plots.push(Plot {
                file_name: format!("{}-{}-surface.svg", controller.name, o.variable.name),
                svg: surface_svg(controller, &s)?,
            });
        }
        // A one-input controller's whole behaviour is a curve; sample it finely.
        if let Some(points) = response(controller, id, steps * 10) {
            plots.push(Plot {
                file_name: format!("{}-{}-response.svg", controller.name, o.variable.name),
                svg: response_svg(controller, id, &points)?,
            });
        }
    }
    Ok(plots)
}
