//! The checks behind `cargo xtask test`.

use std::path::PathBuf;
use std::process::Command;

use anyhow::{Context, Result, bail};

/// Crates that the browser runs: they must build for wasm32 and obey the wasm clippy rules.
pub const WASM_SAFE: &[&str] = &[
    "ftcpg-robot",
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
    run_with_env::<&str>(program, args, &[])
}

pub fn run_with_env<V: AsRef<std::ffi::OsStr>>(
    program: &str,
    args: &[&str],
    env: &[(&str, V)],
) -> Result<()> {
    eprintln!("+ {program} {}", args.join(" "));
    let status = Command::new(program)
        .args(args)
        .envs(env.iter().map(|(k, v)| (k, v)))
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

/// What `cargo clippy -- -D warnings` gives cargo (clippy-driver as the workspace's rustc,
/// the lint arguments joined by its separator), for a build that also compiles: the
/// workspace's crates are linted as they are built, dependencies are built as usual. Every
/// native workspace build of `cargo xtask test` runs with it, so that none rebuilds another's
/// crates (cargo keeps the wrapper in their fingerprints).
pub fn linted_build_env() -> Result<[(&'static str, String); 2]> {
    // Beside the toolchain's cargo that runs xtask, where `cargo clippy` finds it too.
    let driver = match std::env::var_os("CARGO") {
        Some(cargo) => PathBuf::from(cargo).with_file_name("clippy-driver"),
        None => PathBuf::from(output("rustc", &["--print", "sysroot"])?.trim())
            .join("bin/clippy-driver"),
    };
    if !driver.exists() {
        bail!(
            "no clippy-driver in {}: rust-toolchain.toml's clippy component is missing",
            driver.display()
        );
    }
    Ok([
        (
            "RUSTC_WORKSPACE_WRAPPER",
            driver.to_str().context("utf-8 path")?.to_owned(),
        ),
        (
            "CLIPPY_ARGS",
            "-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__".to_owned(),
        ),
    ])
}

/// Runs `cargo test`, echoing its output, and returns the (passed, failed) totals of its
/// `test result:` lines.
fn cargo_test<V: AsRef<std::ffi::OsStr>>(args: &[&str], env: &[(&str, V)]) -> Result<(u64, u64)> {
    use std::io::{BufRead, BufReader};
    eprintln!("+ cargo {}", args.join(" "));
    let mut child = Command::new("cargo")
        .args(args)
        .envs(env.iter().map(|(k, v)| (k, v)))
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
    let mut stages = crate::stages::Stages::new();
    stages.run("fmt", || run("cargo", &["fmt", "--all", "--", "--check"]))?;
    // Clippy lints the workspace while the tests are built, instead of in a check pass of its
    // own that type-checks every dependency once more (a third of a cold run's time).
    let linted = linted_build_env()?;
    // Not `--all-targets`: that builds the examples a second time, as tests.
    stages.run("build every target, linted (clippy-driver)", || {
        run_with_env("cargo", &["test", "--workspace", "--no-run"], &linted)?;
        run_with_env(
            "cargo",
            &["test", "--workspace", "--benches", "--no-run"],
            &linted,
        )
    })?;
    let (passed, failed) = stages.run("cargo test --workspace", || {
        cargo_test(&["test", "--workspace"], &linted)
    })?;
    // The vendored rapier3d (vendor/README.md) is outside the workspace: its patch's tests and
    // the multibody tests around them.
    let (vendored, _) = stages.run("vendored rapier3d tests", || {
        cargo_test(
            &[
                "test",
                "--manifest-path",
                "vendor/rapier3d/Cargo.toml",
                "--target-dir",
                "target/vendor",
                "--lib",
                "--features",
                "enhanced-determinism",
                "multibody",
            ],
            &[] as &[(&str, &str)],
        )
    })?;
    let passed = passed + vendored;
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
    // The closing line CI reads: every cargo test binary's totals, the wasm determinism
    // check, and the browser test.
    println!("tests: {} passed, {failed} failed", passed + 1 + browser);
    Ok(())
}
