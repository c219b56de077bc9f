//! Recorded flights for the 3-D replay page: a flight CSV (ours) or a trajectory CSV (rotorpy's
//! format) read into one neutral form, with the errors and tilt the page plots worked out here.
//!
//! The reader is strict and says where: every problem is one line naming `file:line:column`,
//! and nothing is half-read. Required columns: `t,x,y,z,qx,qy,qz,qw,w1,w2,w3,w4` (both formats
//! have them); optional groups, each all or nothing: `x_ref,y_ref,z_ref` (the plan),
//! `wind_x,wind_y,wind_z` and `fx,fy,fz` (the disturbance). Other columns are ignored. Fields
//! are plain numbers separated by commas (no quoting); times must not go backwards.

pub mod html;

use std::path::Path;

use nalgebra::{UnitQuaternion, Vector3};

use crate::mission::Flight;
use crate::path::StraightLine;
use crate::Vehicle;

pub use html::{page, write_page};

/// Most samples one flight may hold (a 1 kHz flight of 33 minutes); a reader limit, not a
/// drawing one.
pub const MAX_SAMPLES: usize = 2_000_000;

/// The columns every flight needs.
pub const REQUIRED_COLUMNS: [&str; 12] = [
    "t", "x", "y", "z", "qx", "qy", "qz", "qw", "w1", "w2", "w3", "w4",
];

/// A flight that could not be read, or a page that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Something at a place in the file.
    #[error("{path}:{line}:{column}: {message}")]
    At {
        /// The file.
        path: String,
        /// Line, from 1.
        line: usize,
        /// Column (character), from 1.
        column: usize,
        /// What is wrong there.
        message: String,
    },
    /// No flight to show.
    #[error("no flight to show")]
    Nothing,
}

/// The shape of a vehicle as the page draws it.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleShape {
    /// Preset name.
    pub name: String,
    /// Rotor hub positions, body frame, m (rotorpy's order).
    pub rotors: [Vector3<f64>; 4],
    /// Radius of the drawn rotor discs, m: 0.6 of the arm, about the propellers of the presets
    /// (the model has no propeller size) and short of touching in the X layout.
    pub rotor_radius: f64,
    /// Rotor speed range, rad/s, for the colour scale.
    pub speed_range: (f64, f64),
}

impl VehicleShape {
    /// The shape of `vehicle`.
    pub fn of(vehicle: &Vehicle) -> Self {
        let arm = vehicle
            .rotor_positions
            .iter()
            .map(|p| p.xy().norm())
            .fold(0.0, f64::max);
        VehicleShape {
            name: vehicle.name.clone(),
            rotors: vehicle.rotor_positions,
            rotor_radius: 0.6 * arm,
            speed_range: (vehicle.rotor_speed_min, vehicle.rotor_speed_max),
        }
    }
}

/// The planned straight line and the reference along it.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Start, m.
    pub start: Vector3<f64>,
    /// Goal, m.
    pub goal: Vector3<f64>,
    /// Reference position at each sample, m.
    pub reference: Vec<Vector3<f64>>,
}

/// One recorded flight, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Name shown in the page (legend, panel).
    pub name: String,
    /// Where it came from (a file name, or a description).
    pub source: String,
    /// The vehicle drawn.
    pub vehicle: VehicleShape,
    /// Sample times, s, never decreasing.
    pub t: Vec<f64>,
    /// Centre of mass, world frame, m.
    pub position: Vec<Vector3<f64>>,
    /// Attitude quaternions `[qx, qy, qz, qw]` (body to world), normalised.
    pub attitude: Vec<[f64; 4]>,
    /// Rotor speeds, rad/s.
    pub rotor_speeds: Vec<[f64; 4]>,
    /// The plan, when the file has one (rotorpy's trajectories do not).
    pub plan: Option<Plan>,
    /// Wind velocity, world frame, m/s, when recorded.
    pub wind: Option<Vec<Vector3<f64>>>,
    /// External force, world frame, N, when recorded.
    pub force: Option<Vec<Vector3<f64>>>,
}

impl Track {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// A flight just flown, with its plan.
    pub fn from_flight(
        name: &str,
        vehicle: &Vehicle,
        flight: &Flight,
        plan: &StraightLine,
    ) -> Self {
        let samples = &flight.trajectory;
        Track {
            name: name.to_string(),
            source: format!("{name} on `{}`", vehicle.name),
            vehicle: VehicleShape::of(vehicle),
            t: samples.iter().map(|s| s.t).collect(),
            position: samples.iter().map(|s| s.state.position).collect(),
            attitude: samples
                .iter()
                .map(|s| {
                    let q = s.state.attitude.quaternion();
                    [q.i, q.j, q.k, q.w]
                })
                .collect(),
            rotor_speeds: samples
                .iter()
                .map(|s| s.state.rotor_speeds.into())
                .collect(),
            plan: Some(Plan {
                start: plan.start,
                goal: plan.goal,
                reference: samples.iter().map(|s| s.reference.position).collect(),
            }),
            wind: Some(samples.iter().map(|s| s.environment.wind).collect()),
            force: Some(
                samples
                    .iter()
                    .map(|s| s.environment.external_force)
                    .collect(),
            ),
        }
    }

    /// Distance of each sample from the planned segment (cross-track error), m.
    pub fn cross_track(&self) -> Option<Vec<f64>> {
        let plan = self.plan.as_ref()?;
        Some(
            self.position
                .iter()
                .map(|p| segment_distance(p, &plan.start, &plan.goal))
                .collect(),
        )
    }

    /// Distance of each sample from its reference (position error), m.
    pub fn position_error(&self) -> Option<Vec<f64>> {
        let plan = self.plan.as_ref()?;
        Some(
            self.position
                .iter()
                .zip(&plan.reference)
                .map(|(p, r)| (p - r).norm())
                .collect(),
        )
    }

    /// Tilt of body z from world z at each sample, degrees.
    pub fn tilt_degrees(&self) -> Vec<f64> {
        self.attitude
            .iter()
            .map(|q| {
                let cos = 1.0 - 2.0 * (q[0] * q[0] + q[1] * q[1]);
                cos.clamp(-1.0, 1.0).acos().to_degrees()
            })
            .collect()
    }
}

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let s = if len2 > 0.0 {
        ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + d * s)).norm()
}

/// Reads a flight CSV or a trajectory CSV from `path`, drawn as `vehicle`.
pub fn read_track(path: &Path, name: &str, vehicle: &Vehicle) -> Result<Track, ViewError> {
    let shown = path.display().to_string();
    let text = std::fs::read(path).map_err(|source| ViewError::Io {
        path: shown.clone(),
        source,
    })?;
    let text = String::from_utf8(text).map_err(|e| {
        let before = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
        let column = 1 + before.iter().rev().take_while(|&&b| b != b'\n').count();
        ViewError::At {
            path: shown.clone(),
            line,
            column,
            message: "not UTF-8 text".into(),
        }
    })?;
    parse_track(&text, &shown, name, vehicle)
}

/// Where a field starts: 1-based character column.
struct Field<'a> {
    text: &'a str,
    column: usize,
}

fn fields(line: &str) -> Vec<Field<'_>> {
    let mut out = Vec::new();
    let mut column = 1;
    for text in line.split(',') {
        out.push(Field { text, column });
        column += text.chars().count() + 1;
    }
    out
}

/// Parses CSV text (see the module docs); `path` is only for messages.
pub fn parse_track(
    text: &str,
    path: &str,
    name: &str,
    vehicle: &Vehicle,
) -> Result<Track, ViewError> {
    let at = |line: usize, column: usize, message: String| ViewError::At {
        path: path.to_string(),
        line,
        column,
        message,
    };
    let mut lines = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .enumerate()
        .map(|(i, l)| (i + 1, l));
    let header = match lines.next() {
        Some((_, h)) if !h.trim().is_empty() => h,
        _ => {
            return Err(at(
                1,
                1,
                format!(
                    "the file is empty; expected a header with at least {}",
                    REQUIRED_COLUMNS.join(",")
                ),
            ))
        }
    };
    let header = fields(header);
    let names: Vec<&str> = header.iter().map(|f| f.text.trim()).collect();
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            return Err(at(
                1,
                header[i].column,
                format!("column `{n}` appears twice"),
            ));
        }
    }
    let find = |n: &str| names.iter().position(|h| *h == n);
    let end_of_header = header
        .last()
        .map_or(1, |f| f.column + f.text.chars().count());
    let missing: Vec<&str> = REQUIRED_COLUMNS
        .iter()
        .copied()
        .filter(|n| find(n).is_none())
        .collect();
    if !missing.is_empty() {
        return Err(at(
            1,
            end_of_header,
            format!(
                "the header lacks column{} `{}` (a flight needs {})",
                if missing.len() > 1 { "s" } else { "" },
                missing.join("`, `"),
                REQUIRED_COLUMNS.join(",")
            ),
        ));
    }
    let required: Vec<usize> = REQUIRED_COLUMNS.iter().filter_map(|n| find(n)).collect();
    // An optional group is used only when all of it is there; part of it is a mistake.
    let group = |cols: [&str; 3]| -> Result<Option<[usize; 3]>, ViewError> {
        let found = cols.map(find);
        match found {
            [Some(a), Some(b), Some(c)] => Ok(Some([a, b, c])),
            [None, None, None] => Ok(None),
            _ => {
                let lacking: Vec<&str> = cols
                    .iter()
                    .zip(found)
                    .filter(|(_, f)| f.is_none())
                    .map(|(c, _)| *c)
                    .collect();
                Err(at(
                    1,
                    end_of_header,
                    format!(
                        "the header has part of {} but lacks `{}`",
                        cols.join(","),
                        lacking.join("`, `")
                    ),
                ))
            }
        }
    };
    let reference = group(["x_ref", "y_ref", "z_ref"])?;
    let wind = group(["wind_x", "wind_y", "wind_z"])?;
    let force = group(["fx", "fy", "fz"])?;

    let mut track = Track {
        name: name.to_string(),
        source: path.to_string(),
        vehicle: VehicleShape::of(vehicle),
        t: Vec::new(),
        position: Vec::new(),
        attitude: Vec::new(),
        rotor_speeds: Vec::new(),
        plan: None,
        wind: wind.map(|_| Vec::new()),
        force: force.map(|_| Vec::new()),
    };
    let mut refs = Vec::new();
    let mut row = vec![0.0; names.len()];
    for (line, text) in lines {
        if text.trim().is_empty() {
            continue;
        }
        if track.t.len() == MAX_SAMPLES {
            return Err(at(
                line,
                1,
                format!("more than {MAX_SAMPLES} samples (the reader's limit)"),
            ));
        }
        let cells = fields(text);
        if cells.len() != names.len() {
            let column = cells
                .last()
                .map_or(1, |f| f.column + f.text.chars().count());
            return Err(at(
                line,
                column,
                format!("{} fields, but the header has {}", cells.len(), names.len()),
            ));
        }
        for &i in required
            .iter()
            .chain(reference.iter().flatten())
            .chain(wind.iter().flatten())
            .chain(force.iter().flatten())
        {
            let cell = &cells[i];
            row[i] = cell
                .text
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    at(
                        line,
                        cell.column,
                        format!(
                            "column `{}` is {}, not a finite number",
                            names[i],
                            crate::limits::quote(cell.text.trim())
                        ),
                    )
                })?;
        }
        let v = |c: &str| row[find(c).unwrap_or(0)];
        let t = v("t");
        if let Some(&prev) = track.t.last() {
            if t < prev {
                return Err(at(
                    line,
                    cells[find("t").unwrap_or(0)].column,
                    format!("time {t} s goes backwards (the row before is at {prev} s)"),
                ));
            }
        }
        let q = nalgebra::Quaternion::new(v("qw"), v("qx"), v("qy"), v("qz"));
        if q.norm() < 1e-9 {
            return Err(at(
                line,
                cells[find("qx").unwrap_or(0)].column,
                "the quaternion qx,qy,qz,qw is zero".into(),
            ));
        }
        let q = UnitQuaternion::from_quaternion(q);
        track.t.push(t);
        track.position.push(Vector3::new(v("x"), v("y"), v("z")));
        track.attitude.push([q.i, q.j, q.k, q.w]);
        track
            .rotor_speeds
            .push([v("w1"), v("w2"), v("w3"), v("w4")]);
        let triple = |c: [usize; 3]| Vector3::new(row[c[0]], row[c[1]], row[c[2]]);
        if let Some(c) = reference {
            refs.push(triple(c));
        }
        if let (Some(c), Some(w)) = (wind, track.wind.as_mut()) {
            w.push(triple(c));
        }
        if let (Some(c), Some(f)) = (force, track.force.as_mut()) {
            f.push(triple(c));
        }
    }
    if track.t.is_empty() {
        return Err(at(2, 1, "no data rows after the header".into()));
    }
    if let Some(&start) = refs.first() {
        // The CSV has no plan as such: the reference starts at the start and ends at the goal
        // (after the hold); a flight that failed early ends short of the goal, and the page
        // then draws the line to where the reference was at the failure.
        let goal = refs
            .iter()
            .copied()
            .max_by(|a, b| (a - start).norm().total_cmp(&(b - start).norm()))
            .unwrap_or(start);
        track.plan = Some(Plan {
            start,
            goal,
            reference: refs,
        });
    }
    Ok(track)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "t,x,y,z,vx,vy,vz,qx,qy,qz,qw,wx,wy,wz,w1,w2,w3,w4";

    fn parse(text: &str) -> Result<Track, ViewError> {
        parse_track(text, "f.csv", "f", &Vehicle::hummingbird())
    }

    fn message(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn reads_a_trajectory_without_plan() {
        let text = format!("{HEAD}\n0,1,2,3,0,0,0,0,0,0,1,0,0,0,400,401,402,403\n0.01,1,2,3.5,0,0,0,0,0,0,2,0,0,0,400,401,402,403\n");
        let track = parse(&text).unwrap();
        assert_eq!(track.len(), 2);
        assert_eq!(track.position[1], Vector3::new(1.0, 2.0, 3.5));
        assert_eq!(track.attitude[1], [0.0, 0.0, 0.0, 1.0]);
        assert!(track.plan.is_none() && track.cross_track().is_none());
        assert_eq!(track.tilt_degrees(), vec![0.0, 0.0]);
    }

    #[test]
    fn errors_name_line_and_column() {
        assert_eq!(
            message(""),
            format!(
                "f.csv:1:1: the file is empty; expected a header with at least {}",
                REQUIRED_COLUMNS.join(",")
            )
        );
        let m = message("t,x,y,z,qx,qy,qz,w1,w2,w3,w4\n");
        assert!(
            m.starts_with("f.csv:1:29: the header lacks column `qw`"),
            "{m}"
        );
        let m = message(&format!("{HEAD}\n0,1,2,3,0,0,0,0,0,0,1,0,0,0,400,401,402,403\n0.01,1,2,abc,0,0,0,0,0,0,1,0,0,0,400,401,402,403\n"));
        assert_eq!(m, "f.csv:3:10: column `z` is `abc`, not a finite number");
        let m = message(&format!("{HEAD}\n0.5,1,2,3,0,0,0,0,0,0,1,0,0,0,400,401,402,403\n0.25,1,2,3,0,0,0,0,0,0,1,0,0,0,400,401,402,403\n"));
        assert_eq!(
            m,
            "f.csv:3:1: time 0.25 s goes backwards (the row before is at 0.5 s)"
        );
        assert_eq!(
            message(&format!("{HEAD}\n")),
            "f.csv:2:1: no data rows after the header"
        );
        let m = message(&format!("{HEAD}\n0,1,2\n"));
        assert_eq!(m, "f.csv:2:6: 3 fields, but the header has 18");
        let m = message(&format!("{HEAD},x_ref\n"));
        assert!(m.contains("lacks `y_ref`, `z_ref`"), "{m}");
    }

    #[test]
    fn plan_comes_from_the_reference() {
        let text = "t,x,y,z,qx,qy,qz,qw,w1,w2,w3,w4,x_ref,y_ref,z_ref\n\
                    0,0,0.1,1,0,0,0,1,1,1,1,1,0,0,1\n\
                    1,2,0.1,1,0,0,0,1,1,1,1,1,4,0,1\n\
                    2,4,0,1,0,0,0,1,1,1,1,1,4,0,1\n";
        let track = parse(text).unwrap();
        let plan = track.plan.as_ref().unwrap();
        assert_eq!(plan.goal, Vector3::new(4.0, 0.0, 1.0));
        let cross = track.cross_track().unwrap();
        assert!((cross[0] - 0.1).abs() < 1e-12 && cross[2] == 0.0);
        assert!((track.position_error().unwrap()[1] - (4.0f64 + 0.01).sqrt()).abs() < 1e-12);
    }
}
