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
    let mut pen = Pen { chart, colour, sizes };
    let points: Vec<(f64, f64)> = series.x.iter().copied().zip(series.y.iter().copied()).collect();
    match &series.style {
        SeriesStyle::Line => pen.line(points),
        SeriesStyle::Points => pen.markers(&points, sizes.marker_radius(series)),
        SeriesStyle::Highlighted => pen.highlighted_markers(&points, sizes.marker_radius(series)),
        SeriesStyle::Band { upper } => pen.band(&series.x, points, upper),
        SeriesStyle::Bars { width } => pen.bars(&points, *width),
        SeriesStyle::VerticalLine => pen.vertical_lines(&series.x),
        SeriesStyle::Sketch {
            stroke,
            colour: palette,
        } => {
            pen.colour = COLOURS[palette % COLOURS.len()];
            pen.sketch(&series.name, points, *stroke)
        }
    }
}

/// What a series is drawn with: the panel's chart, the series' colour and the panel's sizes.
struct Pen<'c, 'a, DB: DrawingBackend> {
    chart: &'c mut Chart<'a, DB>,
    colour: RGBColor,
    sizes: Sizes,
}

impl<DB: DrawingBackend> Pen<'_, '_, DB>
where
    DB::ErrorType: 'static,
{
    /// A polyline through the points.
    fn line(&mut self, points: Vec<(f64, f64)>) -> Result<(), DrawFailure> {
        let width = self.sizes.px(2.0) as u32;
        self.chart
            .draw_series(LineSeries::new(points, self.colour.stroke_width(width)))
            .map_err(failure)?;
        Ok(())
    }

    /// A filled disc of radius `r` at each point.
    fn markers(&mut self, points: &[(f64, f64)], r: i32) -> Result<(), DrawFailure> {
        let colour = self.colour;
        self.chart
            .draw_series(
                points
                    .iter()
                    .map(|&p| EmptyElement::at(p) + Circle::new((0, 0), r, colour.filled())),
            )
            .map_err(failure)?;
        Ok(())
    }

    /// An outlined marker of radius `r` at each point.
    fn highlighted_markers(&mut self, points: &[(f64, f64)], r: i32) -> Result<(), DrawFailure> {
        let (colour, sizes) = (self.colour, self.sizes);
        self.chart
            .draw_series(points.iter().map(|&p| {
                let [outer, ring, inner] = highlight_ring(colour, sizes, r);
                EmptyElement::at(p) + outer + ring + inner
            }))
            .map_err(failure)?;
        Ok(())
    }

    /// A band between `lower` (the points) and `upper` at the abscissae `x`, with both edges
    /// stroked thinly so that a band thinner than a pixel still shows.
    fn band(&mut self, x: &[f64], lower: Vec<(f64, f64)>, upper: &[f64]) -> Result<(), DrawFailure> {
        let upper_edge: Vec<(f64, f64)> = x.iter().copied().zip(upper.iter().copied()).collect();
        // As vectors, one polygon (upper edge forwards, lower edge back), so the bins leave no
        // anti-aliased seams; in pixels, one convex trapezoid between each two bins
        // (unsmoothed, so they join without seams).
        let fill = fill_colour(self.colour).filled();
        if self.sizes.raster {
            let pieces: Vec<Polygon<(f64, f64)>> = (1..x.len())
                .map(|i| {
                    Polygon::new(
                        vec![lower[i - 1], upper_edge[i - 1], upper_edge[i], lower[i]],
                        fill,
                    )
                })
                .collect();
            self.chart.draw_series(pieces).map_err(failure)?;
        } else {
            let mut outline = upper_edge.clone();
            outline.extend(lower.iter().rev().copied());
            self.chart
                .draw_series(std::iter::once(Polygon::new(outline, fill)))
                .map_err(failure)?;
        }
        // One pixel wide: plotters draws wider polylines with mitred joins, which spike far out
        // of the panel at the sharp turns of a zigzag edge.
        let edge = self.colour.stroke_width(1);
        self.chart
            .draw_series(LineSeries::new(upper_edge, edge))
            .map_err(failure)?;
        self.chart
            .draw_series(LineSeries::new(lower, edge))
            .map_err(failure)?;
        Ok(())
    }

    /// A histogram of bins of width `bar` centred on the points' x, heights their y: filled,
    /// and outlined as one step line (adjacent bars share their edges exactly).
    fn bars(&mut self, points: &[(f64, f64)], bar: f64) -> Result<(), DrawFailure> {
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
        let fill = fill_colour(self.colour).filled();
        if self.sizes.raster {
            // In pixels, one unsmoothed rectangle per bar: neighbours share their edge.
            self.chart
                .draw_series(
                    points
                        .iter()
                        .map(|&(x, y)| Rectangle::new([(x - 0.5 * bar, 0.0), (x + 0.5 * bar, y)], fill)),
                )
                .map_err(failure)?;
        } else {
            self.chart
                .draw_series(std::iter::once(Polygon::new(closed.clone(), fill)))
                .map_err(failure)?;
        }
        let width = self.sizes.px(1.2).max(1.0) as u32;
        self.chart
            .draw_series(std::iter::once(PathElement::new(
                closed,
                self.colour.stroke_width(width),
            )))
            .map_err(failure)?;
        Ok(())
    }

    /// A dashed vertical line across the panel at each of `xs`.
    fn vertical_lines(&mut self, xs: &[f64]) -> Result<(), DrawFailure> {
        let (y0, y1) = (self.chart.y_range().start, self.chart.y_range().end);
        let sizes = self.sizes;
        for &x in xs {
            self.chart
                .draw_series(std::iter::once(DashedPathElement::new(
                    vec![(x, y0), (x, y1)],
                    sizes.px(7.0) as i32,
                    sizes.px(4.0) as i32,
                    self.colour.stroke_width(sizes.px(2.0) as u32),
                )))
                .map_err(failure)?;
        }
        Ok(())
    }

    /// One element of a schematic: a stroke through the points, or `name` written at the first.
    fn sketch(
        &mut self,
        name: &str,
        points: Vec<(f64, f64)>,
        stroke: SketchStroke,
    ) -> Result<(), DrawFailure> {
        let sizes = self.sizes;
        let width = sizes.px(1.8).max(1.0) as u32;
        match stroke {
            SketchStroke::Solid => {
                self.chart
                    .draw_series(std::iter::once(PathElement::new(
                        points,
                        self.colour.stroke_width(width),
                    )))
                    .map_err(failure)?;
                Ok(())
            }
            SketchStroke::Dashed => {
                self.chart
                    .draw_series(std::iter::once(DashedPathElement::new(
                        points,
                        sizes.px(5.0) as i32,
                        sizes.px(4.0) as i32,
                        self.colour.stroke_width(sizes.px(1.2).max(1.0) as u32),
                    )))
                    .map_err(failure)?;
                Ok(())
            }
            SketchStroke::Arrow => self.arrow(points, width),
            SketchStroke::Text => self.text(name, points.first(), HPos::Center),
            SketchStroke::KeyText => self.text(name, points.first(), HPos::Left),
        }
    }

    /// `name` written at `at` (nothing without a point), anchored there on the side `anchor`.
    fn text(&mut self, name: &str, at: Option<&(f64, f64)>, anchor: HPos) -> Result<(), DrawFailure> {
        let Some(&at) = at else {
            return Ok(());
        };
        let text_font = font(self.sizes, 14.0)
            .pos(Pos::new(anchor, VPos::Center))
            .color(&self.colour);
        self.chart
            .draw_series(std::iter::once(Text::new(name.to_string(), at, text_font)))
            .map_err(failure)?;
        Ok(())
    }

    /// A polyline through `points` of stroke `width`, with an arrowhead at its last point (none
    /// for fewer than two points).
    fn arrow(&mut self, points: Vec<(f64, f64)>, width: u32) -> Result<(), DrawFailure> {
        let n = points.len();
        if n < 2 {
            return Ok(());
        }
        let tip = self.chart.backend_coord(&points[n - 1]);
        let tail = self.chart.backend_coord(&points[n - 2]);
        self.chart
            .draw_series(std::iter::once(PathElement::new(
                points,
                self.colour.stroke_width(width),
            )))
            .map_err(failure)?;
        self.arrowhead(tip, tail)
    }

    /// A filled arrowhead at the pixel `tip`, pointing away from the pixel `tail` (none when
    /// they coincide).
    fn arrowhead(&mut self, tip: (i32, i32), tail: (i32, i32)) -> Result<(), DrawFailure> {
        let (dx, dy) = (f64::from(tip.0 - tail.0), f64::from(tip.1 - tail.1));
        let length = dx.hypot(dy);
        if length == 0.0 {
            return Ok(());
        }
        let (ux, uy) = (dx / length, dy / length);
        let (head, half) = (self.sizes.px(11.0), self.sizes.px(4.5));
        let corner = |side: f64| {
            (
                (f64::from(tip.0) - head * ux - side * half * uy).round() as i32,
                (f64::from(tip.1) - head * uy + side * half * ux).round() as i32,
            )
        };
        self.chart
            .plotting_area()
            .strip_coord_spec()
            .use_screen_coord()
            .draw(&Polygon::new(
                vec![tip, corner(1.0), corner(-1.0)],
                self.colour.filled(),
            ))
            .map_err(failure)?;
        Ok(())
    }
}
