//! One contact between a ball and the heightfield: the deepest of its triangles'.
//!
//! parry gives a ball on a heightfield one manifold per triangle within reach (ball radius
//! plus the 2 cm prediction distance), and rapier's clustering merges only those whose normals
//! agree within ≈ 5°, which on the rough terrain they rarely do: a trotting Go1 handed the
//! solver ≈ 15 contact points per step where its feet touch at ≈ 4.6 (the open-loop trot of
//! `tests/sensing.rs`, which pins the count). A ball touches a smooth surface at one point, so
//! [`BallOnHeightfield`] keeps only the triangle contact of least signed distance, computed by
//! parry's own ball–triangle manifold with the heightfield's pseudo-normals. Each contact
//! point costs the multibody an `M⁻¹·J` solve per constraint row, so this cuts the solver's
//! work about threefold on rough ground. Flat ground (a half-space) is unaffected.

use rapier3d::geometry::{ContactData, ContactManifoldData};
use rapier3d::parry::bounding_volume::BoundingVolume as _;
use rapier3d::parry::query::details::NormalConstraints;
use rapier3d::parry::query::details::contact_manifold_convex_ball;
use rapier3d::parry::query::{
    ClosestPoints, Contact, ContactManifold, ContactManifoldsWorkspace, NonlinearRigidMotion,
    PersistentQueryDispatcher, QueryDispatcher, ShapeCastHit, ShapeCastOptions, Unsupported,
};
use rapier3d::parry::query::{ShapeDistance, ShapeIntersection};
use rapier3d::prelude::{Pose, Real, Shape, Vector};

/// Ball–heightfield contact manifolds with one point; every other query is left to the next
/// dispatcher of a [`QueryDispatcher::chain`].
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct BallOnHeightfield;

impl QueryDispatcher for BallOnHeightfield {
    fn intersection_test(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
    ) -> Result<ShapeIntersection, Unsupported> {
        Err(Unsupported)
    }

    fn distance(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
    ) -> Result<ShapeDistance, Unsupported> {
        Err(Unsupported)
    }

    fn contact(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
        _: Real,
    ) -> Result<Option<Contact>, Unsupported> {
        Err(Unsupported)
    }

    fn closest_points(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
        _: Real,
    ) -> Result<ClosestPoints, Unsupported> {
        Err(Unsupported)
    }

    fn cast_shapes(
        &self,
        _: &Pose,
        _: Vector,
        _: &dyn Shape,
        _: &dyn Shape,
        _: ShapeCastOptions,
    ) -> Result<Option<ShapeCastHit>, Unsupported> {
        Err(Unsupported)
    }

    fn cast_shapes_nonlinear(
        &self,
        _: &NonlinearRigidMotion,
        _: &dyn Shape,
        _: &NonlinearRigidMotion,
        _: &dyn Shape,
        _: Real,
        _: Real,
        _: bool,
    ) -> Result<Option<ShapeCastHit>, Unsupported> {
        Err(Unsupported)
    }
}

impl PersistentQueryDispatcher<ContactManifoldData, ContactData> for BallOnHeightfield {
    fn contact_manifolds(
        &self,
        pos12: &Pose,
        g1: &dyn Shape,
        g2: &dyn Shape,
        prediction: Real,
        manifolds: &mut Vec<ContactManifold<ContactManifoldData, ContactData>>,
        _: &mut Option<ContactManifoldsWorkspace>,
    ) -> Result<(), Unsupported> {
        // `flipped`: the ball is the pair's first shape, so the manifold's side 1 is the ball.
        let (heightfield, ball, ball_in_heightfield, flipped) = match (
            g1.as_heightfield(),
            g2.as_ball(),
            g1.as_ball(),
            g2.as_heightfield(),
        ) {
            (Some(h), Some(b), _, _) => (h, b, *pos12, false),
            (_, _, Some(b), Some(h)) => (h, b, pos12.inverse(), true),
            _ => return Err(Unsupported),
        };
        // manifolds[0] is the answer, manifolds[1] the scratch for the triangle being tried:
        // both persist with the pair, so no step allocates.
        manifolds.truncate(2);
        while manifolds.len() < 2 {
            manifolds.push(ContactManifold::new());
        }
        manifolds[0].clear();
        let mut deepest = Real::INFINITY;
        let aabb = ball.compute_aabb(&ball_in_heightfield).loosened(prediction);
        heightfield.map_elements_in_local_aabb(&aabb, &mut |id, triangle| {
            let pseudo_normals = heightfield.triangle_normal_constraints(id);
            let constraints = pseudo_normals.as_ref().map(|n| n as &dyn NormalConstraints);
            let trial = &mut manifolds[1];
            contact_manifold_convex_ball(
                &ball_in_heightfield,
                triangle,
                ball,
                constraints,
                None,
                prediction,
                trial,
                flipped,
            );
            if let Some(point) = trial.points.first()
                && point.dist < deepest
            {
                deepest = point.dist;
                (trial.subshape1, trial.subshape2) = if flipped { (0, id) } else { (id, 0) };
                manifolds.swap(0, 1);
            }
        });
        manifolds[1].clear();
        Ok(())
    }

    fn contact_manifold_convex_convex(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
        _: Option<&dyn NormalConstraints>,
        _: Option<&dyn NormalConstraints>,
        _: Real,
        _: &mut ContactManifold<ContactManifoldData, ContactData>,
    ) -> Result<(), Unsupported> {
        Err(Unsupported)
    }
}

#[cfg(test)]
mod tests {
    use rapier3d::parry::query::DefaultQueryDispatcher;
    use rapier3d::parry::shape::{Ball, HeightField};
    use rapier3d::parry::utils::Array2;

    use super::*;
    use ftcpg_rand::SplitMix64;

    const PREDICTION: Real = 0.02;

    type Manifold = ContactManifold<ContactManifoldData, ContactData>;

    /// A bumpy 2 m × 2 m heightfield (10 cm cells, ±4 cm), in its local frame: y up.
    fn heightfield(rng: &mut SplitMix64) -> HeightField {
        let n = 21;
        let heights = (0..n * n).map(|_| rng.range(-0.04, 0.04)).collect();
        HeightField::new(Array2::new(n, n, heights), Vector::new(2.0, 1.0, 2.0))
    }

    fn points(manifolds: &[Manifold]) -> Vec<(Real, Vector, Vector)> {
        manifolds
            .iter()
            .flat_map(|m| m.points.iter().map(|p| (p.dist, p.local_p1, p.local_p2)))
            .collect()
    }

    /// parry's own manifolds, one per triangle within reach.
    fn parry_points(pos12: &Pose, g1: &dyn Shape, g2: &dyn Shape) -> Vec<(Real, Vector, Vector)> {
        let (mut manifolds, mut workspace) = (Vec::new(), None);
        DefaultQueryDispatcher
            .contact_manifolds(pos12, g1, g2, PREDICTION, &mut manifolds, &mut workspace)
            .expect("parry handles a heightfield pair");
        points(&manifolds)
    }

    #[test]
    fn a_ball_gets_the_deepest_of_parrys_triangle_contacts_and_nothing_else() {
        let mut rng = SplitMix64::new(11);
        let ball = Ball::new(0.02);
        let (mut touching, mut several) = (0, 0);
        let mut manifolds = Vec::new();
        for _ in 0..20 {
            let ground = heightfield(&mut rng);
            for _ in 0..100 {
                let at = Vector::new(
                    rng.range(-0.9, 0.9),
                    rng.range(-0.02, 0.1),
                    rng.range(-0.9, 0.9),
                );
                let ball_in_ground = Pose::from_translation(at);
                let expected = parry_points(&ball_in_ground, &ground, &ball);
                // Reused across calls, as the narrow phase keeps a pair's manifolds.
                BallOnHeightfield
                    .contact_manifolds(
                        &ball_in_ground,
                        &ground,
                        &ball,
                        PREDICTION,
                        &mut manifolds,
                        &mut None,
                    )
                    .expect("a ball on a heightfield is handled");
                let got = points(&manifolds);
                let deepest = expected.iter().copied().min_by(|a, b| a.0.total_cmp(&b.0));
                assert_eq!(got.first().copied(), deepest, "ball at {at:?}");
                assert!(got.len() <= 1, "{got:?}");
                touching += usize::from(deepest.is_some());
                several += usize::from(expected.len() > 1);

                // The other order: the ball is side 1, the same contact mirrored.
                let flipped = parry_points(&ball_in_ground.inverse(), &ball, &ground);
                BallOnHeightfield
                    .contact_manifolds(
                        &ball_in_ground.inverse(),
                        &ball,
                        &ground,
                        PREDICTION,
                        &mut manifolds,
                        &mut None,
                    )
                    .expect("a heightfield under a ball is handled");
                let deepest = flipped.iter().copied().min_by(|a, b| a.0.total_cmp(&b.0));
                assert_eq!(
                    points(&manifolds).first().copied(),
                    deepest,
                    "ball at {at:?}, flipped"
                );
            }
        }
        // The draws exercise both cases: contacts, and several triangles within reach.
        assert!(
            touching > 500 && several > 200,
            "{touching} touching, {several} with several"
        );
    }

    #[test]
    fn other_pairs_are_left_to_parry() {
        let ball = Ball::new(0.02);
        let result = BallOnHeightfield.contact_manifolds(
            &Pose::IDENTITY,
            &ball,
            &ball,
            PREDICTION,
            &mut Vec::new(),
            &mut None,
        );
        assert!(result.is_err());
    }
}
