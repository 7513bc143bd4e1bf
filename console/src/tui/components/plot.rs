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
use reshaper::{Point3, Scene, View};

use super::Component;
use crate::core::state::ConsoleState;
use crate::logs::session::Interface;
use crate::strings;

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
/// Colour of the operator's own path: the stroke being drawn, the path being guided.
pub const OPERATOR_COLOUR: Color = Color::LightBlue;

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

    /// The world-plane point a screen point shows (right and front are orthonormal).
    fn unproject(&self, across: f64, up: f64) -> [f64; 2] {
        [across * self.right[0] + up * self.front[0], across * self.right[1] + up * self.front[1]]
    }
}

/// Where the table lies on the plot: the projection, the canvas bounds and the cells they fill.
#[derive(Debug, Clone)]
struct PlotGeometry {
    projection: Projection,
    corners: Vec<(f64, f64)>,
    margin: f64,
    x_bounds: [f64; 2],
    y_bounds: [f64; 2],
    /// The canvas inside the plot's border.
    inner: Rect,
}

impl PlotGeometry {
    fn new(scene: &Scene, area: Rect) -> PlotGeometry {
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
        let inner = Block::bordered().inner(area);
        let (x_bounds, y_bounds) = fit_bounds(low, high, inner.width, inner.height);
        PlotGeometry { projection, corners, margin, x_bounds, y_bounds, inner }
    }

    /// The table point `[x, y]` (metres, world frame) under the centre of a terminal cell, or
    /// `None` when the cell is not on the canvas.
    fn cell_to_table(&self, column: u16, row: u16) -> Option<[f64; 2]> {
        let inner = self.inner;
        if !inner.contains(ratatui::layout::Position::new(column, row)) {
            return None;
        }
        let across = (f64::from(column - inner.x) + 0.5) / f64::from(inner.width);
        let down = (f64::from(row - inner.y) + 0.5) / f64::from(inner.height);
        let x = self.x_bounds[0] + across * (self.x_bounds[1] - self.x_bounds[0]);
        let y = self.y_bounds[1] - down * (self.y_bounds[1] - self.y_bounds[0]);
        Some(self.projection.unproject(x, y))
    }
}

/// The table point `[x, y]` (metres) under a terminal cell of a plot drawn in `area`, by the same
/// mapping the plot draws with; `None` off the canvas.
pub fn cell_to_table(scene: &Scene, area: Rect, column: u16, row: u16) -> Option<[f64; 2]> {
    PlotGeometry::new(scene, area).cell_to_table(column, row)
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

/// Canvas coordinates at which a label lands on the braille cell that draws the point `(x, y)`:
/// the canvas places labels on a coarser grid than its dots, up to a cell away from them.
fn on_dot_cell(x: f64, y: f64, x_bounds: [f64; 2], y_bounds: [f64; 2], inner: Rect) -> (f64, f64) {
    let (columns, rows) = (f64::from(inner.width), f64::from(inner.height));
    let (width, height) = (x_bounds[1] - x_bounds[0], y_bounds[1] - y_bounds[0]);
    if columns < 2.0 || rows < 2.0 || width <= 0.0 || height <= 0.0 {
        return (x, y);
    }
    let column = (((x - x_bounds[0]) * (2.0 * columns - 1.0) / width).round() / 2.0).floor();
    let row = (((y_bounds[1] - y) * (4.0 * rows - 1.0) / height).round() / 4.0).floor();
    let across = ((column + 0.25) / (columns - 1.0)).min(1.0);
    let down = ((row + 0.25) / (rows - 1.0)).min(1.0);
    (x_bounds[0] + across * width, y_bounds[1] - down * height)
}

/// The size of one terminal cell in canvas units: `[width, height]`.
type CellSize = [f64; 2];

/// Where an object's label starts (canvas `[x, y]`) and the text shown: one cell right of its
/// circle; else one cell left of it; else, when neither side has room inside the table, centred
/// one row below the circle (above it at the table's bottom), kept inside the table and cut to its
/// width.
fn label_place(centre: [f64; 2], radius: f64, label: &str, cell: CellSize, table: [[f64; 2]; 2]) -> ([f64; 2], String) {
    let [table_x, table_y] = table;
    let length = label.chars().count() as f64 * cell[0];
    let right = centre[0] + radius + cell[0];
    let left = centre[0] - radius - cell[0] - length;
    if right + length <= table_x[1] {
        return ([right, centre[1]], label.to_owned());
    }
    if left >= table_x[0] {
        return ([left, centre[1]], label.to_owned());
    }
    let fits = ((table_x[1] - table_x[0]) / cell[0]).floor().max(1.0) as usize;
    let shown: String = label.chars().take(fits).collect();
    let length = shown.chars().count() as f64 * cell[0];
    let x = (centre[0] - length / 2.0).clamp(table_x[0], (table_x[1] - length).max(table_x[0]));
    let below = centre[1] - radius - cell[1];
    let y = if below - cell[1] >= table_y[0] { below } else { centre[1] + radius + cell[1] };
    ([x, y], shown)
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

/// The plot's frame: the scene's name on top, the legend of the paths' colours at the bottom.
fn plot_block(scene_name: &str) -> Block<'static> {
    let legend: Vec<Span> = [
        legend_entry(strings::LEGEND_ORIGINAL, ORIGINAL_COLOUR),
        legend_entry(strings::LEGEND_PROPOSAL, PROPOSAL_COLOUR),
        legend_entry(strings::LEGEND_EXECUTED, EXECUTED_COLOUR),
    ]
    .into_iter()
    .flatten()
    .chain([Span::raw(" ")])
    .collect();
    Block::bordered().title(format!(" {}: {scene_name} ", strings::PLOT_TITLE)).title_bottom(Line::from(legend))
}

impl Component for ScenePlot {
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        let scene = &state.scene;
        let block = plot_block(&scene.name);
        let PlotGeometry { projection, corners, margin, x_bounds, y_bounds, inner } = PlotGeometry::new(scene, area);
        let cell = [
            (x_bounds[1] - x_bounds[0]) / f64::from(inner.width.max(1)),
            (y_bounds[1] - y_bounds[0]) / f64::from(inner.height.max(1)),
        ];
        let span = |axis: fn(&(f64, f64)) -> f64| {
            [
                corners.iter().map(axis).fold(f64::INFINITY, f64::min),
                corners.iter().map(axis).fold(f64::NEG_INFINITY, f64::max),
            ]
        };
        let table = [span(|c| c.0), span(|c| c.1)];
        let original = match state.pending() {
            Some(proposal) => &proposal.original,
            None => &state.history.current().trajectory,
        };
        let proposal = state.pending().map(|p| &p.reshaped);
        let executed = &state.robot.executed;
        let operator: Vec<Point3> = match state.study.interface {
            Interface::Draw => state.draw.stroke.iter().map(|p| [p[0], p[1], 0.0]).collect(),
            Interface::Kinesthetic => state.guide.live.clone(),
            Interface::Nl | Interface::Prog => Vec::new(),
        };
        let hand = match state.study.interface {
            Interface::Kinesthetic => state.guide.hand,
            _ => None,
        };
        let ends = match state.study.interface {
            Interface::Draw | Interface::Kinesthetic => original.start().zip(original.goal()),
            Interface::Nl | Interface::Prog => None,
        };
        let base = projection.project(0.0, 0.0);
        let on_cell = move |(x, y): (f64, f64)| on_dot_cell(x, y, x_bounds, y_bounds, inner);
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
                        let ([label_x, label_y], shown) =
                            label_place([x, y], object.radius, &object.label, cell, table);
                        let (label_x, label_y) = on_cell((label_x, label_y));
                        ctx.print(label_x, label_y, Line::styled(shown, OBJECT_COLOUR));
                    }
                    ctx.layer();
                    draw_path(ctx, &projection, original.waypoints(), ORIGINAL_COLOUR);
                    if let Some(proposal) = proposal {
                        ctx.layer();
                        draw_path(ctx, &projection, proposal.waypoints(), PROPOSAL_COLOUR);
                    }
                    ctx.layer();
                    draw_path(ctx, &projection, executed, EXECUTED_COLOUR);
                    if !operator.is_empty() {
                        ctx.layer();
                        draw_path(ctx, &projection, &operator, OPERATOR_COLOUR);
                    }
                    if let Some((start, goal)) = ends {
                        for (point, mark) in [(start, strings::PLOT_START), (goal, strings::PLOT_GOAL)] {
                            let (x, y) = on_cell(projection.project(point[0], point[1]));
                            ctx.print(x, y, Line::styled(mark, Style::new().fg(ORIGINAL_COLOUR)));
                        }
                    }
                    if let Some(hand) = hand {
                        let (x, y) = on_cell(projection.project(hand[0], hand[1]));
                        ctx.print(x, y, Line::styled(strings::PLOT_HAND, Style::new().fg(OPERATOR_COLOUR)));
                    }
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
    fn a_label_goes_right_then_left_then_under_its_object_and_stays_inside_the_table() {
        let (cell, table) = ([0.05, 0.1], [[0.0, 1.0], [0.0, 1.0]]);
        let place = |x: f64, label: &str| label_place([x, 0.5], 0.05, label, cell, table);
        assert_eq!(place(0.2, "cup"), ([0.3, 0.5], "cup".to_owned()));
        let (left, _) = place(0.8, "bottle");
        assert!((left[0] - 0.4).abs() < 1e-12 && left[1] == 0.5, "{left:?}");
        let (at, shown) = place(0.55, "crystal glasses");
        assert_eq!(shown, "crystal glasses");
        assert!(at[0] >= 0.0 && at[0] + 15.0 * 0.05 <= 1.0 + 1e-12 && at[1] < 0.5, "{at:?}");
        let (at, shown) = place(0.5, "a label far longer than the whole table is");
        assert_eq!((at[0], shown.chars().count()), (0.0, 20), "cut to the table's 20 cells");
    }

    #[test]
    fn fitted_bounds_have_equal_metres_per_dot_on_both_axes() {
        let (x, y) = fit_bounds([0.0, 0.0], [1.0, 1.0], 40, 10);
        let per_dot_x = (x[1] - x[0]) / 80.0;
        let per_dot_y = (y[1] - y[0]) / 40.0;
        assert!((per_dot_x - per_dot_y).abs() < 1e-12, "{per_dot_x} vs {per_dot_y}");
        assert!(x[0] <= 0.0 && x[1] >= 1.0 && y[0] <= 0.0 && y[1] >= 1.0, "the table must stay inside");
    }

    #[test]
    fn a_cell_maps_back_to_the_table_point_drawn_there() {
        let scene = Scene::demo();
        let area = Rect::new(0, 0, 40, 19);
        let geometry = PlotGeometry::new(&scene, area);
        let inner = geometry.inner;
        let centre = cell_to_table(&scene, area, inner.x + inner.width / 2, inner.y + inner.height / 2).unwrap();
        let table = scene.table.centre();
        let cell_size = (geometry.x_bounds[1] - geometry.x_bounds[0]) / f64::from(inner.width);
        assert!((centre[0] - table[0]).abs() < 2.0 * cell_size && (centre[1] - table[1]).abs() < 2.0 * cell_size);
        // The demo's front is +x (up on the screen), its left +y (left on the screen).
        let up = cell_to_table(&scene, area, inner.x + inner.width / 2, inner.y + 1).unwrap();
        let left = cell_to_table(&scene, area, inner.x + 1, inner.y + inner.height / 2).unwrap();
        assert!(up[0] > centre[0] + 0.3 && left[1] > centre[1] + 0.3, "{up:?} {left:?}");
        assert_eq!(cell_to_table(&scene, area, 0, 0), None, "the border is not on the canvas");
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
