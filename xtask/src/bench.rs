//! `cargo xtask bench-sim`: every simulation speed figure in one run, as ratios.

use std::process::Command;

use anyhow::{Context, Result};

use crate::tasks::{ensure_wasm_targets, output, root, run};

/// µs per step of the reference trot from the `scenario` example, natively or in wasm.
fn scenario_us(wasm: bool) -> Result<f64> {
    let text = if wasm {
        let runner = root().join("tests/wasi/wasi-run.mjs");
        let module = root().join("target/wasm32-wasip1/release/examples/scenario.wasm");
        output(
            "node",
            &[
                "--no-warnings",
                runner.to_str().expect("utf-8"),
                module.to_str().expect("utf-8"),
                "bench",
            ],
        )?
    } else {
        let exe = root().join("target/release/examples/scenario");
        output(exe.to_str().expect("utf-8"), &["bench"])?
    };
    text.trim()
        .parse()
        .with_context(|| format!("scenario bench printed '{}'", text.trim()))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Python with the `mujoco` package: `$FTCPG_MUJOCO_PYTHON`, else `python3` if it imports.
fn mujoco_python() -> Option<String> {
    let python = std::env::var("FTCPG_MUJOCO_PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = Command::new(&python)
        .args(["-c", "import mujoco"])
        .output()
        .ok()?
        .status
        .success();
    ok.then_some(python)
}

/// What `bench-sim` builds natively: the `ftcpg` binary and the simulation's `scenario`
/// example. Two commands, because a target flag (`--example`) limits a build to the targets it
/// names: with both packages in one command, a clean clone got no `ftcpg` binary.
const NATIVE_BUILDS: [&[&str]; 2] = [
    &["build", "--release", "-p", "ftcpg", "--bin", "ftcpg"],
    &[
        "build",
        "--release",
        "-p",
        "ftcpg-sim",
        "--example",
        "scenario",
    ],
];

pub fn bench_sim(extra: &[String]) -> Result<()> {
    ensure_wasm_targets()?;
    for args in NATIVE_BUILDS {
        run("cargo", args)?;
    }
    crate::tasks::build_wasi_example("ftcpg-sim", "scenario")?;

    let ftcpg = root().join("target/release/ftcpg");
    let mut args = vec!["bench", "sim"];
    args.extend(extra.iter().map(String::as_str));
    run(ftcpg.to_str().expect("utf-8"), &args)?;

    let (mut native, mut wasm) = (Vec::new(), Vec::new());
    for _ in 0..3 {
        native.push(scenario_us(false)?);
        wasm.push(scenario_us(true)?);
    }
    let (native, wasm) = (median(native), median(wasm));
    println!(
        "wasm32 (Node WASI) vs native, one robot, ftcpg settings: {wasm:.1} vs {native:.1} us/step = {:.2}x",
        wasm / native
    );

    let Some(python) = mujoco_python() else {
        println!(
            "MuJoCo: not measured (set FTCPG_MUJOCO_PYTHON to a Python with `mujoco`, see bench/mujoco/README.md)"
        );
        return Ok(());
    };
    let dir = root().join("bench/mujoco");
    for model in ["go1_pd_feetonly.xml", "go1_pd.xml"] {
        let ours_before = scenario_us(false)?;
        let out = Command::new(&python)
            .arg("bench2.py")
            .arg(model)
            .env("ONLY_SINGLE", "1")
            .current_dir(&dir)
            .output()
            .context("running the MuJoCo bench")?;
        let ours_after = scenario_us(false)?;
        let text = String::from_utf8_lossy(&out.stdout);
        // "...: single wall A CPU B us/step; rollout wall C CPU D"
        let numbers: Vec<f64> = text
            .split_whitespace()
            .filter_map(|w| w.trim_end_matches(';').parse().ok())
            .collect();
        let Some(&single_cpu) = numbers.get(1) else {
            println!("MuJoCo {model}: could not read '{}'", text.trim());
            continue;
        };
        let ours = 0.5 * (ours_before + ours_after);
        println!(
            "MuJoCo {model}: {single_cpu:.1} us/step (Python loop, CPU) vs ftcpg {ours:.1} us/step: ftcpg takes {:.2}x MuJoCo's time",
            ours / single_cpu
        );
        if let Some(&rollout_cpu) = numbers.get(3) {
            println!(
                "  MuJoCo rollout (C loop, CPU) {rollout_cpu:.1} us/step: ftcpg takes {:.2}x",
                ours / rollout_cpu
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ftcpg_binary_is_built_by_a_command_without_an_example_flag() {
        // Regression: `-p ftcpg -p ftcpg-sim --example scenario` built the example only.
        let builds_ftcpg = NATIVE_BUILDS.iter().any(|args| {
            args.windows(2).any(|w| w == ["--bin", "ftcpg"]) && !args.contains(&"--example")
        });
        assert!(builds_ftcpg, "{NATIVE_BUILDS:?}");
    }
}
