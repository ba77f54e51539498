use super::*;

#[test]
fn protocol_onsets_fall_in_every_segment_at_spread_phases() {
    let onsets: Vec<f32> = (0..300)
        .map(|r| FaultOnset::Protocol.seconds(&RobotDraw::new(1000, r), r))
        .collect();
    for (r, t) in onsets.iter().enumerate() {
        let base = PROTOCOL_ONSETS[r % 3];
        assert!((base..base + ONSET_SPREAD_SECONDS).contains(t), "{r}: {t}");
    }
    // Spread over the whole gait period, and another seed draws other phases.
    let phases: Vec<f32> = (0..300)
        .map(|r| onsets[r] - PROTOCOL_ONSETS[r % 3])
        .collect();
    assert!(phases.iter().any(|p| *p < 0.1) && phases.iter().any(|p| *p > 0.4));
    assert_ne!(
        FaultOnset::Protocol.seconds(&RobotDraw::new(1001, 0), 0),
        onsets[0]
    );
    assert_eq!(FaultOnset::At(5.0).seconds(&RobotDraw::new(3, 7), 7), 5.0);
}

#[test]
fn survival_intervals_are_wilsons() {
    // 100/100: the lower end is n / (n + z²); 97/100 as published Wilson tables give it.
    let [lo, hi] = wilson_interval_pct(97, 100);
    assert!(
        (lo - 91.548).abs() < 0.01 && (hi - 98.975).abs() < 0.01,
        "{lo} {hi}"
    );
    let [lo, hi] = wilson_interval_pct(100, 100);
    assert!((lo - 96.301).abs() < 0.01 && hi == 100.0, "{lo} {hi}");
    assert_eq!(wilson_interval_pct(0, 0), [0.0, 100.0]);
    assert_eq!(wilson_interval_pct(0, 10)[0], 0.0);
}

#[test]
fn recovery_percentiles_are_nearest_rank() {
    let runs: Vec<RobotRun> = (1..=20)
        .map(|k| RobotRun {
            survived: true,
            sq: [0.0; 3],
            samples: 1,
            recovery: (k <= 19).then_some(k as f32 * 0.1),
            fall: None,
        })
        .collect();
    let refs: Vec<&RobotRun> = runs.iter().collect();
    let r = recovery_of(&refs);
    assert_eq!((r.recovered, r.robots), (19, 20));
    let close = |a: Option<f64>, b: f64| (a.unwrap() - b).abs() < 1e-6;
    assert!(close(r.median_seconds, 1.0), "{:?}", r.median_seconds);
    assert!(close(r.p95_seconds, 1.9), "{:?}", r.p95_seconds);
    assert!(close(r.max_seconds, 1.9));
}

#[test]
fn the_command_schedule_is_the_papers() {
    assert_eq!(
        protocol_command(0.0, [1.0, -1.0, -1.0]),
        VelocityCommand::new(0.5, 0.0, 0.0)
    );
    assert_eq!(
        protocol_command(4.99, [-1.0, 1.0, 1.0]),
        VelocityCommand::new(-0.5, 0.0, 0.0)
    );
    assert_eq!(
        protocol_command(5.0, [-1.0, 1.0, -1.0]),
        VelocityCommand::new(0.0, 0.4, 0.0)
    );
    assert_eq!(
        protocol_command(14.99, [1.0, 1.0, -1.0]),
        VelocityCommand::new(0.0, 0.0, -0.6)
    );
}

#[test]
fn groups_pool_robots_and_steps_across_states() {
    // (robots, survived, Σ squared error per axis, samples): 3 of 4 and 6 of 6 survive; the
    // RMSE pools both states' 200 steps, so v_x is √(4/200), v_y and ω_z √(9/200).
    let g = group(
        Some(2),
        &[(4, 3, [4.0, 1.0, 0.0], 100), (6, 6, [0.0, 8.0, 9.0], 100)],
    );
    assert_eq!((g.faulty_joints, g.states), (Some(2), 2));
    assert!((g.survival_pct - 90.0).abs() < 1e-12);
    let [lo, hi] = g.survival_ci95_pct.unwrap();
    assert!(
        (lo - 59.585).abs() < 1e-3 && (hi - 98.212).abs() < 1e-3,
        "{lo} {hi}"
    );
    let expected = [0.141_421_356, 0.212_132_034, 0.212_132_034];
    for (axis, (r, e)) in g.rmse.iter().zip(expected).enumerate() {
        assert!((r - e).abs() < 1e-8, "axis {axis}: {r}");
    }
    assert!((g.rmse_avg - 0.188_561_808).abs() < 1e-8, "{}", g.rmse_avg);
}

#[test]
fn the_shipped_fl_pair_evaluates_to_its_pinned_report() {
    // Two states × two robots on the sudden-fault protocol with randomised robots: a change
    // to the protocol's draws, the controller or the physics changes this digest. Re-pin only
    // with the reason in the commit.
    let models = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let factory = crate::ControllerFactory::new(&crate::ControllerSetup::FtCpg {
        healthy: models.join("healthy"),
        fault: models.join("fault_FL"),
        leg_state: crate::LegStateFrom::Discriminator(models.join("discriminator_FL")),
        leg: Leg::FrontLeft,
        residual: true,
        fault_cpg: true,
    })
    .expect("the shipped FL models load");
    let spec = EvalSpec {
        robots: 2,
        seed: crate::TEST_SEED,
        leg: Leg::FrontLeft,
        states: vec!["000".parse().unwrap(), "202".parse().unwrap()],
        terrain: TerrainKind::Rough { amplitude: 0.04 },
        onset: Some(FaultOnset::Protocol),
        command: None,
        randomize: true,
    };
    let report = evaluate("ft-cpg", factory.as_fn(), &spec).unwrap();
    let json = serde_json::to_string(&report).unwrap();
    let mut digest = ftcpg_sim::StateDigest::default();
    digest.add_bytes(json.as_bytes());
    assert_eq!(
        digest.value(),
        7_747_303_174_080_241_857,
        "the report moved: {json}"
    );
}
