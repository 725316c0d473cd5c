//! The controlled physical skeleton of mocapsim, on Rapier.
//!
//! A capture goes in (a [`PreparedCapture`]: forward kinematics of every frame), a physically
//! simulated copy of it comes out, with numbers that say how faithful it is ([`Metrics`]).
//!
//! - [`BodyModel`]: independent spheres, a skeleton of capsules, or the constrained skeleton.
//! - [`ControllerKind`]: the paper's proportional velocity law, the default `pd` tracker, or
//!   `torque`: joint torques only, pushed by the ground ([`torque`]).
//! - [`CentralDifference`]: the ∇(n) target velocities; [`Welford`]: the online statistics.
//! - [`Simulation`]: one frame at a time, for game loops and live sources; [`run`]: a whole
//!   capture; [`CaptureSource`]: a capture file read for runs, as every command and the viewer
//!   read it.
//!
//! ```
//! use mocapsim_bvh::{Capture, CaptureOptions};
//! use mocapsim_sim::{run, BodyModel, ControllerKind, PreparedCapture, Record, SimConfig};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../fixtures/bvh/141_02.bvh");
//! let capture = PreparedCapture::new(&Capture::load(path, CaptureOptions::default()).unwrap());
//! let config = SimConfig { model: BodyModel::Skeleton, controller: ControllerKind::Paper, unit_scale: Some(1.0), ..SimConfig::default() };
//! let out = run(&capture, &config, Record::default()).unwrap();
//! println!("mean squared error {:.3} units²", out.metrics.mean_sq_err);
//! ```

pub mod anthropometry;
pub mod body_plan;
mod central_difference;
pub mod config;
pub mod controller;
pub mod cuts;
pub mod export;
pub mod floor;
pub mod forces;
mod loaded;
mod metrics;
pub mod mover_root;
mod params;
pub mod physics_metrics;
mod prepared;
mod report;
mod run;
mod scaled_motion;
mod scenario;
pub mod setup;
mod simulation;
mod smoothing;
mod space;
mod step_plan;
mod targets;
pub mod torque;
mod validate;
mod welford;
mod world;

pub use body_plan::{BodyPlan, BodyShape, BodySpec, Branch, LinkSpec};
pub use central_difference::{CentralDifference, ORDERS, is_valid_order, valid_orders};
pub use config::{BodyModel, ControlParams, ControllerKind, FloorFit, KvScale, SimConfig, critical_kp};
pub use floor::FloorPlane;
pub use loaded::{CaptureSource, LoadedCapture, SimulatedRun};
pub use metrics::{ErrorTracker, Growth, JointMetrics, Metrics, Worst};
pub use params::{ParamsError, TunedCandidate, TunedMethod, TunedParams};
pub use physics_metrics::{ContactMetrics, ExternalWrench, Plausibility, PlausibilityStats};
pub use prepared::PreparedCapture;
pub use report::MetricsDoc;
pub use run::{BOUND_MARGIN, BoundExceeded, FloorSource, Record, RunInfo, RunOutput, run, run_bounded, run_with_progress};
pub use scaled_motion::ScaledMotion;
pub use scenario::{Scenario, ScenarioError};
pub use setup::{ConfigError, LengthUnit, RunSetup, Substeps};
pub use simulation::{BodyPose, DIVERGENCE_HEIGHTS, Diverged, JointFrame, Simulation, StepReport};
pub use space::SimSpace;
pub use validate::{NumberError, SettingError};
pub use welford::Welford;
