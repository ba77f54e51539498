//! The discriminator's view: per-joint probabilities of healthy / locked / power loss as a heat
//! map, the ẑ FT-CPG acts on, and whether the mask lets π^f in.

use eframe::egui::{self, Color32, RichText};
use ftcpg_robot::{JointHealth, JointKind, Leg, LegState};

use crate::style::color_of;

/// Draws the panel section; `truth` is the leg's real state, for comparison.
pub fn estimate_section(
    ui: &mut egui::Ui,
    leg: Leg,
    estimate: LegState,
    probabilities: [[f32; 3]; 3],
    truth: LegState,
) {
    ui.strong(format!("Discriminator ({leg} leg)"));
    ui.label("P(state) per joint from the last 10 observations; FT-CPG acts on the most probable");
    egui::Grid::new("estimate")
        .spacing([4.0, 4.0])
        .show(ui, |ui| {
            ui.label("");
            for h in JointHealth::ALL {
                ui.label(RichText::new(h.name()).small());
            }
            ui.label(RichText::new("true").small());
            ui.end_row();
            for (j, kind) in JointKind::ALL.into_iter().enumerate() {
                ui.label(kind.name());
                for (c, h) in JointHealth::ALL.into_iter().enumerate() {
                    let p = probabilities[j][c].clamp(0.0, 1.0);
                    let base = color_of(h);
                    let fill = Color32::from_rgb(
                        lerp(40, base.r(), p),
                        lerp(40, base.g(), p),
                        lerp(40, base.b(), p),
                    );
                    let text = RichText::new(format!("{p:.2}")).small().color(if p > 0.5 {
                        Color32::BLACK
                    } else {
                        Color32::WHITE
                    });
                    let cell = egui::Button::new(text)
                        .fill(fill)
                        .min_size(egui::vec2(48.0, 20.0));
                    let cell = if estimate.0[j] == h {
                        cell.stroke(egui::Stroke::new(2.0, Color32::WHITE))
                    } else {
                        cell
                    };
                    ui.add_enabled(false, cell);
                }
                ui.colored_label(color_of(truth.0[j]), "●");
                ui.end_row();
            }
        });
    let (mask, tone) = if estimate.is_healthy() {
        (
            "ẑ healthy: the fault policy is masked out, the healthy policy walks alone",
            Color32::LIGHT_GREEN,
        )
    } else {
        (
            "ẑ faulty: the fault policy adds CPG offsets and residual joint angles",
            Color32::from_rgb(240, 160, 60),
        )
    };
    ui.label(format!("ẑ = {estimate}"));
    ui.colored_label(tone, mask);
}

fn lerp(a: u8, b: u8, t: f32) -> u8 {
    (a as f32 + (b as f32 - a as f32) * t).round() as u8
}
