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
    /// How many samples have left the front: the first kept one's index since the start.
    dropped: u64,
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
            self.dropped += 1;
        }
    }

    pub fn samples(&self) -> &VecDeque<Sample> {
        &self.samples
    }

    /// At most about `max_points` of the samples, evenly spaced, and always the last: a plot
    /// a few hundred pixels wide looks the same, and its lines cost a fraction of the
    /// vertices to tessellate and upload. Which samples are kept depends on their index since
    /// the start, not on the window, so the lines do not shimmer as the window scrolls.
    pub fn thinned(&self, max_points: usize) -> impl Iterator<Item = &Sample> {
        let stride = self.samples.len().div_ceil(max_points.max(1)).max(1) as u64;
        let last = self.samples.len().saturating_sub(1);
        let dropped = self.dropped;
        self.samples
            .iter()
            .enumerate()
            .filter(move |(i, _)| (dropped + *i as u64).is_multiple_of(stride) || *i == last)
            .map(|(_, s)| s)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn with_times(n: usize, dropped: u64) -> History {
        let samples = (0..n)
            .map(|i| Sample {
                time: (dropped + i as u64) as f64 * 0.02,
                ..Sample::default()
            })
            .collect();
        History { samples, dropped }
    }

    #[test]
    fn thinning_keeps_the_same_samples_as_the_window_scrolls_and_always_the_last() {
        let times = |h: &History, max| h.thinned(max).map(|s| s.time).collect::<Vec<_>>();
        let a = with_times(500, 0);
        let kept = times(&a, 250);
        assert_eq!(kept.len(), 251, "every second one, and the last");
        assert_eq!(kept.last(), Some(&(499.0 * 0.02)));
        // One sample later the window starts one further on: the same ones are kept.
        let b = with_times(500, 1);
        let later = times(&b, 250);
        assert!(later.iter().all(|t| kept.contains(t) || *t == 500.0 * 0.02));
        assert_eq!(
            times(&with_times(100, 7), 250).len(),
            100,
            "few samples: all"
        );
        assert_eq!(times(&with_times(0, 0), 250).len(), 0);
    }
}
