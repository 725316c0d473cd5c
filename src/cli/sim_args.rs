//! The simulation flags shared by `simulate`, `tune`, `compare`, `view` and `render`, and
//! their conversion to a [`SimConfig`]: defaults < scenario file < `--params` < flags.

use super::CliError;
use mocapsim::bvh::UpAxis;
use mocapsim::sim::config::{DEFAULT_BODY_MASS, DEFAULT_FRICTION, DEFAULT_GRAVITY, DEFAULT_KVC};
use mocapsim::sim::{BodyModel, ControllerKind, FloorFit, Scenario, SimConfig, TunedParams};
use std::path::{Path, PathBuf};

/// Body models on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelArg {
    /// One sphere per joint.
    Independent,
    /// One capsule per bone.
    Skeleton,
    /// Capsules linked by spherical joints.
    Constrained,
}

impl From<ModelArg> for BodyModel {
    fn from(m: ModelArg) -> Self {
        match m {
            ModelArg::Independent => BodyModel::Independent,
            ModelArg::Skeleton => BodyModel::Skeleton,
            ModelArg::Constrained => BodyModel::Constrained,
        }
    }
}

/// Controllers on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ControllerArg {
    /// The paper's proportional velocity law (Eq. 2).
    Paper,
    /// Gravity-compensated PD tracking with feed-forward (the default).
    Pd,
    /// Joint torques only, pushed by the ground, with an optional root residual (constrained model).
    Torque,
}

/// `on` or `off`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Switch {
    /// On.
    On,
    /// Off.
    Off,
}

/// Floor fits on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FloorFitArg {
    /// A level floor at the capture's lowest joint.
    Lowest,
    /// A plane, tilted if need be, through where the feet stand still.
    Stance,
}

impl From<ControllerArg> for ControllerKind {
    fn from(c: ControllerArg) -> Self {
        match c {
            ControllerArg::Paper => ControllerKind::Paper,
            ControllerArg::Pd => ControllerKind::Pd,
            ControllerArg::Torque => ControllerKind::Torque,
        }
    }
}

/// Parses `A:B` or `A,B` into an inclusive frame range.
fn frame_range(s: &str) -> Result<[usize; 2], String> {
    let (a, b) = s.split_once([':', ',']).ok_or_else(|| format!("expected FIRST:LAST, found {s:?}"))?;
    let n = |t: &str| t.trim().parse::<usize>().map_err(|_| format!("expected a frame number, found {t:?}"));
    Ok([n(a)?, n(b)?])
}

/// Appends `[default: value]` to a flag's help, so `--help` shows the default sim applies (the
/// flags are `Option`s: unset, the scenario file or sim's default decides).
fn shows_default(arg: clap::Arg, value: impl std::fmt::Display) -> clap::Arg {
    let help = arg.get_help().map(ToString::to_string).unwrap_or_default();
    arg.help(format!("{help} [default: {value}]"))
}

/// Flags that shape a simulation run.
#[derive(Debug, Clone, clap::Args)]
#[command(
    mut_arg("model", |a| shows_default(a, BodyModel::default().name())),
    mut_arg("controller", |a| shows_default(a, ControllerKind::default().name())),
    mut_arg("kvc", |a| shows_default(a, DEFAULT_KVC)),
    mut_arg("gravity", |a| shows_default(a, DEFAULT_GRAVITY)),
    mut_arg("friction", |a| shows_default(a, DEFAULT_FRICTION)),
    mut_arg("body_mass", |a| shows_default(a, DEFAULT_BODY_MASS)),
)]
pub struct SimArgs {
    /// A scenario file (TOML) with the run's settings; flags override it.
    #[arg(long, value_name = "S.toml")]
    pub scenario: Option<PathBuf>,
    /// Take kf, kvc and order (and the controller and model) from a tuner result.
    #[arg(long, value_name = "tuned.json")]
    pub params: Option<PathBuf>,
    /// Body model.
    #[arg(long, value_enum)]
    pub model: Option<ModelArg>,
    /// Control law.
    #[arg(long, value_enum)]
    pub controller: Option<ControllerArg>,
    /// Velocity gain Kf (1/s) [default: the controller's].
    #[arg(long)]
    pub kf: Option<f64>,
    /// Symmetric velocity scale Kvc.
    #[arg(long)]
    pub kvc: Option<f64>,
    /// Central-difference points n (odd, 3–19) [default: the controller's].
    #[arg(long)]
    pub order: Option<usize>,
    /// Position gain of the pd controller (1/s²) [default: kf²/4].
    #[arg(long)]
    pub kp: Option<f64>,
    /// Metres per BVH unit; 1 simulates in BVH units with g in units/s² [default: guessed].
    #[arg(long)]
    pub unit_scale: Option<f64>,
    /// Gravity's magnitude (m/s², or units/s² at --unit-scale 1).
    #[arg(long)]
    pub gravity: Option<f64>,
    /// The capture's up axis (y, z, -y, …) [default: guessed].
    #[arg(long)]
    pub up: Option<UpAxis>,
    /// No ground plane.
    #[arg(long)]
    pub no_ground: bool,
    /// Ground friction coefficient.
    #[arg(long)]
    pub friction: Option<f64>,
    /// Floor height along up, BVH units [default: the capture's lowest joint].
    #[arg(long)]
    pub floor: Option<f64>,
    /// Frames to simulate, FIRST:LAST inclusive, as `positions` numbers them.
    #[arg(long, value_parser = frame_range, value_name = "FIRST:LAST")]
    pub frames: Option<[usize; 2]>,
    /// Physics substeps per frame [default: adaptive].
    #[arg(long)]
    pub substeps: Option<usize>,
    /// How the floor is found when --floor is not given [default: stance for torque, else lowest].
    #[arg(long, value_enum)]
    pub floor_fit: Option<FloorFitArg>,
    /// torque: a residual wrench on the root keeps balance (off: torques, gravity and contact only) [default: on].
    #[arg(long, value_enum)]
    pub residual: Option<Switch>,
    /// torque: the figure's mass in kg, split by de Leva's segment fractions.
    #[arg(long, value_name = "KG")]
    pub body_mass: Option<f64>,
    /// torque: the largest torque any joint may apply (feed-forward and motor feedback together; not a locked joint's lock), N·m [default: no limit].
    #[arg(long, value_name = "N·m")]
    pub max_torque: Option<f64>,
    /// torque: standard deviation of the targets' Gaussian smoothing, seconds; 0 turns it off [default: 0.035].
    #[arg(long, value_name = "SECONDS")]
    pub target_smoothing: Option<f64>,
}

impl SimArgs {
    /// The files a run reads: `capture`, and the scenario and parameters files if given. No
    /// output may replace them.
    pub fn inputs<'a>(&'a self, capture: &'a Path) -> Vec<&'a Path> {
        [Some(capture), self.scenario.as_deref(), self.params.as_deref()].into_iter().flatten().collect()
    }

    /// The configuration these flags describe, checked by [`SimConfig::validate`].
    pub fn config(&self) -> Result<SimConfig, CliError> {
        let mut config = match &self.scenario {
            Some(path) => Scenario::load(path).map_err(|e| CliError::BadInput(e.to_string()))?.config,
            None => SimConfig::default(),
        };
        if let Some(path) = &self.params {
            TunedParams::load(path).map_err(|e| CliError::BadInput(e.to_string()))?.apply(&mut config);
        }
        macro_rules! set {
            ($($field:ident),*) => { $( if let Some(v) = self.$field { config.$field = Some(v.into()); } )* };
        }
        set!(kf, kvc, order, kp, unit_scale, up, floor, frames, substeps, target_smoothing);
        if let Some(t) = self.max_torque {
            config.torque_limit = Some(t);
        }
        if let Some(f) = self.floor_fit {
            config.floor_fit = Some(match f {
                FloorFitArg::Lowest => FloorFit::Lowest,
                FloorFitArg::Stance => FloorFit::Stance,
            });
        }
        if let Some(r) = self.residual {
            config.residual = r == Switch::On;
        }
        if let Some(m) = self.body_mass {
            config.body_mass = m;
        }
        if let Some(m) = self.model {
            config.model = m.into();
        }
        if let Some(c) = self.controller {
            config.controller = c.into();
        }
        if let Some(g) = self.gravity {
            config.gravity = g;
        }
        if let Some(f) = self.friction {
            config.friction = f;
        }
        if self.no_ground {
            config.ground = false;
        }
        // Refused here, before any capture is read, with the message a run would give.
        config.validate().map_err(|e| CliError::BadInput(format!("{}{e}", self.source())))?;
        Ok(config)
    }

    /// Where the configuration came from, for error messages.
    pub fn source(&self) -> String {
        match &self.scenario {
            Some(p) => format!("{}: ", p.display()),
            None => String::new(),
        }
    }
}
