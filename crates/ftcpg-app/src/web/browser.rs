//! The browser's APIs that the app calls: the gamepad, downloads, dropped files and the
//! page's address (through web-sys; nothing here knows the app).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast, JsValue};

use crate::TestHook;

/// Reads a file dropped on the page and queues its replay.
pub(crate) fn read_dropped_file(
    file: Arc<dyn eframe::egui::DroppedFile + Send + Sync>,
    hook: Arc<Mutex<TestHook>>,
) {
    wasm_bindgen_futures::spawn_local(async move {
        match file.bytes_async().await {
            Ok(bytes) => {
                if let Ok(mut h) = hook.lock() {
                    h.requests
                        .push(crate::hook::HookRequest::OpenScenarioFile(bytes));
                }
            }
            Err(e) => log::warn!(
                "cannot read the dropped file {}: {e}",
                file.path().display()
            ),
        }
    });
}

/// Whether the page has seen a `gamepadconnected` event. Until then no pad is polled: a
/// browser lists none before one is used on the page, and `navigator.getGamepads()` cost a
/// headless Chromium 0.2–0.4 ms of every frame (`cargo xtask profile-web`).
static PAD_SEEN: AtomicBool = AtomicBool::new(false);

/// Starts listening for gamepads: after the first `gamepadconnected`, [`gamepad`] polls.
pub(crate) fn listen_for_gamepads() -> Result<(), JsValue> {
    let window = web_sys::window().ok_or_else(|| JsValue::from_str("no window"))?;
    let connected = Closure::<dyn FnMut()>::new(|| PAD_SEEN.store(true, Ordering::Relaxed));
    window
        .add_event_listener_with_callback("gamepadconnected", connected.as_ref().unchecked_ref())?;
    // The listener lives as long as the page.
    connected.forget();
    Ok(())
}

/// The first connected gamepad's sticks and buttons, through the browser's Gamepad API.
pub(crate) fn gamepad() -> Option<crate::gamepad::Pad> {
    if !PAD_SEEN.load(Ordering::Relaxed) {
        return None;
    }
    let pads = web_sys::window()?.navigator().get_gamepads().ok()?;
    // Unchecked: a page may stand in for the API with plain objects (the e2e test does).
    pads.iter()
        .filter(|p| p.is_object())
        .map(JsCast::unchecked_into::<web_sys::Gamepad>)
        .find(web_sys::Gamepad::connected)
        .map(|pad| {
            let axes: Vec<f32> = pad
                .axes()
                .iter()
                .map(|a| a.as_f64().unwrap_or(0.0) as f32)
                .collect();
            let buttons: Vec<bool> = pad
                .buttons()
                .iter()
                .map(|b| b.is_object() && b.unchecked_into::<web_sys::GamepadButton>().pressed())
                .collect();
            crate::gamepad::Pad::new(&axes, &buttons)
        })
}

/// Lets the browser save `bytes` as `file_name` (a download).
pub(crate) fn download(file_name: &str, mime: &str, bytes: &[u8]) -> Result<(), String> {
    let js = |e: JsValue| format!("{e:?}");
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(js)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(js)?;
    let anchor: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(js)?
        .dyn_into()
        .map_err(|_| "not an anchor")?;
    anchor.set_href(&url);
    anchor.set_download(file_name);
    anchor.click();
    web_sys::Url::revoke_object_url(&url).map_err(js)
}

/// The page's address without its fragment.
pub(crate) fn page_base() -> String {
    let href = web_sys::window()
        .and_then(|w| w.location().href().ok())
        .unwrap_or_default();
    href.split('#').next().unwrap_or_default().to_owned()
}

/// The page's fragment, when it carries a scenario.
pub(crate) fn opened_link() -> Option<String> {
    let hash = web_sys::window()?.location().hash().ok()?;
    hash.contains(ftcpg_scenario::link::LINK_KEY)
        .then_some(hash)
}
