//! Project tasks: `cargo xtask test` runs every check CI runs; `cargo xtask bench-sim` runs the
//! simulation benchmarks natively, in wasm under Node, and beside MuJoCo when it is installed.

mod api_check;
mod bench;
mod bench_server;
mod bench_web;
mod browser;
mod disk;
#[cfg(test)]
mod module_cycles;
mod profile_web;
mod serve_process;
mod stages;
mod tasks;
mod web;

use std::process::ExitCode;

const USAGE: &str =
    "usage: cargo xtask <serve | test | build-web | bench-sim | bench-server | bench-web | profile-web | wasm-check | api-check>
  serve       builds the playground for the browser and a release ftcpg, then runs
              `ftcpg serve` (playground, model registry, training jobs) on
              http://127.0.0.1:8080/ (--no-build; --wasm-opt runs binaryen's wasm-opt,
              slow and not smaller once gzipped; other options go to ftcpg serve,
              e.g. --port N, --data-dir DIR)
  build-web   only the browser bundle, into target/playground (--wasm-opt)
  test        formatting, clippy (native and wasm rules), all tests, the wasm32 builds, the
              native/wasm determinism check, the API conformance run and the browser tests
              (headless Chromium); installs the wasm targets, chromium, npm tools and
              schemathesis if missing; prints each stage's time
  bench-sim   physics speed: rapier settings, parallel scaling, wasm/native, MuJoCo ratio
  bench-server  server load on loopback with a job running (wrk, 50 SSE subscribers)
  bench-web   the playground in headless Chromium: first frame, frame time at 1280x720 and
              the app's CPU per frame part by part, tick cost per controller, gzipped
              bundle size (--baseline REV, repeatable: REV's bundle too, in alternating rounds)
  profile-web the same page under the DevTools profiler, with wasm function names: the
              functions with the most self and inclusive time per frame
  wasm-check  only the wasm32 builds and the determinism digest under Node
  api-check   only the API conformance run: schemathesis (every check) against ftcpg serve";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("test") => tasks::test(),
        Some("serve") => web::serve(&args[1..]),
        Some("build-web") => web::build_web(args.iter().any(|a| a == "--wasm-opt")).map(|_| ()),
        Some("bench-sim") => bench::bench_sim(&args[1..]),
        Some("bench-server") => bench_server::bench_server(),
        Some("bench-web") => bench_web::bench_web(&args[1..]),
        Some("profile-web") => profile_web::profile_web(&args[1..]),
        Some("wasm-check") => tasks::wasm_check(),
        Some("api-check") => api_check::api_conformance(),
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
