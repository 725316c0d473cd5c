//! Blender as the reader of what we write and of what we read. Our exports are meant for
//! Blender (and Maya, game engines), and Blender's BVH importer reads position channels, OFFSETs
//! and rotation orders its own way; our own parser reading the export back proves nothing about
//! that. So this test imports with Blender's own importer (PyPI's `bpy`, through
//! `scripts/blender_import.py`) and compares, frame by frame, every joint:
//! - `simulate X --out x.bvh --positions-out x.csv`: Blender's reading of x.bvh is x.csv, the
//!   simulated positions, within 0.51 mm (the exact export's 0.5 mm, and rounding) in the
//!   capture's real units, for the independent and the constrained models and the `torque`
//!   controller (a figure moved by joint torques, whose links open by millimetres under its
//!   weight: the export gives those joints translation channels), and Blender reads each export
//!   as our parser does;
//! - Blender's reading of the original X is ours (`positions --position-channels replace`, the
//!   rule Blender's importer follows), within 1 mm;
//! - `simulate X --model constrained --out x.glb --positions-out x.csv`: Blender's glTF importer
//!   reads x.glb as the simulation within 0.51 mm (the glTF is built from the same BVH export),
//!   and within 1 mm of what its BVH importer reads from that export; and the Khronos glTF
//!   validator reports no error and no warning on it (skipped where the validator is not
//!   installed, unless `MOCAPSIM_REQUIRE_GLTF_VALIDATOR=1`).
//!
//! It needs Blender: `scripts/install-blender.sh` puts bpy in `target/blender-venv` (or
//! `$MOCAPSIM_BLENDER_VENV`). Without it the test says so and passes, unless
//! `MOCAPSIM_REQUIRE_BLENDER=1`, which makes a missing Blender a failure.

mod common;
use common::*;

use mocapsim::bvh::UpAxis;
use mocapsim::gltf::AxisConversion;
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::process::Command;

/// At most this many frames of a capture are simulated and compared (Blender's import and
/// evaluation cost time per frame).
const FRAMES: usize = 120;

/// The bound on every joint of every frame, millimetres.
const BOUND_MM: f64 = 1.0;

/// The bound on Blender's reading of an export against the simulation: the exact export's
/// tolerance (`mocapsim_sim::export::STRETCH_TOLERANCE_M`, 0.5 mm) and the readers' and the
/// CSVs' rounding (Blender reads within 0.006 mm of our own parser), millimetres.
const EXPORT_BOUND_MM: f64 = 0.51;

/// Captures of the shared collection (relative to `../shared/data/bvh`) whose simulated export
/// Blender reads within [`EXPORT_BOUND_MM`] of the simulation, for every model.
const PASSING: &[&str] = &[
    "cmu/01_01.bvh",
    "cmu/01_14.bvh",
    "cmu/02_01.bvh",
    "cmu/12_01.bvh",
    "cmu/variants/002_03_iclone_ccbase.bvh",
    "cmu/variants/02_01_leeds_reexport.bvh",
    "cmu/variants/05_06_leeds_reexport.bvh",
    "cmu/variants/131_01_3dsmax.bvh",
    "cmu/variants/pfnn_hierarchy_fairmotion.bvh",
    "other/animdrawings_rokoko_jesse_dance.bvh",
    "other/bvh_anim_parser_sword_attack.bvh",
    "other/bvhpython_test_mocapbank.bvh",
    "other/bvhtools_test3.bvh",
    "other/mass_kick.bvh",
    "other/pybvh_bvh_test2.bvh",
    "other/pybvh_bvh_test3.bvh",
    "other/pybvh_fixture_full_precision_frame_time.bvh",
    "other/pybvh_fixture_rotation_first_root.bvh",
    "other/pymo_AV_8Walk_Meredith_HVHA_Rep1.bvh",
    "other/upenn_viewer_jump_from_stand_no_end_sites.bvh",
    // Several bones leaving one joint, now one compound body (they were known failures at
    // 2.5 to 45 mm with a body per bone).
    "cmu/variants/salsa_10_daz.bvh",
    "other/animdrawings_fair1_dab.bvh",
    "other/pybvh_bvh_test1.bvh",
    "other/bvhio_root_rotation_only.bvh",
    "other/mass_walk.bvh",
    // The independent model's free spheres, exported with translation channels where they
    // leave their bones (see `mocapsim_sim::export`).
    "cmu/variants/131_03_3dsmax.bvh",
    "cmu/variants/jumping_jacks_animdrawings_cmu1.bvh",
    "other/bvhpython_test_freebvh.bvh",
    // Chains of short bones whose links open by a few tenths of a millimetre each (martial's
    // fingers at the first step, Example's seven 2 mm neck vertebrae): 1.05 to 1.3 mm while
    // the constrained export kept every OFFSET, now those joints translate.
    "cmu/variants/martial_04_daz.bvh",
    "other/bvhfilesjl_Example.bvh",
    "other/sfu_0005_Jogging001.bvh",
];

/// Well-formed files left out, and why.
const LEFT_OUT: &[(&str, &str)] = &[
    ("other/avatar_Reference_all_joints_6ch.bvh", "a single frame: nothing to simulate"),
    ("other/bvhfilesjl_DAZ3D.bvh", "a single frame: nothing to simulate"),
    ("cmu/141_02.bvh", "the bundled fixtures/bvh/141_02.bvh, checked always"),
];

/// The runs whose exports are checked: a name, and the flags that make it.
const MODELS: [(&str, [&str; 2]); 3] =
    [("independent", ["--model", "independent"]), ("constrained", ["--model", "constrained"]), ("torque", ["--controller", "torque"])];

/// The venv's Python with bpy, or `None` (after saying so) when it is not installed;
/// `MOCAPSIM_REQUIRE_BLENDER=1` makes its absence a failure.
fn blender_python() -> Option<PathBuf> {
    let venv = std::env::var_os("MOCAPSIM_BLENDER_VENV").map(PathBuf::from).unwrap_or_else(|| root().join("target/blender-venv"));
    let python = venv.join("bin/python");
    let has_bpy = python.exists()
        && Command::new(&python)
            .args(["-c", "import importlib.util, sys; sys.exit(importlib.util.find_spec('bpy') is None)"])
            .status()
            .is_ok_and(|s| s.success());
    if has_bpy {
        return Some(python);
    }
    let why = format!("no bpy in {} (run scripts/install-blender.sh)", venv.display());
    assert!(std::env::var_os("MOCAPSIM_REQUIRE_BLENDER").is_none(), "MOCAPSIM_REQUIRE_BLENDER is set but there is {why}");
    eprintln!("skipping the Blender reader test: {why}");
    None
}

/// Positions keyed by (frame, joint) from a CSV whose frame is column 0, joint column
/// `joint_col`, and x, y, z the three columns after it.
fn read_positions(path: &Path, joint_col: usize) -> HashMap<(usize, String), [f64; 3]> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    lines.next().expect("a header line");
    lines
        .map(|line| {
            let cols: Vec<&str> = line.split(',').collect();
            let num = |k: usize| cols[k].parse::<f64>().unwrap_or_else(|e| panic!("{}: {line}: {e}", path.display()));
            let key = (cols[0].parse().unwrap(), cols[joint_col].to_string());
            (key, [num(joint_col + 1), num(joint_col + 2), num(joint_col + 3)])
        })
        .collect()
}

/// The largest distance (BVH units) between `ours` and Blender's `theirs` over `ours`' rows,
/// Blender's frame numbers being ours plus `shift`; every row of `ours` must be in `theirs`.
fn largest_gap(ours: &HashMap<(usize, String), [f64; 3]>, theirs: &HashMap<(usize, String), [f64; 3]>, shift: isize, what: &str) -> f64 {
    assert!(!ours.is_empty(), "{what}: nothing to compare");
    let mut worst: f64 = 0.0;
    for ((frame, joint), p) in ours {
        let key = ((*frame as isize + shift) as usize, joint.clone());
        let q = theirs.get(&key).unwrap_or_else(|| panic!("{what}: Blender has no {joint} at frame {}", key.0));
        worst = worst.max(((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt());
    }
    worst
}

/// Blender's glTF reading of a case's constrained run against the simulation, and against
/// Blender's BVH reading of the same run's BVH export, in mm (glTF's metres).
fn gltf_gaps(case: &Case) -> (f64, f64) {
    let g = &case.gltf;
    let what = format!("{} glTF", case.name);
    let to_gltf = |rows: HashMap<(usize, String), [f64; 3]>| -> HashMap<(usize, String), [f64; 3]> {
        rows.into_iter().map(|(k, p)| (k, g.axes.point(glam::DVec3::from_array(p)).to_array())).collect()
    };
    let simulated = to_gltf(read_positions(&g.simulated, 2));
    let blender = read_positions(&g.blender, 1);
    let first = simulated.keys().map(|(f, _)| *f).min().unwrap();
    let sim_mm = largest_gap(&simulated, &blender, -(first as isize), &what) * 1000.0;
    // Blender's BVH reading of the constrained export: its frame k is glTF key k (after a kept
    // T-pose frame, which the glTF does not have).
    let run = case.runs.iter().find(|r| r.model == "constrained").unwrap();
    let bvh_reading = to_gltf(read_positions(&run.blender, 1));
    let frames: BTreeSet<usize> = bvh_reading.keys().map(|(f, _)| *f).collect();
    let keys: BTreeSet<usize> = blender.keys().map(|(f, _)| *f).collect();
    let tpose = frames.len() - keys.len();
    let bvh_reading: HashMap<_, _> = bvh_reading.into_iter().filter(|((f, _), _)| *f >= tpose).collect();
    let readers_mm = largest_gap(&bvh_reading, &blender, -(tpose as isize), &what) * 1000.0;
    (sim_mm, readers_mm)
}

/// One capture's runs: what `mocapsim` wrote, and what Blender is to read.
struct Case {
    name: String,
    metres_per_unit: f64,
    /// Per model: the model, the exported BVH, the simulated positions, our
    /// reading of the BVH and Blender's.
    runs: Vec<Run>,
    /// The capture, our reading of it, Blender's, and the frames compared (FIRST:LAST).
    original: (PathBuf, PathBuf, PathBuf, String),
    /// The constrained run exported as glTF.
    gltf: GltfRun,
}

/// A constrained run written as glTF: the file, the simulated positions, Blender's reading,
/// and the conversion from the capture's frame to glTF's.
struct GltfRun {
    glb: PathBuf,
    simulated: PathBuf,
    blender: PathBuf,
    axes: AxisConversion,
}

/// One simulation of a capture.
struct Run {
    model: &'static str,
    bvh: PathBuf,
    simulated: PathBuf,
    ours: PathBuf,
    blender: PathBuf,
}

/// Runs `info`, `simulate` and `positions` (per model, on the export) and `positions` on the
/// capture, in `dir`.
fn prepare(name: &str, capture: &Path, dir: &Path) -> Case {
    let file = capture.to_str().unwrap();
    let o = mocapsim(["info", file, "--json"]);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    let info: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let metres_per_unit = info["units"]["metres_per_unit"].as_f64().unwrap();
    let frames = info["frames"].as_u64().unwrap() as usize;
    let first = info["first_frame"].as_u64().unwrap() as usize;
    let last = (frames - 1).min(first + FRAMES - 1);
    let range = format!("{first}:{last}");
    let mut runs = Vec::new();
    for (model, flags) in MODELS {
        let path = |suffix: &str| dir.join(format!("{model}{suffix}"));
        let run = Run { model, bvh: path(".bvh"), simulated: path(".csv"), ours: path(".ours.csv"), blender: path(".blender.csv") };
        let (bvh, csv) = (run.bvh.to_str().unwrap(), run.simulated.to_str().unwrap());
        let o = mocapsim(["simulate", file, flags[0], flags[1], "--frames", &range, "--out", bvh, "--positions-out", csv]);
        assert!(o.status.success(), "{name} {model}: {}", stderr(&o));
        // Every frame, numbered from 0 as Blender's reading is.
        let o = mocapsim(["positions", bvh, "--tpose", "keep", "--out", run.ours.to_str().unwrap()]);
        assert!(o.status.success(), "{name} {model}: {}", stderr(&o));
        runs.push(run);
    }
    let ours = dir.join("original.csv");
    let o = mocapsim(["positions", file, "--position-channels", "replace", "--out", ours.to_str().unwrap()]);
    assert!(o.status.success(), "{name}: {}", stderr(&o));
    let up: UpAxis = info["up_axis"].as_str().unwrap().parse().unwrap();
    let gltf = GltfRun {
        glb: dir.join("constrained.glb"),
        simulated: dir.join("constrained.glb.csv"),
        blender: dir.join("constrained.glb.blender.csv"),
        axes: AxisConversion::new(metres_per_unit, up),
    };
    let (glb, csv) = (gltf.glb.to_str().unwrap(), gltf.simulated.to_str().unwrap());
    let o = mocapsim(["simulate", file, "--model", "constrained", "--frames", &range, "--out", glb, "--positions-out", csv]);
    assert!(o.status.success(), "{name} glTF: {}", stderr(&o));
    Case { name: name.to_string(), metres_per_unit, runs, original: (capture.to_path_buf(), ours, dir.join("original.blender.csv"), range), gltf }
}

#[test]
fn blender_reads_our_exports_and_our_readings_of_captures() {
    let Some(python) = blender_python() else { return };
    let started = std::time::Instant::now();
    let mut list: Vec<(String, PathBuf)> = vec![("fixtures/bvh/141_02.bvh".into(), fixture("141_02.bvh"))];
    let shared_dir = root().join("../shared/data/bvh");
    if shared_dir.is_dir() {
        // Every well-formed file of the collection is in exactly one list, so a new one is not
        // silently left out.
        let listed: Vec<&str> = PASSING.iter().copied().chain(LEFT_OUT.iter().map(|(f, _)| *f)).collect();
        let unique: BTreeSet<&str> = listed.iter().copied().collect();
        assert_eq!(unique.len(), listed.len(), "a file is listed twice");
        for sub in ["cmu", "cmu/variants", "other"] {
            for entry in std::fs::read_dir(shared_dir.join(sub)).unwrap() {
                let file = entry.unwrap().file_name().into_string().unwrap();
                if file.ends_with(".bvh") {
                    let rel = format!("{sub}/{file}");
                    assert!(unique.contains(rel.as_str()), "{rel} is in neither PASSING nor LEFT_OUT");
                }
            }
        }
    }
    for rel in PASSING {
        list.extend(shared(rel).map(|p| (rel.to_string(), p)));
    }

    // Simulate on both cores, then one Blender process imports everything.
    let dir = tempfile::tempdir().unwrap();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let cases: Vec<Case> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..2)
            .map(|_| {
                s.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                        let Some((name, path)) = list.get(i) else { break };
                        let case_dir = dir.path().join(i.to_string());
                        std::fs::create_dir(&case_dir).unwrap();
                        done.push((i, prepare(name, path, &case_dir)));
                    }
                    done
                })
            })
            .collect();
        let mut all: Vec<(usize, Case)> = workers.into_iter().flat_map(|w| w.join().unwrap()).collect();
        all.sort_by_key(|(i, _)| *i);
        all.into_iter().map(|(_, c)| c).collect()
    });
    let jobs = dir.path().join("jobs.tsv");
    let mut text = String::new();
    for case in &cases {
        for run in &case.runs {
            text += &format!("{}\t{}\n", run.bvh.display(), run.blender.display());
        }
        let (capture, _, blender, range) = &case.original;
        text += &format!("{}\t{}\t{range}\n", capture.display(), blender.display());
        text += &format!("{}\t{}\n", case.gltf.glb.display(), case.gltf.blender.display());
    }
    std::fs::write(&jobs, text).unwrap();
    let o = Command::new(&python).arg(root().join("scripts/blender_import.py")).arg("--batch").arg(&jobs).output().unwrap();
    assert!(o.status.success(), "Blender's import failed:\n{}\n{}", stdout(&o), stderr(&o));

    // Every capture's .glb passes the Khronos validator too (when installed; CI requires it).
    let validator = gltf_validator();
    let mut failures = Vec::new();
    eprintln!("max error, mm: Blender's reading of the export against the simulation (and against ours), and of the capture against ours");
    eprintln!("{:<52} {:>22} {:>22} {:>22} {:>10} {:>22}", "capture", "independent", "constrained", "torque", "original", "glTF (vs Blender's BVH)");
    for case in &cases {
        let mm = |units: f64| units * case.metres_per_unit * 1000.0;
        let mut row = String::new();
        for run in &case.runs {
            let what = format!("{} {}", case.name, run.model);
            let (simulated, ours, blender) = (read_positions(&run.simulated, 2), read_positions(&run.ours, 2), read_positions(&run.blender, 1));
            // Frame k of the export is the k-th simulated frame, after a kept T-pose frame.
            let simulated_frames: BTreeSet<usize> = simulated.keys().map(|(f, _)| *f).collect();
            let exported_frames: BTreeSet<usize> = blender.keys().map(|(f, _)| *f).collect();
            let tpose = exported_frames.len() - simulated_frames.len();
            assert!(tpose <= 1, "{what}: {} exported frames for {} simulated", exported_frames.len(), simulated_frames.len());
            let shift = tpose as isize - *simulated_frames.first().unwrap() as isize;
            let err = mm(largest_gap(&simulated, &blender, shift, &what));
            if err > EXPORT_BOUND_MM {
                failures.push(format!("{what}: Blender reads the export {err:.4} mm from the simulation (bound {EXPORT_BOUND_MM} mm)"));
            }
            // Whatever the export's own error, Blender and our parser read the same file.
            assert_eq!(ours.len(), blender.len(), "{what}: our reading and Blender's have different rows");
            let readers = mm(largest_gap(&ours, &blender, 0, &what));
            if readers > BOUND_MM {
                failures.push(format!("{what}: Blender reads the export {readers:.4} mm from our reading of it (bound {BOUND_MM} mm)"));
            }
            row += &format!(" {:>10.4} ({:>9.6})", err, readers);
        }
        let (_, ours, blender, range) = &case.original;
        let (ours, blender) = (read_positions(ours, 2), read_positions(blender, 1));
        let (a, b) = range.split_once(':').unwrap();
        let range = a.parse::<usize>().unwrap()..=b.parse::<usize>().unwrap();
        let ours: HashMap<_, _> = ours.into_iter().filter(|((f, _), _)| range.contains(f)).collect();
        let err = mm(largest_gap(&ours, &blender, 0, &format!("{} original", case.name)));
        if err > BOUND_MM {
            failures.push(format!("{} original: Blender reads it {err:.4} mm from our reading (bound {BOUND_MM} mm)", case.name));
        }
        if let Some(v) = &validator {
            assert_gltf_valid(v, &case.gltf.glb);
        }
        let (sim_mm, readers_mm) = gltf_gaps(case);
        if sim_mm > EXPORT_BOUND_MM {
            failures.push(format!("{} glTF: Blender reads it {sim_mm:.4} mm from the simulation (bound {EXPORT_BOUND_MM} mm)", case.name));
        }
        if readers_mm > BOUND_MM {
            failures.push(format!("{} glTF: Blender's glTF and BVH readings differ by {readers_mm:.4} mm (bound {BOUND_MM} mm)", case.name));
        }
        eprintln!("{:<52}{row} {err:>10.6} {sim_mm:>10.4} ({readers_mm:>9.6})", case.name);
    }
    eprintln!("{} captures in {:.1} s", cases.len(), started.elapsed().as_secs_f64());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
