//! An orbit camera that follows the robot, and the rays that clicking casts.

use glam::{Mat4, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at (follows the trunk).
    pub target: Vec3,
    /// Azimuth about world z, rad.
    pub yaw: f32,
    /// Elevation above the horizon, rad.
    pub pitch: f32,
    pub distance: f32,
    pub fov_y: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            target: Vec3::new(0.0, 0.0, 0.25),
            // Behind the robot's left side, where the paper's faulty legs FL and HL are.
            yaw: 2.2,
            pitch: 0.35,
            distance: 1.6,
            fov_y: 45f32.to_radians(),
        }
    }
}

/// A ray in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub direction: Vec3,
}

impl Ray {
    /// Distance along the ray to a sphere's surface, if it hits.
    pub fn hit_sphere(&self, centre: Vec3, radius: f32) -> Option<f32> {
        let oc = self.origin - centre;
        let b = oc.dot(self.direction);
        let c = oc.length_squared() - radius * radius;
        let disc = b * b - c;
        if disc < 0.0 {
            return None;
        }
        let t = -b - disc.sqrt();
        (t > 0.0).then_some(t)
    }
}

impl OrbitCamera {
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * cy, cp * sy, sp)
    }

    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        let view = Mat4::look_at_rh(self.eye(), self.target, Vec3::Z);
        let proj = Mat4::perspective_rh(self.fov_y, aspect.max(1e-3), 0.02, 100.0);
        proj * view
    }

    /// Mouse drag: orbit; `dx`, `dy` in points.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(0.05, 1.5);
    }

    /// Scroll: zoom; positive zooms in.
    pub fn zoom(&mut self, amount: f32) {
        self.distance = (self.distance * (-amount * 0.002).exp()).clamp(0.4, 8.0);
    }

    /// Eases the target towards the trunk so the view follows without jitter.
    pub fn follow(&mut self, trunk: Vec3, dt: f32) {
        let k = 1.0 - (-6.0 * dt).exp();
        self.target += (trunk - self.target) * k;
    }

    /// The ray through a point of the view, in normalised device coordinates (−1..1, y up).
    pub fn ray(&self, ndc_x: f32, ndc_y: f32, aspect: f32) -> Ray {
        let inv = self.view_projection(aspect).inverse();
        let near = inv.project_point3(Vec3::new(ndc_x, ndc_y, 0.0));
        let far = inv.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
        Ray {
            origin: near,
            direction: (far - near).normalize(),
        }
    }

    /// Where a world point lands in normalised device coordinates; `None` behind the camera.
    pub fn project(&self, p: Vec3, aspect: f32) -> Option<[f32; 2]> {
        let clip = self.view_projection(aspect) * p.extend(1.0);
        (clip.w > 1e-6).then(|| [clip.x / clip.w, clip.y / clip.w])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ray_through_a_projected_point_hits_it() {
        let cam = OrbitCamera::default();
        let p = Vec3::new(0.1, -0.05, 0.2);
        let [x, y] = cam.project(p, 1.5).unwrap();
        let ray = cam.ray(x, y, 1.5);
        let t = ray
            .hit_sphere(p, 0.01)
            .expect("the ray passes through the point");
        assert!((ray.origin + t * ray.direction - p).length() < 0.011);
        assert!(ray.hit_sphere(p + Vec3::new(0.0, 0.0, 0.3), 0.01).is_none());
    }
}
