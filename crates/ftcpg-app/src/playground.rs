//! The playground without any UI: a [`Session`] (simulation, controller, command, faults, the
//! run's recording and a replay) driven by wall-clock frames, and the plots' history.
//!
//! An accumulator converts frames into whole 5 ms physics steps, so how fast the page draws
//! never changes what the robot does: a run replays to the same digest at any frame rate.

use std::ops::{Deref, DerefMut};

use ftcpg_scenario::{ScenarioError, Session};

use crate::history::History;
use crate::models::{Models, PageModels};
pub use crate::settings::TickCost;
pub use ftcpg_scenario::{
    ControllerChoice, DECIMATION, LabSettings, ReplayStatus, SuddenFault, SuddenPhase,
};

/// At most this much wall clock is caught up at once, so a tab the browser stopped (hidden,
/// or held in a debugger) does not freeze on catch-up when it comes back. The page steps
/// physics between frames too ([`Playground::advance_to`]), so a slow frame never needs more.
const MAX_FRAME_SECONDS: f64 = 0.5;

/// A session, its clock and what the plots show.
pub struct Playground {
    session: Session,
    pub time_scale: f64,
    pub paused: bool,
    accumulator: f64,
    /// The wall clock [`Self::advance_to`] last caught up to, s.
    caught_up_to: Option<f64>,
    pub history: History,
    /// The last problem worth telling the user (a model that failed to run, say).
    pub message: Option<String>,
}

impl std::fmt::Debug for Playground {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Playground")
            .field("session", &self.session)
            .finish_non_exhaustive()
    }
}

/// A playground is its session with a clock: everything a session does, it does.
impl Deref for Playground {
    type Target = Session;
    fn deref(&self) -> &Session {
        &self.session
    }
}

impl DerefMut for Playground {
    fn deref_mut(&mut self) -> &mut Session {
        &mut self.session
    }
}

impl Playground {
    /// Starts with FT-CPG when its models are there, else the healthy policy, else the
    /// open-loop CPG.
    pub fn new(models: Models) -> Self {
        Self::of(Session::new(models))
    }

    fn of(session: Session) -> Self {
        Self {
            session,
            time_scale: 1.0,
            paused: false,
            accumulator: 0.0,
            caught_up_to: None,
            history: History::default(),
            message: None,
        }
    }

    /// Runs `replay` (a session that [`Session::replay`] made) from its start at the
    /// playground's pace, keeping the time scale and pause.
    pub fn begin_replay(&mut self, replay: Session) {
        self.session = replay;
        self.reset_clock();
    }

    /// Moves a replay to `step` of its scenario: replays it again from the start up to there
    /// (the plots fill as it goes) and goes on replaying from there. Without a replay, or if
    /// the models cannot be had any more, nothing changes.
    pub fn seek(&mut self, step: u64) -> Result<(), ScenarioError> {
        let Some(scenario) = self.session.replayed_scenario() else {
            return Ok(());
        };
        // The models come from this session: the bundled ones and any it has installed.
        let session = Session::replay(scenario, &PageModels(Some(&self.session)))?;
        let target = step.min(scenario.steps);
        self.begin_replay(session);
        while self.session.sim().steps() < target {
            self.physics_step();
        }
        Ok(())
    }

    /// A new run on the current terrain: robot standing, healthy, command zero.
    pub fn reset(&mut self) {
        self.session.reset();
        self.reset_clock();
    }

    pub fn set_terrain(&mut self, terrain: ftcpg_sim::TerrainKind) {
        self.session.set_terrain(terrain);
        self.reset_clock();
    }

    fn reset_clock(&mut self) {
        self.accumulator = 0.0;
        self.history = History::default();
        self.message = None;
    }

    /// Advances by `real_seconds` of wall clock × the time scale, in whole physics steps.
    /// Returns the number of physics steps taken.
    pub fn advance(&mut self, real_seconds: f64) -> u64 {
        if self.paused || !real_seconds.is_finite() || real_seconds <= 0.0 {
            return 0;
        }
        let dt = self.session.sim().config().dt as f64;
        self.accumulator += real_seconds.min(MAX_FRAME_SECONDS) * self.time_scale;
        let mut steps = 0;
        while self.accumulator >= dt {
            self.accumulator -= dt;
            self.physics_step();
            steps += 1;
        }
        steps
    }

    /// Catches up to `now` on a wall clock in seconds: advances by the time since the last
    /// call (none on the first, or when `now` is not later). The page calls this from its
    /// frames and from a timer between them, so physics keeps real time off the render path
    /// whatever the frame rate; who calls first does the steps. Returns the steps taken.
    pub fn advance_to(&mut self, now: f64) -> u64 {
        let since = self.caught_up_to.map_or(0.0, |last| now - last);
        if self.caught_up_to.is_some_and(|last| now <= last) {
            return 0;
        }
        self.caught_up_to = Some(now);
        self.advance(since)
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
            controller: self.session.choice().label(),
            ticks,
            us_per_tick,
            real_time_factor: f64::from(self.session.sim().config().dt) * 1e6
                / us_per_tick.max(1e-9),
        }
    }

    /// One controller period (4 physics steps), for single-stepping while paused.
    pub fn single_step(&mut self) {
        for _ in 0..DECIMATION {
            self.physics_step();
        }
    }

    fn physics_step(&mut self) {
        let report = self.session.step();
        if let Some(problem) = report.problem {
            self.message = Some(problem);
        }
        if report.policy_step {
            let s = &self.session;
            self.history.record(s.sim(), s.command(), s.controller());
        }
    }
}
