use ftcpg_cpg::{CpgParams, Modulation, OpenLoopGait};
use ftcpg_robot::{JointHealth, JointId, RobotSpec};
use ftcpg_sim::{SimConfig, Simulation, TerrainKind};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let iters: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(1);
    let mux: f32 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1.8);
    let freq: f32 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(2.0);
    let k: f32 = args.get(4).map(|s| s.parse().unwrap()).unwrap_or(2e4);
    let spec = RobotSpec::go1();
    let config = SimConfig {
        solver_iterations: iters,
        lock_stiffness: k,
        terrain: TerrainKind::Flat,
        ..Default::default()
    };
    let mut sim = Simulation::new(spec.clone(), config, 1).unwrap();
    // stand 1 s
    let stand = spec.standing_pose;
    for _ in 0..200 {
        sim.step(&stand);
    }
    println!(
        "stand height {:.4} feet {:?}",
        sim.sensors().base_height,
        sim.sensors().foot_forces
    );
    // compare FK with sim foot positions
    let s = sim.sensors();
    println!("q {:?}", s.q);
    let fp = sim.foot_positions();
    for (l, leg) in ftcpg_robot::Leg::ALL.iter().enumerate() {
        let hip = spec.hip_position(*leg);
        let g = spec.leg_geometry(*leg);
        let fk = g.forward([s.q[3 * l], s.q[3 * l + 1], s.q[3 * l + 2]]);
        println!(
            "{leg}: sim {:?} fk {:?}",
            [
                fp[l][0] - s.base_position[0] - hip[0],
                fp[l][1] - s.base_position[1] - hip[1],
                fp[l][2] - s.base_position[2] - hip[2]
            ],
            fk
        );
    }
    let env = |k: &str, d: f32| {
        std::env::var(k)
            .ok()
            .map(|v| v.parse().unwrap())
            .unwrap_or(d)
    };
    let params = CpgParams {
        body_height: env("H", 0.30),
        swing_height: env("GC", 0.08),
        stance_depth: env("GP", 0.01),
        step_length: env("D", 0.15),
        ..Default::default()
    };
    let mut gait = OpenLoopGait::new(params, Modulation::uniform(mux, 1.5, freq), &spec).unwrap();
    let t0 = std::time::Instant::now();
    let x0 = sim.sensors().base_position[0];
    let lock = JointId::from_index(2).unwrap();
    let mut max_dev: f32 = 0.0;
    let mut min_h = 1.0f32;
    for step in 0..2000 {
        let t = gait.step(0.005);
        if step == 400 && k > 0.0 {
            sim.set_joint_health(lock, JointHealth::Locked);
        }
        sim.step(&t);
        if step > 400 {
            max_dev = max_dev.max((sim.sensors().q[2] - sim.lock_angle(lock)).abs());
        }
        min_h = min_h.min(sim.sensors().base_height);
    }
    let el = t0.elapsed().as_secs_f64();
    let s = sim.sensors();
    println!(
        "iters {iters}: dist {:.3} m in 10 s, min h {:.3}, trunk contact {}, lock dev {:.5} rad, {:.1} us/step, pos {:?}",
        s.base_position[0] - x0,
        min_h,
        s.trunk_contact,
        max_dev,
        el / 2000.0 * 1e6,
        s.base_position
    );
}
