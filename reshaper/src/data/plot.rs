//! Drawing samples with plotters: objects with labels, the original, the reshape, the command,
//! and under the map a side view (height along the path) and the speed profile of both.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::DataError;
use super::dataset::SplitData;
use super::split::Split;
use crate::frame::METRES_PER_MODEL_UNIT;

/// Pixels of one panel's side.
const PANEL: u32 = 360;
/// Pixels above each panel's map for the command text.
const CAPTION: u32 = 44;
/// Characters per caption line before wrapping.
const CAPTION_WIDTH: usize = 44;
/// Pixels of each strip under the map (height, then speed).
const STRIP: u32 = 64;

const ORIGINAL: RGBColor = RGBColor(40, 90, 200);
const RESHAPED: RGBColor = RGBColor(215, 60, 40);
const OBJECT: RGBColor = RGBColor(150, 150, 150);
const TARGET: RGBColor = RGBColor(240, 170, 40);

/// Draws sample `index` of `data` (the `split` split) into the PNG file `path`.
pub fn draw_sample(data: &SplitData, split: Split, index: usize, path: impl AsRef<Path>) -> Result<(), DataError> {
    draw_contact_sheet(data, split, &[index], 1, path)
}

/// Draws the samples `indices` of `data` as a grid of `columns` columns into the PNG `path`.
pub fn draw_contact_sheet(
    data: &SplitData,
    split: Split,
    indices: &[usize],
    columns: usize,
    path: impl AsRef<Path>,
) -> Result<(), DataError> {
    let path = path.as_ref();
    if let Some(&index) = indices.iter().find(|&&i| i >= data.len()) {
        return Err(DataError::NoSuchSample { split, index, len: data.len() });
    }
    let columns = columns.clamp(1, indices.len().max(1));
    let rows = indices.len().div_ceil(columns).max(1);
    let plot_error =
        |e: &dyn std::fmt::Display| DataError::Plot { path: path.display().to_string(), reason: e.to_string() };
    let size = (PANEL * columns as u32, (PANEL + CAPTION + 2 * STRIP) * rows as u32);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(&e))?;
    let panels = root.split_evenly((rows, columns));
    for (panel, &index) in panels.iter().zip(indices) {
        draw_panel(panel, data, index).map_err(|e| plot_error(&e))?;
    }
    root.present().map_err(|e| plot_error(&e))?;
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    data: &SplitData,
    index: usize,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let record = &data.records[index];
    let (top, rest) = area.split_vertically(CAPTION);
    let (map, strips) = rest.split_vertically(PANEL);
    let (heights, speeds) = strips.split_vertically(STRIP);
    draw_profile(&heights, data, index, "height, cm", |m| m[0] * METRES_PER_MODEL_UNIT * 100.0)?;
    draw_profile(&speeds, data, index, "speed ×", |m| m[1])?;
    let caption = wrap(&format!("\"{}\"", record.text), CAPTION_WIDTH);
    for (line, text) in caption.iter().take(2).enumerate() {
        top.draw_text(text, &("sans-serif", 15).into_font().color(&BLACK), (8, 4 + 17 * line as i32))?;
    }
    // A square view around the sample's own table (tables differ in size in the metric frame).
    let table = data.sample_bounds(index);
    let centre = [(table.min[0] + table.max[0]) / 2.0, (table.min[1] + table.max[1]) / 2.0];
    let [hx, hy] = table.half_extents();
    let half = hx.max(hy) * 1.02;
    let mut chart = ChartBuilder::on(&map)
        .margin(8)
        .build_cartesian_2d(centre[0] - half..centre[0] + half, centre[1] - half..centre[1] + half)?;
    chart.draw_series(std::iter::once(Rectangle::new(
        [(table.min[0], table.min[1]), (table.max[0], table.max[1])],
        BLACK.stroke_width(1),
    )))?;
    for (slot, [x, y, radius]) in data.sample_objects(index).into_iter().enumerate() {
        let colour = if record.target == Some(slot) { TARGET } else { OBJECT };
        let outline: Vec<(f64, f64)> = (0..48)
            .map(|k| {
                let angle = std::f64::consts::TAU * k as f64 / 48.0;
                (x + radius * angle.cos(), y + radius * angle.sin())
            })
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(outline, colour.mix(0.55).filled())))?;
        let label = record.labels.get(slot).map_or("?", String::as_str);
        let style = ("sans-serif", 12).into_font().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Center));
        chart.draw_series(std::iter::once(Text::new(label.to_string(), (x, y), style)))?;
    }
    for (path, colour) in [(data.original_path(index), ORIGINAL), (data.reshaped_path(index), RESHAPED)] {
        let points: Vec<(f64, f64)> = path.iter().map(|p| (p[0], p[1])).collect();
        chart.draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))?;
        chart.draw_series(points.into_iter().map(|p| Circle::new(p, 2, colour.filled())))?;
    }
    let ends = data.original_path(index);
    if let (Some(start), Some(goal)) = (ends.first(), ends.last()) {
        chart.draw_series(std::iter::once(Circle::new((start[0], start[1]), 5, BLACK.filled())))?;
        chart.draw_series(std::iter::once(TriangleMarker::new((goal[0], goal[1]), 7, BLACK.filled())))?;
    }
    let legend = format!(
        "{} / {} · scene {} · {:.2} × {:.2} units",
        record.class,
        record.intensity.name(),
        record.scene,
        2.0 * hx,
        2.0 * hy
    );
    map.draw_text(
        &legend,
        &("sans-serif", 12).into_font().color(&RGBColor(90, 90, 90)),
        (12, map.dim_in_pixel().1 as i32 - 24),
    )?;
    Ok(())
}

/// One strip under the map: a channel of sample `index` (`value` of each waypoint's height and
/// speed) along the path, original and reshaped, over the fraction of the path's waypoints.
fn draw_profile<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    data: &SplitData,
    index: usize,
    name: &str,
    value: impl Fn(&[f64; 2]) -> f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let series = [(data.original_motion(index), ORIGINAL), (data.reshaped_motion(index), RESHAPED)];
    let values = series.iter().flat_map(|(motion, _)| motion.iter().map(&value));
    let (low, high) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    let pad = ((high - low) * 0.15).max(if name.starts_with("speed") { 0.1 } else { 1.0 });
    let mut chart = ChartBuilder::on(area)
        .margin_left(8)
        .margin_right(8)
        .margin_top(4)
        .y_label_area_size(30)
        .build_cartesian_2d(0.0..1.0, (low - pad)..(high + pad))?;
    chart.configure_mesh().disable_x_mesh().disable_x_axis().y_labels(3).label_style(("sans-serif", 10)).draw()?;
    for (motion, colour) in series {
        let last = motion.len().saturating_sub(1).max(1) as f64;
        let points = motion.iter().enumerate().map(|(i, m)| (i as f64 / last, value(m)));
        chart.draw_series(LineSeries::new(points, colour.stroke_width(2)))?;
    }
    area.draw_text(name, &("sans-serif", 11).into_font().color(&RGBColor(90, 90, 90)), (42, 4))?;
    Ok(())
}

/// Splits `text` into lines of at most `width` characters at spaces.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        match lines.last_mut() {
            Some(line) if line.chars().count() + 1 + word.chars().count() <= width => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_captions_wrap_at_word_boundaries() {
        let lines = wrap("keep a much bigger distance from the great white shark", 20);
        assert_eq!(lines, vec!["keep a much bigger", "distance from the", "great white shark"]);
    }
}
