//! The disk check before `cargo xtask test`: a cold run writes ≈ 8.4 GiB under `target/`, and
//! a disk that fills mid-run kills the linker with SIGBUS thirteen minutes in, an error that
//! names neither the disk nor the fix. This check names both before anything builds.

use std::path::Path;
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::tasks::output;

const GIB: u64 = 1 << 30;
/// What a cold `cargo xtask test` leaves under `target/` (8.4 GiB measured on a clean clone at
/// fcae862), with a margin.
const COLD_RUN_BYTES: u64 = 9 * GIB;
/// Even a warm run relinks test binaries of ≈ 100 MB each.
const WARM_RUN_BYTES: u64 = GIB;

/// Fails when the disk under `target/` has less room than the run will write.
pub fn check(root: &Path) -> Result<()> {
    let target = root.join("target");
    let (probe, held) = if target.exists() {
        (target.as_path(), used_bytes(&target)?)
    } else {
        (root, 0)
    };
    let free = available_bytes(probe)?;
    let needed = required_bytes(held);
    eprintln!(
        "disk: {:.1} GiB free under {}, target/ holds {:.1} GiB, this run needs ≈ {:.1} GiB",
        gib(free),
        probe.display(),
        gib(held),
        gib(needed)
    );
    if free < needed {
        bail!(
            "only {:.1} GiB free on the disk under {}, and a cold `cargo xtask test` writes \
             ≈ 8.4 GiB to target/ (a full disk kills the linker with SIGBUS); free space, \
             e.g. old clones' target/ folders or `cargo clean`",
            gib(free),
            probe.display()
        );
    }
    Ok(())
}

/// What the run still has to write, given what `target/` already holds.
fn required_bytes(held: u64) -> u64 {
    COLD_RUN_BYTES.saturating_sub(held).max(WARM_RUN_BYTES)
}

fn gib(bytes: u64) -> f64 {
    bytes as f64 / GIB as f64
}

fn available_bytes(path: &Path) -> Result<u64> {
    let text = output("df", &["-Pk", &path.to_string_lossy()])?;
    parse_df_available_kib(&text)
        .map(|kib| kib * 1024)
        .with_context(|| format!("cannot read df's output for {}: {text:?}", path.display()))
}

fn used_bytes(path: &Path) -> Result<u64> {
    // Not `tasks::output`: du exits 1 when a file vanishes while it walks (a build beside
    // it), and its total is still the one to go by.
    let out = Command::new("du")
        .args(["-sk", &path.to_string_lossy()])
        .output()
        .context("cannot start du")?;
    let text = String::from_utf8_lossy(&out.stdout);
    let kib: u64 = text
        .split_whitespace()
        .next()
        .and_then(|field| field.parse().ok())
        .with_context(|| format!("cannot read du's output for {}: {text:?}", path.display()))?;
    Ok(kib * 1024)
}

/// The "Available" column of `df -P`'s one data line, in KiB.
fn parse_df_available_kib(text: &str) -> Option<u64> {
    let line = text.lines().nth(1)?;
    line.split_whitespace().nth(3)?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_available_column_of_posix_df() {
        let text = "Filesystem     1024-blocks     Used Available Capacity Mounted on\n\
                    /dev/vda         264091648 90177536   5872640      94% /\n";
        assert_eq!(parse_df_available_kib(text), Some(5_872_640));
        assert_eq!(parse_df_available_kib("Filesystem\n"), None);
    }

    #[test]
    fn a_cold_target_needs_the_whole_run_and_a_warm_one_a_relink() {
        // The session machine had 5.6 GiB free when the hand-in CI of fcae862 died in its linker.
        assert!(required_bytes(0) > 8 * GIB);
        assert_eq!(required_bytes(20 * GIB), WARM_RUN_BYTES);
        assert_eq!(required_bytes(5 * GIB), 4 * GIB);
    }

    #[test]
    fn this_machine_reports_its_free_space() {
        assert!(available_bytes(Path::new(".")).unwrap() > 0);
    }
}
