//! Controllers: shape checks on models, and the open-loop CPG driving the simulation.

use ftcpg_control::{Controller, HealthyCpg, OpenLoopCpg};
use ftcpg_cpg::{CpgParams, Modulation};
use ftcpg_env::VelocityCommand;
use ftcpg_nn::{MlpWeights, Network, write_nnef};
use ftcpg_robot::RobotSpec;
use ftcpg_sim::{SimConfig, Simulation};

fn zero_network(inputs: usize, outputs: usize) -> Network {
    let weights = MlpWeights::single_layer(inputs, 0.0, vec![0.1; outputs]);
    Network::from_nnef(&write_nnef(&weights).unwrap()).unwrap()
}

fn run(controller: &mut dyn Controller, seconds: f32) -> Simulation {
    let mut sim = Simulation::new(RobotSpec::go1(), SimConfig::default(), 0).unwrap();
    for _ in 0..(seconds / 0.02) as usize {
        controller
            .update(sim.sensors(), VelocityCommand::new(0.5, 0.0, 0.0))
            .unwrap();
        for _ in 0..4 {
            let q = controller.joint_targets(0.005);
            sim.step(&q);
        }
    }
    sim
}

#[test]
fn a_model_of_the_wrong_shape_is_refused_with_both_shapes() {
    let err = HealthyCpg::new(
        zero_network(106, 24),
        CpgParams::default(),
        &RobotSpec::go1(),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("106 → 24") && err.contains("73 → 12"), "{err}");
}

#[test]
fn the_healthy_controller_runs_its_policy_through_the_cpg() {
    let mut c = HealthyCpg::new(
        zero_network(73, 12),
        CpgParams::default(),
        &RobotSpec::go1(),
    )
    .unwrap();
    let sim = run(&mut c, 1.0);
    assert!(sim.sensors().is_finite());
    // A constant action 0.1 → g(ω) = 0.55 · 4.5 Hz on every leg.
    let omega = c.actuator().plan().drive.omega;
    assert!(
        omega.iter().all(|w| (w - 0.55 * 4.5).abs() < 1e-5),
        "{omega:?}"
    );
    c.reset();
    assert_eq!(c.actuator().last_action(), &[0.0; 12]);
}

#[test]
fn the_open_loop_controller_walks_like_ftcpg_walk() {
    let mut c = OpenLoopCpg::new(
        CpgParams::default(),
        Modulation::uniform(1.85, 1.5, 2.0),
        &RobotSpec::go1(),
    )
    .unwrap();
    let sim = run(&mut c, 5.0);
    let s = sim.sensors();
    assert!(
        !s.fallen() && s.base_position[0] > 1.0,
        "{:?}",
        s.base_position
    );
}
