//! How a scenario names a model and the faults it serves: `bundled:NAME` or `sha256:HEX`,
//! and a leg ("FL") or "any".

use std::fmt;
use std::str::FromStr;

use ftcpg_robot::Leg;
use ftcpg_schema::ModelKind;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// The faults a fault policy or discriminator was trained for.
/// Written as the leg's code ("FL") or "any".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum FaultScope {
    /// One leg's, as in the paper (and through the sagittal mirror the other side's).
    Leg(Leg),
    /// Any leg's (beyond the paper): π^f sees the whole robot's Z, the discriminator names 12
    /// joints.
    AnyLeg,
}

impl TryFrom<String> for FaultScope {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        match s.as_str() {
            "any" => Ok(FaultScope::AnyLeg),
            leg => leg
                .parse()
                .map(FaultScope::Leg)
                .map_err(|_| format!("bad fault scope {s:?}: a leg (FL, FR, HL, HR) or \"any\"")),
        }
    }
}

impl From<FaultScope> for String {
    fn from(scope: FaultScope) -> String {
        match scope {
            FaultScope::Leg(leg) => leg.code().to_owned(),
            FaultScope::AnyLeg => "any".to_owned(),
        }
    }
}

impl FaultScope {
    /// The kinds of π^f and of the discriminator for this scope.
    pub(crate) fn kinds(self) -> (ModelKind, ModelKind) {
        match self {
            FaultScope::Leg(_) => (ModelKind::Fault, ModelKind::Discriminator),
            FaultScope::AnyLeg => (ModelKind::FaultAnyLeg, ModelKind::DiscriminatorAnyLeg),
        }
    }
}

impl fmt::Display for FaultScope {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FaultScope::Leg(leg) => write!(f, "{leg}"),
            FaultScope::AnyLeg => f.write_str("any leg"),
        }
    }
}

/// A model as a scenario names it: `bundled:NAME` (a model folder the page and the CLI both
/// have, e.g. `bundled:fault_FL`) or `sha256:HEX` of its NNEF archive (a server's).
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum ModelRef {
    Bundled(String),
    Sha256(String),
}

impl ModelRef {
    pub fn of_nnef(bytes: &[u8]) -> Self {
        let hash = Sha256::digest(bytes);
        ModelRef::Sha256(hash.iter().map(|b| format!("{b:02x}")).collect())
    }
}

impl fmt::Display for ModelRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelRef::Bundled(name) => write!(f, "bundled:{name}"),
            ModelRef::Sha256(hex) => write!(f, "sha256:{hex}"),
        }
    }
}

impl FromStr for ModelRef {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("bad model {s:?}: expected bundled:NAME or sha256:HEX (64 digits)");
        match s.split_once(':').ok_or_else(bad)? {
            ("bundled", name)
                if !name.is_empty()
                    && name.len() <= 64
                    && name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || "_-".contains(c)) =>
            {
                Ok(ModelRef::Bundled(name.to_owned()))
            }
            ("sha256", hex)
                if hex.len() == 64 && hex.chars().all(|c| matches!(c, '0'..='9' | 'a'..='f')) =>
            {
                Ok(ModelRef::Sha256(hex.to_owned()))
            }
            _ => Err(bad()),
        }
    }
}

impl TryFrom<String> for ModelRef {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        s.parse()
    }
}

impl From<ModelRef> for String {
    fn from(r: ModelRef) -> String {
        r.to_string()
    }
}
