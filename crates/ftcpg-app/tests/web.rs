//! In headless Chrome (wasm-bindgen-test): the app starts on a canvas, the simulation
//! advances, and a fault set through the app's API changes that joint's state.
#![cfg(target_arch = "wasm32")]

use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        web_sys::window()
            .expect("a window")
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms)
            .expect("setTimeout");
    });
    wasm_bindgen_futures::JsFuture::from(promise)
        .await
        .expect("timer");
}

fn state(handle: &ftcpg_app::web::WebHandle) -> serde_json::Value {
    serde_json::from_str(&handle.state_json()).expect("state_json() is JSON")
}

#[wasm_bindgen_test]
async fn the_app_runs_and_takes_faults() {
    let document = web_sys::window().unwrap().document().unwrap();
    let canvas = document
        .create_element("canvas")
        .unwrap()
        .dyn_into::<web_sys::HtmlCanvasElement>()
        .unwrap();
    canvas.set_id("ftcpg-test");
    canvas.set_width(800);
    canvas.set_height(600);
    document.body().unwrap().append_child(&canvas).unwrap();

    let handle = ftcpg_app::web::start("ftcpg-test")
        .await
        .expect("the app starts");
    let mut waited = 0;
    while state(&handle)["time"].as_f64().unwrap_or(0.0) < 0.2 {
        assert!(
            waited < 60_000,
            "the simulation did not advance: {}",
            handle.state_json()
        );
        sleep_ms(100).await;
        waited += 100;
    }
    let s = state(&handle);
    assert!(s["frames"].as_u64().unwrap() > 0);
    let health = |s: &serde_json::Value, name: &str| {
        s["joints"]
            .as_array()
            .unwrap()
            .iter()
            .find(|j| j["name"] == name)
            .map(|j| j["health"].as_str().unwrap().to_owned())
            .unwrap()
    };
    assert_eq!(health(&s, "HR_thigh"), "healthy");
    handle
        .set_joint_health("HR_thigh", "power")
        .expect("a valid request");
    assert!(
        handle.set_joint_health("HR_knee", "power").is_err(),
        "a bad joint name is refused"
    );
    let mut waited = 0;
    while health(&state(&handle), "HR_thigh") != "power loss" {
        assert!(
            waited < 10_000,
            "the fault did not take effect: {}",
            handle.state_json()
        );
        sleep_ms(50).await;
        waited += 50;
    }
    assert!(handle.panic_message().is_none());
}
