//! The discriminator end to end in seconds: data recorded with stand-in policies, windows that
//! pad at episode starts like the controller, an encoder that learns a separable task, runs that
//! resume from their checkpoint, and bad policies refused before anything is written.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use ftcpg_env::layout::HEALTHY_OBS_DIM;
use ftcpg_learn::nn::{Adam, Encoder, EncoderCache, EncoderShape};
use ftcpg_nn::{MlpWeights, write_nnef};
use ftcpg_rand::SplitMix64;
use ftcpg_robot::{Leg, LegState};
use ftcpg_train::discriminator::data::{Walkers, record};
use ftcpg_train::discriminator::recording::ON_POLICY_TRAIN_FILE;
use ftcpg_train::discriminator::report::cross_entropy;
use ftcpg_train::discriminator::{
    DISCRIMINATOR_CHECKPOINT_FILE, DiscriminatorConfig, DiscriminatorRun,
};
use ftcpg_train::runner::StopReason;

fn policy(inputs: usize, outputs: usize) -> Vec<u8> {
    write_nnef(&MlpWeights::single_layer(inputs, 0.005, vec![0.1; outputs])).unwrap()
}

fn config(healthy: &Path, fault: &Path) -> DiscriminatorConfig {
    let mut c = DiscriminatorConfig::smoke(Leg::HindRight, healthy, fault);
    c.discriminator.on_policy_after_epochs = 1;
    c.discriminator.on_policy_train_steps = 30;
    c.discriminator.on_policy_validation_steps = 30;
    c
}

/// Stand-in π^h and π^f (for s^f of `fault_inputs` values) driving FT-CPG.
fn stand_in_walkers(fault_inputs: usize) -> Walkers {
    Walkers::FtCpg {
        healthy: ftcpg_nn::Network::from_nnef(&policy(73, 12)).unwrap(),
        fault: ftcpg_nn::Network::from_nnef(&policy(fault_inputs, 24)).unwrap(),
    }
}

/// The stand-ins and an HR recording's env with 15-step (0.3 s) episodes.
fn hr_stand_ins() -> (Walkers, ftcpg_env::EnvConfig) {
    let mut env = DiscriminatorConfig::default().env;
    env.faults = ftcpg_env::FaultSampling::Leg(Leg::HindRight);
    env.episode_seconds = 0.3;
    (stand_in_walkers(106), env)
}

#[test]
fn recorded_windows_pad_at_episode_starts_and_labels_follow_the_leg() {
    let (walkers, env) = hr_stand_ins();
    let data = record(env, &walkers, 2, 60, 1.0, 7, None).unwrap();
    assert_eq!(data.len(), 60);
    // Every episode starts healthy (sudden_fraction 1) and 15-step episodes end before a fault.
    assert!((0..data.len()).all(|i| data.state(i) == LegState::HEALTHY));
    let start = data.episode_start[20] as usize;
    let mut window = vec![0.0; 10 * HEALTHY_OBS_DIM];
    data.window(start + 2, &mut window);
    let row = |i: usize| &data.observations[i * HEALTHY_OBS_DIM..(i + 1) * HEALTHY_OBS_DIM];
    assert_eq!(
        &window[..HEALTHY_OBS_DIM],
        row(start),
        "padding repeats the first step"
    );
    assert_eq!(
        &window[9 * HEALTHY_OBS_DIM..],
        row(start + 2),
        "the window ends at its step"
    );
    let again = record(env, &walkers, 2, 60, 1.0, 7, None).unwrap();
    assert_eq!(again, data, "recording is deterministic");
}

#[test]
fn env_sudden_faults_are_recorded_as_onsets_from_the_first_step_that_sees_them() {
    let (walkers, mut env) = hr_stand_ins();
    env.sudden_faults = Some(ftcpg_env::SuddenFaults {
        share: 1.0,
        onset_seconds: [0.1, 0.1],
        ..ftcpg_env::SuddenFaults::default()
    });
    let data = record(env, &walkers, 4, 120, 0.0, 5, None).unwrap();
    let mut struck = 0;
    for start in (0..data.len()).step_by(15) {
        assert_eq!(
            data.episode_start[start] as usize, start,
            "15-step episodes"
        );
        let state = data.state(start + 14);
        if state == LegState::HEALTHY {
            continue;
        }
        struck += 1;
        // The fault strikes in the episode's sixth step (0.1 s): the seventh observation is
        // the first that follows it, and the first labelled with it.
        for i in start..start + 6 {
            assert_eq!(data.state(i), LegState::HEALTHY, "step {i}");
            assert!(!data.sudden[i]);
        }
        for i in start + 6..start + 15 {
            assert_eq!(data.state(i), state, "step {i}");
            assert!(data.sudden[i]);
            assert_eq!(data.since_change[i] as usize, i - start - 6);
        }
    }
    assert!(struck >= 6, "{struck} of 8 episodes drew a fault");
}

#[test]
fn a_joint_masking_recording_holds_s_pd_and_labels_every_joint_with_the_masked_one() {
    let walkers = Walkers::JointMasking {
        policy: ftcpg_nn::Network::from_nnef(&policy(85, 12)).unwrap(),
    };
    let config = DiscriminatorConfig::smoke_joint_status(Path::new("unused"));
    let mut env = config.env;
    env.episode_seconds = 0.3;
    let data = record(env, &walkers, 2, 60, 0.0, 3, None).unwrap();
    assert_eq!((data.len(), data.obs_dim(), data.joints()), (60, 49, 12));
    let mut labels = Vec::new();
    for i in 0..data.len() {
        labels.clear();
        data.push_labels(i, &mut labels);
        // Every episode has one joint masked (share 1), from its first step (no sudden ones).
        assert_eq!(labels.iter().filter(|&&l| l != 0).count(), 1, "{labels:?}");
        assert_eq!(labels, data.health(i).0.map(|h| h.label() as u8));
    }
    let mut window = vec![0.0; 10 * 49];
    data.window(20, &mut window);
    assert_eq!(&window[9 * 49..], &data.observations[20 * 49..21 * 49]);
    // FT-CPG's walkers cannot walk a joint-masking robot, nor the other way round.
    let ft_cpg = stand_in_walkers(106);
    let e = record(env, &ft_cpg, 2, 60, 0.0, 3, None).unwrap_err();
    assert!(e.to_string().contains("joint_masking"), "{e}");
}

fn labels(states: &[LegState]) -> Vec<u8> {
    states
        .iter()
        .flat_map(|s| s.labels().map(|l| l as u8))
        .collect()
}

#[test]
fn the_encoder_learns_which_joint_state_a_feature_encodes() {
    let shape = EncoderShape {
        steps: 4,
        features: 6,
        width: 16,
        heads: 2,
        feed_forward: 16,
        classes: 9,
    };
    let mut rng = SplitMix64::new(3);
    let mut encoder = Encoder::new(shape, &mut rng);
    let mut adam = Adam::new(encoder.params.len());
    // Feature j of the last token carries joint j's label; the rest is noise.
    let sample = |rng: &mut SplitMix64| {
        let state = LegState::from_index(rng.below(27) as usize).unwrap();
        let mut x: Vec<f32> = (0..24).map(|_| rng.normal()).collect();
        for (j, l) in state.labels().into_iter().enumerate() {
            x[18 + j] = l as f32 * 2.0 - 2.0 + 0.3 * rng.normal();
        }
        (x, state)
    };
    let mut cache = EncoderCache::default();
    let mut grad = vec![0.0; encoder.params.len()];
    for _ in 0..400 {
        let (xs, states): (Vec<Vec<f32>>, Vec<LegState>) =
            (0..32).map(|_| sample(&mut rng)).unzip();
        let logits = encoder.forward(&xs.concat(), 32, Some(&mut cache));
        let (_, d_logits, _) = cross_entropy(&logits, &labels(&states));
        grad.fill(0.0);
        encoder.backward(&cache, &d_logits, &mut grad);
        adam.step(&mut encoder.params, &grad, 3e-3);
    }
    let (xs, states): (Vec<Vec<f32>>, Vec<LegState>) = (0..500).map(|_| sample(&mut rng)).unzip();
    let (_, _, predicted) =
        cross_entropy(&encoder.forward(&xs.concat(), 500, None), &labels(&states));
    let right = predicted
        .chunks_exact(3)
        .zip(labels(&states).chunks_exact(3))
        .filter(|(p, s)| p == s)
        .count();
    assert!(right > 450, "only {right} of 500 leg states right");
}

#[test]
fn a_discriminator_run_trains_resumes_and_refuses_bad_policies() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("ftcpg-discriminator");
    std::fs::create_dir_all(&root).unwrap();
    let (healthy, fault) = (root.join("healthy.nnef.tar"), root.join("fault.nnef.tar"));
    std::fs::write(&healthy, policy(73, 12)).unwrap();
    std::fs::write(&fault, policy(73, 12)).unwrap();
    let refused =
        DiscriminatorRun::start(config(&healthy, &fault), &root.join("refused")).unwrap_err();
    assert!(refused.to_string().contains("106"), "{refused}");
    assert!(
        !root.join("refused").exists(),
        "a refused run writes nothing"
    );

    std::fs::write(&fault, policy(106, 24)).unwrap();
    let dir = root.join("run");
    let mut run = DiscriminatorRun::start(config(&healthy, &fault), &dir).unwrap();
    let stop = AtomicBool::new(false);
    assert_eq!(
        run.train(None, &stop, |_| {}).unwrap(),
        StopReason::Finished
    );
    assert!(dir.join(DISCRIMINATOR_CHECKPOINT_FILE).exists());
    assert!(
        dir.join(ON_POLICY_TRAIN_FILE).exists(),
        "the second epoch recorded with the encoder in the loop"
    );
    let report = run.state.report.clone().unwrap();
    assert_eq!(report.windows, 30 + 30, "validation covers both recordings");
    assert_eq!(report.confusion.len(), 27);
    let mut resumed = DiscriminatorRun::resume(&dir).unwrap();
    assert_eq!(resumed.state.epoch, 2);
    resumed.config.discriminator.epochs = 3;
    resumed.train(None, &stop, |_| {}).unwrap();
    assert_eq!(resumed.state.epoch, 3);
    std::fs::write(dir.join(DISCRIMINATOR_CHECKPOINT_FILE), b"not a checkpoint").unwrap();
    let corrupt = DiscriminatorRun::resume(&dir).unwrap_err();
    assert!(corrupt.to_string().contains("corrupt"), "{corrupt}");
}

#[test]
fn a_discriminator_for_any_leg_labels_all_twelve_joints() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("ftcpg-any-leg-disc");
    std::fs::create_dir_all(&root).unwrap();
    let (healthy, fault) = (root.join("healthy.nnef.tar"), root.join("fault.nnef.tar"));
    std::fs::write(&healthy, policy(73, 12)).unwrap();
    std::fs::write(&fault, policy(106, 24)).unwrap();
    let mut config = config(&healthy, &fault);
    config.env.faults = ftcpg_env::FaultSampling::AnyLeg;
    // A one-leg π^f cannot walk the robot for any leg.
    let refused = DiscriminatorRun::start(config.clone(), &root.join("refused")).unwrap_err();
    assert!(refused.to_string().contains("133"), "{refused}");

    std::fs::write(&fault, policy(133, 24)).unwrap();
    let walkers = stand_in_walkers(133);
    let mut env = config.env;
    env.episode_seconds = 0.1;
    let data = record(env, &walkers, 2, 200, 0.0, 7, None).unwrap();
    assert!(data.any_leg && data.joints() == 12);
    let mut labels = Vec::new();
    let mut legs = std::collections::HashSet::new();
    for i in 0..data.len() {
        labels.clear();
        data.push_labels(i, &mut labels);
        let health = data.health(i);
        assert_eq!(labels.len(), 12);
        assert!(
            labels
                .iter()
                .zip(health.0)
                .all(|(l, h)| *l as usize == h.label())
        );
        let leg = Leg::from_index(data.legs[i] as usize).unwrap();
        assert_eq!(health.leg(leg), data.state(i));
        legs.insert(leg);
    }
    assert_eq!(legs.len(), 4, "each leg is drawn in 40 episodes");

    let dir = root.join("run");
    let mut run = DiscriminatorRun::start(config, &dir).unwrap();
    assert_eq!(run.state.encoder.shape.classes, 36);
    let stop = AtomicBool::new(false);
    run.train(None, &stop, |_| {}).unwrap();
    let report = run.state.report.clone().unwrap();
    assert_eq!(report.settled_joint_accuracy.len(), 12);
    assert_eq!(report.confusion.len(), 27);
}
