//! The panels around the 3D view: run controls, command and leg cells (the plots' panel is
//! `crate::plots`).

use eframe::egui::{self, Color32, RichText};
use ftcpg_robot::{JointHealth, JointId, JointKind, Leg};
use ftcpg_sim::TerrainKind;

use crate::models::FaultScope;
use crate::playground::{ControllerChoice, Playground};
use crate::server_client::ServerClient;
use crate::steer::MAX_COMMAND;
use crate::style::{color_of, health_label};

/// Which plot the right panel shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlotTab {
    #[default]
    Velocity,
    Cpg,
    Gait,
    LegState,
}

#[derive(Clone, Debug, Default)]
pub struct PanelState {
    pub tab: PlotTab,
    pub show_lab: bool,
    pub sudden: crate::sudden_panel::SuddenChoice,
    pub share: crate::share_panel::ShareState,
    /// The command the on-screen stick gives while a finger holds it.
    pub touch_stick: Option<ftcpg_env::VelocityCommand>,
    /// A touch was seen: the on-screen stick stays from then on.
    pub touch_seen: bool,
    /// On a narrow screen the side panels open on request only.
    pub show_controls: bool,
    pub show_plots: bool,
}

/// Below this width (points) the page is a phone's: the side panels open only when asked, and
/// the on-screen stick shows.
pub const NARROW_WIDTH: f32 = 700.0;

pub fn is_narrow(ctx: &egui::Context) -> bool {
    ctx.content_rect().width() < NARROW_WIDTH
}

/// What the left panel draws and changes, borrowed from the app for one frame.
#[derive(Debug)]
pub struct PanelInputs<'a> {
    pub playground: &'a mut Playground,
    pub state: &'a mut PanelState,
    pub server: &'a mut ServerClient,
    /// The page's address without its fragment, for shared links.
    pub page_base: &'a str,
}

/// The controller, terrain, speed, pause, step and reset; returns whether the terrain changed
/// (the view then rebuilds its ground).
pub fn top_bar(ui: &mut egui::Ui, p: &mut Playground, state: &mut PanelState) -> bool {
    let mut terrain_changed = false;
    egui::Panel::top("top").show(ui, |ui| {
        ui.horizontal_wrapped(|ui| {
            if is_narrow(ui.ctx()) {
                ui.toggle_value(&mut state.show_controls, "☰ controls");
                ui.toggle_value(&mut state.show_plots, "plots");
            } else {
                ui.heading("ftcpg playground");
            }
            ui.separator();
            let mut choice = p.choice();
            egui::ComboBox::from_label("controller")
                .selected_text(choice.label())
                .show_ui(ui, |ui| {
                    for c in [
                        ControllerChoice::FtCpg,
                        ControllerChoice::Healthy,
                        ControllerChoice::OpenLoop,
                    ] {
                        let enabled = match c {
                            ControllerChoice::FtCpg => p.models().has_ft_cpg(),
                            ControllerChoice::Healthy => p.models().healthy.is_some(),
                            ControllerChoice::OpenLoop => true,
                        };
                        ui.add_enabled_ui(enabled, |ui| {
                            ui.selectable_value(&mut choice, c, c.label())
                        });
                    }
                });
            if choice != p.choice()
                && let Err(e) = p.set_controller(choice)
            {
                p.message = Some(e);
            }
            let mut rough = matches!(p.terrain(), TerrainKind::Rough { .. });
            if ui.checkbox(&mut rough, "rough terrain (±4 cm)").changed() {
                p.set_terrain(if rough {
                    TerrainKind::Rough { amplitude: 0.04 }
                } else {
                    TerrainKind::Flat
                });
                terrain_changed = true;
            }
            ui.separator();
            ui.add(
                egui::Slider::new(&mut p.time_scale, 0.25..=4.0)
                    .logarithmic(true)
                    .text("× real time"),
            );
            if ui
                .button(if p.paused { "run (P)" } else { "pause (P)" })
                .clicked()
            {
                p.paused = !p.paused;
            }
            if ui
                .add_enabled(p.paused, egui::Button::new("step 20 ms"))
                .clicked()
            {
                p.single_step();
            }
            if ui.button("reset (R)").clicked() {
                p.reset();
                terrain_changed = true;
            }
            ui.label(format!("t = {:.2} s", p.sim().time()));
            if p.sim().sensors().fallen() {
                ui.label(RichText::new("fallen: press R").color(Color32::from_rgb(240, 90, 80)));
            }
        });
    });
    terrain_changed
}

fn command_bar(ui: &mut egui::Ui, label: &str, value: f32, max: f32, unit: &str) {
    ui.horizontal(|ui| {
        ui.label(format!("{label} {value:+.2} {unit}"));
        let frac = 0.5 + 0.5 * value / max;
        ui.add(egui::ProgressBar::new(frac.clamp(0.0, 1.0)).desired_width(110.0));
    });
}

pub fn left_panel(ui: &mut egui::Ui, inputs: PanelInputs<'_>) {
    let PanelInputs {
        playground: p,
        state,
        server,
        page_base,
    } = inputs;
    let narrow = is_narrow(ui.ctx());
    if narrow && !state.show_controls {
        return;
    }
    egui::Panel::left("left")
        .default_size(if narrow { 230.0 } else { 250.0 })
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.strong("Command");
                let c = p.command();
                command_bar(ui, "vx", c.vx, MAX_COMMAND[0], "m/s");
                command_bar(ui, "vy", c.vy, MAX_COMMAND[1], "m/s");
                command_bar(ui, "ωz", c.wz, MAX_COMMAND[2], "rad/s");
                ui.label("hold W/S forward/back, A/D left/right, Q/E turn; Space stop");
                if p.choice() == ControllerChoice::OpenLoop {
                    ui.label(RichText::new("the open-loop CPG ignores the command").italics());
                }
                ui.separator();
                ui.strong("Joints");
                ui.label("click a cell or a joint in the view: healthy → locked → power loss");
                egui::Grid::new("legs").spacing([4.0, 4.0]).show(ui, |ui| {
                    ui.label("");
                    for kind in JointKind::ALL {
                        ui.label(kind.name());
                    }
                    ui.end_row();
                    for leg in Leg::ALL {
                        ui.label(leg.code());
                        for kind in JointKind::ALL {
                            let id = JointId::new(leg, kind);
                            let h = p.sim().health().joint(id);
                            let cell = egui::Button::new(
                                RichText::new(health_label(h)).color(Color32::BLACK).small(),
                            )
                            .fill(color_of(h))
                            .min_size(egui::vec2(62.0, 22.0));
                            if ui.add(cell).on_hover_text(id.to_string()).clicked() {
                                p.cycle_joint(id);
                            }
                        }
                        ui.end_row();
                    }
                });
                ui.horizontal(|ui| {
                    if ui.button("random fault on one leg").clicked() {
                        p.random_leg_fault();
                    }
                    if ui.button("clear faults").clicked() {
                        p.clear_faults();
                    }
                });
                ui.horizontal(|ui| {
                    for h in [
                        JointHealth::Healthy,
                        JointHealth::Locked,
                        JointHealth::PowerLoss,
                    ] {
                        ui.colored_label(color_of(h), "●");
                        ui.label(health_label(h));
                    }
                });
                ui.separator();
                crate::sudden_panel::sudden_section(ui, p, &mut state.sudden);
                ui.separator();
                crate::physics_panel::physics_section(ui, p);
                ui.separator();
                crate::share_panel::share_section(ui, p, page_base, &mut state.share);
                if let (Some((estimate, probabilities)), Some(leg)) =
                    (p.leg_estimate(), p.guarded_leg())
                {
                    ui.separator();
                    if p.models().ft_cpg_scope() == Some(FaultScope::AnyLeg) {
                        ui.label(
                            "FT-CPG guards every leg (one π^f for any leg); shown: the leg ẑ names",
                        )
                        .on_hover_text(
                            "beyond the paper: its fault policy sees the whole robot's leg states",
                        );
                    } else if let Some(legs) = p.guardable_legs() {
                        ui.horizontal(|ui| {
                            ui.label("FT-CPG guards");
                            for l in legs {
                                let hint = if l == legs[0] {
                                    "the leg its models were trained for"
                                } else {
                                    "the same models through a left-right mirror"
                                };
                                if ui
                                    .selectable_label(l == leg, l.code())
                                    .on_hover_text(hint)
                                    .clicked()
                                    && let Err(e) = p.set_guarded_leg(l)
                                {
                                    p.message = Some(e);
                                }
                            }
                        });
                    }
                    let truth = p.sim().health().leg(leg);
                    crate::estimate_panel::estimate_section(
                        ui,
                        leg,
                        estimate,
                        probabilities,
                        truth,
                    );
                }
                ui.separator();
                ui.strong("Models");
                match &crate::models::healthy_summary(p.models()) {
                    Some(s) => ui.label(format!("healthy policy: {s}")),
                    None if p.models().healthy.is_some() => {
                        ui.label(format!("healthy policy: {}", p.models().names.healthy))
                    }
                    None => ui.label("healthy policy: none bundled"),
                };
                for problem in &p.models().problems {
                    ui.colored_label(Color32::from_rgb(240, 160, 60), problem);
                }
                if let Some(m) = &p.message {
                    ui.colored_label(Color32::from_rgb(240, 160, 60), m);
                }
                ui.separator();
                crate::server_panel::server_section(ui, server);
                ui.separator();
                ui.checkbox(&mut state.show_lab, "CPG lab (open-loop gaits)");
                if state.show_lab {
                    crate::lab::lab_panel(ui, p);
                }
            });
        });
}
