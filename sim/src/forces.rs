//! Forces and torques on each body, and how they differ between two runs (paper, Table 3).
//!
//! The net force and torque on a body over a frame come from the change of its linear and
//! angular momentum (`F = Δp/h`, `τ = ΔL/h`), so they include gravity, the controller, the
//! links' constraint forces and the ground.

use crate::run::RunOutput;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// One body's difference between two runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointDiff {
    /// The joint whose body this is.
    pub name: String,
    /// Mean over frames of `|F₁ − F₂|²` (simulation units: N² in metres).
    pub force_sq_diff: f64,
    /// Mean over frames of `|τ₁ − τ₂|²` (N²·m² in metres).
    pub torque_sq_diff: f64,
}

/// `[frame][body]` net (force, torque) over each frame of a run recorded with momenta.
pub fn net_wrenches(out: &RunOutput, dt: f64) -> Vec<Vec<(DVec3, DVec3)>> {
    out.momenta
        .windows(2)
        .map(|w| w[0].iter().zip(&w[1]).map(|(a, b)| ((b.0 - a.0).as_dvec3() / dt, (b.1 - a.1).as_dvec3() / dt)).collect())
        .collect()
}

/// Per-body mean squared differences of net force and torque between two runs of the same
/// capture and body model (recorded with momenta), largest force difference first. Frames
/// are compared up to the shorter run.
pub fn compare_runs(base: &RunOutput, other: &RunOutput, names: &[String], dt: f64) -> Result<Vec<JointDiff>, String> {
    let layout = |o: &RunOutput| o.bodies.iter().map(|b| b.0).collect::<Vec<_>>();
    if layout(base) != layout(other) {
        return Err("the two runs have different bodies (use the same body model and capture)".into());
    }
    let (wa, wb) = (net_wrenches(base, dt), net_wrenches(other, dt));
    let frames = wa.len().min(wb.len());
    if frames == 0 {
        return Err("no frame to compare (record momenta)".into());
    }
    let mut diffs: Vec<JointDiff> = layout(base)
        .iter()
        .enumerate()
        .map(|(i, &joint)| {
            let (f, t) = (0..frames)
                .fold((0.0, 0.0), |(f, t), k| (f + (wa[k][i].0 - wb[k][i].0).length_squared(), t + (wa[k][i].1 - wb[k][i].1).length_squared()));
            JointDiff { name: names[joint].clone(), force_sq_diff: f / frames as f64, torque_sq_diff: t / frames as f64 }
        })
        .collect();
    diffs.sort_by(|a, b| b.force_sq_diff.total_cmp(&a.force_sq_diff));
    Ok(diffs)
}
