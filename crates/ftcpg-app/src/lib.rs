//! The playground: the Go1, its CPG and the FT-CPG policies live, in the browser and natively.
//!
//! The same simulation, controllers and models as the trainer run here; `web/` is the only
//! code that knows about the browser.

pub mod app;
pub mod camera;
pub mod estimate_panel;
pub mod frame_profile;
pub mod gamepad;
pub mod history;
pub mod hook;
mod http;
pub mod job_events;
pub mod lab;
pub mod meshes;
pub mod models;
pub mod panels;
pub mod physics_panel;
pub mod pick;
pub mod playground;
pub mod plots;
pub mod render;
pub mod scene;
pub mod server_client;
pub mod server_panel;
pub mod settings;
pub mod share_panel;
pub mod snapshot;
pub mod steer;
pub mod style;
pub mod sudden_panel;
pub mod timeline;
pub mod touch_stick;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use app::PlaygroundApp;
pub use hook::TestHook;
pub use models::Models;
pub use playground::{ControllerChoice, Playground};

/// Depth bits eframe allocates for the 3D view (and the format that gives).
pub const DEPTH_BITS: u8 = 24;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;
