//! Quadrotor simulator flown by fuzzy controllers.
//!
//! Physics (this half of the crate): [`State`], [`Vehicle`] presets (rotorpy's Hummingbird and
//! Crazyflie, and the heavy `paper` vehicle), the pure [`derivative`] of rotorpy's multirotor
//! model, fixed-step [`rk4_step`] (and [`rk4_step_lanes`] for eight flights at once in SIMD lanes,
//! bit-identical per lane; a [`Stepper`] prepares a vehicle once for many steps), seeded [`environment`] disturbances (constant wind, Dryden
//! turbulence, the paper's wind force), [`sensor`] models, and open-loop [`replay()`] of rotor
//! commands for validation against rotorpy.
#![warn(missing_docs)]

pub mod control;
pub mod dynamics;
pub mod environment;
pub mod error;
pub mod experiment;
pub mod integrate;
pub mod lane_math;
pub mod lanes;
pub mod limits;
pub mod mission;
pub mod path;
pub mod plot;
pub mod random;
pub mod replay;
pub mod sensor;
pub mod state;
pub mod tune;
pub mod vehicle;
pub mod view;

pub use dynamics::{body_wrench, derivative, RotorCommand};
pub use environment::{Disturbance, Environment};
pub use error::SimError;
pub use integrate::{rk4_step, rk4_step_lanes, Stepper, DEFAULT_DT};
pub use replay::{read_command_csv, replay, write_trajectory_csv};
pub use sensor::{Measurement, Sensor};
pub use state::{State, StateDerivative};
pub use vehicle::{DragModel, Vehicle};
