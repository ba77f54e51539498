//! How far the keys, the gamepad and the on-screen stick steer: the command ranges of
//! training (Section III.C.1), so the user asks for nothing the policies never met.

/// The largest |v_x| (m/s), |v_y| (m/s) and |ω_z| (rad/s) the inputs ask for.
pub const MAX_COMMAND: [f32; 3] = [0.5, 0.4, 0.8];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limits_are_the_training_ranges() {
        let r = ftcpg_env::CommandRanges::default();
        assert_eq!(MAX_COMMAND, [r.vx, r.vy, r.wz]);
    }
}
