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

mod legend;
use legend::*;
mod series;
use series::draw_series;

/// Width of one panel in SVG pixels.
pub const PANEL_WIDTH_PX: u32 = 560;
/// Height of one panel in SVG pixels.
pub const PANEL_HEIGHT_PX: u32 = 420;
/// PNG pixels per SVG pixel (560 px panels become 1680 px, about 300 dpi over 14 cm).
pub const PNG_SCALE: u32 = 3;

/// The font used for every label (DejaVu Sans; licence in `assets/DejaVuSans.LICENSE`).
static FONT_BYTES: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");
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

/// The panel with every equation label of its texts (title, axes, legend) printed as the rest
/// of the report prints it, "Eq. (38) equ:libfor" (`super::equations`).
fn with_equation_numbers(panel: &Panel) -> Panel {
    let text = super::equations::references_text;
    Panel {
        title: text(&panel.title),
        x_label: text(&panel.x_label),
        y_label: text(&panel.y_label),
        series: panel
            .series
            .iter()
            .map(|s| Series {
                name: text(&s.name),
                ..s.clone()
            })
            .collect(),
        frame: panel.frame,
    }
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
        draw_panel(area, &with_equation_numbers(panel), sizes)?;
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
