//! Which rigid bodies stand for a capture, where each joint's reference point sits on them,
//! and how they are linked — before any physics object exists.
//!
//! - `independent`: a sphere at every joint.
//! - `skeleton` and `constrained`: a sphere at every root (and at every joint whose position
//!   channels move it relative to its parent) and a capsule for every bone, from
//!   the parent joint `a` to the joint `b`. The capsule's frame is `a`'s frame (so its target
//!   orientation is `a`'s world rotation) and its origin is the bone's midpoint. The body of
//!   joint `b` is that capsule; `b`'s reference point is the capsule's end at `b`.
//! - **Bones that leave one joint share one body.** When joint `a` has several child bones of
//!   non-zero length (a chest with its neck and both collars, a hand with five fingers), one
//!   BVH rotation turns them all, so they are one rigid body: a compound whose first bone is
//!   its capsule (the body's frame, as above) and whose other bones are [`Branch`]es, capsules
//!   from `a`'s point to their own joints. Each of those joints' reference points is its
//!   bone's end on the compound. CMU rigs branch only through zero-length bones, so they have
//!   no compound bodies: each bone there is its own body.
//! - `constrained` adds a link at every joint `a` between the body carrying `a`'s point and the
//!   body starting there: spherical, or fixed when `a` is locked or has no rotation channels
//!   (the capture says it never rotates).
//!
//! **A ground-level mover root** (iClone's `RL_BoneRoot`; see [`crate::mover_root`]) gets no
//! body: the joint it carries starts the figure as a floating joint does, and the mover is
//! measured at that joint's point plus the capture's offset between them.
//!
//! **Zero-length bones** (a joint sitting on its parent, like CMU's LHipJoint, LowerBack or
//! LeftShoulder) get no body: a capsule of length zero would be a degenerate body with no
//! orientation to track. Such a joint lives on the body its parent's point lives on; its
//! reference point (and so its error) is that point, which is exactly where the capture puts
//! it. A mass given for it is added as a point mass there, so the paper's zombie masses keep
//! their meaning.

use crate::anthropometry::{Segment, segment_masses};
use crate::config::{BodyModel, ControllerKind, DEFAULT_SEGMENT_MASS};
use crate::floor::FloorPlane;
use crate::prepared::PreparedCapture;
use crate::setup::{ConfigError, RunSetup};
use glam::{DVec3, Vec3};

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

impl BodyShape {
    /// The sphere's or the capsule's radius (a compound's branches share it).
    pub fn radius(&self) -> f32 {
        match *self {
            BodyShape::Sphere { radius } | BodyShape::Capsule { radius, .. } => radius,
        }
    }
}

/// A further bone of a compound body: a capsule from the body's base joint to `joint`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Branch {
    /// The joint at the bone's end.
    pub joint: usize,
    /// That joint's point in the body frame (the bone starts at [`BodySpec::base_point`]: a
    /// capsule's `-half`, a sphere's centre).
    pub end: Vec3,
    /// Mass of the bone's capsule.
    pub mass: f64,
    /// Point masses added at `end` by zero-length joints living on it.
    pub extra_mass: f64,
}

impl Branch {
    /// The bone's total mass (capsule and point masses).
    pub fn total_mass(&self) -> f64 {
        self.mass + self.extra_mass
    }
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
    /// The other bones leaving `base` (a compound body; empty for most bodies).
    pub branches: Vec<Branch>,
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
    /// A toe tip: a ball collider of [`TOE_RADIUS_FRACTION`] of the body's radius at this point
    /// of the body frame (the
    /// `torque` controller's feet whose bone ends at the ball of the foot, as CMU's `ToeBase`
    /// does, so that they push off from their toes; see [`toe_point`]).
    pub toe: Option<Vec3>,
}

impl BodySpec {
    /// Total mass.
    pub fn mass(&self) -> f64 {
        self.shape_mass + self.extra_mass + self.branches.iter().map(Branch::total_mass).sum::<f64>()
    }

    /// Weight of the joint end in the centre of mass: COM = w_base·P(base) + w·P(joint) +
    /// Σ w_branch·P(branch joint) (see [`BodySpec::base_weight`], [`BodySpec::branch_weight`]).
    pub fn tip_weight(&self) -> f64 {
        match self.shape {
            // A sphere's mass (and its point masses) sit at its centre, the body's joint.
            BodyShape::Sphere { .. } => (self.shape_mass + self.extra_mass) / self.mass(),
            BodyShape::Capsule { .. } => (0.5 * self.shape_mass + self.extra_mass) / self.mass(),
        }
    }

    /// Weight of a branch's end joint in the centre of mass.
    pub fn branch_weight(&self, branch: &Branch) -> f64 {
        (0.5 * branch.mass + branch.extra_mass) / self.mass()
    }

    /// Weight of the base joint in the centre of mass (what the ends leave).
    pub fn base_weight(&self) -> f64 {
        1.0 - self.tip_weight() - self.branches.iter().map(|br| self.branch_weight(br)).sum::<f64>()
    }

    /// The centre of mass in the body frame.
    pub fn local_com(&self) -> Vec3 {
        // Relative to the base point, each branch adds its end's weight.
        let (own, base) = match self.shape {
            BodyShape::Sphere { .. } => (Vec3::ZERO, Vec3::ZERO),
            BodyShape::Capsule { half, .. } => (half * (2.0 * self.tip_weight() - 1.0) as f32, -half),
        };
        self.branches.iter().fold(own, |c, br| c + (br.end - base) * self.branch_weight(br) as f32)
    }

    /// Where the body's bones start in its frame: a capsule's base end, a sphere's centre (a
    /// root whose bones are branches of its body).
    pub fn base_point(&self) -> Vec3 {
        match self.shape {
            BodyShape::Sphere { .. } => Vec3::ZERO,
            BodyShape::Capsule { half, .. } => -half,
        }
    }

    /// Whether the controller tracks the body's orientation: a capsule's, or any body carrying
    /// bones (a sphere's alone is not defined).
    pub fn tracks_orientation(&self) -> bool {
        matches!(self.shape, BodyShape::Capsule { .. }) || !self.branches.is_empty()
    }

    /// Every joint whose point the body carries at a bone's end: a capsule's own, then its
    /// branches'.
    pub fn bone_ends(&self) -> impl Iterator<Item = (usize, Vec3)> + '_ {
        let own = matches!(self.shape, BodyShape::Capsule { .. }).then_some((self.joint, self.joint_point()));
        own.into_iter().chain(self.branches.iter().map(|br| (br.joint, br.end)))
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
    /// The body of each joint, `None` for zero-length joints and a mover root.
    pub body_of_joint: Vec<Option<usize>>,
    /// The figure's root joint: the capture's root (joint 0), or the joint a ground-level mover
    /// root carries (see [`crate::mover_root`]).
    pub root_joint: usize,
}

impl BodyPlan {
    /// Plans the bodies for `capture` under `setup`. Fails when a joint without a body of its
    /// own is named where a body is needed (uncontrolled, velocity scales).
    pub fn new(capture: &PreparedCapture, setup: &RunSetup) -> Result<BodyPlan, ConfigError> {
        let n = capture.joint_count();
        let scale = setup.space.scale;
        let radius = setup.body_radius as f32;
        let min_len = ZERO_LENGTH_FRACTION * setup.figure_height;
        // A mover root's carrier starts the figure, as a floating joint does.
        let floating = |j: usize| capture.floating[j] || setup.mover_carrier == Some(j);
        let merged = |j: usize| capture.parent[j].is_some() && !floating(j) && capture.bone_offset[j].length() * scale < min_len;
        let mut bodies: Vec<BodySpec> = Vec::new();
        let mut body_of_joint = vec![None; n];
        let mut reference = Vec::with_capacity(n);
        // The body whose bones start at each joint (skeleton models): a further bone leaving
        // the same joint joins it as a branch.
        let mut started_at: Vec<Option<usize>> = vec![None; n];
        // Parents precede children, so a joint's parent point is known when it is reached.
        for j in 0..n {
            let mass = setup.joints[j].mass;
            if let (0, Some(carrier)) = (j, setup.mover_carrier) {
                check_mover_root(capture, setup, carrier)?;
                // Its point is set once the carrier's body exists.
                reference.push(RefPoint { body: 0, local: Vec3::ZERO });
                continue;
            }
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
                    add_point_mass(&mut bodies[host.body], host.local, m);
                }
                // Placed once every body exists (see `place_zero_length_joints`).
                reference.push(host);
                continue;
            }
            let base = match setup.model {
                BodyModel::Independent => None,
                BodyModel::Skeleton | BodyModel::Constrained if floating(j) => None,
                BodyModel::Skeleton | BodyModel::Constrained => capture.parent[j],
            };
            if let Some((a, body)) = base.and_then(|a| Some((a, started_at[a]?))) {
                let end = join_as_branch(&mut bodies[body], capture, setup, j)?;
                bodies[body].ground_contact |= needs_ground(capture, setup, a, j);
                body_of_joint[j] = Some(body);
                reference.push(RefPoint { body, local: end });
                continue;
            }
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
                branches: Vec::new(),
                extra_mass: 0.0,
                controlled: setup.joints[j].controlled,
                ground_contact,
                inertia_radius,
                heel: None,
                toe: None,
            };
            // The bones leaving this body's point join it: a capsule's base (its siblings), or in
            // the skeleton models a sphere's own joint (a root or floating joint and its bones).
            match (base, setup.model) {
                (Some(a), _) => started_at[a] = Some(bodies.len()),
                (None, BodyModel::Skeleton | BodyModel::Constrained) => started_at[j] = Some(bodies.len()),
                (None, BodyModel::Independent) => {}
            }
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
        // After the links, which join a zero-length joint's bones at its parent's point.
        place_zero_length_joints(&mut reference, &bodies, &started_at, capture, scale, merged);
        let root_joint = setup.mover_carrier.unwrap_or(0);
        if let Some(carrier) = setup.mover_carrier {
            // The mover is measured at its carrier's point plus the capture's offset
            // (`Simulation` adds it); a mass set for it sits at the carrier.
            reference[0] = reference[carrier];
            if let Some(m) = setup.joints[0].mass {
                let host = reference[carrier];
                add_point_mass(&mut bodies[host.body], host.local, m);
            }
        }
        if let Some(torque) = &setup.torque {
            anthropometric_masses(&mut bodies, capture, setup, torque.body_mass);
            for b in bodies.iter_mut() {
                b.heel = heel_point(b, capture, setup);
                b.toe = toe_point(b, capture, setup);
            }
        }
        Ok(BodyPlan { bodies, links, reference, body_of_joint, root_joint })
    }

    /// Each joint's own mass, the one `[masses]` sets for it: its bone's capsule (or a root
    /// sphere), a compound's branch, or for a joint without a body of its own the point mass
    /// set there; `None` where a bodiless joint adds none.
    pub fn joint_masses(&self, setup: &RunSetup) -> Vec<Option<f64>> {
        let mut out: Vec<Option<f64>> = self.body_of_joint.iter().enumerate().map(|(j, b)| b.map_or(setup.joints[j].mass, |_| None)).collect();
        for b in &self.bodies {
            out[b.joint] = Some(b.shape_mass);
            for br in &b.branches {
                out[br.joint] = Some(br.mass);
            }
        }
        out
    }

    /// The body at the figure's root joint ([`BodyPlan::root_joint`]).
    pub fn root_body(&self) -> Option<usize> {
        self.body_of_joint.get(self.root_joint).copied().flatten()
    }
}

/// Fails when a ground-level mover root is named where a body is needed (it has none: the
/// joint it carries, `carrier`, is the figure's root).
fn check_mover_root(capture: &PreparedCapture, setup: &RunSetup, carrier: usize) -> Result<(), ConfigError> {
    let no_body = |key: &str| ConfigError::Invalid {
        key: key.to_string(),
        message: format!(
            "joint `{}` has no body of its own: it is a ground-level mover under the figure, which `{}` carries; name `{}` instead",
            capture.names[0], capture.names[carrier], capture.names[carrier]
        ),
    };
    if !setup.joints[0].controlled {
        return Err(no_body("uncontrolled"));
    }
    if setup.joints[0].locked {
        return Err(no_body("locked"));
    }
    if setup.scales.iter().any(|s| s.joint == 0) {
        return Err(no_body("scale"));
    }
    Ok(())
}

/// Adds joint `j`'s bone to `body`, the body of the bones leaving `j`'s parent (a compound), and
/// gives the point of `j` in the body frame. Fails when `j` is named apart from the body's own
/// joint (the bones turn together, so they cannot be left limp or scaled one by one).
fn join_as_branch(body: &mut BodySpec, capture: &PreparedCapture, setup: &RunSetup, j: usize) -> Result<Vec3, ConfigError> {
    let from = body.base.unwrap_or(body.joint);
    let (own, from_name) = (&capture.names[body.joint], &capture.names[from]);
    let shared = |key: &str, advice: &str| ConfigError::Invalid {
        key: key.to_string(),
        message: format!(
            "joint `{}` has no body of its own: its bone leaves `{from_name}`, which turns all its bones together, so it is part of the body of `{own}`; {advice}",
            capture.names[j]
        ),
    };
    if setup.joints[j].controlled != body.controlled {
        let mut all: Vec<&str> = body.bone_ends().map(|(k, _)| capture.names[k].as_str()).collect();
        if body.base.is_none() {
            all.insert(0, own);
        }
        all.push(&capture.names[j]);
        return Err(shared("uncontrolled", &format!("name all of {} or none", all.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", "))));
    }
    if setup.scales.iter().any(|s| s.joint == j) {
        return Err(shared("scale", &format!("name `{own}` instead")));
    }
    let end = body.base_point() + (capture.bone_offset[j] * setup.space.scale).as_vec3();
    body.branches.push(Branch { joint: j, end, mass: setup.joints[j].mass.unwrap_or(DEFAULT_SEGMENT_MASS), extra_mass: 0.0 });
    Ok(end)
}

/// Puts the reference point of each zero-length joint with a (short) offset of its own on the
/// body its parent turns, the body of the bones leaving the parent, at that offset from the
/// parent's point: where its parent's rotation puts it, as in the capture and in an export
/// (mass_walk's `Spine_RIGMESH` sits 1.8 mm from its hips). A joint exactly on its parent, or
/// whose parent starts no body, keeps its parent's point (CMU's zero-length bones). Only the
/// measured point moves: links and point masses stay at the parent's point. Parents come
/// first, so a chain of such joints is placed in order.
fn place_zero_length_joints(
    reference: &mut [RefPoint],
    bodies: &[BodySpec],
    started_at: &[Option<usize>],
    capture: &PreparedCapture,
    scale: f64,
    merged: impl Fn(usize) -> bool,
) {
    for j in (0..reference.len()).filter(|&j| merged(j)) {
        let parent = capture.parent[j].expect("merged joints have a parent");
        let offset = capture.bone_offset[j];
        reference[j] = match started_at[parent] {
            Some(body) if offset != glam::DVec3::ZERO => RefPoint { body, local: bodies[body].base_point() + (offset * scale).as_vec3() },
            _ => reference[parent],
        };
    }
}

/// Adds a point mass at `at` (a bone end in `body`'s frame): to the branch ending there, or
/// to the body's own joint end.
fn add_point_mass(body: &mut BodySpec, at: Vec3, mass: f64) {
    match body.branches.iter_mut().find(|br| br.end == at) {
        Some(branch) => branch.extra_mass += mass,
        None => body.extra_mass += mass,
    }
}

/// Gives every body whose mass the configuration leaves open its de Leva share of
/// `body_mass` (see [`crate::anthropometry`]); a mass given in `[masses]` replaces its body's
/// share (so it adds to or takes from the figure), and point masses of zero-length joints add.
fn anthropometric_masses(bodies: &mut [BodySpec], capture: &PreparedCapture, setup: &RunSetup, body_mass: f64) {
    // One share per bone: a compound's bones each take the share they would alone.
    let mut classes: Vec<(Segment, f64)> = Vec::new();
    for b in bodies.iter() {
        let segment = Segment::of_joint(&capture.names[b.base.unwrap_or(b.joint)]);
        let own = match b.shape {
            BodyShape::Capsule { half, .. } => 2.0 * f64::from(half.length()),
            // A root sphere stands for the pelvis: it takes a trunk share of its size.
            BodyShape::Sphere { .. } => 2.0 * f64::from(b.inertia_radius),
        };
        classes.push((segment, own));
        classes.extend(b.branches.iter().map(|br| (segment, f64::from((br.end - b.base_point()).length()))));
    }
    let mut shares = segment_masses(&classes, body_mass).into_iter();
    let floor = MIN_BODY_MASS_FRACTION * body_mass;
    let mut share = || shares.next().expect("a share per bone").max(floor);
    for b in bodies.iter_mut() {
        let own = share();
        if setup.joints[b.joint].mass.is_none() {
            b.shape_mass = own;
        }
        for br in b.branches.iter_mut() {
            let own = share();
            if setup.joints[br.joint].mass.is_none() {
                br.mass = own;
            }
        }
    }
}

/// A foot body's flat-foot pose: the frame where its ankle is lowest (the foot flat in
/// stance), where [`heel_point`] and [`toe_point`] place their balls. Only for the first foot
/// segment below the shank (its bone starts at a joint of the foot class whose parent is not
/// one), and only with a ground.
struct FlatFoot<'a> {
    capture: &'a PreparedCapture,
    floor: FloorPlane,
    scale: f64,
    /// The frame, the ankle (the body's base joint) and the body's own joint.
    frame: usize,
    ankle: usize,
    joint: usize,
}

impl<'a> FlatFoot<'a> {
    fn of(body: &BodySpec, capture: &'a PreparedCapture, setup: &RunSetup) -> Option<FlatFoot<'a>> {
        let floor = setup.ground?.floor;
        let ankle = body.base?;
        let is_foot = |j: usize| Segment::of_joint(&capture.names[j]) == Segment::Foot;
        if !is_foot(ankle) || capture.parent[ankle].is_some_and(is_foot) {
            return None;
        }
        let height = |k: usize| floor.height_of(capture.positions(k)[ankle]);
        let frame = setup.frames.clone().min_by(|&a, &b| height(a).total_cmp(&height(b)))?;
        Some(FlatFoot { capture, floor, scale: setup.space.scale, frame, ankle, joint: body.joint })
    }

    /// Joint positions at the flat-foot frame (file units).
    fn positions(&self) -> &[DVec3] {
        self.capture.positions(self.frame)
    }

    /// A point at the flat-foot frame (file units) in the body's frame (simulation units):
    /// origin at the bone's midpoint, turned as the ankle is.
    fn local(&self, point: DVec3) -> Vec3 {
        let p = self.positions();
        let origin = (p[self.ankle] + p[self.joint]) * 0.5;
        (self.capture.rotations(self.frame)[self.ankle].inverse() * ((point - origin) * self.scale)).as_vec3()
    }
}

/// Where a foot's heel is, in the foot body's frame: the point on the floor under its ankle
/// at the flat-foot frame (the frame where the ankle is lowest, the foot flat in stance). Only
/// for the first foot segment below the shank (its bone starts at a joint of the foot class
/// whose parent is not one), and only with a ground.
pub fn heel_point(body: &BodySpec, capture: &PreparedCapture, setup: &RunSetup) -> Option<Vec3> {
    let foot = FlatFoot::of(body, capture, setup)?;
    let ankle = foot.positions()[foot.ankle];
    Some(foot.local(ankle - foot.floor.height_of(ankle) * foot.floor.normal))
}

/// The radius of a foot's toe-tip ball ([`BodySpec::toe`]) as a fraction of the foot's. A ball
/// as wide as the foot caught the floor in the swing: CMU 131_01's torque figure stumbled
/// (18 mm of penetration, its residual-off run down from 993 frames to 322); at 0.3, 3.4 mm
/// and all 993.
pub const TOE_RADIUS_FRACTION: f32 = 0.3;

/// An End Site shorter than this fraction of its foot bone is a marker, not toes: no toe tip
/// (iClone's, Leeds' and fairmotion's re-exports end their feet with zero-length End Sites).
pub const MIN_TOE_FRACTION: f64 = 0.1;

/// Where a foot's toes end, in the foot body's frame: the toes' length (the End Site OFFSET of
/// the body's joint) ahead of the ball of the foot along the foot's heading, at the frame where
/// the ankle is lowest (the foot flat, as for [`heel_point`]), the tip's ball level with the
/// sole. Only for the first foot segment below the shank (as for the heel), when its joint has
/// no joint below it but an End Site at least [`MIN_TOE_FRACTION`] of the bone long: CMU's foot
/// ends at `ToeBase`, and its End Site is the toes, about half the foot's length further.
/// Without it the foot pushes off from the ball of the foot, which then slides along the floor
/// at every toe-off (02_01: 0.78 mm of skating per frame, 0.4 with the toes; docs/results.md,
/// section 6). Only with a ground. (Posing the End Site as the capture poses the toes at that
/// frame put the tip 1.5 cm under the ball of the foot on 12_01 and 1 cm above it on 02_01.)
pub fn toe_point(body: &BodySpec, capture: &PreparedCapture, setup: &RunSetup) -> Option<Vec3> {
    let toe = body.joint;
    let end = capture.end_site[toe]?;
    if capture.parent.contains(&Some(toe)) || end.length() < MIN_TOE_FRACTION * capture.bone_offset[toe].length() {
        return None;
    }
    let foot = FlatFoot::of(body, capture, setup)?;
    let (p, normal) = (foot.positions(), foot.floor.normal);
    let bone = p[toe] - p[foot.ankle];
    let heading = (bone - bone.dot(normal) * normal).try_normalize()?;
    // The toes lie flat when the foot does: the tip is the toes' length ahead of the ball of
    // the foot along the foot's heading, its ball's bottom level with the foot capsule's.
    let radius = f64::from(body.shape.radius()) / foot.scale;
    Some(foot.local(p[toe] + heading * end.length() - f64::from(1.0 - TOE_RADIUS_FRACTION) * radius * normal))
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
