//! Dryden turbulence on top of a mean wind: one exact discrete first-order Gauss-Markov process
//! per axis, with MIL-F-8785C low-altitude scale lengths and intensities.
//!
//! Formulas (MIL-F-8785C, section 3.7.2.3, "low altitude", h < 1000 ft; the same as in the
//! MATLAB Aerospace Blockset "Dryden Wind Turbulence Model" documentation), h in feet,
//! W20 the wind speed at 20 ft:
//!
//! - scale lengths: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2
//! - intensities: sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
//!
//! u is along the mean wind, v horizontal across it, w vertical. Each component is the
//! first-order Gauss-Markov process with autocorrelation sigma^2 exp(-V tau / L), whose exact
//! discretisation over a step dt is x' = a x + sigma sqrt(1 - a^2) n with a = exp(-V dt / L)
//! and n ~ N(0, 1). This is Dryden's longitudinal form exactly; for the lateral and vertical
//! components it keeps Dryden's variance and scale length but uses the first-order spectrum
//! instead of the (1 + 3 (L Omega)^2) second-order one (a common simplification; it changes only
//! the high-frequency roll-off). The process starts from its stationary distribution.
//!
//! Our choices, stated: the given mean wind speed is used as W20; h is clamped to 10-1000 ft
//! (the low-altitude model's range); V, the speed at which the vehicle moves through the frozen
//! turbulence field, is its airspeed relative to the mean wind, floored at 0.1 m/s (a hovering
//! vehicle in a mean wind W sees V = W, Taylor's frozen-turbulence hypothesis).
//!
//! The normal samples come from a counter-based stream ([`crate::random`]) and the update is
//! straight-line arithmetic generic over the scalar ([`crate::lane_math::exp`] for the decays),
//! so eight flights' turbulence is computed in SIMD lanes by one [`Dryden<Lanes>`] (what
//! `sim::mission::fly_batch` uses when all eight disturbances are Dryden), each lane
//! bit-identical to its flight's own [`Dryden`].

use nalgebra::Vector3;

use super::{in_lanes, Disturbance, Environment, InLanes, LaneDisturbance};
use crate::error::SimError;
use crate::lane_math::exp;
use crate::lanes::{Gather, Lanes, Real, LANE_COUNT};
use crate::random::{self, Normals};
use crate::state::State;

const FEET: f64 = 0.3048;
/// Lowest speed through the turbulence field used in exp(-V dt / L), m/s.
pub const MIN_TURBULENCE_AIRSPEED: f64 = 0.1;

/// Intensities and scale lengths of the three turbulence components (u along the mean wind,
/// v across it, w vertical).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrydenScales {
    /// RMS gust speed (sigma_u, sigma_v, sigma_w), m/s.
    pub sigma: Vector3<f64>,
    /// Scale lengths (L_u, L_v, L_w), m.
    pub length: Vector3<f64>,
}

impl DrydenScales {
    /// MIL-F-8785C low-altitude values at `altitude` (m above ground, clamped to 10-1000 ft)
    /// for a wind speed at 20 ft of `w20` (m/s).
    pub fn low_altitude(altitude: f64, w20: f64) -> Self {
        let h = (altitude / FEET).clamp(10.0, 1000.0);
        let base = 0.177 + 0.000823 * h;
        let sigma_w = 0.1 * w20;
        let sigma_uv = sigma_w / base.powf(0.4);
        let length_uv = h / base.powf(1.2) * FEET;
        DrydenScales {
            sigma: Vector3::new(sigma_uv, sigma_uv, sigma_w),
            length: Vector3::new(length_uv, length_uv, h * FEET),
        }
    }

    /// Correlation times L / V of the three components at speed `airspeed` (m/s), s.
    pub fn correlation_times(&self, airspeed: f64) -> Vector3<f64> {
        self.length / airspeed.max(MIN_TURBULENCE_AIRSPEED)
    }
}

/// Mean wind plus Dryden turbulence, seeded. `T` is `f64` for one flight or [`Lanes`] for
/// eight ([`Dryden::gather`]).
#[derive(Clone, Debug)]
pub struct Dryden<T: Real = f64> {
    mean_wind: Vector3<T>,
    /// [`DrydenScales`], lane by lane.
    sigma: Vector3<T>,
    length: Vector3<T>,
    /// The u, v, w directions in the world frame.
    axes: [Vector3<T>; 3],
    gust: Vector3<T>,
    last_time: Option<f64>,
    normals: Normals<T>,
}

/// Pairs 0 and 1 of a stream start the three components; each step draws two more pairs (and
/// uses three of the four samples).
const FIRST_STEP_PAIR: u64 = 2;

impl Dryden {
    /// Turbulence for a mean wind `mean_wind` (world frame, m/s; its speed is W20) at `altitude`
    /// m above ground, with MIL-F-8785C low-altitude scales, seeded by `seed`.
    pub fn new(mean_wind: Vector3<f64>, altitude: f64, seed: u64) -> Result<Self, SimError> {
        if !(altitude.is_finite() && altitude >= 0.0) {
            return Err(SimError::setting(
                "Dryden altitude",
                format!("{altitude} m; it must be finite and >= 0 (it is clamped to 10-1000 ft)"),
            ));
        }
        let scales = DrydenScales::low_altitude(altitude, mean_wind.norm());
        Dryden::with_scales(mean_wind, scales, seed)
    }

    /// Turbulence with explicitly given intensities and scale lengths.
    pub fn with_scales(
        mean_wind: Vector3<f64>,
        scales: DrydenScales,
        seed: u64,
    ) -> Result<Self, SimError> {
        if !mean_wind.iter().all(|x| x.is_finite()) {
            return Err(SimError::setting(
                "mean wind",
                format!("{mean_wind:?} m/s is not finite"),
            ));
        }
        let sigma_ok = scales.sigma.iter().all(|s| s.is_finite() && *s >= 0.0);
        let length_ok = scales.length.iter().all(|l| l.is_finite() && *l > 0.0);
        if !(sigma_ok && length_ok) {
            return Err(SimError::setting(
                "Dryden scales",
                format!(
                    "sigma {:?} m/s must be finite and >= 0, scale lengths {:?} m finite and > 0",
                    scales.sigma, scales.length
                ),
            ));
        }
        let horizontal = Vector3::new(mean_wind.x, mean_wind.y, 0.0);
        let u = if horizontal.norm() > 1e-9 {
            horizontal.normalize()
        } else {
            Vector3::x()
        };
        let w = Vector3::z();
        let v = w.cross(&u);
        let key = random::key(seed);
        let (a, b): (f64, f64) = random::normal_pair(&key, 0);
        let (c, _): (f64, f64) = random::normal_pair(&key, 1);
        let gust = scales.sigma.component_mul(&Vector3::new(a, b, c));
        Ok(Dryden {
            mean_wind,
            sigma: scales.sigma,
            length: scales.length,
            axes: [u, v, w],
            gust,
            last_time: None,
            normals: Normals::new(key, FIRST_STEP_PAIR),
        })
    }

    /// The intensities and scale lengths in use.
    pub fn scales(&self) -> DrydenScales {
        DrydenScales {
            sigma: self.sigma,
            length: self.length,
        }
    }

    /// The current turbulence (u, v, w) in the mean-wind axes, m/s (without the mean wind).
    pub fn gust(&self) -> Vector3<f64> {
        self.gust
    }
}

impl<T: Real> Dryden<T> {
    /// Mean wind plus the current turbulence, world frame, m/s.
    #[inline(always)]
    pub fn wind(&self) -> Vector3<T> {
        let [u, v, w] = &self.axes;
        self.mean_wind + u * self.gust.x + v * self.gust.y + w * self.gust.z
    }

    /// Advances the turbulence by `dt` seconds while moving at `airspeed` m/s through it
    /// (exact discrete update; any dt >= 0 gives the same statistics).
    #[inline(always)]
    pub fn advance(&mut self, dt: f64, airspeed: T) {
        let speed = airspeed.simd_max(T::all(MIN_TURBULENCE_AIRSPEED));
        let (n0, n1) = self.normals.next_pair();
        let (n2, _) = self.normals.next_pair();
        let n = [n0, n1, n2];
        for (i, n) in n.into_iter().enumerate() {
            let a = exp(-speed * T::all(dt) / self.length[i]);
            self.gust[i] = a * self.gust[i] + self.sigma[i] * (T::one() - a * a).simd_sqrt() * n;
        }
    }

    /// The environment for the step starting at `t`, moving with `velocity`.
    #[inline(always)]
    fn at(&mut self, t: f64, velocity: &Vector3<T>) -> Environment<T> {
        if let Some(last) = self.last_time {
            if t > last {
                let airspeed = (velocity - self.mean_wind).norm();
                self.advance(t - last, airspeed);
                self.last_time = Some(t);
            }
        } else {
            self.last_time = Some(t);
        }
        Environment {
            wind: self.wind(),
            external_force: Vector3::zeros(),
        }
    }
}

impl Dryden<Lanes> {
    /// Eight turbulence fields in lanes, field `i` in lane `i`. They must have been stepped
    /// alike (all new, or all through the same times), as the flights of one batch are.
    pub fn gather(fields: &[Dryden; LANE_COUNT]) -> Self {
        let vector = |f: fn(&Dryden) -> Vector3<f64>| {
            Vector3::gather(&std::array::from_fn(|i| f(&fields[i])))
        };
        Dryden {
            mean_wind: vector(|d| d.mean_wind),
            sigma: vector(|d| d.sigma),
            length: vector(|d| d.length),
            axes: [
                vector(|d| d.axes[0]),
                vector(|d| d.axes[1]),
                vector(|d| d.axes[2]),
            ],
            gust: vector(|d| d.gust),
            last_time: fields[0].last_time,
            normals: Normals::new(
                std::array::from_fn(|i| *fields[i].normals.keys()),
                fields[0].normals.position(),
            ),
        }
    }

    /// Writes lane `i`'s state back into `fields[i]`.
    pub fn scatter(&self, fields: &mut [Dryden; LANE_COUNT]) {
        for (i, f) in fields.iter_mut().enumerate() {
            f.gust = self.gust.lane(i);
            f.last_time = self.last_time;
            f.normals = Normals::new(*f.normals.keys(), self.normals.position());
        }
    }
}

impl InLanes for Dryden {
    type Lanes = Dryden<Lanes>;
    fn stream_point(&self) -> (Option<f64>, u64) {
        (self.last_time, self.normals.position())
    }
    fn gather(batch: &[Self; LANE_COUNT]) -> Dryden<Lanes> {
        Dryden::gather(batch)
    }
    fn scatter(lanes: &Dryden<Lanes>, batch: &mut [Self; LANE_COUNT]) {
        lanes.scatter(batch);
    }
    #[inline(always)]
    fn step(lanes: &mut Dryden<Lanes>, t: f64, state: &State<Lanes>) -> Environment<Lanes> {
        lanes.at(t, &state.velocity)
    }
}

impl Disturbance for Dryden {
    fn environment(&mut self, t: f64, state: &State) -> Environment {
        self.at(t, &state.velocity)
    }
    fn lanes<'a>(
        batch: &'a mut [Self; LANE_COUNT],
    ) -> Result<Box<dyn LaneDisturbance + 'a>, &'a mut [Self; LANE_COUNT]> {
        in_lanes(batch)
    }
}
