//! Checkpoints: the whole training state, written atomically so a crash never leaves half a file.

use std::path::Path;

use serde::{Deserialize, Serialize};

use ftcpg_learn::ppo::Ppo;

const FORMAT_VERSION: u32 = 1;

/// Everything needed to continue a run exactly where it stopped.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Checkpoint {
    pub format_version: u32,
    /// The run's config, as TOML.
    pub config_toml: String,
    pub ppo: Ppo,
    /// Wall-clock seconds spent training so far, over all chunks.
    pub wall_seconds: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("cannot write checkpoint {path}: {source}")]
    Write {
        path: String,
        source: std::io::Error,
    },
    #[error("cannot read checkpoint {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },
    #[error("checkpoint {path} is corrupt or not a checkpoint: {reason}")]
    Corrupt { path: String, reason: String },
}

pub use ftcpg_schema::files::write_atomic;

impl Checkpoint {
    pub fn new(config_toml: String, ppo: Ppo, wall_seconds: f64) -> Self {
        Self {
            format_version: FORMAT_VERSION,
            config_toml,
            ppo,
            wall_seconds,
        }
    }

    pub fn save(&self, path: &Path) -> Result<(), CheckpointError> {
        let bytes = bincode::serialize(self).expect("checkpoints always serialise");
        write_atomic(path, &bytes).map_err(|source| CheckpointError::Write {
            path: path.display().to_string(),
            source,
        })
    }

    pub fn load(path: &Path) -> Result<Self, CheckpointError> {
        let bytes = std::fs::read(path).map_err(|source| CheckpointError::Read {
            path: path.display().to_string(),
            source,
        })?;
        let corrupt = |reason: String| CheckpointError::Corrupt {
            path: path.display().to_string(),
            reason,
        };
        let c: Checkpoint = bincode::deserialize(&bytes).map_err(|e| corrupt(e.to_string()))?;
        if c.format_version != FORMAT_VERSION {
            return Err(corrupt(format!(
                "format version {} (this build reads {FORMAT_VERSION})",
                c.format_version
            )));
        }
        let m = &c.ppo.model;
        let consistent = m.actor.params.len()
            == m.actor
                .sizes
                .windows(2)
                .map(|w| w[0] * w[1] + w[1])
                .sum::<usize>()
            && m.critic.params.len()
                == m.critic
                    .sizes
                    .windows(2)
                    .map(|w| w[0] * w[1] + w[1])
                    .sum::<usize>()
            && c.ppo.normalizer.dim() == m.obs_dim()
            && m.log_std.len() == m.actor.output_dim();
        if !consistent {
            return Err(corrupt(
                "its networks' shapes do not match their parameters".into(),
            ));
        }
        Ok(c)
    }
}
