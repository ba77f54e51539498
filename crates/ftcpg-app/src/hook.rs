//! A small read-only window onto the app for tests and scripts (`window.ftcpg` on the web):
//! base pose, command, joint states and where each joint is on screen; plus a few requests.

use ftcpg_robot::{JointHealth, JointId, Leg, LegState};
use serde::Serialize;

use crate::playground::{ControllerChoice, SuddenFault, SuddenPhase, TickCost};
use crate::server_client::{FollowedJob, ModelRecord};

/// What the app did last frame.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Snapshot {
    pub frames: u64,
    pub fps: f32,
    /// What the previous frame cost on the CPU (simulation, UI and tessellation), as eframe
    /// measures it; the rest of a frame's time is the browser's and the GPU's.
    pub frame_cpu_ms: Option<f32>,
    /// The app's part of `frame_cpu_ms`, part by part (interquartile means over the last frames).
    pub frame_parts_ms: crate::frame_profile::FrameParts,
    /// Physics steps run between frames since the page opened (the rest ran in frames).
    pub steps_between_frames: u64,
    /// Simulated seconds.
    pub time: f64,
    pub paused: bool,
    pub controller: String,
    pub base_position: [f32; 3],
    pub yaw: f32,
    pub fallen: bool,
    /// The command the controller gets (v_x, v_y, ω_z).
    pub command: [f32; 3],
    /// FT-CPG's ẑ for the leg it guards (e.g. "(0, 2, 0)"), `null` under other controllers.
    pub leg_estimate: Option<String>,
    /// The leg FT-CPG guards ("FL", …; with models for any leg, which guard them all, the leg
    /// ẑ names), `null` under other controllers.
    pub guarded_leg: Option<String>,
    /// Models the page's server lists; `null` without a server (or before it answered).
    pub server_models: Option<usize>,
    /// Where the healthy policy, fault policy and discriminator in use came from: "bundled" or
    /// a server model's name.
    pub model_names: [String; 3],
    /// The server panel's last message (a model loaded, a refused job).
    pub server_message: Option<String>,
    /// The training job started from this page, as its event stream told.
    pub job: Option<JobSnapshot>,
    /// The last `measureTicks` result.
    pub tick_cost: Option<TickCost>,
    /// The joint under the mouse pointer, if any.
    pub hovered: Option<String>,
    pub joints: Vec<JointSnapshot>,
    /// The last sudden fault armed since the last reset.
    pub sudden: Option<SuddenSnapshot>,
    /// The replay of an opened link, `null` for a run the user drives.
    pub replay: Option<ReplaySnapshot>,
    /// The playground's last problem (a link that cannot be read, a model that failed).
    pub message: Option<String>,
    /// The run last opened names a model the page cannot get: `replayWithBundledModels()`
    /// replays its inputs with the bundled models.
    pub bundled_fallback: bool,
    /// Friction, added trunk mass and motor strength now.
    pub physics: ftcpg_sim::LivePhysics,
    /// The 3D view's rectangle on the page, [left, top, right, bottom] in CSS pixels.
    pub view_rect: [f32; 4],
    /// The page is a phone's: side panels open on request, the on-screen stick shows.
    pub narrow: bool,
}

/// Where the replay of an opened link is.
#[derive(Clone, Debug, Serialize)]
pub struct ReplaySnapshot {
    /// The scenario's last step has run; `digest` is the simulation's state after it.
    pub done: bool,
    /// The user took over before the end.
    pub interrupted: bool,
    /// Physics steps run so far, and in the whole scenario.
    pub step: u64,
    pub steps: u64,
    pub digest: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct SuddenSnapshot {
    pub leg: String,
    /// As "(0, 0, 2)".
    pub state: String,
    /// "armed", "struck", "recovered" or "fell".
    pub phase: &'static str,
    /// Simulated time it struck, s.
    pub struck_at: Option<f64>,
    /// Seconds from the fault until the robot tracked again, or until it fell.
    pub after_s: Option<f32>,
}

impl SuddenSnapshot {
    pub(crate) fn of(s: &SuddenFault) -> Self {
        let (phase, struck_at, after_s) = match s.phase {
            SuddenPhase::Armed { .. } => ("armed", None, None),
            SuddenPhase::Struck { at } => ("struck", Some(at), None),
            SuddenPhase::Recovered { at, after } => ("recovered", Some(at), Some(after)),
            SuddenPhase::Fell { at, after } => ("fell", Some(at), Some(after)),
        };
        SuddenSnapshot {
            leg: s.leg.to_string(),
            state: s.state.to_string(),
            phase,
            struck_at,
            after_s,
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct JointSnapshot {
    pub name: String,
    /// `healthy`, `lock` or `power`: the names `setJointHealth`, scenario files and the
    /// command line's `--fault` take.
    pub health: &'static str,
    /// Position on the page, in CSS pixels (points); `null` when behind the camera.
    pub screen: Option<[f32; 2]>,
    /// Whether a click at `screen` picks this joint (no link or nearer marker hides it).
    pub visible: bool,
}

impl JointSnapshot {
    /// The name `state()` gives a joint's health.
    pub fn health_name(health: JointHealth) -> &'static str {
        health.name()
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct JobSnapshot {
    pub id: String,
    /// queued, running, evaluating, succeeded, failed, cancelled, interrupted.
    pub status: &'static str,
    pub step: f64,
    pub total_steps: u64,
    /// Metrics events received.
    pub metrics: usize,
    pub model_id: Option<String>,
    /// The registered model's name, once the page's model list has it.
    pub model_name: Option<String>,
    pub error: Option<String>,
}

impl JobSnapshot {
    pub(crate) fn of(job: &FollowedJob, models: &[ModelRecord]) -> Self {
        JobSnapshot {
            id: job.id.clone(),
            status: job.status.as_str(),
            step: job.step(),
            total_steps: job.total_steps,
            metrics: job.events,
            model_id: job.model_id.clone(),
            model_name: models
                .iter()
                .find(|m| Some(&m.id) == job.model_id.as_ref())
                .map(|m| m.name.clone()),
            error: job.error.clone(),
        }
    }
}

/// Something asked of the app from outside, applied at the start of the next frame.
#[derive(Clone, Debug, PartialEq)]
pub enum HookRequest {
    SetJointHealth(JointId, JointHealth),
    CycleJoint(JointId),
    /// Break the leg's joints to this state at its next touchdown (the Sudden fault section).
    ArmSuddenFault(Leg, LegState),
    Reset,
    SetController(ControllerChoice),
    /// The leg FT-CPG guards (its models' leg or, mirrored, the other side's).
    SetGuardedLeg(Leg),
    /// Time this many physics ticks run back to back (see `TickCost`).
    MeasureTicks(u32),
    /// Download the server's model of this name and drive with it.
    LoadServerModel(String),
    /// Start a training job from the server's preset of this name, as the Train panel does.
    StartJob {
        token: String,
        preset: String,
        /// 0 keeps the preset's.
        iterations: u64,
    },
    /// Load the model the followed job registered ("load into playground").
    LoadJobModel,
    /// Replay the scenario of this link (or `#scenario=…` fragment) from its start.
    OpenLink(String),
    /// Replay the last link that named a missing model with the bundled models instead.
    ReplayWithBundledModels,
    /// Replay a scenario file's run (its JSON, as dropped on the page).
    OpenScenarioFile(Vec<u8>),
    /// Move the replay to this physics step (as dragging the timeline does).
    Seek(u64),
    /// Push the trunk (as an arrow key does).
    Push(ftcpg_scenario::PushDirection),
    /// Friction, added trunk mass and motor strength (as the sliders set them).
    SetPhysics(ftcpg_sim::LivePhysics),
}

#[derive(Clone, Debug, Default)]
pub struct TestHook {
    pub snapshot: Snapshot,
    pub requests: Vec<HookRequest>,
}

impl TestHook {
    /// Parses "FL_calf" and "healthy" / "lock" / "power" into a request; errors name the bad part.
    pub fn request_health(&mut self, joint: &str, state: &str) -> Result<(), String> {
        let id: JointId = joint
            .parse()
            .map_err(|e: ftcpg_robot::ParseJointError| e.to_string())?;
        let health: JointHealth = state.parse()?;
        self.requests.push(HookRequest::SetJointHealth(id, health));
        Ok(())
    }

    /// Parses "FL" and a leg state like "002" or "(0, 0, 2)" into a sudden-fault request.
    pub fn request_sudden_fault(&mut self, leg: &str, state: &str) -> Result<(), String> {
        let leg: Leg = leg
            .parse()
            .map_err(|e: ftcpg_robot::ParseJointError| e.to_string())?;
        let state: LegState = state.parse()?;
        if state.is_healthy() {
            return Err(format!("leg state {state} has no faulty joint"));
        }
        self.requests.push(HookRequest::ArmSuddenFault(leg, state));
        Ok(())
    }

    /// Parses "forward", "back", "left" or "right" into a push request.
    pub fn request_push(&mut self, direction: &str) -> Result<(), String> {
        self.requests.push(HookRequest::Push(direction.parse()?));
        Ok(())
    }

    /// Checks friction, added trunk mass and motor strength against the training's ranges
    /// and queues them.
    pub fn request_physics(
        &mut self,
        friction: f32,
        added_trunk_mass: f32,
        motor_strength: f32,
    ) -> Result<(), String> {
        let physics = ftcpg_sim::LivePhysics {
            friction,
            added_trunk_mass,
            motor_strength,
        };
        ftcpg_scenario::check_physics(&physics)?;
        self.requests.push(HookRequest::SetPhysics(physics));
        Ok(())
    }

    pub fn state_json(&self) -> String {
        serde_json::to_string(&self.snapshot).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `state()` says of a joint's health, `setJointHealth` takes back (it once said
    /// "power loss", which it refused).
    #[test]
    fn every_health_state_reports_is_accepted_back() {
        for health in JointHealth::ALL {
            let mut hook = TestHook::default();
            hook.request_health("FL_calf", JointSnapshot::health_name(health))
                .unwrap();
            match hook.requests.as_slice() {
                [HookRequest::SetJointHealth(id, h)] => {
                    assert_eq!((id.to_string().as_str(), *h), ("FL_calf", health));
                }
                other => panic!("{other:?}"),
            }
        }
        let mut hook = TestHook::default();
        let e = hook.request_health("FL_calf", "broken").unwrap_err();
        assert!(e.contains("healthy, lock or power"), "{e}");
    }
}
