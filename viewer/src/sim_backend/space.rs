//! The viewer's render space: the capture's file units and axes turned into metres with +Y up.

use glam::{DQuat, DVec3, Vec3};
use mocapsim_bvh::UpAxis;

/// Maps file coordinates (BVH units, any up axis) to the Y-up, metre render space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSpace {
    /// Rotation taking the capture's up direction to +Y.
    rotation: DQuat,
    /// Metres per file unit.
    scale: f64,
    /// The capture's up direction, unit length, in file axes.
    up: DVec3,
}

impl RenderSpace {
    /// The space of a capture whose up axis is `up` and whose unit is `metres_per_unit` metres.
    pub fn new(up: UpAxis, metres_per_unit: f64) -> Result<RenderSpace, String> {
        if !(metres_per_unit.is_finite() && metres_per_unit > 0.0) {
            return Err(format!("the run reported {metres_per_unit} metres per BVH unit; expected a positive number"));
        }
        let up = up.vector();
        // For -Y the shortest arc is half a turn about an arbitrary axis; pick X so that the
        // figure is only turned upside up, not mirrored.
        let rotation = if up.dot(DVec3::Y) < -0.5 { DQuat::from_rotation_x(std::f64::consts::PI) } else { DQuat::from_rotation_arc(up, DVec3::Y) };
        Ok(RenderSpace { rotation, scale: metres_per_unit, up })
    }

    /// A point in file coordinates, in render space.
    pub fn point(&self, p: DVec3) -> Vec3 {
        (self.rotation * p * self.scale).as_vec3()
    }

    /// A vector in file axes (a force), turned into render axes without scaling.
    pub fn direction(&self, v: DVec3) -> Vec3 {
        (self.rotation * v).as_vec3()
    }

    /// A height along the capture's up axis (file units), as render-space Y.
    pub fn height(&self, h: f64) -> f32 {
        (h * self.scale) as f32
    }

    /// A length in file units, in metres.
    pub fn length(&self, l: f64) -> f32 {
        (l * self.scale) as f32
    }

    /// The capture's up direction in file axes.
    pub fn up(&self) -> DVec3 {
        self.up
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        a.distance(b) < 1e-5
    }

    #[test]
    fn y_up_only_scales() {
        let s = RenderSpace::new(UpAxis::Y, 0.01).expect("space");
        assert!(close(s.point(DVec3::new(100.0, 200.0, -50.0)), Vec3::new(1.0, 2.0, -0.5)));
        assert_eq!(s.height(150.0), 1.5);
        assert_eq!(s.length(10.0), 0.1);
    }

    #[test]
    fn z_up_becomes_y_up_without_mirroring() {
        let s = RenderSpace::new(UpAxis::Z, 1.0).expect("space");
        assert!(close(s.point(DVec3::Z), Vec3::Y));
        // A rotation: right-handedness is kept (x × y = z before and after).
        let (x, y, z) = (s.point(DVec3::X), s.point(DVec3::Y), s.point(DVec3::Z));
        assert!(close(x.cross(y), z));
        // A height along Z is the point's render Y.
        let p = DVec3::new(0.3, -0.2, 1.7);
        assert!((s.point(p).y - s.height(p.dot(s.up()))).abs() < 1e-6);
        // Directions turn like points but keep their length.
        assert!(close(s.direction(DVec3::new(0.0, 0.0, 700.0)), Vec3::new(0.0, 700.0, 0.0)));
    }

    #[test]
    fn negative_up_axes_are_turned_over() {
        for up in ["-y", "-z", "x", "-x"] {
            let up: UpAxis = up.parse().expect("axis");
            let s = RenderSpace::new(up, 2.0).expect("space");
            assert!(close(s.point(up.vector()), Vec3::new(0.0, 2.0, 0.0)), "{up:?}");
            let (x, y, z) = (s.point(DVec3::X), s.point(DVec3::Y), s.point(DVec3::Z));
            assert!(close(x.cross(y) / 2.0, z), "{up:?} mirrored");
        }
    }

    #[test]
    fn bad_scales_are_errors() {
        assert!(RenderSpace::new(UpAxis::Y, 0.0).is_err());
        assert!(RenderSpace::new(UpAxis::Y, f64::NAN).is_err());
    }
}
