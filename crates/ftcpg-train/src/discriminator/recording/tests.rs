use ftcpg_nn::{MlpWeights, write_nnef};
use ftcpg_robot::Leg;

use super::*;

fn policy(inputs: usize, outputs: usize, bias: f32) -> Vec<u8> {
    write_nnef(&MlpWeights::single_layer(
        inputs,
        0.005,
        vec![bias; outputs],
    ))
    .unwrap()
}

/// Records (or reuses) `steps` of `config`'s walking in `dir`, with what it said.
fn recorded(config: &DiscriminatorConfig, dir: &Path, seed: u64) -> (LegStateData, Vec<String>) {
    let mut said = Vec::new();
    let data = recorded_data(config, dir, TRAIN_DATA_FILE, 30, seed, None, &mut |m| {
        said.push(m.to_owned())
    })
    .unwrap();
    (data, said)
}

fn fresh(config: &DiscriminatorConfig, seed: u64) -> LegStateData {
    let walkers = load_walkers(config).unwrap();
    let d = &config.discriminator;
    record(
        config.env,
        &walkers,
        d.num_envs,
        30,
        d.sudden_fraction,
        seed,
        None,
    )
    .unwrap()
}

#[test]
fn a_recording_is_reused_only_by_the_recipe_that_made_it() {
    let tmp = tempfile::tempdir().unwrap();
    let (healthy, fault) = (tmp.path().join("h.nnef.tar"), tmp.path().join("f.nnef.tar"));
    std::fs::write(&healthy, policy(73, 12, 0.1)).unwrap();
    std::fs::write(&fault, policy(106, 24, 0.1)).unwrap();
    let config = DiscriminatorConfig::smoke(Leg::HindRight, &healthy, &fault);
    let dir = tmp.path().join("run");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(TRAIN_DATA_FILE);

    let (first, said) = recorded(&config, &dir, 1);
    assert!(said.is_empty(), "{said:?}");
    let written = std::fs::read(&file).unwrap();
    let (again, said) = recorded(&config, &dir, 1);
    assert!(said.is_empty(), "its own recipe reuses the file: {said:?}");
    assert_eq!(again, first);
    assert_eq!(
        std::fs::read(&file).unwrap(),
        written,
        "and leaves it as it was"
    );

    // Each of these records again, and trains on what its own recipe records.
    let mut other_env = config.clone();
    other_env.env.commands.vx = 0.3;
    let mut other_recorder = config.clone();
    other_recorder.discriminator.sudden_fraction = 0.0;
    let cases: [(&str, &DiscriminatorConfig, u64); 3] = [
        ("another seed", &config, 2),
        ("another env", &other_env, 1),
        ("another recorder setting", &other_recorder, 1),
    ];
    for (what, c, seed) in cases {
        std::fs::write(&file, &written).unwrap();
        let (data, said) = recorded(c, &dir, seed);
        assert!(
            said.len() == 1 && said[0].contains("recorded by another recipe"),
            "{what}: {said:?}"
        );
        assert_eq!(data, fresh(c, seed), "{what}");
        assert_ne!(data, first, "{what}");
    }

    // The same path with other weights is another recipe too.
    std::fs::write(&file, &written).unwrap();
    std::fs::write(&fault, policy(106, 24, 0.3)).unwrap();
    let (data, said) = recorded(&config, &dir, 1);
    assert!(said[0].contains("another recipe"), "{said:?}");
    assert_eq!(data, fresh(&config, 1));

    // A bare recording, as the recorder wrote before recipes, is not trained on.
    std::fs::write(&file, bincode::serialize(&first).unwrap()).unwrap();
    let (_, said) = recorded(&config, &dir, 1);
    assert!(
        said[0].contains("not a recording this build reads"),
        "{said:?}"
    );
}
