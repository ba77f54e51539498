use super::*;

#[test]
fn every_kind_tiles_its_vectors_and_round_trips() {
    let env = EnvConfig::default();
    for kind in ModelKind::ALL {
        let i = PolicyInterface::new(kind, Some(Leg::HindRight), &env, "00");
        assert_eq!((i.input.size, i.output.size), kind.dims(), "{kind}");
        for v in [&i.input, &i.output] {
            let mut next = 0;
            for f in &v.fields {
                assert_eq!(f.start, next, "{kind}: {}", f.name);
                next = f.end;
            }
            assert_eq!(next, v.size, "{kind}");
        }
        let json = serde_json::to_string(&i).unwrap();
        assert_eq!(serde_json::from_str::<PolicyInterface>(&json).unwrap(), i);
    }
    let fault = PolicyInterface::new(ModelKind::Fault, Some(Leg::HindRight), &env, "00");
    assert_eq!(fault.mismatch(106, 24), None);
    assert!(fault.mismatch(73, 12).unwrap().contains("106 → 24"));
    assert_eq!(fault.rates.decimation, 4);
    assert_eq!(fault.joints[0], "FL_hip");
}

#[test]
fn differences_name_each_part_that_would_run_the_network_wrongly() {
    let expected = PolicyInterface::expected(ModelKind::Fault, Some(Leg::HindRight));
    assert_eq!(expected.robot.sha256.len(), 64);
    let mut same = expected.clone();
    same.input.fields[0].meaning = "reworded".into();
    same.output.scaling = "reworded too".into();
    assert!(same.differences(&expected).is_empty());

    let mut wrong = expected.clone();
    wrong.pd.kp = 31.0;
    wrong.rates.decimation = 10;
    wrong.joints.swap(0, 1);
    wrong.leg = Some(Leg::FrontLeft);
    wrong.input.fields.swap(0, 1);
    wrong.robot.sha256 = "00".into();
    let found = wrong.differences(&expected);
    let parts: Vec<&str> = found.iter().map(|d| d.split(':').next().unwrap()).collect();
    assert_eq!(
        parts,
        ["leg", "input", "joints", "pd", "rates", "robot.sha256"],
        "{found:#?}"
    );
    assert!(found[3].contains("\"kp\":31.0"), "{}", found[3]);
    let healthy = PolicyInterface::expected(ModelKind::Healthy, None);
    let found = healthy.differences(&expected);
    assert!(found.iter().any(|d| d.starts_with("kind")));
    assert!(found.iter().any(|d| d.starts_with("input")));
}
