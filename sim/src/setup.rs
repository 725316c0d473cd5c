//! Validation: a [`SimConfig`] checked against a capture and turned into index-based settings.
//! Every error names the configuration key at fault. The checks that need no capture are
//! [`SimConfig::validate`]'s; this module adds those that do (joint names, frame ranges).

use crate::central_difference::CentralDifference;
use crate::config::{BodyModel, ControlParams, ControllerKind, FloorFit, SimConfig};
use crate::floor::{FloorPlane, fit_floor};
use crate::mover_root::{FigureJoints, mover_carrier};
use crate::prepared::PreparedCapture;
use crate::space::SimSpace;
use crate::validate::{SettingError, check_kf};
use glam::DVec3;
use std::ops::{Range, RangeInclusive};

/// A configuration value that is wrong, or does not fit the capture.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A setting that is wrong whatever the capture ([`SimConfig::validate`]).
    #[error(transparent)]
    Setting(#[from] SettingError),
    /// A joint name that the capture does not have.
    #[error("{key}: unknown joint `{name}`; valid joint names: {valid}")]
    UnknownJoint {
        /// The configuration key (`uncontrolled[1]`, `scale[0].joint`, `masses.Foo`…).
        key: String,
        /// The name given.
        name: String,
        /// The capture's joint names, comma-separated.
        valid: String,
    },
    /// Any other bad value.
    #[error("{key}: {message}")]
    Invalid {
        /// The configuration key.
        key: String,
        /// What is wrong.
        message: String,
    },
}

fn invalid(key: impl Into<String>, message: impl Into<String>) -> ConfigError {
    ConfigError::Invalid { key: key.into(), message: message.into() }
}

/// Per-joint switches after validation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSetup {
    /// The joint's body gets controller forces.
    pub controlled: bool,
    /// Bodies meeting at this joint are welded.
    pub locked: bool,
    /// Mass of the joint's body (or extra point mass, for a joint without a body of its own).
    pub mass: Option<f64>,
}

/// One validated asymmetric scale.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaleSetup {
    /// Joint index.
    pub joint: usize,
    /// The factor.
    pub kv: f64,
    /// File frames where it applies.
    pub frames: RangeInclusive<usize>,
}

/// The ground plane in simulation coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundSetup {
    /// The ground plane's offset along `normal`, simulation units (one body radius below the
    /// floor, so bodies at their lowest just touch it).
    pub height: f32,
    /// The ground plane's unit normal (simulation axes; the up vector for a level floor).
    pub normal: glam::Vec3,
    /// Friction coefficient.
    pub friction: f32,
    /// The floor's height along up under the figure's starting point, in BVH units.
    pub floor_units: f64,
    /// The floor plane the joints stand on, file coordinates.
    pub floor: FloorPlane,
    /// The floor height was given (`floor`), not found.
    pub given: bool,
}

/// The `torque` controller's settings after validation.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueSetup {
    /// A residual wrench on the root keeps balance.
    pub residual: bool,
    /// The figure's mass, kg.
    pub body_mass: f64,
    /// Per joint, the largest torque a link at that joint may apply (simulation units).
    pub max_torque: Vec<Option<f64>>,
    /// Standard deviation of the target smoothing, seconds.
    pub smoothing: f64,
}

/// A validated, index-based run configuration.
#[derive(Debug, Clone)]
pub struct RunSetup {
    /// Body model.
    pub model: BodyModel,
    /// Controller parameters.
    pub params: ControlParams,
    /// The central difference of the chosen order.
    pub difference: CentralDifference,
    /// File ↔ simulation coordinates.
    pub space: SimSpace,
    /// Gravity's magnitude, simulation units/s².
    pub gravity: f64,
    /// Ground plane, when on.
    pub ground: Option<GroundSetup>,
    /// Motion frame indices simulated (the first is the initial state).
    pub frames: Range<usize>,
    /// Physics substeps per frame.
    pub substeps: Substeps,
    /// Per-joint switches.
    pub joints: Vec<JointSetup>,
    /// Asymmetric scales.
    pub scales: Vec<ScaleSetup>,
    /// Real metres per BVH unit, for millimetre figures.
    pub metres_per_unit: f64,
    /// The simulation's length unit.
    pub length_unit: LengthUnit,
    /// Capsule and sphere radius, simulation units.
    pub body_radius: f64,
    /// The figure's height, simulation units.
    pub figure_height: f64,
    /// The `torque` controller's settings (`None` for the other laws).
    pub torque: Option<TorqueSetup>,
    /// The joint a ground-level mover root carries, when the root is one (see
    /// [`crate::mover_root`]): the root then has no body, and this joint is the figure's root.
    pub mover_carrier: Option<usize>,
}

/// Body radius as a fraction of the figure's height (3 cm on a 1.7 m figure).
pub const BODY_RADIUS_FRACTION: f64 = 0.0175;

impl RunSetup {
    /// Checks `config` against `capture`.
    pub fn new(config: &SimConfig, capture: &PreparedCapture) -> Result<RunSetup, ConfigError> {
        config.validate()?;
        let params = config.control_params(capture.frame_time);
        // The default Kf follows the frame time (0 for an infinite one).
        check_kf(params.kf)?;
        let difference = CentralDifference::new(params.order).ok_or(SettingError::Order(params.order))?;
        let substeps = config.substeps.map_or(Substeps::Adaptive, Substeps::Fixed);
        let file_frames = capture.file_frames();
        if file_frames.len() < 2 {
            return Err(invalid("frames", format!("the capture has {} motion frames; a simulation needs at least 2", file_frames.len())));
        }
        let last_file = file_frames.end - 1;
        let frames = match config.frames {
            None => 0..capture.frame_count(),
            Some([a, b]) => {
                check_frame_range("frames", a, b, file_frames.start, last_file)?;
                if b == a {
                    return Err(invalid("frames", "a simulation needs at least 2 frames"));
                }
                a - file_frames.start..b - file_frames.start + 1
            }
        };
        let names = &capture.names;
        let valid = names.join(", ");
        let lookup = |key: String, name: &str| -> Result<usize, ConfigError> {
            capture.find(name).ok_or_else(|| ConfigError::UnknownJoint { key, name: name.to_string(), valid: valid.clone() })
        };
        let mut joints = vec![JointSetup { controlled: true, locked: false, mass: None }; names.len()];
        for (i, n) in config.uncontrolled.iter().enumerate() {
            joints[lookup(format!("uncontrolled[{i}]"), n)?].controlled = false;
        }
        for (i, n) in config.locked.iter().enumerate() {
            joints[lookup(format!("locked[{i}]"), n)?].locked = true;
        }
        for (n, &m) in &config.masses {
            joints[lookup(format!("masses.{n}"), n)?].mass = Some(m);
        }
        let mut max_torque = vec![config.torque_limit; names.len()];
        for (n, &t) in &config.max_torque {
            max_torque[lookup(format!("max_torque.{n}"), n)?] = Some(t);
        }
        let mut scales = Vec::new();
        for (i, s) in config.scale.iter().enumerate() {
            let joint = lookup(format!("scale[{i}].joint"), &s.joint)?;
            let range = match s.frames {
                None => file_frames.start..=last_file,
                Some([a, b]) => {
                    check_frame_range(&format!("scale[{i}].frames"), a, b, file_frames.start, last_file)?;
                    a..=b
                }
            };
            scales.push(ScaleSetup { joint, kv: s.kv, frames: range });
        }
        let up = config.up.unwrap_or(capture.up_guess);
        let units = &capture.units_by_axis[up.axis.index()];
        let scale = config.unit_scale.unwrap_or(units.metres_per_unit);
        let (length_unit, metres_per_unit) = match config.unit_scale {
            // Simulating "in BVH units" keeps the file's real size for millimetre figures.
            Some(s) if s == 1.0 && units.metres_per_unit != 1.0 => (LengthUnit::BvhUnit, units.metres_per_unit),
            Some(s) => (LengthUnit::Metre, s),
            None => (LengthUnit::Metre, units.metres_per_unit),
        };
        let root0 = capture.positions(frames.start).first().copied().unwrap_or(DVec3::ZERO);
        let u = up.vector();
        let origin = root0 - root0.dot(u) * u;
        let space = SimSpace { scale, up, origin };
        // A property of the rig: judged over every motion frame, whatever `frames` runs.
        let mover_carrier = mover_carrier(capture, up, 0..capture.frame_count());
        // A mover root stands under the figure, apart from it.
        let height_units = if mover_carrier.is_some() { capture.heights_without_root[up.axis.index()] } else { units.height_units };
        let figure_height = height_units.max(f64::MIN_POSITIVE) * scale;
        let body_radius = BODY_RADIUS_FRACTION * figure_height;
        let ground = if config.ground {
            let floor = match config.floor {
                Some(f) => FloorPlane::level(up, f, FloorFit::Lowest),
                None => fit_floor(capture, up, frames.clone(), metres_per_unit, config.floor_fit(), FigureJoints::for_carrier(mover_carrier)),
            };
            let height = (floor.offset - floor.normal.dot(origin)) * scale - body_radius;
            Some(GroundSetup {
                height: height as f32,
                normal: floor.normal.as_vec3(),
                friction: config.friction as f32,
                floor_units: floor.height_under(root0, up),
                floor,
                given: config.floor.is_some(),
            })
        } else {
            None
        };
        let torque = (config.controller == ControllerKind::Torque).then(|| TorqueSetup {
            residual: config.residual,
            body_mass: config.body_mass,
            max_torque,
            smoothing: config.target_smoothing(),
        });
        Ok(RunSetup {
            model: config.model,
            params,
            difference,
            space,
            gravity: config.gravity,
            ground,
            frames,
            substeps,
            joints,
            scales,
            metres_per_unit,
            length_unit,
            body_radius,
            figure_height,
            torque,
            mover_carrier,
        })
    }

    /// The joints that make the figure (all but a ground-level mover root).
    pub fn figure_joints(&self) -> FigureJoints {
        FigureJoints::for_carrier(self.mover_carrier)
    }

    /// The product of every `Kv` that applies to `joint` at file frame `frame`.
    pub fn kv(&self, joint: usize, frame: usize) -> f64 {
        self.scales.iter().filter(|s| s.joint == joint && s.frames.contains(&frame)).map(|s| s.kv).product()
    }

    /// Seconds per frame.
    pub fn dt(capture: &PreparedCapture) -> f64 {
        capture.frame_time
    }
}

/// What one unit of length is inside the simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthUnit {
    /// A metre: masses are kg, forces N (`unit_scale` guessed or given as metres per unit).
    Metre,
    /// One BVH unit (`unit_scale = 1` on a capture that is not in metres).
    BvhUnit,
}

/// How many physics substeps a frame takes. Shown and serialized as `adaptive` or the count
/// (as text: `"4"`, as the metrics JSON has always written it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Substeps {
    /// Enough that no target bone turns more than [`SUBSTEP_ROTATION`] per substep.
    Adaptive,
    /// Always this many.
    Fixed(usize),
}

impl std::fmt::Display for Substeps {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Substeps::Adaptive => f.write_str("adaptive"),
            Substeps::Fixed(k) => write!(f, "{k}"),
        }
    }
}

impl serde::Serialize for Substeps {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl Substeps {
    /// Substeps for a frame whose targets turn by at most `rotation` radians.
    pub fn for_rotation(self, rotation: f32) -> usize {
        match self {
            Substeps::Fixed(k) => k,
            Substeps::Adaptive => ((rotation / SUBSTEP_ROTATION).ceil() as usize).clamp(1, MAX_SUBSTEPS),
        }
    }
}

/// Largest target rotation per substep with adaptive substeps (radians). Linked bodies part
/// by about `r·θ²` per substep (Rapier solves joints on linearised velocities); at 0.05 rad
/// that stays well under a millimetre for human bones.
pub const SUBSTEP_ROTATION: f32 = 0.05;

/// Most substeps a frame may take.
pub const MAX_SUBSTEPS: usize = 32;

fn check_frame_range(key: &str, a: usize, b: usize, first: usize, last: usize) -> Result<(), ConfigError> {
    if a > b {
        return Err(invalid(key, format!("[{a}, {b}] is not a range: the first frame comes after the last")));
    }
    if a < first || b > last {
        return Err(invalid(key, format!("[{a}, {b}] is outside the capture's motion frames {first}..={last}")));
    }
    Ok(())
}
