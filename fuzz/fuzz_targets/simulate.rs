//! A small generated capture and a generated scenario through the whole `simulate` path, the
//! way `mocapsim simulate` takes it: the scenario as TOML, the capture loaded and prepared, a
//! run of a few frames with everything recorded, the metrics JSON, and the BVH and glTF
//! exports (to memory). Any panic is a bug; a returned error is what bad input should give.
//! Two checks beyond "no panic": a scenario reads back as it was written, and an exported BVH
//! parses again.

#![no_main]

use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use mocapsim_bvh::{write_bvh, Axis, Bvh, Capture, CaptureOptions, Kinematics, PositionChannels, TPosePolicy, UpAxis};
use mocapsim_gltf::{gltf_from_bvh, GltfOptions};
use mocapsim_sim::export::simulated_bvh;
use mocapsim_sim::setup::BODY_RADIUS_FRACTION;
use mocapsim_sim::{run, BodyModel, ControllerKind, FloorFit, KvScale, MetricsDoc, PreparedCapture, Record, Scenario, SimConfig};
use std::path::Path;

/// Few joints and few frames keep one run to milliseconds, so the fuzzer explores settings.
const MAX_JOINTS: usize = 6;
const MAX_FRAMES: usize = 8;
/// Entries of each list setting (`uncontrolled`, `masses`, `scale`, …).
const MAX_LIST: usize = 3;

/// Joint names: CMU's, so scenarios read like real ones, and repeats are possible.
const NAMES: [&str; 8] = ["Hips", "Spine", "Head", "LeftUpLeg", "LeftFoot", "RightUpLeg", "RightFoot", "LeftHand"];

/// A number for a setting: mostly a multiple of the setting's typical value (0 to 4×), else
/// any `f64` at all (negative, zero, huge, tiny, NaN, infinite).
#[derive(Debug, Arbitrary)]
enum Num {
    Typical(u8),
    Negative(u8),
    Any(f64),
}

impl Num {
    fn value(&self, typical: f64) -> f64 {
        match *self {
            Num::Typical(k) => typical * f64::from(k) / 64.0,
            Num::Negative(k) => -typical * f64::from(k) / 64.0,
            Num::Any(v) => v,
        }
    }
}

/// A motion value: degrees or units of everyday size, or any finite number the file could hold.
#[derive(Debug, Arbitrary)]
enum Value {
    Small(i8),
    Medium(i16),
    Any(f64),
}

impl Value {
    fn text(&self) -> String {
        match *self {
            Value::Small(v) => format!("{}", f64::from(v) / 4.0),
            Value::Medium(v) => format!("{}", f64::from(v) / 16.0),
            // The parser refuses non-finite numbers; `{:?}` writes the rest exactly.
            Value::Any(v) if v.is_finite() => format!("{v:?}"),
            Value::Any(_) => "0".into(),
        }
    }
}

/// Which channels a joint has; rotations in one of the six orders.
#[derive(Debug, Arbitrary)]
enum Channels {
    None,
    Rotation(u8),
    PositionRotation(u8),
    RotationPosition(u8),
    Position,
}

impl Channels {
    fn names(&self) -> Vec<&'static str> {
        const ORDERS: [[&str; 3]; 6] = [
            ["Xrotation", "Yrotation", "Zrotation"],
            ["Xrotation", "Zrotation", "Yrotation"],
            ["Yrotation", "Xrotation", "Zrotation"],
            ["Yrotation", "Zrotation", "Xrotation"],
            ["Zrotation", "Xrotation", "Yrotation"],
            ["Zrotation", "Yrotation", "Xrotation"],
        ];
        let position = ["Xposition", "Yposition", "Zposition"];
        let rotation = |o: u8| ORDERS[usize::from(o) % ORDERS.len()];
        match *self {
            Channels::None => vec![],
            Channels::Rotation(o) => rotation(o).to_vec(),
            Channels::PositionRotation(o) => position.iter().chain(&rotation(o)).copied().collect(),
            Channels::RotationPosition(o) => rotation(o).iter().chain(&position).copied().collect(),
            Channels::Position => position.to_vec(),
        }
    }
}

/// One joint: its parent among the joints before it, OFFSET (tenths of a unit) and channels.
#[derive(Debug, Arbitrary)]
struct GenJoint {
    parent: u8,
    name: u8,
    offset: [i8; 3],
    channels: Channels,
    end_site: Option<[i8; 3]>,
}

/// A small capture: up to [`MAX_JOINTS`] joints, up to [`MAX_FRAMES`] frames.
#[derive(Debug, Arbitrary)]
struct GenCapture {
    root: GenJoint,
    joints: Vec<GenJoint>,
    frames: u8,
    frame_time: Option<Num>,
    values: Vec<Value>,
}

impl GenCapture {
    fn joints(&self) -> Vec<&GenJoint> {
        std::iter::once(&self.root).chain(self.joints.iter().take(MAX_JOINTS - 1)).collect()
    }

    fn names(&self) -> Vec<String> {
        self.joints().iter().map(|j| NAMES[usize::from(j.name) % NAMES.len()].to_string()).collect()
    }

    /// The capture as BVH text (joint `i`'s parent is `parent % i`, the root has none).
    fn to_bvh(&self) -> String {
        let joints = self.joints();
        let names = self.names();
        let parents: Vec<Option<usize>> = (0..joints.len()).map(|i| (i > 0).then(|| usize::from(joints[i].parent) % i)).collect();
        let mut text = String::from("HIERARCHY\n");
        let mut channels = 0;
        write_joint(&mut text, 0, &joints, &names, &parents, &mut channels);
        let frames = 1 + usize::from(self.frames) % MAX_FRAMES;
        let frame_time = self.frame_time.as_ref().map_or(1.0 / 120.0, |n| n.value(1.0 / 60.0));
        text += &format!("MOTION\nFrames: {frames}\nFrame Time: {}\n", Value::Any(frame_time).text());
        let mut values = self.values.iter().cycle();
        for _ in 0..frames {
            let row: Vec<String> = (0..channels).map(|_| values.next().map_or_else(|| "0".into(), Value::text)).collect();
            text += &row.join(" ");
            text += "\n";
        }
        text
    }
}

fn write_joint(text: &mut String, i: usize, joints: &[&GenJoint], names: &[String], parents: &[Option<usize>], channels: &mut usize) {
    let j = joints[i];
    let offset = |o: [i8; 3]| o.map(|v| format!("{}", f64::from(v) / 10.0)).join(" ");
    *text += &format!("{} {}\n{{\nOFFSET {}\n", if i == 0 { "ROOT" } else { "JOINT" }, names[i], offset(j.offset));
    let list = j.channels.names();
    *channels += list.len();
    *text += &format!("CHANNELS {}{}\n", list.len(), list.iter().map(|c| format!(" {c}")).collect::<String>());
    let children: Vec<usize> = (0..joints.len()).filter(|&c| parents[c] == Some(i)).collect();
    for &c in &children {
        write_joint(text, c, joints, names, parents, channels);
    }
    // A leaf needs an End Site unless the generator leaves it out (which the parser judges).
    if let Some(end) = j.end_site.filter(|_| children.is_empty()) {
        *text += &format!("End Site\n{{\nOFFSET {}\n}}\n", offset(end));
    }
    *text += "}\n";
}

/// A joint a setting names: one of the capture's, or one it does not have.
#[derive(Debug, Arbitrary)]
enum JointRef {
    Index(u8),
    Unknown,
}

impl JointRef {
    fn name(&self, names: &[String]) -> String {
        match *self {
            JointRef::Index(i) => names[usize::from(i) % names.len()].clone(),
            JointRef::Unknown => "NoSuchJoint".into(),
        }
    }
}

/// Every setting of a scenario that a run reads (`params` needs a file and stays unset).
#[derive(Debug, Arbitrary)]
struct GenScenario {
    model: u8,
    controller: u8,
    kf: Option<Num>,
    kvc: Option<Num>,
    order: Option<u8>,
    kp: Option<Num>,
    unit_scale: Option<Num>,
    gravity: Option<Num>,
    up: Option<(u8, bool)>,
    ground: bool,
    friction: Option<Num>,
    floor: Option<Num>,
    frames: Option<[u8; 2]>,
    substeps: Option<u8>,
    uncontrolled: Vec<JointRef>,
    locked: Vec<JointRef>,
    masses: Vec<(JointRef, Num)>,
    scale: Vec<(JointRef, Num, Option<[u8; 2]>)>,
    position_channels: u8,
    tpose: u8,
    floor_fit: Option<bool>,
    residual: bool,
    body_mass: Option<Num>,
    torque_limit: Option<Num>,
    max_torque: Vec<(JointRef, Num)>,
    target_smoothing: Option<Num>,
}

impl GenScenario {
    fn config(&self, names: &[String]) -> SimConfig {
        let d = SimConfig::default();
        let num = |n: &Option<Num>, typical: f64| n.as_ref().map(|n| n.value(typical));
        SimConfig {
            model: [BodyModel::Independent, BodyModel::Skeleton, BodyModel::Constrained][usize::from(self.model) % 3],
            controller: [ControllerKind::Paper, ControllerKind::Pd, ControllerKind::Torque][usize::from(self.controller) % 3],
            kf: num(&self.kf, 60.0),
            kvc: num(&self.kvc, 1.0),
            // Mostly the valid odd orders 3..=19, sometimes anything.
            order: self.order.map(|n| if n < 200 { 3 + 2 * usize::from(n % 9) } else { usize::from(n - 200) }),
            kp: num(&self.kp, 900.0),
            unit_scale: num(&self.unit_scale, 0.056444),
            gravity: num(&self.gravity, 9.81).unwrap_or(d.gravity),
            up: self.up.map(|(a, negative)| UpAxis { axis: [Axis::X, Axis::Y, Axis::Z][usize::from(a) % 3], negative }),
            ground: self.ground,
            friction: num(&self.friction, 1.0).unwrap_or(d.friction),
            floor: num(&self.floor, 1.0),
            frames: self.frames.map(|[a, b]| [usize::from(a % 12), usize::from(b % 12)]),
            substeps: self.substeps.map(|k| usize::from(k % 40)),
            uncontrolled: self.uncontrolled.iter().take(MAX_LIST).map(|j| j.name(names)).collect(),
            locked: self.locked.iter().take(MAX_LIST).map(|j| j.name(names)).collect(),
            masses: self.masses.iter().take(MAX_LIST).map(|(j, m)| (j.name(names), m.value(1.0))).collect(),
            scale: self
                .scale
                .iter()
                .take(MAX_LIST)
                .map(|(j, kv, frames)| KvScale { joint: j.name(names), kv: kv.value(1.0), frames: frames.map(|[a, b]| [usize::from(a % 12), usize::from(b % 12)]) })
                .collect(),
            position_channels: [PositionChannels::Auto, PositionChannels::Replace, PositionChannels::Add][usize::from(self.position_channels) % 3],
            tpose: [TPosePolicy::Auto, TPosePolicy::Keep, TPosePolicy::Drop][usize::from(self.tpose) % 3],
            floor_fit: self.floor_fit.map(|stance| if stance { FloorFit::Stance } else { FloorFit::Lowest }),
            residual: self.residual,
            body_mass: num(&self.body_mass, 70.0).unwrap_or(d.body_mass),
            torque_limit: num(&self.torque_limit, 100.0),
            max_torque: self.max_torque.iter().take(MAX_LIST).map(|(j, t)| (j.name(names), t.value(100.0))).collect(),
            target_smoothing: num(&self.target_smoothing, 1.0 / 60.0),
            params: None,
        }
    }
}

#[derive(Debug, Arbitrary)]
struct Input {
    capture: GenCapture,
    scenario: GenScenario,
}

fuzz_target!(|input: Input| {
    let text = input.capture.to_bvh();
    let Ok(bvh) = Bvh::parse(text.as_bytes(), "fuzz.bvh") else {
        return;
    };
    // The scenario as a file would give it: written as TOML and read back.
    let path = Path::new("fuzz.toml");
    let generated = Scenario { path: path.to_path_buf(), config: input.scenario.config(&input.capture.names()) };
    let toml = generated.to_toml();
    let scenario = match Scenario::parse(&toml, path) {
        Ok(s) => s,
        Err(e) => panic!("a written scenario does not read back: {e}\n--- scenario ---\n{toml}"),
    };
    assert_eq!(scenario.to_toml(), toml, "the scenario changed in the TOML round trip");
    let config = scenario.config;
    // The capture-free checks every command makes first; a setting they refuse stops here.
    if config.validate().is_err() {
        return;
    }
    // Loading and preparing as `simulate` does: the scenario's position and T-pose rules.
    let options = CaptureOptions { position_channels: config.position_channels, tpose: config.tpose, ..CaptureOptions::default() };
    let capture = Capture::from_bvh(bvh, options);
    let prepared = PreparedCapture::new(&capture).with_source("fuzz.bvh");
    let Ok(out) = run(&prepared, &config, Record { trace: true, poses: true, momenta: true }) else {
        return;
    };
    // `--metrics` and `--json`.
    let _ = MetricsDoc::new(&out, "fuzz.bvh").to_json_pretty();
    // `--out result.bvh`: the export must be a file our own parser reads.
    let Ok(exported) = simulated_bvh(&capture, &prepared, &out) else {
        return;
    };
    let mut written = Vec::new();
    write_bvh(&exported, &mut written).expect("writing to memory");
    if let Err(e) = Bvh::parse(&written, "exported.bvh") {
        panic!("the exported BVH does not parse: {e}\n--- capture ---\n{text}\n--- exported ---\n{}", String::from_utf8_lossy(&written));
    }
    // `--out result.glb` / `.gltf`, with the options `simulate` gives the writer.
    let kinematics = Kinematics::new(&exported, config.position_channels);
    let total = exported.motion.frame_count();
    let opts = GltfOptions {
        metres_per_unit: out.info.metres_per_unit,
        up: config.up.unwrap_or(prepared.up_guess),
        body_radius_m: (BODY_RADIUS_FRACTION * prepared.figure_height() * out.info.metres_per_unit) as f32,
        frames: Some(total.saturating_sub(out.frames.len())..total),
    };
    if let Ok(doc) = gltf_from_bvh(&kinematics, &opts) {
        let _ = doc.to_glb();
        let _ = doc.to_gltf_json();
    }
});
