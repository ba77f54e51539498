//! A gamepad in the standard mapping: left stick v_x / v_y, right stick ω_z, A stops, Y resets,
//! Start pauses — the same inputs as the keys, and like them an input only when they change.

use ftcpg_env::VelocityCommand;

use crate::steer::MAX_COMMAND;

/// Stick travel below this is rest: worn sticks do not sit at zero.
const DEAD_ZONE: f32 = 0.15;
/// The standard mapping's buttons.
const BUTTON_A: usize = 0;
const BUTTON_Y: usize = 3;
const BUTTON_START: usize = 9;

/// What the pad reads this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pad {
    /// Left x, left y, right x, right y; down and right are positive.
    pub axes: [f32; 4],
    pub stop: bool,
    pub reset: bool,
    pub pause: bool,
}

impl Pad {
    pub fn new(axes: &[f32], buttons: &[bool]) -> Self {
        let axis = |i: usize| {
            axes.get(i)
                .copied()
                .filter(|a| a.is_finite())
                .unwrap_or(0.0)
        };
        let button = |i: usize| buttons.get(i).copied().unwrap_or(false);
        Self {
            axes: [axis(0), axis(1), axis(2), axis(3)],
            stop: button(BUTTON_A),
            reset: button(BUTTON_Y),
            pause: button(BUTTON_START),
        }
    }

    /// The command the sticks ask for: up is forward, left is left, right stick left turns left.
    pub fn command(&self) -> VelocityCommand {
        let shaped = |a: f32| {
            if a.abs() < DEAD_ZONE {
                0.0
            } else {
                (a.signum() * (a.abs() - DEAD_ZONE) / (1.0 - DEAD_ZONE)).clamp(-1.0, 1.0)
            }
        };
        VelocityCommand::new(
            -shaped(self.axes[1]) * MAX_COMMAND[0],
            -shaped(self.axes[0]) * MAX_COMMAND[1],
            -shaped(self.axes[2]) * MAX_COMMAND[2],
        )
    }
}

/// Buttons that went down since the last frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Presses {
    pub stop: bool,
    pub reset: bool,
    pub pause: bool,
}

impl Presses {
    pub fn between(before: &Pad, now: &Pad) -> Self {
        Self {
            stop: now.stop && !before.stop,
            reset: now.reset && !before.reset,
            pause: now.pause && !before.pause,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sticks_command_within_the_training_ranges_and_rest_in_the_dead_zone() {
        let rest = Pad::new(&[0.1, -0.12, 0.05, 0.0], &[]);
        assert_eq!(rest.command(), VelocityCommand::default());
        let full = Pad::new(&[-1.0, -1.0, 1.0, 0.0], &[]);
        assert_eq!(full.command(), VelocityCommand::new(0.5, 0.4, -0.8));
        let junk = Pad::new(&[f32::NAN, 7.0], &[true]);
        assert_eq!(junk.command().vx, -0.5);
        assert_eq!(junk.command().vy, 0.0);
        assert!(junk.stop && !junk.reset);
    }

    #[test]
    fn a_button_counts_once_when_it_goes_down() {
        let up = Pad::default();
        let down = Pad::new(&[], &[true, false, false, true]);
        assert_eq!(
            Presses::between(&up, &down),
            Presses {
                stop: true,
                reset: true,
                pause: false
            }
        );
        assert_eq!(Presses::between(&down, &down), Presses::default());
    }
}
