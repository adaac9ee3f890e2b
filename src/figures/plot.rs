//! Generic line plots: a titled figure of stacked panels, each with labelled axes, a grid
//! and a legend, drawn with plotters' bitmap backend. Text uses the embedded DejaVu Sans
//! font through plotters' `ab_glyph` support, so no system font library is involved.
//!
//! The bitmap backend does not antialias lines, so a figure is drawn at [`SUPERSAMPLE`]
//! times its size and averaged down.

use std::fmt;
use std::fs;
use std::io;
use std::ops::Range;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, register_font};

use crate::atomic::AtomicFile;

/// The font family every text element asks for.
const FONT: &str = "sans-serif";

/// Size of every figure, px.
pub const SIZE_PX: (u32, u32) = (1200, 900);

/// Drawing resolution over output resolution, per axis.
const SUPERSAMPLE: u32 = 3;

/// Line colours, distinct on white and for the common colour-vision deficiencies
/// (Okabe & Ito).
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermilion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
];

const BACKGROUND: RGBColor = WHITE;
const TEXT: RGBColor = RGBColor(30, 30, 30);
const AXIS: RGBColor = RGBColor(110, 110, 110);
const GRID: RGBColor = RGBColor(225, 225, 225);
const GRID_FINE: RGBColor = RGBColor(243, 243, 243);

/// Sizes at output resolution, px.
const TITLE_PT: u32 = 28;
const CAPTION_PT: u32 = 21;
const AXIS_DESC_PT: u32 = 18;
const TICK_PT: u32 = 15;
const LEGEND_PT: u32 = 16;
const LINE_WIDTH: u32 = 2;
const TITLE_HEIGHT: u32 = 54;
const LEGEND_ROW: u32 = 26;
/// Legend geometry: the sample line's start and end, and where the label starts.
const LEGEND_LINE: (u32, u32) = (14, 44);
const LEGEND_TEXT_X: u32 = 52;
const LEGEND_RIGHT_MARGIN: u32 = 12;

/// One line: its legend entry (empty for none), its colour and its (x, y) points.
pub struct Series {
    /// Legend text; an empty label leaves the line out of the legend.
    pub label: String,
    /// Line colour.
    pub colour: RGBColor,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
}

/// One chart: a title, axis descriptions (with units) and its lines.
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// Description of the horizontal axis.
    pub x_label: String,
    /// Description of the vertical axis.
    pub y_label: String,
    /// The lines drawn.
    pub series: Vec<Series>,
}

/// A figure: a title over panels stacked top to bottom.
pub struct Figure {
    /// Title across the top.
    pub title: String,
    /// Panels, top first.
    pub panels: Vec<Panel>,
}

/// Why a figure could not be drawn or saved.
#[derive(Debug)]
pub enum PlotError {
    /// The embedded font did not parse.
    Font,
    /// Drawing or encoding failed.
    Draw(String),
    /// The file could not be written or moved into place.
    Io(io::Error),
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Font => f.write_str("the embedded DejaVu Sans font could not be loaded"),
            Self::Draw(e) => write!(f, "drawing failed: {e}"),
            Self::Io(e) => e.fmt(f),
        }
    }
}

impl From<io::Error> for PlotError {
    fn from(e: io::Error) -> Self {
        Self::Io(e)
    }
}

/// What drawing on a bitmap can fail with.
type BitmapError = DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>;

impl From<BitmapError> for PlotError {
    fn from(e: BitmapError) -> Self {
        Self::Draw(e.to_string())
    }
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Makes the embedded DejaVu Sans the font of [`FONT`]. Needed once before drawing text;
/// registering again is harmless.
pub fn register_embedded_font() -> Result<(), PlotError> {
    register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).map_err(|_| PlotError::Font)
}

/// Draws `figure` into a PNG at `dest`, atomically: the image is encoded beside the
/// destination (under a `.png` name, from which the encoder takes the format) and renamed
/// into place only once complete.
pub fn write_png(dest: &Path, figure: &Figure) -> Result<(), PlotError> {
    let rgb = render_rgb(figure)?;
    let file = AtomicFile::new(dest)?;
    let staging = file.tmp_path().with_extension("png");
    let staged = encode_png(&staging, &rgb)
        .and_then(|()| fs::rename(&staging, file.tmp_path()).map_err(PlotError::from));
    if staged.is_err() {
        let _ = fs::remove_file(&staging);
    }
    staged?;
    Ok(file.commit()?)
}

fn encode_png(path: &Path, rgb: &[u8]) -> Result<(), PlotError> {
    let mut backend = BitMapBackend::new(path, SIZE_PX);
    backend.blit_bitmap((0, 0), SIZE_PX, rgb).map_err(|e| PlotError::Draw(e.to_string()))?;
    backend.present().map_err(|e| PlotError::Draw(e.to_string()))
}

/// `figure` as [`SIZE_PX`] of 8-bit RGB pixels, row by row.
pub fn render_rgb(figure: &Figure) -> Result<Vec<u8>, PlotError> {
    let (w, h) = (SIZE_PX.0 * SUPERSAMPLE, SIZE_PX.1 * SUPERSAMPLE);
    let mut big = vec![0u8; 3 * (w as usize) * (h as usize)];
    {
        let root = BitMapBackend::with_buffer(&mut big, (w, h)).into_drawing_area();
        draw(&root, figure)?;
        root.present()?;
    }
    Ok(downsample(&big, SIZE_PX, SUPERSAMPLE))
}

/// Averages each `k`×`k` block of an RGB image `k` times the size `(w, h)`.
fn downsample(big: &[u8], (w, h): (u32, u32), k: u32) -> Vec<u8> {
    let (w, h, k) = (w as usize, h as usize, k as usize);
    let mut out = vec![0u8; 3 * w * h];
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let sum: u32 = (0..k * k)
                    .map(|j| {
                        let (by, bx) = (y * k + j / k, x * k + j % k);
                        u32::from(big[3 * (by * w * k + bx) + c])
                    })
                    .sum();
                out[3 * (y * w + x) + c] = ((sum + (k * k / 2) as u32) / (k * k) as u32) as u8;
            }
        }
    }
    out
}

/// A size at output resolution, in drawing pixels.
const fn px(size: u32) -> u32 {
    size * SUPERSAMPLE
}

fn text_style(size: u32) -> TextStyle<'static> {
    (FONT, px(size)).into_font().color(&TEXT)
}

/// Draws `figure` onto `root`, whose size is [`SUPERSAMPLE`] times [`SIZE_PX`].
fn draw(root: &Area<'_>, figure: &Figure) -> Result<(), PlotError> {
    root.fill(&BACKGROUND)?;
    let (title, body) = root.split_vertically(px(TITLE_HEIGHT));
    let (w, h) = title.dim_in_pixel();
    let centred = text_style(TITLE_PT).pos(Pos::new(HPos::Center, VPos::Center));
    title.draw(&Text::new(figure.title.as_str(), (w as i32 / 2, h as i32 / 2), centred))?;
    let body = body.margin(0, px(10), px(8), px(16));
    let legend_width = legend_width(root, figure)?;
    for (area, panel) in body.split_evenly((figure.panels.len(), 1)).iter().zip(&figure.panels) {
        let (w, _) = area.dim_in_pixel();
        let (chart, legend) = area.split_horizontally(w - legend_width);
        let top = draw_chart(&chart, panel)?;
        draw_legend(&legend, top, panel)?;
    }
    Ok(())
}

/// Width of the legend column beside every panel of `figure`: room for its longest label,
/// or nothing if no line is labelled.
fn legend_width(root: &Area<'_>, figure: &Figure) -> Result<u32, PlotError> {
    let style = text_style(LEGEND_PT);
    let mut widest = None;
    for series in figure.panels.iter().flat_map(|p| &p.series).filter(|s| !s.label.is_empty()) {
        let (w, _) = root.estimate_text_size(&series.label, &style)?;
        widest = widest.max(Some(w));
    }
    Ok(widest.map_or(0, |w| w + px(LEGEND_TEXT_X + LEGEND_RIGHT_MARGIN)))
}

/// Draws the axes and lines of `panel`; returns the top of the plotting area, relative to
/// `area`.
fn draw_chart(area: &Area<'_>, panel: &Panel) -> Result<i32, PlotError> {
    let points = || panel.series.iter().flat_map(|s| s.points.iter());
    let x_range = padded(points().map(|p| p.0), 0.0);
    let y_range = padded(points().map(|p| p.1), 0.08);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, text_style(CAPTION_PT))
        .margin(px(6))
        .x_label_area_size(px(50))
        .y_label_area_size(px(78))
        .build_cartesian_2d(x_range, y_range)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .axis_desc_style(text_style(AXIS_DESC_PT))
        .label_style(text_style(TICK_PT))
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .axis_style(AXIS.stroke_width(px(1)))
        .bold_line_style(GRID.stroke_width(px(1)))
        .light_line_style(GRID_FINE.stroke_width(px(1)))
        .max_light_lines(4)
        .set_all_tick_mark_size(px(5))
        .x_labels(12)
        .y_labels(6)
        .draw()?;
    for series in &panel.series {
        let style = series.colour.stroke_width(px(LINE_WIDTH));
        chart.draw_series(LineSeries::new(series.points.iter().copied(), style))?;
    }
    let top_abs = chart.plotting_area().get_pixel_range().1.start;
    Ok(top_abs - area.get_pixel_range().1.start)
}

/// The labelled lines of `panel`, one row each from `top`, in the column `area`.
fn draw_legend(area: &Area<'_>, top: i32, panel: &Panel) -> Result<(), PlotError> {
    let labelled = panel.series.iter().filter(|s| !s.label.is_empty());
    let row = px(LEGEND_ROW) as i32;
    let (x0, x1) = (px(LEGEND_LINE.0) as i32, px(LEGEND_LINE.1) as i32);
    let text_x = px(LEGEND_TEXT_X) as i32;
    let style = text_style(LEGEND_PT).pos(Pos::new(HPos::Left, VPos::Center));
    for (i, series) in labelled.enumerate() {
        let y = top + row / 2 + i as i32 * row;
        let line = series.colour.stroke_width(px(3));
        area.draw(&PathElement::new(vec![(x0, y), (x1, y)], line))?;
        area.draw(&Text::new(series.label.as_str(), (text_x, y), style.clone()))?;
    }
    Ok(())
}

/// A tick value with as few decimals as it needs (and no "-0").
fn tick_label(v: &f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The span of `values`, widened by `pad` of itself on each side (by 1 if it is empty or
/// a single value).
fn padded(values: impl Iterator<Item = f64>, pad: f64) -> Range<f64> {
    let (lo, hi) =
        values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo >= hi {
        let mid = if lo.is_finite() { lo } else { 0.0 };
        return mid - 1.0..mid + 1.0;
    }
    let margin = pad * (hi - lo);
    lo - margin..hi + margin
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_drop_needless_decimals() {
        assert_eq!(tick_label(&800.0), "800");
        assert_eq!(tick_label(&-0.5), "-0.5");
        assert_eq!(tick_label(&-0.00001), "0");
        assert_eq!(tick_label(&0.25), "0.25");
    }

    #[test]
    fn downsampling_averages_blocks() {
        let big = [0, 0, 0, 255, 255, 255, 0, 0, 0, 255, 255, 255];
        assert_eq!(downsample(&big, (1, 1), 2), [128, 128, 128]);
    }

    #[test]
    fn padding_widens_a_span_and_copes_with_a_point() {
        assert_eq!(padded([0.0, 10.0].into_iter(), 0.1), -1.0..11.0);
        assert_eq!(padded([3.0].into_iter(), 0.1), 2.0..4.0);
        assert_eq!(padded(std::iter::empty(), 0.1), -1.0..1.0);
    }
}
