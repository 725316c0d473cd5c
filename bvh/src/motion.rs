//! The motion section: a frame time and one row of channel values per frame.

use serde::{Deserialize, Serialize};

/// Channel values for every frame, stored row-major (`frames × channels`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    frame_time: f64,
    channels: usize,
    frames: usize,
    values: Vec<f64>,
}

impl Motion {
    /// Builds motion from rows of `channels` values each.
    ///
    /// Returns `None` if `values.len()` is not a multiple of `channels`, or values are given
    /// for zero channels.
    pub fn new(frame_time: f64, channels: usize, values: Vec<f64>) -> Option<Self> {
        if channels == 0 {
            return values.is_empty().then_some(Motion { frame_time, channels, frames: 0, values });
        }
        let frames = values.len() / channels;
        values.len().is_multiple_of(channels).then_some(Motion { frame_time, channels, frames, values })
    }

    /// Motion for a hierarchy without channels: `frames` empty rows.
    pub fn without_channels(frame_time: f64, frames: usize) -> Self {
        Motion { frame_time, channels: 0, frames, values: Vec::new() }
    }

    /// Seconds per frame, as written in `Frame Time:`.
    pub fn frame_time(&self) -> f64 {
        self.frame_time
    }

    /// Frames per second (`1 / frame_time`).
    pub fn fps(&self) -> f64 {
        1.0 / self.frame_time
    }

    /// Values per row.
    pub fn channels(&self) -> usize {
        self.channels
    }

    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.frames
    }

    /// Duration in seconds from the first frame to the last.
    pub fn duration(&self) -> f64 {
        self.frame_count().saturating_sub(1) as f64 * self.frame_time
    }

    /// The row of frame `index`.
    pub fn frame(&self, index: usize) -> &[f64] {
        &self.values[index * self.channels..(index + 1) * self.channels]
    }

    /// Keeps only the frames in `range` (e.g. to drop a T-pose frame).
    pub fn retain_frames(&mut self, range: std::ops::Range<usize>) {
        let range = range.start.min(self.frames)..range.end.min(self.frames).max(range.start.min(self.frames));
        self.values.truncate(range.end * self.channels);
        self.values.drain(..range.start * self.channels);
        self.frames = range.len();
    }

    /// Mutable row of frame `index`.
    pub fn frame_mut(&mut self, index: usize) -> &mut [f64] {
        &mut self.values[index * self.channels..(index + 1) * self.channels]
    }

    /// All rows in order.
    pub fn frames(&self) -> impl ExactSizeIterator<Item = &[f64]> + '_ {
        (0..self.frames).map(|i| self.frame(i))
    }

    /// All values, row-major.
    pub fn values(&self) -> &[f64] {
        &self.values
    }
}
