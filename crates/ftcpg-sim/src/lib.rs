//! The Go1 as a rapier multibody: PD loop, joint faults, contacts, terrain, sensors; no RL.
//!
//! [`Simulation`] owns one rapier world with one robot. Each [`Simulation::step`] applies the
//! PD law τ = Kp (q* − q) − Kd q̇, clipped to the torque limits, to every healthy joint and
//! advances physics by `dt` (5 ms). Joints can lock or lose power at any step
//! ([`Simulation::set_joint_health`]). Everything is deterministic: the same seed, targets and
//! faults give the same [`Simulation::digest`] natively and in wasm.

mod config;
mod contacts;
mod digest;
mod faults;
mod live;
mod live_physics;
mod model;
pub mod reference;
mod sensors;
mod simulation;
mod terrain;

pub use config::{SimConfig, SimConfigError, TerrainKind};
pub use digest::StateDigest;
pub use faults::{FaultEvent, FaultParseError, FaultSchedule, FaultTarget};
pub use live_physics::LivePhysics;
pub use sensors::Sensors;
pub use simulation::{LinkPose, Simulation};
pub use terrain::Terrain;

pub use ftcpg_robot as robot;
