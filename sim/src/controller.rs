//! The control laws: what force and torque each body gets for one frame.
//!
//! **`paper`** (Eq. 1–2): `F = Kf·m·(v*(f+1) − v(f))` at the centre of mass, no torque, where
//! `v*` is the body's target velocity from the ∇(n) central difference, scaled by `Kvc·Kv`.
//! Under gravity it lags by `g/Kf` and its error grows with the capture's length.
//!
//! **`pd`** (the default): per body, with `h` the frame time, `k` the physics substeps per
//! frame, targets `x*` (centre of mass) and `q*` (orientation) from the capture and `v_c` the
//! ∇(n) central-difference velocity,
//!
//! ```text
//! a_ff  = 2·(x*(f+1) − x*(f) − h·v_c(f)) / h²                acceleration feed-forward
//! v_ref = Kvc·Kv·v_c(f) − (h/2k)·a_ff                         velocity the integrator carries
//! F     = m·(a_ff + Kp·(x*(f) − x) + Kf·(v_ref − v) − g)      PD + gravity compensation
//! ```
//!
//! and the same for orientation with the rotation steps `Δ₋ = log(q*(f)·q*(f−1)⁻¹)` and
//! `Δ₊ = log(q*(f+1)·q*(f)⁻¹)`: `ω_c = (Δ₊ + Δ₋)/2h`, `α_ff = (Δ₊ − Δ₋)/h²`,
//! `ω_ref = ω_c − (h/2k)·α_ff`,
//! `τ = I·(α_ff + Kp·log(q*(f)·q⁻¹) + Kf·(ω_ref − ω))`.
//!
//! Under this law a velocity scale `Kvc·Kv ≠ 1` scales how fast a body's bone turns relative
//! to its parent instead of its target velocity (see [`crate::ScaledMotion`]).
//!
//! Rapier moves a body by `h·v + (k+1)/2k·a·h²` over a frame of `k` substeps under a constant
//! force, so with `Kv = Kvc = 1` these feed-forward terms carry a free body that starts on its
//! target along it (exactly for k = 1 and n = 3); the PD terms only correct what the links, the
//! ground and the capture's noise add. The error therefore stays flat over a capture instead of
//! accumulating (paper, Fig. 2). `Kp` defaults to `Kf²/4` (critical damping). Torques are
//! computed-torque (the body's gyroscopic terms are cancelled, so Rapier's gyroscopic forces
//! are off for bodies this law turns). A target that turns more than 90° in one frame is a
//! glitch of the capture (twist flips of CMU's finger bases do this); its feed-forward is
//! capped there and the feedback catches up.

use crate::config::{ControlParams, ControllerKind};
use glam::{Quat, Vec3};

/// A body's target at one frame, in simulation units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyTarget {
    /// Centre of mass.
    pub com: Vec3,
    /// Centre-of-mass velocity from the capture (∇(n)), unscaled.
    pub velocity: Vec3,
    /// The velocity scale `Kvc·Kv(j, f)` at this frame.
    pub scale: f32,
    /// Orientation.
    pub rotation: Quat,
}

impl BodyTarget {
    /// The scaled target velocity `Kvc·Kv·v`.
    pub fn scaled_velocity(&self) -> Vec3 {
        self.velocity * self.scale
    }
}

/// A body's simulated state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyState {
    /// Centre of mass.
    pub com: Vec3,
    /// Centre-of-mass velocity.
    pub velocity: Vec3,
    /// Orientation.
    pub rotation: Quat,
    /// Angular velocity (world).
    pub angular_velocity: Vec3,
}

/// The targets around one step, from frame `f` to `f+1`.
#[derive(Debug, Clone, Copy)]
pub struct StepTargets<'a> {
    /// Frame f−1.
    pub prev: &'a BodyTarget,
    /// Frame f.
    pub current: &'a BodyTarget,
    /// Frame f+1.
    pub next: &'a BodyTarget,
}

/// Largest rotation per frame taken at face value for feed-forward.
pub const MAX_STEP_ROTATION: f32 = std::f32::consts::FRAC_PI_2;

/// The rotation step from `from` to `to` as a rotation vector, with its angle mapped so that
/// Rapier's rotation update over `k` substeps of `h/k` at a constant angular velocity
/// `step/h` lands on `to` (each substep turns by `2·atan(|ω|·h/2k)`), and capped at
/// [`MAX_STEP_ROTATION`].
pub fn rotation_step(from: Quat, to: Quat, k: u32) -> Vec3 {
    let (axis, angle) = shortest(to * from.inverse()).to_axis_angle();
    if angle.abs() < 1e-12 || !axis.is_finite() {
        return Vec3::ZERO;
    }
    let angle = angle.min(MAX_STEP_ROTATION);
    let k = k as f32;
    axis * (2.0 * k * (angle / (2.0 * k)).tan())
}

/// The angular velocity that turns `from` into `to` over one frame of `h` (one substep).
pub fn step_angular_velocity(from: Quat, to: Quat, h: f32) -> Vec3 {
    rotation_step(from, to, 1) / h
}

/// The same rotation with a non-negative real part (the short way round).
fn shortest(q: Quat) -> Quat {
    if q.w < 0.0 { -q } else { q }
}

/// The rotation vector (axis × angle) of the shortest rotation taking `from` to `to`.
pub fn rotation_error(from: Quat, to: Quat) -> Vec3 {
    shortest(to * from.inverse()).to_scaled_axis()
}

/// The rotation steps into and out of the current frame (see [`rotation_step`]).
fn rotation_steps(t: StepTargets<'_>, k: u32) -> (Vec3, Vec3) {
    (rotation_step(t.prev.rotation, t.current.rotation, k), rotation_step(t.current.rotation, t.next.rotation, k))
}

/// A configured control law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller {
    params: ControlParams,
    /// Gravity acceleration vector (simulation units/s², pointing down).
    gravity: Vec3,
    /// Frame time, seconds.
    h: f32,
}

impl Controller {
    /// The law for `params` under `gravity`, stepping `h` seconds per frame.
    pub fn new(params: ControlParams, gravity: Vec3, h: f32) -> Self {
        Controller { params, gravity, h }
    }

    /// True when the law commands torques on each body directly (so the body's gyroscopic
    /// forces are cancelled). The `torque` law keeps them: it turns bodies through joint
    /// torques that include the gyroscopic term.
    pub fn turns_bodies(&self) -> bool {
        self.params.controller == ControllerKind::Pd
    }

    /// Force on the centre of mass for the step from `f` to `f+1`, taken in `k` substeps.
    pub fn force(&self, mass: f32, state: &BodyState, t: StepTargets<'_>, k: u32) -> Vec3 {
        let kf = self.params.kf as f32;
        match self.params.controller {
            ControllerKind::Paper => kf * mass * (t.next.scaled_velocity() - state.velocity),
            ControllerKind::Pd | ControllerKind::Torque => {
                let h = self.h;
                let kp = self.params.kp as f32;
                let v_c = t.current.velocity;
                let a_ff = 2.0 * (t.next.com - t.current.com - h * v_c) / (h * h);
                let v_ref = t.current.scaled_velocity() - h / (2 * k) as f32 * a_ff;
                mass * (a_ff + kp * (t.current.com - state.com) + kf * (v_ref - state.velocity) - self.gravity)
            }
        }
    }

    /// The feed-forward part of [`Controller::angular_acceleration`] alone (the `torque` law
    /// leaves the orientation feedback to its link motors), and the target angular velocity
    /// over the step.
    pub fn angular_feed_forward(&self, t: StepTargets<'_>, k: u32) -> (Vec3, Vec3) {
        let (back, ahead) = rotation_steps(t, k);
        ((ahead - back) / (self.h * self.h), ahead / self.h)
    }

    /// Angular acceleration to command for the step in `k` substeps (multiply by the world
    /// inertia for the torque); zero for laws that do not turn bodies.
    pub fn angular_acceleration(&self, state: &BodyState, t: StepTargets<'_>, k: u32) -> Vec3 {
        match self.params.controller {
            ControllerKind::Paper => Vec3::ZERO,
            ControllerKind::Pd | ControllerKind::Torque => {
                let h = self.h;
                let (back, ahead) = rotation_steps(t, k);
                let alpha_ff = (ahead - back) / (h * h);
                let w_c = (ahead + back) / (2.0 * h);
                let w_ref = w_c - h / (2 * k) as f32 * alpha_ff;
                let kf = self.params.kf as f32;
                let kp = self.params.kp as f32;
                alpha_ff + kp * rotation_error(state.rotation, t.current.rotation) + kf * (w_ref - state.angular_velocity)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_angular_velocity_matches_rapiers_rotation_update() {
        let h = 1.0 / 120.0;
        let from = Quat::from_rotation_y(0.3);
        let to = Quat::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.2) * from;
        let w = step_angular_velocity(from, to, h);
        // Rapier: q' = normalize((w·h/2, 1)·q).
        let half = w * (h * 0.5);
        let q = (Quat::from_xyzw(half.x, half.y, half.z, 1.0) * from).normalize();
        let v = Vec3::new(0.3, -1.2, 0.8);
        assert!((q * v).distance(to * v) < 1e-5, "{}", (q * v).distance(to * v));
    }

    #[test]
    fn rotation_steps_are_capped_for_glitches() {
        let step = rotation_step(Quat::IDENTITY, Quat::from_rotation_x(3.0), 1);
        assert!((step.x - 2.0 * (MAX_STEP_ROTATION / 2.0).tan()).abs() < 1e-5, "{step}");
    }

    #[test]
    fn rotation_error_takes_the_short_way() {
        let a = Quat::from_rotation_z(3.0);
        let b = Quat::from_rotation_z(-3.0);
        let e = rotation_error(a, b);
        assert!((e.z - (2.0 * std::f32::consts::PI - 6.0)).abs() < 1e-5, "{e}");
    }
}
