//! How long a robot takes to track its command again after a sudden fault: the measure that
//! `ftcpg eval --sudden` reports and the playground shows.

use std::collections::VecDeque;

use ftcpg_env::VelocityCommand;
use ftcpg_sim::Sensors;

/// Planar velocity error below which a robot counts as recovered from a sudden fault, m/s.
pub const RECOVERY_ERROR: f32 = 0.15;
/// The error is averaged over this window first, so the gait's own sway does not count, s.
pub const RECOVERY_WINDOW: f32 = 0.5;

/// Fed once per policy step from the step after a fault: says when the mean planar velocity
/// error over the last [`RECOVERY_WINDOW`] first falls below [`RECOVERY_ERROR`].
#[derive(Clone, Debug)]
pub struct RecoveryClock {
    window: usize,
    recent: VecDeque<f32>,
    recovered_after: Option<f32>,
}

impl RecoveryClock {
    /// A clock for a controller that runs every `policy_dt` seconds.
    pub fn new(policy_dt: f32) -> Self {
        let window = ((RECOVERY_WINDOW / policy_dt).round() as usize).max(1);
        Self {
            window,
            recent: VecDeque::with_capacity(window + 1),
            recovered_after: None,
        }
    }

    /// One policy step, `since_fault` seconds after the fault (the step's start), with the
    /// command the controller had and what the robot did. Returns the recovery time once it
    /// is known: the middle of the first window that tracks again, measured from the fault.
    pub fn observe(
        &mut self,
        since_fault: f32,
        command: [f32; 3],
        measured: [f32; 3],
    ) -> Option<f32> {
        if self.recovered_after.is_none() {
            self.recent.push_back(libm::hypotf(
                command[0] - measured[0],
                command[1] - measured[1],
            ));
            if self.recent.len() > self.window {
                self.recent.pop_front();
            }
            let mean = self.recent.iter().sum::<f32>() / self.recent.len() as f32;
            if self.recent.len() == self.window && mean < RECOVERY_ERROR {
                self.recovered_after = Some((since_fault - 0.5 * RECOVERY_WINDOW).max(0.0));
            }
        }
        self.recovered_after
    }

    /// [`Self::observe`] from the command and the sensors' base velocity.
    pub fn observe_sensors(
        &mut self,
        since_fault: f32,
        command: VelocityCommand,
        sensors: &Sensors,
    ) -> Option<f32> {
        let measured = [
            sensors.base_linear_velocity[0],
            sensors.base_linear_velocity[1],
            sensors.base_angular_velocity[2],
        ];
        self.observe(since_fault, command.to_array(), measured)
    }

    /// The recovery time, once the robot tracks again.
    pub fn recovered_after(&self) -> Option<f32> {
        self.recovered_after
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovery_is_the_middle_of_the_first_window_that_tracks() {
        let mut clock = RecoveryClock::new(0.02);
        // 1 s off by 0.5 m/s, then on the command: the 25-step window's mean first drops below
        // 0.15 m/s at the 18th step on (t = 1.34 s), whose middle is 0.25 s earlier.
        let mut at = None;
        for k in 0..200 {
            let t = k as f32 * 0.02;
            let vx = if t < 1.0 { 0.0 } else { 0.5 };
            at = clock.observe(t, [0.5, 0.0, 0.0], [vx, 0.0, 0.3]);
            if at.is_some() {
                break;
            }
        }
        let at = at.expect("it tracks after 1 s");
        assert!((at - 1.09).abs() < 1e-4, "{at}");
        assert_eq!(
            clock.observe(9.0, [0.5, 0.0, 0.0], [0.0; 3]),
            Some(at),
            "kept once known"
        );
    }

    #[test]
    fn a_robot_that_never_tracks_never_recovers() {
        let mut clock = RecoveryClock::new(0.02);
        for k in 0..500 {
            assert_eq!(
                clock.observe(k as f32 * 0.02, [0.0, 0.4, 0.0], [0.0; 3]),
                None
            );
        }
        assert_eq!(clock.recovered_after(), None);
    }
}
