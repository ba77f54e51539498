//! The right panel: live plots of velocity tracking, the CPG's amplitudes and phases, the gait
//! diagram and the leg-state matrix Z.

use eframe::egui::{self, Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints};
use ftcpg_robot::{JointId, JointKind, Leg, LegState};

use crate::panels::{PanelState, PlotTab, is_narrow};
use crate::playground::Playground;
use crate::style::LEG_COLORS;

pub fn right_panel(ui: &mut egui::Ui, p: &Playground, state: &mut PanelState) {
    if is_narrow(ui.ctx()) && !state.show_plots {
        return;
    }
    egui::Panel::right("right")
        .default_size(380.0)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                let tab = &mut state.tab;
                ui.selectable_value(tab, PlotTab::Velocity, "velocity");
                ui.selectable_value(tab, PlotTab::Cpg, "CPG");
                ui.selectable_value(tab, PlotTab::Gait, "gait");
                ui.selectable_value(tab, PlotTab::LegState, "leg state");
            });
            ui.separator();
            match state.tab {
                PlotTab::Velocity => velocity_plots(p, ui),
                PlotTab::Cpg => cpg_plots(p, ui),
                PlotTab::Gait => gait_diagram(p, ui),
                PlotTab::LegState => leg_state(p, ui),
            }
        });
}

/// One line's points, at most `max_points` of them ([`crate::history::History::thinned`]).
fn series(
    p: &Playground,
    max_points: usize,
    f: impl Fn(&crate::history::Sample) -> f32,
) -> PlotPoints<'static> {
    p.history
        .thinned(max_points)
        .map(|s| [s.time, f(s) as f64])
        .collect()
}

/// About one point per physical pixel of a plot as wide as `ui`.
fn points_for(ui: &egui::Ui) -> usize {
    (ui.available_width() * ui.ctx().pixels_per_point()) as usize
}

const COMMAND_COLOR: Color32 = Color32::LIGHT_GRAY;
const MEASURED_COLOR: Color32 = Color32::from_rgb(90, 170, 250);

/// "v_x (m/s): command vs measured" with each word in its line's colour: the plots' legend
/// in their caption. A legend widget per plot cost the page 0.2–0.4 ms of every frame
/// (`cargo xtask profile-web`); a caption of fixed text is laid out once and cached.
fn velocity_caption(ui: &mut egui::Ui, name: &str, unit: &str) {
    let font = egui::TextStyle::Body.resolve(ui.style());
    let text = ui.visuals().text_color();
    let mut job = egui::text::LayoutJob::default();
    for (part, color) in [
        (format!("{name} ({unit}): "), text),
        ("command".to_owned(), COMMAND_COLOR),
        (" vs ".to_owned(), text),
        ("measured".to_owned(), MEASURED_COLOR),
    ] {
        job.append(&part, 0.0, egui::TextFormat::simple(font.clone(), color));
    }
    ui.label(job);
}

fn velocity_plots(p: &Playground, ui: &mut egui::Ui) {
    let h = ((ui.available_height() - 40.0) / 3.0).max(80.0);
    let n = points_for(ui);
    for (axis, name, unit) in [(0, "v_x", "m/s"), (1, "v_y", "m/s"), (2, "ω_z", "rad/s")] {
        velocity_caption(ui, name, unit);
        Plot::new(format!("vel{axis}"))
            .height(h)
            .include_y(-1.0)
            .include_y(1.0)
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .show(ui, |plot| {
                plot.line(
                    Line::new("command", series(p, n, |s| s.command[axis])).color(COMMAND_COLOR),
                );
                plot.line(
                    Line::new("measured", series(p, n, |s| s.measured[axis])).color(MEASURED_COLOR),
                );
            });
    }
}

fn cpg_plots(p: &Playground, ui: &mut egui::Ui) {
    let n = points_for(ui);
    ui.label("amplitude r_x per leg (eq. 1)");
    Plot::new("amp")
        .height(140.0)
        .legend(Legend::default())
        .include_y(1.0)
        .include_y(2.0)
        .show(ui, |plot| {
            for (l, leg) in Leg::ALL.into_iter().enumerate() {
                plot.line(
                    Line::new(leg.code(), series(p, n, |s| s.amplitude_x[l])).color(LEG_COLORS[l]),
                );
            }
        });
    ui.label("phase θ per leg (eq. 3), wrapped to [0, 2 pi)");
    Plot::new("phase")
        .height(140.0)
        .include_y(0.0)
        .include_y(6.3)
        .show(ui, |plot| {
            for (l, leg) in Leg::ALL.into_iter().enumerate() {
                plot.line(Line::new(leg.code(), series(p, n, |s| s.phase[l])).color(LEG_COLORS[l]));
            }
        });
    crate::lab::phase_circle(ui, p);
}

fn gait_diagram(p: &Playground, ui: &mut egui::Ui) {
    ui.label("foot contacts (> 10 N) over the last 10 s, as in the paper's Fig. 6");
    let (rect, _) = ui.allocate_exact_size(
        egui::vec2(ui.available_width(), 150.0),
        egui::Sense::hover(),
    );
    let painter = ui.painter_at(rect);
    let history = &p.history;
    let now = history.last().map_or(0.0, |s| s.time);
    let t0 = now - crate::history::HISTORY_SECONDS;
    let row_h = rect.height() / 4.0;
    let x_of = |t: f64| {
        rect.left()
            + 40.0
            + ((t - t0) / crate::history::HISTORY_SECONDS) as f32 * (rect.width() - 40.0)
    };
    for (l, leg) in Leg::ALL.into_iter().enumerate() {
        let y = rect.top() + l as f32 * row_h;
        painter.text(
            egui::pos2(rect.left() + 4.0, y + row_h * 0.5),
            egui::Align2::LEFT_CENTER,
            leg.code(),
            egui::FontId::monospace(12.0),
            ui.visuals().text_color(),
        );
        for [a, b] in history.stance_intervals(l) {
            let r = egui::Rect::from_min_max(
                egui::pos2(x_of(a.max(t0)), y + 3.0),
                egui::pos2(x_of(b), y + row_h - 3.0),
            );
            painter.rect_filled(r, 1.0, LEG_COLORS[l]);
        }
    }
}

fn leg_state(p: &Playground, ui: &mut egui::Ui) {
    ui.label("leg state matrix Z (rows: hip, thigh, calf; columns: healthy, locked, power loss)");
    let health = p.sim().health();
    for leg in Leg::ALL {
        let state = LegState(JointKind::ALL.map(|k| health.joint(JointId::new(leg, k))));
        ui.horizontal(|ui| {
            ui.monospace(format!("{} z = {}", leg.code(), state));
            let z = state.matrix();
            let (rect, _) = ui.allocate_exact_size(egui::vec2(66.0, 66.0), egui::Sense::hover());
            let cell = rect.width() / 3.0;
            for (r, row) in z.iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    let min = rect.min + egui::vec2(c as f32 * cell, r as f32 * cell);
                    let shade = (40.0 + 200.0 * v) as u8;
                    ui.painter().rect_filled(
                        egui::Rect::from_min_size(min, egui::vec2(cell - 2.0, cell - 2.0)),
                        2.0,
                        Color32::from_gray(shade),
                    );
                }
            }
        });
    }
    ui.label(
        RichText::new(
            "Under FT-CPG, the discriminator's Ẑ for the leg it guards is beside its Z in the left panel.",
        )
        .italics(),
    );
}
