//! The study's figures, each as PNG and SVG: per-interface bars (the mean across participants)
//! with 95 % confidence intervals for iterations, time, success rate and each rating (0–100), and
//! the time of every trial per participant.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::StudyTable;
use super::spread::Spread;
use crate::logs::session::Interface;

/// Pixels of a bar chart.
const BAR_SIZE: (u32, u32) = (640, 420);
/// Pixels of one interface's panel in the time-per-trial figure.
const PANEL_SIZE: (u32, u32) = (360, 420);
/// Participants named in a legend; a larger study's lines go unnamed.
const MAX_LEGEND: usize = 12;
const INTERVAL: RGBColor = RGBColor(30, 30, 30);

/// A figure that could not be drawn or written.
#[derive(Debug, thiserror::Error)]
#[error("cannot draw {path}: {reason}")]
pub struct PlotError {
    /// The file.
    pub path: String,
    /// What went wrong.
    pub reason: String,
}

/// One bar: an interface and the spread of a statistic on it.
struct Bar {
    interface: Interface,
    spread: Spread,
}

/// One bar chart: its file name, title, unit, bars, and the axis' top (else it fits the bars).
struct BarChart {
    name: String,
    title: String,
    unit: String,
    bars: Vec<Bar>,
    top: Option<f64>,
}

/// The colour of an interface, the same in every figure.
fn colour(interface: Interface) -> RGBColor {
    match interface {
        Interface::Nl => RGBColor(31, 119, 180),
        Interface::Kinesthetic => RGBColor(255, 127, 14),
        Interface::Draw => RGBColor(44, 160, 44),
        Interface::Prog => RGBColor(148, 103, 189),
    }
}

/// Writes every figure of `table` into `out` (created if needed); returns the files written.
pub fn write_figures(table: &StudyTable, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let error = |path: &Path, reason: &dyn std::fmt::Display| PlotError {
        path: path.display().to_string(),
        reason: reason.to_string(),
    };
    std::fs::create_dir_all(out).map_err(|e| error(out, &e))?;
    let bars = |spread: fn(&super::Stats) -> Spread| -> Vec<Bar> {
        table.interfaces.iter().map(|row| Bar { interface: row.interface, spread: spread(&row.stats) }).collect()
    };
    let chart =
        |name: String, title: String, unit: &str, bars, top| BarChart { name, title, unit: unit.into(), bars, top };
    let mut charts = vec![
        chart("iterations".into(), "Iterations per trial".into(), "iterations", bars(|s| s.iterations), None),
        chart("time".into(), "Time per trial".into(), "seconds", bars(|s| s.time_s), None),
        chart("success".into(), "Success rate".into(), "% of trials", bars(|s| s.success_percent), Some(100.0)),
    ];
    for item in &table.rating_items {
        let rated = table.ratings.iter().filter(|row| row.item == *item);
        let bars = rated.map(|row| Bar { interface: row.interface, spread: row.score_100 }).collect();
        charts.push(chart(format!("rating_{item}"), format!("Rating: {item}"), "0–100", bars, Some(100.0)));
    }
    let mut written = Vec::new();
    for chart in &charts {
        let png = out.join(format!("{}.png", chart.name));
        let svg = out.join(format!("{}.svg", chart.name));
        draw_bars(BitMapBackend::new(&png, BAR_SIZE).into_drawing_area(), chart).map_err(|e| error(&png, &e))?;
        draw_bars(SVGBackend::new(&svg, BAR_SIZE).into_drawing_area(), chart).map_err(|e| error(&svg, &e))?;
        written.extend([png, svg]);
    }
    let panels = u32::try_from(table.interfaces.len().max(1)).unwrap_or(1);
    let size = (PANEL_SIZE.0 * panels, PANEL_SIZE.1);
    let png = out.join("time_per_trial.png");
    let svg = out.join("time_per_trial.svg");
    draw_trials(BitMapBackend::new(&png, size).into_drawing_area(), table).map_err(|e| error(&png, &e))?;
    draw_trials(SVGBackend::new(&svg, size).into_drawing_area(), table).map_err(|e| error(&svg, &e))?;
    written.extend([png, svg]);
    Ok(written)
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Bars of the means with their confidence intervals.
fn draw_bars<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, chart: &BarChart) -> DrawResult<DB> {
    let BarChart { title, unit, bars, top, .. } = chart;
    root.fill(&WHITE)?;
    let highest = bars.iter().map(|bar| bar.spread.ci95_high.max(bar.spread.mean)).fold(0.0, f64::max);
    let top = top.unwrap_or((highest * 1.15).max(1.0));
    let unit = unit.as_str();
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{title} (mean, 95 % CI across participants)"), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(-0.5..bars.len() as f64 - 0.5, 0.0..top)?;
    chart.configure_mesh().disable_x_mesh().x_labels(0).y_desc(unit).label_style(("sans-serif", 15)).draw()?;
    let bar_half_width = 0.3;
    chart.draw_series(bars.iter().enumerate().map(|(index, bar)| {
        let x = index as f64;
        Rectangle::new(
            [(x - bar_half_width, 0.0), (x + bar_half_width, bar.spread.mean.min(top))],
            colour(bar.interface).filled(),
        )
    }))?;
    for (index, bar) in bars.iter().enumerate() {
        let (x, cap) = (index as f64, 0.1);
        let (low, high) = (bar.spread.ci95_low.clamp(0.0, top), bar.spread.ci95_high.clamp(0.0, top));
        let lines =
            [vec![(x, low), (x, high)], vec![(x - cap, low), (x + cap, low)], vec![(x - cap, high), (x + cap, high)]];
        chart.draw_series(lines.into_iter().map(|line| PathElement::new(line, INTERVAL.stroke_width(2))))?;
        let (px, py) = chart.backend_coord(&(x, 0.0));
        let style = ("sans-serif", 15).into_font().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Top));
        root.draw_text(bar.interface.display_name(), &style, (px, py + 8))?;
    }
    root.present()
}

/// One panel per interface: each participant's time per trial, a line per participant.
fn draw_trials<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, table: &StudyTable) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let interfaces: Vec<Interface> = table.interfaces.iter().map(|row| row.interface).collect();
    let longest = table.trials.iter().map(|trial| trial.time_s).fold(1.0, f64::max) * 1.1;
    let first = table.trials.iter().map(|trial| trial.trial).min().unwrap_or(1);
    let last = table.trials.iter().map(|trial| trial.trial).max().unwrap_or(1).max(first + 1);
    let panels = root.split_evenly((1, interfaces.len().max(1)));
    let participants: Vec<&str> = table.participants.iter().map(|row| row.participant.as_str()).collect();
    let mut participants = participants;
    participants.dedup();
    for (panel, interface) in panels.iter().zip(&interfaces) {
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("Time per trial: {}", interface.display_name()), ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(f64::from(first) - 0.2..f64::from(last) + 0.2, 0.0..longest)?;
        chart
            .configure_mesh()
            .x_desc("trial")
            .y_desc("seconds")
            .x_labels(usize::try_from(last - first + 1).unwrap_or(8).min(12))
            .x_label_formatter(&|x| if x.fract() == 0.0 { format!("{x:.0}") } else { String::new() })
            .label_style(("sans-serif", 13))
            .draw()?;
        for (index, participant) in participants.iter().enumerate() {
            let points: Vec<(f64, f64)> = table
                .trials
                .iter()
                .filter(|trial| trial.interface == *interface && trial.participant == *participant)
                .map(|trial| (f64::from(trial.trial), trial.time_s))
                .collect();
            if points.is_empty() {
                continue;
            }
            let shade = Palette99::pick(index).to_rgba();
            chart.draw_series(points.iter().map(|point| Circle::new(*point, 3, shade.filled())))?;
            let line = chart.draw_series(LineSeries::new(points, shade.stroke_width(2)))?;
            if participants.len() <= MAX_LEGEND {
                line.label(participant.to_string())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], shade.stroke_width(2)));
            }
        }
        if participants.len() <= MAX_LEGEND {
            chart.configure_series_labels().background_style(WHITE.mix(0.6)).border_style(BLACK).draw()?;
        }
    }
    root.present()
}

#[cfg(test)]
mod tests {
    use super::super::tests::{rated_sessions, three_sessions};
    use super::*;

    #[test]
    fn every_figure_is_written_as_png_and_svg() {
        let dir = tempfile::tempdir().unwrap();
        let written = write_figures(&StudyTable::from_sessions(&rated_sessions()), dir.path()).unwrap();
        let names: Vec<String> =
            written.iter().map(|path| path.file_name().unwrap().to_string_lossy().into_owned()).collect();
        for name in ["iterations", "time", "success", "rating_satisfied", "rating_easy", "time_per_trial"] {
            for extension in ["png", "svg"] {
                let file = format!("{name}.{extension}");
                assert!(names.contains(&file), "{file} in {names:?}");
                assert!(std::fs::metadata(dir.path().join(&file)).unwrap().len() > 1_000, "{file} is drawn");
            }
        }
        let svg = std::fs::read_to_string(dir.path().join("iterations.svg")).unwrap();
        assert!(svg.contains("NL") && svg.contains("Iterations per trial"), "the SVG names its bars");
    }

    #[test]
    fn a_study_without_ratings_has_no_rating_figures() {
        let dir = tempfile::tempdir().unwrap();
        let written = write_figures(&StudyTable::from_sessions(&three_sessions()), dir.path()).unwrap();
        assert_eq!(written.len(), 8);
    }
}
