//! Stills of chosen file frames of a playback: one panel per frame, side by side, each with the
//! ghost and the simulated bodies overlaid and the camera fitted to that frame (and, for runs
//! that show them by default, the force arrows, as in the window).

use image::RgbaImage;

use crate::camera::OrbitCamera;
use crate::playback::Playback;
use crate::render::{Headless, RenderError, SceneFrame, render_stills_on};

/// Why stills of a playback could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PanelsError {
    /// No frames were asked for.
    #[error("no frames to render; give at least one frame number")]
    NoFrames,
    /// A frame the playback does not have.
    #[error("frame {frame} is not in the simulated frames {first}..={last}")]
    OutOfRange {
        /// The frame asked for (file frame number).
        frame: usize,
        /// First simulated file frame.
        first: usize,
        /// Last simulated file frame.
        last: usize,
    },
    /// A frame after the point where the run diverged.
    #[error("the simulation diverged after frame {last}, so frame {frame} was not simulated")]
    Diverged {
        /// The frame asked for (file frame number).
        frame: usize,
        /// Last frame simulated before the divergence.
        last: usize,
    },
    /// Rendering failed (or there is no graphics adapter).
    #[error(transparent)]
    Render(#[from] RenderError),
}

/// Indices into `playback` of the file frames `frames`, checked.
pub fn frame_indices(playback: &Playback, frames: &[usize]) -> Result<Vec<usize>, PanelsError> {
    if frames.is_empty() {
        return Err(PanelsError::NoFrames);
    }
    let first = playback.first_frame;
    let last = playback.frame_number(playback.num_frames().saturating_sub(1));
    frames
        .iter()
        .map(|&frame| match playback.index_of_frame(frame) {
            Some(i) => Ok(i),
            None if playback.diverged_at.is_some() && frame > last => Err(PanelsError::Diverged { frame, last }),
            None => Err(PanelsError::OutOfRange { frame, first, last }),
        })
        .collect()
}

/// The scene of each of `frames` (file frame numbers), framed for panels of `size` pixels, with
/// the force arrows when the run shows them by default (`torque` runs).
pub fn panel_scenes(playback: &Playback, frames: &[usize], size: (u32, u32)) -> Result<Vec<SceneFrame>, PanelsError> {
    let aspect = size.0 as f32 / size.1.max(1) as f32;
    let forces = playback.forces.as_ref().is_some_and(|f| f.shown_by_default);
    Ok(frame_indices(playback, frames)?
        .into_iter()
        .map(|i| {
            let scene = SceneFrame::from_playback(playback, i, OrbitCamera::default()).framed(aspect);
            if forces { scene.with_forces(playback, i) } else { scene }
        })
        .collect())
}

/// Renders `frames` of `playback` on `gpu`, one `size` panel each, left to right.
pub fn render_panels(gpu: &Headless, playback: &Playback, frames: &[usize], size: (u32, u32)) -> Result<RgbaImage, PanelsError> {
    let scenes = panel_scenes(playback, frames, size)?;
    Ok(render_stills_on(gpu, &scenes, size)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn playback(frames: usize, diverged: bool) -> Playback {
        Playback {
            frame_time: 0.1,
            first_frame: 5,
            joint_names: vec!["a".into()],
            ghost: vec![vec![Vec3::ZERO]; frames],
            bodies: vec![vec![]; frames],
            sq_error: vec![vec![0.0]; frames],
            diverged_at: diverged.then_some(frames - 1),
            ..Default::default()
        }
    }

    #[test]
    fn file_frames_map_to_indices() {
        let p = playback(10, false);
        assert_eq!(frame_indices(&p, &[5, 14, 7]).expect("in range"), vec![0, 9, 2]);
        let err = frame_indices(&p, &[5, 15]).expect_err("past the end").to_string();
        assert_eq!(err, "frame 15 is not in the simulated frames 5..=14");
        assert!(matches!(frame_indices(&p, &[4]), Err(PanelsError::OutOfRange { frame: 4, .. })));
        assert!(matches!(frame_indices(&p, &[]), Err(PanelsError::NoFrames)));
    }

    #[test]
    fn frames_after_a_divergence_say_so() {
        let p = playback(10, true);
        let err = frame_indices(&p, &[20]).expect_err("diverged");
        assert!(matches!(err, PanelsError::Diverged { frame: 20, last: 14 }), "{err}");
        assert!(matches!(frame_indices(&p, &[2]), Err(PanelsError::OutOfRange { .. })));
    }

    #[test]
    fn each_panel_is_framed_on_its_frame() {
        let mut p = playback(3, false);
        p.ghost[2] = vec![Vec3::new(10.0, 1.0, 0.0)];
        let scenes = panel_scenes(&p, &[5, 7], (200, 100)).expect("scenes");
        assert_eq!(scenes.len(), 2);
        assert_ne!(scenes[0].camera.target, scenes[1].camera.target);
    }
}
