//! The "push and physics" section: push the trunk (or the arrow keys), and change friction,
//! added trunk mass and motor strength within the ranges training randomised them over.

use eframe::egui::{self, RichText};
use ftcpg_env::Randomization;
use ftcpg_scenario::{PUSH_FORCE, PUSH_STEPS, PushDirection};
use ftcpg_sim::LivePhysics;

use crate::playground::Playground;

pub fn physics_section(ui: &mut egui::Ui, p: &mut Playground) {
    ui.strong("Push and physics");
    let impulse = PUSH_FORCE * PUSH_STEPS as f32 * p.sim().config().dt;
    ui.horizontal(|ui| {
        ui.label("push (arrow keys)");
        for (label, direction) in [
            ("←", PushDirection::Left),
            ("↑", PushDirection::Forward),
            ("↓", PushDirection::Back),
            ("→", PushDirection::Right),
        ] {
            if ui
                .button(label)
                .on_hover_text(format!(
                    "{impulse:.0} N·s on the trunk ({PUSH_FORCE:.0} N for {:.1} s), relative to \
                     its heading",
                    PUSH_STEPS as f32 * p.sim().config().dt
                ))
                .clicked()
            {
                p.push(direction);
            }
        }
    });
    let r = Randomization::default();
    let mut physics = p.physics();
    let range = |[lo, hi]: [f32; 2]| lo..=hi;
    ui.add(egui::Slider::new(&mut physics.friction, range(r.friction)).text("friction"));
    ui.add(
        egui::Slider::new(&mut physics.added_trunk_mass, range(r.added_trunk_mass))
            .text("added trunk mass, kg"),
    );
    ui.add(
        egui::Slider::new(&mut physics.motor_strength, range(r.motor_strength))
            .text("motor strength (× Kp, Kd)"),
    );
    if ui.button("nominal").clicked() {
        physics = LivePhysics::default();
    }
    p.set_physics(physics);
    ui.label(
        RichText::new("the ranges training drew each episode from; kept across resets").small(),
    );
}
