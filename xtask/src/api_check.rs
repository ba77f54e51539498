//! The API conformance run: schemathesis, with every check and every phase, against `ftcpg
//! serve`'s own OpenAPI document (`tests/api/schemathesis.toml` says what only the server can
//! judge). Any finding fails the stage. Schemathesis comes from pip, pinned, into a venv under
//! target/tools; Debian's python3-venv is installed when `python3 -m venv` is missing.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::browser::{apt_install, tools};
use crate::serve_process::ServeProcess;
use crate::tasks::{root, run};

/// Changing it re-creates the venv.
const SCHEMATHESIS: &str = "schemathesis==4.32.5";
const TOKEN: &str = "api-check-token";
/// Fixed, so that a finding reproduces (`--seed` of the same version generates the same cases).
const SEED: &str = "1";

fn venv() -> PathBuf {
    tools().join("schemathesis-venv")
}

/// The venv's schemathesis, installed when missing or of another version.
fn ensure_schemathesis() -> Result<PathBuf> {
    let venv = venv();
    let exe = venv.join("bin/schemathesis");
    let stamp = venv.join("ftcpg-installed");
    if exe.exists() && std::fs::read_to_string(&stamp).is_ok_and(|s| s == SCHEMATHESIS) {
        return Ok(exe);
    }
    let _ = std::fs::remove_dir_all(&venv);
    let make_venv = |venv: &Path| {
        Command::new("python3")
            .args(["-m", "venv"])
            .arg(venv)
            .status()
            .is_ok_and(|s| s.success())
    };
    if !make_venv(&venv) {
        let _ = std::fs::remove_dir_all(&venv);
        apt_install(&["python3", "python3-venv"])?;
        if !make_venv(&venv) {
            bail!("python3 -m venv {} failed", venv.display());
        }
    }
    let pip = venv.join("bin/pip");
    run(
        pip.to_str().context("utf-8 path")?,
        &[
            "install",
            "--quiet",
            "--disable-pip-version-check",
            SCHEMATHESIS,
        ],
    )?;
    std::fs::write(&stamp, SCHEMATHESIS)?;
    Ok(exe)
}

/// Runs schemathesis against a fresh server whose jobs queue but never run (`--max-jobs 0`):
/// the fuzzer creates, cancels and resumes jobs, and a trainer per valid config would spend
/// the run's minutes training.
pub fn api_conformance() -> Result<()> {
    let schemathesis = ensure_schemathesis()?;
    // The debug `ftcpg` the workspace tests built (a no-op after them).
    run("cargo", &["test", "--workspace", "--no-run"])?;
    let server = ServeProcess::start(
        &root().join("target/debug/ftcpg"),
        &root().join("target/api-check-data"),
        &["--token", TOKEN, "--max-jobs", "0"],
    )?;
    let document = format!("{}api/openapi.json", server.url());
    // Schemathesis and Hypothesis keep their caches where they run: in target/, not the tree.
    let scratch = root().join("target/api-check");
    std::fs::create_dir_all(&scratch)
        .with_context(|| format!("cannot create {}", scratch.display()))?;
    let status = Command::new(&schemathesis)
        .arg("--config-file")
        .arg(root().join("tests/api/schemathesis.toml"))
        .args(["run", &document, "--checks", "all", "--seed", SEED])
        .args(["--header", &format!("Authorization: Bearer {TOKEN}")])
        .env("SCHEMATHESIS_TELEMETRY", "false")
        .current_dir(&scratch)
        .status()
        .context("cannot start schemathesis")?;
    drop(server);
    if !status.success() {
        bail!("schemathesis found the server and its API document disagreeing ({status})");
    }
    Ok(())
}
