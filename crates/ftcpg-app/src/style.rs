//! How the playground shows things: a colour per leg and per joint health, and a joint's
//! health in words.

use eframe::egui::Color32;
use ftcpg_robot::JointHealth;

use crate::scene::health_color;

/// FL, FR, HL, HR in plots and on the phase circle.
pub const LEG_COLORS: [Color32; 4] = [
    Color32::from_rgb(240, 110, 90),
    Color32::from_rgb(90, 180, 240),
    Color32::from_rgb(120, 210, 120),
    Color32::from_rgb(230, 190, 80),
];

/// A joint health's colour (the 3D view's markers', as egui draws it).
pub fn color_of(h: JointHealth) -> Color32 {
    let [r, g, b, _] = health_color(h);
    Color32::from_rgb((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8)
}

/// A joint's health in the UI's words ("power loss"); the test hook and scenario files use
/// [`JointHealth::name`] ("power"), which is what `setJointHealth` takes.
pub fn health_label(h: JointHealth) -> &'static str {
    match h {
        JointHealth::Healthy => "healthy",
        JointHealth::Locked => "locked",
        JointHealth::PowerLoss => "power loss",
    }
}
