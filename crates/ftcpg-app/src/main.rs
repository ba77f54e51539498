//! The playground as a native window: `cargo run -p ftcpg-app --release`.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    use std::sync::{Arc, Mutex};

    use ftcpg_app::{PlaygroundApp, TestHook};

    env_logger::init();
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
            .with_inner_size([1400.0, 860.0])
            .with_title("ftcpg playground"),
        depth_buffer: ftcpg_app::DEPTH_BITS,
        ..Default::default()
    };
    eframe::run_native(
        "ftcpg playground",
        options,
        Box::new(|cc| {
            let hook = Arc::new(Mutex::new(TestHook::default()));
            Ok(Box::new(PlaygroundApp::new(
                cc,
                ftcpg_app::models::bundled(),
                hook,
            )))
        }),
    )
}

/// The browser build starts from `web::start`, not from here.
#[cfg(target_arch = "wasm32")]
fn main() {}
