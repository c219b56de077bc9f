//! The cascaded PID baseline: the same cascade as the fuzzy controller with linear surfaces.
//!
//! Each surface is `clamp(kp e + kd e_rate, -limit, limit)`; the integral part of the position
//! PID is the cascade's shared integrator. The default gains are the fuzzy surfaces' slopes at
//! zero error (the inner table cells: e.g. lateral 4.5 m/s^2 at 0.25 m and at 0.75 m/s) and their
//! output limits, so the comparison isolates the shape of the surfaces.

use super::{Cascade, CascadeLaws, CascadeSettings};
use crate::lanes::Real;
use crate::Vehicle;

/// A saturated PD law `clamp(kp e + kd e_rate, -limit, limit)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PdGains {
    /// Proportional gain (output per unit error).
    pub kp: f64,
    /// Derivative gain (output per unit error rate).
    pub kd: f64,
    /// Output limit (symmetric).
    pub limit: f64,
}

impl PdGains {
    #[inline(always)]
    fn apply<T: Real>(&self, error: T, rate: T) -> T {
        (T::all(self.kp) * error + T::all(self.kd) * rate)
            .simd_max(T::all(-self.limit))
            .simd_min(T::all(self.limit))
    }
}

/// The linear control surfaces of the PID baseline.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PidLaws {
    /// x and y position loop: m, m/s -> m/s^2.
    pub lateral: PdGains,
    /// z position loop: m, m/s -> m/s^2.
    pub vertical: PdGains,
    /// Roll and pitch: rad, rad/s -> rad/s^2.
    pub tilt: PdGains,
    /// Heading: rad, rad/s -> rad/s^2.
    pub yaw: PdGains,
}

impl Default for PidLaws {
    fn default() -> Self {
        PidLaws {
            lateral: PdGains {
                kp: 4.5 / 0.25,
                kd: 4.5 / 0.75,
                limit: 14.0,
            },
            vertical: PdGains {
                kp: 4.0 / 0.3,
                kd: 4.0,
                limit: 12.0,
            },
            tilt: PdGains {
                kp: 130.0 / 0.2,
                kd: 130.0 / 4.0,
                limit: 400.0,
            },
            yaw: PdGains {
                kp: 13.0 / 0.3,
                kd: 13.0 / 1.5,
                limit: 40.0,
            },
        }
    }
}

/// `rules/pid_tuned.json`, written by `quadsim tune --pid`: its record and its gains.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TunedGains {
    /// How they were tuned (the record `quadsim tune` writes).
    pub tuning: Vec<String>,
    /// The gains.
    pub gains: PidLaws,
}

/// The tuned gains' file, compiled in.
pub const TUNED_GAINS: &str = include_str!("../../../rules/pid_tuned.json");

impl PidLaws {
    /// The gains of `rules/pid_tuned.json` ([`TUNED_GAINS`]).
    pub fn tuned() -> Self {
        // The file is part of the build and parsed by a test, so it cannot fail here.
        serde_json::from_str::<TunedGains>(TUNED_GAINS)
            .expect("rules/pid_tuned.json holds tuned gains")
            .gains
    }
}

impl<T: Real> CascadeLaws<T> for PidLaws {
    #[inline]
    fn lateral(&self, position_error: T, velocity_error: T) -> T {
        self.lateral.apply(position_error, velocity_error)
    }
    #[inline]
    fn vertical(&self, position_error: T, velocity_error: T) -> T {
        self.vertical.apply(position_error, velocity_error)
    }
    #[inline]
    fn tilt(&self, angle_error: T, rate_error: T) -> T {
        self.tilt.apply(angle_error, rate_error)
    }
    #[inline]
    fn yaw(&self, angle_error: T, rate_error: T) -> T {
        self.yaw.apply(angle_error, rate_error)
    }
}

/// The cascaded PID baseline.
pub type PidCascade<T = f64> = Cascade<PidLaws, T>;

impl<T: Real> PidCascade<T> {
    /// The PID cascade for `vehicle` with default gains and settings; `None` if it cannot be
    /// mixed.
    pub fn pid(vehicle: &Vehicle) -> Option<Self> {
        Cascade::new(vehicle, PidLaws::default(), CascadeSettings::default())
    }
}
