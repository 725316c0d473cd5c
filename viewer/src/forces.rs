//! The forces the viewer draws for a run: the controller's external force (for `torque`, the
//! root's residual) at the root and the ground's reaction at the feet, per frame, as arrows and
//! as shares of the body weight M·g.

use glam::Vec3;

/// Length of the arrow of a force equal to the body weight M·g, in figure heights.
pub const WEIGHT_ARROW_HEIGHTS: f32 = 0.5;

/// A simulated joint within this height (m) of the floor is a foot on it, for the ground arrow.
pub const FEET_NEAR_FLOOR: f32 = 0.05;

/// The two forces of one simulated frame, in render axes (Y up).
///
/// The forces are in the simulator's units (newtons when it simulates in metres), the same
/// units as [`RunForces::weight`]; the anchors are render-space points, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameForces {
    /// The external force the controller applied, summed over bodies.
    pub residual: Vec3,
    /// Where the residual is drawn: the simulated root joint.
    pub root: Vec3,
    /// The ground's reaction force on the figure.
    pub ground: Vec3,
    /// Where the ground reaction is drawn: the mean of the simulated joints near the floor, or
    /// the lowest simulated joint when none is.
    pub feet: Vec3,
}

/// A run's forces, frame by frame, and the scale to draw them at.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunForces {
    /// The figure's weight M·g, in the forces' units.
    pub weight: f32,
    /// The figure's height, metres: the vertical extent of the capture's joints at the first
    /// frame.
    pub figure_height: f32,
    /// Whether the viewer shows the arrows unless told otherwise (runs of the `torque` law).
    pub shown_by_default: bool,
    /// One entry per playback frame; `None` for the first (the initial pose: no step yet).
    pub frames: Vec<Option<FrameForces>>,
}

/// Which force an arrow shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForceKind {
    /// The controller's external force at the root.
    Residual,
    /// The ground's reaction at the feet.
    Ground,
}

/// One force arrow in render space: from the point the force acts on to its tip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arrow {
    /// Which force it shows (sets its colour).
    pub kind: ForceKind,
    /// The point the force acts on.
    pub tail: Vec3,
    /// The arrow's tip.
    pub tip: Vec3,
}

/// The segment of the arrow of `force` acting at `anchor`: from `anchor` along `force`, as long
/// as [`WEIGHT_ARROW_HEIGHTS`] · `figure_height` when `|force|` equals `weight`. `None` when
/// the weight or height is not a positive number or the tip is not finite.
pub fn arrow_segment(force: Vec3, anchor: Vec3, weight: f32, figure_height: f32) -> Option<(Vec3, Vec3)> {
    if !(weight.is_finite() && weight > 0.0 && figure_height.is_finite() && figure_height > 0.0) {
        return None;
    }
    let tip = anchor + force * (WEIGHT_ARROW_HEIGHTS * figure_height / weight);
    (anchor.is_finite() && tip.is_finite()).then_some((anchor, tip))
}

/// Where the ground reaction is drawn among `joints` (render space): the mean of those within
/// [`FEET_NEAR_FLOOR`] of the floor at height `floor`, or the lowest joint when none is (or
/// there is no floor). `None` without joints.
pub fn feet_anchor(joints: &[Vec3], floor: Option<f32>) -> Option<Vec3> {
    let near: Vec<Vec3> = floor.map_or_else(Vec::new, |h| joints.iter().copied().filter(|p| p.y - h < FEET_NEAR_FLOOR).collect());
    if near.is_empty() {
        return joints.iter().copied().min_by(|a, b| a.y.total_cmp(&b.y));
    }
    Some(near.iter().sum::<Vec3>() / near.len() as f32)
}

impl RunForces {
    /// The external force at frame `index`, % of the body weight.
    pub fn residual_pct(&self, index: usize) -> Option<f64> {
        let f = self.frames.get(index).copied().flatten()?;
        Some(f64::from(f.residual.length()) / f64::from(self.weight) * 100.0)
    }

    /// The ground reaction along up at frame `index`, % of the body weight (the share of the
    /// weight the ground carried).
    pub fn ground_pct(&self, index: usize) -> Option<f64> {
        let f = self.frames.get(index).copied().flatten()?;
        Some(f64::from(f.ground.y) / f64::from(self.weight) * 100.0)
    }

    /// The arrows of frame `index` (none for a frame without forces).
    pub fn arrows(&self, index: usize) -> Vec<Arrow> {
        let Some(f) = self.frames.get(index).copied().flatten() else {
            return Vec::new();
        };
        [(ForceKind::Residual, f.residual, f.root), (ForceKind::Ground, f.ground, f.feet)]
            .into_iter()
            .filter_map(|(kind, force, anchor)| {
                let (tail, tip) = arrow_segment(force, anchor, self.weight, self.figure_height)?;
                Some(Arrow { kind, tail, tip })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn forces() -> RunForces {
        let frame = FrameForces {
            residual: Vec3::new(35.0, 0.0, 0.0),
            root: Vec3::new(0.0, 1.0, 0.0),
            ground: Vec3::new(0.0, 630.0, 70.0),
            feet: Vec3::new(0.1, 0.0, 0.0),
        };
        RunForces { weight: 700.0, figure_height: 1.6, shown_by_default: true, frames: vec![None, Some(frame)] }
    }

    #[test]
    fn shares_of_the_weight_are_per_frame_and_absent_before_the_first_step() {
        let f = forces();
        assert_eq!(f.residual_pct(0), None);
        assert!((f.residual_pct(1).expect("residual") - 5.0).abs() < 1e-9);
        assert!((f.ground_pct(1).expect("ground") - 90.0).abs() < 1e-9, "along up only");
        assert_eq!(f.ground_pct(2), None);
    }

    #[test]
    fn the_ground_arrow_stands_between_the_feet_on_the_floor_or_at_the_lowest_joint() {
        let joints = [Vec3::new(0.0, 1.0, 0.0), Vec3::new(-0.2, 0.04, 0.0), Vec3::new(0.2, 0.02, 0.2), Vec3::new(0.0, 0.5, 0.0)];
        let between = feet_anchor(&joints, Some(0.0)).expect("anchor");
        assert!(between.distance(Vec3::new(0.0, 0.03, 0.1)) < 1e-6, "{between}");
        // In the air (or without a floor): the lowest joint.
        assert_eq!(feet_anchor(&joints, Some(-1.0)), Some(joints[2]));
        assert_eq!(feet_anchor(&joints, None), Some(joints[2]));
        assert_eq!(feet_anchor(&[], Some(0.0)), None);
    }

    #[test]
    fn each_frame_has_a_residual_and_a_ground_arrow_at_their_anchors() {
        let f = forces();
        assert!(f.arrows(0).is_empty());
        let arrows = f.arrows(1);
        assert_eq!(arrows.len(), 2);
        assert_eq!((arrows[0].kind, arrows[0].tail), (ForceKind::Residual, Vec3::new(0.0, 1.0, 0.0)));
        // 5 % of the weight → 5 % of half the figure's height.
        assert!(arrows[0].tip.distance(Vec3::new(0.04, 1.0, 0.0)) < 1e-6, "{}", arrows[0].tip);
        assert_eq!((arrows[1].kind, arrows[1].tail), (ForceKind::Ground, Vec3::new(0.1, 0.0, 0.0)));
        assert!(arrows[1].tip.distance(Vec3::new(0.1, 0.72, 0.08)) < 1e-6, "{}", arrows[1].tip);
    }
}
