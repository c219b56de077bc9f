//! The fuzzy control surfaces: `rules/quad_position.fz` and `rules/quad_attitude.fz`, compiled
//! into straight-line Rust by `fuzzy_controller!` (editing a rule file rebuilds the crate).

use fuzzy_macros::fuzzy_controller;

use super::{Cascade, CascadeLaws, CascadeSettings};
use simba::simd::AutoSimd;

use crate::lanes::{Lanes, Real};
use crate::Vehicle;

fuzzy_controller!(pub Lateral = "../rules/quad_position.fz" :: lateral);
fuzzy_controller!(pub Vertical = "../rules/quad_position.fz" :: vertical);
fuzzy_controller!(pub Tilt = "../rules/quad_attitude.fz" :: tilt);
fuzzy_controller!(pub Yaw = "../rules/quad_attitude.fz" :: yaw);

/// The rule bases as [`CascadeLaws`]; no state of its own.
#[derive(Debug, Clone, Copy, Default)]
pub struct FuzzyLaws;

/// Evaluates a two-input, one-output rule base on each lane.
// TODO(lanes): replace with the macro's eval_lanes once it lands.
#[inline(always)]
fn per_lane<const N: usize>(eval: impl Fn(f64, f64) -> f64, a: [f64; N], b: [f64; N]) -> [f64; N] {
    std::array::from_fn(|l| eval(a[l], b[l]))
}

macro_rules! laws {
    ($($method:ident: $controller:ident, $input:ident { $a:ident, $b:ident } -> $out:ident;)*) => {
        impl CascadeLaws<f64> for FuzzyLaws {
            $(
                #[inline]
                fn $method(&self, $a: f64, $b: f64) -> f64 {
                    $controller::eval(&$input { $a, $b }).$out
                }
            )*
        }
        impl CascadeLaws<Lanes> for FuzzyLaws {
            $(
                #[inline(always)]
                fn $method(&self, $a: Lanes, $b: Lanes) -> Lanes {
                    AutoSimd(per_lane(|$a, $b| $controller::eval(&$input { $a, $b }).$out, $a.0, $b.0))
                }
            )*
        }
    };
}

laws! {
    lateral: Lateral, LateralInput { ep, ev } -> accel;
    vertical: Vertical, VerticalInput { ep, ev } -> accel;
    tilt: Tilt, TiltInput { angle, rate } -> alpha;
    yaw: Yaw, YawInput { angle, rate } -> alpha;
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
