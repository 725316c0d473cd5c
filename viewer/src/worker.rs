//! Runs backend calls on background threads and hands results back to the UI.
//!
//! Simulations run one at a time: a request made while one is running is kept
//! as "pending" (only the newest is kept) and started when the current one ends.
//! Other tasks (exports, scenario files, stills) each get their own thread.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};

use mocapsim_output::{Overwrite, write_bytes};
use mocapsim_sim::SimConfig;

use crate::backend::Backend;
use crate::playback::Playback;

/// Called from worker threads whenever there is something new (e.g. to repaint the UI).
pub type Notify = Arc<dyn Fn() + Send + Sync>;

/// A one-off background task.
pub enum Task {
    /// Write the simulated motion as BVH.
    ExportBvh(SimConfig, PathBuf),
    /// Write the metrics JSON to a file.
    ExportMetrics(SimConfig, PathBuf),
    /// Read settings from a scenario file.
    LoadScenario(PathBuf),
    /// Write settings to a scenario file.
    SaveScenario(SimConfig, PathBuf),
    /// Any other blocking job (e.g. rendering a still); returns a message for the user.
    Custom(String, Box<dyn FnOnce() -> Result<String, String> + Send>),
}

/// What a worker thread reports back.
#[derive(Debug)]
pub enum Event {
    /// Progress of the running simulation, `0.0..=1.0`.
    Progress(f32),
    /// A simulation finished; `settings` are the ones it ran with.
    Simulated {
        /// SimConfig the run used.
        settings: SimConfig,
        /// The run (boxed: a playback is large beside the other events), or the backend's error.
        result: Result<Box<Playback>, String>,
    },
    /// A scenario file was read.
    ScenarioLoaded(Result<SimConfig, String>),
    /// A task finished: a message for the user, or an error.
    TaskDone(Result<String, String>),
}

/// Owns the channel to the worker threads and the simulation queue.
pub struct Worker {
    backend: Arc<dyn Backend>,
    notify: Notify,
    tx: Sender<Event>,
    rx: Receiver<Event>,
    simulating: bool,
    pending: Option<SimConfig>,
    progress: f32,
    tasks_running: usize,
}

impl Worker {
    /// A worker calling `backend`; `notify` is called after each event is sent.
    pub fn new(backend: Arc<dyn Backend>, notify: Notify) -> Worker {
        let (tx, rx) = channel();
        Worker { backend, notify, tx, rx, simulating: false, pending: None, progress: 0.0, tasks_running: 0 }
    }

    /// Asks for a simulation with `settings`; replaces any request still waiting.
    pub fn simulate(&mut self, settings: SimConfig) {
        if self.simulating {
            self.pending = Some(settings);
        } else {
            self.start_simulation(settings);
        }
    }

    /// Whether a simulation is running or waiting.
    pub fn is_simulating(&self) -> bool {
        self.simulating || self.pending.is_some()
    }

    /// Progress of the running simulation, `0.0..=1.0`.
    pub fn progress(&self) -> f32 {
        self.progress
    }

    /// Number of one-off tasks still running.
    pub fn tasks_running(&self) -> usize {
        self.tasks_running
    }

    /// Starts a one-off task on its own thread.
    pub fn run_task(&mut self, task: Task) {
        let backend = Arc::clone(&self.backend);
        let tx = self.tx.clone();
        let notify = Arc::clone(&self.notify);
        self.tasks_running += 1;
        std::thread::spawn(move || {
            let event = run_task(backend.as_ref(), task);
            // A closed channel means the viewer is gone; nothing left to tell.
            let _ = tx.send(event);
            notify();
        });
    }

    /// Collects everything the threads reported since the last call, starting
    /// the pending simulation when the running one has finished.
    pub fn poll(&mut self) -> Vec<Event> {
        let mut events = Vec::new();
        while let Ok(event) = self.rx.try_recv() {
            match &event {
                Event::Progress(p) => self.progress = *p,
                Event::Simulated { .. } => {
                    self.simulating = false;
                    self.progress = 1.0;
                }
                Event::ScenarioLoaded(_) | Event::TaskDone(_) => {
                    self.tasks_running = self.tasks_running.saturating_sub(1);
                }
            }
            events.push(event);
        }
        if !self.simulating
            && let Some(next) = self.pending.take()
        {
            self.start_simulation(next);
        }
        events
    }

    fn start_simulation(&mut self, settings: SimConfig) {
        self.simulating = true;
        self.progress = 0.0;
        let backend = Arc::clone(&self.backend);
        let tx = self.tx.clone();
        let notify = Arc::clone(&self.notify);
        std::thread::spawn(move || {
            let progress = |p: f32| {
                let _ = tx.send(Event::Progress(p.clamp(0.0, 1.0)));
                notify();
            };
            let result = match settings.validate() {
                Ok(()) => backend
                    .simulate(&settings, &progress)
                    .and_then(|p| p.validate().map(|()| p).map_err(|e| format!("the simulator returned bad data: {e}"))),
                Err(e) => Err(format!("invalid settings: {e}")),
            };
            let _ = tx.send(Event::Simulated { settings, result: result.map(Box::new) });
            notify();
        });
    }
}

fn run_task(backend: &dyn Backend, task: Task) -> Event {
    let done = |r: Result<String, String>| Event::TaskDone(r);
    let source = backend.capture_info().source;
    let inputs: Vec<&Path> = source.iter().map(PathBuf::as_path).collect();
    match task {
        Task::ExportBvh(s, path) => done(
            backend
                .export_bvh(&s, &path)
                .map(|()| format!("Wrote simulated BVH to {}", path.display()))
                .map_err(|e| format!("BVH export to {} failed: {e}", path.display())),
        ),
        Task::ExportMetrics(s, path) => done(
            backend
                .metrics_json(&s)
                .and_then(|json| write_bytes(&path, Overwrite::Allow, &inputs, json.as_bytes()).map_err(|e| e.to_string()))
                .map(|()| format!("Wrote metrics to {}", path.display()))
                .map_err(|e| format!("metrics export to {} failed: {e}", path.display())),
        ),
        Task::LoadScenario(path) => {
            Event::ScenarioLoaded(backend.load_scenario(&path).map_err(|e| format!("could not load scenario {}: {e}", path.display())))
        }
        Task::SaveScenario(s, path) => done(
            backend
                .save_scenario(&s, &path)
                .map(|()| format!("Saved scenario to {}", path.display()))
                .map_err(|e| format!("could not save scenario {}: {e}", path.display())),
        ),
        Task::Custom(_, job) => done(job()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::backend::CaptureInfo;
    use std::sync::Mutex;
    use std::time::{Duration, Instant};

    /// Records the kf of each run; each run takes a little while.
    struct Recorder {
        runs: Mutex<Vec<f64>>,
    }

    impl Backend for Recorder {
        fn capture_info(&self) -> CaptureInfo {
            CaptureInfo::default()
        }
        fn simulate(&self, s: &SimConfig, progress: &dyn Fn(f32)) -> Result<Playback, String> {
            progress(0.5);
            std::thread::sleep(Duration::from_millis(50));
            let kf = s.kf.unwrap_or(1.0);
            self.runs.lock().map_err(|e| e.to_string())?.push(kf);
            if kf > 100.0 {
                return Err("exploded".into());
            }
            Ok(Playback { frame_time: 0.1, ghost: vec![vec![]], bodies: vec![vec![]], sq_error: vec![vec![]], ..Default::default() })
        }
        fn export_bvh(&self, _: &SimConfig, _: &Path) -> Result<(), String> {
            Err("no BVH here".into())
        }
        fn metrics_json(&self, _: &SimConfig) -> Result<String, String> {
            Ok("{\"ok\":true}".into())
        }
        fn load_scenario(&self, _: &Path) -> Result<SimConfig, String> {
            Ok(SimConfig::default())
        }
        fn save_scenario(&self, _: &SimConfig, _: &Path) -> Result<(), String> {
            Ok(())
        }
    }

    fn wait_for(worker: &mut Worker, mut done: impl FnMut(&Event) -> bool) -> Vec<Event> {
        let start = Instant::now();
        let mut all = Vec::new();
        while start.elapsed() < Duration::from_secs(10) {
            let events = worker.poll();
            let finished = events.iter().any(&mut done);
            all.extend(events);
            if finished {
                return all;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        panic!("timed out; got {all:?}");
    }

    fn with_kf(kf: f64) -> SimConfig {
        SimConfig { kf: Some(kf), ..SimConfig::default() }
    }

    #[test]
    fn requests_during_a_run_collapse_to_the_newest() {
        let backend = Arc::new(Recorder { runs: Mutex::new(Vec::new()) });
        let mut worker = Worker::new(backend.clone(), Arc::new(|| {}));
        worker.simulate(with_kf(1.0));
        worker.simulate(with_kf(2.0));
        worker.simulate(with_kf(3.0));
        assert!(worker.is_simulating());
        let mut finished = Vec::new();
        while finished.len() < 2 {
            for e in wait_for(&mut worker, |e| matches!(e, Event::Simulated { .. })) {
                if let Event::Simulated { settings, result } = e {
                    assert!(result.is_ok());
                    finished.push(settings.kf.unwrap_or(1.0));
                }
            }
        }
        assert_eq!(finished, vec![1.0, 3.0]);
        assert_eq!(*backend.runs.lock().expect("lock"), vec![1.0, 3.0]);
        assert!(!worker.is_simulating());
    }

    #[test]
    fn errors_and_invalid_settings_come_back_as_events() {
        let backend = Arc::new(Recorder { runs: Mutex::new(Vec::new()) });
        let mut worker = Worker::new(backend.clone(), Arc::new(|| {}));
        worker.simulate(with_kf(1000.0));
        let events = wait_for(&mut worker, |e| matches!(e, Event::Simulated { .. }));
        assert!(events.iter().any(|e| matches!(e, Event::Progress(p) if *p == 0.5)));
        assert!(events.iter().any(|e| matches!(e, Event::Simulated { result: Err(m), .. } if m == "exploded")));

        worker.simulate(SimConfig { order: Some(4), ..SimConfig::default() });
        let events = wait_for(&mut worker, |e| matches!(e, Event::Simulated { .. }));
        assert!(events.iter().any(|e| matches!(e, Event::Simulated { result: Err(m), .. } if m.contains("order"))));

        worker.run_task(Task::ExportBvh(SimConfig::default(), "x.bvh".into()));
        let events = wait_for(&mut worker, |e| matches!(e, Event::TaskDone(_)));
        assert!(events.iter().any(|e| matches!(e, Event::TaskDone(Err(m)) if m.contains("no BVH here"))));
        assert_eq!(worker.tasks_running(), 0);
    }

    #[test]
    fn bad_playback_from_the_backend_is_an_error() {
        struct Bad;
        impl Backend for Bad {
            fn capture_info(&self) -> CaptureInfo {
                CaptureInfo::default()
            }
            fn simulate(&self, _: &SimConfig, _: &dyn Fn(f32)) -> Result<Playback, String> {
                Ok(Playback::default())
            }
            fn export_bvh(&self, _: &SimConfig, _: &Path) -> Result<(), String> {
                Ok(())
            }
            fn metrics_json(&self, _: &SimConfig) -> Result<String, String> {
                Ok(String::new())
            }
            fn load_scenario(&self, _: &Path) -> Result<SimConfig, String> {
                Ok(SimConfig::default())
            }
            fn save_scenario(&self, _: &SimConfig, _: &Path) -> Result<(), String> {
                Ok(())
            }
        }
        let mut worker = Worker::new(Arc::new(Bad), Arc::new(|| {}));
        worker.simulate(SimConfig::default());
        let events = wait_for(&mut worker, |e| matches!(e, Event::Simulated { .. }));
        assert!(events.iter().any(|e| matches!(e, Event::Simulated { result: Err(m), .. } if m.contains("bad data"))));
    }

    #[test]
    fn metrics_are_written_to_the_file() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("m.json");
        let mut worker = Worker::new(Arc::new(Recorder { runs: Mutex::new(Vec::new()) }), Arc::new(|| {}));
        worker.run_task(Task::ExportMetrics(SimConfig::default(), path.clone()));
        let events = wait_for(&mut worker, |e| matches!(e, Event::TaskDone(_)));
        assert!(events.iter().any(|e| matches!(e, Event::TaskDone(Ok(_)))));
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "{\"ok\":true}");
    }
}
