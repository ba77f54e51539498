//! Sensors and kinematics agree with the robot description; standing is physical.

use crate::common;

use common::{DT, sim, stand, trot};
use ftcpg_robot::Leg;
use ftcpg_sim::TerrainKind;

#[test]
fn standing_reads_level_supported_and_at_rest() {
    let mut sim = sim(TerrainKind::Flat, 0);
    // Kp 30 leaves a slow, lightly damped pitch rocking after the drop: wait it out.
    stand(&mut sim, 1000);
    let s = sim.sensors();
    let g = s.projected_gravity;
    assert!(
        g[0].abs() < 0.05 && g[1].abs() < 0.05 && (g[2] + 1.0).abs() < 0.01,
        "{g:?}"
    );
    assert!(s.foot_contacts.iter().all(|c| *c), "{:?}", s.foot_forces);
    let weight = sim.spec().total_mass() * 9.81;
    let support: f32 = s.foot_forces.iter().sum();
    assert!(
        (support - weight).abs() < 0.05 * weight,
        "feet carry {support} N of {weight} N"
    );
    assert!(s.base_linear_velocity.iter().all(|v| v.abs() < 0.01));
    assert!(
        s.base_height > 0.27 && s.base_height < 0.32,
        "{}",
        s.base_height
    );
    assert!(!s.trunk_contact && !s.fallen());
}

#[test]
fn simulated_feet_sit_where_forward_kinematics_puts_them() {
    let mut sim = sim(TerrainKind::Flat, 0);
    stand(&mut sim, 100);
    let s = *sim.sensors();
    let [x, y, z, w] = s.base_orientation;
    // Rotate world offsets into the trunk frame with the conjugate quaternion.
    let to_trunk = |v: [f32; 3]| {
        let (qx, qy, qz) = (-x, -y, -z);
        let t = [
            2.0 * (qy * v[2] - qz * v[1]),
            2.0 * (qz * v[0] - qx * v[2]),
            2.0 * (qx * v[1] - qy * v[0]),
        ];
        [
            v[0] + w * t[0] + (qy * t[2] - qz * t[1]),
            v[1] + w * t[1] + (qz * t[0] - qx * t[2]),
            v[2] + w * t[2] + (qx * t[1] - qy * t[0]),
        ]
    };
    for (l, leg) in Leg::ALL.iter().enumerate() {
        let foot = sim.foot_positions()[l];
        let local = to_trunk([0, 1, 2].map(|k| foot[k] - s.base_position[k]));
        let hip = sim.spec().hip_position(*leg);
        let fk =
            sim.spec()
                .leg_geometry(*leg)
                .forward([s.q[3 * l], s.q[3 * l + 1], s.q[3 * l + 2]]);
        for k in 0..3 {
            assert!(
                (local[k] - hip[k] - fk[k]).abs() < 1e-3,
                "{leg} axis {k}: sim {local:?} fk {fk:?}"
            );
        }
    }
}

#[test]
fn a_trotting_robot_hands_the_solver_about_one_contact_per_touching_ball_on_rough_ground() {
    // Regression for the contact cost: parry made one manifold per heightfield triangle within
    // reach of a foot, 15.3 solver points per step over this trot against 4.6 on flat ground.
    // One contact per ball (`contacts.rs`) brings rough ground to flat ground's count.
    let mean_contacts = |terrain| {
        let mut sim = sim(terrain, 3);
        let mut gait = trot();
        let mut total = 0;
        for _ in 0..200 {
            sim.step(&gait.step(DT));
        }
        for _ in 0..1800 {
            sim.step(&gait.step(DT));
            total += sim.num_contacts();
        }
        total as f64 / 1800.0
    };
    let (flat, rough) = (
        mean_contacts(TerrainKind::Flat),
        mean_contacts(TerrainKind::PAPER_ROUGH),
    );
    eprintln!("solver contact points per step: flat {flat:.2}, rough {rough:.2}");
    assert!(flat <= 6.0, "flat ground: {flat:.2} points per step");
    assert!(
        rough <= 1.25 * flat,
        "rough ground: {rough:.2} points per step, flat {flat:.2}"
    );
}

/// A push is an impulse on the trunk: 60 N for 0.1 s on a 13 kg robot standing on its feet
/// moves it about 0.46 m/s at first (friction at the feet takes some), and it comes to rest.
#[test]
fn a_push_moves_the_trunk_by_its_impulse_and_the_robot_stands_again() {
    let mut sim = sim(TerrainKind::Flat, 0);
    stand(&mut sim, 600);
    let before = sim.sensors().base_position;
    sim.push([0.0, 60.0, 0.0], 20);
    stand(&mut sim, 20);
    let vy = sim.sensors().base_linear_velocity[1];
    let expected = 60.0 * 20.0 * DT / sim.spec().total_mass();
    assert!(
        vy > 0.3 * expected && vy < 1.1 * expected,
        "vy {vy} for {expected}"
    );
    stand(&mut sim, 1200);
    let s = sim.sensors();
    assert!(
        s.base_position[1] - before[1] > 0.01,
        "{:?}",
        s.base_position
    );
    assert!(
        s.base_linear_velocity.iter().all(|v| v.abs() < 0.05),
        "{:?}",
        s.base_linear_velocity
    );
    assert!(!s.fallen());
}

/// Friction, trunk mass and motor strength change mid-run: a heavier trunk presses the feet
/// harder, weaker motors let it sag, and a reset keeps what was set.
#[test]
fn live_physics_changes_the_load_and_the_gains() {
    let mut sim = sim(TerrainKind::Flat, 0);
    stand(&mut sim, 1000);
    let (support, height) = (
        sim.sensors().foot_forces.iter().sum::<f32>(),
        sim.sensors().base_height,
    );
    let heavier = ftcpg_sim::LivePhysics {
        friction: 1.1,
        added_trunk_mass: 1.5,
        motor_strength: 0.9,
    };
    sim.set_physics(heavier);
    assert_eq!(sim.physics(), heavier);
    assert!((sim.config().kp - 27.0).abs() < 1e-4 && (sim.config().friction - 1.1).abs() < 1e-6);
    stand(&mut sim, 1000);
    let s = sim.sensors();
    let added: f32 = s.foot_forces.iter().sum::<f32>() - support;
    assert!(
        (added - 1.5 * 9.81).abs() < 0.1 * 1.5 * 9.81,
        "feet carry {added} N more"
    );
    assert!(
        s.base_height < height - 0.002,
        "{} from {height}",
        s.base_height
    );
    sim.reset(0);
    assert_eq!(sim.physics(), heavier);
    stand(&mut sim, 1000);
    let again: f32 = sim.sensors().foot_forces.iter().sum::<f32>() - support;
    assert!(
        (again - added).abs() < 0.5,
        "{again} after a reset, {added} before"
    );
}
