//! Control surfaces beside the PID laws they compete with, as one SVG of four panels: the
//! paper-faithful rule bases beside the PID plane each replaces (its slopes at zero error), and
//! the cascade's fuzzy surfaces at any numbers (the tuned ones) beside a PID's gains (the tuned
//! ones): where a surface bends, and where it saturates.

use std::path::Path;

use plotters::prelude::*;

use crate::control::paper::{Approach, Attitude, Cross, Heading};
use crate::control::pid::PdGains;
use crate::control::{CascadeLaws, FuzzyLaws, PidLaws, Surface};
use crate::plot::OutputError;

/// One surface to draw: its name, units, the half-width of its first input's axis, the second
/// input's value for the side curves, the output's half-range, the surface and the PID law
/// drawn dashed beside it.
struct Panel<'a> {
    name: &'static str,
    first: (&'static str, f64),
    second: (&'static str, f64),
    output: (&'static str, f64),
    surface: Box<dyn Fn(f64, f64) -> f64 + 'a>,
    pid: PdGains,
}

fn surface<S: Surface + Default>(a: f64, b: f64) -> f64 {
    S::default().lanes::<1>([[a], [b]])[0]
}

/// The PID plane at zero: the surface's slopes there, by central differences, clamped to the
/// output range.
fn plane(eval: &dyn Fn(f64, f64) -> f64, range: (f64, f64), limit: f64) -> PdGains {
    let (ha, hb) = (range.0 * 1e-4, range.1 * 1e-4);
    PdGains {
        kp: (eval(ha, 0.0) - eval(-ha, 0.0)) / (2.0 * ha),
        kd: (eval(0.0, hb) - eval(0.0, -hb)) / (2.0 * hb),
        limit,
    }
}

/// Writes the paper figure: four panels (approach, cross, attitude, heading), the surface
/// against its first input at three values of its second (0 and the slow sets' peaks), solid,
/// and the plane with the same slopes at zero, dashed, clamped to the output range.
pub fn plot_paper_surfaces(path: &Path) -> Result<(), OutputError> {
    type Axis = (&'static str, f64);
    let panel = |name, first: Axis, second: Axis, output: Axis, eval: fn(f64, f64) -> f64| Panel {
        name,
        first,
        second,
        output,
        surface: Box::new(eval),
        pid: plane(&eval, (first.1, second.1), output.1),
    };
    let panels = [
        panel(
            "approach (along the line)",
            ("ep (m)", 1.5),
            ("ev (m/s)", 1.0),
            ("accel (m/s^2)", 22.0),
            surface::<Approach>,
        ),
        panel(
            "cross (across the line)",
            ("ep (m)", 0.3),
            ("ev (m/s)", 0.5),
            ("accel (m/s^2)", 16.0),
            surface::<Cross>,
        ),
        panel(
            "attitude (roll, pitch)",
            ("angle (rad)", 0.6),
            ("rate (rad/s)", 4.0),
            ("alpha (rad/s^2)", 400.0),
            surface::<Attitude>,
        ),
        panel(
            "heading (yaw)",
            ("angle (rad)", 0.9),
            ("rate (rad/s)", 1.5),
            ("alpha (rad/s^2)", 40.0),
            surface::<Heading>,
        ),
    ];
    draw(path, &panels, "Mamdani (solid), PID plane (dashed)")
}

/// Writes the cascade figure: the fuzzy surfaces at `fuzzy`'s numbers (solid) beside the PID
/// laws of `pid` (dashed), each against its first input at three values of its second.
pub fn plot_cascade_surfaces(
    path: &Path,
    fuzzy: &FuzzyLaws,
    pid: &PidLaws,
) -> Result<(), OutputError> {
    let panels = [
        Panel {
            name: "lateral (x, y)",
            first: ("ep (m)", 1.2),
            second: ("ev (m/s)", 0.75),
            output: ("accel (m/s^2)", 14.0),
            surface: Box::new(|a, b| fuzzy.lateral(a, b)),
            pid: pid.lateral,
        },
        Panel {
            name: "vertical (z)",
            first: ("ep (m)", 1.0),
            second: ("ev (m/s)", 1.0),
            output: ("accel (m/s^2)", 12.0),
            surface: Box::new(|a, b| fuzzy.vertical(a, b)),
            pid: pid.vertical,
        },
        Panel {
            name: "tilt (roll, pitch)",
            first: ("angle (rad)", 0.4),
            second: ("rate (rad/s)", 4.0),
            output: ("alpha (rad/s^2)", 400.0),
            surface: Box::new(|a, b| fuzzy.tilt(a, b)),
            pid: pid.tilt,
        },
        Panel {
            name: "yaw",
            first: ("angle (rad)", 1.0),
            second: ("rate (rad/s)", 1.5),
            output: ("alpha (rad/s^2)", 40.0),
            surface: Box::new(|a, b| fuzzy.yaw(a, b)),
            pid: pid.yaw,
        },
    ];
    draw(path, &panels, "fuzzy (solid), PID (dashed)")
}

fn draw(path: &Path, panels: &[Panel<'_>], legend: &str) -> Result<(), OutputError> {
    let plot_error = |e: &dyn std::fmt::Display| OutputError::Plot {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let root = SVGBackend::new(path, (1200, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(&e))?;
    let colors = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
    ];
    for (panel, area) in panels.iter().zip(root.split_evenly((2, 2))) {
        let (a_max, b_slow, y_max) = (panel.first.1, panel.second.1, panel.output.1);
        let mut chart = ChartBuilder::on(&area)
            .caption(format!("{}: {legend}", panel.name), ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(-1.5 * a_max..1.5 * a_max, -1.05 * y_max..1.05 * y_max)
            .map_err(|e| plot_error(&e))?;
        chart
            .configure_mesh()
            .x_desc(panel.first.0)
            .y_desc(panel.output.0)
            .draw()
            .map_err(|e| plot_error(&e))?;
        let g = panel.pid;
        for (color, b) in colors.iter().zip([0.0, b_slow, -b_slow]) {
            let xs = (0..=300).map(|i| -1.5 * a_max + 3.0 * a_max * i as f64 / 300.0);
            let fuzzy: Vec<(f64, f64)> = xs.clone().map(|a| (a, (panel.surface)(a, b))).collect();
            chart
                .draw_series(LineSeries::new(fuzzy, color.stroke_width(2)))
                .map_err(|e| plot_error(&e))?
                .label(format!("{} = {b}", panel.second.0))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], color));
            let pid: Vec<(f64, f64)> = xs
                .map(|a| (a, (g.kp * a + g.kd * b).clamp(-g.limit, g.limit)))
                .collect();
            chart
                .draw_series(DashedLineSeries::new(pid, 6, 4, color.stroke_width(1)))
                .map_err(|e| plot_error(&e))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| plot_error(&e))?;
    }
    root.present().map_err(|e| plot_error(&e))
}
