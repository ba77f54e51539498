//! A pinned scenario: FT-CPG with the shipped FL models on rough ground, a sudden fault of
//! the FL calf mid-stride, a turn, a locked thigh and a heal (`tests/scenarios/`). Native and
//! wasm must replay it to [`SUDDEN_FAULT_DIGEST`], which is what makes a shared link replay
//! the same in every browser and in `ftcpg replay`.

use crate::model_ref::ModelRef;
use crate::models::ModelSource;

/// The scenario file's text.
pub const SUDDEN_FAULT_SCENARIO: &str =
    include_str!("../../../tests/scenarios/sudden_fault_FL.json");

/// Its digest after the last step with [`SHIPPED_FL_MODELS`]. Retraining one of them, or changing the simulation, the
/// controllers or the session, changes it: re-pin it on purpose.
pub const SUDDEN_FAULT_DIGEST: u64 = 0x212d_c34b_5f70_cf39;

/// The shipped models the playground bundles, by the names scenarios give them (their folders
/// under `models/`): π^h, and π^f with the discriminator for the FL leg.
pub const SHIPPED_FL_MODELS: NamedModels<'static> = NamedModels(&[
    (
        "healthy",
        include_bytes!("../../../models/healthy/policy.nnef.tar"),
    ),
    (
        "fault_FL",
        include_bytes!("../../../models/fault_FL/policy.nnef.tar"),
    ),
    (
        "discriminator_FL",
        include_bytes!("../../../models/discriminator_FL/policy.nnef.tar"),
    ),
]);

/// Models by their bundled names, from bytes in memory.
#[derive(Clone, Copy, Debug)]
pub struct NamedModels<'a>(pub &'a [(&'a str, &'a [u8])]);

impl ModelSource for NamedModels<'_> {
    fn nnef(&self, model: &ModelRef) -> Result<Vec<u8>, String> {
        let names = || {
            let names: Vec<&str> = self.0.iter().map(|(n, _)| *n).collect();
            names.join(", ")
        };
        match model {
            ModelRef::Bundled(name) => self
                .0
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, bytes)| bytes.to_vec())
                .ok_or_else(|| format!("not one of the bundled models ({})", names())),
            ModelRef::Sha256(_) => Err(format!("only bundled models are here ({})", names())),
        }
    }
}
