//! The 3D view: orbiting and zooming the camera, picking the joint under the pointer, and the
//! scene handed to the renderer.

use eframe::egui::{self, Sense};
use eframe::egui_wgpu;
use ftcpg_robot::JointId;
use glam::Vec3;

use super::PlaygroundApp;
use crate::camera::Ray;
use crate::pick::PickScene;
use crate::render::{Globals, SceneFrame};
use crate::scene;
use crate::style::health_label;

impl PlaygroundApp {
    pub fn hovered(&self) -> Option<JointId> {
        self.hovered
    }

    /// The joint a click at `pointer` (in points) lands on.
    pub fn pick(&self, pointer: egui::Pos2) -> Option<JointId> {
        self.pick_scene().pick(&self.ray_at(pointer))
    }

    /// This frame's link boxes and joints, to pick with many rays.
    pub fn pick_scene(&self) -> PickScene {
        PickScene::new(self.playground.sim(), self.playground.spec())
    }

    /// The camera ray through `pointer` (in points).
    pub fn ray_at(&self, pointer: egui::Pos2) -> Ray {
        let r = self.view_rect;
        let aspect = r.width() / r.height().max(1.0);
        let ndc_x = 2.0 * (pointer.x - r.left()) / r.width() - 1.0;
        let ndc_y = 1.0 - 2.0 * (pointer.y - r.top()) / r.height();
        self.camera.ray(ndc_x, ndc_y, aspect)
    }

    /// Where each joint is on the page, in points (CSS pixels on the web).
    pub fn joint_screen_positions(&self) -> Vec<Option<[f32; 2]>> {
        let r = self.view_rect;
        let aspect = r.width() / r.height().max(1.0);
        scene::joint_positions(self.playground.sim())
            .iter()
            .map(|p| {
                self.camera.project(*p, aspect).map(|[x, y]| {
                    [
                        r.left() + 0.5 * (x + 1.0) * r.width(),
                        r.top() + 0.5 * (1.0 - y) * r.height(),
                    ]
                })
            })
            .collect()
    }

    pub(super) fn view_3d(&mut self, ui: &mut egui::Ui) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        self.view_rect = rect;
        if response.dragged_by(egui::PointerButton::Primary)
            || response.dragged_by(egui::PointerButton::Secondary)
        {
            let d = response.drag_delta();
            self.camera.orbit(d.x, d.y);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta().y);
            if scroll != 0.0 {
                self.camera.zoom(scroll);
            }
        }
        self.hovered = response.hover_pos().and_then(|p| self.pick(p));
        if response.clicked()
            && let Some(id) = response.interact_pointer_pos().and_then(|p| self.pick(p))
        {
            self.playground.cycle_joint(id);
        }
        if let Some(id) = self.hovered {
            let health = self.playground.sim().health().joint(id);
            response
                .clone()
                .on_hover_text(format!("{id}: {} (click to change)", health_label(health)));
        }
        let ctx = ui.ctx().clone();
        self.panels.touch_seen |= ctx.input(|i| i.any_touches());
        self.narrow = crate::panels::is_narrow(&ctx);
        self.panels.touch_stick = (self.panels.touch_seen || self.narrow)
            .then(|| crate::touch_stick::touch_stick(&ctx, rect))
            .flatten();
        let sim = self.playground.sim();
        let trunk = Vec3::from_array(sim.sensors().base_position);
        let dt = ui.input(|i| i.stable_dt).min(0.1);
        self.camera.follow(trunk, dt);
        if !self.has_3d {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "no GPU adapter: the 3D view is off (the simulation still runs)",
                egui::FontId::proportional(16.0),
                ui.visuals().text_color(),
            );
            return;
        }
        sky(ui.painter(), rect);
        let aspect = rect.width() / rect.height().max(1.0);
        let shadow_plane = sim.terrain().height(trunk.x, trunk.y);
        let frame = SceneFrame {
            globals: Globals {
                view_proj: self.camera.view_projection(aspect),
                light_dir: Vec3::new(0.35, 0.25, -1.0).normalize(),
                shadow_plane,
                eye: self.camera.eye(),
            },
            instances: scene::robot_instances(sim, self.playground.spec(), self.hovered),
            ground: self.ground.clone(),
            timing: self.scene_timing.clone(),
        };
        ui.painter()
            .add(egui_wgpu::Callback::new_paint_callback(rect, frame));
    }
}

/// A vertical gradient behind the scene, ending in the fog colour at the horizon.
fn sky(painter: &egui::Painter, rect: egui::Rect) {
    let (top, horizon) = (
        egui::Color32::from_rgb(150, 184, 226),
        egui::Color32::from_rgb(238, 242, 246),
    );
    let mut mesh = egui::Mesh::default();
    for (pos, color) in [
        (rect.left_top(), top),
        (rect.right_top(), top),
        (rect.right_bottom(), horizon),
        (rect.left_bottom(), horizon),
    ] {
        mesh.colored_vertex(pos, color);
    }
    mesh.add_triangle(0, 1, 2);
    mesh.add_triangle(0, 2, 3);
    painter.add(egui::Shape::mesh(mesh));
}
