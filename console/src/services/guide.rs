//! Kinesthetic teaching: SimPanda's guiding hand and a recorder of the robot's `/joint_states`.

use std::time::Duration;

use reshaper::Point3;
use robot_link::{HandGuide, HandPush, HandState, JointStateSample, PandaKinematics};
use tokio::sync::oneshot;

use super::JointStates;
use crate::core::action::Action;
use crate::core::boundary::GuideService;
use crate::core::messages::{HandMove, HandReport};
use crate::core::queue::ActionSender;

/// How far the flange moves before the recorder shows it again on the plot (m).
const LIVE_SPACING_M: f64 = 0.005;
/// How close the joint states must show the flange to where the hand left it (m).
const ARRIVED_M: f64 = 0.001;
/// How long to wait for the joint states to show it there.
const ARRIVAL_TIMEOUT: Duration = Duration::from_secs(2);
/// What the hand keys answer on a real robot.
const NO_SIMULATED_HAND: &str =
    "the hand keys push the simulated Panda only; guide the real arm by hand while recording";

/// The guiding hand (SimPanda's, when the robot is simulated) and a recorder of the robot's
/// `/joint_states`, which records a real arm just the same.
pub struct HandRecorder {
    hand: Option<HandGuide>,
    joints: JointStates,
    runtime: tokio::runtime::Handle,
    stop: Option<oneshot::Sender<()>>,
}

impl HandRecorder {
    /// A recorder of `joints`, with SimPanda's `hand` when there is one. Must be called inside a
    /// tokio runtime (the recording runs as its task).
    pub fn new(hand: Option<HandGuide>, joints: JointStates) -> HandRecorder {
        HandRecorder { hand, joints, runtime: tokio::runtime::Handle::current(), stop: None }
    }
}

/// The flange position of a joint state.
fn flange(kinematics: &PandaKinematics, sample: &JointStateSample) -> Point3 {
    kinematics.forward(&sample.positions).translation.vector.into()
}

impl GuideService for HandRecorder {
    fn push(&mut self, push: HandMove, reply: ActionSender) {
        let Some(hand) = self.hand.clone() else {
            reply.send(Action::GuideFailed(NO_SIMULATED_HAND.to_string()));
            return;
        };
        let order = match push {
            HandMove::By(offset) => HandPush::By(offset),
            HandMove::To(point) => HandPush::To(point),
        };
        if let Err(error) = hand.push(order) {
            reply.send(Action::GuideFailed(error.to_string()));
            return;
        }
        let mut joints = self.joints.clone();
        self.runtime.spawn(async move {
            let settled = hand.settled().await;
            if let Ok(HandState::Holding { position } | HandState::Blocked { position, .. }) = &settled {
                // Answer once /joint_states shows the arm there, so the recording and the next
                // safety check see where the hand left it.
                let kinematics = PandaKinematics::default();
                let arrived = joints.wait_for(|sample| {
                    sample.as_ref().is_some_and(|sample| {
                        reshaper::trajectory::distance(&flange(&kinematics, sample), position) < ARRIVED_M
                    })
                });
                let _ = tokio::time::timeout(ARRIVAL_TIMEOUT, arrived).await;
            }
            reply.send(match settled {
                Ok(HandState::Holding { position }) => Action::HandSettled(HandReport { position, blocked: None }),
                Ok(HandState::Blocked { position, reason }) => {
                    Action::HandSettled(HandReport { position, blocked: Some(reason) })
                }
                Ok(state) => Action::GuideFailed(format!("the hand let go of the arm ({state:?})")),
                Err(error) => Action::GuideFailed(error.to_string()),
            });
        });
    }

    fn start_recording(&mut self, reply: ActionSender) {
        if self.stop.as_ref().is_some_and(|running| !running.is_closed()) {
            return;
        }
        let (stop, mut stopped) = oneshot::channel();
        self.stop = Some(stop);
        let mut updates = self.joints.clone();
        self.runtime.spawn(async move {
            let kinematics = PandaKinematics::default();
            let mut recorded: Vec<Point3> = Vec::new();
            let mut shown: Option<Point3> = None;
            let mut record = |sample: Option<JointStateSample>, recorded: &mut Vec<Point3>| {
                let Some(sample) = sample else { return };
                let point = flange(&kinematics, &sample);
                recorded.push(point);
                if shown.is_none_or(|last| reshaper::trajectory::distance(&last, &point) >= LIVE_SPACING_M) {
                    shown = Some(point);
                    reply.send(Action::GuideSample(point));
                }
            };
            record(updates.borrow_and_update().clone(), &mut recorded);
            loop {
                tokio::select! {
                    changed = updates.changed() => {
                        if changed.is_err() {
                            reply.send(Action::GuideFailed("the robot's joint states stopped".to_string()));
                            return;
                        }
                        record(updates.borrow_and_update().clone(), &mut recorded);
                    }
                    _ = &mut stopped => break,
                }
            }
            record(updates.borrow().clone(), &mut recorded);
            reply.send(Action::Recorded(recorded));
        });
    }

    fn stop_recording(&mut self, reply: ActionSender) {
        match self.stop.take() {
            Some(stop) => {
                if stop.send(()).is_err() {
                    reply.send(Action::GuideFailed("the recording had already ended".to_string()));
                }
            }
            None => {
                reply.send(Action::GuideFailed("nothing was being recorded".to_string()));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use robot_link::isolation;
    use tokio::sync::watch;

    use super::*;
    use crate::core::messages::LinkState;
    use crate::core::queue::ActionQueue;
    use crate::services::test_support::{SimRig, answers_until, sim_rig};

    #[test]
    fn the_recorder_records_over_ros_the_path_the_simulated_hand_pushes_the_arm_along() {
        let Some(_network) = isolation::private_network() else { return };
        let SimRig { runtime, mut queue, robot, .. } = sim_rig();
        let mut guide = {
            let _entered = runtime.enter();
            HandRecorder::new(robot.hand(), robot.joint_states())
        };
        let (start, end) = ([0.42, -0.42, 0.20], [0.42, -0.22, 0.20]);
        runtime.block_on(async {
            answers_until(&mut queue, |action| matches!(action, Action::LinkChanged(LinkState::Connected { .. })))
                .await;
            guide.push(HandMove::To(start), queue.sender());
            let settled = answers_until(&mut queue, |action| matches!(action, Action::HandSettled(_))).await;
            assert!(
                matches!(settled.last(), Some(Action::HandSettled(HandReport { blocked: None, .. }))),
                "{settled:?}"
            );
            guide.start_recording(queue.sender());
            guide.push(HandMove::To(end), queue.sender());
            let pushed = answers_until(&mut queue, |action| matches!(action, Action::HandSettled(_))).await;
            guide.stop_recording(queue.sender());
            let answers = answers_until(&mut queue, |action| matches!(action, Action::Recorded(_))).await;
            let Some(Action::Recorded(recorded)) = answers.last() else { panic!("{answers:?}") };
            assert!(recorded.len() > 10, "{} samples", recorded.len());
            let near = |a: &Point3, b: &Point3| reshaper::trajectory::distance(a, b) < 0.002;
            assert!(near(&recorded[0], &start) && near(recorded.last().unwrap(), &end), "{recorded:?}");
            assert!(
                recorded.iter().all(|p| (p[0] - 0.42).abs() < 0.002 && (p[2] - 0.20).abs() < 0.002),
                "{recorded:?}"
            );
            assert!(
                pushed.iter().filter(|action| matches!(action, Action::GuideSample(_))).count() > 5,
                "the plot sees the path live while the hand pushes: {pushed:?}"
            );
        });
        drop(robot);
    }

    #[test]
    fn the_hand_keys_name_the_real_robot_case() {
        let (_, joints) = watch::channel(None);
        let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
        let _entered = runtime.enter();
        let mut guide = HandRecorder::new(None, joints);
        let mut queue = ActionQueue::new();
        guide.push(HandMove::By([0.02, 0.0, 0.0]), queue.sender());
        assert!(
            matches!(queue.try_next(), Some(Action::GuideFailed(reason)) if reason.contains("guide the real arm by hand"))
        );
    }
}
