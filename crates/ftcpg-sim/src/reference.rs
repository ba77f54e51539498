//! Reference scenarios shared by the golden tests, the benchmarks and the wasm check.

use ftcpg_robot::{JointHealth, JointId, NUM_JOINTS, RobotSpec};

use crate::config::{SimConfig, TerrainKind};
use crate::simulation::Simulation;

/// The open-loop sinusoidal trot of the MuJoCo benchmark (`bench/mujoco/bench2.py`):
/// 2 Hz, FL+HR in phase, thigh ± 0.15 rad, calf lifted by up to 0.3 rad during swing.
pub fn reference_trot(t: f32) -> [f32; NUM_JOINTS] {
    let mut q = [
        0.0, 0.8, -1.5, 0.0, 0.8, -1.5, 0.0, 1.0, -1.5, 0.0, 1.0, -1.5,
    ];
    let w = core::f32::consts::TAU * 2.0;
    for leg in 0..4 {
        let phase = if leg == 0 || leg == 3 {
            0.0
        } else {
            core::f32::consts::PI
        };
        let s = libm::sinf(w * t + phase);
        q[3 * leg + 1] += 0.15 * s;
        q[3 * leg + 2] -= 0.3 * s.max(0.0);
    }
    q
}

/// The pinned determinism scenario: rough terrain (seed 7), the reference trot, the FL calf
/// locking at 2 s and the HR thigh losing power at 3 s; returns the state digest after `steps`.
pub fn determinism_digest(steps: u64) -> u64 {
    let config = SimConfig {
        terrain: TerrainKind::PAPER_ROUGH,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(RobotSpec::go1(), config, 7).expect("default config is valid");
    let (lock, power) = (
        JointId::from_index(2).expect("FL_calf"),
        JointId::from_index(10).expect("HR_thigh"),
    );
    for k in 0..steps {
        let t = k as f32 * config.dt;
        if k == 400 {
            sim.set_joint_health(lock, JointHealth::Locked);
        }
        if k == 600 {
            sim.set_joint_health(power, JointHealth::PowerLoss);
        }
        sim.step(&reference_trot(t));
    }
    sim.digest()
}

/// Number of steps of the pinned scenario (5 s).
pub const DETERMINISM_STEPS: u64 = 1000;

/// The digest [`determinism_digest`] gives after [`DETERMINISM_STEPS`], natively and in wasm.
/// A change to the model, terrain, solver settings or rapier version changes it: re-pin it on
/// purpose.
pub const DETERMINISM_DIGEST: u64 = 0x36ab_8f1c_c47c_f2dd;
