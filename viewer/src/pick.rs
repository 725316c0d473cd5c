//! Ray casts against bodies and ghost joints, for clicking and hovering.

use glam::Vec3;

use crate::playback::PlacedShape;

/// A half-line `origin + t * dir`, `t >= 0`; `dir` is unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Start point.
    pub origin: Vec3,
    /// Unit direction.
    pub dir: Vec3,
}

/// What a pick hit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hit {
    /// Simulated body with this index.
    Body(usize),
    /// Ghost (mocap) joint with this index.
    GhostJoint(usize),
}

/// Distance along `ray` to the first hit with the sphere, if any.
pub fn ray_sphere(ray: &Ray, center: Vec3, radius: f32) -> Option<f32> {
    let oc = ray.origin - center;
    let b = oc.dot(ray.dir);
    let c = oc.length_squared() - radius * radius;
    let h = b * b - c;
    if h < 0.0 {
        return None;
    }
    let h = h.sqrt();
    let t = if -b - h >= 0.0 { -b - h } else { -b + h };
    (t >= 0.0).then_some(t)
}

/// Distance along `ray` to the first hit with the capsule `a`–`b`, if any.
pub fn ray_capsule(ray: &Ray, a: Vec3, b: Vec3, radius: f32) -> Option<f32> {
    let ba = b - a;
    let baba = ba.length_squared();
    if baba < 1e-12 {
        return ray_sphere(ray, a, radius);
    }
    // Infinite cylinder around the axis, clipped to the segment; then the end caps.
    let oa = ray.origin - a;
    let bard = ba.dot(ray.dir);
    let baoa = ba.dot(oa);
    let rdoa = ray.dir.dot(oa);
    let oaoa = oa.length_squared();
    let qa = baba - bard * bard;
    let qb = baba * rdoa - baoa * bard;
    let qc = baba * oaoa - baoa * baoa - radius * radius * baba;
    let mut best: Option<f32> = None;
    if qa > 1e-12 {
        let h = qb * qb - qa * qc;
        if h >= 0.0 {
            let sq = h.sqrt();
            for t in [(-qb - sq) / qa, (-qb + sq) / qa] {
                let y = baoa + t * bard;
                if t >= 0.0 && y > 0.0 && y < baba {
                    best = Some(best.map_or(t, |b: f32| b.min(t)));
                    break;
                }
            }
        }
    }
    for end in [a, b] {
        if let Some(t) = ray_sphere(ray, end, radius) {
            best = Some(best.map_or(t, |b| b.min(t)));
        }
    }
    best
}

/// Nearest body hit by `ray`: `(body index, distance)`.
pub fn pick_body(ray: &Ray, bodies: &[PlacedShape]) -> Option<(usize, f32)> {
    bodies
        .iter()
        .enumerate()
        .filter_map(|(i, body)| {
            let (a, b, r) = body.segment();
            ray_capsule(ray, a, b, r).map(|t| (i, t))
        })
        .min_by(|x, y| x.1.total_cmp(&y.1))
}

/// Nearest ghost joint (drawn as spheres of `radius`) hit by `ray`.
pub fn pick_joint(ray: &Ray, joints: &[Vec3], radius: f32) -> Option<(usize, f32)> {
    joints.iter().enumerate().filter_map(|(i, &c)| ray_sphere(ray, c, radius).map(|t| (i, t))).min_by(|x, y| x.1.total_cmp(&y.1))
}

/// Nearest of bodies and ghost joints.
pub fn pick(ray: &Ray, bodies: &[PlacedShape], joints: &[Vec3], joint_radius: f32) -> Option<Hit> {
    let body = pick_body(ray, bodies);
    let joint = pick_joint(ray, joints, joint_radius);
    match (body, joint) {
        (Some((b, tb)), Some((j, tj))) => Some(if tj < tb { Hit::GhostJoint(j) } else { Hit::Body(b) }),
        (Some((b, _)), None) => Some(Hit::Body(b)),
        (None, Some((j, _))) => Some(Hit::GhostJoint(j)),
        (None, None) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ray(origin: Vec3, dir: Vec3) -> Ray {
        Ray { origin, dir: dir.normalize() }
    }

    #[test]
    fn sphere_hits_and_misses() {
        let r = ray(Vec3::new(0.0, 0.0, 5.0), Vec3::NEG_Z);
        let t = ray_sphere(&r, Vec3::ZERO, 1.0).expect("hit");
        assert!((t - 4.0).abs() < 1e-5);
        assert_eq!(ray_sphere(&r, Vec3::new(0.0, 2.0, 0.0), 1.0), None);
        // Behind the origin: no hit.
        assert_eq!(ray_sphere(&r, Vec3::new(0.0, 0.0, 10.0), 1.0), None);
        // From inside: the exit point.
        let inside = ray(Vec3::ZERO, Vec3::X);
        assert!((ray_sphere(&inside, Vec3::ZERO, 2.0).expect("hit") - 2.0).abs() < 1e-5);
    }

    #[test]
    fn capsule_side_cap_and_miss() {
        let (a, b) = (Vec3::new(0.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
        // Side of the cylinder.
        let side = ray(Vec3::new(0.0, 0.5, 5.0), Vec3::NEG_Z);
        assert!((ray_capsule(&side, a, b, 0.5).expect("side") - 4.5).abs() < 1e-4);
        // Straight down onto the top cap.
        let top = ray(Vec3::new(0.0, 5.0, 0.0), Vec3::NEG_Y);
        assert!((ray_capsule(&top, a, b, 0.5).expect("cap") - 3.5).abs() < 1e-4);
        // Just beyond the cap in y, offset sideways: misses.
        let miss = ray(Vec3::new(0.45, 1.45, 5.0), Vec3::NEG_Z);
        assert_eq!(ray_capsule(&miss, a, b, 0.5), None);
        // Degenerate capsule is a sphere.
        let s = ray(Vec3::new(0.0, 0.0, 3.0), Vec3::NEG_Z);
        assert!((ray_capsule(&s, Vec3::ZERO, Vec3::ZERO, 1.0).expect("sphere") - 2.0).abs() < 1e-5);
    }

    #[test]
    fn nearest_body_wins() {
        let bodies = [
            PlacedShape::Sphere { center: Vec3::new(0.0, 0.0, -5.0), radius: 1.0 },
            PlacedShape::Capsule { a: Vec3::new(-1.0, 0.0, -2.0), b: Vec3::new(1.0, 0.0, -2.0), radius: 0.2 },
        ];
        let r = ray(Vec3::ZERO, Vec3::NEG_Z);
        assert_eq!(pick_body(&r, &bodies).map(|h| h.0), Some(1));
        assert_eq!(pick(&r, &bodies, &[Vec3::new(0.0, 0.0, -1.0)], 0.1), Some(Hit::GhostJoint(0)));
        let away = ray(Vec3::ZERO, Vec3::Y);
        assert_eq!(pick(&away, &bodies, &[], 0.1), None);
    }
}
