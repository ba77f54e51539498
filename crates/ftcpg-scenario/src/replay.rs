//! Replaying a scenario: a session built from its set-up that applies each recorded input at
//! its step, until the run's last step (its digest) or until the user takes over.

use crate::ScenarioError;
use crate::format::{Event, Input, Scenario};
use crate::model_ref::ModelRef;
use crate::models::{ModelSource, Models, fetch};
use crate::replay_state::{Outcome, Replay, ReplayStatus};
use crate::session::Session;

impl Session {
    /// A session at the scenario's first step that will apply its inputs as it steps; every
    /// model it names comes from `source` now, so a missing one is an error before the start.
    pub fn replay(scenario: &Scenario, source: &dyn ModelSource) -> Result<Self, ScenarioError> {
        scenario.validate()?;
        let mut models = Models::resolve(&scenario.models, source)?;
        // Names as the scenario gives them: a replay has no server to name them.
        models.names.healthy = models
            .refs
            .healthy
            .as_ref()
            .map(ToString::to_string)
            .unwrap_or_default();
        models.names.fault = models
            .refs
            .fault
            .as_ref()
            .map(|r| r.model.to_string())
            .unwrap_or_default();
        models.names.discriminator = models
            .refs
            .discriminator
            .as_ref()
            .map(|r| r.model.to_string())
            .unwrap_or_default();
        let mut session = Session::bare(
            models,
            scenario.terrain,
            scenario.seed,
            scenario.lab,
            scenario.guard_mirrored,
        );
        if scenario.physics != session.physics() {
            session
                .apply(&Input::Physics {
                    physics: scenario.physics,
                })
                .map_err(ScenarioError::Malformed)?;
        }
        for event in &scenario.events {
            if let Input::Model { model, .. } = &event.input
                && !session.model_bytes.contains_key(model)
            {
                let bytes = fetch(source, model)?;
                session.model_bytes.insert(model.clone(), bytes);
            }
        }
        session
            .build_controller(scenario.controller)
            .map_err(ScenarioError::Controller)?;
        session.start_recording();
        session.replay = Some(Replay {
            scenario: scenario.clone(),
            pending: scenario.events.iter().cloned().collect(),
            status: ReplayStatus {
                done: false,
                interrupted: false,
                steps: scenario.steps,
                digest: None,
            },
        });
        session.note_replay_end();
        Ok(session)
    }

    /// The NNEF archive of a model this session installed or its replay named.
    pub fn model_nnef(&self, model: &ModelRef) -> Option<&[u8]> {
        self.model_bytes.get(model).map(Vec::as_slice)
    }

    /// The replay this session runs or ran, if it started as one.
    pub fn replay_status(&self) -> Option<&ReplayStatus> {
        self.replay.as_ref().map(|r| &r.status)
    }

    /// The scenario this session replays or replayed.
    pub fn replayed_scenario(&self) -> Option<&Scenario> {
        self.replay.as_ref().map(|r| &r.scenario)
    }

    /// Whether a replay still has steps to run.
    pub fn replaying(&self) -> bool {
        self.replay
            .as_ref()
            .is_some_and(|r| !r.status.done && !r.status.interrupted)
    }

    /// The user took over: the inputs still to come are dropped, recording goes on.
    pub(crate) fn interrupt_replay(&mut self) {
        if let Some(r) = &mut self.replay
            && !r.status.done
        {
            r.status.interrupted = true;
            r.pending.clear();
        }
    }

    /// Applies (and records) the replayed inputs due before this step; the first that fails
    /// is reported, as the live input would have been.
    pub(crate) fn apply_replayed_inputs(&mut self) -> Option<String> {
        let mut problem = None;
        let steps = self.sim().steps();
        loop {
            let due = match &mut self.replay {
                Some(r) if r.pending.front().is_some_and(|e| e.step <= steps) => {
                    r.pending.pop_front().expect("front exists")
                }
                _ => return problem,
            };
            match self.apply(&due.input) {
                Ok(()) => self.record(due),
                Err(e) => {
                    problem.get_or_insert(format!("replayed input at step {}: {e}", due.step));
                }
            }
        }
    }

    /// Marks the replay done, with its digest, once the scenario's last step has run.
    pub(crate) fn note_replay_end(&mut self) {
        let steps = self.sim().steps();
        let Some(r) = &mut self.replay else { return };
        if r.status.done || r.status.interrupted || steps < r.status.steps {
            return;
        }
        // Inputs at the last step came after it (the live run had applied them when its
        // scenario was taken): they count before the digest.
        let rest: Vec<Event> = r.pending.drain(..).collect();
        for event in rest {
            if self.apply(&event.input).is_ok() {
                self.record(event);
            }
        }
        let digest = self.sim().digest();
        if let Some(r) = &mut self.replay {
            r.status.done = true;
            r.status.digest = Some(digest);
        }
    }

    /// Runs the replay to its end, as `ftcpg replay` does, calling `after_step` after each
    /// physics step.
    pub fn run_to_end(&mut self, mut after_step: impl FnMut(&Session)) -> Outcome {
        let start = self.sim().sensors().base_position;
        let mut fell = self.sim().sensors().fallen();
        while self.replaying() {
            self.step();
            fell |= self.sim().sensors().fallen();
            after_step(self);
        }
        let s = self.sim().sensors();
        let (dx, dy) = (
            f64::from(s.base_position[0] - start[0]),
            f64::from(s.base_position[1] - start[1]),
        );
        Outcome {
            steps: self.sim().steps(),
            sim_seconds: s.time,
            fell,
            distance_m: (dx * dx + dy * dy).sqrt(),
            digest: format!("{:#018x}", self.sim().digest()),
        }
    }
}
