//! The eframe app: panels around the 3D view, keyboard steering, clicking joints.

use std::sync::{Arc, Mutex};

use eframe::egui::{self, Key};
use ftcpg_env::VelocityCommand;
use ftcpg_robot::JointId;

use crate::camera::OrbitCamera;
use crate::frame_profile::{FramePart, FrameProfile};
use crate::gamepad::{Pad, Presses};
use crate::hook::{HookRequest, TestHook};
use crate::models::Models;
use crate::playground::Playground;
use crate::render::{GroundMesh, SceneTiming};
use crate::scene;
use crate::steer::MAX_COMMAND;
use ftcpg_scenario::PushDirection;

mod shared_runs;
mod view;

pub struct PlaygroundApp {
    pub playground: Playground,
    camera: OrbitCamera,
    ground: GroundMesh,
    ground_version: u64,
    /// Whether a GPU was found; without one the 3D view says so and the rest still works.
    has_3d: bool,
    hovered: Option<JointId>,
    /// The 3D view's rectangle last frame, in points.
    view_rect: egui::Rect,
    narrow: bool,
    frames: u64,
    hook: Arc<Mutex<TestHook>>,
    pub(crate) panels: crate::panels::PanelState,
    /// The `ftcpg serve` behind the page, if any.
    pub server: crate::server_client::ServerClient,
    /// The last `measureTicks` result.
    pub(crate) tick_cost: Option<crate::playground::TickCost>,
    /// The command keys, stick or pad asked for last frame.
    steered: VelocityCommand,
    /// The gamepad as it read last frame.
    pad: Pad,
    /// The page's address without its fragment, for shared links (empty natively).
    pub page_base: String,
    /// Where this frame's CPU time goes, part by part.
    pub profile: FrameProfile,
    /// Physics steps the page ran between frames ([`Self::step_between_frames`]).
    steps_between_frames: u64,
    /// The 3D view's uploads and draw calls, timed where eframe paints.
    scene_timing: Arc<SceneTiming>,
}

impl std::fmt::Debug for PlaygroundApp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlaygroundApp")
            .field("playground", &self.playground)
            .field("frames", &self.frames)
            .finish_non_exhaustive()
    }
}

fn ground_of(playground: &Playground, version: u64) -> GroundMesh {
    let (p, n, i) = scene::terrain_mesh(playground.sim());
    Arc::new((version, p, n, i))
}

impl PlaygroundApp {
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        models: Models,
        hook: Arc<Mutex<TestHook>>,
    ) -> Self {
        let has_3d = match cc.wgpu_render_state.as_ref() {
            Some(rs) => {
                crate::render::init(rs, Some(crate::DEPTH_FORMAT));
                true
            }
            None => false,
        };
        cc.egui_ctx.set_visuals(egui::Visuals::dark());
        Self::with_playground(Playground::new(models), has_3d, hook)
    }

    /// The app without a window (tests).
    pub fn with_playground(
        playground: Playground,
        has_3d: bool,
        hook: Arc<Mutex<TestHook>>,
    ) -> Self {
        let ground = ground_of(&playground, 0);
        Self {
            playground,
            camera: OrbitCamera::default(),
            ground,
            ground_version: 0,
            has_3d,
            hovered: None,
            view_rect: egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(800.0, 600.0)),
            narrow: false,
            frames: 0,
            hook,
            panels: Default::default(),
            server: Default::default(),
            tick_cost: None,
            steered: VelocityCommand::default(),
            pad: Pad::default(),
            page_base: String::new(),
            profile: FrameProfile::default(),
            steps_between_frames: 0,
            scene_timing: Arc::default(),
        }
    }

    /// Rebuilds the ground mesh after the terrain changed.
    pub(crate) fn terrain_changed(&mut self) {
        self.ground_version += 1;
        self.ground = ground_of(&self.playground, self.ground_version);
    }

    /// Keys, a gamepad and the on-screen stick: what they ask for is one command (the keys
    /// first, then the on-screen stick, then the pad), an input only when it changes.
    fn steering(&mut self, ctx: &egui::Context) {
        let keyboard = !ctx.egui_wants_keyboard_input();
        let (keys, mut presses, pushes) = if keyboard {
            keys(ctx)
        } else {
            (VelocityCommand::default(), Presses::default(), Vec::new())
        };
        for direction in pushes {
            self.playground.push(direction);
        }
        // Natively there is no gamepad input (eframe reads none).
        #[cfg(target_arch = "wasm32")]
        let pad = crate::web::browser::gamepad().unwrap_or_default();
        #[cfg(not(target_arch = "wasm32"))]
        let pad = Pad::default();
        let pad_presses = Presses::between(&self.pad, &pad);
        self.pad = pad;
        presses.stop |= pad_presses.stop;
        presses.reset |= pad_presses.reset;
        presses.pause |= pad_presses.pause;
        let command = if keys != VelocityCommand::default() {
            keys
        } else if let Some(stick) = self.panels.touch_stick {
            stick
        } else {
            pad.command()
        };
        let p = &mut self.playground;
        // Only a change is an input: a replay runs on until the user moves something.
        if command != self.steered {
            self.steered = command;
            p.set_target_command(command);
        }
        if presses.stop {
            p.set_target_command(VelocityCommand::default());
            p.paused = false;
        }
        if presses.pause {
            p.paused = !p.paused;
        }
        if presses.reset {
            p.reset();
            self.terrain_changed();
        }
    }

    fn apply_hook_requests(&mut self) {
        let requests = match self.hook.lock() {
            Ok(mut h) => std::mem::take(&mut h.requests),
            Err(_) => return,
        };
        for r in requests {
            match r {
                HookRequest::SetJointHealth(id, health) => {
                    self.playground.set_joint_health(id, health)
                }
                HookRequest::CycleJoint(id) => self.playground.cycle_joint(id),
                HookRequest::ArmSuddenFault(leg, state) => {
                    self.playground.arm_sudden_fault(leg, state);
                }
                HookRequest::SetController(choice) => {
                    if let Err(e) = self.playground.set_controller(choice) {
                        self.playground.message = Some(e);
                    }
                }
                HookRequest::SetGuardedLeg(leg) => {
                    if let Err(e) = self.playground.set_guarded_leg(leg) {
                        self.playground.message = Some(e);
                    }
                }
                HookRequest::MeasureTicks(ticks) => {
                    self.tick_cost = Some(self.playground.measure_ticks(ticks));
                }
                HookRequest::Reset => {
                    self.playground.reset();
                    self.terrain_changed();
                }
                HookRequest::LoadServerModel(name) => match self.server.model_named(&name) {
                    Some(m) => self.server.load(&m, || {}),
                    None => self.server_message(format!("the server lists no model named {name}")),
                },
                // What the Train panel's inputs and "start training" do.
                HookRequest::StartJob {
                    token,
                    preset,
                    iterations,
                } => match self.server.choose_preset(&preset) {
                    Ok(()) => {
                        self.server.token = token;
                        self.server.iterations = iterations;
                        self.server.start_job(|| {});
                    }
                    Err(e) => self.server_message(e),
                },
                HookRequest::OpenLink(link) => self.open_link(&link),
                HookRequest::ReplayWithBundledModels => self.replay_with_bundled_models(),
                HookRequest::OpenScenarioFile(bytes) => self.open_scenario_file(&bytes),
                HookRequest::Seek(step) => {
                    if let Err(e) = self.playground.seek(step) {
                        self.playground.message = Some(e.to_string());
                    }
                }
                HookRequest::Push(direction) => self.playground.push(direction),
                HookRequest::SetPhysics(physics) => self.playground.set_physics(physics),
                HookRequest::LoadJobModel => match self.server.job_model() {
                    Some(m) => self.server.load(&m, || {}),
                    None => self.server_message("the job has registered no model yet".into()),
                },
            }
        }
    }

    fn server_message(&self, message: String) {
        crate::server_client::lock(&self.server.shared).message = Some(message);
    }

    /// Catches physics up to `now` (the page's clock, s) between frames.
    pub fn step_between_frames(&mut self, now: f64) {
        self.steps_between_frames += self.playground.advance_to(now);
    }

    fn publish_snapshot(&self, fps: f32, cpu_seconds: Option<f32>) {
        let mut snapshot = self.snapshot(fps);
        snapshot.frame_cpu_ms = cpu_seconds.map(|s| s * 1000.0);
        snapshot.frame_parts_ms = self.profile.means();
        snapshot.steps_between_frames = self.steps_between_frames;
        if let Ok(mut h) = self.hook.lock() {
            h.snapshot = snapshot;
        }
    }

    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// The 3D view's rectangle last frame, in points.
    pub fn view_rect(&self) -> egui::Rect {
        self.view_rect
    }

    /// Whether the last frame laid the page out for a phone.
    pub fn narrow(&self) -> bool {
        self.narrow
    }
}

/// What the keys ask for: W/S, A/D, Q/E held; Space, R, P and the arrows pressed.
fn keys(ctx: &egui::Context) -> (VelocityCommand, Presses, Vec<PushDirection>) {
    ctx.input(|i| {
        let axis = |plus: Key, minus: Key| {
            f32::from(u8::from(i.key_down(plus))) - f32::from(u8::from(i.key_down(minus)))
        };
        let command = VelocityCommand::new(
            axis(Key::W, Key::S) * MAX_COMMAND[0],
            axis(Key::A, Key::D) * MAX_COMMAND[1],
            axis(Key::Q, Key::E) * MAX_COMMAND[2],
        );
        let presses = Presses {
            stop: i.key_pressed(Key::Space),
            reset: i.key_pressed(Key::R),
            pause: i.key_pressed(Key::P),
        };
        let pushes = [
            (Key::ArrowUp, PushDirection::Forward),
            (Key::ArrowDown, PushDirection::Back),
            (Key::ArrowLeft, PushDirection::Left),
            (Key::ArrowRight, PushDirection::Right),
        ]
        .into_iter()
        .filter(|(key, _)| i.key_pressed(*key))
        .map(|(_, d)| d)
        .collect();
        (command, presses, pushes)
    })
}

impl eframe::App for PlaygroundApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.profile.begin();
        self.profile
            .add(FramePart::SceneGpu, self.scene_timing.take_ms());
        self.apply_hook_requests();
        crate::server_panel::install_downloads(&self.server, &mut self.playground);
        self.steering(&ctx);
        self.dropped_files(&ctx);
        self.profile.lap(FramePart::Input);
        let (now, dt) = ctx.input(|i| (i.time, f64::from(i.unstable_dt)));
        let ticks = self.playground.advance_to(now);
        self.profile.add_ticks(ticks);
        self.profile.lap(FramePart::Physics);
        if crate::panels::top_bar(ui, &mut self.playground, &mut self.panels) {
            self.terrain_changed();
        }
        self.profile.lap(FramePart::TopBar);
        let inputs = crate::panels::PanelInputs {
            playground: &mut self.playground,
            state: &mut self.panels,
            server: &mut self.server,
            page_base: &self.page_base,
        };
        crate::panels::left_panel(ui, inputs);
        if std::mem::take(&mut self.panels.share.use_bundled) {
            self.replay_with_bundled_models();
        }
        self.profile.lap(FramePart::LeftPanel);
        crate::plots::right_panel(ui, &self.playground, &mut self.panels);
        self.profile.lap(FramePart::RightPanel);
        crate::timeline::timeline(ui, &mut self.playground);
        self.profile.lap(FramePart::Timeline);
        egui::CentralPanel::no_frame().show(ui, |ui| self.view_3d(ui));
        self.profile.lap(FramePart::View3d);
        self.frames += 1;
        self.publish_snapshot(1.0 / (dt as f32).max(1e-3), frame.info().cpu_usage);
        self.profile.lap(FramePart::Snapshot);
        self.profile.end();
        ctx.request_repaint();
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}
