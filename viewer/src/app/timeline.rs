//! Playback position and clock: play/pause, stepping, scrubbing, speed, looping.

use eframe::egui;

use crate::playback::Playback;

/// Speeds offered in the timeline.
const SPEEDS: [f32; 7] = [0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 4.0];

/// Where playback is and how it advances.
#[derive(Clone, Debug, PartialEq)]
pub struct Timeline {
    /// Current frame index (0-based, into the playback's tables).
    pub index: usize,
    /// Whether the clock advances.
    pub playing: bool,
    /// Playback speed multiplier.
    pub speed: f32,
    /// Whether playback wraps to the start at the end.
    pub looping: bool,
    /// Seconds accumulated towards the next frame.
    clock: f64,
}

impl Default for Timeline {
    fn default() -> Timeline {
        Timeline { index: 0, playing: true, speed: 1.0, looping: true, clock: 0.0 }
    }
}

impl Timeline {
    /// Advances by `dt` seconds of wall time. Stops at the end unless looping.
    pub fn advance(&mut self, dt: f64, frame_time: f64, frames: usize) {
        if frames == 0 {
            self.index = 0;
            return;
        }
        self.index = self.index.min(frames - 1);
        if !self.playing || frame_time <= 0.0 || !dt.is_finite() || dt <= 0.0 {
            return;
        }
        self.clock += dt * f64::from(self.speed);
        // The epsilon keeps accumulated rounding from losing a whole frame.
        let steps = (self.clock / frame_time + 1e-9).floor();
        self.clock = (self.clock - steps * frame_time).max(0.0);
        // Cap the jump so a long stall does not spin through many loops.
        let steps = (steps as usize).min(frames);
        let next = self.index + steps;
        if next < frames {
            self.index = next;
        } else if self.looping {
            self.index = next % frames;
        } else {
            self.index = frames - 1;
            self.playing = false;
        }
    }

    /// Moves `delta` frames (clamped, or wrapped when looping) and pauses.
    pub fn step(&mut self, delta: isize, frames: usize) {
        self.playing = false;
        self.clock = 0.0;
        if frames == 0 {
            self.index = 0;
            return;
        }
        let n = frames as isize;
        let i = self.index as isize + delta;
        self.index = if self.looping { i.rem_euclid(n) as usize } else { i.clamp(0, n - 1) as usize };
    }

    /// Toggles play/pause; playing from the last frame restarts from the first.
    pub fn toggle(&mut self, frames: usize) {
        self.playing = !self.playing;
        if self.playing && frames > 0 && self.index + 1 >= frames && !self.looping {
            self.index = 0;
        }
    }

    /// Space toggles play, left/right arrows step, unless a text field has the keyboard.
    pub fn handle_keys(&mut self, ctx: &egui::Context, frames: usize) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (space, left, right) =
            ctx.input(|i| (i.key_pressed(egui::Key::Space), i.key_pressed(egui::Key::ArrowLeft), i.key_pressed(egui::Key::ArrowRight)));
        if space {
            self.toggle(frames);
        }
        if left {
            self.step(-1, frames);
        }
        if right {
            self.step(1, frames);
        }
    }

    /// The timeline bar: play/pause, step, scrub slider, speed, loop.
    pub fn ui(&mut self, ui: &mut egui::Ui, playback: &Playback) {
        let frames = playback.num_frames();
        ui.horizontal(|ui| {
            if ui.button("< Step").on_hover_text("Step back (←)").clicked() {
                self.step(-1, frames);
            }
            let label = if self.playing { "Pause" } else { "Play" };
            if ui.button(label).on_hover_text("Play / pause (space)").clicked() {
                self.toggle(frames);
            }
            if ui.button("Step >").on_hover_text("Step forward (→)").clicked() {
                self.step(1, frames);
            }
            ui.separator();
            let last = frames.saturating_sub(1);
            let first = playback.first_frame;
            let mut index = self.index.min(last);
            let slider_width = (ui.available_width() - 330.0).max(120.0);
            ui.spacing_mut().slider_width = slider_width;
            let slider = egui::Slider::new(&mut index, 0..=last)
                .custom_formatter(move |v, _| format!("{}", first + v as usize))
                .custom_parser(move |s| s.trim().parse::<f64>().ok().map(|f| f - first as f64))
                .text(format!("/ {}", first + last));
            if ui.add(slider).changed() {
                self.index = index;
                self.clock = 0.0;
            }
            ui.separator();
            egui::ComboBox::from_id_salt("speed").selected_text(format!("{}×", self.speed)).width(60.0).show_ui(ui, |ui| {
                for s in SPEEDS {
                    ui.selectable_value(&mut self.speed, s, format!("{s}×"));
                }
            });
            ui.checkbox(&mut self.looping, "Loop");
            if let Some(d) = playback.diverged_at {
                ui.colored_label(egui::Color32::from_rgb(255, 90, 80), format!("diverged after {}", playback.frame_number(d)));
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn advances_by_whole_frames_and_loops() {
        let mut t = Timeline::default();
        t.advance(0.25, 0.1, 10);
        assert_eq!(t.index, 2);
        t.advance(0.05, 0.1, 10); // 0.05 carried + 0.05 = one frame
        assert_eq!(t.index, 3);
        t.advance(0.75, 0.1, 10);
        assert_eq!(t.index, 0, "wrapped around");
        t.speed = 2.0;
        t.advance(0.1, 0.1, 10);
        assert_eq!(t.index, 2);
    }

    #[test]
    fn stops_at_the_end_without_looping() {
        let mut t = Timeline { looping: false, ..Timeline::default() };
        t.advance(5.0, 0.1, 10);
        assert_eq!(t.index, 9);
        assert!(!t.playing);
        t.toggle(10);
        assert!(t.playing);
        assert_eq!(t.index, 0, "play at end restarts");
    }

    #[test]
    fn stepping_pauses_and_clamps_or_wraps() {
        let mut t = Timeline { looping: false, ..Timeline::default() };
        t.step(-1, 5);
        assert_eq!(t.index, 0);
        assert!(!t.playing);
        t.step(10, 5);
        assert_eq!(t.index, 4);
        t.looping = true;
        t.step(1, 5);
        assert_eq!(t.index, 0);
        t.step(-1, 5);
        assert_eq!(t.index, 4);
    }

    #[test]
    fn shrinking_playback_clamps_index() {
        let mut t = Timeline { index: 50, playing: false, ..Timeline::default() };
        t.advance(0.1, 0.1, 10);
        assert_eq!(t.index, 9);
        t.advance(0.1, 0.1, 0);
        assert_eq!(t.index, 0);
    }
}
