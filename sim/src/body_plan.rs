//! Which rigid bodies stand for a capture, where each joint's reference point sits on them,
//! and how they are linked — before any physics object exists.
//!
//! - `independent`: a sphere at every joint.
//! - `skeleton` and `constrained`: a sphere at every root (and at every joint whose position
//!   channels move it relative to its parent) and a capsule for every bone, from
//!   the parent joint `a` to the joint `b`. The capsule's frame is `a`'s frame (so its target
//!   orientation is `a`'s world rotation) and its origin is the bone's midpoint. The body of
//!   joint `b` is that capsule; `b`'s reference point is the capsule's end at `b`.
//! - `constrained` adds a link at every joint `a` between the body carrying `a`'s point and each
//!   capsule starting there: spherical, or fixed when `a` is locked or has no rotation channels
//!   (the capture says it never rotates).
//!
//! **Zero-length bones** (a joint sitting on its parent, like CMU's LHipJoint, LowerBack or
//! LeftShoulder) get no body: a capsule of length zero would be a degenerate body with no
//! orientation to track. Such a joint lives on the body its parent's point lives on; its
//! reference point (and so its error) is that point, which is exactly where the capture puts
//! it. A mass given for it is added as a point mass there, so the paper's zombie masses keep
//! their meaning.

use crate::anthropometry::{Segment, segment_masses};
use crate::config::{BodyModel, ControllerKind, DEFAULT_SEGMENT_MASS};
use crate::prepared::PreparedCapture;
use crate::setup::{ConfigError, RunSetup};
use glam::Vec3;

/// With the `pd` controller tracking every body, a body whose target never comes within this
/// fraction of the figure's height of the floor cannot touch it (its tracking error is below a
/// millimetre, a scaled velocity moves it by centimetres), so it gets no ground collider and
/// collision detection skips it. Under the paper's law, or with uncontrolled or locked joints,
/// bodies leave their targets and every body collides.
pub const GROUND_MARGIN: f64 = 0.25;

/// Under the `torque` controller, a root sphere's inertia is that of a sphere of this
/// fraction of the figure's height (about a pelvis's).
pub const ROOT_INERTIA_FRACTION: f64 = 0.08;

/// Bones shorter than this fraction of the figure's height count as zero-length.
pub const ZERO_LENGTH_FRACTION: f64 = 1e-3;

/// The collision and inertia shape of a body, in its local frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BodyShape {
    /// A sphere centred on the body's origin.
    Sphere {
        /// Radius.
        radius: f32,
    },
    /// A capsule from `-half` to `+half`.
    Capsule {
        /// The vector from the midpoint to the end at the body's joint.
        half: Vec3,
        /// Radius.
        radius: f32,
    },
}

/// One rigid body.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySpec {
    /// The joint this is the body of.
    pub joint: usize,
    /// For a capsule, the joint it starts from (the bone's parent joint); `None` for a sphere.
    pub base: Option<usize>,
    /// Shape.
    pub shape: BodyShape,
    /// Mass of the shape itself.
    pub shape_mass: f64,
    /// Point masses added at the body's joint end by zero-length joints living on it.
    pub extra_mass: f64,
    /// Whether the controller drives it.
    pub controlled: bool,
    /// Whether it has a collider for the ground (see [`GROUND_MARGIN`]).
    pub ground_contact: bool,
    /// The radius of the sphere whose inertia a sphere body has (its collision radius, but
    /// for the `torque` controller's root: a pelvis-sized [`ROOT_INERTIA_FRACTION`] of the
    /// figure's height, since it carries the pelvis's mass and is turned by joint torques).
    pub inertia_radius: f32,
    /// A heel: a ball collider of the body's radius at this point of the body frame (the
    /// `torque` controller's feet, whose bone runs from the ankle to the toe and so would
    /// stand on its toe alone; see [`heel_point`]).
    pub heel: Option<Vec3>,
}

impl BodySpec {
    /// Total mass.
    pub fn mass(&self) -> f64 {
        self.shape_mass + self.extra_mass
    }

    /// Weight of the joint end in the centre of mass: COM = (1 − w)·P(base) + w·P(joint).
    pub fn tip_weight(&self) -> f64 {
        match self.shape {
            BodyShape::Sphere { .. } => 1.0,
            BodyShape::Capsule { .. } => (0.5 * self.shape_mass + self.extra_mass) / self.mass(),
        }
    }

    /// The centre of mass in the body frame.
    pub fn local_com(&self) -> Vec3 {
        match self.shape {
            BodyShape::Sphere { .. } => Vec3::ZERO,
            BodyShape::Capsule { half, .. } => half * (2.0 * self.tip_weight() - 1.0) as f32,
        }
    }

    /// The point of the body's joint in the body frame.
    pub fn joint_point(&self) -> Vec3 {
        match self.shape {
            BodyShape::Sphere { .. } => Vec3::ZERO,
            BodyShape::Capsule { half, .. } => half,
        }
    }
}

/// Two bodies joined at a joint point (constrained model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkSpec {
    /// The body carrying the joint's point.
    pub parent: usize,
    /// The capsule starting at the joint.
    pub child: usize,
    /// The joint where they meet.
    pub joint: usize,
    /// The joint point in the parent body's frame.
    pub parent_anchor: Vec3,
    /// The joint point in the child body's frame.
    pub child_anchor: Vec3,
    /// Welded instead of spherical.
    pub fixed: bool,
}

/// Where a joint's reference point sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefPoint {
    /// The body.
    pub body: usize,
    /// The point in the body's frame.
    pub local: Vec3,
}

/// The bodies, links and reference points for one capture and model.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyPlan {
    /// The bodies, in joint order.
    pub bodies: Vec<BodySpec>,
    /// The links (empty unless constrained).
    pub links: Vec<LinkSpec>,
    /// Each joint's reference point.
    pub reference: Vec<RefPoint>,
    /// The body of each joint, `None` for zero-length joints.
    pub body_of_joint: Vec<Option<usize>>,
}

impl BodyPlan {
    /// Plans the bodies for `capture` under `setup`. Fails when a joint without a body of its
    /// own is named where a body is needed (uncontrolled, velocity scales).
    pub fn new(capture: &PreparedCapture, setup: &RunSetup) -> Result<BodyPlan, ConfigError> {
        let n = capture.joint_count();
        let scale = setup.space.scale;
        let radius = setup.body_radius as f32;
        let min_len = ZERO_LENGTH_FRACTION * setup.figure_height;
        let merged = |j: usize| capture.parent[j].is_some() && !capture.floating[j] && capture.bone_offset[j].length() * scale < min_len;
        let mut bodies: Vec<BodySpec> = Vec::new();
        let mut body_of_joint = vec![None; n];
        let mut reference = Vec::with_capacity(n);
        // Parents precede children, so a joint's parent point is known when it is reached.
        #[expect(clippy::needless_range_loop, reason = "`j` indexes the capture's joint tables and the plan's together")]
        for j in 0..n {
            let mass = setup.joints[j].mass;
            if merged(j) {
                let parent = capture.parent[j].expect("merged joints have a parent");
                let host: RefPoint = reference[parent];
                let owner = &capture.names[bodies[host.body].joint];
                let no_body = |key: &str| ConfigError::Invalid {
                    key: key.to_string(),
                    message: format!(
                        "joint `{}` has no body of its own: it sits on `{}` (a zero-length bone) and moves with the body of `{owner}`; name `{owner}` instead",
                        capture.names[j], capture.names[parent]
                    ),
                };
                if !setup.joints[j].controlled {
                    return Err(no_body("uncontrolled"));
                }
                if setup.scales.iter().any(|s| s.joint == j) {
                    return Err(no_body("scale"));
                }
                if let Some(m) = mass {
                    bodies[host.body].extra_mass += m;
                }
                reference.push(host);
                continue;
            }
            let base = match setup.model {
                BodyModel::Independent => None,
                BodyModel::Skeleton | BodyModel::Constrained if capture.floating[j] => None,
                BodyModel::Skeleton | BodyModel::Constrained => capture.parent[j],
            };
            let shape = match base {
                None => BodyShape::Sphere { radius },
                Some(_) => BodyShape::Capsule { half: (capture.bone_offset[j] * scale * 0.5).as_vec3(), radius },
            };
            let ground_contact = needs_ground(capture, setup, base.unwrap_or(j), j);
            let inertia_radius = match (base, setup.torque.is_some()) {
                (None, true) => (ROOT_INERTIA_FRACTION * setup.figure_height) as f32,
                _ => radius,
            };
            let spec = BodySpec {
                joint: j,
                base,
                shape,
                shape_mass: mass.unwrap_or(DEFAULT_SEGMENT_MASS),
                extra_mass: 0.0,
                controlled: setup.joints[j].controlled,
                ground_contact,
                inertia_radius,
                heel: None,
            };
            body_of_joint[j] = Some(bodies.len());
            reference.push(RefPoint { body: bodies.len(), local: spec.joint_point() });
            bodies.push(spec);
        }
        let links = if setup.model == BodyModel::Constrained {
            bodies
                .iter()
                .enumerate()
                .filter_map(|(child, b)| {
                    let a = b.base?;
                    let host = reference[a];
                    let child_anchor = match b.shape {
                        BodyShape::Capsule { half, .. } => -half,
                        BodyShape::Sphere { .. } => Vec3::ZERO,
                    };
                    let fixed = setup.joints[a].locked || !capture.has_rotation[a];
                    Some(LinkSpec { parent: host.body, child, joint: a, parent_anchor: host.local, child_anchor, fixed })
                })
                .collect()
        } else {
            Vec::new()
        };
        if let Some(torque) = &setup.torque {
            anthropometric_masses(&mut bodies, capture, setup, torque.body_mass);
            for b in bodies.iter_mut() {
                b.heel = heel_point(b, capture, setup);
            }
        }
        Ok(BodyPlan { bodies, links, reference, body_of_joint })
    }

    /// The body at the capture's root joint (joint 0).
    pub fn root_body(&self) -> Option<usize> {
        self.body_of_joint.first().copied().flatten()
    }
}

/// Gives every body whose mass the configuration leaves open its de Leva share of
/// `body_mass` (see [`crate::anthropometry`]); a mass given in `[masses]` replaces its body's
/// share (so it adds to or takes from the figure), and point masses of zero-length joints add.
fn anthropometric_masses(bodies: &mut [BodySpec], capture: &PreparedCapture, setup: &RunSetup, body_mass: f64) {
    let classes: Vec<(Segment, f64)> = bodies
        .iter()
        .map(|b| {
            let named = b.base.unwrap_or(b.joint);
            let length = match b.shape {
                BodyShape::Capsule { half, .. } => 2.0 * f64::from(half.length()),
                // A root sphere stands for the pelvis: it takes a trunk share of its size.
                BodyShape::Sphere { .. } => 2.0 * f64::from(b.inertia_radius),
            };
            (Segment::of_joint(&capture.names[named]), length)
        })
        .collect();
    let shares = segment_masses(&classes, body_mass);
    let floor = MIN_BODY_MASS_FRACTION * body_mass;
    for (b, m) in bodies.iter_mut().zip(shares) {
        if setup.joints[b.joint].mass.is_none() {
            b.shape_mass = m.max(floor);
        }
    }
}

/// Where a foot's heel is, in the foot body's frame: the point on the floor under its ankle
/// at the frame where the ankle is lowest (the foot flat in stance). Only for the first foot
/// segment below the shank (its bone starts at a joint of the foot class whose parent is not
/// one), and only with a ground.
pub fn heel_point(body: &BodySpec, capture: &PreparedCapture, setup: &RunSetup) -> Option<Vec3> {
    let ground = setup.ground?;
    let ankle = body.base?;
    let is_foot = |j: usize| Segment::of_joint(&capture.names[j]) == Segment::Foot;
    if !is_foot(ankle) || capture.parent[ankle].is_some_and(is_foot) {
        return None;
    }
    let floor = ground.floor;
    let k = setup
        .frames
        .clone()
        .min_by(|&a, &b| floor.height_of(capture.positions(a)[ankle]).total_cmp(&floor.height_of(capture.positions(b)[ankle])))?;
    let p = capture.positions(k);
    let heel = p[ankle] - floor.height_of(p[ankle]) * floor.normal;
    let origin = (p[ankle] + p[body.joint]) * 0.5;
    let local = capture.rotations(k)[ankle].inverse() * ((heel - origin) * setup.space.scale);
    Some(local.as_vec3())
}

/// The lightest body the anthropometric split makes, as a fraction of the figure's mass:
/// Rapier's solver holds links between bodies of mass ratios up to a few hundred.
pub const MIN_BODY_MASS_FRACTION: f64 = 0.001;

/// Whether the body spanning joints `a` to `b` may touch the ground (see [`GROUND_MARGIN`]).
fn needs_ground(capture: &PreparedCapture, setup: &RunSetup, a: usize, b: usize) -> bool {
    let Some(ground) = setup.ground else { return false };
    // Only `pd` holds every body on its target; `torque` lets the figure fall.
    let tracked = setup.params.controller == ControllerKind::Pd && setup.joints.iter().all(|j| j.controlled && !j.locked);
    if !tracked {
        return true;
    }
    let up = setup.space.up.vector();
    let reach = GROUND_MARGIN * setup.figure_height / setup.space.scale;
    let lowest = setup
        .frames
        .clone()
        .map(|k| {
            let p = capture.positions(k);
            p[a].dot(up).min(p[b].dot(up))
        })
        .fold(f64::INFINITY, f64::min);
    lowest - ground.floor_units < reach
}
