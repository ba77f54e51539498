//! The playground without any UI: simulation, controller, command, faults and time.
//!
//! Physics runs at the simulation's fixed step (5 ms) and the controller at every 4th step
//! (50 Hz), exactly as in training; an accumulator converts wall-clock frames into whole steps.

use ftcpg_control::{Controller, FtCpg, HealthyCpg, OpenLoopCpg};
use ftcpg_cpg::CpgParams;
use ftcpg_env::VelocityCommand;
use ftcpg_robot::{JointHealth, JointId, JointKind, Leg, LegState, RobotSpec};
use ftcpg_sim::{SimConfig, Simulation, SplitMix64, TerrainKind};

mod guard;
mod sudden;

pub use sudden::{SuddenFault, SuddenPhase};

use crate::history::History;
use crate::models::Models;
pub use crate::settings::{ControllerChoice, LabSettings, TickCost};

/// Physics steps per controller update (200 Hz / 50 Hz).
pub const DECIMATION: u64 = 4;
/// At most this much wall clock is caught up per frame, so a stalled tab does not freeze on
/// catch-up; half a second keeps real time in a software-rendered browser (about 4 fps in
/// headless Chromium on 2 cores, where 0.25 s let the simulation fall to 0.89× real time).
const MAX_FRAME_SECONDS: f64 = 0.5;

/// The running controller; an enum so the CPG lab can retune the open-loop CPG in place.
enum Active {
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

/// Everything the playground shows and changes.
pub struct Playground {
    spec: RobotSpec,
    sim: Simulation,
    controller: Active,
    choice: ControllerChoice,
    models: Models,
    pub lab: LabSettings,
    /// What the keyboard asks for; `command` follows it at a limited rate.
    pub target_command: VelocityCommand,
    command: VelocityCommand,
    pub time_scale: f64,
    pub paused: bool,
    accumulator: f64,
    terrain: TerrainKind,
    seed: u64,
    rng: SplitMix64,
    pub history: History,
    /// FT-CPG guards the mirror image of its models' leg (FR with FL's models).
    guard_mirrored: bool,
    /// The last sudden fault the user armed, until the next reset.
    sudden: Option<SuddenFault>,
    /// The last problem worth telling the user (a model that failed to run, say).
    pub message: Option<String>,
}

impl std::fmt::Debug for Playground {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Playground")
            .field("time", &self.sim.time())
            .field("controller", &self.choice)
            .finish_non_exhaustive()
    }
}

fn sim_config(terrain: TerrainKind) -> SimConfig {
    SimConfig {
        terrain,
        ..SimConfig::default()
    }
}

impl Playground {
    /// Starts with FT-CPG when its models are bundled, else the healthy policy, else the
    /// open-loop CPG.
    pub fn new(models: Models) -> Self {
        let spec = RobotSpec::go1();
        let terrain = TerrainKind::Flat;
        let sim = Simulation::new(spec.clone(), sim_config(terrain), 0)
            .expect("the default simulation config is valid");
        let lab = LabSettings::default();
        let open_loop = open_loop(&spec, &lab).expect("the default CPG settings are valid");
        let mut playground = Self {
            spec,
            sim,
            controller: Active::OpenLoop(Box::new(open_loop)),
            choice: ControllerChoice::OpenLoop,
            models,
            lab,
            target_command: VelocityCommand::default(),
            command: VelocityCommand::default(),
            time_scale: 1.0,
            paused: false,
            accumulator: 0.0,
            terrain,
            seed: 0,
            rng: SplitMix64::new(0x5eed),
            history: History::default(),
            guard_mirrored: false,
            sudden: None,
            message: None,
        };
        // The bundled models were checked when they were loaded.
        if playground.models.has_ft_cpg() {
            let _ = playground.set_controller(ControllerChoice::FtCpg);
        } else if playground.models.healthy.is_some() {
            let _ = playground.set_controller(ControllerChoice::Healthy);
        }
        playground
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

    pub fn terrain(&self) -> TerrainKind {
        self.terrain
    }

    /// Switches controller; the robot keeps its state, the new controller starts its CPG.
    pub fn set_controller(&mut self, choice: ControllerChoice) -> Result<(), String> {
        let controller = match choice {
            ControllerChoice::FtCpg => self.ft_cpg()?,
            ControllerChoice::Healthy => {
                let net = self
                    .models
                    .healthy
                    .clone()
                    .ok_or("no healthy model is bundled (train one: see the README)")?;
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

    /// Retunes the open-loop CPG to the lab's settings; its oscillators keep their phases, so
    /// the gait morphs while the robot walks.
    pub fn apply_lab(&mut self) -> Result<(), String> {
        if let Active::OpenLoop(c) = &mut self.controller {
            c.set_params(self.lab.cpg_params())
                .map_err(|e| e.to_string())?;
            c.set_modulation(self.lab.modulation());
        }
        Ok(())
    }

    /// A new episode on the current terrain: robot standing, healthy, command zero.
    pub fn reset(&mut self) {
        self.seed = self.seed.wrapping_add(1);
        self.sim = Simulation::new(self.spec.clone(), sim_config(self.terrain), self.seed)
            .expect("the playground's simulation config is valid");
        self.controller.get_mut().reset();
        self.command = VelocityCommand::default();
        self.target_command = VelocityCommand::default();
        self.accumulator = 0.0;
        self.history = History::default();
        self.sudden = None;
        self.message = None;
    }

    pub fn set_terrain(&mut self, terrain: TerrainKind) {
        self.terrain = terrain;
        self.reset();
    }

    /// healthy → locked → power loss → healthy, effective from the next physics step.
    pub fn cycle_joint(&mut self, id: JointId) {
        let next = match self.sim.health().joint(id) {
            JointHealth::Healthy => JointHealth::Locked,
            JointHealth::Locked => JointHealth::PowerLoss,
            JointHealth::PowerLoss => JointHealth::Healthy,
        };
        self.sim.set_joint_health(id, next);
    }

    pub fn set_joint_health(&mut self, id: JointId, health: JointHealth) {
        self.sim.set_joint_health(id, health);
    }

    /// Every joint of one random leg gets a random state, at least one of them faulty.
    pub fn random_leg_fault(&mut self) {
        let leg = Leg::ALL[self.rng.below(4) as usize];
        // Leg states 1..27 are the 26 with at least one fault.
        let index = 1 + self.rng.below(26) as usize;
        let state = LegState::from_index(index).expect("index below 27");
        self.set_leg_state(leg, state);
    }

    fn set_leg_state(&mut self, leg: Leg, state: LegState) {
        for (kind, health) in JointKind::ALL.into_iter().zip(state.0) {
            self.sim.set_joint_health(JointId::new(leg, kind), health);
        }
    }

    /// Breaks `leg`'s joints to `state` when its foot next touches down, and times the
    /// recovery from then on; replaces a sudden fault armed before.
    pub fn arm_sudden_fault(&mut self, leg: Leg, state: LegState) {
        let policy_dt = self.policy_dt();
        self.sudden = Some(SuddenFault::arm(leg, state, self.sim.sensors(), policy_dt));
    }

    pub fn sudden_fault(&self) -> Option<&SuddenFault> {
        self.sudden.as_ref()
    }

    fn policy_dt(&self) -> f32 {
        DECIMATION as f32 * self.sim.config().dt
    }

    pub fn clear_faults(&mut self) {
        for id in JointId::all() {
            self.sim.set_joint_health(id, JointHealth::Healthy);
        }
    }

    /// Advances by `real_seconds` of wall clock × the time scale, in whole physics steps.
    /// Returns the number of physics steps taken.
    pub fn advance(&mut self, real_seconds: f64) -> u64 {
        if self.paused || !real_seconds.is_finite() || real_seconds <= 0.0 {
            return 0;
        }
        let dt = self.sim.config().dt as f64;
        self.accumulator += real_seconds.min(MAX_FRAME_SECONDS) * self.time_scale;
        let mut steps = 0;
        while self.accumulator >= dt {
            self.accumulator -= dt;
            self.physics_step();
            steps += 1;
        }
        steps
    }

    /// Runs `ticks` physics steps (the controller on every 4th) as fast as they go and times
    /// them; the robot walks on by `ticks` × 5 ms meanwhile.
    pub fn measure_ticks(&mut self, ticks: u32) -> TickCost {
        let ticks = ticks.max(1);
        let start = web_time::Instant::now();
        for _ in 0..ticks {
            self.physics_step();
        }
        let us_per_tick = start.elapsed().as_secs_f64() * 1e6 / f64::from(ticks);
        TickCost {
            controller: self.choice.label(),
            ticks,
            us_per_tick,
            real_time_factor: f64::from(self.sim.config().dt) * 1e6 / us_per_tick.max(1e-9),
        }
    }

    /// One controller period (4 physics steps), for single-stepping while paused.
    pub fn single_step(&mut self) {
        for _ in 0..DECIMATION {
            self.physics_step();
        }
    }

    fn physics_step(&mut self) {
        if let Some(sudden) = &mut self.sudden
            && sudden.strikes_now(self.sim.sensors())
        {
            let (leg, state) = (sudden.leg, sudden.state);
            self.set_leg_state(leg, state);
        }
        if self.sim.steps().is_multiple_of(DECIMATION) {
            let policy_dt = self.policy_dt();
            if let Some(sudden) = &mut self.sudden {
                sudden.observe(self.command, self.sim.sensors(), policy_dt);
            }
            self.follow_target_command();
            let command = self.command;
            let controller = self.controller.get_mut();
            controller.observe_faults(self.sim.health());
            if let Err(e) = controller.update(self.sim.sensors(), command) {
                self.message = Some(format!(
                    "{}: {e}; switched to the open-loop CPG",
                    self.controller.get().name()
                ));
                let _ = self.set_controller(ControllerChoice::OpenLoop);
            }
            self.history
                .record(&self.sim, self.command, self.controller.get());
        }
        let dt = self.sim.config().dt;
        let targets = self.controller.get_mut().joint_targets(dt);
        self.sim.step(&targets);
    }

    /// The command moves towards the keyboard's at 2 units/s, as an operator's stick would.
    fn follow_target_command(&mut self) {
        let max = 2.0 * DECIMATION as f32 * self.sim.config().dt;
        let toward = |c: f32, t: f32| c + (t - c).clamp(-max, max);
        let (c, t) = (self.command, self.target_command);
        self.command =
            VelocityCommand::new(toward(c.vx, t.vx), toward(c.vy, t.vy), toward(c.wz, t.wz));
    }
}

fn open_loop(
    spec: &RobotSpec,
    lab: &LabSettings,
) -> Result<OpenLoopCpg, ftcpg_control::ControlError> {
    OpenLoopCpg::new(lab.cpg_params(), lab.modulation(), spec)
}
