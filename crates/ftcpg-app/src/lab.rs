//! The CPG lab: couplings, amplitudes, frequency and foot-path settings of the open-loop CPG,
//! each with what it does in the equations; and the phase circle of the four oscillators.

use eframe::egui::{self, Color32, RichText};
use ftcpg_cpg::{Gait, foot_targets};
use ftcpg_robot::Leg;

use crate::playground::{ControllerChoice, Playground};
use crate::style::LEG_COLORS;

const GAITS: [Gait; 5] = [Gait::Trot, Gait::Pace, Gait::Bound, Gait::Walk, Gait::Pronk];

fn explained(ui: &mut egui::Ui, slider: egui::Slider<'_>, text: &str) -> bool {
    let changed = ui.add(slider).changed();
    ui.label(RichText::new(text).small().weak());
    changed
}

pub fn lab_panel(ui: &mut egui::Ui, p: &mut Playground) {
    if p.choice() != ControllerChoice::OpenLoop {
        if ui.button("drive with the open-loop CPG").clicked()
            && let Err(e) = p.set_controller(ControllerChoice::OpenLoop)
        {
            p.message = Some(e);
        }
        ui.label(
            RichText::new("the lab tunes the open-loop CPG; policies set μ and ω themselves")
                .small(),
        );
    }
    let mut lab = p.lab();
    let mut changed = false;
    let mut gait = lab.params.gait;
    egui::ComboBox::from_label("gait (phase biases φ_ij of eq. 3)")
        .selected_text(gait.name())
        .show_ui(ui, |ui| {
            for g in GAITS {
                ui.selectable_value(&mut gait, g, g.name());
            }
        });
    if gait != lab.params.gait {
        lab.set_gait(gait);
        changed = true;
    }
    changed |= explained(
        ui,
        egui::Slider::new(&mut lab.frequency, 0.0..=4.5).text("g(ω), Hz"),
        "eq. (3): dθ/dt = 2 pi g(ω) + coupling; steps per second",
    );
    changed |= explained(
        ui,
        egui::Slider::new(&mut lab.mu_x, 1.0..=2.0).text("g(μ_x)"),
        "eqs. (1), (7): 1.5 steps in place, 2 the longest step forward, 1 backwards",
    );
    changed |= explained(
        ui,
        egui::Slider::new(&mut lab.mu_y, 1.0..=2.0).text("g(μ_y)"),
        "eqs. (2), (8): above 1.5 steps left, below steps right",
    );
    changed |= explained(
        ui,
        egui::Slider::new(&mut lab.coupling, 0.0..=5.0).text("w_ij"),
        "eq. (3): how hard the oscillators pull each other to the gait's phase biases",
    );
    let params = &mut lab.params;
    changed |= explained(
        ui,
        egui::Slider::new(&mut params.step_length, 0.0..=0.25).text("d, m"),
        "eqs. (7)-(8): the longest step",
    );
    changed |= explained(
        ui,
        egui::Slider::new(&mut params.body_height, 0.18..=0.32).text("h, m"),
        "eq. (9): foot depth under the hip in stance",
    );
    changed |= explained(
        ui,
        egui::Slider::new(&mut params.swing_height, 0.0..=0.12).text("g_c, m"),
        "eq. (9): how high a foot lifts in swing",
    );
    changed |= explained(
        ui,
        egui::Slider::new(&mut params.stance_depth, 0.0..=0.04).text("g_p, m"),
        "eq. (9): how deep a foot presses in stance",
    );
    if changed && let Err(e) = p.set_lab(lab) {
        p.message = Some(e);
    }
    if ui.button("defaults").clicked()
        && let Err(e) = p.set_lab(Default::default())
    {
        p.message = Some(e);
    }
}

/// The four oscillators on a circle (angle θ, radius r_x), and each foot's target path.
pub fn phase_circle(ui: &mut egui::Ui, p: &Playground) {
    let (params, osc) = p.controller().cpg();
    ui.label("oscillators on the phase circle (angle θ, radius r_x) and foot targets (x, z)");
    ui.horizontal(|ui| {
        let (rect, _) = ui.allocate_exact_size(egui::vec2(150.0, 150.0), egui::Sense::hover());
        let painter = ui.painter_at(rect);
        let c = rect.center();
        let radius = 0.42 * rect.width();
        painter.circle_stroke(c, radius, (1.0, Color32::GRAY));
        let colors = LEG_COLORS;
        for l in 0..4 {
            let r = radius * (osc.r_x[l] / params.mu_range[1]).clamp(0.0, 1.2);
            let (s, co) = osc.theta[l].sin_cos();
            let p = c + egui::vec2(co * r, -s * r);
            painter.line_segment([c, p], (1.0, colors[l]));
            painter.circle_filled(p, 5.0, colors[l]);
            painter.text(
                p + egui::vec2(6.0, -6.0),
                egui::Align2::LEFT_BOTTOM,
                Leg::ALL[l].code(),
                egui::FontId::monospace(10.0),
                colors[l],
            );
        }
        let (rect, _) = ui.allocate_exact_size(egui::vec2(180.0, 150.0), egui::Sense::hover());
        let painter = ui.painter_at(rect);
        let feet = foot_targets(params, osc);
        let scale = rect.width() / 0.5;
        let to_screen = |x: f32, z: f32| {
            rect.center() + egui::vec2(x * scale, -(z + params.body_height) * scale)
        };
        painter.line_segment(
            [
                to_screen(-0.25, -params.body_height),
                to_screen(0.25, -params.body_height),
            ],
            (1.0, Color32::DARK_GRAY),
        );
        // One cycle of the path at the current amplitude, then where each foot is now.
        for l in 0..4 {
            let mut o = *osc;
            let path: Vec<egui::Pos2> = (0..=48)
                .map(|k| {
                    o.theta[l] = k as f32 / 48.0 * core::f32::consts::TAU;
                    let f = foot_targets(params, &o)[l];
                    to_screen(f[0], f[2])
                })
                .collect();
            painter.add(egui::Shape::line(path, (1.0, LEG_COLORS[l])));
            painter.circle_filled(to_screen(feet[l][0], feet[l][2]), 4.0, LEG_COLORS[l]);
        }
    });
}
