//! The pinned FT-CPG scenario natively; `cargo xtask test` replays it in wasm under Node.

use ftcpg_control::reference::{FT_CPG_DIGEST, ft_cpg_digest};

fn shipped(name: &str) -> Vec<u8> {
    let path = format!(
        "{}/../../models/{name}/policy.nnef.tar",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn the_ft_cpg_scenario_gives_the_pinned_digest_and_names_the_fault() {
    let run = || {
        ft_cpg_digest(
            &shipped("healthy"),
            &shipped("fault_FL"),
            &shipped("discriminator_FL"),
        )
        .unwrap()
    };
    let (digest, estimate) = run();
    assert_eq!(
        run(),
        (digest, estimate),
        "the same inputs must replay the same"
    );
    // FL calf power loss: (z_hip, z_thigh, z_calf) = (0, 0, 2).
    assert_eq!(
        estimate, 2,
        "the discriminator should name the powerless calf"
    );
    assert_eq!(digest, FT_CPG_DIGEST, "digest {digest:#018x}");
}
