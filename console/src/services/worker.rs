//! A worker thread that answers requests one after the other: the reshaping model and the
//! manual interfaces' paths each run on one, so the UI never waits for them.

use std::sync::mpsc;

use crate::core::action::Action;
use crate::core::queue::ActionSender;

/// The sending end of a worker thread's requests.
pub struct Worker<R> {
    requests: mpsc::Sender<(R, ActionSender)>,
}

impl<R: Send + 'static> Worker<R> {
    /// Starts a thread that first runs `setup`, then answers each request with the action
    /// `answer` gives for it.
    pub fn spawn<S, F>(setup: S) -> Worker<R>
    where
        S: FnOnce() -> F + Send + 'static,
        F: FnMut(R) -> Action,
    {
        let (requests, inbox) = mpsc::channel::<(R, ActionSender)>();
        std::thread::spawn(move || {
            let mut answer = setup();
            for (request, reply) in inbox {
                reply.send(answer(request));
            }
        });
        Worker { requests }
    }

    /// Queues `request`; when the thread has stopped, answers at once with `stopped`.
    pub fn submit(&self, request: R, reply: ActionSender, stopped: impl FnOnce() -> Action) {
        if self.requests.send((request, reply.clone())).is_err() {
            reply.send(stopped());
        }
    }
}
