//! Output people can look at: SVG plots (plotters, SVG backend only), CSV trajectories and JSON.

use std::io::Write;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::mission::Flight;
use crate::path::StraightLine;

/// An output that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file could not be created or written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// plotters failed to draw.
    #[error("cannot draw {path}: {message}")]
    Plot {
        /// The file.
        path: String,
        /// What plotters said.
        message: String,
    },
}

fn plot_error<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> OutputError + '_ {
    move |e| OutputError::Plot {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

fn io_error(path: &Path) -> impl Fn(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// `[lo, hi]` of the values, widened by 5 % (and to at least `min_span`) so lines are not on the
/// frame.
fn padded_range(values: impl Iterator<Item = f64>, min_span: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let mid = 0.5 * (lo + hi);
    let half = (0.5 * (hi - lo) * 1.05).max(0.5 * min_span);
    (mid - half, mid + half)
}

/// The flown path in three projections (x-y, x-z, y-z) with the planned line.
pub fn plot_path(path: &Path, flight: &Flight, plan: &StraightLine) -> Result<(), OutputError> {
    let root = SVGBackend::new(path, (1500, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error(path))?;
    let panels = root.split_evenly((1, 3));
    let axes: [(usize, usize, &str, &str); 3] = [
        (0, 1, "x (m)", "y (m)"),
        (0, 2, "x (m)", "z (m)"),
        (1, 2, "y (m)", "z (m)"),
    ];
    for (area, (i, j, xl, yl)) in panels.iter().zip(axes) {
        let pts: Vec<(f64, f64)> = flight
            .trajectory
            .iter()
            .map(|s| (s.state.position[i], s.state.position[j]))
            .collect();
        let ends = [(plan.start[i], plan.start[j]), (plan.goal[i], plan.goal[j])];
        let all = || pts.iter().chain(ends.iter());
        let xr = padded_range(all().map(|p| p.0), 0.5);
        let yr = padded_range(all().map(|p| p.1), 0.5);
        let mut chart = ChartBuilder::on(area)
            .caption(format!("{yl} against {xl}"), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(plot_error(path))?;
        chart
            .configure_mesh()
            .x_desc(xl)
            .y_desc(yl)
            .draw()
            .map_err(plot_error(path))?;
        chart
            .draw_series(LineSeries::new(ends, BLACK.stroke_width(1)))
            .map_err(plot_error(path))?
            .label("planned line")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLACK));
        chart
            .draw_series(LineSeries::new(pts, BLUE.stroke_width(2)))
            .map_err(plot_error(path))?
            .label("flown")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLUE));
        chart
            .draw_series([Circle::new(ends[1], 4, RED.filled())])
            .map_err(plot_error(path))?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error(path))?;
    }
    root.present().map_err(plot_error(path))
}

/// Draws named series against time on one panel.
fn time_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    path: &Path,
    title: &str,
    y_label: &str,
    series: &[Curve<'_>],
) -> Result<(), OutputError> {
    let t_end = series
        .iter()
        .flat_map(|s| s.2.last())
        .map(|p| p.0)
        .fold(1e-3, f64::max);
    let yr = padded_range(series.iter().flat_map(|s| s.2.iter().map(|p| p.1)), 0.1);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(32)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..t_end, yr.0..yr.1)
        .map_err(plot_error(path))?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(y_label)
        .draw()
        .map_err(plot_error(path))?;
    for (name, color, pts) in series {
        let color = *color;
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(2)))
            .map_err(plot_error(path))?
            .label(*name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], color));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(plot_error(path))
}

/// Halfway to white.
fn lighter(c: RGBColor) -> RGBColor {
    RGBColor(c.0 / 2 + 128, c.1 / 2 + 128, c.2 / 2 + 128)
}

const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// Position (with the reference), attitude (roll, pitch, yaw) and rotor speeds against time.
pub fn plot_time_series(path: &Path, flight: &Flight) -> Result<(), OutputError> {
    let root = SVGBackend::new(path, (1100, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error(path))?;
    let panels = root.split_evenly((3, 1));
    let tr = &flight.trajectory;
    let mut position = Vec::new();
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let flown = tr.iter().map(|s| (s.t, s.state.position[k])).collect();
        let wanted = tr.iter().map(|s| (s.t, s.reference.position[k])).collect();
        position.push((*axis, COLORS[k], flown));
        position.push((["x ref", "y ref", "z ref"][k], lighter(COLORS[k]), wanted));
    }
    time_panel(&panels[0], path, "position", "m", &position)?;
    let euler: Vec<(f64, (f64, f64, f64))> = tr
        .iter()
        .map(|s| (s.t, s.state.attitude.euler_angles()))
        .collect();
    let attitude = vec![
        (
            "roll",
            COLORS[0],
            euler.iter().map(|(t, e)| (*t, e.0.to_degrees())).collect(),
        ),
        (
            "pitch",
            COLORS[1],
            euler.iter().map(|(t, e)| (*t, e.1.to_degrees())).collect(),
        ),
        (
            "yaw",
            COLORS[2],
            euler.iter().map(|(t, e)| (*t, e.2.to_degrees())).collect(),
        ),
    ];
    time_panel(&panels[1], path, "attitude", "deg", &attitude)?;
    let rotors: Vec<_> = (0..4)
        .map(|k| {
            (
                ["rotor 1", "rotor 2", "rotor 3", "rotor 4"][k],
                COLORS[k],
                tr.iter().map(|s| (s.t, s.state.rotor_speeds[k])).collect(),
            )
        })
        .collect();
    time_panel(&panels[2], path, "rotor speeds", "rad/s", &rotors)?;
    root.present().map_err(plot_error(path))
}

/// One line of a comparison plot: a name, a colour and `(x, y)` points.
pub type Curve<'a> = (&'a str, RGBColor, Vec<(f64, f64)>);

/// A comparison plot: curves of `y` against `x` with markers (e.g. average error against wind
/// force, with the paper's points as one of the curves).
pub fn plot_comparison(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve<'_>],
) -> Result<(), OutputError> {
    let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error(path))?;
    let xr = padded_range(curves.iter().flat_map(|c| c.2.iter().map(|p| p.0)), 1.0);
    let yr = padded_range(
        curves
            .iter()
            .flat_map(|c| c.2.iter().map(|p| p.1))
            .chain([0.0]),
        0.01,
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(xr.0..xr.1, yr.0.max(0.0)..yr.1)
        .map_err(plot_error(path))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()
        .map_err(plot_error(path))?;
    // Alternate filled and larger hollow markers so that curves lying on each other (the
    // fuzzy and PID columns often do) both stay visible.
    for (i, (name, color, pts)) in curves.iter().enumerate() {
        let color = *color;
        let style = move || -> (i32, ShapeStyle) {
            if i % 2 == 1 {
                (7, color.stroke_width(2))
            } else {
                (4, color.filled())
            }
        };
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(2)))
            .map_err(plot_error(path))?
            .label(*name)
            .legend(move |(x, y)| {
                let (r, s) = style();
                Circle::new((x + 8, y), r, s)
            });
        chart
            .draw_series(pts.iter().map(|p| {
                let (r, s) = style();
                Circle::new(*p, r, s)
            }))
            .map_err(plot_error(path))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(plot_error(path))?;
    root.present().map_err(plot_error(path))
}

/// The flight CSV header: time, true state (the columns of [`crate::replay::TRAJECTORY_HEADER`],
/// quaternion scalar last), reference position, rotor command (rad/s), wind (m/s, world) and
/// external force (N, world) over the step from `t`.
pub const FLIGHT_HEADER: [&str; 31] = [
    "t", "x", "y", "z", "vx", "vy", "vz", "qx", "qy", "qz", "qw", "wx", "wy", "wz", "w1", "w2",
    "w3", "w4", "x_ref", "y_ref", "z_ref", "cmd1", "cmd2", "cmd3", "cmd4", "wind_x", "wind_y",
    "wind_z", "fx", "fy", "fz",
];

/// Writes a flight's recorded samples as CSV with the columns of [`FLIGHT_HEADER`].
pub fn write_flight_csv(path: &Path, flight: &Flight) -> Result<(), OutputError> {
    let file = std::fs::File::create(path).map_err(io_error(path))?;
    let mut out = std::io::BufWriter::new(file);
    let mut write = || -> std::io::Result<()> {
        writeln!(out, "{}", FLIGHT_HEADER.join(","))?;
        for s in &flight.trajectory {
            let st = &s.state;
            let q = st.attitude.quaternion();
            let mut row = vec![s.t];
            row.extend(st.position.iter());
            row.extend(st.velocity.iter());
            row.extend([q.i, q.j, q.k, q.w]);
            row.extend(st.body_rates.iter());
            row.extend(st.rotor_speeds.iter());
            row.extend(s.reference.position.iter());
            row.extend(s.command.iter());
            row.extend(s.environment.wind.iter());
            row.extend(s.environment.external_force.iter());
            let text: Vec<String> = row.iter().map(|v| format!("{v}")).collect();
            writeln!(out, "{}", text.join(","))?;
        }
        out.flush()
    };
    write().map_err(io_error(path))
}

/// Writes any serialisable value as pretty JSON.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), OutputError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| OutputError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e),
    })?;
    std::fs::write(path, text + "\n").map_err(io_error(path))
}
