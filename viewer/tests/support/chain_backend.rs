//! TEST DOUBLE, not a simulator: a swinging chain of capsules with a known motion.
//!
//! Used by the integration tests and the demo example only. The "mocap" is an
//! analytic pendulum chain hanging from a fixed point; the "simulated" chain
//! follows it with a lag that shrinks as `kf` grows, so changing settings
//! visibly changes the bodies and the error plot. `kf > DIVERGE_KF` reports a
//! diverged run.
#![allow(dead_code)]

use std::f32::consts::TAU;
use std::path::Path;
use std::time::Duration;

use glam::Vec3;
use mocapsim_output::{Overwrite, write_bytes};
use mocapsim_sim::{BodyModel, ControllerKind, Scenario, SimConfig};
use mocapsim_viewer::backend::{Backend, CaptureInfo};
use mocapsim_viewer::playback::{PlacedShape, Playback};
use mocapsim_viewer::settings;

/// Number of links in the chain.
pub const LINKS: usize = 4;
/// Length of each link, metres.
pub const LINK_LENGTH: f32 = 0.4;
/// Where the chain hangs from.
pub const PIVOT: Vec3 = Vec3::new(0.0, 2.0, 0.0);
/// `kf` above this makes the run "diverge" half way.
pub const DIVERGE_KF: f64 = 50.0;

/// The swinging-chain test double.
pub struct ChainBackend {
    /// Frames per run.
    pub frames: usize,
    /// Sleep per simulated frame, to make progress visible in the demo.
    pub frame_delay: Duration,
}

impl Default for ChainBackend {
    fn default() -> ChainBackend {
        ChainBackend { frames: 120, frame_delay: Duration::ZERO }
    }
}

/// Joint names: the pivot, then the end of each link.
pub fn joint_names() -> Vec<String> {
    std::iter::once("pivot".to_string()).chain((1..=LINKS).map(|i| format!("link{i}"))).collect()
}

/// `kf` when the settings leave it unset.
pub const DEFAULT_KF: f64 = 3.0;

/// The settings the demo starts with.
pub fn default_settings() -> SimConfig {
    SimConfig { model: BodyModel::Skeleton, controller: ControllerKind::Paper, kf: Some(DEFAULT_KF), ..SimConfig::default() }
}

/// Swing angle of link `k` at time `t` (seconds).
fn angle(k: usize, t: f32) -> f32 {
    0.6 * (TAU * 0.5 * t - 0.5 * k as f32).sin()
}

/// Joint positions of the chain when link `k` is at angle `angles[k]`.
fn chain(angles: &[f32], t: f32) -> Vec<Vec3> {
    // The swing plane turns slowly around Y so the motion is 3D.
    let plane = Vec3::new((0.3 * t).cos(), 0.0, (0.3 * t).sin());
    let mut points = vec![PIVOT];
    let mut p = PIVOT;
    for &a in angles {
        p += (plane * a.sin() - Vec3::Y * a.cos()) * LINK_LENGTH;
        points.push(p);
    }
    points
}

impl ChainBackend {
    /// The run for `s`, calling `progress` per frame.
    pub fn run(&self, s: &SimConfig, progress: &dyn Fn(f32)) -> Playback {
        let frame_time = 1.0 / 30.0;
        let kf = s.kf.unwrap_or(DEFAULT_KF);
        let lag = (0.8 / kf.max(0.1)) as f32;
        let names = joint_names();
        let mut ghost = Vec::new();
        let mut bodies = Vec::new();
        let mut sq_error = Vec::new();
        for f in 0..self.frames {
            let t = f as f32 * frame_time as f32;
            let mocap: Vec<f32> = (0..LINKS).map(|k| angle(k, t)).collect();
            let sim: Vec<f32> = (0..LINKS)
                .map(|k| {
                    let joint = &names[k + 1];
                    if settings::is_locked(s, joint) {
                        0.0
                    } else if !settings::is_controlled(s, joint) {
                        0.5 * angle(k, t - 3.0 * lag)
                    } else {
                        angle(k, t - lag)
                    }
                })
                .collect();
            let g = chain(&mocap, t);
            let b = chain(&sim, t);
            let mut shapes: Vec<PlacedShape> = b.windows(2).map(|w| PlacedShape::Capsule { a: w[0], b: w[1], radius: 0.05 }).collect();
            shapes.push(PlacedShape::Sphere { center: b[LINKS], radius: 0.09 });
            sq_error.push(g.iter().zip(&b).map(|(x, y)| x.distance_squared(*y)).collect());
            ghost.push(g);
            bodies.push(shapes);
            progress((f + 1) as f32 / self.frames as f32);
            if !self.frame_delay.is_zero() {
                std::thread::sleep(self.frame_delay);
            }
        }
        Playback {
            frame_time,
            first_frame: 1,
            joint_names: joint_names(),
            bones: (0..LINKS).map(|k| (k, k + 1)).collect(),
            ghost,
            bodies,
            body_joint: (1..=LINKS).chain([LINKS]).collect(),
            sq_error,
            diverged_at: (kf > DIVERGE_KF).then_some(self.frames / 2),
            floor_height: Some(0.0),
            forces: None,
            joint_masses: Vec::new(),
            root_joint: 0,
        }
    }
}

impl Backend for ChainBackend {
    fn capture_info(&self) -> CaptureInfo {
        CaptureInfo { name: "swinging chain (test double)".into(), source: None, joint_names: joint_names(), frame_time: 1.0 / 30.0 }
    }

    fn simulate(&self, s: &SimConfig, progress: &dyn Fn(f32)) -> Result<Playback, String> {
        Ok(self.run(s, progress))
    }

    fn export_bvh(&self, s: &SimConfig, path: &Path) -> Result<(), String> {
        let p = self.run(s, &|_| {});
        let mut text = String::from("HIERARCHY\nROOT pivot\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\n");
        text.push_str(&format!("Frames: {}\nFrame Time: {}\n", p.num_frames(), p.frame_time));
        for frame in &p.ghost {
            let root = frame.first().copied().unwrap_or_default();
            text.push_str(&format!("{} {} {}\n", root.x, root.y, root.z));
        }
        std::fs::write(path, text).map_err(|e| e.to_string())
    }

    fn metrics_json(&self, s: &SimConfig) -> Result<String, String> {
        let p = self.run(s, &|_| {});
        let n = p.num_frames().max(1) as f32;
        let mean = (0..p.num_frames()).filter_map(|i| p.mean_sq_error(i)).sum::<f32>() / n;
        Ok(format!("{{\"frames\": {}, \"mean_sq_error\": {mean}}}", p.num_frames()))
    }

    fn load_scenario(&self, path: &Path) -> Result<SimConfig, String> {
        Scenario::load(path).map(|s| s.config).map_err(|e| e.to_string())
    }

    fn save_scenario(&self, s: &SimConfig, path: &Path) -> Result<(), String> {
        let toml = Scenario { path: path.to_path_buf(), config: s.clone() }.to_toml();
        write_bytes(path, Overwrite::Allow, &[], toml.as_bytes()).map_err(|e| e.to_string())
    }
}
