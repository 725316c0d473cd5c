//! The squared-error plot (whole body, the mean over joints, and one joint) and, beside it, the
//! force plot (the residual and the ground-carried share of the body weight), against frame
//! number.

use eframe::egui;
use egui_plot::{HLine, Legend, Line, Plot, PlotPoints, VLine};

use crate::playback::Playback;

/// `[frame number, mean squared error]` for every frame that has errors.
pub fn mean_error_series(playback: &Playback) -> Vec<[f64; 2]> {
    (0..playback.sq_error.len()).filter_map(|i| Some([playback.frame_number(i) as f64, f64::from(playback.mean_sq_error(i)?)])).collect()
}

/// `[frame number, squared error of joint]` for every frame.
pub fn joint_error_series(playback: &Playback, joint: usize) -> Vec<[f64; 2]> {
    (0..playback.sq_error.len()).filter_map(|i| Some([playback.frame_number(i) as f64, f64::from(playback.joint_sq_error(i, joint)?)])).collect()
}

/// Both plots follow the same frame range.
fn frame_axis() -> egui::Id {
    egui::Id::unique("frame axis")
}

/// `[frame number, %]` of a run's forces, for every frame that has them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ForceSeries {
    /// The external (residual) force, % of the body weight.
    pub residual: Vec<[f64; 2]>,
    /// The ground reaction along up, % of the body weight.
    pub ground: Vec<[f64; 2]>,
}

/// The force series of `playback` (`None` when it has no forces).
pub fn force_series(playback: &Playback) -> Option<ForceSeries> {
    let forces = playback.forces.as_ref()?;
    let series =
        |pct: &dyn Fn(usize) -> Option<f64>| (0..forces.frames.len()).filter_map(|i| Some([playback.frame_number(i) as f64, pct(i)?])).collect();
    Some(ForceSeries { residual: series(&|i| forces.residual_pct(i)), ground: series(&|i| forces.ground_pct(i)) })
}

/// Marks the current frame and, if the run diverged, where.
fn frame_marks(plot: &mut egui_plot::PlotUi<'_>, playback: &Playback, current: usize) {
    plot.vline(VLine::new("current frame", playback.frame_number(current) as f64).color(egui::Color32::from_gray(220)).width(1.0));
    if let Some(d) = playback.diverged_at {
        plot.vline(VLine::new("diverged", playback.frame_number(d) as f64).color(egui::Color32::from_rgb(255, 70, 60)).width(2.0));
    }
}

/// Draws the force plot: the cached [`force_series`] with the current frame marked.
pub fn force_plot(ui: &mut egui::Ui, playback: &Playback, series: &ForceSeries, current: usize) {
    Plot::new("force plot")
        .legend(Legend::default())
        .x_axis_label("frame")
        .y_axis_label("% of body weight")
        .link_axis(frame_axis(), [true, false])
        .allow_scroll(false)
        .include_y(0.0)
        .include_y(100.0)
        .show(ui, |plot| {
            plot.hline(HLine::new("body weight", 100.0).color(egui::Color32::from_gray(90)).width(1.0));
            plot.line(Line::new("ground carried", PlotPoints::new(series.ground.clone())).color(egui::Color32::from_rgb(80, 230, 100)).width(1.5));
            plot.line(Line::new("residual", PlotPoints::new(series.residual.clone())).color(egui::Color32::from_rgb(255, 60, 150)).width(1.5));
            frame_marks(plot, playback, current);
        });
}

/// Draws the plot; `mean` is the cached [`mean_error_series`].
pub fn error_plot(ui: &mut egui::Ui, playback: &Playback, mean: &[[f64; 2]], joint: Option<usize>, current: usize) {
    Plot::new("error plot")
        .legend(Legend::default())
        .x_axis_label("frame")
        .y_axis_label("squared error")
        .link_axis(frame_axis(), [true, false])
        .allow_scroll(false)
        .include_y(0.0)
        .show(ui, |plot| {
            plot.line(Line::new("whole body (mean)", PlotPoints::new(mean.to_vec())).color(egui::Color32::from_rgb(120, 190, 255)).width(1.5));
            if let Some(j) = joint {
                let name = format!("joint {}", playback.joint_name(j));
                plot.line(Line::new(name, PlotPoints::new(joint_error_series(playback, j))).color(egui::Color32::from_rgb(255, 200, 40)).width(1.5));
            }
            frame_marks(plot, playback, current);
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
        assert_eq!(force_series(&p), None);
    }

    #[test]
    fn force_series_start_at_the_first_stepped_frame() {
        use crate::forces::{FrameForces, RunForces};
        use glam::Vec3;
        let step = FrameForces { residual: Vec3::new(0.0, 0.0, -7.0), root: Vec3::Y, ground: Vec3::new(0.0, 693.0, 0.0), feet: Vec3::ZERO };
        let p = Playback {
            first_frame: 100,
            forces: Some(RunForces { weight: 700.0, figure_height: 1.7, shown_by_default: true, frames: vec![None, Some(step)] }),
            ..Default::default()
        };
        let series = force_series(&p).expect("forces");
        assert_eq!(series.residual.len(), 1);
        assert_eq!(series.residual[0][0], 101.0);
        assert!((series.residual[0][1] - 1.0).abs() < 1e-9);
        assert!((series.ground[0][1] - 99.0).abs() < 1e-9);
    }
}
