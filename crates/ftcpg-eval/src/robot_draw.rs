//! What each robot of an evaluation draws — its terrain, a command sign per segment, its
//! physics under `--randomize`, the gait phase of its sudden fault — from one stream keyed by
//! (seed, robot), so that two seeds share no robot; and which seeds choices may use.

use std::ops::RangeInclusive;

use ftcpg_env::Randomization;
use ftcpg_rand::SplitMix64;
use ftcpg_robot::RobotSpec;
use ftcpg_sim::{LivePhysics, SimConfig};

/// The seeds that any choice — a snapshot, a pair of models, a recipe — may be scored on.
pub const VALIDATION_SEEDS: RangeInclusive<u64> = 0..=99;
/// The seed of the reported tables; no choice is made on it.
pub const TEST_SEED: u64 = 2027;

/// The version of the protocol's draws that a report carries. 2: every robot's terrain,
/// command signs, physics and onset phase come from its (seed, robot) stream. 1 (reports
/// without the field): robot r walked terrain `seed + r` with the sign of r's parity on all
/// three segments, so neighbouring seeds shared all but one terrain.
pub const PROTOCOL_VERSION: u32 = 2;

/// Which declared set a seed belongs to, as reports name it.
pub fn seed_set(seed: u64) -> &'static str {
    if VALIDATION_SEEDS.contains(&seed) {
        "validation"
    } else if seed == TEST_SEED {
        "test"
    } else {
        "other"
    }
}

/// One robot's draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotDraw {
    /// The simulation's seed: its terrain.
    pub terrain_seed: u64,
    /// The command's sign in each of the three segments (v_x, v_y, ω_z), ±1.
    pub signs: [f32; 3],
    /// Friction, added trunk mass and motor strength, drawn from the training's ranges; the
    /// robot uses them only when the evaluation randomises.
    pub physics: LivePhysics,
    /// Uniform in [0, 1): where within the spread of its onset a sudden fault strikes.
    pub onset_phase: f32,
}

impl RobotDraw {
    /// Robot `robot`'s draws in an evaluation with `seed`. The draws' order is fixed, so that
    /// whether an evaluation randomises changes no robot's terrain, signs or onset.
    pub fn new(seed: u64, robot: usize) -> Self {
        let mut rng = SplitMix64::new(stream_key(seed, robot));
        let terrain_seed = rng.next_u64();
        let signs = core::array::from_fn(|_| if rng.below(2) == 0 { 1.0 } else { -1.0 });
        let physics = Randomization::default().draw(&mut rng);
        let onset_phase = rng.next_f32();
        Self {
            terrain_seed,
            signs,
            physics,
            onset_phase,
        }
    }

    /// The robot and its simulation config: nominal, or with this robot's physics, applied as
    /// training applies its draws at an episode's reset.
    pub fn robot(&self, mut config: SimConfig, randomize: bool) -> (RobotSpec, SimConfig) {
        let mut spec = RobotSpec::go1();
        if randomize {
            self.physics.apply(&mut spec, &mut config);
        }
        (spec, config)
    }
}

/// A key per (seed, robot): the seed is mixed before the robot index enters, so that seed k's
/// robot r + 1 is not seed k + 1's robot r.
fn stream_key(seed: u64, robot: usize) -> u64 {
    let seed_mix = SplitMix64::new(seed).next_u64();
    SplitMix64::new(seed_mix ^ robot as u64).next_u64()
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;

    use super::*;

    #[test]
    fn two_seeds_share_no_terrain() {
        // Every validation seed and the test seed, 400 robots each (the most any run uses).
        let seeds = VALIDATION_SEEDS.chain([TEST_SEED]);
        let mut terrains = HashSet::new();
        let mut n = 0;
        for seed in seeds {
            for robot in 0..400 {
                terrains.insert(RobotDraw::new(seed, robot).terrain_seed);
                n += 1;
            }
        }
        assert_eq!(terrains.len(), n, "two robots walk the same terrain");
        // The protocol-1 overlap: seed 1's robot r was seed 0's robot r + 1.
        assert_ne!(RobotDraw::new(1, 0), RobotDraw::new(0, 1));
    }

    #[test]
    fn signs_are_drawn_per_segment_and_physics_within_the_training_ranges() {
        let draws: Vec<RobotDraw> = (0..400).map(|r| RobotDraw::new(TEST_SEED, r)).collect();
        for segment in 0..3 {
            let plus = draws.iter().filter(|d| d.signs[segment] > 0.0).count();
            assert!(
                (150..250).contains(&plus),
                "segment {segment}: {plus} of 400 +"
            );
        }
        // Not one sign for all three segments: some robot changes sign between segments.
        assert!(draws.iter().any(|d| d.signs[0] != d.signs[1]));
        assert!(draws.iter().any(|d| d.signs[1] != d.signs[2]));
        let ranges = Randomization::default();
        let within = |[lo, hi]: [f32; 2], v: f32| (lo..=hi).contains(&v);
        for d in &draws {
            assert!(within(ranges.friction, d.physics.friction));
            assert!(within(ranges.added_trunk_mass, d.physics.added_trunk_mass));
            assert!(within(ranges.motor_strength, d.physics.motor_strength));
            assert!((0.0..1.0).contains(&d.onset_phase));
        }
    }

    #[test]
    fn a_nominal_robot_keeps_the_config_and_a_randomised_one_takes_its_draws() {
        let draw = RobotDraw::new(3, 5);
        let config = SimConfig::default();
        let (spec, nominal) = draw.robot(config, false);
        assert_eq!((spec, nominal), (RobotSpec::go1(), config));
        let (spec, randomised) = draw.robot(config, true);
        let p = draw.physics;
        assert_eq!(
            spec.trunk.mass,
            RobotSpec::go1().trunk.mass + p.added_trunk_mass
        );
        assert_eq!(randomised.friction, p.friction);
        assert_eq!(randomised.kp, config.kp * p.motor_strength);
        assert_eq!(randomised.kd, config.kd * p.motor_strength);
    }

    #[test]
    fn seeds_are_declared_validation_or_test() {
        assert_eq!(seed_set(0), "validation");
        assert_eq!(seed_set(99), "validation");
        assert_eq!(seed_set(TEST_SEED), "test");
        assert_eq!(seed_set(1000), "other");
    }
}
