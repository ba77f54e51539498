//! The on-screen stick for touch screens: drag the knob for v_x / v_y, hold ⟲ or ⟳ to turn.
//! It gives a command only while a finger (or the mouse) holds it.

use eframe::egui::{self, Color32, Sense, Stroke};
use ftcpg_env::VelocityCommand;

use crate::steer::MAX_COMMAND;

/// The stick's radius, points.
const RADIUS: f32 = 48.0;

/// Draws the stick over the bottom-left corner of `view`; the command while it is held.
pub fn touch_stick(ctx: &egui::Context, view: egui::Rect) -> Option<VelocityCommand> {
    let corner = egui::pos2(view.left() + 16.0, view.bottom() - 2.0 * RADIUS - 56.0);
    egui::Area::new(egui::Id::unique("touch-stick"))
        .fixed_pos(corner)
        .show(ctx, |ui| {
            let (rect, response) =
                ui.allocate_exact_size(egui::vec2(2.0 * RADIUS, 2.0 * RADIUS), Sense::drag());
            let center = rect.center();
            let held = response.is_pointer_button_down_on();
            let offset = held
                .then(|| response.interact_pointer_pos())
                .flatten()
                .map(|p| {
                    let d = p - center;
                    d * (RADIUS / d.length().max(RADIUS))
                })
                .unwrap_or(egui::Vec2::ZERO);
            let painter = ui.painter();
            painter.circle(
                center,
                RADIUS,
                Color32::from_black_alpha(60),
                Stroke::new(1.5, Color32::from_white_alpha(90)),
            );
            painter.circle_filled(
                center + offset,
                RADIUS * 0.4,
                Color32::from_white_alpha(150),
            );
            let turn = ui
                .horizontal(|ui| {
                    let left = ui.button("  ⟲  ").is_pointer_button_down_on();
                    let right = ui.button("  ⟳  ").is_pointer_button_down_on();
                    f32::from(u8::from(left)) - f32::from(u8::from(right))
                })
                .inner;
            (held || turn != 0.0).then(|| {
                VelocityCommand::new(
                    -offset.y / RADIUS * MAX_COMMAND[0],
                    -offset.x / RADIUS * MAX_COMMAND[1],
                    turn * MAX_COMMAND[2],
                )
            })
        })
        .inner
}
