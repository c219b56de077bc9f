//! The paper-faithful fuzzy controller: `rules/paper.fz`, four Mamdani rule bases with exact
//! centroid (min/max, triangles only, the paper's 3/5 position and velocity sets, 3/5 angle
//! and rate sets, 5 output sets), compiled by `fuzzy_controller!` and flown point to point.
//!
//! It flies the shared [`Cascade`] with [`PaperLaws`] and [`paper_settings`]: the reference is
//! the goal from the first instant (a step), the position loop works in the mission's line
//! frame (`approach` along the line, `cross` on the two directions across it), and the
//! disturbance estimate is not cancelled. What it keeps from the cascade, and why:
//! - an integral on the position error, across the line 40 (m/s^2)/(m s) and along it 15,
//!   accumulated only where an axis's error is within 0.5 m (along the line: 3 m) and its
//!   velocity within 1.3 m/s (conditional integration): nothing else cancels a sustained wind
//!   (without it the vehicle hangs off the goal and never arrives within the 5 cm arrival
//!   radius; the 3 m along the line bring it back when a tailwind has blown it past the goal),
//!   and nothing winds up at the approach's cruise (an integral there overshot the goal by
//!   13 cm at 10 N);
//! - a slew limit of 40 m/s^3 on the desired acceleration: the step to the goal would ask for
//!   a step of tilt, which the 40 ms motors cannot follow (the attitude loop overshot past 60
//!   degrees and some flights tipped over);
//! - at least 5 m/s^2 of upward acceleration asked for (the cascade: 2): on a steep descent the
//!   approach may ask to fall at up to 1 g, and at low collective thrust the tilt limit lets a
//!   small lateral demand tilt the vehicle by 60 degrees;
//! - the state estimator (position, velocity, attitude filtering; its disturbance estimate is
//!   unused): the paper's inputs are measured states, and a flight computer filters them;
//! - the motor model's lead: the paper's model has no motor dynamics, the `paper` vehicle's
//!   motors lag 40 ms, and the lead makes them answer in 10 ms as the rule bases assume;
//! - the tilt and thrust limits, and the mixer from thrust and torques to the four rotors.

use fuzzy_macros::fuzzy_controller;
use nalgebra::Vector3;
use simba::simd::AutoSimd;

use super::fuzzy::{out_of_line, Surface};
use super::{Cascade, CascadeLaws, CascadeSettings};
use crate::lanes::{Lanes, LANE_COUNT};
use crate::Vehicle;

fuzzy_controller!(pub Approach = "../rules/paper.fz" :: approach, lanes);
fuzzy_controller!(pub Cross = "../rules/paper.fz" :: cross, lanes);
fuzzy_controller!(pub Attitude = "../rules/paper.fz" :: attitude, lanes);
fuzzy_controller!(pub Heading = "../rules/paper.fz" :: heading, lanes);

/// The paper's rule bases as [`CascadeLaws`] for a cascade in the line frame (see
/// [`CascadeSettings::line_frame`]): the position loop's x is along the line (`approach`), its
/// y and z across it (`cross`); no state of its own.
#[derive(Debug, Clone, Copy, Default)]
pub struct PaperLaws;

macro_rules! surfaces {
    ($($controller:ident),*) => {
        $(
            impl Surface for $controller {
                #[inline(always)]
                fn lanes<const N: usize>(&self, inputs: [[f64; N]; 2]) -> [f64; N] {
                    $controller::eval_lanes::<N>(inputs)[0]
                }
            }
        )*
    };
}

surfaces!(Approach, Cross, Attitude, Heading);

impl CascadeLaws<f64> for PaperLaws {
    #[inline(always)]
    fn lateral(&self, e: f64, rate: f64) -> f64 {
        Cross.lanes::<1>([[e], [rate]])[0]
    }
    #[inline(always)]
    fn vertical(&self, e: f64, rate: f64) -> f64 {
        Cross.lanes::<1>([[e], [rate]])[0]
    }
    #[inline(always)]
    fn tilt(&self, e: f64, rate: f64) -> f64 {
        Attitude.lanes::<1>([[e], [rate]])[0]
    }
    #[inline(always)]
    fn yaw(&self, e: f64, rate: f64) -> f64 {
        Heading.lanes::<1>([[e], [rate]])[0]
    }
    #[inline(always)]
    fn position_loop(&self, p: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let [y, z] = Cross.lanes::<2>([[p.y, p.z], [v.y, v.z]]);
        let [x] = Approach.lanes::<1>([[p.x], [v.x]]);
        Vector3::new(x, y, z)
    }
    #[inline(always)]
    fn attitude_loop(&self, a: &Vector3<f64>, r: &Vector3<f64>) -> Vector3<f64> {
        let [x, y] = Attitude.lanes::<2>([[a.x, a.y], [r.x, r.y]]);
        Vector3::new(x, y, self.yaw(a.z, r.z))
    }
}

impl CascadeLaws<Lanes> for PaperLaws {
    #[inline(always)]
    fn lateral(&self, e: Lanes, rate: Lanes) -> Lanes {
        AutoSimd(Cross.lanes::<LANE_COUNT>([e.0, rate.0]))
    }
    #[inline(always)]
    fn vertical(&self, e: Lanes, rate: Lanes) -> Lanes {
        AutoSimd(Cross.lanes::<LANE_COUNT>([e.0, rate.0]))
    }
    #[inline(always)]
    fn tilt(&self, e: Lanes, rate: Lanes) -> Lanes {
        AutoSimd(Attitude.lanes::<LANE_COUNT>([e.0, rate.0]))
    }
    #[inline(always)]
    fn yaw(&self, e: Lanes, rate: Lanes) -> Lanes {
        AutoSimd(Heading.lanes::<LANE_COUNT>([e.0, rate.0]))
    }
    #[inline(always)]
    fn position_loop(&self, p: &Vector3<Lanes>, v: &Vector3<Lanes>) -> Vector3<Lanes> {
        // Across (y, z) as one evaluation of twice the lanes, along (x) as one of the lanes:
        // the shared out-of-line helper pairs its first two components.
        let turned = |u: &Vector3<Lanes>| Vector3::new(u.y, u.z, u.x);
        let out = out_of_line(&Cross, &Approach, &turned(p), &turned(v));
        Vector3::new(out.z, out.x, out.y)
    }
    #[inline(always)]
    fn attitude_loop(&self, a: &Vector3<Lanes>, r: &Vector3<Lanes>) -> Vector3<Lanes> {
        out_of_line(&Attitude, &Heading, a, r)
    }
}

/// The cascade settings of the paper-faithful controller (see the module documentation).
pub fn paper_settings() -> CascadeSettings {
    CascadeSettings {
        disturbance_feedforward: false,
        point_to_point: true,
        line_frame: true,
        integral_gain: 40.0,
        along_integral_gain: 15.0,
        integral_zone: 0.5,
        along_integral_zone: 3.0,
        integral_speed: 1.3,
        max_jerk: 40.0,
        min_vertical: 5.0,
        ..CascadeSettings::default()
    }
}

/// The paper-faithful fuzzy controller (`T = Lanes` flies a batch).
pub type PaperFuzzyCascade<T = f64> = Cascade<PaperLaws, T>;

impl<T: crate::lanes::Real> PaperFuzzyCascade<T>
where
    PaperLaws: CascadeLaws<T>,
{
    /// The paper-faithful controller for `vehicle`; `None` if it cannot be mixed.
    pub fn paper_fuzzy(vehicle: &Vehicle) -> Option<Self> {
        Cascade::new(vehicle, PaperLaws, paper_settings())
    }
}
