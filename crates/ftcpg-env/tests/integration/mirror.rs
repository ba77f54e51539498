//! The sagittal mirror agrees with the physics: a robot driven with mirrored joint targets
//! reads the mirrored sensors; and mirrored oscillators place mirrored feet.

use ftcpg_cpg::{CpgParams, Oscillators, foot_targets, joint_targets};
use ftcpg_env::VelocityCommand;
use ftcpg_env::mirror::{mirror_command, mirror_joints, mirror_oscillators, mirror_sensors};
use ftcpg_rand::SplitMix64;
use ftcpg_robot::{Leg, RobotSpec};
use ftcpg_sim::reference::reference_trot;
use ftcpg_sim::{SimConfig, Simulation};

fn close(a: &[f32], b: &[f32], tol: f32, what: &str) {
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol, "{what}[{i}]: {x} against {y}");
    }
}

#[test]
fn every_mirror_is_its_own_inverse() {
    let spec = RobotSpec::go1();
    let mut sim = Simulation::new(spec, SimConfig::default(), 2).unwrap();
    for step in 0..50 {
        sim.step(&reference_trot(step as f32 * 0.005));
    }
    let s = *sim.sensors();
    assert_eq!(mirror_sensors(&mirror_sensors(&s)), s);
    assert_ne!(mirror_sensors(&s), s);
    let c = VelocityCommand::new(0.1, 0.2, 0.3);
    assert_eq!(mirror_command(mirror_command(c)), c);
    assert_eq!(mirror_command(c), VelocityCommand::new(0.1, -0.2, -0.3));
    let q: [f32; 12] = core::array::from_fn(|i| i as f32);
    assert_eq!(mirror_joints(&q)[..6], [-3.0, 4.0, 5.0, -0.0, 1.0, 2.0]);
    assert_eq!(mirror_joints(&mirror_joints(&q)), q);
}

/// Σ|a − b| against Σ|b| over a run, per component.
#[derive(Default)]
struct Budget {
    error: Vec<f32>,
    size: Vec<f32>,
}

impl Budget {
    fn add(&mut self, a: &[f32], b: &[f32]) {
        self.error.resize(a.len(), 0.0);
        self.size.resize(a.len(), 0.0);
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            self.error[i] += (x - y).abs();
            self.size[i] += y.abs();
        }
    }

    fn check(&self, share: f32, what: &str) {
        for (i, (e, s)) in self.error.iter().zip(&self.size).enumerate() {
            assert!(*e <= share * s, "{what}[{i}]: {e} of {s}");
        }
    }
}

#[test]
fn a_robot_driven_with_mirrored_targets_reads_the_mirrored_sensors() {
    let spec = RobotSpec::go1();
    let mut a = Simulation::new(spec.clone(), SimConfig::default(), 1).unwrap();
    let mut b = Simulation::new(spec, SimConfig::default(), 1).unwrap();
    // Contacts land a step apart now and then, which shows as spikes in the rates: those are
    // compared over the whole run, component by component.
    let (mut angular, mut linear, mut joint_rates) =
        (Budget::default(), Budget::default(), Budget::default());
    let mut contact_mismatches = 0;
    for step in 0..300 {
        // A trot with an asymmetric sideways lean, so that every mirrored quantity moves.
        let mut q = reference_trot(step as f32 * 0.005);
        q[0] += 0.15;
        q[6] += 0.1;
        a.step(&q);
        b.step(&mirror_joints(&q));
        let (seen, sb) = (mirror_sensors(a.sensors()), *b.sensors());
        let at = format!("step {step}");
        close(&seen.q, &sb.q, 5e-3, &at);
        close(&seen.projected_gravity, &sb.projected_gravity, 5e-3, &at);
        close(&seen.base_orientation, &sb.base_orientation, 5e-3, &at);
        close(&seen.base_position, &sb.base_position, 5e-3, &at);
        angular.add(&seen.base_angular_velocity, &sb.base_angular_velocity);
        linear.add(&seen.base_linear_velocity, &sb.base_linear_velocity);
        joint_rates.add(&seen.qd, &sb.qd);
        contact_mismatches += usize::from(seen.foot_contacts != sb.foot_contacts);
    }
    angular.check(0.05, "angular velocity");
    linear.check(0.05, "linear velocity");
    joint_rates.check(0.1, "joint velocities");
    assert!(contact_mismatches < 15, "{contact_mismatches} of 300 steps");
    // Every angular component and the sideways drift moved, so a wrong sign would show.
    assert!(angular.size.iter().all(|s| *s > 3.0), "{:?}", angular.size);
    assert!(
        a.sensors().base_position[1].abs() > 0.005,
        "{:?}",
        a.sensors().base_position
    );
}

#[test]
fn mirrored_oscillators_place_mirrored_feet() {
    let params = CpgParams::default();
    let spec = RobotSpec::go1();
    let legs = Leg::ALL.map(|l| spec.leg_geometry(l));
    let mut rng = SplitMix64::new(9);
    let [lo, hi] = params.mu_range;
    let mut osc = Oscillators::at_gait(&params);
    for i in 0..4 {
        osc.r_x[i] = rng.range(lo, hi);
        osc.r_y[i] = rng.range(lo, hi);
        osc.r_y_dot[i] = rng.range(-1.0, 1.0);
        osc.theta[i] = rng.range(0.0, core::f32::consts::TAU);
    }
    let mirrored = mirror_oscillators(&osc, &params);
    let feet = foot_targets(&params, &osc);
    let mirrored_feet = foot_targets(&params, &mirrored);
    for l in Leg::ALL {
        let [x, y, z] = feet[l.index()];
        close(
            &mirrored_feet[l.mirror().index()],
            &[x, -y, z],
            1e-5,
            "foot",
        );
        assert_eq!(
            mirrored.r_y_dot[l.mirror().index()],
            -osc.r_y_dot[l.index()]
        );
    }
    let q = joint_targets(&feet, &legs, None);
    let mirrored_q = joint_targets(&mirrored_feet, &legs, None);
    close(&mirror_joints(&q), &mirrored_q, 1e-4, "joint targets");
}
