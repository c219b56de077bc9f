//! The fuzzy control surfaces: `rules/quad_position.fz` and `rules/quad_attitude.fz`, compiled
//! into straight-line Rust by `fuzzy_controller!` (editing a rule file rebuilds the crate).

use fuzzy_macros::fuzzy_controller;

use super::{Cascade, CascadeLaws, CascadeSettings};
use simba::simd::AutoSimd;

use crate::lanes::{Lanes, Real, LANE_COUNT};
use crate::Vehicle;

fuzzy_controller!(pub Lateral = "../rules/quad_position.fz" :: lateral, lanes);
fuzzy_controller!(pub Vertical = "../rules/quad_position.fz" :: vertical, lanes);
fuzzy_controller!(pub Tilt = "../rules/quad_attitude.fz" :: tilt, lanes);
fuzzy_controller!(pub Yaw = "../rules/quad_attitude.fz" :: yaw, lanes);

/// The rule bases as [`CascadeLaws`]; no state of its own.
#[derive(Debug, Clone, Copy, Default)]
pub struct FuzzyLaws;

/// `FuzzyLaws` call the macro's `eval_lanes` for one flight (one lane) and for a batch (eight):
/// the same arithmetic either way, so a batch stays bit-identical to single flights.
macro_rules! laws {
    ($($method:ident: $controller:ident;)*) => {
        impl CascadeLaws<f64> for FuzzyLaws {
            $(
                #[inline(always)]
                fn $method(&self, a: f64, b: f64) -> f64 {
                    $controller::eval_lanes::<1>([[a], [b]])[0][0]
                }
            )*
        }
        impl CascadeLaws<Lanes> for FuzzyLaws {
            $(
                #[inline(always)]
                fn $method(&self, a: Lanes, b: Lanes) -> Lanes {
                    AutoSimd($controller::eval_lanes::<LANE_COUNT>([a.0, b.0])[0])
                }
            )*
        }
    };
}

laws! {
    lateral: Lateral;
    vertical: Vertical;
    tilt: Tilt;
    yaw: Yaw;
}

/// The fuzzy cascade (`T = Lanes` flies a batch).
pub type FuzzyCascade<T = f64> = Cascade<FuzzyLaws, T>;

impl<T: Real> FuzzyCascade<T>
where
    FuzzyLaws: CascadeLaws<T>,
{
    /// The fuzzy cascade for `vehicle` with default settings; `None` if it cannot be mixed.
    pub fn fuzzy(vehicle: &Vehicle) -> Option<Self> {
        Cascade::new(vehicle, FuzzyLaws, CascadeSettings::default())
    }
}
