//! The last seconds of what happened, at the controller rate, for the live plots.

use std::collections::VecDeque;

use ftcpg_control::Controller;
use ftcpg_env::VelocityCommand;
use ftcpg_sim::Simulation;

/// Seconds of history kept.
pub const HISTORY_SECONDS: f64 = 10.0;

/// One controller-rate sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    pub time: f64,
    /// Commanded v_x, v_y, ω_z.
    pub command: [f32; 3],
    /// Measured v_x, v_y (trunk frame) and ω_z.
    pub measured: [f32; 3],
    /// Oscillator amplitudes r_x per leg.
    pub amplitude_x: [f32; 4],
    /// Oscillator phases θ per leg, wrapped to [0, 2π).
    pub phase: [f32; 4],
    pub contacts: [bool; 4],
}

#[derive(Clone, Debug, Default)]
pub struct History {
    samples: VecDeque<Sample>,
}

impl History {
    pub fn record(
        &mut self,
        sim: &Simulation,
        command: VelocityCommand,
        controller: &dyn Controller,
    ) {
        let s = sim.sensors();
        let (_, osc) = controller.cpg();
        let tau = core::f32::consts::TAU;
        self.samples.push_back(Sample {
            time: s.time,
            command: command.to_array(),
            measured: [
                s.base_linear_velocity[0],
                s.base_linear_velocity[1],
                s.base_angular_velocity[2],
            ],
            amplitude_x: osc.r_x,
            phase: osc.theta.map(|t| t.rem_euclid(tau)),
            contacts: s.foot_contacts,
        });
        while self
            .samples
            .front()
            .is_some_and(|f| s.time - f.time > HISTORY_SECONDS)
        {
            self.samples.pop_front();
        }
    }

    pub fn samples(&self) -> &VecDeque<Sample> {
        &self.samples
    }

    pub fn last(&self) -> Option<&Sample> {
        self.samples.back()
    }

    /// Stance intervals per leg, [start, end) in seconds, for the gait diagram.
    pub fn stance_intervals(&self, leg: usize) -> Vec<[f64; 2]> {
        let mut out = Vec::new();
        let mut start = None;
        for s in &self.samples {
            match (s.contacts[leg], start) {
                (true, None) => start = Some(s.time),
                (false, Some(t0)) => {
                    out.push([t0, s.time]);
                    start = None;
                }
                _ => {}
            }
        }
        if let (Some(t0), Some(last)) = (start, self.samples.back()) {
            out.push([t0, last.time]);
        }
        out
    }
}
