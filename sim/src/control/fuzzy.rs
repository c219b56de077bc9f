//! The fuzzy control surfaces: `rules/quad_position.fz` and `rules/quad_attitude.fz`, compiled
//! into straight-line Rust by `fuzzy_controller!` (editing a rule file rebuilds the crate).

use fuzzy_macros::fuzzy_controller;

use super::{Cascade, CascadeLaws, CascadeSettings};
use simba::simd::AutoSimd;

use crate::lanes::{on_widest, Lanes, Real, LANE_COUNT};
use crate::Vehicle;

fuzzy_controller!(pub Lateral = "../rules/quad_position.fz" :: lateral, lanes);
fuzzy_controller!(pub Vertical = "../rules/quad_position.fz" :: vertical, lanes);
fuzzy_controller!(pub Tilt = "../rules/quad_attitude.fz" :: tilt, lanes);
fuzzy_controller!(pub Yaw = "../rules/quad_attitude.fz" :: yaw, lanes);

/// The rule bases as [`CascadeLaws`]; no state of its own.
#[derive(Debug, Clone, Copy, Default)]
pub struct FuzzyLaws;

/// A two-input, one-output surface: the macro's `eval_lanes` behind a trait, so that one
/// out-of-line function per instruction set serves every surface.
trait Surface {
    fn lanes<const N: usize>(inputs: [[f64; N]; 2]) -> [f64; N];
}

/// Evaluates `S` on `N` lanes in a function of its own ([`on_widest`]): inlined into the
/// controller, LLVM's SLP vectoriser merged the surfaces' statements with each other and with
/// the cascade's, then shuffled the comparison masks bit by bit (up to three times the
/// instructions). On their own they are plain vector code.
#[inline(always)]
fn out_of_line<S: Surface, const N: usize>(a: [f64; N], b: [f64; N]) -> [f64; N] {
    on_widest(
        #[inline(always)]
        || S::lanes([a, b]),
    )
}

/// `FuzzyLaws` call the macro's `eval_lanes` for one flight (one lane) and for a batch (eight,
/// out of line): the same arithmetic either way, so a batch stays bit-identical to single
/// flights. The x and y axes go through one call of twice the lanes.
macro_rules! laws {
    ($($method:ident: $controller:ident;)* [$($pair:ident: $paired:ident;)*]) => {
        $(
            impl Surface for $controller {
                #[inline(always)]
                fn lanes<const N: usize>(inputs: [[f64; N]; 2]) -> [f64; N] {
                    $controller::eval_lanes::<N>(inputs)[0]
                }
            }
        )*
        impl CascadeLaws<f64> for FuzzyLaws {
            $(
                #[inline(always)]
                fn $method(&self, a: f64, b: f64) -> f64 {
                    $controller::lanes::<1>([[a], [b]])[0]
                }
            )*
            $(
                #[inline(always)]
                fn $pair(&self, a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
                    $paired::lanes::<2>([a, b])
                }
            )*
        }
        impl CascadeLaws<Lanes> for FuzzyLaws {
            $(
                #[inline(always)]
                fn $method(&self, a: Lanes, b: Lanes) -> Lanes {
                    AutoSimd(out_of_line::<$controller, LANE_COUNT>(a.0, b.0))
                }
            )*
            $(
                #[inline(always)]
                fn $pair(&self, a: [Lanes; 2], b: [Lanes; 2]) -> [Lanes; 2] {
                    let out = out_of_line::<$paired, { 2 * LANE_COUNT }>(joined(a), joined(b));
                    [
                        AutoSimd(std::array::from_fn(|i| out[i])),
                        AutoSimd(std::array::from_fn(|i| out[LANE_COUNT + i])),
                    ]
                }
            )*
        }
    };
}

/// Two batches side by side, as one array of twice the lanes.
#[inline(always)]
fn joined([a, b]: [Lanes; 2]) -> [f64; 2 * LANE_COUNT] {
    std::array::from_fn(|i| {
        if i < LANE_COUNT {
            a.0[i]
        } else {
            b.0[i - LANE_COUNT]
        }
    })
}

laws! {
    lateral: Lateral;
    vertical: Vertical;
    tilt: Tilt;
    yaw: Yaw;
    [
        lateral_xy: Lateral;
        tilt_xy: Tilt;
    ]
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
