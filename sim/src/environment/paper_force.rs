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
//! fixed dt, so the coefficients are computed once per step length, not per step (`exp` and
//! `sqrt` were a third of the force's cost), and the force's direction is turned by each
//! step's small change of heading (a rotation by a short series, exact to rounding) rather
//! than recomputed with `sin` and `cos`; over 600 s of 1 ms steps the two agree within 1e-12 rad.

use std::f64::consts::PI;

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::{Disturbance, Environment};
use crate::error::SimError;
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

/// The paper's time-varying wind force, seeded.
#[derive(Clone, Debug)]
pub struct PaperForce {
    newtons: f64,
    profile: PaperForceProfile,
    heading0: f64,
    gust: f64,
    heading_wander: f64,
    /// cos and sin of the heading psi0 + wander.
    direction: (f64, f64),
    /// The update's coefficients for the last step length.
    coefficients: Option<StepCoefficients>,
    last_time: Option<f64>,
    rng: ChaCha8Rng,
}

/// The exact discrete updates' coefficients for one step length.
#[derive(Clone, Copy, Debug)]
struct StepCoefficients {
    dt: f64,
    gust_decay: f64,
    gust_kick: f64,
    heading_decay: f64,
    heading_kick: f64,
}

impl StepCoefficients {
    fn new(dt: f64, p: &PaperForceProfile) -> Self {
        let a = (-dt / p.gust_time_constant).exp();
        let b = (-dt / p.heading_time_constant).exp();
        StepCoefficients {
            dt,
            gust_decay: a,
            gust_kick: p.gust_fraction * (1.0 - a * a).sqrt(),
            heading_decay: b,
            heading_kick: p.heading_sigma * (1.0 - b * b).sqrt(),
        }
    }
}

/// `(cos psi, sin psi)` turned by `delta` rad.
fn turn((c, s): (f64, f64), delta: f64) -> (f64, f64) {
    let (sin, cos) = if delta.abs() < 1e-2 {
        // Taylor series to the eighth power: below 1e-2 rad the first term left out is under
        // 3e-21, far below an ulp of 1.
        let d2 = delta * delta;
        let cos = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
        let sin = delta * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
        (sin, cos)
    } else {
        delta.sin_cos()
    };
    let (c, s) = (c * cos - s * sin, s * cos + c * sin);
    // One Newton step back to unit length: rounding must not grow the force over a flight.
    let scale = 1.5 - 0.5 * (c * c + s * s);
    (c * scale, s * scale)
}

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
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let heading0 = rng.random_range(0.0..2.0 * PI);
        let gust = profile.gust_fraction * normal(&mut rng);
        let heading_wander = profile.heading_sigma * normal(&mut rng);
        let (sin, cos) = (heading0 + heading_wander).sin_cos();
        Ok(PaperForce {
            newtons,
            profile,
            heading0,
            gust,
            heading_wander,
            direction: (cos, sin),
            coefficients: None,
            last_time: None,
            rng,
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

    /// The force at time `t` with the current gust and heading state, world frame, N.
    pub fn force_at(&self, t: f64) -> Vector3<f64> {
        let onset = self.profile.onset;
        let ramp = if t >= onset {
            1.0
        } else if t <= 0.0 {
            0.0
        } else {
            0.5 * (1.0 - (PI * t / onset).cos())
        };
        let magnitude = self.newtons * ramp * (1.0 + self.gust).clamp(0.0, 2.0);
        let (cos, sin) = self.direction;
        Vector3::new(magnitude * cos, magnitude * sin, 0.0)
    }

    /// The current heading psi0 + wander, rad.
    pub fn heading(&self) -> f64 {
        self.heading0 + self.heading_wander
    }

    /// Advances the gust and heading processes by `dt` seconds (exact discrete update).
    pub fn advance(&mut self, dt: f64) {
        // Steps of one flight differ in their last bits (t - last); within 1e-9 they share
        // coefficients.
        let k = match self.coefficients {
            Some(k) if (dt - k.dt).abs() <= 1e-9 * k.dt => k,
            _ => {
                let k = StepCoefficients::new(dt, &self.profile);
                self.coefficients = Some(k);
                k
            }
        };
        self.gust = k.gust_decay * self.gust + k.gust_kick * normal(&mut self.rng);
        let wander = k.heading_decay * self.heading_wander + k.heading_kick * normal(&mut self.rng);
        self.direction = turn(self.direction, wander - self.heading_wander);
        self.heading_wander = wander;
    }
}

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

impl Disturbance for PaperForce {
    fn environment(&mut self, t: f64, _state: &State) -> Environment {
        self.at(t)
    }
    fn environment_lazy(&mut self, t: f64, _state: &dyn Fn() -> State) -> Environment {
        self.at(t)
    }
}

impl PaperForce {
    /// The force for the step starting at `t` (it does not depend on the state).
    fn at(&mut self, t: f64) -> Environment {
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
