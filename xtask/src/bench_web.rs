//! `cargo xtask bench-web`: the playground in headless Chromium — first frame, frame time at
//! 1280×720, tick cost per controller against the open-loop CPG of the same run, bundle size.

use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::browser::{ensure_chromium, ensure_npm_tools, tools};
use crate::serve_process::ServeProcess;
use crate::tasks::{root, run};

pub fn bench_web() -> Result<()> {
    ensure_chromium()?;
    ensure_npm_tools()?;
    // The bundle as `cargo xtask serve` ships it.
    let dir = crate::web::build_web(false)?;
    run("cargo", &["build", "--release", "-p", "ftcpg"])?;
    let web = dir.to_str().context("utf-8 path")?;
    let server = ServeProcess::start(
        &root().join("target/release/ftcpg"),
        &root().join("target/bench-web-data"),
        &["--web-dir", web],
    )?;
    let status = Command::new("node")
        .arg(root().join("tests/browser/bench-web.mjs"))
        .arg(server.url())
        .arg(&dir)
        .env("FTCPG_TOOLS", tools())
        .current_dir(root())
        .status()
        .context("cannot start node")?;
    if !status.success() {
        bail!("the browser benchmark failed ({status})");
    }
    Ok(())
}
