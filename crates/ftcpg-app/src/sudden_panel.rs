//! The "sudden fault" section: choose a leg and its joints' states, arm them to strike at the
//! leg's next touchdown, and read how long the robot took to track its command again.

use eframe::egui::{self, Color32, RichText};
use ftcpg_robot::{JointHealth, JointKind, Leg, LegState};

use crate::playground::{Playground, SuddenPhase};
use crate::style::{color_of, health_label};

/// What the section will arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuddenChoice {
    pub leg: Leg,
    pub state: LegState,
}

impl Default for SuddenChoice {
    fn default() -> Self {
        // The calf losing power alone: the state that fell most when struck mid-stride.
        Self {
            leg: Leg::FrontLeft,
            state: LegState([
                JointHealth::Healthy,
                JointHealth::Healthy,
                JointHealth::PowerLoss,
            ]),
        }
    }
}

pub fn sudden_section(ui: &mut egui::Ui, p: &mut Playground, choice: &mut SuddenChoice) {
    ui.strong("Sudden fault");
    ui.label("breaks these joints when the leg's foot next touches down, then times the recovery");
    ui.horizontal(|ui| {
        for leg in Leg::ALL {
            if ui.selectable_label(choice.leg == leg, leg.code()).clicked() {
                choice.leg = leg;
            }
        }
    });
    ui.horizontal(|ui| {
        for (j, kind) in JointKind::ALL.into_iter().enumerate() {
            let h = choice.state.0[j];
            let cell = egui::Button::new(
                RichText::new(format!("{} {}", kind.name(), health_label(h)))
                    .color(Color32::BLACK)
                    .small(),
            )
            .fill(color_of(h));
            if ui
                .add(cell)
                .on_hover_text("click: healthy → locked → power loss")
                .clicked()
            {
                choice.state.0[j] = h.cycled();
            }
        }
    });
    let armed = matches!(
        p.sudden_fault().map(|s| s.phase),
        Some(SuddenPhase::Armed { .. })
    );
    let strike = egui::Button::new("strike at next touchdown");
    if ui
        .add_enabled(!choice.state.is_healthy() && !armed, strike)
        .on_disabled_hover_text("choose at least one faulty joint; one fault is armed at a time")
        .clicked()
    {
        p.arm_sudden_fault(choice.leg, choice.state);
    }
    if let Some(sudden) = p.sudden_fault() {
        let line = sudden.describe(p.sim().time());
        match sudden.phase {
            SuddenPhase::Fell { .. } => ui.colored_label(Color32::from_rgb(220, 80, 60), line),
            _ => ui.label(line),
        };
    }
}
