//! The paper-faithful rule bases' control surfaces beside the PID plane each replaces (its
//! slopes at zero error), as one SVG: where the Mamdani surface bends, and where it saturates.

use std::path::Path;

use plotters::prelude::*;

use crate::control::paper::{Approach, Attitude, Cross, Heading};
use crate::control::Surface;
use crate::plot::OutputError;

/// One rule base to draw: its name, units, the ranges of its two inputs and of its output,
/// the second input's "slow" set peak, and its evaluation.
struct Panel {
    name: &'static str,
    first: (&'static str, f64),
    second: (&'static str, f64),
    output: (&'static str, f64),
    eval: fn(f64, f64) -> f64,
}

fn surface<S: Surface + Default>(a: f64, b: f64) -> f64 {
    S::default().lanes::<1>([[a], [b]])[0]
}

/// The PID plane at zero: the surface's slopes there, by central differences.
fn plane(eval: fn(f64, f64) -> f64, range: (f64, f64)) -> (f64, f64) {
    let (ha, hb) = (range.0 * 1e-4, range.1 * 1e-4);
    (
        (eval(ha, 0.0) - eval(-ha, 0.0)) / (2.0 * ha),
        (eval(0.0, hb) - eval(0.0, -hb)) / (2.0 * hb),
    )
}

/// Writes the figure: four panels (approach, cross, attitude, heading), the surface against
/// its first input at three values of its second (0 and the slow sets' peaks), solid, and the
/// plane with the same slopes at zero, dashed, clamped to the output range.
pub fn plot_paper_surfaces(path: &Path) -> Result<(), OutputError> {
    let plot_error = |e: &dyn std::fmt::Display| OutputError::Plot {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let panels = [
        Panel {
            name: "approach (along the line)",
            first: ("ep (m)", 1.5),
            second: ("ev (m/s)", 1.0),
            output: ("accel (m/s^2)", 22.0),
            eval: surface::<Approach>,
        },
        Panel {
            name: "cross (across the line)",
            first: ("ep (m)", 0.3),
            second: ("ev (m/s)", 0.5),
            output: ("accel (m/s^2)", 16.0),
            eval: surface::<Cross>,
        },
        Panel {
            name: "attitude (roll, pitch)",
            first: ("angle (rad)", 0.6),
            second: ("rate (rad/s)", 4.0),
            output: ("alpha (rad/s^2)", 400.0),
            eval: surface::<Attitude>,
        },
        Panel {
            name: "heading (yaw)",
            first: ("angle (rad)", 0.9),
            second: ("rate (rad/s)", 1.5),
            output: ("alpha (rad/s^2)", 40.0),
            eval: surface::<Heading>,
        },
    ];
    let root = SVGBackend::new(path, (1200, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(&e))?;
    let colors = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
    ];
    for (panel, area) in panels.iter().zip(root.split_evenly((2, 2))) {
        let (a_max, b_slow, y_max) = (panel.first.1, panel.second.1, panel.output.1);
        let (kp, kd) = plane(panel.eval, (a_max, b_slow));
        let mut chart = ChartBuilder::on(&area)
            .caption(
                format!("{}: Mamdani (solid), PID plane (dashed)", panel.name),
                ("sans-serif", 16),
            )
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
        for (color, b) in colors.iter().zip([0.0, b_slow, -b_slow]) {
            let xs = (0..=300).map(|i| -1.5 * a_max + 3.0 * a_max * i as f64 / 300.0);
            let fuzzy: Vec<(f64, f64)> = xs.clone().map(|a| (a, (panel.eval)(a, b))).collect();
            chart
                .draw_series(LineSeries::new(fuzzy, color.stroke_width(2)))
                .map_err(|e| plot_error(&e))?
                .label(format!("{} = {b}", panel.second.0))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], color));
            let pid: Vec<(f64, f64)> = xs
                .map(|a| (a, (kp * a + kd * b).clamp(-y_max, y_max)))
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
