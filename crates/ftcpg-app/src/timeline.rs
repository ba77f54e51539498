//! The timeline under the view while a shared run replays: where the replay is, its inputs
//! marked along it (faults red, sudden faults orange, pushes violet, commands blue, the rest
//! grey), pause and play, and seeking by dragging.

use eframe::egui::{self, Color32, RichText, Stroke};
use ftcpg_scenario::Input;

use crate::playground::Playground;

fn color_of(input: &Input) -> Color32 {
    match input {
        Input::Joint { .. } | Input::Leg { .. } | Input::Heal => Color32::from_rgb(230, 80, 70),
        Input::Sudden { .. } => Color32::from_rgb(240, 160, 50),
        Input::Push { .. } => Color32::from_rgb(170, 110, 230),
        Input::Command { .. } => Color32::from_rgb(90, 160, 240),
        _ => Color32::GRAY,
    }
}

/// Drawn only while the playground replays (or replayed) a scenario.
pub fn timeline(ui: &mut egui::Ui, p: &mut Playground) {
    // What the rail shows, read before the buttons below borrow the playground mutably.
    let Some((steps, marks)) = p.replayed_scenario().map(|s| {
        let marks: Vec<(u64, Color32)> = s
            .events
            .iter()
            .map(|e| (e.step, color_of(&e.input)))
            .collect();
        (s.steps, marks)
    }) else {
        return;
    };
    let Some(status) = p.replay_status().cloned() else {
        return;
    };
    let dt = f64::from(p.sim().config().dt);
    egui::Panel::bottom("timeline").show(ui, |ui| {
        ui.horizontal(|ui| {
            let play = if p.paused { "▶ play" } else { "⏸ pause" };
            if ui.button(play).clicked() {
                p.paused = !p.paused;
            }
            let now = p.sim().steps();
            let state = if status.done {
                "replay done".to_owned()
            } else if status.interrupted {
                "you took over".to_owned()
            } else {
                "replaying".to_owned()
            };
            ui.label(format!(
                "{state}: {:.2} s of {:.2} s",
                now as f64 * dt,
                steps as f64 * dt
            ));
            let mut target = now.min(steps);
            let width = (ui.available_width() - 16.0).max(100.0);
            let slider = ui.add_sized(
                [width, 18.0],
                egui::Slider::new(&mut target, 0..=steps.max(1)).show_value(false),
            );
            // Each input a tick on the slider's rail.
            let rail = slider.rect.shrink2(egui::vec2(6.0, 0.0));
            let painter = ui.painter_at(slider.rect);
            for (step, color) in marks {
                let x = rail.left() + rail.width() * step as f32 / steps.max(1) as f32;
                painter.line_segment(
                    [egui::pos2(x, rail.top()), egui::pos2(x, rail.top() + 5.0)],
                    Stroke::new(2.0, color),
                );
            }
            if (slider.drag_stopped() || (slider.changed() && !slider.dragged()))
                && let Err(e) = p.seek(target)
            {
                p.message = Some(e.to_string());
            }
        });
        ui.label(
            RichText::new(
                "drag to seek (the run is replayed again up to there); a key, click or button takes over",
            )
            .small(),
        );
    });
}
