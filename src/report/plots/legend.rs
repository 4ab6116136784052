//! Placement of a panel's labels and legend, measured on the drawing: the labels of isolated
//! points and vertical lines, the boxes the data occupy, and the first free place for the
//! legend (or a strip below the chart), then the drawing of the legend itself.

use super::*;

/// Where the labels of the isolated points and of the vertical lines go (panel-relative boxes
/// of their text, with the text's top-left corner).
#[derive(Debug, Clone, Default)]
pub(super) struct PlacedLabels {
    /// (series index, top-left of the text, its box).
    pub(super) boxes: Vec<(usize, (i32, i32), PixelBox)>,
}

pub(super) fn text_size<DB: DrawingBackend>(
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
pub(super) fn place_labels<DB: DrawingBackend>(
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
pub(super) fn occupied_boxes<DB: DrawingBackend>(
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
pub(super) enum LegendPlace {
    None,
    Inside((i32, i32)),
    Below { strip_height: i32 },
}

/// Size of the legend box (entries in one column).
pub(super) fn legend_box_size<DB: DrawingBackend>(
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
pub(super) fn strip_rows<DB: DrawingBackend>(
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
pub(super) fn choose_legend_place<DB: DrawingBackend>(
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
pub(super) fn draw_legend_sample<DB: DrawingBackend>(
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
pub(super) fn fill_colour(colour: RGBColor) -> RGBColor {
    let mix = |c: u8| (0.55 * f64::from(c) + 0.45 * 255.0).round() as u8;
    RGBColor(mix(colour.0), mix(colour.1), mix(colour.2))
}

pub(super) fn draw_marker<DB: DrawingBackend>(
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
pub(super) fn highlight_ring(colour: RGBColor, sizes: Sizes, radius: i32) -> [Circle<(i32, i32), i32>; 3] {
    let ring = sizes.px(3.0).max(2.0) as i32;
    let thin = sizes.px(1.0).max(1.0) as u32;
    [
        Circle::new((0, 0), radius, BLACK.stroke_width(thin)),
        Circle::new((0, 0), radius - ring / 2, colour.stroke_width(ring as u32)),
        Circle::new((0, 0), radius - ring, BLACK.stroke_width(thin)),
    ]
}

/// The panel's series that have a legend entry, each with its index in the panel (which picks
/// its colour).
fn legend_entries(panel: &Panel) -> Vec<(usize, &Series)> {
    panel
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| in_legend(s))
        .collect()
}

/// Draws the legend entries in a box at panel-relative `top_left`, one per row.
pub(super) fn draw_legend_box<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    sizes: Sizes,
    top_left: (i32, i32),
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let entries = legend_entries(panel);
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
pub(super) fn draw_legend_strip<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    panel: &Panel,
    sizes: Sizes,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let entries = legend_entries(panel);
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
