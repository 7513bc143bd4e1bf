//! The side view under the scene plot: the height (z) and the speed factor of the original path
//! and of the pending proposal against the distance along the path on the table, in the plot's
//! colours, the distance's range on the panel's bottom edge. Before any proposal it shows the
//! current path.
//!
//! A tall plot column always has it; a short one only while the path shown changes height or
//! speed (a proposal that does, or a current path that differs from the scene's), so the
//! top-down plot keeps its room otherwise.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::Line;
use ratatui::widgets::canvas::{Canvas, Line as Segment};
use ratatui::widgets::{Block, Paragraph};
use reshaper::Trajectory;

use super::Component;
use super::plot::{ORIGINAL_COLOUR, PROPOSAL_COLOUR};
use crate::core::state::ConsoleState;
use crate::strings;

/// Columns left of each chart's axis for its name and its top and bottom values.
const GUTTER: u16 = 10;
/// Plot columns at least this tall always show the side view.
const ALWAYS_FROM_ROWS: u16 = 30;
/// Shorter plot columns show it, this tall, while it shows a change.
const COMPACT_ROWS: u16 = 7;
/// Plot columns shorter than this never show it (the top-down plot needs the room).
const NEVER_BELOW_ROWS: u16 = 16;
/// A height change smaller than this (metres) is no change.
const HEIGHT_TOLERANCE: f64 = 0.01;
/// A speed-factor change smaller than this is no change.
const SPEED_TOLERANCE: f64 = 0.01;
/// Places along the path at which two profiles are compared.
const COMPARED_PLACES: usize = 64;

/// One path's side view: at each waypoint, the distance along the path on the table (metres),
/// the height (metres) and the speed factor (1.0 = the robot's default speed).
#[derive(Debug, Clone, PartialEq)]
struct PathProfile {
    distance: Vec<f64>,
    height: Vec<f64>,
    speed: Vec<f64>,
}

impl PathProfile {
    /// The profile of `trajectory` with one speed factor per waypoint; a waypoint without one
    /// runs at the default speed.
    fn new(trajectory: &Trajectory, speed: &[f64]) -> PathProfile {
        let waypoints = trajectory.waypoints();
        let on_table = Trajectory::new(waypoints.iter().map(|p| [p[0], p[1], 0.0]).collect());
        PathProfile {
            distance: on_table.cumulative_lengths(),
            height: waypoints.iter().map(|p| p[2]).collect(),
            speed: (0..waypoints.len()).map(|index| speed.get(index).copied().unwrap_or(1.0)).collect(),
        }
    }

    /// The path's length on the table, metres.
    fn length(&self) -> f64 {
        self.distance.last().copied().unwrap_or(0.0)
    }

    /// The height and the speed factor at `fraction` of the length, linearly interpolated.
    fn at(&self, fraction: f64) -> Option<(f64, f64)> {
        let wanted = fraction.clamp(0.0, 1.0) * self.length();
        let after = self.distance.iter().position(|&distance| distance >= wanted)?;
        let before = after.saturating_sub(1);
        let span = self.distance[after] - self.distance[before];
        let share = if span > 0.0 { (wanted - self.distance[before]) / span } else { 1.0 };
        let mix = |values: &[f64]| values[before] + share * (values[after] - values[before]);
        Some((mix(&self.height), mix(&self.speed)))
    }

    /// Whether `other` runs higher or lower (by a centimetre or more) or faster or slower
    /// anywhere along the path, compared at the same fractions of each path's length.
    fn differs_from(&self, other: &PathProfile) -> bool {
        (0..=COMPARED_PLACES).any(|place| {
            let fraction = place as f64 / COMPARED_PLACES as f64;
            match (self.at(fraction), other.at(fraction)) {
                (Some((height, speed)), Some((other_height, other_speed))) => {
                    (height - other_height).abs() >= HEIGHT_TOLERANCE || (speed - other_speed).abs() >= SPEED_TOLERANCE
                }
                (None, None) => false,
                _ => true,
            }
        })
    }

    /// `(distance, value)` points in centimetres along the path, of `values` scaled by `scale`.
    fn points(&self, values: &[f64], scale: f64) -> Vec<(f64, f64)> {
        self.distance.iter().zip(values).map(|(distance, value)| (distance * 100.0, value * scale)).collect()
    }
}

/// The profiles the side view shows: the path a proposal was applied to (the current path
/// while nothing is pending) and the pending proposal.
#[derive(Debug, Clone, PartialEq)]
struct Profiles {
    /// The original, or current, path.
    original: PathProfile,
    /// The pending proposal.
    proposal: Option<PathProfile>,
}

impl Profiles {
    /// The profiles of what `state` shows.
    fn of(state: &ConsoleState) -> Profiles {
        match state.pending() {
            Some(pending) => Profiles {
                original: PathProfile::new(&pending.original, &pending.original_speed),
                proposal: Some(PathProfile::new(&pending.reshaped, &pending.reshaped_speed)),
            },
            None => {
                let current = state.history.current();
                Profiles { original: PathProfile::new(&current.trajectory, &current.speed), proposal: None }
            }
        }
    }

    /// Whether what `state` shows changes height or speed: the pending proposal against its
    /// original, or else the current path against the scene's path at the default speed.
    fn shows_a_change(state: &ConsoleState) -> bool {
        let profiles = Profiles::of(state);
        let before = match &profiles.proposal {
            Some(_) => profiles.original.clone(),
            None => PathProfile::new(&state.scene_path, &[]),
        };
        profiles.proposal.as_ref().unwrap_or(&profiles.original).differs_from(&before)
    }

    /// Each shown profile with its colour, the proposal last (drawn over the original).
    fn coloured(&self) -> impl Iterator<Item = (&PathProfile, Color)> {
        std::iter::once((&self.original, ORIGINAL_COLOUR))
            .chain(self.proposal.as_ref().map(|proposal| (proposal, PROPOSAL_COLOUR)))
    }

    /// The longer path's length on the table in centimetres (at least one).
    fn length_cm(&self) -> f64 {
        self.coloured().map(|(profile, _)| profile.length() * 100.0).fold(1.0, f64::max)
    }

    /// The height chart: centimetres, a centimetre of room above and below the paths.
    fn height_chart(&self) -> ProfileChart {
        let lines: Vec<_> = self.coloured().map(|(p, colour)| (p.points(&p.height, 100.0), colour)).collect();
        let values = || lines.iter().flat_map(|(points, _)| points.iter().map(|point| point.1));
        let low = (values().fold(f64::INFINITY, f64::min) - 1.0).floor();
        let high = (values().fold(f64::NEG_INFINITY, f64::max) + 1.0).ceil();
        let (low, high) = if low.is_finite() && high.is_finite() { (low, high) } else { (0.0, 1.0) };
        ProfileChart {
            name: strings::PROFILE_HEIGHT,
            bounds: [low, high],
            labels: [format!("{high:.0}"), format!("{low:.0}")],
            lines,
        }
    }

    /// The speed chart: factors from standstill to the fastest (at least the default).
    fn speed_chart(&self) -> ProfileChart {
        let lines: Vec<_> = self.coloured().map(|(p, colour)| (p.points(&p.speed, 1.0), colour)).collect();
        let fastest = lines.iter().flat_map(|(points, _)| points.iter().map(|point| point.1)).fold(1.0, f64::max);
        ProfileChart {
            name: strings::PROFILE_SPEED,
            bounds: [0.0, fastest],
            labels: [format!("{fastest:.1}×"), "0×".into()],
            lines,
        }
    }
}

/// One chart of the side view: its axis's name, range and end labels, and its coloured lines of
/// `(distance cm, value)` points.
#[derive(Debug, Clone, PartialEq)]
struct ProfileChart {
    name: &'static str,
    bounds: [f64; 2],
    /// The top and the bottom value, as shown.
    labels: [String; 2],
    lines: Vec<(Vec<(f64, f64)>, Color)>,
}

impl ProfileChart {
    /// Draws the chart into `area`: the name and end values left of the axis, the lines right of
    /// it over `[0, length_cm]`.
    fn draw(&self, frame: &mut Frame, area: Rect, length_cm: f64) {
        let [gutter, axis, graph] =
            Layout::horizontal([Constraint::Length(GUTTER), Constraint::Length(1), Constraint::Fill(1)]).areas(area);
        let last = usize::from(area.height.saturating_sub(1));
        let [top, bottom] = &self.labels;
        let width = usize::from(GUTTER);
        let gutter_lines = (0..=last).map(|row| match row {
            0 => Line::raw(format!(
                "{:<name_width$}{top}",
                self.name,
                name_width = width.saturating_sub(top.chars().count())
            )),
            row if row == last => Line::raw(format!("{bottom:>width$}")),
            _ => Line::raw(""),
        });
        let grey = Style::new().fg(Color::DarkGray);
        frame.render_widget(Paragraph::new(gutter_lines.collect::<Vec<_>>()).style(grey), gutter);
        let ticks = (0..=last).map(|row| Line::raw(if row == 0 || row == last { "┤" } else { "│" }));
        frame.render_widget(Paragraph::new(ticks.collect::<Vec<_>>()).style(grey), axis);
        let canvas =
            Canvas::default().marker(Marker::Braille).x_bounds([0.0, length_cm]).y_bounds(self.bounds).paint(|ctx| {
                for (points, colour) in &self.lines {
                    for pair in points.windows(2) {
                        ctx.draw(&Segment::new(pair[0].0, pair[0].1, pair[1].0, pair[1].1, *colour));
                    }
                    ctx.layer();
                }
            });
        frame.render_widget(canvas, graph);
    }
}

/// The distance axis's range and name, for the panel's bottom edge: `0–88 cm along the path`.
fn distance_title(length_cm: f64) -> Line<'static> {
    Line::styled(format!(" 0–{length_cm:.0} cm {} ", strings::PROFILE_DISTANCE), Style::new().fg(Color::DarkGray))
        .right_aligned()
}

/// The side view.
#[derive(Debug, Default)]
pub struct ProfilePlot;

impl ProfilePlot {
    /// Rows the side view takes under a plot column `column_rows` tall: a third of a tall column;
    /// on a shorter one, seven rows while `state` shows a change of height or speed; none
    /// on a short one.
    pub fn rows_needed(&self, state: &ConsoleState, column_rows: u16) -> u16 {
        if column_rows >= ALWAYS_FROM_ROWS {
            column_rows / 3
        } else if column_rows >= NEVER_BELOW_ROWS && Profiles::shows_a_change(state) {
            COMPACT_ROWS
        } else {
            0
        }
    }
}

impl Component for ProfilePlot {
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        let profiles = Profiles::of(state);
        let length_cm = profiles.length_cm();
        let block =
            Block::bordered().title(format!(" {} ", strings::PROFILE_TITLE)).title_bottom(distance_title(length_cm));
        let inner = block.inner(area);
        frame.render_widget(block, area);
        if inner.width < GUTTER + 8 || inner.height < 4 {
            return;
        }
        let speed_rows = (inner.height / 3).max(2);
        let [heights, speeds] = Layout::vertical([Constraint::Fill(1), Constraint::Length(speed_rows)]).areas(inner);
        profiles.height_chart().draw(frame, heights, length_cm);
        profiles.speed_chart().draw(frame, speeds, length_cm);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(points: &[[f64; 3]]) -> Trajectory {
        Trajectory::new(points.to_vec())
    }

    #[test]
    fn the_distance_is_measured_on_the_table_and_heights_and_speeds_follow_the_waypoints() {
        let profile = PathProfile::new(&path(&[[0.0, 0.0, 0.2], [0.3, 0.0, 0.3], [0.3, 0.4, 0.2]]), &[1.0, 0.5]);
        let expected = [0.0, 0.3, 0.7];
        assert!(profile.distance.iter().zip(expected).all(|(got, want)| (got - want).abs() < 1e-12), "{profile:?}");
        assert_eq!(profile.height, vec![0.2, 0.3, 0.2]);
        assert_eq!(profile.speed, vec![1.0, 0.5, 1.0], "a waypoint without a factor runs at the default");
        let (height, speed) = profile.at(0.15 / 0.7).unwrap();
        assert!((height - 0.25).abs() < 1e-9 && (speed - 0.75).abs() < 1e-9, "{height} {speed}");
    }

    #[test]
    fn a_raise_or_a_slowdown_is_a_change_and_a_sideways_bend_is_not() {
        let straight = [[0.4, -0.4, 0.2], [0.4, 0.0, 0.2], [0.4, 0.4, 0.2]];
        let original = PathProfile::new(&path(&straight), &[]);
        let bent = PathProfile::new(&path(&[straight[0], [0.33, 0.0, 0.2], straight[2]]), &[]);
        let raised = PathProfile::new(&path(&[straight[0], [0.4, 0.0, 0.26], straight[2]]), &[]);
        let slowed = PathProfile::new(&path(&straight), &[1.0, 0.55, 1.0]);
        assert!(!original.differs_from(&bent));
        assert!(original.differs_from(&raised));
        assert!(original.differs_from(&slowed));
    }

    #[test]
    fn the_speed_chart_runs_from_standstill_to_the_fastest_factor() {
        let straight = path(&[[0.0, 0.0, 0.2], [0.5, 0.0, 0.2]]);
        let profiles = Profiles {
            original: PathProfile::new(&straight, &[]),
            proposal: Some(PathProfile::new(&straight, &[1.3, 0.8])),
        };
        let chart = profiles.speed_chart();
        assert_eq!((chart.bounds, chart.labels.clone()), ([0.0, 1.3], ["1.3×".to_owned(), "0×".to_owned()]));
        let heights = profiles.height_chart();
        assert_eq!((heights.bounds, heights.labels), ([19.0, 21.0], ["21".to_owned(), "19".to_owned()]));
        assert_eq!(profiles.length_cm(), 50.0);
    }
}
