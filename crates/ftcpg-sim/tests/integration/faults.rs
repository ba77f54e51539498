//! Fault behaviour: locked joints hold, unpowered joints get no torque, restoring restores PD.

use crate::common;

use common::{DT, sim, stand, trot};
use ftcpg_robot::{JointHealth, JointId, RobotHealth};
use ftcpg_sim::TerrainKind;

#[test]
fn a_locked_joint_holds_its_angle_through_five_seconds_of_trotting() {
    for joint in JointId::all() {
        let mut sim = sim(TerrainKind::Flat, 0);
        let mut gait = trot();
        for _ in 0..200 {
            sim.step(&gait.step(DT));
        }
        sim.set_joint_health(joint, JointHealth::Locked);
        let lock = sim.lock_angle(joint);
        assert_eq!(lock, sim.sensors().q[joint.index()]);
        let mut worst: f32 = 0.0;
        for _ in 0..1000 {
            sim.step(&gait.step(DT));
            worst = worst.max((sim.sensors().q[joint.index()] - lock).abs());
            assert_eq!(sim.sensors().torque[joint.index()], 0.0);
        }
        eprintln!("{joint}: worst lock drift {:.3} mrad", worst * 1e3);
        assert!(
            worst < 3e-3,
            "{joint} drifted {worst} rad from its lock angle"
        );
    }
}

#[test]
fn a_power_lost_joint_gets_no_torque_and_restoring_brings_pd_back() {
    let mut sim = sim(TerrainKind::Flat, 0);
    stand(&mut sim, 200);
    let calf = "FL_calf".parse::<JointId>().unwrap();
    let thigh = "FL_thigh".parse::<JointId>().unwrap();
    let (i, target) = (calf.index(), sim.spec().standing_pose[calf.index()]);
    // Standing loads the calf: PD is working against gravity.
    assert!(sim.sensors().torque[i].abs() > 1.0);
    sim.set_joint_health(calf, JointHealth::PowerLoss);
    sim.set_joint_health(thigh, JointHealth::PowerLoss);
    stand(&mut sim, 200);
    assert_eq!(sim.sensors().torque[i], 0.0);
    assert_eq!(sim.sensors().torque[thigh.index()], 0.0);
    let sagged = (sim.sensors().q[i] - target).abs();
    assert!(
        sagged > 0.1,
        "an unpowered knee under load should fold, moved {sagged}"
    );
    sim.set_joint_health(calf, JointHealth::Healthy);
    sim.set_joint_health(thigh, JointHealth::Healthy);
    stand(&mut sim, 400);
    assert!(sim.sensors().torque[i] != 0.0);
    let error = (sim.sensors().q[i] - target).abs();
    assert!(
        error < 0.2,
        "PD should pull the calf back to its target, error {error}"
    );
}

#[test]
fn unlocking_releases_the_joint() {
    let calf = "HR_calf".parse::<JointId>().unwrap();
    let mut locked = sim(TerrainKind::Flat, 0);
    let mut never_locked = sim(TerrainKind::Flat, 0);
    locked.set_joint_health(calf, JointHealth::Locked);
    locked.set_joint_health(calf, JointHealth::Healthy);
    let mut targets = locked.spec().standing_pose;
    targets[calf.index()] = -1.2;
    for _ in 0..300 {
        locked.step(&targets);
        never_locked.step(&targets);
    }
    // Locking and unlocking before any step leaves no trace: same trajectory bit for bit.
    assert_eq!(locked.digest(), never_locked.digest());
    let q = locked.sensors().q[calf.index()];
    assert!(
        q > -1.45,
        "the unlocked calf should move towards its target, q = {q}"
    );
}

#[test]
fn every_joint_losing_power_at_once_is_survivable() {
    let mut sim = sim(TerrainKind::PAPER_ROUGH, 3);
    let mut gait = trot();
    for _ in 0..300 {
        sim.step(&gait.step(DT));
    }
    sim.set_health(RobotHealth([JointHealth::PowerLoss; 12]));
    for _ in 0..1000 {
        sim.step(&gait.step(DT));
        let s = sim.sensors();
        assert!(s.is_finite());
        assert!(s.torque.iter().all(|t| *t == 0.0));
    }
    let s = sim.sensors();
    assert!(
        s.base_height > 0.03 && s.base_height < 0.15,
        "collapsed trunk at {}",
        s.base_height
    );
    assert!(s.trunk_contact && s.fallen());
}
