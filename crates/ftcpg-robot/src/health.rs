//! Joint faults and the paper's leg states: labels 0 healthy, 1 locked, 2 power loss.

use std::fmt;
use std::str::FromStr;

use crate::joint::{JointId, Leg, NUM_JOINTS};

/// The state of one joint, labelled as in the paper (Section III.C.2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum JointHealth {
    /// Label 0: the motor follows its PD target.
    #[default]
    Healthy = 0,
    /// Label 1: the joint is stuck at the angle it had when it locked.
    Locked = 1,
    /// Label 2: the motor gives no torque; the joint swings freely.
    PowerLoss = 2,
}

impl JointHealth {
    pub const ALL: [JointHealth; 3] = [
        JointHealth::Healthy,
        JointHealth::Locked,
        JointHealth::PowerLoss,
    ];

    pub fn label(self) -> usize {
        self as usize
    }

    pub fn from_label(label: usize) -> Option<Self> {
        Self::ALL.get(label).copied()
    }

    /// The next state in the playground's click cycle: healthy → locked → power loss → healthy.
    pub fn cycled(self) -> Self {
        Self::ALL[(self.label() + 1) % 3]
    }

    /// One row of Z: 1 at this state's label, 0 elsewhere.
    pub fn one_hot(self) -> [f32; 3] {
        let mut row = [0.0; 3];
        row[self.label()] = 1.0;
        row
    }

    pub fn name(self) -> &'static str {
        match self {
            JointHealth::Healthy => "healthy",
            JointHealth::Locked => "lock",
            JointHealth::PowerLoss => "power",
        }
    }
}

impl fmt::Display for JointHealth {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for JointHealth {
    type Err = String;

    /// Accepts `healthy`/`ok`/`0`, `lock`/`locked`/`1`, `power`/`powerloss`/`power_loss`/`2`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "healthy" | "ok" | "0" => Ok(JointHealth::Healthy),
            "lock" | "locked" | "1" => Ok(JointHealth::Locked),
            "power" | "powerloss" | "power_loss" | "power-loss" | "2" => Ok(JointHealth::PowerLoss),
            _ => Err(format!(
                "unknown joint state '{s}' (expected healthy, lock or power)"
            )),
        }
    }
}

/// The states of one leg's hip, thigh and calf: the paper's z_l, e.g. (1, 2, 0).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct LegState(pub [JointHealth; 3]);

impl LegState {
    /// Number of leg states (3³), healthy included.
    pub const COUNT: usize = 27;
    pub const HEALTHY: LegState = LegState([JointHealth::Healthy; 3]);

    /// Index 0–26 with the hip as the most significant base-3 digit: (z_hip, z_thigh, z_calf)
    /// → 9 z_hip + 3 z_thigh + z_calf, so index 0 is healthy and 26 is three power losses.
    pub fn index(self) -> usize {
        self.0.iter().fold(0, |acc, h| 3 * acc + h.label())
    }

    pub fn from_index(index: usize) -> Option<Self> {
        if index >= Self::COUNT {
            return None;
        }
        let digit = |d: usize| JointHealth::ALL[(index / d) % 3];
        Some(LegState([digit(9), digit(3), digit(1)]))
    }

    /// All 27 leg states in index order.
    pub fn all() -> impl Iterator<Item = LegState> {
        (0..Self::COUNT).filter_map(LegState::from_index)
    }

    pub fn labels(self) -> [usize; 3] {
        self.0.map(JointHealth::label)
    }

    pub fn num_faulty(self) -> usize {
        self.0
            .iter()
            .filter(|h| **h != JointHealth::Healthy)
            .count()
    }

    pub fn is_healthy(self) -> bool {
        self == Self::HEALTHY
    }

    /// The one-hot leg-state matrix Z ∈ R^{3×3}: row j is joint j, column k is label k.
    /// z = (1, 2, 0) → Z = [0,1,0; 0,0,1; 1,0,0].
    pub fn matrix(self) -> [[f32; 3]; 3] {
        self.0.map(JointHealth::one_hot)
    }
}

impl fmt::Display for LegState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [a, b, c] = self.labels();
        write!(f, "({a}, {b}, {c})")
    }
}

impl FromStr for LegState {
    type Err = String;

    /// Parses `120`, `1,2,0` or `(1, 2, 0)`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let digits: Vec<char> = s.chars().filter(|c| !"(), ".contains(*c)).collect();
        let bad =
            || format!("bad leg state '{s}' (expected three labels 0-2, e.g. 120 or (1, 2, 0))");
        if digits.len() != 3 {
            return Err(bad());
        }
        let mut joints = [JointHealth::Healthy; 3];
        for (j, c) in joints.iter_mut().zip(digits) {
            let label = c.to_digit(10).ok_or_else(bad)? as usize;
            *j = JointHealth::from_label(label).ok_or_else(bad)?;
        }
        Ok(LegState(joints))
    }
}

/// The health of all 12 joints; any of the 3^12 combinations is allowed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct RobotHealth(pub [JointHealth; NUM_JOINTS]);

impl RobotHealth {
    pub const HEALTHY: RobotHealth = RobotHealth([JointHealth::Healthy; NUM_JOINTS]);

    pub fn joint(&self, id: JointId) -> JointHealth {
        self.0[id.index()]
    }

    pub fn set_joint(&mut self, id: JointId, health: JointHealth) {
        self.0[id.index()] = health;
    }

    pub fn leg(&self, leg: Leg) -> LegState {
        let i = 3 * leg.index();
        LegState([self.0[i], self.0[i + 1], self.0[i + 2]])
    }

    pub fn set_leg(&mut self, leg: Leg, state: LegState) {
        let i = 3 * leg.index();
        self.0[i..i + 3].copy_from_slice(&state.0);
    }

    pub fn num_faulty(&self) -> usize {
        self.0
            .iter()
            .filter(|h| **h != JointHealth::Healthy)
            .count()
    }

    /// Z of the whole robot ∈ R^{12×3}: row i is joint i in [`JointId::index`] order.
    pub fn matrix(&self) -> [[f32; 3]; NUM_JOINTS] {
        self.0.map(JointHealth::one_hot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_example_matrix() {
        let z: LegState = "(1, 2, 0)".parse().unwrap();
        assert_eq!(
            z.matrix(),
            [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]
        );
        assert_eq!(z.index(), 9 + 6);
    }

    #[test]
    fn indices_cover_all_27_states_once() {
        let states: Vec<LegState> = LegState::all().collect();
        assert_eq!(states.len(), 27);
        assert!(states[0].is_healthy());
        assert_eq!(states[26].labels(), [2, 2, 2]);
        for (i, s) in states.iter().enumerate() {
            assert_eq!(s.index(), i);
            assert_eq!(s.to_string().parse::<LegState>().unwrap(), *s);
            let m = s.matrix();
            assert!(m.iter().all(|row| row.iter().sum::<f32>() == 1.0));
        }
        assert!(LegState::from_index(27).is_none());
        assert!("13".parse::<LegState>().is_err());
        assert!("123".parse::<LegState>().is_err());
    }

    #[test]
    fn robot_health_reads_and_writes_legs() {
        let mut h = RobotHealth::HEALTHY;
        h.set_leg(Leg::HindRight, LegState([JointHealth::Locked; 3]));
        assert_eq!(h.num_faulty(), 3);
        assert_eq!(h.leg(Leg::HindRight).labels(), [1, 1, 1]);
        assert!(h.leg(Leg::FrontLeft).is_healthy());
        let z = h.matrix();
        assert_eq!(z[9..], LegState([JointHealth::Locked; 3]).matrix());
        assert_eq!(z[0], [1.0, 0.0, 0.0]);
        assert_eq!(JointHealth::PowerLoss.cycled(), JointHealth::Healthy);
    }
}
