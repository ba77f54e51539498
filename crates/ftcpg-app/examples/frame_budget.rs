//! The playground's frame natively, without a window or GPU: FT-CPG walking at 0.5 m/s with
//! the velocity plots open at 1280×720, the app's parts as the page reports them
//! (`state().frame_parts_ms`) plus egui's own pass and tessellation, which the page cannot
//! separate from its WebGL calls. A profile to read under `perf record`, not a figure to
//! report (the browser's are `cargo xtask bench-web`'s).
//!
//! usage: cargo run --release -p ftcpg-app --example frame_budget [FRAMES] [FRAME_SECONDS]

use std::sync::{Arc, Mutex};

use eframe::App;
use eframe::egui;
use ftcpg_app::{Playground, PlaygroundApp, TestHook};
use ftcpg_env::VelocityCommand;
use web_time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let frames: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(600);
    let frame_seconds: f64 = args
        .next()
        .and_then(|a| a.parse().ok())
        .unwrap_or(1.0 / 60.0);
    let ctx = egui::Context::default();
    ctx.set_visuals(egui::Visuals::dark());
    let mut playground = Playground::new(ftcpg_app::models::bundled());
    playground.set_target_command(VelocityCommand::new(0.5, 0.0, 0.0));
    let hook = Arc::new(Mutex::new(TestHook::default()));
    let mut app = PlaygroundApp::with_playground(playground, true, hook);
    let mut frame = eframe::Frame::_new_kittest();
    let (mut pass, mut tessellate, mut vertices) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..frames {
        let raw = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(1280.0, 720.0),
            )),
            time: Some(i as f64 * frame_seconds),
            predicted_dt: frame_seconds as f32,
            ..Default::default()
        };
        let t0 = Instant::now();
        let out = ctx.run_ui(raw, |ui| app.ui(ui, &mut frame));
        let t1 = Instant::now();
        let primitives = ctx.tessellate(out.shapes, out.pixels_per_point);
        let t2 = Instant::now();
        pass.push((t1 - t0).as_secs_f64() * 1e3);
        tessellate.push((t2 - t1).as_secs_f64() * 1e3);
        vertices.push(
            primitives
                .iter()
                .map(|p| match &p.primitive {
                    egui::epaint::Primitive::Mesh(m) => m.vertices.len(),
                    egui::epaint::Primitive::Callback(_) => 0,
                })
                .sum::<usize>() as f64,
        );
    }
    let parts = app.profile.means();
    println!(
        "{frames} frames of {:.1} ms, 1280x720, FT-CPG walking, velocity plots",
        frame_seconds * 1e3
    );
    println!(
        "  the app's parts (interquartile means over the last {} frames, ms): {parts:?}",
        parts.frames
    );
    println!(
        "  egui pass with the app: {:.3} ms; tessellation: {:.3} ms; {:.0} vertices (medians)",
        median(pass),
        median(tessellate),
        median(vertices)
    );
}
