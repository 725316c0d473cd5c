//! The `torque` controller: a figure moved by joint torques alone (and, when allowed, a
//! residual wrench on its root), pushed by the ground.
//!
//! Each frame:
//! 1. every body's needed acceleration is the `pd` law's (feed-forward from the smoothed
//!    capture plus PD feedback on its position and orientation, see [`crate::controller`]),
//!    so body `i` needs the force `P_i = m_i·(a_i − g)` and the torque
//!    `T_i = I_i·α_i + ω_i × I_i·ω_i` besides gravity;
//! 2. the whole figure's need `(Σ P_i, Σ T_i + (x_i − x_root) × P_i)` is split between the
//!    ground contacts of the simulated bodies (inside their friction cones) and a residual on
//!    the root, minimising the residual ([`contact_split`]);
//! 3. a leaf-to-root Newton–Euler pass turns the needs and the planned contact forces into
//!    one torque per link ([`newton_euler`]), cut to the joint's torque limit;
//! 4. each link's torque is applied to its child and the opposite to its parent; the root
//!    gets the residual the pass leaves it, or nothing with `residual = false`.
//!
//! The links' constraint forces and the ground's contact forces are Rapier's own; no body but
//! a root gets an external force or torque.

pub mod contact_split;
pub mod newton_euler;

use crate::body_plan::{BodyPlan, BodyShape, TOE_RADIUS_FRACTION};
use crate::setup::RunSetup;
use contact_split::{ContactPoint, SplitProblem, split_wrench};
use glam::DVec3;
use newton_euler::{BodyNeed, LinkGeometry, joint_wrenches};

/// A body end within this distance (metres, scaled with the figure) of the ground counts as
/// touching it, or about to: a figure that the residual holds where a hovering capture puts it
/// would otherwise never land (CMU 131_01: 1 cm leaves 74 % of the weight to the residual,
/// 3 cm 11 %).
pub const CONTACT_TOLERANCE: f64 = 0.03;

/// A contact is planned only where the capture stands too: the same point of the target pose
/// within this distance (m) of the ground…
pub const TARGET_CONTACT_HEIGHT: f64 = 0.05;

/// …and moving slower than this (m/s). Otherwise the ground is not asked to carry anything
/// there (a trailing toe would be pressed into the floor and never lift).
pub const TARGET_CONTACT_SPEED: f64 = 0.5;

/// In a frame where no body end passes the contact test (its simulated point within
/// [`CONTACT_TOLERANCE`] of the ground, the capture's within the two limits above), the plan
/// falls back to every end of a foot body (one with a heel or a toe tip) within this distance
/// (m, scaled with the figure as the others are) of the ground in the simulation and in the
/// capture…
///
/// A capture's stance can hide from those limits: a running foot's short stance is blurred
/// into its swing by the target smoothing (CMU 141_02's planted feet move 0.2–0.9 m/s in the
/// smoothed targets), and a capture's floor is not one height (141_02's third stance stands
/// 3–4 cm above the fitted floor, so the figure's foot hovers there with the capture's and
/// fails the simulated 3 cm). Left to the residual, those frames held the figure up: 51 % of
/// the weight on 141_02. Offered as contacts, the legs push the figure onto the ground there
/// instead (5.1 %; docs/results.md, section 6). Only where nothing passes, so a walk whose
/// stance the test sees in every frame (02_01, 12_01) keeps its plan; and only feet: offered
/// any body end, the Daz rigs' shins (their feet are leaves) tripped martial_04's harder kick
/// (55.7 mm error, 122 % residual, against 8.7 mm and 10.5 % without the fallback).
pub const FALLBACK_CONTACT_HEIGHT: f64 = 0.1;

/// …and moving slower than this (m/s, scaled with the figure) in the capture: below a running
/// swing foot's speed.
pub const FALLBACK_CONTACT_SPEED: f64 = 3.0;

/// What the law applied in one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueStep {
    /// Force and torque to apply to each body.
    pub controls: Vec<(DVec3, DVec3)>,
    /// Each link's torque (on its child).
    pub link_torques: Vec<DVec3>,
    /// Whether each link's torque was cut to its limit.
    pub limited: Vec<bool>,
}

/// The ground as the contact search sees it (simulation units).
#[derive(Debug, Clone, Copy)]
struct Ground {
    normal: DVec3,
    height: f64,
    friction: f64,
    tolerance: f64,
}

/// The configured law for one run.
#[derive(Debug, Clone)]
pub struct TorqueLaw {
    residual: bool,
    links: Vec<LinkGeometry>,
    ground: Option<Ground>,
    radius: f64,
    weight: f64,
    height: f64,
    root: usize,
    target_height: f64,
    target_speed: f64,
    fallback_height: f64,
    fallback_speed: f64,
}

/// A body's transform: origin and orientation (simulation coordinates). One body's, not a
/// whole skeleton's like [`mocapsim_bvh::Pose`].
pub type BodyTransform = (DVec3, glam::DQuat);

impl TorqueLaw {
    /// The law for `plan` under `setup`, for a figure of `total_mass` (simulation units).
    pub fn new(plan: &BodyPlan, setup: &RunSetup, total_mass: f64) -> TorqueLaw {
        let torque = setup.torque.as_ref();
        let links = plan
            .links
            .iter()
            .map(|l| LinkGeometry {
                parent: l.parent,
                child: l.child,
                point: DVec3::ZERO,
                limit: torque.and_then(|t| t.max_torque[l.joint]),
                actuated: setup.joints[l.joint].controlled && plan.bodies[l.child].controlled,
            })
            .collect();
        let length_unit = setup.figure_height / 1.7;
        TorqueLaw {
            residual: torque.is_none_or(|t| t.residual),
            links,
            ground: setup.ground.map(|g| Ground {
                normal: g.normal.as_dvec3(),
                height: f64::from(g.height),
                friction: f64::from(g.friction),
                tolerance: CONTACT_TOLERANCE * length_unit,
            }),
            radius: setup.body_radius,
            weight: total_mass * setup.gravity.max(1e-9),
            height: setup.figure_height,
            root: plan.root_body().unwrap_or(0),
            target_height: TARGET_CONTACT_HEIGHT * length_unit,
            target_speed: TARGET_CONTACT_SPEED * length_unit,
            fallback_height: FALLBACK_CONTACT_HEIGHT * length_unit,
            fallback_speed: FALLBACK_CONTACT_SPEED * length_unit,
        }
    }

    /// Link `l`'s torque limit (N·m), if it has one.
    pub fn link_limit(&self, l: usize) -> Option<f64> {
        self.links[l].limit
    }

    /// The points where bodies with a ground collider touch the ground: each capsule end,
    /// heel, toe tip or sphere whose surface is within [`CONTACT_TOLERANCE`] of the plane (in a
    /// fallback frame, a foot's ends within [`FALLBACK_CONTACT_HEIGHT`]), projected onto it.
    /// `poses[i]` is body `i`'s (origin, rotation).
    /// A point counts only where the capture's pose stands there too (see
    /// [`TARGET_CONTACT_HEIGHT`]); where no point passes, the feet's points near the ground in
    /// both that move slower than [`FALLBACK_CONTACT_SPEED`] count (see
    /// [`FALLBACK_CONTACT_HEIGHT`]). `targets[i]` and `next_targets[i]` are body
    /// `i`'s target poses at this frame and the next, `dt` the frame time.
    pub fn contact_points(
        &self,
        plan: &BodyPlan,
        poses: &[BodyTransform],
        targets: &[BodyTransform],
        next_targets: &[BodyTransform],
        dt: f64,
    ) -> Vec<ContactPoint> {
        let Some(g) = self.ground else { return Vec::new() };
        let at = |pose: &BodyTransform, end: DVec3| pose.0 + pose.1 * end;
        let (mut standing, mut fallback) = (Vec::new(), Vec::new());
        for (i, b) in plan.bodies.iter().enumerate().filter(|(_, b)| b.ground_contact) {
            let (origin, rotation) = poses[i];
            let own = match b.shape {
                BodyShape::Capsule { half, .. } => vec![half, -half],
                BodyShape::Sphere { .. } => vec![glam::Vec3::ZERO],
            };
            // Each end with the radius of the shape there: the toe tip's ball is smaller.
            let mut ends: Vec<(DVec3, f64)> =
                own.into_iter().chain(b.branches.iter().map(|br| br.end)).map(|p| (p.as_dvec3(), self.radius)).collect();
            ends.extend(b.heel.map(|h| (h.as_dvec3(), self.radius)));
            ends.extend(b.toe.map(|t| (t.as_dvec3(), self.radius * f64::from(TOE_RADIUS_FRACTION))));
            for &(end, radius) in &ends {
                let p = origin + rotation * end;
                let gap = g.normal.dot(p) - g.height - radius;
                let target = at(&targets[i], end);
                let target_gap = g.normal.dot(target) - g.height - radius;
                let target_speed = (at(&next_targets[i], end) - target).length() / dt;
                let contact = ContactPoint { body: i, point: p - (gap + radius) * g.normal };
                if gap < g.tolerance && target_gap < self.target_height && target_speed < self.target_speed {
                    standing.push(contact);
                } else if (b.heel.is_some() || b.toe.is_some())
                    && gap < self.fallback_height
                    && target_gap < self.fallback_height
                    && target_speed < self.fallback_speed
                {
                    fallback.push(contact);
                }
            }
        }
        if standing.is_empty() { fallback } else { standing }
    }

    /// The controls for one frame: `needs` per body, the world point of each link, the
    /// contacts found by [`TorqueLaw::contact_points`].
    pub fn step(&self, needs: &[BodyNeed], link_points: &[DVec3], contacts: &[ContactPoint]) -> TorqueStep {
        let reference = needs[self.root].com;
        let force: DVec3 = needs.iter().map(|b| b.force).sum();
        let torque: DVec3 = needs.iter().map(|b| b.torque + (b.com - reference).cross(b.force)).sum();
        let problem = SplitProblem {
            force,
            torque,
            reference,
            normal: self.ground.map_or(DVec3::Z, |g| g.normal),
            friction: self.ground.map_or(0.0, |g| g.friction),
            weight: self.weight,
            height: self.height,
        };
        let split = split_wrench(&problem, contacts);
        let planned: Vec<(usize, DVec3, DVec3)> = contacts.iter().zip(&split.contact_forces).map(|(c, f)| (c.body, c.point, *f)).collect();
        let links: Vec<LinkGeometry> = self.links.iter().zip(link_points).map(|(l, &point)| LinkGeometry { point, ..*l }).collect();
        let pass = joint_wrenches(needs, &links, &planned);
        let mut controls = vec![(DVec3::ZERO, DVec3::ZERO); needs.len()];
        for (l, t) in links.iter().zip(&pass.link_torques) {
            controls[l.child].1 += *t;
            controls[l.parent].1 -= *t;
        }
        if self.residual {
            for &(body, f, t) in &pass.root_residuals {
                controls[body].0 += f;
                controls[body].1 += t;
            }
        }
        TorqueStep { controls, link_torques: pass.link_torques, limited: pass.limited }
    }
}
