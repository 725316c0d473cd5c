//! PNG line plots for mocapsim's reports, drawn with plotters in memory and encoded with
//! `image`, with the text font embedded (egui's Ubuntu Light), so plots render the same on a
//! machine without any system fonts.
//!
//! ```
//! use mocapsim_plot::{LinePlot, Series};
//! let plot = LinePlot {
//!     title: "error".into(),
//!     x_label: "frame".into(),
//!     y_label: "e²".into(),
//!     series: vec![Series::new("Hips", (0..50).map(|i| (i as f64, (i as f64).sqrt())).collect())],
//!     ..LinePlot::default()
//! };
//! let png = plot.to_png(640, 360).unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! ```

use plotters::prelude::*;
use std::sync::Once;

/// One named line.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// `(x, y)` points in order.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A series from its name and points.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series { name: name.into(), points }
    }
}

/// A plot of one or more lines.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LinePlot {
    /// Title above the plot.
    pub title: String,
    /// X axis label.
    pub x_label: String,
    /// Y axis label.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// A logarithmic Y axis, used when the data span two decades or more (else linear).
    pub log_y: bool,
}

/// The plot could not be drawn or encoded.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Nothing to plot.
    #[error("nothing to plot: every series is empty or non-finite")]
    Empty,
    /// Drawing failed.
    #[error("drawing the plot failed: {0}")]
    Draw(String),
    /// PNG encoding failed.
    #[error("encoding the PNG failed: {0}")]
    Encode(String),
}

const FONT: &str = "sans-serif";

/// Registers the font plotters draws text with, once per process. Plotting here does it itself;
/// anything else drawing text with plotters in the same build needs it too (this build's
/// plotters takes fonts from registration, not from the system), e.g. criterion's bench reports.
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font shipped by egui; failure would only mean
        // plotters cannot draw text, which `draw` reports.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
    });
}

/// A palette that stays readable on white.
const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn draw_err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError::Draw(format!("{e:?}"))
}

impl LinePlot {
    /// Whether the Y axis is drawn logarithmic: asked for, and the data span at least two
    /// decades (inside fewer, a log axis would have at most one labelled tick).
    fn log_axis(&self) -> bool {
        let ys = || self.series.iter().flat_map(|s| s.points.iter()).map(|p| p.1).filter(|y| y.is_finite() && *y > 0.0);
        let (lo, hi) = (ys().fold(f64::INFINITY, f64::min), ys().fold(f64::NEG_INFINITY, f64::max));
        self.log_y && lo.is_finite() && hi / lo >= 100.0
    }

    /// The axes' ranges; `log` is [`Self::log_axis`].
    fn bounds(&self, log: bool) -> Option<(f64, f64, f64, f64)> {
        let pts = self.series.iter().flat_map(|s| s.points.iter()).filter(|(x, y)| x.is_finite() && y.is_finite() && (!self.log_y || *y > 0.0));
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            return None;
        }
        if x1 <= x0 {
            x1 = x0 + 1.0;
        }
        if y1 <= y0 {
            y1 = y0 + 1.0;
        }
        if log {
            // Whole decades, so the axis ends on labelled ticks.
            y0 = 10f64.powf(y0.log10().floor());
            y1 = 10f64.powf(y1.log10().ceil()).max(y0 * 10.0);
        } else {
            let pad = (y1 - y0) * 0.05;
            y0 = if y0 >= 0.0 { (y0 - pad).max(0.0) } else { y0 - pad };
            y1 += pad;
        }
        Some((x0, x1, y0, y1))
    }

    /// The plot as RGB pixels, `width × height`.
    pub fn to_rgb(&self, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
        register_font();
        let log = self.log_axis();
        let (x0, x1, y0, y1) = self.bounds(log).ok_or(PlotError::Empty)?;
        let mut buf = vec![0u8; width as usize * height as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (width, height)).into_drawing_area();
            root.fill(&WHITE).map_err(draw_err)?;
            let mut builder = ChartBuilder::on(&root);
            builder.caption(&self.title, (FONT, 22)).margin(12).x_label_area_size(40).y_label_area_size(70);
            macro_rules! draw {
                ($chart:expr) => {{
                    let mut chart = $chart;
                    chart
                        .configure_mesh()
                        .x_desc(self.x_label.as_str())
                        .y_desc(self.y_label.as_str())
                        .label_style((FONT, 14))
                        .draw()
                        .map_err(draw_err)?;
                    for (k, s) in self.series.iter().enumerate() {
                        let color = COLORS[k % COLORS.len()];
                        let pts = s.points.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite() && (!self.log_y || *y > 0.0));
                        chart
                            .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                            .map_err(draw_err)?
                            .label(s.name.as_str())
                            .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], color.stroke_width(2)));
                    }
                    if self.series.len() > 1 {
                        chart
                            .configure_series_labels()
                            .background_style(WHITE.mix(0.85))
                            .border_style(BLACK)
                            .label_font((FONT, 14))
                            .draw()
                            .map_err(draw_err)?;
                    }
                }};
            }
            if log {
                draw!(builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale()).map_err(draw_err)?);
            } else {
                draw!(builder.build_cartesian_2d(x0..x1, y0..y1).map_err(draw_err)?);
            }
            root.present().map_err(draw_err)?;
        }
        Ok(buf)
    }

    /// The plot as PNG bytes.
    pub fn to_png(&self, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
        let rgb = self.to_rgb(width, height)?;
        let img = image::RgbImage::from_raw(width, height, rgb).ok_or_else(|| PlotError::Encode("buffer size".into()))?;
        let mut out = std::io::Cursor::new(Vec::new());
        img.write_to(&mut out, image::ImageFormat::Png).map_err(|e| PlotError::Encode(e.to_string()))?;
        Ok(out.into_inner())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plot_has_ink_in_each_series_colour() {
        let plot = LinePlot {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series::new("a", vec![(0.0, 0.0), (1.0, 1.0)]), Series::new("b", vec![(0.0, 1.0), (1.0, 0.0)])],
            log_y: false,
        };
        let rgb = plot.to_rgb(320, 200).unwrap();
        let has = |c: RGBColor| rgb.chunks(3).any(|p| p == [c.0, c.1, c.2]);
        assert!(has(COLORS[0]) && has(COLORS[1]));
        // Text was drawn: some dark grey antialiased pixels exist besides the lines.
        assert!(rgb.chunks(3).filter(|p| p[0] < 100 && p[1] < 100 && p[2] < 100).count() > 50);
    }

    #[test]
    fn a_log_axis_spans_whole_decades_and_only_when_the_data_do() {
        let decades = LinePlot { series: vec![Series::new("e", vec![(0.0, 0.92), (9.0, 0.0017)])], log_y: true, ..LinePlot::default() };
        assert!(decades.log_axis());
        let (_, _, y0, y1) = decades.bounds(true).unwrap();
        assert_eq!((y0, y1), (0.001, 1.0));
        // Inside one decade a log axis would show at most one label: the axis is linear.
        let within_one = LinePlot { series: vec![Series::new("e", vec![(0.0, 0.92), (9.0, 0.17)])], log_y: true, ..LinePlot::default() };
        assert!(!within_one.log_axis());
        let (_, _, y0, y1) = within_one.bounds(false).unwrap();
        assert!((0.0..0.17).contains(&y0) && y1 > 0.92 && y1 < 1.0, "{y0}..{y1}");
    }

    #[test]
    fn empty_or_non_finite_is_an_error_not_a_panic() {
        let plot = LinePlot { series: vec![Series::new("nan", vec![(f64::NAN, 1.0)])], ..LinePlot::default() };
        assert!(matches!(plot.to_png(100, 100), Err(PlotError::Empty)));
    }
}
