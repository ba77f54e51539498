//! The durable state: the database and the data folder behind one lock, with the records
//! cached in memory for reads.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, RwLock};

use ftcpg_schema::ModelCard;
use serde_json::Value;

use crate::data_dir::{DataDir, IdKind, new_id, sync_dir, write_atomic};
use crate::db::Database;
use crate::error::StoreError;
use crate::models::{CARD_FILE, INTERFACE_FILE, NNEF_FILE, ONNX_FILE};
use crate::records::{JobRecord, ModelRecord, ModelSource, now};

/// A model's files, validated, ready to be registered.
#[derive(Debug)]
pub struct NewModel {
    pub name: String,
    pub record_source: ModelSource,
    pub job_id: Option<String>,
    pub leg: Option<String>,
    pub nnef: Vec<u8>,
    pub onnx: Option<Vec<u8>>,
    /// `policy.json`, checked against the kind.
    pub interface: Option<Vec<u8>>,
    pub card: ModelCard,
    pub kind: crate::records::ModelKind,
}

#[derive(Debug)]
pub struct Store {
    pub dir: DataDir,
    db: Mutex<Database>,
    models: RwLock<Vec<ModelRecord>>,
    jobs: RwLock<BTreeMap<String, JobRecord>>,
}

const SHIPPED_KEY: &str = "shipped_models_registered";

impl Store {
    /// Opens the data folder, clears half-written scratch files and drops model folders that
    /// no record names (a crash between writing the files and committing the row).
    pub fn open(root: &Path) -> Result<Self, StoreError> {
        let dir = DataDir::open(root)?;
        dir.clear_scratch()?;
        let db = Database::open(&dir.database())?;
        let models = db.models()?;
        let jobs = db.jobs()?.into_iter().map(|j| (j.id.clone(), j)).collect();
        let models_dir = dir.models();
        for entry in std::fs::read_dir(&models_dir).map_err(StoreError::io(&models_dir))? {
            let path = entry.map_err(StoreError::io(&models_dir))?.path();
            let known = path
                .file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| models.iter().any(|m: &ModelRecord| m.id == n));
            if !known {
                std::fs::remove_dir_all(&path).map_err(StoreError::io(&path))?;
            }
        }
        Ok(Self {
            dir,
            db: Mutex::new(db),
            models: RwLock::new(models),
            jobs: RwLock::new(jobs),
        })
    }

    fn db(&self) -> std::sync::MutexGuard<'_, Database> {
        self.db.lock().unwrap_or_else(|e| e.into_inner())
    }

    pub fn models(&self) -> Vec<ModelRecord> {
        self.models
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    /// Reads the cached list without copying it.
    pub fn with_models<T>(&self, f: impl FnOnce(&[ModelRecord]) -> T) -> T {
        f(&self.models.read().unwrap_or_else(|e| e.into_inner()))
    }

    pub fn model(&self, id: &str) -> Option<ModelRecord> {
        self.with_models(|all| all.iter().find(|m| m.id == id).cloned())
    }

    pub fn model_by_name(&self, name: &str) -> Option<ModelRecord> {
        self.with_models(|all| all.iter().find(|m| m.name == name).cloned())
    }

    pub fn model_file(&self, id: &str, file: &str) -> PathBuf {
        self.dir.model(id).join(file)
    }

    /// Writes the files into a scratch folder, renames it into place, then commits the row:
    /// a crash at any point leaves either no model or a whole one.
    pub fn add_model(&self, new: NewModel) -> Result<ModelRecord, StoreError> {
        let (input_dim, output_dim) = new.kind.dims();
        let record = ModelRecord {
            id: new_id(IdKind::Model),
            name: new.name,
            kind: new.kind,
            leg: new.leg,
            input_dim,
            output_dim,
            source: new.record_source,
            job_id: new.job_id,
            has_onnx: new.onnx.is_some(),
            figures: new.card.figures(),
            created_at: now(),
        };
        let scratch = self.dir.scratch()?;
        write_atomic(&scratch.join(NNEF_FILE), &new.nnef)?;
        if let Some(onnx) = &new.onnx {
            write_atomic(&scratch.join(ONNX_FILE), onnx)?;
        }
        if let Some(interface) = &new.interface {
            write_atomic(&scratch.join(INTERFACE_FILE), interface)?;
        }
        write_atomic(&scratch.join(CARD_FILE), new.card.to_json().as_bytes())?;
        let target = self.dir.model(&record.id);
        std::fs::rename(&scratch, &target).map_err(StoreError::io(&target))?;
        sync_dir(&self.dir.models())?;
        let db = self.db();
        if let Err(e) = db.insert_model(&record) {
            // Typically a name taken meanwhile: leave no folder behind.
            let _ = std::fs::remove_dir_all(&target);
            return Err(e);
        }
        self.models
            .write()
            .unwrap_or_else(|e| e.into_inner())
            .push(record.clone());
        Ok(record)
    }

    /// Removes the row first, then the folder: a crash in between leaves an unnamed folder
    /// that the next start deletes.
    pub fn delete_model(&self, id: &str) -> Result<bool, StoreError> {
        if !self.db().delete_model(id)? {
            return Ok(false);
        }
        self.models
            .write()
            .unwrap_or_else(|e| e.into_inner())
            .retain(|m| m.id != id);
        let dir = self.dir.model(id);
        std::fs::remove_dir_all(&dir).map_err(StoreError::io(&dir))?;
        Ok(true)
    }

    pub fn card(&self, id: &str) -> Result<Value, StoreError> {
        let path = self.model_file(id, CARD_FILE);
        let bytes = std::fs::read(&path).map_err(StoreError::io(&path))?;
        serde_json::from_slice(&bytes)
            .map_err(|e| StoreError::Corrupt(format!("{}: {e}", path.display())))
    }

    pub fn jobs(&self) -> Vec<JobRecord> {
        let jobs = self.jobs.read().unwrap_or_else(|e| e.into_inner());
        let mut all: Vec<_> = jobs.values().cloned().collect();
        all.sort_by(|a, b| (a.created_at, &a.id).cmp(&(b.created_at, &b.id)));
        all
    }

    /// How many jobs satisfy `f`, without copying any.
    pub fn count_jobs(&self, f: impl Fn(&JobRecord) -> bool) -> usize {
        let jobs = self.jobs.read().unwrap_or_else(|e| e.into_inner());
        jobs.values().filter(|j| f(j)).count()
    }

    pub fn job(&self, id: &str) -> Option<JobRecord> {
        self.jobs
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .get(id)
            .cloned()
    }

    /// Commits the record, then updates the cache.
    pub fn save_job(&self, job: &JobRecord) -> Result<(), StoreError> {
        self.db().save_job(job)?;
        self.jobs
            .write()
            .unwrap_or_else(|e| e.into_inner())
            .insert(job.id.clone(), job.clone());
        Ok(())
    }

    /// Changes a job with `f` and commits it; `None` when there is no such job.
    pub fn update_job(
        &self,
        id: &str,
        f: impl FnOnce(&mut JobRecord),
    ) -> Result<Option<JobRecord>, StoreError> {
        let Some(mut job) = self.job(id) else {
            return Ok(None);
        };
        f(&mut job);
        self.save_job(&job)?;
        Ok(Some(job))
    }

    /// Registers every model folder (with card.json and policy.nnef.tar) under `models_dir`,
    /// once per data folder: deleting a shipped model later is not undone by a restart.
    pub fn register_shipped(&self, models_dir: &Path) -> Result<Vec<String>, StoreError> {
        if self.db().meta(SHIPPED_KEY)?.is_some() {
            return Ok(Vec::new());
        }
        let mut registered = Vec::new();
        let mut folders: Vec<_> = match std::fs::read_dir(models_dir) {
            Ok(entries) => entries.filter_map(|e| e.ok().map(|e| e.path())).collect(),
            Err(_) => Vec::new(),
        };
        folders.sort();
        for folder in folders {
            let (Ok(card), Ok(nnef)) = (
                std::fs::read(folder.join(CARD_FILE)),
                std::fs::read(folder.join(NNEF_FILE)),
            ) else {
                continue;
            };
            let card = match ModelCard::from_json(&card) {
                Ok(card) => card,
                Err(e) => {
                    tracing::warn!("{} is not registered: its card: {e}", folder.display());
                    continue;
                }
            };
            let Some(name) = folder.file_name().and_then(|n| n.to_str()) else {
                continue;
            };
            let kind = card.kind;
            if crate::models::validate_nnef(&nnef, kind).is_err()
                || self.model_by_name(name).is_some()
            {
                continue;
            }
            self.add_model(NewModel {
                name: name.to_owned(),
                record_source: ModelSource::Shipped,
                job_id: None,
                leg: card.leg.map(|l| l.code().to_owned()),
                onnx: std::fs::read(folder.join(ONNX_FILE)).ok(),
                interface: std::fs::read(folder.join(INTERFACE_FILE)).ok(),
                nnef,
                card,
                kind,
            })?;
            registered.push(name.to_owned());
        }
        self.db().set_meta(SHIPPED_KEY, &now().to_string())?;
        Ok(registered)
    }
}
