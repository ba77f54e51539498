//! What a trained network takes and gives, written beside it as `policy.json`: the layout of
//! its input and output vectors (names, order, units, what each value means), the joint order,
//! the standing pose, the PD gains and rates, and the CPG the actions drive — enough to run a
//! shipped ONNX policy in another simulator without guessing.

use ftcpg_cpg::CpgParams;
use ftcpg_robot::{JointId, Leg, RobotSpec};
use ftcpg_schema::ModelKind;
use serde::{Deserialize, Serialize};

use crate::EnvConfig;
use crate::layout::*;

mod fields;
use fields::*;

/// The interface format this build writes.
pub const INTERFACE_VERSION: u32 = 1;

/// One model folder's `policy.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyInterface {
    pub format: String,
    pub version: u32,
    /// The card's kind: healthy, fault, fault_any_leg, discriminator, …
    pub kind: ModelKind,
    /// The leg a fault policy or discriminator of one leg was trained for.
    pub leg: Option<Leg>,
    pub input: VectorLayout,
    pub output: VectorLayout,
    /// The 12 joints in the order of every per-joint quantity.
    pub joints: Vec<String>,
    pub standing_pose_rad: Vec<f32>,
    pub pd: PdControl,
    pub rates: Rates,
    /// The CPG (eqs. 1–9) that the policies' actions modulate, and its parameters.
    pub cpg: CpgParams,
    pub robot: RobotDescription,
}

/// A flat float vector: its size and what each range of it is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VectorLayout {
    pub size: usize,
    /// What happens before the first layer (inputs) or after the last (outputs).
    pub scaling: String,
    pub fields: Vec<Field>,
}

/// Values `start..end` of a vector.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Field {
    pub name: String,
    pub start: usize,
    pub end: usize,
    pub unit: String,
    pub meaning: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdControl {
    /// τ = kp (q* − q) − kd q̇, clipped to the limits, on every healthy joint.
    pub kp: f32,
    pub kd: f32,
    pub torque_limits_nm: Vec<f32>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rates {
    pub physics_hz: f32,
    /// The policy steps every `decimation` physics steps; the CPG and PD run every one.
    pub policy_hz: f32,
    pub decimation: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotDescription {
    /// The robot description in the ftcpg repository.
    pub description: String,
    /// Its sha256, so that a copy can be checked.
    pub sha256: String,
}

impl PolicyInterface {
    /// The interface of a model of `kind` (the card's) trained in `env`.
    pub fn new(kind: ModelKind, leg: Option<Leg>, env: &EnvConfig, robot_sha256: &str) -> Self {
        let spec = RobotSpec::go1();
        let cpg = env.cpg;
        let sim = env.sim;
        let decimation = env.decimation as u32;
        let inside = "none: the network normalises its input itself ((x − mean) / std, \
                      clipped to ±5, baked into its first layer)";
        let history = format!(
            "{HISTORY_LEN} × s^h ({HEALTHY_OBS_DIM} each, the layout below), oldest first; {inside}"
        );
        let history_fields = || {
            (0..HISTORY_LEN)
                .flat_map(|k| shifted(healthy_observation(), k * HEALTHY_OBS_DIM))
                .collect::<Vec<_>>()
        };
        let policy_out = |fields| VectorLayout {
            size: FAULT_ACTION_DIM.max(HEALTHY_ACTION_DIM),
            scaling: "clip each value to [−1, 1], then as each field says".into(),
            fields,
        };
        let logits = |joints: Vec<String>| {
            let size = 3 * joints.len();
            VectorLayout {
                size,
                scaling: "logits; softmax over each joint's three".into(),
                fields: vec![field(
                    "logits",
                    0..size,
                    "1",
                    &format!("{} × (healthy, locked, power loss)", joints.join(", ")),
                )],
            }
        };
        let (input, output) = match kind {
            ModelKind::Healthy | ModelKind::Baseline => (
                VectorLayout {
                    size: HEALTHY_OBS_DIM,
                    scaling: inside.into(),
                    fields: healthy_observation(),
                },
                VectorLayout {
                    size: HEALTHY_ACTION_DIM,
                    ..policy_out(healthy_action(&cpg))
                },
            ),
            ModelKind::Fault | ModelKind::FaultAnyLeg | ModelKind::Mixed => {
                let any = kind == ModelKind::FaultAnyLeg;
                (
                    VectorLayout {
                        size: if any {
                            ANY_LEG_FAULT_OBS_DIM
                        } else {
                            FAULT_OBS_DIM
                        },
                        scaling: inside.into(),
                        fields: fault_observation(leg, any),
                    },
                    policy_out(fault_action(&cpg, kind == ModelKind::Mixed)),
                )
            }
            ModelKind::BaselinePd | ModelKind::JointMasking => {
                // `expected` describes a baseline with the default env: legged_gym's scale.
                let scale = match env.action {
                    crate::ActionSpace::JointTargets { scale } => scale,
                    crate::ActionSpace::Cpg => crate::LEGGED_GYM_ACTION_SCALE,
                };
                let (size, fields) = if kind == ModelKind::JointMasking {
                    (JOINT_MASKING_OBS_DIM, joint_masking_observation())
                } else {
                    (JOINT_PD_OBS_DIM, joint_pd_observation())
                };
                (
                    VectorLayout {
                        size,
                        scaling: inside.into(),
                        fields,
                    },
                    VectorLayout {
                        size: JOINT_PD_ACTION_DIM,
                        scaling: format!(
                            "clip each value to ±{}, then as the field says",
                            crate::JOINT_ACTION_CLIP
                        ),
                        fields: joint_pd_action(scale),
                    },
                )
            }
            ModelKind::Discriminator => (
                VectorLayout {
                    size: DISCRIMINATOR_INPUT_DIM,
                    scaling: history,
                    fields: history_fields(),
                },
                logits(vec!["hip".into(), "thigh".into(), "calf".into()]),
            ),
            ModelKind::DiscriminatorAnyLeg => (
                VectorLayout {
                    size: DISCRIMINATOR_INPUT_DIM,
                    scaling: history,
                    fields: history_fields(),
                },
                logits(JointId::all().map(|j| j.to_string()).collect()),
            ),
            ModelKind::JointStatusEstimator => (
                VectorLayout {
                    size: JOINT_STATUS_INPUT_DIM,
                    scaling: format!(
                        "{HISTORY_LEN} × s^pd ({JOINT_PD_OBS_DIM} each, the layout below), oldest first; {inside}"
                    ),
                    fields: (0..HISTORY_LEN)
                        .flat_map(|k| shifted(joint_pd_observation(), k * JOINT_PD_OBS_DIM))
                        .collect(),
                },
                logits(JointId::all().map(|j| j.to_string()).collect()),
            ),
        };
        Self {
            format: "ftcpg-policy-interface".into(),
            version: INTERFACE_VERSION,
            kind,
            leg,
            input,
            output,
            joints: JointId::all().map(|j| j.to_string()).collect(),
            standing_pose_rad: spec.standing_pose.to_vec(),
            pd: PdControl {
                kp: sim.kp,
                kd: sim.kd,
                torque_limits_nm: spec.torque_limits().to_vec(),
            },
            rates: Rates {
                physics_hz: 1.0 / sim.dt,
                policy_hz: 1.0 / (sim.dt * decimation as f32),
                decimation,
            },
            cpg,
            robot: RobotDescription {
                description: "assets/go1/go1.urdf".into(),
                sha256: robot_sha256.into(),
            },
        }
    }

    /// Why this interface does not fit a network of `inputs` → `outputs`, if it does not.
    pub fn mismatch(&self, inputs: usize, outputs: usize) -> Option<String> {
        (self.input.size != inputs || self.output.size != outputs).then(|| {
            format!(
                "policy.json says {} → {} for a {} model, the network is {inputs} → {outputs}",
                self.input.size, self.output.size, self.kind
            )
        })
    }
}

/// The sha256 of the robot description this build simulates (`ftcpg_robot::GO1_URDF`), hex.
pub fn robot_sha256() -> String {
    use sha2::Digest;
    sha2::Sha256::digest(ftcpg_robot::GO1_URDF.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl PolicyInterface {
    /// How this build runs a model of `kind` for `leg`: the interface a `policy.json` that
    /// comes with an uploaded model must match.
    pub fn expected(kind: ModelKind, leg: Option<Leg>) -> Self {
        Self::new(kind, leg, &EnvConfig::default(), &robot_sha256())
    }

    /// What in `self` differs from `expected`, one line per part: sizes, field names and
    /// ranges, joints, pose, gains, rates, CPG and robot. The prose (units, meanings,
    /// scaling notes) is not compared, so a reworded description still matches.
    pub fn differences(&self, expected: &Self) -> Vec<String> {
        fn show<T: Serialize>(value: &T) -> String {
            serde_json::to_string(value).unwrap_or_default()
        }
        // Around the first character where the two differ, so a long array shows its
        // mismatch rather than its shared start.
        fn excerpt(text: &str, from: usize) -> String {
            let chars: Vec<char> = text.chars().collect();
            let start = from.saturating_sub(20);
            let end = (start + 60).min(chars.len());
            let cut: String = chars[start..end].iter().collect();
            let before = if start > 0 { "…" } else { "" };
            let after = if end < chars.len() { "…" } else { "" };
            format!("{before}{cut}{after}")
        }
        fn layout(v: &VectorLayout) -> (usize, Vec<(&str, usize, usize)>) {
            let fields = v.fields.iter().map(|f| (f.name.as_str(), f.start, f.end));
            (v.size, fields.collect())
        }
        let mut found = Vec::new();
        let mut compare = |part: &str, given: String, wanted: String| {
            if given != wanted {
                let from = given
                    .chars()
                    .zip(wanted.chars())
                    .take_while(|(a, b)| a == b)
                    .count();
                let (given, wanted) = (excerpt(&given, from), excerpt(&wanted, from));
                found.push(format!(
                    "{part}: policy.json has {given}, ftcpg runs {wanted}"
                ));
            }
        };
        compare("format", show(&self.format), show(&expected.format));
        compare("version", show(&self.version), show(&expected.version));
        compare("kind", show(&self.kind), show(&expected.kind));
        compare("leg", show(&self.leg), show(&expected.leg));
        compare(
            "input",
            show(&layout(&self.input)),
            show(&layout(&expected.input)),
        );
        compare(
            "output",
            show(&layout(&self.output)),
            show(&layout(&expected.output)),
        );
        compare("joints", show(&self.joints), show(&expected.joints));
        compare(
            "standing_pose_rad",
            show(&self.standing_pose_rad),
            show(&expected.standing_pose_rad),
        );
        compare("pd", show(&self.pd), show(&expected.pd));
        compare("rates", show(&self.rates), show(&expected.rates));
        compare("cpg", show(&self.cpg), show(&expected.cpg));
        compare(
            "robot.sha256",
            show(&self.robot.sha256),
            show(&expected.robot.sha256),
        );
        found
    }
}

#[cfg(test)]
mod tests;
