//! Timed fault events, e.g. `FL_calf=lock@2.5`, and a schedule that applies them.

use std::fmt;
use std::str::FromStr;

use ftcpg_robot::{JointHealth, JointId, Leg, LegState};

use crate::simulation::Simulation;

/// What a fault event changes: one joint, or a whole leg at once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FaultTarget {
    Joint(JointId, JointHealth),
    Leg(Leg, LegState),
}

/// A change of joint health at a time, s since the start (0 = from the first step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultEvent {
    pub target: FaultTarget,
    pub time: f64,
}

impl FaultEvent {
    pub fn apply(&self, sim: &mut Simulation) {
        match self.target {
            FaultTarget::Joint(id, health) => sim.set_joint_health(id, health),
            FaultTarget::Leg(leg, state) => {
                for (kind, health) in ftcpg_robot::JointKind::ALL.into_iter().zip(state.0) {
                    sim.set_joint_health(JointId::new(leg, kind), health);
                }
            }
        }
    }
}

impl fmt::Display for FaultEvent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.target {
            FaultTarget::Joint(id, health) => write!(f, "{id}={health}")?,
            FaultTarget::Leg(leg, state) => {
                let [a, b, c] = state.labels();
                write!(f, "{leg}={a}{b}{c}")?;
            }
        }
        if self.time > 0.0 {
            write!(f, "@{}", self.time)?;
        }
        Ok(())
    }
}

/// Why a fault could not be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("bad fault '{input}': {reason}")]
pub struct FaultParseError {
    pub input: String,
    pub reason: String,
}

impl FromStr for FaultEvent {
    type Err = FaultParseError;

    /// `JOINT=STATE[@SECONDS]` (`FL_calf=lock`, `HR_hip=power@2.5`, `FL_calf=healthy@4`) or
    /// `LEG=LABELS[@SECONDS]` for a whole leg state (`FL=120@3` locks the hip, cuts the thigh).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = |reason: String| FaultParseError {
            input: s.to_owned(),
            reason,
        };
        let (what, when) = match s.split_once('@') {
            Some((w, t)) => {
                let time: f64 = t
                    .parse()
                    .map_err(|_| err(format!("onset '{t}' is not a number of seconds")))?;
                if !(time.is_finite() && time >= 0.0) {
                    return Err(err(format!("onset '{t}' must be a time >= 0")));
                }
                (w, time)
            }
            None => (s, 0.0),
        };
        let (name, state) = what
            .split_once('=')
            .ok_or_else(|| err("expected JOINT=STATE[@SECONDS], e.g. FL_calf=lock@2.5".into()))?;
        let target = if name.contains('_') {
            let id: JointId = name
                .parse()
                .map_err(|e: ftcpg_robot::ParseJointError| err(e.to_string()))?;
            FaultTarget::Joint(id, state.parse().map_err(err)?)
        } else {
            let leg: Leg = name
                .parse()
                .map_err(|e: ftcpg_robot::ParseJointError| err(e.to_string()))?;
            FaultTarget::Leg(leg, state.parse().map_err(err)?)
        };
        Ok(FaultEvent { target, time: when })
    }
}

/// Fault events applied in time order as the simulation passes their onsets.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaultSchedule {
    events: Vec<FaultEvent>,
    next: usize,
}

impl FaultSchedule {
    pub fn new(mut events: Vec<FaultEvent>) -> Self {
        // Stable: events at the same time apply in the order given.
        events.sort_by(|a, b| a.time.total_cmp(&b.time));
        Self { events, next: 0 }
    }

    pub fn events(&self) -> &[FaultEvent] {
        &self.events
    }

    /// Applies every event whose onset is at or before the simulation's current time, and
    /// returns how many it applied.
    pub fn apply_due(&mut self, sim: &mut Simulation) -> usize {
        let now = sim.time() + 1e-9;
        let start = self.next;
        while let Some(e) = self.events.get(self.next).filter(|e| e.time <= now) {
            e.apply(sim);
            self.next += 1;
        }
        self.next - start
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_joint_and_leg_faults() {
        let e: FaultEvent = "FL_thigh=power@2.5".parse().unwrap();
        assert_eq!(e.time, 2.5);
        assert_eq!(
            e.target,
            FaultTarget::Joint("FL_thigh".parse().unwrap(), JointHealth::PowerLoss)
        );
        let e: FaultEvent = "HR=120".parse().unwrap();
        assert_eq!(e.time, 0.0);
        assert_eq!(
            e.target,
            FaultTarget::Leg(Leg::HindRight, "120".parse().unwrap())
        );
        for s in ["FL_thigh=power@2.5", "HR=120@1", "FL_calf=lock"] {
            assert_eq!(s.parse::<FaultEvent>().unwrap().to_string(), s);
        }
    }

    #[test]
    fn errors_name_the_bad_part() {
        for (input, needle) in [
            ("FL_knee=lock", "FL_knee"),
            ("FL_calf=broken", "broken"),
            ("FL_calf=lock@soon", "soon"),
            ("FL_calf=lock@-1", "-1"),
            ("FL_calf", "JOINT=STATE"),
            ("XX=120", "XX"),
            ("FL=129", "129"),
        ] {
            let e = input.parse::<FaultEvent>().unwrap_err().to_string();
            assert!(e.contains(needle) && e.contains(input), "{input}: {e}");
        }
    }
}
