//! `cargo xtask build-web` and `cargo xtask serve`: the playground's wasm bundle, built with
//! nothing installed by hand (wasm-bindgen runs as a library), and a static server for it.

use std::path::{Path, PathBuf};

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
/// `optimize` runs wasm-opt when it is installed (minutes on a 2-core machine, so tests skip it).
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

/// The MIME type browsers need for each file the bundle holds.
pub fn mime_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js" | "mjs") => "text/javascript; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("css") => "text/css; charset=utf-8",
        Some("json") => "application/json",
        Some("png") => "image/png",
        Some("svg") => "image/svg+xml",
        _ => "application/octet-stream",
    }
}

/// Maps a request path onto a file inside `dir`, refusing anything that could leave it.
pub fn resolve(dir: &Path, request_path: &str) -> Option<PathBuf> {
    let path = request_path.split(['?', '#']).next().unwrap_or("/");
    // Exactly one leading slash: `//etc` is not a path inside the bundle.
    let rel = path.strip_prefix('/')?;
    let rel = if rel.is_empty() { "index.html" } else { rel };
    let ok = rel
        .split('/')
        .all(|part| !part.is_empty() && part != "." && part != ".." && !part.contains('\\'));
    ok.then(|| dir.join(rel))
}

/// Serves `dir` on 127.0.0.1:`port` until killed.
pub fn serve(args: &[String]) -> Result<()> {
    let mut port: u16 = 8080;
    let mut build = true;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--port" => {
                port = it
                    .next()
                    .and_then(|p| p.parse().ok())
                    .context("--port needs a number")?
            }
            "--no-build" => build = false,
            other => bail!("unknown option {other} (serve takes --port N and --no-build)"),
        }
    }
    let dir = if build { build_web(true)? } else { web_dir() };
    if !dir.join("index.html").exists() {
        bail!("{} has no bundle; run without --no-build", dir.display());
    }
    crate::static_server::run(&dir, port)
}
