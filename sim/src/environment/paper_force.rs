//! The paper's wind: a time-varying horizontal external force whose mean magnitude is the
//! table's newtons.
//!
//! The paper gives only the magnitude (10-100 N) and calls the wind "a time-varying force". We
//! choose, and document, this profile (all randomness seeded, so a run is reproducible):
//!
//! - direction: horizontal, heading psi(t) = psi0 + h(t), with psi0 uniform in [0, 2 pi) per run
//!   and h(t) a slow first-order Gauss-Markov wander (default RMS 10 deg, time constant 5 s);
//! - magnitude: F (1 + g(t)) with g(t) a first-order Gauss-Markov gust (default RMS 10 % of F,
//!   time constant 2 s), clamped to [0, 2 F]; the mean magnitude is F;
//! - onset: the force rises smoothly from 0 to full over `onset` seconds from t = 0 with a
//!   raised-cosine ramp (default 1 s), so the flight does not begin with a step.
//!
//! Both random processes use the exact discrete update x' = a x + sigma sqrt(1 - a^2) n,
//! a = exp(-dt / tau), and start from their stationary distribution. A flight steps at one
//! fixed dt, so the coefficients are computed once per step length, not per step, and the
//! force's direction is turned by each step's small change of heading rather than recomputed
//! from the heading; over 600 s of 1 ms steps the two agree within 3e-12 rad (1.4e-12 measured
//! on four seeds).
//!
//! The normal samples come from a counter-based stream ([`crate::random`]), and every step is
//! straight-line arithmetic generic over the scalar: eight flights' forces are computed in
//! SIMD lanes by one [`PaperForce<Lanes>`] (what `sim::mission::fly_batch` uses when all eight
//! disturbances are paper forces), each lane bit-identical to its flight's own [`PaperForce`].

use std::f64::consts::TAU;

use nalgebra::Vector3;

use super::{in_lanes, Disturbance, Environment, InLanes, LaneDisturbance};
use crate::error::SimError;
use crate::lane_math::{sin_cos, sin_cos_turns};
use crate::lanes::{Gather, Lanes, Real, LANE_COUNT};
use crate::random::{self, Normals};
use crate::state::State;

/// Shape of the paper force in time (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperForceProfile {
    /// Rise time of the raised-cosine onset from t = 0, s (default 1.0; 0 = a step at t = 0).
    pub onset: f64,
    /// RMS of the magnitude fluctuation as a fraction of the mean magnitude (default 0.1).
    pub gust_fraction: f64,
    /// Correlation time of the magnitude fluctuation, s (default 2.0).
    pub gust_time_constant: f64,
    /// RMS wander of the heading around its per-run value, rad (default 10 deg).
    pub heading_sigma: f64,
    /// Correlation time of the heading wander, s (default 5.0).
    pub heading_time_constant: f64,
}

impl Default for PaperForceProfile {
    fn default() -> Self {
        PaperForceProfile {
            onset: 1.0,
            gust_fraction: 0.1,
            gust_time_constant: 2.0,
            heading_sigma: 10f64.to_radians(),
            heading_time_constant: 5.0,
        }
    }
}

impl PaperForceProfile {
    /// A constant force in a fixed random direction, applied as a step at t = 0.
    pub fn steady() -> Self {
        PaperForceProfile {
            onset: 0.0,
            gust_fraction: 0.0,
            gust_time_constant: 1.0,
            heading_sigma: 0.0,
            heading_time_constant: 1.0,
        }
    }
}

/// The paper's time-varying wind force, seeded. `T` is `f64` for one flight or [`Lanes`] for
/// eight ([`PaperForce::gather`]).
#[derive(Clone, Debug)]
pub struct PaperForce<T: Real = f64> {
    newtons: T,
    /// The profile, lane by lane.
    onset: T,
    gust_fraction: T,
    gust_time_constant: T,
    heading_sigma: T,
    heading_time_constant: T,
    /// The largest onset of all lanes: past it every ramp is 1.
    latest_onset: f64,
    heading0: T,
    gust: T,
    heading_wander: T,
    /// cos and sin of the heading psi0 + wander.
    direction: (T, T),
    /// The update's coefficients for the last step length.
    coefficients: Option<StepCoefficients<T>>,
    last_time: Option<f64>,
    normals: Normals<T>,
}

/// The exact discrete updates' coefficients for one step length.
#[derive(Clone, Copy, Debug)]
struct StepCoefficients<T> {
    dt: f64,
    gust_decay: T,
    gust_kick: T,
    heading_decay: T,
    heading_kick: T,
}

/// Pair 0 of a force's stream is its heading psi0 (first value) and pair 1 the two processes'
/// starting values; steps draw from pair 2 on.
const FIRST_STEP_PAIR: u64 = 2;

impl PaperForce {
    /// A force of mean magnitude `newtons` (N, >= 0) with time profile `profile`, seeded by `seed`.
    pub fn new(newtons: f64, profile: PaperForceProfile, seed: u64) -> Result<Self, SimError> {
        let check = |what: &'static str, x: f64, positive: bool| {
            if x.is_finite() && (x > 0.0 || (!positive && x >= 0.0)) {
                Ok(())
            } else {
                let need = if positive { "> 0" } else { ">= 0" };
                Err(SimError::setting(
                    what,
                    format!("{x}; it must be finite and {need}"),
                ))
            }
        };
        check("paper force magnitude (N)", newtons, false)?;
        check("paper force onset (s)", profile.onset, false)?;
        check("paper force gust fraction", profile.gust_fraction, false)?;
        check(
            "paper force gust time constant (s)",
            profile.gust_time_constant,
            true,
        )?;
        check(
            "paper force heading sigma (rad)",
            profile.heading_sigma,
            false,
        )?;
        check(
            "paper force heading time constant (s)",
            profile.heading_time_constant,
            true,
        )?;
        let key = random::key(seed);
        let heading0 = TAU * random::uniform(key, 0);
        let (gust, wander): (f64, f64) = random::normal_pair(&key, 1);
        let gust = profile.gust_fraction * gust;
        let heading_wander = profile.heading_sigma * wander;
        let (sin, cos) = (heading0 + heading_wander).sin_cos();
        Ok(PaperForce {
            newtons,
            onset: profile.onset,
            gust_fraction: profile.gust_fraction,
            gust_time_constant: profile.gust_time_constant,
            heading_sigma: profile.heading_sigma,
            heading_time_constant: profile.heading_time_constant,
            latest_onset: profile.onset,
            heading0,
            gust,
            heading_wander,
            direction: (cos, sin),
            coefficients: None,
            last_time: None,
            normals: Normals::new(key, FIRST_STEP_PAIR),
        })
    }

    /// The per-run base heading psi0, rad from world +x towards +y.
    pub fn base_heading(&self) -> f64 {
        self.heading0
    }

    /// The mean magnitude, N.
    pub fn newtons(&self) -> f64 {
        self.newtons
    }

    /// The current heading psi0 + wander, rad.
    pub fn heading(&self) -> f64 {
        self.heading0 + self.heading_wander
    }
}

/// `(cos psi, sin psi)` turned by `delta` rad.
#[inline(always)]
fn turn<T: Real>((c, s): (T, T), delta: T) -> (T, T) {
    let (sin, cos) = sin_cos(delta);
    let (c, s) = (c * cos - s * sin, s * cos + c * sin);
    // One Newton step back to unit length: rounding must not grow the force over a flight.
    let scale = T::all(1.5) - T::all(0.5) * (c * c + s * s);
    (c * scale, s * scale)
}

impl<T: Real> PaperForce<T> {
    /// The force at time `t` with the current gust and heading state, world frame, N.
    #[inline(always)]
    pub fn force_at(&self, t: f64) -> Vector3<T> {
        let ramp = if t >= self.latest_onset {
            T::one()
        } else {
            // 0.5 (1 - cos(pi r)) with r = t / onset in [0, 1]; an onset of 0 is a step at 0.
            let r = (T::all(t) / self.onset)
                .simd_max(T::zero())
                .simd_min(T::one());
            let (_, cos) = sin_cos_turns(r * T::all(0.5));
            let ramp = T::all(0.5) * (T::one() - cos);
            let instant = self.onset.simd_eq(T::zero());
            T::all(if t >= 0.0 { 1.0 } else { 0.0 }).select(instant, ramp)
        };
        let gust = (T::one() + self.gust)
            .simd_max(T::zero())
            .simd_min(T::all(2.0));
        let magnitude = self.newtons * ramp * gust;
        let (cos, sin) = self.direction;
        Vector3::new(magnitude * cos, magnitude * sin, T::zero())
    }

    /// Advances the gust and heading processes by `dt` seconds (exact discrete update).
    #[inline(always)]
    pub fn advance(&mut self, dt: f64) {
        // Steps of one flight differ in their last bits (t - last); within 1e-9 they share
        // coefficients.
        let k = match self.coefficients {
            Some(k) if (dt - k.dt).abs() <= 1e-9 * k.dt => k,
            _ => {
                let k = self.coefficients_for(dt);
                self.coefficients = Some(k);
                k
            }
        };
        let (n_gust, n_heading) = self.normals.next_pair();
        self.gust = k.gust_decay * self.gust + k.gust_kick * n_gust;
        let wander = k.heading_decay * self.heading_wander + k.heading_kick * n_heading;
        self.direction = turn(self.direction, wander - self.heading_wander);
        self.heading_wander = wander;
    }

    #[cold]
    fn coefficients_for(&self, dt: f64) -> StepCoefficients<T> {
        let a = (T::all(-dt) / self.gust_time_constant).simd_exp();
        let b = (T::all(-dt) / self.heading_time_constant).simd_exp();
        StepCoefficients {
            dt,
            gust_decay: a,
            gust_kick: self.gust_fraction * (T::one() - a * a).simd_sqrt(),
            heading_decay: b,
            heading_kick: self.heading_sigma * (T::one() - b * b).simd_sqrt(),
        }
    }

    /// The force for the step starting at `t` (it does not depend on the state).
    #[inline(always)]
    fn at(&mut self, t: f64) -> Environment<T> {
        match self.last_time {
            Some(last) if t > last => {
                self.advance(t - last);
                self.last_time = Some(t);
            }
            Some(_) => {}
            None => self.last_time = Some(t),
        }
        Environment {
            wind: Vector3::zeros(),
            external_force: self.force_at(t),
        }
    }
}

impl PaperForce<Lanes> {
    /// Eight forces in lanes, force `i` in lane `i`. They must have been stepped alike (all
    /// new, or all through the same times), as the flights of one batch are.
    pub fn gather(forces: &[PaperForce; LANE_COUNT]) -> Self {
        let lanes =
            |f: fn(&PaperForce) -> f64| Lanes::gather(&std::array::from_fn(|i| f(&forces[i])));
        let first = &forces[0];
        PaperForce {
            newtons: lanes(|f| f.newtons),
            onset: lanes(|f| f.onset),
            gust_fraction: lanes(|f| f.gust_fraction),
            gust_time_constant: lanes(|f| f.gust_time_constant),
            heading_sigma: lanes(|f| f.heading_sigma),
            heading_time_constant: lanes(|f| f.heading_time_constant),
            latest_onset: forces.iter().map(|f| f.latest_onset).fold(0.0, f64::max),
            heading0: lanes(|f| f.heading0),
            gust: lanes(|f| f.gust),
            heading_wander: lanes(|f| f.heading_wander),
            direction: (lanes(|f| f.direction.0), lanes(|f| f.direction.1)),
            // Recomputed at the next step: the lanes' coefficients are each lane's own.
            coefficients: None,
            last_time: first.last_time,
            normals: Normals::new(
                std::array::from_fn(|i| *forces[i].normals.keys()),
                first.normals.position(),
            ),
        }
    }

    /// Writes lane `i`'s state back into `forces[i]`.
    pub fn scatter(&self, forces: &mut [PaperForce; LANE_COUNT]) {
        for (i, f) in forces.iter_mut().enumerate() {
            f.gust = self.gust.lane(i);
            f.heading_wander = self.heading_wander.lane(i);
            f.direction = (self.direction.0.lane(i), self.direction.1.lane(i));
            f.last_time = self.last_time;
            f.normals = Normals::new(*f.normals.keys(), self.normals.position());
            f.coefficients = None;
        }
    }
}

impl InLanes for PaperForce {
    type Lanes = PaperForce<Lanes>;
    fn stream_point(&self) -> (Option<f64>, u64) {
        (self.last_time, self.normals.position())
    }
    fn gather(batch: &[Self; LANE_COUNT]) -> PaperForce<Lanes> {
        PaperForce::gather(batch)
    }
    fn scatter(lanes: &PaperForce<Lanes>, batch: &mut [Self; LANE_COUNT]) {
        lanes.scatter(batch);
    }
    #[inline(always)]
    fn step(lanes: &mut PaperForce<Lanes>, t: f64, _state: &State<Lanes>) -> Environment<Lanes> {
        lanes.at(t)
    }
}

impl Disturbance for PaperForce {
    fn environment(&mut self, t: f64, _state: &State) -> Environment {
        self.at(t)
    }
    fn environment_lazy(&mut self, t: f64, _state: &dyn Fn() -> State) -> Environment {
        self.at(t)
    }
    fn lanes<'a>(
        batch: &'a mut [Self; LANE_COUNT],
    ) -> Result<Box<dyn LaneDisturbance + 'a>, &'a mut [Self; LANE_COUNT]> {
        in_lanes(batch)
    }
}
