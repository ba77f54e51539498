//! Why an environment config was refused (the simulation's, the CPG's, or a range of the
//! environment's own, its sudden faults' among them).

use ftcpg_cpg::ParamError;
use ftcpg_sim::SimConfigError;

/// An environment setting that cannot work.
#[derive(Debug, thiserror::Error)]
pub enum EnvConfigError {
    #[error(transparent)]
    Sim(#[from] SimConfigError),
    #[error(transparent)]
    Cpg(#[from] ParamError),
    #[error("env setting {name} = {value} is out of range: {reason}")]
    Range {
        name: &'static str,
        value: String,
        reason: &'static str,
    },
}
