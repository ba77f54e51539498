//! The pinned determinism scenario, and replays after reset.

use crate::common;

use common::{DT, sim, trot};
use ftcpg_sim::TerrainKind;
use ftcpg_sim::reference::{DETERMINISM_DIGEST, DETERMINISM_STEPS, determinism_digest};

#[test]
fn the_pinned_scenario_gives_the_pinned_digest() {
    // The wasm32 build must print the same value: `cargo xtask test` runs it under Node.
    assert_eq!(determinism_digest(DETERMINISM_STEPS), DETERMINISM_DIGEST);
}

#[test]
fn reset_replays_a_seed_bit_for_bit() {
    let run = |sim: &mut ftcpg_sim::Simulation| {
        let mut gait = trot();
        for _ in 0..300 {
            sim.step(&gait.step(DT));
        }
        sim.digest()
    };
    let mut a = sim(TerrainKind::PAPER_ROUGH, 5);
    let first = run(&mut a);
    a.reset(5);
    assert_eq!(run(&mut a), first);
    a.reset(6);
    assert_ne!(run(&mut a), first, "another seed makes another terrain");
}
