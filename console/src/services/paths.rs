//! The paths of the Prog, Draw and Kinesthetic interfaces on their own worker thread, each checked
//! against the scene's safety envelope (built once) and the robot's latest joints.

use std::sync::Arc;

use reshaper::Scene;

use super::worker::Worker;
use super::{JointStates, latest_joints};
use crate::core::action::Action;
use crate::core::boundary::PathService;
use crate::core::messages::PlanRequest;
use crate::core::queue::ActionSender;
use crate::pipeline::{SafetyChecker, propose_manual};

/// The manual interfaces' paths on their own worker thread.
pub struct ManualPaths {
    worker: Worker<PlanRequest>,
}

impl ManualPaths {
    /// Starts the worker thread for paths in `scene`.
    pub fn start(joints: Option<JointStates>, scene: Arc<Scene>) -> ManualPaths {
        let worker = Worker::spawn(move || {
            let checker = SafetyChecker::for_scene(&scene);
            move |request: PlanRequest| {
                let joints = latest_joints(joints.as_ref());
                match propose_manual(&checker, &scene, &request.original, &request.input, joints.as_ref()) {
                    Ok(proposal) => Action::ProposalReady(request.id, Box::new(proposal)),
                    Err(reason) => Action::ReshapeFailed(request.id, reason),
                }
            }
        });
        ManualPaths { worker }
    }
}

impl PathService for ManualPaths {
    fn plan(&mut self, request: PlanRequest, reply: ActionSender) {
        let id = request.id;
        self.worker
            .submit(request, reply, || Action::ReshapeFailed(id, "the path worker thread has stopped".to_string()));
    }
}
