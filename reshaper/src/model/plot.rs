//! The loss-curve plot of a training run.

use std::path::Path;

use plotters::prelude::*;

use super::ModelError;
use super::history::HistoryPoint;

/// A plotted quantity: its legend, colour and value at a validation.
type Series = (&'static str, RGBColor, fn(&HistoryPoint) -> f64);

/// Draws training loss, validation loss and validation generation MSE against the step, on a
/// log scale, into the PNG `path`.
pub fn draw_loss_curve(history: &[HistoryPoint], path: &Path) -> Result<(), ModelError> {
    let plot_error = |e: &dyn std::fmt::Display| ModelError::Plot { path: path.to_path_buf(), reason: e.to_string() };
    let series: [Series; 4] = [
        ("train Huber", RGBColor(40, 90, 200), |p| p.train_loss),
        ("validation Huber", RGBColor(215, 60, 40), |p| p.validation_loss),
        ("validation MSE (teacher forced)", RGBColor(90, 160, 60), |p| p.validation_mse),
        ("validation MSE (generation)", RGBColor(150, 60, 170), |p| p.validation_generation_mse),
    ];
    let values =
        history.iter().flat_map(|p| series.iter().map(move |(_, _, f)| f(p))).filter(|v| *v > 0.0 && v.is_finite());
    let (low, high) = values.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let (low, high) = if low.is_finite() { (low * 0.8, high * 1.25) } else { (1e-6, 1.0) };
    let last_step = history.last().map_or(1, |p| p.step).max(1);
    let root = BitMapBackend::new(path, (900, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Training of the reshaping model", ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0..last_step, (low..high).log_scale())
        .map_err(|e| plot_error(&e))?;
    chart
        .configure_mesh()
        .x_desc("step")
        .y_desc("loss (model units²)")
        .y_label_formatter(&|v| format!("{v:.1e}"))
        .draw()
        .map_err(|e| plot_error(&e))?;
    for (name, color, value) in series {
        let points: Vec<(usize, f64)> = history.iter().map(|p| (p.step, value(p))).filter(|(_, v)| *v > 0.0).collect();
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))
            .map_err(|e| plot_error(&e))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| plot_error(&e))?;
    root.present().map_err(|e| plot_error(&e))
}
