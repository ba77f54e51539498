//! Prints the pinned determinism digest, or times the reference trot; built for wasm32-wasip1
//! by `cargo xtask test` and `cargo xtask bench-sim` to compare wasm with native.

use ftcpg_robot::RobotSpec;
use ftcpg_sim::reference::{
    DETERMINISM_DIGEST, DETERMINISM_STEPS, determinism_digest, reference_trot,
};
use ftcpg_sim::{SimConfig, Simulation};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    match args.get(1).map(String::as_str) {
        Some("bench") => {
            let steps: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(4000);
            let config = SimConfig::default();
            let mut sim = Simulation::new(RobotSpec::go1(), config, 0).expect("valid config");
            let start = std::time::Instant::now();
            for k in 0..steps {
                sim.step(&reference_trot(k as f32 * config.dt));
            }
            let us = start.elapsed().as_secs_f64() * 1e6 / steps as f64;
            println!("{us:.2}");
        }
        _ => {
            let digest = determinism_digest(DETERMINISM_STEPS);
            println!("{digest:016x}");
            if digest != DETERMINISM_DIGEST {
                eprintln!(
                    "determinism digest {digest:016x} differs from the pinned {DETERMINISM_DIGEST:016x}"
                );
                std::process::exit(1);
            }
        }
    }
}
