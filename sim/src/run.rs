//! Whole-capture runs: velocities from the chosen ∇(n), a [`Simulation`] stepped over every
//! frame, and what the caller asked to record.

use crate::config::{BodyModel, ControllerKind, FloorFit, SimConfig};
use crate::cuts::find_cuts;
use crate::metrics::Metrics;
use crate::prepared::PreparedCapture;
use crate::setup::{ConfigError, LengthUnit, RunSetup, Substeps};
use crate::simulation::{BodyPose, FramePhysics, JointFrame, Simulation};
use crate::smoothing::SmoothedMotion;
use glam::{DVec3, Vec3};
use mocapsim_bvh::UpAxis;
use serde::{Serialize, Serializer};

/// What to record besides the metrics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Record {
    /// The squared error of every joint at every frame.
    pub trace: bool,
    /// Every body's pose and every joint's simulated position at every frame.
    pub poses: bool,
    /// Every body's linear and angular momentum at every frame (for force comparisons).
    pub momenta: bool,
}

/// Facts about a run, reported beside its metrics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunInfo {
    /// The body model.
    pub model: BodyModel,
    /// The control law.
    pub controller: ControllerKind,
    /// Velocity gain.
    pub kf: f64,
    /// Velocity scale.
    pub kvc: f64,
    /// Central-difference points.
    pub order: usize,
    /// Position gain (`pd`).
    pub kp: f64,
    /// Simulation units per BVH unit.
    pub unit_scale: f64,
    /// Real metres per BVH unit (for millimetre figures).
    pub metres_per_unit: f64,
    /// The simulation's length unit (not in the JSON, which has always left it to
    /// `unit_scale` and `metres_per_unit`).
    #[serde(skip)]
    pub length_unit: LengthUnit,
    /// Up axis, written `+Y`, `-Z`, ….
    #[serde(serialize_with = "up_label")]
    pub up: UpAxis,
    /// Gravity, simulation units/s².
    pub gravity: f64,
    /// Floor height along up, BVH units (`null` with the ground off).
    pub floor: Option<f64>,
    /// Ground plane height along up, BVH units (one body radius below the floor).
    pub ground_plane: Option<f64>,
    /// Number of rigid bodies.
    pub bodies: usize,
    /// Number of links (spherical + fixed).
    pub links: usize,
    /// Number of fixed links.
    pub fixed_links: usize,
    /// Bodies with a ground collider (only those that come near the floor, see the README).
    pub ground_colliders: usize,
    /// Joints without a body of their own (zero-length bones).
    pub merged_joints: Vec<String>,
    /// The figure's root joint, which gets the residual: the capture's root, or the joint a
    /// ground-level mover root carries.
    pub root_joint: String,
    /// A ground-level mover root (see [`crate::mover_root`]): no body, outside the floor fit
    /// and the plausibility measures, measured at its carrier's point (`null` for most rigs).
    pub mover_root: Option<String>,
    /// First and last file frame numbers simulated.
    pub frame_range: [usize; 2],
    /// Seconds per frame.
    pub frame_time: f64,
    /// Physics substeps per frame: a number, or `adaptive`.
    pub substeps: Substeps,
    /// Mean physics substeps per simulated frame.
    pub mean_substeps: f64,
    /// How the floor was found: `lowest`, `stance`, or `given` (`null` with the ground off).
    pub floor_fit: Option<FloorSource>,
    /// The floor's tilt from level, degrees (`null` with the ground off).
    pub floor_tilt_deg: Option<f64>,
    /// The floor plane's unit normal, file axes (`null` with the ground off).
    pub floor_normal: Option<[f64; 3]>,
    /// The total mass of the bodies (kg when simulating in metres).
    pub body_mass: f64,
    /// `torque`: whether the root got a residual wrench (`null` for the other laws).
    pub residual: Option<bool>,
    /// `torque`: the target smoothing, seconds (`null` for the other laws).
    pub target_smoothing: Option<f64>,
}

/// Where a run's floor came from (`floor_fit` in the metrics JSON).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FloorSource {
    /// A level floor at the capture's lowest joint position.
    Lowest,
    /// A plane through the feet's stance points.
    Stance,
    /// The `floor` setting.
    Given,
}

/// Everything a whole-capture run produced.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The metrics.
    pub metrics: Metrics,
    /// Facts about the run.
    pub info: RunInfo,
    /// File frame numbers of the recorded frames (the first is the initial pose).
    pub frames: Vec<usize>,
    /// `[frame][joint]` squared error (BVH units²), from the second frame on (with `trace`).
    pub trace: Vec<Vec<f32>>,
    /// `[frame][body]` poses, from the first frame on (with `poses`).
    pub poses: Vec<Vec<BodyPose>>,
    /// `[frame][joint]` simulated joint positions, file units (with `poses`).
    pub positions: Vec<Vec<DVec3>>,
    /// `[frame][body]` (linear, angular) momentum, simulation units (with `momenta`).
    pub momenta: Vec<Vec<(Vec3, Vec3)>>,
    /// Masses of the bodies, in body order, and the joint each belongs to.
    pub bodies: Vec<(usize, f64)>,
    /// Each joint's own mass, the one `[masses]` would set (see [`crate::BodyPlan::joint_masses`]).
    pub joint_masses: Vec<Option<f64>>,
    /// `[frame]` ground reaction, external wrench and joint torques, from the second frame on
    /// (with `trace`).
    pub physics: Vec<FramePhysics>,
}

/// Where a run's targets come from: the capture, or its smoothed copy.
struct TargetSource<'a> {
    capture: &'a PreparedCapture,
    smoothed: Option<&'a SmoothedMotion>,
}

impl TargetSource<'_> {
    fn positions(&self, k: usize) -> &[DVec3] {
        self.smoothed.map_or_else(|| self.capture.positions(k), |s| s.positions(k))
    }

    fn rotations(&self, k: usize) -> &[glam::DQuat] {
        self.smoothed.map_or_else(|| self.capture.rotations(k), |s| s.rotations(k))
    }
}

/// Joint velocities (units/s) by the setup's central difference, for every motion frame. A
/// cut (see [`crate::cuts`]) splits the capture into clips, each differenced on its own: no
/// velocity reaches across a jump.
fn joint_velocities(source: &TargetSource<'_>, setup: &RunSetup, cuts: &[usize]) -> Vec<DVec3> {
    let n = source.capture.joint_count();
    let frames = source.capture.frame_count();
    let dt = source.capture.frame_time;
    let mut v = Vec::with_capacity(frames * n);
    let bounds: Vec<usize> = std::iter::once(0).chain(cuts.iter().copied()).chain(std::iter::once(frames)).collect();
    for clip in bounds.windows(2) {
        let (start, len) = (clip[0], clip[1] - clip[0]);
        for k in 0..len {
            for j in 0..n {
                v.push(setup.difference.derivative_with(len, dt, k, |i| source.positions(start + i)[j]));
            }
        }
    }
    v
}

/// Simulates `capture` under `config` from the first to the last frame of its range.
///
/// Stops early (with `metrics.diverged`) when the bodies fly apart. At a cut in the capture
/// (a frame its joints jump into, see [`crate::cuts`]) the bodies are put back on the target,
/// and `metrics.cuts` lists the frame.
///
/// ```
/// use mocapsim_bvh::{Capture, CaptureOptions};
/// use mocapsim_sim::{run, PreparedCapture, Record, SimConfig};
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
/// let capture = PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap());
/// let out = run(&capture, &SimConfig::default(), Record::default()).unwrap();
/// assert!(!out.metrics.diverged);
/// assert_eq!(out.metrics.frames, 111); // frames 2..=112 measured; frame 1 is the start
/// ```
pub fn run(capture: &PreparedCapture, config: &SimConfig, record: Record) -> Result<RunOutput, ConfigError> {
    run_with_progress(capture, config, record, &|_| {})
}

/// [`run`], calling `progress` with the fraction of frames simulated (`0.0..=1.0`) about a
/// hundred times over the run, e.g. for a progress bar.
pub fn run_with_progress(capture: &PreparedCapture, config: &SimConfig, record: Record, progress: &dyn Fn(f32)) -> Result<RunOutput, ConfigError> {
    Ok(run_within(capture, config, record, progress, None)?.unwrap_or_else(|stopped| stopped.output))
}

/// Relative margin by which a run's lower bound must pass the bound before [`run_bounded`]
/// stops it, so that the rounding of the two sums (a running sum of frame means here, the
/// joints' Welford means in the metrics) can never stop a run that would have come in under.
pub const BOUND_MARGIN: f64 = 1e-9;

/// A run that [`run_bounded`] stopped: its ē²ρ could no longer come in under the bound.
#[derive(Debug, Clone)]
pub struct BoundExceeded {
    /// The file frame it stopped at.
    pub frame: usize,
    /// What its ē²ρ is at least (the frames so far, counted over the whole range).
    pub lower_bound: f64,
    /// The run up to there (its metrics cover the frames simulated).
    pub output: RunOutput,
}

/// [`run`] (recording nothing), stopped as soon as its ē²ρ is sure to be above `bound`.
///
/// Each frame adds its mean squared error over the figure's joints, which is at least 0, so
/// the sum so far over the range's frame count is a lower bound of the run's ē²ρ that only
/// grows. The tuner uses it to drop a candidate that can no longer beat an earlier one
/// without simulating it to the end. A run that finishes is the same as [`run`]'s.
///
/// ```
/// use mocapsim_bvh::{Capture, CaptureOptions};
/// use mocapsim_sim::{run, run_bounded, PreparedCapture, Record, SimConfig};
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
/// let capture = PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap());
/// let config = SimConfig { frames: Some([1, 40]), ..SimConfig::default() };
/// let whole = run(&capture, &config, Record::default()).unwrap().metrics.mean_sq_err;
/// // Above its own error the run finishes, with the same numbers; below it, it stops early.
/// let finished = run_bounded(&capture, &config, 2.0 * whole).unwrap().unwrap();
/// assert_eq!(finished.metrics.mean_sq_err.to_bits(), whole.to_bits());
/// let stopped = run_bounded(&capture, &config, 0.5 * whole).unwrap().unwrap_err();
/// assert!(stopped.lower_bound > 0.5 * whole && stopped.lower_bound <= whole);
/// ```
pub fn run_bounded(capture: &PreparedCapture, config: &SimConfig, bound: f64) -> Result<Result<RunOutput, BoundExceeded>, ConfigError> {
    run_within(capture, config, Record::default(), &|_| {}, Some(bound))
}

/// The run loop of [`run_with_progress`] and [`run_bounded`].
fn run_within(
    capture: &PreparedCapture,
    config: &SimConfig,
    record: Record,
    progress: &dyn Fn(f32),
    bound: Option<f64>,
) -> Result<Result<RunOutput, BoundExceeded>, ConfigError> {
    let started = std::time::Instant::now();
    let setup = RunSetup::new(config, capture)?;
    let cuts = find_cuts(capture, setup.frames.clone(), capture.figure_height());
    // The `torque` law's feed-forward comes from smoothed targets, each stretch between cuts
    // on its own; errors stay measured against the capture itself.
    let smoothed = setup.torque.as_ref().filter(|t| t.smoothing > 0.0).map(|t| SmoothedMotion::new(capture, t.smoothing, &cuts));
    let source = TargetSource { capture, smoothed: smoothed.as_ref() };
    let velocities = joint_velocities(&source, &setup, &cuts);
    let n = capture.joint_count();
    let frame = |k: usize| JointFrame {
        positions: source.positions(k),
        rotations: Some(source.rotations(k)),
        velocities: Some(&velocities[k * n..(k + 1) * n]),
    };
    let range = setup.frames.clone();
    let before = range.start.checked_sub(1).map(frame);
    let info_setup = setup.clone();
    let mut sim = Simulation::from_setup(capture, setup, frame(range.start), before, capture.first_frame + range.start)?;
    let mut out = RunOutput {
        metrics: sim.metrics(0.0),
        info: run_info(capture, &info_setup, &sim),
        frames: vec![sim.frame()],
        trace: Vec::new(),
        poses: Vec::new(),
        positions: Vec::new(),
        momenta: Vec::new(),
        bodies: sim.plan().bodies.iter().map(|b| (b.joint, b.mass())).collect(),
        joint_masses: sim.plan().joint_masses(sim.setup()),
        physics: Vec::new(),
    };
    let keep = |sim: &Simulation, out: &mut RunOutput| {
        if record.poses {
            out.poses.push(sim.body_poses());
            out.positions.push(sim.reference_points());
        }
        if record.momenta {
            out.momenta.push(sim.momenta());
        }
    };
    keep(&sim, &mut out);
    let total = range.len().max(1);
    // Frames measured by a run that goes to the end: every frame after the first.
    let measured = range.len().saturating_sub(1).max(1) as f64;
    let report_every = total.div_ceil(100);
    progress(0.0);
    for k in range.start + 1..range.end {
        if (k - range.start) % report_every == 0 {
            progress((k - range.start) as f32 / total as f32);
        }
        // At a cut no body can follow the jump: the bodies are put back on the target.
        let next = if cuts.binary_search(&k).is_ok() {
            sim.restart_at(frame(k), capture.positions(k))
        } else {
            sim.step_towards(frame(k), capture.positions(k))
        };
        let Ok(report) = next else {
            break;
        };
        out.frames.push(sim.frame());
        if record.trace {
            out.trace.push(sim.sq_errors().iter().map(|&e| e as f32).collect());
            out.physics.push(sim.frame_physics().clone());
        }
        keep(&sim, &mut out);
        // Only a figure that can fall stops there: under `pd` and `paper` a root that far off
        // is a tracking lag (the paper's law on 01_01), and their runs go on.
        if report.fell && sim.setup().torque.is_some() {
            break;
        }
        if let Some(bound) = bound {
            let lower_bound = sim.summed_frame_means() / measured;
            if lower_bound > bound * (1.0 + BOUND_MARGIN) {
                let frame = sim.frame();
                finish(&sim, &mut out, started);
                return Ok(Err(BoundExceeded { frame, lower_bound, output: out }));
            }
        }
    }
    progress(1.0);
    finish(&sim, &mut out, started);
    Ok(Ok(out))
}

/// Puts the metrics and the mean substeps of `sim` so far into `out`.
fn finish(sim: &Simulation, out: &mut RunOutput, started: std::time::Instant) {
    out.metrics = sim.metrics(started.elapsed().as_secs_f64());
    out.info.mean_substeps = sim.substeps_used() as f64 / out.metrics.frames.max(1) as f64;
}

fn run_info(capture: &PreparedCapture, setup: &RunSetup, sim: &Simulation) -> RunInfo {
    let plan = sim.plan();
    let up = setup.space.up.vector();
    let floor = setup.ground.map(|g| g.floor_units);
    RunInfo {
        model: setup.model,
        controller: setup.params.controller,
        kf: setup.params.kf,
        kvc: setup.params.kvc,
        order: setup.params.order,
        kp: setup.params.kp,
        unit_scale: setup.space.scale,
        metres_per_unit: setup.metres_per_unit,
        length_unit: setup.length_unit,
        up: setup.space.up,
        gravity: setup.gravity,
        floor,
        ground_plane: setup.ground.map(|g| f64::from(g.height) / setup.space.scale + setup.space.origin.dot(up)),
        bodies: plan.bodies.len(),
        links: plan.links.len(),
        fixed_links: plan.links.iter().filter(|l| l.fixed).count(),
        ground_colliders: if setup.ground.is_some() { plan.bodies.iter().filter(|b| b.ground_contact).count() } else { 0 },
        merged_joints: (0..capture.joint_count())
            .filter(|&j| plan.body_of_joint[j].is_none() && setup.figure_joints().contains(j))
            .map(|j| capture.names[j].clone())
            .collect(),
        root_joint: capture.names[plan.root_joint].clone(),
        mover_root: setup.mover_carrier.map(|_| capture.names[0].clone()),
        frame_range: [capture.first_frame + setup.frames.start, capture.first_frame + setup.frames.end - 1],
        frame_time: capture.frame_time,
        substeps: setup.substeps,
        mean_substeps: 0.0,
        floor_fit: setup.ground.map(|g| match (g.given, g.floor.fit) {
            (true, _) => FloorSource::Given,
            (false, FloorFit::Lowest) => FloorSource::Lowest,
            (false, FloorFit::Stance) => FloorSource::Stance,
        }),
        floor_tilt_deg: setup.ground.map(|g| g.floor.tilt_degrees(setup.space.up)),
        floor_normal: setup.ground.map(|g| g.floor.normal.to_array()),
        body_mass: sim.total_mass(),
        residual: setup.torque.as_ref().map(|t| t.residual),
        target_smoothing: setup.torque.as_ref().map(|t| t.smoothing),
    }
}

/// The up axis as the metrics JSON has always written it: `+Y`, `-Z`, … (capitals, unlike
/// the lowercase that scenario files take).
fn up_label<S: Serializer>(up: &UpAxis, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_str(&up.label())
}
