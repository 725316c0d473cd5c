//! Asymmetric scaling for the pose-tracking `pd` controller.
//!
//! The paper scales a body's target velocity (Eq. 3): "a harder snap between the right knee
//! and foot". A controller that tracks poses would simply pull a body with a scaled velocity
//! back onto the capture, so under `pd` a scale on a body makes its bone *turn* `Kvc·Kv` times
//! as fast relative to its parent: the joint at the bone's base follows the integral of its
//! scaled local angular velocity, `L̃(f) = L̃(f−1)·(L(f−1)⁻¹·L(f))^s`, and a scaled root
//! translates `s` times as fast. Forward kinematics on those rotations gives the targets, so
//! they stay a consistent skeleton (the links need not fight them) and nothing drifts away
//! when a scale lasts the whole capture.

use glam::{DQuat, DVec3};

/// The scaled pose of a capture, built frame by frame.
#[derive(Debug, Clone)]
pub struct ScaledMotion {
    parent: Vec<Option<usize>>,
    /// The capture's local rotations and root positions at the previous frame.
    last_local: Vec<DQuat>,
    last_root: Vec<DVec3>,
    /// The scaled local rotations and root positions at the previous frame.
    local: Vec<DQuat>,
    root: Vec<DVec3>,
    started: bool,
    /// Scaled world positions and rotations of the latest frame.
    pub positions: Vec<DVec3>,
    /// See `positions`.
    pub rotations: Vec<DQuat>,
}

impl ScaledMotion {
    /// For a hierarchy given by each joint's parent (parents precede children).
    pub fn new(parent: Vec<Option<usize>>) -> Self {
        let n = parent.len();
        ScaledMotion {
            parent,
            last_local: vec![DQuat::IDENTITY; n],
            last_root: vec![DVec3::ZERO; n],
            local: vec![DQuat::IDENTITY; n],
            root: vec![DVec3::ZERO; n],
            started: false,
            positions: Vec::with_capacity(n),
            rotations: Vec::with_capacity(n),
        }
    }

    /// Takes the capture's next world pose; `scale[j]` is the factor on joint `j`'s turning
    /// (its translation for a root). Fills `positions` and `rotations`.
    pub fn advance(&mut self, positions: &[DVec3], rotations: &[DQuat], scale: &[f64]) {
        let n = self.parent.len();
        self.positions.clear();
        self.rotations.clear();
        for j in 0..n {
            let (local, translation) = match self.parent[j] {
                Some(p) => (rotations[p].inverse() * rotations[j], rotations[p].inverse() * (positions[j] - positions[p])),
                None => (rotations[j], positions[j]),
            };
            let s = scale[j];
            if !self.started {
                self.local[j] = local;
                self.root[j] = translation;
            } else if s == 1.0 {
                let step = (self.last_local[j].inverse() * local).normalize();
                self.local[j] = (self.local[j] * step).normalize();
                self.root[j] += translation - self.last_root[j];
            } else {
                let step = (self.last_local[j].inverse() * local).normalize();
                let step = if step.w < 0.0 { -step } else { step };
                let (axis, angle) = step.to_axis_angle();
                let scaled = if angle.abs() < 1e-15 { DQuat::IDENTITY } else { DQuat::from_axis_angle(axis, angle * s) };
                self.local[j] = (self.local[j] * scaled).normalize();
                self.root[j] += (translation - self.last_root[j]) * s;
            }
            self.last_local[j] = local;
            self.last_root[j] = translation;
            let (p, q) = match self.parent[j] {
                Some(pa) => {
                    let t = rotations[pa].inverse() * (positions[j] - positions[pa]);
                    (self.positions[pa] + self.rotations[pa] * t, (self.rotations[pa] * self.local[j]).normalize())
                }
                None => (self.root[j], self.local[j]),
            };
            self.positions.push(p);
            self.rotations.push(q);
        }
        self.started = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-bone arm whose elbow bends at a constant rate.
    fn arm(angle: f64) -> (Vec<DVec3>, Vec<DQuat>) {
        let shoulder = DQuat::IDENTITY;
        let elbow = DQuat::from_rotation_z(angle);
        (vec![DVec3::ZERO, DVec3::X, DVec3::X + elbow * DVec3::X], vec![shoulder, elbow, elbow])
    }

    #[test]
    fn a_scaled_joint_turns_faster_and_a_unit_scale_changes_nothing() {
        let parent = vec![None, Some(0), Some(1)];
        let mut unit = ScaledMotion::new(parent.clone());
        let mut fast = ScaledMotion::new(parent);
        for f in 0..10 {
            let (p, r) = arm(0.05 * f as f64);
            unit.advance(&p, &r, &[1.0; 3]);
            fast.advance(&p, &r, &[1.0, 1.5, 1.0]);
            for (simulated, captured) in unit.positions.iter().zip(&p) {
                assert!(simulated.distance(*captured) < 1e-12);
            }
            let bent = fast.rotations[1].to_axis_angle().1;
            assert!((bent - 1.5 * 0.05 * f as f64).abs() < 1e-9, "{bent}");
            // Bone lengths are the capture's.
            assert!((fast.positions[2].distance(fast.positions[1]) - 1.0).abs() < 1e-12);
        }
    }
}
