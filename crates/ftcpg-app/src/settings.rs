//! What a tick costs, as the hook and the bench report it; the user's choices (controller,
//! CPG lab) are `ftcpg_scenario`'s, since a scenario records them.

pub use ftcpg_scenario::{ControllerChoice, LabSettings};

/// What simulation and controller cost, measured with ticks run back to back.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TickCost {
    pub controller: &'static str,
    pub ticks: u32,
    /// Wall-clock microseconds per 5 ms physics tick, the controller's share included.
    pub us_per_tick: f64,
    /// Simulated seconds per wall-clock second at that cost.
    pub real_time_factor: f64,
}
