//! A seconds-long training run on the real environment: checkpoints, resume, corrupt files.

use std::sync::atomic::AtomicBool;

use ftcpg_learn::ppo::Schedule;
use ftcpg_train::checkpoint::Checkpoint;
use ftcpg_train::config::{CriticConfig, TrainConfig};
use ftcpg_train::runner::{CHECKPOINT_FILE, METRICS_FILE, Run, StopReason};

fn tiny_config() -> TrainConfig {
    TrainConfig::smoke("smoke")
}

#[test]
fn a_run_saves_resumes_and_refuses_corrupt_checkpoints() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("ftcpg-run");
    let stop = AtomicBool::new(false);
    let mut run = Run::start(tiny_config(), &dir).unwrap();
    assert_eq!(
        run.train(None, &stop, |_, _| {}).unwrap(),
        StopReason::Finished
    );
    assert!(
        Run::start(tiny_config(), &dir).is_err(),
        "a second start must not overwrite the run"
    );

    // A chunk killed after its checkpoint had logged an iteration more, and half of another:
    // the resumed chunk trains iteration 3 again, and its row must be the only one.
    let metrics = dir.join(METRICS_FILE);
    let logged = std::fs::read_to_string(&metrics).unwrap();
    let last = logged.lines().last().unwrap();
    assert!(last.contains("\"iteration\":2,"), "{last}");
    let lost = last.replace("\"iteration\":2,", "\"iteration\":3,");
    std::fs::write(&metrics, format!("{logged}{lost}\n{{\"iteration\":4,\"wa")).unwrap();

    let mut resumed = Run::resume(&dir).unwrap();
    assert_eq!(resumed.ppo.iteration, 2);
    assert_eq!(resumed.ppo.normalizer, run.ppo.normalizer);
    assert_eq!(resumed.ppo.model, run.ppo.model);
    resumed.config.run.iterations = 3;
    assert_eq!(
        resumed.train(None, &stop, |_, _| {}).unwrap(),
        StopReason::Finished
    );
    let metrics = std::fs::read_to_string(metrics).unwrap();
    let iterations: Vec<u64> = metrics
        .lines()
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).unwrap()["iteration"]
                .as_u64()
                .unwrap()
        })
        .collect();
    assert_eq!(iterations, [1, 2, 3], "{metrics}");
    assert!(!metrics.contains(&lost), "the lost row is gone");

    let path = dir.join(CHECKPOINT_FILE);
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let err = Checkpoint::load(&path).unwrap_err().to_string();
    assert!(err.contains("corrupt"), "{err}");
}

#[test]
fn a_resumed_run_fine_tunes_with_an_amended_step_size() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("ftcpg-fine-tune");
    let stop = AtomicBool::new(false);
    let mut run = Run::start(tiny_config(), &dir).unwrap();
    run.train(None, &stop, |_, _| {}).unwrap();
    let adapted = run.ppo.learning_rate;
    assert_ne!(
        adapted,
        tiny_config().ppo.learning_rate,
        "the schedule adapted"
    );

    // Unamended, the adaptive schedule goes on from the rate it reached.
    let mut same = tiny_config();
    same.run.iterations = 3;
    assert_eq!(
        Run::resume_amended(&dir, &same).unwrap().ppo.learning_rate,
        adapted
    );

    let mut fine = same.clone();
    fine.ppo.learning_rate = 5e-6;
    fine.ppo.schedule = Schedule::Fixed;
    let mut resumed = Run::resume_amended(&dir, &fine).unwrap();
    assert_eq!(resumed.ppo.config, fine.ppo);
    resumed.train(None, &stop, |_, _| {}).unwrap();
    assert_eq!(resumed.ppo.iteration, 3);
    assert_eq!(resumed.ppo.learning_rate, 5e-6, "a fixed schedule keeps it");
    let again = Run::resume(&dir).unwrap();
    assert_eq!(again.ppo.config.schedule, Schedule::Fixed);
    assert_eq!(again.ppo.learning_rate, 5e-6);
    assert_eq!(again.ppo.critic_learning_rate, None);

    // The critic's own step size is not in the checkpoint; the config brings it back.
    let mut critic = fine.clone();
    critic.critic = Some(CriticConfig {
        learning_rate: 1e-4,
    });
    assert_eq!(
        Run::resume_amended(&dir, &critic)
            .unwrap()
            .ppo
            .critic_learning_rate,
        Some(1e-4)
    );
    // Amended and stopped before training a step: a plain resume still has the amendment.
    assert_eq!(
        Run::resume(&dir).unwrap().ppo.critic_learning_rate,
        Some(1e-4)
    );
}

#[test]
fn a_resumed_run_may_collect_more_samples_per_iteration() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("ftcpg-bigger-batch");
    let stop = AtomicBool::new(false);
    let mut run = Run::start(tiny_config(), &dir).unwrap();
    run.train(None, &stop, |_, _| {}).unwrap();
    let (before, model) = (run.ppo.samples, run.ppo.model.clone());
    assert_eq!(before, 2 * 4 * 8);

    let mut bigger = tiny_config();
    bigger.run.iterations = 3;
    bigger.run.num_envs = 8;
    bigger.ppo.steps_per_env = 16;
    bigger.ppo.minibatches = 4;
    let mut resumed = Run::resume_amended(&dir, &bigger).unwrap();
    assert_eq!(resumed.ppo.model, model, "the networks go on as saved");
    resumed.train(None, &stop, |_, _| {}).unwrap();
    assert_eq!(resumed.ppo.samples, before + 8 * 16);
    assert_ne!(resumed.ppo.model, model, "it learned from the bigger batch");
    let again = Run::resume(&dir).unwrap();
    assert_eq!(again.config.run.num_envs, 8);
    assert_eq!(again.ppo.config.steps_per_env, 16);
}
