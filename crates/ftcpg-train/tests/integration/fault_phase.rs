//! Phase 2 end to end in seconds: π^f (106 → 24) trains on top of a frozen π^h loaded from NNEF,
//! the run keeps its own copy of π^h, and a π^h of the wrong shape is refused before anything
//! is written; a run resumed with a leg-state curriculum keeps its counts; a policy for any
//! leg (133 → 24) trains on faults of all four legs.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use ftcpg_env::FaultSampling;
use ftcpg_nn::{MlpWeights, write_nnef};
use ftcpg_robot::Leg;
use ftcpg_train::config::TrainConfig;
use ftcpg_train::curriculum::CurriculumConfig;
use ftcpg_train::phase::HEALTHY_POLICY_FILE;
use ftcpg_train::runner::{CHECKPOINT_FILE, CURRICULUM_FILE, Run, StopReason};

fn policy(inputs: usize, outputs: usize) -> Vec<u8> {
    write_nnef(&MlpWeights::single_layer(inputs, 0.005, vec![0.1; outputs])).unwrap()
}

fn config(healthy_model: &Path) -> TrainConfig {
    TrainConfig::smoke("fault").with_fault_leg(Leg::HindRight, healthy_model)
}

#[test]
fn the_fault_policy_trains_on_a_frozen_healthy_policy() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("ftcpg-fault");
    std::fs::create_dir_all(&root).unwrap();

    let wrong = root.join("wrong.nnef.tar");
    std::fs::write(&wrong, policy(106, 24)).unwrap();
    let refused = Run::start(config(&wrong), &root.join("refused")).unwrap_err();
    assert!(refused.to_string().contains("73"), "{refused}");
    assert!(
        !root.join("refused").exists(),
        "a refused run writes nothing"
    );

    let healthy = root.join("healthy.nnef.tar");
    std::fs::write(&healthy, policy(73, 12)).unwrap();
    let dir = root.join("run");
    let mut run = Run::start(config(&healthy), &dir).unwrap();
    assert_eq!(
        (run.ppo.model.obs_dim(), run.ppo.model.act_dim()),
        (106, 24)
    );
    // The run must not depend on the original file any more.
    std::fs::remove_file(&healthy).unwrap();
    let stop = AtomicBool::new(false);
    assert_eq!(
        run.train(None, &stop, |_, _| {}).unwrap(),
        StopReason::Finished
    );
    assert!(dir.join(CHECKPOINT_FILE).exists());
    assert!(dir.join(HEALTHY_POLICY_FILE).exists());
    let mut resumed = Run::resume(&dir).unwrap();
    resumed.config.run.iterations = 3;
    resumed.train(None, &stop, |_, _| {}).unwrap();
    assert_eq!(resumed.ppo.iteration, 3);
}

#[test]
fn a_resumed_run_takes_a_curriculum_and_keeps_its_counts() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("ftcpg-curriculum");
    std::fs::create_dir_all(&root).unwrap();
    let healthy = root.join("healthy.nnef.tar");
    std::fs::write(&healthy, policy(73, 12)).unwrap();
    let dir = root.join("run");
    let stop = AtomicBool::new(false);
    let mut run = Run::start(config(&healthy), &dir).unwrap();
    run.train(None, &stop, |_, _| {}).unwrap();
    assert!(!dir.join(CURRICULUM_FILE).exists());

    // Anything beyond iterations and [curriculum] is refused, and the run is untouched.
    let mut amended = config(&healthy);
    amended.ppo.epochs = 3;
    let err = Run::resume_amended(&dir, &amended).unwrap_err().to_string();
    assert!(err.contains("ppo.epochs"), "{err}");

    let mut amended = config(&healthy);
    amended.run.iterations = 4;
    amended.curriculum = Some(CurriculumConfig {
        start_iteration: 3,
        ..CurriculumConfig::default()
    });
    let mut run = Run::resume_amended(&dir, &amended).unwrap();
    run.train(None, &stop, |_, _| {}).unwrap();
    let counts = run.curriculum.clone().unwrap();
    // 4 envs × 8 steps × 2 iterations of 5-step episodes ended about 12 of them.
    let episodes: f32 = counts.episodes.iter().sum();
    assert!(episodes > 5.0, "{episodes}");

    let resumed = Run::resume(&dir).unwrap();
    assert_eq!(resumed.config.curriculum.unwrap().start_iteration, 3);
    assert_eq!(resumed.curriculum.unwrap(), counts);

    let saved = std::fs::read_to_string(dir.join(CURRICULUM_FILE)).unwrap();
    std::fs::remove_file(dir.join(CURRICULUM_FILE)).unwrap();
    let err = Run::resume(&dir).unwrap_err().to_string();
    assert!(err.contains("missing"), "{err}");
    // The amended config is the run's config file now.
    let on_disk = TrainConfig::load(&dir.join("config.toml")).unwrap();
    assert_eq!(on_disk.curriculum.unwrap().start_iteration, 3);
    std::fs::write(dir.join(CURRICULUM_FILE), saved).unwrap();
    assert!(Run::resume(&dir).is_ok());
    std::fs::write(dir.join(CURRICULUM_FILE), "{\"episodes\": [1]}").unwrap();
    let err = Run::resume(&dir).unwrap_err().to_string();
    assert!(err.contains(CURRICULUM_FILE), "{err}");
}

#[test]
fn a_fault_policy_for_any_leg_sees_the_whole_robot_and_every_leg_fails() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("ftcpg-any-leg");
    std::fs::create_dir_all(&root).unwrap();
    let healthy = root.join("healthy.nnef.tar");
    std::fs::write(&healthy, policy(73, 12)).unwrap();
    let mut config = config(&healthy);
    config.env.faults = FaultSampling::AnyLeg;
    config.run.num_envs = 8;
    config.run.iterations = 3;
    config.curriculum = Some(CurriculumConfig {
        start_iteration: 1,
        ..CurriculumConfig::default()
    });
    let dir = root.join("run");
    let mut run = Run::start(config.clone(), &dir).unwrap();
    assert_eq!(
        (run.ppo.model.obs_dim(), run.ppo.model.act_dim()),
        (133, 24)
    );
    let stop = AtomicBool::new(false);
    run.train(None, &stop, |_, _| {}).unwrap();
    let counts = run.curriculum.clone().unwrap();
    // Counted per (leg, state): 4 × 27 cases, and the run's episodes reach every leg's block
    // (≈ 38 episodes: all four are missed about once in 10^4 seeds, and the seed is fixed).
    assert_eq!(counts.episodes.len(), 108);
    let per_leg: Vec<f32> = counts
        .episodes
        .chunks_exact(27)
        .map(|leg| leg.iter().sum())
        .collect();
    assert!(per_leg.iter().all(|n| *n > 0.0), "{per_leg:?}");

    // A discriminator in the loop needs one faulty leg.
    let mut estimated = config.clone();
    estimated.estimated_leg_state = Some(toml::from_str("discriminator = \"d.nnef.tar\"").unwrap());
    let err = estimated.validate().unwrap_err().to_string();
    assert!(err.contains("any_leg"), "{err}");
}

#[test]
fn a_fault_policy_without_residuals_learns_through_its_cpg_offsets_only() {
    let tmp = tempfile::tempdir().unwrap();
    let healthy = tmp.path().join("healthy.nnef.tar");
    std::fs::write(&healthy, policy(73, 12)).unwrap();
    let mut config = config(&healthy);
    config.env.fault_outputs = ftcpg_env::FaultOutputs::NoResidual;
    let dir = tmp.path().join("run");
    let mut run = Run::start(config, &dir).unwrap();
    let initial = run.ppo.model.log_std.clone();
    let stop = AtomicBool::new(false);
    run.train(None, &stop, |_, _| {}).unwrap();
    // Δq's spread gets no gradient, the offsets' does; a resumed run keeps the mask.
    let moved = |run: &Run, range: std::ops::Range<usize>| {
        range
            .filter(|&i| run.ppo.model.log_std[i] != initial[i])
            .count()
    };
    assert_eq!(moved(&run, 12..24), 0);
    assert!(moved(&run, 0..12) > 0);
    let mut resumed = Run::resume(&dir).unwrap();
    resumed.config.run.iterations = 3;
    resumed.train(None, &stop, |_, _| {}).unwrap();
    assert_eq!(moved(&resumed, 12..24), 0);
}
