//! Controllers: what turns a measurement and a reference into rotor-speed commands.
//!
//! A [`Controller`] sees only [`Measurement`]s (the sensor's view) and the path's [`Reference`].
//! Two controllers ship, with the same cascade ([`cascade::Cascade`]): position errors to a
//! desired acceleration (plus the path's feed-forward acceleration and an integral term), that
//! acceleration to a thrust and a desired attitude, attitude errors to angular accelerations, and
//! a [`mixer::Mixer`] from thrust and torques to rotor speeds. [`fuzzy::FuzzyLaws`] evaluates the
//! four rule bases of `rules/quad_position.fz` and `rules/quad_attitude.fz` (compiled by
//! `fuzzy_controller!`); [`pid::PidLaws`] is the linear baseline with the same small-signal gains
//! and limits.

pub mod cascade;
pub mod estimator;
pub mod fuzzy;
pub mod mixer;
pub mod paper;
pub mod pid;

use nalgebra::{Scalar, Vector3};

use crate::lanes::{Gather, Lanes, Real, LANE_COUNT};
use crate::{Measurement, RotorCommand};

pub use cascade::{Cascade, CascadeLaws, CascadeSettings};
pub use estimator::{Estimate, Estimator, EstimatorSettings};
pub use fuzzy::{FuzzyCascade, FuzzyLaws, Surface};
pub use mixer::Mixer;
pub use paper::{PaperFuzzyCascade, PaperLaws};
pub use pid::{PidCascade, PidLaws};

/// Where the vehicle should be at one instant: the planner's output, in the world frame.
/// `T` is `f64` for one flight or [`Lanes`] for a batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference<T: Scalar = f64> {
    /// Desired position, m.
    pub position: Vector3<T>,
    /// Desired velocity, m/s.
    pub velocity: Vector3<T>,
    /// Desired acceleration (feed-forward), m/s^2.
    pub acceleration: Vector3<T>,
    /// Desired heading about world z, rad.
    pub yaw: T,
    /// Start of the mission's straight line, m: with [`Reference::goal`] it lets a
    /// point-to-point controller fly relative to the line rather than to the moving reference.
    pub start: Vector3<T>,
    /// Goal of the mission's straight line, m.
    pub goal: Vector3<T>,
}

impl Gather for Reference<Lanes> {
    type Single = Reference;
    #[inline]
    fn gather(items: &[Reference; LANE_COUNT]) -> Self {
        Reference {
            position: Vector3::gather(&std::array::from_fn(|i| items[i].position)),
            velocity: Vector3::gather(&std::array::from_fn(|i| items[i].velocity)),
            acceleration: Vector3::gather(&std::array::from_fn(|i| items[i].acceleration)),
            yaw: Lanes::gather(&std::array::from_fn(|i| items[i].yaw)),
            start: Vector3::gather(&std::array::from_fn(|i| items[i].start)),
            goal: Vector3::gather(&std::array::from_fn(|i| items[i].goal)),
        }
    }
    #[inline]
    fn lane(&self, i: usize) -> Reference {
        Reference {
            position: self.position.lane(i),
            velocity: self.velocity.lane(i),
            acceleration: self.acceleration.lane(i),
            yaw: self.yaw.lane(i),
            start: self.start.lane(i),
            goal: self.goal.lane(i),
        }
    }
}

impl Reference {
    /// Hover at `position` with heading 0 (a line of zero length there).
    pub fn hover(position: Vector3<f64>) -> Self {
        Reference {
            position,
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            yaw: 0.0,
            start: position,
            goal: position,
        }
    }
}

impl<T: Real> Reference<T> {
    /// The point-to-point reference: at rest at the goal from the first instant (a step), the
    /// line's start and goal kept.
    #[inline(always)]
    pub fn goal_step(&self) -> Self {
        Reference {
            position: self.goal,
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            ..*self
        }
    }
}

/// A flight controller. Implement it (for `T = f64`) to fly your own in `sim::mission::fly`;
/// a controller for `T = Lanes` flies [`LANE_COUNT`] flights at once in `sim::mission::fly_batch`,
/// lane `i` being flight `i`.
pub trait Controller<T: Real = f64> {
    /// Forgets all internal state (integrators, filters) before a new flight.
    fn reset(&mut self);
    /// The rotor-speed command for the next control period of `dt` seconds, from the latest
    /// measurement and the reference at the same time. The mission holds it until the next call.
    fn command(
        &mut self,
        measurement: &Measurement<T>,
        reference: &Reference<T>,
        dt: f64,
    ) -> RotorCommand<T>;
}

/// Which of the shipped controllers to fly (for the command line and the experiments).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ControllerKind {
    /// The paper-faithful fuzzy controller of `rules/paper.fz`: Mamdani, exact centroid, point
    /// to point, no disturbance observer ([`paper::paper_settings`]).
    PaperFuzzy,
    /// The same with the disturbance observer's estimate cancelled (an ablation step).
    PaperFuzzyObserver,
    /// The same with the observer and the planned minimum-jerk reference instead of the step
    /// to the goal (an ablation step).
    PaperFuzzyPlanned,
    /// The fuzzy cascade of `rules/quad_*.fz`.
    Fuzzy,
    /// The same cascade at the numbers of `rules/quad_*_tuned.fz` (`quadsim tune`).
    FuzzyTuned,
    /// The cascaded PID baseline.
    Pid,
    /// The same with the gains of `rules/pid_tuned.json` (`quadsim tune --pid`).
    PidTuned,
}

impl ControllerKind {
    /// Every kind, in the order the ablation reports them.
    pub const ALL: [ControllerKind; 7] = [
        ControllerKind::PaperFuzzy,
        ControllerKind::PaperFuzzyObserver,
        ControllerKind::PaperFuzzyPlanned,
        ControllerKind::Fuzzy,
        ControllerKind::FuzzyTuned,
        ControllerKind::Pid,
        ControllerKind::PidTuned,
    ];

    /// What `quadsim paper` and `quadsim study` fly unless told otherwise.
    pub const DEFAULT: [ControllerKind; 3] = [
        ControllerKind::PaperFuzzy,
        ControllerKind::Fuzzy,
        ControllerKind::Pid,
    ];

    /// The name used on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::PaperFuzzy => "paper-fuzzy",
            ControllerKind::PaperFuzzyObserver => "paper-fuzzy+observer",
            ControllerKind::PaperFuzzyPlanned => "paper-fuzzy+observer+plan",
            ControllerKind::Fuzzy => "fuzzy",
            ControllerKind::FuzzyTuned => "fuzzy-tuned",
            ControllerKind::Pid => "pid",
            ControllerKind::PidTuned => "pid-tuned",
        }
    }

    /// The kind called `name` (one of [`ControllerKind::ALL`]'s names).
    pub fn by_name(name: &str) -> Option<Self> {
        ControllerKind::ALL.into_iter().find(|k| k.name() == name)
    }
}

impl std::fmt::Display for ControllerKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
