//! The floor under a capture: a level plane at its lowest joint, or a plane fitted through
//! the places where its feet stand still.
//!
//! A tilt is fitted only along a horizontal direction the stance points cover by at least
//! [`MIN_SPREAD`] (a run along one line says nothing about the floor's slope across it).
//!
//! Captures' floors are rarely level in their own axes: the lowest toe of CMU's 02_01 rises
//! from 1.1 cm to 6.8 cm over the walk. A figure that has to stand on the ground (the `torque`
//! controller) would float at one end and sink at the other on a level floor, so the stance
//! fit takes, per frame, the lowest joint when it is nearly still (a foot in stance), fits a
//! plane `height = a + b·x + c·y` through those points by least squares along the up axis,
//! refits twice without the points that lie well above it (a foot in the air that happened
//! to be slow), and lowers the plane to the lower envelope of the stance points it kept (all
//! but [`ENVELOPE_QUANTILE`] of them above it), so that standing feet start on the ground. A fit with too few points, too little ground covered or a tilt
//! beyond [`MAX_TILT_DEGREES`] falls back to a level floor through the stance points.

use crate::config::FloorFit;
use crate::mover_root::FigureJoints;
use crate::prepared::PreparedCapture;
use glam::{DMat3, DVec3};
use mocapsim_bvh::UpAxis;
use serde::Serialize;
use std::ops::Range;

/// A joint moving slower than this (m/s) counts as standing.
pub const STANCE_SPEED: f64 = 0.3;

/// Points more than this (m) above the fit are dropped before the refit.
pub const STANCE_OUTLIER: f64 = 0.015;

/// A fit steeper than this is not trusted (degrees): capture floors are within a degree or two
/// of level in their own axes.
pub const MAX_TILT_DEGREES: f64 = 5.0;

/// The stance points must cover at least this much ground (m) for a tilt to be fitted.
pub const MIN_SPREAD: f64 = 0.5;

/// The share of stance points the floor may leave below it.
pub const ENVELOPE_QUANTILE: f64 = 0.05;

/// Fewer stance points than this and the floor is the lowest joint.
pub const MIN_STANCE_POINTS: usize = 10;

/// A plane in the capture's file coordinates: the points `p` with `normal·p = offset`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FloorPlane {
    /// Unit normal, pointing up (file axes).
    pub normal: DVec3,
    /// Signed distance of the plane from the file origin along `normal` (file units).
    pub offset: f64,
    /// How it was found.
    pub fit: FloorFit,
    /// The stance points it was fitted through (0 for a level floor at the lowest joint).
    pub stance_points: usize,
}

impl FloorPlane {
    /// A level floor at `height` along `up`.
    pub fn level(up: UpAxis, height: f64, fit: FloorFit) -> FloorPlane {
        FloorPlane { normal: up.vector(), offset: height, fit, stance_points: 0 }
    }

    /// Signed distance of `p` above the plane (file units).
    pub fn height_of(&self, p: DVec3) -> f64 {
        self.normal.dot(p) - self.offset
    }

    /// The plane's height along `up` under the point `p` (file units).
    pub fn height_under(&self, p: DVec3, up: UpAxis) -> f64 {
        let u = up.vector();
        let along = self.normal.dot(u);
        let h = p.dot(u);
        h - self.height_of(p) / along.max(1e-9)
    }

    /// The angle between the plane's normal and `up`, degrees.
    pub fn tilt_degrees(&self, up: UpAxis) -> f64 {
        self.normal.dot(up.vector()).clamp(-1.0, 1.0).acos().to_degrees()
    }
}

/// Two unit vectors spanning the plane perpendicular to `u`.
fn horizontal_basis(u: DVec3) -> (DVec3, DVec3) {
    let e1 = u.any_orthonormal_vector();
    (e1, u.cross(e1))
}

/// The principal horizontal directions of `points` (perpendicular to `u`), most spread first.
fn principal_basis(points: &[DVec3], u: DVec3) -> (DVec3, DVec3) {
    let (a, b) = horizontal_basis(u);
    let n = points.len().max(1) as f64;
    let mean = points.iter().fold((0.0, 0.0), |m, p| (m.0 + p.dot(a) / n, m.1 + p.dot(b) / n));
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let (x, y) = (p.dot(a) - mean.0, p.dot(b) - mean.1);
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let e1 = a * angle.cos() + b * angle.sin();
    (e1, u.cross(e1))
}

/// The extent of `points` along `e` (file units).
fn extent(points: &[DVec3], e: DVec3) -> f64 {
    let (lo, hi) = points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.dot(e)), hi.max(p.dot(e))));
    hi - lo
}

/// The stance points of motion frames `frames`: per frame, the lowest of the figure's
/// `joints` when it moves slower than [`STANCE_SPEED`] (file units).
fn stance_points(capture: &PreparedCapture, up: UpAxis, frames: Range<usize>, metres_per_unit: f64, joints: FigureJoints) -> Vec<DVec3> {
    let u = up.vector();
    let limit = STANCE_SPEED / metres_per_unit * capture.frame_time;
    let last = capture.frame_count().saturating_sub(1);
    frames
        .filter_map(|k| {
            let p = capture.positions(k);
            let (j, low) = p.iter().enumerate().skip(joints.first()).min_by(|a, b| a.1.dot(u).total_cmp(&b.1.dot(u)))?;
            let (a, b) = (k.saturating_sub(1), (k + 1).min(last));
            let step = (capture.positions(b)[j] - capture.positions(a)[j]) / (b - a).max(1) as f64;
            (step.length() < limit).then_some(*low)
        })
        .collect()
}

/// Least-squares `height = a + b·x + c·y` through `points` (horizontal coordinates along
/// `e1`, `e2`), or `None` when the system is singular.
fn fit_plane(points: &[DVec3], u: DVec3, e1: DVec3, e2: DVec3) -> Option<(f64, f64, f64)> {
    let mut m = DMat3::ZERO;
    let mut rhs = DVec3::ZERO;
    for p in points {
        let row = DVec3::new(1.0, p.dot(e1), p.dot(e2));
        m += DMat3::from_cols(row * row.x, row * row.y, row * row.z);
        rhs += row * p.dot(u);
    }
    if m.determinant().abs() < 1e-12 {
        return None;
    }
    let s = m.inverse() * rhs;
    Some((s.x, s.y, s.z))
}

/// Least-squares `height = a + b·x` along the one direction `e1`, as `(a, b, 0)`.
fn fit_line(points: &[DVec3], u: DVec3, e1: DVec3) -> Option<(f64, f64, f64)> {
    let n = points.len() as f64;
    let (sx, sy) = points.iter().fold((0.0, 0.0), |s, p| (s.0 + p.dot(e1), s.1 + p.dot(u)));
    let (mx, my) = (sx / n, sy / n);
    let (mut sxx, mut sxy) = (0.0, 0.0);
    for p in points {
        let x = p.dot(e1) - mx;
        sxx += x * x;
        sxy += x * (p.dot(u) - my);
    }
    if sxx <= 0.0 {
        return None;
    }
    let b = sxy / sxx;
    Some((my - b * mx, b, 0.0))
}

/// The floor through the feet's stance points over motion frames `frames`, or `None` when
/// there are fewer than [`MIN_STANCE_POINTS`].
pub fn fit_stance(capture: &PreparedCapture, up: UpAxis, frames: Range<usize>, metres_per_unit: f64, joints: FigureJoints) -> Option<FloorPlane> {
    let mut points = stance_points(capture, up, frames, metres_per_unit, joints);
    if points.len() < MIN_STANCE_POINTS {
        return None;
    }
    let u = up.vector();
    let outlier = STANCE_OUTLIER / metres_per_unit;
    let level = |pts: &[DVec3]| (pts.iter().map(|p| p.dot(u)).sum::<f64>() / pts.len() as f64, 0.0, 0.0);
    let (mut e1, mut e2) = principal_basis(&points, u);
    let mut coef = level(&points);
    for _ in 0..3 {
        (e1, e2) = principal_basis(&points, u);
        let spread = MIN_SPREAD / metres_per_unit;
        coef = match (extent(&points, e1) >= spread, extent(&points, e2) >= spread) {
            (true, true) => fit_plane(&points, u, e1, e2).unwrap_or(level(&points)),
            (true, false) => fit_line(&points, u, e1).unwrap_or(level(&points)),
            _ => level(&points),
        };
        let kept: Vec<DVec3> = points.iter().copied().filter(|p| p.dot(u) - (coef.0 + coef.1 * p.dot(e1) + coef.2 * p.dot(e2)) < outlier).collect();
        if kept.len() < MIN_STANCE_POINTS {
            break;
        }
        points = kept;
    }
    // The floor is the stance points' lower envelope: the fit's tilt, moved down to the
    // [`ENVELOPE_QUANTILE`] of the points' heights above it, so standing feet start on the
    // ground, not inside it (the lowest point alone would let one glitch sink the floor).
    let mut residuals: Vec<f64> = points.iter().map(|p| p.dot(u) - (coef.0 + coef.1 * p.dot(e1) + coef.2 * p.dot(e2))).collect();
    residuals.sort_by(f64::total_cmp);
    let envelope = residuals[((residuals.len() - 1) as f64 * ENVELOPE_QUANTILE).round() as usize].min(0.0);
    let (a, b, c) = (coef.0 + envelope, coef.1, coef.2);
    let raw = u - b * e1 - c * e2;
    let mut plane = FloorPlane { normal: raw.normalize(), offset: a / raw.length(), fit: FloorFit::Stance, stance_points: points.len() };
    if plane.tilt_degrees(up) > MAX_TILT_DEGREES {
        let mut heights: Vec<f64> = points.iter().map(|p| p.dot(u)).collect();
        heights.sort_by(f64::total_cmp);
        let h = heights[((heights.len() - 1) as f64 * ENVELOPE_QUANTILE).round() as usize];
        plane = FloorPlane { stance_points: points.len(), ..FloorPlane::level(up, h, FloorFit::Stance) };
    }
    Some(plane)
}

/// The height along `up` of the lowest figure joint over motion frames `frames` (file units).
pub fn lowest_joint_height(capture: &PreparedCapture, up: UpAxis, frames: Range<usize>, joints: FigureJoints) -> f64 {
    let u = up.vector();
    frames.flat_map(|k| capture.positions(k)[joints.first()..].iter().map(move |p| p.dot(u))).fold(f64::INFINITY, f64::min)
}

/// The floor a run uses when the user gives none: `fit` over motion frames `frames` through
/// `joints`; a stance fit with too few stance points falls back to the level floor at the
/// lowest joint.
pub fn fit_floor(
    capture: &PreparedCapture,
    up: UpAxis,
    frames: Range<usize>,
    metres_per_unit: f64,
    fit: FloorFit,
    joints: FigureJoints,
) -> FloorPlane {
    let lowest = || FloorPlane::level(up, lowest_joint_height(capture, up, frames.clone(), joints), FloorFit::Lowest);
    match fit {
        FloorFit::Lowest => lowest(),
        FloorFit::Stance => fit_stance(capture, up, frames.clone(), metres_per_unit, joints).unwrap_or_else(lowest),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tilted_plane_through_points_is_recovered() {
        let u = DVec3::Y;
        let (e1, e2) = horizontal_basis(u);
        let pts: Vec<DVec3> = (0..20)
            .map(|i| {
                let (x, y) = (i as f64 * 0.3, (i % 5) as f64 * 0.2);
                e1 * x + e2 * y + u * (0.1 + 0.02 * x - 0.01 * y)
            })
            .collect();
        let (a, b, c) = fit_plane(&pts, u, e1, e2).unwrap();
        assert!((a - 0.1).abs() < 1e-9 && (b - 0.02).abs() < 1e-9 && (c + 0.01).abs() < 1e-9, "{a} {b} {c}");
        let raw = u - b * e1 - c * e2;
        let plane = FloorPlane { normal: raw.normalize(), offset: a / raw.length(), fit: FloorFit::Stance, stance_points: 20 };
        for p in &pts {
            assert!(plane.height_of(*p).abs() < 1e-9);
        }
        let up = UpAxis { axis: mocapsim_bvh::Axis::Y, negative: false };
        assert!((plane.height_under(DVec3::new(0.0, 5.0, 0.0), up) - 0.1).abs() < 1e-9);
    }
}
