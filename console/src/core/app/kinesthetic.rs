//! The Kinesthetic interface: the guiding hand pushes the arm, the joint states are recorded, and
//! the recording becomes a proposal.

use reshaper::Point3;

use super::{App, Update};
use crate::core::action::Effect;
use crate::core::messages::{HandMove, HandReport};
use crate::core::state::Status;
use crate::pipeline::interface_paths::ManualInput;
use crate::strings;

impl App {
    pub(super) fn push_hand(&mut self, push: HandMove) -> Update {
        if self.robot_busy() {
            return Update::default();
        }
        Update::effect(Some(Effect::PushHand(push)))
    }

    pub(super) fn toggle_recording(&mut self) -> Update {
        if self.state.guide.recording {
            self.state.guide.recording = false;
            self.state.say(strings::STATUS_RECORDED);
            return Update::effect(Some(Effect::StopRecording));
        }
        if self.robot_busy() || self.proposal_waiting() {
            return Update::default();
        }
        let guide = &mut self.state.guide;
        guide.recording = true;
        guide.live.clear();
        self.state.status = Some(Status::Recording);
        Update::effect(Some(Effect::StartRecording))
    }

    pub(super) fn hand_settled(&mut self, report: HandReport) -> Update {
        self.state.guide.hand = Some(report.position);
        if let Some(reason) = report.blocked {
            self.state.say(format!("{}: {reason}", strings::STATUS_HAND_BLOCKED));
        }
        Update::default()
    }

    pub(super) fn guide_sample(&mut self, point: Point3) -> Update {
        let guide = &mut self.state.guide;
        guide.hand = Some(point);
        if guide.recording {
            guide.live.push(point);
        }
        Update::default()
    }

    pub(super) fn recorded(&mut self, points: Vec<Point3>) -> Update {
        let description = format!("{} ({} samples)", strings::GUIDED_PATH, points.len());
        self.request_plan(ManualInput::Guided(points), description)
    }

    pub(super) fn guide_failed(&mut self, reason: String) -> Update {
        self.state.guide.recording = false;
        self.state.say(reason);
        Update::default()
    }
}
