//! The server's data folder: where each file lives, atomic writes, identifiers and the token.

use std::path::{Path, PathBuf};

use crate::error::StoreError;

/// The files of a job's folder.
const JOB_CONFIG_FILE: &str = "config.toml";
const JOB_LOG_FILE: &str = "log.txt";
const JOB_RUN_DIR: &str = "run";

/// The layout under `--data-dir`.
#[derive(Clone, Debug)]
pub struct DataDir {
    root: PathBuf,
}

/// What an identifier names; its prefix tells them apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IdKind {
    Model,
    Job,
}

impl IdKind {
    fn prefix(self) -> &'static str {
        match self {
            IdKind::Model => "m_",
            IdKind::Job => "j_",
        }
    }
}

/// A fresh identifier such as `m_3f9a0c1d2e4b5a69`: 64 random bits.
pub fn new_id(kind: IdKind) -> String {
    let mut bytes = [0u8; 8];
    getrandom::fill(&mut bytes).expect("the OS has a random source");
    format!("{}{}", kind.prefix(), hex(&bytes))
}

/// Whether `id` has exactly the shape `new_id` makes, so it is safe inside a path.
pub fn is_valid_id(kind: IdKind, id: &str) -> bool {
    id.strip_prefix(kind.prefix()).is_some_and(|rest| {
        rest.len() == 16
            && rest
                .bytes()
                .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
    })
}

/// Whether a user-given model name is plain: 1–64 of `A–Z a–z 0–9 _ - .`, not starting with a dot.
pub fn is_valid_name(name: &str) -> bool {
    (1..=64).contains(&name.len())
        && !name.starts_with('.')
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'.'))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

impl DataDir {
    /// Creates the folders when missing.
    pub fn open(root: &Path) -> Result<Self, StoreError> {
        let dir = Self {
            root: root.to_path_buf(),
        };
        for sub in [dir.models(), dir.jobs(), dir.tmp()] {
            std::fs::create_dir_all(&sub).map_err(StoreError::io(&sub))?;
        }
        Ok(dir)
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    pub fn database(&self) -> PathBuf {
        self.root.join("ftcpg.sqlite")
    }

    pub fn token_file(&self) -> PathBuf {
        self.root.join("token")
    }

    pub fn models(&self) -> PathBuf {
        self.root.join("models")
    }

    pub fn jobs(&self) -> PathBuf {
        self.root.join("jobs")
    }

    /// Scratch space on the same file system, so a rename into place is atomic.
    pub fn tmp(&self) -> PathBuf {
        self.root.join("tmp")
    }

    /// A model's folder; `id` must be valid (checked by the caller at the API edge).
    pub fn model(&self, id: &str) -> PathBuf {
        debug_assert!(is_valid_id(IdKind::Model, id));
        self.models().join(id)
    }

    pub fn job(&self, id: &str) -> PathBuf {
        debug_assert!(is_valid_id(IdKind::Job, id));
        self.jobs().join(id)
    }

    /// A job's config as submitted, with its `extends` resolved.
    pub fn job_config(&self, id: &str) -> PathBuf {
        self.job(id).join(JOB_CONFIG_FILE)
    }

    /// The output of a job's `ftcpg` processes (train, export, eval), appended.
    pub fn job_log(&self, id: &str) -> PathBuf {
        self.job(id).join(JOB_LOG_FILE)
    }

    /// A job's run folder (`ftcpg train --out`).
    pub fn job_run(&self, id: &str) -> PathBuf {
        self.job(id).join(JOB_RUN_DIR)
    }

    /// A new empty folder under `tmp/` to assemble something in before it is renamed into place.
    pub fn scratch(&self) -> Result<PathBuf, StoreError> {
        let dir = self.tmp().join(new_id(IdKind::Model));
        std::fs::create_dir_all(&dir).map_err(StoreError::io(&dir))?;
        Ok(dir)
    }

    /// Empties `tmp/`: whatever is there was left by a crash half-way through a write.
    pub fn clear_scratch(&self) -> Result<(), StoreError> {
        let tmp = self.tmp();
        std::fs::remove_dir_all(&tmp).map_err(StoreError::io(&tmp))?;
        std::fs::create_dir_all(&tmp).map_err(StoreError::io(&tmp))
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, with
/// fsync of file and folder, so a crash leaves either the old or the new file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), StoreError> {
    ftcpg_schema::files::write_atomic(path, bytes).map_err(StoreError::io(path))
}

/// Makes a rename inside `dir` durable.
pub fn sync_dir(dir: &Path) -> Result<(), StoreError> {
    std::fs::File::open(dir)
        .and_then(|d| d.sync_all())
        .map_err(StoreError::io(dir))
}

/// The bearer token: `explicit` when given, else the one stored in the data folder, else a new
/// one written there (owner-only) and returned with `true` so the caller prints it once.
pub fn load_or_create_token(
    dir: &DataDir,
    explicit: Option<String>,
) -> Result<(String, bool), StoreError> {
    if let Some(token) = explicit.filter(|t| !t.is_empty()) {
        return Ok((token, false));
    }
    let path = dir.token_file();
    if let Ok(text) = std::fs::read_to_string(&path) {
        let token = text.trim().to_owned();
        if !token.is_empty() {
            return Ok((token, false));
        }
    }
    let mut bytes = [0u8; 24];
    getrandom::fill(&mut bytes).expect("the OS has a random source");
    let token = hex(&bytes);
    write_atomic(&path, token.as_bytes())?;
    restrict_to_owner(&path)?;
    Ok((token, true))
}

#[cfg(unix)]
fn restrict_to_owner(path: &Path) -> Result<(), StoreError> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o600))
        .map_err(StoreError::io(path))
}

#[cfg(not(unix))]
fn restrict_to_owner(_path: &Path) -> Result<(), StoreError> {
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_round_trip_and_odd_ones_are_refused() {
        let id = new_id(IdKind::Job);
        assert!(is_valid_id(IdKind::Job, &id));
        assert!(!is_valid_id(IdKind::Model, &id));
        for bad in [
            "",
            "j_",
            "j_../../etc/pass",
            "j_0123456789ABCDEF",
            "j_0123456789abcdef0",
        ] {
            assert!(!is_valid_id(IdKind::Job, bad), "{bad}");
        }
    }

    #[test]
    fn names_are_plain() {
        assert!(is_valid_name("fault_HR-2.v1"));
        for bad in ["", ".hidden", "a/b", "..", "a b", &"x".repeat(65)] {
            assert!(!is_valid_name(bad), "{bad}");
        }
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("card.json");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn the_token_is_made_once_and_kept() {
        let root = tempfile::tempdir().unwrap();
        let dir = DataDir::open(root.path()).unwrap();
        let (first, created) = load_or_create_token(&dir, None).unwrap();
        assert!(created && first.len() == 48);
        let (again, created) = load_or_create_token(&dir, None).unwrap();
        assert_eq!((again.as_str(), created), (first.as_str(), false));
        let (given, _) = load_or_create_token(&dir, Some("secret".into())).unwrap();
        assert_eq!(given, "secret");
    }
}
