//! Drawing of one series of a panel in its style (lines, markers, bands, histograms, vertical
//! lines, the strokes of a schematic); the panel draws the labels and the legend. Nothing of
//! the paper is computed here.

use super::*;

/// Draws one series in its style (labels and legends are drawn by the panel).
pub(super) fn draw_series<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    series: &Series,
    colour: RGBColor,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let points = points_of(series);
    match &series.style {
        SeriesStyle::Line => {
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(sizes.px(2.0) as u32)))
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
        SeriesStyle::Band { upper } => draw_band(chart, series, points, upper, colour, sizes)?,
        SeriesStyle::Bars { width: bar } => draw_bars(chart, &points, *bar, colour, sizes)?,
        SeriesStyle::VerticalLine => draw_vertical_lines(chart, &series.x, colour, sizes)?,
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

/// The (x, y) points of a series.
fn points_of(series: &Series) -> Vec<(f64, f64)> {
    series.x.iter().copied().zip(series.y.iter().copied()).collect()
}

/// A band between `points` (the lower edge, `series.y`) and `upper`, with both edges stroked thinly so that
/// a band thinner than a pixel still shows.
fn draw_band<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    series: &Series,
    points: Vec<(f64, f64)>,
    upper: &[f64],
    colour: RGBColor,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let upper_edge: Vec<(f64, f64)> = series.x.iter().copied().zip(upper.iter().copied()).collect();
    // As vectors, one polygon (upper edge forwards, lower edge back), so the bins leave no
    // anti-aliased seams; in pixels, one convex trapezoid between each two bins (unsmoothed, so
    // they join without seams).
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
        let mut outline = upper_edge.clone();
        outline.extend(points.iter().rev().copied());
        chart
            .draw_series(std::iter::once(Polygon::new(outline, fill)))
            .map_err(failure)?;
    }
    // One pixel wide: plotters draws wider polylines with mitred joins, which spike far out of
    // the panel at the sharp turns of a zigzag edge.
    let edge = colour.stroke_width(1);
    chart
        .draw_series(LineSeries::new(upper_edge, edge))
        .map_err(failure)?;
    chart
        .draw_series(LineSeries::new(points, edge))
        .map_err(failure)?;
    Ok(())
}

/// A histogram of bins of width `bar` centred on the points' x, heights their y: filled, and
/// outlined as one step line (adjacent bars share their edges exactly).
fn draw_bars<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    points: &[(f64, f64)],
    bar: f64,
    colour: RGBColor,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let mut outline = vec![];
    for &(x, y) in points {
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
    Ok(())
}

/// A dashed vertical line across the panel at each of `xs`.
fn draw_vertical_lines<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    xs: &[f64],
    colour: RGBColor,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let (y0, y1) = (chart.y_range().start, chart.y_range().end);
    for &x in xs {
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                vec![(x, y0), (x, y1)],
                sizes.px(7.0) as i32,
                sizes.px(4.0) as i32,
                colour.stroke_width(sizes.px(2.0) as u32),
            )))
            .map_err(failure)?;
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
    let points = points_of(series);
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
        SketchStroke::Arrow => draw_arrow(chart, points, colour, width, sizes)?,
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

/// A polyline through `points` of stroke `width`, with an arrowhead at its last point (none
/// for fewer than two points).
fn draw_arrow<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    points: Vec<(f64, f64)>,
    colour: RGBColor,
    width: u32,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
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
    draw_arrowhead(chart, tip, tail, colour, sizes)
}

/// A filled arrowhead at the pixel `tip`, pointing away from the pixel `tail` (none when they
/// coincide).
fn draw_arrowhead<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    tip: (i32, i32),
    tail: (i32, i32),
    colour: RGBColor,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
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
    Ok(())
}
