//! Rendering of figure data ([`Figure`], built by the paper sections) with plotters, as SVG (for
//! the self-contained HTML page) and as PNG at print resolution (for the LaTeX article). This
//! module draws what it is given; it computes nothing of the paper.
//!
//! Text is laid out with the DejaVu Sans font shipped in `assets/` (registered with plotters'
//! `ab_glyph` backend), so the output does not depend on the fonts installed on the machine and
//! is byte-identical from one run to the next.

use crate::paper::artifact::{Figure, Panel, PanelFrame, Series, SeriesStyle, SketchStroke};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use std::sync::Once;

/// Width of one panel in SVG pixels.
pub const PANEL_WIDTH_PX: u32 = 560;
/// Height of one panel in SVG pixels.
pub const PANEL_HEIGHT_PX: u32 = 420;
/// PNG pixels per SVG pixel (560 px panels become 1680 px, about 300 dpi over 14 cm).
pub const PNG_SCALE: u32 = 3;

/// The font used for every label (DejaVu Sans; licence in `assets/DejaVuSans.LICENSE`).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
const FONT_FAMILY: &str = "sans-serif";
static REGISTER_FONT: Once = Once::new();

/// Errors of figure rendering; each names the figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("figure `{label}`: {reason}")]
    InvalidData { label: String, reason: String },
    #[error("figure `{label}`: drawing failed")]
    Draw {
        label: String,
        #[source]
        source: DrawFailure,
    },
    #[error("figure `{label}`: the shipped font assets/DejaVuSans.ttf could not be loaded")]
    Font { label: String },
}

/// What plotters reports when drawing fails (its `DrawingAreaErrorKind` over the backend's
/// error: I/O of the SVG string or of the PNG file, font layout), kept as the source of
/// [`PlotError::Draw`].
pub type DrawFailure = Box<dyn std::error::Error + Send + Sync>;

/// A plotters error, boxed with its backend error as its source.
fn failure<E: std::error::Error + Send + Sync + 'static>(error: DrawingAreaErrorKind<E>) -> DrawFailure {
    Box::new(error)
}

/// Line colours, in series order (colour-blind-safe palette of Wong 2011).
const COLOURS: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
];

/// Registers the shipped font (assets/DejaVuSans.ttf) as plotters' "sans-serif", once per
/// process; `label` names the figure in the error. Notebooks that draw with plotters directly
/// call it first: the crate's plotters has no system-font backend.
pub fn register_font(label: &str) -> Result<(), PlotError> {
    let mut ok = true;
    REGISTER_FONT.call_once(|| {
        ok = plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES).is_ok();
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font {
            label: label.to_string(),
        })
    }
}

/// Grid shape (rows, columns) of a figure.
fn grid(figure: &Figure) -> (usize, usize) {
    let columns = figure.columns.clamp(1, figure.panels.len().max(1));
    (figure.panels.len().div_ceil(columns), columns)
}

/// Pixel size of the SVG of a figure.
pub fn svg_size_px(figure: &Figure) -> (u32, u32) {
    let (rows, columns) = grid(figure);
    (PANEL_WIDTH_PX * columns as u32, PANEL_HEIGHT_PX * rows as u32)
}

/// Checks that a figure can be drawn: at least one panel, matching x/y lengths (and band
/// edges), positive bar widths, finite data.
pub fn validate_figure(label: &str, figure: &Figure) -> Result<(), PlotError> {
    let invalid = |reason: String| PlotError::InvalidData {
        label: label.to_string(),
        reason,
    };
    if figure.panels.is_empty() {
        return Err(invalid("no panel".into()));
    }
    for (p, panel) in figure.panels.iter().enumerate() {
        if panel.series.iter().all(|s| s.x.is_empty()) {
            return Err(invalid(format!("panel {p} (`{}`) has no data", panel.title)));
        }
        for s in &panel.series {
            if s.x.len() != s.y.len() {
                return Err(invalid(format!(
                    "panel {p}, series `{}`: {} x values but {} y values",
                    s.name,
                    s.x.len(),
                    s.y.len()
                )));
            }
            let extra: &[f64] = match &s.style {
                SeriesStyle::Band { upper } => {
                    if upper.len() != s.x.len() {
                        return Err(invalid(format!(
                            "panel {p}, series `{}`: {} x values but {} upper band edges",
                            s.name,
                            s.x.len(),
                            upper.len()
                        )));
                    }
                    upper
                }
                SeriesStyle::Bars { width } if !(width.is_finite() && *width > 0.0) => {
                    return Err(invalid(format!(
                        "panel {p}, series `{}`: bar width {width} is not positive",
                        s.name
                    )));
                }
                _ => &[],
            };
            if s.x.iter().chain(&s.y).chain(extra).any(|v| !v.is_finite()) {
                return Err(invalid(format!(
                    "panel {p}, series `{}` holds a non-finite value",
                    s.name
                )));
            }
        }
    }
    Ok(())
}

/// Data range of a panel with a 5 % margin; a degenerate range is widened by ±1 (or ±5 % of |v|).
fn padded_range(values: impl Iterator<Item = f64>, margin_fraction: f64) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if hi > lo {
        let pad = (hi - lo) * margin_fraction;
        (lo - pad, hi + pad)
    } else {
        let pad = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        (lo - pad, hi + pad)
    }
}

/// The x values a series spans (bars by their edges).
fn x_extent(series: &Series) -> Vec<f64> {
    match &series.style {
        SeriesStyle::Bars { width } => series
            .x
            .iter()
            .flat_map(|x| [x - 0.5 * width, x + 0.5 * width])
            .collect(),
        _ => series.x.clone(),
    }
}

/// The y values a series spans (bands by both edges, bars from zero; vertical lines span
/// whatever the other series span).
fn y_extent(series: &Series) -> Vec<f64> {
    match &series.style {
        SeriesStyle::Band { upper } => series.y.iter().chain(upper).copied().collect(),
        SeriesStyle::Bars { .. } => series.y.iter().copied().chain([0.0]).collect(),
        SeriesStyle::VerticalLine => vec![],
        _ => series.y.clone(),
    }
}

/// Fraction of the x span kept clear beyond a vertical line or an isolated marker, so that it
/// never lies on the frame.
const EDGE_CLEARANCE: f64 = 0.04;

/// The x and y ranges of a panel's axes.
type AxisRanges = ((f64, f64), (f64, f64));

/// Fraction of the y span added above the data per vertical-line label.
const LABEL_HEADROOM: f64 = 0.07;

/// Axis ranges of a chart panel: x tight on the data, but widened so that vertical lines and
/// isolated or highlighted markers stand inside the frame; y with a 6 % margin.
fn chart_ranges(panel: &Panel) -> AxisRanges {
    let (mut x0, mut x1) = padded_range(panel.series.iter().flat_map(x_extent), 0.0);
    let span = x1 - x0;
    for series in &panel.series {
        let must_clear = matches!(series.style, SeriesStyle::VerticalLine | SeriesStyle::Highlighted)
            || (series.style == SeriesStyle::Points && series.x.len() == 1);
        if !must_clear {
            continue;
        }
        for &x in &series.x {
            if x > x1 - 0.5 * EDGE_CLEARANCE * span {
                x1 = x + EDGE_CLEARANCE * span;
            }
            if x < x0 + 0.5 * EDGE_CLEARANCE * span {
                x0 = x - EDGE_CLEARANCE * span;
            }
        }
    }
    let (y0, mut y1) = padded_range(panel.series.iter().flat_map(y_extent), 0.06);
    // Headroom for the labels the vertical lines carry at their top, stacked one per line.
    let labelled_lines = panel
        .series
        .iter()
        .filter(|s| s.style == SeriesStyle::VerticalLine)
        .map(|s| s.x.len())
        .sum::<usize>();
    y1 += LABEL_HEADROOM * labelled_lines as f64 * (y1 - y0);
    ((x0, x1), (y0, y1))
}

/// A rectangle of pixels of a panel (x0 < x1, y0 < y1, y downwards), relative to the panel.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PixelBox {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
}

impl PixelBox {
    fn around((x, y): (i32, i32), half: i32) -> Self {
        PixelBox {
            x0: x - half,
            y0: y - half,
            x1: x + half,
            y1: y + half,
        }
    }
    fn spanning((ax, ay): (i32, i32), (bx, by): (i32, i32)) -> Self {
        PixelBox {
            x0: ax.min(bx),
            y0: ay.min(by),
            x1: ax.max(bx),
            y1: ay.max(by),
        }
    }
    fn overlaps(&self, other: &PixelBox) -> bool {
        self.x0 <= other.x1 && other.x0 <= self.x1 && self.y0 <= other.y1 && other.y0 <= self.y1
    }
}

/// Line width, marker radii and text sizes of a panel, in pixels at a scale.
#[derive(Debug, Clone, Copy)]
struct Sizes {
    scale: f64,
    /// Drawing to pixels (PNG) rather than to vectors (SVG): fills are then made of convex
    /// pieces, which the pixel rasteriser fills exactly (one long zigzag polygon it does not).
    raster: bool,
}

impl Sizes {
    fn px(&self, v: f64) -> f64 {
        v * self.scale
    }
    fn marker_radius(&self, series: &Series) -> i32 {
        match series.style {
            SeriesStyle::Highlighted => self.px(8.0),
            _ if series.x.len() > 200 => self.px(1.2).max(1.0),
            _ => self.px(4.5),
        }
        .round() as i32
    }
    fn legend_row(&self) -> i32 {
        self.px(17.0) as i32
    }
    fn legend_sample(&self) -> i32 {
        self.px(22.0) as i32
    }
    fn legend_pad(&self) -> i32 {
        self.px(6.0) as i32
    }
}

fn font(sizes: Sizes, points: f64) -> TextStyle<'static> {
    TextStyle::from((FONT_FAMILY, sizes.px(points)).into_font())
}

/// Whether a series has a legend entry (isolated points, vertical lines and sketches are
/// labelled where they are drawn).
fn in_legend(series: &Series) -> bool {
    match series.style {
        SeriesStyle::Points => series.x.len() != 1,
        SeriesStyle::VerticalLine | SeriesStyle::Sketch { .. } => false,
        _ => true,
    }
}

/// Drawing order of the styles: bands and bars at the bottom, highlighted markers on top.
fn layer(style: &SeriesStyle) -> u8 {
    match style {
        SeriesStyle::Band { .. } | SeriesStyle::Bars { .. } => 0,
        SeriesStyle::VerticalLine => 1,
        SeriesStyle::Line | SeriesStyle::Sketch { .. } => 2,
        SeriesStyle::Points => 3,
        SeriesStyle::Highlighted => 4,
    }
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Builds the coordinate system of a panel on `area` (caption, margins, label areas).
fn build_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    panel: &Panel,
    sizes: Sizes,
    ((x0, x1), (y0, y1)): AxisRanges,
) -> Result<Chart<'a, DB>, DrawFailure>
where
    DB::ErrorType: 'static,
{
    let with_axes = panel.frame == PanelFrame::Axes;
    let label_area = |v: f64| if with_axes { sizes.px(v) as i32 } else { 0 };
    ChartBuilder::on(area)
        .caption(&panel.title, (FONT_FAMILY, sizes.px(17.0)))
        .margin(sizes.px(12.0) as i32)
        .x_label_area_size(label_area(42.0))
        .y_label_area_size(label_area(62.0))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(failure)
}

/// Panel-relative pixel of a data point.
fn pixel<DB: DrawingBackend>(chart: &Chart<'_, DB>, base: (i32, i32), point: (f64, f64)) -> (i32, i32) {
    let (x, y) = chart.backend_coord(&point);
    (x - base.0, y - base.1)
}

/// Panel-relative pixel box of the plotting area.
fn plot_box<DB: DrawingBackend>(chart: &Chart<'_, DB>, base: (i32, i32)) -> PixelBox {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    PixelBox {
        x0: xr.start - base.0,
        y0: yr.start - base.1,
        x1: xr.end - base.0,
        y1: yr.end - base.1,
    }
}

/// Where the labels of the isolated points and of the vertical lines go (panel-relative boxes
/// of their text, with the text's top-left corner).
#[derive(Debug, Clone, Default)]
struct PlacedLabels {
    /// (series index, top-left of the text, its box).
    boxes: Vec<(usize, (i32, i32), PixelBox)>,
}

fn text_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    font: &TextStyle<'_>,
) -> (i32, i32) {
    area.estimate_text_size(text, font)
        .map(|(w, h)| (w as i32, h as i32))
        .unwrap_or((0, 0))
}

/// Places the in-place labels: an isolated point's name centred just above its marker (below it
/// when that would cover a label already placed); a vertical line's name at the top of the
/// line, to its right when it fits, the lines' labels stacked downwards.
fn place_labels<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart<'_, DB>,
    panel: &Panel,
    sizes: Sizes,
) -> PlacedLabels {
    let base = area.get_base_pixel();
    let frame = plot_box(chart, base);
    let label_font = font(sizes, 13.0);
    let gap = sizes.px(3.0) as i32;
    let mut placed = PlacedLabels::default();
    let mut stacked = 0;
    for (index, series) in panel.series.iter().enumerate() {
        let (w, h) = text_size(area, &series.name, &label_font);
        match series.style {
            SeriesStyle::Points if series.x.len() == 1 => {
                let (px, py) = pixel(chart, base, (series.x[0], series.y[0]));
                let r = sizes.marker_radius(series);
                let left = (px - w / 2).clamp(frame.x0 + gap, (frame.x1 - gap - w).max(frame.x0 + gap));
                let above = (left, py - r - gap - h);
                let below = (left, py + r + gap);
                let boxed = |(x, y): (i32, i32)| PixelBox {
                    x0: x,
                    y0: y,
                    x1: x + w,
                    y1: y + h,
                };
                let clashes = |b: &PixelBox| placed.boxes.iter().any(|(_, _, other)| other.overlaps(b));
                let at = if clashes(&boxed(above)) && !clashes(&boxed(below)) {
                    below
                } else {
                    above
                };
                placed.boxes.push((index, at, boxed(at)));
            }
            SeriesStyle::VerticalLine => {
                for &x in &series.x {
                    let (px, _) = pixel(chart, base, (x, 0.0));
                    let top = frame.y0 + gap + stacked * (h + gap);
                    stacked += 1;
                    let left = if px + gap + w < frame.x1 {
                        px + gap
                    } else {
                        px - gap - w
                    };
                    let at = (left, top);
                    placed.boxes.push((
                        index,
                        at,
                        PixelBox {
                            x0: left,
                            y0: top,
                            x1: left + w,
                            y1: top + h,
                        },
                    ));
                }
            }
            _ => {}
        }
    }
    placed
}

/// Panel-relative pixel boxes covered by the drawn data and the in-place labels.
fn occupied_boxes<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    base: (i32, i32),
    panel: &Panel,
    sizes: Sizes,
    labels: &PlacedLabels,
) -> Vec<PixelBox> {
    let frame = plot_box(chart, base);
    let y_bottom = chart.y_range().start;
    let y_top = chart.y_range().end;
    let mut boxes: Vec<PixelBox> = labels.boxes.iter().map(|(_, _, b)| *b).collect();
    let stroke = sizes.px(2.0).ceil() as i32;
    for series in &panel.series {
        let points = series.x.iter().copied().zip(series.y.iter().copied());
        match &series.style {
            SeriesStyle::Line | SeriesStyle::Sketch { .. } => {
                let pixels: Vec<(i32, i32)> = points.map(|p| pixel(chart, base, p)).collect();
                for pair in pixels.windows(2) {
                    let (a, b) = (pair[0], pair[1]);
                    let length = (b.0 - a.0).abs().max((b.1 - a.1).abs()).max(1);
                    let pieces = (length + 3) / 4;
                    for k in 0..pieces {
                        let at = |t: i32| (a.0 + (b.0 - a.0) * t / pieces, a.1 + (b.1 - a.1) * t / pieces);
                        let mut piece = PixelBox::spanning(at(k), at(k + 1));
                        piece.x0 -= stroke;
                        piece.x1 += stroke;
                        piece.y0 -= stroke;
                        piece.y1 += stroke;
                        boxes.push(piece);
                    }
                }
            }
            SeriesStyle::Points | SeriesStyle::Highlighted => {
                let r = sizes.marker_radius(series) + 1;
                boxes.extend(points.map(|p| PixelBox::around(pixel(chart, base, p), r)));
            }
            SeriesStyle::Band { upper } => {
                for ((x, lo), hi) in series.x.iter().zip(&series.y).zip(upper) {
                    boxes.push(PixelBox::spanning(
                        pixel(chart, base, (*x, *lo)),
                        pixel(chart, base, (*x, *hi)),
                    ));
                }
            }
            SeriesStyle::Bars { width } => {
                for (x, y) in points {
                    boxes.push(PixelBox::spanning(
                        pixel(chart, base, (x - 0.5 * width, 0.0_f64.clamp(y_bottom, y_top))),
                        pixel(chart, base, (x + 0.5 * width, y)),
                    ));
                }
            }
            SeriesStyle::VerticalLine => {
                for &x in &series.x {
                    let (px, _) = pixel(chart, base, (x, y_bottom));
                    boxes.push(PixelBox {
                        x0: px - stroke,
                        y0: frame.y0,
                        x1: px + stroke,
                        y1: frame.y1,
                    });
                }
            }
        }
    }
    boxes
}

/// Where a panel's legend goes: at a panel-relative top-left corner inside the plotting area
/// where it covers no data, or in a strip below the chart when no such place exists.
#[derive(Debug, Clone, Copy, PartialEq)]
enum LegendPlace {
    None,
    Inside((i32, i32)),
    Below { strip_height: i32 },
}

/// Size of the legend box (entries in one column).
fn legend_box_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[&Series],
    sizes: Sizes,
) -> (i32, i32) {
    let legend_font = font(sizes, 12.0);
    let widest = entries
        .iter()
        .map(|s| text_size(area, &s.name, &legend_font).0)
        .max()
        .unwrap_or(0);
    let pad = sizes.legend_pad();
    (
        2 * pad + sizes.legend_sample() + pad + widest,
        2 * pad + entries.len() as i32 * sizes.legend_row(),
    )
}

/// Rows of the legend laid out in a strip of `width` pixels: each row a list of (entry, x offset).
fn strip_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[&Series],
    sizes: Sizes,
    width: i32,
) -> Vec<Vec<(usize, i32)>> {
    let legend_font = font(sizes, 12.0);
    let pad = sizes.legend_pad();
    let mut rows: Vec<Vec<(usize, i32)>> = vec![vec![]];
    let mut x = pad;
    for (k, s) in entries.iter().enumerate() {
        let w = sizes.legend_sample() + pad + text_size(area, &s.name, &legend_font).0 + 2 * pad;
        if x + w > width && !rows.last().is_some_and(|r| r.is_empty()) {
            rows.push(vec![]);
            x = pad;
        }
        if let Some(row) = rows.last_mut() {
            row.push((k, x));
        }
        x += w;
    }
    rows
}

/// Chooses the legend's place from the data: the first of the corners and edge middles of the
/// plotting area (upper right first) whose box covers no drawn data nor in-place label, or else
/// a strip below the chart.
fn choose_legend_place<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart<'_, DB>,
    panel: &Panel,
    sizes: Sizes,
) -> LegendPlace {
    let entries: Vec<&Series> = panel.series.iter().filter(|s| in_legend(s)).collect();
    if entries.is_empty() || panel.frame == PanelFrame::Schematic {
        return LegendPlace::None;
    }
    let base = area.get_base_pixel();
    let frame = plot_box(chart, base);
    let labels = place_labels(area, chart, panel, sizes);
    let occupied = occupied_boxes(chart, base, panel, sizes, &labels);
    let (w, h) = legend_box_size(area, &entries, sizes);
    let inset = sizes.px(6.0) as i32;
    let (left, right) = (frame.x0 + inset, frame.x1 - inset - w);
    let (top, bottom) = (frame.y0 + inset, frame.y1 - inset - h);
    let (centre_x, centre_y) = ((left + right) / 2, (top + bottom) / 2);
    let candidates = [
        (right, top),
        (left, top),
        (right, bottom),
        (left, bottom),
        (centre_x, top),
        (centre_x, bottom),
        (left, centre_y),
        (right, centre_y),
    ];
    if right >= left && bottom >= top {
        for (x, y) in candidates {
            let legend = PixelBox {
                x0: x,
                y0: y,
                x1: x + w,
                y1: y + h,
            };
            if !occupied.iter().any(|b| b.overlaps(&legend)) {
                return LegendPlace::Inside((x, y));
            }
        }
    }
    let (panel_width, _) = area.dim_in_pixel();
    let rows = strip_rows(
        area,
        &entries,
        sizes,
        panel_width as i32 - 2 * sizes.px(12.0) as i32,
    );
    LegendPlace::Below {
        strip_height: rows.len() as i32 * sizes.legend_row() + 2 * sizes.legend_pad(),
    }
}

/// The legend sample of a series at panel-relative (x, y) (the left end of its row's centre).
fn draw_legend_sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &Series,
    colour: RGBColor,
    sizes: Sizes,
    (x, y): (i32, i32),
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let length = sizes.legend_sample();
    let half = sizes.px(5.0) as i32;
    match series.style {
        SeriesStyle::Points | SeriesStyle::Highlighted => {
            let r = sizes.marker_radius(series).max(sizes.px(3.0) as i32);
            draw_marker(area, series, colour, sizes, (x + length / 2, y), r)?;
        }
        SeriesStyle::Band { .. } | SeriesStyle::Bars { .. } => {
            area.draw(&Rectangle::new(
                [(x, y - half), (x + length, y + half)],
                fill_colour(colour).filled(),
            ))
            .map_err(failure)?;
        }
        _ => {
            area.draw(&PathElement::new(
                vec![(x, y), (x + length, y)],
                colour.stroke_width(sizes.px(2.0) as u32),
            ))
            .map_err(failure)?;
        }
    }
    Ok(())
}

/// The lighter fill of bands and bars (opaque, so that overlapping bins leave no seams).
fn fill_colour(colour: RGBColor) -> RGBColor {
    let mix = |c: u8| (0.55 * f64::from(c) + 0.45 * 255.0).round() as u8;
    RGBColor(mix(colour.0), mix(colour.1), mix(colour.2))
}

fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &Series,
    colour: RGBColor,
    sizes: Sizes,
    at: (i32, i32),
    radius: i32,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    if series.style == SeriesStyle::Highlighted {
        let [outer, ring, inner] = highlight_ring(colour, sizes, radius);
        area.draw(&(EmptyElement::at(at) + outer + ring + inner))
            .map_err(failure)?;
    } else {
        area.draw(&Circle::new(at, radius, colour.filled()))
            .map_err(failure)?;
    }
    Ok(())
}

/// A highlighted marker: a thick ring in the series colour between two thin black rings, open in
/// the middle so that a marker drawn under it at the same place stays visible.
fn highlight_ring(colour: RGBColor, sizes: Sizes, radius: i32) -> [Circle<(i32, i32), i32>; 3] {
    let ring = sizes.px(3.0).max(2.0) as i32;
    let thin = sizes.px(1.0).max(1.0) as u32;
    [
        Circle::new((0, 0), radius, BLACK.stroke_width(thin)),
        Circle::new((0, 0), radius - ring / 2, colour.stroke_width(ring as u32)),
        Circle::new((0, 0), radius - ring, BLACK.stroke_width(thin)),
    ]
}

/// Draws the legend entries in a box at panel-relative `top_left`, one per row.
fn draw_legend_box<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    sizes: Sizes,
    top_left: (i32, i32),
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let entries: Vec<(usize, &Series)> = panel
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| in_legend(s))
        .collect();
    let only: Vec<&Series> = entries.iter().map(|(_, s)| *s).collect();
    let (w, h) = legend_box_size(area, &only, sizes);
    let (x, y) = top_left;
    area.draw(&Rectangle::new([(x, y), (x + w, y + h)], WHITE.filled()))
        .map_err(failure)?;
    area.draw(&Rectangle::new([(x, y), (x + w, y + h)], BLACK.stroke_width(1)))
        .map_err(failure)?;
    let pad = sizes.legend_pad();
    let row = sizes.legend_row();
    let legend_font = font(sizes, 12.0).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (index, series)) in entries.iter().enumerate() {
        let centre_y = y + pad + k as i32 * row + row / 2;
        let colour = COLOURS[index % COLOURS.len()];
        draw_legend_sample(area, series, colour, sizes, (x + pad, centre_y))?;
        area.draw(&Text::new(
            series.name.clone(),
            (x + pad + sizes.legend_sample() + pad, centre_y),
            legend_font.clone(),
        ))
        .map_err(failure)?;
    }
    Ok(())
}

/// Draws the legend entries flowed in rows over a strip (panel-relative `strip` area).
fn draw_legend_strip<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    panel: &Panel,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let entries: Vec<(usize, &Series)> = panel
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| in_legend(s))
        .collect();
    let only: Vec<&Series> = entries.iter().map(|(_, s)| *s).collect();
    let margin = sizes.px(12.0) as i32;
    let (width, _) = strip.dim_in_pixel();
    let rows = strip_rows(strip, &only, sizes, width as i32 - 2 * margin);
    let pad = sizes.legend_pad();
    let row_height = sizes.legend_row();
    let legend_font = font(sizes, 12.0).pos(Pos::new(HPos::Left, VPos::Center));
    for (r, row) in rows.iter().enumerate() {
        let centre_y = pad + r as i32 * row_height + row_height / 2;
        for &(k, x) in row {
            let (index, series) = entries[k];
            let colour = COLOURS[index % COLOURS.len()];
            draw_legend_sample(strip, series, colour, sizes, (margin + x, centre_y))?;
            strip
                .draw(&Text::new(
                    series.name.clone(),
                    (margin + x + sizes.legend_sample() + pad, centre_y),
                    legend_font.clone(),
                ))
                .map_err(failure)?;
        }
    }
    Ok(())
}

/// Layout decided on a scratch canvas of the panel's size: the axis ranges and the legend's place.
fn plan_panel(
    panel: &Panel,
    sizes: Sizes,
    (w, h): (u32, u32),
) -> Result<(AxisRanges, LegendPlace), DrawFailure> {
    let mut scratch = String::new();
    let probe = SVGBackend::with_string(&mut scratch, (w.max(1), h.max(1))).into_drawing_area();
    let ranges = match panel.frame {
        PanelFrame::Axes => chart_ranges(panel),
        PanelFrame::Schematic => {
            let unit = build_chart(&probe, panel, sizes, ((0.0, 1.0), (0.0, 1.0)))?;
            let frame = plot_box(&unit, probe.get_base_pixel());
            equal_scale_ranges(panel, frame)
        }
    };
    let chart = build_chart(&probe, panel, sizes, ranges)?;
    let place = choose_legend_place(&probe, &chart, panel, sizes);
    Ok((ranges, place))
}

/// Ranges of a schematic: the data's box with a 4 % margin, widened along one axis so that one
/// unit is as long on x as on y.
fn equal_scale_ranges(panel: &Panel, frame: PixelBox) -> AxisRanges {
    let (x0, x1) = padded_range(panel.series.iter().flat_map(|s| s.x.iter().copied()), 0.04);
    let (y0, y1) = padded_range(panel.series.iter().flat_map(|s| s.y.iter().copied()), 0.04);
    let (pw, ph) = (
        f64::from((frame.x1 - frame.x0).max(1)),
        f64::from((frame.y1 - frame.y0).max(1)),
    );
    let per_pixel = ((x1 - x0) / pw).max((y1 - y0) / ph);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    (
        (cx - 0.5 * per_pixel * pw, cx + 0.5 * per_pixel * pw),
        (cy - 0.5 * per_pixel * ph, cy + 0.5 * per_pixel * ph),
    )
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let (ranges, place) = plan_panel(panel, sizes, area.dim_in_pixel())?;
    let (chart_area, strip) = match place {
        LegendPlace::Below { strip_height } => {
            let (_, h) = area.dim_in_pixel();
            let (upper, lower) = area.split_vertically(h as i32 - strip_height);
            (upper, Some(lower))
        }
        _ => (area.clone(), None),
    };
    let mut chart = build_chart(&chart_area, panel, sizes, ranges)?;
    let ((x0, x1), (y0, y1)) = ranges;
    if panel.frame == PanelFrame::Axes {
        chart
            .configure_mesh()
            .x_desc(panel.x_label.as_str())
            .y_desc(panel.y_label.as_str())
            .label_style((FONT_FAMILY, sizes.px(12.0)))
            .axis_desc_style((FONT_FAMILY, sizes.px(14.0)))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(205, 205, 205))
            .draw()
            .map_err(failure)?;
        if y0 < 0.0 && y1 > 0.0 {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(x0, 0.0), (x1, 0.0)],
                    BLACK.stroke_width(sizes.px(1.0) as u32),
                )))
                .map_err(failure)?;
        }
    }
    let mut order: Vec<usize> = (0..panel.series.len()).collect();
    order.sort_by_key(|&i| layer(&panel.series[i].style));
    for &index in &order {
        draw_series(
            &mut chart,
            &panel.series[index],
            COLOURS[index % COLOURS.len()],
            sizes,
        )?;
    }
    let labels = place_labels(&chart_area, &chart, panel, sizes);
    let label_font = font(sizes, 13.0).pos(Pos::new(HPos::Left, VPos::Top));
    for (index, at, b) in &labels.boxes {
        let series = &panel.series[*index];
        if series.style == SeriesStyle::VerticalLine {
            chart_area
                .draw(&Rectangle::new(
                    [(b.x0 - 2, b.y0 - 1), (b.x1 + 2, b.y1 + 1)],
                    WHITE.mix(0.85).filled(),
                ))
                .map_err(failure)?;
        }
        chart_area
            .draw(&Text::new(series.name.clone(), *at, label_font.clone()))
            .map_err(failure)?;
    }
    match (place, strip) {
        (LegendPlace::Inside(top_left), _) => draw_legend_box(&chart_area, panel, sizes, top_left)?,
        (LegendPlace::Below { .. }, Some(strip)) => draw_legend_strip(&strip, panel, sizes)?,
        _ => {}
    }
    Ok(())
}

/// Draws one series in its style (labels and legends are drawn by the panel).
fn draw_series<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    series: &Series,
    colour: RGBColor,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let points: Vec<(f64, f64)> = series.x.iter().copied().zip(series.y.iter().copied()).collect();
    let width = sizes.px(2.0) as u32;
    match &series.style {
        SeriesStyle::Line => {
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(width)))
                .map_err(failure)?;
        }
        SeriesStyle::Points => {
            let r = sizes.marker_radius(series);
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|&p| EmptyElement::at(p) + Circle::new((0, 0), r, colour.filled())),
                )
                .map_err(failure)?;
        }
        SeriesStyle::Highlighted => {
            let r = sizes.marker_radius(series);
            chart
                .draw_series(points.iter().map(|&p| {
                    let [outer, ring, inner] = highlight_ring(colour, sizes, r);
                    EmptyElement::at(p) + outer + ring + inner
                }))
                .map_err(failure)?;
        }
        SeriesStyle::Band { upper } => {
            // As vectors, one polygon (upper edge forwards, lower edge back), so the bins leave
            // no anti-aliased seams; in pixels, one convex trapezoid between each two bins
            // (unsmoothed, so they join without seams). The edges are stroked thinly so that a
            // band thinner than a pixel still shows.
            let fill = fill_colour(colour).filled();
            if sizes.raster {
                let pieces: Vec<Polygon<(f64, f64)>> = (1..series.x.len())
                    .map(|i| {
                        Polygon::new(
                            vec![
                                (series.x[i - 1], series.y[i - 1]),
                                (series.x[i - 1], upper[i - 1]),
                                (series.x[i], upper[i]),
                                (series.x[i], series.y[i]),
                            ],
                            fill,
                        )
                    })
                    .collect();
                chart.draw_series(pieces).map_err(failure)?;
            } else {
                let mut outline: Vec<(f64, f64)> =
                    series.x.iter().copied().zip(upper.iter().copied()).collect();
                outline.extend(points.iter().rev().copied());
                chart
                    .draw_series(std::iter::once(Polygon::new(outline, fill)))
                    .map_err(failure)?;
            }
            // One pixel wide: plotters draws wider polylines with mitred joins, which spike far
            // out of the panel at the sharp turns of a zigzag edge.
            let edge = colour.stroke_width(1);
            let upper_edge: Vec<(f64, f64)> = series.x.iter().copied().zip(upper.iter().copied()).collect();
            chart
                .draw_series(LineSeries::new(upper_edge, edge))
                .map_err(failure)?;
            chart
                .draw_series(LineSeries::new(points, edge))
                .map_err(failure)?;
        }
        SeriesStyle::Bars { width: bar } => {
            // The whole histogram as one step outline: adjacent bars share their edges exactly.
            let mut outline = vec![];
            for &(x, y) in &points {
                outline.push((x - 0.5 * bar, y));
                outline.push((x + 0.5 * bar, y));
            }
            let (Some(first), Some(last)) = (outline.first().copied(), outline.last().copied()) else {
                return Ok(());
            };
            let mut closed = vec![(first.0, 0.0)];
            closed.extend(outline.iter().copied());
            closed.push((last.0, 0.0));
            if sizes.raster {
                // In pixels, one unsmoothed rectangle per bar: neighbours share their edge.
                chart
                    .draw_series(points.iter().map(|&(x, y)| {
                        Rectangle::new(
                            [(x - 0.5 * bar, 0.0), (x + 0.5 * bar, y)],
                            fill_colour(colour).filled(),
                        )
                    }))
                    .map_err(failure)?;
            } else {
                chart
                    .draw_series(std::iter::once(Polygon::new(
                        closed.clone(),
                        fill_colour(colour).filled(),
                    )))
                    .map_err(failure)?;
            }
            chart
                .draw_series(std::iter::once(PathElement::new(
                    closed,
                    colour.stroke_width(sizes.px(1.2).max(1.0) as u32),
                )))
                .map_err(failure)?;
        }
        SeriesStyle::VerticalLine => {
            let (y0, y1) = (chart.y_range().start, chart.y_range().end);
            for &x in &series.x {
                chart
                    .draw_series(std::iter::once(DashedPathElement::new(
                        vec![(x, y0), (x, y1)],
                        sizes.px(7.0) as i32,
                        sizes.px(4.0) as i32,
                        colour.stroke_width(width),
                    )))
                    .map_err(failure)?;
            }
        }
        SeriesStyle::Sketch {
            stroke,
            colour: palette,
        } => {
            let colour = COLOURS[palette % COLOURS.len()];
            draw_sketch(chart, series, *stroke, colour, sizes)?;
        }
    }
    Ok(())
}

/// Draws one element of a schematic.
fn draw_sketch<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    series: &Series,
    stroke: SketchStroke,
    colour: RGBColor,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let points: Vec<(f64, f64)> = series.x.iter().copied().zip(series.y.iter().copied()).collect();
    let width = sizes.px(1.8).max(1.0) as u32;
    match stroke {
        SketchStroke::Solid => {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    points,
                    colour.stroke_width(width),
                )))
                .map_err(failure)?;
        }
        SketchStroke::Dashed => {
            chart
                .draw_series(std::iter::once(DashedPathElement::new(
                    points,
                    sizes.px(5.0) as i32,
                    sizes.px(4.0) as i32,
                    colour.stroke_width(sizes.px(1.2).max(1.0) as u32),
                )))
                .map_err(failure)?;
        }
        SketchStroke::Arrow => {
            let n = points.len();
            if n < 2 {
                return Ok(());
            }
            let tip = chart.backend_coord(&points[n - 1]);
            let tail = chart.backend_coord(&points[n - 2]);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    points,
                    colour.stroke_width(width),
                )))
                .map_err(failure)?;
            let (dx, dy) = (f64::from(tip.0 - tail.0), f64::from(tip.1 - tail.1));
            let length = dx.hypot(dy);
            if length > 0.0 {
                let (ux, uy) = (dx / length, dy / length);
                let (head, half) = (sizes.px(11.0), sizes.px(4.5));
                let corner = |side: f64| {
                    (
                        (f64::from(tip.0) - head * ux - side * half * uy).round() as i32,
                        (f64::from(tip.1) - head * uy + side * half * ux).round() as i32,
                    )
                };
                chart
                    .plotting_area()
                    .strip_coord_spec()
                    .use_screen_coord()
                    .draw(&Polygon::new(
                        vec![tip, corner(1.0), corner(-1.0)],
                        colour.filled(),
                    ))
                    .map_err(failure)?;
            }
        }
        SketchStroke::Text | SketchStroke::KeyText => {
            let Some(&at) = points.first() else {
                return Ok(());
            };
            let anchor = if stroke == SketchStroke::Text {
                HPos::Center
            } else {
                HPos::Left
            };
            let text_font = font(sizes, 14.0)
                .pos(Pos::new(anchor, VPos::Center))
                .color(&colour);
            chart
                .draw_series(std::iter::once(Text::new(series.name.clone(), at, text_font)))
                .map_err(failure)?;
        }
    }
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    figure: &Figure,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(failure)?;
    let areas = root.split_evenly(grid(figure));
    for (area, panel) in areas.iter().zip(&figure.panels) {
        draw_panel(area, panel, sizes)?;
    }
    root.present().map_err(failure)
}

/// The figure as an SVG document (panels laid out in `figure.columns` columns).
pub fn render_svg(label: &str, figure: &Figure) -> Result<String, PlotError> {
    validate_figure(label, figure)?;
    register_font(label)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, svg_size_px(figure)).into_drawing_area();
        draw_figure(
            root,
            figure,
            Sizes {
                scale: 1.0,
                raster: false,
            },
        )
        .map_err(|source| PlotError::Draw {
            label: label.to_string(),
            source,
        })?;
    }
    Ok(svg)
}

/// Writes the figure as a PNG of [`PNG_SCALE`] times the SVG's pixel size to `path`.
pub fn render_png(label: &str, figure: &Figure, path: &Path) -> Result<(), PlotError> {
    validate_figure(label, figure)?;
    register_font(label)?;
    let (w, h) = svg_size_px(figure);
    let root = BitMapBackend::new(path, (w * PNG_SCALE, h * PNG_SCALE)).into_drawing_area();
    draw_figure(
        root,
        figure,
        Sizes {
            scale: f64::from(PNG_SCALE),
            raster: true,
        },
    )
    .map_err(|source| PlotError::Draw {
        label: label.to_string(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine_figure() -> Figure {
        let x: Vec<f64> = (0..200).map(|k| k as f64 * 0.05).collect();
        let y = x.iter().map(|v| v.sin()).collect();
        Figure {
            panels: vec![Panel {
                title: "sine".into(),
                x_label: "t (y)".into(),
                y_label: "amplitude (km)".into(),
                series: vec![
                    Series::line("sin t", x, y),
                    Series::points("root", vec![std::f64::consts::PI], vec![0.0]),
                ],
                frame: PanelFrame::Axes,
            }],
            columns: 1,
        }
    }

    #[test]
    fn svg_has_the_announced_size_axis_labels_and_is_deterministic() {
        let figure = sine_figure();
        let svg = render_svg("fig:test", &figure).unwrap();
        assert!(
            svg.contains(r#"width="560""#) && svg.contains(r#"height="420""#),
            "{}",
            &svg[..200]
        );
        for text in ["t (y)", "amplitude (km)", "sine", "root"] {
            assert!(svg.contains(text), "missing `{text}`");
        }
        assert_eq!(svg, render_svg("fig:test", &figure).unwrap());
    }

    #[test]
    fn mismatched_or_non_finite_data_is_rejected_with_the_label() {
        let mut figure = sine_figure();
        figure.panels[0].series[0].y.pop();
        let err = render_svg("fig:bad", &figure).unwrap_err();
        assert!(
            err.to_string().contains("fig:bad") && err.to_string().contains("sin t"),
            "{err}"
        );
        let mut figure = sine_figure();
        figure.panels[0].series[0].y[3] = f64::NAN;
        assert!(matches!(
            render_svg("fig:nan", &figure),
            Err(PlotError::InvalidData { .. })
        ));
    }

    fn panel_of(series: Vec<Series>) -> Panel {
        Panel {
            title: "legend test".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series,
            frame: PanelFrame::Axes,
        }
    }

    #[test]
    fn the_legend_goes_where_the_data_are_not_or_below_the_chart() {
        register_font("fig:legend").unwrap();
        let sizes = Sizes {
            scale: 1.0,
            raster: false,
        };
        let x: Vec<f64> = (0..=100).map(|k| k as f64 / 100.0).collect();
        // A rising line fills the upper right and the lower left: the legend goes upper left.
        let rising = panel_of(vec![Series::line("rising", x.clone(), x.clone())]);
        let (_, place) = plan_panel(&rising, sizes, (PANEL_WIDTH_PX, PANEL_HEIGHT_PX)).unwrap();
        let LegendPlace::Inside((left, top)) = place else {
            panic!("{place:?}");
        };
        assert!(
            left < PANEL_WIDTH_PX as i32 / 2 && top < PANEL_HEIGHT_PX as i32 / 2,
            "{place:?}"
        );
        // A band over the whole panel leaves no free place: the legend goes below the chart.
        let full = panel_of(vec![Series::band(
            "band",
            x.clone(),
            vec![0.0; 101],
            vec![1.0; 101],
        )]);
        let (_, place) = plan_panel(&full, sizes, (PANEL_WIDTH_PX, PANEL_HEIGHT_PX)).unwrap();
        assert!(
            matches!(place, LegendPlace::Below { strip_height } if strip_height > 0),
            "{place:?}"
        );
    }

    #[test]
    fn vertical_lines_and_highlighted_markers_stay_off_the_frame() {
        let mut marker = Series::points("observed", vec![1.0], vec![0.5]);
        marker.style = SeriesStyle::Highlighted;
        let line = Series {
            name: "resonance".into(),
            x: vec![1.0],
            y: vec![1.0],
            style: SeriesStyle::VerticalLine,
        };
        let x: Vec<f64> = (0..=10).map(|k| k as f64 / 10.0).collect();
        let panel = panel_of(vec![Series::line("curve", x.clone(), x), marker, line]);
        let ((x0, x1), (_, y1)) = chart_ranges(&panel);
        assert_eq!(x0, 0.0);
        assert!((x1 - (1.0 + EDGE_CLEARANCE)).abs() < 1e-12, "{x1}");
        assert!(y1 > 1.06, "room above the data for the line's label: {y1}");
    }

    #[test]
    fn a_band_needs_an_upper_edge_per_abscissa() {
        let mut figure = sine_figure();
        figure.panels[0].series[0] = Series::band("band", vec![0.0, 1.0], vec![0.0, 0.0], vec![1.0]);
        let err = render_svg("fig:band", &figure).unwrap_err();
        assert!(err.to_string().contains("upper band edges"), "{err}");
    }

    #[test]
    fn padded_range_handles_constant_data() {
        assert_eq!(padded_range([2.0, 2.0].into_iter(), 0.05), (1.9, 2.1));
        assert_eq!(padded_range([0.0].into_iter(), 0.05), (-1.0, 1.0));
        let (lo, hi) = padded_range([0.0, 10.0].into_iter(), 0.1);
        assert!((lo + 1.0).abs() < 1e-12 && (hi - 11.0).abs() < 1e-12);
    }
}
