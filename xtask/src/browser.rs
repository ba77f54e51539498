//! The browser tests: wasm-bindgen-test in headless Chrome, and the Playwright end-to-end test
//! against the served bundle. Installs what they need (Debian chromium, npm playwright-core,
//! the wasm-bindgen test runner of the pinned version) when it is missing.

use std::path::PathBuf;
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::serve_process::ServeProcess;
use crate::tasks::{root, run, run_with_env};

const WASM_BINDGEN_VERSION: &str = "0.2.130";

pub fn tools() -> PathBuf {
    root().join("target/tools")
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

/// Debian's chromium and chromedriver (headless Chrome for both tests).
pub fn ensure_chromium() -> Result<()> {
    if PathBuf::from("/usr/bin/chromium").exists()
        && PathBuf::from("/usr/bin/chromedriver").exists()
    {
        return Ok(());
    }
    let (program, prefix): (&str, &[&str]) = if is_root() {
        ("apt-get", &[])
    } else {
        ("sudo", &["apt-get"])
    };
    let with = |args: &[&str]| -> Vec<String> {
        prefix.iter().chain(args).map(|s| s.to_string()).collect()
    };
    let env = [("DEBIAN_FRONTEND", "noninteractive")];
    let update = with(&["update", "-qq"]);
    run_with_env(
        program,
        &update.iter().map(String::as_str).collect::<Vec<_>>(),
        &env,
    )?;
    let install = with(&["install", "-y", "-qq", "chromium", "chromium-driver"]);
    run_with_env(
        program,
        &install.iter().map(String::as_str).collect::<Vec<_>>(),
        &env,
    )
}

/// npm packages under target/tools: playwright-core (driving Debian's chromium) and binaryen
/// (wasm-opt).
pub fn ensure_npm_tools() -> Result<()> {
    let modules = tools().join("node_modules");
    if modules.join("playwright-core").exists() && modules.join("binaryen").exists() {
        return Ok(());
    }
    std::fs::create_dir_all(tools())?;
    let prefix = tools();
    run(
        "npm",
        &[
            "install",
            "--no-audit",
            "--no-fund",
            "--prefix",
            prefix.to_str().context("utf-8 path")?,
            "playwright-core@1",
            "binaryen@132",
        ],
    )
}

/// wasm-bindgen-test-runner of exactly the wasm-bindgen version the app links.
fn ensure_test_runner() -> Result<PathBuf> {
    let runner = tools().join("bin/wasm-bindgen-test-runner");
    let version = Command::new(&runner).arg("--version").output().ok();
    if version.is_some_and(|o| String::from_utf8_lossy(&o.stdout).contains(WASM_BINDGEN_VERSION)) {
        return Ok(runner);
    }
    let root_dir = tools();
    run(
        "cargo",
        &[
            "install",
            "wasm-bindgen-cli",
            "--version",
            WASM_BINDGEN_VERSION,
            "--root",
            root_dir.to_str().context("utf-8 path")?,
        ],
    )?;
    Ok(runner)
}

/// Runs both browser tests; returns how many passed.
pub fn browser_tests() -> Result<u64> {
    ensure_chromium()?;
    ensure_npm_tools()?;
    let runner = ensure_test_runner()?;

    let runner_s = runner.to_str().context("utf-8 path")?;
    run_with_env(
        "cargo",
        &[
            "test",
            "-p",
            "ftcpg-app",
            "--target",
            "wasm32-unknown-unknown",
            // The bundle's profile: its wasm32 dependencies are built once for both.
            "--profile",
            "web",
            "--test",
            "web",
        ],
        &[
            ("CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER", runner_s),
            ("CHROMEDRIVER", "/usr/bin/chromedriver"),
            ("WASM_BINDGEN_TEST_TIMEOUT", "180"),
        ],
    )?;

    let dir = crate::web::build_web(false)?;
    let web = dir.to_str().context("utf-8 path")?;
    // The debug `ftcpg` the workspace tests built (a no-op after them).
    run("cargo", &["test", "--workspace", "--no-run"])?;
    let server = ServeProcess::start(
        &root().join("target/debug/ftcpg"),
        &root().join("target/e2e-data"),
        &[
            "--token",
            "e2e-token",
            "--eval-robots",
            "4",
            "--web-dir",
            web,
        ],
    )?;
    let artifacts = root().join("target/artifacts");
    std::fs::create_dir_all(&artifacts)?;
    let shot = artifacts.join("playground.png");
    let script = root().join("tests/browser/e2e.mjs");
    let url = server.url();
    let status = Command::new("node")
        .arg(&script)
        .arg(&url)
        .arg(&shot)
        .env("FTCPG_TOOLS", tools())
        // What the test compares the page's replay with: `ftcpg replay` of the same link.
        .env("FTCPG_BIN", root().join("target/debug/ftcpg"))
        .current_dir(root())
        .status()
        .context("cannot start node")?;
    drop(server);
    if !status.success() {
        bail!("the end-to-end browser test failed ({status})");
    }
    eprintln!("screenshot kept in {}", shot.display());
    Ok(2)
}
