//! What controllers see: measurements of the true state through a sensor model.
//!
//! - [`Perfect`]: the true state.
//! - [`PaperNoise`]: the paper's "x % sensor noise". The paper does not say what the percentage
//!   is of; we take it as a percentage of a stated full scale per channel, the way sensor data
//!   sheets quote noise: each channel gets independent zero-mean Gaussian noise with standard
//!   deviation (percent / 100) x full scale, fresh at every measurement. Default full scales
//!   ([`FullScale::default`]): 1 m for position, 1 m/s for velocity, 1 rad for attitude
//!   (applied as a random rotation vector), 1 rad/s for body rates; so 10 % is 10 cm, 10 cm/s,
//!   5.7 deg and 0.1 rad/s RMS. A percentage of each signal's own magnitude was rejected: for
//!   position it would depend on where the origin is, and it vanishes at rest.
//! - [`MotionCapture`]: a lab motion-capture system with an onboard estimator: Gaussian noise
//!   on position and attitude (the mocap markers) and independent Gaussian noise on velocity and
//!   body rates (what a filter fusing mocap and gyro delivers; finite differences of the noisy
//!   position at 1 kHz would amplify 1 mm to 1.4 m/s and no real pipeline does that).
//!
//! All noise is seeded: counter-based streams ([`crate::random`]), so a flight is
//! reproducible bit for bit, and eight flights' noisy sensors are measured in SIMD lanes at
//! once when a batch's sensors are all of one Gaussian kind ([`Sensor::lanes`]), each lane
//! bit-identical to its sensor measuring alone.

use nalgebra::{Quaternion, Scalar, UnitQuaternion, Vector3};

use crate::error::SimError;
use crate::lane_math::sin_cos;
use crate::lanes::{quat_mul, Gather, Lanes, Real, LANE_COUNT};
use crate::random::{self, Normals};
use crate::state::State;

/// A measurement of the state at time `t`. `T` is `f64` for one flight or [`Lanes`] for a
/// batch (all lanes are measured at the same time).
#[derive(Clone, Copy, Debug)]
pub struct Measurement<T: Scalar = f64> {
    /// Time of the measurement, s.
    pub t: f64,
    /// Measured position, world frame, m.
    pub position: Vector3<T>,
    /// Measured velocity, world frame, m/s.
    pub velocity: Vector3<T>,
    /// Measured attitude, body -> world.
    pub attitude: UnitQuaternion<T>,
    /// Measured body rates, body frame, rad/s.
    pub body_rates: Vector3<T>,
}

impl PartialEq for Measurement {
    fn eq(&self, other: &Measurement) -> bool {
        self.t == other.t
            && self.position == other.position
            && self.velocity == other.velocity
            && self.attitude == other.attitude
            && self.body_rates == other.body_rates
    }
}

impl Gather for Measurement<Lanes> {
    type Single = Measurement;
    #[inline]
    fn gather(items: &[Measurement; LANE_COUNT]) -> Self {
        Measurement {
            t: items[0].t,
            position: Vector3::gather(&std::array::from_fn(|i| items[i].position)),
            velocity: Vector3::gather(&std::array::from_fn(|i| items[i].velocity)),
            attitude: UnitQuaternion::gather(&std::array::from_fn(|i| items[i].attitude)),
            body_rates: Vector3::gather(&std::array::from_fn(|i| items[i].body_rates)),
        }
    }
    #[inline]
    fn lane(&self, i: usize) -> Measurement {
        Measurement {
            t: self.t,
            position: self.position.lane(i),
            velocity: self.velocity.lane(i),
            attitude: self.attitude.lane(i),
            body_rates: self.body_rates.lane(i),
        }
    }
}

impl Measurement {
    /// The exact state as a measurement.
    pub fn exact(t: f64, truth: &State) -> Self {
        Measurement {
            t,
            position: truth.position,
            velocity: truth.velocity,
            attitude: truth.attitude,
            body_rates: truth.body_rates,
        }
    }
}

/// A sensor model: turns the true state into what the controller sees.
pub trait Sensor {
    /// Measures `truth` at time `t`.
    fn measure(&mut self, t: f64, truth: &State) -> Measurement;

    /// True if every measurement is exactly the true state (a batch then skips taking the
    /// states out of their lanes; it asks once, before the flight). Default false.
    fn exact(&self) -> bool {
        false
    }

    /// Eight of these (a batch's flights) measuring together in SIMD lanes, when this kind of
    /// sensor can: see [`crate::Disturbance::lanes`], which this mirrors. The default hands
    /// `batch` back.
    #[allow(clippy::type_complexity)]
    fn lanes<'a>(
        batch: &'a mut [Self; LANE_COUNT],
    ) -> Result<Box<dyn LaneSensor + 'a>, &'a mut [Self; LANE_COUNT]>
    where
        Self: Sized,
    {
        Err(batch)
    }
}

/// Eight flights' sensors in lanes ([`Sensor::lanes`]).
pub trait LaneSensor {
    /// Every lane's measurement of `truth` at `t`.
    fn measure(&mut self, t: f64, truth: &State<Lanes>) -> Measurement<Lanes>;
}

impl<S: Sensor + ?Sized> Sensor for Box<S> {
    fn exact(&self) -> bool {
        (**self).exact()
    }
    fn measure(&mut self, t: f64, truth: &State) -> Measurement {
        (**self).measure(t, truth)
    }
}

/// A perfect sensor.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Perfect;

impl Sensor for Perfect {
    fn measure(&mut self, t: f64, truth: &State) -> Measurement {
        Measurement::exact(t, truth)
    }
    fn exact(&self) -> bool {
        true
    }
}

/// Standard deviations of a Gaussian sensor, one per channel (each applied per axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseSigmas {
    /// Position noise, m.
    pub position: f64,
    /// Velocity noise, m/s.
    pub velocity: f64,
    /// Attitude noise as a rotation-vector component about each body axis, rad.
    pub attitude: f64,
    /// Body rate noise, rad/s.
    pub body_rates: f64,
}

impl NoiseSigmas {
    fn validate(&self, what: &'static str) -> Result<(), SimError> {
        let all = [self.position, self.velocity, self.attitude, self.body_rates];
        if all.iter().all(|s| s.is_finite() && *s >= 0.0) {
            Ok(())
        } else {
            Err(SimError::setting(
                what,
                format!("{self:?}; every standard deviation must be finite and >= 0"),
            ))
        }
    }
}

/// The full scale each [`PaperNoise`] percentage refers to.
pub type FullScale = NoiseSigmas;

impl Default for NoiseSigmas {
    /// The paper-noise full scales: 1 m, 1 m/s, 1 rad, 1 rad/s.
    fn default() -> Self {
        NoiseSigmas {
            position: 1.0,
            velocity: 1.0,
            attitude: 1.0,
            body_rates: 1.0,
        }
    }
}

/// Independent Gaussian noise with the given sigmas on every channel; `T` is `f64` for one
/// sensor or [`Lanes`] for eight.
#[derive(Clone, Debug)]
pub(crate) struct GaussianNoise<T: Real = f64> {
    position: T,
    velocity: T,
    attitude: T,
    body_rates: T,
    normals: Normals<T>,
}

/// The unit quaternion of the rotation vector `v` (angle |v| about v / |v|), as nalgebra's
/// `UnitQuaternion::from_scaled_axis` but in straight-line arithmetic.
#[inline(always)]
fn rotation<T: Real>(v: Vector3<T>) -> UnitQuaternion<T> {
    let angle = v.norm_squared().simd_sqrt();
    let (sin, cos) = sin_cos(angle * T::all(0.5));
    // sin(angle / 2) / angle, which tends to 1/2 at 0 (where the quotient is 0 / 0).
    let k = T::all(0.5).select(angle.simd_eq(T::zero()), sin / angle);
    UnitQuaternion::new_unchecked(Quaternion::new(cos, v.x * k, v.y * k, v.z * k))
}

impl GaussianNoise {
    fn new(sigmas: NoiseSigmas, seed: u64) -> Self {
        GaussianNoise {
            position: sigmas.position,
            velocity: sigmas.velocity,
            attitude: sigmas.attitude,
            body_rates: sigmas.body_rates,
            normals: Normals::new(random::key(seed), 0),
        }
    }

    fn sigmas(&self) -> NoiseSigmas {
        NoiseSigmas {
            position: self.position,
            velocity: self.velocity,
            attitude: self.attitude,
            body_rates: self.body_rates,
        }
    }
}

impl<T: Real> GaussianNoise<T> {
    #[inline(always)]
    fn measure(&mut self, t: f64, truth: &State<T>) -> Measurement<T> {
        // Twelve samples, six pairs: position, velocity, attitude and rates, x y z each. Written
        // out, not a loop: LLVM vectorised a loop over the six pairs instead of over the lanes
        // and scattered the results (a quarter of the measurement's time).
        let normals = &mut self.normals;
        let ((p0, p1), (p2, v0)) = (normals.next_pair(), normals.next_pair());
        let ((v1, v2), (a0, a1)) = (normals.next_pair(), normals.next_pair());
        let ((a2, r0), (r1, r2)) = (normals.next_pair(), normals.next_pair());
        let n = [p0, p1, p2, v0, v1, v2, a0, a1, a2, r0, r1, r2];
        let vector = |at: usize, sigma: T| Vector3::new(n[at], n[at + 1], n[at + 2]) * sigma;
        // A small random rotation about body axes, applied on the body side.
        let tilt = rotation(vector(6, self.attitude));
        Measurement {
            t,
            position: truth.position + vector(0, self.position),
            velocity: truth.velocity + vector(3, self.velocity),
            attitude: UnitQuaternion::new_unchecked(quat_mul(truth.attitude.quaternion(), &tilt)),
            body_rates: truth.body_rates + vector(9, self.body_rates),
        }
    }
}

impl GaussianNoise<Lanes> {
    /// Eight sensors' noise in lanes; they must have measured equally often (as the sensors of
    /// one batch have).
    fn gather(noises: &[&mut GaussianNoise; LANE_COUNT]) -> Self {
        let lanes =
            |f: fn(&GaussianNoise) -> f64| Lanes::gather(&std::array::from_fn(|i| f(noises[i])));
        GaussianNoise {
            position: lanes(|g| g.position),
            velocity: lanes(|g| g.velocity),
            attitude: lanes(|g| g.attitude),
            body_rates: lanes(|g| g.body_rates),
            normals: Normals::new(
                std::array::from_fn(|i| *noises[i].normals.keys()),
                noises[0].normals.position(),
            ),
        }
    }
}

/// Eight flights' Gaussian sensors measuring in lanes; their streams' positions are written
/// back when the batch ends.
struct GaussianBatch<'a> {
    lanes: GaussianNoise<Lanes>,
    noises: [&'a mut GaussianNoise; LANE_COUNT],
}

impl LaneSensor for GaussianBatch<'_> {
    fn measure(&mut self, t: f64, truth: &State<Lanes>) -> Measurement<Lanes> {
        let lanes = &mut self.lanes;
        Lanes::out_of_line(
            #[inline(always)]
            || lanes.measure(t, truth),
        )
    }
}

impl Drop for GaussianBatch<'_> {
    fn drop(&mut self) {
        let position = self.lanes.normals.position();
        for noise in &mut self.noises {
            noise.normals = Normals::new(*noise.normals.keys(), position);
        }
    }
}

/// Whether the sensors are all at the same point of their streams (as a batch's are).
fn aligned<'a>(mut noises: impl Iterator<Item = &'a GaussianNoise>) -> bool {
    let first = noises.next().map(|g| g.normals.position());
    noises.all(|g| Some(g.normals.position()) == first)
}

/// The lane form of eight Gaussian sensors at the same point of their streams.
fn gaussian_batch<'a>(noises: [&'a mut GaussianNoise; LANE_COUNT]) -> Box<dyn LaneSensor + 'a> {
    Box::new(GaussianBatch {
        lanes: GaussianNoise::gather(&noises),
        noises,
    })
}

/// The paper's percentage sensor noise (see the module documentation for what it is a
/// percentage of).
#[derive(Clone, Debug)]
pub struct PaperNoise {
    percent: f64,
    noise: GaussianNoise,
}

impl PaperNoise {
    /// `percent` % of the default full scales ([`FullScale::default`]), seeded by `seed`.
    pub fn new(percent: f64, seed: u64) -> Result<Self, SimError> {
        PaperNoise::with_full_scale(percent, FullScale::default(), seed)
    }

    /// `percent` % of the given full scales.
    pub fn with_full_scale(
        percent: f64,
        full_scale: FullScale,
        seed: u64,
    ) -> Result<Self, SimError> {
        if !(percent.is_finite() && percent >= 0.0) {
            return Err(SimError::setting(
                "sensor noise percentage",
                format!("{percent} %; it must be finite and >= 0"),
            ));
        }
        full_scale.validate("sensor noise full scale")?;
        let k = percent / 100.0;
        let sigmas = NoiseSigmas {
            position: k * full_scale.position,
            velocity: k * full_scale.velocity,
            attitude: k * full_scale.attitude,
            body_rates: k * full_scale.body_rates,
        };
        Ok(PaperNoise {
            percent,
            noise: GaussianNoise::new(sigmas, seed),
        })
    }

    /// The percentage.
    pub fn percent(&self) -> f64 {
        self.percent
    }

    /// The resulting standard deviations.
    pub fn sigmas(&self) -> NoiseSigmas {
        self.noise.sigmas()
    }
}

impl Sensor for PaperNoise {
    fn measure(&mut self, t: f64, truth: &State) -> Measurement {
        self.noise.measure(t, truth)
    }
    fn lanes<'a>(
        batch: &'a mut [Self; LANE_COUNT],
    ) -> Result<Box<dyn LaneSensor + 'a>, &'a mut [Self; LANE_COUNT]> {
        if !aligned(batch.iter().map(|s| &s.noise)) {
            return Err(batch);
        }
        Ok(paper_noise_lanes(batch.each_mut()))
    }
}

impl PaperNoise {
    /// The position in its random stream: sensors measure in lanes only when all eight are at
    /// the same one ([`paper_noise_lanes`]).
    pub fn stream_position(&self) -> u64 {
        self.noise.normals.position()
    }
}

/// Eight paper-noise sensors measuring in lanes, for holders of them that are not an array of
/// `PaperNoise` (an enum of sensors). Every one must be at the same
/// [`PaperNoise::stream_position`], or the lanes draw other samples than the sensors would.
pub fn paper_noise_lanes<'a>(
    sensors: [&'a mut PaperNoise; LANE_COUNT],
) -> Box<dyn LaneSensor + 'a> {
    debug_assert!(aligned(sensors.iter().map(|s| &s.noise)));
    gaussian_batch(sensors.map(|s| &mut s.noise))
}

/// Motion-capture-like Gaussian noise (see the module documentation).
#[derive(Clone, Debug)]
pub struct MotionCapture {
    noise: GaussianNoise,
}

impl MotionCapture {
    /// Typical lab values: position 1 mm, attitude 0.25 deg, velocity 0.02 m/s (estimator
    /// output), body rates 0.01 rad/s (a MEMS gyro's noise over a few hundred Hz of bandwidth).
    pub const LAB: NoiseSigmas = NoiseSigmas {
        position: 1.0e-3,
        velocity: 0.02,
        attitude: 0.25 * std::f64::consts::PI / 180.0,
        body_rates: 0.01,
    };

    /// Motion capture with the given standard deviations, seeded by `seed`.
    pub fn new(sigmas: NoiseSigmas, seed: u64) -> Result<Self, SimError> {
        sigmas.validate("motion-capture noise")?;
        Ok(MotionCapture {
            noise: GaussianNoise::new(sigmas, seed),
        })
    }

    /// Motion capture with the [`MotionCapture::LAB`] standard deviations.
    pub fn lab(seed: u64) -> Self {
        MotionCapture {
            noise: GaussianNoise::new(MotionCapture::LAB, seed),
        }
    }

    /// The standard deviations in use.
    pub fn sigmas(&self) -> NoiseSigmas {
        self.noise.sigmas()
    }
}

impl Sensor for MotionCapture {
    fn measure(&mut self, t: f64, truth: &State) -> Measurement {
        self.noise.measure(t, truth)
    }
    fn lanes<'a>(
        batch: &'a mut [Self; LANE_COUNT],
    ) -> Result<Box<dyn LaneSensor + 'a>, &'a mut [Self; LANE_COUNT]> {
        if !aligned(batch.iter().map(|s| &s.noise)) {
            return Err(batch);
        }
        Ok(gaussian_batch(batch.each_mut().map(|s| &mut s.noise)))
    }
}
