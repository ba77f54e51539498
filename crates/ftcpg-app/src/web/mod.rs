//! The browser entry point and `window.ftcpg`, the page's read-only test hook; `browser`
//! holds the browser's APIs the app calls (gamepad, downloads, dropped files, the address).

pub(crate) mod browser;

use std::sync::{Arc, Mutex};

use wasm_bindgen::prelude::*;

use crate::{PlaygroundApp, TestHook};

/// A running playground, as JavaScript holds it.
#[wasm_bindgen]
pub struct WebHandle {
    runner: eframe::WebRunner,
    hook: Arc<Mutex<TestHook>>,
}

impl std::fmt::Debug for WebHandle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WebHandle").finish_non_exhaustive()
    }
}

#[wasm_bindgen]
impl WebHandle {
    /// The last frame: time, base pose, command, controller, joints with health and on-page
    /// position. An object, so the page can publish this handle itself as `window.ftcpg`.
    pub fn state(&self) -> JsValue {
        js_sys::JSON::parse(&self.state_json()).unwrap_or_else(|e| e)
    }

    /// Sets a joint's health ("FL_calf", "healthy" | "lock" | "power") from the next frame.
    #[wasm_bindgen(js_name = setJointHealth)]
    pub fn set_joint_health(&self, joint: &str, state: &str) -> Result<(), JsValue> {
        self.parsed_request(|hook| hook.request_health(joint, state))
    }

    /// Arms a sudden fault from the next frame: `leg` ("FL", …) takes `state` ("002", "(2, 2, 2)")
    /// when its foot next touches down; follow it in `state().sudden`.
    #[wasm_bindgen(js_name = suddenFault)]
    pub fn sudden_fault(&self, leg: &str, state: &str) -> Result<(), JsValue> {
        self.parsed_request(|hook| hook.request_sudden_fault(leg, state))
    }

    /// A new episode from the next frame: standing, every joint healthy, command zero (R).
    pub fn reset(&self) -> Result<(), JsValue> {
        self.request(crate::hook::HookRequest::Reset)
    }

    /// Downloads the server's model `name` and drives with it (see `state().model_names`).
    #[wasm_bindgen(js_name = loadServerModel)]
    pub fn load_server_model(&self, name: &str) -> Result<(), JsValue> {
        self.request(crate::hook::HookRequest::LoadServerModel(name.to_owned()))
    }

    /// Starts a training job from the server's preset `preset` with the Train panel's token and
    /// iterations (0 keeps the preset's); follow it in `state().job`.
    #[wasm_bindgen(js_name = startJob)]
    pub fn start_job(&self, token: &str, preset: &str, iterations: u32) -> Result<(), JsValue> {
        self.request(crate::hook::HookRequest::StartJob {
            token: token.to_owned(),
            preset: preset.to_owned(),
            iterations: iterations.into(),
        })
    }

    /// Switches to "ft-cpg", "healthy" or "open-loop" from the next frame (as the panel does).
    #[wasm_bindgen(js_name = setController)]
    pub fn set_controller(&self, name: &str) -> Result<(), JsValue> {
        let choice = name.parse().map_err(|e: String| JsValue::from_str(&e))?;
        self.request(crate::hook::HookRequest::SetController(choice))
    }

    /// Guards "FL", "FR", … with FT-CPG from the next frame (the models' leg or its mirror;
    /// models of any leg guard every leg, and this changes nothing).
    #[wasm_bindgen(js_name = setGuardedLeg)]
    pub fn set_guarded_leg(&self, leg: &str) -> Result<(), JsValue> {
        let leg: ftcpg_robot::Leg = leg
            .parse()
            .map_err(|e: ftcpg_robot::ParseJointError| JsValue::from_str(&e.to_string()))?;
        self.request(crate::hook::HookRequest::SetGuardedLeg(leg))
    }

    /// Next frame, runs `ticks` physics ticks back to back and times them: `state().tick_cost`.
    #[wasm_bindgen(js_name = measureTicks)]
    pub fn measure_ticks(&self, ticks: u32) -> Result<(), JsValue> {
        self.request(crate::hook::HookRequest::MeasureTicks(ticks))
    }

    /// Loads the model the followed job registered, as "load into playground" does.
    #[wasm_bindgen(js_name = loadJobModel)]
    pub fn load_job_model(&self) -> Result<(), JsValue> {
        self.request(crate::hook::HookRequest::LoadJobModel)
    }

    /// Replays the run of a shared link (a whole link or its `#scenario=…` fragment) from the
    /// next frame; follow it in `state().replay`, problems in `state().message`.
    #[wasm_bindgen(js_name = openLink)]
    pub fn open_link(&self, link: &str) -> Result<(), JsValue> {
        self.request(crate::hook::HookRequest::OpenLink(link.to_owned()))
    }

    /// The run so far (from its last reset) as a link to this page that replays it, as "copy
    /// link" makes it; built when asked, not every frame.
    #[wasm_bindgen(js_name = shareLink)]
    pub fn share_link(&self) -> Result<String, JsValue> {
        let app = self
            .runner
            .app_mut::<PlaygroundApp>()
            .ok_or_else(|| JsValue::from_str("the app stopped"))?;
        Ok(ftcpg_scenario::link::link(
            &browser::page_base(),
            &app.playground.scenario(),
        ))
    }

    /// Replays the inputs of the last opened run that named a model the page cannot get
    /// (`state().bundled_fallback`) with the bundled models, as Share's button does.
    #[wasm_bindgen(js_name = replayWithBundledModels)]
    pub fn replay_with_bundled_models(&self) -> Result<(), JsValue> {
        self.request(crate::hook::HookRequest::ReplayWithBundledModels)
    }

    /// Replays a scenario file's run (its JSON text) from the next frame, as dropping the file
    /// on the page does.
    #[wasm_bindgen(js_name = openScenarioFile)]
    pub fn open_scenario_file(&self, json: &str) -> Result<(), JsValue> {
        self.request(crate::hook::HookRequest::OpenScenarioFile(
            json.as_bytes().to_vec(),
        ))
    }

    /// Moves a replay to physics step `step` of its scenario from the next frame (replaying
    /// it again up to there), as dragging the timeline does.
    pub fn seek(&self, step: u32) -> Result<(), JsValue> {
        self.request(crate::hook::HookRequest::Seek(step.into()))
    }

    /// Pushes the trunk "forward", "back", "left" or "right" of its heading from the next
    /// frame, as the arrow keys do.
    pub fn push(&self, direction: &str) -> Result<(), JsValue> {
        self.parsed_request(|hook| hook.request_push(direction))
    }

    /// Sets friction, added trunk mass (kg) and motor strength from the next frame; values
    /// outside the training's ranges are refused (`state().physics`).
    #[wasm_bindgen(js_name = setPhysics)]
    pub fn set_physics(
        &self,
        friction: f32,
        added_trunk_mass: f32,
        motor_strength: f32,
    ) -> Result<(), JsValue> {
        self.parsed_request(|hook| hook.request_physics(friction, added_trunk_mass, motor_strength))
    }

    /// A message if the app panicked (it then stops drawing).
    #[wasm_bindgen(js_name = panicMessage)]
    pub fn panic_message(&self) -> Option<String> {
        self.runner.panic_summary().map(|s| s.message())
    }
}

impl WebHandle {
    /// [`Self::state`] as JSON text.
    pub fn state_json(&self) -> String {
        self.hook
            .lock()
            .map(|h| h.state_json())
            .unwrap_or_else(|_| "{\"error\":\"the app stopped\"}".into())
    }

    /// Runs one of the hook's parsers, which queues the request or says what was wrong.
    fn parsed_request(
        &self,
        parse: impl FnOnce(&mut TestHook) -> Result<(), String>,
    ) -> Result<(), JsValue> {
        let mut hook = self
            .hook
            .lock()
            .map_err(|_| JsValue::from_str("the app stopped"))?;
        parse(&mut hook).map_err(|e| JsValue::from_str(&e))
    }

    fn request(&self, request: crate::hook::HookRequest) -> Result<(), JsValue> {
        self.hook
            .lock()
            .map_err(|_| JsValue::from_str("the app stopped"))?
            .requests
            .push(request);
        Ok(())
    }
}

/// WebGPU when the browser gives an adapter, WebGL2 otherwise.
fn web_options() -> eframe::WebOptions {
    let mut setup = eframe::egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    // On WebGL wgpu polls the GL fence of a past submission every frame (getSyncParameter,
    // 0.1–0.25 ms of a frame in `cargo xtask profile-web`) only to learn when buffers may be
    // reused; the app never waits on the GPU or reads a buffer back, so it has no use for it.
    setup.instance_descriptor.backend_options.gl.fence_behavior = wgpu::GlFenceBehavior::AutoFinish;
    eframe::WebOptions {
        depth_buffer: crate::DEPTH_BITS,
        wgpu_options: eframe::egui_wgpu::WgpuConfiguration {
            wgpu_setup: eframe::egui_wgpu::WgpuSetup::CreateNew(setup),
            ..Default::default()
        },
        ..Default::default()
    }
}

/// Starts the playground on the canvas with id `canvas_id`.
#[wasm_bindgen]
pub async fn start(canvas_id: &str) -> Result<WebHandle, JsValue> {
    console_error_panic_hook::set_once();
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| JsValue::from_str("no document"))?;
    let canvas = document
        .get_element_by_id(canvas_id)
        .ok_or_else(|| JsValue::from_str(&format!("no element with id {canvas_id}")))?
        .dyn_into::<web_sys::HtmlCanvasElement>()
        .map_err(|_| JsValue::from_str(&format!("#{canvas_id} is not a canvas")))?;
    let hook = Arc::new(Mutex::new(TestHook::default()));
    if let (Some(link), Ok(mut h)) = (browser::opened_link(), hook.lock()) {
        h.requests.push(crate::hook::HookRequest::OpenLink(link));
    }
    let runner = eframe::WebRunner::new();
    let app_hook = hook.clone();
    runner
        .start(
            canvas,
            web_options(),
            Box::new(move |cc| {
                let mut app = PlaygroundApp::new(cc, crate::models::bundled(), app_hook);
                app.page_base = browser::page_base();
                Ok(Box::new(app))
            }),
        )
        .await?;
    step_between_frames(&runner)?;
    browser::listen_for_gamepads()?;
    Ok(WebHandle { runner, hook })
}

/// How often the page catches physics up between frames, ms: a tick's 5 ms, so a frame
/// finds at most a step or two left to do however long the browser takes to draw it.
const BETWEEN_FRAMES_MS: i32 = 5;

/// Steps physics from a timer as well as from frames ([`crate::Playground::advance_to`]), so
/// that a frame that takes the browser long to draw (software rendering) neither carries a
/// large catch-up nor lets the robot fall behind real time. While eframe runs a frame the
/// runner is locked and the timer skips.
fn step_between_frames(runner: &eframe::WebRunner) -> Result<(), JsValue> {
    let window = web_sys::window().ok_or_else(|| JsValue::from_str("no window"))?;
    let performance = window
        .performance()
        .ok_or_else(|| JsValue::from_str("no performance clock"))?;
    let runner = runner.clone();
    let tick = Closure::<dyn FnMut()>::new(move || {
        if let Some(mut app) = runner.app_mut::<PlaygroundApp>() {
            app.step_between_frames(performance.now() / 1000.0);
        }
    });
    window.set_interval_with_callback_and_timeout_and_arguments_0(
        tick.as_ref().unchecked_ref(),
        BETWEEN_FRAMES_MS,
    )?;
    // The timer runs as long as the page does.
    tick.forget();
    Ok(())
}
