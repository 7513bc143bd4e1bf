//! The Draw interface: a stroke drawn with the mouse on the plot becomes a proposal on release.

use super::{App, Update};
use crate::core::state::DrawState;
use crate::pipeline::interface_paths::ManualInput;
use crate::strings;

/// The fewest points a drawn stroke needs to become a path.
const MIN_STROKE_POINTS: usize = 2;

impl App {
    pub(super) fn draw_start(&mut self, point: [f64; 2]) -> Update {
        if !self.proposal_waiting() {
            self.state.draw = DrawState { stroke: vec![point], drawing: true };
            self.state.status = None;
        }
        Update::default()
    }

    pub(super) fn draw_missed(&mut self) -> Update {
        self.state.say(strings::STATUS_DRAW_OFF_TABLE);
        Update::default()
    }

    pub(super) fn draw_to(&mut self, point: [f64; 2]) -> Update {
        let draw = &mut self.state.draw;
        if draw.drawing && draw.stroke.last() != Some(&point) {
            draw.stroke.push(point);
        }
        Update::default()
    }

    pub(super) fn draw_end(&mut self) -> Update {
        let draw = &mut self.state.draw;
        if !draw.drawing {
            return Update::default();
        }
        draw.drawing = false;
        if draw.stroke.len() < MIN_STROKE_POINTS {
            self.state.say(strings::STATUS_DRAW_TOO_SHORT);
            return Update::default();
        }
        let stroke = draw.stroke.clone();
        let description = format!("{} ({} points)", strings::DRAWN_PATH, stroke.len());
        self.request_plan(ManualInput::Drawn(stroke), description)
    }

    pub(super) fn draw_clear(&mut self) -> Update {
        self.state.draw = DrawState::default();
        Update::default()
    }
}
