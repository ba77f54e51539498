//! The files of a model folder (`ftcpg export`, the server's registry, the playground's
//! bundle) and of a run folder (`ftcpg train`, the server's jobs), and the one way to write
//! them.

/// The network as NNEF (what every program loads).
pub const NNEF_FILE: &str = "policy.nnef.tar";
/// The same network as ONNX, for other tools.
pub const ONNX_FILE: &str = "policy.onnx";
/// `policy.json`: the network's inputs and outputs field by field (`ftcpg_env::interface`).
pub const INTERFACE_FILE: &str = "policy.json";
/// The model card ([`crate::ModelCard`]).
pub const CARD_FILE: &str = "card.json";
/// What a card's `files` lists for an exported model: (role, file).
pub const MODEL_FILES: [(&str, &str); 3] = [
    ("nnef", NNEF_FILE),
    ("onnx", ONNX_FILE),
    ("interface", INTERFACE_FILE),
];

/// A PPO run's checkpoint (the trainer's own format, versioned).
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";
/// A discriminator run's checkpoint.
pub const DISCRIMINATOR_CHECKPOINT_FILE: &str = "discriminator.bin";
/// One [`crate::MetricsLine`] per iteration or epoch.
pub const METRICS_FILE: &str = "metrics.jsonl";
/// The run's config as it was resolved when the run started.
pub const CONFIG_FILE: &str = "config.toml";
/// Every `ftcpg train` command that made the run, one per line.
pub const COMMANDS_FILE: &str = "commands.txt";
/// The leg-state curriculum's counts.
pub const CURRICULUM_FILE: &str = "curriculum.json";

#[cfg(feature = "fs")]
pub use write::write_atomic;

#[cfg(feature = "fs")]
mod write {
    use std::io::Write;
    use std::path::{Path, PathBuf};
    use std::sync::atomic::{AtomicU64, Ordering};

    /// Writes `bytes` to `path` through a new temporary file in the same folder and a rename,
    /// with fsync of the file and of the folder: a crash leaves the old file or the new one,
    /// and a rename that returned is durable. Creates the folder if needed.
    pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
        // Unique per process and call, so threads writing the same file never share one.
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        std::fs::create_dir_all(dir)?;
        let tmp: PathBuf = dir.join(format!(
            ".{}.tmp-{}-{}",
            path.file_name().and_then(|n| n.to_str()).unwrap_or("file"),
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let written = (|| {
            let mut f = std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&tmp)?;
            f.write_all(bytes)?;
            f.sync_all()?;
            std::fs::rename(&tmp, path)
        })();
        if written.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        written?;
        std::fs::File::open(dir)?.sync_all()
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn a_write_replaces_the_file_and_leaves_no_temporary() {
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("sub").join("card.json");
            write_atomic(&path, b"one").unwrap();
            write_atomic(&path, b"two").unwrap();
            assert_eq!(std::fs::read(&path).unwrap(), b"two");
            let names: Vec<_> = std::fs::read_dir(dir.path().join("sub"))
                .unwrap()
                .map(|e| e.unwrap().file_name())
                .collect();
            assert_eq!(names, ["card.json"]);
        }

        #[test]
        fn a_failed_write_keeps_the_old_file() {
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("card.json");
            write_atomic(&path, b"old").unwrap();
            // A folder where the file should go: the rename fails.
            let blocked = dir.path().join("blocked");
            std::fs::create_dir_all(blocked.join("x")).unwrap();
            assert!(write_atomic(&blocked, b"new").is_err());
            assert_eq!(std::fs::read(&path).unwrap(), b"old");
            let left: Vec<_> = std::fs::read_dir(dir.path())
                .unwrap()
                .map(|e| e.unwrap().file_name().into_string().unwrap())
                .filter(|n| n.contains(".tmp-"))
                .collect();
            assert!(left.is_empty(), "{left:?}");
        }
    }
}
