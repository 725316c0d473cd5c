//! mocapsim: replays motion captures inside a physics engine and turns them into new,
//! physically driven animations.
//!
//! This facade re-exports the workspace's crates:
//! - [`bvh`]: parsing, forward kinematics and writing of BVH captures;
//! - [`sim`]: the Rapier-based controlled skeleton, controllers and error metrics;
//! - [`tune`]: the Monte Carlo (Algorithm 1) and Nelder–Mead tuners;
//! - [`gltf`]: glTF 2.0 export of captures and simulated motion;
//! - [`plot`]: PNG line plots;
//! - [`output`]: output files written atomically;
//! - [`viewer`] (feature `viewer`, on by default): the desktop viewer and headless stills.
//!
//! ```
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/bvh/141_02.bvh");
//! let capture = mocapsim::bvh::Capture::load(path, Default::default()).unwrap();
//! assert_eq!(capture.bvh.skeleton.joint_indices().count(), 31);
//! ```

pub use mocapsim_bvh as bvh;
pub use mocapsim_gltf as gltf;
pub use mocapsim_output as output;
pub use mocapsim_plot as plot;
pub use mocapsim_sim as sim;
pub use mocapsim_tune as tune;
#[cfg(feature = "viewer")]
pub use mocapsim_viewer as viewer;
