//! The simulation's configuration: one serde type shared by the CLI, scenario files and the
//! library. Every field has a default, so an empty scenario is the `simulate` default.

use mocapsim_bvh::{PositionChannels, TPosePolicy, UpAxis};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Which rigid bodies stand for the capture (paper, section 1 and Table 1).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BodyModel {
    /// One sphere per joint, at the joint; the reference point is its centre.
    Independent,
    /// One capsule per bone, from the parent joint to the joint, plus a sphere for each root;
    /// the reference point is the capsule's end at the joint.
    Skeleton,
    /// The skeleton with each capsule linked to its parent body by a spherical joint at the
    /// shared joint point (a fixed joint where the joint is locked).
    #[default]
    Constrained,
}

impl BodyModel {
    /// `independent`, `skeleton` or `constrained`.
    pub fn name(self) -> &'static str {
        match self {
            BodyModel::Independent => "independent",
            BodyModel::Skeleton => "skeleton",
            BodyModel::Constrained => "constrained",
        }
    }
}

/// The control law that drives each body.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ControllerKind {
    /// The paper's proportional velocity law, Eq. 2: `F = Kf·m·(v*(f+1) − v(f))` at the centre
    /// of mass, no torque.
    Paper,
    /// mocapsim's default: gravity-compensated PD tracking of the body's position and
    /// orientation with acceleration feed-forward (see [`crate::controller`]).
    #[default]
    Pd,
    /// Joint torques only (equal and opposite on the two bodies of each link), pushed by the
    /// ground, with an optional residual wrench on the root (see [`crate::torque`]). Needs the
    /// constrained model.
    Torque,
}

impl ControllerKind {
    /// `paper`, `pd` or `torque`.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Paper => "paper",
            ControllerKind::Pd => "pd",
            ControllerKind::Torque => "torque",
        }
    }

    /// True for the laws that push bodies by tracking targets with per-body PD terms (`pd`,
    /// and `torque`, which turns the same per-body accelerations into joint torques).
    pub fn tracks_pose(self) -> bool {
        matches!(self, ControllerKind::Pd | ControllerKind::Torque)
    }
}

/// How the floor under a capture is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FloorFit {
    /// A level floor at the capture's lowest joint position (the `pd` and `paper` default).
    Lowest,
    /// A plane, tilted if need be, through the positions where the feet stand still (the
    /// `torque` default; see [`crate::floor`]).
    Stance,
}

impl FloorFit {
    /// `lowest` or `stance`.
    pub fn name(self) -> &'static str {
        match self {
            FloorFit::Lowest => "lowest",
            FloorFit::Stance => "stance",
        }
    }
}

/// Asymmetric scaling of one body's target velocity (paper, Eq. 3), optionally over a range
/// of frames.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KvScale {
    /// The BVH joint whose body is scaled.
    pub joint: String,
    /// The factor `Kv(j, f)`.
    pub kv: f64,
    /// First and last file frame numbers (inclusive); the whole capture when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frames: Option<[usize; 2]>,
}

/// Everything a simulation run needs besides the capture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    /// The body model.
    pub model: BodyModel,
    /// The control law.
    pub controller: ControllerKind,
    /// The controller's velocity gain (1/s); `None` takes the controller's default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kf: Option<f64>,
    /// The symmetric velocity scale `Kvc`; `None` takes 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kvc: Option<f64>,
    /// Points of the central difference ∇(n), odd, 3–19; `None` takes the controller's default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub order: Option<usize>,
    /// The `pd` controller's position gain (1/s²); `None` takes `kf²/4` (critical damping).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kp: Option<f64>,
    /// Metres per BVH unit. `None` guesses from the figure's height; `1` simulates in BVH
    /// units (then `gravity` is in units/s²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unit_scale: Option<f64>,
    /// Gravity's magnitude along the down direction, in m/s² (units/s² at `unit_scale = 1`).
    pub gravity: f64,
    /// The capture's up axis; `None` guesses it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub up: Option<UpAxis>,
    /// A ground plane with friction under the capture (on by default).
    pub ground: bool,
    /// The ground's friction coefficient.
    pub friction: f64,
    /// The floor height in BVH units along the up axis; `None` estimates it from the lowest
    /// joint positions of the capture.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor: Option<f64>,
    /// First and last file frame numbers to simulate (inclusive); the whole motion when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frames: Option<[usize; 2]>,
    /// Physics substeps per frame (Rapier's solver iterations). `None` (the default) adapts
    /// them per frame so that no bone turns more than 0.05 rad per substep, which keeps
    /// linked bodies within a millimetre of each other even where a capture jumps.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub substeps: Option<usize>,
    /// Joints whose bodies get no controller force (under-controlling, paper 1.2).
    pub uncontrolled: Vec<String>,
    /// Joints where the two bodies meeting there are welded by a fixed joint.
    pub locked: Vec<String>,
    /// Per-body masses by joint name (every other body has mass 1).
    pub masses: BTreeMap<String, f64>,
    /// Asymmetric velocity scales `Kv(j, f)`.
    pub scale: Vec<KvScale>,
    /// How the capture's position channels are read.
    pub position_channels: PositionChannels,
    /// Whether a leading T-pose frame is dropped.
    pub tpose: TPosePolicy,
    /// How the floor is found when `floor` is not given; `None` takes the controller's
    /// default (`stance` for `torque`, `lowest` otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor_fit: Option<FloorFit>,
    /// `torque` only: a residual force and torque on the root body keep its balance (on by
    /// default); off, only joint torques, gravity and the ground move the figure.
    pub residual: bool,
    /// `torque` only: the figure's total mass in kg, split over the bodies by de Leva's (1996)
    /// segment fractions (where `masses` gives none).
    pub body_mass: f64,
    /// `torque` only: the largest joint torque any link may apply, feed-forward and motor
    /// feedback together (N·m in metres; a locked link's lock is not limited); `None`: no
    /// limit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<f64>,
    /// `torque` only: per-joint torque limits (N·m) by the name of the joint where the link
    /// sits; they override `torque_limit` there.
    pub max_torque: BTreeMap<String, f64>,
    /// `torque` only: the standard deviation (seconds) of the Gaussian that smooths the
    /// capture's targets before the feed-forward is computed (a 1 mm jitter at 120 fps is a
    /// 3 g acceleration); `None` takes [`TORQUE_DEFAULT_SMOOTHING`]; 0 turns it off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_smoothing: Option<f64>,
    /// A `tuned.json` whose parameters fill in what a scenario file leaves out (resolved by
    /// [`crate::Scenario::load`], relative to the scenario's folder; ignored by runs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub params: Option<std::path::PathBuf>,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            model: BodyModel::default(),
            controller: ControllerKind::default(),
            kf: None,
            kvc: None,
            order: None,
            kp: None,
            unit_scale: None,
            gravity: DEFAULT_GRAVITY,
            up: None,
            ground: true,
            friction: DEFAULT_FRICTION,
            floor: None,
            frames: None,
            substeps: None,
            uncontrolled: Vec::new(),
            locked: Vec::new(),
            masses: BTreeMap::new(),
            scale: Vec::new(),
            position_channels: PositionChannels::default(),
            tpose: TPosePolicy::default(),
            floor_fit: None,
            residual: true,
            body_mass: DEFAULT_BODY_MASS,
            torque_limit: None,
            max_torque: BTreeMap::new(),
            target_smoothing: None,
            params: None,
        }
    }
}

/// The controller parameters after defaults are applied.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControlParams {
    /// The law.
    pub controller: ControllerKind,
    /// Velocity gain (1/s).
    pub kf: f64,
    /// Symmetric velocity scale.
    pub kvc: f64,
    /// Central-difference points.
    pub order: usize,
    /// Position gain (1/s²), used by `pd` only.
    pub kp: f64,
}

impl ControlParams {
    /// The defaults for a controller and body model, for a capture stepped every `frame_time`
    /// seconds: the paper's tuned Table 1 values for `paper` (their Kvc converted per-frame
    /// velocities to per-second, so Kvc = 1 here), and for `pd` a Kf of 60/s, lowered on
    /// slow captures to 0.75 × the frame rate so the per-frame loop stays well damped (it is
    /// stable only for `Kf·h < 1.66` with `Kp = Kf²/4`).
    pub fn defaults(controller: ControllerKind, model: BodyModel, frame_time: f64) -> ControlParams {
        let (kf, order) = match (controller, model) {
            (ControllerKind::Paper, BodyModel::Independent) => (98.5331, 5),
            (ControllerKind::Paper, BodyModel::Skeleton) => (32.5875, 5),
            (ControllerKind::Paper, BodyModel::Constrained) => (24.1933, 3),
            (ControllerKind::Pd | ControllerKind::Torque, _) => (PD_DEFAULT_KF.min(PD_MAX_KF_PER_FPS / frame_time), 3),
        };
        ControlParams { controller, kf, kvc: DEFAULT_KVC, order, kp: critical_kp(kf) }
    }
}

/// The position gain that damps the `pd` loop critically for a velocity gain `kf`:
/// `Kp = Kf²/4`, the default wherever `kp` is not given (runs, the tuner's `tuned.json`).
pub fn critical_kp(kf: f64) -> f64 {
    kf * kf / 4.0
}

/// Gravity's default magnitude (m/s²).
pub const DEFAULT_GRAVITY: f64 = 9.81;

/// The ground's default friction coefficient.
pub const DEFAULT_FRICTION: f64 = 1.0;

/// The default symmetric velocity scale `Kvc` (the capture's own velocities).
pub const DEFAULT_KVC: f64 = 1.0;

/// The mass of a body that [`SimConfig::masses`] does not name (`pd` and `paper`; `torque`
/// splits [`SimConfig::body_mass`] instead).
pub const DEFAULT_SEGMENT_MASS: f64 = 1.0;

/// The `pd` controller's default velocity gain (1/s).
pub const PD_DEFAULT_KF: f64 = 60.0;

/// The largest default `pd` gain as a multiple of the frame rate.
pub const PD_MAX_KF_PER_FPS: f64 = 0.75;

/// The default figure mass of the `torque` controller (kg).
pub const DEFAULT_BODY_MASS: f64 = 70.0;

/// The default target smoothing of the `torque` controller (seconds): a Gaussian of 35 ms
/// standard deviation (half power at 3.8 Hz) cuts the second-difference noise of a 120 fps
/// capture by well over an order of magnitude, so the link motors stop chasing it. With the
/// 960 Hz physics rate, against 480 Hz and 1/60 s: the stance feet of the shared walks skate
/// about half as much (02_01 0.78 against 1.44 mm per frame; 12_01 1.11 against 1.91) and the
/// residual falls by a third to a half, for a mean joint error up to 2 mm higher (01_01 4.5 →
/// 6.2 mm; docs/results.md, section 6).
pub const TORQUE_DEFAULT_SMOOTHING: f64 = 0.035;

impl SimConfig {
    /// The controller parameters for a capture stepped every `frame_time` seconds, with the
    /// controller's defaults filling what is unset.
    pub fn control_params(&self, frame_time: f64) -> ControlParams {
        let d = ControlParams::defaults(self.controller, self.model, frame_time);
        let kf = self.kf.unwrap_or(d.kf);
        ControlParams {
            controller: self.controller,
            kf,
            kvc: self.kvc.unwrap_or(d.kvc),
            order: self.order.unwrap_or(d.order),
            kp: self.kp.unwrap_or(critical_kp(kf)),
        }
    }

    /// The floor fit in force: the configured one, or the controller's default.
    pub fn floor_fit(&self) -> FloorFit {
        self.floor_fit.unwrap_or(if self.controller == ControllerKind::Torque { FloorFit::Stance } else { FloorFit::Lowest })
    }

    /// The target smoothing in force (seconds; 0 for controllers other than `torque`).
    pub fn target_smoothing(&self) -> f64 {
        match self.controller {
            ControllerKind::Torque => self.target_smoothing.unwrap_or(TORQUE_DEFAULT_SMOOTHING),
            _ => 0.0,
        }
    }
}
