//! Rendering of figure data ([`Figure`], built by the paper sections) with plotters, as SVG (for
//! the self-contained HTML page) and as PNG at print resolution (for the LaTeX article). This
//! module draws what it is given; it computes nothing of the paper.
//!
//! Text is laid out with the DejaVu Sans font shipped in `assets/` (registered with plotters'
//! `ab_glyph` backend), so the output does not depend on the fonts installed on the machine and
//! is byte-identical from one run to the next.

use crate::paper::artifact::{Figure, Panel, Series};
use plotters::coord::Shift;
use plotters::prelude::*;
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

/// Checks that a figure can be drawn: at least one panel, matching x/y lengths, finite data.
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
            if s.x.iter().chain(&s.y).any(|v| !v.is_finite()) {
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

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    scale: f64,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let s = |v: f64| v * scale;
    let (x0, x1) = padded_range(panel.series.iter().flat_map(|se| se.x.iter().copied()), 0.0);
    let (y0, y1) = padded_range(panel.series.iter().flat_map(|se| se.y.iter().copied()), 0.06);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT_FAMILY, s(17.0)))
        .margin(s(12.0) as i32)
        .x_label_area_size(s(42.0) as i32)
        .y_label_area_size(s(62.0) as i32)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(failure)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style((FONT_FAMILY, s(12.0)))
        .axis_desc_style((FONT_FAMILY, s(14.0)))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()
        .map_err(failure)?;
    if y0 < 0.0 && y1 > 0.0 {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x0, 0.0), (x1, 0.0)],
                BLACK.stroke_width(s(1.0) as u32),
            )))
            .map_err(failure)?;
    }
    for (index, series) in panel.series.iter().enumerate() {
        draw_series(
            &mut chart,
            series,
            COLOURS[index % COLOURS.len()],
            scale,
            (x0, x1),
        )?;
    }
    let has_legend = panel
        .series
        .iter()
        .any(|series| !(series.points && series.x.len() == 1));
    if !has_legend {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .label_font((FONT_FAMILY, s(12.0)))
        .background_style(WHITE.mix(0.7))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(failure)?;
    Ok(())
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws one series. A points series of a single point is a marked location (an equilibrium,
/// say): its name is written beside it instead of in the legend, on the side facing the centre
/// of the panel so that it stays inside the plot.
fn draw_series<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    series: &Series,
    colour: RGBColor,
    scale: f64,
    (x_min, x_max): (f64, f64),
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let s = |v: f64| v * scale;
    let points = series.x.iter().copied().zip(series.y.iter().copied());
    if series.points {
        // Dense point series (min-max envelopes of long runs) get small markers, so that the
        // band they outline stays readable; isolated points stay large.
        let radius = if series.x.len() > 200 {
            s(1.2).max(1.0)
        } else {
            s(4.5)
        } as i32;
        let font = (FONT_FAMILY, s(13.0)).into_font();
        let annotate = series.x.len() == 1;
        let name = series.name.clone();
        let drawn = chart
            .draw_series(points.map(|(x, y)| {
                let text = if annotate { name.clone() } else { String::new() };
                let right_part = (x - x_min) > 0.8 * (x_max - x_min);
                let dx = if right_part {
                    -s(8.0 * name.chars().count() as f64)
                } else {
                    s(6.0)
                };
                EmptyElement::at((x, y))
                    + Circle::new((0, 0), radius, colour.filled())
                    + Text::new(text, (dx as i32, -s(18.0) as i32), font.clone())
            }))
            .map_err(failure)?;
        if !annotate {
            drawn
                .label(series.name.as_str())
                .legend(move |(x, y)| Circle::new((x + radius, y), radius, colour.filled()));
        }
    } else {
        let width = s(2.0) as u32;
        let legend_length = s(22.0) as i32;
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(width)))
            .map_err(failure)?
            .label(series.name.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + legend_length, y)], colour.stroke_width(width))
            });
    }
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    figure: &Figure,
    scale: f64,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(failure)?;
    let areas = root.split_evenly(grid(figure));
    for (area, panel) in areas.iter().zip(&figure.panels) {
        draw_panel(area, panel, scale)?;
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
        draw_figure(root, figure, 1.0).map_err(|source| PlotError::Draw {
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
    draw_figure(root, figure, PNG_SCALE as f64).map_err(|source| PlotError::Draw {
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
                    Series {
                        name: "sin t".into(),
                        x,
                        y,
                        points: false,
                    },
                    Series {
                        name: "root".into(),
                        x: vec![std::f64::consts::PI],
                        y: vec![0.0],
                        points: true,
                    },
                ],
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

    #[test]
    fn padded_range_handles_constant_data() {
        assert_eq!(padded_range([2.0, 2.0].into_iter(), 0.05), (1.9, 2.1));
        assert_eq!(padded_range([0.0].into_iter(), 0.05), (-1.0, 1.0));
        let (lo, hi) = padded_range([0.0, 10.0].into_iter(), 0.1);
        assert!((lo + 1.0).abs() < 1e-12 && (hi - 11.0).abs() < 1e-12);
    }
}
