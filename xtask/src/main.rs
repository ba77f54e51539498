//! Project tasks: `cargo xtask test` runs every check CI runs; `cargo xtask bench-sim` runs the
//! simulation benchmarks natively, in wasm under Node, and beside MuJoCo when it is installed.

mod bench;
mod tasks;

use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask <test | bench-sim | wasm-check>
  test        formatting, clippy (native and wasm rules), all tests, the wasm32 builds and the
              native/wasm determinism check; installs the wasm targets if missing
  bench-sim   physics speed: rapier settings, parallel scaling, wasm/native, MuJoCo ratio
  wasm-check  only the wasm32 builds and the determinism digest under Node";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("test") => tasks::test(),
        Some("bench-sim") => bench::bench_sim(&args[1..]),
        Some("wasm-check") => tasks::wasm_check(),
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            Ok(())
        }
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e:#}");
            ExitCode::FAILURE
        }
    }
}
