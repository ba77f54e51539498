//! Tests of `LocomotionEnv`: leg-state draws, action kinds, sudden-fault onsets and removed outputs.

use super::*;
use crate::layout::{HEALTHY_OBS_DIM, JOINT_PD_OBS_DIM};

#[test]
fn weighted_draws_follow_the_weights() {
    let mut w = [0.0; LegState::COUNT];
    w[3] = 1.0;
    w[26] = 3.0;
    let mut rng = SplitMix64::new(7);
    let mut counts = [0u32; LegState::COUNT];
    for _ in 0..8000 {
        counts[weighted_index(&w, rng.next_f32())] += 1;
    }
    assert_eq!(counts.iter().sum::<u32>(), counts[3] + counts[26]);
    let share = counts[26] as f32 / 8000.0;
    assert!((share - 0.75).abs() < 0.02, "{share}");
    assert_eq!(weighted_index(&w, 0.999_999_9), 26);
}

#[test]
fn a_curriculum_sets_the_leg_states_of_new_episodes() {
    let config = EnvConfig {
        faults: FaultSampling::Leg(Leg::HindRight),
        ..EnvConfig::default()
    };
    let mut env = LocomotionEnv::new(config, 3).unwrap();
    let mut only = [0.0; LegState::COUNT];
    only[17] = 1.0;
    env.set_leg_state_weights(Some(&only));
    for _ in 0..5 {
        env.reset();
        assert_eq!(env.leg_state().index(), 17);
    }
    // Weights that cannot be normalised are refused: back to 1:1:1.
    env.set_leg_state_weights(Some(&[0.0; LegState::COUNT]));
    let seen: std::collections::HashSet<usize> = (0..60)
        .map(|_| {
            env.reset();
            env.leg_state().index()
        })
        .collect();
    assert!(seen.len() > 10, "{seen:?}");
}

#[test]
fn joint_target_actions_drive_the_joints_and_the_cpg_stands_still() {
    let config = EnvConfig {
        action: ActionSpace::LEGGED_GYM,
        ..EnvConfig::default()
    };
    let mut env = LocomotionEnv::new(config, 3).unwrap();
    let oscillators = *env.oscillators();
    let mut a = [0.0; HEALTHY_ACTION_DIM];
    a[2] = -2.0; // FL calf: bent 0.5 rad further than standing
    for _ in 0..25 {
        env.step(&a, None);
    }
    assert_eq!(env.oscillators(), &oscillators);
    let s = env.sim().sensors();
    let stand = env.spec.standing_pose[2];
    // The PD holds the loaded calf a little short of its target.
    assert!(s.q[2] < stand - 0.3, "{} vs {stand}", s.q[2]);
    let o = env.joint_pd_observation().unwrap();
    assert_eq!(o[crate::layout::LAST_ACTION], a);
    let mut row = [0.0; JOINT_PD_OBS_DIM];
    env.write_phase_one_observation(&mut row);
    assert_eq!(row, o);
    assert_eq!(env.config().phase_one_obs_dim(), JOINT_PD_OBS_DIM);
    env.reset();
    assert_eq!(
        env.joint_pd_observation().unwrap()[crate::layout::LAST_ACTION],
        [0.0; 12]
    );
}

#[test]
fn joint_targets_are_for_healthy_training_only() {
    let config = EnvConfig {
        action: ActionSpace::LEGGED_GYM,
        faults: FaultSampling::Leg(Leg::FrontLeft),
        ..EnvConfig::default()
    };
    let e = LocomotionEnv::new(config, 3).unwrap_err().to_string();
    assert!(e.contains("action") && e.contains("phase 1"), "{e}");
    let cpg = LocomotionEnv::new(EnvConfig::default(), 3).unwrap();
    assert_eq!(cpg.joint_pd_observation(), None);
    assert_eq!(cpg.config().phase_one_obs_dim(), HEALTHY_OBS_DIM);
}

fn residual(env: &LocomotionEnv) -> f32 {
    let plan = env.actuator().plan();
    plan.fault
        .as_ref()
        .unwrap()
        .residual
        .iter()
        .map(|r| r.abs())
        .sum()
}

/// An HR env whose every episode draws (2, 2, 2) and gets it suddenly at 0.1 s (step 5),
/// seen `detection_delay_steps` later.
fn hr_struck_at_step_5(detection_delay_steps: [u32; 2]) -> LocomotionEnv {
    let config = EnvConfig {
        faults: FaultSampling::Leg(Leg::HindRight),
        sudden_faults: Some(crate::SuddenFaults {
            share: 1.0,
            onset_seconds: [0.1, 0.1],
            detection_delay_steps,
            ..crate::SuddenFaults::default()
        }),
        ..EnvConfig::default()
    };
    config.validate().unwrap();
    let mut env = LocomotionEnv::new(config, 3).unwrap();
    let mut only = [0.0; LegState::COUNT];
    only[26] = 1.0;
    env.set_leg_state_weights(Some(&only));
    env.reset();
    env
}

#[test]
fn a_sudden_fault_strikes_at_its_step_and_masks_the_fault_policy_until_then() {
    let mut env = hr_struck_at_step_5([0, 0]);
    let pending = env.pending_fault().unwrap();
    assert_eq!((pending.at_step, pending.leg), (5, Leg::HindRight));
    assert_eq!(env.leg_state(), LegState::HEALTHY);
    assert_eq!(env.episode_leg_state().index(), 26);
    assert_eq!(env.fault_leg(), Some(Leg::HindRight));
    let (healthy, fault) = ([0.0; HEALTHY_ACTION_DIM], [1.0; FAULT_ACTION_DIM]);
    for _ in 0..5 {
        env.step(&healthy, Some(&fault));
        assert_eq!(env.leg_state(), LegState::HEALTHY);
        assert_eq!(residual(&env), 0.0);
    }
    // The sixth step strikes; its a^f was chosen on a healthy leg, so it is still masked.
    env.step(&healthy, Some(&fault));
    assert_eq!(env.leg_state().index(), 26);
    assert_eq!((env.pending_fault(), residual(&env)), (None, 0.0));
    env.step(&healthy, Some(&fault));
    assert!(residual(&env) > 0.0);
    // Setting a leg by hand drops a pending fault.
    env.reset();
    assert!(env.pending_fault().is_some());
    env.set_leg_state(Leg::HindRight, LegState::HEALTHY);
    assert_eq!(env.pending_fault(), None);
}

#[test]
fn a_detection_delay_keeps_the_struck_fault_unseen_and_masked_for_its_steps() {
    let mut env = hr_struck_at_step_5([3, 3]);
    assert_eq!(env.pending_fault().map(|p| p.delay_steps), Some(3));
    let z = |env: &LocomotionEnv| env.fault_observation()[crate::layout::LEG_STATE].to_vec();
    let z_any =
        |env: &LocomotionEnv| env.any_leg_fault_observation()[crate::layout::ROBOT_STATE].to_vec();
    let (healthy_z, healthy_z_any) = (z(&env), z_any(&env));
    let (healthy, fault) = ([0.0; HEALTHY_ACTION_DIM], [1.0; FAULT_ACTION_DIM]);
    // Five healthy steps and the striking sixth; the three s^f after it still read healthy,
    // and the a^f chosen on them stay masked.
    for step in 0..9 {
        env.step(&healthy, Some(&fault));
        assert_eq!(env.leg_state().index() == 26, step >= 5, "step {step}");
        assert_eq!(residual(&env), 0.0, "step {step}: a^f masked");
        let unseen = (z(&env) == healthy_z, z_any(&env) == healthy_z_any);
        assert_eq!(unseen, (step < 8, step < 8), "step {step}");
    }
    env.step(&healthy, Some(&fault));
    assert!(
        residual(&env) > 0.0,
        "the a^f chosen on the first s^f that shows it acts"
    );
}

#[test]
fn the_onsets_segment_walks_towards_the_faulty_side_or_away() {
    let cases = [
        (Leg::FrontLeft, 1.0, 0.0, 1.0),
        (Leg::HindRight, 1.0, 0.0, -1.0),
        (Leg::FrontLeft, 0.0, 1.0, -1.0),
        (Leg::HindRight, 0.0, 1.0, 1.0),
    ];
    for (leg, toward, away, side) in cases {
        let mut config = EnvConfig {
            faults: FaultSampling::Leg(leg),
            sudden_faults: Some(crate::SuddenFaults {
                share: 1.0,
                onset_seconds: [1.5, 1.5],
                toward_faulty_side: toward,
                away_from_faulty_side: away,
                ..crate::SuddenFaults::default()
            }),
            ..EnvConfig::default()
        };
        config.commands.resample_seconds = 1.0;
        config.commands.zero_probability = 0.0;
        let mut env = LocomotionEnv::new(config, 11).unwrap();
        let mut only = [0.0; LegState::COUNT];
        only[26] = 1.0;
        env.set_leg_state_weights(Some(&only));
        env.reset();
        assert_eq!(env.pending_fault().unwrap().at_step, 75);
        let (healthy, fault) = ([0.0; HEALTHY_ACTION_DIM], [0.0; FAULT_ACTION_DIM]);
        let mut commands = Vec::new();
        for _ in 0..100 {
            commands.push(env.command());
            env.step(&healthy, Some(&fault));
        }
        commands.push(env.command());
        // Segment 0 (steps 0..50) is an ordinary draw, segment 1 holds the onset.
        assert_ne!(commands[0].vx, 0.0, "{leg:?}");
        let onset = commands[50];
        assert_eq!((onset.vx, onset.wz), (0.0, 0.0), "{leg:?}");
        assert_eq!(onset.vy.signum(), side, "{leg:?}");
        assert!(commands[50..100].iter().all(|c| *c == onset));
        assert_ne!(commands[100], onset);
    }
}

#[test]
fn sudden_faults_need_phase_two() {
    let config = EnvConfig {
        sudden_faults: Some(crate::SuddenFaults::default()),
        ..EnvConfig::default()
    };
    let e = config.validate().unwrap_err().to_string();
    assert!(e.contains("sudden_faults") && e.contains("phase 2"), "{e}");
}

#[test]
fn removed_fault_outputs_act_on_nothing() {
    use crate::FaultOutputs;
    let config = |fault_outputs| EnvConfig {
        faults: FaultSampling::Leg(Leg::FrontLeft),
        fault_outputs,
        ..EnvConfig::default()
    };
    let healthy = [0.0; HEALTHY_ACTION_DIM];
    let mut fault = [0.7; FAULT_ACTION_DIM];
    let mut plain = LocomotionEnv::new(config(FaultOutputs::All), 4).unwrap();
    let mut ablated = LocomotionEnv::new(config(FaultOutputs::NoResidual), 4).unwrap();
    ablated.step(&healthy, Some(&fault));
    assert_eq!(residual(&ablated), 0.0);
    // The same as a^f with its Δq part zeroed by hand.
    fault[12..].fill(0.0);
    plain.step(&healthy, Some(&fault));
    assert_eq!(plain.actuator().plan(), ablated.actuator().plan());
    assert_eq!(plain.sim().digest(), ablated.sim().digest());
    let e = EnvConfig {
        fault_outputs: FaultOutputs::NoFaultCpg,
        ..EnvConfig::default()
    };
    let e = e.validate().unwrap_err().to_string();
    assert!(e.contains("fault_outputs") && e.contains("phase 2"), "{e}");
}
