//! `cargo xtask profile-web`: where the page's main thread spends a frame, by function — the
//! playground built with its wasm function names, FT-CPG walking with the plots open in
//! headless Chromium, sampled by the DevTools profiler (`tests/browser/profile-web.mjs`).
//! What `bench-web` reports as eframe's rest of a frame, named.

use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::browser::{ensure_chromium, ensure_npm_tools, tools};
use crate::serve_process::ServeProcess;
use crate::tasks::{root, run};

pub fn profile_web(args: &[String]) -> Result<()> {
    if !args.is_empty() {
        bail!("usage: cargo xtask profile-web (FTCPG_PROFILE_OUT=file.json keeps the profile)");
    }
    ensure_chromium()?;
    ensure_npm_tools()?;
    let dir = crate::web::build_web_into(root().join("target/playground-names"), false, true)?;
    run("cargo", &["build", "--release", "-p", "ftcpg"])?;
    let web = dir.to_str().context("utf-8 path")?;
    let server = ServeProcess::start(
        &root().join("target/release/ftcpg"),
        &root().join("target/profile-web-data"),
        &["--web-dir", web],
    )?;
    let status = Command::new("node")
        .arg(root().join("tests/browser/profile-web.mjs"))
        .arg(server.url())
        .env("FTCPG_TOOLS", tools())
        .current_dir(root())
        .status()
        .context("cannot start node")?;
    if !status.success() {
        bail!("the browser profile failed ({status})");
    }
    Ok(())
}
