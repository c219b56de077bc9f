//! Text tables and plots of the experiments.

use std::fmt::Write as _;
use std::path::Path;

use plotters::style::RGBColor;

use super::paper::{PaperResult, PaperTable};
use super::study::StudyResult;
use super::RowStats;
use crate::plot::{plot_comparison, Curve, OutputError};

const PAPER_COLOR: RGBColor = RGBColor(0, 0, 0);
const CONTROLLER_COLORS: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];

fn fmt_opt(v: f64, width: usize, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:>width$.decimals$}")
    } else {
        format!("{:>width$}", "-")
    }
}

/// The table as text: one line per row, the paper's number beside ours for each controller,
/// then the control engineer's metrics of the first controller and failures of every one.
pub fn paper_table_text(result: &PaperResult) -> String {
    let mut out = String::new();
    let title = match result.table {
        PaperTable::Wind => "Table 1: wind force -> average error (path length - distance)",
        PaperTable::Noise => {
            "Table 2: sensor noise at 10 N -> average error (path length - distance)"
        }
    };
    let _ = writeln!(
        out,
        "{title}\nvehicle `{}`, {} runs a row, {} m start-goal, seed {}",
        result.vehicle, result.runs, result.draw.distance, result.seed
    );
    let mut header = format!("{:>10}", result.table.setting_name());
    if result.table == PaperTable::Wind {
        header += &format!(" {:>8}", "wind m/s");
    }
    header += &format!(" {:>9}", "paper m");
    for name in &result.controllers {
        header += &format!(" {:>9}", format!("{name} m"));
    }
    let first = result.controllers.first().copied().unwrap_or("-");
    header += &format!(
        " | {first}: {:>8} {:>8} {:>8} {:>8} {:>7} | fail",
        "final m", "max xt m", "rms xt m", "over m", "settle s"
    );
    let _ = writeln!(out, "{header}");
    for row in &result.rows {
        let mut line = format!("{:>10}", row.setting);
        if let Some(w) = row.wind_speed {
            line += &format!(" {}", fmt_opt(w, 8, 1));
        }
        line += &format!(" {:>9.5}", row.paper);
        for stats in &row.ours {
            let mark = if stats.paper_error <= row.paper {
                ' '
            } else {
                '*'
            };
            line += &format!(" {}{mark}", fmt_opt(stats.paper_error, 8, 5));
        }
        if let Some(s) = row.ours.first() {
            line += &format!(
                " | {:>w$} {} {} {} {} {} |",
                "",
                fmt_opt(s.final_error, 8, 4),
                fmt_opt(s.max_cross_track, 8, 4),
                fmt_opt(s.rms_cross_track, 8, 4),
                fmt_opt(s.overshoot, 8, 4),
                fmt_opt(s.settling_time, 8, 2),
                w = first.len() + 1
            );
        }
        let fails: Vec<String> = row.ours.iter().map(failure_text).collect();
        line += &format!(" {}", fails.join(" "));
        let _ = writeln!(out, "{line}");
    }
    let _ = writeln!(
        out,
        "(* = above the paper's value; fail = failed/not-arrived runs per controller)"
    );
    out
}

fn failure_text(s: &RowStats) -> String {
    format!("{}/{}", s.failures, s.not_arrived)
}

/// The study as text.
pub fn study_text(result: &StudyResult) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Realistic study: `{}` under Dryden turbulence, motion-capture noise, {} runs a speed, {} m, seed {}",
        result.vehicle, result.runs, result.draw.distance, result.seed
    );
    let mut header = format!("{:>8}", "wind m/s");
    for name in &result.controllers {
        header += &format!(
            " | {name}: {:>8} {:>8} {:>8} {:>8} fail",
            "rms xt m", "max xt m", "final m", "paper m"
        );
    }
    if result.controllers.len() == 2 {
        header += &format!(" | {:>7}", "ratio");
    }
    let _ = writeln!(out, "{header}");
    for row in &result.rows {
        let mut line = format!("{:>8.1}", row.wind);
        for (name, s) in result.controllers.iter().zip(&row.ours) {
            line += &format!(
                " | {:>w$} {} {} {} {} {}",
                "",
                fmt_opt(s.rms_cross_track, 8, 4),
                fmt_opt(s.max_cross_track, 8, 4),
                fmt_opt(s.final_error, 8, 4),
                fmt_opt(s.paper_error, 8, 4),
                failure_text(s),
                w = name.len() + 1
            );
        }
        if let [a, b] = row.ours.as_slice() {
            line += &format!(
                " | {}",
                fmt_opt(a.rms_cross_track / b.rms_cross_track, 7, 3)
            );
        }
        let _ = writeln!(out, "{line}");
    }
    if result.controllers.len() == 2 {
        let _ = writeln!(
            out,
            "(ratio = {} / {} RMS cross-track deviation)",
            result.controllers[0], result.controllers[1]
        );
    }
    out
}

/// Average error against the row's setting, with the paper's points.
pub fn plot_paper_table(path: &Path, result: &PaperResult) -> Result<(), OutputError> {
    let mut curves: Vec<Curve<'_>> = vec![(
        "paper",
        PAPER_COLOR,
        result.rows.iter().map(|r| (r.setting, r.paper)).collect(),
    )];
    for (i, name) in result.controllers.iter().enumerate() {
        curves.push((
            name,
            CONTROLLER_COLORS[i % CONTROLLER_COLORS.len()],
            result
                .rows
                .iter()
                .map(|r| (r.setting, r.ours[i].paper_error))
                .collect(),
        ));
    }
    let (title, x) = match result.table {
        PaperTable::Wind => (
            "Average error against wind force (Table 1)",
            "wind force (N)",
        ),
        PaperTable::Noise => (
            "Average error against sensor noise at 10 N (Table 2)",
            "noise (%)",
        ),
    };
    plot_comparison(path, title, x, "path length - distance (m)", &curves)
}

/// RMS cross-track deviation against mean wind speed, per controller.
pub fn plot_study(path: &Path, result: &StudyResult) -> Result<(), OutputError> {
    let curves: Vec<Curve<'_>> = result
        .controllers
        .iter()
        .enumerate()
        .map(|(i, name)| {
            (
                *name,
                CONTROLLER_COLORS[i % CONTROLLER_COLORS.len()],
                result
                    .rows
                    .iter()
                    .map(|r| (r.wind, r.ours[i].rms_cross_track))
                    .collect(),
            )
        })
        .collect();
    plot_comparison(
        path,
        "Hummingbird in Dryden turbulence: RMS cross-track deviation",
        "mean wind (m/s)",
        "RMS cross-track (m)",
        &curves,
    )
}
