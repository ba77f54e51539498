//! `cargo xtask build-web` and `cargo xtask serve`: the playground's wasm bundle, built with
//! nothing installed by hand (wasm-bindgen runs as a library), served by `ftcpg serve`.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};

use crate::tasks::{ensure_wasm_targets, root, run};

/// Where the bundle is written.
pub fn web_dir() -> PathBuf {
    root().join("target/playground")
}

fn wasm_opt() -> Option<PathBuf> {
    let local = root().join("target/tools/node_modules/.bin/wasm-opt");
    local.exists().then_some(local)
}

/// Builds the playground for the browser into `target/playground` and returns that folder;
/// `optimize` runs wasm-opt when it is installed. Off unless asked for: on the 2-core machine
/// `wasm-opt -Oz` took 11 min and made the gzipped bundle larger (5.08 MB against 4.92 MB).
pub fn build_web(optimize: bool) -> Result<PathBuf> {
    ensure_wasm_targets()?;
    run(
        "cargo",
        &[
            "build",
            "-p",
            "ftcpg-app",
            "--lib",
            "--target",
            "wasm32-unknown-unknown",
            "--profile",
            "web",
        ],
    )?;
    let wasm = root().join("target/wasm32-unknown-unknown/web/ftcpg_app.wasm");
    let out = web_dir();
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    eprintln!("+ wasm-bindgen {} -> {}", wasm.display(), out.display());
    wasm_bindgen_cli_support::Bindgen::new()
        .input_path(&wasm)
        .web(true)?
        .typescript(false)
        .omit_default_module_path(false)
        // 2.7 MB of function names: panics still say what happened without them.
        .remove_name_section(true)
        .remove_producers_section(true)
        .generate(&out)
        .context("wasm-bindgen failed")?;
    let bg = out.join("ftcpg_app_bg.wasm");
    match wasm_opt().filter(|_| optimize) {
        Some(opt) => {
            let bg_s = bg.to_str().context("utf-8 path")?;
            run(
                opt.to_str().context("utf-8 path")?,
                &[
                    "-O2",
                    "--enable-bulk-memory",
                    "--enable-nontrapping-float-to-int",
                    "--enable-sign-ext",
                    "--enable-mutable-globals",
                    "--enable-simd",
                    bg_s,
                    "-o",
                    bg_s,
                ],
            )?;
        }
        None if optimize => eprintln!(
            "wasm-opt not found (optional: npm install --prefix target/tools binaryen); the bundle is unoptimised but works"
        ),
        None => {}
    }
    let page = root().join("crates/ftcpg-app/web/index.html");
    std::fs::copy(&page, out.join("index.html"))
        .with_context(|| format!("cannot copy {}", page.display()))?;
    let size = std::fs::metadata(&bg).map(|m| m.len()).unwrap_or(0);
    eprintln!(
        "web bundle in {} ({:.1} MB wasm)",
        out.display(),
        size as f64 / 1e6
    );
    Ok(out)
}

/// Builds the bundle and a release `ftcpg`, then runs `ftcpg serve` with them from the
/// workspace root (shipped models and config presets); other options go to `ftcpg serve`.
pub fn serve(args: &[String]) -> Result<()> {
    let build = !args.iter().any(|a| a == "--no-build");
    let optimize = args.iter().any(|a| a == "--wasm-opt");
    let pass: Vec<&String> = args
        .iter()
        .filter(|a| !matches!(a.as_str(), "--no-build" | "--wasm-opt"))
        .collect();
    let dir = if build {
        build_web(optimize)?
    } else {
        web_dir()
    };
    if !dir.join("index.html").exists() {
        bail!("{} has no bundle; run without --no-build", dir.display());
    }
    if build {
        run("cargo", &["build", "--release", "-p", "ftcpg"])?;
    }
    let exe = root().join("target/release/ftcpg");
    let status = std::process::Command::new(&exe)
        .arg("serve")
        .arg("--web-dir")
        .arg(&dir)
        .arg("--models-dir")
        .arg(root().join("models"))
        .arg("--configs-dir")
        .arg(root().join("configs"))
        .args(pass)
        .current_dir(root())
        .status()
        .with_context(|| format!("cannot start {}", exe.display()))?;
    if !status.success() {
        bail!("ftcpg serve stopped ({status})");
    }
    Ok(())
}
