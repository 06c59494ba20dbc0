//! Log-log plots of an error against a budget (samples per pixel, seconds), written as PNG.
//!
//! Text is drawn with the DejaVu Sans subset in `crates/cli/assets/` through plotters'
//! `ab_glyph` backend, so plotting needs no system font.

use anyhow::bail;
use plotters::prelude::*;
use pt_core::image_io::{RgbImage, srgb_to_linear};
use std::path::Path;
use std::sync::OnceLock;

/// The font every plot's text is drawn with.
const FONT: &[u8] = include_bytes!("../assets/DejaVuSans-subset.ttf");
/// The family name the font is registered under.
const FAMILY: &str = "sans-serif";
/// Plot size in pixels.
pub const SIZE: (u32, u32) = (800, 560);
/// Series colours, in order (Tableau 10).
const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// One curve of a plot.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// `(x, y)` points in drawing order; points that are not positive and finite in both
    /// coordinates cannot be shown on log axes and are left out.
    pub points: Vec<(f64, f64)>,
}

/// A power law `y = y0 (x / x0)^exponent`, a straight line of slope `exponent` on log-log
/// axes, drawn dashed as a guide (e.g. the `N^-1/2` of Monte Carlo convergence).
#[derive(Clone, Debug)]
pub struct PowerLaw {
    /// Legend text.
    pub label: String,
    /// The slope on log-log axes.
    pub exponent: f64,
    /// The point `(x0, y0)` the line passes through.
    pub through: (f64, f64),
}

impl PowerLaw {
    /// The line's `y` at `x`.
    fn at(&self, x: f64) -> f64 {
        let (x0, y0) = self.through;
        y0 * (x / x0).powf(self.exponent)
    }
}

/// A log-log plot of one or more error curves against a budget.
#[derive(Clone, Debug)]
pub struct LogLogPlot {
    /// Caption above the plot.
    pub title: String,
    /// Horizontal axis description.
    pub x_label: String,
    /// Vertical axis description.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// An optional dashed guide line.
    pub guide: Option<PowerLaw>,
}

impl LogLogPlot {
    /// Draws the plot and writes it to `path` as PNG, atomically.
    pub fn write_png(&self, path: &Path) -> anyhow::Result<()> {
        let (width, height) = SIZE;
        let mut srgb = vec![0u8; 3 * width as usize * height as usize];
        self.draw(&mut srgb)?;
        srgb8_to_image(&srgb, width, height).write(path, 0.0)?;
        Ok(())
    }

    /// Draws the plot into an 8-bit sRGB buffer of [`SIZE`].
    fn draw(&self, srgb: &mut [u8]) -> anyhow::Result<()> {
        register_font()?;
        let series: Vec<Vec<(f64, f64)>> = self
            .series
            .iter()
            .map(|s| s.points.iter().copied().filter(|&p| drawable(p)).collect())
            .collect();
        let Some((x_range, y_range)) = ranges(series.iter().flatten().copied(), &self.guide) else {
            bail!("plot '{}' has no positive finite point to draw", self.title);
        };

        let root = BitMapBackend::with_buffer(srgb, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, (FAMILY, 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(x_range.clone().log_scale(), y_range.log_scale())?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 16))
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()?;

        for (i, (s, points)) in self.series.iter().zip(&series).enumerate() {
            let color = COLORS[i % COLORS.len()];
            chart
                .draw_series(LineSeries::new(
                    points.iter().copied(),
                    color.stroke_width(2),
                ))?
                .label(&s.label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 24, y)], color.stroke_width(2))
                });
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
        }
        if let Some(guide) = &self.guide {
            let (x0, x1) = (x_range.start, x_range.end);
            let line = [(x0, guide.at(x0)), (x1, guide.at(x1))];
            chart
                .draw_series(DashedLineSeries::new(line, 8, 6, BLACK.stroke_width(1)))?
                .label(&guide.label)
                .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLACK));
        }
        chart
            .configure_series_labels()
            .label_font((FAMILY, 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::LowerLeft)
            .draw()?;
        root.present()?;
        Ok(())
    }
}

/// Registers the bundled font with plotters (once per process).
fn register_font() -> anyhow::Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if !ok {
        bail!("the font bundled with pt (crates/cli/assets/DejaVuSans-subset.ttf) is invalid");
    }
    Ok(())
}

/// Whether a point can be shown on log-log axes.
fn drawable((x, y): (f64, f64)) -> bool {
    x.is_finite() && y.is_finite() && x > 0.0 && y > 0.0
}

/// Axis ranges holding every point and the guide's ends, with a margin on each side;
/// `None` when there is no point.
fn ranges(
    points: impl Iterator<Item = (f64, f64)>,
    guide: &Option<PowerLaw>,
) -> Option<(std::ops::Range<f64>, std::ops::Range<f64>)> {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in points {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if x0 > x1 {
        return None;
    }
    if x0 == x1 {
        (x0, x1) = (x0 / 2.0, x1 * 2.0);
    }
    if let Some(g) = guide {
        for y in [g.at(x0), g.at(x1)]
            .into_iter()
            .filter(|y| y.is_finite() && *y > 0.0)
        {
            (y0, y1) = (y0.min(y), y1.max(y));
        }
    }
    if y0 == y1 {
        (y0, y1) = (y0 / 2.0, y1 * 2.0);
    }
    Some((x0 / 1.25..x1 * 1.25, y0 / 1.5..y1 * 1.5))
}

/// A tick label: the value rounded to three significant digits, in plain decimals between
/// 1e-4 and 1e6 and in scientific notation beyond.
fn tick(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&magnitude) {
        return format!("{v:.2e}");
    }
    let scale = 10f64.powi(2 - magnitude);
    format!("{}", (v * scale).round() / scale)
}

/// The linear image whose PNG encoding gives back the 8-bit sRGB bytes `srgb`.
fn srgb8_to_image(srgb: &[u8], width: u32, height: u32) -> RgbImage {
    RgbImage {
        width,
        height,
        data: srgb
            .iter()
            .map(|&b| srgb_to_linear(f32::from(b) / 255.0))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_bytes_survive_the_linear_round_trip() {
        let bytes: Vec<u8> = (0..=255).flat_map(|b| [b, b, b]).collect();
        let image = srgb8_to_image(&bytes, 256, 1);
        assert_eq!(image.to_srgb8(0.0), bytes);
    }

    #[test]
    fn writes_a_png_with_text_and_curves() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("plot.png");
        let plot = LogLogPlot {
            title: "RMSE against spp".into(),
            x_label: "samples per pixel".into(),
            y_label: "RMSE".into(),
            series: vec![
                Series {
                    label: "a".into(),
                    points: vec![(1.0, 1.0), (4.0, 0.5), (16.0, 0.25), (64.0, 0.0)],
                },
                Series {
                    label: "b".into(),
                    points: vec![(1.0, 0.3), (4.0, 0.16), (16.0, 0.07)],
                },
            ],
            guide: Some(PowerLaw {
                label: "N^-1/2".into(),
                exponent: -0.5,
                through: (1.0, 1.0),
            }),
        };
        plot.write_png(&path).unwrap();
        let image = RgbImage::read(&path).unwrap();
        assert_eq!((image.width, image.height), SIZE);
        let coloured = image
            .data
            .chunks_exact(3)
            .filter(|p| (p[0] - p[2]).abs() > 0.1)
            .count();
        let dark = image.data.chunks_exact(3).filter(|p| p[1] < 0.05).count();
        assert!(coloured > 100, "the curves are drawn in colour");
        assert!(dark > 1000, "axes and text are drawn in black");
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(1.0), "1");
        assert_eq!(tick(1000.0), "1000");
        assert_eq!(tick(0.1), "0.1");
        assert_eq!(tick(0.001_000_000_1), "0.001");
        assert_eq!(tick(2.5e-7), "2.50e-7");
    }

    #[test]
    fn a_plot_without_drawable_points_is_an_error() {
        let plot = LogLogPlot {
            title: "empty".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series {
                label: "zero".into(),
                points: vec![(0.0, 1.0), (1.0, f64::NAN)],
            }],
            guide: None,
        };
        let dir = tempfile::tempdir().unwrap();
        assert!(plot.write_png(&dir.path().join("p.png")).is_err());
    }
}
