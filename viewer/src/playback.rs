//! The data the viewer draws: a whole simulated run plus the mocap it follows.
//!
//! This is the interface between the simulator and the viewer. Everything is
//! in a Y-up render space, in metres.

use glam::Vec3;

use crate::forces::RunForces;

/// Everything the viewer draws for a whole run, in a Y-up render space, metres.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Playback {
    /// Seconds per frame.
    pub frame_time: f64,
    /// File frame number of index 0 (frames are numbered as in the BVH file, 0-based).
    pub first_frame: usize,
    /// Name of each mocap joint; index = joint id.
    pub joint_names: Vec<String>,
    /// (parent joint, child joint) pairs for the ghost skeleton bones.
    pub bones: Vec<(usize, usize)>,
    /// `[frame][joint]` mocap joint positions.
    pub ghost: Vec<Vec<Vec3>>,
    /// `[frame][body]` simulated bodies.
    pub bodies: Vec<Vec<PlacedShape>>,
    /// Joint selected when body `i` is clicked.
    pub body_joint: Vec<usize>,
    /// `[frame][joint]` squared position error (BVH units²).
    pub sq_error: Vec<Vec<f32>>,
    /// Index of the last frame before the run diverged (the run stops there), if it did.
    pub diverged_at: Option<usize>,
    /// Ground plane height (Y); `None` = no ground.
    pub floor_height: Option<f32>,
    /// The run's residual and ground forces per frame; `None` when the simulator gave none.
    pub forces: Option<RunForces>,
    /// Per joint, its own mass (kg) in the run: its bone's, a compound branch's, or a point mass
    /// set on a joint without a body (`None`: such a joint adds none); empty when the simulator
    /// gave none.
    pub joint_masses: Vec<Option<f64>>,
    /// The figure's root joint, which "follow root" follows: the capture's root, or the joint
    /// a ground-level mover root carries (the mover stays on the floor, apart from the figure).
    pub root_joint: usize,
}

/// One simulated rigid body's collision shape placed where the body is at one frame, in render
/// space (the simulator's [`mocapsim_sim::BodyShape`] is the same shape in the body's own frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlacedShape {
    /// A sphere.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
    },
    /// A capsule: the set of points within `radius` of segment `a`–`b`.
    Capsule {
        /// First end of the core segment.
        a: Vec3,
        /// Second end of the core segment.
        b: Vec3,
        /// Radius.
        radius: f32,
    },
}

impl PlacedShape {
    /// The shape as a capsule segment (a sphere is a capsule with `a == b`).
    pub fn segment(&self) -> (Vec3, Vec3, f32) {
        match *self {
            PlacedShape::Sphere { center, radius } => (center, center, radius),
            PlacedShape::Capsule { a, b, radius } => (a, b, radius),
        }
    }

    /// Points whose bounding box contains the shape (for camera framing).
    pub fn extent_points(&self) -> [Vec3; 2] {
        let (a, b, r) = self.segment();
        let r = Vec3::splat(r);
        [a.min(b) - r, a.max(b) + r]
    }
}

impl Playback {
    /// Number of frames in the run.
    pub fn num_frames(&self) -> usize {
        self.ghost.len().max(self.bodies.len())
    }

    /// Frame number as written in the BVH file for frame `index`.
    pub fn frame_number(&self, index: usize) -> usize {
        self.first_frame + index
    }

    /// Index of file frame `frame`, if the playback has it.
    pub fn index_of_frame(&self, frame: usize) -> Option<usize> {
        let index = frame.checked_sub(self.first_frame)?;
        (index < self.num_frames()).then_some(index)
    }

    /// Mean squared error over joints at frame `index` (`None` if absent or no joints).
    pub fn mean_sq_error(&self, index: usize) -> Option<f32> {
        let row = self.sq_error.get(index)?;
        if row.is_empty() {
            return None;
        }
        Some(row.iter().sum::<f32>() / row.len() as f32)
    }

    /// Squared error of `joint` at frame `index`.
    pub fn joint_sq_error(&self, index: usize, joint: usize) -> Option<f32> {
        self.sq_error.get(index)?.get(joint).copied()
    }

    /// Name of `joint`, or a placeholder if the index is out of range.
    pub fn joint_name(&self, joint: usize) -> &str {
        self.joint_names.get(joint).map(String::as_str).unwrap_or("<unknown joint>")
    }

    /// Checks that all per-frame tables agree with each other and that every index is in range.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.frame_time.is_finite() && self.frame_time > 0.0) {
            return Err(format!("frame time must be a positive number of seconds, got {}", self.frame_time));
        }
        let frames = self.num_frames();
        if frames == 0 {
            return Err("the playback has no frames".into());
        }
        let joints = self.joint_names.len();
        check_rows("ghost", &self.ghost, frames, Some(joints))?;
        check_rows("sq_error", &self.sq_error, frames, Some(joints))?;
        check_rows("bodies", &self.bodies, frames, Some(self.body_joint.len()))?;
        for &(p, c) in &self.bones {
            if p >= joints || c >= joints {
                return Err(format!("bone ({p}, {c}) refers to a joint outside 0..{joints}"));
            }
        }
        if !self.joint_masses.is_empty() && self.joint_masses.len() != joints {
            return Err(format!("joint_masses has {} entries for {joints} joints", self.joint_masses.len()));
        }
        if self.root_joint >= joints.max(1) {
            return Err(format!("root_joint {} is outside 0..{joints}", self.root_joint));
        }
        if let Some(&j) = self.body_joint.iter().find(|&&j| j >= joints) {
            return Err(format!("body_joint refers to joint {j}, outside 0..{joints}"));
        }
        if let Some(f) = &self.forces
            && f.frames.len() != frames
        {
            return Err(format!("forces has {} frames, expected {frames}", f.frames.len()));
        }
        if let Some(d) = self.diverged_at
            && d >= frames
        {
            return Err(format!("diverged_at = {d} is past the last frame index {}", frames - 1));
        }
        Ok(())
    }
}

/// Checks a `[frame][item]` table has `frames` rows of `width` items each.
fn check_rows<T>(name: &str, rows: &[Vec<T>], frames: usize, width: Option<usize>) -> Result<(), String> {
    if rows.len() != frames {
        return Err(format!("{name} has {} frames, expected {frames}", rows.len()));
    }
    if let Some(width) = width
        && let Some((i, row)) = rows.iter().enumerate().find(|(_, r)| r.len() != width)
    {
        return Err(format!("{name} frame {i} has {} entries, expected {width}", row.len()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> Playback {
        Playback {
            frame_time: 1.0 / 30.0,
            first_frame: 10,
            joint_names: vec!["root".into(), "tip".into()],
            bones: vec![(0, 1)],
            ghost: vec![vec![Vec3::ZERO, Vec3::Y]; 3],
            bodies: vec![vec![PlacedShape::Capsule { a: Vec3::ZERO, b: Vec3::Y, radius: 0.1 }]; 3],
            body_joint: vec![1],
            sq_error: vec![vec![1.0, 3.0]; 3],
            diverged_at: None,
            floor_height: Some(0.0),
            forces: None,
            joint_masses: vec![None, Some(2.5)],
            root_joint: 0,
        }
    }

    #[test]
    fn valid_playback_passes_and_reports_errors() {
        let p = tiny();
        assert_eq!(p.validate(), Ok(()));
        assert_eq!(p.num_frames(), 3);
        assert_eq!(p.frame_number(2), 12);
        assert_eq!(p.index_of_frame(12), Some(2));
        assert_eq!(p.index_of_frame(9), None);
        assert_eq!(p.index_of_frame(13), None);
        assert_eq!(p.mean_sq_error(0), Some(2.0));
        assert_eq!(p.joint_sq_error(1, 1), Some(3.0));
        assert_eq!(p.joint_sq_error(5, 1), None);
    }

    #[test]
    fn inconsistent_playbacks_are_rejected() {
        let mut p = tiny();
        p.bones.push((0, 7));
        assert!(p.validate().unwrap_err().contains("bone"));

        let mut p = tiny();
        p.ghost[1].pop();
        assert!(p.validate().unwrap_err().contains("ghost frame 1"));

        let mut p = tiny();
        p.diverged_at = Some(3);
        assert!(p.validate().unwrap_err().contains("diverged_at"));

        let mut p = tiny();
        p.joint_masses.push(None);
        assert!(p.validate().unwrap_err().contains("joint_masses"));
        let mut p = tiny();
        p.root_joint = 2;
        assert!(p.validate().unwrap_err().contains("root_joint"));

        let mut p = tiny();
        p.forces = Some(RunForces { frames: vec![None; 2], ..Default::default() });
        assert!(p.validate().unwrap_err().contains("forces"));

        let mut p = tiny();
        p.frame_time = 0.0;
        assert!(p.validate().is_err());
    }
}
