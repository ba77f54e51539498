//! Helpers shared by the simulation's integration tests.

use ftcpg_cpg::{CpgParams, Modulation, OpenLoopGait};
use ftcpg_robot::RobotSpec;
use ftcpg_sim::{SimConfig, Simulation, TerrainKind};

pub const DT: f32 = 0.005;

pub fn sim(terrain: TerrainKind, seed: u64) -> Simulation {
    Simulation::new(
        RobotSpec::go1(),
        SimConfig {
            terrain,
            ..SimConfig::default()
        },
        seed,
    )
    .unwrap()
}

/// The open-loop CPG trot that `ftcpg walk` uses by default.
pub fn trot() -> OpenLoopGait {
    OpenLoopGait::new(
        CpgParams::default(),
        Modulation::uniform(1.85, 1.5, 2.0),
        &RobotSpec::go1(),
    )
    .unwrap()
}

pub fn stand(sim: &mut Simulation, steps: usize) {
    let pose = sim.spec().standing_pose;
    for _ in 0..steps {
        sim.step(&pose);
    }
}
