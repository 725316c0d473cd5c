//! Screenshot-and-quit mode: after a delay, capture the window and save it as PNG.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::{Duration, Instant};

use eframe::egui;

use mocapsim_output::Overwrite;

use crate::render::write_png;

/// Take a screenshot of the window after a delay, save it, and close (for scripts and CI).
#[derive(Clone, Debug)]
pub struct ScreenshotRequest {
    /// How long after the window opens to take it (it also waits for the first playback).
    pub after: Duration,
    /// PNG file to write.
    pub path: PathBuf,
    /// Whether an existing file at `path` may be replaced.
    pub overwrite: Overwrite,
    /// Files the screenshot must never replace (the capture, the scenario).
    pub inputs: Vec<PathBuf>,
}

/// Longest extra wait for a first playback before the screenshot is taken anyway.
const MAX_WAIT_FOR_PLAYBACK: Duration = Duration::from_secs(60);

/// A screenshot in progress.
pub struct Screenshot {
    request: ScreenshotRequest,
    started: Instant,
    requested: bool,
    tx: Sender<Arc<egui::ColorImage>>,
    rx: Receiver<Arc<egui::ColorImage>>,
}

impl Screenshot {
    /// Starts the delay now.
    pub fn new(request: ScreenshotRequest) -> Screenshot {
        let (tx, rx) = channel();
        Screenshot { request, started: Instant::now(), requested: false, tx, rx }
    }

    /// Call once per frame. Asks egui for the screenshot when due (`content_ready`:
    /// something worth showing is on screen) and returns the save result once it is written.
    pub fn poll(&mut self, ctx: &egui::Context, content_ready: bool) -> Option<Result<(), String>> {
        let elapsed = self.started.elapsed();
        let ready = content_ready || elapsed > self.request.after + MAX_WAIT_FOR_PLAYBACK;
        if !self.requested && elapsed >= self.request.after && ready {
            let tx = self.tx.clone();
            ctx.request_screenshot(move |image| {
                // The receiver is gone only if the app already quit.
                let _ = tx.send(image);
            });
            self.requested = true;
        }
        match self.rx.try_recv() {
            Ok(image) => Some(color_image_to_rgba(&image).and_then(|img| {
                write_png(&img, &self.request.path, self.request.overwrite, &self.request.inputs.iter().map(PathBuf::as_path).collect::<Vec<_>>())
                    .map_err(|e| e.to_string())
            })),
            Err(_) => {
                ctx.request_repaint_after(Duration::from_millis(100));
                None
            }
        }
    }

    /// Where the screenshot goes.
    pub fn path(&self) -> &std::path::Path {
        &self.request.path
    }
}

fn color_image_to_rgba(image: &egui::ColorImage) -> Result<image::RgbaImage, String> {
    let [w, h] = image.size;
    let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    image::RgbaImage::from_raw(w as u32, h as u32, bytes).ok_or_else(|| "the screenshot has an inconsistent size".to_string())
}
