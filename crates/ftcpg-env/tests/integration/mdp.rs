//! The MDP's contracts: layout, actions reaching the CPG, phase-2 fault sampling, auto-reset.

use ftcpg_env::layout::{self, ANY_LEG_FAULT_OBS_DIM, FAULT_OBS_DIM, HEALTHY_OBS_DIM};
use ftcpg_env::{EnvConfig, FaultSampling, LocomotionEnv, VecEnv, VelocityCommand};
use ftcpg_robot::{Leg, LegState};
use ftcpg_sim::TerrainKind;

fn flat() -> EnvConfig {
    let mut c = EnvConfig::default();
    c.sim.terrain = TerrainKind::Flat;
    c
}

/// a^h that asks the CPG for μ_x = 1.85, μ_y = 1.5, ω = 2 Hz on every leg.
fn forward_action(config: &EnvConfig) -> [f32; 12] {
    let to_unit = |v: f32, [lo, hi]: [f32; 2]| 2.0 * (v - lo) / (hi - lo) - 1.0;
    let mut a = [0.0; 12];
    for i in 0..4 {
        a[i] = to_unit(1.85, config.cpg.mu_range);
        a[4 + i] = to_unit(1.5, config.cpg.mu_range);
        a[8 + i] = to_unit(2.0, config.cpg.omega_range);
    }
    a
}

#[test]
fn observations_follow_the_documented_layout() {
    let env = LocomotionEnv::new(EnvConfig::default(), 1).unwrap();
    let o = env.healthy_observation();
    assert_eq!(o.len(), HEALTHY_OBS_DIM);
    let g = &o[layout::PROJECTED_GRAVITY];
    assert!((g[2] + 1.0).abs() < 0.05, "{g:?}");
    assert_eq!(&o[layout::COMMAND], &env.command().to_array());
    assert_eq!(&o[layout::CPG_STATE], &env.oscillators().observation());
    assert_eq!(&o[layout::JOINT_POSITIONS], &env.sim().sensors().q);
    let f = env.fault_observation();
    assert_eq!(f.len(), FAULT_OBS_DIM);
    assert_eq!(&f[..HEALTHY_OBS_DIM], &o[..]);
    assert_eq!(
        &f[layout::LEG_STATE],
        &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0]
    );
}

#[test]
fn a_forward_action_walks_forward_and_earns_tracking_reward() {
    let config = flat();
    let mut env = LocomotionEnv::new(config, 2).unwrap();
    env.set_command(VelocityCommand::new(0.4, 0.0, 0.0));
    let a = forward_action(&config);
    let x0 = env.sim().sensors().base_position[0];
    let mut tracking = 0.0;
    for _ in 0..250 {
        let out = env.step(&a, None);
        env.set_command(VelocityCommand::new(0.4, 0.0, 0.0));
        assert!(!out.terminated);
        tracking += out.terms.tracking_vx;
    }
    let dx = env.sim().sensors().base_position[0] - x0;
    assert!(dx > 0.5, "walked {dx} m in 5 s");
    assert!(tracking > 0.5 * 0.75 * 5.0, "tracking reward {tracking}");
    assert_eq!(&env.healthy_observation()[layout::LAST_ACTION], &a);
}

#[test]
fn phase_two_draws_every_leg_state_and_reports_it_in_z() {
    let mut config = flat();
    config.faults = FaultSampling::Leg(Leg::HindRight);
    let mut env = LocomotionEnv::new(config, 3).unwrap();
    let mut seen = [0u32; LegState::COUNT];
    for _ in 0..540 {
        env.reset();
        let state = env.sim().health().leg(Leg::HindRight);
        seen[state.index()] += 1;
        assert!(env.sim().health().leg(Leg::FrontLeft).is_healthy());
        let z = state.matrix().concat();
        assert_eq!(&env.fault_observation()[layout::LEG_STATE], &z[..]);
    }
    // 540 draws of 27 states: each expected 20 times.
    assert!(seen.iter().all(|n| (5..=40).contains(n)), "{seen:?}");
}

#[test]
fn a_fall_costs_the_termination_penalty_once_and_nothing_by_default() {
    let powerless = LegState::from_index(26).unwrap();
    let fall_with = |termination: f32| {
        let mut config = flat();
        config.rewards.termination = termination;
        let mut env = LocomotionEnv::new(config, 4).unwrap();
        for leg in Leg::ALL {
            env.set_leg_state(leg, powerless);
        }
        let a = forward_action(&config);
        let mut before = Vec::new();
        for _ in 0..500 {
            let out = env.step(&a, None);
            if out.terminated {
                return (before, out.terms.termination, out.reward);
            }
            before.push(out.terms.termination);
        }
        panic!("a robot with every joint powerless did not fall in 10 s");
    };
    let (before, penalty, reward) = fall_with(-5.0);
    assert!(before.iter().all(|t| *t == 0.0), "{before:?}");
    assert_eq!(penalty, -5.0);
    let (steps, penalty, reward_without) = fall_with(0.0);
    assert_eq!((steps.len(), penalty), (before.len(), 0.0));
    assert!(
        (reward - reward_without + 5.0).abs() < 1e-5,
        "{reward} {reward_without}"
    );
}

#[test]
fn vec_env_resets_finished_episodes() {
    let mut config = flat();
    config.episode_seconds = 0.2;
    let mut envs = VecEnv::new(config, 3, 4).unwrap();
    let actions = forward_action(&config).repeat(3);
    let mut finished = 0;
    for step in 1..=25 {
        let out = envs.step_healthy(&actions);
        assert_eq!(out.rewards.len(), 3);
        if step % 10 == 0 {
            assert!(out.truncated.iter().all(|t| *t));
            finished += out.finished.len();
        } else {
            assert!(out.finished.is_empty());
        }
    }
    assert_eq!(finished, 6);
    let mut obs = vec![0.0; 3 * HEALTHY_OBS_DIM];
    envs.healthy_observations(&mut obs);
    assert!(obs.iter().all(|v| v.is_finite()));
}

#[test]
fn the_same_seed_replays_the_same_episode() {
    let run = || {
        let mut env = LocomotionEnv::new(EnvConfig::default(), 9).unwrap();
        let a = forward_action(env.config());
        for _ in 0..50 {
            env.step(&a, None);
        }
        env.healthy_observation()
    };
    assert_eq!(run(), run());
}

#[test]
fn bad_settings_are_rejected_with_their_name() {
    let c = EnvConfig {
        decimation: 0,
        ..EnvConfig::default()
    };
    assert!(
        LocomotionEnv::new(c, 0)
            .unwrap_err()
            .to_string()
            .contains("decimation")
    );
    let mut c = EnvConfig::default();
    c.randomization.friction = [2.0, 1.0];
    assert!(
        LocomotionEnv::new(c, 0)
            .unwrap_err()
            .to_string()
            .contains("friction")
    );
}

#[test]
fn motor_strength_that_would_push_the_gains_past_the_simulations_limits_is_refused() {
    // Regression: kp = 400 is valid and so is a strength of 1.5, but their product is not,
    // and the first reset that drew it panicked instead of the config being refused.
    let mut c = EnvConfig::default();
    c.sim.kp = 400.0;
    c.randomization.motor_strength = [1.0, 1.5];
    let error = LocomotionEnv::new(c, 0).unwrap_err().to_string();
    assert!(error.contains("randomization.motor_strength"), "{error}");
    c.randomization.motor_strength = [1.0, 1.25];
    assert!(LocomotionEnv::new(c, 0).is_ok());
}

#[test]
fn reward_scales_that_would_make_the_reward_nan_are_refused_by_name() {
    // Regression: [env.rewards] was not checked, so tracking_sigma = 0 (a division by zero in
    // every tracking term) or a NaN scale trained on NaN rewards.
    let mut c = EnvConfig::default();
    c.rewards.tracking_sigma = 0.0;
    let error = LocomotionEnv::new(c, 0).unwrap_err().to_string();
    assert!(error.contains("rewards.tracking_sigma"), "{error}");
    let mut c = EnvConfig::default();
    c.rewards.tracking_sigma_yaw_rate = Some(-1.0);
    let error = LocomotionEnv::new(c, 0).unwrap_err().to_string();
    assert!(error.contains("rewards.tracking_sigma_yaw_rate"), "{error}");
    let mut c = EnvConfig::default();
    c.rewards.power = f32::NAN;
    let error = LocomotionEnv::new(c, 0).unwrap_err().to_string();
    assert!(error.contains("rewards.power"), "{error}");
}

#[test]
fn any_leg_sampling_draws_every_leg_and_reports_the_whole_robot_in_z() {
    let mut config = flat();
    config.faults = FaultSampling::AnyLeg;
    assert_eq!(config.faults.fault_obs_dim(), ANY_LEG_FAULT_OBS_DIM);
    let mut legs = [0u32; 4];
    let mut faulty = 0;
    for seed in 0..200 {
        let envs = VecEnv::new(config, 2, seed).unwrap();
        let mut out = vec![0.0; 2 * ANY_LEG_FAULT_OBS_DIM];
        envs.fault_observations(&mut out);
        for (env, row) in envs
            .envs()
            .iter()
            .zip(out.chunks_exact(ANY_LEG_FAULT_OBS_DIM))
        {
            let health = env.sim().health();
            let leg = env.fault_leg().expect("phase 2 always draws a leg");
            legs[leg.index()] += 1;
            // Only the drawn leg may fail, and s^f_any's Z is the whole robot's.
            for other in Leg::ALL.into_iter().filter(|l| *l != leg) {
                assert!(health.leg(other).is_healthy());
            }
            faulty += usize::from(!health.leg(leg).is_healthy());
            assert_eq!(&row[layout::ROBOT_STATE], health.matrix().as_flattened());
            assert_eq!(&row[..HEALTHY_OBS_DIM], &env.healthy_observation()[..]);
            assert_eq!(env.leg_state(), health.leg(leg));
        }
    }
    // 400 draws over 4 legs: 100 each expected; 26 of 27 leg states are faulty.
    assert!(legs.iter().all(|n| (60..=140).contains(n)), "{legs:?}");
    assert!(faulty > 350, "{faulty}");
}

#[test]
fn any_leg_weights_pick_the_leg_and_the_state_together() {
    let mut config = flat();
    config.faults = FaultSampling::AnyLeg;
    assert_eq!(config.faults.cases(), 108);
    let mut env = LocomotionEnv::new(config, 6).unwrap();
    let mut only = vec![0.0; 108];
    let case = config
        .faults
        .case(Some(Leg::HindLeft), LegState::from_index(17).unwrap())
        .unwrap();
    only[case] = 1.0;
    env.set_leg_state_weights(Some(&only));
    for _ in 0..5 {
        env.reset();
        assert_eq!(env.fault_leg(), Some(Leg::HindLeft));
        assert_eq!(env.leg_state().index(), 17);
    }
    assert_eq!(
        config.faults.case_leg_state(case),
        Some((Leg::HindLeft, LegState::from_index(17).unwrap()))
    );
    // Weights that cannot be normalised: back to uniform draws.
    env.set_leg_state_weights(Some(&[0.0; 108]));
    let legs: std::collections::HashSet<_> = (0..40)
        .map(|_| {
            env.reset();
            env.fault_leg()
        })
        .collect();
    assert_eq!(legs.len(), 4);
}
