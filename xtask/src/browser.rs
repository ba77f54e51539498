//! The browser test: Playwright driving headless Chromium through the served playground, end
//! to end. Installs what it needs (Debian chromium, npm playwright-core) when it is missing.

use std::path::PathBuf;
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::serve_process::ServeProcess;
use crate::stages::Stages;
use crate::tasks::{root, run, run_with_env};

pub fn tools() -> PathBuf {
    root().join("target/tools")
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

/// Debian's chromium (headless, for the browser test and `cargo xtask bench-web`).
pub fn ensure_chromium() -> Result<()> {
    if PathBuf::from("/usr/bin/chromium").exists() {
        return Ok(());
    }
    apt_install(&["chromium"])
}

/// Installs Debian packages (as root, or through sudo).
pub fn apt_install(packages: &[&str]) -> Result<()> {
    let (program, prefix): (&str, &[&str]) = if is_root() {
        ("apt-get", &[])
    } else {
        ("sudo", &["apt-get"])
    };
    let env = [("DEBIAN_FRONTEND", "noninteractive")];
    let update: Vec<&str> = prefix.iter().copied().chain(["update", "-qq"]).collect();
    run_with_env(program, &update, &env)?;
    let install: Vec<&str> = prefix
        .iter()
        .copied()
        .chain(["install", "-y", "-qq"])
        .chain(packages.iter().copied())
        .collect();
    run_with_env(program, &install, &env)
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

/// Builds the bundle and runs the end-to-end test against `ftcpg serve`; returns how many
/// browser tests passed.
pub fn browser_tests(stages: &mut Stages) -> Result<u64> {
    stages.run("browser tools (chromium, npm)", || {
        ensure_chromium()?;
        ensure_npm_tools()
    })?;
    let bundle = stages.run("the playground's bundle (web profile)", || {
        crate::web::build_web(false)
    })?;
    stages.run("end-to-end browser test", || end_to_end(&bundle))?;
    Ok(1)
}

fn end_to_end(bundle: &std::path::Path) -> Result<()> {
    let web = bundle.to_str().context("utf-8 path")?;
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
    Ok(())
}
