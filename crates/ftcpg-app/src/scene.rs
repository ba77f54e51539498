//! What to draw, as plain data: shaded primitives posed from the simulation, joint markers
//! coloured by health (the paper's Fig. 1), and the terrain mesh.

use ftcpg_robot::{Geometry, JointHealth, JointId, NUM_JOINTS, RobotSpec, Shape};
use ftcpg_sim::{Simulation, TerrainKind};
use glam::{EulerRot, Quat, Vec3};

/// Radius of the clickable joint markers, m.
pub const MARKER_RADIUS: f32 = 0.03;

/// Which unit mesh an instance scales: a cube of side 1, a sphere of radius 1, a cylinder of
/// radius 1 and length 1 along z.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mesh {
    Cube,
    Sphere,
    Cylinder,
}

/// One posed primitive: world = translation + rotation · (scale ∘ local).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    pub mesh: Mesh,
    pub translation: Vec3,
    pub rotation: Quat,
    pub scale: Vec3,
    pub color: [f32; 4],
}

impl Instance {
    /// The layout the shader reads: translation, scale, rotation (x y z w), colour.
    pub fn to_gpu(&self) -> [f32; 14] {
        let (t, s, r, c) = (self.translation, self.scale, self.rotation, self.color);
        [
            t.x, t.y, t.z, s.x, s.y, s.z, r.x, r.y, r.z, r.w, c[0], c[1], c[2], c[3],
        ]
    }
}

pub fn health_color(h: JointHealth) -> [f32; 4] {
    match h {
        JointHealth::Healthy => [0.18, 0.78, 0.32, 1.0],
        JointHealth::Locked => [0.90, 0.20, 0.18, 1.0],
        JointHealth::PowerLoss => [0.20, 0.42, 0.95, 1.0],
    }
}

fn pose_of(translation: [f32; 3], rotation: [f32; 4]) -> (Vec3, Quat) {
    (
        Vec3::from_array(translation),
        Quat::from_xyzw(rotation[0], rotation[1], rotation[2], rotation[3]).normalize(),
    )
}

fn shape_instance(g: &Geometry, link: (Vec3, Quat), color: [f32; 4]) -> Instance {
    // URDF rpy is extrinsic x, y, z = intrinsic z, y, x.
    let local = Quat::from_euler(EulerRot::ZYX, g.rpy[2], g.rpy[1], g.rpy[0]);
    let (mesh, scale) = match g.shape {
        Shape::Box { size } => (Mesh::Cube, Vec3::from_array(size)),
        Shape::Sphere { radius } => (Mesh::Sphere, Vec3::splat(radius)),
        Shape::Cylinder { radius, length } => (Mesh::Cylinder, Vec3::new(radius, radius, length)),
    };
    Instance {
        mesh,
        translation: link.0 + link.1 * Vec3::from_array(g.origin),
        rotation: link.1 * local,
        scale,
        color,
    }
}

/// World positions of the 12 joints (their child links' frame origins), in joint order.
pub fn joint_positions(sim: &Simulation) -> [Vec3; NUM_JOINTS] {
    let poses = sim.link_poses();
    core::array::from_fn(|i| Vec3::from_array(poses[1 + i].translation))
}

/// The links as primitives, each with its link's index (0 the trunk, 1 + i the child link of
/// joint i).
pub fn link_instances(sim: &Simulation, spec: &RobotSpec) -> Vec<(usize, Instance)> {
    let poses = sim.link_poses();
    let mut out = Vec::with_capacity(16);
    let trunk = pose_of(poses[0].translation, poses[0].rotation);
    if let Some(g) = spec.trunk.visual.or(spec.trunk.collision) {
        out.push((0, shape_instance(&g, trunk, [0.30, 0.32, 0.36, 1.0])));
    }
    // A lighter head plate so the front is obvious.
    let head = Instance {
        mesh: Mesh::Cube,
        translation: trunk.0 + trunk.1 * Vec3::new(0.19, 0.0, 0.0),
        rotation: trunk.1,
        scale: Vec3::new(0.01, 0.09, 0.10),
        color: [0.85, 0.85, 0.80, 1.0],
    };
    out.push((0, head));
    let link_colors = [
        [0.42, 0.44, 0.48, 1.0],
        [0.24, 0.25, 0.28, 1.0],
        [0.55, 0.57, 0.60, 1.0],
    ];
    for (l, leg) in spec.legs.iter().enumerate() {
        for k in 0..3 {
            let link = 1 + 3 * l + k;
            let p = &poses[link];
            if let Some(g) = leg.links[k].visual.or(leg.links[k].collision) {
                let pose = pose_of(p.translation, p.rotation);
                out.push((link, shape_instance(&g, pose, link_colors[k])));
            }
        }
    }
    out
}

/// The robot as primitives, and the joint markers (last, in joint order).
pub fn robot_instances(
    sim: &Simulation,
    spec: &RobotSpec,
    highlight: Option<JointId>,
) -> Vec<Instance> {
    let mut out: Vec<Instance> = link_instances(sim, spec)
        .into_iter()
        .map(|(_, instance)| instance)
        .collect();
    let contacts = sim.sensors().foot_contacts;
    for (l, foot) in sim.foot_positions().iter().enumerate() {
        out.push(Instance {
            mesh: Mesh::Sphere,
            translation: Vec3::from_array(*foot),
            rotation: Quat::IDENTITY,
            scale: Vec3::splat(0.022),
            color: if contacts[l] {
                [0.98, 0.70, 0.15, 1.0]
            } else {
                [0.15, 0.15, 0.17, 1.0]
            },
        });
    }
    let health = sim.health();
    for (i, p) in joint_positions(sim).iter().enumerate() {
        let id = JointId::from_index(i).expect("index below 12");
        let grow = if highlight == Some(id) { 1.35 } else { 1.0 };
        out.push(Instance {
            mesh: Mesh::Sphere,
            translation: *p,
            rotation: Quat::IDENTITY,
            scale: Vec3::splat(MARKER_RADIUS * grow),
            color: health_color(health.joint(id)),
        });
    }
    out
}

/// The ground as a triangle mesh: (positions, normals, indices). Flat ground is one big quad;
/// rough terrain is sampled on its 10 cm grid around the origin.
pub fn terrain_mesh(sim: &Simulation) -> (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<u32>) {
    let terrain = sim.terrain();
    let (half, cells) = match terrain.kind() {
        TerrainKind::Flat => (60.0f32, 1usize),
        TerrainKind::Rough { .. } => (14.9f32, 298usize),
    };
    let n = cells + 1;
    let step = 2.0 * half / cells as f32;
    let h = |x: f32, y: f32| match terrain.kind() {
        TerrainKind::Flat => 0.0,
        TerrainKind::Rough { .. } => terrain.height(x, y),
    };
    let mut positions = Vec::with_capacity(n * n);
    let mut normals = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (-half + i as f32 * step, -half + j as f32 * step);
            positions.push([x, y, h(x, y)]);
            let e = 0.05;
            let dx = (h(x + e, y) - h(x - e, y)) / (2.0 * e);
            let dy = (h(x, y + e) - h(x, y - e)) / (2.0 * e);
            normals.push(Vec3::new(-dx, -dy, 1.0).normalize().to_array());
        }
    }
    let mut indices = Vec::with_capacity(cells * cells * 6);
    for j in 0..cells {
        for i in 0..cells {
            let a = (j * n + i) as u32;
            let (b, c, d) = (a + 1, a + n as u32, a + n as u32 + 1);
            indices.extend_from_slice(&[a, b, d, a, d, c]);
        }
    }
    (positions, normals, indices)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftcpg_sim::SimConfig;

    #[test]
    fn markers_sit_on_the_joints_and_show_health() {
        let spec = RobotSpec::go1();
        let mut sim = Simulation::new(spec.clone(), SimConfig::default(), 0).unwrap();
        let calf = "FL_calf".parse::<JointId>().unwrap();
        sim.set_joint_health(calf, JointHealth::Locked);
        let instances = robot_instances(&sim, &spec, None);
        let markers = &instances[instances.len() - NUM_JOINTS..];
        let joints = joint_positions(&sim);
        for (m, p) in markers.iter().zip(joints) {
            assert!((m.translation - p).length() < 1e-6);
        }
        assert_eq!(
            markers[calf.index()].color,
            health_color(JointHealth::Locked)
        );
        // Hips sit beside the trunk, calves below the thighs.
        assert!(joints[calf.index()].z < joints[calf.index() - 1].z);
    }
}
