//! The top-down scene plot: table, objects, and the original, proposed and executed paths.
//!
//! Drawn as the operator sees the table: their "front" is up and their "left" is left, from the
//! scene's view. The braille canvas's dots are about square, so the bounds are widened until one
//! metre spans as many dots across as down, and circles stay round.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::Block;
use ratatui::widgets::canvas::{Canvas, Circle, Context, Line as Segment};
use reshaper::{Point3, View};

use super::Component;
use crate::tui::session::Session;
use crate::tui::strings;

/// Colour of the table outline.
pub const TABLE_COLOUR: Color = Color::Gray;
/// Colour of the objects and their labels.
pub const OBJECT_COLOUR: Color = Color::Yellow;
/// Colour of the original path.
pub const ORIGINAL_COLOUR: Color = Color::Cyan;
/// Colour of the proposed path.
pub const PROPOSAL_COLOUR: Color = Color::Magenta;
/// Colour of the executed path.
pub const EXECUTED_COLOUR: Color = Color::Green;

/// Empty space around the table, as a fraction of its larger side.
const MARGIN: f64 = 0.08;

/// The scene plot.
#[derive(Debug, Default)]
pub struct ScenePlot;

/// Maps world-plane points to screen axes: x to the operator's right, y to their front.
#[derive(Debug, Clone, Copy)]
struct Projection {
    right: [f64; 2],
    front: [f64; 2],
}

impl Projection {
    fn new(view: &View) -> Projection {
        Projection { right: view.right(), front: view.front() }
    }

    fn project(&self, x: f64, y: f64) -> (f64, f64) {
        (x * self.right[0] + y * self.right[1], x * self.front[0] + y * self.front[1])
    }
}

/// Widens `[min, max]` so that a canvas of `columns` × `rows` cells (2 × 4 braille dots each) has
/// the same metres per dot on both axes, keeping the centre.
fn fit_bounds(min: [f64; 2], max: [f64; 2], columns: u16, rows: u16) -> ([f64; 2], [f64; 2]) {
    let dots = [f64::from(columns.max(1)) * 2.0, f64::from(rows.max(1)) * 4.0];
    let span = [max[0] - min[0], max[1] - min[1]];
    let metres_per_dot = (span[0] / dots[0]).max(span[1] / dots[1]);
    let bounds = |axis: usize| {
        let centre = (min[axis] + max[axis]) / 2.0;
        let half = metres_per_dot * dots[axis] / 2.0;
        [centre - half, centre + half]
    };
    (bounds(0), bounds(1))
}

fn draw_path(ctx: &mut Context, projection: &Projection, points: &[Point3], colour: Color) {
    for pair in points.windows(2) {
        let (x1, y1) = projection.project(pair[0][0], pair[0][1]);
        let (x2, y2) = projection.project(pair[1][0], pair[1][1]);
        ctx.draw(&Segment::new(x1, y1, x2, y2, colour));
    }
}

fn legend_entry(name: &'static str, colour: Color) -> [Span<'static>; 2] {
    [Span::styled(" ━━ ", Style::new().fg(colour)), Span::raw(name)]
}

impl Component for ScenePlot {
    fn draw(&self, frame: &mut Frame, area: Rect, session: &Session) {
        let scene = &session.scene;
        let legend: Vec<Span> = [
            legend_entry(strings::LEGEND_ORIGINAL, ORIGINAL_COLOUR),
            legend_entry(strings::LEGEND_PROPOSAL, PROPOSAL_COLOUR),
            legend_entry(strings::LEGEND_EXECUTED, EXECUTED_COLOUR),
        ]
        .into_iter()
        .flatten()
        .chain([Span::raw(" ")])
        .collect();
        let block = Block::bordered()
            .title(format!(" {}: {} ", strings::PLOT_TITLE, scene.name))
            .title_bottom(Line::from(legend));
        let inner = block.inner(area);
        let projection = Projection::new(&scene.view);
        let table = &scene.table;
        let corners: Vec<(f64, f64)> = [
            (table.min[0], table.min[1]),
            (table.max[0], table.min[1]),
            (table.max[0], table.max[1]),
            (table.min[0], table.max[1]),
        ]
        .iter()
        .map(|&(x, y)| projection.project(x, y))
        .collect();
        let margin = MARGIN * table.size()[0].max(table.size()[1]);
        let low = [
            corners.iter().map(|c| c.0).fold(f64::INFINITY, f64::min) - margin,
            corners.iter().map(|c| c.1).fold(f64::INFINITY, f64::min) - margin,
        ];
        let high = [
            corners.iter().map(|c| c.0).fold(f64::NEG_INFINITY, f64::max) + margin,
            corners.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max) + margin,
        ];
        let (x_bounds, y_bounds) = fit_bounds(low, high, inner.width, inner.height);
        let original = match session.pending() {
            Some(proposal) => &proposal.original,
            None => &session.history.current().trajectory,
        };
        let proposal = session.pending().map(|p| &p.reshaped);
        let executed = &session.robot.executed;
        let base = projection.project(0.0, 0.0);
        let canvas =
            Canvas::default().block(block).marker(Marker::Braille).x_bounds(x_bounds).y_bounds(y_bounds).paint(
                move |ctx| {
                    for (index, start) in corners.iter().enumerate() {
                        let end = corners[(index + 1) % corners.len()];
                        ctx.draw(&Segment::new(start.0, start.1, end.0, end.1, TABLE_COLOUR));
                    }
                    ctx.print(base.0, base.1 - margin / 2.0, Line::styled(strings::PLOT_ROBOT_BASE, TABLE_COLOUR));
                    ctx.layer();
                    for object in &scene.objects {
                        let (x, y) = projection.project(object.position[0], object.position[1]);
                        ctx.draw(&Circle::new(x, y, object.radius, OBJECT_COLOUR));
                        ctx.print(x + object.radius, y, Line::styled(object.label.clone(), OBJECT_COLOUR));
                    }
                    ctx.layer();
                    draw_path(ctx, &projection, original.waypoints(), ORIGINAL_COLOUR);
                    if let Some(proposal) = proposal {
                        ctx.layer();
                        draw_path(ctx, &projection, proposal.waypoints(), PROPOSAL_COLOUR);
                    }
                    ctx.layer();
                    draw_path(ctx, &projection, executed, EXECUTED_COLOUR);
                },
            );
        frame.render_widget(canvas, area);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use reshaper::Axis;

    #[test]
    fn fitted_bounds_have_equal_metres_per_dot_on_both_axes() {
        let (x, y) = fit_bounds([0.0, 0.0], [1.0, 1.0], 40, 10);
        let per_dot_x = (x[1] - x[0]) / 80.0;
        let per_dot_y = (y[1] - y[0]) / 40.0;
        assert!((per_dot_x - per_dot_y).abs() < 1e-12, "{per_dot_x} vs {per_dot_y}");
        assert!(x[0] <= 0.0 && x[1] >= 1.0 && y[0] <= 0.0 && y[1] >= 1.0, "the table must stay inside");
    }

    #[test]
    fn the_default_view_puts_front_up_and_left_left() {
        let projection = Projection::new(&View::default());
        assert_eq!(projection.project(1.0, 0.0), (0.0, 1.0));
        assert_eq!(projection.project(0.0, 1.0), (-1.0, 0.0));
    }

    #[test]
    fn a_turned_view_turns_the_plot() {
        let view = View { front: Axis::PlusY, left: Axis::MinusX };
        let projection = Projection::new(&view);
        assert_eq!(projection.project(0.0, 1.0), (0.0, 1.0));
        assert_eq!(projection.project(1.0, 0.0), (1.0, 0.0));
    }
}
