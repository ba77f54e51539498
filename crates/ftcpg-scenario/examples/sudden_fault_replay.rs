//! Replays the pinned sudden-fault scenario with the shipped FL models and fails when its
//! digest differs from the pinned one; built for wasm32-wasip1 by `cargo xtask test` to
//! compare wasm with native.

use ftcpg_scenario::Scenario;
use ftcpg_scenario::Session;
use ftcpg_scenario::reference::{
    NamedModels, SHIPPED_FL_MODELS, SUDDEN_FAULT_DIGEST, SUDDEN_FAULT_SCENARIO,
};

const MODELS: NamedModels<'static> = SHIPPED_FL_MODELS;

fn main() {
    let scenario = Scenario::from_json(SUDDEN_FAULT_SCENARIO).expect("the pinned scenario reads");
    let mut session = Session::replay(&scenario, &MODELS).expect("the shipped models load");
    let outcome = session.run_to_end(|_| {});
    println!(
        "{} after {} steps (fell: {}, {:.2} m)",
        outcome.digest, outcome.steps, outcome.fell, outcome.distance_m
    );
    if outcome.digest != format!("{SUDDEN_FAULT_DIGEST:#018x}") {
        eprintln!(
            "sudden-fault scenario digest {} differs from the pinned {SUDDEN_FAULT_DIGEST:#018x}",
            outcome.digest
        );
        std::process::exit(1);
    }
}
