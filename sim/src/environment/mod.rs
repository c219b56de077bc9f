//! What the air and the outside world do to the vehicle: wind and external force, sampled once
//! per physics step by a [`Disturbance`].

use nalgebra::{Scalar, Vector3};

use crate::lanes::{Gather, Lanes, Real, LANE_COUNT};
use crate::state::State;

mod dryden;
mod paper_force;

pub use dryden::{Dryden, DrydenScales};
pub use paper_force::{PaperForce, PaperForceProfile};

/// The environment during one physics step (held constant over the step).
/// `T` is `f64` for one flight or [`Lanes`] for a batch.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Environment<T: Scalar = f64> {
    /// Wind velocity in the world frame, m/s; acts through the vehicle's drag model.
    pub wind: Vector3<T>,
    /// External force on the centre of mass in the world frame, N (the paper's wind force).
    pub external_force: Vector3<T>,
}

impl Gather for Environment<Lanes> {
    type Single = Environment;
    #[inline]
    fn gather(items: &[Environment; LANE_COUNT]) -> Self {
        Environment {
            wind: Vector3::gather(&std::array::from_fn(|i| items[i].wind)),
            external_force: Vector3::gather(&std::array::from_fn(|i| items[i].external_force)),
        }
    }
    #[inline]
    fn lane(&self, i: usize) -> Environment {
        Environment {
            wind: self.wind.lane(i),
            external_force: self.external_force.lane(i),
        }
    }
}

impl Environment {
    /// Still air, no external force.
    #[inline]
    pub fn calm() -> Self {
        Environment::default()
    }
}

/// A source of wind and external force, sampled once per physics step at time `t` (s, non-
/// decreasing within a flight) with the current true state. Random ones are seeded, so the
/// same seed gives the same sequence bit for bit.
pub trait Disturbance {
    /// The environment for the step starting at `t`.
    fn environment(&mut self, t: f64, state: &State) -> Environment;

    /// [`Disturbance::environment`], calling `state` only if the disturbance reads the state:
    /// a batch of flights keeps its states in lanes, and taking one out costs. Disturbances that
    /// ignore the state override this to skip the call.
    fn environment_lazy(&mut self, t: f64, state: &dyn Fn() -> State) -> Environment {
        self.environment(t, &state())
    }

    /// The environment, if it never changes (depends on neither time nor state, and calling
    /// [`Disturbance::environment`] changes nothing): a batch then gathers it into lanes once.
    fn steady(&self) -> Option<Environment> {
        None
    }

    /// Eight of these (a batch's flights) stepped together in SIMD lanes, when this kind of
    /// disturbance can be: the batch then asks the lane form once a step instead of each flight
    /// in turn, and the lanes' states are written back into `batch` when it is dropped. Lane
    /// `i` must give exactly what `batch[i]` would. The default, and a batch that cannot (for
    /// example flights at different points of their streams), hands `batch` back.
    #[allow(clippy::type_complexity)]
    fn lanes<'a>(
        batch: &'a mut [Self; LANE_COUNT],
    ) -> Result<Box<dyn LaneDisturbance + 'a>, &'a mut [Self; LANE_COUNT]>
    where
        Self: Sized,
    {
        Err(batch)
    }
}

/// Eight flights' disturbances in lanes ([`Disturbance::lanes`]).
pub trait LaneDisturbance {
    /// Every lane's environment for the step starting at `t`.
    fn environment(&mut self, t: f64, state: &State<Lanes>) -> Environment<Lanes>;
}

/// A disturbance whose eight instances step together as one value in lanes (the paper force,
/// Dryden): the parts [`in_lanes`] builds a [`Disturbance::lanes`] from.
pub(crate) trait InLanes: Sized {
    /// Eight of them in lanes.
    type Lanes;
    /// Where this one stands in time and in its random stream: eight share lanes only at the
    /// same point, or the lanes would draw other samples than the flights would.
    fn stream_point(&self) -> (Option<f64>, u64);
    /// The eight in lanes, instance `i` in lane `i`.
    fn gather(batch: &[Self; LANE_COUNT]) -> Self::Lanes;
    /// Writes lane `i`'s state back into `batch[i]`.
    fn scatter(lanes: &Self::Lanes, batch: &mut [Self; LANE_COUNT]);
    /// Every lane's environment for the step starting at `t` (`#[inline(always)]`, so that it
    /// is compiled for the selected lane level).
    fn step(lanes: &mut Self::Lanes, t: f64, state: &State<Lanes>) -> Environment<Lanes>;
}

/// Eight disturbances stepped in lanes, written back when the batch ends.
struct Batched<'a, D: InLanes> {
    lanes: D::Lanes,
    batch: &'a mut [D; LANE_COUNT],
}

impl<D: InLanes> LaneDisturbance for Batched<'_, D> {
    fn environment(&mut self, t: f64, state: &State<Lanes>) -> Environment<Lanes> {
        let lanes = &mut self.lanes;
        Lanes::out_of_line(
            #[inline(always)]
            || D::step(lanes, t, state),
        )
    }
}

impl<D: InLanes> Drop for Batched<'_, D> {
    fn drop(&mut self) {
        D::scatter(&self.lanes, self.batch);
    }
}

/// [`Disturbance::lanes`] for an [`InLanes`] kind: its lane form when all eight stand at the
/// same point of their streams, otherwise `batch` back.
#[allow(clippy::type_complexity)]
pub(crate) fn in_lanes<'a, D>(
    batch: &'a mut [D; LANE_COUNT],
) -> Result<Box<dyn LaneDisturbance + 'a>, &'a mut [D; LANE_COUNT]>
where
    D: InLanes + 'a,
    D::Lanes: 'a,
{
    let first = batch[0].stream_point();
    if batch.iter().any(|d| d.stream_point() != first) {
        return Err(batch);
    }
    Ok(Box::new(Batched {
        lanes: D::gather(batch),
        batch,
    }))
}

impl<D: Disturbance + ?Sized> Disturbance for Box<D> {
    fn environment(&mut self, t: f64, state: &State) -> Environment {
        (**self).environment(t, state)
    }
    fn environment_lazy(&mut self, t: f64, state: &dyn Fn() -> State) -> Environment {
        (**self).environment_lazy(t, state)
    }
    fn steady(&self) -> Option<Environment> {
        (**self).steady()
    }
}

/// Still air.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoWind;

impl Disturbance for NoWind {
    fn environment(&mut self, _t: f64, _state: &State) -> Environment {
        Environment::calm()
    }
    #[inline]
    fn environment_lazy(&mut self, _t: f64, _state: &dyn Fn() -> State) -> Environment {
        Environment::calm()
    }
    fn steady(&self) -> Option<Environment> {
        Some(Environment::calm())
    }
}

/// A steady wind, m/s in the world frame, acting through drag.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ConstantWind {
    /// Wind velocity, world frame, m/s.
    pub wind: Vector3<f64>,
}

impl Disturbance for ConstantWind {
    fn environment(&mut self, _t: f64, _state: &State) -> Environment {
        Environment {
            wind: self.wind,
            external_force: Vector3::zeros(),
        }
    }
    #[inline]
    fn environment_lazy(&mut self, _t: f64, _state: &dyn Fn() -> State) -> Environment {
        Environment {
            wind: self.wind,
            external_force: Vector3::zeros(),
        }
    }
    fn steady(&self) -> Option<Environment> {
        Some(Environment {
            wind: self.wind,
            external_force: Vector3::zeros(),
        })
    }
}

/// A steady external force, N in the world frame (no wind).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ConstantForce {
    /// Force, world frame, N.
    pub force: Vector3<f64>,
}

impl Disturbance for ConstantForce {
    fn environment(&mut self, _t: f64, _state: &State) -> Environment {
        Environment {
            wind: Vector3::zeros(),
            external_force: self.force,
        }
    }
    #[inline]
    fn environment_lazy(&mut self, _t: f64, _state: &dyn Fn() -> State) -> Environment {
        Environment {
            wind: Vector3::zeros(),
            external_force: self.force,
        }
    }
    fn steady(&self) -> Option<Environment> {
        Some(Environment {
            wind: Vector3::zeros(),
            external_force: self.force,
        })
    }
}
