//! What a run tunes: the fuzzy cascade's surfaces (their files' tunable numbers) or the PID
//! baseline's gains and limits, and the laws a point of the search space flies.

use super::space::{Dimension, Scale, Space};
use crate::control::fuzzy::{LateralParams, TiltParams, VerticalParams, YawParams};
use crate::control::pid::PdGains;
use crate::control::{FuzzyLaws, PidLaws};

/// One of the cascade's four surfaces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceId {
    /// x and y position (`rules/quad_position.fz :: lateral`).
    Lateral,
    /// z position (`rules/quad_position.fz :: vertical`).
    Vertical,
    /// Roll and pitch (`rules/quad_attitude.fz :: tilt`).
    Tilt,
    /// Heading (`rules/quad_attitude.fz :: yaw`).
    Yaw,
}

impl SurfaceId {
    /// All four, in the cascade's order.
    pub const ALL: [SurfaceId; 4] = [
        SurfaceId::Lateral,
        SurfaceId::Vertical,
        SurfaceId::Tilt,
        SurfaceId::Yaw,
    ];

    /// The controller's name in its rule file.
    pub fn name(self) -> &'static str {
        match self {
            SurfaceId::Lateral => "lateral",
            SurfaceId::Vertical => "vertical",
            SurfaceId::Tilt => "tilt",
            SurfaceId::Yaw => "yaw",
        }
    }

    /// The surface called `name`.
    pub fn by_name(name: &str) -> Option<SurfaceId> {
        SurfaceId::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The rule file that holds it, relative to the project root.
    pub fn file(self) -> &'static str {
        match self {
            SurfaceId::Lateral | SurfaceId::Vertical => "rules/quad_position.fz",
            SurfaceId::Tilt | SurfaceId::Yaw => "rules/quad_attitude.fz",
        }
    }

    /// Its tunable numbers' names, in the compiled parameter type's order.
    pub fn names(self) -> &'static [&'static str] {
        match self {
            SurfaceId::Lateral => &LateralParams::NAMES,
            SurfaceId::Vertical => &VerticalParams::NAMES,
            SurfaceId::Tilt => &TiltParams::NAMES,
            SurfaceId::Yaw => &YawParams::NAMES,
        }
    }

    /// The bounds its file declares, `(lo, hi)` per number.
    pub fn bounds(self) -> Vec<(f64, f64)> {
        let (lo, hi) = match self {
            SurfaceId::Lateral => (
                LateralParams::LOWER.to_array().to_vec(),
                LateralParams::UPPER.to_array().to_vec(),
            ),
            SurfaceId::Vertical => (
                VerticalParams::LOWER.to_array().to_vec(),
                VerticalParams::UPPER.to_array().to_vec(),
            ),
            SurfaceId::Tilt => (
                TiltParams::LOWER.to_array().to_vec(),
                TiltParams::UPPER.to_array().to_vec(),
            ),
            SurfaceId::Yaw => (
                YawParams::LOWER.to_array().to_vec(),
                YawParams::UPPER.to_array().to_vec(),
            ),
        };
        lo.into_iter().zip(hi).collect()
    }
}

/// The numbers of one surface, read from a set of laws.
pub fn surface_values(laws: &FuzzyLaws, surface: SurfaceId) -> Vec<f64> {
    match surface {
        SurfaceId::Lateral => laws.lateral.to_array().to_vec(),
        SurfaceId::Vertical => laws.vertical.to_array().to_vec(),
        SurfaceId::Tilt => laws.tilt.to_array().to_vec(),
        SurfaceId::Yaw => laws.yaw.to_array().to_vec(),
    }
}

/// Sets one surface's numbers; `None` if `values` is not one per number.
pub fn set_surface_values(laws: &mut FuzzyLaws, surface: SurfaceId, values: &[f64]) -> Option<()> {
    match surface {
        SurfaceId::Lateral => laws.lateral = LateralParams::from_array(values.try_into().ok()?),
        SurfaceId::Vertical => laws.vertical = VerticalParams::from_array(values.try_into().ok()?),
        SurfaceId::Tilt => laws.tilt = TiltParams::from_array(values.try_into().ok()?),
        SurfaceId::Yaw => laws.yaw = YawParams::from_array(values.try_into().ok()?),
    }
    Some(())
}

/// The laws one candidate flies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Candidate {
    /// The fuzzy cascade with these surface numbers.
    Fuzzy(FuzzyLaws),
    /// The PID cascade with these gains.
    Pid(PidLaws),
}

/// One fuzzy surface being tuned: which, and its numbers' bounds (from the file being tuned).
#[derive(Debug, Clone, PartialEq)]
pub struct TunedSurface {
    /// The surface.
    pub surface: SurfaceId,
    /// `(lo, hi)` per number, in the order of [`SurfaceId::names`].
    pub bounds: Vec<(f64, f64)>,
}

/// What a run tunes.
#[derive(Debug, Clone, PartialEq)]
pub enum Subject {
    /// Some of the fuzzy surfaces; the others keep `base`'s numbers.
    Fuzzy {
        /// The starting laws (the file's numbers).
        base: FuzzyLaws,
        /// The surfaces that move.
        surfaces: Vec<TunedSurface>,
    },
    /// The PID's gains and limits, starting from `base`.
    Pid {
        /// The starting gains.
        base: PidLaws,
    },
}

/// Gains of the PID searched within this factor either way of the starting gain: the fuzzy
/// surfaces' slopes at zero range over more than that within their files' bounds.
pub const PID_GAIN_FACTOR: f64 = 8.0;

/// The PID's output limits are searched down to this fraction of the starting limit.
pub const PID_LIMIT_FLOOR: f64 = 0.25;

impl Subject {
    /// Every fuzzy surface, at the compiled files' numbers and bounds.
    pub fn fuzzy_default() -> Subject {
        Subject::Fuzzy {
            base: FuzzyLaws::default(),
            surfaces: SurfaceId::ALL
                .into_iter()
                .map(|surface| TunedSurface {
                    surface,
                    bounds: surface.bounds(),
                })
                .collect(),
        }
    }

    /// The search space: the tuned numbers, named `surface.number`.
    pub fn space(&self) -> Space {
        let dimensions = match self {
            Subject::Fuzzy { base, surfaces } => surfaces
                .iter()
                .flat_map(|t| {
                    let values = surface_values(base, t.surface);
                    t.surface.names().iter().zip(&t.bounds).zip(values).map(
                        move |((name, &(lo, hi)), start)| Dimension {
                            name: format!("{}.{name}", t.surface.name()),
                            lo,
                            hi,
                            start,
                            scale: Scale::Linear,
                        },
                    )
                })
                .collect(),
            Subject::Pid { base } => pid_gains(base)
                .into_iter()
                .zip(SurfaceId::ALL)
                .flat_map(|(gains, surface)| {
                    let gain = |what: &str, start: f64| Dimension {
                        name: format!("pid.{}.{what}", surface.name()),
                        lo: start / PID_GAIN_FACTOR,
                        hi: start * PID_GAIN_FACTOR,
                        start,
                        scale: Scale::Log,
                    };
                    [
                        gain("kp", gains.kp),
                        gain("kd", gains.kd),
                        // At most the starting limit (the fuzzy surface's output range).
                        Dimension {
                            name: format!("pid.{}.limit", surface.name()),
                            lo: gains.limit * PID_LIMIT_FLOOR,
                            hi: gains.limit,
                            start: gains.limit,
                            scale: Scale::Linear,
                        },
                    ]
                })
                .collect(),
        };
        Space { dimensions }
    }

    /// The laws at the numbers `x` (one per dimension of [`Subject::space`]).
    pub fn candidate(&self, x: &[f64]) -> Candidate {
        match self {
            Subject::Fuzzy { base, surfaces } => {
                let mut laws = *base;
                let mut at = 0;
                for t in surfaces {
                    let n = t.surface.names().len();
                    set_surface_values(&mut laws, t.surface, &x[at..at + n])
                        .expect("one number per name");
                    at += n;
                }
                Candidate::Fuzzy(laws)
            }
            Subject::Pid { .. } => {
                let gains = |i: usize| PdGains {
                    kp: x[3 * i],
                    kd: x[3 * i + 1],
                    limit: x[3 * i + 2],
                };
                Candidate::Pid(PidLaws {
                    lateral: gains(0),
                    vertical: gains(1),
                    tilt: gains(2),
                    yaw: gains(3),
                })
            }
        }
    }
}

/// The four gain sets in the cascade's order.
fn pid_gains(laws: &PidLaws) -> [PdGains; 4] {
    [laws.lateral, laws.vertical, laws.tilt, laws.yaw]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_start_of_each_subject_is_its_base() {
        for subject in [
            Subject::fuzzy_default(),
            Subject::Pid {
                base: PidLaws::default(),
            },
        ] {
            let space = subject.space();
            let start = subject.candidate(&space.start());
            match (&subject, start) {
                (Subject::Fuzzy { base, .. }, Candidate::Fuzzy(laws)) => assert_eq!(*base, laws),
                (Subject::Pid { base }, Candidate::Pid(laws)) => assert_eq!(*base, laws),
                _ => panic!("a subject flies its own kind of laws"),
            }
            for d in &space.dimensions {
                assert!(d.lo <= d.start && d.start <= d.hi, "{d:?}");
            }
        }
    }
}
