//! A pinned FT-CPG scenario: the three networks, the CPG and the physics together, so that
//! `cargo xtask test` can check that wasm replays the controllers bit for bit, not only the
//! simulation.

use ftcpg_cpg::CpgParams;
use ftcpg_env::VelocityCommand;
use ftcpg_nn::Network;
use ftcpg_robot::{JointHealth, JointId, JointKind, Leg, RobotSpec};
use ftcpg_sim::{SimConfig, Simulation, TerrainKind};

use crate::{ControlError, Controller, FtCpg, FtCpgOptions, LegStateSource};

/// Policy steps of the scenario (3 s); the FL calf loses power after 1 s.
pub const FT_CPG_POLICY_STEPS: usize = 150;

/// The digest [`ft_cpg_digest`] gives with the shipped FL models (`models/healthy`,
/// `models/fault_FL`, `models/discriminator_FL`), natively and in wasm. Retraining one of them,
/// changing the network runtime or the simulation (its digest) changes it: re-pin it on purpose.
pub const FT_CPG_DIGEST: u64 = 0x2e20_8d7f_fd55_5bb7;

/// FT-CPG with its discriminator walks 3 s at 0.4 m/s on rough terrain, a fault mid-stride;
/// returns the simulation's state digest and the final leg-state estimate's index.
pub fn ft_cpg_digest(
    healthy: &[u8],
    fault: &[u8],
    discriminator: &[u8],
) -> Result<(u64, usize), ControlError> {
    let spec = RobotSpec::go1();
    let config = SimConfig {
        terrain: TerrainKind::PAPER_ROUGH,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(spec.clone(), config, 11).expect("default config is valid");
    let mut controller = FtCpg::new(
        Network::from_nnef(healthy)?,
        Network::from_nnef(fault)?,
        LegStateSource::Discriminator(Network::from_nnef(discriminator)?),
        Leg::FrontLeft,
        FtCpgOptions::default(),
        CpgParams::default(),
        &spec,
    )?;
    let calf = JointId::new(Leg::FrontLeft, JointKind::Calf);
    for k in 0..FT_CPG_POLICY_STEPS {
        if k == 50 {
            sim.set_joint_health(calf, JointHealth::PowerLoss);
        }
        controller.observe_faults(sim.health());
        controller.update(sim.sensors(), VelocityCommand::new(0.4, 0.0, 0.0))?;
        for _ in 0..4 {
            let targets = controller.joint_targets(config.dt);
            sim.step(&targets);
        }
    }
    Ok((sim.digest(), controller.estimate().0.index()))
}
