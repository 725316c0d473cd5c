//! Messages for the user shown as banners at the top of the window.

use eframe::egui;

/// How a message is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Red, stays until dismissed.
    Error,
    /// Neutral, disappears after a few seconds.
    Info,
}

/// Seconds an info message stays.
const INFO_SECONDS: f64 = 8.0;

#[derive(Clone, Debug)]
struct Message {
    level: Level,
    text: String,
    /// `ctx` time when shown first (set on first draw).
    shown_at: Option<f64>,
}

/// The list of banners.
#[derive(Default)]
pub struct Messages {
    items: Vec<Message>,
}

impl Messages {
    /// Adds an error banner (replacing an identical one).
    pub fn error(&mut self, text: impl Into<String>) {
        self.push(Level::Error, text.into());
    }

    /// Adds an info banner.
    pub fn info(&mut self, text: impl Into<String>) {
        self.push(Level::Info, text.into());
    }

    fn push(&mut self, level: Level, text: String) {
        self.items.retain(|m| m.text != text);
        self.items.push(Message { level, text, shown_at: None });
        // Keep the list short.
        if self.items.len() > 6 {
            self.items.remove(0);
        }
    }

    /// Whether there is nothing to show.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Draws the banners; each has a dismiss button.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let now = ui.input(|i| i.time);
        self.items.retain(|m| m.level == Level::Error || m.shown_at.is_none_or(|t| now - t < INFO_SECONDS));
        let mut dismiss = None;
        for (i, m) in self.items.iter_mut().enumerate() {
            m.shown_at.get_or_insert(now);
            let (fill, text) = match m.level {
                Level::Error => (egui::Color32::from_rgb(150, 25, 25), egui::Color32::WHITE),
                Level::Info => (egui::Color32::from_rgb(35, 60, 90), egui::Color32::from_gray(230)),
            };
            egui::Frame::new().fill(fill).inner_margin(6.0).corner_radius(3.0).show(ui, |ui| {
                ui.horizontal(|ui| {
                    if ui.small_button("×").on_hover_text("Dismiss").clicked() {
                        dismiss = Some(i);
                    }
                    ui.colored_label(text, &m.text);
                });
            });
        }
        if let Some(i) = dismiss {
            self.items.remove(i);
        }
        if self.items.iter().any(|m| m.level == Level::Info) {
            ui.ctx().request_repaint_after(std::time::Duration::from_secs(1));
        }
    }
}
