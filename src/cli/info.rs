//! `mocapsim info`: what a capture holds and how mocapsim reads it.

use super::CliError;
use super::capture_args::CaptureArgs;
use super::numbers::exact;
use mocapsim::bvh::{Capture, JointKind, PositionChannels, TPoseCheck, UnitGuess, UpAxis};
use mocapsim::sim::floor::fit_floor;
use mocapsim::sim::mover_root::{FigureJoints, mover_carrier};
use mocapsim::sim::{BodyPlan, BodyShape, FloorFit, FloorPlane, PreparedCapture, RunSetup, SimConfig};
use serde::Serialize;

/// Arguments of `mocapsim info`.
#[derive(Debug, clap::Args)]
pub struct InfoArgs {
    #[command(flatten)]
    pub capture: CaptureArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// One hierarchy entry as `info --json` reports it.
#[derive(Debug, Serialize)]
struct JointInfo {
    name: String,
    kind: &'static str,
    parent: Option<String>,
    depth: usize,
    offset: [f64; 3],
    channels: Vec<String>,
    /// `replace` or `add` for joints with position channels.
    #[serde(skip_serializing_if = "Option::is_none")]
    position_channels: Option<&'static str>,
}

/// The T-pose finding and what was done with it.
#[derive(Debug, Serialize)]
struct TPoseInfo {
    #[serde(flatten)]
    check: TPoseCheck,
    dropped: bool,
}

/// One floor fit as `info` reports it: the plane and where it lies under the capture's start.
#[derive(Debug, Serialize)]
struct FloorInfo {
    #[serde(flatten)]
    plane: FloorPlane,
    /// The angle between the plane's normal and the up axis, degrees.
    tilt_deg: f64,
    /// The plane's height along the up axis under the root's first motion frame (file units).
    height_at_start: f64,
}

/// The floors a run would stand on without `--floor`: `lowest` (the paper's controllers'
/// default) and `stance` (the torque controller's), over the motion frames.
#[derive(Debug, Serialize)]
struct FloorsInfo {
    lowest: FloorInfo,
    stance: FloorInfo,
}

/// One rigid body of the run `simulate` builds with the defaults.
#[derive(Debug, Serialize)]
struct BodyInfo {
    /// The joint it is the body of.
    joint: String,
    /// The joint its capsule starts from (`null` for a sphere).
    from: Option<String>,
    /// `capsule`, `sphere`, or `compound` (several bones leaving one joint: a capsule each).
    shape: &'static str,
    /// The joints at the ends of its bones: a capsule's own, then a compound's branches (a
    /// sphere carries only branches: a root's bones; empty for a plain sphere).
    bones: Vec<String>,
    /// Its mass (kg with the defaults: 1 per body).
    mass: f64,
    /// The joints whose simulated position is a point of this body: its own, a compound's
    /// branch joints, and the joints at the end of zero-length bones that share it.
    joints: Vec<String>,
}

/// One link between two bodies.
#[derive(Debug, Serialize)]
struct LinkInfo {
    /// The joint where the two bodies meet.
    joint: String,
    /// The body (by its joint) carrying the joint's point.
    parent: String,
    /// The body (by its joint) whose capsule starts there.
    child: String,
    /// `spherical`, or `fixed` for a locked joint.
    kind: &'static str,
}

/// The bodies and links of a default run (constrained model, `pd`), as `simulate` builds them.
#[derive(Debug, Serialize)]
struct BodiesInfo {
    bodies: Vec<BodyInfo>,
    links: Vec<LinkInfo>,
    /// The joint a ground-level mover root carries (the figure's root then), when the
    /// capture's root is one: it has no body (`null` otherwise).
    mover_root_carries: Option<String>,
}

/// The default run's body plan, or `None` when the capture cannot be simulated (one frame).
fn bodies(prepared: &PreparedCapture) -> Option<BodiesInfo> {
    let setup = RunSetup::new(&SimConfig::default(), prepared).ok()?;
    let plan = BodyPlan::new(prepared, &setup).ok()?;
    let name = |j: usize| prepared.names[j].clone();
    let bodies = plan
        .bodies
        .iter()
        .enumerate()
        .map(|(b, spec)| BodyInfo {
            joint: name(spec.joint),
            from: spec.base.map(name),
            shape: match spec.shape {
                _ if !spec.branches.is_empty() => "compound",
                BodyShape::Capsule { .. } => "capsule",
                BodyShape::Sphere { .. } => "sphere",
            },
            bones: spec.bone_ends().map(|(j, _)| name(j)).collect(),
            mass: spec.mass(),
            joints: plan
                .reference
                .iter()
                .enumerate()
                .filter(|&(j, r)| r.body == b && setup.figure_joints().contains(j))
                .map(|(j, _)| name(j))
                .collect(),
        })
        .collect();
    let links = plan
        .links
        .iter()
        .map(|l| LinkInfo {
            joint: name(l.joint),
            parent: name(plan.bodies[l.parent].joint),
            child: name(plan.bodies[l.child].joint),
            kind: if l.fixed { "fixed" } else { "spherical" },
        })
        .collect();
    Some(BodiesInfo { bodies, links, mover_root_carries: setup.mover_carrier.map(name) })
}

/// The whole `info --json` document.
#[derive(Debug, Serialize)]
struct InfoReport {
    file: String,
    frames: usize,
    frame_time: f64,
    fps: f64,
    duration_s: f64,
    first_frame: usize,
    joint_count: usize,
    end_site_count: usize,
    channel_count: usize,
    tpose: TPoseInfo,
    up_axis: String,
    units: UnitGuess,
    height_m: f64,
    position_channels: &'static str,
    floor: FloorsInfo,
    /// What a default `simulate` builds (`null` when the capture cannot be simulated).
    plan: Option<BodiesInfo>,
    joints: Vec<JointInfo>,
}

/// The floors fitted to the capture's motion frames, in the guessed up axis and units.
fn floors(prepared: &PreparedCapture, up: UpAxis, metres_per_unit: f64) -> FloorsInfo {
    let frames = 0..prepared.frame_count();
    let start = prepared.positions(0).first().copied().unwrap_or_default();
    let joints = FigureJoints::for_carrier(mover_carrier(prepared, up, frames.clone()));
    let fit = |f: FloorFit| {
        let plane = fit_floor(prepared, up, frames.clone(), metres_per_unit, f, joints);
        FloorInfo { tilt_deg: plane.tilt_degrees(up), height_at_start: plane.height_under(start, up), plane }
    };
    FloorsInfo { lowest: fit(FloorFit::Lowest), stance: fit(FloorFit::Stance) }
}

fn report(capture: &Capture, file: String) -> InfoReport {
    let bvh = &capture.bvh;
    let sk = &bvh.skeleton;
    let kin = capture.kinematics();
    let up = capture.guess_up_axis();
    let units = capture.guess_units(up);
    let prepared = PreparedCapture::new(capture);
    let floor = floors(&prepared, up, units.metres_per_unit);
    let plan = bodies(&prepared);
    let joints = (0..sk.len())
        .map(|i| {
            let j = sk.joint(i);
            JointInfo {
                name: sk.display_name(i),
                kind: match j.kind {
                    JointKind::Root => "root",
                    JointKind::Joint => "joint",
                    JointKind::EndSite => "end_site",
                },
                parent: j.parent.map(|p| sk.display_name(p)),
                depth: sk.depth(i),
                offset: j.offset.to_array(),
                channels: j.channels.iter().map(|c| c.to_string()).collect(),
                position_channels: kin.position_rule(i).map(PositionChannels::name),
            }
        })
        .collect();
    InfoReport {
        file,
        frames: bvh.motion.frame_count(),
        frame_time: bvh.motion.frame_time(),
        fps: bvh.motion.fps(),
        duration_s: bvh.motion.duration(),
        first_frame: capture.first_frame,
        joint_count: sk.joint_indices().count(),
        end_site_count: sk.end_site_indices().count(),
        channel_count: sk.channel_count(),
        tpose: TPoseInfo { check: capture.tpose, dropped: capture.tpose_dropped() },
        up_axis: up.label(),
        height_m: units.height_units * units.metres_per_unit,
        units,
        position_channels: capture.options.position_channels.name(),
        floor,
        plan,
        joints,
    }
}

fn print_text(r: &InfoReport) {
    println!("file:        {}", r.file);
    println!("frames:      {} (frame time {} s, {:.3} fps, duration {:.3} s)", r.frames, exact(r.frame_time), r.fps, r.duration_s);
    println!("hierarchy:   {} joints, {} End Sites, {} channels", r.joint_count, r.end_site_count, r.channel_count);
    let t = &r.tpose;
    let verdict = match (t.check.detected, t.dropped) {
        (true, true) => "detected, dropped (--tpose keep keeps it)".to_string(),
        (true, false) => "detected, kept".to_string(),
        (false, true) => "not detected, dropped (--tpose drop)".to_string(),
        (false, false) => "not detected".to_string(),
    };
    println!(
        "T-pose:      frame 0 {verdict}: jump {:.3} of figure size vs {:.4} typical{}",
        t.check.jump,
        t.check.typical,
        if t.check.integer_angles { ", whole-degree angles" } else { "" }
    );
    println!("motion:      frames {}..{} (file numbering from 0)", r.first_frame, r.frames.saturating_sub(1));
    println!("up axis:     {} (guessed)", r.up_axis);
    println!(
        "units:       {} ({} m per unit; figure {:.2} units = {:.2} m tall)",
        r.units.unit,
        exact(r.units.metres_per_unit),
        r.units.height_units,
        r.height_m
    );
    let rules: Vec<String> = r.joints.iter().filter_map(|j| j.position_channels.map(|rule| format!("{} {rule}", j.name))).collect();
    let rules = if rules.is_empty() { "none in this file".to_string() } else { rules.join(", ") };
    println!("position channels: {} -> {rules}", r.position_channels);
    for (name, f) in [("lowest", &r.floor.lowest), ("stance", &r.floor.stance)] {
        let how = match (f.plane.fit, f.plane.stance_points) {
            (FloorFit::Stance, n) => format!("fitted through {n} stance points"),
            (FloorFit::Lowest, _) if name == "stance" => "too few stance points: the lowest joint".to_string(),
            (FloorFit::Lowest, _) => "the lowest joint".to_string(),
        };
        println!(
            "floor {name}: at {} = {:.4} units under the start, tilt {:.2}° ({how}; --floor-fit {name})",
            r.up_axis, f.height_at_start, f.tilt_deg
        );
    }
    if let Some(p) = &r.plan {
        let fixed = p.links.iter().filter(|l| l.kind == "fixed").count();
        println!("bodies:      {} rigid bodies, {} links ({fixed} fixed), as a default simulate builds them", p.bodies.len(), p.links.len());
        if let Some(carrier) = &p.mover_root_carries {
            let root = r.joints.first().map_or("the root", |j| j.name.as_str());
            println!(
                "  {root} has no body: a ground-level mover under the figure; {carrier} is the figure's root (the floor is fitted without {root})"
            );
        }
        for b in &p.bodies {
            let branches: Vec<&str> = b.bones.iter().filter(|j| **j != b.joint).map(String::as_str).collect();
            if !branches.is_empty() {
                let from = b.from.as_ref().unwrap_or(&b.joint);
                println!("  the body of {} also carries the bones to {} (all leave {from}, which turns them together)", b.joint, branches.join(", "));
            }
            let others: Vec<&str> = b.joints.iter().filter(|j| **j != b.joint && !b.bones.contains(j)).map(String::as_str).collect();
            if !others.is_empty() {
                println!("  the body of {} also carries {} (zero-length bones)", b.joint, others.join(", "));
            }
        }
    }
    println!("joints:");
    for j in &r.joints {
        let indent = "  ".repeat(j.depth + 1);
        let channels = if j.channels.is_empty() { String::new() } else { format!(" [{}]", j.channels.join(" ")) };
        let kind = if j.kind == "end_site" { " (End Site)" } else { "" };
        let o = j.offset;
        println!("{indent}{}{kind}{channels}  offset ({}, {}, {})", j.name, exact(o[0]), exact(o[1]), exact(o[2]));
    }
}

/// Runs `mocapsim info`.
pub fn run(args: InfoArgs) -> Result<(), CliError> {
    let capture = args.capture.load()?;
    let r = report(&capture, args.capture.file.display().to_string());
    if args.json {
        let text = serde_json::to_string_pretty(&r).map_err(|e| CliError::Failed(e.to_string()))?;
        println!("{text}");
    } else {
        print_text(&r);
    }
    Ok(())
}
