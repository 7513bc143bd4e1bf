//! The real services behind the console's boundary, one module per service: the reshaping model,
//! the manual interfaces' paths, the robot link, its guiding hand and joint-state recorder, and
//! speech. Each call returns at once; the work runs on a worker thread or a tokio task and answers
//! through the [`ActionSender`](crate::core::queue::ActionSender) it was given.

pub mod cell;
pub mod guide;
pub mod paths;
pub mod reshaper;
pub mod robot;
pub mod speech;
mod worker;

use robot_link::{JointStateSample, JointVector};
use tokio::sync::watch;

pub use guide::HandRecorder;
pub use paths::ManualPaths;
pub use reshaper::ModelReshaper;
pub use robot::{LinkRobot, RobotArgs};
pub use speech::{MicrophoneSpeech, WavQueue, WavSpeech};

/// The robot's latest joint state, shared by the robot link with the services' safety checks.
pub type JointStates = watch::Receiver<Option<JointStateSample>>;

/// The latest joint positions in `joints`, when a state has arrived.
fn latest_joints(joints: Option<&JointStates>) -> Option<JointVector> {
    joints.and_then(|joints| joints.borrow().as_ref().map(|sample| sample.positions))
}

/// What the services' tests share: SimPanda's options and a collector of answers.
#[cfg(test)]
pub(crate) mod test_support {
    use std::time::Duration;

    use reshaper::{Scene, Trajectory};

    use super::robot::RobotChoice;
    use super::{LinkRobot, RobotArgs};
    use crate::core::action::Action;
    use crate::core::queue::ActionQueue;

    pub fn sim_args() -> RobotArgs {
        RobotArgs { robot: RobotChoice::Sim, ros_network: false, sim_time_scale: 4.0, cell: Default::default() }
    }

    /// Applies nothing: collects the robot's answers until `done` says stop (or 60 s pass).
    pub async fn answers_until(queue: &mut ActionQueue, done: impl Fn(&Action) -> bool) -> Vec<Action> {
        let mut seen = Vec::new();
        let deadline = tokio::time::Instant::now() + Duration::from_secs(60);
        while let Ok(Some(action)) = tokio::time::timeout_at(deadline, queue.next()).await {
            let stop = done(&action);
            seen.push(action);
            if stop {
                break;
            }
        }
        seen
    }

    /// SimPanda on the demo scene behind a robot link, answering on `queue`.
    pub struct SimRig {
        /// The runtime the link's tasks run on.
        pub runtime: tokio::runtime::Runtime,
        /// The demo scene's path.
        pub path: Trajectory,
        /// Where the link answers.
        pub queue: ActionQueue,
        /// The robot.
        pub robot: LinkRobot,
    }

    /// Starts SimPanda (4× real time) on the demo scene; call inside a private network.
    pub fn sim_rig() -> SimRig {
        let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().unwrap();
        let scene = Scene::demo();
        let path = scene.trajectory().unwrap().clone();
        let queue = ActionQueue::new();
        let robot = {
            let _entered = runtime.enter();
            LinkRobot::start(&sim_args(), &scene, &path, queue.sender()).unwrap()
        };
        SimRig { runtime, path, queue, robot }
    }
}
