//! 3D rendering of bodies, ghost and ground, shared by the window and headless stills.

mod blit;
mod frame;
mod mesh;
pub mod palette;
mod scene;
mod stills;
mod target;

pub use blit::Blit;
pub use frame::{GHOST_BONE_RADIUS, GHOST_JOINT_RADIUS, SceneFrame};
pub use scene::{DEPTH_FORMAT, SceneRenderer};
pub use stills::{Headless, RenderError, encode_png, render_stills, render_stills_on, save_png, write_png};
pub use target::SceneTarget;
