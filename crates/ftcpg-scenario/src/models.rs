//! The networks a session drives with, each checked for its role's sizes, fetched by the
//! references a scenario names them with (`model_ref`).

use ftcpg_control::check_shape;
use ftcpg_nn::Network;
use ftcpg_schema::ModelKind;

use crate::ScenarioError;
use crate::format::{ModelRefs, ModelRole, ScopedRef};
use crate::model_ref::{FaultScope, ModelRef};

/// Loaded networks, each checked for its shape; `None` where a model is missing or broken.
#[derive(Clone, Debug, Default)]
pub struct Models {
    pub healthy: Option<Network>,
    /// π^f and the legs it was trained for.
    pub fault: Option<(FaultScope, Network)>,
    /// The leg-state discriminator (10 × s^h → 3 × 3 logits, or 12 × 3 for any leg) and its
    /// legs.
    pub discriminator: Option<(FaultScope, Network)>,
    /// Where each came from: "bundled" or the server's model name.
    pub names: ModelNames,
    /// How a scenario names each.
    pub refs: ModelRefs,
    /// One line per model that could not be loaded.
    pub problems: Vec<String>,
}

#[derive(Clone, Debug, Default)]
pub struct ModelNames {
    pub healthy: String,
    pub fault: String,
    pub discriminator: String,
}

/// Where a replay gets the NNEF bytes of the models its scenario names.
pub trait ModelSource {
    /// The archive, or why it cannot be had ("not bundled", "no such file").
    fn nnef(&self, model: &ModelRef) -> Result<Vec<u8>, String>;
}

fn unavailable(model: &ModelRef, why: String) -> ScenarioError {
    ScenarioError::Model {
        model: model.to_string(),
        why,
    }
}

/// `model`'s NNEF archive from `source`, or an error naming it.
pub(crate) fn fetch(source: &dyn ModelSource, model: &ModelRef) -> Result<Vec<u8>, ScenarioError> {
    source.nnef(model).map_err(|why| unavailable(model, why))
}

fn checked(
    bytes: &[u8],
    role: &'static str,
    inputs: usize,
    outputs: usize,
) -> Result<Network, String> {
    Network::from_nnef(bytes)
        .map_err(|e| e.to_string())
        .and_then(|n| {
            check_shape(&n, role, inputs, outputs)
                .map(|()| n)
                .map_err(|e| e.to_string())
        })
        .map_err(|e| format!("{role}: {e}"))
}

impl Models {
    /// No models: only the open-loop CPG can drive.
    pub fn none() -> Self {
        Models::default()
    }

    /// Puts one network in place from an NNEF archive, checked for its role's sizes; on error
    /// nothing changes. `name` is what the UI shows, `model` what a scenario records.
    pub fn install(
        &mut self,
        role: ModelRole,
        bytes: &[u8],
        name: &str,
        model: ModelRef,
    ) -> Result<(), String> {
        match role {
            ModelRole::Healthy => {
                let (inputs, outputs) = ModelKind::Healthy.dims();
                let n = checked(bytes, "healthy policy", inputs, outputs)?;
                self.healthy = Some(n);
                self.names.healthy = name.to_owned();
                self.refs.healthy = Some(model);
            }
            ModelRole::Fault(scope) => {
                let (inputs, outputs) = scope.kinds().0.dims();
                let n = checked(bytes, "fault policy", inputs, outputs)?;
                self.fault = Some((scope, n));
                self.names.fault = name.to_owned();
                self.refs.fault = Some(ScopedRef { model, scope });
            }
            ModelRole::Discriminator(scope) => {
                let (inputs, outputs) = scope.kinds().1.dims();
                let n = checked(bytes, "discriminator", inputs, outputs)?;
                self.discriminator = Some((scope, n));
                self.names.discriminator = name.to_owned();
                self.refs.discriminator = Some(ScopedRef { model, scope });
            }
        }
        Ok(())
    }

    /// The models a scenario names, from `source`; any that cannot be had or does not fit
    /// its role is an error naming it.
    pub fn resolve(refs: &ModelRefs, source: &dyn ModelSource) -> Result<Self, ScenarioError> {
        let mut models = Models::none();
        if let Some(model) = &refs.healthy {
            models.install_from(ModelRole::Healthy, model, source)?;
        }
        if let Some(r) = &refs.fault {
            models.install_from(ModelRole::Fault(r.scope), &r.model, source)?;
        }
        if let Some(r) = &refs.discriminator {
            models.install_from(ModelRole::Discriminator(r.scope), &r.model, source)?;
        }
        Ok(models)
    }

    /// Installs `model` from `source` under `role`.
    pub fn install_from(
        &mut self,
        role: ModelRole,
        model: &ModelRef,
        source: &dyn ModelSource,
    ) -> Result<(), ScenarioError> {
        let bytes = fetch(source, model)?;
        self.install(role, &bytes, &model.to_string(), model.clone())
            .map_err(|why| unavailable(model, why))
    }

    /// What FT-CPG protects: the fault policy's scope, when the discriminator's is the same.
    pub fn ft_cpg_scope(&self) -> Option<FaultScope> {
        match (&self.healthy, &self.fault, &self.discriminator) {
            (Some(_), Some((a, _)), Some((b, _))) if a == b => Some(*a),
            _ => None,
        }
    }

    /// Whether FT-CPG can run: π^h, and π^f and a discriminator of the same leg (or both of
    /// any leg).
    pub fn has_ft_cpg(&self) -> bool {
        self.ft_cpg_scope().is_some()
    }
}
