//! The user's inputs to a [`Session`]: each is recorded at the physics step it takes effect,
//! and [`Session::apply`] is what it does, live or replayed.

use ftcpg_env::VelocityCommand;
use ftcpg_robot::{JointHealth, JointId, JointKind, Leg, LegState};
use ftcpg_sim::LivePhysics;

use super::{Active, Session};
use crate::format::{Event, Input};
use crate::settings::{ControllerChoice, LabSettings};
use crate::sudden::SuddenFault;

/// A push from the playground: 100 N for 0.1 s, an impulse of 10 N·s (about 0.8 m/s on the
/// 13 kg Go1 before its feet resist).
pub const PUSH_FORCE: f32 = 100.0;
pub const PUSH_STEPS: u32 = 20;

/// Which way a push goes, in the trunk's heading frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PushDirection {
    Forward,
    Back,
    Left,
    Right,
}

impl std::str::FromStr for PushDirection {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "forward" => Ok(Self::Forward),
            "back" => Ok(Self::Back),
            "left" => Ok(Self::Left),
            "right" => Ok(Self::Right),
            _ => Err(format!("unknown push {s:?}: forward, back, left or right")),
        }
    }
}

impl Session {
    /// An input from the user: it ends a replay that is still running (the user took over),
    /// takes effect from the next physics step and is recorded when it applied.
    pub(crate) fn input(&mut self, input: Input) -> Result<(), String> {
        self.interrupt_replay();
        self.apply(&input)?;
        self.record(Event {
            step: self.sim.steps(),
            input,
        });
        Ok(())
    }

    pub(crate) fn record(&mut self, event: Event) {
        self.recording.events.push(event);
    }

    /// What an input does, live or replayed.
    pub(crate) fn apply(&mut self, input: &Input) -> Result<(), String> {
        match *input {
            Input::Command { vx, vy, wz } => {
                self.target_command = VelocityCommand::new(vx, vy, wz);
            }
            Input::Joint { joint, health } => self.sim.set_joint_health(joint, health),
            Input::Leg { leg, state } => self.set_leg_state(leg, state),
            Input::Heal => {
                for id in JointId::all() {
                    self.sim.set_joint_health(id, JointHealth::Healthy);
                }
            }
            Input::Sudden { leg, state } => {
                self.sudden = Some(SuddenFault::arm(
                    leg,
                    state,
                    self.sim.sensors(),
                    self.policy_dt(),
                ));
            }
            Input::Controller { controller } => self.build_controller(controller)?,
            Input::Guard { leg } => self.guard(leg)?,
            Input::Lab { ref lab } => {
                self.lab = **lab;
                if let Active::OpenLoop(c) = &mut self.controller {
                    c.set_params(self.lab.cpg_params())
                        .map_err(|e| e.to_string())?;
                    c.set_modulation(self.lab.modulation());
                }
            }
            Input::Push { fx, fy, fz, steps } => self.sim.push([fx, fy, fz], steps),
            Input::Physics { physics } => {
                self.physics = physics;
                self.sim.set_physics(physics);
            }
            Input::Model { role, ref model } => {
                let bytes = self
                    .model_bytes
                    .get(model)
                    .ok_or_else(|| format!("{model} is not loaded in this session"))?
                    .clone();
                self.put_model(role, &bytes, &model.to_string(), model.clone())?;
            }
        }
        Ok(())
    }

    pub(super) fn set_leg_state(&mut self, leg: Leg, state: LegState) {
        for (kind, health) in JointKind::ALL.into_iter().zip(state.0) {
            self.sim.set_joint_health(JointId::new(leg, kind), health);
        }
    }

    /// The command the keys (or a stick) ask for; recorded only when it changes.
    pub fn set_target_command(&mut self, command: VelocityCommand) {
        if command != self.target_command {
            let _ = self.input(Input::command(command));
        }
    }

    /// Switches controller; the robot keeps its state, the new controller starts its CPG.
    pub fn set_controller(&mut self, choice: ControllerChoice) -> Result<(), String> {
        self.input(Input::Controller { controller: choice })
    }

    /// Retunes the open-loop CPG to `lab`; its oscillators keep their phases, so the gait
    /// morphs while the robot walks.
    pub fn set_lab(&mut self, lab: LabSettings) -> Result<(), String> {
        self.input(Input::Lab { lab: Box::new(lab) })
    }

    /// healthy → locked → power loss → healthy, effective from the next physics step.
    pub fn cycle_joint(&mut self, id: JointId) {
        let next = match self.sim.health().joint(id) {
            JointHealth::Healthy => JointHealth::Locked,
            JointHealth::Locked => JointHealth::PowerLoss,
            JointHealth::PowerLoss => JointHealth::Healthy,
        };
        self.set_joint_health(id, next);
    }

    pub fn set_joint_health(&mut self, joint: JointId, health: JointHealth) {
        let _ = self.input(Input::Joint { joint, health });
    }

    /// Every joint of one random leg gets a random state, at least one of them faulty.
    pub fn random_leg_fault(&mut self) {
        let leg = Leg::ALL[self.rng.below(4) as usize];
        // Leg states 1..27 are the 26 with at least one fault.
        let index = 1 + self.rng.below(26) as usize;
        let state = LegState::from_index(index).expect("index below 27");
        let _ = self.input(Input::Leg { leg, state });
    }

    pub fn clear_faults(&mut self) {
        let _ = self.input(Input::Heal);
    }

    /// Pushes the trunk [`PUSH_FORCE`] for [`PUSH_STEPS`] steps, horizontally in `direction`
    /// of its heading now.
    pub fn push(&mut self, direction: PushDirection) {
        let yaw = self.sim.sensors().yaw();
        let (c, s) = (libm::cosf(yaw), libm::sinf(yaw));
        let (ax, ay) = match direction {
            PushDirection::Forward => (c, s),
            PushDirection::Back => (-c, -s),
            PushDirection::Left => (-s, c),
            PushDirection::Right => (s, -c),
        };
        let _ = self.input(Input::Push {
            fx: PUSH_FORCE * ax,
            fy: PUSH_FORCE * ay,
            fz: 0.0,
            steps: PUSH_STEPS,
        });
    }

    /// Friction, added trunk mass and motor strength from the next step, kept across resets.
    pub fn set_physics(&mut self, physics: LivePhysics) {
        if physics != self.physics {
            let _ = self.input(Input::Physics { physics });
        }
    }

    /// Breaks `leg`'s joints to `state` when its foot next touches down, and times the
    /// recovery from then on; replaces a sudden fault armed before.
    pub fn arm_sudden_fault(&mut self, leg: Leg, state: LegState) {
        let _ = self.input(Input::Sudden { leg, state });
    }
}
