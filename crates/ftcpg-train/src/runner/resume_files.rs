//! The files a resumed run reads beside its checkpoint: the discriminator copy and the curriculum's counts.

use std::path::Path;

use crate::config::TrainConfig;
use crate::curriculum::LegStateCurriculum;
use crate::estimated::{DISCRIMINATOR_FILE, read_discriminator};
use crate::run_error::{TrainError, io_error, read_error};
use ftcpg_schema::files::CURRICULUM_FILE;

/// A file of the run folder.
pub(super) fn read(path: &Path) -> Result<Vec<u8>, TrainError> {
    std::fs::read(path).map_err(read_error(path))
}

/// A resumed run's discriminator copy. Amended with `[estimated_leg_state]`, the run takes the
/// file it names afresh (it may have been replaced in place); when that file is gone, the copy
/// it already has stands in only if it came from the same path. A plain resume keeps its copy.
/// Either way the copy must exist before training starts.
pub(super) fn keep_discriminator(
    dir: &Path,
    config: &TrainConfig,
    stored: &TrainConfig,
    amended: bool,
) -> Result<(), TrainError> {
    let Some(estimated) = &config.estimated_leg_state else {
        return Ok(());
    };
    let path = dir.join(DISCRIMINATOR_FILE);
    let io = io_error(&path);
    let same_path = stored
        .estimated_leg_state
        .as_ref()
        .is_some_and(|s| s.discriminator == estimated.discriminator);
    let named_is_there = Path::new(&estimated.discriminator).exists();
    if amended && (named_is_there || !same_path) {
        let bytes = read_discriminator(estimated)?;
        return crate::checkpoint::write_atomic(&path, &bytes).map_err(io);
    }
    if !path.exists() {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::NotFound,
            "is missing, but the run trains with [estimated_leg_state]: restore it from the run \
             folder, or resume with --config naming the discriminator",
        )));
    }
    Ok(())
}

/// The counts saved beside the checkpoint at `iteration`; fresh ones when there are none and
/// the checkpoint's own config had no curriculum (one is being added now).
pub(super) fn load_curriculum(
    dir: &Path,
    config: crate::curriculum::CurriculumConfig,
    faults: ftcpg_env::FaultSampling,
    iteration: u64,
    had_curriculum: bool,
) -> Result<LegStateCurriculum, TrainError> {
    let path = dir.join(CURRICULUM_FILE);
    let bad = |reason: String| TrainError::Curriculum {
        path: path.display().to_string(),
        reason,
    };
    match std::fs::read_to_string(&path) {
        Ok(text) => LegStateCurriculum::from_json(&text, config, faults, iteration).map_err(bad),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound && !had_curriculum => {
            Ok(LegStateCurriculum::for_faults(config, faults))
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(bad(
            "is missing, but the run trains with a [curriculum]: restore it from the run folder"
                .into(),
        )),
        Err(source) => Err(read_error(&path)(source)),
    }
}
