//! The eframe application: window layout, state, and wiring between the parts.

mod files;
mod messages;
mod plot;
mod screenshot;
mod settings_panel;
mod timeline;
mod view3d;

use std::sync::{Arc, Mutex};

use eframe::egui;
use mocapsim_sim::SimConfig;

use crate::backend::{Backend, CaptureInfo};
use crate::playback::Playback;
use crate::render::{render_stills, save_png};
use crate::worker::{Event, Task, Worker};
use files::{FileAction, FilePaths};
use messages::Messages;
use screenshot::Screenshot;
pub use screenshot::ScreenshotRequest;
use timeline::Timeline;
use view3d::{View3d, ViewGpu};

/// Options for [`run_viewer_with`].
#[derive(Clone, Debug)]
pub struct ViewerOptions {
    /// Window title.
    pub title: String,
    /// Screenshot-and-quit mode.
    pub screenshot: Option<ScreenshotRequest>,
}

/// Opens the viewer window titled `title` and runs until it is closed.
pub fn run_viewer(backend: Box<dyn Backend>, initial: SimConfig, title: String) -> Result<(), String> {
    run_viewer_with(backend, initial, ViewerOptions { title, screenshot: None })
}

/// Like [`run_viewer`], with extra options (e.g. a screenshot).
pub fn run_viewer_with(backend: Box<dyn Backend>, initial: SimConfig, options: ViewerOptions) -> Result<(), String> {
    let outcome: Arc<Mutex<Option<Result<(), String>>>> = Arc::new(Mutex::new(None));
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title(options.title.clone())
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([640.0, 480.0]),
        renderer: eframe::Renderer::Wgpu,
        // The 3D view brings its own depth buffer and MSAA; the egui pass needs neither.
        multisampling: 1,
        depth_buffer: 0,
        ..Default::default()
    };
    let app_outcome = Arc::clone(&outcome);
    eframe::run_native(
        &options.title,
        native,
        Box::new(move |cc| {
            let app = ViewerApp::new(cc, Arc::from(backend), initial, options.screenshot, app_outcome)?;
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| {
        format!(
            "could not run the viewer window ({e}). If no graphics adapter is available, on Debian \
             `apt-get install mesa-vulkan-drivers` provides a software Vulkan driver (lavapipe)."
        )
    })?;
    let result = outcome.lock().map_err(|_| "viewer state was poisoned".to_string())?.take();
    result.unwrap_or(Ok(()))
}

/// The viewer's state.
struct ViewerApp {
    worker: Worker,
    /// The capture being simulated.
    info: CaptureInfo,
    /// Settings as edited in the side panel.
    settings: SimConfig,
    /// Settings of the last simulation request.
    requested: SimConfig,
    playback: Option<Playback>,
    /// Settings of the run in `playback`: what the BVH and metrics exports write.
    shown: Option<SimConfig>,
    mean_series: Vec<[f64; 2]>,
    /// The shown run's force series (residual, ground-carried), when it has forces.
    force_series: Option<plot::ForceSeries>,
    timeline: Timeline,
    view: View3d,
    selected: Option<usize>,
    hovered: Option<usize>,
    files: FilePaths,
    messages: Messages,
    settings_error: Option<String>,
    screenshot: Option<Screenshot>,
    outcome: Arc<Mutex<Option<Result<(), String>>>>,
}

impl ViewerApp {
    fn new(
        cc: &eframe::CreationContext<'_>,
        backend: Arc<dyn Backend>,
        initial: SimConfig,
        screenshot: Option<ScreenshotRequest>,
        outcome: Arc<Mutex<Option<Result<(), String>>>>,
    ) -> Result<ViewerApp, String> {
        let render_state = cc.wgpu_render_state.as_ref().ok_or("the viewer needs eframe's wgpu renderer, which did not start")?;
        let gpu = ViewGpu::new(&render_state.device, render_state.target_format);
        render_state.renderer.write().callback_resources.insert(gpu);
        let ctx = cc.egui_ctx.clone();
        let info = backend.capture_info();
        let mut worker = Worker::new(backend, Arc::new(move || ctx.request_repaint()));
        let mut messages = Messages::default();
        let settings_error = initial.validate().err().map(|e| e.to_string());
        match &settings_error {
            None => worker.simulate(initial.clone()),
            Some(e) => messages.error(format!("Initial settings are invalid: {e}")),
        }
        let screenshot = screenshot.map(Screenshot::new);
        Ok(ViewerApp {
            worker,
            info,
            requested: initial.clone(),
            settings: initial,
            playback: None,
            shown: None,
            mean_series: Vec::new(),
            force_series: None,
            timeline: Timeline::default(),
            view: View3d::default(),
            selected: None,
            hovered: None,
            files: FilePaths::default(),
            messages,
            settings_error,
            screenshot,
            outcome,
        })
    }

    /// Applies everything the worker threads reported.
    fn handle_events(&mut self) {
        for event in self.worker.poll() {
            match event {
                Event::Progress(_) => {}
                Event::Simulated { settings, result: Ok(playback) } => {
                    self.shown = Some(settings);
                    self.set_playback(*playback);
                }
                Event::Simulated { settings, result: Err(e) } => {
                    let current = if settings == self.settings { "" } else { " (for earlier settings)" };
                    self.messages.error(format!("Simulation failed{current}: {e}"));
                }
                Event::ScenarioLoaded(Ok(settings)) => {
                    self.settings = settings;
                    self.messages.info("Scenario loaded");
                }
                Event::ScenarioLoaded(Err(e)) | Event::TaskDone(Err(e)) => self.messages.error(e),
                Event::TaskDone(Ok(msg)) => self.messages.info(msg),
            }
        }
    }

    fn set_playback(&mut self, playback: Playback) {
        if let Some(d) = playback.diverged_at {
            self.messages.error(format!("The simulation diverged after frame {}; the run stops there.", playback.frame_number(d)));
        }
        let aspect = self.view.size_px.0 as f32 / self.view.size_px.1.max(1) as f32;
        self.view.frame_once(&playback, aspect);
        self.mean_series = plot::mean_error_series(&playback);
        self.force_series = plot::force_series(&playback);
        self.timeline.index = self.timeline.index.min(playback.num_frames().saturating_sub(1));
        let joints = playback.joint_names.len();
        self.selected = self.selected.filter(|&j| j < joints);
        self.playback = Some(playback);
    }

    /// Starts a simulation when the edited settings differ from the last request.
    fn resimulate_if_changed(&mut self) {
        if self.settings == self.requested {
            return;
        }
        match self.settings.validate() {
            Ok(()) => {
                self.settings_error = None;
                self.requested = self.settings.clone();
                self.worker.simulate(self.settings.clone());
            }
            Err(e) => self.settings_error = Some(e.to_string()),
        }
    }

    fn file_action(&mut self, action: FileAction) {
        let s = self.settings.clone();
        // The exports write the run on screen, which may be older than the panel's settings.
        let shown = self.shown.clone().unwrap_or_else(|| s.clone());
        match action {
            FileAction::ExportBvh(path) => self.worker.run_task(Task::ExportBvh(shown, path)),
            FileAction::ExportMetrics(path) => self.worker.run_task(Task::ExportMetrics(shown, path)),
            FileAction::LoadScenario(path) => self.worker.run_task(Task::LoadScenario(path)),
            FileAction::SaveScenario(path) => self.worker.run_task(Task::SaveScenario(s, path)),
            FileAction::SavePng(path) => {
                let Some(playback) = &self.playback else {
                    self.messages.error("Nothing to save yet: no simulation has finished.");
                    return;
                };
                let frame = self.view.scene(playback, self.timeline.index, self.selected);
                let size = self.view.size_px;
                let inputs: Vec<_> = self.info.source.iter().cloned().collect();
                self.worker.run_task(Task::Custom(
                    "png".into(),
                    Box::new(move || {
                        render_stills(&[frame], size)
                            .and_then(|image| save_png(&image, &path, &inputs.iter().map(|p| p.as_path()).collect::<Vec<_>>()))
                            .map(|()| format!("Saved still to {}", path.display()))
                            .map_err(|e| format!("PNG export failed: {e}"))
                    }),
                ));
            }
        }
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Simulation");
        settings_panel::settings_ui(ui, &mut self.settings, &self.info.joint_names, self.info.frame_time, self.selected, self.playback.as_ref());
        if let Some(e) = &self.settings_error {
            ui.colored_label(egui::Color32::from_rgb(255, 90, 80), e);
        }
        if self.worker.is_simulating() {
            ui.add(egui::ProgressBar::new(self.worker.progress()).animate(true).text("simulating…"));
        }
        ui.separator();
        ui.heading("View");
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.view.follow_root, "Follow root");
            if ui.button("Frame all").clicked()
                && let Some(p) = &self.playback
            {
                let aspect = self.view.size_px.0 as f32 / self.view.size_px.1.max(1) as f32;
                let frame = crate::render::SceneFrame::from_playback(p, self.timeline.index, self.view.camera);
                self.view.camera.frame_scene(frame.points(), aspect);
            }
            if let Some(p) = self.playback.as_ref().filter(|p| p.forces.is_some()) {
                let mut shown = self.view.shows_forces(p);
                let hint = "Arrows of the residual (pink, at the root) and the ground reaction (green, \
                            at the feet), body weight = half the figure's height; and their plot";
                if ui.checkbox(&mut shown, "forces").on_hover_text(hint).changed() {
                    self.view.forces = Some(shown);
                }
            }
        });
        match (self.selected, &self.playback) {
            (Some(j), Some(p)) => {
                ui.horizontal(|ui| {
                    ui.label(format!("Selected: {}", p.joint_name(j)));
                    if ui.small_button("clear").clicked() {
                        self.selected = None;
                    }
                });
            }
            _ => {
                ui.weak("Click a body to select its joint.");
            }
        }
        ui.separator();
        ui.heading("Files");
        match self.files.ui(ui) {
            Ok(Some(action)) => self.file_action(action),
            Ok(None) => {}
            Err(e) => self.messages.error(e),
        }
        if self.worker.tasks_running() > 0 {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label("working…");
            });
        }
    }

    fn handle_screenshot(&mut self, ctx: &egui::Context) {
        let Some(shot) = &mut self.screenshot else { return };
        let Some(result) = shot.poll(ctx, self.playback.is_some()) else {
            return;
        };
        match &result {
            Ok(()) => eprintln!("screenshot saved to {}", shot.path().display()),
            Err(e) => eprintln!("screenshot failed: {e}"),
        }
        if let Ok(mut outcome) = self.outcome.lock() {
            *outcome = Some(result);
        }
        self.screenshot = None;
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.handle_events();
        let frames = self.playback.as_ref().map_or(0, Playback::num_frames);
        self.timeline.handle_keys(&ctx, frames);
        if let Some(p) = &self.playback {
            // Real elapsed time (egui's `stable_dt` assumes 60 fps when frames are slow),
            // capped so a stall does not jump far ahead.
            let dt = f64::from(ctx.input(|i| i.unstable_dt).min(1.0));
            self.timeline.advance(dt, p.frame_time, frames);
            if self.timeline.playing {
                ctx.request_repaint();
            }
        }

        egui::Panel::left("side panel").resizable(true).default_size(330.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| self.side_panel(ui));
        });
        if let Some(p) = &self.playback {
            egui::Panel::bottom("timeline").show(ui, |ui| self.timeline.ui(ui, p));
            let joint = self.hovered.or(self.selected);
            egui::Panel::bottom("plot").resizable(true).default_size(190.0).show(ui, |ui| {
                let index = self.timeline.index;
                match self.force_series.as_ref().filter(|_| self.view.shows_forces(p)) {
                    Some(forces) => ui.columns(2, |columns| {
                        plot::error_plot(&mut columns[0], p, &self.mean_series, joint, index);
                        plot::force_plot(&mut columns[1], p, forces, index);
                    }),
                    None => plot::error_plot(ui, p, &self.mean_series, joint, index),
                }
            });
        }
        let central = egui::CentralPanel::no_frame().show(ui, |ui| match &self.playback {
            Some(p) => {
                let index = self.timeline.index;
                let input = self.view.ui(ui, p, index, self.selected.or(self.hovered));
                self.hovered = input.hovered_joint;
                if let Some(clicked) = input.clicked {
                    self.selected = clicked;
                }
            }
            None => {
                ui.centered_and_justified(|ui| {
                    ui.label(if self.worker.is_simulating() { "Simulating…" } else { "No simulation yet." });
                });
            }
        });
        // Banners float over the top of the 3D view, so they never move the controls.
        if !self.messages.is_empty() {
            let top_left = central.response.rect.left_top() + egui::vec2(8.0, 8.0);
            egui::Area::new(egui::Id::unique("viewer messages")).fixed_pos(top_left).order(egui::Order::Foreground).show(&ctx, |ui| {
                ui.set_max_width(central.response.rect.width() - 16.0);
                self.messages.ui(ui);
            });
        }
        self.resimulate_if_changed();
        self.handle_screenshot(&ctx);
    }
}
