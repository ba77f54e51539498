//! The "share" section: copy the run so far as a link that replays it bit for bit, and follow
//! the replay of a link that was opened.

use eframe::egui::{self, Color32, RichText};

use crate::models::PageModels;
use crate::playground::Playground;

/// Downloads the file in the browser; writes it to the working folder natively. Says which.
fn save(file_name: &str, mime: &str, bytes: &[u8]) -> String {
    #[cfg(target_arch = "wasm32")]
    let result = crate::web::browser::download(file_name, mime, bytes)
        .map(|()| format!("{file_name} downloaded"));
    #[cfg(not(target_arch = "wasm32"))]
    let result = {
        let _ = mime;
        std::fs::write(file_name, bytes)
            .map(|()| format!("{file_name} written"))
            .map_err(|e| e.to_string())
    };
    result.unwrap_or_else(|e| format!("{file_name}: {e}"))
}

/// What the section remembers between frames.
#[derive(Clone, Debug, Default)]
pub struct ShareState {
    /// The last link copied, to show its length.
    pub copied: Option<String>,
    /// What the last download did.
    pub saved: Option<String>,
    /// A scenario opened from a link or file that names a model the page cannot get: offered
    /// again with the bundled models.
    pub fallback: Option<ftcpg_scenario::Scenario>,
    /// The button asking for that replay was pressed this frame.
    pub use_bundled: bool,
}

/// `base` is the page's address (empty natively, where the link is its fragment alone).
pub fn share_section(ui: &mut egui::Ui, p: &Playground, base: &str, state: &mut ShareState) {
    ui.strong("Share this run");
    ui.horizontal(|ui| {
        if ui
            .button("copy link")
            .on_hover_text(
                "a link that replays this run from its last reset, step for step: terrain, \
                 controller, models, every key, click and fault",
            )
            .clicked()
        {
            let link = ftcpg_scenario::link::link(base, &p.scenario());
            ui.ctx().copy_text(link.clone());
            state.copied = Some(link);
        }
        if let Some(link) = &state.copied {
            ui.label(RichText::new(format!("copied, {} characters", link.len())).small());
        }
    });
    ui.horizontal(|ui| {
        if ui
            .button("download scenario")
            .on_hover_text("the same run as a file (JSON); drop it on the page to replay it")
            .clicked()
        {
            let json = p.scenario().to_json();
            state.saved = Some(save("ftcpg-scenario.json", "application/json", json.as_bytes()));
        }
        if ui
            .button("download CSV")
            .on_hover_text(
                "the run replayed headless, one row per 5 ms step: pose, velocities, joint \
                 angles, targets, torques, health, contacts, oscillators (ftcpg walk --csv's columns)",
            )
            .clicked()
        {
            let mut csv = Vec::new();
            state.saved = Some(
                match ftcpg_scenario::trajectory::replay_csv(
                    &p.scenario(),
                    &PageModels(Some(p)),
                    &mut csv,
                ) {
                    Ok(outcome) => format!(
                        "{} ({} rows)",
                        save("ftcpg-run.csv", "text/csv", &csv),
                        outcome.steps
                    ),
                    Err(e) => e.to_string(),
                },
            );
        }
    });
    if let Some(saved) = &state.saved {
        ui.label(RichText::new(saved).small());
    }
    if state.fallback.is_some() {
        ui.colored_label(
            Color32::from_rgb(240, 190, 110),
            "the opened run names a model this page cannot get",
        );
        state.use_bundled |= ui
            .button("replay with the bundled models")
            .on_hover_text(
                "the same seed, terrain and inputs, driven by the models shipped with the page: \
                 a different run from the shared one",
            )
            .clicked();
    }
    if let Some(r) = p.replay_status() {
        let text = if r.done {
            format!(
                "replay done at step {}: digest {:#018x}",
                r.steps,
                r.digest.unwrap_or_default()
            )
        } else if r.interrupted {
            "replay left: you took over".to_owned()
        } else {
            format!("replaying: step {} of {}", p.sim().steps(), r.steps)
        };
        ui.colored_label(Color32::from_rgb(140, 200, 240), text);
    }
}
