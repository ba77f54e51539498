//! Property test: random fault schedules over all 3^12 joint-state combinations never give NaN,
//! runaway velocities or a robot inside the ground.

use crate::common;

use common::{DT, sim, trot};
use ftcpg_robot::{JointHealth, JointId};
use ftcpg_sim::{FaultEvent, FaultSchedule, FaultTarget, TerrainKind};
use proptest::prelude::*;

fn event() -> impl Strategy<Value = FaultEvent> {
    (0usize..12, 0usize..3, 0.0f64..1.5).prop_map(|(j, h, time)| FaultEvent {
        target: FaultTarget::Joint(
            JointId::from_index(j).unwrap(),
            JointHealth::from_label(h).unwrap(),
        ),
        time,
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn random_fault_schedules_stay_physical(events in proptest::collection::vec(event(), 1..24), seed in 0u64..1000, rough: bool) {
        let terrain = if rough { TerrainKind::PAPER_ROUGH } else { TerrainKind::Flat };
        let mut sim = sim(terrain, seed);
        let mut gait = trot();
        let mut schedule = FaultSchedule::new(events);
        for _ in 0..400 {
            schedule.apply_due(&mut sim);
            sim.step(&gait.step(DT));
            let s = *sim.sensors();
            prop_assert!(s.is_finite(), "non-finite state at {} s", s.time);
            prop_assert!(s.qd.iter().all(|v| v.abs() < 100.0), "joint velocity ran away: {:?}", s.qd);
            let v = s.base_linear_velocity.iter().map(|v| v * v).sum::<f32>().sqrt();
            prop_assert!(v < 5.0, "trunk speed ran away: {v}");
            prop_assert!(s.base_height > 0.03, "trunk sank to {}", s.base_height);
            for foot in sim.foot_positions() {
                let ground = sim.terrain().height(foot[0], foot[1]);
                prop_assert!(foot[2] - ground > 0.0, "foot centre {foot:?} under the ground at {ground}");
            }
            for (i, h) in sim.health().0.iter().enumerate() {
                if *h != JointHealth::Healthy {
                    prop_assert_eq!(s.torque[i], 0.0);
                }
            }
        }
    }
}
