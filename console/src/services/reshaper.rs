//! The reshaping model on its own worker thread: loaded once, then one request after the other,
//! each proposal checked against the scene's safety envelope (built once) and the robot's latest
//! joints.

use std::sync::Arc;

use reshaper::Scene;

use super::worker::Worker;
use super::{JointStates, latest_joints};
use crate::core::action::Action;
use crate::core::boundary::ReshapeService;
use crate::core::messages::ReshapeRequest;
use crate::core::queue::ActionSender;
use crate::pipeline::{CommandOnPath, ModelChoice, SafetyChecker, propose};

/// The reshaping model on its own worker thread.
pub struct ModelReshaper {
    worker: Worker<ReshapeRequest>,
}

impl ModelReshaper {
    /// Starts loading `models` on a worker thread (call [`ModelChoice::prepare`] first); requests
    /// wait for the load. When loading fails, every request is answered with the reason.
    pub fn start(models: ModelChoice, joints: Option<JointStates>, scene: Arc<Scene>) -> ModelReshaper {
        let worker = Worker::spawn(move || {
            let loaded = models.load_prepared().map_err(|error| format!("{error:#}"));
            // The scene's labels are embedded before the first command, not during it; a scene
            // the model cannot take is reported by the first request, so the result is dropped.
            if let Ok(reshaper) = &loaded {
                let _ = reshaper.warm_up(&scene);
            }
            let checker = SafetyChecker::for_scene(&scene);
            move |request: ReshapeRequest| {
                let answer = loaded.as_ref().map_err(Clone::clone).and_then(|reshaper| {
                    let joints = latest_joints(joints.as_ref());
                    let on_path = CommandOnPath {
                        original: &request.original,
                        speed: Some(&request.original_speed),
                        command: &request.command,
                        target: request.target,
                    };
                    propose(reshaper, &checker, &scene, &on_path, joints.as_ref()).map_err(|error| format!("{error:#}"))
                });
                match answer {
                    Ok(proposal) => Action::ProposalReady(request.id, Box::new(proposal)),
                    Err(reason) => Action::ReshapeFailed(request.id, reason),
                }
            }
        });
        ModelReshaper { worker }
    }
}

impl ReshapeService for ModelReshaper {
    fn reshape(&mut self, request: ReshapeRequest, reply: ActionSender) {
        let id = request.id;
        self.worker.submit(request, reply, || {
            Action::ReshapeFailed(id, "the reshaper's worker thread has stopped".to_string())
        });
    }
}
