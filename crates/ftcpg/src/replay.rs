//! `ftcpg replay`: a scenario (a playground link or file) run headless, step for step as the
//! page ran it, with its digest; and where the models it names are found on disk.

use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use ftcpg_scenario::{ModelRef, ModelSource, Outcome, Scenario, Session};

use ftcpg_schema::files::NNEF_FILE;

/// NNEF archives under model folders: a bundled name is `DIR/NAME/policy.nnef.tar`, a sha256
/// is any `policy.nnef.tar` one level below a folder (a server's data folder holds its models
/// one level deeper: name that folder).
#[derive(Debug, Default)]
pub struct ModelFolders {
    folders: Vec<PathBuf>,
    /// sha256 → file, found on first use.
    by_hash: std::cell::OnceCell<HashMap<ModelRef, PathBuf>>,
}

impl ModelFolders {
    pub fn new(folders: Vec<PathBuf>) -> Self {
        Self {
            folders,
            by_hash: Default::default(),
        }
    }

    fn archives(&self) -> impl Iterator<Item = PathBuf> + '_ {
        self.folders.iter().flat_map(|dir| {
            std::fs::read_dir(dir)
                .into_iter()
                .flatten()
                .flatten()
                .map(|entry| entry.path().join(NNEF_FILE))
                .filter(|p| p.is_file())
        })
    }
}

impl ModelSource for ModelFolders {
    fn nnef(&self, model: &ModelRef) -> Result<Vec<u8>, String> {
        let read = |p: &Path| std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()));
        match model {
            ModelRef::Bundled(name) => {
                let found = self
                    .folders
                    .iter()
                    .map(|d| d.join(name).join(NNEF_FILE))
                    .find(|p| p.is_file());
                found.map_or_else(
                    || Err(format!("no {name}/{} under {}", NNEF_FILE, self.list())),
                    |p| read(&p),
                )
            }
            ModelRef::Sha256(_) => {
                let index = self.by_hash.get_or_init(|| {
                    self.archives()
                        .filter_map(|p| Some((ModelRef::of_nnef(&std::fs::read(&p).ok()?), p)))
                        .collect()
                });
                index.get(model).map_or_else(
                    || Err(format!("no model folder under {} holds it", self.list())),
                    |p| read(p),
                )
            }
        }
    }
}

impl ModelFolders {
    fn list(&self) -> String {
        let names: Vec<String> = self
            .folders
            .iter()
            .map(|d| d.display().to_string())
            .collect();
        names.join(", ")
    }
}

/// Reads a link, a fragment or the path of a scenario file.
pub fn read_scenario(link_or_file: &str) -> Result<Scenario> {
    let path = Path::new(link_or_file);
    if !link_or_file.contains(ftcpg_scenario::link::LINK_KEY) && path.is_file() {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        return Scenario::from_json(&text).with_context(|| format!("{}", path.display()));
    }
    Ok(ftcpg_scenario::link::decode(link_or_file)?)
}

/// Runs `scenario` to its last step; with `csv`, one row per physics step.
pub fn replay(
    scenario: &Scenario,
    models: &dyn ModelSource,
    csv: Option<&mut dyn Write>,
) -> Result<Outcome> {
    Ok(match csv {
        Some(out) => ftcpg_scenario::trajectory::replay_csv(scenario, models, out)?,
        None => Session::replay(scenario, models)?.run_to_end(|_| {}),
    })
}
