//! SQLite storage of model and job records, with numbered migrations.

use std::path::Path;

use rusqlite::{Connection, OptionalExtension, Row, params};

use crate::error::StoreError;
use crate::records::{JobRecord, JobStatus, ModelFigures, ModelKind, ModelRecord, ModelSource};

/// Schema versions in order; `PRAGMA user_version` says how many have been applied.
const MIGRATIONS: &[&str] = &["CREATE TABLE models (
        id TEXT PRIMARY KEY,
        name TEXT NOT NULL UNIQUE,
        kind TEXT NOT NULL,
        leg TEXT,
        input_dim INTEGER NOT NULL,
        output_dim INTEGER NOT NULL,
        source TEXT NOT NULL,
        job_id TEXT,
        has_onnx INTEGER NOT NULL,
        figures TEXT NOT NULL,
        created_at INTEGER NOT NULL
    );
    CREATE TABLE jobs (
        id TEXT PRIMARY KEY,
        name TEXT NOT NULL,
        kind TEXT NOT NULL,
        leg TEXT,
        status TEXT NOT NULL,
        config TEXT NOT NULL,
        max_minutes REAL,
        created_at INTEGER NOT NULL,
        started_at INTEGER,
        finished_at INTEGER,
        step INTEGER NOT NULL,
        total_steps INTEGER NOT NULL,
        model_id TEXT,
        error TEXT,
        attempts INTEGER NOT NULL,
        pid INTEGER
    );
    CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);"];

/// The database; one connection, used under the server's lock.
#[derive(Debug)]
pub struct Database {
    conn: Connection,
}

fn corrupt(what: &str, value: &str) -> rusqlite::Error {
    rusqlite::Error::FromSqlConversionFailure(
        0,
        rusqlite::types::Type::Text,
        format!("unknown {what} {value:?}").into(),
    )
}

/// SQLite integers are i64; our counts and times are never negative.
fn uint(row: &Row<'_>, name: &str) -> rusqlite::Result<u64> {
    Ok(row.get::<_, i64>(name)?.max(0) as u64)
}

fn opt_uint(row: &Row<'_>, name: &str) -> rusqlite::Result<Option<u64>> {
    Ok(row.get::<_, Option<i64>>(name)?.map(|v| v.max(0) as u64))
}

fn int(v: u64) -> i64 {
    i64::try_from(v).unwrap_or(i64::MAX)
}

fn opt_int(v: Option<u64>) -> Option<i64> {
    v.map(int)
}

fn model_from_row(row: &Row<'_>) -> rusqlite::Result<ModelRecord> {
    let kind: String = row.get("kind")?;
    let source: String = row.get("source")?;
    let figures: String = row.get("figures")?;
    Ok(ModelRecord {
        id: row.get("id")?,
        name: row.get("name")?,
        kind: ModelKind::parse(&kind).ok_or_else(|| corrupt("model kind", &kind))?,
        leg: row.get("leg")?,
        input_dim: uint(row, "input_dim")? as usize,
        output_dim: uint(row, "output_dim")? as usize,
        source: serde_json::from_value(serde_json::Value::String(source.clone()))
            .map_err(|_| corrupt("model source", &source))?,
        job_id: row.get("job_id")?,
        has_onnx: row.get("has_onnx")?,
        figures: serde_json::from_str::<ModelFigures>(&figures)
            .map_err(|_| corrupt("figures", &figures))?,
        created_at: uint(row, "created_at")?,
    })
}

fn job_from_row(row: &Row<'_>) -> rusqlite::Result<JobRecord> {
    let kind: String = row.get("kind")?;
    let status: String = row.get("status")?;
    Ok(JobRecord {
        id: row.get("id")?,
        name: row.get("name")?,
        kind: ModelKind::parse(&kind).ok_or_else(|| corrupt("model kind", &kind))?,
        leg: row.get("leg")?,
        status: JobStatus::parse(&status).ok_or_else(|| corrupt("job status", &status))?,
        config: row.get("config")?,
        max_minutes: row.get("max_minutes")?,
        created_at: uint(row, "created_at")?,
        started_at: opt_uint(row, "started_at")?,
        finished_at: opt_uint(row, "finished_at")?,
        step: uint(row, "step")?,
        total_steps: uint(row, "total_steps")?,
        model_id: row.get("model_id")?,
        error: row.get("error")?,
        attempts: uint(row, "attempts")? as u32,
        pid: opt_uint(row, "pid")?.map(|p| p as u32),
    })
}

fn source_str(source: ModelSource) -> &'static str {
    match source {
        ModelSource::Shipped => "shipped",
        ModelSource::Job => "job",
        ModelSource::Upload => "upload",
    }
}

impl Database {
    /// Opens (creating) the file and applies missing migrations. WAL with full sync: a
    /// committed row survives a crash of the process or the machine.
    pub fn open(path: &Path) -> Result<Self, StoreError> {
        let conn = Connection::open(path)?;
        conn.pragma_update(None, "journal_mode", "WAL")?;
        conn.pragma_update(None, "synchronous", "FULL")?;
        conn.busy_timeout(std::time::Duration::from_secs(5))?;
        let mut db = Self { conn };
        db.migrate()?;
        Ok(db)
    }

    fn migrate(&mut self) -> Result<(), StoreError> {
        let applied: i64 = self
            .conn
            .query_row("PRAGMA user_version", [], |r| r.get(0))?;
        let applied = applied.max(0) as usize;
        if applied > MIGRATIONS.len() {
            return Err(StoreError::Corrupt(format!(
                "the database has schema version {applied}, newer than this server's {}",
                MIGRATIONS.len()
            )));
        }
        for (i, sql) in MIGRATIONS.iter().enumerate().skip(applied) {
            let tx = self.conn.transaction()?;
            tx.execute_batch(sql)?;
            tx.pragma_update(None, "user_version", (i + 1) as i64)?;
            tx.commit()?;
        }
        Ok(())
    }

    pub fn meta(&self, key: &str) -> Result<Option<String>, StoreError> {
        Ok(self
            .conn
            .query_row("SELECT value FROM meta WHERE key = ?1", [key], |r| r.get(0))
            .optional()?)
    }

    pub fn set_meta(&self, key: &str, value: &str) -> Result<(), StoreError> {
        self.conn.execute(
            "INSERT INTO meta (key, value) VALUES (?1, ?2)
             ON CONFLICT(key) DO UPDATE SET value = excluded.value",
            [key, value],
        )?;
        Ok(())
    }

    pub fn models(&self) -> Result<Vec<ModelRecord>, StoreError> {
        let mut stmt = self.conn.prepare("SELECT * FROM models ORDER BY rowid")?;
        let rows = stmt.query_map([], model_from_row)?;
        Ok(rows.collect::<Result<_, _>>()?)
    }

    pub fn insert_model(&self, m: &ModelRecord) -> Result<(), StoreError> {
        let figures = serde_json::to_string(&m.figures).expect("figures serialise");
        self.conn.execute(
            "INSERT INTO models (id, name, kind, leg, input_dim, output_dim, source, job_id,
                                 has_onnx, figures, created_at)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)",
            params![
                m.id,
                m.name,
                m.kind.as_str(),
                m.leg,
                int(m.input_dim as u64),
                int(m.output_dim as u64),
                source_str(m.source),
                m.job_id,
                m.has_onnx,
                figures,
                int(m.created_at)
            ],
        )?;
        Ok(())
    }

    pub fn delete_model(&self, id: &str) -> Result<bool, StoreError> {
        Ok(self
            .conn
            .execute("DELETE FROM models WHERE id = ?1", [id])?
            > 0)
    }

    pub fn jobs(&self) -> Result<Vec<JobRecord>, StoreError> {
        let mut stmt = self
            .conn
            .prepare("SELECT * FROM jobs ORDER BY created_at, id")?;
        let rows = stmt.query_map([], job_from_row)?;
        Ok(rows.collect::<Result<_, _>>()?)
    }

    /// Inserts or replaces the whole record.
    pub fn save_job(&self, j: &JobRecord) -> Result<(), StoreError> {
        self.conn.execute(
            "INSERT OR REPLACE INTO jobs (id, name, kind, leg, status, config, max_minutes,
                created_at, started_at, finished_at, step, total_steps, model_id, error,
                attempts, pid)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)",
            params![
                j.id,
                j.name,
                j.kind.as_str(),
                j.leg,
                j.status.as_str(),
                j.config,
                j.max_minutes,
                int(j.created_at),
                opt_int(j.started_at),
                opt_int(j.finished_at),
                int(j.step),
                int(j.total_steps),
                j.model_id,
                j.error,
                j.attempts,
                j.pid
            ],
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job() -> JobRecord {
        JobRecord {
            id: "j_0123456789abcdef".into(),
            name: "smoke".into(),
            kind: ModelKind::Healthy,
            leg: None,
            status: JobStatus::Queued,
            config: "[run]\n".into(),
            max_minutes: Some(1.5),
            created_at: 7,
            started_at: None,
            finished_at: None,
            step: 0,
            total_steps: 3,
            model_id: None,
            error: None,
            attempts: 0,
            pid: Some(42),
        }
    }

    #[test]
    fn records_survive_reopening_and_migrations_run_once() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("db.sqlite");
        let mut j = job();
        {
            let db = Database::open(&path).unwrap();
            db.save_job(&j).unwrap();
            j.status = JobStatus::Running;
            db.save_job(&j).unwrap();
            db.set_meta("shipped", "1").unwrap();
        }
        let db = Database::open(&path).unwrap();
        assert_eq!(db.jobs().unwrap(), vec![j]);
        assert_eq!(db.meta("shipped").unwrap().as_deref(), Some("1"));
    }

    #[test]
    fn model_names_are_unique() {
        let dir = tempfile::tempdir().unwrap();
        let db = Database::open(&dir.path().join("db.sqlite")).unwrap();
        let m = ModelRecord {
            id: "m_0123456789abcdef".into(),
            name: "healthy".into(),
            kind: ModelKind::Healthy,
            leg: None,
            input_dim: 73,
            output_dim: 12,
            source: ModelSource::Shipped,
            job_id: None,
            has_onnx: true,
            figures: ModelFigures::default(),
            created_at: 1,
        };
        db.insert_model(&m).unwrap();
        let twin = ModelRecord {
            id: "m_1123456789abcdef".into(),
            ..m.clone()
        };
        assert!(db.insert_model(&twin).is_err());
        assert_eq!(db.models().unwrap(), vec![m]);
        assert!(db.delete_model("m_0123456789abcdef").unwrap());
        assert!(db.models().unwrap().is_empty());
    }
}
