//! Capsule geometry for a bone: a low-poly cylinder with hemispherical caps.

use glam::{DQuat, DVec3};
use std::f64::consts::{FRAC_PI_2, TAU};

/// Vertices around the capsule.
const SEGMENTS: usize = 12;
/// Rings of vertices in each cap, the one at the cap's equator included.
const CAP_RINGS: usize = 3;

/// An indexed triangle list (counter-clockwise seen from outside, as glTF wants).
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Geometry {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals.
    pub normals: Vec<[f32; 3]>,
    /// Three indices per triangle.
    pub indices: Vec<u16>,
}

/// A capsule of `radius` around the segment from the origin to `tip`, whose caps reach `radius`
/// beyond both ends. `tip` must not be zero.
pub(crate) fn capsule(tip: DVec3, radius: f64) -> Geometry {
    let length = tip.length();
    let turn = DQuat::from_rotation_arc(DVec3::Y, tip / length);
    let mut g = Geometry::default();
    let mut push = |point: DVec3, normal: DVec3| {
        g.positions.push((turn * point).as_vec3().to_array());
        g.normals.push((turn * normal).normalize().as_vec3().to_array());
    };
    // Built along +Y: the bottom cap centred on the origin, the top cap on (0, length, 0).
    push(-radius * DVec3::Y, -DVec3::Y);
    let bottom = (1..=CAP_RINGS).map(|i| (-FRAC_PI_2 + FRAC_PI_2 * i as f64 / CAP_RINGS as f64, 0.0));
    let top = (0..CAP_RINGS).map(|i| (FRAC_PI_2 * i as f64 / CAP_RINGS as f64, length));
    for (latitude, centre) in bottom.chain(top) {
        for k in 0..SEGMENTS {
            let longitude = TAU * k as f64 / SEGMENTS as f64;
            let normal = DVec3::new(latitude.cos() * longitude.cos(), latitude.sin(), latitude.cos() * longitude.sin());
            push(DVec3::new(0.0, centre, 0.0) + radius * normal, normal);
        }
    }
    push(DVec3::new(0.0, length + radius, 0.0), DVec3::Y);

    let rows = 2 * CAP_RINGS;
    let top_pole = (1 + rows * SEGMENTS) as u16;
    let at = |row: usize, k: usize| (1 + row * SEGMENTS + k % SEGMENTS) as u16;
    for k in 0..SEGMENTS {
        g.indices.extend([0, at(0, k), at(0, k + 1)]);
        for row in 0..rows - 1 {
            let (a0, a1, b0, b1) = (at(row, k), at(row, k + 1), at(row + 1, k), at(row + 1, k + 1));
            g.indices.extend([a0, b0, a1, a1, b0, b1]);
        }
        g.indices.extend([at(rows - 1, k), top_pole, at(rows - 1, k + 1)]);
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn capsule_wraps_the_bone_and_faces_outwards() {
        let tip = DVec3::new(0.3, -0.1, 0.2);
        let g = capsule(tip, 0.03);
        assert_eq!(g.positions.len(), g.normals.len());
        assert!(g.indices.iter().all(|&i| (i as usize) < g.positions.len()));
        let (a, b) = (Vec3::ZERO, tip.as_vec3());
        for (&p, &n) in g.positions.iter().zip(&g.normals) {
            let p = Vec3::from(p);
            let along = (p - a).dot(b - a) / (b - a).length_squared();
            let nearest = a + (b - a) * along.clamp(0.0, 1.0);
            assert!(((p - nearest).length() - 0.03).abs() < 1e-5, "vertex off the capsule surface");
            assert!((Vec3::from(n).length() - 1.0).abs() < 1e-5);
        }
        for t in g.indices.chunks(3) {
            let [p0, p1, p2] = [t[0], t[1], t[2]].map(|i| Vec3::from(g.positions[i as usize]));
            let face = (p1 - p0).cross(p2 - p0);
            let centre = (p0 + p1 + p2) / 3.0;
            let along = (centre - a).dot(b - a) / (b - a).length_squared();
            let outwards = centre - (a + (b - a) * along.clamp(0.0, 1.0));
            assert!(face.dot(outwards) > 0.0, "triangle {t:?} faces inwards");
        }
    }
}
