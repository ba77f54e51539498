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
    build_web_into(web_dir(), optimize, false)
}

/// [`build_web`] into `out`; `names` keeps the wasm's function names, which a profile of the
/// page needs to say which function a sample was in (`cargo xtask profile-web`).
pub fn build_web_into(out: PathBuf, optimize: bool, names: bool) -> Result<PathBuf> {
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
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    eprintln!("+ wasm-bindgen {} -> {}", wasm.display(), out.display());
    wasm_bindgen_cli_support::Bindgen::new()
        .input_path(&wasm)
        .web(true)?
        .typescript(false)
        .omit_default_module_path(false)
        // 2.7 MB of function names: panics still say what happened without them.
        .remove_name_section(!names)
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
    let page = root().join("web/index.html");
    let html = std::fs::read_to_string(&page)
        .with_context(|| format!("cannot read {}", page.display()))?;
    let html = page_for_bundle(&html).with_context(|| page.display().to_string())?;
    std::fs::write(out.join("index.html"), html).context("cannot write the bundle's page")?;
    let boot = root().join("web/boot.js");
    std::fs::copy(&boot, out.join("boot.js"))
        .with_context(|| format!("cannot copy {}", boot.display()))?;
    let size = std::fs::metadata(&bg).map(|m| m.len()).unwrap_or(0);
    eprintln!(
        "web bundle in {} ({:.1} MB wasm)",
        out.display(),
        size as f64 / 1e6
    );
    Ok(out)
}

/// The start of the page's tag from which Trunk builds the crate.
const TRUNK_RUST_TAG: &str = "<link data-trunk rel=\"rust\"";

/// What stands in for Trunk's loader in the bundle: the same initialiser (`web/boot.js`),
/// called through the same steps Trunk takes.
const LOADER: &str = r#"<script type="module">
    import init, * as bindings from "./ftcpg_app.js";
    import initializer from "./boot.js";
    const hooks = initializer();
    hooks.onStart?.();
    try {
      await init();
      window.wasmBindings = bindings;
      hooks.onSuccess?.();
      dispatchEvent(new CustomEvent("TrunkApplicationStarted"));
    } catch (e) {
      hooks.onFailure?.(e);
    }
  </script>"#;

/// `web/index.html` for the bundle: its Trunk tag replaced by [`LOADER`].
fn page_for_bundle(html: &str) -> Result<String> {
    let Some(start) = html.find(TRUNK_RUST_TAG) else {
        bail!("the page has no {TRUNK_RUST_TAG} …> tag to put the loader in");
    };
    let Some(len) = html[start..].find('>') else {
        bail!("the page's {TRUNK_RUST_TAG} tag is not closed");
    };
    Ok(format!(
        "{}{LOADER}{}",
        &html[..start],
        &html[start + len + 1..]
    ))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundles_page_loads_the_one_initialiser_in_place_of_trunks_tag() {
        let html = std::fs::read_to_string(root().join("web/index.html")).unwrap();
        let page = page_for_bundle(&html).unwrap();
        assert!(!page.contains("data-trunk"), "{page}");
        assert!(page.contains("import initializer from \"./boot.js\""));
        assert!(page.contains("<canvas id=\"ftcpg-canvas\""));
        assert!(page_for_bundle("<html></html>").is_err());
        assert!(page_for_bundle("<link data-trunk rel=\"rust\" href=").is_err());
    }
}
