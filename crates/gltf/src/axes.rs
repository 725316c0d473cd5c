//! From a capture's frame (its units, its up axis) to glTF's: metres, +Y up, right-handed.

use glam::{DMat3, DQuat, DVec3};
use mocapsim_bvh::{Axis, UpAxis};

/// A uniform scale followed by a proper rotation (no mirroring, so right-handed stays
/// right-handed) that turns the capture's up direction into +Y.
///
/// Points map as `p' = scale · B p`; rotations are conjugated, `q' = B q B⁻¹`, so that the
/// converted transforms compose exactly like the original ones. `B` only permutes and negates
/// axes, so both are exact (no rounding noise on axis-aligned offsets).
///
/// ```
/// use glam::DVec3;
/// use mocapsim_bvh::UpAxis;
/// use mocapsim_gltf::AxisConversion;
///
/// let z_up = AxisConversion::new(0.01, UpAxis::Z); // centimetres, Z up
/// assert_eq!(z_up.point(DVec3::new(100.0, 0.0, 200.0)), DVec3::new(1.0, 2.0, 0.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisConversion {
    /// Metres per capture unit.
    pub scale: f64,
    /// The rotation `B` from capture axes to glTF axes: a signed permutation with determinant +1.
    pub basis: DMat3,
}

impl AxisConversion {
    /// The conversion for a capture in units of `metres_per_unit` with `up` pointing up.
    ///
    /// The rotation is the quarter or half turn that brings `up` to +Y: about X for ±Z
    /// (`(x, y, z) → (x, z, −y)` for +Z), about Z for ±X, and a half turn about X for −Y (+Y is
    /// left alone).
    pub fn new(metres_per_unit: f64, up: UpAxis) -> Self {
        let (x, y, z) = (DVec3::X, DVec3::Y, DVec3::Z);
        // The images of the capture's X, Y and Z axes.
        let [bx, by, bz] = match (up.axis, up.negative) {
            (Axis::Y, false) => [x, y, z],
            (Axis::Y, true) => [x, -y, -z],
            (Axis::Z, false) => [x, -z, y],
            (Axis::Z, true) => [x, z, -y],
            (Axis::X, false) => [y, -x, z],
            (Axis::X, true) => [-y, x, z],
        };
        AxisConversion { scale: metres_per_unit, basis: DMat3::from_cols(bx, by, bz) }
    }

    /// A position or translation, scaled to metres and turned to glTF axes.
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.scale * (self.basis * p)
    }

    /// A rotation expressed in glTF axes (`B q B⁻¹`: the same angle about the turned axis).
    pub fn rotation(&self, q: DQuat) -> DQuat {
        let axis = self.basis * q.xyz();
        DQuat::from_xyzw(axis.x, axis.y, axis.z, q.w)
    }
}
