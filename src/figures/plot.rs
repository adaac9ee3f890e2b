//! Generic line plots: a titled figure of panels (stacked, or in a grid), each with
//! labelled axes, a grid, a legend and optional vertical marker lines, drawn with
//! plotters' bitmap backend. Text uses the embedded DejaVu Sans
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
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, register_font};

use crate::atomic::AtomicFile;

/// The font family every text element asks for.
const FONT: &str = "sans-serif";

/// Size of a figure unless it asks for another, px.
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
/// Height of a figure's key, and the gap between its entries.
const KEY_HEIGHT: u32 = 30;
const KEY_GAP: u32 = 36;
/// Label areas of a chart whose axis has a description, and of one whose has none.
const X_LABEL_AREA: (u32, u32) = (50, 30);
const Y_LABEL_AREA: (u32, u32) = (78, 56);
/// Dash and gap of a dashed line, at output resolution.
const DASH: (u32, u32) = (7, 5);

/// How a line is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pen {
    /// Colour.
    pub colour: RGBColor,
    /// Width, px at output resolution.
    pub width: u32,
    /// Dashed rather than solid.
    pub dashed: bool,
}

impl Pen {
    /// A solid line of `width` px.
    pub const fn solid(colour: RGBColor, width: u32) -> Self {
        Self { colour, width, dashed: false }
    }

    /// A dashed line of `width` px.
    pub const fn dashed(colour: RGBColor, width: u32) -> Self {
        Self { colour, width, dashed: true }
    }

    fn style(self) -> ShapeStyle {
        self.colour.stroke_width(px(self.width))
    }
}

/// A vertical line across a panel's plotting area, at `x` in data units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    /// Where.
    pub x: f64,
    /// How it is drawn.
    pub pen: Pen,
}

/// An entry of a figure's key: what a pen means in every panel.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyEntry {
    /// Text.
    pub label: String,
    /// The sample line drawn before it.
    pub pen: Pen,
}

/// One line: its legend entry (empty for none), its colour and its (x, y) points.
pub struct Series {
    /// Legend text; an empty label leaves the line out of the legend.
    pub label: String,
    /// Line colour.
    pub colour: RGBColor,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
}

/// One chart: a title, axis descriptions (with units), its lines and its markers.
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// Description of the horizontal axis.
    pub x_label: String,
    /// Description of the vertical axis.
    pub y_label: String,
    /// The lines drawn.
    pub series: Vec<Series>,
    /// Vertical lines, drawn over the series in order.
    pub markers: Vec<Marker>,
    /// The horizontal span shown; `None` fits the lines.
    pub x_range: Option<Range<f64>>,
    /// The vertical span shown (the lines are clipped to it); `None` fits the lines.
    pub y_range: Option<Range<f64>>,
}

impl Panel {
    /// A panel of `series` fitted to them, without markers.
    pub fn new(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            markers: Vec::new(),
            x_range: None,
            y_range: None,
        }
    }
}

/// A figure: a title, an optional key, and panels filled row by row.
pub struct Figure {
    /// Title across the top.
    pub title: String,
    /// Panels, top left first.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
    /// Entries shown once under the title (none for no key).
    pub key: Vec<KeyEntry>,
    /// Size of the image, px.
    pub size_px: (u32, u32),
}

impl Figure {
    /// A [`SIZE_PX`] figure of `panels` stacked top to bottom, without a key.
    pub fn stacked(title: &str, panels: Vec<Panel>) -> Self {
        Self { title: title.into(), panels, columns: 1, key: Vec::new(), size_px: SIZE_PX }
    }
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
    let staged = encode_png(&staging, &rgb, figure.size_px)
        .and_then(|()| fs::rename(&staging, file.tmp_path()).map_err(PlotError::from));
    if staged.is_err() {
        let _ = fs::remove_file(&staging);
    }
    staged?;
    Ok(file.commit()?)
}

fn encode_png(path: &Path, rgb: &[u8], size: (u32, u32)) -> Result<(), PlotError> {
    let mut backend = BitMapBackend::new(path, size);
    backend.blit_bitmap((0, 0), size, rgb).map_err(|e| PlotError::Draw(e.to_string()))?;
    backend.present().map_err(|e| PlotError::Draw(e.to_string()))
}

/// `figure` as its `size_px` of 8-bit RGB pixels, row by row.
pub fn render_rgb(figure: &Figure) -> Result<Vec<u8>, PlotError> {
    let (w, h) = (figure.size_px.0 * SUPERSAMPLE, figure.size_px.1 * SUPERSAMPLE);
    let mut big = vec![0u8; 3 * (w as usize) * (h as usize)];
    {
        let root = BitMapBackend::with_buffer(&mut big, (w, h)).into_drawing_area();
        draw(&root, figure)?;
        root.present()?;
    }
    Ok(downsample(&big, figure.size_px, SUPERSAMPLE))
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

/// Draws `figure` onto `root`, whose size is [`SUPERSAMPLE`] times its `size_px`.
fn draw(root: &Area<'_>, figure: &Figure) -> Result<(), PlotError> {
    root.fill(&BACKGROUND)?;
    let (title, mut body) = root.split_vertically(px(TITLE_HEIGHT));
    let (w, h) = title.dim_in_pixel();
    let centred = text_style(TITLE_PT).pos(Pos::new(HPos::Center, VPos::Center));
    title.draw(&Text::new(figure.title.as_str(), (w as i32 / 2, h as i32 / 2), centred))?;
    if !figure.key.is_empty() {
        let (key, rest) = body.split_vertically(px(KEY_HEIGHT));
        draw_key(&key, &figure.key)?;
        body = rest;
    }
    let body = body.margin(0, px(10), px(8), px(16));
    let legend_width = legend_width(root, figure)?;
    let columns = figure.columns.max(1);
    let rows = figure.panels.len().div_ceil(columns);
    for (area, panel) in body.split_evenly((rows, columns)).iter().zip(&figure.panels) {
        let (w, _) = area.dim_in_pixel();
        let (chart, legend) = area.split_horizontally(w - legend_width);
        let top = draw_chart(&chart, panel)?;
        draw_legend(&legend, top, panel)?;
    }
    Ok(())
}

/// The entries of `key` in a row, centred in `area`.
fn draw_key(area: &Area<'_>, key: &[KeyEntry]) -> Result<(), PlotError> {
    let style = text_style(LEGEND_PT).pos(Pos::new(HPos::Left, VPos::Center));
    let mut widths = Vec::with_capacity(key.len());
    for entry in key {
        widths.push(area.estimate_text_size(&entry.label, &style)?.0 + px(LEGEND_TEXT_X));
    }
    let total = widths.iter().sum::<u32>() + px(KEY_GAP) * (key.len() as u32 - 1);
    let (w, h) = area.dim_in_pixel();
    let (mut x, y) = ((w as i32 - total as i32) / 2, h as i32 / 2);
    for (entry, width) in key.iter().zip(widths) {
        draw_sample(area, x, y, entry.pen)?;
        let text_x = x + px(LEGEND_TEXT_X) as i32;
        area.draw(&Text::new(entry.label.as_str(), (text_x, y), style.clone()))?;
        x += (width + px(KEY_GAP)) as i32;
    }
    Ok(())
}

/// A legend's sample line for `pen`, from `x` (plus the legend's indent) at height `y`.
fn draw_sample(area: &Area<'_>, x: i32, y: i32, pen: Pen) -> Result<(), PlotError> {
    let (x0, x1) = (x + px(LEGEND_LINE.0) as i32, x + px(LEGEND_LINE.1) as i32);
    let path = vec![(x0, y), (x1, y)];
    if pen.dashed {
        let (dash, gap) = (px(DASH.0), px(DASH.1));
        area.draw(&DashedPathElement::new(path, dash, gap, pen.style()))?;
    } else {
        area.draw(&PathElement::new(path, pen.style()))?;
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
    let x_range = panel.x_range.clone().unwrap_or_else(|| padded(points().map(|p| p.0), 0.0));
    let y_range = panel.y_range.clone().unwrap_or_else(|| padded(points().map(|p| p.1), 0.08));
    let label_area =
        |desc: &str, (with, without): (u32, u32)| px(if desc.is_empty() { without } else { with });
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, text_style(CAPTION_PT))
        .margin(px(6))
        .x_label_area_size(label_area(&panel.x_label, X_LABEL_AREA))
        .y_label_area_size(label_area(&panel.y_label, Y_LABEL_AREA))
        .build_cartesian_2d(x_range.clone(), y_range.clone())?;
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
    // Plotters does not clip lines to the plotting area, so a given span clips them here.
    let clip = |(x, y): (f64, f64)| match &panel.y_range {
        Some(r) => (x, y.clamp(r.start, r.end)),
        None => (x, y),
    };
    for series in &panel.series {
        let style = series.colour.stroke_width(px(LINE_WIDTH));
        chart.draw_series(LineSeries::new(series.points.iter().copied().map(clip), style))?;
    }
    for marker in panel.markers.iter().filter(|m| x_range.contains(&m.x)) {
        let path = [(marker.x, y_range.start), (marker.x, y_range.end)];
        if marker.pen.dashed {
            let (dash, gap) = (px(DASH.0), px(DASH.1));
            chart.draw_series(DashedLineSeries::new(path, dash, gap, marker.pen.style()))?;
        } else {
            chart.draw_series(LineSeries::new(path, marker.pen.style()))?;
        }
    }
    let top_abs = chart.plotting_area().get_pixel_range().1.start;
    Ok(top_abs - area.get_pixel_range().1.start)
}

/// The labelled lines of `panel`, one row each from `top`, in the column `area`.
fn draw_legend(area: &Area<'_>, top: i32, panel: &Panel) -> Result<(), PlotError> {
    let labelled = panel.series.iter().filter(|s| !s.label.is_empty());
    let row = px(LEGEND_ROW) as i32;
    let text_x = px(LEGEND_TEXT_X) as i32;
    let style = text_style(LEGEND_PT).pos(Pos::new(HPos::Left, VPos::Center));
    for (i, series) in labelled.enumerate() {
        let y = top + row / 2 + i as i32 * row;
        draw_sample(area, 0, y, Pen::solid(series.colour, 3))?;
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
