//! The checks behind `cargo xtask test`.

use std::path::PathBuf;
use std::process::Command;

use anyhow::{Context, Result, bail};

/// Crates that the browser runs: they must build for wasm32 and obey the wasm clippy rules.
pub const WASM_SAFE: &[&str] = &[
    "ftcpg-robot",
    "ftcpg-rand",
    "ftcpg-schema",
    "ftcpg-cpg",
    "ftcpg-sim",
    "ftcpg-env",
    "ftcpg-nn",
    "ftcpg-control",
    "ftcpg-scenario",
];
/// Crates that must never reach the wasm-safe ones.
const NATIVE_ONLY_DEPS: &[&str] = &["rayon", "tokio", "axum", "tract-onnx", "clap"];

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace")
        .to_path_buf()
}

/// Runs a command in the workspace root, echoing it, and fails on a non-zero exit.
pub fn run(program: &str, args: &[&str]) -> Result<()> {
    run_with_env(program, args, &[])
}

pub fn run_with_env(program: &str, args: &[&str], env: &[(&str, &str)]) -> Result<()> {
    eprintln!("+ {program} {}", args.join(" "));
    let status = Command::new(program)
        .args(args)
        .envs(env.iter().copied())
        .current_dir(root())
        .status()
        .with_context(|| format!("cannot start {program}"))?;
    if !status.success() {
        bail!("`{program} {}` failed with {status}", args.join(" "));
    }
    Ok(())
}

pub fn output(program: &str, args: &[&str]) -> Result<String> {
    let out = Command::new(program)
        .args(args)
        .current_dir(root())
        .output()
        .with_context(|| format!("cannot start {program}"))?;
    if !out.status.success() {
        bail!(
            "`{program} {}` failed with {}: {}",
            args.join(" "),
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(String::from_utf8(out.stdout)?)
}

/// Installs the wasm targets listed in rust-toolchain.toml when rustup has not yet.
pub fn ensure_wasm_targets() -> Result<()> {
    let installed = output("rustup", &["target", "list", "--installed"]).unwrap_or_default();
    for target in ["wasm32-unknown-unknown", "wasm32-wasip1"] {
        if !installed.lines().any(|l| l.trim() == target) {
            run("rustup", &["target", "add", target])?;
        }
    }
    Ok(())
}

fn package_args(flag_each: &str) -> Vec<&str> {
    WASM_SAFE.iter().flat_map(|p| [flag_each, *p]).collect()
}

/// Builds `example` of `package` for wasm32-wasip1 (release) and returns the .wasm's path.
pub fn build_wasi_example(package: &str, example: &str) -> Result<PathBuf> {
    run(
        "cargo",
        &[
            "build",
            "--release",
            "--target",
            "wasm32-wasip1",
            "-p",
            package,
            "--example",
            example,
        ],
    )?;
    Ok(root().join(format!(
        "target/wasm32-wasip1/release/examples/{example}.wasm"
    )))
}

/// The wasm-safe crates build for the browser, follow the wasm clippy rules, pull in no
/// native-only dependency, and replay the pinned scenario bit for bit under Node.
pub fn wasm_check() -> Result<()> {
    ensure_wasm_targets()?;
    let mut args = vec!["clippy", "--target", "wasm32-unknown-unknown"];
    args.extend(package_args("-p"));
    args.extend(["--", "-D", "warnings"]);
    let conf = root().join("xtask/clippy-wasm");
    run_with_env(
        "cargo",
        &args,
        &[("CLIPPY_CONF_DIR", conf.to_str().expect("utf-8 path"))],
    )?;

    for package in WASM_SAFE {
        let tree = output(
            "cargo",
            &[
                "tree",
                "-p",
                package,
                "--target",
                "wasm32-unknown-unknown",
                "-e",
                "normal",
                "--prefix",
                "none",
            ],
        )?;
        for dep in NATIVE_ONLY_DEPS {
            if tree
                .lines()
                .any(|l| l.split_whitespace().next() == Some(dep))
            {
                bail!("{package} depends on {dep} when built for wasm32; it must stay wasm-safe");
            }
        }
    }

    // The examples exit non-zero when their digest differs from the pinned one: the
    // simulation alone, then FT-CPG's three networks driving it.
    for (package, example) in [
        ("ftcpg-sim", "scenario"),
        ("ftcpg-control", "ft_cpg_scenario"),
        ("ftcpg-scenario", "sudden_fault_replay"),
    ] {
        let wasm = build_wasi_example(package, example)?;
        let runner = root().join("tests/wasi/wasi-run.mjs");
        run(
            "node",
            &[
                "--no-warnings",
                runner.to_str().expect("utf-8"),
                wasm.to_str().expect("utf-8"),
            ],
        )?;
    }
    eprintln!(
        "wasm32 determinism digests (simulation, FT-CPG, the sudden-fault scenario) match the pinned native ones"
    );
    Ok(())
}

/// Runs `cargo test`, echoing its output, and returns the (passed, failed) totals of its
/// `test result:` lines.
fn cargo_test(args: &[&str]) -> Result<(u64, u64)> {
    use std::io::{BufRead, BufReader};
    eprintln!("+ cargo {}", args.join(" "));
    let mut child = Command::new("cargo")
        .args(args)
        .current_dir(root())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .context("cannot start cargo")?;
    let (mut passed, mut failed) = (0, 0);
    for line in BufReader::new(child.stdout.take().expect("piped stdout")).lines() {
        let line = line?;
        println!("{line}");
        if let Some(rest) = line.strip_prefix("test result: ") {
            // "ok. 5 passed; 0 failed; 0 ignored; ..."
            for part in rest.split(';') {
                let mut words = part.split_whitespace().rev();
                let (word, n) = (
                    words.next(),
                    words.next().and_then(|n| n.parse::<u64>().ok()),
                );
                match (word, n) {
                    (Some("passed"), Some(n)) => passed += n,
                    (Some("failed"), Some(n)) => failed += n,
                    _ => {}
                }
            }
        }
    }
    let status = child.wait()?;
    if !status.success() {
        println!("tests: {passed} passed, {failed} failed");
        bail!("`cargo {}` failed with {status}", args.join(" "));
    }
    Ok((passed, failed))
}

pub fn test() -> Result<()> {
    crate::disk::check(&root())?;
    let mut stages = crate::stages::Stages::new();
    stages.run("fmt", || run("cargo", &["fmt", "--all", "--", "--check"]))?;
    stages.run("clippy (native, all targets)", || {
        run(
            "cargo",
            &[
                "clippy",
                "--workspace",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ],
        )
    })?;
    let (passed, failed) = stages.run("cargo test --workspace (build and run)", || {
        cargo_test(&["test", "--workspace"])
    })?;
    // The vendored crates (vendor/README.md) are outside the workspace: rapier3d's patch's tests
    // and the multibody tests around them.
    let (vendored, _) = stages.run("vendored rapier3d tests", || {
        cargo_test(&[
            "test",
            "--manifest-path",
            "vendor/rapier3d/Cargo.toml",
            "--target-dir",
            "target/vendor",
            "--lib",
            "--features",
            "enhanced-determinism",
            "multibody",
        ])
    })?;
    // The vendored gemm-common's one change, blocking a product's depth for the built-in L1.
    let (vendored_gemm, _) = stages.run("vendored gemm-common tests", || {
        cargo_test(&[
            "test",
            "--manifest-path",
            "vendor/gemm-common/Cargo.toml",
            "--target-dir",
            "target/vendor",
            "--lib",
            "--features",
            "fixed-depth-blocking",
        ])
    })?;
    let passed = passed + vendored + vendored_gemm;
    stages.run(
        "API conformance (schemathesis)",
        crate::api_check::api_conformance,
    )?;
    stages.run(
        "wasm32: clippy, wasi builds, digests under Node",
        wasm_check,
    )?;
    // The playground itself is not on the deterministic path, so ordinary clippy rules.
    stages.run("clippy (the playground for wasm32)", || {
        run(
            "cargo",
            &[
                "clippy",
                "-p",
                "ftcpg-app",
                "--target",
                "wasm32-unknown-unknown",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ],
        )
    })?;
    let browser = crate::browser::browser_tests(&mut stages)?;
    eprintln!("{}", stages.table());
    // The closing line CI reads: every cargo test binary's totals, the API conformance run,
    // the wasm determinism check, and the browser test.
    println!("tests: {} passed, {failed} failed", passed + 2 + browser);
    Ok(())
}
