//! A run of the playground without any UI: simulation, controller, command and faults, every
//! input recorded at the physics step it takes effect, so that the run is a [`Scenario`].
//!
//! Physics runs at the simulation's fixed step (5 ms) and the controller at every 4th step
//! (50 Hz), exactly as in training. The page, `ftcpg replay` and the wasm replay check all step
//! a `Session`, which is what makes a shared link replay to the same digest everywhere.

use std::collections::HashMap;

use ftcpg_control::{Controller, FtCpg, HealthyCpg, OpenLoopCpg};
use ftcpg_cpg::CpgParams;
use ftcpg_env::VelocityCommand;
use ftcpg_rand::SplitMix64;
use ftcpg_robot::{NUM_JOINTS, RobotSpec};
use ftcpg_sim::{LivePhysics, SimConfig, Simulation, TerrainKind};

use crate::format::{Event, Input, ModelRole, SCENARIO_VERSION, Scenario};
use crate::model_ref::ModelRef;
use crate::models::Models;
use crate::replay_state::Replay;
use crate::settings::{ControllerChoice, LabSettings};
use crate::sudden::SuddenFault;

mod inputs;

pub use inputs::{PUSH_FORCE, PUSH_STEPS, PushDirection};

/// Physics steps per controller update (200 Hz / 50 Hz).
pub const DECIMATION: u64 = 4;
/// The running controller; an enum so the CPG lab can retune the open-loop CPG in place.
pub(crate) enum Active {
    FtCpg(Box<FtCpg>),
    Healthy(Box<HealthyCpg>),
    OpenLoop(Box<OpenLoopCpg>),
}

impl Active {
    fn get(&self) -> &dyn Controller {
        match self {
            Active::FtCpg(c) => c.as_ref(),
            Active::Healthy(c) => c.as_ref(),
            Active::OpenLoop(c) => c.as_ref(),
        }
    }

    fn get_mut(&mut self) -> &mut dyn Controller {
        match self {
            Active::FtCpg(c) => c.as_mut(),
            Active::Healthy(c) => c.as_mut(),
            Active::OpenLoop(c) => c.as_mut(),
        }
    }
}

/// What one physics step did besides stepping.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepReport {
    /// The controller updated before this step (every 4th).
    pub policy_step: bool,
    /// Something worth telling the user: a controller that failed (the session switched to the
    /// open-loop CPG), a replayed input that could not be applied.
    pub problem: Option<String>,
}

/// Everything one run of the playground is.
pub struct Session {
    spec: RobotSpec,
    sim: Simulation,
    pub(crate) controller: Active,
    choice: ControllerChoice,
    pub(crate) models: Models,
    lab: LabSettings,
    /// What the keys ask for; `command` follows it at a limited rate.
    target_command: VelocityCommand,
    command: VelocityCommand,
    terrain: TerrainKind,
    seed: u64,
    /// Friction, added trunk mass and motor strength, kept across resets.
    physics: LivePhysics,
    rng: SplitMix64,
    /// FT-CPG guards the mirror image of its models' leg (FR with FL's models).
    pub(crate) guard_mirrored: bool,
    /// The last sudden fault armed, until the next reset.
    sudden: Option<SuddenFault>,
    /// NNEF archives of the models installed or named by a replay, so that this run's
    /// scenario can be replayed here.
    pub(crate) model_bytes: HashMap<ModelRef, Vec<u8>>,
    /// The joint targets of the last step.
    targets: [f32; NUM_JOINTS],
    /// This run so far: its set-up and inputs (`steps` is filled when it is taken).
    recording: Scenario,
    pub(crate) replay: Option<Replay>,
}

impl std::fmt::Debug for Session {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("steps", &self.sim.steps())
            .field("controller", &self.choice)
            .finish_non_exhaustive()
    }
}

/// The playground's simulation: the default config on `terrain`, with `physics` when it is not
/// the nominal one (a nominal robot keeps the bits of one built without it).
fn new_sim(spec: &RobotSpec, terrain: TerrainKind, seed: u64, physics: LivePhysics) -> Simulation {
    let config = SimConfig {
        terrain,
        ..SimConfig::default()
    };
    let mut sim =
        Simulation::new(spec.clone(), config, seed).expect("the playground's config is valid");
    if physics != LivePhysics::default() {
        sim.set_physics(physics);
    }
    sim
}

impl Session {
    /// Starts on flat ground with FT-CPG when its models are there, else the healthy policy,
    /// else the open-loop CPG.
    pub fn new(models: Models) -> Self {
        let mut session = Self::bare(models, TerrainKind::Flat, 0, LabSettings::default(), false);
        let choice = if session.models.has_ft_cpg() {
            ControllerChoice::FtCpg
        } else if session.models.healthy.is_some() {
            ControllerChoice::Healthy
        } else {
            ControllerChoice::OpenLoop
        };
        if session.build_controller(choice).is_err() {
            // The models were checked when they were loaded; the open-loop CPG always builds.
            let _ = session.build_controller(ControllerChoice::OpenLoop);
        }
        session.start_recording();
        session
    }

    /// Open-loop CPG, standing, healthy, nothing recorded yet.
    pub(crate) fn bare(
        models: Models,
        terrain: TerrainKind,
        seed: u64,
        lab: LabSettings,
        guard_mirrored: bool,
    ) -> Self {
        let spec = RobotSpec::go1();
        let sim = new_sim(&spec, terrain, seed, LivePhysics::default());
        let open_loop = open_loop(&spec, &lab).expect("the lab's settings are valid");
        Self {
            spec,
            sim,
            controller: Active::OpenLoop(Box::new(open_loop)),
            choice: ControllerChoice::OpenLoop,
            models,
            lab,
            target_command: VelocityCommand::default(),
            command: VelocityCommand::default(),
            terrain,
            seed,
            physics: LivePhysics::default(),
            rng: SplitMix64::new(0x5eed),
            guard_mirrored,
            sudden: None,
            model_bytes: HashMap::new(),
            targets: [0.0; NUM_JOINTS],
            recording: Scenario {
                version: SCENARIO_VERSION,
                seed,
                terrain,
                controller: ControllerChoice::OpenLoop,
                models: Default::default(),
                guard_mirrored,
                physics: LivePhysics::default(),
                lab,
                steps: 0,
                events: Vec::new(),
            },
            replay: None,
        }
    }

    /// The set-up as it is now becomes the recording's start.
    pub(crate) fn start_recording(&mut self) {
        self.recording = Scenario {
            version: SCENARIO_VERSION,
            seed: self.seed,
            terrain: self.terrain,
            controller: self.choice,
            models: self.models.refs.clone(),
            guard_mirrored: self.guard_mirrored,
            physics: self.physics,
            lab: self.lab,
            steps: self.sim.steps(),
            events: Vec::new(),
        };
    }

    /// This run from its start (the last reset) to now: replaying it gives this state.
    pub fn scenario(&self) -> Scenario {
        Scenario {
            steps: self.sim.steps(),
            ..self.recording.clone()
        }
    }

    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    pub fn spec(&self) -> &RobotSpec {
        &self.spec
    }

    pub fn controller(&self) -> &dyn Controller {
        self.controller.get()
    }

    pub fn choice(&self) -> ControllerChoice {
        self.choice
    }

    pub fn models(&self) -> &Models {
        &self.models
    }

    pub fn command(&self) -> VelocityCommand {
        self.command
    }

    pub fn target_command(&self) -> VelocityCommand {
        self.target_command
    }

    pub fn terrain(&self) -> TerrainKind {
        self.terrain
    }

    pub fn lab(&self) -> LabSettings {
        self.lab
    }

    /// The joint targets the last step's PD control tracked.
    pub fn joint_targets(&self) -> &[f32; NUM_JOINTS] {
        &self.targets
    }

    pub fn sudden_fault(&self) -> Option<&SuddenFault> {
        self.sudden.as_ref()
    }

    pub fn physics(&self) -> LivePhysics {
        self.physics
    }

    /// A new run on the current terrain: robot standing, healthy, command zero, the controller
    /// built afresh (exactly as a replay of this run will build it).
    pub fn reset(&mut self) {
        self.interrupt_replay();
        self.seed = self.seed.wrapping_add(1);
        self.sim = new_sim(&self.spec, self.terrain, self.seed, self.physics);
        if self.build_controller(self.choice).is_err() {
            let _ = self.build_controller(ControllerChoice::OpenLoop);
        }
        self.command = VelocityCommand::default();
        self.target_command = VelocityCommand::default();
        self.sudden = None;
        self.start_recording();
    }

    pub fn set_terrain(&mut self, terrain: TerrainKind) {
        self.terrain = terrain;
        self.reset();
    }

    fn policy_dt(&self) -> f32 {
        DECIMATION as f32 * self.sim.config().dt
    }

    /// One physics step (the controller before every 4th), after the inputs a replay has
    /// for it.
    pub fn step(&mut self) -> StepReport {
        let mut report = StepReport {
            problem: self.apply_replayed_inputs(),
            ..StepReport::default()
        };
        if let Some(sudden) = &mut self.sudden
            && sudden.strikes_now(self.sim.sensors())
        {
            let (leg, state) = (sudden.leg, sudden.state);
            self.set_leg_state(leg, state);
        }
        if self.sim.steps().is_multiple_of(DECIMATION) {
            report.policy_step = true;
            let policy_dt = self.policy_dt();
            if let Some(sudden) = &mut self.sudden {
                sudden.observe(self.command, self.sim.sensors(), policy_dt);
            }
            self.follow_target_command();
            let command = self.command;
            let controller = self.controller.get_mut();
            controller.observe_faults(self.sim.health());
            if let Err(e) = controller.update(self.sim.sensors(), command) {
                report.problem = Some(format!(
                    "{}: {e}; switched to the open-loop CPG",
                    self.controller.get().name()
                ));
                let _ = self.build_controller(ControllerChoice::OpenLoop);
            }
        }
        let dt = self.sim.config().dt;
        self.targets = self.controller.get_mut().joint_targets(dt);
        self.sim.step(&self.targets);
        self.note_replay_end();
        report
    }

    /// The command moves towards the keys' at 2 units/s, as an operator's stick would.
    fn follow_target_command(&mut self) {
        let max = 2.0 * DECIMATION as f32 * self.sim.config().dt;
        let toward = |c: f32, t: f32| c + (t - c).clamp(-max, max);
        let (c, t) = (self.command, self.target_command);
        self.command =
            VelocityCommand::new(toward(c.vx, t.vx), toward(c.vy, t.vy), toward(c.wz, t.wz));
    }

    /// Builds and switches to `choice` with the loaded models.
    pub(crate) fn build_controller(&mut self, choice: ControllerChoice) -> Result<(), String> {
        let controller = match choice {
            ControllerChoice::FtCpg => self.ft_cpg()?,
            ControllerChoice::Healthy => {
                let net = self
                    .models
                    .healthy
                    .clone()
                    .ok_or("no healthy model is loaded (train one: see the README)")?;
                Active::Healthy(Box::new(
                    HealthyCpg::new(net, CpgParams::default(), &self.spec)
                        .map_err(|e| e.to_string())?,
                ))
            }
            ControllerChoice::OpenLoop => Active::OpenLoop(Box::new(
                open_loop(&self.spec, &self.lab).map_err(|e| e.to_string())?,
            )),
        };
        self.controller = controller;
        self.choice = choice;
        Ok(())
    }

    /// Keeps `bytes` for replays of this run and installs them (see [`Session::put_model`]).
    pub fn install_model(
        &mut self,
        role: ModelRole,
        bytes: &[u8],
        name: &str,
    ) -> Result<String, String> {
        let model = ModelRef::of_nnef(bytes);
        self.model_bytes
            .entry(model.clone())
            .or_insert_with(|| bytes.to_vec());
        self.interrupt_replay();
        let message = self.put_model(role, bytes, name, model.clone())?;
        self.record(Event {
            step: self.sim.steps(),
            input: Input::Model { role, model },
        });
        Ok(message)
    }
}

fn open_loop(
    spec: &RobotSpec,
    lab: &LabSettings,
) -> Result<OpenLoopCpg, ftcpg_control::ControlError> {
    OpenLoopCpg::new(lab.cpg_params(), lab.modulation(), spec)
}
