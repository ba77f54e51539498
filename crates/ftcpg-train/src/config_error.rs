//! Why a config was refused: every config reader's error (the trainer's and the
//! discriminator's, `extends` overlays, amendments of a resumed run).

use ftcpg_env::EnvConfigError;

use ftcpg_learn::ppo::PpoConfigError;

/// Why a config was refused.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read config {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },
    #[error("bad config: {0}")]
    Toml(String),
    /// A config's `extends` could not be resolved (or text that is not a file named a base).
    #[error("bad config: {0}")]
    Extends(String),
    #[error("bad config: {0}")]
    Env(#[from] EnvConfigError),
    #[error("bad config: {0}")]
    Ppo(#[from] PpoConfigError),
    #[error("bad config: run.{name} = {value}: {reason}")]
    Run {
        name: &'static str,
        value: String,
        reason: &'static str,
    },
    /// A discriminator config's key, named in full (`discriminator.heads`, `env.faults`).
    #[error("bad config: {key} = {value}: {reason}")]
    Discriminator {
        key: &'static str,
        value: String,
        reason: &'static str,
    },
    #[error("bad config: critic.learning_rate = {0}: must be within 1e-7–1")]
    Critic(f32),
    #[error("bad config: curriculum.{name} = {value}: {reason}")]
    Curriculum {
        name: &'static str,
        value: String,
        reason: &'static str,
    },
    #[error("bad config: estimated_leg_state.{name} = {value}: {reason}")]
    EstimatedLegState {
        name: &'static str,
        value: String,
        reason: &'static str,
    },
    #[error(
        "a resumed run keeps its config except {}; these differ: {}",
        .amendable.join(", "),
        .differ.join(", ")
    )]
    Amendment {
        /// The keys a resumed run may change.
        amendable: &'static [&'static str],
        differ: Vec<String>,
    },
}

/// toml's message with its position, on one line (its own Display draws a snippet).
pub(crate) fn one_line(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, str::len) + 1;
            let source = text.lines().nth(line - 1).unwrap_or("").trim();
            format!("{message} at line {line}, column {column}: `{source}`")
        }
        None => message,
    }
}
