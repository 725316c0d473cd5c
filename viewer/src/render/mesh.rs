//! The one mesh every body and ghost part is drawn with: a unit capsule.
//!
//! Each vertex carries a unit direction (the normal, in the capsule's local
//! frame with its axis along +Y) and which end it belongs to (0 = `a`, 1 = `b`).
//! The vertex shader places it at `end + radius * direction`, so the same mesh
//! draws spheres (`a == b`) and capsules of any length.

use bytemuck::{Pod, Zeroable};

/// One mesh vertex: `dir` is the unit normal, `end` selects end `a` (0) or `b` (1).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct MeshVertex {
    /// Unit direction from the end point, local frame.
    pub dir: [f32; 3],
    /// 0.0 for the lower hemisphere (end `a`), 1.0 for the upper one (end `b`).
    pub end: f32,
}

/// Triangle mesh of a unit capsule: `rings` latitude bands per hemisphere,
/// `segments` around. Triangles are counter-clockwise seen from outside.
pub fn capsule_mesh(rings: u32, segments: u32) -> (Vec<MeshVertex>, Vec<u32>) {
    let rings = rings.max(2);
    let segments = segments.max(3);
    let mut vertices = Vec::new();
    // Latitude rows from the bottom pole to the top pole; the equator appears
    // twice (once per end) so the band between the two copies is the cylinder.
    let mut rows: Vec<(f32, f32)> = Vec::new(); // (polar angle from +Y, end)
    for i in 0..=rings {
        let t = i as f32 / rings as f32;
        rows.push((std::f32::consts::PI - t * std::f32::consts::FRAC_PI_2, 0.0));
    }
    for i in 0..=rings {
        let t = i as f32 / rings as f32;
        rows.push((std::f32::consts::FRAC_PI_2 * (1.0 - t), 1.0));
    }
    for &(theta, end) in &rows {
        let (st, ct) = theta.sin_cos();
        for s in 0..=segments {
            let phi = s as f32 / segments as f32 * std::f32::consts::TAU;
            let (sp, cp) = phi.sin_cos();
            vertices.push(MeshVertex { dir: [st * cp, ct, -st * sp], end });
        }
    }
    let stride = segments + 1;
    let mut indices = Vec::new();
    for r in 0..rows.len() as u32 - 1 {
        for s in 0..segments {
            let i0 = r * stride + s; // lower row
            let i1 = i0 + 1;
            let i2 = i0 + stride; // upper row
            let i3 = i2 + 1;
            indices.extend_from_slice(&[i0, i1, i2, i1, i3, i2]);
        }
    }
    (vertices, indices)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn pos(v: &MeshVertex) -> Vec3 {
        // A capsule from y=0 to y=1, radius 0.5.
        Vec3::from(v.dir) * 0.5 + Vec3::Y * v.end
    }

    #[test]
    fn triangles_face_outwards() {
        let (v, idx) = capsule_mesh(6, 12);
        let mut checked = 0;
        for tri in idx.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| pos(&v[tri[k] as usize]));
            let n = (b - a).cross(c - a);
            if n.length() < 1e-7 {
                continue; // degenerate triangle at a pole
            }
            let centroid = (a + b + c) / 3.0;
            let axis_point = Vec3::new(0.0, centroid.y.clamp(0.0, 1.0), 0.0);
            assert!(n.dot(centroid - axis_point) > 0.0, "inward triangle {tri:?}");
            checked += 1;
        }
        assert!(checked > 100);
        assert!(v.iter().all(|v| (Vec3::from(v.dir).length() - 1.0).abs() < 1e-5));
    }
}
