//! Phase 2 with `[estimated_leg_state]`: the first robots see the discriminator's ẑ in s^f and
//! are masked as the controller masks them; the others see the true Z; the run keeps its own
//! copy of the discriminator and refuses a wrong one before writing anything.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use ftcpg_control::{DISCRIMINATOR_HISTORY, ObservationWindow};
use ftcpg_env::layout::{self, FAULT_ACTION_DIM, FAULT_OBS_DIM, HEALTHY_OBS_DIM};
use ftcpg_env::{EnvConfig, FaultSampling, VecEnv};
use ftcpg_nn::{MlpWeights, Network, write_nnef};
use ftcpg_robot::{JointHealth, Leg, LegState};
use ftcpg_train::config::TrainConfig;
use ftcpg_train::estimated::{DISCRIMINATOR_FILE, EstimatedLegStateConfig, LegStateEstimates};
use ftcpg_train::phase::FaultPhaseEnv;
use ftcpg_train::ppo::VecEnvironment;
use ftcpg_train::runner::Run;

fn network(inputs: usize, weight: f32, bias: Vec<f32>) -> Vec<u8> {
    write_nnef(&MlpWeights::single_layer(inputs, weight, bias)).unwrap()
}

/// A discriminator that always says `state`, whatever it reads.
fn saying(state: LegState) -> Network {
    let bias = state.0.iter().flat_map(|h| {
        let mut logits = [0.0; 3];
        logits[h.label()] = 5.0;
        logits
    });
    Network::from_nnef(&network(730, 0.0, bias.collect())).unwrap()
}

fn phase_two_env() -> EnvConfig {
    EnvConfig {
        faults: FaultSampling::Leg(Leg::HindRight),
        ..EnvConfig::default()
    }
}

fn healthy_policy() -> Network {
    Network::from_nnef(&network(73, 0.005, vec![0.1; 12])).unwrap()
}

#[test]
fn estimated_robots_see_z_hat_and_the_others_the_true_state() {
    let said = LegState([
        JointHealth::PowerLoss,
        JointHealth::Healthy,
        JointHealth::Locked,
    ]);
    let env = FaultPhaseEnv::new(
        VecEnv::new(phase_two_env(), 4, 7).unwrap(),
        healthy_policy(),
        None,
    )
    .with_estimates(saying(said), 2);
    let twin = VecEnv::new(phase_two_env(), 4, 7).unwrap();
    let (mut seen, mut truth) = (vec![0.0; 4 * FAULT_OBS_DIM], vec![0.0; 4 * FAULT_OBS_DIM]);
    env.observe(&mut seen);
    twin.fault_observations(&mut truth);
    for (i, (row, true_row)) in seen
        .chunks_exact(FAULT_OBS_DIM)
        .zip(truth.chunks_exact(FAULT_OBS_DIM))
        .enumerate()
    {
        let z = &row[layout::LEG_STATE];
        if i < 2 {
            assert_eq!(z, &said.matrix().concat()[..], "robot {i}");
            assert_eq!(
                row[..layout::LEG_STATE.start],
                true_row[..layout::LEG_STATE.start]
            );
        } else {
            assert_eq!(row, true_row, "robot {i}");
        }
    }
    assert_eq!(env.estimates(), &[said, said]);
}

#[test]
fn a_healthy_estimate_masks_the_fault_action_out() {
    let steps = |actions: &[f32]| {
        let mut env = FaultPhaseEnv::new(
            VecEnv::new(phase_two_env(), 3, 11).unwrap(),
            healthy_policy(),
            None,
        )
        .with_estimates(saying(LegState::HEALTHY), 3);
        (0..20)
            .map(|_| env.step(actions).rewards)
            .collect::<Vec<_>>()
    };
    let noisy: Vec<f32> = (0..3 * FAULT_ACTION_DIM)
        .map(|i| 0.4 * ((i % 7) as f32 - 3.0) / 3.0)
        .collect();
    assert_eq!(steps(&noisy), steps(&[0.0; 3 * FAULT_ACTION_DIM]));
}

#[test]
fn estimates_follow_the_controllers_window_and_restart_with_an_episode() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/discriminator_HR/policy.nnef.tar");
    let net = Network::from_nnef(&std::fs::read(path).unwrap()).unwrap();
    let obs = |k: usize| -> Vec<f32> {
        (0..2 * HEALTHY_OBS_DIM)
            .map(|i| 0.3 * (((i * 7 + k * 13) % 17) as f32 - 8.0) / 8.0)
            .collect()
    };
    let mut estimates = LegStateEstimates::new(net.clone(), 2, &obs(0));
    let mut windows = [ObservationWindow::default(), ObservationWindow::default()];
    let push = |windows: &mut [ObservationWindow; 2], o: &[f32]| {
        for (w, row) in windows.iter_mut().zip(o.chunks_exact(HEALTHY_OBS_DIM)) {
            w.push(row.try_into().unwrap());
        }
    };
    push(&mut windows, &obs(0));
    for k in 1..=DISCRIMINATOR_HISTORY + 3 {
        estimates.observe(&obs(k), |i| k == 12 && i == 1);
        if k == 12 {
            windows[1].clear();
        }
        push(&mut windows, &obs(k));
        for (w, z) in windows.iter().zip(estimates.estimates()) {
            assert_eq!(w.estimate(&net).unwrap().0, *z, "step {k}");
        }
    }
}

fn config(healthy: &Path, discriminator: Option<&Path>) -> TrainConfig {
    let estimated = discriminator
        .map(|d| {
            format!(
                "[estimated_leg_state]\ndiscriminator = \"{}\"\n",
                d.display()
            )
        })
        .unwrap_or_default();
    let mut c = TrainConfig::from_toml(&format!(
        "[run]\nname = \"est\"\nnum_envs = 4\niterations = 2\ncheckpoint_every = 1\nhealthy_model = \"{}\"\n[ppo]\nhidden = [16]\nsteps_per_env = 8\nepochs = 2\nminibatches = 2\n[env]\nfaults = {{ leg = \"HR\" }}\n{estimated}",
        healthy.display()
    ))
    .unwrap();
    c.env.episode_seconds = 0.1;
    c
}

#[test]
fn a_run_keeps_its_discriminator_and_refuses_a_wrong_one() {
    let root = std::env::temp_dir().join(format!("ftcpg-estimated-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let healthy = root.join("healthy.nnef.tar");
    std::fs::write(&healthy, network(73, 0.005, vec![0.1; 12])).unwrap();
    let wrong = root.join("wrong.nnef.tar");
    std::fs::write(&wrong, network(73, 0.0, vec![0.0; 9])).unwrap();
    let disc = root.join("disc.nnef.tar");
    std::fs::write(&disc, network(730, 0.001, vec![0.0; 9])).unwrap();
    let stop = AtomicBool::new(false);

    let err = Run::start(config(&healthy, Some(&wrong)), &root.join("refused")).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("discriminator") && text.contains("wrong.nnef.tar"),
        "{text}"
    );
    assert!(
        !root.join("refused").exists(),
        "a refused run writes nothing"
    );

    // Added to a run that started without it, on resume.
    let dir = root.join("run");
    Run::start(config(&healthy, None), &dir)
        .unwrap()
        .train(None, &stop, |_, _| {})
        .unwrap();
    let mut amended = config(&healthy, Some(&disc));
    amended.run.iterations = 3;
    let mut run = Run::resume_amended(&dir, &amended).unwrap();
    std::fs::remove_file(&disc).unwrap();
    run.train(None, &stop, |_, _| {}).unwrap();
    assert_eq!(run.ppo.iteration, 3);
    assert!(dir.join(DISCRIMINATOR_FILE).exists());
    // Resuming needs only the run's copy.
    let resumed = Run::resume(&dir).unwrap();
    assert_eq!(
        resumed.config.estimated_leg_state,
        Some(EstimatedLegStateConfig {
            discriminator: disc.display().to_string(),
            share: 0.5
        })
    );
    std::fs::remove_dir_all(&root).unwrap();
}
