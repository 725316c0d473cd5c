//! The "Files" section: paths and buttons for exports and scenario files.

use std::path::PathBuf;

use eframe::egui;

/// What the user asked for in the files section this frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FileAction {
    /// Export the simulated motion as BVH to this path.
    ExportBvh(PathBuf),
    /// Export metrics JSON to this path.
    ExportMetrics(PathBuf),
    /// Save a PNG still of the current view to this path.
    SavePng(PathBuf),
    /// Load settings from this scenario file.
    LoadScenario(PathBuf),
    /// Save settings to this scenario file.
    SaveScenario(PathBuf),
}

/// Turns the row's path into the action of the button pressed.
type MakeAction = fn(PathBuf) -> FileAction;

/// Paths typed in the files section.
pub struct FilePaths {
    /// Simulated BVH output.
    pub bvh: String,
    /// Metrics JSON output.
    pub metrics: String,
    /// PNG still output.
    pub png: String,
    /// Scenario file to load or save.
    pub scenario: String,
}

impl Default for FilePaths {
    fn default() -> FilePaths {
        FilePaths { bvh: "simulated.bvh".into(), metrics: "metrics.json".into(), png: "view.png".into(), scenario: "scenario.toml".into() }
    }
}

impl FilePaths {
    /// Draws the section; returns the button pressed, if any. Empty paths are refused.
    pub fn ui(&mut self, ui: &mut egui::Ui) -> Result<Option<FileAction>, String> {
        let mut action = None;
        let mut row = |ui: &mut egui::Ui, path: &mut String, buttons: &[(&str, MakeAction)]| {
            ui.horizontal(|ui| {
                for (label, make) in buttons {
                    if ui.button(*label).clicked() {
                        action = Some((path.trim().to_string(), *make));
                    }
                }
                ui.add(egui::TextEdit::singleline(path).desired_width(f32::INFINITY));
            });
        };
        row(ui, &mut self.bvh, &[("Export BVH", FileAction::ExportBvh)]);
        row(ui, &mut self.metrics, &[("Export metrics", FileAction::ExportMetrics)]);
        row(ui, &mut self.png, &[("Save PNG", FileAction::SavePng)]);
        row(ui, &mut self.scenario, &[("Load scenario", FileAction::LoadScenario), ("Save", FileAction::SaveScenario)]);
        match action {
            None => Ok(None),
            Some((path, _)) if path.is_empty() => Err("enter a file path first".into()),
            Some((path, make)) => Ok(Some(make(PathBuf::from(path)))),
        }
    }
}
