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
//! a = exp(-dt / tau), and start from their stationary distribution.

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
    last_time: Option<f64>,
    rng: ChaCha8Rng,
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
        Ok(PaperForce {
            newtons,
            profile,
            heading0,
            gust,
            heading_wander,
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
        let heading = self.heading0 + self.heading_wander;
        Vector3::new(magnitude * heading.cos(), magnitude * heading.sin(), 0.0)
    }

    /// Advances the gust and heading processes by `dt` seconds (exact discrete update).
    pub fn advance(&mut self, dt: f64) {
        let p = self.profile;
        let a = (-dt / p.gust_time_constant).exp();
        self.gust = a * self.gust + p.gust_fraction * (1.0 - a * a).sqrt() * normal(&mut self.rng);
        let b = (-dt / p.heading_time_constant).exp();
        self.heading_wander = b * self.heading_wander
            + p.heading_sigma * (1.0 - b * b).sqrt() * normal(&mut self.rng);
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
