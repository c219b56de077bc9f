//! The fuzzy control surfaces: `rules/quad_position.fz` and `rules/quad_attitude.fz`, compiled
//! into straight-line Rust by `fuzzy_controller!` (editing a rule file rebuilds the crate).
//!
//! The files declare their partitions' inner peaks and their output values tunable, so the
//! surfaces fly with run-time numbers ([`FuzzyLaws`] holds them; `quadsim tune` moves them).
//! At the files' own numbers ([`FuzzyLaws::default`]) every flight is bit for bit the one the
//! constant-folded `eval_lanes` flies (`sim/tests/control.rs`).

use fuzzy_macros::fuzzy_controller;
use nalgebra::Vector3;
use simba::simd::AutoSimd;

use super::{Cascade, CascadeLaws, CascadeSettings};
use crate::lanes::{on_widest, Lanes, Real, LANE_COUNT};
use crate::Vehicle;

fuzzy_controller!(pub Lateral = "../rules/quad_position.fz" :: lateral, lanes, tunable);
fuzzy_controller!(pub Vertical = "../rules/quad_position.fz" :: vertical, lanes, tunable);
fuzzy_controller!(pub Tilt = "../rules/quad_attitude.fz" :: tilt, lanes, tunable);
fuzzy_controller!(pub Yaw = "../rules/quad_attitude.fz" :: yaw, lanes, tunable);

/// The rule bases as [`CascadeLaws`], with the tunable numbers of each (the files' own by
/// default); no state of its own.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FuzzyLaws {
    /// `rules/quad_position.fz :: lateral` (x and y).
    pub lateral: LateralParams,
    /// `rules/quad_position.fz :: vertical` (z).
    pub vertical: VerticalParams,
    /// `rules/quad_attitude.fz :: tilt` (roll and pitch).
    pub tilt: TiltParams,
    /// `rules/quad_attitude.fz :: yaw`.
    pub yaw: YawParams,
}

/// The tuned rule files (`rules/quad_position_tuned.fz`, `rules/quad_attitude_tuned.fz`,
/// written by `quadsim tune`), compiled by the macro like the hand-written ones. Their numbers
/// are [`FuzzyLaws::tuned`]; `sim/tests/control.rs` checks that the hand-written surfaces at
/// those numbers are the tuned files' own compiled surfaces, bit for bit.
pub mod tuned {
    use fuzzy_macros::fuzzy_controller;

    fuzzy_controller!(pub Lateral = "../rules/quad_position_tuned.fz" :: lateral, tunable);
    fuzzy_controller!(pub Vertical = "../rules/quad_position_tuned.fz" :: vertical, tunable);
    fuzzy_controller!(pub Tilt = "../rules/quad_attitude_tuned.fz" :: tilt, tunable);
    fuzzy_controller!(pub Yaw = "../rules/quad_attitude_tuned.fz" :: yaw, tunable);
}

impl FuzzyLaws {
    /// The numbers of the tuned rule files ([`tuned`]).
    pub fn tuned() -> Self {
        FuzzyLaws {
            lateral: LateralParams::from_array(tuned::LateralParams::NOMINAL.to_array()),
            vertical: VerticalParams::from_array(tuned::VerticalParams::NOMINAL.to_array()),
            tilt: TiltParams::from_array(tuned::TiltParams::NOMINAL.to_array()),
            yaw: YawParams::from_array(tuned::YawParams::NOMINAL.to_array()),
        }
    }
}

/// A two-input, one-output surface: the macro's `eval_lanes` (or `eval_lanes_with` and the
/// numbers it reads) behind a trait, so that one generic out-of-line function serves both
/// loops' surfaces.
pub trait Surface {
    /// The surface at `N` points at once, `inputs[k][i]` the `k`-th input of point `i`.
    fn lanes<const N: usize>(&self, inputs: [[f64; N]; 2]) -> [f64; N];
}

/// `FuzzyLaws` call the macro's `eval_lanes_with` for one flight (one lane) and for a batch
/// (eight): the same arithmetic either way, so a batch stays bit-identical to single flights.
/// Each loop's x and y axes go through one call of twice the lanes.
macro_rules! laws {
    ($($method:ident: $controller:ident, $params:ident;)*) => {
        $(
            impl Surface for $params {
                #[inline(always)]
                fn lanes<const N: usize>(&self, inputs: [[f64; N]; 2]) -> [f64; N] {
                    $controller::eval_lanes_with::<N>(self, inputs)[0]
                }
            }
        )*
        impl CascadeLaws<f64> for FuzzyLaws {
            $(
                #[inline(always)]
                fn $method(&self, a: f64, b: f64) -> f64 {
                    self.$method.lanes::<1>([[a], [b]])[0]
                }
            )*
            #[inline(always)]
            fn position_loop(&self, p: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
                let [x, y] = self.lateral.lanes::<2>([[p.x, p.y], [v.x, v.y]]);
                Vector3::new(x, y, self.vertical(p.z, v.z))
            }
            #[inline(always)]
            fn attitude_loop(&self, a: &Vector3<f64>, r: &Vector3<f64>) -> Vector3<f64> {
                let [x, y] = self.tilt.lanes::<2>([[a.x, a.y], [r.x, r.y]]);
                Vector3::new(x, y, self.yaw(a.z, r.z))
            }
        }
        impl CascadeLaws<Lanes> for FuzzyLaws {
            $(
                #[inline(always)]
                fn $method(&self, a: Lanes, b: Lanes) -> Lanes {
                    AutoSimd(self.$method.lanes::<LANE_COUNT>([a.0, b.0]))
                }
            )*
            #[inline(always)]
            fn position_loop(&self, p: &Vector3<Lanes>, v: &Vector3<Lanes>) -> Vector3<Lanes> {
                out_of_line(&self.lateral, &self.vertical, p, v)
            }
            #[inline(always)]
            fn attitude_loop(&self, a: &Vector3<Lanes>, r: &Vector3<Lanes>) -> Vector3<Lanes> {
                out_of_line(&self.tilt, &self.yaw, a, r)
            }
        }
    };
}

/// One loop's surfaces for a batch: `XY` on x and y as one evaluation of twice the lanes, `Z` on
/// z, in a function of their own ([`on_widest`]). Inlined into the controller, LLVM's SLP
/// vectoriser merged the surfaces' statements with each other and with the cascade's, then
/// shuffled the comparison masks bit by bit (up to three times the instructions). On their own
/// they are plain vector code.
#[inline(always)]
pub(super) fn out_of_line<XY: Surface, Z: Surface>(
    xy_surface: &XY,
    z_surface: &Z,
    e: &Vector3<Lanes>,
    rate: &Vector3<Lanes>,
) -> Vector3<Lanes> {
    on_widest(
        #[inline(always)]
        || {
            let xy =
                xy_surface.lanes::<{ 2 * LANE_COUNT }>([joined(e.x, e.y), joined(rate.x, rate.y)]);
            let z = z_surface.lanes::<LANE_COUNT>([e.z.0, rate.z.0]);
            Vector3::new(
                AutoSimd(std::array::from_fn(|i| xy[i])),
                AutoSimd(std::array::from_fn(|i| xy[LANE_COUNT + i])),
                AutoSimd(z),
            )
        },
    )
}

/// Two batches side by side, as one array of twice the lanes.
#[inline(always)]
fn joined(a: Lanes, b: Lanes) -> [f64; 2 * LANE_COUNT] {
    std::array::from_fn(|i| {
        if i < LANE_COUNT {
            a.0[i]
        } else {
            b.0[i - LANE_COUNT]
        }
    })
}

laws! {
    lateral: Lateral, LateralParams;
    vertical: Vertical, VerticalParams;
    tilt: Tilt, TiltParams;
    yaw: Yaw, YawParams;
}

/// The fuzzy cascade (`T = Lanes` flies a batch).
pub type FuzzyCascade<T = f64> = Cascade<FuzzyLaws, T>;

impl<T: Real> FuzzyCascade<T>
where
    FuzzyLaws: CascadeLaws<T>,
{
    /// The fuzzy cascade for `vehicle` with default settings; `None` if it cannot be mixed.
    pub fn fuzzy(vehicle: &Vehicle) -> Option<Self> {
        Cascade::new(vehicle, FuzzyLaws::default(), CascadeSettings::default())
    }
}
