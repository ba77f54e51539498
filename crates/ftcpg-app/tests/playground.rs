//! The playground's logic without a window: the bundled π^h walks where the keyboard says,
//! FT-CPG names a faulty FL leg and walks on (and FR with the same models mirrored),
//! faults take effect at once, the accumulator keeps physics on its fixed step from frames and
//! a timer alike, and the CPG lab retunes the open-loop gait; models for any leg guard every
//! leg.
#![cfg(not(target_arch = "wasm32"))]

use ftcpg_app::models::{FaultScope, ModelRole};
use ftcpg_app::{ControllerChoice, Models, Playground};
use ftcpg_cpg::Gait;
use ftcpg_env::VelocityCommand;
use ftcpg_nn::{MlpWeights, write_nnef};
use ftcpg_robot::{JointHealth, JointId, JointKind, Leg};

fn run_seconds(p: &mut Playground, seconds: f64) {
    // 60 frames per second of wall clock, as a browser would call it.
    for _ in 0..(seconds * 60.0) as usize {
        p.advance(1.0 / 60.0);
    }
}

#[test]
fn the_bundled_policy_walks_where_the_command_says() {
    let models = ftcpg_app::models::bundled();
    assert!(models.problems.is_empty(), "{:?}", models.problems);
    let mut p = Playground::new(models);
    assert_eq!(
        p.choice(),
        ControllerChoice::FtCpg,
        "FT-CPG drives when its models are bundled"
    );
    p.set_controller(ControllerChoice::Healthy).unwrap();
    run_seconds(&mut p, 1.0);
    let start = p.sim().sensors().base_position;
    p.set_target_command(VelocityCommand::new(0.5, 0.0, 0.0));
    run_seconds(&mut p, 4.0);
    let end = p.sim().sensors().base_position;
    assert!(
        (p.sim().time() - 5.0).abs() < 0.011,
        "fixed steps keep real time: {}",
        p.sim().time()
    );
    assert!(end[0] - start[0] > 1.0, "walked {:.2} m", end[0] - start[0]);
    assert!(!p.sim().sensors().fallen());
    assert!(
        (p.command().vx - 0.5).abs() < 1e-6,
        "the command ramps to the keyboard's"
    );
}

/// Locks the whole `leg`, walks 4 s at 0.4 m/s: FT-CPG must name it and walk on.
fn walks_on_three_legs(p: &mut Playground, leg: &str) {
    for kind in ["hip", "thigh", "calf"] {
        let joint = format!("{leg}_{kind}");
        p.set_joint_health(joint.parse().unwrap(), JointHealth::Locked);
    }
    p.set_target_command(VelocityCommand::new(0.4, 0.0, 0.0));
    let start = p.sim().sensors().base_position;
    run_seconds(p, 4.0);
    let (estimate, probabilities) = p.leg_estimate().unwrap();
    assert_eq!(
        estimate.to_string(),
        "(1, 1, 1)",
        "probabilities {probabilities:?}"
    );
    assert!(!p.sim().sensors().fallen());
    let end = p.sim().sensors().base_position;
    assert!(
        end[0] - start[0] > 0.5,
        "walked {:.2} m on three legs",
        end[0] - start[0]
    );
}

#[test]
fn ft_cpg_names_a_locked_fl_leg_and_keeps_walking() {
    let mut p = Playground::new(ftcpg_app::models::bundled());
    run_seconds(&mut p, 1.0);
    let (estimate, _) = p.leg_estimate().expect("FT-CPG reports its estimate");
    assert_eq!(
        p.guarded_leg().map(|l| l.to_string()).as_deref(),
        Some("FL")
    );
    assert!(
        estimate.is_healthy(),
        "a healthy leg reads healthy, got {estimate}"
    );
    walks_on_three_legs(&mut p, "FL");
}

#[test]
fn ft_cpg_guards_fr_with_the_fl_models_mirrored() {
    let mut p = Playground::new(ftcpg_app::models::bundled());
    assert_eq!(p.guardable_legs(), Some([Leg::FrontLeft, Leg::FrontRight]));
    let err = p.set_guarded_leg(Leg::HindLeft).unwrap_err();
    assert!(err.contains("not HL"), "{err}");
    assert_eq!(
        p.guarded_leg(),
        Some(Leg::FrontLeft),
        "a refused leg changes nothing"
    );
    p.set_guarded_leg(Leg::FrontRight).unwrap();
    assert_eq!(p.guarded_leg(), Some(Leg::FrontRight));
    run_seconds(&mut p, 1.0);
    walks_on_three_legs(&mut p, "FR");
    // Asking for the leg it already guards keeps the controller and what it has seen.
    p.set_guarded_leg(Leg::FrontRight).unwrap();
    assert_eq!(p.leg_estimate().unwrap().0.to_string(), "(1, 1, 1)");
    // Switching controllers and back keeps the guarded leg.
    p.set_controller(ControllerChoice::Healthy).unwrap();
    p.set_controller(ControllerChoice::FtCpg).unwrap();
    assert_eq!(p.guarded_leg(), Some(Leg::FrontRight));
}

#[test]
fn faults_cycle_and_take_effect_at_once() {
    let mut p = Playground::new(Models::none());
    assert_eq!(
        p.choice(),
        ControllerChoice::OpenLoop,
        "no model: the open-loop CPG"
    );
    let calf: JointId = "FL_calf".parse().unwrap();
    let health = |p: &Playground| p.sim().health().joint(calf);
    p.cycle_joint(calf);
    assert_eq!(health(&p), JointHealth::Locked);
    p.cycle_joint(calf);
    assert_eq!(health(&p), JointHealth::PowerLoss);
    p.cycle_joint(calf);
    assert_eq!(health(&p), JointHealth::Healthy);
    p.random_leg_fault();
    assert!(JointId::all().any(|id| p.sim().health().joint(id) != JointHealth::Healthy));
    p.clear_faults();
    assert!(JointId::all().all(|id| p.sim().health().joint(id) == JointHealth::Healthy));
    // Every joint unpowered at once: nothing breaks, the robot just lies down.
    for id in JointId::all() {
        p.set_joint_health(id, JointHealth::PowerLoss);
    }
    run_seconds(&mut p, 2.0);
    assert!(p.sim().sensors().is_finite());
}

#[test]
fn pause_time_scale_and_the_cpg_lab() {
    let mut p = Playground::new(Models::none());
    p.paused = true;
    assert_eq!(p.advance(0.05), 0);
    p.single_step();
    assert_eq!(p.sim().steps(), 4);
    p.paused = false;
    p.time_scale = 0.25;
    assert_eq!(p.advance(0.08), 4, "a quarter of 80 ms is four 5 ms steps");
    assert_eq!(p.advance(f64::NAN), 0);
    p.time_scale = 1.0;
    let caught_up = p.advance(3.0);
    assert!(
        (99..=100).contains(&caught_up),
        "a 3 s stall catches up half a second, took {caught_up} steps"
    );
    let mut lab = p.lab();
    lab.set_gait(Gait::Pronk);
    lab.frequency = 1.5;
    p.set_lab(lab).unwrap();
    let (params, _) = p.controller().cpg();
    assert_eq!(params.gait, Gait::Pronk);
    assert!(
        p.set_controller(ControllerChoice::Healthy).is_err(),
        "no model bundled in Models::none()"
    );
}

/// Regression: the snapshot took the server client's lock twice within one expression (a
/// panic in the browser's single-threaded Mutex, a deadlock natively).
#[test]
fn a_snapshot_reads_the_server_state_once() {
    let hook = std::sync::Arc::new(std::sync::Mutex::new(ftcpg_app::TestHook::default()));
    let app =
        ftcpg_app::PlaygroundApp::with_playground(Playground::new(Models::none()), false, hook);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let snapshot = app.snapshot(60.0);
        let _ = tx.send(snapshot.server_models);
    });
    let models = rx
        .recv_timeout(std::time::Duration::from_secs(20))
        .expect("Snapshot::of returned");
    assert_eq!(models, None, "no server natively");
}

#[test]
fn measured_ticks_move_the_simulation_and_are_timed() {
    let mut p = Playground::new(ftcpg_app::models::bundled());
    for (name, label) in [("open-loop", "open-loop CPG"), ("ft-cpg", "FT-CPG")] {
        p.set_controller(name.parse().unwrap()).unwrap();
        let before = p.sim().sensors().time;
        let cost = p.measure_ticks(200);
        let simulated = p.sim().sensors().time - before;
        assert!(
            (simulated - 1.0).abs() < 1e-6,
            "200 ticks are 1 s, got {simulated}"
        );
        assert_eq!((cost.controller, cost.ticks), (label, 200));
        assert!(cost.us_per_tick > 0.0 && cost.real_time_factor.is_finite());
    }
    assert!(p.guarded_leg().is_some());
    let err = "ft_cpg".parse::<ControllerChoice>().unwrap_err();
    assert!(err.contains("ft-cpg, healthy or open-loop"), "{err}");
}

#[test]
fn a_wall_clock_caught_up_from_frames_and_a_timer_steps_each_interval_once() {
    let mut p = Playground::new(Models::none());
    assert_eq!(
        p.advance_to(100.0),
        0,
        "the first reading only starts the clock"
    );
    // A timer every 5 ms and a slow frame at 300 ms: the frame finds nothing left to do.
    let mut steps = 0;
    for i in 1..=60 {
        steps += p.advance_to(100.0 + f64::from(i) * 0.005);
    }
    assert_eq!(
        p.advance_to(100.3),
        0,
        "the timer already caught up to the frame"
    );
    assert!((59..=60).contains(&steps), "{steps} steps for 0.3 s");
    assert_eq!(
        p.advance_to(100.2),
        0,
        "a reading from the past steps nothing"
    );
    assert_eq!(
        p.advance_to(100.3 + 0.0501),
        10,
        "then on from where it was"
    );
    // A tab the browser stopped for a minute catches up half a second, not the minute.
    let before = p.sim().time();
    p.advance_to(160.0);
    assert!((p.sim().time() - before - 0.5).abs() < 0.006);
}

#[test]
fn models_for_any_leg_guard_every_leg_and_show_the_leg_their_estimate_names() {
    let mut p = Playground::new(ftcpg_app::models::bundled());
    let fault = write_nnef(&MlpWeights::single_layer(133, 0.001, vec![0.0; 24])).unwrap();
    let waits = p
        .install_model(ModelRole::Fault(FaultScope::AnyLeg), &fault, "any")
        .unwrap();
    assert!(
        waits.contains("waits for the other any leg model"),
        "{waits}"
    );
    // A discriminator that names HR's calf locked and every other joint healthy.
    let calf = JointId::new(Leg::HindRight, JointKind::Calf);
    let mut logits: Vec<f32> = (0..36)
        .map(|i| if i % 3 == 0 { 20.0 } else { 0.0 })
        .collect();
    logits[3 * calf.index() + 1] = 60.0;
    let disc = write_nnef(&MlpWeights::single_layer(730, 0.0, logits)).unwrap();
    let drives = p
        .install_model(ModelRole::Discriminator(FaultScope::AnyLeg), &disc, "any-d")
        .unwrap();
    assert!(drives.contains("driving with FT-CPG"), "{drives}");
    assert_eq!(
        p.guardable_legs(),
        None,
        "nothing to choose: every leg is guarded"
    );
    let e = p.set_guarded_leg(Leg::FrontRight).unwrap_err();
    assert!(e.contains("every other leg"), "{e}");
    assert_eq!(p.guarded_leg(), Some(Leg::FrontLeft), "until ẑ names a leg");
    run_seconds(&mut p, 0.2);
    assert_eq!(p.guarded_leg(), Some(Leg::HindRight));
    let (estimate, probabilities) = p.leg_estimate().unwrap();
    assert_eq!(estimate.to_string(), "(0, 0, 1)");
    assert!(probabilities[2][1] > 0.99, "{probabilities:?}");
    p.reset();
    assert_eq!(
        p.guarded_leg(),
        Some(Leg::FrontLeft),
        "a reset shows FL again"
    );
}

#[test]
fn a_sudden_fault_strikes_at_the_next_touchdown_and_times_the_recovery() {
    use ftcpg_app::playground::SuddenPhase;
    let mut p = Playground::new(ftcpg_app::models::bundled());
    p.set_target_command(VelocityCommand::new(0.4, 0.0, 0.0));
    run_seconds(&mut p, 2.0);
    let calf: JointId = "FL_calf".parse().unwrap();
    let state = "002".parse().unwrap();
    p.arm_sudden_fault(Leg::FrontLeft, state);
    assert!(matches!(
        p.sudden_fault().unwrap().phase,
        SuddenPhase::Armed { .. }
    ));
    assert_eq!(p.sim().health().joint(calf), JointHealth::Healthy);
    // Strikes within one gait period (0.5 s, well before the 1 s fallback), at the physics
    // step after the FL foot's contact came on.
    let armed_at = p.sim().time();
    let mut contact_before = p.sim().sensors().foot_contacts[Leg::FrontLeft.index()];
    let mut struck = None;
    for _ in 0..200 {
        let contact = p.sim().sensors().foot_contacts[Leg::FrontLeft.index()];
        p.measure_ticks(1);
        if let Some(SuddenPhase::Struck { at }) = p.sudden_fault().map(|s| s.phase) {
            struck = Some((at, contact, contact_before));
            break;
        }
        contact_before = contact;
    }
    let (at, contact, contact_before) = struck.expect("the FL foot touched down within 1 s");
    assert!(
        at - armed_at < 0.6,
        "struck {:.3} s after it was armed",
        at - armed_at
    );
    assert!(contact && !contact_before, "at a touchdown");
    assert_eq!(p.sim().health().joint(calf), JointHealth::PowerLoss);
    run_seconds(&mut p, 4.0);
    let sudden = p.sudden_fault().unwrap();
    match sudden.phase {
        SuddenPhase::Recovered { at: a, after } => {
            assert_eq!(a, at);
            assert!((0.0..3.0).contains(&after), "recovered after {after} s");
            assert!(
                sudden
                    .describe(p.sim().time())
                    .contains("tracking again after")
            );
        }
        other => panic!("FT-CPG walks on after a calf loses power: {other:?}"),
    }
    p.reset();
    assert!(p.sudden_fault().is_none(), "a reset forgets it");
}

/// "Copy link" after a click fault and a few seconds of W, opened in a fresh app: the replay
/// ends on the digest the live run had; a cut link changes nothing and says why.
#[test]
fn a_copied_link_replays_in_a_fresh_app_to_the_same_digest() {
    let mut live = Playground::new(ftcpg_app::models::bundled());
    run_seconds(&mut live, 0.5);
    live.set_target_command(VelocityCommand::new(0.5, 0.0, 0.0));
    run_seconds(&mut live, 1.0);
    let calf = JointId::new(Leg::FrontLeft, JointKind::Calf);
    live.cycle_joint(calf);
    live.cycle_joint(calf);
    run_seconds(&mut live, 2.0);
    let link = ftcpg_scenario::link::link("http://localhost:8080/", &live.scenario());

    let hook = std::sync::Arc::new(std::sync::Mutex::new(ftcpg_app::TestHook::default()));
    let fresh = Playground::new(ftcpg_app::models::bundled());
    let mut app = ftcpg_app::PlaygroundApp::with_playground(fresh, false, hook);
    app.open_link(&link[..link.len() - 40]);
    let message = app.playground.message.clone().unwrap_or_default();
    assert!(message.contains("cut short"), "{message}");
    assert!(app.playground.replay_status().is_none());

    app.open_link(&link);
    assert!(app.playground.replaying());
    for _ in 0..400 {
        app.playground.advance(1.0 / 60.0);
    }
    let status = app.playground.replay_status().unwrap();
    assert!(status.done, "{status:?}");
    assert_eq!(status.digest, Some(live.sim().digest()));
    assert_eq!(
        app.playground.sim().health().joint(calf),
        JointHealth::PowerLoss
    );
}

/// A scenario file dropped on the page replays as a link does: the pinned sudden-fault file
/// ends on its pinned digest; a file of another version changes nothing and says so.
#[test]
fn a_dropped_scenario_file_replays_and_a_wrong_one_says_why() {
    use ftcpg_scenario::reference::{SUDDEN_FAULT_DIGEST, SUDDEN_FAULT_SCENARIO};
    let hook = std::sync::Arc::new(std::sync::Mutex::new(ftcpg_app::TestHook::default()));
    let fresh = Playground::new(ftcpg_app::models::bundled());
    let mut app = ftcpg_app::PlaygroundApp::with_playground(fresh, false, hook);
    app.open_scenario_file(
        SUDDEN_FAULT_SCENARIO
            .replace("\"version\": 1", "\"version\": 9")
            .as_bytes(),
    );
    let message = app.playground.message.clone().unwrap_or_default();
    assert!(message.contains("version 9"), "{message}");
    assert!(app.playground.replay_status().is_none());
    app.open_scenario_file(SUDDEN_FAULT_SCENARIO.as_bytes());
    assert_eq!(
        app.playground.terrain(),
        ftcpg_sim::TerrainKind::PAPER_ROUGH
    );
    for _ in 0..(8 * 60 + 30) {
        app.playground.advance(1.0 / 60.0);
    }
    let status = app.playground.replay_status().unwrap();
    assert_eq!(status.digest, Some(SUDDEN_FAULT_DIGEST), "{status:?}");
}

/// A link whose models the page cannot get says so, changes nothing, and offers the same
/// inputs with the bundled models, which then replay (to another digest than the shared one).
#[test]
fn a_link_naming_a_missing_model_offers_the_bundled_models() {
    use ftcpg_scenario::ModelRef;
    let mut live = Playground::new(ftcpg_app::models::bundled());
    live.set_target_command(VelocityCommand::new(0.5, 0.0, 0.0));
    run_seconds(&mut live, 1.0);
    let mut scenario = live.scenario();
    scenario.models.healthy = Some(ModelRef::of_nnef(b"a model only its server has"));
    let link = ftcpg_scenario::link::link("http://localhost:8080/", &scenario);

    let hook = std::sync::Arc::new(std::sync::Mutex::new(ftcpg_app::TestHook::default()));
    let fresh = Playground::new(ftcpg_app::models::bundled());
    let mut app = ftcpg_app::PlaygroundApp::with_playground(fresh, false, hook);
    app.open_link(&link);
    let message = app.playground.message.clone().unwrap_or_default();
    assert!(message.contains("cannot be had"), "{message}");
    assert!(app.playground.replay_status().is_none());

    app.replay_with_bundled_models();
    assert!(app.playground.replaying());
    for _ in 0..120 {
        app.playground.advance(1.0 / 60.0);
    }
    let status = app.playground.replay_status().unwrap();
    assert!(status.done, "{status:?}");
    let message = app.playground.message.clone().unwrap_or_default();
    assert!(message.contains("bundled models"), "{message}");
    // The shared run used the bundled healthy model too, so the bundled replay ends where it did.
    assert_eq!(status.digest, Some(live.sim().digest()));
    app.replay_with_bundled_models();
    assert!(app.playground.replay_status().unwrap().done, "offered once");
}
