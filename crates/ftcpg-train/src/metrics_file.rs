//! A run's `metrics.jsonl` as a trainer opens it: without the rows of work its checkpoint lost.

use std::fs::{File, OpenOptions};
use std::path::Path;

use ftcpg_schema::metrics::MetricsLine;

use crate::checkpoint::write_atomic;
use crate::run_error::{TrainError, io_error, read_error};

/// Opens `path` for appending, after dropping what a killed chunk wrote past its checkpoint:
/// the rows of steps (iterations or epochs) after `last_step`, which the resumed chunk trains
/// again and logs anew, and a last line cut short without its newline, which the next row
/// would otherwise be glued to. Other lines stay as they are, even ones this build cannot
/// read. The file is rewritten atomically, and only when something is dropped.
pub(crate) fn open_for_append(path: &Path, last_step: u64) -> Result<File, TrainError> {
    match std::fs::read(path) {
        Ok(bytes) => {
            let kept = kept_rows(&bytes, last_step);
            if kept.len() != bytes.len() {
                tracing::info!(
                    path = %path.display(),
                    dropped_bytes = bytes.len() - kept.len(),
                    last_step,
                    "dropping metrics rows past the checkpoint"
                );
                write_atomic(path, &kept).map_err(io_error(path))?;
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(read_error(path)(e)),
    }
    OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(io_error(path))
}

fn kept_rows(bytes: &[u8], last_step: u64) -> Vec<u8> {
    let mut kept = Vec::with_capacity(bytes.len());
    for line in bytes.split_inclusive(|&b| b == b'\n') {
        if !line.ends_with(b"\n") {
            continue;
        }
        let step = std::str::from_utf8(line)
            .ok()
            .and_then(|text| MetricsLine::parse(text.trim_end()))
            .map(|row| row.step());
        if step.is_none_or(|s| s <= last_step) {
            kept.extend_from_slice(line);
        }
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftcpg_learn::ppo::IterationStats;
    use ftcpg_schema::metrics::IterationLine;

    fn row(iteration: u64) -> String {
        let line = IterationLine {
            stats: IterationStats {
                iteration,
                ..IterationStats::default()
            },
            wall_seconds: iteration as f64,
            samples_per_second: 1.0,
        };
        format!("{}\n", serde_json::to_string(&line).unwrap())
    }

    #[test]
    fn rows_past_the_checkpoint_and_a_cut_line_are_dropped() {
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("metrics.jsonl");
        let unknown = "{\"a row of another build\":1}\n";
        let text = format!(
            "{}{unknown}{}{}{{\"iteration\":4,\"wall",
            row(1),
            row(2),
            row(3)
        );
        std::fs::write(&path, &text).unwrap();
        drop(open_for_append(&path, 2).unwrap());
        let expected = format!("{}{unknown}{}", row(1), row(2));
        assert_eq!(std::fs::read_to_string(&path).unwrap(), expected);

        // Nothing past the checkpoint: the file is left as it is, and appended to.
        use std::io::Write;
        let mut file = open_for_append(&path, 2).unwrap();
        write!(file, "{}", row(3)).unwrap();
        drop(file);
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            format!("{expected}{}", row(3))
        );
    }

    #[test]
    fn a_missing_file_is_created_and_a_folder_is_an_error() {
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("metrics.jsonl");
        drop(open_for_append(&path, 0).unwrap());
        assert!(path.exists());
        let err = open_for_append(tmp.path(), 0).unwrap_err().to_string();
        assert!(err.contains(&tmp.path().display().to_string()), "{err}");
    }
}
