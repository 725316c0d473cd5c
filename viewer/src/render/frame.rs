//! What one rendered picture shows: a camera plus the bodies and ghost of one frame.

use glam::Vec3;

use crate::camera::OrbitCamera;
use crate::forces::Arrow;
use crate::playback::{PlacedShape, Playback};

/// Radius of a ghost joint sphere, metres (also used for picking ghost joints).
pub const GHOST_JOINT_RADIUS: f32 = 0.035;
/// Radius of a ghost bone capsule, metres.
pub const GHOST_BONE_RADIUS: f32 = 0.012;

/// The contents of one rendered picture.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneFrame {
    /// Camera to render from.
    pub camera: OrbitCamera,
    /// Simulated bodies, drawn opaque.
    pub bodies: Vec<PlacedShape>,
    /// Joint each body belongs to (for highlighting); may be shorter than `bodies`.
    pub body_joint: Vec<usize>,
    /// Mocap joint positions, drawn as translucent spheres.
    pub ghost_joints: Vec<Vec3>,
    /// (parent, child) ghost joints joined by translucent bones; bad indices are skipped.
    pub bones: Vec<(usize, usize)>,
    /// Height of the ground grid, or `None` for no grid.
    pub floor_height: Option<f32>,
    /// Joint drawn highlighted, together with its bodies.
    pub highlight_joint: Option<usize>,
    /// Force arrows (residual, ground reaction), drawn with the ghost so they show through
    /// the bodies.
    pub arrows: Vec<Arrow>,
}

impl SceneFrame {
    /// Frame `index` of `playback` seen from `camera` (empty parts if `index` is out of range).
    pub fn from_playback(playback: &Playback, index: usize, camera: OrbitCamera) -> SceneFrame {
        SceneFrame {
            camera,
            bodies: playback.bodies.get(index).cloned().unwrap_or_default(),
            body_joint: playback.body_joint.clone(),
            ghost_joints: playback.ghost.get(index).cloned().unwrap_or_default(),
            bones: playback.bones.clone(),
            floor_height: playback.floor_height,
            highlight_joint: None,
            arrows: Vec::new(),
        }
    }

    /// Returns the frame with the force arrows of frame `index` of `playback` (none if the
    /// playback has no forces).
    pub fn with_forces(mut self, playback: &Playback, index: usize) -> SceneFrame {
        self.arrows = playback.forces.as_ref().map_or_else(Vec::new, |f| f.arrows(index));
        self
    }

    /// Points that bound everything drawn (grid and force arrows excluded).
    pub fn points(&self) -> Vec<Vec3> {
        let mut pts: Vec<Vec3> = self.bodies.iter().flat_map(|b| b.extent_points()).collect();
        pts.extend(self.ghost_joints.iter().copied());
        pts
    }

    /// Returns the frame with its camera fitted to the frame's contents at `aspect`.
    pub fn framed(mut self, aspect: f32) -> SceneFrame {
        let pts = self.points();
        self.camera.frame_scene(pts, aspect);
        self
    }
}
