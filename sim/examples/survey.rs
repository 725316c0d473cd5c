//! Prints the error of every body model under a controller for the captures given.
//!
//! `cargo run -p mocapsim-sim --example survey -- [--paper] [--scale S] [--kf K] FILE...`

use mocapsim_bvh::{Capture, CaptureOptions};
use mocapsim_sim::{BodyModel, ControllerKind, PreparedCapture, Record, SimConfig, run};

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut config = SimConfig::default();
    let mut take = |flag: &str| -> Option<String> {
        let i = args.iter().position(|a| a == flag)?;
        let v = args.get(i + 1).cloned();
        args.drain(i..(i + 2).min(args.len()));
        v
    };
    if let Some(s) = take("--scale") {
        config.unit_scale = s.parse().ok();
    }
    if let Some(k) = take("--kf") {
        config.kf = k.parse().ok();
    }
    if let Some(k) = take("--order") {
        config.order = k.parse().ok();
    }
    if let Some(k) = take("--substeps") {
        config.substeps = k.parse().ok();
    }
    if args.iter().any(|a| a == "--noground") {
        config.ground = false;
    }
    args.retain(|a| a != "--noground");
    if args.iter().any(|a| a == "--paper") {
        config.controller = ControllerKind::Paper;
        args.retain(|a| a != "--paper");
    }
    for file in &args {
        let capture = match Capture::load(file, CaptureOptions::default()) {
            Ok(c) => PreparedCapture::new(&c),
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        for model in [BodyModel::Independent, BodyModel::Skeleton, BodyModel::Constrained] {
            let cfg = SimConfig { model, ..config.clone() };
            match run(&capture, &cfg, Record::default()) {
                Ok(out) => {
                    let m = &out.metrics;
                    println!(
                        "{:<28} {:<12} {:<6} e2={:<10.5} var={:<10.4} mm={:<8.2} gap={:<8.3} div={:?} slope={:.2e} frames={} {:.1} us/frame bodies={} substeps={:.2} colliders={}",
                        file.rsplit('/').next().unwrap_or(file),
                        model.name(),
                        cfg.controller.name(),
                        m.mean_sq_err,
                        m.var,
                        m.mpjpe_mm,
                        m.max_joint_gap_mm.unwrap_or(0.0),
                        m.diverged_at_frame,
                        m.growth.slope_per_s,
                        m.frames,
                        m.wall_seconds * 1e6 / m.frames.max(1) as f64,
                        out.info.bodies,
                        out.info.mean_substeps,
                        out.info.ground_colliders,
                    );
                    if let Some(w) = &m.worst {
                        println!("    worst {} at {} e2={:.4}", w.joint, w.frame, w.sq_err);
                    }
                }
                Err(e) => println!("{file} {}: {e}", model.name()),
            }
        }
    }
}
