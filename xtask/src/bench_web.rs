//! `cargo xtask bench-web [--baseline REV]...`: the playground in headless Chromium — first
//! frame, frame time at 1280×720 and where the app's part of it goes, tick cost per controller
//! against the open-loop CPG of the same run, bundle size; with `--baseline`, the same
//! figures for bundles built from each REV, measured in alternating rounds in the same run.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::browser::{ensure_chromium, ensure_npm_tools, tools};
use crate::serve_process::ServeProcess;
use crate::tasks::{root, run};

pub fn bench_web(args: &[String]) -> Result<()> {
    let usage = "usage: cargo xtask bench-web [--baseline REV]...";
    let mut baselines = Vec::new();
    for pair in args.chunks(2) {
        match pair {
            [flag, rev] if flag == "--baseline" => baselines.push(rev.as_str()),
            _ => bail!("{usage}"),
        }
    }
    ensure_chromium()?;
    ensure_npm_tools()?;
    let mut bundles = Vec::new();
    for rev in baselines {
        bundles.push((rev.to_owned(), baseline_bundle(rev)?));
    }
    // The bundle as `cargo xtask serve` ships it.
    bundles.push(("this tree".to_owned(), crate::web::build_web(false)?));
    run("cargo", &["build", "--release", "-p", "ftcpg"])?;
    let mut servers = Vec::new();
    let mut node = Command::new("node");
    node.arg(root().join("tests/browser/bench-web.mjs"));
    for (i, (label, dir)) in bundles.iter().enumerate() {
        let web = dir.to_str().context("utf-8 path")?;
        let server = ServeProcess::start(
            &root().join("target/release/ftcpg"),
            &root().join(format!("target/bench-web-data/{i}")),
            &["--web-dir", web],
        )?;
        node.arg(format!("{label}={}={web}", server.url()));
        servers.push(server);
    }
    let status = node
        .env("FTCPG_TOOLS", tools())
        .current_dir(root())
        .status()
        .context("cannot start node")?;
    if !status.success() {
        bail!("the browser benchmark failed ({status})");
    }
    Ok(())
}

/// REV's bundle, built once by REV's own `cargo xtask build-web` in a worktree under
/// `target/bench-web/src` (its own target folder, kept warm between baselines) and kept in
/// `target/bench-web/<commit>`.
fn baseline_bundle(rev: &str) -> Result<PathBuf> {
    let commit = git(&["rev-parse", "--short", &format!("{rev}^{{commit}}")])?;
    let bundle = root().join("target/bench-web").join(&commit);
    if bundle.join("index.html").exists() {
        eprintln!("baseline {rev}: the bundle kept in {}", bundle.display());
        return Ok(bundle);
    }
    let src = root().join("target/bench-web/src");
    if src.join(".git").exists() {
        run_in(&src, "git", &["checkout", "--quiet", "--detach", &commit])?;
    } else {
        let src_s = src.to_str().context("utf-8 path")?;
        run("git", &["worktree", "add", "--detach", src_s, &commit])?;
    }
    run_in(&src, "cargo", &["xtask", "build-web"])?;
    let built = src.join("target/playground");
    std::fs::create_dir_all(&bundle)?;
    for entry in std::fs::read_dir(&built).with_context(|| built.display().to_string())? {
        let path = entry?.path();
        if path.is_file() {
            std::fs::copy(&path, bundle.join(path.file_name().context("a file name")?))?;
        }
    }
    Ok(bundle)
}

fn git(args: &[&str]) -> Result<String> {
    let out = Command::new("git")
        .args(args)
        .current_dir(root())
        .output()
        .context("cannot start git")?;
    if !out.status.success() {
        bail!(
            "git {}: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    Ok(String::from_utf8(out.stdout)?.trim().to_owned())
}

fn run_in(dir: &Path, program: &str, args: &[&str]) -> Result<()> {
    eprintln!("+ (in {}) {program} {}", dir.display(), args.join(" "));
    let status = Command::new(program)
        .args(args)
        .current_dir(dir)
        .env_remove("CARGO_TARGET_DIR")
        .status()
        .with_context(|| format!("cannot start {program}"))?;
    if !status.success() {
        bail!("{program} {} failed in {}", args.join(" "), dir.display());
    }
    Ok(())
}
