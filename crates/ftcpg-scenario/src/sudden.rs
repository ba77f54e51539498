//! A fault that strikes mid-stride: armed by the user, it breaks the chosen joints of a leg
//! when that leg's foot next touches down (the moment it takes the load), then times how long
//! the robot takes to track its command again, as `ftcpg eval --sudden` measures it.

use ftcpg_control::RecoveryClock;
use ftcpg_env::VelocityCommand;
use ftcpg_robot::{Leg, LegState};
use ftcpg_sim::Sensors;

/// A leg whose foot does not touch down within this long is struck anyway (a robot standing
/// still with that foot planted), s.
const MAX_WAIT_SECONDS: f64 = 1.0;

/// Where a sudden fault is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SuddenPhase {
    /// Waiting for the leg's next touchdown, armed at this time.
    Armed {
        since: f64,
    },
    /// Struck at this time; the robot has not tracked again yet.
    Struck {
        at: f64,
    },
    Recovered {
        at: f64,
        after: f32,
    },
    Fell {
        at: f64,
        after: f32,
    },
}

/// The joints to break, when, and what became of the robot.
#[derive(Clone, Debug)]
pub struct SuddenFault {
    pub leg: Leg,
    pub state: LegState,
    pub phase: SuddenPhase,
    was_in_contact: bool,
    clock: RecoveryClock,
}

impl SuddenFault {
    pub fn arm(leg: Leg, state: LegState, sensors: &Sensors, policy_dt: f32) -> Self {
        Self {
            leg,
            state,
            phase: SuddenPhase::Armed {
                since: sensors.time,
            },
            // A foot already on the ground waits for the next touchdown, not this one.
            was_in_contact: sensors.foot_contacts[leg.index()],
            clock: RecoveryClock::new(policy_dt),
        }
    }

    /// Called before every physics step; true once, at the step the fault strikes.
    pub fn strikes_now(&mut self, sensors: &Sensors) -> bool {
        let SuddenPhase::Armed { since } = self.phase else {
            return false;
        };
        let contact = sensors.foot_contacts[self.leg.index()];
        let touchdown = contact && !self.was_in_contact;
        self.was_in_contact = contact;
        if touchdown || sensors.time - since >= MAX_WAIT_SECONDS {
            self.phase = SuddenPhase::Struck { at: sensors.time };
            return true;
        }
        false
    }

    /// Called at every policy step with the command the controller is given; `policy_dt`
    /// after the step's start is `sensors.time`, as the evaluation counts.
    pub fn observe(&mut self, command: VelocityCommand, sensors: &Sensors, policy_dt: f32) {
        let SuddenPhase::Struck { at } = self.phase else {
            return;
        };
        let since = (sensors.time - at) as f32 - policy_dt;
        if since < 0.0 {
            return;
        }
        if sensors.fallen() {
            self.phase = SuddenPhase::Fell { at, after: since };
        } else if let Some(after) = self.clock.observe_sensors(since, command, sensors) {
            self.phase = SuddenPhase::Recovered { at, after };
        }
    }

    /// One line for the panel, at simulated time `now`.
    pub fn describe(&self, now: f64) -> String {
        let what = format!("{} {}", self.leg.code(), self.state);
        match self.phase {
            SuddenPhase::Armed { .. } => format!("{what}: armed, strikes at the next touchdown"),
            SuddenPhase::Struck { at } => format!(
                "{what} struck at {at:.2} s; not tracking yet ({:.1} s)",
                now - at
            ),
            SuddenPhase::Recovered { at, after } => {
                format!("{what} struck at {at:.2} s; tracking again after {after:.2} s")
            }
            SuddenPhase::Fell { at, after } => {
                format!("{what} struck at {at:.2} s; fell {after:.2} s later")
            }
        }
    }
}
