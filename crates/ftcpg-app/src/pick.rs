//! Which joint a click lands on: the nearest marker the ray meets that no link hides.

use ftcpg_robot::{JointId, NUM_JOINTS, RobotSpec};
use ftcpg_sim::Simulation;
use glam::{Quat, Vec3};

use crate::camera::Ray;
use crate::scene::{self, Instance, MARKER_RADIUS, Mesh};

/// Markers are easier to hit than they look.
const PICK_RADIUS: f32 = MARKER_RADIUS * 1.4;
/// A link surface met this close to a joint is the joint's own housing, not something in front.
const HOUSING: f32 = 2.0 * MARKER_RADIUS;

/// Distance along the ray to a box (centre, orientation, half extents), if it hits.
fn hit_box(ray: &Ray, centre: Vec3, rotation: Quat, half: Vec3) -> Option<f32> {
    let inv = rotation.inverse();
    let origin = inv * (ray.origin - centre);
    let direction = inv * ray.direction;
    let (mut near, mut far) = (f32::NEG_INFINITY, f32::INFINITY);
    for k in 0..3 {
        let (o, d, h) = (origin[k], direction[k], half[k]);
        if d.abs() < 1e-9 {
            if o.abs() > h {
                return None;
            }
            continue;
        }
        let (a, b) = ((-h - o) / d, (h - o) / d);
        near = near.max(a.min(b));
        far = far.min(a.max(b));
    }
    (near <= far && far > 0.0).then_some(near.max(0.0))
}

/// Half extents of the box around a link primitive.
fn bounds(instance: &Instance) -> Vec3 {
    match instance.mesh {
        Mesh::Cube => 0.5 * instance.scale,
        Mesh::Sphere => instance.scale,
        Mesh::Cylinder => Vec3::new(instance.scale.x, instance.scale.y, 0.5 * instance.scale.z),
    }
}

/// The link boxes and joint centres of one frame: built once, then asked for many rays (the
/// test hook checks all 12 joints every frame).
#[derive(Debug)]
pub struct PickScene {
    links: Vec<(usize, Instance)>,
    joints: [Vec3; NUM_JOINTS],
}

impl PickScene {
    pub fn new(sim: &Simulation, spec: &RobotSpec) -> Self {
        Self {
            links: scene::link_instances(sim, spec),
            joints: scene::joint_positions(sim),
        }
    }

    /// The joint whose marker the ray meets first, unless a link surface lies in front of it
    /// (a far-side hip behind the trunk, say). A joint's own child link, which houses it,
    /// never hides it.
    pub fn pick(&self, ray: &Ray) -> Option<JointId> {
        let occluded = |joint: usize, t_joint: f32| {
            self.links
                .iter()
                .filter(|(link, _)| *link != 1 + joint)
                .any(|(_, shape)| {
                    hit_box(ray, shape.translation, shape.rotation, bounds(shape)).is_some_and(
                        |t| {
                            let entry = ray.origin + t * ray.direction;
                            t < t_joint && (entry - self.joints[joint]).length() > HOUSING
                        },
                    )
                })
        };
        (0..NUM_JOINTS)
            .filter_map(|i| ray.hit_sphere(self.joints[i], PICK_RADIUS).map(|t| (t, i)))
            .filter(|&(t, i)| !occluded(i, t))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .and_then(|(_, i)| JointId::from_index(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::OrbitCamera;
    use ftcpg_sim::SimConfig;

    fn standing() -> (Simulation, RobotSpec) {
        let spec = RobotSpec::go1();
        let sim = Simulation::new(spec.clone(), SimConfig::default(), 0).unwrap();
        (sim, spec)
    }

    fn joint(name: &str) -> JointId {
        name.parse().unwrap()
    }

    fn ray_to(target: Vec3, from: Vec3) -> Ray {
        Ray {
            origin: from,
            direction: (target - from).normalize(),
        }
    }

    #[test]
    fn a_hip_behind_the_trunk_cannot_be_picked_through_it() {
        let (sim, spec) = standing();
        let hip = scene::joint_positions(&sim)[joint("FL_hip").index()];
        // From the right side and behind, through the trunk, missing the FR hip.
        let through_trunk = ray_to(hip, hip + Vec3::new(-1.5, -2.0, 0.0));
        assert_ne!(
            PickScene::new(&sim, &spec).pick(&through_trunk),
            Some(joint("FL_hip"))
        );
        // The same ray without the check would have picked it.
        assert!(through_trunk.hit_sphere(hip, PICK_RADIUS).is_some());
    }

    #[test]
    fn visible_markers_are_picked_where_they_are_drawn() {
        let (sim, spec) = standing();
        let camera = OrbitCamera {
            target: Vec3::from_array(sim.sensors().base_position),
            ..OrbitCamera::default()
        };
        let joints = scene::joint_positions(&sim);
        let pick_at = |name: &str| {
            let [x, y] = camera.project(joints[joint(name).index()], 1.6).unwrap();
            PickScene::new(&sim, &spec).pick(&camera.ray(x, y, 1.6))
        };
        // The default view looks at the robot's left side from behind.
        for name in [
            "FL_hip", "FL_thigh", "FL_calf", "HL_hip", "HL_thigh", "HL_calf",
        ] {
            assert_eq!(pick_at(name), Some(joint(name)), "{name}");
        }
        // The right front hip and thigh are behind the trunk from there.
        for name in ["FR_hip", "FR_thigh"] {
            assert_eq!(pick_at(name), None, "{name}");
        }
    }
}
