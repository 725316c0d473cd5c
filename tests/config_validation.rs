//! One bad setting, one message, whichever way in: the library's `SimConfig::validate` and
//! `run`, the viewer's worker, and the `simulate`, `tune`, `compare` and `render` commands of
//! the built binary (exit 2, nothing written). Guards against the entry points drifting apart
//! again (the viewer once had rules of its own, and `tune` reported a bad base setting as every
//! candidate failing).

mod common;
use common::*;
use mocapsim::sim::{PreparedCapture, Record, Scenario, SimConfig, run};
use std::path::Path;

/// A bad setting: its scenario TOML, the flags that say the same (where flags can), and the
/// message every entry point gives.
struct Bad {
    toml: &'static str,
    flags: &'static [&'static str],
    message: &'static str,
}

const TABLE: &[Bad] = &[
    Bad { toml: "kf = 0", flags: &["--kf=0"], message: "kf: must be a positive number, got 0" },
    Bad { toml: "kf = -1", flags: &["--kf=-1"], message: "kf: must be a positive number, got -1" },
    Bad { toml: "kvc = nan", flags: &["--kvc=nan"], message: "kvc: must be a finite number, got NaN" },
    Bad { toml: "kp = -1", flags: &["--kp=-1"], message: "kp: must not be negative, got -1" },
    Bad { toml: "kf = 1e200", flags: &["--kf=1e200"], message: "kp: must be a finite number, got inf" },
    Bad { toml: "order = 4", flags: &["--order=4"], message: "order: must be odd and from 3 to 19, got 4" },
    Bad { toml: "order = 21", flags: &["--order=21"], message: "order: must be odd and from 3 to 19, got 21" },
    Bad { toml: "unit_scale = 0", flags: &["--unit-scale=0"], message: "unit_scale: must be a positive number, got 0" },
    Bad {
        toml: "gravity = -1",
        flags: &["--gravity=-1"],
        message: "gravity: is a magnitude along the down direction; give it as a positive number (0 turns gravity off)",
    },
    Bad { toml: "gravity = nan", flags: &["--gravity=nan"], message: "gravity: must be a finite number, got NaN" },
    Bad { toml: "friction = -1", flags: &["--friction=-1"], message: "friction: must not be negative" },
    Bad { toml: "floor = inf", flags: &["--floor=inf"], message: "floor: must be a finite number, got inf" },
    Bad { toml: "substeps = 0", flags: &["--substeps=0"], message: "substeps: must be from 1 to 32, got 0" },
    Bad { toml: "substeps = 33", flags: &["--substeps=33"], message: "substeps: must be from 1 to 32, got 33" },
    Bad {
        toml: "controller = \"torque\"\nbody_mass = 0",
        flags: &["--controller=torque", "--body-mass=0"],
        message: "body_mass: must be a positive number, got 0",
    },
    Bad {
        toml: "controller = \"torque\"\ntorque_limit = -3",
        flags: &["--controller=torque", "--max-torque=-3"],
        message: "torque_limit: must be a positive number, got -3",
    },
    Bad {
        toml: "controller = \"torque\"\ntarget_smoothing = -1",
        flags: &["--controller=torque", "--target-smoothing=-1"],
        message: "target_smoothing: must not be negative, got -1",
    },
    Bad {
        toml: "controller = \"torque\"\nmodel = \"skeleton\"",
        flags: &["--controller=torque", "--model=skeleton"],
        message: "controller: `torque` needs the constrained model (got `skeleton`): joint torques act between linked bodies, and only the constrained model links them",
    },
    Bad { toml: "[masses]\nHips = 0", flags: &[], message: "masses.Hips: must be a positive number, got 0" },
    Bad { toml: "[max_torque]\nNeck = -1", flags: &[], message: "max_torque.Neck: must be a positive number, got -1" },
    Bad { toml: "[[scale]]\njoint = \"Head\"\nkv = inf", flags: &[], message: "scale[0].kv: must be a finite number, got inf" },
];

const CAPTURE: &str = "fixtures/bvh/141_02.bvh";

fn capture() -> PreparedCapture {
    PreparedCapture::new(&mocapsim::bvh::Capture::load(root().join(CAPTURE), Default::default()).unwrap())
}

/// Asserts `mocapsim args` exits 2 with `message` and writes nothing to `outputs`.
fn refused(args: &[&str], outputs: &[&Path], message: &str) {
    let o = mocapsim(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    assert_eq!(stderr(&o), format!("mocapsim: error: {message}\n"), "{args:?}");
    for out in outputs {
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

#[test]
fn the_library_gives_each_message_and_the_key_it_starts_with() {
    let prepared = capture();
    for bad in TABLE {
        let config = Scenario::parse(bad.toml, Path::new("bad.toml")).unwrap().config;
        let e = config.validate().expect_err(bad.toml);
        assert_eq!(e.to_string(), bad.message, "{}", bad.toml);
        assert!(bad.message.starts_with(&format!("{}: ", e.key())), "{}: key {}", bad.toml, e.key());
        let e = run(&prepared, &config, Record::default()).expect_err(bad.toml);
        assert_eq!(e.to_string(), bad.message, "run, {}", bad.toml);
    }
}

#[test]
fn the_commands_refuse_each_setting_with_the_same_message_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name);
    let (metrics, tuned, compared, stills) = (path("m.json"), path("t.json"), path("c.json"), path("s.png"));
    let good = path("good.toml");
    std::fs::write(&good, "").unwrap();
    for (i, bad) in TABLE.iter().enumerate() {
        let scenario = path(&format!("bad{i}.toml"));
        std::fs::write(&scenario, bad.toml).unwrap();
        let scenario = scenario.to_str().unwrap();
        let from_file = format!("{scenario}: {}", bad.message);
        let sim = ["simulate", CAPTURE, "--metrics", metrics.to_str().unwrap()];
        let tune = ["tune", CAPTURE, "--points", "1", "--max-order", "3", "--out", tuned.to_str().unwrap()];
        let render = ["render", CAPTURE, "--frames", "2", "--out", stills.to_str().unwrap()];
        let mut commands = vec![(&sim[..], &metrics), (&tune[..], &tuned)];
        if cfg!(feature = "viewer") {
            commands.push((&render[..], &stills));
        }
        for (command, out) in commands {
            refused(&[command, &["--scenario", scenario]].concat(), &[out], &from_file);
            // `tune` searches the order itself and refuses `--order` whatever its value.
            if !(bad.flags.is_empty() || command[0] == "tune" && bad.flags[0].starts_with("--order")) {
                refused(&[command, bad.flags].concat(), &[out], bad.message);
            }
        }
        let compare = ["compare", scenario, good.to_str().unwrap(), CAPTURE, "--out", compared.to_str().unwrap()];
        refused(&compare, &[&compared], &from_file);
    }
}

/// The viewer's worker refuses the settings before its backend is asked to simulate.
#[cfg(feature = "viewer")]
#[test]
fn the_viewer_refuses_each_setting_with_the_same_message() {
    use mocapsim::viewer::backend::{Backend, CaptureInfo};
    use mocapsim::viewer::playback::Playback;
    use mocapsim::viewer::worker::{Event, Worker};
    use std::sync::Arc;
    use std::time::{Duration, Instant};

    /// A backend that only says it was reached.
    struct Unreachable;
    impl Backend for Unreachable {
        fn capture_info(&self) -> CaptureInfo {
            CaptureInfo::default()
        }
        fn simulate(&self, _: &SimConfig, _: &dyn Fn(f32)) -> Result<Playback, String> {
            Err("the backend was asked to simulate".into())
        }
        fn export_bvh(&self, _: &SimConfig, _: &Path) -> Result<(), String> {
            Err("unused".into())
        }
        fn metrics_json(&self, _: &SimConfig) -> Result<String, String> {
            Err("unused".into())
        }
        fn load_scenario(&self, _: &Path) -> Result<SimConfig, String> {
            Err("unused".into())
        }
        fn save_scenario(&self, _: &SimConfig, _: &Path) -> Result<(), String> {
            Err("unused".into())
        }
    }

    let mut worker = Worker::new(Arc::new(Unreachable), Arc::new(|| {}));
    for bad in TABLE {
        worker.simulate(Scenario::parse(bad.toml, Path::new("bad.toml")).unwrap().config);
        let started = Instant::now();
        let result = loop {
            let done = worker.poll().into_iter().find_map(|e| match e {
                Event::Simulated { result, .. } => Some(result),
                _ => None,
            });
            if let Some(result) = done {
                break result;
            }
            assert!(started.elapsed() < Duration::from_secs(30), "no answer for {}", bad.toml);
            std::thread::sleep(Duration::from_millis(5));
        };
        assert_eq!(result.err(), Some(format!("invalid settings: {}", bad.message)), "{}", bad.toml);
    }
}
