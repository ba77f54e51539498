use ftcpg_cpg::{CpgParams, Modulation, OpenLoopGait};
use ftcpg_robot::RobotSpec;
use ftcpg_sim::{SimConfig, Simulation, TerrainKind};

fn main() {
    let spec = RobotSpec::go1();
    let rough = std::env::args().nth(1).is_some();
    for h in [0.26f32, 0.28, 0.30] {
        for gc in [0.05f32, 0.08] {
            for d in [0.10f32, 0.15] {
                for f in [1.0f32, 1.5, 2.0, 2.5] {
                    for mux in [1.7f32, 1.85, 2.0] {
                        let terrain = if rough {
                            TerrainKind::PAPER_ROUGH
                        } else {
                            TerrainKind::Flat
                        };
                        let mut sim = Simulation::new(
                            spec.clone(),
                            SimConfig {
                                terrain,
                                ..Default::default()
                            },
                            1,
                        )
                        .unwrap();
                        let params = CpgParams {
                            body_height: h,
                            swing_height: gc,
                            step_length: d,
                            ..Default::default()
                        };
                        let mut gait =
                            OpenLoopGait::new(params, Modulation::uniform(mux, 1.5, f), &spec)
                                .unwrap();
                        let mut min_h = 1.0f32;
                        let mut fell = false;
                        for _ in 0..2000 {
                            let t = gait.step(0.005);
                            sim.step(&t);
                            let s = sim.sensors();
                            min_h = min_h.min(s.base_height);
                            fell |= s.trunk_contact || s.projected_gravity[2] > -0.7;
                        }
                        let s = sim.sensors();
                        println!(
                            "h {h} gc {gc} d {d} f {f} mux {mux}: x {:.2} y {:.2} yaw {:.2} minh {:.3} fell {fell}",
                            s.base_position[0],
                            s.base_position[1],
                            s.yaw(),
                            min_h
                        );
                    }
                }
            }
        }
    }
}
