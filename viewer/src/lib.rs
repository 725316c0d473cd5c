#![warn(missing_docs)]
//! Rendering and UI core of the mocapsim desktop viewer.
//!
//! The viewer shows a simulated run ([`playback::Playback`]) next to the motion
//! capture it replays, and drives a simulator through the [`backend::Backend`] trait;
//! [`sim_backend::SimBackend`] is the one on mocapsim's simulator. The side panel edits the
//! simulator's own [`mocapsim_sim::SimConfig`] ([`settings`]). [`forces`] holds a run's
//! residual and ground forces, drawn as arrows and plotted as shares of the body weight.
//! [`panels`] renders stills of chosen frames without a window.

pub mod app;
pub mod backend;
pub mod camera;
pub mod forces;
pub mod panels;
pub mod pick;
pub mod playback;
pub mod render;
pub mod settings;
pub mod sim_backend;
pub mod worker;

pub use app::{ScreenshotRequest, ViewerOptions, run_viewer, run_viewer_with};
pub use backend::{Backend, CaptureInfo};
pub use camera::OrbitCamera;
pub use playback::{PlacedShape, Playback};
pub use render::{RenderError, SceneFrame, SceneRenderer, render_stills};
pub use sim_backend::{CaptureSource, SimBackend};
