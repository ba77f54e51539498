//! A run recorded live replays to the same digest through its JSON and its link; the pinned
//! sudden-fault scenario keeps its digest; bad links and files are errors that say why.

use ftcpg_env::VelocityCommand;
use ftcpg_robot::{JointHealth, JointId, JointKind, Leg};
use ftcpg_scenario::reference::{
    NamedModels, SHIPPED_FL_MODELS, SUDDEN_FAULT_DIGEST, SUDDEN_FAULT_SCENARIO,
};
use ftcpg_scenario::{
    ControllerChoice, FaultScope, Input, ModelRef, ModelRole, ModelSource, Models, PushDirection,
    SCENARIO_VERSION, Scenario, ScenarioError, Session, link,
};
use ftcpg_sim::{LivePhysics, TerrainKind};

const MODELS: NamedModels<'static> = SHIPPED_FL_MODELS;

fn bundled() -> Models {
    let fl = FaultScope::Leg(Leg::FrontLeft);
    let refs = ftcpg_scenario::ModelRefs {
        healthy: Some(ModelRef::Bundled("healthy".into())),
        fault: Some(ftcpg_scenario::ScopedRef {
            model: ModelRef::Bundled("fault_FL".into()),
            scope: fl,
        }),
        discriminator: Some(ftcpg_scenario::ScopedRef {
            model: ModelRef::Bundled("discriminator_FL".into()),
            scope: fl,
        }),
    };
    Models::resolve(&refs, &MODELS).expect("the shipped models load")
}

fn steps(session: &mut Session, n: u64) {
    for _ in 0..n {
        session.step();
    }
}

#[test]
fn the_pinned_sudden_fault_scenario_replays_to_its_digest() {
    let scenario = Scenario::from_json(SUDDEN_FAULT_SCENARIO).unwrap();
    let mut session = Session::replay(&scenario, &MODELS).unwrap();
    let outcome = session.run_to_end(|_| {});
    assert_eq!(outcome.steps, 1600);
    assert_eq!(outcome.digest, format!("{SUDDEN_FAULT_DIGEST:#018x}"));
    let struck = session.sudden_fault().expect("armed at step 500").phase;
    assert!(
        !matches!(struck, ftcpg_scenario::SuddenPhase::Armed { .. }),
        "{struck:?}"
    );
    // The replay recorded what it applied: its own scenario is the one it replayed.
    assert_eq!(session.scenario(), scenario);
}

#[test]
fn a_run_recorded_live_replays_to_the_same_digest_through_its_link() {
    let mut live = Session::new(bundled());
    assert_eq!(live.choice(), ControllerChoice::FtCpg);
    steps(&mut live, 30);
    live.set_terrain(TerrainKind::PAPER_ROUGH);
    live.set_target_command(VelocityCommand::new(0.5, 0.0, 0.0));
    steps(&mut live, 203);
    live.set_target_command(VelocityCommand::new(0.5, 0.0, 0.0)); // unchanged: not recorded
    live.arm_sudden_fault(Leg::FrontLeft, "022".parse().unwrap());
    steps(&mut live, 150);
    live.push(PushDirection::Left);
    live.set_physics(LivePhysics {
        friction: 0.7,
        added_trunk_mass: 1.2,
        motor_strength: 1.05,
    });
    steps(&mut live, 151);
    live.cycle_joint(JointId::new(Leg::HindRight, JointKind::Thigh));
    live.random_leg_fault();
    live.set_target_command(VelocityCommand::new(0.0, -0.4, 0.3));
    steps(&mut live, 157);
    live.set_controller(ControllerChoice::Healthy).unwrap();
    steps(&mut live, 90);
    live.clear_faults();
    live.set_guarded_leg(Leg::FrontRight).unwrap();
    live.set_controller(ControllerChoice::FtCpg).unwrap();
    steps(&mut live, 111);
    live.set_controller(ControllerChoice::OpenLoop).unwrap();
    let mut lab = live.lab();
    lab.frequency = 2.7;
    lab.mu_x = 1.6137;
    live.set_lab(lab).unwrap();
    steps(&mut live, 80);
    live.set_joint_health(
        JointId::new(Leg::FrontLeft, JointKind::Calf),
        JointHealth::PowerLoss,
    );

    let scenario = live.scenario();
    assert_eq!(scenario.version, SCENARIO_VERSION);
    assert_eq!(scenario.seed, 1, "the terrain change reset the run");
    assert_eq!(scenario.steps, 203 + 301 + 157 + 90 + 111 + 80);
    assert_eq!(scenario.events.len(), 14, "{:?}", scenario.events);
    let shared = link::link("http://localhost:8080/?x=1#old", &scenario);
    assert!(
        shared.starts_with("http://localhost:8080/?x=1#scenario="),
        "{shared}"
    );
    let back = link::decode(&shared).unwrap();
    assert_eq!(back, scenario);
    assert_eq!(Scenario::from_json(&scenario.to_json()).unwrap(), scenario);

    let mut replay = Session::replay(&back, &MODELS).unwrap();
    let outcome = replay.run_to_end(|_| {});
    assert_eq!(outcome.digest, format!("{:#018x}", live.sim().digest()));
    assert_eq!(replay.sim().health(), live.sim().health());
    assert_eq!(replay.choice(), ControllerChoice::OpenLoop);
    assert_eq!(replay.physics(), live.physics());
    assert_eq!(replay.scenario(), scenario);
    let status = replay.replay_status().unwrap();
    assert!(status.done && !status.interrupted);
    assert_eq!(status.digest, Some(live.sim().digest()));
}

#[test]
fn an_input_during_a_replay_takes_over_and_is_recorded() {
    let scenario = Scenario::from_json(SUDDEN_FAULT_SCENARIO).unwrap();
    let mut session = Session::replay(&scenario, &MODELS).unwrap();
    steps(&mut session, 600);
    assert!(session.replaying());
    session.set_target_command(VelocityCommand::new(0.0, 0.0, -0.8));
    assert!(!session.replaying());
    let status = session.replay_status().unwrap();
    assert!(status.interrupted && !status.done && status.digest.is_none());
    steps(&mut session, 1500);
    let taken = session.scenario();
    assert_eq!(taken.steps, 2100);
    // The two inputs replayed before step 600, then the user's.
    assert_eq!(taken.events.len(), 3, "{:?}", taken.events);
    assert_eq!(taken.events[2].step, 600);
    assert!(matches!(taken.events[2].input, Input::Command { wz, .. } if wz == -0.8));
}

#[test]
fn a_model_installed_mid_run_is_named_by_its_sha256_and_replays() {
    let nnef = MODELS.0[1].1;
    let mut live = Session::new(bundled());
    steps(&mut live, 40);
    live.install_model(
        ModelRole::Fault(FaultScope::Leg(Leg::FrontLeft)),
        nnef,
        "fl-again",
    )
    .unwrap();
    steps(&mut live, 40);
    let scenario = live.scenario();
    let Input::Model { model, .. } = &scenario.events[0].input else {
        panic!("{:?}", scenario.events);
    };
    assert_eq!(*model, ModelRef::of_nnef(nnef));
    match Session::replay(&scenario, &MODELS) {
        Err(ScenarioError::Model { model: m, .. }) => assert_eq!(m, model.to_string()),
        other => panic!("a sha256 the source lacks must be named: {other:?}"),
    }
    struct WithServer;
    impl ModelSource for WithServer {
        fn nnef(&self, model: &ModelRef) -> Result<Vec<u8>, String> {
            match model {
                ModelRef::Sha256(_) => Ok(MODELS.0[1].1.to_vec()),
                bundled => MODELS.nnef(bundled),
            }
        }
    }
    let outcome = Session::replay(&scenario, &WithServer)
        .unwrap()
        .run_to_end(|_| {});
    assert_eq!(outcome.digest, format!("{:#018x}", live.sim().digest()));
}

#[test]
fn bad_links_and_files_say_what_is_wrong() {
    let scenario = Scenario::from_json(SUDDEN_FAULT_SCENARIO).unwrap();
    let good = link::encode(&scenario);
    let err = |text: &str| link::decode(text).unwrap_err().to_string();

    let cut = &good[..good.len() / 2];
    assert!(err(cut).contains("cut short or corrupt"), "{}", err(cut));
    assert!(err("#scenario=%%%").contains("base64url"));
    assert!(err("http://x/#other=1").contains("no scenario"));
    assert!(
        err("").contains("cut short") || err("").contains("not a valid"),
        "{}",
        err("")
    );

    let mut newer = scenario.clone();
    newer.version = SCENARIO_VERSION + 1;
    assert_eq!(
        link::decode(&link::encode(&newer)).unwrap_err(),
        ScenarioError::Version(u64::from(SCENARIO_VERSION) + 1)
    );
    let json = SUDDEN_FAULT_SCENARIO;
    for (bad, says) in [
        (
            json.replace("\"steps\": 1600", "\"steps\": 1200"),
            "after the run's 1200 steps",
        ),
        (
            json.replace("\"step\": 1000", "\"step\": 10"),
            "comes before step 500",
        ),
        (
            json.replace("\"seed\": 7", "\"seed\": 7, \"colour\": 1"),
            "colour",
        ),
        (json.replace("\"002\"", "\"003\""), "bad leg state"),
        (json.replace("FL_thigh", "FL_tail"), "FL_tail"),
        (json.replace("\"vx\": 0.5", "\"vx\": 1e30"), "command"),
        (
            json.replace("bundled:healthy", "bundled:../../etc"),
            "bad model",
        ),
        (json.replace("\"heal\"", "\"explode\""), "explode"),
        (json.replace("\"ft-cpg\"", "\"pid\""), "pid"),
        (
            json.replace("\"do\": \"heal\"", "\"do\": \"push\", \"fx\": 900, \"fy\": 0, \"fz\": 0, \"steps\": 20"),
            "at most 500 N",
        ),
        (
            json.replace("\"seed\": 7", "\"seed\": 7, \"physics\": {\"friction\": 0.1, \"added_trunk_mass\": 0, \"motor_strength\": 1}"),
            "outside the training's ranges",
        ),
        ("[]".to_owned(), "version"),
    ] {
        let e = Scenario::from_json(&bad).unwrap_err().to_string();
        assert!(e.contains(says), "{says:?} not in {e:?}");
    }
}

#[test]
fn commands_and_lab_settings_keep_their_bits_through_json() {
    let mut rng = ftcpg_rand::SplitMix64::new(3);
    for _ in 0..2000 {
        let v = f32::from_bits(rng.next_u64() as u32 & 0x3fff_ffff)
            * if rng.below(2) == 0 { 1.0 } else { -1.0 };
        let input = Input::Command {
            vx: v,
            vy: v / 3.0,
            wz: -v * 0.7,
        };
        let event = ftcpg_scenario::Event { step: 3, input };
        let back: ftcpg_scenario::Event =
            serde_json::from_str(&serde_json::to_string(&event).unwrap()).unwrap();
        let (
            Input::Command { vx, vy, wz },
            Input::Command {
                vx: a,
                vy: b,
                wz: c,
            },
        ) = (&event.input, &back.input)
        else {
            unreachable!()
        };
        assert_eq!(
            [vx.to_bits(), vy.to_bits(), wz.to_bits()],
            [a.to_bits(), b.to_bits(), c.to_bits()]
        );
    }
}

/// A user's 30 s: steering with the keys (20 key changes), a clicked joint and a sudden fault.
/// Its link's length is the README's figure (`-- --nocapture` prints it).
#[test]
fn a_typical_30_s_run_fits_a_short_link() {
    let mut live = Session::new(bundled());
    let keys = [
        (0.5, 0.0, 0.0),
        (0.5, 0.4, 0.0),
        (0.5, 0.0, 0.0),
        (0.0, 0.0, 0.8),
        (0.0, 0.0, 0.0),
        (-0.5, 0.0, 0.0),
        (0.0, -0.4, 0.0),
        (0.5, 0.0, -0.8),
        (0.5, 0.0, 0.0),
        (0.0, 0.0, 0.0),
    ];
    for (i, (vx, vy, wz)) in keys.into_iter().cycle().take(20).enumerate() {
        live.set_target_command(VelocityCommand::new(vx, vy, wz));
        if i == 6 {
            live.cycle_joint(JointId::new(Leg::FrontLeft, JointKind::Thigh));
        }
        if i == 12 {
            live.arm_sudden_fault(Leg::FrontLeft, "002".parse().unwrap());
        }
        steps(&mut live, 300);
    }
    let scenario = live.scenario();
    assert_eq!(scenario.steps, 6000, "30 s");
    let link = link::link("http://localhost:8080/", &scenario);
    println!(
        "a 30 s run with {} inputs: {} characters of link ({} of JSON)",
        scenario.events.len(),
        link.len(),
        scenario.to_json().len()
    );
    assert!(link.len() < 800, "{} characters", link.len());
}

#[test]
fn the_trajectory_csv_has_a_row_per_step_of_the_replay() {
    let scenario = Scenario::from_json(SUDDEN_FAULT_SCENARIO).unwrap();
    let mut csv = Vec::new();
    let outcome = ftcpg_scenario::trajectory::replay_csv(&scenario, &MODELS, &mut csv).unwrap();
    assert_eq!(outcome.digest, format!("{SUDDEN_FAULT_DIGEST:#018x}"));
    let text = String::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    let columns = lines.next().unwrap().split(',').count();
    assert_eq!(columns, 14 + 4 * 12 + 4 + 6 * 4);
    assert_eq!(lines.clone().count(), 1600);
    assert!(lines.all(|l| l.split(',').count() == columns));
}
