//! The squared-error plot: whole body (mean over joints) and one joint, against frame number.

use eframe::egui;
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};

use crate::playback::Playback;

/// `[frame number, mean squared error]` for every frame that has errors.
pub fn mean_error_series(playback: &Playback) -> Vec<[f64; 2]> {
    (0..playback.sq_error.len())
        .filter_map(|i| {
            Some([
                playback.frame_number(i) as f64,
                f64::from(playback.mean_sq_error(i)?),
            ])
        })
        .collect()
}

/// `[frame number, squared error of joint]` for every frame.
pub fn joint_error_series(playback: &Playback, joint: usize) -> Vec<[f64; 2]> {
    (0..playback.sq_error.len())
        .filter_map(|i| {
            Some([
                playback.frame_number(i) as f64,
                f64::from(playback.joint_sq_error(i, joint)?),
            ])
        })
        .collect()
}

/// Draws the plot; `mean` is the cached [`mean_error_series`].
pub fn error_plot(
    ui: &mut egui::Ui,
    playback: &Playback,
    mean: &[[f64; 2]],
    joint: Option<usize>,
    current: usize,
) {
    Plot::new("error plot")
        .legend(Legend::default())
        .x_axis_label("frame")
        .y_axis_label("squared error")
        .allow_scroll(false)
        .include_y(0.0)
        .show(ui, |plot| {
            plot.line(
                Line::new("whole body (mean)", PlotPoints::new(mean.to_vec()))
                    .color(egui::Color32::from_rgb(120, 190, 255))
                    .width(1.5),
            );
            if let Some(j) = joint {
                let name = format!("joint {}", playback.joint_name(j));
                plot.line(
                    Line::new(name, PlotPoints::new(joint_error_series(playback, j)))
                        .color(egui::Color32::from_rgb(255, 200, 40))
                        .width(1.5),
                );
            }
            plot.vline(
                VLine::new("current frame", playback.frame_number(current) as f64)
                    .color(egui::Color32::from_gray(220))
                    .width(1.0),
            );
            if let Some(d) = playback.diverged_at {
                plot.vline(
                    VLine::new("diverged", playback.frame_number(d) as f64)
                        .color(egui::Color32::from_rgb(255, 70, 60))
                        .width(2.0),
                );
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_use_file_frame_numbers() {
        let p = Playback {
            first_frame: 100,
            joint_names: vec!["a".into(), "b".into()],
            sq_error: vec![vec![1.0, 3.0], vec![2.0, 6.0]],
            ..Default::default()
        };
        assert_eq!(mean_error_series(&p), vec![[100.0, 2.0], [101.0, 4.0]]);
        assert_eq!(joint_error_series(&p, 1), vec![[100.0, 3.0], [101.0, 6.0]]);
        assert!(joint_error_series(&p, 7).is_empty());
    }
}
