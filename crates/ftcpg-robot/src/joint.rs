//! Joint and leg names in the paper's order: FL, FR, HL, HR × hip, thigh, calf.

use std::fmt;
use std::str::FromStr;

/// Number of legs.
pub const NUM_LEGS: usize = 4;
/// Number of actuated joints (4 legs × 3).
pub const NUM_JOINTS: usize = 12;

/// A leg, in the paper's order (FL is i = 1 there, index 0 here).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum Leg {
    #[serde(rename = "FL")]
    FrontLeft,
    #[serde(rename = "FR")]
    FrontRight,
    #[serde(rename = "HL")]
    HindLeft,
    #[serde(rename = "HR")]
    HindRight,
}

impl Leg {
    pub const ALL: [Leg; NUM_LEGS] = [
        Leg::FrontLeft,
        Leg::FrontRight,
        Leg::HindLeft,
        Leg::HindRight,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn from_index(i: usize) -> Option<Leg> {
        Self::ALL.get(i).copied()
    }

    /// The paper's abbreviation: "FL", "FR", "HL", "HR".
    pub fn code(self) -> &'static str {
        match self {
            Leg::FrontLeft => "FL",
            Leg::FrontRight => "FR",
            Leg::HindLeft => "HL",
            Leg::HindRight => "HR",
        }
    }

    /// +1 for left legs, −1 for right legs: the sign of the hip's lateral offset.
    pub fn side(self) -> f32 {
        match self {
            Leg::FrontLeft | Leg::HindLeft => 1.0,
            Leg::FrontRight | Leg::HindRight => -1.0,
        }
    }

    /// The same leg on the other side: FL ↔ FR, HL ↔ HR.
    pub fn mirror(self) -> Leg {
        match self {
            Leg::FrontLeft => Leg::FrontRight,
            Leg::FrontRight => Leg::FrontLeft,
            Leg::HindLeft => Leg::HindRight,
            Leg::HindRight => Leg::HindLeft,
        }
    }

    pub fn is_front(self) -> bool {
        matches!(self, Leg::FrontLeft | Leg::FrontRight)
    }
}

impl fmt::Display for Leg {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.code())
    }
}

impl FromStr for Leg {
    type Err = ParseJointError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Leg::ALL
            .into_iter()
            .find(|l| l.code().eq_ignore_ascii_case(s))
            .ok_or_else(|| ParseJointError::UnknownLeg(s.to_owned()))
    }
}

/// The three joints of a leg, from the trunk outwards.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum JointKind {
    /// Abduction/adduction about the trunk's x axis.
    Hip,
    /// Hip flexion about y.
    Thigh,
    /// Knee flexion about y.
    Calf,
}

impl JointKind {
    pub const ALL: [JointKind; 3] = [JointKind::Hip, JointKind::Thigh, JointKind::Calf];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        match self {
            JointKind::Hip => "hip",
            JointKind::Thigh => "thigh",
            JointKind::Calf => "calf",
        }
    }
}

/// One of the 12 actuated joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct JointId {
    pub leg: Leg,
    pub kind: JointKind,
}

impl JointId {
    pub fn new(leg: Leg, kind: JointKind) -> Self {
        Self { leg, kind }
    }

    /// Index in the 12-vector of joint values: `3 · leg + kind`.
    pub fn index(self) -> usize {
        3 * self.leg.index() + self.kind.index()
    }

    pub fn from_index(i: usize) -> Option<Self> {
        let leg = Leg::from_index(i / 3)?;
        Some(Self::new(leg, JointKind::ALL[i % 3]))
    }

    /// All joints in index order.
    pub fn all() -> impl Iterator<Item = JointId> {
        (0..NUM_JOINTS).filter_map(JointId::from_index)
    }

    /// The joint's name in the URDF, e.g. `FL_calf_joint`.
    pub fn urdf_name(self) -> String {
        format!("{self}_joint")
    }
}

impl fmt::Display for JointId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}_{}", self.leg.code(), self.kind.name())
    }
}

impl FromStr for JointId {
    type Err = ParseJointError;

    /// Parses `FL_calf` (case-insensitive; a trailing `_joint` is accepted).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bare = s.strip_suffix("_joint").unwrap_or(s);
        let (leg, kind) = bare
            .split_once('_')
            .ok_or_else(|| ParseJointError::UnknownJoint(s.to_owned()))?;
        let leg: Leg = leg
            .parse()
            .map_err(|_| ParseJointError::UnknownJoint(s.to_owned()))?;
        let kind = JointKind::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(kind))
            .ok_or_else(|| ParseJointError::UnknownJoint(s.to_owned()))?;
        Ok(JointId::new(leg, kind))
    }
}

/// A joint or leg name that is not one of the Go1's.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ParseJointError {
    #[error(
        "unknown joint '{0}' (expected LEG_KIND with LEG in FL, FR, HL, HR and KIND in hip, thigh, calf, e.g. FL_calf)"
    )]
    UnknownJoint(String),
    #[error("unknown leg '{0}' (expected FL, FR, HL or HR)")]
    UnknownLeg(String),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_indices_follow_the_paper_order() {
        let names: Vec<String> = JointId::all().map(|j| j.to_string()).collect();
        assert_eq!(names[0], "FL_hip");
        assert_eq!(names[2], "FL_calf");
        assert_eq!(names[3], "FR_hip");
        assert_eq!(names[11], "HR_calf");
        for (i, j) in JointId::all().enumerate() {
            assert_eq!(j.index(), i);
            assert_eq!(j.to_string().parse::<JointId>().unwrap(), j);
        }
    }

    #[test]
    fn parsing_rejects_unknown_names() {
        assert_eq!("fl_CALF".parse::<JointId>().unwrap().index(), 2);
        assert_eq!("HR_thigh_joint".parse::<JointId>().unwrap().index(), 10);
        for bad in ["FL_knee", "XX_calf", "FLcalf", ""] {
            let err = bad.parse::<JointId>().unwrap_err();
            assert!(err.to_string().contains(&format!("'{bad}'")), "{err}");
        }
    }
}
