//! An orbit camera around a target point, Y up.

use glam::{Mat4, Vec2, Vec3};

use crate::pick::Ray;

/// A camera that orbits `target` at `distance`, looking at it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at and orbited around.
    pub target: Vec3,
    /// Rotation around the Y axis, radians (0 = looking down -Z).
    pub yaw: f32,
    /// Elevation above the horizontal plane, radians.
    pub pitch: f32,
    /// Distance from the target to the eye, metres.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

/// Pitch is kept strictly inside ±90° so the view never flips.
const MAX_PITCH: f32 = 1.55;
const MIN_DISTANCE: f32 = 0.05;
const MAX_DISTANCE: f32 = 1.0e4;

impl Default for OrbitCamera {
    fn default() -> OrbitCamera {
        OrbitCamera { target: Vec3::new(0.0, 1.0, 0.0), yaw: 0.6, pitch: 0.3, distance: 5.0, fov_y: 45f32.to_radians() }
    }
}

impl OrbitCamera {
    /// Position of the eye in world space.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * sy, sp, cp * cy)
    }

    /// World-to-view matrix.
    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y)
    }

    /// Perspective projection (wgpu depth range 0..1) for `aspect` = width / height.
    pub fn proj(&self, aspect: f32) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 0.0 { aspect } else { 1.0 };
        let near = (self.distance * 0.01).max(0.001);
        let far = self.distance * 100.0 + 100.0;
        // DirectX convention = wgpu clip space: depth 0..1.
        glam::camera::rh::proj::directx::perspective(self.fov_y, aspect, near, far)
    }

    /// Combined projection × view matrix.
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        self.proj(aspect) * self.view()
    }

    /// Rotates the camera by `dyaw`, `dpitch` radians.
    pub fn orbit(&mut self, dyaw: f32, dpitch: f32) {
        self.yaw = (self.yaw + dyaw) % std::f32::consts::TAU;
        self.pitch = (self.pitch + dpitch).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Moves the target in the view plane. `dx`, `dy` are fractions of the
    /// view height (so a drag across the whole view moves by the visible extent).
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let view_height = 2.0 * self.distance * (self.fov_y * 0.5).tan();
        let forward = (self.target - self.eye()).normalize_or(Vec3::NEG_Z);
        let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
        let up = right.cross(forward);
        self.target += (-dx * right + dy * up) * view_height;
    }

    /// Multiplies the distance by `factor` (< 1 zooms in).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(MIN_DISTANCE, MAX_DISTANCE);
        }
    }

    /// Keeps the orientation and distance but centres the view on `point`.
    pub fn follow(&mut self, point: Vec3) {
        if point.is_finite() {
            self.target = point;
        }
    }

    /// Points the camera at the centre of `points` and sets the distance so that
    /// all of them are visible (for the narrower of the two view directions at
    /// `aspect`). Keeps the orientation; does nothing for no finite points.
    pub fn frame_scene(&mut self, points: impl IntoIterator<Item = Vec3>, aspect: f32) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for p in points.into_iter().filter(|p| p.is_finite()) {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        if !lo.is_finite() || !hi.is_finite() {
            return;
        }
        let center = (lo + hi) * 0.5;
        let radius = ((hi - lo).length() * 0.5).max(0.1);
        let aspect = if aspect.is_finite() && aspect > 0.0 { aspect } else { 1.0 };
        let half_v = self.fov_y * 0.5;
        let half_h = (half_v.tan() * aspect).atan();
        let half = half_v.min(half_h);
        self.target = center;
        self.distance = (radius / half.sin() * 1.05).clamp(MIN_DISTANCE, MAX_DISTANCE);
    }

    /// The world-space ray through `ndc` (x right, y up, both in -1..1).
    pub fn ray(&self, ndc: Vec2, aspect: f32) -> Ray {
        let inv = self.view_proj(aspect).inverse();
        let near = inv.project_point3(ndc.extend(0.0));
        let far = inv.project_point3(ndc.extend(1.0));
        Ray { origin: near, dir: (far - near).normalize_or(Vec3::NEG_Z) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn framed_points_project_inside_the_view() {
        let mut cam = OrbitCamera::default();
        let pts = [Vec3::new(-3.0, 0.0, 1.0), Vec3::new(4.0, 2.0, -2.0), Vec3::new(0.5, 5.0, 0.0)];
        for aspect in [0.5, 1.0, 2.0] {
            cam.frame_scene(pts, aspect);
            let vp = cam.view_proj(aspect);
            for p in pts {
                let c = vp.project_point3(p);
                assert!(c.x.abs() <= 1.0 && c.y.abs() <= 1.0, "{p} -> {c} at aspect {aspect}");
                assert!((0.0..=1.0).contains(&c.z));
            }
        }
    }

    #[test]
    fn centre_ray_goes_from_eye_to_target() {
        let cam = OrbitCamera::default();
        let ray = cam.ray(Vec2::ZERO, 1.5);
        let to_target = (cam.target - cam.eye()).normalize();
        assert!(ray.dir.dot(to_target) > 0.9999);
    }

    #[test]
    fn orbit_pan_zoom_behave() {
        let mut cam = OrbitCamera::default();
        cam.orbit(0.0, 10.0);
        assert!(cam.pitch < std::f32::consts::FRAC_PI_2);
        let d = cam.distance;
        cam.zoom(0.5);
        assert!((cam.distance - d * 0.5).abs() < 1e-6);
        cam.zoom(-1.0);
        assert!((cam.distance - d * 0.5).abs() < 1e-6);
        let before = cam.target;
        cam.pitch = 0.0;
        cam.yaw = 0.0;
        cam.pan(0.0, 0.5);
        assert!(cam.target.y > before.y);
        assert!((cam.target.x - before.x).abs() < 1e-5);
    }
}
