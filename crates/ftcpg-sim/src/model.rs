//! Builds the Go1 multibody in a rapier world from the typed robot spec.

use ftcpg_robot::{JointId, JointKind, LinkSpec, NUM_JOINTS, RobotSpec};
use rapier3d::prelude::*;

/// Collision groups: only the ground touches the robot; the robot never touches itself.
const GROUND: Group = Group::GROUP_1;
const TRUNK: Group = Group::GROUP_2;
const FOOT: Group = Group::GROUP_3;
const LIMB: Group = Group::GROUP_4;

/// Handles of the robot inside its world.
#[derive(Clone, Debug)]
pub(crate) struct RobotModel {
    pub trunk: RigidBodyHandle,
    pub trunk_collider: ColliderHandle,
    /// The child body of each joint (hip, thigh, calf links), in joint order.
    pub links: [RigidBodyHandle; NUM_JOINTS],
    /// The parent body of each joint.
    pub parents: [RigidBodyHandle; NUM_JOINTS],
    /// Each joint's rotation axis in its child's frame.
    pub axes: [Vector; NUM_JOINTS],
    /// Each joint's link index inside the multibody.
    pub link_ids: [usize; NUM_JOINTS],
    /// Each joint's index in the generalized coordinates.
    pub dofs: [usize; NUM_JOINTS],
    pub feet: [ColliderHandle; 4],
    /// Foot centres in their calf frames.
    pub foot_offsets: [Vector; 4],
    pub multibody: MultibodyIndex,
}

fn vec3(v: [f32; 3]) -> Vector {
    Vector::new(v[0], v[1], v[2])
}

pub(crate) fn mass_properties(link: &LinkSpec) -> MassProperties {
    MassProperties::new(vec3(link.com), link.mass, vec3(link.inertia))
}

fn groups(member: Group, filter: Group) -> InteractionGroups {
    InteractionGroups::new(member, filter, InteractionTestMode::And)
}

/// Inserts the ground and the robot (at joint angles zero, trunk at `trunk_height`).
pub(crate) fn build(
    world: &mut PhysicsWorld,
    spec: &RobotSpec,
    ground: ColliderBuilder,
    friction: f32,
    trunk_height: f32,
) -> (ColliderHandle, RobotModel) {
    let ground = world.insert_collider(
        ground
            .friction(friction)
            .collision_groups(groups(GROUND, TRUNK | FOOT | LIMB)),
        None,
    );
    let trunk = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, trunk_height))
            .additional_mass_properties(mass_properties(&spec.trunk))
            .can_sleep(false),
    );
    let trunk_size = match spec.trunk.collision.map(|g| g.shape) {
        Some(ftcpg_robot::Shape::Box { size }) => vec3(size),
        _ => Vector::new(0.3762, 0.0935, 0.114),
    };
    let trunk_collider = world.insert_collider(
        ColliderBuilder::cuboid(0.5 * trunk_size.x, 0.5 * trunk_size.y, 0.5 * trunk_size.z)
            .density(0.0)
            .friction(friction)
            .collision_groups(groups(TRUNK, GROUND)),
        Some(trunk),
    );

    let mut links = [trunk; NUM_JOINTS];
    let mut parents = [trunk; NUM_JOINTS];
    let mut axes = [Vector::X; NUM_JOINTS];
    let mut joints = Vec::with_capacity(NUM_JOINTS);
    let mut feet = Vec::with_capacity(4);
    let mut foot_offsets = [Vector::ZERO; 4];
    for (l, leg) in spec.legs.iter().enumerate() {
        let mut parent = trunk;
        for kind in JointKind::ALL {
            let k = kind.index();
            let id = JointId::new(leg.leg, kind);
            let joint = &leg.joints[k];
            let mut mprops = mass_properties(&leg.links[k]);
            if kind == JointKind::Calf {
                mprops += mass_properties(&leg.foot)
                    .transform_by(&Pose::from_translation(vec3(leg.foot_offset)));
            }
            let body = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(0.0, 0.0, trunk_height))
                    .additional_mass_properties(mprops)
                    .can_sleep(false),
            );
            let axis = vec3(joint.axis);
            let handle = world
                .insert_multibody_joint(
                    parent,
                    body,
                    RevoluteJointBuilder::new(axis)
                        .local_anchor1(vec3(joint.origin))
                        .limits(joint.limits),
                )
                .expect("a tree of revolute joints is a valid multibody");
            joints.push(handle);
            links[id.index()] = body;
            parents[id.index()] = parent;
            axes[id.index()] = axis;
            // A knee ball, so that a collapsed leg rests on its knee instead of sinking into the
            // ground. (Capsules along thigh and calf did the same but cost 35 % of a step on
            // rough terrain: each overlaps many heightfield cells.)
            if kind == JointKind::Calf {
                world.insert_collider(
                    ColliderBuilder::ball(0.02)
                        .density(0.0)
                        .friction(friction)
                        .collision_groups(groups(LIMB, GROUND)),
                    Some(body),
                );
            }
            match kind {
                JointKind::Calf => {
                    let offset = vec3(leg.foot_offset);
                    let radius = match leg.foot.collision.map(|g| g.shape) {
                        Some(ftcpg_robot::Shape::Sphere { radius }) => radius,
                        _ => 0.02,
                    };
                    feet.push(
                        world.insert_collider(
                            ColliderBuilder::ball(radius)
                                .translation(offset)
                                .density(0.0)
                                .friction(friction)
                                .collision_groups(groups(FOOT, GROUND)),
                            Some(body),
                        ),
                    );
                    foot_offsets[l] = offset;
                }
                JointKind::Hip | JointKind::Thigh => {}
            }
            parent = body;
        }
    }

    let link_of = |h: MultibodyJointHandle| {
        world
            .multibody_joints
            .get(h)
            .map(|(_, id)| id)
            .expect("joint was just inserted")
    };
    let link_ids: [usize; NUM_JOINTS] = core::array::from_fn(|i| link_of(joints[i]));
    let multibody = world
        .multibody_joints
        .rigid_body_link(trunk)
        .expect("the trunk is the multibody's root")
        .multibody;
    let mb = world
        .multibody_joints
        .get_multibody(multibody)
        .expect("multibody exists");
    let dofs = link_ids.map(|id| mb.link(id).expect("link exists").assembly_id());
    let model = RobotModel {
        trunk,
        trunk_collider,
        links,
        parents,
        axes,
        link_ids,
        dofs,
        feet: feet.try_into().expect("four feet"),
        foot_offsets,
        multibody,
    };
    (ground, model)
}
