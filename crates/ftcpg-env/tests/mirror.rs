//! The sagittal mirror agrees with the physics and with the CPG: a robot driven with the
//! mirrored targets moves as the mirror image, and mirrored oscillators step to mirrored feet.

use ftcpg_cpg::{CpgParams, Drive, Oscillators, foot_targets, joint_targets};
use ftcpg_env::layout::{self, FAULT_OBS_DIM, HEALTHY_OBS_DIM};
use ftcpg_env::mirror::{
    mirror_fault_action, mirror_fault_observation, mirror_healthy_action,
    mirror_healthy_observation, mirror_joints,
};
use ftcpg_env::{CpgActuator, VelocityCommand, healthy_modulation};
use ftcpg_robot::{Leg, RobotSpec};
use ftcpg_sim::reference::reference_trot;
use ftcpg_sim::{SimConfig, Simulation, SplitMix64};

fn close(a: &[f32], b: &[f32], tol: f32, what: &str) {
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol, "{what}[{i}]: {x} against {y}");
    }
}

#[test]
fn every_mirror_is_its_own_inverse() {
    let params = CpgParams::default();
    let mut rng = SplitMix64::new(4);
    let o: [f32; FAULT_OBS_DIM] = core::array::from_fn(|_| rng.range(-2.0, 2.0));
    let twice = mirror_fault_observation(&mirror_fault_observation(&o, &params), &params);
    close(&twice, &o, 1e-6, "s^f");
    let h: [f32; HEALTHY_OBS_DIM] = core::array::from_fn(|i| o[i]);
    let twice = mirror_healthy_observation(&mirror_healthy_observation(&h, &params), &params);
    close(&twice, &h, 1e-6, "s^h");
    let a: [f32; 24] = core::array::from_fn(|i| o[i]);
    assert_eq!(mirror_fault_action(&mirror_fault_action(&a)), a);
    let a: [f32; 12] = core::array::from_fn(|i| o[i]);
    assert_eq!(mirror_healthy_action(&mirror_healthy_action(&a)), a);
    // Z names the faulty leg's own joints and is left alone.
    let m = mirror_fault_observation(&o, &params);
    assert_eq!(m[layout::LEG_STATE], o[layout::LEG_STATE]);
}

#[test]
fn a_robot_driven_with_mirrored_targets_moves_as_the_mirror_image() {
    let spec = RobotSpec::go1();
    let mut a = Simulation::new(spec.clone(), SimConfig::default(), 1).unwrap();
    let mut b = Simulation::new(spec.clone(), SimConfig::default(), 1).unwrap();
    let params = CpgParams::default();
    let actuator = CpgActuator::new(params, &spec);
    let command = VelocityCommand::new(0.3, 0.2, 0.4);
    let mirrored = VelocityCommand::new(0.3, -0.2, -0.4);
    // Σ|mirrored A − B| and Σ|B| per quantity: contacts land a step apart now and then, which
    // shows as velocity spikes, so velocities are compared on the whole run.
    let rates = [layout::BASE_ANGULAR_VELOCITY, layout::JOINT_VELOCITIES];
    let mut error = [0.0f32; 2];
    let mut size = [0.0f32; 2];
    let mut contact_mismatches = 0;
    for step in 0..300 {
        // A trot with an asymmetric sideways lean, so every mirrored quantity moves.
        let mut q = reference_trot(step as f32 * 0.005);
        q[0] += 0.15;
        q[6] += 0.1;
        a.step(&q);
        b.step(&mirror_joints(&q));
        let oa = actuator.healthy_observation(a.sensors(), command);
        let ob = actuator.healthy_observation(b.sensors(), mirrored);
        let seen = mirror_healthy_observation(&oa, &params);
        for range in [
            layout::PROJECTED_GRAVITY,
            layout::COMMAND,
            layout::JOINT_POSITIONS,
        ] {
            close(
                &seen[range.clone()],
                &ob[range],
                5e-3,
                &format!("step {step}"),
            );
        }
        for (k, range) in rates.iter().enumerate() {
            for (x, y) in seen[range.clone()].iter().zip(&ob[range.clone()]) {
                error[k] += (x - y).abs();
                size[k] += y.abs();
            }
        }
        contact_mismatches += usize::from(seen[layout::FOOT_CONTACTS] != ob[layout::FOOT_CONTACTS]);
    }
    for k in 0..2 {
        assert!(
            error[k] < 0.05 * size[k],
            "{:?}: {} of {}",
            rates[k],
            error[k],
            size[k]
        );
    }
    assert!(contact_mismatches < 15, "{contact_mismatches} of 300 steps");
    let moved = a.sensors().base_angular_velocity;
    assert!(moved[0].abs() > 0.05 && moved[2].abs() > 0.01, "{moved:?}");
}

#[test]
fn mirrored_oscillators_step_alike() {
    let params = CpgParams::default();
    let mut rng = SplitMix64::new(8);
    let mut action: [f32; 12] = core::array::from_fn(|_| rng.range(-1.0, 1.0));
    // μ_y at the middle of its range: the coupling's amplitude r_x + r_y (eq. 3) is the one
    // term the mirror does not keep, since it reflects r_y.
    action[4..8].fill(0.0);
    let mut osc = Oscillators::at_gait(&params);
    // The mirror image: legs swapped, which for trot means each starts at the other's phase.
    let mut mirrored_osc =
        Oscillators::new(&params, Leg::ALL.map(|l| osc.theta[l.mirror().index()]));
    let drive = Drive::new(&params, &healthy_modulation(&params, &action), None);
    let mirrored_drive = Drive::new(
        &params,
        &healthy_modulation(&params, &mirror_healthy_action(&action)),
        None,
    );
    for _ in 0..200 {
        osc.step(&params, &drive, 0.005);
        mirrored_osc.step(&params, &mirrored_drive, 0.005);
    }
    close(
        &seen_cpg(&osc, &params),
        &mirrored_osc.observation(),
        1e-4,
        "CPG state",
    );
}

/// The CPG part of s^h, mirrored.
fn seen_cpg(osc: &Oscillators, params: &CpgParams) -> Vec<f32> {
    let mut state = [0.0; HEALTHY_OBS_DIM];
    state[layout::CPG_STATE].copy_from_slice(&osc.observation());
    mirror_healthy_observation(&state, params)[layout::CPG_STATE].to_vec()
}

#[test]
fn mirrored_oscillators_place_mirrored_feet() {
    let params = CpgParams::default();
    let spec = RobotSpec::go1();
    let legs = Leg::ALL.map(|l| spec.leg_geometry(l));
    let mut rng = SplitMix64::new(9);
    let [lo, hi] = params.mu_range;
    let mut osc = Oscillators::at_gait(&params);
    for i in 0..4 {
        osc.r_x[i] = rng.range(lo, hi);
        osc.r_y[i] = rng.range(lo, hi);
        osc.theta[i] = rng.range(0.0, core::f32::consts::TAU);
    }
    let o = seen_cpg(&osc, &params);
    let part = |k: usize| core::array::from_fn(|i| o[4 * k + i]);
    let mirrored_osc = Oscillators {
        r_x: part(0),
        r_x_dot: part(1),
        r_y: part(2),
        r_y_dot: part(3),
        theta: part(4),
        theta_dot: part(5),
    };
    let feet = foot_targets(&params, &osc);
    let mirrored_feet = foot_targets(&params, &mirrored_osc);
    for l in Leg::ALL {
        let [x, y, z] = feet[l.index()];
        close(
            &mirrored_feet[l.mirror().index()],
            &[x, -y, z],
            1e-5,
            "foot",
        );
    }
    let q = joint_targets(&feet, &legs, None);
    let mirrored_q = joint_targets(&mirrored_feet, &legs, None);
    close(&mirror_joints(&q), &mirrored_q, 1e-4, "joint targets");
}
